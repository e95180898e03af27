//! The validity verdict at the binary's edge: the summary line, `--summary-json`, exit
//! status 3 for an `invalid` run, and the default start of the analysed window.

use std::path::{Path, PathBuf};

use anyhow::Context;
use gearscope::dynamics::RunConfig;
use gearscope::dynamics::convergence::{self, Convergence};
use gearscope::dynamics::load_sharing::LoadShare;
use gearscope::dynamics::{Validity, Verdict};
use gearscope::gearset::GearSet;

use super::args::{check_output_dir, progress, usage};

/// The run is `invalid` and `--allow-invalid` was not given: the binary exits with 3.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct InvalidRun(pub String);

/// What `simulate` and `record` do with the verdict.
#[derive(Debug, clap::Args)]
pub struct VerdictArgs {
    /// Write the validity verdict as JSON (verdict, reasons, carrier_rpm_mean,
    /// speed_ratio, speed_deviation_max, reverses, growth, contact_loss_fraction,
    /// contact_loss_max; with manufacturing errors or friction also load_share: the
    /// planets' shares of the mean and peak sun-mesh forces over the judged window, not
    /// for an invalid run).
    #[arg(long)]
    pub summary_json: Option<PathBuf>,
    /// Exit 0 even when the run is `invalid` (otherwise the exit status is 3); the output
    /// is written and marked either way.
    #[arg(long)]
    pub allow_invalid: bool,
}

/// `--check-convergence` (simulate, record, sweep).
#[derive(Debug, clap::Args)]
pub struct ConvergenceArgs {
    /// Check that the step has converged: run the same case again at dt/2 (the run then
    /// costs three times) and compare the analysed window's RMS and its five strongest
    /// spectrum lines; both within 1 % is converged, else the verdict warns (so does a
    /// halved run that cannot run). Printed, and in --summary-json as `convergence`
    /// (dt_s, rms_change, lines_change_max, lines_hz, converged); a sweep's rows get the
    /// columns conv_dt_s, rms_change, lines_change_max and converged (1 or 0).
    #[arg(long)]
    pub check_convergence: bool,
}

impl ConvergenceArgs {
    /// With `--check-convergence`, the halved run of `config` (a progress bar on stderr)
    /// against the run's analysed window `reference` (samples with `from_s < t`), its
    /// outcome added to `validity` ([`convergence::judge`]).
    pub fn check(
        &self,
        gs: &GearSet,
        config: &RunConfig,
        (duration_s, from_s): (f64, f64),
        reference: &[f64],
        validity: &mut gearscope::dynamics::Validity,
    ) -> anyhow::Result<Option<Convergence>> {
        if !self.check_convergence {
            return Ok(None);
        }
        let samples = config.samples_over(duration_s);
        let bar = progress(samples, "convergence check at dt/2")?;
        let mut tick = |k| {
            bar.inc(k);
            Ok(())
        };
        let outcome = convergence::check(gs, config, (duration_s, from_s), reference, &mut tick);
        bar.finish_and_clear();
        Ok(convergence::judge(outcome, validity))
    }
}

impl VerdictArgs {
    /// Checks the JSON path's folder before a long run.
    pub fn check(&self) -> anyhow::Result<()> {
        self.summary_json
            .as_deref()
            .map_or(Ok(()), check_output_dir)
    }

    /// Prints the summary on stderr, writes the JSON (with the run's load shares
    /// (mean, peak) where given and the run is not invalid), and fails an `invalid` run
    /// unless allowed. `what` names the output (it is written and marked either way).
    pub fn report(
        &self,
        v: &Validity,
        set_speed_rpm: f64,
        what: &Path,
        load_share: Option<(LoadShare, LoadShare)>,
        convergence: Option<&Convergence>,
    ) -> anyhow::Result<()> {
        eprintln!("{}", v.summary());
        if let Some(c) = convergence {
            eprintln!(
                "convergence (dt halved to {:.3e} s): RMS {:+.3} %, the five strongest lines (at {}) up to {:.3} %: {}",
                c.dt_s,
                100.0 * c.rms_change,
                c.lines_hz
                    .iter()
                    .map(|f| format!("{f:.1}"))
                    .collect::<Vec<_>>()
                    .join(", ")
                    + " Hz",
                100.0 * c.lines_change_max,
                if c.converged {
                    "converged"
                } else {
                    "NOT converged"
                }
            );
        }
        if let Some(path) = &self.summary_json {
            let mut j = serde_json::to_value(v)?;
            j["set_speed_rpm"] = set_speed_rpm.into();
            if let (Some((mean, peak)), true) = (load_share, v.verdict != Verdict::Invalid) {
                j["load_share"] = serde_json::json!({"mean": mean, "peak": peak});
            }
            if let Some(c) = convergence {
                j["convergence"] = serde_json::to_value(c)?;
            }
            std::fs::write(path, serde_json::to_string_pretty(&j)? + "\n")
                .with_context(|| format!("cannot write `{}`", path.display()))?;
        }
        if v.verdict == Verdict::Invalid && !self.allow_invalid {
            return Err(InvalidRun(format!(
                "the run is invalid (see the reasons above); {} was written and marked. \
                 Give --allow-invalid to exit 0 anyway",
                what.display()
            ))
            .into());
        }
        Ok(())
    }
}

/// The start of the analysed window: `given`, or 1 s for a run of at least 2 s, else the
/// first 20 % of the run skipped (printed, so the choice is visible). `given` must lie in
/// [0, duration).
pub fn analyze_from(given: Option<f64>, duration_s: f64) -> anyhow::Result<f64> {
    match given {
        Some(t) if t.is_finite() && (0.0..duration_s).contains(&t) => Ok(t),
        Some(t) => Err(usage(format!(
            "invalid value {t} for --analyze-from: allowed [0, {duration_s}) s (before the end \
             of the run)"
        ))),
        None if duration_s >= 2.0 => Ok(1.0),
        None => {
            let t = 0.2 * duration_s;
            eprintln!(
                "analysing from {} s: the run ({duration_s} s) is shorter than 2 s, so the \
                 first 20 % is skipped (--analyze-from to choose)",
                gearscope::io::text::seconds(t)
            );
            Ok(t)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_window_fits_the_run() {
        assert_eq!(analyze_from(None, 5.0).unwrap(), 1.0);
        assert_eq!(analyze_from(None, 2.0).unwrap(), 1.0);
        assert!((analyze_from(None, 0.05).unwrap() - 0.01).abs() < 1e-12);
        assert_eq!(analyze_from(Some(0.3), 1.0).unwrap(), 0.3);
        let e = analyze_from(Some(1.0), 0.5).unwrap_err().to_string();
        assert!(e.contains("--analyze-from") && e.contains("0.5"), "{e}");
    }
}
