//! The simulation run: the virtual ring sensor of Eq. 18 on top of the Newmark kernel
//! ([`super::kernel`]), streaming [`Sample`]s and exposing the state for animation.

use super::config::{RunConfig, SimError};
use super::divergence::DivergenceWatch;
use super::kernel::{self, Kernel, StepParams};
use super::model::{self, Model};
use super::profile::SpeedProfile;
use super::sensor::Sensors;
use super::validity::{Validity, ValidityMonitor};
use crate::gearset::{GearSet, SensorModel};
use crate::mesh::{MeshKind, MeshModel, MeshState};
use crate::signal::daq::SampleChain;

/// The largest number of meshes a [`Sample`] carries (2 × 12 planets).
pub const MAX_MESHES: usize = 24;

/// One sensor sample, with the quantities the plots and outputs need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time of the sample, s.
    pub time_s: f64,
    /// Eq. 18: s = ü_rY + r_r θ̈_rZ, m/s² (as sampled: see [`crate::gearset::Sampling`]).
    pub signal_m_per_s2: f64,
    /// The transfer-path housing sensor, m/s² (NaN when the run's sensor model does not
    /// compute it).
    pub transfer_path_m_per_s2: f64,
    /// θ̇_c, rpm.
    pub carrier_speed_rpm: f64,
    /// Absolute sun speed θ̇_s, rpm.
    pub sun_speed_rpm: f64,
    mesh: [f64; MAX_MESHES],
    meshes: usize,
}

impl Sample {
    /// A sample from given values (e.g. rigid kinematics); at most 24 meshes are kept.
    pub fn new(
        time_s: f64,
        signal_m_per_s2: f64,
        carrier_speed_rpm: f64,
        sun_speed_rpm: f64,
        mesh_stiffness_n_per_m: &[f64],
    ) -> Self {
        let meshes = mesh_stiffness_n_per_m.len().min(MAX_MESHES);
        let mut mesh = [0.0; MAX_MESHES];
        mesh[..meshes].copy_from_slice(&mesh_stiffness_n_per_m[..meshes]);
        Self {
            time_s,
            signal_m_per_s2,
            transfer_path_m_per_s2: f64::NAN,
            carrier_speed_rpm,
            sun_speed_rpm,
            mesh,
            meshes,
        }
    }

    /// Mesh stiffness used in the step that produced this sample, N/m: sun–planet
    /// 1..N, then ring–planet 1..N.
    pub fn mesh_stiffness_n_per_m(&self) -> &[f64] {
        &self.mesh[..self.meshes]
    }

    /// Whether the sample lies in an analysed window that starts at `from_s`: strictly
    /// after it, 1e-12 s allowed for the sample clock's rounding (every analysed window
    /// takes its samples with this test, so that two runs of a case keep the same ones).
    pub fn is_after(&self, from_s: f64) -> bool {
        self.time_s > from_s + 1e-12
    }

    /// The signal of the sensor `model` analyses: the transfer path's for
    /// `transfer-path`, else the paper's.
    pub fn analysed(&self, model: SensorModel) -> f64 {
        match model {
            SensorModel::TransferPath => self.transfer_path_m_per_s2,
            _ => self.signal_m_per_s2,
        }
    }
}

/// The state of the simulation, fixed-frame coordinates (see [`model`] for the layout).
#[derive(Debug, Clone, Copy)]
pub struct StateView<'a> {
    /// Simulated time, s.
    pub time_s: f64,
    /// Steps taken.
    pub step: u64,
    /// q: m and rad.
    pub displacement: &'a [f64],
    /// q̇: m/s and rad/s.
    pub velocity: &'a [f64],
    /// q̈: m/s² and rad/s².
    pub acceleration: &'a [f64],
    /// t₀ of Eq. 16 once the load is on, s.
    pub load_on_since_s: Option<f64>,
}

/// A simulation run: parameters, the step kernel and the sensor.
#[derive(Debug)]
pub struct Simulation {
    kernel: Box<dyn Kernel>,
    mesh_model: MeshModel,
    dt: f64,
    steps_per_sample: u64,
    sensors: Sensors,
    planets: usize,
    monitor: ValidityMonitor,
    /// The set-speed profile, if not constant (the monitor judges speeds relative to it).
    profile: Option<SpeedProfile>,
    final_rpm: f64,
    /// The measurement chain's per-sample stages (noise, ADC), where `[daq]` has any.
    chain: Option<SampleChain>,
    /// Whether the chain has an ADC.
    adc_on: bool,
    /// What the samples showed, to tell why a run that diverges did.
    watch: DivergenceWatch,
}

impl Simulation {
    /// Builds a run of `gs` from rest (q = q̇ = 0, a₀ = M⁻¹F(0)). `config` must have
    /// passed [`RunConfig::validate`].
    pub fn new(gs: &GearSet, config: &RunConfig) -> Self {
        let model = Model::new(gs, gs.mass_matrix);
        let params = StepParams::for_run(gs, config);
        let drive = params.drive_torque_n_m;
        let mut kernel = kernel::for_model(&model, params);
        let mesh_model =
            MeshModel::new(gs, &config.faults).expect("faults checked by RunConfig::validate");
        // a₀ = M⁻¹ F(0): only the drive torque acts at rest.
        let mut f0 = nalgebra::DVector::zeros(model.dof);
        f0[model::CARRIER + 2] = drive;
        let a0 = model
            .mass
            .clone()
            .cholesky()
            .expect("M is positive definite")
            .solve(&f0);
        let zero = vec![0.0; model.dof];
        kernel.set_state(&mesh_model, &zero, &zero, a0.as_slice());
        Self {
            kernel,
            mesh_model,
            dt: config.dt_s,
            steps_per_sample: config.steps_per_sample().unwrap_or(1),
            sensors: Sensors::new(gs, config.steps_per_sample().unwrap_or(1), config.dt_s),
            chain: gs.daq.is_on().then(|| SampleChain::new(&gs.daq)),
            adc_on: gs.daq.adc.is_some(),
            planets: model.planets,
            monitor: ValidityMonitor::new(
                config.set_speed_rpm,
                0.0,
                gs.mesh.contact.model,
                config.speed_profile.is_some(),
            ),
            profile: config.speed_profile.clone(),
            final_rpm: config.set_speed_rpm,
            watch: DivergenceWatch::new(config.set_speed_rpm),
        }
    }

    /// Judges the run's validity from `analyze_from_s` on (default 0: the whole run);
    /// call before the first sample.
    pub fn judge_from(&mut self, analyze_from_s: f64) {
        self.monitor.restart_from(analyze_from_s);
    }

    /// The run's validity verdict so far (see [`super::validity`]).
    pub fn validity(&self) -> Validity {
        let (counted, lost) = self.kernel.contact_loss();
        self.monitor
            .validity(lost, counted, self.kernel.load_on_since())
    }

    /// Time steps per sensor sample.
    pub fn steps_per_sample(&self) -> u64 {
        self.steps_per_sample
    }

    /// Current time, s.
    pub fn time_s(&self) -> f64 {
        self.kernel.step_count() as f64 * self.dt
    }

    /// The current state.
    pub fn state(&self) -> StateView<'_> {
        StateView {
            time_s: self.time_s(),
            step: self.kernel.step_count(),
            displacement: self.kernel.displacement(),
            velocity: self.kernel.velocity(),
            acceleration: self.kernel.acceleration(),
            load_on_since_s: self.kernel.load_on_since(),
        }
    }

    /// The mesh model (stiffness function, phasing, breakage).
    pub fn mesh_model(&self) -> &MeshModel {
        &self.mesh_model
    }

    /// Every mesh's state (pairs in contact, contact position) at the current
    /// displacement; sun meshes first.
    pub fn mesh_states(&self) -> Vec<MeshState> {
        let q = self.kernel.displacement();
        let spin = |p: usize| q[model::planet(p) + 2];
        let n = self.planets;
        let sun = (0..n).map(|p| self.mesh_model.mesh(MeshKind::Sun, p, spin(p)));
        let ring = (0..n).map(|p| self.mesh_model.mesh(MeshKind::Ring, p, spin(p)));
        sun.chain(ring).collect()
    }

    /// Replaces the state (fixed frame); `acceleration` should satisfy the equations of
    /// motion at that state for a consistent restart.
    pub fn set_state(&mut self, displacement: &[f64], velocity: &[f64], acceleration: &[f64]) {
        self.kernel
            .set_state(&self.mesh_model, displacement, velocity, acceleration);
    }

    /// The sensors' sample at the kernel's current state.
    fn sampled(&self) -> (f64, f64) {
        self.kernel.sample_sensors(&self.sensors)
    }

    /// Makes every sample leave the mesh forces of its state ([`Self::mesh_forces_n`]),
    /// whatever the sampling (the anti-aliased sensors' loop then keeps them every step).
    pub fn keep_mesh_forces(&mut self) {
        self.sensors.keep_forces();
    }

    /// Each mesh's force at the last sample, N (sun–planet 1..N, then ring–planet
    /// 1..N), where [`Self::keep_mesh_forces`] or the transfer path asked for them.
    pub fn mesh_forces_n(&self) -> &[f64] {
        self.kernel.mesh_force()
    }

    /// Sensor values the measurement chain's ADC clipped so far (None: no ADC).
    pub fn clipped_values(&self) -> Option<u64> {
        self.chain
            .as_ref()
            .filter(|_| self.adc_on)
            .map(SampleChain::clipped)
    }

    /// The anti-alias filter's delay, s: the sampled sensor signals lag the state (and the
    /// CSV's other columns) by this much (0 under `point` sampling).
    pub fn sensor_delay_s(&self) -> f64 {
        self.sensors.delay_s(self.dt)
    }

    /// Advances one time step.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.kernel.advance(&self.mesh_model, 1, false)
    }

    /// Advances to the next sensor sample and returns it.
    pub fn next_sample(&mut self) -> Result<Sample, SimError> {
        if self.sensors.every_step() {
            let (q, v) = (self.kernel.displacement(), self.kernel.velocity());
            let th = model::CARRIER + 2;
            self.sensors
                .begin_sample(q[th], v[th], self.steps_per_sample, self.dt);
            self.kernel.advance_sensed(
                &self.mesh_model,
                self.steps_per_sample,
                &mut self.sensors,
            )?;
        } else {
            self.kernel.advance(
                &self.mesh_model,
                self.steps_per_sample,
                self.sensors.needs_forces(),
            )?;
        }
        let sampled = self.sampled();
        let (ring, transfer_path) = match &mut self.chain {
            Some(c) => c.apply(sampled),
            None => sampled,
        };
        self.kernel.count_contact();
        let (q, v, a) = (
            self.kernel.displacement(),
            self.kernel.velocity(),
            self.kernel.acceleration(),
        );
        if !a.iter().chain(q).chain(v).all(|x| x.is_finite()) {
            return Err(SimError::Diverged {
                time_s: self.time_s(),
                step: self.kernel.step_count(),
                cause: self.watch.cause(self.time_s(), |t| {
                    set_rpm_at(&self.profile, self.final_rpm, t)
                }),
            });
        }
        let rpm = 60.0 / std::f64::consts::TAU;
        let k = self.kernel.mesh_stiffness();
        let mut mesh = [0.0; MAX_MESHES];
        mesh[..k.len()].copy_from_slice(k);
        let sample = Sample {
            time_s: self.time_s(),
            signal_m_per_s2: ring,
            transfer_path_m_per_s2: transfer_path,
            carrier_speed_rpm: v[model::CARRIER + 2] * rpm,
            sun_speed_rpm: v[model::SUN + 2] * rpm,
            mesh,
            meshes: k.len(),
        };
        let (profile, final_rpm) = (&self.profile, self.final_rpm);
        self.watch.observe(
            sample.time_s,
            sample.carrier_speed_rpm,
            k.iter().all(|&k| k == 0.0),
            |t| set_rpm_at(profile, final_rpm, t),
        );
        let (counted, lost) = self.kernel.contact_loss();
        // With a profile the monitor judges the speed relative to the set speed reached.
        let mut judged = sample;
        if let Some(p) = &self.profile {
            judged.carrier_speed_rpm *= self.final_rpm / p.rpm_at(sample.time_s);
        }
        self.monitor.observe(
            &judged,
            lost,
            counted,
            self.kernel.load_on_since().is_some(),
        );
        Ok(sample)
    }
}

/// The set speed at `t`, rpm: the profile's, else the constant `final_rpm` (a free
/// function: the divergence watch asks for it while the simulation's watch is borrowed).
fn set_rpm_at(profile: &Option<SpeedProfile>, final_rpm: f64, t: f64) -> f64 {
    profile.as_ref().map_or(final_rpm, |p| p.rpm_at(t))
}
