//! The model's sparse vectors in the step's layout: the planet bearings and the mesh
//! directions with their indices known from the mesh number, and the rotation of a
//! central member's translation into the carrier frame.

use super::super::model;

/// A planet bearing's spring (three entries: the carrier's x, y and one of the planet's
/// ζ, η, at [`bearing_dof`]), constant stiffness.
#[derive(Debug, Clone, Copy)]
pub(super) struct Bearing {
    pub(super) val: [f64; 3],
    pub(super) k: f64,
}

/// The planet coordinate of bearing `n` in the model's order ([`model::Model::new`]: two
/// a planet, its ζ then its η). Known from the number, so that the step's loop over the
/// bearings unrolls with fixed indices (it read them from memory, scalar loads and
/// stores: callgrind ≈ 130 instructions a step for yang2017's six bearings).
#[inline(always)]
pub(super) const fn bearing_dof(n: usize) -> usize {
    model::planet(n / 2) + n % 2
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

/// The model's planet bearings (its springs of more than one entry) in the step's
/// layout, two a planet, or none where the preset's planet bearings have no stiffness
/// (the model then has no such springs).
pub(super) fn planet_bearings<const M: usize>(springs: &[model::Spring]) -> Option<[Bearing; M]> {
    let mut bearings = Vec::new();
    for s in springs.iter().filter(|s| s.v.len != 1) {
        let n = bearings.len();
        assert_eq!(
            (s.v.len, s.v.idx[..3].to_vec()),
            (3, vec![model::CARRIER, model::CARRIER + 1, bearing_dof(n)]),
            "a spring of more than one entry is a planet bearing, number {n} in the model's layout"
        );
        bearings.push(Bearing {
            val: [s.v.val[0], s.v.val[1], s.v.val[2]],
            k: s.k,
        });
    }
    <[Bearing; M]>::try_from(bearings)
        .map_err(|b| assert!(b.is_empty(), "{} planet bearings for {M} meshes", b.len()))
        .ok()
}

/// The coordinates of mesh `j` of a model with `m` meshes, in [`MeshVec`]'s order.
#[inline(always)]
pub(super) const fn mesh_layout(j: usize, m: usize) -> [usize; 7] {
    let n = m / 2;
    let c = if j < n { model::SUN } else { model::RING };
    let b = model::planet(j % n);
    [c, c + 1, c + 2, model::CARRIER + 2, b, b + 1, b + 2]
}

/// The mesh directions transposed: `val[k][j]` is entry k of mesh j (the seven entries of
/// [`MeshVec`] in its order), so that the products of all meshes run in lockstep, the
/// meshes in the lanes.
#[derive(Debug, Clone, Copy)]
pub(super) struct MeshVecs<const M: usize> {
    val: [[f64; M]; 7],
}

impl<const M: usize> MeshVecs<M> {
    pub(super) fn new(w: &[MeshVec; M]) -> Self {
        Self {
            val: std::array::from_fn(|k| std::array::from_fn(|j| w[j].val[k])),
        }
    }

    /// w_j·x for every mesh j. Lane j sums its seven products in the layout's order from
    /// 0, as the one-mesh-at-a-time loop before it did (the same bits), but the meshes are
    /// computed side by side: contiguous multiplies and adds across the lanes instead of M
    /// separate seven-term chains (callgrind: the compressions of a step 129 → see the
    /// docs/performance.md).
    #[inline(always)]
    pub(super) fn dots<const D: usize>(&self, x: &[f64; D]) -> [f64; M] {
        // The seven gathers written out (`mesh_layout`'s order, which the unit test below
        // checks them against): indexed by a loop over the slots, the compiler kept the
        // index table in memory and bounds-checked each load (the step then took 3698
        // instructions instead of 3258), and `mesh_layout(j, M)[k]` with a literal k did
        // not fold either (4165).
        let n = M / 2;
        let central = |j: usize| if j < n { model::SUN } else { model::RING };
        let planet = |j: usize| model::planet(j % n);
        let mut s = [0.0; M];
        let v = &self.val;
        lanes(&mut s, &v[0], std::array::from_fn(|j| x[central(j)]));
        lanes(&mut s, &v[1], std::array::from_fn(|j| x[central(j) + 1]));
        lanes(&mut s, &v[2], std::array::from_fn(|j| x[central(j) + 2]));
        lanes(&mut s, &v[3], [x[model::CARRIER + 2]; M]);
        lanes(&mut s, &v[4], std::array::from_fn(|j| x[planet(j)]));
        lanes(&mut s, &v[5], std::array::from_fn(|j| x[planet(j) + 1]));
        lanes(&mut s, &v[6], std::array::from_fn(|j| x[planet(j) + 2]));
        // `black_box` (an identity) keeps the lanes together: without it the compiler
        // sometimes merged the sums into their consumer's loop and computed them one mesh
        // at a time, in scalar code (the linear step ≈ 90 instructions more, callgrind,
        // after an unrelated edit).
        std::hint::black_box(s)
    }
}

/// s_j += v_j x_j for every lane j.
#[inline(always)]
fn lanes<const M: usize>(s: &mut [f64; M], v: &[f64; M], x: [f64; M]) {
    for ((s, v), x) in s.iter_mut().zip(v).zip(x) {
        *s += v * x;
    }
}

/// A state vector of the step (displacement, velocity, acceleration) on its own 32-byte
/// boundary, padded to one: the corrector's stores and the next predictor's loads then
/// cut each vector into the same 4-lane pieces. Unaligned and side by side, the compiler
/// merged the corrector's stores across the three vectors, so the predictor's loads each
/// spanned two stores, which the CPU cannot forward (perf: ≈ 10 failed store-to-load
/// forwards a step, the predictor's line ≈ 6–9 % of the step's cycles).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(32))]
pub(super) struct StateVec<const D: usize>(pub(super) [f64; D]);

impl<const D: usize> std::ops::Deref for StateVec<D> {
    type Target = [f64; D];
    fn deref(&self) -> &[f64; D] {
        &self.0
    }
}

impl<const D: usize> std::ops::DerefMut for StateVec<D> {
    fn deref_mut(&mut self) -> &mut [f64; D] {
        &mut self.0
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

#[cfg(test)]
mod tests {
    use super::super::{Core, StepParams};
    use super::*;
    use crate::dynamics::RunConfig;
    use crate::dynamics::model::Model;
    use crate::gearset::GearSet;

    /// The bearings' coordinates the step computes are the model's (three and five
    /// planets), and a preset without planet bearing stiffness (the model then has no
    /// such springs) gives a kernel without them.
    #[test]
    fn bearings_sit_where_the_model_puts_them() {
        for planets in [3, 5] {
            let mut gs = GearSet::load("yang2017").unwrap();
            gs.planet_angles_rad = (0..planets)
                .map(|p| std::f64::consts::TAU * p as f64 / planets as f64)
                .collect();
            let model = Model::new(&gs, gs.mass_matrix);
            let dofs: Vec<usize> = (model.springs.iter())
                .filter(|s| s.v.len == 3)
                .map(|s| s.v.idx[2])
                .collect();
            assert_eq!(dofs, (0..2 * planets).map(bearing_dof).collect::<Vec<_>>());
        }
        let mut gs = GearSet::load("yang2017").unwrap();
        let params = StepParams::for_run(&gs, &RunConfig::paper(237.0));
        let model = Model::new(&gs, gs.mass_matrix);
        assert!(
            Core::<18, 6>::new(&model, params.clone())
                .bearings
                .is_some()
        );
        gs.bearings_n_per_m.0.planet = 0.0;
        let model = Model::new(&gs, gs.mass_matrix);
        assert!(Core::<18, 6>::new(&model, params).bearings.is_none());
    }

    #[test]
    fn lockstep_dots_are_each_mesh_s_sequential_sum() {
        // Six meshes (three planets, 18 coordinates) with entries and coordinates spread
        // over twelve decades, so that any change of summation order shows in the bits.
        let w: [MeshVec; 6] = std::array::from_fn(|j| MeshVec {
            val: std::array::from_fn(|k| ((j * 7 + k) as f64 * 0.37).sin() * 1e3),
        });
        let x: [f64; 18] =
            std::array::from_fn(|i| (i as f64 * 1.3).cos() * 10f64.powi(i as i32 % 12 - 6));
        let d = MeshVecs::new(&w).dots(&x);
        for (j, wj) in w.iter().enumerate() {
            let idx = mesh_layout(j, 6);
            let mut s = 0.0;
            for k in 0..7 {
                s += wj.val[k] * x[idx[k]];
            }
            assert_eq!(d[j].to_bits(), s.to_bits(), "mesh {j}: {} vs {s}", d[j]);
        }
    }
}
