//! The Newton matrix of a chain of edges in edge-direction coordinates, factored in time
//! linear in its length: a block-tridiagonal part (bending couples neighbouring edges; the
//! retraction's geometric terms sit on the diagonal) plus the point terms, which reach every
//! edge before their point because positions are running sums of the edges.
//!
//! With `p_j` the two coordinates of free edge j, the far vertex of edge j moves by
//! `y_j = sum_{i <= j} L_i p_i` (`L_i`, 3 x 2: the edge's length times its tangent basis), and
//! the matrix is that of the quadratic form
//! `1/2 sum_j p_j^T A_j p_j + sum_j p_j^T E_j p_j+1 + 1/2 sum_j y_j^T D_j y_j`
//! (`A_j`, `E_j`: the block-tridiagonal part; `D_j`: the point Hessian at edge j's far vertex).
//! Its block (i, k) is dense, `L_i^T (sum_{j >= max(i, k)} D_j) L_k` plus the tridiagonal
//! part, but eliminating the edges from the tip inward keeps the structure: what the edges
//! beyond j contribute to the rest is a quadratic in the position of edge j's near vertex and
//! in `p_j-1` (the bending coupling), a 3 x 3, a 3 x 2 and a 2 x 2 matrix, whatever the length
//! (a Riccati recursion: the chain is a discrete-time system with the vertex position as its
//! state and the edge directions as its inputs). The 2 x 2 pivots are the matrix's Schur
//! complements in that order, so they are all positive definite exactly where the matrix is:
//! the factor fails where a dense Cholesky would, and the caller's shift series applies as is.

use glam::{DMat2, DMat3, DVec2, DVec3};

use super::bending::outer;
use super::newton::NewtonSystem;

/// One edge's part of the factor: its 2 x 2 pivot `M = [1 0; l10 1] diag(d0, d1) [1 l10; 0 1]`
/// (an L D L^T with the pivots inverted: no square root on the recursion's critical path,
/// where each edge's pivot waits for the one beyond), and `N^T` (3 x 2, columns): how the
/// edge couples to its near vertex's position.
#[derive(Debug, Clone, Copy, Default)]
struct Stage {
    l10: f64,
    inv_d0: f64,
    inv_d1: f64,
    n: [DVec3; 2],
}

impl Stage {
    /// `L^-1 b` (unit lower).
    #[inline]
    fn forward(&self, b: DVec2) -> DVec2 {
        DVec2::new(b.x, b.y - self.l10 * b.x)
    }

    /// `M^-1 b`.
    #[inline]
    fn solve(&self, b: DVec2) -> DVec2 {
        let y = self.forward(b);
        let x1 = y.y * self.inv_d1;
        DVec2::new(y.x * self.inv_d0 - self.l10 * x1, x1)
    }
}

/// The chain's Newton matrix (see the module doc), by its generators, and its factor.
#[derive(Debug, Clone, Default)]
pub struct ChainHessian {
    /// `A_j`: the tridiagonal part's diagonal blocks.
    pub diagonal: Vec<DMat2>,
    /// `E_j`: its block (j, j + 1) (the last is unused).
    pub upper: Vec<DMat2>,
    /// `L_j`: how edge j's far vertex moves per unit of its two coordinates, m (columns).
    pub lever: Vec<[DVec3; 2]>,
    /// `D_j`: the point Hessian at edge j's far vertex (symmetric).
    pub point: Vec<DMat3>,
    /// The factor, per edge.
    stages: Vec<Stage>,
}

impl ChainHessian {
    /// A zero matrix over `edges` free edges (two unknowns each).
    pub fn new(edges: usize) -> Self {
        ChainHessian {
            diagonal: vec![DMat2::ZERO; edges],
            upper: vec![DMat2::ZERO; edges],
            lever: vec![[DVec3::ZERO; 2]; edges],
            point: vec![DMat3::ZERO; edges],
            stages: vec![Stage::default(); edges],
        }
    }

    /// Number of free edges.
    pub fn edges(&self) -> usize {
        self.diagonal.len()
    }

    /// Zeroes the tridiagonal part and the point terms (the levers are overwritten by
    /// assembly).
    pub fn clear(&mut self) {
        self.diagonal.fill(DMat2::ZERO);
        self.upper.fill(DMat2::ZERO);
        self.point.fill(DMat3::ZERO);
    }

    /// The matrix written out densely (row-major, `2 edges` square): the reference the tests
    /// hold the factor to.
    #[cfg(test)]
    pub fn to_dense(&self) -> Vec<f64> {
        let m = self.edges();
        let dim = 2 * m;
        let mut dense = vec![0.0; dim * dim];
        // Point Hessians summed beyond each edge.
        let mut beyond = vec![DMat3::ZERO; m];
        let mut sum = DMat3::ZERO;
        for j in (0..m).rev() {
            sum += self.point[j];
            beyond[j] = sum;
        }
        for i in 0..m {
            for k in 0..m {
                let block = beyond[i.max(k)];
                for row in 0..2 {
                    for col in 0..2 {
                        let mut v = self.lever[i][row].dot(block * self.lever[k][col]);
                        if i == k {
                            v += self.diagonal[i].col(col)[row];
                        } else if k == i + 1 {
                            v += self.upper[i].col(col)[row];
                        } else if i == k + 1 {
                            v += self.upper[k].col(row)[col];
                        }
                        dense[(2 * i + row) * dim + 2 * k + col] = v;
                    }
                }
            }
        }
        dense
    }
}

impl NewtonSystem for ChainHessian {
    fn largest_diagonal(&self) -> f64 {
        let mut beyond = DMat3::ZERO;
        let mut largest: f64 = 0.0;
        for j in (0..self.edges()).rev() {
            beyond += self.point[j];
            for a in 0..2 {
                let l = self.lever[j][a];
                let v = self.diagonal[j].col(a)[a] + l.dot(beyond * l);
                largest = largest.max(v.abs());
            }
        }
        largest
    }

    fn factor(&mut self, shift: f64) -> bool {
        // What the edges beyond j contribute, as a quadratic in the position y of edge j's near
        // vertex and the coordinates q of edge j - 1: 1/2 y^T P y + y^T C q + 1/2 q^T R q.
        let mut p = DMat3::ZERO;
        let mut c = [DVec3::ZERO; 2];
        let mut r = DMat2::ZERO;
        // Beyond the outermost point term P and C stay zero: the factor is the tridiagonal
        // part's alone there (a lifted bristle's whole factor).
        let mut only_tridiagonal = true;
        for j in (0..self.edges()).rev() {
            only_tridiagonal &= self.point[j] == DMat3::ZERO;
            let diagonal = self.diagonal[j] + r;
            let (mut m00, mut m01, mut m11) =
                (diagonal.x_axis.x, diagonal.y_axis.x, diagonal.y_axis.y);
            let mut n = [DVec3::ZERO; 2];
            let l = self.lever[j];
            if !only_tridiagonal {
                p += self.point[j];
                // N^T = P~ L + C (P~: P with this edge's far vertex added).
                n = [p * l[0] + c[0], p * l[1] + c[1]];
                // The pivot: edge j's own 2 x 2 with everything beyond eliminated,
                // A + R + L^T P~ L + L^T C + C^T L = A + R + L^T N^T + C^T L.
                m00 += l[0].dot(n[0]) + c[0].dot(l[0]);
                m01 += l[0].dot(n[1]) + c[0].dot(l[1]);
                m11 += l[1].dot(n[1]) + c[1].dot(l[1]);
            }
            m00 += shift;
            m11 += shift;
            if !(m00 > 0.0 && m00.is_finite()) {
                return false;
            }
            let inv_d0 = 1.0 / m00;
            let l10 = m01 * inv_d0;
            let d1 = m11 - l10 * m01;
            if !(d1 > 0.0 && d1.is_finite()) {
                return false;
            }
            let stage = Stage { l10, inv_d0, inv_d1: 1.0 / d1, n };
            // V = L^-1 N (rows n0, n1 - l10 n0).
            let v = [n[0], n[1] - n[0] * l10];
            if !only_tridiagonal {
                // P = P~ - N^T M^-1 N = P~ - V^T D^-1 V.
                p -= outer(v[0], v[0] * stage.inv_d0) + outer(v[1], v[1] * stage.inv_d1);
            }
            if j > 0 {
                // With F = E_j-1^T and G = L^-1 F: C = -N^T M^-1 F = -V^T D^-1 G,
                // R = -F^T M^-1 F = -G^T D^-1 G.
                let e = self.upper[j - 1];
                let g = [
                    stage.forward(DVec2::new(e.x_axis.x, e.y_axis.x)),
                    stage.forward(DVec2::new(e.x_axis.y, e.y_axis.y)),
                ];
                let scaled = [
                    DVec2::new(g[0].x * stage.inv_d0, g[0].y * stage.inv_d1),
                    DVec2::new(g[1].x * stage.inv_d0, g[1].y * stage.inv_d1),
                ];
                c = [
                    -(v[0] * scaled[0].x + v[1] * scaled[0].y),
                    -(v[0] * scaled[1].x + v[1] * scaled[1].y),
                ];
                let (r00, r01, r11) =
                    (-g[0].dot(scaled[0]), -g[0].dot(scaled[1]), -g[1].dot(scaled[1]));
                r = DMat2::from_cols_array(&[r00, r01, r01, r11]);
            }
            self.stages[j] = stage;
        }
        true
    }

    fn solve(&self, b: &mut [f64]) {
        let m = self.edges();
        // Inward: the linear terms of what lies beyond, -y^T u - q^T v, and each edge's part
        // of the solution that does not depend on the edges before it (z = M^-1 beta, kept in
        // b).
        let mut u = DVec3::ZERO;
        let mut v = DVec2::ZERO;
        for j in (0..m).rev() {
            let (l, stage) = (self.lever[j], &self.stages[j]);
            let beta = DVec2::new(b[2 * j] + l[0].dot(u), b[2 * j + 1] + l[1].dot(u)) + v;
            let z = stage.solve(beta);
            b[2 * j] = z.x;
            b[2 * j + 1] = z.y;
            u -= stage.n[0] * z.x + stage.n[1] * z.y;
            if j > 0 {
                v = -(self.upper[j - 1] * z);
            }
        }
        // Outward: each edge from the position y of its near vertex and the edge before, q:
        // p = z - M^-1 (N y + E_j-1^T q).
        let mut y = DVec3::ZERO;
        let mut q = DVec2::ZERO;
        for j in 0..m {
            let stage = &self.stages[j];
            let mut coupled = DVec2::new(stage.n[0].dot(y), stage.n[1].dot(y));
            if j > 0 {
                coupled += self.upper[j - 1].transpose() * q;
            }
            let pj = DVec2::new(b[2 * j], b[2 * j + 1]) - stage.solve(coupled);
            b[2 * j] = pj.x;
            b[2 * j + 1] = pj.y;
            let l = self.lever[j];
            y += l[0] * pj.x + l[1] * pj.y;
            q = pj;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::dense::DenseHessian;

    /// A deterministic stream of numbers in [-1, 1).
    struct Numbers(u64);

    impl Numbers {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
        fn vec3(&mut self) -> DVec3 {
            DVec3::new(self.next(), self.next(), self.next())
        }
    }

    /// A chain with a random positive definite tridiagonal part, positive semidefinite point
    /// Hessians at the far vertices of the edges `contacts` (a stiff normal, as the barrier's,
    /// and a softer tangential part, as friction's), and random levers.
    fn random_chain(numbers: &mut Numbers, edges: usize, contacts: &[usize]) -> ChainHessian {
        let mut h = ChainHessian::new(edges);
        for j in 0..edges {
            let t = numbers.vec3().normalize();
            let (a, b) = t.any_orthonormal_pair();
            let length = 0.5 + numbers.next().abs();
            h.lever[j] = [a * length, b * length];
        }
        // Tridiagonal: sum of 4 x 4 blocks G G^T over neighbouring edges, plus a diagonal.
        for j in 0..edges {
            let d = 0.1 + numbers.next().abs();
            h.diagonal[j] += DMat2::from_diagonal(DVec2::splat(d));
            if j + 1 < edges {
                let g: Vec<f64> = (0..16).map(|_| numbers.next()).collect();
                let gg = |r: usize, c: usize| (0..4).map(|k| g[r * 4 + k] * g[c * 4 + k]).sum();
                let block = |r0: usize, c0: usize| {
                    DMat2::from_cols_array(&[
                        gg(r0, c0),
                        gg(r0 + 1, c0),
                        gg(r0, c0 + 1),
                        gg(r0 + 1, c0 + 1),
                    ])
                };
                h.diagonal[j] += block(0, 0);
                h.upper[j] += block(0, 2);
                h.diagonal[j + 1] += block(2, 2);
            }
        }
        for &v in contacts {
            let n = numbers.vec3().normalize();
            let s = numbers.vec3();
            h.point[v] = outer(n, n) * 1e4 + outer(s, s) + outer(s.cross(n), s.cross(n)) * 3.0;
        }
        h
    }

    fn dense_of(h: &ChainHessian) -> DenseHessian {
        let mut dense = DenseHessian::new(2 * h.edges());
        dense.matrix_mut().copy_from_slice(&h.to_dense());
        dense
    }

    fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
        // `max` skips NaN: a non-finite solve must fail the comparison.
        assert!(a.iter().chain(b).all(|v| v.is_finite()), "non-finite solve");
        let scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        a.iter().zip(b).fold(0.0f64, |s, (x, y)| s.max((x - y).abs())) / scale
    }

    #[test]
    fn the_chain_factor_solves_what_the_dense_cholesky_solves() {
        let mut numbers = Numbers(7);
        // Contacts at the tip, inside only (the factor's tridiagonal stretch beyond them), and
        // none.
        let cases: [(usize, &[usize]); 8] = [
            (1, &[0]),
            (4, &[3]),
            (4, &[1, 3]),
            (4, &[1]),
            (10, &[]),
            (10, &[4, 9]),
            (10, &[2, 6]),
            (46, &[10, 30, 44, 45]),
        ];
        for (edges, contacts) in cases {
            let mut chain = random_chain(&mut numbers, edges, contacts);
            let mut dense = dense_of(&chain);
            let n = 2 * edges;
            let rhs: Vec<f64> = (0..n).map(|_| numbers.next()).collect();
            assert!(
                (chain.largest_diagonal() / dense.largest_diagonal() - 1.0).abs() < 1e-14,
                "{edges}: largest diagonal"
            );
            assert_eq!(chain.factor_shifted(), Some(0.0), "{edges}");
            assert_eq!(dense.factor_shifted(), Some(0.0), "{edges}");
            let (mut x, mut x_dense) = (rhs.clone(), rhs.clone());
            chain.solve(&mut x);
            dense.solve(&mut x_dense);
            let difference = relative_difference(&x, &x_dense);
            println!("{edges} edges, contacts {contacts:?}: relative difference {difference:e}");
            assert!(difference < 1e-11, "{edges} edges, contacts {contacts:?}: {difference:e}");
            // A second right-hand side against the same factor.
            let (mut x, mut x_dense): (Vec<f64>, Vec<f64>) =
                ((0..n).map(|k| (k as f64).sin()).collect(), vec![0.0; n]);
            x_dense.copy_from_slice(&x);
            chain.solve(&mut x);
            dense.solve(&mut x_dense);
            let difference = relative_difference(&x, &x_dense);
            assert!(difference < 1e-11, "{edges} edges, second solve: {difference:e}");
        }
    }

    #[test]
    fn the_chain_factor_fails_where_the_matrix_is_not_positive_definite_and_takes_the_same_shift() {
        let mut numbers = Numbers(11);
        for (edges, contacts) in [(4, vec![3]), (12, vec![5, 11]), (30, vec![29])] {
            let mut chain = random_chain(&mut numbers, edges, &contacts);
            // A compressive geometric term on one edge, strong enough to buckle the chain
            // unless the contacts hold it.
            for k in [edges / 2, edges - 1] {
                chain.diagonal[k] -= DMat2::from_diagonal(DVec2::splat(40.0));
            }
            let mut dense = dense_of(&chain);
            let (shift, shift_dense) = (chain.factor_shifted(), dense.factor_shifted());
            assert_eq!(shift, shift_dense, "{edges} edges");
            assert!(shift.is_some_and(|s| s > 0.0), "{edges} edges: {shift:?}");
            let n = 2 * edges;
            let mut x: Vec<f64> = (0..n).map(|k| (k as f64 * 0.3).cos()).collect();
            let mut x_dense = x.clone();
            chain.solve(&mut x);
            dense.solve(&mut x_dense);
            let difference = relative_difference(&x, &x_dense);
            println!("{edges} edges, shift {shift:?}: relative difference {difference:e}");
            assert!(difference < 1e-10, "{edges} edges, shifted: {difference:e}");
        }
    }
}
