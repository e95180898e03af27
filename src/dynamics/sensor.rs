//! The run's sensors on top of the kernel state: Eq. 18's ring sensor and the housing
//! accelerometer of the transfer-path model ([`crate::gearset::Sensor`] documents both),
//! each point-sampled or anti-alias filtered and decimated.

use super::model;
use super::stepper::MAX_MESHES;
use crate::gearset::{GearSet, MeshForce, Sampling, Sensor};
use crate::signal::daq::Sdof;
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
    /// with h_p the planets' path gains (`gains`), F_j the mesh forces of the M = 2N
    /// meshes (sun meshes first; the kernel's total forces or their elastic parts, see
    /// [`MeshForce`]) and F̄ = |T_s|/(N r_bs) the quasi-static share of the current load.
    /// M is a compile-time size (the kernel's), so the sum is unrolled and free of
    /// bounds checks.
    #[inline(always)]
    pub fn accel<const M: usize>(
        &self,
        gains: &[f64; MAX_PLANETS],
        f: &[f64; M],
        sun_torque_n_m: f64,
    ) -> f64 {
        let n = M / 2;
        debug_assert_eq!(n, self.planet_angles_rad.len(), "the kernel's planets");
        let static_force = sun_torque_n_m.abs() / self.load_arm_m;
        let mut ring = 0.0;
        let mut sun = 0.0;
        for p in 0..n {
            sun += f[p] - static_force;
            ring += gains[p] * (f[n + p] - static_force);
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
    /// The mesh forces the transfer path reads, N.
    pub mesh_force_n: &'a [f64; M],
    pub sun_torque_n_m: f64,
}

/// The run's sensors: which are on, and their anti-alias filters.
#[derive(Debug, Clone)]
pub struct Sensors {
    sensor_radius_m: f64,
    transfer_path: Option<TransferPath>,
    /// The anti-alias filters under `antialiased` sampling.
    filters: Option<Filters>,
    /// Path gains at the start of the sample being integrated and their change per step
    /// (the gains move with the carrier angle, slowly: they are evaluated at the two ends
    /// of each sample and interpolated linearly between, which costs three cosines per
    /// planet and sample instead of per step).
    gains: [f64; MAX_PLANETS],
    gain_steps: [f64; MAX_PLANETS],
    step_in_sample: f64,
    /// The accelerometer's resonance on each channel (ring, transfer path), at the step
    /// rate, before the sampling (`[daq]`; None: the model's acceleration exactly).
    accelerometer: Option<[Sdof; 2]>,
    /// The last step's (ring, transfer-path) values after the accelerometer (what point
    /// sampling reads when there is one).
    last: (f64, f64),
    /// Whether the caller reads the mesh forces at the samples
    /// (`Simulation::keep_mesh_forces`): every step (sensed) or each sample's last step
    /// then leaves them.
    forces_kept: bool,
}

/// The anti-alias filters: the ring sensor's alone, or the ring sensor's and the
/// transfer path's in one two-channel decimator (one push and one pass over the taps for
/// both, each channel with the bits it has alone).
#[derive(Debug, Clone)]
enum Filters {
    Ring(Decimator<1>),
    Both(Decimator<2>),
}

/// The most planets a gear set has.
const MAX_PLANETS: usize = MAX_MESHES / 2;

impl Sensors {
    /// The sensors of `gs` for `steps_per_sample` integration steps per sample.
    pub fn new(gs: &GearSet, steps_per_sample: u64, dt_s: f64) -> Self {
        let tp = gs
            .sensor
            .model
            .has_transfer_path()
            .then(|| TransferPath::new(gs));
        let filters = (gs.sensor.sampling == Sampling::Antialiased).then(|| {
            if tp.is_some() {
                Filters::Both(Decimator::new(steps_per_sample))
            } else {
                Filters::Ring(Decimator::new(steps_per_sample))
            }
        });
        Self {
            sensor_radius_m: gs.sensor_radius_m,
            transfer_path: tp,
            filters,
            gains: [0.0; MAX_PLANETS],
            gain_steps: [0.0; MAX_PLANETS],
            step_in_sample: 0.0,
            accelerometer: gs
                .daq
                .accelerometer
                .map(|a| [Sdof::new(a.resonance_hz, a.damping_ratio, 1.0 / dt_s); 2]),
            last: (f64::NAN, f64::NAN),
            forces_kept: false,
        }
    }

    /// Makes the steps leave their mesh forces, which the sensors themselves read only for
    /// the transfer path ([`Self::needs_forces`]).
    pub fn keep_forces(&mut self) {
        self.forces_kept = true;
    }

    /// Whether every step's value is needed (anti-alias filtering).
    pub fn every_step(&self) -> bool {
        self.filters.is_some() || self.accelerometer.is_some()
    }

    /// Whether the steps must leave the kernel's mesh forces: the transfer path reads
    /// them, or the caller does ([`Self::keep_forces`]).
    pub fn needs_forces(&self) -> bool {
        self.transfer_path.is_some() || self.forces_kept
    }

    /// Whether the transfer path reads the mesh forces' elastic parts (which cost the
    /// kernel a dot product per mesh) instead of the total forces.
    pub fn elastic_forces(&self) -> bool {
        self.transfer_path
            .as_ref()
            .is_some_and(|tp| tp.sensor.mesh_force == MeshForce::Elastic)
    }

    /// The filters' delay, s, for steps of `dt_s` (0 for point sampling).
    pub fn delay_s(&self, dt_s: f64) -> f64 {
        let steps = match &self.filters {
            None => 0.0,
            Some(Filters::Ring(d)) => d.delay_steps(),
            Some(Filters::Both(d)) => d.delay_steps(),
        };
        steps * dt_s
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
                tp.accel(&g, s.mesh_force_n, s.sun_torque_n_m)
            }
        };
        (ring, tp)
    }

    /// Takes one step's state (under `antialiased`, every step of the sample).
    #[inline(always)]
    pub fn push<const D: usize, const M: usize>(&mut self, s: &StepState<D, M>) {
        self.step_in_sample += 1.0;
        let (mut ring, mut tp) = self.raw(s, false);
        if let Some([a_ring, a_tp]) = &mut self.accelerometer {
            ring = a_ring.step(ring);
            // A sensor the run does not compute stays NaN (and leaves its filter be).
            if !tp.is_nan() {
                tp = a_tp.step(tp);
            }
            self.last = (ring, tp);
        }
        match &mut self.filters {
            None => {}
            Some(Filters::Ring(d)) => d.push([ring]),
            Some(Filters::Both(d)) => d.push([ring, tp]),
        }
    }

    /// The sampled (ring, transfer-path) values: the filters' outputs, or under `point`
    /// the raw values of `s` (the sample's own step).
    pub fn sample<const D: usize, const M: usize>(&self, s: &StepState<D, M>) -> (f64, f64) {
        match &self.filters {
            None if self.accelerometer.is_some() => self.last,
            None => self.raw(s, true),
            Some(Filters::Ring(d)) => (d.output()[0], f64::NAN),
            Some(Filters::Both(d)) => {
                let [ring, tp] = d.output();
                (ring, tp)
            }
        }
    }
}
