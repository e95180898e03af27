//! The run's sensors on top of the kernel state: Eq. 18's ring sensor and the housing
//! accelerometer of the transfer-path model ([`crate::gearset::Sensor`] documents both),
//! each point-sampled or anti-alias filtered and decimated.

use super::model;
use super::stepper::MAX_MESHES;
use crate::gearset::{GearSet, Sampling, Sensor};
use crate::signal::decimator::Decimator;

/// The transfer-path sensor's constants.
#[derive(Debug, Clone)]
pub struct TransferPath {
    sensor: Sensor,
    planet_angles_rad: Vec<f64>,
    /// N r_bs: the quasi-static mesh force is |T_s| / (N r_bs), m.
    load_arm_m: f64,
}

impl TransferPath {
    pub fn new(gs: &GearSet) -> Self {
        Self {
            sensor: gs.sensor,
            planet_angles_rad: gs.planet_angles_rad.clone(),
            load_arm_m: gs.planet_count() as f64 * gs.sun_base_radius_m,
        }
    }

    /// The housing acceleration, m/s²: [Σ_p h_p (F_rp − F̄) + g_s Σ_p (F_sp − F̄)] / m_eff,
    /// with h_p the planets' path gains (`gains`), F_j = k_j c_j the elastic mesh forces
    /// of the M = 2N meshes (sun meshes first in `k` and `c`) and F̄ = |T_s|/(N r_bs) the
    /// quasi-static share of the current load. M is a compile-time size (the kernel's),
    /// so the sum is unrolled and free of bounds checks.
    #[inline(always)]
    pub fn accel<const M: usize>(
        &self,
        gains: &[f64; MAX_PLANETS],
        k: &[f64; M],
        c: &[f64; M],
        sun_torque_n_m: f64,
    ) -> f64 {
        let n = M / 2;
        debug_assert_eq!(n, self.planet_angles_rad.len(), "the kernel's planets");
        let static_force = sun_torque_n_m.abs() / self.load_arm_m;
        let mut ring = 0.0;
        let mut sun = 0.0;
        for p in 0..n {
            sun += k[p] * c[p] - static_force;
            ring += gains[p] * (k[n + p] * c[n + p] - static_force);
        }
        (ring + self.sensor.sun_path_gain * sun) / self.sensor.effective_mass_kg
    }

    /// The planets' path gains at carrier angle `carrier_rad`, into `out[..N]`.
    pub fn gains(&self, carrier_rad: f64, out: &mut [f64]) {
        for (g, psi) in out.iter_mut().zip(&self.planet_angles_rad) {
            *g = self.sensor.path_gain(carrier_rad + psi);
        }
    }
}

/// What the sensors need from the kernel at one step, in the kernel's fixed sizes (D
/// coordinates, M meshes).
pub struct StepState<'a, const D: usize, const M: usize> {
    pub displacement: &'a [f64; D],
    pub acceleration: &'a [f64; D],
    pub mesh_stiffness_n_per_m: &'a [f64; M],
    pub compression_m: &'a [f64; M],
    pub sun_torque_n_m: f64,
}

/// The run's sensors: which are on, and their anti-alias filters.
#[derive(Debug, Clone)]
pub struct Sensors {
    sensor_radius_m: f64,
    transfer_path: Option<TransferPath>,
    /// (ring sensor, transfer path) filters under `antialiased` sampling.
    filters: Option<(Decimator, Decimator)>,
    /// Path gains at the start of the sample being integrated and their change per step
    /// (the gains move with the carrier angle, slowly: they are evaluated at the two ends
    /// of each sample and interpolated linearly between, which costs three cosines per
    /// planet and sample instead of per step).
    gains: [f64; MAX_PLANETS],
    gain_steps: [f64; MAX_PLANETS],
    step_in_sample: f64,
}

/// The most planets a gear set has.
const MAX_PLANETS: usize = MAX_MESHES / 2;

impl Sensors {
    /// The sensors of `gs` for `steps_per_sample` integration steps per sample.
    pub fn new(gs: &GearSet, steps_per_sample: u64) -> Self {
        let tp = gs
            .sensor
            .model
            .has_transfer_path()
            .then(|| TransferPath::new(gs));
        let filters = (gs.sensor.sampling == Sampling::Antialiased).then(|| {
            let d = Decimator::new(steps_per_sample);
            (d.clone(), d)
        });
        Self {
            sensor_radius_m: gs.sensor_radius_m,
            transfer_path: tp,
            filters,
            gains: [0.0; MAX_PLANETS],
            gain_steps: [0.0; MAX_PLANETS],
            step_in_sample: 0.0,
        }
    }

    /// Whether every step's value is needed (anti-alias filtering).
    pub fn every_step(&self) -> bool {
        self.filters.is_some()
    }

    /// Whether the transfer path needs the mesh compressions.
    pub fn needs_compression(&self) -> bool {
        self.transfer_path.is_some()
    }

    /// The filters' delay, s, for steps of `dt_s` (0 for point sampling).
    pub fn delay_s(&self, dt_s: f64) -> f64 {
        self.filters
            .as_ref()
            .map_or(0.0, |(d, _)| d.delay_steps() * dt_s)
    }

    /// Starts a sample of `steps` steps of `dt_s` from carrier angle `carrier_rad` turning
    /// at `carrier_rad_s`: the path gains at its two ends, to interpolate between.
    pub fn begin_sample(&mut self, carrier_rad: f64, carrier_rad_s: f64, steps: u64, dt_s: f64) {
        if let Some(tp) = &self.transfer_path {
            let mut end = [0.0; MAX_PLANETS];
            tp.gains(carrier_rad, &mut self.gains);
            tp.gains(carrier_rad + carrier_rad_s * steps as f64 * dt_s, &mut end);
            for ((s, e), g) in self.gain_steps.iter_mut().zip(end).zip(self.gains) {
                *s = (e - g) / steps as f64;
            }
        }
        self.step_in_sample = 0.0;
    }

    /// The raw (ring, transfer-path) values at a step; the transfer path is NaN when off.
    /// `exact_gains`: evaluate the path gains at the state's carrier angle (point
    /// sampling) instead of interpolating them.
    #[inline(always)]
    fn raw<const D: usize, const M: usize>(
        &self,
        s: &StepState<D, M>,
        exact_gains: bool,
    ) -> (f64, f64) {
        let a = s.acceleration;
        let ring = a[model::RING + 1] + self.sensor_radius_m * a[model::RING + 2];
        // A `match`, not `Option::map_or`: the closure was not inlined into the step
        // loop (a call and ≈ 155 instructions a step, callgrind).
        let tp = match &self.transfer_path {
            None => f64::NAN,
            Some(tp) => {
                let mut g = [0.0; MAX_PLANETS];
                if exact_gains {
                    tp.gains(s.displacement[model::CARRIER + 2], &mut g);
                } else {
                    for ((g, g0), d) in g[..M / 2].iter_mut().zip(&self.gains).zip(&self.gain_steps)
                    {
                        *g = g0 + d * self.step_in_sample;
                    }
                }
                tp.accel(
                    &g,
                    s.mesh_stiffness_n_per_m,
                    s.compression_m,
                    s.sun_torque_n_m,
                )
            }
        };
        (ring, tp)
    }

    /// Takes one step's state (under `antialiased`, every step of the sample).
    #[inline(always)]
    pub fn push<const D: usize, const M: usize>(&mut self, s: &StepState<D, M>) {
        self.step_in_sample += 1.0;
        let (ring, tp) = self.raw(s, false);
        if let Some((fr, ft)) = &mut self.filters {
            fr.push(ring);
            if self.transfer_path.is_some() {
                ft.push(tp);
            }
        }
    }

    /// The sampled (ring, transfer-path) values: the filters' outputs, or under `point`
    /// the raw values of `s` (the sample's own step).
    pub fn sample<const D: usize, const M: usize>(&self, s: &StepState<D, M>) -> (f64, f64) {
        match &self.filters {
            None => self.raw(s, true),
            Some((fr, ft)) => (
                fr.output(),
                if self.transfer_path.is_some() {
                    ft.output()
                } else {
                    f64::NAN
                },
            ),
        }
    }
}
