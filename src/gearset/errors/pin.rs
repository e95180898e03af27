//! A planet pin-hole position error.

use serde::Serialize;

use super::{ErrorGear, Keys, micrometres, um};

/// Planet `planet`'s pin off its nominal position, static in the carrier frame:
/// `tangential_m` along the direction of carrier rotation, `radial_m` outwards. It moves
/// the planet along both its lines of action (≈ e_t cos α ± e_r sin α; Bodas & Kahraman
/// 2004, Gu & Velex 2012), and the angular part Δψ = e_t/r_c shifts the planet's mesh
/// phase by z_s Δψ/2π (sun mesh) and z_r Δψ/2π (ring mesh) pitches.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PinError {
    /// The planet, 0-based.
    pub planet: usize,
    /// Tangential error, m (positive in the carrier's direction of rotation).
    pub tangential_m: f64,
    /// Radial error, m (positive outwards).
    pub radial_m: f64,
}

impl PinError {
    pub(super) fn from_keys(k: &mut Keys, gear: ErrorGear) -> Result<Self, String> {
        let ErrorGear::Planet(planet) = gear else {
            return Err(format!(
                "a pin error sits on a planet (planet1..planetN), not the {}",
                gear.name()
            ));
        };
        if !(k.has("tangential_um") || k.has("radial_um")) {
            return Err("give tangential_um and/or radial_um (each in [-1000, 1000])".into());
        }
        Ok(Self {
            planet,
            tangential_m: micrometres(k, "tangential_um", Some(0.0), true)?,
            radial_m: micrometres(k, "radial_um", Some(0.0), true)?,
        })
    }

    pub(super) fn spec(&self) -> String {
        format!(
            "pin@planet{},tangential_um={},radial_um={}",
            self.planet + 1,
            um(self.tangential_m),
            um(self.radial_m)
        )
    }
}
