//! Rigid-train kinematics with the ring fixed and the carrier as input (Tables 3 and 4).

use serde::Serialize;

use super::GearSet;

/// Characteristic frequencies of the gear set at one carrier speed, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Kinematics {
    /// Carrier speed the frequencies were computed for, rpm.
    pub carrier_rpm: f64,
    /// f_c = n/60.
    pub carrier_hz: f64,
    /// f_s = f_c (1 + z_r/z_s).
    pub sun_hz: f64,
    /// f_p = f_m / z_p: planet spin relative to the carrier, the fault characteristic
    /// frequency of a planet tooth.
    pub planet_hz: f64,
    /// f_m = z_r f_c.
    pub mesh_hz: f64,
    /// 1 + z_r/z_s.
    pub ratio: f64,
    /// The mesh rate of the dynamic model, z_p (r_br/r_bp) f_c: the model drives the
    /// contact position by the planet's spin, which follows the base radii, and Table 1's
    /// base radii are not exactly proportional to the tooth counts (model-notes §14.6).
    pub model_mesh_hz: f64,
}

impl Kinematics {
    /// Frequencies at carrier speed `carrier_rpm`.
    pub fn new(gs: &GearSet, carrier_rpm: f64) -> Self {
        let z = gs.teeth;
        let carrier_hz = carrier_rpm / 60.0;
        let ratio = 1.0 + f64::from(z.ring) / f64::from(z.sun);
        let mesh_hz = f64::from(z.ring) * carrier_hz;
        Self {
            carrier_rpm,
            carrier_hz,
            sun_hz: carrier_hz * ratio,
            planet_hz: mesh_hz / f64::from(z.planet),
            mesh_hz,
            ratio,
            model_mesh_hz: f64::from(z.planet) * (-gs.model_planet_ratio()) * carrier_hz,
        }
    }

    /// The same, with f_m and f_p at the dynamic model's own rates (f_m = `model_mesh_hz`,
    /// f_p = f_m / z_p): the cursors that match a simulated signal.
    pub fn at_model_mesh_rate(self, gs: &GearSet) -> Self {
        Self {
            mesh_hz: self.model_mesh_hz,
            planet_hz: self.model_mesh_hz / f64::from(gs.teeth.planet),
            ..self
        }
    }
}
