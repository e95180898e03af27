//! Run-out (eccentricity) of a gear or the carrier.

use serde::Serialize;

use super::{ErrorGear, Keys, micrometres, um};

/// Eccentricity of `gear`: its geometric centre off its axis of rotation by
/// `amplitude_m`, in the direction `phase_rad` (counter-clockwise from +x) at t = 0,
/// turning with the gear. In the carrier frame it turns at the gear's rotation relative
/// to the carrier (sun: f_m/z_s, planet: f_m/z_p, ring: −f_c), so each mesh of the gear
/// sees the projection of a once-per-relative-revolution displacement on its line of
/// action, and a fixed sensor the lines f_m ± k f_rel (Chaari et al. 2006; Inalpolat &
/// Kahraman 2010). The carrier's run-out is static in the carrier frame: it moves every
/// planet pin by the same vector (a pin error of each planet).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunOut {
    /// The gear (any, or the carrier).
    pub gear: ErrorGear,
    /// Eccentricity, m.
    pub amplitude_m: f64,
    /// Its direction at t = 0, rad.
    pub phase_rad: f64,
}

impl RunOut {
    pub(super) fn from_keys(k: &mut Keys, gear: ErrorGear) -> Result<Self, String> {
        Ok(Self {
            gear,
            amplitude_m: micrometres(k, "amplitude_um", None, false)?,
            phase_rad: k
                .number("phase_deg", Some(0.0), -360.0, 360.0)?
                .to_radians(),
        })
    }

    pub(super) fn spec(&self) -> String {
        let deg = self.phase_rad.to_degrees();
        let deg = (deg * 1e9).round() / 1e9;
        let phase = if deg == 0.0 {
            String::new()
        } else {
            format!(",phase_deg={deg}")
        };
        format!(
            "runout@{},amplitude_um={}{phase}",
            self.gear.name(),
            um(self.amplitude_m)
        )
    }
}
