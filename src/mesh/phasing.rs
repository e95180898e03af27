//! Mesh phasing between planets and between the two meshes of one planet (Eqs. 8–9,
//! readings §7).
//!
//! Every planet starts with tooth 1 in its sun mesh (κ_20^{sp} = 1) and tooth
//! 1 + Δκ_p in its ring mesh. The planet spacing ψ_n shifts the central gear's tooth
//! number by z_c ψ_n / 2π (Eq. 9, as intended); when that is not an integer, its
//! fractional part becomes an initial contact-position offset: −z_s ψ_n/2π for the sun
//! mesh and +z_r ψ_n/2π for the ring mesh (carrier and sun turning counter-clockwise).
//! For the paper's box (27/3 and 96/3) all offsets are zero: every sun mesh is in phase,
//! and so is every ring mesh.

use crate::gearset::GearSet;

/// Initial contact-position offsets, pitches in [0, 1), and the ring-mesh tooth offset.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshPhasing {
    /// Sun-mesh offset of each planet.
    pub sun_offset_pitch: Vec<f64>,
    /// Ring-mesh offset of each planet, including the sun/ring phase of one planet (A8).
    pub ring_offset_pitch: Vec<f64>,
    /// Δκ_p: ring-mesh planet tooth at the start minus the sun-mesh one.
    pub ring_tooth_offset: u32,
    /// Δ_n: the sun tooth (0-based, counter-clockwise) at planet n at t = 0,
    /// ⌈z_s ψ_n/2π⌉ (an integer-valued f64, Eq. 9's tooth shift).
    pub sun_tooth0: Vec<f64>,
    /// Δ_n of the ring, ⌊z_r ψ_n/2π + γ_rs⌋.
    pub ring_tooth0: Vec<f64>,
}

/// Fractional part in [0, 1), with values within 1e-9 of an integer snapped to 0.
fn frac(x: f64) -> f64 {
    let f = x - x.floor();
    if (1e-9..=1.0 - 1e-9).contains(&f) {
        f
    } else {
        0.0
    }
}

impl MeshPhasing {
    /// Phasing of `gs`.
    pub fn new(gs: &GearSet) -> Self {
        let zs = f64::from(gs.teeth.sun);
        let zr = f64::from(gs.teeth.ring);
        let turns = |psi: f64| psi / std::f64::consts::TAU;
        Self {
            sun_offset_pitch: gs
                .planet_angles_rad
                .iter()
                .map(|&p| frac(-zs * turns(p)))
                .collect(),
            ring_offset_pitch: gs
                .planet_angles_rad
                .iter()
                .map(|&p| frac(zr * turns(p) + gs.mesh.sun_ring_phase_pitch))
                .collect(),
            ring_tooth_offset: gs.mesh.ring_tooth_offset,
            sun_tooth0: gs
                .planet_angles_rad
                .iter()
                .map(|&p| (zs * turns(p) - 1e-9).ceil())
                .collect(),
            ring_tooth0: gs
                .planet_angles_rad
                .iter()
                .map(|&p| (zr * turns(p) + gs.mesh.sun_ring_phase_pitch + 1e-9).floor())
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_box_is_in_phase() {
        let gs = GearSet::load("yang2017").unwrap();
        let ph = MeshPhasing::new(&gs);
        assert!(ph.sun_offset_pitch.iter().all(|&x| x == 0.0));
        assert!(ph.ring_offset_pitch.iter().all(|&x| x == 0.0));
        assert_eq!(ph.ring_tooth_offset, 18);
    }

    #[test]
    fn rig_is_sequentially_phased() {
        // 26/3 and 67/3 are not integers: planet 2 sun offset frac(-26/3) = 1/3,
        // ring offset frac(67/3) = 1/3; equal because (26 + 67)/3 is an integer.
        let gs = GearSet::load("rig2017").unwrap();
        let ph = MeshPhasing::new(&gs);
        assert!((ph.sun_offset_pitch[1] - 1.0 / 3.0).abs() < 1e-9);
        assert!((ph.ring_offset_pitch[1] - 1.0 / 3.0).abs() < 1e-9);
        assert!((ph.sun_offset_pitch[2] - 2.0 / 3.0).abs() < 1e-9);
    }
}
