//! `reproduce`: rerun the paper's study, draw its figures and write a claim-by-claim report.

pub mod campbell;
mod claims;
mod diagnostics;
mod figures;
pub mod gallery;
mod plot;
mod run_up;
mod stability_map;
mod symmetry;

use std::path::{Path, PathBuf};

use crate::dynamics::{ModalResult, PAPER_RUN_UP, RunConfig, SpeedProfile, natural_frequencies};
use crate::gearset::{GearSet, Kinematics};
use crate::signal::{Analysis, AnalysisOptions, Analyzer, BandChoice};
use crate::sweep::{self, Grid, Shard, SweepFile, SweepRow, SweepSettings};

pub use claims::Claim;
pub use plot::{Panel, Series, decimate, draw};
pub use run_up::{RunUp, RunUpStudy};
pub use stability_map::draw_stability_map;

/// How much of the study to rerun.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The breakage × speed grid of the sweep (Fig. 6).
    pub grid: Grid,
    /// The sweep's run length, analysis window, band and steps.
    pub sweep: SweepSettings,
    /// Duration and analysis start of the three 237-rpm runs of Figs. 7–9, s.
    pub detail_duration_s: f64,
    /// Start of their analysed window, s.
    pub detail_from_s: f64,
    /// The healthy run-up of Figure R1.
    pub run_up: RunUpStudy,
    /// Length of the two rig2017 runs of the symmetry check (Figure R2), s.
    pub symmetry_duration_s: f64,
    /// Length of the broken-tooth run of the diagnostics (Figure R3), s (from 1 s on).
    pub diagnostics_duration_s: f64,
    /// Threads of the sweep.
    pub jobs: usize,
}

impl Study {
    /// The paper's: 56 five-second runs, last 4 s analysed.
    pub fn paper(jobs: usize) -> Self {
        Self {
            grid: Grid::paper(),
            sweep: SweepSettings::paper(),
            detail_duration_s: 5.0,
            detail_from_s: 1.0,
            run_up: RunUpStudy {
                profile: SpeedProfile::parse(PAPER_RUN_UP).expect("a valid profile"),
                duration_s: 20.0,
                from_s: 0.5,
            },
            symmetry_duration_s: 3.0,
            diagnostics_duration_s: 5.0,
            jobs,
        }
    }

    /// A short version for CI: 4 breakages × 3 speeds of 1.2 s, analysed from 0.4 s.
    pub fn quick(jobs: usize) -> Self {
        Self {
            grid: Grid {
                breakages: vec![0.0, 0.2, 0.5, 1.0],
                speeds_rpm: vec![117.0, 197.0, 237.0],
            },
            sweep: SweepSettings {
                duration_s: 1.2,
                analyze_from_s: 0.4,
                ..SweepSettings::paper()
            },
            detail_duration_s: 1.5,
            detail_from_s: 0.5,
            // 13 rpm/s through the 7 f_m crossing near 238 rpm, as the full run-up's 12.
            run_up: RunUpStudy {
                profile: SpeedProfile::parse("0:217,3:257").expect("a valid profile"),
                duration_s: 3.0,
                from_s: 0.3,
            },
            symmetry_duration_s: 2.0,
            diagnostics_duration_s: 3.0,
            jobs,
        }
    }

    /// Whether this is the paper's full study.
    pub fn is_full(&self) -> bool {
        self.grid == Grid::paper() && self.sweep == SweepSettings::paper()
    }
}

/// One of the three detailed 237-rpm runs (Figs. 7–9).
pub struct DetailRun {
    /// The breakage size p.
    pub breakage: f64,
    /// The sensor signal, m/s².
    pub signal: Vec<f64>,
    /// Start of the analysed window, s.
    pub from_s: f64,
    /// Mean carrier speed over it, rpm.
    pub carrier_rpm_mean: f64,
    /// Its analysis in the paper's band (1700–2500 Hz).
    pub paper_band: Analysis,
    /// Its analysis in the kurtogram's band.
    pub auto_band: Analysis,
    /// When the sun's load came on, s (None: never within the run).
    pub t0_s: Option<f64>,
}

/// Everything the figures and the report are drawn from.
pub struct Results {
    /// The gear set (yang2017).
    pub gs: GearSet,
    /// What was rerun.
    pub study: Study,
    /// The natural frequencies (Table 2).
    pub modes: ModalResult,
    /// The sweep's rows (Fig. 6).
    pub sweep: SweepFile,
    /// The three detailed runs (Figs. 7–9).
    pub details: Vec<DetailRun>,
    /// The run-up and its Campbell diagram (Figure R1).
    pub run_up: RunUp,
    /// The symmetry check (Figure R2).
    pub symmetry: symmetry::Symmetry,
    /// The planet diagnostics (Figure R3).
    pub diagnostics: diagnostics::PlanetDiagnostics,
    /// Wall time of the sweep, s.
    pub sweep_seconds: f64,
    /// The sweep's warnings: unresolved envelope lines and the verdicts' reasons.
    pub sweep_warnings: Vec<String>,
}

/// Errors of `reproduce`.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A figure or the report could not be written.
    #[error("cannot write `{path}`: {message}")]
    Io {
        /// The file.
        path: String,
        /// Why not.
        message: String,
    },
    /// A simulation or an analysis of the study failed (its message).
    #[error("{0}")]
    Run(String),
}

/// What `reproduce` wrote.
#[derive(Debug, Clone)]
pub struct Summary {
    /// The files written.
    pub files: Vec<PathBuf>,
    /// Claims reproduced.
    pub reproduced: usize,
    /// Claims that differ.
    pub differs: usize,
    /// Claims on lines the analysis window cannot resolve.
    pub unresolved: usize,
    /// Wall time of the sweep, s.
    pub sweep_seconds: f64,
}

const DETAIL_SPEED_RPM: f64 = 237.0;
const DETAIL_BREAKAGES: [f64; 3] = [0.0, 0.2, 1.0];

fn detail_run(gs: &GearSet, study: &Study, breakage: f64) -> Result<DetailRun, String> {
    let config = RunConfig::paper(DETAIL_SPEED_RPM).with_breakage(0, 1, breakage);
    let mut sim = crate::dynamics::Simulation::new(gs, &config);
    let samples = (study.detail_duration_s * config.sample_rate_hz).round() as usize;
    let (mut signal, mut rpm) = (Vec::new(), 0.0);
    for _ in 0..samples {
        let s = sim.next_sample().map_err(|e| e.to_string())?;
        if s.is_after(study.detail_from_s) {
            signal.push(s.signal_m_per_s2);
            rpm += s.carrier_speed_rpm;
        }
    }
    let carrier_rpm_mean = rpm / signal.len().max(1) as f64;
    let k = Kinematics::new(gs, carrier_rpm_mean).at_model_mesh_rate(gs);
    let mut opts = AnalysisOptions {
        kinematics: Some(k),
        peaks: 12,
        ..AnalysisOptions::default()
    };
    let mut an = Analyzer::default();
    let fs = config.sample_rate_hz;
    let paper_band = an.analyze(&signal, fs, &opts).map_err(|e| e.to_string())?;
    opts.band = BandChoice::Auto;
    let auto_band = an.analyze(&signal, fs, &opts).map_err(|e| e.to_string())?;
    Ok(DetailRun {
        breakage,
        signal,
        from_s: study.detail_from_s,
        carrier_rpm_mean,
        paper_band,
        auto_band,
        t0_s: sim.state().load_on_since_s,
    })
}

/// Runs `study`, writes the figures, `sweep.csv`, `tables.md` and `report.md` into `dir`.
pub fn reproduce(
    dir: &Path,
    study: Study,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Summary, ReportError> {
    let io = |p: &Path, e: &dyn std::fmt::Display| ReportError::Io {
        path: p.display().to_string(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, &e))?;
    let gs = GearSet::load("yang2017").map_err(|e| ReportError::Run(e.to_string()))?;
    let modes = natural_frequencies(&gs, gs.mass_matrix, 0.0)
        .map_err(|e| ReportError::Run(e.to_string()))?;
    let start = std::time::Instant::now();
    let outcome = sweep::run_sweep(
        &gs,
        &study.grid,
        &study.sweep,
        Shard::all(),
        study.jobs,
        progress,
    )
    .map_err(|e| ReportError::Run(e.to_string()))?;
    let sweep_seconds = start.elapsed().as_secs_f64();
    if let Some(f) = outcome.failures.first() {
        return Err(ReportError::Run(format!(
            "sweep point {} failed: {}",
            f.point.index, f.error
        )));
    }
    let details = {
        use rayon::prelude::*;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(study.jobs.max(1))
            .build()
            .map_err(|e| ReportError::Run(e.to_string()))?;
        pool.install(|| {
            DETAIL_BREAKAGES
                .par_iter()
                .map(|&p| detail_run(&gs, &study, p))
                .collect::<Result<Vec<_>, _>>()
        })
        .map_err(ReportError::Run)?
    };
    let run_up = run_up::run(&gs, &modes, &study.run_up).map_err(ReportError::Run)?;
    let symmetry = symmetry::run(study.symmetry_duration_s).map_err(ReportError::Run)?;
    let diagnostics = diagnostics::run(study.diagnostics_duration_s).map_err(ReportError::Run)?;
    let sweep_file = SweepFile {
        version: sweep::FORMAT_VERSION,
        settings: format!("preset=yang2017 reproduce quick={}", !study.is_full()),
        grid: format!(
            "breakages={:?} speeds_rpm={:?}",
            study.grid.breakages, study.grid.speeds_rpm
        ),
        shard: "0/1".into(),
        rows: outcome.rows,
        failures: outcome.failures,
    };
    let results = Results {
        sweep_warnings: outcome.warnings,
        gs,
        study,
        modes,
        sweep: sweep_file,
        details,
        run_up,
        symmetry,
        diagnostics,
        sweep_seconds,
    };
    let mut files = figures::write_all(dir, &results).map_err(ReportError::Run)?;
    files.push(run_up::figure(dir, &results.run_up).map_err(ReportError::Run)?);
    files.push(symmetry::figure(dir, &results.symmetry).map_err(ReportError::Run)?);
    files.push(diagnostics::figure(dir, &results.diagnostics).map_err(ReportError::Run)?);
    let csv = dir.join("sweep.csv");
    sweep::write_csv(&csv, &results.sweep).map_err(|e| ReportError::Run(e.to_string()))?;
    files.push(csv);
    let claims = claims::evaluate(&results);
    let report = dir.join("report.md");
    std::fs::write(&report, claims::markdown(&results, &claims)).map_err(|e| io(&report, &e))?;
    files.push(report);
    let reproduced = claims
        .iter()
        .filter(|c| c.verdict.starts_with("reproduced"))
        .count();
    let differs = claims
        .iter()
        .filter(|c| c.verdict.starts_with("differs"))
        .count();
    Ok(Summary {
        files,
        reproduced,
        differs,
        unresolved: claims.len() - reproduced - differs,
        sweep_seconds,
    })
}

/// The sweep row at (breakage, speed), if the grid has it.
pub fn row(rows: &[SweepRow], breakage: f64, speed_rpm: f64) -> Option<&SweepRow> {
    rows.iter()
        .find(|r| r.breakage == breakage && r.speed_rpm == speed_rpm)
}
