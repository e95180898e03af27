//! Every healthy mesh's stiffness at once: the pair curve (the paper's parabola, Eq. 3,
//! or the energy method's table) summed over the pairs in contact for all 2N meshes, in
//! fixed-length loops over the meshes that the step's compiler vectorises (4 meshes a
//! register in the AVX2 build), with ⌊γ⌋ by rounding arithmetic instead of a conversion
//! and every pair's range check a select, so that no mesh branches. The same operations
//! in the same order as [`super::MeshModel::stiffness`]'s healthy path (γ, ⌊γ⌋,
//! X = γ − ⌊γ⌋, then Σ k(X + j) for X + j ≤ e, j = 0, 1, …): the same bits (tests below).
//!
//! A mesh-by-mesh loop (the healthy sum, a fault check and a call per mesh) cost ≈ 420
//! instructions a step for the paper's six meshes (callgrind, docs/performance.md).

use super::model::contact_gamma;
use super::pair::{PairCurve, lerp, parabola};

/// The most meshes a gear set has: 12 planets, two meshes each.
pub(super) const MAX_MESHES: usize = 24;

/// 1.5 · 2⁵²: for |γ| < 2⁵¹, γ + R lies in [2⁵², 2⁵³), where the spacing of doubles is 1,
/// so (γ + R) − R is γ rounded to an integer (to nearest, the subtraction exact): a
/// rounding that vectorises where a conversion to an integer does not (the baseline
/// x86-64 target has no rounding instruction).
const ROUND: f64 = 6_755_399_441_055_744.0;

/// 2⁵¹: the |γ| below which [`ROUND`]'s rounding is exact. A larger γ (a diverged spin,
/// ±∞, NaN) takes the mesh-by-mesh path and its exact `floor`.
const ROUND_EXACT_BELOW: f64 = 2_251_799_813_685_248.0;

/// ⌊v⌋ for |v| < 2⁵¹ from v rounded to nearest ([`ROUND`]): one less where the rounding
/// went up. Exact, the value of `floor` (and +0 for −0, as the mesh-by-mesh path's
/// truncating cast gives).
#[inline(always)]
fn rounded_floor(v: f64) -> f64 {
    let r = (v + ROUND) - ROUND;
    if r > v { r - 1.0 } else { r }
}

/// What [`MeshLanes::sums`] gives for each of M meshes: the healthy stiffness and where
/// each mesh's contact is (the faulted meshes' sums start from it).
pub(super) struct LaneSums<const M: usize> {
    /// Σ k(X + i) over the pairs in contact, N/m.
    pub(super) k_n_per_m: [f64; M],
    /// ⌊γ⌋: which pairs are in contact (the faulted meshes' tooth numbering).
    pub(super) base: [f64; M],
    /// X = γ − ⌊γ⌋, pitches: the newest pair's contact position.
    pub(super) x: [f64; M],
    /// γ, pitches (the errors' and friction's lookups take it: the same bits as their own
    /// `contact_gamma` of the same offsets and spins).
    pub(super) gamma: [f64; M],
}

/// The first M of a padded per-mesh array.
#[inline(always)]
fn first<T: Copy, const M: usize>(v: &[T; MAX_MESHES]) -> [T; M] {
    std::array::from_fn(|j| v[j])
}

/// The pair curves of the meshes, by mesh, padded to [`MAX_MESHES`].
#[derive(Debug, Clone, PartialEq)]
enum Curves {
    /// Eq. 3's a, b and k_min of each mesh's parabola, k(X) = (a X + b) X + k_min.
    Parabola {
        a: [f64; MAX_MESHES],
        b: [f64; MAX_MESHES],
        k_min_n_per_m: [f64; MAX_MESHES],
    },
    /// The tables of all meshes' curves, each distinct table once, one after another
    /// (`values`); by mesh, where its table starts, its 1/(sample spacing) in 1/pitch and
    /// the last sample an interval of it starts at.
    Table {
        values_n_per_m: Vec<f64>,
        start: [usize; MAX_MESHES],
        inv_step: [f64; MAX_MESHES],
        last_start: [i32; MAX_MESHES],
    },
}

/// The per-mesh constants of the meshes' stiffness in the 2N order (sun–planet 1..N,
/// ring–planet 1..N), padded to [`MAX_MESHES`], derived from the model's private pair
/// curves and phasing (the model refreshes the offsets when the Floquet analysis shifts
/// them, [`Self::set_offsets`]).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct MeshLanes {
    /// z_p, as `contact_position` converts it.
    planet_teeth: f64,
    /// Number of meshes, 2N.
    meshes: usize,
    /// Each mesh's phase offset, pitches (the sun's N, then the ring's N).
    offset_pitch: [f64; MAX_MESHES],
    contact_ratio: [f64; MAX_MESHES],
    /// The most pairs a mesh has in contact at once, ⌊e⌋ + 1 of the largest e (X ≥ 0:
    /// pair j can touch only where j ≤ e); e ≤ 2.5 (the presets' range) gives ≤ 3.
    pairs: usize,
    curves: Curves,
}

impl MeshLanes {
    /// The lanes of `meshes` (their pair curves, in the 2N order) on a planet of
    /// `planet_teeth` teeth, the phase offsets `offsets` (pitches: the sun meshes', the
    /// ring meshes'); `None` for more than [`MAX_MESHES`] meshes or curves of both kinds.
    pub(super) fn new(
        planet_teeth: u32,
        meshes: &[&PairCurve],
        offsets: (&[f64], &[f64]),
    ) -> Option<Self> {
        let n = meshes.len();
        if n > MAX_MESHES {
            return None;
        }
        let zero = [0.0; MAX_MESHES];
        let mut curves = match meshes.first()? {
            PairCurve::Parabola(_) => Curves::Parabola {
                a: zero,
                b: zero,
                k_min_n_per_m: zero,
            },
            PairCurve::Table(_) => Curves::Table {
                values_n_per_m: Vec::new(),
                start: [0; MAX_MESHES],
                inv_step: zero,
                last_start: [0; MAX_MESHES],
            },
        };
        let mut tables: Vec<(*const f64, usize)> = Vec::new();
        let mut lanes = Self {
            planet_teeth: f64::from(planet_teeth),
            meshes: n,
            offset_pitch: zero,
            contact_ratio: zero,
            pairs: 0,
            curves: Curves::Parabola {
                a: zero,
                b: zero,
                k_min_n_per_m: zero,
            },
        };
        for (j, &curve) in meshes.iter().enumerate() {
            let e = curve.contact_ratio();
            lanes.contact_ratio[j] = e;
            // Pairs j = 0, 1, … with j ≤ e (a NaN e touches none).
            let mut pairs = 0;
            while (pairs as f64) <= e {
                pairs += 1;
            }
            lanes.pairs = lanes.pairs.max(pairs);
            match (&mut curves, curve) {
                (
                    Curves::Parabola {
                        a,
                        b,
                        k_min_n_per_m,
                    },
                    PairCurve::Parabola(p),
                ) => {
                    (a[j], b[j], k_min_n_per_m[j]) = p.coefficients();
                }
                (
                    Curves::Table {
                        values_n_per_m,
                        start,
                        inv_step,
                        last_start,
                    },
                    PairCurve::Table(t),
                ) => {
                    let (values, inv, last) = t.parts();
                    start[j] = match tables.iter().find(|(p, _)| *p == values.as_ptr()) {
                        Some(&(_, at)) => at,
                        None => {
                            tables.push((values.as_ptr(), values_n_per_m.len()));
                            values_n_per_m.extend_from_slice(values);
                            values_n_per_m.len() - values.len()
                        }
                    };
                    inv_step[j] = inv;
                    last_start[j] = last;
                }
                _ => return None,
            }
        }
        // The lookup truncates u = (X + j) (len − 1)/e < pairs (len − 1)/e to an i32
        // (`sums`): tables too fine for that, or of a contact ratio that is not a positive
        // number, take the mesh-by-mesh path.
        if let Curves::Table { inv_step, .. } = &curves {
            let pairs = lanes.pairs as f64;
            let fits = |&v: &f64| (0.0..2_147_483_648.0).contains(&(pairs * v));
            if !inv_step.iter().all(fits) {
                return None;
            }
        }
        lanes.curves = curves;
        lanes.set_offsets(offsets);
        Some(lanes)
    }

    /// Takes the meshes' phase offsets, pitches: the sun meshes', then the ring meshes'.
    pub(super) fn set_offsets(&mut self, (sun, ring): (&[f64], &[f64])) {
        for (dst, &o) in self.offset_pitch.iter_mut().zip(sun.iter().chain(ring)) {
            *dst = o;
        }
    }

    /// The healthy stiffness of each of the M meshes, mesh j's planet at spin
    /// `mesh_spin_rad[j]` (φ relative to the carrier), with each mesh's ⌊γ⌋ and X
    /// ([`LaneSums`]); `None` where some |γ| ≥ 2⁵¹ or is NaN (the caller's
    /// mesh-by-mesh path handles those exactly). M must be the number of meshes the
    /// lanes were built with.
    #[inline(always)]
    pub(super) fn sums<const M: usize>(&self, mesh_spin_rad: &[f64; M]) -> Option<LaneSums<M>> {
        const { assert!(M <= MAX_MESHES, "more meshes than the lanes hold") };
        debug_assert_eq!(M, self.meshes, "the lanes' mesh count");
        let (offset, e): ([f64; M], [f64; M]) =
            (first(&self.offset_pitch), first(&self.contact_ratio));
        let mut gamma = [0.0; M];
        for j in 0..M {
            gamma[j] = contact_gamma(self.planet_teeth, offset[j], mesh_spin_rad[j]);
        }
        // NaN fails the comparison too.
        let exact = gamma
            .iter()
            .fold(true, |ok, g| ok & (g.abs() < ROUND_EXACT_BELOW));
        if !exact {
            return None;
        }
        let base = gamma.map(rounded_floor);
        let mut x0 = [0.0; M];
        for j in 0..M {
            // X ≥ 0: γ ≥ ⌊γ⌋ exactly, and rounding keeps the sign of the difference.
            x0[j] = gamma[j] - base[j];
        }
        let mut x = x0;
        // Σ k(X + j) in order of j; a pair past e adds +0.0, which leaves the sum's bits
        // (the sum is ≥ 0 and not −0: it starts at +0 and adds curve values ≥ 0).
        let mut k = [0.0; M];
        match &self.curves {
            Curves::Parabola {
                a,
                b,
                k_min_n_per_m,
            } => {
                let (a, b, k_min): ([f64; M], [f64; M], [f64; M]) =
                    (first(a), first(b), first(k_min_n_per_m));
                for _ in 0..self.pairs {
                    for j in 0..M {
                        let v = parabola(a[j], b[j], k_min[j], x[j]);
                        k[j] += if x[j] <= e[j] { v } else { 0.0 };
                        x[j] += 1.0;
                    }
                }
            }
            Curves::Table {
                values_n_per_m,
                start,
                inv_step,
                last_start,
            } => {
                let (inv_step, last): ([f64; M], [i32; M]) = (first(inv_step), first(last_start));
                for _ in 0..self.pairs {
                    for j in 0..M {
                        // `PairTable::inside`'s lookup: u = X (len − 1)/e, its interval
                        // i = min(⌊u⌋, len − 2) (u ≥ 0: ⌊u⌋ is the truncation), f = u − i.
                        // Truncated to an i32 and the min taken there (4 lanes, a
                        // conversion each way): ⌊u⌋ by `rounded_floor`, the min in f64 and
                        // a conversion for the index cost ≈ 16 instructions a step more
                        // for energy-demo's two pairs (callgrind).
                        let u = x[j] * inv_step[j];
                        // SAFETY: 0 ≤ u < pairs (len − 1)/e < 2³¹ (X ∈ [0, 1) plus the pair's
                        // number, checked in `new`; u is finite: γ passed `exact`).
                        let i = unsafe { u.to_int_unchecked::<i32>() }.min(last[j]);
                        let f = u - f64::from(i);
                        // SAFETY: 0 ≤ i ≤ len − 2 of mesh j's table, which starts at
                        // start[j] in `values`: both samples are in it. The lookup runs
                        // for pairs past e too (their value is discarded).
                        let (a, b) = unsafe {
                            let at = start[j] + i as u32 as usize;
                            (
                                *values_n_per_m.get_unchecked(at),
                                *values_n_per_m.get_unchecked(at + 1),
                            )
                        };
                        let v = lerp(a, b, f);
                        k[j] += if x[j] <= e[j] { v } else { 0.0 };
                        x[j] += 1.0;
                    }
                }
            }
        }
        Some(LaneSums {
            k_n_per_m: k,
            base,
            x: x0,
            gamma,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gearset::GearSet;
    use crate::mesh::{MeshKind, MeshModel};
    use proptest::prelude::*;

    /// yang2017's lanes and healthy model (6 meshes).
    fn yang() -> (MeshModel, MeshLanes) {
        let m = MeshModel::healthy(&GearSet::load("yang2017").unwrap());
        let lanes = m.lanes().expect("the paper model has lanes").clone();
        (m, lanes)
    }

    /// The mesh-by-mesh path's stiffness of every mesh at per-mesh spins.
    fn by_mesh<const M: usize>(m: &MeshModel, spins: &[f64; M]) -> [f64; M] {
        let n = M / 2;
        std::array::from_fn(|j| {
            let (kind, p) = if j < n {
                (MeshKind::Sun, j)
            } else {
                (MeshKind::Ring, j - n)
            };
            m.stiffness(kind, p, spins[j])
        })
    }

    #[test]
    fn the_lanes_give_the_mesh_by_mesh_bits_over_a_planet_turn() {
        // Over one planet revolution in 10⁵ steps each pair passes through its single-
        // and double-contact zones and its ends: every mesh's stiffness, bit for bit.
        let (m, lanes) = yang();
        assert_eq!(
            lanes.pairs, 2,
            "e = {} has two pairs",
            lanes.contact_ratio[0]
        );
        let mut checked = 0;
        for i in 0..100_000 {
            let phi = -std::f64::consts::TAU * f64::from(i) / 100_000.0;
            let spins = [phi, phi - 0.3, phi + 1.1, phi, phi - 0.3, phi + 1.1];
            let got = lanes
                .sums(&spins)
                .expect("small spins round exactly")
                .k_n_per_m;
            let want = by_mesh(&m, &spins);
            for j in 0..6 {
                assert_eq!(got[j].to_bits(), want[j].to_bits(), "mesh {j} at {phi}");
                checked += usize::from(got[j] > 0.0);
            }
        }
        assert_eq!(checked, 600_000, "every mesh is always in contact");
    }

    #[test]
    fn shifted_phase_offsets_reach_the_lanes() {
        // The Floquet analysis shifts the model's phase offsets step by step: the lanes
        // follow them.
        use crate::mesh::MeshMemos;
        let (mut m, _) = yang();
        let base = m.phasing().clone();
        let (mut memo, mut out) = (MeshMemos::EMPTY, [0.0; 6]);
        for i in 0..1000 {
            m.shift_phase_offsets(&base, f64::from(i) * 0.013);
            let spins = [0.2; 6];
            m.all_stiffness_lanes(&spins, &mut out, &mut memo);
            assert_eq!(
                out.map(f64::to_bits),
                by_mesh(&m, &spins).map(f64::to_bits),
                "{i}"
            );
        }
    }

    #[test]
    fn large_and_non_finite_spins_are_left_to_the_exact_path() {
        let (_, lanes) = yang();
        // γ = −φ z/2π: z = 35 puts 2⁵¹ at φ ≈ 4.04e14 rad.
        for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY, 1e15, -1e15] {
            let spins = [0.1, 0.2, bad, 0.1, 0.2, 0.3];
            assert!(lanes.sums(&spins).is_none(), "spin {bad}");
        }
        assert!(lanes.sums(&[1e13; 6]).is_some());
    }

    #[test]
    fn the_rounded_floor_is_floor() {
        // Whole and half numbers (ties round to even, then step down), their neighbours,
        // both zeros and the edge of the exact range.
        let edge = ROUND_EXACT_BELOW;
        let mut xs = vec![
            0.0,
            -0.0,
            edge.next_down(),
            -edge.next_down(),
            1e-300,
            -1e-300,
        ];
        for v in [
            0.5f64,
            1.0,
            1.5,
            2.5,
            3.0,
            34.5,
            35.0,
            1e6 + 0.5,
            4.5e15 / 2.0,
        ] {
            for x in [v, -v] {
                xs.extend([x, x.next_up(), x.next_down()]);
            }
        }
        for x in xs {
            let want = if x == 0.0 { 0.0 } else { x.floor() };
            assert_eq!(rounded_floor(x).to_bits(), want.to_bits(), "⌊{x}⌋");
        }
    }

    /// The table lookup truncates u = (X + j)(len − 1)/e to an i32: a contact ratio so
    /// small that u could pass 2³¹, or one that is not a number, gets no lanes (the
    /// mesh-by-mesh path then evaluates those meshes), and an ordinary one does.
    #[test]
    fn tables_whose_lookup_overflows_an_i32_get_no_lanes() {
        use crate::mesh::pair::{PairCurve, PairTable};
        let lanes_of = |e: f64| {
            let curve = PairCurve::Table(PairTable::new(e, vec![1e8, 2e8, 1e8]));
            MeshLanes::new(35, &[&curve, &curve], (&[0.0], &[0.0]))
        };
        assert!(lanes_of(1.6).is_some());
        // inv_step = 2/e: 2e10 per pitch, u up to 2e10 > 2³¹.
        assert!(lanes_of(1e-10).is_none());
        assert!(lanes_of(f64::NAN).is_none());
    }

    #[test]
    fn every_mesh_of_a_faulted_model_gets_its_own_bits() {
        // The paper model with faults on a planet (both its meshes), the sun (every sun
        // mesh) and the ring; and the energy model (its tables, and table faults). The
        // spins run forwards and back, so the memos renumber and skip both ways; each
        // step's stiffness of every mesh is `stiffness`'s, bit for bit.
        use crate::mesh::{Fault, MeshMemos};
        let cases = [
            ("yang2017", vec!["break@planet1#1,size=1"]),
            (
                "yang2017",
                vec![
                    "break@planet2#3,size=0.5",
                    "break@sun#1,size=0.7",
                    "spall@ring#5,start=0.2,length=0.6,width=0.3",
                ],
            ),
            (
                "energy-demo",
                vec!["crack@planet1#1,depth=0.5", "break@sun#2,size=0.7"],
            ),
        ];
        for (preset, faults) in cases {
            let gs = GearSet::load(preset).unwrap();
            let faults: Vec<Fault> = faults.iter().map(|f| Fault::parse(f).unwrap()).collect();
            let (m, healthy) = (
                MeshModel::new(&gs, &faults).unwrap(),
                MeshModel::healthy(&gs),
            );
            assert!(m.lanes().is_some(), "{preset} has lanes");
            let (mut memo, mut out) = (MeshMemos::EMPTY, [0.0; 6]);
            // Mesh-steps where the fault changed the stiffness, and where a faulted
            // mesh's numbering said no faulted tooth is in contact (the lanes' sum kept).
            let (mut changed, mut kept) = (0, 0);
            for i in (0..60_000).chain((0..60_000).rev()) {
                let phi = -0.000_37 * f64::from(i);
                if i % 5000 == 7 {
                    // A diverged step (the mesh-by-mesh path renumbers the memos at a
                    // NaN ⌊γ⌋) between two ordinary ones changes no later bits.
                    let mut junk = [0.0; 6];
                    m.all_stiffness_lanes(&[f64::NAN; 6], &mut junk, &mut memo);
                }
                let spins = [phi, phi - 0.1, phi - 0.2, phi, phi - 0.1, phi - 0.2];
                m.all_stiffness_lanes(&spins, &mut out, &mut memo);
                let (want, well) = (by_mesh(&m, &spins), by_mesh(&healthy, &spins));
                for j in 0..6 {
                    assert_eq!(
                        out[j].to_bits(),
                        want[j].to_bits(),
                        "{preset}, mesh {j} at {phi}"
                    );
                    changed += usize::from(out[j] != well[j]);
                    kept += usize::from(m.faulted_mask >> j & 1 == 1 && memo.tooth(j).healthy);
                }
            }
            // 120 000 steps: each faulted tooth meets its mesh ≈ 7 times for ≈ e/35 of
            // its turn, so thousands of mesh-steps change and most of the rest are kept.
            assert!(changed > 1000, "{preset}: {changed} mesh-steps changed");
            assert!(kept > 100_000, "{preset}: {kept} mesh-steps kept");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// Any spins of a run that has not diverged (|φ| up to 10¹³ rad, far past a
        /// 5-s run's 10³), including whole and half pitches: the lanes' bits are the
        /// mesh-by-mesh path's.
        #[test]
        fn the_lanes_match_the_exact_floor(
            spins in proptest::array::uniform6(-1e13f64..1e13),
            scale in prop_oneof![Just(1.0), Just(1e-9), Just(1e-3)],
        ) {
            let (m, lanes) = yang();
            let spins = spins.map(|s| s * scale);
            let LaneSums { k_n_per_m: got, base, x, .. } =
                lanes.sums(&spins).expect("below 2⁵¹ pitches");
            let want = by_mesh(&m, &spins);
            for j in 0..6 {
                prop_assert_eq!(got[j].to_bits(), want[j].to_bits(), "mesh {} at {}", j, spins[j]);
                let gamma = contact_gamma(lanes.planet_teeth, lanes.offset_pitch[j], spins[j]);
                prop_assert_eq!(base[j], gamma.floor());
                prop_assert_eq!(x[j].to_bits(), (gamma - gamma.floor()).to_bits());
            }
        }
    }
}
