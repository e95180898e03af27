//! What the explorer's angle-domain views compute (issue 13): with *orders* or *TSA* on,
//! the analysis thread order-tracks the newest carrier revolutions of the run (and of the
//! healthy twin and the measured record) and gives their order spectra, order envelope
//! spectra, TSA and condition indicators — with the same functions and defaults as
//! `gearscope analyze --orders --tsa --indicators`, so that the window and the CLI agree
//! on the same samples. Planets are separated (McFadden) when the analysed sensor is the
//! housing sensor (`transfer-path`), as `analyze --planet-separation` does with the
//! preset's sensor angle and a Hann window 360°/N wide.

use super::history::History;
use crate::gearset::{GearSet, Kinematics, SensorModel};
use crate::signal::angle::CarrierAngle;
use crate::signal::cursors;
use crate::signal::diagnose::{DiagnosticsOptions, SeparationOptions};
use crate::signal::orders::{PASS_FRACTION, default_samples_per_rev};

/// Carrier revolutions averaged by default (about 2.5 s at the paper's 237 rpm).
pub const DEFAULT_REVOLUTIONS: f64 = 10.0;

/// Fewest revolutions the control offers: the TSA needs 3 whole ones.
pub const MIN_REVOLUTIONS: f64 = 3.0;

/// The diagnostics for `gs`: order tracking at z_r ⌈2.5 × 3⌉ samples per revolution (the
/// CLI's default, 3 mesh harmonics), the TSA decomposed around mesh order z_r with
/// MATLAB's default orders, the order envelope band by the kurtogram (searched up to
/// order 30 unless the request says otherwise: the explorer sets the envelope span),
/// peaks labelled with the cursors of `orders_kinematics` (the kinematics at f_c = 1 Hz,
/// so that frequencies read as orders); planets separated when the sensor is
/// `transfer-path`.
pub fn options(gs: &GearSet, orders_kinematics: &Kinematics) -> DiagnosticsOptions {
    let spr = default_samples_per_rev(gs.teeth.ring, 3);
    let clean = PASS_FRACTION * spr as f64 / 2.0;
    DiagnosticsOptions {
        separation: (gs.sensor.model == SensorModel::TransferPath).then(|| {
            SeparationOptions::of_gear_set(
                gs,
                orders_kinematics.mesh_hz / orders_kinematics.carrier_hz,
            )
        }),
        ..DiagnosticsOptions::all(spr, gs.teeth.ring, cursors(orders_kinematics, clean))
    }
}

/// Samples that hold `revolutions` carrier revolutions at `rpm`, sampled at `fs_hz`,
/// plus one more revolution (the TSA keeps only whole revolutions aligned to the
/// absolute carrier angle, so up to one is cut off at the ends).
pub fn samples_for(revolutions: f64, rpm: f64, fs_hz: f64) -> usize {
    ((revolutions + 1.0) * 60.0 / rpm.max(1e-3) * fs_hz).ceil() as usize
}

/// The newest `n` samples of the run's signal (or the healthy twin's) and their carrier
/// angle, the run's absolute one ([`History::carrier_revs`]: the planets' positions
/// relative to the sensor, and the TSA's phase, follow from it; the healthy twin is given
/// the run's, the two differing by the fault's speed ripple only). None while fewer than
/// two samples are held, or a speed at or below zero is among them (order tracking
/// cannot unwrap a reversing carrier).
pub fn last_revolutions(h: &History, n: usize, healthy: bool) -> Option<(Vec<f64>, CarrierAngle)> {
    let x = if healthy {
        h.last_healthy_signal(n)
    } else {
        h.last_signal(n)
    };
    let len = h.carrier_revs.len();
    let first = len.checked_sub(x.len())?;
    if x.len() < 2
        || h.carrier_rpm
            .range(first..)
            .any(|&v| v.is_nan() || v <= 0.0)
    {
        return None;
    }
    let revs: Vec<f64> = h.carrier_revs.range(first..).copied().collect();
    Some((
        x,
        CarrierAngle {
            valid: [0, revs.len() - 1],
            revs,
            fs_hz: h.sample_rate_hz(),
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 10 revolutions at 240 rpm (4 rev/s) and 40 kHz are 2.5 s; one more for the cut
    /// ends: 2.75 s, 110 000 samples.
    #[test]
    fn the_window_holds_one_revolution_more_than_averaged() {
        assert_eq!(samples_for(10.0, 240.0, 40_000.0), 110_000);
    }

    #[test]
    fn a_housing_sensor_separates_the_planets_and_the_ring_sensor_does_not() {
        let mut gs = GearSet::load("yang2017").unwrap();
        let k = Kinematics::new(&gs, 60.0).at_model_mesh_rate(&gs);
        let o = options(&gs, &k);
        assert_eq!(o.samples_per_rev, 768);
        assert!(o.separation.is_none());
        assert!(o.cursors.iter().any(|c| c.label == "f_m"));
        gs.sensor.model = SensorModel::TransferPath;
        let s = options(&gs, &k).separation.unwrap();
        // The model's mesh order z_p r_br / r_bp, 0.04 % below z_r = 96 (the guide's chapter *The model*, "The mesh rate").
        assert!((s.mesh_order - 96.0).abs() < 0.05, "{}", s.mesh_order);
        assert_eq!(s.planet_angles_rad.len(), 3);
    }
}
