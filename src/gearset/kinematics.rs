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
    /// f_sf = N (f_s − f_c) = N f_m / z_s: a sun tooth meets the N planets in turn.
    pub sun_fault_hz: f64,
    /// f_rf = N f_c = N f_m / z_r: a ring tooth meets the N planets in turn.
    pub ring_fault_hz: f64,
    /// 1 + z_r/z_s.
    pub ratio: f64,
    /// The mesh rate of the dynamic model, z_p (r_br/r_bp) f_c: the model drives the
    /// contact position by the planet's spin, which follows the base radii, and Table 1's
    /// base radii are not exactly proportional to the tooth counts (readings §14.6).
    pub model_mesh_hz: f64,
    /// Which central gears have a fault: their f_sf / f_rf cursors are drawn.
    #[serde(skip)]
    pub faulty_central: FaultyCentral,
}

/// Central gears with a fault (cursors for f_sf, f_rf).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FaultyCentral {
    /// The sun has a fault.
    pub sun: bool,
    /// The ring has a fault.
    pub ring: bool,
}

impl Kinematics {
    /// Frequencies at carrier speed `carrier_rpm`.
    pub fn new(gs: &GearSet, carrier_rpm: f64) -> Self {
        let z = gs.teeth;
        let carrier_hz = carrier_rpm / 60.0;
        let ratio = 1.0 + f64::from(z.ring) / f64::from(z.sun);
        let mesh_hz = f64::from(z.ring) * carrier_hz;
        let n = gs.planet_count() as f64;
        Self {
            carrier_rpm,
            carrier_hz,
            sun_hz: carrier_hz * ratio,
            planet_hz: mesh_hz / f64::from(z.planet),
            mesh_hz,
            sun_fault_hz: n * mesh_hz / f64::from(z.sun),
            ring_fault_hz: n * carrier_hz,
            ratio,
            model_mesh_hz: f64::from(z.planet) * (-gs.model_planet_ratio()) * carrier_hz,
            faulty_central: FaultyCentral::default(),
        }
    }

    /// The same, with f_m and f_p at the dynamic model's own rates (f_m = `model_mesh_hz`,
    /// f_p = f_m / z_p): the cursors that match a simulated signal.
    pub fn at_model_mesh_rate(self, gs: &GearSet) -> Self {
        let n = gs.planet_count() as f64;
        Self {
            mesh_hz: self.model_mesh_hz,
            planet_hz: self.model_mesh_hz / f64::from(gs.teeth.planet),
            sun_fault_hz: n * self.model_mesh_hz / f64::from(gs.teeth.sun),
            ring_fault_hz: n * self.model_mesh_hz / f64::from(gs.teeth.ring),
            ..self
        }
    }

    /// The same, with the fault cursors of the central gears in `faulty`.
    pub fn with_faulty_central(self, faulty: FaultyCentral) -> Self {
        Self {
            faulty_central: faulty,
            ..self
        }
    }
}
