//! The small Sherman–Morrison–Woodbury system of each step, (I + S G S) t = S Wᵀ y, and
//! the step's solve around it: y₀ = A0⁻¹b, then y = y₀ − Z (s∘t).

// The step walks several fixed-size arrays in lockstep; index loops say that more plainly
// than nested zips and compile to the same unrolled code.
#![allow(clippy::needless_range_loop)]

use super::super::config::SimError;
use super::{Core, DECOUPLED, coupled};

/// Solves (I + S G S) t = rhs in place by Gaussian elimination without pivoting, the
/// right-hand side eliminated with the rows (Golub & Van Loan, *Matrix Computations*,
/// 4th ed., §3.2 and §4.2: no pivoting is needed for a symmetric positive definite
/// matrix; here G is a Gram matrix and S ≥ 0, so every pivot is ≥ 1). Each row update
/// runs over the entries right of the pivot (those left of it are never read again), a
/// loop of fixed length for each pivot that the compiler unrolls and vectorises:
/// ≈ 380 instructions a step for M = 6 (callgrind), against ≈ 520 when every update ran
/// over the whole row and ≈ 640 for the LDLᵀ with triangular inner loops before that.
/// Returns false if a pivot is not positive and finite (a NaN or infinite stiffness).
#[inline(always)]
pub(super) fn solve_capacitance<const M: usize>(
    g: &[[f64; M]; M],
    s: &[f64; M],
    t: &mut [f64; M],
) -> bool {
    let mut h = [[0.0; M]; M];
    for i in 0..M {
        for k in 0..M {
            h[i][k] = s[i] * g[i][k] * s[k];
        }
        h[i][i] += 1.0;
    }
    let mut pivot_inv = [0.0; M];
    // Every pivot is checked after the elimination, not inside it: an early return kept
    // the whole of `h` in memory around each pivot (≈ 26 instructions a pivot, callgrind),
    // and a flag accumulated pivot by pivot became ≈ 12 integer instructions a pivot. A
    // bad pivot only makes the rest of the solve garbage, which the caller never reads.
    let mut pivots = [0.0; M];
    for j in 0..M {
        let d = h[j][j];
        pivots[j] = d;
        pivot_inv[j] = 1.0 / d;
        let row = h[j];
        for i in j + 1..M {
            let l = h[i][j] * pivot_inv[j];
            for k in j + 1..M {
                h[i][k] -= l * row[k];
            }
            t[i] -= l * t[j];
        }
    }
    for i in (0..M).rev() {
        let mut x = t[i];
        for k in i + 1..M {
            x -= h[i][k] * t[k];
        }
        t[i] = x * pivot_inv[i];
    }
    // d > 0 and finite (0·d is 0 for a finite d, NaN for ±∞ and NaN), as float
    // comparisons: `d < ∞` became integer tests of the bits.
    pivots
        .iter()
        .fold(true, |ok, &d| ok & (d > 0.0) & (d * 0.0 == 0.0))
}

/// A step's solution y (carrier frame) with Wᵀy₀ and s∘t of its Woodbury solve.
pub(super) struct Solved<const D: usize, const M: usize> {
    pub(super) y: [f64; D],
    pub(super) wy0: [f64; M],
    pub(super) st: [f64; M],
}

impl<const D: usize, const M: usize> Core<D, M> {
    /// y = (A0 + Σ c_k k_j w_j w_jᵀ)⁻¹ b with the current mesh stiffness (carrier frame),
    /// with Wᵀy₀ (y₀ = A0⁻¹b) and s∘t, from which the caller gets Wᵀy = Wᵀy₀ − G (s∘t)
    /// in M² contiguous multiply-adds instead of M gathers, and the mesh forces.
    #[inline(always)]
    pub(super) fn solve_projected(
        &self,
        rhs: &[f64; D],
        dt: f64,
    ) -> Result<Solved<D, M>, SimError> {
        // y = A0⁻¹ b, column by column in their order (vectorisable). The ring's and sun's
        // columns and rows hold one entry, on the diagonal (see [`Self::new`]): their other
        // products are exact zeros, which leave every sum as it was (the same bits), so
        // they are skipped: the coupled block (12 × 12 for N = 3, three 4-lane vectors a
        // column) and the six diagonal entries instead of 18 × 18.
        let nc = D - DECOUPLED.len();
        let mut yc = [0.0; D];
        for c in 0..nc {
            let (col, r) = (&self.a0_inv_coupled[c], rhs[coupled(c)]);
            for i in 0..nc {
                yc[i] += col[i] * r;
            }
        }
        let mut y = [0.0; D];
        for c in 0..nc {
            y[coupled(c)] = yc[c];
        }
        for j in DECOUPLED {
            y[j] += self.a0_inv_diag[j] * rhs[j];
        }
        // (I + S G S) t = S Wᵀ y, S = √(c_k k).
        let mut s = [0.0; M];
        let mut t = [0.0; M];
        let wy = self.wt.dots(&y);
        for j in 0..M {
            s[j] = (self.c_k * self.mesh_k[j]).sqrt();
            t[j] = s[j] * wy[j];
        }
        if !solve_capacitance(&self.g, &s, &mut t) {
            return Err(SimError::Singular {
                time_s: (self.step + 1) as f64 * dt,
                step: self.step + 1,
            });
        }
        let mut st = [0.0; M];
        for j in 0..M {
            st[j] = t[j] * s[j];
        }
        for (col, f) in self.z_cols.iter().zip(&st) {
            for i in 0..D {
                y[i] -= col[i] * f;
            }
        }
        Ok(Solved { y, wy0: wy, st })
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Core, StepParams};
    use super::*;
    use crate::dynamics::RunConfig;
    use crate::dynamics::model::Model;
    use crate::gearset::GearSet;

    #[test]
    fn the_capacitance_system_is_solved() {
        // G = [[2, 1], [1, 3]], S = diag(1, 2): H = [[3, 2], [2, 13]]; H x = [5, 15] → x = [1, 1].
        let g = [[2.0, 1.0], [1.0, 3.0]];
        let mut t = [5.0, 15.0];
        assert!(solve_capacitance(&g, &[1.0, 2.0], &mut t));
        assert!(
            (t[0] - 1.0).abs() < 1e-14 && (t[1] - 1.0).abs() < 1e-14,
            "{t:?}"
        );
    }

    /// The yang2017 model's own 6 × 6 system at the paper's mesh stiffnesses, against
    /// nalgebra's LU: agreement to 1e-12 relative (the matrix is well conditioned: its
    /// eigenvalues are ≥ 1 and ≈ 10³ at most, so rounding stays near 1e-13). One mesh
    /// open (S_j = 0) leaves t_j = rhs_j; a NaN stiffness is refused.
    #[test]
    fn the_capacitance_solve_matches_a_dense_solver() {
        let gs = GearSet::load("yang2017").unwrap();
        let model = Model::new(&gs, gs.mass_matrix);
        let mut config = RunConfig::paper(237.0);
        config.faults.clear();
        let core = Core::<18, 6>::new(&model, StepParams::for_run(&gs, &config));
        let rhs = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25];
        for k in [
            [4.0e8, 5.0e8, 3.0e8, 6.0e8, 2.0e8, 5.5e8],
            [4.0e8, 0.0, 3.0e8, 6.0e8, 2.0e8, 5.5e8],
        ] {
            let s: [f64; 6] = std::array::from_fn(|j| (core.c_k * k[j]).sqrt());
            let h = nalgebra::DMatrix::from_fn(6, 6, |i, j| {
                f64::from(u8::from(i == j)) + s[i] * core.g[i][j] * s[j]
            });
            let want = h
                .lu()
                .solve(&nalgebra::DVector::from_row_slice(&rhs))
                .unwrap();
            let mut t = rhs;
            assert!(solve_capacitance(&core.g, &s, &mut t));
            for j in 0..6 {
                assert!(
                    (t[j] - want[j]).abs() <= 1e-12 * want.amax(),
                    "t{j}: {} against {}",
                    t[j],
                    want[j]
                );
            }
            if k[1] == 0.0 {
                assert_eq!(t[1], rhs[1]);
            }
        }
        let mut t = rhs;
        assert!(!solve_capacitance(&core.g, &[f64::NAN; 6], &mut t));
    }
}
