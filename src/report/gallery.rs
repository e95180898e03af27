//! `gearscope gallery`: one figure per tooth fault for teaching (issue 10). The stage is
//! `energy-demo` (energy-method stiffness) at 237 rpm; each case shows the affected mesh
//! stiffness over one planet revolution (rigid kinematics), the sensor waveform and the
//! envelope spectrum with the fault's cursors, and `gallery.md` lists RMS, kurtosis and
//! the strongest envelope line of every case.

use std::path::{Path, PathBuf};

use super::plot::{Panel, Series, decimate, draw};
use crate::dynamics::{RunConfig, Verdict};
use crate::gearset::GearSet;
use crate::mesh::faults::model_kinematics;
use crate::mesh::{Fault, Gear, MeshKind, MeshModel};
use crate::signal::{Analyzer, BandChoice, Stats, Window, cursors, find_peaks};
use crate::sweep::simulate_signal;

/// The gallery's speed, rpm (the paper's middle speed).
pub const GALLERY_RPM: f64 = 237.0;
/// Its preset.
pub const GALLERY_PRESET: &str = "energy-demo";
/// Highest envelope frequency shown and searched, Hz.
const ENVELOPE_MAX_HZ: f64 = 150.0;

/// The realistic cases' preset: the same stage with manufacturing errors, friction and a
/// measurement chain.
pub const REALISTIC_PRESET: &str = "rig-realistic";
/// Highest frequency of the spectra figure, Hz (f_m and its first two harmonics with
/// their sidebands at 237 rpm: f_m = 387 Hz).
const SPECTRA_MAX_HZ: f64 = 1300.0;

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
    /// The run's validity verdict.
    pub verdict: Verdict,
    /// Why the verdict is not `valid`.
    pub reasons: Vec<String>,
    /// The stiffness model's warnings (Sainsot's fit extrapolated).
    pub model_warnings: Vec<String>,
    /// The analysed signal's amplitude spectrum up to `SPECTRA_MAX_HZ`: (Hz, m/s²).
    pub spectrum: Vec<(f64, f64)>,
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

/// The meshes a fault list changes, for the stiffness panel: a planet fault's meshes of
/// that planet, a central-gear fault's meshes of planets 1 and 2 (planet 1's sun mesh
/// when nothing is faulted).
fn affected(m: &MeshModel, n: usize) -> Vec<(MeshKind, usize)> {
    let mut out: Vec<(MeshKind, usize)> = Vec::new();
    for f in &m.faults {
        let meshes: Vec<(MeshKind, usize)> = match f.at.gear {
            Gear::Planet(p) => [MeshKind::Sun, MeshKind::Ring]
                .into_iter()
                .filter(|&k| m.is_faulted(k, p))
                .map(|k| (k, p))
                .collect(),
            Gear::Sun => (0..n.min(2)).map(|p| (MeshKind::Sun, p)).collect(),
            Gear::Ring => (0..n.min(2)).map(|p| (MeshKind::Ring, p)).collect(),
        };
        for x in meshes {
            if !out.contains(&x) {
                out.push(x);
            }
        }
    }
    if out.is_empty() {
        out.push((MeshKind::Sun, 0));
    }
    out.truncate(4);
    out
}

/// Runs one case and writes its figure into `dir`.
pub fn run_case(
    dir: &Path,
    case: (&str, &str, &str, Option<&str>),
    quick: bool,
    progress: impl FnMut(u64),
) -> Result<GalleryLine, String> {
    let (file, title, preset, spec) = case;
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
    let fs = config.sample_rate_hz;
    let x = &run.signal;
    let stats = Stats::of(x);
    let mut an = Analyzer::default();
    let (band, _) = an
        .band(x, fs, BandChoice::Auto.within(gs.sensor.pass_band_hz(fs)))
        .map_err(|e| e.to_string())?;
    let env = an
        .envelope_spectrum(x, fs, band, 4, Window::Hann, 0)
        .map_err(|e| e.to_string())?;
    let sp = an.spectrum(x, fs, Window::Hann, 0);
    let spectrum: Vec<(f64, f64)> = (1..sp.amplitude.len())
        .map(|i| (sp.frequency_hz(i), sp.amplitude[i]))
        .take_while(|p| p.0 <= SPECTRA_MAX_HZ)
        .collect();
    let k = model_kinematics(&gs, &faults, run.carrier_rpm_mean);
    let marks = cursors(&k, ENVELOPE_MAX_HZ);
    let line = find_peaks(&env, 0.5, ENVELOPE_MAX_HZ, 1, &marks)
        .first()
        .map(|p| (p.hz, p.amplitude, p.label.clone()));
    // Panel 1: the affected meshes over one planet revolution (z_p mesh periods) from
    // 3 periods before planet 1's tooth 1 / the central gear's tooth 1 meets planet 1.
    let zp = f64::from(gs.teeth.planet);
    let fm = k.mesh_hz;
    let mut stiffness = Vec::new();
    for (kind, p) in affected(&mesh, gs.planet_count()) {
        let pts = (0..=3500)
            .map(|i| {
                let gamma = -3.0 + zp * f64::from(i) / 3500.0;
                let t_ms = gamma / fm * 1e3;
                let phi = -gamma * std::f64::consts::TAU / zp;
                (t_ms, mesh.mesh(kind, p, phi).stiffness_n_per_m * 1e-8)
            })
            .collect();
        let name = match kind {
            MeshKind::Sun => "sun",
            MeshKind::Ring => "ring",
        };
        stiffness.push(Series {
            label: format!("{name}-planet {}", p + 1),
            points: pts,
        });
    }
    let show_s = 0.3_f64.min(x.len() as f64 / fs);
    let wave: Vec<(f64, f64)> = x
        .iter()
        .take((show_s * fs) as usize)
        .enumerate()
        .map(|(i, &v)| (from + i as f64 / fs, v))
        .collect();
    let env_pts: Vec<(f64, f64)> = (1..env.amplitude.len())
        .map(|i| (env.frequency_hz(i), env.amplitude[i]))
        .take_while(|p| p.0 <= ENVELOPE_MAX_HZ)
        .collect();
    let fault_marks: Vec<(f64, String)> = marks
        .iter()
        .filter(|c| {
            let l = c.label.as_str();
            // The fault's line, its 2nd and 3rd harmonics and its first f_c sidebands.
            let gear_line = |n: &str| {
                [
                    n.to_string(),
                    format!("2{n}"),
                    format!("3{n}"),
                    format!("{n}+f_c"),
                    format!("{n}-f_c"),
                ]
                .iter()
                .any(|x| x == l)
            };
            (faults.iter().any(|f| matches!(f.at.gear, Gear::Planet(_))) && gear_line("f_p"))
                || gear_line("f_sf")
                || gear_line("f_rf")
                || (faults.is_empty() && gear_line("f_p"))
        })
        .map(|c| (c.hz, c.label.clone()))
        .collect();
    let path = dir.join(format!("{file}.png"));
    draw(
        &path,
        1100,
        300,
        &[
            Panel {
                title: format!("{title}: mesh stiffness over one planet revolution"),
                x_label: "time (ms, rigid kinematics at 237 rpm)".into(),
                y_label: "k (10^8 N/m)".into(),
                series: stiffness,
                markers: Vec::new(),
                x_range: None,
            },
            Panel {
                title: format!(
                    "ring sensor, {show_s} s from {from} s (RMS {:.3} m/s^2, kurtosis {:.2}){}",
                    stats.rms,
                    stats.kurtosis,
                    match run.validity.verdict {
                        Verdict::Valid => String::new(),
                        v => format!(", verdict {}", v.name()),
                    }
                ),
                x_label: "time (s)".into(),
                y_label: "acceleration (m/s^2)".into(),
                series: vec![Series {
                    label: String::new(),
                    points: decimate(&wave, 1500),
                }],
                markers: Vec::new(),
                x_range: None,
            },
            Panel {
                title: format!(
                    "envelope spectrum, band {:.0}-{:.0} Hz (kurtogram)",
                    band[0], band[1]
                ),
                x_label: "frequency (Hz)".into(),
                y_label: "amplitude (m/s^2)".into(),
                series: vec![Series {
                    label: String::new(),
                    points: env_pts,
                }],
                markers: fault_marks,
                x_range: Some((0.0, ENVELOPE_MAX_HZ)),
            },
        ],
    )?;
    Ok(GalleryLine {
        file: path,
        title: title.to_string(),
        faults: crate::mesh::faults::describe(&faults),
        rms: stats.rms,
        kurtosis: stats.kurtosis,
        envelope_line: line,
        verdict: run.validity.verdict,
        reasons: run.validity.reasons.clone(),
        model_warnings: mesh.warnings.clone(),
        spectrum,
    })
}

/// The figure of the realistic cases: the spectra of the healthy and the broken stage
/// (p = 1 on planet 1) of `GALLERY_PRESET`, a perfect stage, beside those of
/// `REALISTIC_PRESET`, the same stage with errors, friction and a measurement chain, in
/// dB re 1 m/s², as `realistic_spectra.png` in `dir`. None where `lines` lacks a case.
pub fn spectra_figure(dir: &Path, lines: &[GalleryLine]) -> Result<Option<PathBuf>, String> {
    let find = |stem: &str| {
        lines
            .iter()
            .find(|l| l.file.file_stem().is_some_and(|f| f == stem))
    };
    let db = |l: &GalleryLine| -> Vec<(f64, f64)> {
        l.spectrum
            .iter()
            .map(|&(f, a)| (f, 20.0 * a.max(1e-9).log10()))
            .collect()
    };
    let mut panels = Vec::new();
    for (preset, healthy, broken, what) in [
        (GALLERY_PRESET, "healthy", "break100", "a perfect stage"),
        (
            REALISTIC_PRESET,
            "realistic_healthy",
            "realistic_break100",
            "ISO 6 errors, friction 0.06, accelerometer, noise, ADC",
        ),
    ] {
        let (Some(h), Some(b)) = (find(healthy), find(broken)) else {
            return Ok(None);
        };
        panels.push(Panel {
            title: format!("{preset} ({what}) at {GALLERY_RPM} rpm: ring sensor spectrum"),
            x_label: "frequency (Hz)".into(),
            y_label: "amplitude (dB re 1 m/s^2)".into(),
            series: [(b, "broken tooth p = 1"), (h, "healthy")]
                .map(|(l, name)| Series {
                    // A run the verdict does not call valid says so in its label.
                    label: match l.verdict {
                        Verdict::Valid => name.to_string(),
                        v => format!("{name} (verdict {})", v.name()),
                    },
                    points: decimate(&db(l), 1500),
                })
                .into(),
            markers: Vec::new(),
            x_range: Some((0.0, SPECTRA_MAX_HZ)),
        });
    }
    let path = dir.join("realistic_spectra.png");
    draw(&path, 1100, 320, &panels)?;
    Ok(Some(path))
}

/// The Markdown table of `lines`.
pub fn markdown(lines: &[GalleryLine], quick: bool) -> String {
    let (d, from) = durations(quick);
    let mut md = format!(
        "# Fault gallery\n\nPreset `{GALLERY_PRESET}` (energy-method stiffness; the last two cases `{REALISTIC_PRESET}`, the same stage with manufacturing errors, friction and a measurement chain, their spectra beside energy-demo's in [realistic_spectra.png](realistic_spectra.png)), {GALLERY_RPM} rpm, {d} s runs analysed from {from} s, envelope band from the fast kurtogram. Regenerate with `gearscope gallery --out DIR{}`.\n\n| case | faults | RMS (m/s²) | kurtosis | strongest envelope line | verdict |\n|---|---|---|---|---|---|\n",
        if quick { " --quick" } else { "" }
    );
    for l in lines {
        let env = match &l.envelope_line {
            Some((hz, a, label)) => format!(
                "{hz:.2} Hz, {a:.4} m/s² ({})",
                label.as_deref().unwrap_or("unlabelled")
            ),
            None => "none".into(),
        };
        md.push_str(&format!(
            "| [{}]({}) | {} | {:.4} | {:.3} | {env} | {} |\n",
            l.title,
            l.file
                .file_name()
                .map(|f| f.to_string_lossy())
                .unwrap_or_default(),
            l.faults.replace('|', "/"),
            l.rms,
            l.kurtosis,
            l.verdict.name()
        ));
    }
    let mut notes: Vec<String> = Vec::new();
    for l in lines {
        for r in &l.reasons {
            notes.push(format!("{} is {}: {r}", l.title, l.verdict.name()));
        }
    }
    for w in lines.iter().flat_map(|l| &l.model_warnings) {
        let w = format!("model: {w}");
        if !notes.contains(&w) {
            notes.push(w);
        }
    }
    if !notes.is_empty() {
        md.push_str(
            "
Read with care:

",
        );
        for n in notes {
            md.push_str(&format!(
                "- {n}
"
            ));
        }
    }
    md
}
