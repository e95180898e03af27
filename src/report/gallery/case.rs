//! One gallery case's analysis and figure: the envelope band from the kurtogram of the
//! residual against the healthy twin, the fault's own line beside the twin's, the
//! stiffness, waveform and envelope panels.

use std::path::Path;

use super::{CaseRun, ENVELOPE_MAX_HZ, FaultLine, GALLERY_RPM, GalleryLine, SPECTRA_MAX_HZ};
use crate::dynamics::{RunConfig, Verdict};
use crate::mesh::faults::model_kinematics;
use crate::mesh::{Fault, Gear, MeshKind, MeshModel};
use crate::report::plot::{Panel, Series, decimate, draw};
use crate::signal::{Analyzer, BandChoice, Stats, Window, cursors, find_peaks, line_value};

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

/// The label of the characteristic frequency of the gear the first fault is on.
fn fault_label(faults: &[Fault]) -> Option<&'static str> {
    faults.first().map(|f| match f.at.gear {
        Gear::Planet(_) => "f_p",
        Gear::Sun => "f_sf",
        Gear::Ring => "f_rf",
    })
}

/// Analyses case `case` (simulated as `r`) against `healthy`, its preset's healthy run
/// (None for a healthy case), and writes its figure into `dir`.
pub fn analyse_case(
    dir: &Path,
    case: (&str, &str, &str, Option<&str>),
    r: &CaseRun,
    healthy: Option<&CaseRun>,
) -> Result<GalleryLine, String> {
    let (file, title, _, _) = case;
    let (gs, faults, mesh, run) = (&r.gs, &r.faults, &r.mesh, &r.run);
    let from = r.from_s;
    let fs = RunConfig::paper(GALLERY_RPM).sample_rate_hz;
    let x = &run.signal;
    let stats = Stats::of(x);
    let twin = healthy
        .filter(|_| !faults.is_empty())
        .map(|h| &h.run.signal)
        .filter(|h| h.len() == x.len());
    let residual: Option<Vec<f64>> = twin.map(|h| x.iter().zip(h).map(|(a, b)| a - b).collect());
    let mut an = Analyzer::default();
    let k = model_kinematics(gs, faults, run.carrier_rpm_mean);
    // Bands above the mesh frequency: below it lie the shafts' and the planets' passing
    // modulation and the start-up's slow speed swing (the kurtogram of a healthy run
    // picked 1-312 Hz there), not the resonances a fault's impulses ring.
    let choice = BandChoice::Auto
        .within(gs.sensor.pass_band_hz(fs))
        .above(k.mesh_hz);
    let (band, _) = an
        .band(residual.as_deref().unwrap_or(x), fs, choice)
        .map_err(|e| e.to_string())?;
    let mut envelope = |x: &[f64]| {
        an.envelope_spectrum(x, fs, band, 4, Window::Hann, 0)
            .map_err(|e| e.to_string())
    };
    let env = envelope(x)?;
    let twin_env = twin.map(|h| envelope(h)).transpose()?;
    let sp = an.spectrum(x, fs, Window::Hann, 0);
    let spectrum: Vec<(f64, f64)> = (1..sp.amplitude.len())
        .map(|i| (sp.frequency_hz(i), sp.amplitude[i]))
        .take_while(|p| p.0 <= SPECTRA_MAX_HZ)
        .collect();
    let marks = cursors(&k, ENVELOPE_MAX_HZ);
    let line = find_peaks(&env, 0.5, ENVELOPE_MAX_HZ, 1, &marks)
        .first()
        .map(|p| (p.hz, p.amplitude, p.label.clone()));
    let fault_line = match (fault_label(faults), &twin_env) {
        (Some(label), Some(t)) => marks.iter().find(|c| c.label == label).map(|c| FaultLine {
            label: label.to_string(),
            hz: c.hz,
            amplitude: line_value(&env, c.hz, label, &marks),
            healthy_amplitude: line_value(t, c.hz, label, &marks),
        }),
        _ => None,
    };
    let residual_share_pct = residual
        .as_ref()
        .map(|d| 100.0 * Stats::of(d).rms / stats.rms);
    // Panel 1: the affected meshes over one planet revolution (z_p mesh periods) from
    // 3 periods before planet 1's tooth 1 / the central gear's tooth 1 meets planet 1.
    let zp = f64::from(gs.teeth.planet);
    let fm = k.mesh_hz;
    let mut stiffness = Vec::new();
    for (kind, p) in affected(mesh, gs.planet_count()) {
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
            grey: false,
        });
    }
    let show_s = 0.3_f64.min(x.len() as f64 / fs);
    let wave: Vec<(f64, f64)> = x
        .iter()
        .take((show_s * fs) as usize)
        .enumerate()
        .map(|(i, &v)| (from + i as f64 / fs, v))
        .collect();
    let env_pts = |env: &crate::signal::Spectrum| -> Vec<(f64, f64)> {
        (1..env.amplitude.len())
            .map(|i| (env.frequency_hz(i), env.amplitude[i]))
            .take_while(|p| p.0 <= ENVELOPE_MAX_HZ)
            .collect()
    };
    // The twin first: drawn under the faulty run.
    let mut env_series: Vec<Series> = twin_env
        .as_ref()
        .map(|t| Series {
            label: "healthy twin".into(),
            points: env_pts(t),
            grey: true,
        })
        .into_iter()
        .collect();
    env_series.push(Series {
        label: if twin_env.is_some() {
            "faulty".into()
        } else {
            String::new()
        },
        points: env_pts(&env),
        grey: false,
    });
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
                    grey: false,
                }],
                markers: Vec::new(),
                x_range: None,
            },
            Panel {
                title: format!(
                    "envelope spectrum, band {:.0}-{:.0} Hz (kurtogram of the {})",
                    band[0],
                    band[1],
                    if residual.is_some() {
                        "residual against the healthy twin"
                    } else {
                        "signal"
                    }
                ),
                x_label: "frequency (Hz)".into(),
                y_label: "amplitude (m/s^2)".into(),
                series: env_series,
                markers: fault_marks,
                x_range: Some((0.0, ENVELOPE_MAX_HZ)),
            },
        ],
    )?;
    Ok(GalleryLine {
        file: path,
        title: title.to_string(),
        faults: crate::mesh::faults::describe(faults),
        rms: stats.rms,
        kurtosis: stats.kurtosis,
        envelope_line: line,
        band_hz: band,
        band_of_residual: residual.is_some(),
        fault_line,
        residual_share_pct,
        verdict: run.validity.verdict,
        reasons: run.validity.reasons.clone(),
        model_warnings: mesh.warnings.clone(),
        spectrum,
    })
}
