//! Figure R3 of the reproduction: the angle-domain diagnostics (issue 13) on the paper's
//! broken tooth. yang2017 at 237 rpm with p = 1 on planet 1, the housing
//! (transfer-path) sensor at 90° sampled with the anti-alias filter; from 1 s on, the
//! signal is order tracked at 768 samples per carrier revolution (speed from the run's
//! carrier speed), and McFadden's planet separation (Hann windows 120° wide) gives one
//! tooth-mesh average per planet, whose condition indicators should single out planet 1.

use std::path::{Path, PathBuf};

use super::{Panel, Series, draw};
use crate::dynamics::{RunConfig, Simulation};
use crate::gearset::{GearSet, Kinematics, Sampling, SensorModel};
use crate::signal::angle::CarrierAngle;
use crate::signal::diagnose::{DiagnosticsOptions, SeparationOptions, diagnose};
use crate::signal::indicators::Indicators;
use crate::signal::orders::{OrderResampler, PASS_FRACTION, default_samples_per_rev};
use crate::signal::{Analyzer, cursors};

/// One planet's result: its number, its average over one planet revolution (tooth,
/// m/s²) and its indicators.
pub type PlanetResult = (usize, Vec<(f64, f64)>, Indicators);

/// The run and what the diagnostics found.
pub struct PlanetDiagnostics {
    pub revolutions: usize,
    pub samples_per_rev: usize,
    pub mesh_order: f64,
    /// The order spectrum up to 0.8 × the Nyquist order (the clean range), (order, dB re
    /// 1 m/s²).
    spectrum: Vec<(f64, f64)>,
    pub planets: Vec<PlanetResult>,
}

/// Simulates `duration_s` and runs the diagnostics from 1 s on.
pub fn run(duration_s: f64) -> Result<PlanetDiagnostics, String> {
    let mut gs = GearSet::load("yang2017").map_err(|e| e.to_string())?;
    gs.sensor.model = SensorModel::Both;
    gs.sensor.sampling = Sampling::Antialiased;
    gs.sensor.set_angle_deg(90.0).map_err(|(_, why)| why)?;
    let config = RunConfig::paper(237.0).with_breakage(0, 1, 1.0);
    config.validate(&gs).map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(&gs, &config);
    let fs = config.sample_rate_hz;
    let samples = (duration_s * fs).round() as usize;
    let (mut x, mut rpm) = (Vec::new(), Vec::new());
    for _ in 0..samples {
        let s = sim.next_sample().map_err(|e| e.to_string())?;
        x.push(s.transfer_path_m_per_s2);
        rpm.push(s.carrier_speed_rpm);
    }
    let full = CarrierAngle::from_speed_rpm(&rpm, fs).map_err(|e| e.to_string())?;
    let i0 = (fs as usize).min(samples.saturating_sub(1));
    let angle = CarrierAngle {
        revs: full.revs[i0..].to_vec(),
        fs_hz: fs,
        valid: [0, samples - i0 - 1],
    };
    let k = Kinematics::new(&gs, 60.0).at_model_mesh_rate(&gs);
    let z = gs.teeth;
    let spr = default_samples_per_rev(z.ring, 3);
    let o = DiagnosticsOptions {
        separation: Some(SeparationOptions::of_gear_set(&gs, k.mesh_hz)),
        ..DiagnosticsOptions::all(spr, z.ring, cursors(&k, spr as f64 / 2.0))
    };
    let d = diagnose(
        &mut Analyzer::default(),
        &OrderResampler::default(),
        &x[i0..],
        &angle,
        &o,
    )
    .map_err(|e| e.to_string())?;
    let spectrum = d.order_spectrum.as_ref().map_or_else(Vec::new, |s| {
        (0..s.amplitude.len())
            .map(|i| (s.frequency_hz(i), s.amplitude[i]))
            .filter(|p| p.0 <= PASS_FRACTION * spr as f64 / 2.0)
            .map(|(o, a)| (o, 20.0 * a.max(1e-12).log10()))
            .collect()
    });
    let m = d.samples_per_mesh as f64;
    let planets = d
        .planets
        .iter()
        .map(|p| {
            let points = p
                .parts
                .tsa
                .iter()
                .enumerate()
                .map(|(i, v)| (i as f64 / m, *v))
                .collect();
            (
                p.planet,
                points,
                p.indicators.expect("indicators were asked for"),
            )
        })
        .collect();
    Ok(PlanetDiagnostics {
        revolutions: d.revolutions,
        samples_per_rev: spr,
        mesh_order: k.mesh_hz,
        spectrum,
        planets,
    })
}

/// Writes `figure_r3_diagnostics.png` into `dir`.
pub fn figure(dir: &Path, r: &PlanetDiagnostics) -> Result<PathBuf, String> {
    let path = dir.join("figure_r3_diagnostics.png");
    let markers = (1..=3)
        .map(|k: u32| {
            (
                f64::from(k) * r.mesh_order,
                if k == 1 {
                    "f_m".to_string()
                } else {
                    format!("{k}f_m")
                },
            )
        })
        .collect();
    let max_order = r.spectrum.last().map_or(1.0, |p| p.0);
    let panels = vec![
        Panel {
            title: format!(
                "Figure R3a: order spectrum, yang2017 237 rpm, p = 1 on planet 1, housing sensor at 90° ({} revolutions)",
                r.revolutions
            ),
            x_label: "carrier order".into(),
            y_label: "dB re 1 m/s²".into(),
            series: vec![Series {
                label: "order spectrum".into(),
                points: r.spectrum.clone(), grey: false, }],
            markers,
            x_range: Some((0.0, max_order)),
        },
        Panel {
            title: "Figure R3b: planet separation — each planet's tooth-mesh average (one planet revolution)".into(),
            x_label: "planet tooth (from the tooth in ring mesh at carrier angle 0)".into(),
            y_label: "m/s²".into(),
            series: r
                .planets
                .iter()
                .map(|(p, points, ind)| Series {
                    label: format!("planet {p} (FM4 {:.2}, NA4 {:.2})", ind.fm4, ind.na4),
                    points: points.clone(), grey: false, })
                .collect(),
            markers: Vec::new(),
            x_range: None,
        },
    ];
    draw(&path, 1100, 340, &panels)?;
    Ok(path)
}

impl PlanetDiagnostics {
    /// The report's section: the indicators per planet.
    pub fn markdown(&self) -> String {
        let mut s = format!(
            "## Diagnostics on the broken tooth (Figure R3)\n\nyang2017 at 237 rpm, p = 1 on planet 1, the transfer-path sensor at 90° (antialiased), from 1 s on: order tracked at {} samples per carrier revolution ({} whole revolutions; the model's mesh order is {:.4}), McFadden's planet separation with 120° Hann windows, indicators of each planet's tooth-mesh average (`gearConditionMetrics` definitions; NA4 of one record is the residual's kurtosis).\n\n| planet | {} |\n|---|{}\n",
            self.samples_per_rev,
            self.revolutions,
            self.mesh_order,
            Indicators::NAMES.join(" | "),
            "---|".repeat(Indicators::NAMES.len())
        );
        for (p, _, ind) in &self.planets {
            let v: Vec<String> = ind.values().iter().map(|v| format!("{v:.3}")).collect();
            s.push_str(&format!("| {p} | {} |\n", v.join(" | ")));
        }
        let best = |key: usize| {
            self.planets
                .iter()
                .max_by(|a, b| a.2.values()[key].total_cmp(&b.2.values()[key]))
                .map_or(0, |p| p.0)
        };
        s.push_str(&format!(
            "\nHighest FM4: planet {}; highest NA4: planet {} (the broken tooth is on planet 1).\n\n",
            best(5),
            best(8)
        ));
        s
    }
}
