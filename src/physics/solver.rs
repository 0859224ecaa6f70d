//! Direct O(n) solve of the implicit system: a symmetric positive definite matrix in 3x3 blocks,
//! block-pentadiagonal (each bending term couples vertices i-1, i, i+1), stored as a scalar
//! lower band of half-bandwidth 8 and factored by banded Cholesky.

/// Scalar half-bandwidth: two neighbouring vertices of 3 unknowns each, minus one.
pub const BAND: usize = 8;

/// Lower band of an SPD matrix: `rows[i][d]` is entry (i, i - d). Factored in place.
#[derive(Debug, Clone, Default)]
pub struct BandedSpd {
    rows: Vec<[f64; BAND + 1]>,
    /// Reciprocal of the Cholesky diagonal after `factor`.
    inv_diag: Vec<f64>,
}

impl BandedSpd {
    pub fn new(n: usize) -> Self {
        Self { rows: vec![[0.0; BAND + 1]; n], inv_diag: vec![0.0; n] }
    }

    pub fn clear(&mut self) {
        for r in &mut self.rows {
            *r = [0.0; BAND + 1];
        }
    }

    /// Adds `value` to entry (i, j), `j <= i`, `i - j <= BAND`.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        self.rows[i][i - j] += value;
    }

    /// Cholesky factorisation L L^T in place. `min_pivot[i]` is a lower bound the exact pivots
    /// are known to respect (the lumped mass: the matrix is M + a PSD part, whose Schur
    /// complements never fall below M's), used to absorb round-off in very stiff systems.
    pub fn factor(&mut self, min_pivot: impl Fn(usize) -> f64) {
        let n = self.rows.len();
        for i in 0..n {
            let lo = i.saturating_sub(BAND);
            for j in lo..=i {
                let mut sum = self.rows[i][i - j];
                // Columns k < j shared by rows i and j inside the band.
                for k in lo..j {
                    sum -= self.rows[i][i - k] * self.rows[j][j - k];
                }
                if j == i {
                    let floor = min_pivot(i);
                    let pivot = if sum > floor { sum } else { floor };
                    let d = pivot.sqrt();
                    self.rows[i][0] = d;
                    self.inv_diag[i] = 1.0 / d;
                } else {
                    self.rows[i][i - j] = sum * self.inv_diag[j];
                }
            }
        }
    }

    /// Solves A x = b in place using the factorisation.
    // Index loops mirror the band layout (rows[i][i - k]); iterators would hide it.
    #[allow(clippy::needless_range_loop)]
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.rows.len();
        for i in 0..n {
            let lo = i.saturating_sub(BAND);
            let mut sum = b[i];
            for k in lo..i {
                sum -= self.rows[i][i - k] * b[k];
            }
            b[i] = sum * self.inv_diag[i];
        }
        for i in (0..n).rev() {
            let hi = (i + BAND).min(n - 1);
            let mut sum = b[i];
            for k in i + 1..=hi {
                sum -= self.rows[k][k - i] * b[k];
            }
            b[i] = sum * self.inv_diag[i];
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_banded_spd_system_exactly() {
        // A = B B^T + I with B lower banded: SPD with half-bandwidth BAND.
        let n = 20;
        let mut dense = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                let mut s = if i == j { 1.0 } else { 0.0 };
                for k in 0..n {
                    let b = |r: usize, c: usize| {
                        if c <= r && r - c <= BAND / 2 {
                            ((r * 7 + c * 3) % 5) as f64 * 0.3 - 0.5
                        } else {
                            0.0
                        }
                    };
                    s += b(i, k) * b(j, k);
                }
                dense[i][j] = s;
            }
        }
        let mut m = BandedSpd::new(n);
        for i in 0..n {
            for j in i.saturating_sub(BAND)..=i {
                m.add(i, j, dense[i][j]);
            }
        }
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b: Vec<f64> =
            (0..n).map(|i| (0..n).map(|j| dense[i][j] * x_true[j]).sum()).collect();
        m.factor(|_| 0.0);
        m.solve(&mut b);
        for i in 0..n {
            assert!((b[i] - x_true[i]).abs() < 1e-12, "{i}: {} vs {}", b[i], x_true[i]);
        }
    }
}
