//! The mesh forces of a step's new state, for the transfer-path sensor: the step's own
//! capacitance solution (no dot product), or their elastic parts (one more).
//!
//! The step solves [M + dt/2 C + dt²/4 K] a⁺ = F − C ṽ − K q̃, i.e. M a⁺ + C v⁺ + K q⁺ = F
//! with Newmark's corrector q⁺ = q̃ + dt²/4 a⁺, v⁺ = ṽ + dt/2 a⁺ (readings §15), so the
//! force mesh j transmits in it is F_j = −k_j (w_j·T(q⁺ + β v⁺) + offset_j): the spring's
//! and the mesh damping's (Rayleigh's βK puts a damper β k_j beside each mesh spring),
//! T the rotation into the carrier frame at the step's predicted angle, offset_j = −b_j
//! on a back flank under `backlash`. With u = T(q̃ + β ṽ) and y = T a⁺,
//! T(q⁺ + β v⁺) = u + c_k y (c_k = β dt/2 + dt²/4), so F_j = −k_j (w_j·u + offset_j)
//! − c_k k_j (w_j·y) = −p_j − f_j in [`super::capacitance`]'s terms (p the loads, f = C Wᵀy
//! Woodbury's correction, since C⁻¹ f = Wᵀy0 − G p − G f = Wᵀy): **F_j = −g_j**, the
//! capacitance system's solution itself.

// The step walks several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same unrolled code.
#![allow(clippy::needless_range_loop)]

use super::super::sensor::StepState;
use super::Core;

impl<const D: usize, const M: usize> Core<D, M> {
    /// With `FORCES`, keeps the new state's mesh forces F_j = −g_j (`g` the capacitance
    /// system's solution; see the module's derivation) in `mesh_force`.
    #[inline(always)]
    pub(super) fn keep_forces<const FORCES: bool>(&mut self, g: &[f64; M]) {
        if FORCES {
            for j in 0..M {
                self.mesh_force[j] = -g[j];
            }
        }
    }

    /// The elastic parts of the last step's mesh forces, N: k_j (δ_j + offset_j) =
    /// F_j + β k_j w_j·(T v⁺), the stiffness-proportional damping force −β k_j w_j·(T v⁺)
    /// taken out of `mesh_force`'s F_j, T at the step's predicted carrier angle.
    #[inline(always)]
    pub(super) fn elastic_forces(&self, out: &mut [f64; M]) {
        let wv = self.projections_at(&self.v, self.rotation.sin_cos());
        for j in 0..M {
            out[j] = self.mesh_force[j] + self.p.beta * self.mesh_k[j] * wv[j];
        }
    }

    /// The mesh forces the sensors read: the last step's total ones, or with `elastic`
    /// their elastic parts, written into `scratch`.
    #[inline(always)]
    pub(super) fn sensor_forces<'a>(
        &'a self,
        elastic: bool,
        scratch: &'a mut [f64; M],
    ) -> &'a [f64; M] {
        if elastic {
            self.elastic_forces(scratch);
            scratch
        } else {
            &self.mesh_force
        }
    }

    /// What the sensors read of the current state, with the mesh forces `f`.
    #[inline(always)]
    pub(super) fn step_state<'a>(&'a self, f: &'a [f64; M]) -> StepState<'a, D, M> {
        StepState {
            displacement: &self.q,
            acceleration: &self.a,
            mesh_force_n: f,
            sun_torque_n_m: self.sun_torque,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Kernel;
    use super::super::fixture::{CONTACT_LAWS, Rig};
    use crate::gearset::ContactModel;

    /// Steps checked at the start (the load coming on) and again after the start-up.
    const CHECKED_STEPS: u64 = 20_000;
    const WARM_UP_STEPS: u64 = 300_000;

    /// The mesh forces taken from the capacitance solve (`mesh_force`, no dot product) are
    /// the forces of the new state recomputed from it: k_j (δ_j − β w_j·(T v⁺) + offset_j),
    /// δ_j = −w_j·(T q⁺), offset_j = b_j on a back flank; and `elastic_forces` their
    /// spring parts k_j (δ_j + offset_j). yang2017 with p = 1 under each contact law,
    /// 20 000 steps from rest and 20 000 after 0.3 s (50 µm of backlash: the teeth rattle
    /// onto their back flanks). The recomputation rounds more: its dot products cancel
    /// the turned angles (the sun's ≈ 30 rad times its base radius, ≈ 1 m) down to
    /// compressions of ≈ 1 µm, ≈ 1e-15 m of rounding, × k ≈ 5e8 N/m ≈ 5e-7 N; agreement
    /// to 1e-8 of the largest force (≈ 300 N; measured 1.6e-9).
    #[test]
    fn mesh_forces_from_the_solve_are_the_new_states_forces() {
        for contact in CONTACT_LAWS {
            let rig = Rig::new(contact);
            let mesh = &rig.mesh;
            let mut core = rig.core();
            let (mut worst, mut largest, mut back, mut open) = (0.0f64, 0.0f64, 0, 0);
            for step in 0..WARM_UP_STEPS + CHECKED_STEPS {
                if step == CHECKED_STEPS {
                    // On past the start-up, to where the load is on (t0 ≈ 0.1 s).
                    core.advance(mesh, WARM_UP_STEPS - CHECKED_STEPS, false)
                        .unwrap();
                    assert!(core.t0.is_some(), "{contact:?}: the load is not on");
                }
                if (CHECKED_STEPS..WARM_UP_STEPS).contains(&step) {
                    continue;
                }
                by_law!(contact, LAW => core.step_once::<true, LAW, false>(mesh)).unwrap();
                let wq = core.projections_at(&core.q, core.rotation.sin_cos());
                let wv = core.projections_at(&core.v, core.rotation.sin_cos());
                let mut elastic = [0.0; 6];
                core.elastic_forces(&mut elastic);
                for j in 0..6 {
                    let (k, c) = (core.mesh_k[j], -wq[j]);
                    let offset = if contact == ContactModel::Backlash && c < -core.backlash[j] {
                        back += usize::from(k > 0.0);
                        core.backlash[j]
                    } else {
                        0.0
                    };
                    open += usize::from(k == 0.0 && core.geometric_k[j] > 0.0);
                    let total = k * (c - core.p.beta * wv[j] + offset);
                    let spring = k * (c + offset);
                    worst = worst
                        .max((total - core.mesh_force[j]).abs())
                        .max((spring - elastic[j]).abs());
                    largest = largest.max(total.abs());
                }
            }
            assert!(
                worst <= 1e-8 * largest,
                "{contact:?}: forces off by {worst:e} N (largest {largest:e} N)"
            );
            match contact {
                ContactModel::Linear => assert_eq!((back, open), (0, 0)),
                ContactModel::Separation => assert!(open > 0, "{contact:?}: no mesh opened"),
                ContactModel::Backlash => assert!(back > 0, "{contact:?}: no back flank"),
            }
            eprintln!("{contact:?}: worst {worst:e} of {largest:e} N, {back} back, {open} open");
        }
    }
}
