//! The step's solve under the `separation` and `backlash` contact laws: which flank each
//! mesh is on, decided by an active-set iteration on the corrector's compression.

// The step walks several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same unrolled code.
#![allow(clippy::needless_range_loop)]

use super::super::config::SimError;
use super::Core;
use crate::gearset::ContactModel;

/// The side of its contact law a mesh is on during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Engaged {
    /// Drive flank in contact (always, for the linear law).
    Front,
    /// Teeth apart: no force.
    Open,
    /// Back flank in contact (backlash).
    Back,
}

/// What the contact iteration reads of its step: the predictor's displacement in the
/// carrier frame `qr`, Wᵀy0 of the right-hand side without the meshes, Wᵀu, and dt (s).
#[derive(Clone, Copy)]
pub(super) struct Projected<'a, const D: usize, const M: usize> {
    pub(super) qr: &'a [f64; D],
    pub(super) wy0: &'a [f64; M],
    pub(super) wu: &'a [f64; M],
    pub(super) dt: f64,
}

impl<const D: usize, const M: usize> Core<D, M> {
    /// Which side of the contact law a mesh of compression `c` (m) is on.
    #[inline(always)]
    pub(super) fn engaged(&self, j: usize, c: f64) -> Engaged {
        match self.contact {
            ContactModel::Linear => Engaged::Front,
            _ if c >= 0.0 => Engaged::Front,
            ContactModel::Separation => Engaged::Open,
            ContactModel::Backlash if c >= -self.backlash[j] => Engaged::Open,
            ContactModel::Backlash => Engaged::Back,
        }
    }

    /// The meshes' solve under `separation`/`backlash` ([`Self::solve_meshes`]'s g): the
    /// contact state of each mesh from the predictor's compression c_j = −w_j·q̃ (`qr`,
    /// carrier frame), then re-solved while the corrector's compression puts a mesh on
    /// another side of its law (an active-set iteration: switching on the predictor alone
    /// lets chattering contacts gain energy). Each mesh changes state at most once per
    /// step, so the loop ends; a mesh caught between two states keeps its second one.
    /// Mesh j's load is k_j (w_j·u + offset_j), the back flank's offset_j = −b_j. Only
    /// the small system is solved again (y0 does not depend on the contact states). The
    /// iteration runs out of line (inlined, the linear law's step beside it took ≈ 60
    /// instructions more, callgrind), in the AVX2 build where the step loop runs in it
    /// (≈ 190 instructions a step less under `separation` than the baseline build's).
    #[inline(always)]
    pub(super) fn solve_with_contact(
        &mut self,
        at: &Projected<'_, D, M>,
    ) -> Result<[f64; M], SimError> {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the CPU reports AVX2 (see `Core::new`).
            return unsafe { self.contact_iteration_avx2(at) };
        }
        self.contact_iteration_baseline(at)
    }

    #[inline(never)]
    fn contact_iteration_baseline(
        &mut self,
        at: &Projected<'_, D, M>,
    ) -> Result<[f64; M], SimError> {
        self.contact_iteration(at)
    }

    /// # Safety
    /// The CPU has AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn contact_iteration_avx2(
        &mut self,
        at: &Projected<'_, D, M>,
    ) -> Result<[f64; M], SimError> {
        self.contact_iteration(at)
    }

    /// [`Self::solve_with_contact`]'s iteration.
    #[inline(always)]
    fn contact_iteration(&mut self, at: &Projected<'_, D, M>) -> Result<[f64; M], SimError> {
        let Projected { qr, wy0, wu, dt } = *at;
        let h4 = dt * dt / 4.0;
        let mut state = [Engaged::Front; M];
        let wq = self.wt.dots(qr);
        for j in 0..M {
            state[j] = self.engaged(j, -wq[j]);
        }
        let mut changed = [false; M];
        loop {
            let mut wu_offset = *wu;
            for j in 0..M {
                self.mesh_k[j] = match state[j] {
                    Engaged::Front => self.geometric_k[j],
                    Engaged::Open => 0.0,
                    Engaged::Back => {
                        wu_offset[j] -= self.backlash[j];
                        self.geometric_k[j]
                    }
                };
            }
            let g = self.solve_meshes(&self.factor_mesh(), wy0, &wu_offset, dt)?;
            let mut again = false;
            for j in 0..M {
                // w_j·y = w_j·y₀ − (G g)_j.
                let mut wy = wy0[j];
                for k in 0..M {
                    wy -= self.g[j][k] * g[k];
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
                return Ok(g);
            }
        }
    }
}
