//! The step's solve under the `separation` and `backlash` contact laws: which flank each
//! mesh is on, decided by an active-set iteration on the corrector's compression.

// The step walks several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same unrolled code.
#![allow(clippy::needless_range_loop)]

use super::super::config::SimError;
use super::{BACKLASH, Core, SEPARATION};
use crate::gearset::ContactModel;

/// The side of its contact law a mesh is on during a step, as a number the step's vector
/// lanes compare and select on (an enum's matches, or bit sets, cost the backlash step
/// ≈ 100 instructions more, callgrind): the drive flank in contact.
const FRONT: f64 = 0.0;
/// Teeth apart: no force.
const OPEN: f64 = 1.0;
/// The back flank in contact (backlash).
const BACK_FLANK: f64 = 2.0;

/// The sides of meshes of compression `c` (m): the drive flank at c ≥ 0, else open, or
/// (under `LAW` = [`BACKLASH`]) the back flank below −`backlash_m`. A NaN
/// compression is open under `separation` and on the back flank under `backlash`.
///
/// As a sum of two selects, [`FRONT`] + [`OPEN`] where c ≥ 0 fails + 1 more where
/// c ≥ −b fails ([`BACK_FLANK`] = 2; b ≥ 0, so the second fails only where the first
/// does): lanes of compares and blends (an `if` chain came out as branches, ≈ 16
/// instructions a call more, callgrind).
#[inline(always)]
fn sides<const LAW: u8, const M: usize>(c: &[f64; M], backlash_m: &[f64; M]) -> [f64; M] {
    const { assert!(FRONT == 0.0 && OPEN == 1.0 && BACK_FLANK == 2.0) };
    std::array::from_fn(|j| {
        let apart = if c[j] >= 0.0 { FRONT } else { OPEN };
        // Inside the dead zone or pressed (false for NaN); under `separation` never beyond.
        let within = LAW != BACKLASH || c[j] >= -backlash_m[j];
        let beyond = if within { 0.0 } else { 1.0 };
        apart + beyond
    })
}

/// What the contact iteration reads of its step besides W(T q̃) (the predictor's
/// displacement projected on the mesh directions, carrier frame): Wᵀy0 of the
/// right-hand side without the meshes, Wᵀu, and dt (s).
#[derive(Clone, Copy)]
pub(super) struct Projected<'a, const M: usize> {
    pub(super) wy0: &'a [f64; M],
    pub(super) wu: &'a [f64; M],
    pub(super) dt: f64,
}

impl<const D: usize, const M: usize> Core<D, M> {
    /// The meshes' solve under `separation`/`backlash` (`LAW`; [`Self::solve_meshes`]'s
    /// g): the contact state of each mesh from the predictor's compression
    /// c_j = −w_j·(T q̃) (carrier frame), then re-solved while the corrector's
    /// compression puts a mesh on another side of its law (an active-set iteration:
    /// switching on the predictor alone lets chattering contacts gain energy). Each mesh changes state at most once
    /// per step, so the loop ends; a mesh caught between two states keeps its second one.
    /// Mesh j's load is k_j (w_j·u + offset_j), the back flank's offset_j = −b_j. Only
    /// the small system is solved again (y0 does not depend on the contact states). The
    /// first pass, with the predictor's sides (the one pass of nearly every step), is
    /// inlined into the step loop, which is compiled once per law (see `by_law!`); the
    /// passes after it run out of line. `wq` = W(T q̃), formed by the step while q̃ is in
    /// registers (formed here from a q̃ handed over by reference, q̃ had to be stored for
    /// it: ≈ 40 instructions a step, callgrind).
    #[inline(always)]
    pub(super) fn solve_with_contact<const LAW: u8>(
        &mut self,
        at: &Projected<'_, M>,
        wq: &[f64; M],
        g: &mut [f64; M],
    ) -> Result<(), SimError> {
        let state = sides::<LAW, M>(&wq.map(|x| -x), &self.backlash);
        let now = self.contact_pass::<LAW>(at, wq, &state, g)?;
        if (0..M).fold(true, |same, j| same & (now[j] == state[j])) {
            return Ok(());
        }
        self.contact_passes_after::<LAW>(at, wq, state, now, g)
    }

    /// [`Self::solve_with_contact`] for the law in `self.contact` (not the linear one),
    /// out of line: the sensed step loop's ([`super::ANY_LAW`]), in the AVX2 build where
    /// the loop runs in it. W(T q̃) is formed here, as before, from the predictor's
    /// displacement `qt` and the (sin, cos) `rot` of its rotation into the carrier frame
    /// (forming it in the sensed loop instead was not measured on its own).
    #[inline(always)]
    pub(super) fn solve_with_contact_out_of_line<const EXCITED: bool>(
        &mut self,
        at: &Projected<'_, M>,
        predictor: (&[f64; D], (f64, f64)),
    ) -> Result<[f64; M], SimError> {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the CPU reports AVX2 (see `Core::new`).
            return unsafe { self.contact_avx2::<EXCITED>(at, predictor) };
        }
        self.contact_baseline::<EXCITED>(at, predictor)
    }

    #[inline(never)]
    fn contact_baseline<const EXCITED: bool>(
        &mut self,
        at: &Projected<'_, M>,
        predictor: (&[f64; D], (f64, f64)),
    ) -> Result<[f64; M], SimError> {
        self.contact_by_law::<EXCITED>(at, predictor)
    }

    /// # Safety
    /// The CPU has AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[inline(never)]
    unsafe fn contact_avx2<const EXCITED: bool>(
        &mut self,
        at: &Projected<'_, M>,
        predictor: (&[f64; D], (f64, f64)),
    ) -> Result<[f64; M], SimError> {
        self.contact_by_law::<EXCITED>(at, predictor)
    }

    /// The out-of-line iteration's body: its own W(T q̃) and g (returned by value: `g`
    /// handed in by reference had to live in the sensed loop's memory, whose step with
    /// the transfer path's forces then took ≈ 250 instructions more, callgrind).
    #[inline(always)]
    fn contact_by_law<const EXCITED: bool>(
        &mut self,
        at: &Projected<'_, M>,
        (qt, rot): (&[f64; D], (f64, f64)),
    ) -> Result<[f64; M], SimError> {
        let wq = self.less_excitation::<EXCITED>(self.projections_at(qt, rot));
        let mut g = [0.0; M];
        if self.contact == ContactModel::Backlash {
            self.solve_with_contact::<BACKLASH>(at, &wq, &mut g)?;
        } else {
            self.solve_with_contact::<SEPARATION>(at, &wq, &mut g)?;
        }
        Ok(g)
    }

    /// The passes after the first: each mesh whose corrector puts it on another side
    /// moves there, once a step, and the system is solved again, until none moves.
    #[cold]
    #[inline(never)]
    fn contact_passes_after<const LAW: u8>(
        &mut self,
        at: &Projected<'_, M>,
        wq: &[f64; M],
        mut state: [f64; M],
        mut now: [f64; M],
        g: &mut [f64; M],
    ) -> Result<(), SimError> {
        let mut changed = [false; M];
        loop {
            let mut again = false;
            for j in 0..M {
                if now[j] != state[j] && !changed[j] {
                    state[j] = now[j];
                    changed[j] = true;
                    again = true;
                }
            }
            if !again {
                return Ok(());
            }
            now = self.contact_pass::<LAW>(at, wq, &state, g)?;
        }
    }

    /// One pass: the meshes' solve `g` with the sides `state`, and the sides of the
    /// corrector's compression c_j = −(w_j·q̃ + dt²/4 w_j·y) (`wq` = W q̃, carrier frame).
    #[inline(always)]
    fn contact_pass<const LAW: u8>(
        &mut self,
        at: &Projected<'_, M>,
        wq: &[f64; M],
        state: &[f64; M],
        g: &mut [f64; M],
    ) -> Result<[f64; M], SimError> {
        let Projected { wy0, wu, dt } = *at;
        let mut wu_offset = [0.0; M];
        for j in 0..M {
            // x − 0.0 is x, bit for bit: the drive flank's and open mesh's offset.
            let offset = if LAW == BACKLASH && state[j] == BACK_FLANK {
                self.backlash[j]
            } else {
                0.0
            };
            wu_offset[j] = wu[j] - offset;
            self.mesh_k[j] = if state[j] == OPEN {
                0.0
            } else {
                self.geometric_k[j]
            };
        }
        let free_flight = self.mesh_k.iter().fold(true, |open, &k| open & (k == 0.0));
        let wy = if free_flight {
            // No mesh carries a force. The solve would give what this gives without
            // factoring: every pivot +∞, so g_j = r_j · (1/∞), the right-hand side's r_j
            // times +0 (its sign kept, the same bits), and every row of Wᵀy summed,
            // Wᵀy0 − G g = Wᵀy0 (a ±0 taken from each entry, which changes none but an
            // exact zero's sign; c only decides the sides). Rattling runs fly in half
            // their steps and more (docs/performance.md).
            for j in 0..M {
                g[j] = (wy0[j] + wu_offset[j] * self.inv_c_k) * 0.0;
            }
            *wy0
        } else {
            let fac = self.factor_mesh(&self.mesh_k);
            // Solved into a local and copied (solved in place into `g`: ≈ 38 instructions
            // a step more under `separation`, callgrind).
            let mut solved = [0.0; M];
            self.solve_meshes(&fac, wy0, &wu_offset, dt, &mut solved)?;
            *g = solved;
            self.corrector_projections(&fac.c_inv, g, wy0, &wu_offset)
        };
        let h4 = dt * dt / 4.0;
        let c: [f64; M] = std::array::from_fn(|j| -(wq[j] + h4 * wy[j]));
        Ok(sides::<LAW, M>(&c, &self.backlash))
    }

    /// w_j·y for every mesh (y the step's new acceleration, carrier frame), from the
    /// capacitance system's solution `g`, its diagonal `c_inv` = C⁻¹ (+∞ for a mesh of zero
    /// stiffness), Wᵀy0 and Wᵀu + offset.
    ///
    /// w_j·y = w_j·y₀ − (G g)_j = C⁻¹_jj g_j − (w_j·u + offset_j)/c_k by row j of the
    /// capacitance system: M products instead of M² (callgrind: −4 and −25
    /// instructions a step under `separation` and `backlash`). Its rounding moves c by
    /// ≈ 3e-23 m (yang2017: C⁻¹ g ≈ 1e6 m/s² for 3e2 N at 1e9 N/m, the solve's
    /// residual ≈ 1e-16 of it, times dt²/4), of the order of the sum's own; c only
    /// decides the sides, it enters no force. A mesh of zero stiffness (open, or no
    /// tooth pair in contact by the stiffness function, as a broken tooth's) has
    /// C⁻¹ g = ∞ · 0: its row is summed. All rows are summed in the lanes, column by
    /// column, each row's products in the order of the row's own loop (the same bits),
    /// and the open meshes' taken: in rattling runs two or three meshes are open in an
    /// average step, and one row at a time cost ≈ 25 instructions a row (callgrind:
    /// `separation`, p = 1, ≈ 80 instructions a step).
    #[inline(always)]
    fn corrector_projections(
        &self,
        c_inv: &[f64; M],
        g: &[f64; M],
        wy0: &[f64; M],
        wu_offset: &[f64; M],
    ) -> [f64; M] {
        let mut wy: [f64; M] =
            std::array::from_fn(|j| c_inv[j] * g[j] - wu_offset[j] * self.inv_c_k);
        if self.mesh_k.contains(&0.0) {
            let mut summed = *wy0;
            for k in 0..M {
                for j in 0..M {
                    summed[j] -= self.g_cols[k][j] * g[k];
                }
            }
            for j in 0..M {
                wy[j] = if self.mesh_k[j] == 0.0 {
                    summed[j]
                } else {
                    wy[j]
                };
            }
        }
        wy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The corrector's projections as the row-by-row loop the lanes replaced computed
    /// them, bit for bit: each open mesh's row summed on its own, the others from their
    /// diagonal, for every pattern of open meshes (none, one, several, all) of yang2017's
    /// G, with loads and solutions over eight decades (any change of summation order
    /// shows in the bits).
    #[test]
    fn the_open_meshes_rows_are_summed_as_row_by_row() {
        let rig = super::super::fixture::Rig::new(ContactModel::Separation);
        let mut core = rig.core();
        let vary = |j: usize, s: f64| ((j as f64 + s) * 1.7).sin() * 10f64.powi(j as i32 % 8);
        let g: [f64; 6] = std::array::from_fn(|j| vary(j, 0.3) * 1e2);
        let wy0: [f64; 6] = std::array::from_fn(|j| vary(j, 1.1) * 1e5);
        let wu: [f64; 6] = std::array::from_fn(|j| vary(j, 2.9) * 1e-7);
        let mut open_rows = 0;
        for pattern in 0u32..64 {
            core.mesh_k = std::array::from_fn(|j| {
                if pattern >> j & 1 == 1 {
                    0.0
                } else {
                    4e8 + 1e7 * j as f64
                }
            });
            let c_inv = core.mesh_k.map(|k| 1.0 / (core.c_k * k));
            let got = core.corrector_projections(&c_inv, &g, &wy0, &wu);
            for j in 0..6 {
                let want = if core.mesh_k[j] == 0.0 {
                    open_rows += 1;
                    let mut w = wy0[j];
                    for k in 0..6 {
                        w -= core.g_cols[k][j] * g[k];
                    }
                    w
                } else {
                    c_inv[j] * g[j] - wu[j] * core.inv_c_k
                };
                assert_eq!(
                    got[j].to_bits(),
                    want.to_bits(),
                    "pattern {pattern:06b}, mesh {j}"
                );
            }
        }
        // Half the rows of the 64 patterns are open ones.
        assert_eq!(open_rows, 6 * 32);
    }

    /// A pass with every mesh open (free flight) gives what the factorisation and solve
    /// it skips give, bit for bit: g (its zeros' signs too) and the sides of the
    /// corrector's compression, for right-hand sides of both signs over eight decades,
    /// under both laws.
    #[test]
    fn free_flight_is_the_skipped_solve() {
        fn check<const LAW: u8>(law: ContactModel) {
            let rig = super::super::fixture::Rig::new(law);
            let mut core = rig.core();
            let vary = |j: usize, s: f64| ((j as f64 + s) * 1.7).sin() * 10f64.powi(j as i32 % 8);
            let dt = 1e-6;
            for round in 0..40 {
                let s = f64::from(round);
                let wy0: [f64; 6] = std::array::from_fn(|j| vary(j, 1.1 + s) * 1e5);
                let wu: [f64; 6] = std::array::from_fn(|j| vary(j, 2.9 + s) * 1e-7);
                let wq: [f64; 6] = std::array::from_fn(|j| vary(j, 0.4 + s) * 1e-6);
                let at = Projected {
                    wy0: &wy0,
                    wu: &wu,
                    dt,
                };
                let mut g = [f64::NAN; 6];
                let sides_got = core
                    .contact_pass::<LAW>(&at, &wq, &[OPEN; 6], &mut g)
                    .unwrap();
                // The full solve of six open meshes (their offsets are 0).
                let fac = core.factor_mesh(&[0.0; 6]);
                let mut want = [0.0; 6];
                core.solve_meshes(&fac, &wy0, &wu, dt, &mut want).unwrap();
                let wy = core.corrector_projections(&fac.c_inv, &want, &wy0, &wu);
                let c: [f64; 6] = std::array::from_fn(|j| -(wq[j] + dt * dt / 4.0 * wy[j]));
                assert_eq!(
                    g.map(f64::to_bits),
                    want.map(f64::to_bits),
                    "{law:?} {round}"
                );
                assert_eq!(
                    sides_got,
                    sides::<LAW, 6>(&c, &core.backlash),
                    "{law:?} {round}"
                );
                assert_eq!(
                    wy.map(f64::to_bits),
                    wy0.map(f64::to_bits),
                    "{law:?} {round}"
                );
            }
        }
        check::<SEPARATION>(ContactModel::Separation);
        check::<BACKLASH>(ContactModel::Backlash);
    }

    /// The law's sides as the `if` chain the selects replaced.
    fn sides_by_chain(law: u8, c: f64, b: f64) -> f64 {
        if c >= 0.0 {
            FRONT
        } else if law != BACKLASH || c >= -b {
            OPEN
        } else {
            BACK_FLANK
        }
    }

    #[test]
    fn the_sides_selects_are_the_if_chain() {
        // Both zeros, the dead zone's edge and its neighbours, NaN and the infinities,
        // under both laws, with a sun and a ring backlash.
        let b = [50e-6, 20e-6];
        let edge = -50e-6f64;
        let cs = [
            0.0,
            -0.0,
            1e-9,
            -1e-9,
            edge,
            edge.next_up(),
            edge.next_down(),
            -20e-6,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
        ];
        for &c in &cs {
            let c2 = [c, c];
            let (sep, back) = (
                sides::<SEPARATION, 2>(&c2, &b),
                sides::<BACKLASH, 2>(&c2, &b),
            );
            for j in 0..2 {
                assert_eq!(
                    sep[j],
                    sides_by_chain(SEPARATION, c, b[j]),
                    "separation, {c}"
                );
                assert_eq!(
                    back[j],
                    sides_by_chain(BACKLASH, c, b[j]),
                    "backlash, {c}, b {}",
                    b[j]
                );
            }
        }
        // Every side occurs.
        let all = cs.map(|c| sides::<BACKLASH, 2>(&[c, c], &b)[0]);
        for side in [FRONT, OPEN, BACK_FLANK] {
            assert!(all.contains(&side), "{side}");
        }
    }
}
