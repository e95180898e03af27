//! Figure R1 of the reproduction: the Campbell diagram of a run-up (77 → 317 rpm over
//! 20 s in the full study), with the crossing of 7 f_m and the 2662.8 Hz mode marked, and
//! the claim line that judges the paper's "harmonic resonance" on it.
//!
//! The judgement: along the 7 f_m ridge (the amplitude at 7 z_r C/60 in each STFT frame),
//! a resonance shows as a maximum near the crossing speed. The claim is reproduced when
//! the ridge's largest value lies within ±`RESONANCE_TOLERANCE_RPM` of the crossing and
//! stands at least `RESONANCE_CONTRAST`× above the ridge's median.

use std::path::{Path, PathBuf};

use super::Claim;
use super::campbell::{self, Campbell, CampbellOptions, Crossing};
use crate::dynamics::{ModalResult, RunConfig, Simulation, SpeedProfile};
use crate::gearset::GearSet;
use crate::signal::stft::StftOptions;

/// The paper's mode of the harmonic resonance (Table 2, third rotational mode), Hz.
pub const PAPER_MODE_HZ: f64 = 2662.8;
/// The mesh harmonic of the paper's harmonic resonance.
pub const RESONANCE_ORDER: u32 = 7;
/// How far from the crossing the ridge's maximum may lie, rpm (a 1.5 % band at 238 rpm;
/// the 0.1-s frames of a 12-rpm/s ramp are 1.2 rpm wide).
pub const RESONANCE_TOLERANCE_RPM: f64 = 4.0;
/// How far the ridge's maximum must stand above its median.
pub const RESONANCE_CONTRAST: f64 = 3.0;

/// The run-up of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct RunUpStudy {
    /// The set-speed profile.
    pub profile: SpeedProfile,
    /// Its simulated length, s.
    pub duration_s: f64,
    /// Samples before this time (the start-up) are left out of the diagram, s.
    pub from_s: f64,
}

/// The run-up's diagram and the ridge the claim is judged on.
pub struct RunUp {
    /// What was run.
    pub study: RunUpStudy,
    /// Its Campbell diagram.
    pub campbell: Campbell,
    /// The 7 f_m × mode crossing (None when outside the run-up's speeds).
    pub crossing: Option<Crossing>,
    /// (speed, amplitude) along the 7 f_m ridge.
    pub ridge: Vec<(f64, f64)>,
}

fn options() -> CampbellOptions {
    CampbellOptions {
        stft: StftOptions {
            segment: 4096,
            overlap: 0.75,
            ..StftOptions::default()
        },
        fmax_hz: 4000.0,
        orders: 10,
        db_range: 60.0,
    }
}

/// Simulates the healthy run-up of `gs` and computes its Campbell diagram.
pub fn run(gs: &GearSet, modes: &ModalResult, study: &RunUpStudy) -> Result<RunUp, String> {
    let config = RunConfig::paper(study.profile.final_rpm()).with_profile(study.profile.clone());
    config.validate(gs).map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(gs, &config);
    let samples = (study.duration_s * config.sample_rate_hz).round() as usize;
    let (mut x, mut rpm) = (Vec::new(), Vec::new());
    for _ in 0..samples {
        let s = sim.next_sample().map_err(|e| e.to_string())?;
        if s.time_s > study.from_s {
            x.push(s.signal_m_per_s2);
            rpm.push(s.carrier_speed_rpm);
        }
    }
    let all: Vec<f64> = modes
        .rotational_hz
        .iter()
        .chain(&modes.translational_hz)
        .copied()
        .collect();
    let c = campbell::compute(
        &x,
        &rpm,
        config.sample_rate_hz,
        gs.teeth.ring,
        &all,
        &options(),
    )?;
    // The model's mode nearest the paper's 2662.8 Hz.
    let crossing = c
        .crossings
        .iter()
        .filter(|x| x.order == RESONANCE_ORDER)
        .min_by(|a, b| {
            (a.mode_hz - PAPER_MODE_HZ)
                .abs()
                .total_cmp(&(b.mode_hz - PAPER_MODE_HZ).abs())
        })
        .copied()
        .filter(|x| (x.mode_hz - PAPER_MODE_HZ).abs() < 0.01 * PAPER_MODE_HZ);
    let ridge = c.ridge(RESONANCE_ORDER);
    Ok(RunUp {
        study: study.clone(),
        campbell: c,
        crossing,
        ridge,
    })
}

/// Writes `figure_r1_campbell.png` into `dir`.
pub fn figure(dir: &Path, r: &RunUp) -> Result<PathBuf, String> {
    let path = dir.join("figure_r1_campbell.png");
    let (lo, hi) = r.campbell.speed_range_rpm();
    let title = format!(
        "Figure R1: healthy run-up {} ({lo:.0}-{hi:.0} rpm reached), ring sensor",
        r.study.profile.text()
    );
    campbell::draw(&path, &r.campbell, &title, options().db_range, r.crossing)?;
    Ok(path)
}

/// The claim line: the harmonic resonance judged on the run-up's 7 f_m ridge.
pub fn claim(r: &RunUp) -> Claim {
    let claim = "harmonic resonance: 7 f_m excites the 2662.8 Hz mode near 237 rpm (judged on \
                 the run-up's Campbell diagram, Figure R1)"
        .to_string();
    let paper = "7 f_m outstanding at 237 rpm, near the 2662.8 Hz mode".to_string();
    let Some(x) = r.crossing else {
        return Claim {
            section: "4, Fig. 8 / R1",
            claim,
            paper,
            ours: "the run-up does not reach the 7 f_m crossing".into(),
            verdict: "unresolved: the run-up's speeds do not include the crossing".into(),
        };
    };
    let mut amps: Vec<f64> = r.ridge.iter().map(|p| p.1).collect();
    amps.sort_by(f64::total_cmp);
    let median = amps.get(amps.len() / 2).copied().unwrap_or(f64::NAN);
    let (peak_rpm, peak) = r
        .ridge
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((f64::NAN, f64::NAN));
    let contrast = peak / median;
    let off = peak_rpm - x.speed_rpm;
    let ours = format!(
        "7 f_m crosses {:.1} Hz at {:.1} rpm; the 7 f_m ridge peaks at {peak_rpm:.1} rpm \
         ({off:+.1} rpm), {peak:.3} m/s², {contrast:.1}x its median",
        x.mode_hz, x.speed_rpm
    );
    let ok = off.abs() <= RESONANCE_TOLERANCE_RPM && contrast >= RESONANCE_CONTRAST;
    Claim {
        section: "4, Fig. 8 / R1",
        claim,
        paper,
        ours,
        verdict: if ok {
            "reproduced".into()
        } else {
            format!(
                "differs: the ridge maximum is {off:+.1} rpm from the crossing (allowed ±{RESONANCE_TOLERANCE_RPM}) at {contrast:.1}x the median (needed {RESONANCE_CONTRAST}x)"
            )
        },
    }
}
