//! The step's constants: time step, damping, the loads of Eqs. 15–16 and the contact law.

use super::super::config::RunConfig;
use super::super::profile::SpeedProfile;
use crate::gearset::{Contact, GearSet};

/// Constants of the step that do not depend on the state.
#[derive(Debug, Clone)]
pub struct StepParams {
    pub dt: f64,
    pub alpha: f64,
    pub beta: f64,
    pub drive_torque_n_m: f64,
    pub sun_load_n_m: f64,
    pub omega_set: f64,
    /// The mesh contact law and backlash widths.
    pub contact: Contact,
    /// The carrier speed the state's θ̇_c is measured from, rad/s: 0 in a run; Ω in the
    /// Floquet analysis, whose states are perturbations of the steady rotation with the
    /// load on from the start, so Eq. 16's load enters by its change, −2 T_s δθ̇_c / Ω.
    pub reference_speed_rad_s: f64,
    /// A time-varying set speed (None: `omega_set` and the torques are constant).
    pub profile: Option<SpeedProfile>,
    /// Eq. 15's drive torque per rpm and Eq. 16's ratio, for the profile.
    pub drive_n_m_per_rpm: f64,
    pub load_ratio: f64,
}

impl StepParams {
    /// The step constants of a run of `gs` with `config`: Eq. 15's drive torque, Eq. 16's
    /// sun load, the preset's damping and contact law.
    pub fn for_run(gs: &GearSet, config: &RunConfig) -> Self {
        let drive = gs.drive_torque_n_m_per_rpm * config.set_speed_rpm;
        Self {
            dt: config.dt_s,
            alpha: gs.damping.alpha_per_s,
            beta: gs.damping.beta_s,
            drive_torque_n_m: drive,
            sun_load_n_m: drive / gs.load_ratio,
            omega_set: config.set_speed_rpm * std::f64::consts::TAU / 60.0,
            contact: gs.mesh.contact,
            reference_speed_rad_s: 0.0,
            profile: config.speed_profile.clone(),
            drive_n_m_per_rpm: gs.drive_torque_n_m_per_rpm,
            load_ratio: gs.load_ratio,
        }
    }

    /// (drive torque, sun load, Ω) at the start of the step at `t_s`: the constants, or
    /// Eqs. 15–16 at the profile's set speed C(t).
    #[inline(always)]
    pub(super) fn loads_at(&self, t_s: f64) -> (f64, f64, f64) {
        match &self.profile {
            None => (self.drive_torque_n_m, self.sun_load_n_m, self.omega_set),
            Some(profile) => {
                let rpm = profile.rpm_at(t_s);
                let drive = self.drive_n_m_per_rpm * rpm;
                (
                    drive,
                    drive / self.load_ratio,
                    rpm * std::f64::consts::TAU / 60.0,
                )
            }
        }
    }
}
