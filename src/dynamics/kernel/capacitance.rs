//! The small Sherman–Morrison–Woodbury system of each step and the step's solve around
//! it.
//!
//! The step's matrix is A = A0 + W C Wᵀ, C = diag(c_k k_j), and its right-hand side is
//! b0 − W p: b0 without the meshes, p_j = k_j (w_j·u + offset_j) mesh j's load (u the
//! predicted displacement plus β times the predicted velocity, carrier frame; offset_j
//! = −b_j on a back flank under `backlash`, else 0). With y0 = A0⁻¹ b0, Z = A0⁻¹ W and
//! G = Wᵀ Z, Woodbury's identity (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//! §2.1.4) gives y = A⁻¹(b0 − W p) = y0 − Z p − Z f with (C⁻¹ + G) f = Wᵀy0 − G p;
//! for g = p + f this is
//!
//! > y = y0 − Z g,  (C⁻¹ + G) g = Wᵀ y0 + C⁻¹ p = Wᵀ y0 + (Wᵀu + offset)/c_k,
//!
//! since C⁻¹ p = (w_j·u + offset_j)/c_k. The loads never enter the right-hand side (no
//! scatter of W p into it, no products with S = √C), and g_j is the force mesh j carries
//! in the new state ([`super::forces`]). An open mesh (k_j = 0) has C⁻¹_jj = ∞: its
//! pivot is ∞, its multipliers 0, and g_j = 0 exactly.

// The step walks several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same unrolled code.
#![allow(clippy::needless_range_loop)]

use super::super::config::SimError;
use super::{Core, DECOUPLED, coupled};

/// The capacitance matrix C⁻¹ + G of a step, factored by Gaussian elimination without
/// pivoting (Golub & Van Loan, §3.2 and §4.2: no pivoting is needed for a symmetric
/// positive definite matrix; G is a Gram matrix and C⁻¹ > 0). It depends on the mesh
/// stiffness alone, so the contact laws' iteration re-factors only it. (Factored before
/// the right-hand side was formed, for the pivots' divisions to overlap A0⁻¹b: the same
/// bits, no gain measured, so the step factors it where it solves.)
pub(super) struct Factored<const M: usize> {
    /// The eliminated matrix by columns: entry i of column k, k > i, is U's (i, k)
    /// (back-substitution's).
    upper_cols: [[f64; M]; M],
    /// The multipliers by columns: entry i of column j, i > j, is row j's factor for row
    /// i. The entries i ≤ j are never read (those in the pivot's 4-lane block hold the
    /// products the elimination computes and discards — NaN on an open mesh's diagonal,
    /// ∞ · 0 — the rest 0).
    lower_cols: [[f64; M]; M],
    pivot_inv: [f64; M],
    /// C⁻¹'s diagonal, 1/(c_k k_j) in 1/kg (+∞ for an open mesh).
    pub(super) c_inv: [f64; M],
    /// Every pivot positive (+∞ for an open mesh) and every stiffness finite and ≥ 0.
    pub(super) ok: bool,
}

/// Factors (G + diag(`c_inv`)), G given by columns (`g_cols[k][i]` = G_ik);
/// `stiffness_ok` is whether the stiffnesses behind `c_inv` were finite and ≥ 0.
///
/// The matrix is kept by columns and each pivot's row update runs down the columns to
/// its right, all rows in the lanes at once: column k's entries i > j less l_i times row
/// j's entry k, the rows i ≤ j (final) kept by a select with a fixed mask, and the 4-lane
/// blocks wholly above the pivot skipped. The multipliers of the rows i ≤ j in the
/// pivot's block are not zeroed (that made the compiler emit a `vmovq` which valgrind
/// cannot decode): they are whatever h_ji/d is, NaN on an open mesh's diagonal
/// (∞ · 0), and the select discards them.
/// Each entry gets the operations of the row-by-row elimination in the same order: the
/// same bits. Fixed-length lane loops that the compiler unrolls and vectorises (the
/// row-by-row update ran over the entries right of the pivot, loops of falling length
/// that came out scalar: callgrind, ≈ 270 instructions a step for the factorisation;
/// ≈ 520 when every update ran over the whole row and ≈ 640 for an LDLᵀ with triangular
/// inner loops).
#[inline(always)]
pub(super) fn factor_capacitance<const M: usize>(
    g_cols: &[[f64; M]; M],
    c_inv: [f64; M],
    stiffness_ok: bool,
) -> Factored<M> {
    let mut h = *g_cols;
    for i in 0..M {
        h[i][i] += c_inv[i];
    }
    let mut lower_cols = [[0.0; M]; M];
    let mut pivot_inv = [0.0; M];
    // Every pivot is checked after the elimination, not inside it: an early return kept
    // the whole of `h` in memory around each pivot (≈ 26 instructions a pivot, callgrind),
    // and a flag accumulated pivot by pivot became ≈ 12 integer instructions a pivot. A
    // bad pivot only makes the solve garbage, which the caller never reads.
    let mut pivots = [0.0; M];
    for j in 0..M {
        let d = h[j][j];
        pivots[j] = d;
        pivot_inv[j] = 1.0 / d;
        let first = (j + 1) / 4 * 4;
        let mut l = [0.0; M];
        for i in first..M {
            l[i] = h[j][i] * pivot_inv[j];
        }
        lower_cols[j] = l;
        for k in j + 1..M {
            let r = h[k][j];
            for i in first..M {
                let updated = h[k][i] - l[i] * r;
                h[k][i] = if i > j { updated } else { h[k][i] };
            }
        }
    }
    // d > 0 is false for a NaN; an open mesh's +∞ passes.
    let ok = pivots.iter().fold(stiffness_ok, |ok, &d| ok & (d > 0.0));
    Factored {
        upper_cols: h,
        lower_cols,
        pivot_inv,
        c_inv,
        ok,
    }
}

impl<const M: usize> Factored<M> {
    /// Solves (C⁻¹ + G) x = r in place: forward elimination with the multipliers, then
    /// back-substitution.
    #[inline(always)]
    pub(super) fn solve(&self, x: &mut [f64; M]) {
        for j in 0..M {
            for i in j + 1..M {
                x[i] -= self.lower_cols[j][i] * x[j];
            }
        }
        for i in (0..M).rev() {
            let mut v = x[i];
            for k in i + 1..M {
                v -= self.upper_cols[k][i] * x[k];
            }
            x[i] = v * self.pivot_inv[i];
        }
    }
}

impl<const D: usize, const M: usize> Core<D, M> {
    /// The capacitance matrix of the mesh stiffness `k` (N/m), factored.
    #[inline(always)]
    pub(super) fn factor_mesh(&self, k: &[f64; M]) -> Factored<M> {
        // 1/(c_k |k|): a zero stiffness of either sign is an open mesh (+∞); a negative,
        // infinite or NaN one fails `ok` (k·0 is 0 for a finite k, NaN otherwise).
        let ok = k
            .iter()
            .fold(true, |ok, &k| ok & (k >= 0.0) & (k * 0.0 == 0.0));
        let c_inv = k.map(|k| 1.0 / (self.c_k * k.abs()));
        factor_capacitance(&self.g_cols, c_inv, ok)
    }

    /// y0 = A0⁻¹ b, column by column in their order (vectorisable). The ring's and sun's
    /// columns and rows hold one entry, on the diagonal (see [`Self::new`]): their other
    /// products are exact zeros, which leave every sum as it was (the same bits), so they
    /// are skipped: the coupled block (12 × 12 for N = 3, three 4-lane vectors a column)
    /// and the six diagonal entries instead of 18 × 18.
    #[inline(always)]
    pub(super) fn solve_free(&self, rhs: &[f64; D]) -> [f64; D] {
        // In blocks of four rows (one 4-lane register each in the AVX2 build). The rows
        // past the coupled block in the last block are the columns' zero padding
        // (4⌈n/4⌉ ≤ n + 3 < D), summed and dropped. `black_box` (an identity) keeps the
        // compiler from vectorising the sums in the order of their scatter into y: it
        // then split the columns into 2-, 1- and 4-lane pieces with shuffles, ≈ 85
        // instructions a step more (callgrind: the sums 159 → 84 instructions a step).
        let nc = D - DECOUPLED.len();
        let blocks = nc.div_ceil(4);
        let mut yc = [0.0; D];
        for c in 0..nc {
            let (col, r) = (&self.a0_inv_coupled[c], rhs[coupled(c)]);
            for b in 0..blocks {
                for l in 0..4 {
                    yc[4 * b + l] += col[4 * b + l] * r;
                }
            }
        }
        let yc = std::hint::black_box(yc);
        let mut y = [0.0; D];
        for c in 0..nc {
            y[coupled(c)] = yc[c];
        }
        for j in DECOUPLED {
            y[j] += self.a0_inv_diag[j] * rhs[j];
        }
        y
    }

    /// g of (C⁻¹ + G) g = Wᵀy0 + `wu_offset`/c_k (`wy0` = Wᵀy0, `wu_offset` = Wᵀu +
    /// offset) into `g`, or the error of a stiffness the factorisation refused. (In
    /// place: how g travels decides how the compiler keeps it, in registers or in memory
    /// element by element; the contact pass solves into a local and copies, 38
    /// instructions a step fewer there, callgrind.)
    #[inline(always)]
    pub(super) fn solve_meshes(
        &self,
        fac: &Factored<M>,
        wy0: &[f64; M],
        wu_offset: &[f64; M],
        dt: f64,
        g: &mut [f64; M],
    ) -> Result<(), SimError> {
        for j in 0..M {
            g[j] = wy0[j] + wu_offset[j] * self.inv_c_k;
        }
        fac.solve(g);
        if !fac.ok {
            return Err(SimError::Singular {
                time_s: (self.step + 1) as f64 * dt,
                step: self.step + 1,
            });
        }
        Ok(())
    }

    /// y = y0 − Z g.
    #[inline(always)]
    pub(super) fn with_meshes(&self, mut y: [f64; D], g: &[f64; M]) -> [f64; D] {
        for (col, f) in self.z_cols.iter().zip(g) {
            for i in 0..D {
                y[i] -= col[i] * f;
            }
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Core, StepParams};
    use super::*;
    use crate::dynamics::RunConfig;
    use crate::dynamics::model::Model;
    use crate::gearset::GearSet;

    /// Factors and solves; whether the factorisation accepted the matrix.
    fn solve_capacitance<const M: usize>(
        g_cols: &[[f64; M]; M],
        c_inv: [f64; M],
        x: &mut [f64; M],
    ) -> bool {
        let f = factor_capacitance(g_cols, c_inv, true);
        f.solve(x);
        f.ok
    }

    /// The row-by-row elimination the column form replaced (the reference of the test
    /// below): multipliers, eliminated rows, reciprocal pivots.
    type RowFactors<const M: usize> = ([[f64; M]; M], [[f64; M]; M], [f64; M]);

    fn factor_by_rows<const M: usize>(g_cols: &[[f64; M]; M], c_inv: [f64; M]) -> RowFactors<M> {
        let mut h: [[f64; M]; M] = std::array::from_fn(|i| std::array::from_fn(|k| g_cols[k][i]));
        for i in 0..M {
            h[i][i] += c_inv[i];
        }
        let (mut lower, mut pivot_inv) = ([[0.0; M]; M], [0.0; M]);
        for j in 0..M {
            pivot_inv[j] = 1.0 / h[j][j];
            let row = h[j];
            for i in j + 1..M {
                let l = h[i][j] * pivot_inv[j];
                lower[i][j] = l;
                for k in j + 1..M {
                    h[i][k] -= l * row[k];
                }
            }
        }
        (lower, h, pivot_inv)
    }

    /// The column elimination gives every multiplier, eliminated entry and pivot of the
    /// row-by-row one bit for bit (the step's outputs rest on it): yang2017's G, which is
    /// symmetric only to rounding, with the paper's stiffness range, one mesh open, and
    /// 8 meshes (two 4-lane blocks a column) of entries over six decades.
    #[test]
    fn the_column_elimination_has_the_row_elimination_s_bits() {
        fn check<const M: usize>(g_cols: &[[f64; M]; M], c_inv: [f64; M]) {
            let f = factor_capacitance(g_cols, c_inv, true);
            let (lower, upper, pivot_inv) = factor_by_rows(g_cols, c_inv);
            for i in 0..M {
                assert_eq!(
                    f.pivot_inv[i].to_bits(),
                    pivot_inv[i].to_bits(),
                    "pivot {i}"
                );
                for k in i + 1..M {
                    let (u, l) = (f.upper_cols[k][i], f.lower_cols[i][k]);
                    assert_eq!(u.to_bits(), upper[i][k].to_bits(), "U {i} {k}: {u}");
                    assert_eq!(l.to_bits(), lower[k][i].to_bits(), "L {k} {i}: {l}");
                }
            }
        }
        let gs = GearSet::load("yang2017").unwrap();
        let model = Model::new(&gs, gs.mass_matrix);
        let core = Core::<18, 6>::new(&model, StepParams::for_run(&gs, &RunConfig::paper(237.0)));
        for k in [
            [4.0e8, 5.0e8, 3.0e8, 6.0e8, 2.0e8, 5.5e8],
            [4.0e8, 0.0, 3.0e8, 6.0e8, 2.0e8, 5.5e8],
        ] {
            check(&core.g_cols, k.map(|k| 1.0 / (core.c_k * k)));
        }
        // A Gram matrix plus a diagonal: positive definite, not symmetric bit for bit.
        let w: [[f64; 8]; 11] = std::array::from_fn(|r| {
            std::array::from_fn(|j| {
                ((r * 8 + j) as f64 * 0.61).sin() * 10f64.powi((r + j) as i32 % 6)
            })
        });
        let g_cols: [[f64; 8]; 8] = std::array::from_fn(|k| {
            std::array::from_fn(|i| (0..11).map(|r| w[r][i] * w[r][k]).sum())
        });
        check(&g_cols, std::array::from_fn(|j| 1.0 + j as f64));
    }

    #[test]
    fn the_capacitance_system_is_solved() {
        // G = [[2, 1], [1, 3]], C⁻¹ = diag(1, 2): [[3, 1], [1, 5]] x = [4, 6] → x = [1, 1].
        let g = [[2.0, 1.0], [1.0, 3.0]];
        let mut x = [4.0, 6.0];
        assert!(solve_capacitance(&g, [1.0, 2.0], &mut x));
        assert!(
            (x[0] - 1.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15,
            "{x:?}"
        );
    }

    /// The yang2017 model's own 6 × 6 system at the paper's mesh stiffnesses, against
    /// nalgebra's LU: agreement to 1e-12 relative (C⁻¹ + G = S⁻¹(I + S G S)S⁻¹ with
    /// I + S G S's eigenvalues between 1 and ≈ 10³, so rounding stays near 1e-13). One
    /// mesh open (k_j = 0, C⁻¹_jj = ∞) gives x_j = 0 exactly and the other five the
    /// solution of the system without mesh j; a NaN, infinite or negative stiffness is
    /// refused.
    #[test]
    fn the_capacitance_solve_matches_a_dense_solver() {
        let gs = GearSet::load("yang2017").unwrap();
        let model = Model::new(&gs, gs.mass_matrix);
        let mut config = RunConfig::paper(237.0);
        config.faults.clear();
        let core = Core::<18, 6>::new(&model, StepParams::for_run(&gs, &config));
        let rhs = [1.0e6, -2.0e6, 0.5e6, 3.0e6, -1.5e6, 0.25e6];
        for k in [
            [4.0e8, 5.0e8, 3.0e8, 6.0e8, 2.0e8, 5.5e8],
            [4.0e8, 0.0, 3.0e8, 6.0e8, 2.0e8, 5.5e8],
        ] {
            let open: Vec<usize> = (0..6).filter(|&j| k[j] == 0.0).collect();
            let kept: Vec<usize> = (0..6).filter(|&j| k[j] > 0.0).collect();
            let n = kept.len();
            let h = nalgebra::DMatrix::from_fn(n, n, |a, b| {
                let (i, j) = (kept[a], kept[b]);
                core.g_cols[j][i] + if i == j { 1.0 / (core.c_k * k[i]) } else { 0.0 }
            });
            let want = h
                .lu()
                .solve(&nalgebra::DVector::from_fn(n, |a, _| rhs[kept[a]]))
                .unwrap();
            let fac = core.factor_mesh(&k);
            assert!(fac.ok);
            let mut x = rhs;
            fac.solve(&mut x);
            for (a, &j) in kept.iter().enumerate() {
                assert!(
                    (x[j] - want[a]).abs() <= 1e-12 * want.amax(),
                    "x{j}: {} against {}",
                    x[j],
                    want[a]
                );
            }
            for &j in &open {
                assert_eq!(x[j], 0.0, "open mesh {j}");
            }
        }
        for bad in [f64::NAN, f64::INFINITY, -1.0e8] {
            let k = [4.0e8, bad, 3.0e8, 6.0e8, 2.0e8, 5.5e8];
            assert!(!core.factor_mesh(&k).ok, "stiffness {bad} accepted");
        }
    }
}
