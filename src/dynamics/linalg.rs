//! Small allocation-free linear algebra for the step loop.

use nalgebra::DMatrix;

/// A sparse matrix in compressed rows, built from a dense one by dropping exact zeros
/// (the structural zeros of the model's block structure).
#[derive(Debug, Clone)]
pub struct SparseRows {
    row_start: Vec<usize>,
    col: Vec<usize>,
    val: Vec<f64>,
}

impl SparseRows {
    /// Compresses `dense`.
    pub fn from_dense(dense: &DMatrix<f64>) -> Self {
        let mut row_start = vec![0];
        let mut col = Vec::new();
        let mut val = Vec::new();
        for i in 0..dense.nrows() {
            for j in 0..dense.ncols() {
                let x = dense[(i, j)];
                if x != 0.0 {
                    col.push(j);
                    val.push(x);
                }
            }
            row_start.push(col.len());
        }
        Self {
            row_start,
            col,
            val,
        }
    }

    /// y = A x.
    #[inline]
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate() {
            let mut s = 0.0;
            for k in self.row_start[i]..self.row_start[i + 1] {
                s += self.val[k] * x[self.col[k]];
            }
            *yi = s;
        }
    }

    /// y −= A x.
    #[inline]
    pub fn mul_sub(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate() {
            let mut s = 0.0;
            for k in self.row_start[i]..self.row_start[i + 1] {
                s += self.val[k] * x[self.col[k]];
            }
            *yi -= s;
        }
    }
}

/// Solves H x = b in place for a symmetric positive-definite `h` (n×n, row-major,
/// overwritten by its Cholesky factor); `b` becomes x. Returns false if `h` is not
/// positive definite.
#[inline]
pub fn cholesky_solve(h: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = h[j * n + j];
        for k in 0..j {
            d -= h[j * n + k] * h[j * n + k];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let ljj = d.sqrt();
        h[j * n + j] = ljj;
        let inv = 1.0 / ljj;
        for i in j + 1..n {
            let mut s = h[i * n + j];
            for k in 0..j {
                s -= h[i * n + k] * h[j * n + k];
            }
            h[i * n + j] = s * inv;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= h[i * n + k] * b[k];
        }
        b[i] = s / h[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= h[k * n + i] * b[k];
        }
        b[i] = s / h[i * n + i];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_spd_system() {
        // H = [[4, 2], [2, 3]], b = [2, 1] → x = [0.5, 0].
        let mut h = [4.0, 2.0, 2.0, 3.0];
        let mut b = [2.0, 1.0];
        assert!(cholesky_solve(&mut h, &mut b, 2));
        assert!((b[0] - 0.5).abs() < 1e-15 && b[1].abs() < 1e-15);
    }

    #[test]
    fn sparse_rows_match_dense() {
        let d = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 2.0, 0.0, 3.0, 0.0]);
        let s = SparseRows::from_dense(&d);
        assert_eq!(s.val.len(), 3);
        let mut y = [0.0; 2];
        s.mul(&[1.0, 1.0, 1.0], &mut y);
        assert_eq!(y, [3.0, 3.0]);
    }
}
