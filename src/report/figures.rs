//! The paper's figures, redrawn from our runs.

use std::path::{Path, PathBuf};

use super::plot::{Panel, Series, decimate, draw};
use super::{DetailRun, Results};
use crate::gearset::GearSet;
use crate::mesh::{Fault, MeshKind, MeshModel};
use crate::signal::{Analysis, Spectrum};

const FS_HZ: f64 = 40_000.0;
const STIFFNESS_RPM: f64 = 77.0;

/// Mesh stiffness at constant speed (rigid kinematics), 1e8 N/m, over `t` (s).
fn stiffness_series(
    gs: &GearSet,
    p: f64,
    kind: MeshKind,
    planet: usize,
    t: (f64, f64),
    rate_hz: f64,
) -> Vec<(f64, f64)> {
    let m = MeshModel::new(gs, &[Fault::planet_break(0, 1, p)]).expect("planet 1 tooth 1 exists");
    let n = ((t.1 - t.0) * rate_hz) as usize;
    (0..=n)
        .map(|i| {
            let ti = t.0 + i as f64 / rate_hz;
            let k = m
                .mesh(kind, planet, gs.rigid_planet_spin_rad(STIFFNESS_RPM, ti))
                .stiffness_n_per_m;
            (ti, k / 1e8)
        })
        .collect()
}

/// Time (s) at which the planet's contact position reaches `gamma` pitches at 77 rpm.
fn time_of_gamma(gs: &GearSet, gamma: f64) -> f64 {
    let per_s = -gs.rigid_planet_spin_rad(STIFFNESS_RPM, 1.0) * f64::from(gs.teeth.planet)
        / std::f64::consts::TAU;
    gamma / per_s
}

fn panel(title: String, x: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel {
        title,
        x_label: x.into(),
        y_label: y.into(),
        series,
        markers: Vec::new(),
        x_range: None,
    }
}

fn one(label: &str, points: Vec<(f64, f64)>) -> Vec<Series> {
    vec![Series {
        label: label.into(),
        points,
        grey: false,
    }]
}

fn fig3(dir: &Path, gs: &GearSet) -> Result<PathBuf, String> {
    let path = dir.join("fig3_mesh_stiffness.png");
    let t = (0.0, 0.6);
    let panels = [
        (MeshKind::Sun, 0, "sun-planet 1 (broken tooth, p = 1)"),
        (MeshKind::Ring, 0, "ring-planet 1 (broken tooth, p = 1)"),
        (MeshKind::Sun, 1, "sun-planet 2 (healthy)"),
        (MeshKind::Ring, 1, "ring-planet 2 (healthy)"),
    ]
    .map(|(kind, planet, title)| {
        panel(
            format!("Fig. 3: {title}, carrier at {STIFFNESS_RPM} rpm"),
            "time (s)",
            "k (1e8 N/m)",
            one("", stiffness_series(gs, 1.0, kind, planet, t, FS_HZ)),
        )
    });
    draw(&path, 1200, 260, &panels)?;
    Ok(path)
}

/// Stiffness jumps (|Δk| > 0.5e8 N/m between samples), labelled A, B, C, …
fn transitions(points: &[(f64, f64)]) -> Vec<(f64, String)> {
    let mut out = Vec::new();
    for w in points.windows(2) {
        if (w[1].1 - w[0].1).abs() > 0.5 && out.len() < 26 {
            out.push((w[1].0, char::from(b'A' + out.len() as u8).to_string()));
        }
    }
    out
}

fn fig4_5(dir: &Path, gs: &GearSet) -> Result<PathBuf, String> {
    let path = dir.join("fig4_5_stiffness_breakage.png");
    // Around the broken tooth's second passage through the sun mesh (γ = 35).
    let t = (time_of_gamma(gs, 34.6), time_of_gamma(gs, 36.6));
    let panels: Vec<Panel> = [0.0, 0.2, 0.5, 1.0]
        .iter()
        .map(|&p| {
            let pts = stiffness_series(gs, p, MeshKind::Sun, 0, t, 400_000.0);
            let mut pl = panel(
                format!("Figs. 4-5: sun-planet 1, breakage p = {p}: n_mesh transitions marked"),
                "time (s)",
                "k (1e8 N/m)",
                one("", pts.clone()),
            );
            pl.markers = transitions(&pts);
            pl
        })
        .collect();
    draw(&path, 1200, 240, &panels)?;
    Ok(path)
}

fn fig6(dir: &Path, r: &Results) -> Result<Vec<PathBuf>, String> {
    let rows = &r.sweep.rows;
    let g = &r.study.grid;
    // One chart: a line per `lines` value, RMS along `along`; `at(line, x)` is the grid point.
    let chart = |name: &str,
                 title: &str,
                 x_label: &str,
                 lines: &[f64],
                 along: &[f64],
                 label: &dyn Fn(f64) -> String,
                 at: &dyn Fn(f64, f64) -> (f64, f64)| {
        let path = dir.join(name);
        let series = lines
            .iter()
            .map(|&l| Series {
                label: label(l),
                points: along
                    .iter()
                    .filter_map(|&x| {
                        let (p, s) = at(l, x);
                        super::row(rows, p, s).map(|row| (x, row.rms))
                    })
                    .collect(),
                grey: false,
            })
            .collect();
        draw(
            &path,
            1000,
            600,
            &[panel(title.into(), x_label, "RMS (m/s^2)", series)],
        )
        .map(|()| path)
    };
    Ok(vec![
        chart(
            "fig6a_rms_vs_breakage.png",
            "Fig. 6a: RMS of the ring acceleration vs breakage size",
            "breakage size p",
            &g.speeds_rpm,
            &g.breakages,
            &|s| format!("{s} rpm"),
            &|s, p| (p, s),
        )?,
        chart(
            "fig6b_rms_vs_speed.png",
            "Fig. 6b: RMS of the ring acceleration vs set speed",
            "set speed C (rpm)",
            &g.breakages,
            &g.speeds_rpm,
            &|p| format!("p = {p}"),
            &|p, s| (p, s),
        )?,
    ])
}

fn spectrum_points(s: &Spectrum, max_hz: f64) -> Vec<(f64, f64)> {
    s.amplitude
        .iter()
        .enumerate()
        .map(|(k, &a)| (s.frequency_hz(k), a))
        .take_while(|p| p.0 <= max_hz)
        .collect()
}

fn cursor_markers(a: &Analysis, labels: &[&str]) -> Vec<(f64, String)> {
    a.cursors
        .iter()
        .filter(|c| labels.contains(&c.label.as_str()))
        .map(|c| (c.hz, c.label.clone()))
        .collect()
}

fn fig7_9(dir: &Path, details: &[DetailRun]) -> Result<Vec<PathBuf>, String> {
    let title = |d: &DetailRun| {
        format!(
            "p = {} at 237 rpm (mean carrier speed {:.1} rpm)",
            d.breakage, d.carrier_rpm_mean
        )
    };
    let f7 = dir.join("fig7_waveforms.png");
    let panels: Vec<Panel> = details
        .iter()
        .map(|d| {
            let pts: Vec<(f64, f64)> = d
                .signal
                .iter()
                .enumerate()
                .map(|(i, &v)| (d.from_s + (i + 1) as f64 / FS_HZ, v))
                .collect();
            panel(
                format!("Fig. 7: waveform, {}", title(d)),
                "time (s)",
                "ring acceleration (m/s^2)",
                one("", decimate(&pts, 2000)),
            )
        })
        .collect();
    draw(&f7, 1200, 260, &panels)?;
    let f8 = dir.join("fig8_spectra.png");
    let panels: Vec<Panel> = details
        .iter()
        .map(|d| {
            let mut p = panel(
                format!("Fig. 8: amplitude spectrum, {}", title(d)),
                "frequency (Hz)",
                "amplitude (m/s^2)",
                one(
                    "",
                    decimate(&spectrum_points(&d.paper_band.spectrum, 20_000.0), 2000),
                ),
            );
            p.markers = cursor_markers(&d.paper_band, &["7f_m"]);
            p
        })
        .collect();
    draw(&f8, 1200, 260, &panels)?;
    let mut out = vec![f7, f8];
    for (name, pick) in [
        ("fig9_envelope.png", false),
        ("fig9_envelope_auto_band.png", true),
    ] {
        let path = dir.join(name);
        let panels: Vec<Panel> = details
            .iter()
            .map(|d| {
                let a = if pick { &d.auto_band } else { &d.paper_band };
                let mut p = panel(
                    format!(
                        "Fig. 9: envelope spectrum, band {:.0}-{:.0} Hz, {}",
                        a.band_hz[0],
                        a.band_hz[1],
                        title(d)
                    ),
                    "frequency (Hz)",
                    "amplitude (m/s^2)",
                    one("", spectrum_points(&a.envelope, 50.0)),
                );
                p.markers = cursor_markers(a, &["f_c", "f_p", "f_p-f_c", "f_p+f_c", "f_s"]);
                p.x_range = Some((0.0, 50.0));
                p
            })
            .collect();
        draw(&path, 1200, 260, &panels)?;
        out.push(path);
    }
    Ok(out)
}

/// Writes every figure; returns their paths.
pub fn write_all(dir: &Path, r: &Results) -> Result<Vec<PathBuf>, String> {
    let mut files = vec![fig3(dir, &r.gs)?, fig4_5(dir, &r.gs)?];
    files.extend(fig6(dir, r)?);
    files.extend(fig7_9(dir, &r.details)?);
    Ok(files)
}
