//! The Newmark step for a model of D = 3(N + 3) degrees of freedom and M = 2N meshes,
//! with both sizes known at compile time (one instance per planet count, 3..=12), so the
//! step loop runs on fixed-size arrays: unrolled, bounds-check free, no allocation.
//!
//! Each step solves [M + dt/2 C + dt²/4 K] a⁺ = F⁺ − C ṽ − K q̃ with K and
//! C = αM + βK evaluated once at the predictor q̃ (model-notes §15). In the carrier frame
//! the matrix is a constant part A0 (mass, bearings, supports) plus M rank-one mesh terms
//! c_k k_j w_j w_jᵀ, so the step uses the precomputed A0⁻¹, Z = A0⁻¹W and G = WᵀZ and a
//! small Sherman–Morrison–Woodbury system (I + S G S) t = S Wᵀ A0⁻¹ b, S = √(c_k k),
//! solved by LDLᵀ.
//!
//! The contact law ([`ContactModel`]) acts on each mesh's compression c_j = −w_j·q̃
//! (carrier frame, at the predictor; the model's mesh vectors are oriented so that the
//! loaded teeth have w·q < 0, i.e. c > 0 in operation): `separation` and `backlash` set
//! k_j to 0 for the step where the teeth are apart (c < 0), and `backlash` shifts the
//! back flank's force by k_j b_j, so the rank-one structure is unchanged. The `linear`
//! law takes the paper's path, operation for operation. Contact loss (the validity
//! verdict's) is counted at the sensor samples, not in the step.

// The step walks several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same unrolled code.
#![allow(clippy::needless_range_loop)]

use nalgebra::DMatrix;

use super::config::{RunConfig, SimError};
use super::model::{self, CENTRAL_TRANSLATIONS, Model};
use super::profile::SpeedProfile;
use super::sensor::{Sensors, StepState};
use crate::gearset::{Contact, ContactModel, GearSet};
use crate::mesh::{MeshModel, ToothMemo};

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
    fn loads_at(&self, t_s: f64) -> (f64, f64, f64) {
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

/// What the simulation needs from a kernel, whatever its sizes.
pub trait Kernel: std::fmt::Debug + Send {
    /// Advances `steps` time steps.
    fn advance(&mut self, mesh: &MeshModel, steps: u64) -> Result<(), SimError>;
    /// Advances `steps` time steps, handing `sensors` every step's state (the
    /// anti-alias filters' input), with the mesh compressions when the transfer path
    /// needs them.
    fn advance_sensed(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        sensors: &mut Sensors,
    ) -> Result<(), SimError>;
    fn displacement(&self) -> &[f64];
    fn velocity(&self) -> &[f64];
    fn acceleration(&self) -> &[f64];
    /// Mesh stiffness used in the last step, N/m (0 where the contact law opened a mesh).
    fn mesh_stiffness(&self) -> &[f64];
    /// Evaluates the compression at the current state and counts, per mesh, whether
    /// teeth that the stiffness function puts in contact are apart (the simulation calls
    /// it once per sensor sample, so the step itself pays nothing for the verdict).
    fn count_contact(&mut self);
    /// (states counted, per mesh the counted states with contact lost).
    fn contact_loss(&self) -> (u64, &[u64]);
    fn step_count(&self) -> u64;
    /// Each mesh's compression c_j = −w_j·q at the current state (carrier frame), m,
    /// into `out[..M]`.
    fn compressions(&self, out: &mut [f64]);
    /// The sun's load torque of Eq. 16 in the last step, N m (0 before t₀).
    fn sun_torque_n_m(&self) -> f64;
    /// t₀ once the load is on, s.
    fn load_on_since(&self) -> Option<f64>;
    fn set_state(&mut self, mesh: &MeshModel, q: &[f64], v: &[f64], a: &[f64]);
}

/// A step's solution y (carrier frame) with Wᵀy₀ and s∘t of its Woodbury solve.
struct Solved<const D: usize, const M: usize> {
    y: [f64; D],
    wy0: [f64; M],
    st: [f64; M],
}

/// The side of its contact law a mesh is on during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Engaged {
    /// Drive flank in contact (always, for the linear law).
    Front,
    /// Teeth apart: no force.
    Open,
    /// Back flank in contact (backlash).
    Back,
}

/// A spring with three entries (a planet bearing), constant stiffness.
#[derive(Debug, Clone, Copy)]
struct Spring3 {
    idx: [usize; 3],
    val: [f64; 3],
    k: f64,
}

/// A mesh direction (seven entries), carrier frame.
#[derive(Debug, Clone, Copy)]
struct MeshVec {
    idx: [usize; 7],
    val: [f64; 7],
}

impl MeshVec {
    #[inline(always)]
    fn dot<const D: usize>(&self, x: &[f64; D]) -> f64 {
        let mut s = 0.0;
        for k in 0..7 {
            s += self.val[k] * x[self.idx[k]];
        }
        s
    }

    #[inline(always)]
    fn axpy<const D: usize>(&self, a: f64, y: &mut [f64; D]) {
        for k in 0..7 {
            y[self.idx[k]] += a * self.val[k];
        }
    }
}

/// The fixed-size kernel.
#[derive(Debug, Clone)]
pub struct Core<const D: usize, const M: usize> {
    p: StepParams,
    c_k: f64,
    mass_diag: [f64; D],
    /// Off-diagonal mass entries (the consistent variant only).
    mass_off: Vec<(usize, usize, f64)>,
    diag_k: [f64; D],
    springs: Vec<Spring3>,
    w: [MeshVec; M],
    /// A0⁻¹ by columns.
    a0_inv_cols: [[f64; D]; D],
    /// Z = A0⁻¹ W by columns.
    z_cols: [[f64; D]; M],
    g: [[f64; M]; M],
    q: [f64; D],
    v: [f64; D],
    a: [f64; D],
    mesh_k: [f64; M],
    /// k_j from the stiffness function alone, before the contact law.
    geometric_k: [f64; M],
    /// Each mesh's tooth numbering between steps (see [`ToothMemo`]).
    tooth_memo: [ToothMemo; M],
    contact: ContactModel,
    /// Backlash b_j per mesh, m.
    backlash: [f64; M],
    loss_counts: [u64; M],
    counted: u64,
    step: u64,
    t0: Option<f64>,
    sun_torque: f64,
    /// (sin, cos) of the last step's predicted carrier angle.
    rotation: (f64, f64),
}

impl<const D: usize, const M: usize> Core<D, M> {
    /// Builds the kernel for `model` (which must have D DOFs and M meshes).
    pub fn new(model: &Model, p: StepParams) -> Self {
        assert_eq!(
            (model.dof, model.mesh_vectors.len()),
            (D, M),
            "kernel sizes"
        );
        let dt = p.dt;
        let c_k = p.beta * dt / 2.0 + dt * dt / 4.0;
        let a_m = 1.0 + p.alpha * dt / 2.0;
        let mut diag_k = [0.0; D];
        let mut springs = Vec::new();
        for s in &model.springs {
            match s.v.len {
                1 => diag_k[s.v.idx[0]] += s.k * s.v.val[0] * s.v.val[0],
                3 => springs.push(Spring3 {
                    idx: [s.v.idx[0], s.v.idx[1], s.v.idx[2]],
                    val: [s.v.val[0], s.v.val[1], s.v.val[2]],
                    k: s.k,
                }),
                n => unreachable!("the model has no {n}-entry supports"),
            }
        }
        let mut w = [MeshVec {
            idx: [0; 7],
            val: [0.0; 7],
        }; M];
        for (dst, v) in w.iter_mut().zip(&model.mesh_vectors) {
            assert_eq!(v.len, 7, "mesh vectors have seven entries");
            dst.idx.copy_from_slice(&v.idx[..7]);
            dst.val.copy_from_slice(&v.val[..7]);
        }
        let k_fixed = model.stiffness_carrier_frame(&[0.0; M]);
        let a0_inv = (&model.mass * a_m + k_fixed * c_k)
            .cholesky()
            .expect("M is positive definite and the supports positive semi-definite")
            .inverse();
        let wd = DMatrix::from_fn(D, M, |i, j| model.mesh_vectors[j].to_dense(D)[i]);
        let z = &a0_inv * &wd;
        let g = wd.transpose() * &z;
        let mut mass_diag = [0.0; D];
        let mut mass_off = Vec::new();
        for i in 0..D {
            for j in 0..D {
                let m = model.mass[(i, j)];
                if i == j {
                    mass_diag[i] = m;
                } else if m != 0.0 {
                    mass_off.push((i, j, m));
                }
            }
        }
        Self {
            c_k,
            mass_diag,
            mass_off,
            diag_k,
            springs,
            w,
            a0_inv_cols: std::array::from_fn(|j| std::array::from_fn(|i| a0_inv[(i, j)])),
            z_cols: std::array::from_fn(|j| std::array::from_fn(|i| z[(i, j)])),
            g: std::array::from_fn(|i| std::array::from_fn(|j| g[(i, j)])),
            q: [0.0; D],
            v: [0.0; D],
            a: [0.0; D],
            mesh_k: [0.0; M],
            geometric_k: [0.0; M],
            tooth_memo: [ToothMemo::EMPTY; M],
            contact: p.contact.model,
            backlash: std::array::from_fn(|j| {
                if j < M / 2 {
                    p.contact.sun_backlash_m
                } else {
                    p.contact.ring_backlash_m
                }
            }),
            loss_counts: [0; M],
            counted: 0,
            t0: (p.reference_speed_rad_s > 0.0).then_some(0.0),
            p,
            step: 0,
            sun_torque: 0.0,
            rotation: (0.0, 1.0),
        }
    }

    /// c_j = −w_j·(T q), T the rotation into the carrier frame of (sin, cos) `rot`.
    #[inline(always)]
    fn compressions_at(&self, (sn, cs): (f64, f64), out: &mut [f64]) {
        let mut qr = self.q;
        for b in CENTRAL_TRANSLATIONS {
            rotate(&mut qr, b, cs, sn);
        }
        for (c, w) in out.iter_mut().zip(&self.w) {
            *c = -w.dot(&qr);
        }
    }

    fn update_mesh(&mut self, mesh: &MeshModel, x: &[f64; D]) {
        let n = M / 2;
        let mut spins = [0.0; M];
        for (p, s) in spins[..n].iter_mut().enumerate() {
            *s = x[model::planet(p) + 2];
        }
        mesh.all_stiffness(&spins[..n], &mut self.geometric_k, &mut self.tooth_memo);
        self.mesh_k = self.geometric_k;
    }

    /// Which side of the contact law a mesh of compression `c` (m) is on.
    #[inline(always)]
    fn engaged(&self, j: usize, c: f64) -> Engaged {
        match self.contact {
            ContactModel::Linear => Engaged::Front,
            _ if c >= 0.0 => Engaged::Front,
            ContactModel::Separation => Engaged::Open,
            ContactModel::Backlash if c >= -self.backlash[j] => Engaged::Open,
            ContactModel::Backlash => Engaged::Back,
        }
    }

    /// The step's solve under `separation`/`backlash`: the contact state of each mesh
    /// from the predictor's compression c_j = −w_j·q̃ (`qr`, carrier frame), then re-solved
    /// while the corrector's compression puts a mesh on another side of its law (an
    /// active-set iteration: switching on the predictor alone lets chattering contacts
    /// gain energy). Each mesh changes state at most once per step, so the loop ends; a
    /// mesh caught between two states keeps its second one. `base` is the right-hand side
    /// without the meshes; the force of mesh j is −k_j w_j (w_j·u + offset_j), the back
    /// flank's offset_j = −b_j.
    fn solve_with_contact(
        &mut self,
        base: &[f64; D],
        qr: &[f64; D],
        u: &[f64; D],
        dt: f64,
    ) -> Result<[f64; D], SimError> {
        let h4 = dt * dt / 4.0;
        let mut state = [Engaged::Front; M];
        let mut wq = [0.0; M];
        for j in 0..M {
            wq[j] = self.w[j].dot(qr);
            state[j] = self.engaged(j, -wq[j]);
        }
        let mut changed = [false; M];
        loop {
            let mut offset = [0.0; M];
            for j in 0..M {
                self.mesh_k[j] = match state[j] {
                    Engaged::Front => self.geometric_k[j],
                    Engaged::Open => 0.0,
                    Engaged::Back => {
                        offset[j] = -self.backlash[j];
                        self.geometric_k[j]
                    }
                };
            }
            let mut rhs = *base;
            for j in 0..M {
                let w = &self.w[j];
                w.axpy(-self.mesh_k[j] * (w.dot(u) + offset[j]), &mut rhs);
            }
            let Solved { y, wy0, st } = self.solve_projected(&rhs, dt)?;
            let mut again = false;
            for j in 0..M {
                // w_j·y = w_j·y₀ − (G (s∘t))_j.
                let mut wy = wy0[j];
                for k in 0..M {
                    wy -= self.g[j][k] * st[k];
                }
                let c = -(wq[j] + h4 * wy);
                let now = self.engaged(j, c);
                if now != state[j] && !changed[j] {
                    state[j] = now;
                    changed[j] = true;
                    again = true;
                }
            }
            if !again {
                return Ok(y);
            }
        }
    }

    /// y = (A0 + Σ c_k k_j w_j w_jᵀ)⁻¹ b with the current mesh stiffness (carrier frame).
    #[inline(always)]
    fn solve(&self, rhs: &[f64; D], dt: f64) -> Result<[f64; D], SimError> {
        self.solve_projected(rhs, dt).map(|r| r.y)
    }

    /// [`Self::solve`], with Wᵀy₀ (y₀ = A0⁻¹b) and s∘t, from which the caller gets Wᵀy =
    /// Wᵀy₀ − G (s∘t) in M² contiguous multiply-adds instead of M gathers.
    #[inline(always)]
    fn solve_projected(&self, rhs: &[f64; D], dt: f64) -> Result<Solved<D, M>, SimError> {
        // y = A0⁻¹ b, column by column (vectorisable).
        let mut y = [0.0; D];
        for (col, &bj) in self.a0_inv_cols.iter().zip(rhs) {
            for i in 0..D {
                y[i] += col[i] * bj;
            }
        }
        // (I + S G S) t = S Wᵀ y, S = √(c_k k): LDLᵀ, no square roots on the chain.
        let mut s = [0.0; M];
        let mut t = [0.0; M];
        let mut wy = [0.0; M];
        for j in 0..M {
            s[j] = (self.c_k * self.mesh_k[j]).sqrt();
            wy[j] = self.w[j].dot(&y);
            t[j] = s[j] * wy[j];
        }
        if !ldlt_solve(&self.g, &s, &mut t) {
            return Err(SimError::Singular {
                time_s: (self.step + 1) as f64 * dt,
                step: self.step + 1,
            });
        }
        let mut st = [0.0; M];
        for j in 0..M {
            st[j] = t[j] * s[j];
        }
        for (col, f) in self.z_cols.iter().zip(&st) {
            for i in 0..D {
                y[i] -= col[i] * f;
            }
        }
        Ok(Solved { y, wy0: wy, st })
    }

    #[inline(always)]
    fn step_once(&mut self, mesh: &MeshModel) -> Result<(), SimError> {
        let p = &self.p;
        let dt = p.dt;
        let (h2, h4) = (dt / 2.0, dt * dt / 4.0);
        let th_c = model::CARRIER + 2;
        // Load switching at the start of the step (Eq. 16), with θ̇_c(t_n).
        let wc = self.v[th_c];
        let (drive, sun_load, omega_set) = p.loads_at(self.step as f64 * dt);
        if self.t0.is_none() && wc + p.reference_speed_rad_s >= omega_set {
            self.t0 = Some(self.step as f64 * dt);
        }
        // −T_s ((w + w₀)² − w₀²)/Ω² = −T_s (w/Ω)((w + 2w₀)/Ω): with w₀ = 0 (a run) the
        // paper's −T_s (θ̇_c/Ω)², with w₀ = Ω its change, free of cancellation.
        let sun_torque = if self.t0.is_some() {
            let r = wc / omega_set;
            let s = (wc + 2.0 * p.reference_speed_rad_s) / omega_set;
            -sun_load * r * s
        } else {
            0.0
        };
        self.sun_torque = sun_torque;
        // Predictor.
        let mut qt = [0.0; D];
        let mut vt = [0.0; D];
        for i in 0..D {
            qt[i] = self.q[i] + dt * self.v[i] + h4 * self.a[i];
            vt[i] = self.v[i] + h2 * self.a[i];
        }
        self.update_mesh(mesh, &qt);
        let p = &self.p;
        // Carrier frame at the predicted carrier angle: qr = T q̃, vr = T ṽ,
        // u = T(q̃ + β ṽ).
        let (sn, cs) = qt[th_c].sin_cos();
        self.rotation = (sn, cs);
        let mut u = [0.0; D];
        let mut vr = vt;
        for i in 0..D {
            u[i] = qt[i] + p.beta * vt[i];
        }
        for b in CENTRAL_TRANSLATIONS {
            rotate(&mut u, b, cs, sn);
            rotate(&mut vr, b, cs, sn);
        }
        // b = F − αM ṽ − K(q̃ + β ṽ), K applied element by element.
        let mut rhs = [0.0; D];
        for i in 0..D {
            rhs[i] = -self.diag_k[i] * u[i] - p.alpha * self.mass_diag[i] * vr[i];
        }
        rhs[th_c] += drive;
        rhs[model::SUN + 2] += sun_torque;
        for &(i, j, m) in &self.mass_off {
            rhs[i] -= p.alpha * m * vr[j];
        }
        for s in &self.springs {
            let f =
                s.k * (s.val[0] * u[s.idx[0]] + s.val[1] * u[s.idx[1]] + s.val[2] * u[s.idx[2]]);
            for k in 0..3 {
                rhs[s.idx[k]] -= f * s.val[k];
            }
        }
        let mut y = if self.contact == ContactModel::Linear {
            for (w, &k) in self.w.iter().zip(&self.mesh_k) {
                w.axpy(-k * w.dot(&u), &mut rhs);
            }
            self.solve(&rhs, dt)?
        } else {
            let mut qr = qt;
            for b in CENTRAL_TRANSLATIONS {
                rotate(&mut qr, b, cs, sn);
            }
            self.solve_with_contact(&rhs, &qr, &u, dt)?
        };
        for b in CENTRAL_TRANSLATIONS {
            rotate(&mut y, b, cs, -sn);
        }
        // Corrector.
        for i in 0..D {
            self.a[i] = y[i];
            self.q[i] = qt[i] + h4 * y[i];
            self.v[i] = vt[i] + h2 * y[i];
        }
        self.step += 1;
        Ok(())
    }
}

impl<const D: usize, const M: usize> Kernel for Core<D, M> {
    fn advance(&mut self, mesh: &MeshModel, steps: u64) -> Result<(), SimError> {
        for _ in 0..steps {
            self.step_once(mesh)?;
        }
        Ok(())
    }

    fn advance_sensed(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        sensors: &mut Sensors,
    ) -> Result<(), SimError> {
        let mut c = [0.0; M];
        let compress = sensors.needs_compression();
        for _ in 0..steps {
            self.step_once(mesh)?;
            if compress {
                self.compressions_at(self.rotation, &mut c);
            }
            sensors.push(&StepState {
                displacement: &self.q,
                acceleration: &self.a,
                mesh_stiffness_n_per_m: &self.mesh_k,
                compression_m: &c,
                sun_torque_n_m: self.sun_torque,
            });
        }
        Ok(())
    }

    fn displacement(&self) -> &[f64] {
        &self.q
    }

    fn velocity(&self) -> &[f64] {
        &self.v
    }

    fn acceleration(&self) -> &[f64] {
        &self.a
    }

    fn mesh_stiffness(&self) -> &[f64] {
        &self.mesh_k
    }

    fn count_contact(&mut self) {
        let mut c = [0.0; M];
        self.compressions_at(self.q[model::CARRIER + 2].sin_cos(), &mut c);
        for j in 0..M {
            self.loss_counts[j] += u64::from(c[j] < 0.0 && self.geometric_k[j] > 0.0);
        }
        self.counted += 1;
    }

    fn compressions(&self, out: &mut [f64]) {
        // The last step's rotation (its predicted carrier angle, h²/4 θ̈ ≈ 1e-12 rad from
        // the corrected one) saves a sine and a cosine per step.
        self.compressions_at(self.rotation, out);
    }

    fn sun_torque_n_m(&self) -> f64 {
        self.sun_torque
    }

    fn contact_loss(&self) -> (u64, &[u64]) {
        (self.counted, &self.loss_counts)
    }

    fn step_count(&self) -> u64 {
        self.step
    }

    fn load_on_since(&self) -> Option<f64> {
        self.t0
    }

    fn set_state(&mut self, mesh: &MeshModel, q: &[f64], v: &[f64], a: &[f64]) {
        self.q.copy_from_slice(q);
        self.rotation = self.q[model::CARRIER + 2].sin_cos();
        self.v.copy_from_slice(v);
        self.a.copy_from_slice(a);
        let q = self.q;
        self.update_mesh(mesh, &q);
    }
}

/// Solves (I + S G S) t = rhs in place by LDLᵀ (the matrix is symmetric positive
/// definite: G is a Gram matrix and S ≥ 0). Returns false if a pivot is not positive.
#[inline(always)]
fn ldlt_solve<const M: usize>(g: &[[f64; M]; M], s: &[f64; M], t: &mut [f64; M]) -> bool {
    let mut l = [[0.0; M]; M];
    let mut d = [0.0; M];
    let mut d_inv = [0.0; M];
    for j in 0..M {
        let mut dj = 1.0 + s[j] * g[j][j] * s[j];
        for k in 0..j {
            dj -= l[j][k] * l[j][k] * d[k];
        }
        if !(dj > 0.0 && dj.is_finite()) {
            return false;
        }
        d[j] = dj;
        d_inv[j] = 1.0 / dj;
        for i in j + 1..M {
            let mut x = s[i] * g[i][j] * s[j];
            for k in 0..j {
                x -= l[i][k] * l[j][k] * d[k];
            }
            l[i][j] = x * d_inv[j];
        }
    }
    for i in 0..M {
        for k in 0..i {
            t[i] -= l[i][k] * t[k];
        }
    }
    for i in 0..M {
        t[i] *= d_inv[i];
    }
    for i in (0..M).rev() {
        for k in i + 1..M {
            t[i] -= l[k][i] * t[k];
        }
    }
    true
}

/// Rotates the (x, y) pair at `b` by −Θ when s = sin Θ, c = cos Θ:
/// x' = c x + s y, y' = −s x + c y.
#[inline(always)]
fn rotate<const D: usize>(x: &mut [f64; D], b: usize, c: f64, s: f64) {
    let (px, py) = (x[b], x[b + 1]);
    x[b] = c * px + s * py;
    x[b + 1] = -s * px + c * py;
}

/// A kernel for a model with `planets` planets (3..=12).
pub fn for_model(model: &Model, p: StepParams) -> Box<dyn Kernel> {
    macro_rules! dispatch {
        ($($n:literal),*) => {
            match model.planets {
                $($n => Box::new(Core::<{ 3 * $n + 9 }, { 2 * $n }>::new(model, p)),)*
                n => unreachable!("presets allow 3..=12 planets, got {n}"),
            }
        };
    }
    dispatch!(3, 4, 5, 6, 7, 8, 9, 10, 11, 12)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ldlt_solves_the_smw_system() {
        // G = [[2, 1], [1, 3]], S = diag(1, 2): H = [[3, 2], [2, 13]]; H x = [5, 15] → x = [1, 1].
        let g = [[2.0, 1.0], [1.0, 3.0]];
        let mut t = [5.0, 15.0];
        assert!(ldlt_solve(&g, &[1.0, 2.0], &mut t));
        assert!(
            (t[0] - 1.0).abs() < 1e-14 && (t[1] - 1.0).abs() < 1e-14,
            "{t:?}"
        );
    }
}
