//! The implicit Newmark stepper (γ = ½, β = ¼) of model-notes §11 and §15, and the
//! virtual ring sensor of Eq. 18.
//!
//! Each step solves [M + dt/2 C + dt²/4 K] a⁺ = F⁺ − C ṽ − K q̃ with K and
//! C = αM + βK evaluated once at the predictor q̃. In the carrier frame the matrix is a
//! constant part A0 (mass, bearings, supports) plus 2N rank-one mesh terms, so the step
//! solves it with a precomputed A0⁻¹ and a small Sherman–Morrison–Woodbury system
//! (2N × 2N Cholesky). Nothing is allocated in the step loop.

use nalgebra::DMatrix;

use super::config::{RunConfig, SimError};
use super::linalg::{SparseRows, cholesky_solve};
use super::model::{self, CENTRAL_TRANSLATIONS, Model, SparseVec, Spring};
use crate::gearset::GearSet;
use crate::mesh::{MeshKind, MeshModel, MeshState};

/// The largest number of meshes a [`Sample`] carries (2 × 12 planets).
pub const MAX_MESHES: usize = 24;

/// One sensor sample, with the quantities the plots and outputs need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time of the sample, s.
    pub time_s: f64,
    /// Eq. 18: s = ü_rY + r_r θ̈_rZ, m/s².
    pub signal_m_per_s2: f64,
    /// θ̇_c, rpm.
    pub carrier_speed_rpm: f64,
    /// Absolute sun speed θ̇_s, rpm.
    pub sun_speed_rpm: f64,
    mesh: [f64; MAX_MESHES],
    meshes: usize,
}

impl Sample {
    /// Mesh stiffness used in the step that produced this sample, N/m: sun–planet
    /// 1..N, then ring–planet 1..N.
    pub fn mesh_stiffness_n_per_m(&self) -> &[f64] {
        &self.mesh[..self.meshes]
    }
}

/// The state of the simulation, fixed-frame coordinates (see [`model`] for the layout).
#[derive(Debug, Clone, Copy)]
pub struct StateView<'a> {
    pub time_s: f64,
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

/// A simulation run: parameters, constant operators and state.
#[derive(Debug, Clone)]
pub struct Simulation {
    meshes: usize,
    dt: f64,
    steps_per_sample: u64,
    alpha: f64,
    beta: f64,
    c_k: f64,
    mass: Vec<(usize, usize, f64)>,
    diag_k: Vec<f64>,
    springs: Vec<Spring>,
    mesh_w: Vec<SparseVec>,
    a0_inv: SparseRows,
    z: SparseRows,
    g: Vec<f64>,
    mesh_model: MeshModel,
    drive_torque_n_m: f64,
    sun_load_n_m: f64,
    omega_set: f64,
    sensor_radius_m: f64,
    // State, fixed frame.
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    step: u64,
    t0: Option<f64>,
    mesh_k: Vec<f64>,
    // Scratch.
    qt: Vec<f64>,
    vt: Vec<f64>,
    u: Vec<f64>,
    vr: Vec<f64>,
    b: Vec<f64>,
    y: Vec<f64>,
    s: Vec<f64>,
    h: Vec<f64>,
    spins: Vec<f64>,
}

impl Simulation {
    /// Builds a run of `gs` from rest (q = q̇ = 0, a₀ = M⁻¹F(0)). `config` must have
    /// passed [`RunConfig::validate`].
    pub fn new(gs: &GearSet, config: &RunConfig) -> Self {
        let model = Model::new(gs, gs.mass_matrix);
        let dof = model.dof;
        let dt = config.dt_s;
        let (alpha, beta) = (gs.damping.alpha_per_s, gs.damping.beta_s);
        let c_k = beta * dt / 2.0 + dt * dt / 4.0;
        let a_m = 1.0 + alpha * dt / 2.0;

        let mut diag_k = vec![0.0; dof];
        let mut springs = Vec::new();
        for s in &model.springs {
            if s.v.len == 1 {
                diag_k[s.v.idx[0]] += s.k * s.v.val[0] * s.v.val[0];
            } else {
                springs.push(*s);
            }
        }
        let k_fixed = model.stiffness_carrier_frame(&vec![0.0; model.mesh_vectors.len()]);
        let a0 = &model.mass * a_m + k_fixed * c_k;
        let a0_inv = a0
            .cholesky()
            .expect("M is positive definite and the supports positive semi-definite")
            .inverse();
        let meshes = model.mesh_vectors.len();
        let w = DMatrix::from_fn(dof, meshes, |i, j| model.mesh_vectors[j].to_dense(dof)[i]);
        let z = &a0_inv * &w;
        let g = w.transpose() * &z;
        let mass: Vec<_> = (0..dof)
            .flat_map(|i| (0..dof).map(move |j| (i, j)))
            .filter_map(|(i, j)| {
                let x = model.mass[(i, j)];
                (x != 0.0).then_some((i, j, x))
            })
            .collect();

        let drive = gs.drive_torque_n_m_per_rpm * config.set_speed_rpm;
        let mut sim = Self {
            meshes,
            dt,
            steps_per_sample: config.steps_per_sample().unwrap_or(1),
            alpha,
            beta,
            c_k,
            mass,
            diag_k,
            springs,
            mesh_w: model.mesh_vectors.clone(),
            a0_inv: SparseRows::from_dense(&a0_inv),
            z: SparseRows::from_dense(&z),
            g: g.transpose().as_slice().to_vec(),
            mesh_model: MeshModel::new(gs, config.breakage),
            drive_torque_n_m: drive,
            sun_load_n_m: drive / gs.load_ratio,
            omega_set: config.set_speed_rpm * std::f64::consts::TAU / 60.0,
            sensor_radius_m: gs.sensor_radius_m,
            q: vec![0.0; dof],
            v: vec![0.0; dof],
            a: vec![0.0; dof],
            step: 0,
            t0: None,
            mesh_k: vec![0.0; meshes],
            qt: vec![0.0; dof],
            vt: vec![0.0; dof],
            u: vec![0.0; dof],
            vr: vec![0.0; dof],
            b: vec![0.0; dof],
            y: vec![0.0; dof],
            s: vec![0.0; meshes],
            h: vec![0.0; meshes * meshes],
            spins: vec![0.0; model.planets],
        };
        // a₀ = M⁻¹ F(0): only the drive torque acts at rest.
        let mut f0 = nalgebra::DVector::zeros(dof);
        f0[model::CARRIER + 2] = drive;
        let a0 = model
            .mass
            .clone()
            .cholesky()
            .expect("M is positive definite")
            .solve(&f0);
        sim.a.copy_from_slice(a0.as_slice());
        sim.update_mesh_stiffness_from(StateSource::Displacement);
        sim
    }

    /// Time steps per sensor sample.
    pub fn steps_per_sample(&self) -> u64 {
        self.steps_per_sample
    }

    /// Current time, s.
    pub fn time_s(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The current state.
    pub fn state(&self) -> StateView<'_> {
        StateView {
            time_s: self.time_s(),
            step: self.step,
            displacement: &self.q,
            velocity: &self.v,
            acceleration: &self.a,
            load_on_since_s: self.t0,
        }
    }

    /// The mesh model (stiffness function, phasing, breakage).
    pub fn mesh_model(&self) -> &MeshModel {
        &self.mesh_model
    }

    /// Every mesh's state (pairs in contact, contact position) at the current
    /// displacement; sun meshes first.
    pub fn mesh_states(&self) -> Vec<MeshState> {
        let n = self.spins.len();
        let spin = |p: usize| self.q[model::planet(p) + 2];
        let sun = (0..n).map(|p| self.mesh_model.mesh(MeshKind::Sun, p, spin(p)));
        let ring = (0..n).map(|p| self.mesh_model.mesh(MeshKind::Ring, p, spin(p)));
        sun.chain(ring).collect()
    }

    /// Replaces the state (fixed frame); `acceleration` should satisfy the equations of
    /// motion at that state for a consistent restart.
    pub fn set_state(&mut self, displacement: &[f64], velocity: &[f64], acceleration: &[f64]) {
        self.q.copy_from_slice(displacement);
        self.v.copy_from_slice(velocity);
        self.a.copy_from_slice(acceleration);
        self.update_mesh_stiffness_from(StateSource::Displacement);
    }

    fn update_mesh_stiffness_from(&mut self, src: StateSource) {
        let x = match src {
            StateSource::Displacement => &self.q,
            StateSource::Predictor => &self.qt,
        };
        for (p, s) in self.spins.iter_mut().enumerate() {
            *s = x[model::planet(p) + 2];
        }
        self.mesh_model.all_stiffness(&self.spins, &mut self.mesh_k);
    }

    /// Advances one time step.
    #[inline]
    pub fn step(&mut self) -> Result<(), SimError> {
        let dt = self.dt;
        let (h2, h4) = (dt / 2.0, dt * dt / 4.0);
        let th_c = model::CARRIER + 2;
        // Load switching at the start of the step (Eq. 16), with θ̇_c(t_n).
        let wc = self.v[th_c];
        if self.t0.is_none() && wc >= self.omega_set {
            self.t0 = Some(self.time_s());
        }
        let sun_torque = if self.t0.is_some() {
            let r = wc / self.omega_set;
            -self.sun_load_n_m * r * r
        } else {
            0.0
        };
        // Predictor.
        for ((qt, vt), ((q, v), a)) in self
            .qt
            .iter_mut()
            .zip(&mut self.vt)
            .zip(self.q.iter().zip(&self.v).zip(&self.a))
        {
            *qt = q + dt * v + h4 * a;
            *vt = v + h2 * a;
        }
        self.update_mesh_stiffness_from(StateSource::Predictor);
        // Carrier frame at the predicted carrier angle: u = T(q̃ + β ṽ), vr = T ṽ.
        let (sn, cs) = self.qt[th_c].sin_cos();
        let beta = self.beta;
        for ((u, vr), (qt, vt)) in self
            .u
            .iter_mut()
            .zip(&mut self.vr)
            .zip(self.qt.iter().zip(&self.vt))
        {
            *u = qt + beta * vt;
            *vr = *vt;
        }
        for b in CENTRAL_TRANSLATIONS {
            rotate_into(&mut self.u, b, cs, sn);
            rotate_into(&mut self.vr, b, cs, sn);
        }
        // Right-hand side b = F − αM ṽ − K(q̃ + β ṽ), K applied element by element.
        for ((b, k), u) in self.b.iter_mut().zip(&self.diag_k).zip(&self.u) {
            *b = -k * u;
        }
        self.b[th_c] += self.drive_torque_n_m;
        self.b[model::SUN + 2] += sun_torque;
        for &(i, j, m) in &self.mass {
            self.b[i] -= self.alpha * m * self.vr[j];
        }
        for s in &self.springs {
            let f = s.k * s.v.dot(&self.u);
            s.v.axpy(-f, &mut self.b);
        }
        for (w, &k) in self.mesh_w.iter().zip(&self.mesh_k) {
            let f = k * w.dot(&self.u);
            w.axpy(-f, &mut self.b);
        }
        // Solve (A0 + W D Wᵀ) a = b, D = c_k diag(k): y = A0⁻¹ b,
        // (I + S G S) t = S Wᵀ y with S = √D, a = y − Z S t.
        self.a0_inv.mul(&self.b, &mut self.y);
        let m = self.meshes;
        for j in 0..m {
            self.s[j] = (self.c_k * self.mesh_k[j]).sqrt();
        }
        for i in 0..m {
            for j in 0..m {
                self.h[i * m + j] = self.s[i] * self.g[i * m + j] * self.s[j];
            }
            self.h[i * m + i] += 1.0;
        }
        let mut t = [0.0; MAX_MESHES];
        for (j, w) in self.mesh_w.iter().enumerate() {
            t[j] = self.s[j] * w.dot(&self.y);
        }
        if !cholesky_solve(&mut self.h, &mut t[..m], m) {
            return Err(SimError::Singular {
                time_s: self.time_s() + dt,
                step: self.step + 1,
            });
        }
        for (tj, sj) in t[..m].iter_mut().zip(&self.s) {
            *tj *= sj;
        }
        self.z.mul_sub(&t[..m], &mut self.y);
        for b in CENTRAL_TRANSLATIONS {
            rotate_into(&mut self.y, b, cs, -sn);
        }
        // Corrector.
        for ((a, (q, v)), (y, (qt, vt))) in self
            .a
            .iter_mut()
            .zip(self.q.iter_mut().zip(&mut self.v))
            .zip(self.y.iter().zip(self.qt.iter().zip(&self.vt)))
        {
            *a = *y;
            *q = qt + h4 * y;
            *v = vt + h2 * y;
        }
        self.step += 1;
        Ok(())
    }

    /// Advances to the next sensor sample and returns it.
    pub fn next_sample(&mut self) -> Result<Sample, SimError> {
        for _ in 0..self.steps_per_sample {
            self.step()?;
        }
        let finite = self
            .a
            .iter()
            .chain(&self.q)
            .chain(&self.v)
            .all(|x| x.is_finite());
        if !finite {
            return Err(SimError::Diverged {
                time_s: self.time_s(),
                step: self.step,
            });
        }
        let rpm = 60.0 / std::f64::consts::TAU;
        let mut mesh = [0.0; MAX_MESHES];
        mesh[..self.meshes].copy_from_slice(&self.mesh_k);
        Ok(Sample {
            time_s: self.time_s(),
            signal_m_per_s2: self.a[model::RING + 1]
                + self.sensor_radius_m * self.a[model::RING + 2],
            carrier_speed_rpm: self.v[model::CARRIER + 2] * rpm,
            sun_speed_rpm: self.v[model::SUN + 2] * rpm,
            mesh,
            meshes: self.meshes,
        })
    }
}

#[derive(Clone, Copy)]
enum StateSource {
    Displacement,
    Predictor,
}

/// Rotates the (x, y) pair at `b` by the angle whose cosine and sine are `c`, `−s`
/// (i.e. by −Θ when s = sin Θ): x' = c x + s y, y' = −s x + c y.
#[inline]
fn rotate_into(x: &mut [f64], b: usize, c: f64, s: f64) {
    let (px, py) = (x[b], x[b + 1]);
    x[b] = c * px + s * py;
    x[b + 1] = -s * px + c * py;
}
