//! Direct O(n) solve of the implicit system: a symmetric positive definite matrix in 3x3 blocks,
//! block-pentadiagonal (each bending term couples vertices i-1, i, i+1; all (i-1, i+1) blocks
//! are kept), factored by block L D L^T (equivalent to a banded factorisation of half-bandwidth
//! 8 over the 3n scalar unknowns, without pivoting: the matrix is SPD).

use glam::{DMat3, DVec3};

/// The implicit system as 3x3 blocks: `diag[i]` = A(i, i), `sub1[i]` = A(i, i-1), `sub2[i]` =
/// A(i, i-2), factored as block L D L^T (unit block-lower L with two sub-diagonals): fixed-size
/// glam blocks, no index arithmetic in the inner loops.
#[derive(Debug, Clone, Default)]
pub struct BlockPentadiagonal {
    pub diag: Vec<DMat3>,
    pub sub1: Vec<DMat3>,
    pub sub2: Vec<DMat3>,
    d_inv: Vec<DMat3>,
}

impl BlockPentadiagonal {
    pub fn new(blocks: usize) -> Self {
        Self {
            diag: vec![DMat3::ZERO; blocks],
            sub1: vec![DMat3::ZERO; blocks],
            sub2: vec![DMat3::ZERO; blocks],
            d_inv: vec![DMat3::ZERO; blocks],
        }
    }

    pub fn clear(&mut self) {
        for m in self.diag.iter_mut().chain(&mut self.sub1).chain(&mut self.sub2) {
            *m = DMat3::ZERO;
        }
    }

    /// Block L D L^T in place: afterwards `sub1`/`sub2` hold L's blocks and `diag` holds D.
    /// `floor[i]` is a scalar the exact D_i dominates (the lumped mass: the matrix is M plus a
    /// PSD part); a D_i that round-off made singular is replaced by its diagonal, floored.
    pub fn factor(&mut self, floor: impl Fn(usize) -> f64) {
        // The common bristle (4 free vertices) gets its own unrolled copy: same arithmetic.
        match self.diag.len() {
            4 => self.factor_n(4, floor),
            n => self.factor_n(n, floor),
        }
    }

    #[inline(always)]
    fn factor_n(&mut self, n: usize, floor: impl Fn(usize) -> f64) {
        // Equal lengths up front let the compiler drop the bounds checks in the loop.
        let diag = &mut self.diag[..n];
        let sub1 = &mut self.sub1[..n];
        let sub2 = &mut self.sub2[..n];
        let d_inv = &mut self.d_inv[..n];
        for i in 0..n {
            let mut d = diag[i];
            if i >= 2 {
                // L(i, i-2) = A(i, i-2) D(i-2)^-1
                let a2 = sub2[i];
                let l2 = a2 * d_inv[i - 2];
                sub2[i] = l2;
                // A(i, i-1) - L(i, i-2) D(i-2) L(i-1, i-2)^T, with L(i,i-2) D(i-2) = A(i,i-2).
                let l_prev = sub1[i - 1];
                sub1[i] -= a2 * l_prev.transpose();
                d -= l2 * a2.transpose();
            }
            if i >= 1 {
                let a1 = sub1[i];
                let l1 = a1 * d_inv[i - 1];
                sub1[i] = l1;
                d -= l1 * a1.transpose();
            }
            // glam's inverse and determinant, sharing the cofactors (same bits, half the work).
            let c0 = d.y_axis.cross(d.z_axis);
            let c1 = d.z_axis.cross(d.x_axis);
            let c2 = d.x_axis.cross(d.y_axis);
            let det = d.z_axis.dot(c2);
            let r = DVec3::splat(det.recip());
            let mut inv = DMat3::from_cols(c0 * r, c1 * r, c2 * r).transpose();
            if !(det > 0.0 && inv.is_finite()) {
                let f = floor(i);
                let dd = DVec3::new(d.x_axis.x.max(f), d.y_axis.y.max(f), d.z_axis.z.max(f));
                d = DMat3::from_diagonal(dd);
                inv = DMat3::from_diagonal(dd.recip());
            }
            diag[i] = d;
            d_inv[i] = inv;
        }
    }

    /// Solves A x = b in place using the factorisation.
    pub fn solve(&self, b: &mut [DVec3]) {
        match b.len() {
            4 => self.solve_n(&mut b[..4]),
            _ => self.solve_n(b),
        }
    }

    #[inline(always)]
    fn solve_n(&self, b: &mut [DVec3]) {
        let n = b.len();
        let (sub1, sub2, d_inv) = (&self.sub1[..n], &self.sub2[..n], &self.d_inv[..n]);
        if n == 0 {
            return;
        }
        let (mut b2, mut b1) = (DVec3::ZERO, b[0]);
        for i in 1..n {
            let mut y = b[i] - sub1[i] * b1;
            if i >= 2 {
                y -= sub2[i] * b2;
            }
            b[i] = y;
            (b2, b1) = (b1, y);
        }
        for (x, d_inv) in b.iter_mut().zip(d_inv) {
            *x = *d_inv * *x;
        }
        let (mut x2, mut x1) = (DVec3::ZERO, b[n - 1]);
        for i in (0..n - 1).rev() {
            let mut x = b[i] - mul_transpose(&sub1[i + 1], x1);
            if i + 2 < n {
                x -= mul_transpose(&sub2[i + 2], x2);
            }
            b[i] = x;
            (x2, x1) = (x1, x);
        }
    }
}

/// `m^T v` without forming the transpose (the same products and sums as glam's).
#[inline]
fn mul_transpose(m: &DMat3, v: DVec3) -> DVec3 {
    DVec3::new(m.x_axis.dot(v), m.y_axis.dot(v), m.z_axis.dot(v))
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    #[test]
    fn block_ldlt_solves_a_block_pentadiagonal_spd_system() {
        // A = B B^T + C C^T + I with B blocks at (i, i), (i, i-1) and C at (i, i), (i, i-2).
        let nb = 7;
        let n = 3 * nb;
        let entry =
            |r: usize, c: usize, salt: usize| ((r * 7 + c * 3 + salt) % 5) as f64 * 0.3 - 0.5;
        let b = |r: usize, c: usize| {
            let (br, bc) = (r / 3, c / 3);
            if bc <= br && br - bc <= 1 {
                entry(r, c, 1)
            } else {
                0.0
            }
        };
        let cc = |r: usize, c: usize| {
            let (br, bc) = (r / 3, c / 3);
            if bc <= br && (br - bc == 0 || br - bc == 2) {
                entry(r, c, 2)
            } else {
                0.0
            }
        };
        let mut dense = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..n {
                let mut s = if i == j { 1.0 } else { 0.0 };
                for k in 0..n {
                    s += b(i, k) * b(j, k) + cc(i, k) * cc(j, k);
                }
                dense[i][j] = s;
            }
        }
        let block_of = |bi: usize, bj: usize| {
            let col = |c: usize| {
                DVec3::new(
                    dense[3 * bi][3 * bj + c],
                    dense[3 * bi + 1][3 * bj + c],
                    dense[3 * bi + 2][3 * bj + c],
                )
            };
            DMat3::from_cols(col(0), col(1), col(2))
        };
        let mut m = BlockPentadiagonal::new(nb);
        for bi in 0..nb {
            m.diag[bi] = block_of(bi, bi);
            if bi >= 1 {
                m.sub1[bi] = block_of(bi, bi - 1);
            }
            if bi >= 2 {
                m.sub2[bi] = block_of(bi, bi - 2);
            }
        }
        let x_true: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let rhs: Vec<f64> = (0..n).map(|i| (0..n).map(|j| dense[i][j] * x_true[j]).sum()).collect();
        let mut v: Vec<DVec3> =
            (0..nb).map(|i| DVec3::new(rhs[3 * i], rhs[3 * i + 1], rhs[3 * i + 2])).collect();
        m.factor(|_| 0.0);
        m.solve(&mut v);
        for i in 0..n {
            let got = v[i / 3][i % 3];
            assert!((got - x_true[i]).abs() < 1e-12, "{i}: {got} vs {}", x_true[i]);
        }
    }
}
