//! Sweep result files: CSV with a self-describing header (format version, settings,
//! grid, shard), so that shards can be merged safely; and JSON (a list of row objects).
//!
//! ```text
//! # gearscope-sweep v2
//! # settings: preset=yang2017 duration_s=5 analyze_from_s=1 band=1700:2500 ...
//! # grid: breakages=0,0.1,... speeds_rpm=77,117,...
//! # shard: 0/1
//! index,breakage,speed_rpm,carrier_rpm_mean,rms,peak,crest_factor,kurtosis,env_fp,...,verdict,contact_loss_max,size,fault
//! # failed: index=3 breakage=0.1 speed_rpm=197 error=...
//! ```

use std::io::Write;
use std::path::Path;

use super::{Failure, GridPoint, SweepRow};
use crate::dynamics::Verdict;
use crate::dynamics::convergence::Convergence;
use crate::signal::indicators::Indicators;

/// Version of the CSV layout; merge refuses files of another version (v2 added
/// `verdict` and `contact_loss_max`, and NaN for unresolved envelope lines; v3 `size` and
/// `fault`, the point's fault spec, quoted since it holds commas; it is the last column).
/// The optional load-share and convergence columns came within v3: a file without them
/// reads as before.
pub const FORMAT_VERSION: u32 = 3;

/// The column of the verdict (text); every other column is a number.
const VERDICT_COLUMN: usize = 11;

/// The CSV columns: [`SweepRow::values`] with `verdict` inserted at `VERDICT_COLUMN`,
/// then the fault spec. A sweep with indicators has the 11 columns `tsa_rms` … `tsa_slf`
/// ([`Indicators::NAMES`]) before `fault`, and with separated planets 11 more per planet,
/// `planet1_rms` … `planetN_slf`; a sweep of gear sets with errors or friction then has
/// `load_share_planet1` … `load_share_planetN` and `k_gamma`, and a sweep that checked
/// convergence [`CONVERGENCE_COLUMNS`] (`columns`).
pub const COLUMNS: [&str; 15] = [
    "index",
    "breakage",
    "speed_rpm",
    "carrier_rpm_mean",
    "rms",
    "peak",
    "crest_factor",
    "kurtosis",
    "env_fp",
    "env_fp_minus_fc",
    "env_fp_plus_fc",
    "verdict",
    "contact_loss_max",
    "size",
    "fault",
];

/// A convergence check's columns (see [`crate::dynamics::convergence::Convergence`]):
/// the halved step, the RMS's relative change, the strongest lines' largest, and 1 or 0
/// (NaN in all four where the point's check could not run).
pub const CONVERGENCE_COLUMNS: [&str; 4] =
    ["conv_dt_s", "rms_change", "lines_change_max", "converged"];

/// Which optional columns a sweep file has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Layout {
    /// The TSA's indicator columns.
    pub indicators: bool,
    /// How many separated planets' indicator columns (with `indicators`).
    pub planets: usize,
    /// How many planets' load-share columns (then also `k_gamma`; 0: none).
    pub load_shares: usize,
    /// The convergence check's columns.
    pub convergence: bool,
}

impl Layout {
    /// The layout that holds `rows`.
    pub fn of(rows: &[SweepRow]) -> Self {
        Self {
            indicators: rows.iter().any(|r| r.indicators.is_some()),
            planets: rows
                .iter()
                .map(|r| r.planet_indicators.len())
                .max()
                .unwrap_or(0),
            load_shares: rows.iter().map(|r| r.load_share.len()).max().unwrap_or(0),
            convergence: rows.iter().any(|r| r.convergence.is_some()),
        }
    }

    /// The header's columns.
    pub fn columns(&self) -> Vec<String> {
        let n = COLUMNS.len();
        let mut c: Vec<String> = COLUMNS[..n - 1].iter().map(|s| s.to_string()).collect();
        if self.indicators {
            c.extend(Indicators::NAMES.iter().map(|n| format!("tsa_{n}")));
            for p in 1..=self.planets {
                c.extend(Indicators::NAMES.iter().map(|n| format!("planet{p}_{n}")));
            }
        }
        if self.load_shares > 0 {
            c.extend((1..=self.load_shares).map(|p| format!("load_share_planet{p}")));
            c.push("k_gamma".into());
        }
        if self.convergence {
            c.extend(CONVERGENCE_COLUMNS.iter().map(|s| s.to_string()));
        }
        c.push(COLUMNS[n - 1].to_string());
        c
    }

    /// The layout of a header (None: not a header [`Self::columns`] writes).
    fn of_header(header: &str) -> Option<Self> {
        let planets = header.matches(",planet").count() / Indicators::NAMES.len();
        let load_shares = header.matches(",load_share_planet").count();
        let convergence = header.contains(",conv_dt_s,");
        [false, true]
            .into_iter()
            .map(|indicators| Self {
                indicators,
                planets: if indicators { planets } else { 0 },
                load_shares,
                convergence,
            })
            .find(|l| header == l.columns().join(","))
    }
}

/// A sweep's results with what identifies the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFile {
    /// The file format's version (`# gearscope-sweep vN`).
    pub version: u32,
    /// `key=value` pairs of everything that changes results (preset, durations, band…).
    pub settings: String,
    /// The full grid: `breakages=… speeds_rpm=…`.
    pub grid: String,
    /// `K/N`, or `merged`.
    pub shard: String,
    /// The rows.
    pub rows: Vec<SweepRow>,
    /// The points that failed (`# failed:` lines).
    pub failures: Vec<Failure>,
}

/// Errors reading, writing or merging sweep files.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A file could not be read or written.
    #[error("cannot access `{path}`: {message}")]
    Io {
        /// The file.
        path: String,
        /// Why not.
        message: String,
    },
    /// A line that is not what a sweep file holds.
    #[error("`{path}` line {line}: {message}")]
    Format {
        /// The file.
        path: String,
        /// The line's number, 1-based.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// Two parts of different sweeps.
    #[error("cannot merge `{a}` and `{b}`: {what} differ (`{va}` vs `{vb}`)")]
    Mismatch {
        /// The first file.
        a: String,
        /// The second file.
        b: String,
        /// What differs (the settings, the grid, the version …).
        what: &'static str,
        /// Its value in the first.
        va: String,
        /// Its value in the second.
        vb: String,
    },
    /// A grid point in two parts.
    #[error("cannot merge: grid point {index} appears in `{a}` and in `{b}`")]
    Duplicate {
        /// The point's index.
        index: usize,
        /// The first file.
        a: String,
        /// The second file.
        b: String,
    },
    /// No file to merge.
    #[error("nothing to merge: give at least one file")]
    NoFiles,
}

impl SweepRow {
    /// The row's numbers in the CSV's column order (the verdict left out).
    pub fn values(&self) -> [f64; 13] {
        [
            self.index as f64,
            self.breakage,
            self.speed_rpm,
            self.carrier_rpm_mean,
            self.rms,
            self.peak,
            self.crest_factor,
            self.kurtosis,
            self.env_fp,
            self.env_fp_minus_fc,
            self.env_fp_plus_fc,
            self.contact_loss_max,
            self.size,
        ]
    }

    /// The inverse of [`Self::values`], with the verdict and the fault spec.
    pub fn from_values(v: [f64; 13], verdict: Verdict, fault: String) -> Self {
        Self {
            index: v[0] as usize,
            breakage: v[1],
            speed_rpm: v[2],
            carrier_rpm_mean: v[3],
            rms: v[4],
            peak: v[5],
            crest_factor: v[6],
            kurtosis: v[7],
            env_fp: v[8],
            env_fp_minus_fc: v[9],
            env_fp_plus_fc: v[10],
            verdict,
            contact_loss_max: v[11],
            size: v[12],
            fault,
            indicators: None,
            planet_indicators: Vec::new(),
            errors: String::new(),
            load_share: Vec::new(),
            k_gamma: None,
            convergence: None,
        }
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> TableError {
    TableError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `file` as CSV to `path`.
pub fn write_csv(path: &Path, file: &SweepFile) -> Result<(), TableError> {
    let mut out = String::new();
    out.push_str(&format!("# gearscope-sweep v{}\n", file.version));
    out.push_str(&format!("# settings: {}\n", file.settings));
    out.push_str(&format!("# grid: {}\n", file.grid));
    out.push_str(&format!("# shard: {}\n", file.shard));
    let layout = Layout::of(&file.rows);
    out.push_str(&layout.columns().join(","));
    out.push('\n');
    for r in &file.rows {
        let v = r.values();
        // Grid coordinates as typed (shortest exact form), measured values in full precision.
        let mut cells: Vec<String> = v[..4]
            .iter()
            .map(f64::to_string)
            .chain(v[4..].iter().map(|x| format!("{x:e}")))
            .collect();
        cells.insert(VERDICT_COLUMN, r.verdict.name().to_string());
        if layout.indicators {
            let nan = [f64::NAN; 11];
            let tsa = r.indicators.map_or(nan, |i| i.values());
            let planet = |p: usize| r.planet_indicators.get(p).map_or(nan, Indicators::values);
            for v in std::iter::once(tsa).chain((0..layout.planets).map(planet)) {
                cells.extend(v.iter().map(|x| format!("{x:e}")));
            }
        }
        if layout.load_shares > 0 {
            let share = |p: usize| r.load_share.get(p).copied().unwrap_or(f64::NAN);
            let values = (0..layout.load_shares)
                .map(share)
                .chain([r.k_gamma.unwrap_or(f64::NAN)]);
            cells.extend(values.map(|x| format!("{x:e}")));
        }
        if layout.convergence {
            let values = r.convergence.as_ref().map_or([f64::NAN; 4], |c| {
                let converged = if c.converged { 1.0 } else { 0.0 };
                [c.dt_s, c.rms_change, c.lines_change_max, converged]
            });
            cells.extend(values.iter().map(|x| format!("{x:e}")));
        }
        cells.push(format!("\"{}\"", r.fault.replace('"', "")));
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    for f in &file.failures {
        let error = f.error.replace('\n', " ");
        out.push_str(&format!(
            "# failed: index={} breakage={} speed_rpm={} error={error}\n",
            f.point.index, f.point.breakage, f.point.speed_rpm
        ));
    }
    let mut w = std::fs::File::create(path).map_err(|e| io_err(path, e))?;
    w.write_all(out.as_bytes()).map_err(|e| io_err(path, e))?;
    w.flush().map_err(|e| io_err(path, e))
}

/// Writes the rows as a JSON list of objects.
pub fn write_json(path: &Path, rows: &[SweepRow]) -> Result<(), TableError> {
    let text = serde_json::to_string_pretty(rows).map_err(|e| io_err(path, e))?;
    std::fs::write(path, text + "\n").map_err(|e| io_err(path, e))
}

/// Reads a CSV written by [`write_csv`].
pub fn read_csv(path: &Path) -> Result<SweepFile, TableError> {
    let p = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
    let fmt = |line: usize, message: String| TableError::Format {
        path: p.clone(),
        line,
        message,
    };
    let mut lines = text.lines().enumerate();
    let mut header = |prefix: &str| -> Result<String, TableError> {
        let (i, l) = lines.next().ok_or_else(|| {
            fmt(
                0,
                format!("missing `{prefix}` line: not a gearscope sweep file"),
            )
        })?;
        l.strip_prefix(prefix)
            .map(|s| s.trim().to_string())
            .ok_or_else(|| {
                fmt(
                    i + 1,
                    format!("expected `{prefix}…`, found `{l}`: not a gearscope sweep file"),
                )
            })
    };
    let version_text = header("# gearscope-sweep v")?;
    let version: u32 = version_text
        .parse()
        .map_err(|_| fmt(1, format!("bad version `{version_text}`")))?;
    let settings = header("# settings:")?;
    let grid = header("# grid:")?;
    let shard = header("# shard:")?;
    let header_columns = header("")?;
    let layout = Layout::of_header(&header_columns)
        .ok_or_else(|| fmt(5, format!("unexpected columns `{header_columns}`")))?;
    let names = layout.columns();
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for (i, l) in lines {
        if let Some(f) = l.strip_prefix("# failed:") {
            failures.push(
                parse_failure(f).ok_or_else(|| fmt(i + 1, format!("bad failure line `{l}`")))?,
            );
            continue;
        }
        // The fault spec is the last column and may hold commas.
        let cells: Vec<&str> = l.splitn(names.len(), ',').collect();
        if cells.len() != names.len() {
            return Err(fmt(
                i + 1,
                format!("{} cells, expected {}", cells.len(), names.len()),
            ));
        }
        let verdict = match cells[VERDICT_COLUMN].trim() {
            "valid" => Verdict::Valid,
            "warning" => Verdict::Warning,
            "invalid" => Verdict::Invalid,
            c => {
                return Err(fmt(
                    i + 1,
                    format!("column `verdict`: `{c}` is not valid, warning or invalid"),
                ));
            }
        };
        let mut v = vec![0.0; names.len() - 2];
        let numbers = cells[..names.len() - 1]
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != VERDICT_COLUMN);
        for (slot, (j, c)) in v.iter_mut().zip(numbers) {
            *slot = c.trim().parse().map_err(|_| {
                fmt(
                    i + 1,
                    format!("column `{}`: `{c}` is not a number", names[j]),
                )
            })?;
        }
        let fault = cells[names.len() - 1].trim().trim_matches('"').to_string();
        let base: [f64; 13] = std::array::from_fn(|k| v[k]);
        let mut row = SweepRow::from_values(base, verdict, fault);
        let mut at = 13;
        if layout.indicators {
            let block =
                |b: usize| Indicators::from_values(std::array::from_fn(|k| v[at + 11 * b + k]));
            row.indicators = Some(block(0));
            row.planet_indicators = (1..=layout.planets).map(block).collect();
            at += 11 * (1 + layout.planets);
        }
        if layout.load_shares > 0 {
            row.load_share = v[at..at + layout.load_shares].to_vec();
            row.k_gamma = Some(v[at + layout.load_shares]);
            at += layout.load_shares + 1;
        }
        if layout.convergence && !v[at + 3].is_nan() {
            row.convergence = Some(Convergence {
                dt_s: v[at],
                rms_change: v[at + 1],
                lines_change_max: v[at + 2],
                lines_hz: Vec::new(),
                converged: v[at + 3] == 1.0,
            });
        }
        rows.push(row);
    }
    Ok(SweepFile {
        version,
        settings,
        grid,
        shard,
        rows,
        failures,
    })
}

fn parse_failure(s: &str) -> Option<Failure> {
    let s = s.trim();
    let (head, error) = s.split_once(" error=")?;
    let mut it = head
        .split_whitespace()
        .map(|kv| kv.split_once('=').map(|(_, v)| v));
    let index = it.next()??.parse().ok()?;
    let breakage = it.next()??.parse().ok()?;
    let speed_rpm = it.next()??.parse().ok()?;
    Some(Failure {
        point: GridPoint {
            index,
            breakage,
            speed_rpm,
        },
        error: error.to_string(),
    })
}

/// Merges shards of one sweep: same version, settings and grid; no point twice. Rows and
/// failures come out in grid order.
pub fn merge(parts: &[(String, SweepFile)]) -> Result<SweepFile, TableError> {
    let (first_name, first) = parts.first().ok_or(TableError::NoFiles)?;
    let mut seen: std::collections::HashMap<usize, &str> = Default::default();
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for (name, f) in parts {
        for (what, a, b) in [
            (
                "format versions",
                first.version.to_string(),
                f.version.to_string(),
            ),
            ("settings", first.settings.clone(), f.settings.clone()),
            ("grids", first.grid.clone(), f.grid.clone()),
        ] {
            if a != b {
                return Err(TableError::Mismatch {
                    a: first_name.clone(),
                    b: name.clone(),
                    what,
                    va: a,
                    vb: b,
                });
            }
        }
        let indices = f
            .rows
            .iter()
            .map(|r| r.index)
            .chain(f.failures.iter().map(|x| x.point.index));
        for index in indices {
            if let Some(prev) = seen.insert(index, name) {
                return Err(TableError::Duplicate {
                    index,
                    a: prev.to_string(),
                    b: name.clone(),
                });
            }
        }
        rows.extend(f.rows.iter().cloned());
        failures.extend(f.failures.iter().cloned());
    }
    rows.sort_by_key(|r| r.index);
    failures.sort_by_key(|f| f.point.index);
    Ok(SweepFile {
        version: first.version,
        settings: first.settings.clone(),
        grid: first.grid.clone(),
        shard: "merged".into(),
        rows,
        failures,
    })
}
