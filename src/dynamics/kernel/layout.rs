//! The model's sparse vectors in the step's layout: the planet bearings and the mesh
//! directions with their indices known from the mesh number, and the rotation of a
//! central member's translation into the carrier frame.

use super::super::model;

/// A planet bearing's spring (three entries: the carrier's x, y and one of the planet's
/// ζ, η), constant stiffness; `planet_dof` is that planet coordinate's index.
#[derive(Debug, Clone, Copy)]
pub(super) struct Bearing {
    pub(super) planet_dof: usize,
    pub(super) val: [f64; 3],
    pub(super) k: f64,
}

/// A mesh direction (seven entries, carrier frame) in the model's layout
/// ([`model::Model::new`]): the central member's x, y, θ (the sun's for meshes 0..N, the
/// ring's for N..2N), the carrier's θ, and the planet's ζ, η, φ. The indices follow from
/// the mesh number, so the step's products read them from no index table (the dot
/// products and updates went from ≈ 640 to ≈ 330 instructions a step, callgrind).
#[derive(Debug, Clone, Copy)]
pub(super) struct MeshVec {
    pub(super) val: [f64; 7],
}

/// The coordinates of mesh `j` of a model with `m` meshes, in [`MeshVec`]'s order.
#[inline(always)]
pub(super) const fn mesh_layout(j: usize, m: usize) -> [usize; 7] {
    let n = m / 2;
    let c = if j < n { model::SUN } else { model::RING };
    let b = model::planet(j % n);
    [c, c + 1, c + 2, model::CARRIER + 2, b, b + 1, b + 2]
}

impl MeshVec {
    /// w_j·x, summed in the layout's order.
    #[inline(always)]
    pub(super) fn dot<const D: usize>(&self, j: usize, m: usize, x: &[f64; D]) -> f64 {
        let idx = mesh_layout(j, m);
        let mut s = 0.0;
        for k in 0..7 {
            s += self.val[k] * x[idx[k]];
        }
        s
    }

    /// y += a w_j.
    #[inline(always)]
    pub(super) fn axpy<const D: usize>(&self, j: usize, m: usize, a: f64, y: &mut [f64; D]) {
        let idx = mesh_layout(j, m);
        for k in 0..7 {
            y[idx[k]] += a * self.val[k];
        }
    }
}

/// Rotates the (x, y) pair at `b` by −Θ when s = sin Θ, c = cos Θ:
/// x' = c x + s y, y' = −s x + c y.
#[inline(always)]
pub(super) fn rotate<const D: usize>(x: &mut [f64; D], b: usize, c: f64, s: f64) {
    let (px, py) = (x[b], x[b + 1]);
    x[b] = c * px + s * py;
    x[b + 1] = -s * px + c * py;
}
