//! `gearscope compare BASELINE NEW`: two recordings (`.rrd`) or two CSV outputs compared
//! series by series; exit 0 when everything matches, 1 when something differs, 2 when a
//! file is unreadable or the two cannot be compared.

use std::path::{Path, PathBuf};

use gearscope::compare::{self, CompareError, Report, Status, Table, Tolerance};

use super::args::{non_negative, usage};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The reference: an .rrd of `gearscope record`, or a CSV of `simulate` or `sweep`.
    baseline: PathBuf,
    /// The file to check against it (the same kind).
    new: PathBuf,
    /// Relative tolerance: a value matches when |new − baseline| ≤ atol + rtol·|baseline|.
    #[arg(long, default_value_t = 1e-9, value_parser = non_negative)]
    rtol: f64,
    /// Absolute tolerance (in the series' own unit: m/s², N/m, rpm, …).
    #[arg(long, default_value_t = 0.0, value_parser = non_negative)]
    atol: f64,
    /// Print the report as JSON (stdout) instead of text.
    #[arg(long)]
    json: bool,
    /// List the matching series too (text report).
    #[arg(long)]
    all: bool,
}

/// The files differ: exit status 1, after the report.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Differs(pub String);

fn is_rrd(p: &Path) -> bool {
    p.extension().and_then(|e| e.to_str()) == Some("rrd")
}

fn read(p: &Path) -> Result<Table, CompareError> {
    if !is_rrd(p) {
        return compare::csv::read(p);
    }
    #[cfg(feature = "record")]
    return compare::rrd::read(p);
    #[cfg(not(feature = "record"))]
    Err(without_rerun(p))
}

/// A build without the `record` feature (Rerun) refuses a recording by name instead of
/// failing to decode it. Compiled in that build and in the tests of every build.
#[cfg(any(test, not(feature = "record")))]
fn without_rerun(p: &Path) -> CompareError {
    CompareError::Unreadable {
        path: p.display().to_string(),
        reason: "this gearscope was built without the `record` feature (Rerun), which \
                 reads .rrd files: build it with the default features"
            .into(),
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let names = (
        a.baseline.display().to_string(),
        a.new.display().to_string(),
    );
    let incompatible = |reason: String| {
        usage(CompareError::Incompatible {
            baseline: names.0.clone(),
            new: names.1.clone(),
            reason,
        })
    };
    if is_rrd(&a.baseline) != is_rrd(&a.new) {
        return Err(incompatible(
            "one is a recording (.rrd), the other a CSV".into(),
        ));
    }
    #[cfg(feature = "record")]
    if is_rrd(&a.baseline) {
        // Before decoding: another version's file may not decode at all.
        let vb = compare::rrd::rerun_version(&a.baseline).map_err(usage)?;
        let vn = compare::rrd::rerun_version(&a.new).map_err(usage)?;
        if vb != vn {
            return Err(incompatible(format!(
                "written by {vb} and {vn}: record both with the same Rerun version"
            )));
        }
    }
    let baseline = read(&a.baseline).map_err(usage)?;
    let new = read(&a.new).map_err(usage)?;
    let tol = Tolerance {
        rtol: a.rtol,
        atol: a.atol,
    };
    let report = compare::compare(&baseline, &new, tol);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", text(&report, a.all));
    }
    if report.matches {
        Ok(())
    } else {
        Err(Differs(format!(
            "{} of {} series differ",
            report.series_differing, report.series_compared
        ))
        .into())
    }
}

/// A row key: at most 9 decimals (a duration timeline's nanoseconds), no float noise.
fn key(x: f64) -> String {
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

fn g(x: f64) -> String {
    format!("{x:.6e}")
}

/// The text report: header, parameters, verdicts, then one line per series.
fn text(r: &Report, all: bool) -> String {
    let mut out = format!(
        "baseline {} ({})\nnew      {} ({})\ntolerance: |new − baseline| ≤ {} + {}·|baseline|\n",
        r.baseline, r.format_baseline, r.new, r.format_new, r.tolerance.atol, r.tolerance.rtol
    );
    if r.parameters_differing.is_empty() {
        out.push_str("run parameters: the same\n");
    } else {
        out.push_str("run parameters that differ:\n");
        for p in &r.parameters_differing {
            let s = |v: &Option<String>| v.clone().unwrap_or_else(|| "(absent)".into());
            out.push_str(&format!(
                "  {}: {} | {}\n",
                p.name,
                s(&p.baseline),
                s(&p.new)
            ));
        }
    }
    let v = |v: &Option<String>| v.clone().unwrap_or_else(|| "(none)".into());
    out.push_str(&format!(
        "validity: baseline {}, new {}\n",
        v(&r.validity_baseline),
        v(&r.validity_new)
    ));
    for s in &r.series {
        if s.status == Status::Match && !all {
            continue;
        }
        let mut line = format!("{:<8} {} {}", s.status.name(), s.entity, s.component);
        if s.rows_baseline != s.rows_new {
            line.push_str(&format!(
                ": {} rows against {}",
                s.rows_baseline, s.rows_new
            ));
        } else {
            line.push_str(&format!(": {} rows, {} values", s.rows_new, s.values));
        }
        if s.values_differing > 0 {
            line.push_str(&format!(", {} outside the tolerance", s.values_differing));
        }
        let at = |d: &compare::Difference| {
            format!(
                "at {} {} [{}] ({} vs {})",
                s.key,
                if s.key == "row" || s.key == "static" {
                    format!("{}", d.row)
                } else {
                    key(d.key)
                },
                d.index,
                g(d.baseline),
                g(d.new)
            )
        };
        if let Some(d) = &s.max_abs_diff {
            line.push_str(&format!("; largest |Δ| {} {}", g(d.value), at(d)));
        }
        if let Some(d) = &s.max_rel_diff {
            line.push_str(&format!("; largest relative {} {}", g(d.value), at(d)));
        }
        if s.keys_differing > 0 {
            line.push_str(&format!(
                "; {} rows at other {} values (up to {})",
                s.keys_differing,
                s.key,
                g(s.max_key_diff)
            ));
        }
        if s.shape_differing > 0 {
            line.push_str(&format!(
                "; {} rows with another number of values",
                s.shape_differing
            ));
        }
        if let Some(t) = &s.first_text_difference {
            line.push_str(&format!(
                "; {} of {} texts differ, first {t}",
                s.texts_differing, s.texts
            ));
        }
        out.push_str(&line);
        out.push('\n');
    }
    out.push_str(&format!(
        "{}: {} of {} series differ\n",
        if r.matches { "MATCH" } else { "DIFFERS" },
        r.series_differing,
        r.series_compared
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the headless build answers to `compare a.rrd b.rrd`: the file named, the
    /// feature named (the run exits 2 through `run`'s usage error).
    #[test]
    fn without_rerun_a_recording_is_refused_by_name() {
        let e = without_rerun(Path::new("a.rrd")).to_string();
        assert!(e.contains("`a.rrd`"), "{e}");
        assert!(e.contains("without the `record` feature"), "{e}");
    }
}
