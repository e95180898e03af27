//! Figure R2 of the reproduction: the planetary symmetry rule (McFadden & Smith 1985) on
//! the healthy, sequentially phased rig2017 (z_r = 67, N = 3, 300 rpm, β = 2e-6 so that
//! it is stable), for the ring sensor sampled the paper's way (`point`) and antialiased,
//! and for the transfer-path sensor antialiased; the spectra around f_m side by side.
//!
//! Seen from a fixed point, N equally spaced planets repeat every 1/N carrier revolution,
//! so a healthy spectrum holds only multiples of N f_c: next to f_m = 67 f_c the allowed
//! lines are 66 f_c = f_m − f_c and 69 f_c = f_m + 2 f_c, while f_m and f_m + f_c are
//! forbidden. Point sampling folds content near multiples of 40 kHz onto the mesh lines
//! and breaks the rule; the anti-alias filter restores it.

use std::path::{Path, PathBuf};

use super::{Panel, Series, draw};
use crate::dynamics::{RunConfig, Simulation};
use crate::gearset::{GearSet, Kinematics, Sampling, SensorModel};
use crate::signal::{Window, line_amplitude};

/// The lines f_m + k f_c, k = −1..=2, of one sensor, m/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lines {
    pub name: &'static str,
    pub amplitudes: [f64; 4],
}

/// The three sensors' lines and spectra.
pub struct Symmetry {
    pub lines: Vec<Lines>,
    pub mesh_hz: f64,
    pub carrier_hz: f64,
    /// (name, spectrum points (Hz, dB re 1 m/s²)) around f_m.
    spectra: Vec<(&'static str, Vec<(f64, f64)>)>,
}

/// Runs the healthy rig twice (point, antialiased; both sensors) for `duration_s`, and
/// measures the lines after 1 s.
pub fn run(duration_s: f64) -> Result<Symmetry, String> {
    let mut gs = GearSet::load("rig2017").map_err(|e| e.to_string())?;
    gs.damping.beta_s = 2e-6;
    gs.sensor.model = SensorModel::Both;
    let from_s = 1.0;
    let mut out = Symmetry {
        lines: Vec::new(),
        mesh_hz: 0.0,
        carrier_hz: 0.0,
        spectra: Vec::new(),
    };
    for sampling in [Sampling::Point, Sampling::Antialiased] {
        gs.sensor.sampling = sampling;
        let config = RunConfig::paper(300.0);
        config.validate(&gs).map_err(|e| e.to_string())?;
        let mut sim = Simulation::new(&gs, &config);
        let samples = (duration_s * config.sample_rate_hz).round() as usize;
        let (mut ring, mut tp, mut rpm) = (Vec::new(), Vec::new(), 0.0);
        for _ in 0..samples {
            let s = sim.next_sample().map_err(|e| e.to_string())?;
            if s.time_s > from_s {
                ring.push(s.signal_m_per_s2);
                tp.push(s.transfer_path_m_per_s2);
                rpm += s.carrier_speed_rpm;
            }
        }
        let k = Kinematics::new(&gs, rpm / ring.len().max(1) as f64).at_model_mesh_rate(&gs);
        out.mesh_hz = k.mesh_hz;
        out.carrier_hz = k.carrier_hz;
        let fs = config.sample_rate_hz;
        let mut sensors = vec![(
            if sampling == Sampling::Point {
                "ring sensor, point sampling (the paper's)"
            } else {
                "ring sensor, antialiased"
            },
            ring,
        )];
        if sampling == Sampling::Antialiased {
            sensors.push(("transfer-path sensor, antialiased", tp));
        }
        for (name, x) in sensors {
            let amplitudes = std::array::from_fn(|j| {
                line_amplitude(&x, fs, k.mesh_hz + (j as f64 - 1.0) * k.carrier_hz)
            });
            let spectrum =
                crate::signal::FftCache::default().amplitude_spectrum(&x, fs, Window::Hann, 0);
            let points = (0..spectrum.amplitude.len())
                .map(|i| (spectrum.frequency_hz(i), spectrum.amplitude[i]))
                .filter(|p| (p.0 - k.mesh_hz).abs() <= 6.0 * k.carrier_hz)
                .map(|(f, a)| (f, 20.0 * a.max(1e-12).log10()))
                .collect();
            out.lines.push(Lines { name, amplitudes });
            out.spectra.push((name, points));
        }
    }
    Ok(out)
}

/// Writes `figure_r2_symmetry.png` into `dir`.
pub fn figure(dir: &Path, s: &Symmetry) -> Result<PathBuf, String> {
    let path = dir.join("figure_r2_symmetry.png");
    let markers: Vec<(f64, String)> = (-3..=4)
        .map(|k: i32| {
            let n = 67 + k;
            (
                s.mesh_hz + f64::from(k) * s.carrier_hz,
                if n % 3 == 0 {
                    format!("{n}f_c")
                } else {
                    format!("({n}f_c)")
                },
            )
        })
        .collect();
    let panels: Vec<Panel> = s
        .spectra
        .iter()
        .map(|(name, points)| Panel {
            title: format!(
                "Figure R2: healthy rig2017, 300 rpm — {name}; allowed lines k·3f_c, forbidden (in brackets)"
            ),
            x_label: "frequency (Hz)".into(),
            y_label: "dB re 1 m/s²".into(),
            series: vec![Series {
                label: (*name).into(),
                points: points.clone(), grey: false, }],
            markers: markers.clone(),
            x_range: None,
        })
        .collect();
    draw(&path, 1100, 300, &panels)?;
    Ok(path)
}

impl Symmetry {
    /// The report's table of line amplitudes.
    pub fn markdown(&self) -> String {
        let mut s = format!(
            "## The symmetry rule (Figure R2)\n\nHealthy rig2017 (z_r = 67, N = 3, sequentially phased) at 300 rpm, β = 2e-6, lines f_m + k f_c (f_m = {:.2} Hz at the model's mesh rate, f_c = {:.4} Hz), m/s², from 1 s on. For N equally spaced planets only multiples of N f_c are allowed: 66 f_c and 69 f_c; f_m = 67 f_c and 68 f_c are forbidden (McFadden & Smith 1985).\n\n| sensor | 66 f_c (allowed) | 67 f_c = f_m (forbidden) | 68 f_c (forbidden) | 69 f_c (allowed) | forbidden / strongest allowed |\n|---|---|---|---|---|---|\n",
            self.mesh_hz, self.carrier_hz
        );
        for l in &self.lines {
            let [a, b, c, d] = l.amplitudes;
            s.push_str(&format!(
                "| {} | {a:.3e} | {b:.3e} | {c:.3e} | {d:.3e} | {:.1e} |\n",
                l.name,
                b.max(c) / a.max(d)
            ));
        }
        s.push('\n');
        s
    }
}
