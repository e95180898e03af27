//! The Newmark step for a model of D = 3(N + 3) degrees of freedom and M = 2N meshes,
//! with both sizes known at compile time (one instance per planet count, 3..=12), so the
//! step loop runs on fixed-size arrays: unrolled, bounds-check free, no allocation.
//!
//! Each step solves [M + dt/2 C + dt²/4 K] a⁺ = F⁺ − C ṽ − K q̃ with K and
//! C = αM + βK evaluated once at the predictor q̃ (readings §15). In the carrier frame
//! the matrix is a constant part A0 (mass, bearings, supports) plus M rank-one mesh terms
//! c_k k_j w_j w_jᵀ, so the step uses the precomputed A0⁻¹, Z = A0⁻¹W and G = WᵀZ and a
//! small Sherman–Morrison–Woodbury system (C⁻¹ + G) g = Wᵀ A0⁻¹ b0 + (Wᵀu + offset)/c_k,
//! C = diag(c_k k), whose solution g is the meshes' forces ([`capacitance`]), solved by
//! Gaussian elimination (symmetric positive definite: no pivoting). The rotation
//! into the carrier frame at each step's predicted carrier angle is turned from the last
//! step's ([`rotation`]: within 1e-14 of `sin_cos`, exact every 65th step).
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

#[macro_use]
mod law;

mod api;
mod assemble;
mod capacitance;
mod contact;
mod dispatch;
#[cfg(test)]
mod fixture;
mod forces;
mod friction;
mod layout;
mod params;
mod rotation;

use super::config::SimError;
use super::model::{self, CENTRAL_TRANSLATIONS, Model};
use super::sensor::Sensors;
use crate::gearset::ContactModel;
use crate::mesh::{ExcitationMemos, FrictionMemos, MeshMemos, MeshModel, Positions, RealismMemos};
use contact::Projected;
use law::{ANY_LAW, BACKLASH, LINEAR, SEPARATION};
use layout::{Bearing, MeshVecs, StateVec, bearing_dof, rotate};
pub use params::StepParams;
use rotation::CarrierRotation;

/// What the simulation needs from a kernel, whatever its sizes.
pub trait Kernel: std::fmt::Debug + Send {
    /// Advances `steps` time steps; with `forces_at_end` the last one also leaves its
    /// mesh forces for [`Self::sample_sensors`] (the transfer path's point sample).
    fn advance(
        &mut self,
        mesh: &MeshModel,
        steps: u64,
        forces_at_end: bool,
    ) -> Result<(), SimError>;
    /// Advances `steps` time steps, handing `sensors` every step's state (the
    /// anti-alias filters' input), with the mesh forces the transfer path reads.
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
    /// Each mesh's force at the end of the last advance that asked for it
    /// (`forces_at_end`, or a sensed advance whose sensors read forces), N.
    fn mesh_force(&self) -> &[f64];
    /// Evaluates the compression at the current state and counts, per mesh, whether
    /// teeth that the stiffness function puts in contact are apart (the simulation calls
    /// it once per sensor sample, so the step itself pays nothing for the verdict).
    fn count_contact(&mut self);
    /// (states counted, per mesh the counted states with contact lost).
    fn contact_loss(&self) -> (u64, &[u64]);
    fn step_count(&self) -> u64;
    /// The sensors' (ring, transfer-path) values at the current state (see
    /// [`Sensors::sample`]), with the mesh forces the transfer path reads.
    fn sample_sensors(&self, sensors: &Sensors) -> (f64, f64);
    /// t₀ once the load is on, s.
    fn load_on_since(&self) -> Option<f64>;
    fn set_state(&mut self, mesh: &MeshModel, q: &[f64], v: &[f64], a: &[f64]);
}

/// The ring's and sun's coordinates (x, y, θ each): in A0 (mass and supports, no mesh)
/// each is coupled to no other coordinate.
const DECOUPLED: std::ops::Range<usize> = model::RING..model::SUN + 3;

/// The coordinate of the `c`-th coupled coordinate (the carrier's and planets', in order:
/// every coordinate outside [`DECOUPLED`]).
#[inline(always)]
const fn coupled(c: usize) -> usize {
    if c < DECOUPLED.start {
        c
    } else {
        c + (DECOUPLED.end - DECOUPLED.start)
    }
}

/// The fixed-size kernel.
#[derive(Debug, Clone)]
pub struct Core<const D: usize, const M: usize> {
    p: StepParams,
    c_k: f64,
    /// 1/c_k, s⁻² (c_k = β dt/2 + dt²/4; the loads' term of the capacitance system).
    inv_c_k: f64,
    /// α m_ii (Rayleigh's mass-proportional damping, diagonal), as the step multiplies it.
    alpha_mass_diag: [f64; D],
    /// Off-diagonal mass entries (the consistent variant only).
    mass_off: Vec<(usize, usize, f64)>,
    /// −k_ii of the single-entry supports.
    neg_diag_k: [f64; D],
    /// The planet bearings' springs, in the model's order (two a planet, see
    /// [`bearing_dof`]); none where the preset's planet bearings have no stiffness.
    bearings: Option<[Bearing; M]>,
    /// The mesh directions, transposed (the products of all meshes in lockstep).
    wt: MeshVecs<M>,
    /// A0⁻¹'s coupled block by columns, both indices in [`coupled`] order: column c,
    /// entries 0..D − 6 (the rest are zero). Its decoupled coordinates have only their
    /// diagonal entry, in `a0_inv_diag`.
    a0_inv_coupled: [[f64; D]; D],
    /// A0⁻¹'s diagonal (read for the [`DECOUPLED`] coordinates).
    a0_inv_diag: [f64; D],
    /// Z = A0⁻¹ W by columns.
    z_cols: [[f64; D]; M],
    /// G = WᵀZ by columns (`g_cols[k][i]` = G_ik; G is symmetric but not bit for bit).
    g_cols: [[f64; M]; M],
    q: StateVec<D>,
    v: StateVec<D>,
    a: StateVec<D>,
    mesh_k: [f64; M],
    /// Each mesh's force at the last step's new state, N, positive pressing the drive
    /// flanks together: F_j = k_j (δ_j + β δ̇_j + offset_j), the spring's and Rayleigh's
    /// stiffness-proportional damping force (mesh damping β k_j) with the step's k_j,
    /// δ_j = −w_j·(T q⁺) and δ̇_j = −w_j·(T v⁺) in the carrier frame of the step's
    /// predicted angle, offset_j = b_j on a back flank under `backlash`, else 0. This is
    /// the force of the discrete equation of motion, M a⁺ + C v⁺ + K q⁺ = F (Newmark's
    /// corrector: q⁺ = q̃ + dt²/4 a⁺, v⁺ = ṽ + dt/2 a⁺): −g of the step's capacitance
    /// system, no extra dot product ([`forces`] derives it). Written only by steps with
    /// `FORCES`.
    mesh_force: [f64; M],
    /// k_j from the stiffness function alone, before the contact law.
    geometric_k: [f64; M],
    /// e_j, the manufacturing errors' excitation of each mesh at the step's predictor, m
    /// (compression added: c_j = −w_j·q + e_j); +0 where the gear set has none, which
    /// leaves every difference it enters bit for bit as it was (x − 0 = x).
    excitation_m: [f64; M],
    /// The meshes' tooth numbering between steps (see [`MeshMemos`]).
    tooth_memo: MeshMemos<M>,
    /// Each mesh's excitation line between table samples, kept between steps (see
    /// [`ExcitationMemos`]).
    excitation_memo: ExcitationMemos<M>,
    /// Tooth friction's numbers S, C, P of each mesh at the step's predictor (see
    /// `mesh::FrictionTables`; written where the gear set has friction).
    friction_lanes: [[f64; M]; 3],
    /// Each mesh's friction lines between table samples.
    friction_memo: FrictionMemos<M>,
    /// Both kinds of lines, where errors and friction share one lookup.
    realism_memo: RealismMemos<M>,
    /// The model's friction directions, transposed (`friction_dirs[k][j]`: entry k of
    /// mesh j, see `Model::friction_directions`).
    friction_dirs: [[f64; M]; 4],
    contact: ContactModel,
    /// Backlash b_j per mesh, m.
    backlash: [f64; M],
    loss_counts: [u64; M],
    counted: u64,
    step: u64,
    t0: Option<f64>,
    sun_torque: f64,
    /// (sin, cos) of the last step's predicted carrier angle, carried from step to step.
    rotation: CarrierRotation,
    /// Whether the step loop runs its AVX2 build (the CPU has AVX2; x86-64 only).
    avx2: bool,
}

impl<const D: usize, const M: usize> Core<D, M> {
    /// w_j·(T x) for every mesh, T the rotation into the carrier frame of (sin, cos)
    /// `rot`. Only the sun's and the ring's translations are rotated: the carrier's are in
    /// no mesh direction.
    #[inline(always)]
    fn projections_at(&self, x: &[f64; D], (sn, cs): (f64, f64)) -> [f64; M] {
        let mut xr = *x;
        for b in [model::RING, model::SUN] {
            rotate(&mut xr, b, cs, sn);
        }
        self.wt.dots(&xr)
    }

    /// The stiffness function's k_j at `x` into `geometric_k` (the step copies it to
    /// `mesh_k` under the linear law at its end, the contact laws' solve sets `mesh_k`).
    /// Inlined, so that the step loop's AVX2 build evaluates the meshes' lanes 4 wide.
    /// With `EXCITED` (the gear set has manufacturing errors or friction,
    /// [`MeshModel::has_realism`]) also each mesh's excitation into `excitation_m` and its
    /// friction numbers into `friction_lanes`, where the gear set has them.
    #[inline(always)]
    fn update_mesh<const EXCITED: bool>(&mut self, mesh: &MeshModel, x: &[f64; D]) {
        // Mesh j's planet is j mod N (the sun's meshes, then the ring's).
        let spins: [f64; M] = std::array::from_fn(|j| x[model::planet(j % (M / 2)) + 2]);
        let gamma = mesh.all_stiffness_lanes(&spins, &mut self.geometric_k, &mut self.tooth_memo);
        if !EXCITED {
            return;
        }
        // The contact positions the stiffness lanes found, else from the spins.
        let at = match &gamma {
            Some(g) => Positions::Gamma(g),
            None => Positions::Spins(&spins),
        };
        // Errors and friction together: one lookup (a third of their lanes' cost).
        if mesh.realism_lanes(
            at,
            &mut self.realism_memo,
            &mut self.excitation_m,
            &mut self.friction_lanes,
        ) {
            return;
        }
        if let Some(ex) = mesh.excitation() {
            ex.lanes(at, &mut self.excitation_memo, &mut self.excitation_m);
        }
        if let Some(fr) = mesh.friction() {
            fr.lanes(at, &mut self.friction_memo, &mut self.friction_lanes);
        }
    }

    /// `x` − e_j lane by lane with `EXCITED` (else `x`): a projection w_j·x turned into
    /// minus the compression with the excitation (w_j·x − e_j). A gear set without errors
    /// steps without it (the loop compiled without: the subtraction of zeros and the test
    /// for an excitation cost ≈ 25 instructions a step, callgrind).
    #[inline(always)]
    fn less_excitation<const EXCITED: bool>(&self, x: [f64; M]) -> [f64; M] {
        if EXCITED {
            std::array::from_fn(|j| x[j] - self.excitation_m[j])
        } else {
            x
        }
    }

    /// One step under the contact law `LAW` (`self.contact`'s code, see `by_law!`, or
    /// [`ANY_LAW`]); with
    /// `FORCES` it also leaves the mesh forces of its new state in `mesh_force` (see
    /// [`forces`]), which the other steps do not pay for.
    /// With `EXCITED`, the meshes' loads take the manufacturing errors' excitation and the
    /// load vector tooth friction's forces ([`friction`]), where the gear set has them.
    #[inline(always)]
    fn step_once<const FORCES: bool, const LAW: u8, const EXCITED: bool>(
        &mut self,
        mesh: &MeshModel,
    ) -> Result<(), SimError> {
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
        self.update_mesh::<EXCITED>(mesh, &qt);
        let p = &self.p;
        // Carrier frame at the predicted carrier angle: qr = T q̃, vr = T ṽ,
        // u = T(q̃ + β ṽ).
        let (sn, cs) = self.rotation.advance(qt[th_c]);
        let linear = LAW == LINEAR || (LAW == ANY_LAW && self.contact == ContactModel::Linear);
        // The contact laws' W(T q̃) while q̃ is in registers (see `solve_with_contact`;
        // the sensed loop's out-of-line iteration forms its own).
        let wq = if LAW == SEPARATION || LAW == BACKLASH {
            self.less_excitation::<EXCITED>(self.projections_at(&qt, (sn, cs)))
        } else {
            [0.0; M]
        };
        let mut u = [0.0; D];
        let mut vr = vt;
        for i in 0..D {
            u[i] = qt[i] + p.beta * vt[i];
        }
        for b in CENTRAL_TRANSLATIONS {
            rotate(&mut u, b, cs, sn);
            rotate(&mut vr, b, cs, sn);
        }
        // b0 = F − αM ṽ − K0(q̃ + β ṽ), K0 (no meshes) applied element by element.
        let mut rhs = [0.0; D];
        for i in 0..D {
            rhs[i] = self.neg_diag_k[i] * u[i] - self.alpha_mass_diag[i] * vr[i];
        }
        rhs[th_c] += drive;
        rhs[model::SUN + 2] += sun_torque;
        // The carrier's x and y entries in locals, formed as the loop above forms them and
        // updated in the same order (the same bits): read back from `rhs` as a pair, they
        // spanned two of its stores, a failed store-to-load forward (perf: ≈ 6–12 % of
        // the step's cycles on that line).
        let (cx, cy) = (model::CARRIER, model::CARRIER + 1);
        let [mut rhs_x, mut rhs_y] =
            [cx, cy].map(|i| self.neg_diag_k[i] * u[i] - self.alpha_mass_diag[i] * vr[i]);
        for &(i, j, m) in &self.mass_off {
            let f = p.alpha * m * vr[j];
            match i {
                _ if i == cx => rhs_x -= f,
                _ if i == cy => rhs_y -= f,
                _ => rhs[i] -= f,
            }
        }
        for (n, s) in self.bearings.iter().flatten().enumerate() {
            let i = bearing_dof(n);
            let f = s.k * (s.val[0] * u[cx] + s.val[1] * u[cy] + s.val[2] * u[i]);
            rhs_x -= f * s.val[0];
            rhs_y -= f * s.val[1];
            rhs[i] -= f * s.val[2];
        }
        (rhs[cx], rhs[cy]) = (rhs_x, rhs_y);
        // With errors or friction, W u (less e) is formed before b0 is complete: friction's
        // forces take the meshes' normal forces from it. The plain loop forms it after the
        // free solve, as before (an `Option` of it across the solve cost ≈ 30 instructions
        // a step, forming it first in the plain loop ≈ 5, callgrind).
        let early_wu = if EXCITED {
            let wu = self.less_excitation::<EXCITED>(self.wt.dots(&u));
            if mesh.friction().is_some() {
                self.add_friction::<LAW>(&wu, &mut rhs);
            }
            wu
        } else {
            [0.0; M]
        };
        let y0 = self.solve_free(&rhs);
        let wy0 = self.wt.dots(&y0);
        let wu = if EXCITED { early_wu } else { self.wt.dots(&u) };
        let g = if linear {
            let mut g = [0.0; M];
            self.solve_meshes(&self.factor_mesh(&self.geometric_k), &wy0, &wu, dt, &mut g)?;
            g
        } else {
            let at = Projected {
                wy0: &wy0,
                wu: &wu,
                dt,
            };
            if LAW == ANY_LAW {
                self.solve_with_contact_out_of_line::<EXCITED>(&at, (&qt, (sn, cs)))?
            } else {
                let mut g = [0.0; M];
                self.solve_with_contact::<LAW>(&at, &wq, &mut g)?;
                g
            }
        };
        let mut y = self.with_meshes(y0, &g);
        self.keep_forces::<FORCES>(&g);
        for b in CENTRAL_TRANSLATIONS {
            rotate(&mut y, b, cs, -sn);
        }
        // Corrector.
        for i in 0..D {
            self.a[i] = y[i];
            self.q[i] = qt[i] + h4 * y[i];
            self.v[i] = vt[i] + h2 * y[i];
        }
        if linear {
            // Here, not where `geometric_k` is written: copied at once, the copy's loads
            // spanned the lanes' stores, a failed store-to-load forward (perf: ≈ 4–8 % of
            // the step's cycles); at the step's end those stores have long been written.
            self.mesh_k = self.geometric_k;
        }
        self.step += 1;
        Ok(())
    }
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
