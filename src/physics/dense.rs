//! Dense symmetric positive definite solves for the quasi-static Newton step: Cholesky in
//! place (row-major, lower triangle), with a diagonal shift when the matrix is not positive
//! definite (the [`NewtonSystem`] of rods up to `statics::DENSE_MAX_VERTICES`, where it is as
//! fast as the chain factor), and the general solve of the lagged forces'
//! Newton update.

use super::newton::NewtonSystem;

/// Factors the `n x n` symmetric matrix `a` (row-major; only the lower triangle is read) as
/// `L L^T` in place (L in the lower triangle). False if a pivot is not positive (the matrix is
/// not numerically positive definite); `a` is then garbage.
pub fn cholesky(a: &mut [f64], n: usize) -> bool {
    // The default bristle's 8 unknowns get a copy with constant bounds (unrolled; the same
    // arithmetic in the same order, so the same bits).
    match n {
        8 => cholesky_in(&mut a[..64], 8),
        _ => cholesky_in(a, n),
    }
}

#[inline(always)]
fn cholesky_in(a: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        let inv = 1.0 / d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s * inv;
        }
    }
    true
}

/// Solves `L L^T x = b` in place with the factor from [`cholesky`].
pub fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    match n {
        8 => cholesky_solve_in(&l[..64], 8, &mut b[..8]),
        _ => cholesky_solve_in(l, n, b),
    }
}

#[inline(always)]
fn cholesky_solve_in(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

/// A dense symmetric Newton matrix (row-major; the lower triangle is what the factor reads)
/// and its Cholesky factor.
#[derive(Debug, Clone, Default)]
pub struct DenseHessian {
    n: usize,
    matrix: Vec<f64>,
    factor: Vec<f64>,
}

impl DenseHessian {
    pub fn new(n: usize) -> Self {
        DenseHessian { n, matrix: vec![0.0; n * n], factor: vec![0.0; n * n] }
    }

    /// The matrix, `n * n` row-major, for assembly.
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.matrix
    }
}

impl NewtonSystem for DenseHessian {
    fn largest_diagonal(&self) -> f64 {
        let n = self.n;
        (0..n).map(|i| self.matrix[i * n + i].abs()).fold(0.0, f64::max)
    }

    fn factor(&mut self, shift: f64) -> bool {
        let n = self.n;
        self.factor.copy_from_slice(&self.matrix);
        for i in 0..n {
            self.factor[i * n + i] += shift;
        }
        cholesky(&mut self.factor, n)
    }

    fn solve(&self, b: &mut [f64]) {
        cholesky_solve(&self.factor, self.n, b);
    }
}

/// Solves the general `n x n` system `a x = b` (row-major) in place by Gaussian elimination
/// with partial pivoting; `b` becomes x. False if (numerically) singular.
pub fn solve_general(a: &mut [f64], n: usize, b: &mut [f64]) -> bool {
    let scale = a[..n * n].iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return false;
    }
    for col in 0..n {
        let pivot = (col..n).max_by(|&p, &q| a[p * n + col].abs().total_cmp(&a[q * n + col].abs()));
        let Some(p) = pivot else { return false };
        if a[p * n + col].abs() <= 1e-12 * scale {
            return false;
        }
        if p != col {
            for k in 0..n {
                a.swap(p * n + k, col * n + k);
            }
            b.swap(p, col);
        }
        let d = a[col * n + col];
        for r in col + 1..n {
            let f = a[r * n + col] / d;
            if f != 0.0 {
                for k in col..n {
                    a[r * n + k] -= f * a[col * n + k];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut x = b[col];
        for k in col + 1..n {
            x -= a[col * n + k] * b[k];
        }
        b[col] = x / a[col * n + col];
    }
    b[..n].iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_an_spd_system_and_the_shift_handles_an_indefinite_one() {
        // A = B B^T + I for a fixed B.
        let n = 7;
        let b: Vec<f64> = (0..n * n).map(|k| ((k * 37 % 11) as f64 - 5.0) * 0.2).collect();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| b[i * n + k] * b[j * n + k]).sum::<f64>()
                    + if i == j { 1.0 } else { 0.0 };
            }
        }
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
        let mut rhs: Vec<f64> =
            (0..n).map(|i| (0..n).map(|j| a[i * n + j] * x_true[j]).sum()).collect();
        let mut system = DenseHessian::new(n);
        system.matrix_mut().copy_from_slice(&a);
        assert_eq!(system.factor_shifted(), Some(0.0));
        system.solve(&mut rhs);
        for i in 0..n {
            assert!((rhs[i] - x_true[i]).abs() < 1e-12, "{i}: {} vs {}", rhs[i], x_true[i]);
        }
        // diag(1, -1): not positive definite; the shifted solve still returns a finite
        // descent direction (positive along the positive-curvature axis).
        let mut indefinite = DenseHessian::new(2);
        indefinite.matrix_mut().copy_from_slice(&[1.0, 0.0, 0.0, -1.0]);
        let mut g = [1.0, 1.0];
        assert!(indefinite.factor_shifted().is_some_and(|s| s > 1.0));
        indefinite.solve(&mut g);
        assert!(g[0] > 0.0 && g[1] > 0.0 && g.iter().all(|v| v.is_finite()), "{g:?}");
        // A general (non-symmetric) system, and a singular one.
        let mut m = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let mut rhs = [7.0, 3.0, 6.0];
        assert!(solve_general(&mut m, 3, &mut rhs));
        for (got, want) in rhs.iter().zip([1.0, 2.0, 3.0]) {
            assert!((got - want).abs() < 1e-12, "{rhs:?}");
        }
        let mut singular = [1.0, 2.0, 2.0, 4.0];
        assert!(!solve_general(&mut singular, 2, &mut [1.0, 1.0]));
    }
}
