//! `gearscope gallery`: one figure per tooth fault for teaching (issue 10). The stage is
//! `energy-demo` (energy-method stiffness) at 237 rpm; each case shows the affected mesh
//! stiffness over one planet revolution (rigid kinematics), the sensor waveform and the
//! envelope spectrum with the fault's cursors, and `gallery.md` lists RMS, kurtosis and
//! the strongest envelope line of every case.

mod case;
mod spectra;
mod table;

use std::path::PathBuf;

use crate::dynamics::{RunConfig, Verdict};
use crate::gearset::GearSet;
use crate::mesh::{Fault, MeshModel};
use crate::signal::LineValue;
use crate::sweep::simulate_signal;

pub use case::analyse_case;
pub use spectra::spectra_figure;
pub use table::markdown;

/// The gallery's speed, rpm (the paper's middle speed).
pub const GALLERY_RPM: f64 = 237.0;
/// Its preset.
pub const GALLERY_PRESET: &str = "energy-demo";
/// Highest envelope frequency shown and searched, Hz.
pub(crate) const ENVELOPE_MAX_HZ: f64 = 150.0;

/// The realistic cases' preset: the same stage with manufacturing errors, friction and a
/// measurement chain.
pub const REALISTIC_PRESET: &str = "rig-realistic";
/// Highest frequency of the spectra figure, Hz (f_m and its first two harmonics with
/// their sidebands at 237 rpm: f_m = 387 Hz).
pub(crate) const SPECTRA_MAX_HZ: f64 = 1300.0;

/// One case: output file stem, title, preset and fault spec (None: healthy).
pub const CASES: [(&str, &str, &str, Option<&str>); 12] = [
    ("healthy", "Healthy", GALLERY_PRESET, None),
    (
        "crack25",
        "Root crack 25 % of q_ref, planet 1 tooth 1",
        GALLERY_PRESET,
        Some("crack@planet1#1,depth=0.25"),
    ),
    (
        "crack50",
        "Root crack 50 % of q_ref, planet 1 tooth 1",
        GALLERY_PRESET,
        Some("crack@planet1#1,depth=0.5"),
    ),
    (
        "crack75",
        "Root crack 75 % of q_ref, planet 1 tooth 1",
        GALLERY_PRESET,
        Some("crack@planet1#1,depth=0.75"),
    ),
    (
        "spall",
        "Spall on the sun flank (30-60 % of the profile, half the face), planet 1 tooth 1",
        GALLERY_PRESET,
        Some("spall@planet1#1,start=0.3,length=0.3,width=0.5"),
    ),
    (
        "break50",
        "Broken tooth p = 0.5, planet 1 tooth 1",
        GALLERY_PRESET,
        Some("break@planet1#1,size=0.5"),
    ),
    (
        "break100",
        "Broken tooth p = 1, planet 1 tooth 1",
        GALLERY_PRESET,
        Some("break@planet1#1,size=1"),
    ),
    (
        "sun_break100",
        "Broken tooth p = 1, sun tooth 1",
        GALLERY_PRESET,
        Some("break@sun#1,size=1"),
    ),
    (
        "ring_break100",
        "Broken tooth p = 1, ring tooth 1",
        GALLERY_PRESET,
        Some("break@ring#1,size=1"),
    ),
    (
        "planet_break_and_crack",
        "Broken tooth p = 0.5 on planet 1 and a 50 % crack on planet 2",
        GALLERY_PRESET,
        Some("break@planet1#1,size=0.5;crack@planet2#1,depth=0.5"),
    ),
    (
        "realistic_healthy",
        "rig-realistic: healthy",
        REALISTIC_PRESET,
        None,
    ),
    (
        "realistic_break100",
        "rig-realistic: broken tooth p = 1, planet 1 tooth 1",
        REALISTIC_PRESET,
        Some("break@planet1#1,size=1"),
    ),
];

/// What one case measured.
#[derive(Debug, Clone, PartialEq)]
pub struct GalleryLine {
    /// The case's figure.
    pub file: PathBuf,
    /// Its title.
    pub title: String,
    /// Its faults, as specs.
    pub faults: String,
    /// RMS of the analysed signal, m/s².
    pub rms: f64,
    /// Its kurtosis (3 for Gaussian).
    pub kurtosis: f64,
    /// The strongest envelope line below `ENVELOPE_MAX_HZ`: Hz, amplitude, label.
    pub envelope_line: Option<(f64, f64, Option<String>)>,
    /// The envelope's band, Hz: the fast kurtogram's pick of the residual against the
    /// healthy twin (the fault's own impulses) when there is one, else of the signal.
    pub band_hz: [f64; 2],
    /// Whether the band was picked on the residual against the healthy twin.
    pub band_of_residual: bool,
    /// The fault's own line in the envelope (its gear's characteristic frequency), and
    /// the healthy twin's at it in the same band.
    pub fault_line: Option<FaultLine>,
    /// RMS of the residual (the signal minus the healthy twin's) over the signal's, %.
    pub residual_share_pct: Option<f64>,
    /// The run's validity verdict.
    pub verdict: Verdict,
    /// Why the verdict is not `valid`.
    pub reasons: Vec<String>,
    /// The stiffness model's warnings (Sainsot's fit extrapolated).
    pub model_warnings: Vec<String>,
    /// The analysed signal's amplitude spectrum up to `SPECTRA_MAX_HZ`: (Hz, m/s²).
    pub spectrum: Vec<(f64, f64)>,
}

/// A fault's characteristic line in the envelope spectrum, beside the healthy twin's.
#[derive(Debug, Clone, PartialEq)]
pub struct FaultLine {
    /// `f_p` (a planet fault), `f_sf` (sun) or `f_rf` (ring).
    pub label: String,
    /// Its frequency at the run's mean speed, Hz.
    pub hz: f64,
    /// The envelope's value of the line (`signal::line_value`: unresolved where another
    /// cursor lies closer than the analysis resolves), m/s².
    pub amplitude: LineValue,
    /// The healthy twin's there, in the same band (the same window: resolved alike).
    pub healthy_amplitude: LineValue,
}

impl FaultLine {
    /// How many times the healthy twin's line the fault's is (None: unresolved).
    pub fn ratio(&self) -> Option<f64> {
        match (&self.amplitude, &self.healthy_amplitude) {
            (LineValue::Resolved { amplitude: a }, LineValue::Resolved { amplitude: b }) => {
                Some(a / b)
            }
            _ => None,
        }
    }
}

/// A fault line at least this many times the healthy twin's is called visible in the
/// envelope spectrum (6 dB: a line a reader sees stand out of the twin's).
pub const VISIBLE_RATIO: f64 = 2.0;

/// A case simulated, before its analysis (which needs the healthy twin's run).
pub struct CaseRun {
    gs: GearSet,
    faults: Vec<Fault>,
    mesh: MeshModel,
    run: crate::sweep::SimulatedSignal,
    /// Where the analysed signal starts, s.
    from_s: f64,
}

/// The index in [`CASES`] of the healthy case of `preset`.
pub fn healthy_case(preset: &str) -> Option<usize> {
    CASES.iter().position(|c| c.2 == preset && c.3.is_none())
}

/// Run lengths: (duration, analysed from), s.
pub fn durations(quick: bool) -> (f64, f64) {
    if quick { (1.2, 0.4) } else { (5.0, 1.0) }
}

fn faults_of(spec: Option<&str>) -> Result<Vec<Fault>, String> {
    spec.map_or(Ok(Vec::new()), |s| {
        s.split(';')
            .map(|f| Fault::parse(f).map_err(|e| e.to_string()))
            .collect()
    })
}

/// Simulates one case.
pub fn simulate_case(
    case: (&str, &str, &str, Option<&str>),
    quick: bool,
    progress: impl FnMut(u64),
) -> Result<CaseRun, String> {
    let (_, _, preset, spec) = case;
    let gs = GearSet::load(preset).map_err(|e| e.to_string())?;
    let faults = faults_of(spec)?;
    let mesh = MeshModel::new(&gs, &faults).map_err(|e| e.to_string())?;
    let config = RunConfig {
        speed_profile: None,
        faults: faults.clone(),
        ..RunConfig::paper(GALLERY_RPM)
    };
    let (duration, from) = durations(quick);
    let run = simulate_signal(&gs, &config, duration, from, progress)?;
    Ok(CaseRun {
        gs,
        faults,
        mesh,
        run,
        from_s: from,
    })
}
