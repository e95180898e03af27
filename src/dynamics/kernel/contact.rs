//! The step's solve under the `separation` and `backlash` contact laws: which flank each
//! mesh is on, decided by an active-set iteration on the corrector's compression.

// The step walks several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same unrolled code.
#![allow(clippy::needless_range_loop)]

use super::super::config::SimError;
use super::{Core, Solved};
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

    /// The step's solve under `separation`/`backlash`: the contact state of each mesh
    /// from the predictor's compression c_j = −w_j·q̃ (`qr`, carrier frame), then re-solved
    /// while the corrector's compression puts a mesh on another side of its law (an
    /// active-set iteration: switching on the predictor alone lets chattering contacts
    /// gain energy). Each mesh changes state at most once per step, so the loop ends; a
    /// mesh caught between two states keeps its second one. `base` is the right-hand side
    /// without the meshes; the force of mesh j is −k_j w_j (w_j·u + offset_j), the back
    /// flank's offset_j = −b_j. With `FORCES`, leaves −k_j (w_j·u + offset_j) of the
    /// final contact states in `mesh_force`.
    pub(super) fn solve_with_contact<const FORCES: bool>(
        &mut self,
        base: &[f64; D],
        qr: &[f64; D],
        u: &[f64; D],
        dt: f64,
    ) -> Result<Solved<D, M>, SimError> {
        let h4 = dt * dt / 4.0;
        let mut state = [Engaged::Front; M];
        let wq = self.wt.dots(qr);
        let wu = self.wt.dots(u);
        for j in 0..M {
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
                self.load_mesh::<FORCES>(j, wu[j] + offset[j], &mut rhs);
            }
            let solved = self.solve_projected(&rhs, dt)?;
            let Solved { wy0, st, .. } = &solved;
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
                return Ok(solved);
            }
        }
    }
}
