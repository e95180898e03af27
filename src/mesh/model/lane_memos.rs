//! The step loop's stiffness of all meshes at once: [`MeshModel::all_stiffness_lanes`],
//! every mesh's healthy sum in lanes ([`super::MeshLanes`]) and each faulted mesh's own
//! where a faulted tooth is in contact, with what it remembers between steps,
//! [`MeshMemos`].

use super::super::MeshKind;
use super::{MeshModel, ToothMemo};

/// What the step loop's stiffness keeps between steps for a kernel of M meshes: each
/// mesh's tooth numbering ([`ToothMemo`]) and, in lanes, the ⌊γ⌋ at which its sum is
/// known to be the healthy one. Plain data the caller owns (the kernel keeps one); it
/// belongs to one model (start from [`Self::EMPTY`] for another).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshMemos<const M: usize> {
    teeth: [ToothMemo; M],
    /// By mesh: a ⌊γ⌋ at which no pair in contact holds a faulted tooth (for a faulted
    /// mesh, its memo's where that memo is healthy; for any other mesh, the ⌊γ⌋ of the
    /// last step that looked at the faulted meshes), or NaN. A step whose ⌊γ⌋ equal
    /// these in every lane keeps the lanes' sums without looking at a memo: one compare
    /// across the lanes instead of a load, a compare and two branches per faulted mesh
    /// (≈ 10 instructions a faulted mesh a step, callgrind).
    healthy_base: [f64; M],
}

impl<const M: usize> MeshMemos<M> {
    /// Remembers nothing yet.
    pub const EMPTY: Self = Self {
        teeth: [ToothMemo::EMPTY; M],
        healthy_base: [f64::NAN; M],
    };

    /// Mesh j's tooth memo (the tests count the steps a faulted mesh's sum was kept).
    #[cfg(test)]
    pub(in crate::mesh) fn tooth(&self, j: usize) -> &ToothMemo {
        &self.teeth[j]
    }
}

impl MeshModel {
    /// [`Self::all_stiffness`] for a kernel of M = 2N meshes, with each mesh's planet spin
    /// given (`mesh_spin_rad[j]` for mesh j, so the sun's and the ring's mesh of a planet
    /// hold the same spin): every mesh's healthy sum in lanes (`MeshLanes`), then
    /// each faulted mesh's own where a faulted tooth is in contact; the same bits as
    /// [`Self::all_stiffness`] (tests in `lanes`). Spins so large that the lanes'
    /// rounding is not exact take [`Self::all_stiffness`]. Returns the meshes' contact
    /// positions γ where the lanes computed them (for [`Self::realism_lanes`]).
    #[inline(always)]
    pub fn all_stiffness_lanes<const M: usize>(
        &self,
        mesh_spin_rad: &[f64; M],
        out: &mut [f64; M],
        memos: &mut MeshMemos<M>,
    ) -> Option<[f64; M]> {
        let n = M / 2;
        let Some(lanes) = self.lanes.as_ref().and_then(|l| l.sums(mesh_spin_rad)) else {
            self.all_stiffness(&mesh_spin_rad[..n], out, &mut memos.teeth);
            return None;
        };
        *out = lanes.k_n_per_m;
        if self.faulted_mask == 0 {
            return Some(lanes.gamma);
        }
        // NaN (no ⌊γ⌋ known healthy) differs from every ⌊γ⌋.
        let moved = (0..M).fold(false, |moved, j| {
            moved | (lanes.base[j] != memos.healthy_base[j])
        });
        if !moved {
            return Some(lanes.gamma);
        }
        let known = memos.healthy_base;
        memos.healthy_base = lanes.base;
        // The faulted meshes by their bits (M ≤ 24, `MeshLanes`).
        let mut faulted = self.faulted_mask;
        while faulted != 0 {
            let j = faulted.trailing_zeros() as usize;
            faulted &= faulted - 1;
            let base = lanes.base[j];
            if base == known[j] {
                continue;
            }
            let (kind, p) = if j < n {
                (MeshKind::Sun, j)
            } else {
                (MeshKind::Ring, j - n)
            };
            let memo = &mut memos.teeth[j];
            // From the lanes' ⌊γ⌋ and X, the same bits as `Self::position` gives (tests
            // in `lanes`).
            let curves = (self.kind_curve(kind).0, &self.faulted[j]);
            out[j] = self.faulted_sum(curves, (base, lanes.x[j]), (kind, p, memo));
            // No pair at this ⌊γ⌋ holds a faulted tooth: the lanes' healthy sum is the
            // faulted sum (each pair's term the healthy one, in order) until ⌊γ⌋ moves.
            if !(memo.base == base && memo.healthy) {
                memos.healthy_base[j] = f64::NAN;
            }
        }
        Some(lanes.gamma)
    }
}
