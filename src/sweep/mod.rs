//! Parameter sweeps: a grid of breakage sizes × set speeds, one simulation per point,
//! run in parallel (rayon), each reduced to the paper's indicators (RMS, peak, crest
//! factor, kurtosis, envelope amplitudes at f_p and f_p ± f_c; with `indicators`, the
//! TSA's condition indicators too). Shards and merges let a large grid spread over a
//! batch scheduler.

mod table;

use serde::Serialize;

use crate::dynamics::convergence::{self, Convergence};
use crate::dynamics::load_sharing::{LoadShare, LoadShareMeter};
use crate::dynamics::{RunConfig, Simulation, SpeedProfile, Validity, Verdict};
use crate::gearset::errors::ErrorSpecError;
use crate::gearset::{GearSet, Kinematics, SensorModel};
use crate::mesh::{Fault, FaultError};
use crate::signal::angle::CarrierAngle;
use crate::signal::diagnose::{DiagnosticsOptions, SeparationOptions, diagnose};
use crate::signal::indicators::Indicators;
use crate::signal::orders::{OrderResampler, default_samples_per_rev};
use crate::signal::{Analyzer, BandChoice, Stats, Window, cursors, line_value};

pub use table::{
    COLUMNS, CONVERGENCE_COLUMNS, FORMAT_VERSION, Layout, SweepFile, TableError, merge, read_csv,
    write_csv, write_json,
};

/// The paper's breakage sizes.
pub const PAPER_BREAKAGES: [f64; 8] = [0.0, 0.1, 0.2, 0.5, 0.7, 0.8, 0.9, 1.0];
/// The paper's set speeds, rpm (Table 3).
pub const PAPER_SPEEDS_RPM: [f64; 7] = [77.0, 117.0, 157.0, 197.0, 237.0, 277.0, 317.0];

/// One grid point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridPoint {
    /// Position in the full grid (breakage-major), 0-based.
    pub index: usize,
    /// The point's size (breakage p for the paper's sweep).
    pub breakage: f64,
    /// The point's set speed, rpm.
    pub speed_rpm: f64,
}

/// Breakage sizes × set speeds, breakage-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The sizes (breakage p for the paper's sweep), the grid's first axis.
    pub breakages: Vec<f64>,
    /// The set speeds, rpm.
    pub speeds_rpm: Vec<f64>,
}

/// A bad grid or shard.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// A list option is empty.
    #[error("--{option} is empty: give a comma-separated list")]
    Empty {
        /// The option's name.
        option: &'static str,
    },
    /// A list value out of its range.
    #[error("invalid value {value} in --{option}: allowed {allowed}")]
    Range {
        /// The option's name.
        option: &'static str,
        /// The value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// A list names a value twice.
    #[error("--{option} lists {value} twice")]
    Duplicate {
        /// The option's name.
        option: &'static str,
        /// The value.
        value: f64,
    },
    /// A shard that is not `K/N` with 0 ≤ K < N (the text given).
    #[error("invalid shard `{0}`: expected K/N with N >= 1 and 0 <= K < N")]
    Shard(String),
}

impl Grid {
    /// Validates the lists: non-empty, in range, no duplicates.
    pub fn new(breakages: Vec<f64>, speeds_rpm: Vec<f64>) -> Result<Self, GridError> {
        check_list(
            "breakage",
            &breakages,
            |p| (0.0..=1.0).contains(&p),
            "[0, 1]",
        )?;
        check_list(
            "speed",
            &speeds_rpm,
            |s| s > 0.0 && s <= 100_000.0,
            "(0, 100000] rpm",
        )?;
        Ok(Self {
            breakages,
            speeds_rpm,
        })
    }

    /// A grid whose sizes fill error templates only (no fault template): any finite
    /// sizes, the templates' own checks give their ranges.
    pub fn of_error_sizes(sizes: Vec<f64>, speeds_rpm: Vec<f64>) -> Result<Self, GridError> {
        check_list("size", &sizes, f64::is_finite, "a finite number")?;
        let speeds = Self::new(vec![0.0], speeds_rpm)?.speeds_rpm;
        Ok(Self {
            breakages: sizes,
            speeds_rpm: speeds,
        })
    }

    /// The paper's 8 × 7 grid.
    pub fn paper() -> Self {
        Self {
            breakages: PAPER_BREAKAGES.to_vec(),
            speeds_rpm: PAPER_SPEEDS_RPM.to_vec(),
        }
    }

    /// Every point, breakage-major.
    pub fn points(&self) -> Vec<GridPoint> {
        let mut out = Vec::with_capacity(self.breakages.len() * self.speeds_rpm.len());
        for &breakage in &self.breakages {
            for &speed_rpm in &self.speeds_rpm {
                out.push(GridPoint {
                    index: out.len(),
                    breakage,
                    speed_rpm,
                });
            }
        }
        out
    }
}

fn check_list(
    option: &'static str,
    v: &[f64],
    ok: impl Fn(f64) -> bool,
    allowed: &'static str,
) -> Result<(), GridError> {
    if v.is_empty() {
        return Err(GridError::Empty { option });
    }
    for (i, &x) in v.iter().enumerate() {
        if !(x.is_finite() && ok(x)) {
            return Err(GridError::Range {
                option,
                value: x,
                allowed,
            });
        }
        if v[..i].contains(&x) {
            return Err(GridError::Duplicate { option, value: x });
        }
    }
    Ok(())
}

/// Every N-th point starting at K: `K/N`, 0 <= K < N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, 0-based: the first point's index.
    pub k: usize,
    /// N: every N-th point.
    pub n: usize,
}

impl Shard {
    /// Parses `K/N`.
    pub fn parse(s: &str) -> Result<Self, GridError> {
        let bad = || GridError::Shard(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if n == 0 || k >= n {
            return Err(bad());
        }
        Ok(Self { k, n })
    }

    /// The whole grid.
    pub fn all() -> Self {
        Self { k: 0, n: 1 }
    }

    /// Whether `point` belongs to this shard.
    pub fn contains(&self, point: &GridPoint) -> bool {
        point.index % self.n == self.k
    }
}

/// Run settings shared by every point.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSettings {
    /// Simulated length of each run, s.
    pub duration_s: f64,
    /// Start of the analysed window, s (the paper: 1, i.e. the last 4 s of 5).
    pub analyze_from_s: f64,
    /// The envelope band: fixed or picked by the kurtogram.
    pub band: BandChoice,
    /// Integration time step, s.
    pub dt_s: f64,
    /// Sensor sample rate, Hz.
    pub sample_rate_hz: f64,
    /// The fault of every point, a spec whose `{}` takes the point's size (the grid's
    /// first axis): `break@planet1#1,size={}` is the paper's sweep. None: no fault of
    /// its own (a sweep of error templates).
    pub fault_template: Option<String>,
    /// Faults every point has besides the template's (a preset's `[[faults]]`).
    pub extra_faults: Vec<Fault>,
    /// Manufacturing errors whose `{}` takes the point's size, added to the gear set's
    /// own (`--error 'pin@planet1,tangential_um={}'`): a sweep over an error's size.
    pub error_templates: Vec<String>,
    /// A set-speed profile every point follows (its grid speed is then the profile's final
    /// speed); None: each point's constant grid speed.
    pub speed_profile: Option<SpeedProfile>,
    /// Add the condition indicators of the analysed window's TSA to every row (order
    /// tracked from the run's carrier speed, see [`crate::signal::diagnose`]).
    pub indicators: bool,
    /// Check each point's convergence in the step: the same run at dt/2 (issue 42's
    /// `--check-convergence`, [`crate::dynamics::convergence`]); a point that did not
    /// converge gets the verdict's warning.
    pub check_convergence: bool,
}

/// A template with its `{}` replaced by `size` (its shortest exact text).
fn fill(template: &str, size: f64) -> String {
    template.replace("{}", &size.to_string())
}

/// The default template: the paper's broken tooth on planet `planet` (0-based), tooth
/// `tooth`.
pub fn breakage_template(planet: usize, tooth: u32) -> String {
    format!("break@planet{}#{tooth},size={{}}", planet + 1)
}

impl SweepSettings {
    /// The paper's settings: 5-s runs, last 4 s analysed, 1700–2500 Hz, 1 µs, 40 kHz.
    pub fn paper() -> Self {
        Self {
            duration_s: 5.0,
            analyze_from_s: 1.0,
            band: BandChoice::Fixed(1700.0, 2500.0),
            dt_s: 1e-6,
            sample_rate_hz: 40_000.0,
            fault_template: Some(breakage_template(0, 1)),
            extra_faults: Vec::new(),
            error_templates: Vec::new(),
            speed_profile: None,
            indicators: false,
            check_convergence: false,
        }
    }

    /// The fault at grid size `size` (the template with `{}` replaced), if there is one.
    pub fn fault(&self, size: f64) -> Result<Option<Fault>, FaultError> {
        self.fault_template
            .as_ref()
            .map(|t| Fault::parse(&fill(t, size)))
            .transpose()
    }

    /// The gear set of grid size `size`: `gs` with the error templates filled in added.
    pub fn gear_set(&self, gs: &GearSet, size: f64) -> Result<GearSet, ErrorSpecError> {
        let mut out = gs.clone();
        let specs: Vec<String> = self.error_templates.iter().map(|t| fill(t, size)).collect();
        crate::gearset::errors::add_specs(&mut out, &specs)?;
        Ok(out)
    }

    /// Checks the templates against `gs` at every size of `grid`, before anything runs:
    /// a fault template, an error template or both, each with `{}`. The error is the
    /// option's name and why.
    pub fn check_templates(&self, gs: &GearSet, grid: &Grid) -> Result<(), (&'static str, String)> {
        if self.fault_template.is_none() && self.error_templates.is_empty() {
            return Err((
                "--fault",
                "a sweep needs a fault template or an error template with `{}`".into(),
            ));
        }
        if let Some(t) = self.fault_template.as_ref().filter(|t| !t.contains("{}")) {
            return Err(("--fault", FaultError {
                spec: t.clone(),
                reason: "a sweep's fault template needs `{}` where each --size goes, e.g. crack@planet1#1,depth={}".into(),
            }.to_string()));
        }
        if let Some(t) = self.error_templates.iter().find(|t| !t.contains("{}")) {
            return Err((
                "--error",
                format!(
                    "`{t}`: an error template needs `{{}}` where each --size goes, e.g. pin@planet1,tangential_um={{}}"
                ),
            ));
        }
        for &p in &grid.breakages {
            let with_errors = self
                .gear_set(gs, p)
                .map_err(|e| ("--error", e.to_string()))?;
            let mut all = self.extra_faults.clone();
            all.extend(self.fault(p).map_err(|e| ("--fault", e.to_string()))?);
            crate::mesh::faults::check_all(&all, &with_errors)
                .map_err(|e| ("--fault", e.to_string()))?;
        }
        Ok(())
    }

    /// The run configuration of `point`.
    pub fn config(&self, point: &GridPoint) -> Result<RunConfig, FaultError> {
        let config = RunConfig {
            speed_profile: None,
            set_speed_rpm: point.speed_rpm,
            dt_s: self.dt_s,
            sample_rate_hz: self.sample_rate_hz,
            faults: self
                .extra_faults
                .iter()
                .copied()
                .chain(self.fault(point.breakage)?)
                .collect(),
        };
        Ok(match &self.speed_profile {
            Some(p) => config.with_profile(p.clone()),
            None => config,
        })
    }
}

/// The indicators of one grid point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    /// Position in the full grid, 0-based.
    pub index: usize,
    /// The grid's size value (the name of the paper's sweep, kept for scripts; equal to
    /// `size`).
    pub breakage: f64,
    /// The set speed, rpm.
    pub speed_rpm: f64,
    /// Mean carrier speed over the analysed window, rpm.
    pub carrier_rpm_mean: f64,
    /// RMS of the analysed signal, m/s².
    pub rms: f64,
    /// Its peak |x|, m/s².
    pub peak: f64,
    /// Peak over RMS.
    pub crest_factor: f64,
    /// Its kurtosis (3 for Gaussian).
    pub kurtosis: f64,
    /// Envelope-spectrum amplitude at f_p (model mesh rate, mean carrier speed).
    pub env_fp: f64,
    /// … at f_p − f_c.
    pub env_fp_minus_fc: f64,
    /// … at f_p + f_c.
    pub env_fp_plus_fc: f64,
    /// The run's validity verdict (see [`crate::dynamics::validity`]).
    pub verdict: Verdict,
    /// The largest per-mesh contact-loss fraction over the analysed window.
    pub contact_loss_max: f64,
    /// The size that replaced the template's `{}`.
    pub size: f64,
    /// The point's fault spec.
    pub fault: String,
    /// The TSA's condition indicators, when the sweep asked for them (NaN where they could
    /// not be computed: fewer than 3 revolutions; the reason is in the warnings).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub indicators: Option<Indicators>,
    /// Each planet's indicators (planets 1..N in order), when the sweep asked for
    /// indicators and the preset's sensor is `transfer-path`: McFadden's separation at
    /// the preset's sensor angle, a Hann window 360°/N wide, as `analyze
    /// --planet-separation` does (NaN where they could not be computed).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub planet_indicators: Vec<Indicators>,
    /// The point's manufacturing errors (specs joined by `; `; empty without; not a CSV
    /// column: the CSV's settings line has the templates, `size` their value).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub errors: String,
    /// Each planet's load share of the mean mesh forces over the analysed window
    /// ([`LoadShare`]), for a gear set with errors or friction (empty: a perfect one; NaN
    /// for an invalid run).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub load_share: Vec<f64>,
    /// K_γ, the largest of `load_share` (None where it is empty).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k_gamma: Option<f64>,
    /// What halving the step changed, when the sweep checked convergence (None: not
    /// checked, or the halved run could not run: a warning says why). Read back from a
    /// CSV without `lines_hz`, which only the JSON has.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub convergence: Option<Convergence>,
}

/// A row and what it could not report (unresolved lines, the verdict's reasons).
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// The point's row.
    pub row: SweepRow,
    /// What it could not report, in words.
    pub warnings: Vec<String>,
}

/// A point that failed, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// The point.
    pub point: GridPoint,
    /// Why it failed.
    pub error: String,
}

/// One simulated run's analysed signal (from `from_s` on), the mean carrier speed there
/// and the run's validity.
pub struct SimulatedSignal {
    /// The analysed signal, m/s².
    pub signal: Vec<f64>,
    /// The carrier speed at each analysed sample, rpm.
    pub carrier_rpm: Vec<f64>,
    /// Mean carrier speed over it, rpm.
    pub carrier_rpm_mean: f64,
    /// The run's validity verdict.
    pub validity: Validity,
    /// The planets' load shares of the mean mesh forces over the window, for a gear set
    /// with manufacturing errors or friction (None: a perfect one, whose shares are 1).
    pub load_share: Option<LoadShare>,
    /// The gear set the run used: the given one, with a noise level given as an SNR
    /// resolved (see [`crate::dynamics::resolve_snr`]); a second run of the same case
    /// (the convergence check's) takes this one.
    pub gear_set: GearSet,
}

/// Simulates one run and keeps the signal from `from_s` on.
pub fn simulate_signal(
    gs: &GearSet,
    config: &RunConfig,
    duration_s: f64,
    from_s: f64,
    mut progress: impl FnMut(u64),
) -> Result<SimulatedSignal, String> {
    config.validate_parameters(gs).map_err(|e| e.to_string())?;
    // A noise level given as an SNR is each run's own (a clean pass of it first).
    let (gs, _) = crate::dynamics::resolve_snr(gs, config, from_s, duration_s)?;
    let gs = &gs;
    let samples = config.samples_over(duration_s);
    let mut sim = Simulation::new(gs, config);
    sim.judge_from(from_s);
    let mut meter = gs.has_realism().then(|| {
        sim.keep_mesh_forces();
        LoadShareMeter::new(gs.planet_count())
    });
    let mut signal = Vec::new();
    let mut carrier_rpm = Vec::new();
    for i in 0..samples {
        let s = sim.next_sample().map_err(|e| e.to_string())?;
        if s.is_after(from_s) {
            signal.push(s.analysed(gs.sensor.model));
            carrier_rpm.push(s.carrier_speed_rpm);
            if let Some(m) = &mut meter {
                m.add(sim.mesh_forces_n());
            }
        }
        if i % 4096 == 4095 {
            progress(4096);
        }
    }
    progress(samples % 4096);
    if signal.is_empty() {
        return Err(format!(
            "the analysed window starts at {from_s} s, after the run's end at {duration_s} s"
        ));
    }
    let carrier_rpm_mean = carrier_rpm.iter().sum::<f64>() / signal.len() as f64;
    Ok(SimulatedSignal {
        signal,
        carrier_rpm,
        carrier_rpm_mean,
        validity: sim.validity(),
        load_share: meter.and_then(|m| m.shares()).map(|(mean, _)| mean),
        gear_set: gs.clone(),
    })
}

/// Simulates and analyses one grid point; `progress` receives sample counts (a
/// convergence check's halved run counts each of its samples twice: it costs two steps
/// for each of the run's).
pub fn run_point(
    gs: &GearSet,
    settings: &SweepSettings,
    point: &GridPoint,
    mut progress: impl FnMut(u64),
) -> Result<PointResult, String> {
    let config = settings.config(point).map_err(|e| e.to_string())?;
    let gs = &settings
        .gear_set(gs, point.breakage)
        .map_err(|e| e.to_string())?;
    let SimulatedSignal {
        signal: x,
        carrier_rpm,
        carrier_rpm_mean,
        mut validity,
        load_share,
        gear_set: run_gear_set,
    } = simulate_signal(
        gs,
        &config,
        settings.duration_s,
        settings.analyze_from_s,
        &mut progress,
    )?;
    let mut warnings = Vec::new();
    let convergence = if settings.check_convergence {
        let mut twice = |k| {
            progress(2 * k);
            Ok(())
        };
        let outcome = convergence::check(
            &run_gear_set,
            &config,
            (settings.duration_s, settings.analyze_from_s),
            &x,
            &mut twice,
        );
        convergence::judge(outcome, &mut validity)
    } else {
        None
    };
    let fs = settings.sample_rate_hz;
    let mut an = Analyzer::default();
    Analyzer::check(&x, fs).map_err(|e| e.to_string())?;
    let stats = Stats::of(&x);
    let choice = settings.band.within(gs.sensor.pass_band_hz(fs));
    let (band, _) = an.band(&x, fs, choice).map_err(|e| e.to_string())?;
    let env = an
        .envelope_spectrum(&x, fs, band, 4, Window::Hann, 0)
        .map_err(|e| e.to_string())?;
    let k = crate::mesh::faults::model_kinematics(gs, &config.faults, carrier_rpm_mean);
    let fp = k.planet_hz;
    // Every cursor that could lie near the three lines (up to 4× the highest of them).
    let marks = cursors(&k, 4.0 * (fp + k.carrier_hz));
    let mut line = |hz: f64, label: &str| {
        let v = line_value(&env, hz, label, &marks);
        if let Some(w) = v.warning(label) {
            warnings.push(format!(
                "point {} (p = {}, {} rpm): {w}",
                point.index, point.breakage, point.speed_rpm
            ));
        }
        v.or_nan()
    };
    let env_fp = line(fp, "f_p");
    let env_fp_minus_fc = line(fp - k.carrier_hz, "f_p-f_c");
    let env_fp_plus_fc = line(fp + k.carrier_hz, "f_p+f_c");
    let separate = gs.sensor.model == SensorModel::TransferPath;
    let (indicators, planet_indicators) = if settings.indicators {
        let (tsa, planets) = tsa_indicators(gs, &x, &carrier_rpm, fs, separate.then_some(&k))
            .unwrap_or_else(|e| {
                warnings.push(format!(
                    "point {} (p = {}, {} rpm): indicators not computed: {e}",
                    point.index, point.breakage, point.speed_rpm
                ));
                let nan = Indicators::from_values([f64::NAN; 11]);
                (
                    nan,
                    if separate {
                        vec![nan; gs.planet_count()]
                    } else {
                        Vec::new()
                    },
                )
            });
        (Some(tsa), planets)
    } else {
        (None, Vec::new())
    };
    let mut row = SweepRow {
        index: point.index,
        breakage: point.breakage,
        speed_rpm: point.speed_rpm,
        carrier_rpm_mean,
        rms: stats.rms,
        peak: stats.peak,
        crest_factor: stats.crest_factor,
        kurtosis: stats.kurtosis,
        env_fp,
        env_fp_minus_fc,
        env_fp_plus_fc,
        verdict: validity.verdict,
        contact_loss_max: validity.contact_loss_max,
        size: point.breakage,
        fault: config
            .faults
            .iter()
            .map(Fault::spec)
            .collect::<Vec<_>>()
            .join("; "),
        indicators,
        planet_indicators,
        errors: if gs.errors.is_empty() {
            String::new()
        } else {
            crate::gearset::errors::describe(&gs.errors)
        },
        load_share: Vec::new(),
        k_gamma: None,
        convergence,
    };
    // An invalid run's forces are not a load share (record and simulate say the same).
    if let Some(l) = load_share {
        let ok = validity.verdict != Verdict::Invalid;
        let nan_if_invalid = |x: f64| if ok { x } else { f64::NAN };
        row.load_share = l.load_share.iter().map(|&x| nan_if_invalid(x)).collect();
        row.k_gamma = Some(nan_if_invalid(l.k_gamma));
    }
    warnings.extend(validity.reasons.iter().map(|r| {
        format!(
            "point {} (p = {}, {} rpm) is {}: {r}",
            point.index,
            point.breakage,
            point.speed_rpm,
            validity.verdict.name()
        )
    }));
    Ok(PointResult { row, warnings })
}

/// The condition indicators of the TSA of `x` (sampled at `fs_hz`, carrier speed `rpm`
/// per sample), order tracked at z_r ⌈7.5⌉ samples per revolution; with `separate` (the
/// kinematics giving the model's mesh order), each planet's too.
fn tsa_indicators(
    gs: &GearSet,
    x: &[f64],
    rpm: &[f64],
    fs_hz: f64,
    separate: Option<&Kinematics>,
) -> Result<(Indicators, Vec<Indicators>), crate::signal::SignalError> {
    let angle = CarrierAngle::from_speed_rpm(rpm, fs_hz)?;
    let spr = default_samples_per_rev(gs.teeth.ring, 3);
    let opts = DiagnosticsOptions {
        orders: false,
        separation: separate.map(|k| SeparationOptions::of_gear_set(gs, k.mesh_hz / k.carrier_hz)),
        ..DiagnosticsOptions::all(spr, gs.teeth.ring, Vec::new())
    };
    let d = diagnose(
        &mut Analyzer::default(),
        &OrderResampler::default(),
        x,
        &angle,
        &opts,
    )?;
    let planets = d
        .planets
        .iter()
        .map(|p| p.indicators.expect("indicators were asked for"))
        .collect();
    Ok((
        d.tsa_indicators.expect("indicators were asked for"),
        planets,
    ))
}

/// What a sweep produced: rows in grid order, the failed points, and the warnings
/// (unresolved lines, verdict reasons) to show the user.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutcome {
    /// The rows, in grid order.
    pub rows: Vec<SweepRow>,
    /// The points that failed.
    pub failures: Vec<Failure>,
    /// The warnings to show (unresolved lines, verdict reasons).
    pub warnings: Vec<String>,
}

/// Runs every point of `grid` in `shard` on `jobs` threads; `progress` receives sample
/// counts as they are simulated (from several threads).
pub fn run_sweep(
    gs: &GearSet,
    grid: &Grid,
    settings: &SweepSettings,
    shard: Shard,
    jobs: usize,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SweepOutcome, rayon::ThreadPoolBuildError> {
    use rayon::prelude::*;
    let points: Vec<GridPoint> = grid
        .points()
        .into_iter()
        .filter(|p| shard.contains(p))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .thread_name(|i| format!("gearscope-sweep-{i}"))
        .build()?;
    let results: Vec<(GridPoint, Result<PointResult, String>)> = pool.install(|| {
        points
            .par_iter()
            .map(|p| (*p, run_point(gs, settings, p, progress)))
            .collect()
    });
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    let mut warnings = Vec::new();
    for (point, r) in results {
        match r {
            Ok(p) => {
                rows.push(p.row);
                warnings.extend(p.warnings);
            }
            Err(error) => failures.push(Failure { point, error }),
        }
    }
    Ok(SweepOutcome {
        rows,
        failures,
        warnings,
    })
}
