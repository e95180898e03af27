//! Tooth friction's forces in the step's load vector (realism; `mesh::FrictionTables`
//! has the formulation and its sources): each mesh's normal force at the step's
//! predictor, N̂_j = k_j (δ̃_j + β δ̃̇_j) (the spring's and Rayleigh's damping force, as
//! the mesh force, evaluated where the step evaluates k_j), times μ and the mesh's
//! direction and arms S_j, C_j, P_j: S_j along the friction directions on the central
//! member's and the planet's translations, C_j on the central member's rotation and −C_j
//! on the carrier's, P_j on the planet's spin.
//!
//! Explicit in the normal force: the friction force of a step is the one of its
//! predicted state, not of its solution, so the step's matrix (symmetric, rank-one
//! meshes) is unchanged; the lag is that of the predictor, O(dt²) in the state, μ times
//! smaller in the forces. Under the linear contact law the force is linear in N̂ (a mesh
//! in tension takes its friction reversed, as the linear spring takes tension: the
//! Floquet analysis relies on that linearity); under `separation` and `backlash` an
//! open mesh (N̂ ≤ 0) carries none, and a back flank's contact carries no friction.

use super::super::model;
use super::Core;
use super::law::{ANY_LAW, LINEAR};
use crate::gearset::ContactModel;

impl<const D: usize, const M: usize> Core<D, M> {
    /// Adds every mesh's friction force at the predictor to `rhs` (carrier frame), given
    /// `wu` = w_j·u − e_j, u = T(q̃ + β ṽ) (the step's own, formed once for both).
    /// The forces are summed per body before they enter `rhs` (the sun's and the ring's
    /// from their N meshes, each planet's from its two): entry by entry into `rhs`, the
    /// loads and stores cost ≈ 100 instructions a step more (callgrind).
    #[inline(always)]
    pub(super) fn add_friction<const LAW: u8>(&self, wu: &[f64; M], rhs: &mut [f64; D]) {
        let linear = LAW == LINEAR || (LAW == ANY_LAW && self.contact == ContactModel::Linear);
        let [s, c, p] = &self.friction_lanes;
        let dirs = &self.friction_dirs;
        // Lane by lane (the meshes in the lanes, vectorised), then summed per body.
        // −k_j (w_j·u − e_j) = k_j (δ̃_j + β δ̃̇_j).
        let mut normal: [f64; M] = std::array::from_fn(|j| -self.geometric_k[j] * wu[j]);
        if !linear {
            normal = normal.map(|f| f.max(0.0));
        }
        let fs: [f64; M] = std::array::from_fn(|j| normal[j] * s[j]);
        let fc: [f64; M] = std::array::from_fn(|j| normal[j] * c[j]);
        let fp: [f64; M] = std::array::from_fn(|j| normal[j] * p[j]);
        let fx: [f64; M] = std::array::from_fn(|j| fs[j] * dirs[0][j]);
        let fy: [f64; M] = std::array::from_fn(|j| fs[j] * dirs[1][j]);
        let n = M / 2;
        for (central, meshes) in [(model::SUN, 0..n), (model::RING, n..M)] {
            let (mut x, mut y, mut th) = (0.0, 0.0, 0.0);
            for j in meshes {
                x += fx[j];
                y += fy[j];
                th += fc[j];
            }
            rhs[central] += x;
            rhs[central + 1] += y;
            rhs[central + 2] += th;
            rhs[model::CARRIER + 2] -= th;
        }
        // A planet's directions are the same for all planets, (cos α, ∓σ sin α): its two
        // meshes' forces summed first, then scaled.
        let (zeta, eta) = (dirs[2][0], dirs[3][n]);
        for q in 0..n {
            let b = model::planet(q);
            let r = n + q;
            rhs[b] += zeta * (fs[q] + fs[r]);
            rhs[b + 1] += eta * (fs[r] - fs[q]);
            rhs[b + 2] += fp[q] + fp[r];
        }
    }
}
