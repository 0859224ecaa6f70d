//! Inextensibility and non-penetration by projection (Goldenthal et al. 2007, "fast
//! projection"): Newton iterations on the edge-length constraints C_j = |e_j|^2 - l_j^2 of the
//! chain, each a tridiagonal SPD solve. Vertices on the canvas are filtered (their inverse mass
//! keeps only the in-plane part), so they slide on it. A follow-the-leader pass with the plane is
//! the exact fallback when Newton cannot converge (degenerate or absurdly large violations).
//!
//! Edge j joins vertices j and j+1. Edge 0 joins the two kinematic root particles and is not
//! constrained; constraint c is edge c + 1.

use glam::DVec3;

/// Newton stops when every |C_j| / l_j^2 (about twice the edge strain) is below this.
pub const PROJECTION_TOLERANCE: f64 = 1e-9;
/// Newton iterations per active-set round before falling back.
const MAX_ITERATIONS: usize = 15;
/// Active-set rounds (vertices newly put on the canvas, then Newton again) before falling back.
const MAX_ROUNDS: usize = 6;

/// The canvas as seen by the projection: a point and the unit normal.
#[derive(Debug, Clone, Copy)]
pub struct Plane {
    pub point: DVec3,
    pub normal: DVec3,
}

impl Plane {
    #[inline]
    pub fn distance(&self, x: DVec3) -> f64 {
        self.normal.dot(x - self.point)
    }
    #[inline]
    pub fn snap(&self, x: DVec3) -> DVec3 {
        x - self.normal * self.distance(x)
    }
}

/// Scratch for the tridiagonal solves; sized once per rod.
#[derive(Debug, Clone, Default)]
pub struct Projector {
    diag: Vec<f64>,
    off: Vec<f64>,
    rhs: Vec<f64>,
    /// Tridiagonal solves so far (a work counter).
    pub solves: u64,
    /// Copy of velocities while a filtered projection is checked.
    scratch_v: Vec<DVec3>,
    /// Factorisation of the unfiltered matrix at positions `free_x` (reused while the
    /// positions do not change: the second kick, the end of step and the next first kick all
    /// see the same positions).
    free_x: Vec<DVec3>,
    free_valid: bool,
    free_ok: bool,
    free_inv: Vec<f64>,
    free_mult: Vec<f64>,
    free_off: Vec<f64>,
}

/// Mass data of the chain: inverse masses (0 for kinematic roots) and which vertices are
/// filtered to the plane.
pub struct Chain<'a> {
    pub rest_len: &'a [f64],
    pub inv_mass: &'a [f64],
}

impl Chain<'_> {
    /// W_i v: the inverse mass applied to `v`, keeping only the in-plane part at contacts.
    #[inline]
    fn w(&self, i: usize, contact: &[bool], normal: DVec3, v: DVec3) -> DVec3 {
        let v = if contact[i] { v - normal * normal.dot(v) } else { v };
        v * self.inv_mass[i]
    }
}

impl Projector {
    pub fn new(edges: usize) -> Self {
        let c = edges.saturating_sub(1);
        Self {
            diag: vec![0.0; c],
            off: vec![0.0; c],
            rhs: vec![0.0; c],
            solves: 0,
            scratch_v: Vec::with_capacity(edges + 1),
            free_x: vec![DVec3::ZERO; edges + 1],
            free_valid: false,
            free_ok: false,
            free_inv: vec![0.0; c],
            free_mult: vec![0.0; c],
            free_off: vec![0.0; c],
        }
    }

    /// Fills the tridiagonal matrix grad C W grad C^T at positions `x` (rhs untouched).
    fn assemble(&mut self, chain: &Chain, x: &[DVec3], contact: &[bool], normal: DVec3) {
        // The common 6-vertex bristle (4 constraints) gets its own unrolled copy.
        match self.diag.len() {
            4 => self.assemble_n(4, chain, x, contact, normal),
            m => self.assemble_n(m, chain, x, contact, normal),
        }
    }

    #[inline(always)]
    fn assemble_n(
        &mut self,
        m: usize,
        chain: &Chain,
        x: &[DVec3],
        contact: &[bool],
        normal: DVec3,
    ) {
        let (diag, off) = (&mut self.diag[..m], &mut self.off[..m]);
        let (x, contact) = (&x[..m + 2], &contact[..m + 2]);
        let chain =
            Chain { rest_len: &chain.rest_len[..m + 1], inv_mass: &chain.inv_mass[..m + 2] };
        // W_j e_c of constraint c (edge j = c + 1) is also the W_{j+1} e_next of constraint c - 1.
        let mut e_prev = DVec3::ZERO;
        for c in 0..m {
            let j = c + 1;
            let e = x[j + 1] - x[j];
            let w_start = chain.w(j, contact, normal, e);
            if c > 0 {
                off[c - 1] = -4.0 * e_prev.dot(w_start);
            }
            let d = e.dot(w_start) + e.dot(chain.w(j + 1, contact, normal, e));
            diag[c] = 4.0 * d;
            e_prev = e;
        }
    }

    /// Solves the tridiagonal system in place (`rhs` becomes the multipliers). False when a
    /// pivot vanishes (constraints dependent, e.g. an edge normal to the canvas between two
    /// vertices that cannot leave it).
    fn solve(&mut self) -> bool {
        self.solves += 1;
        match self.diag.len() {
            4 => self.solve_n(4),
            m => self.solve_n(m),
        }
    }

    #[inline(always)]
    fn solve_n(&mut self, m: usize) -> bool {
        let (diag, off, rhs) = (&mut self.diag[..m], &self.off[..m], &mut self.rhs[..m]);
        // Forward elimination; `diag` keeps the reciprocal pivots.
        for c in 0..m {
            let left = if c > 0 { off[c - 1].abs() } else { 0.0 };
            let right = if c + 1 < m { off[c].abs() } else { 0.0 };
            let scale = diag[c].abs() + left + right;
            if c > 0 {
                let f = off[c - 1] * diag[c - 1];
                diag[c] -= f * off[c - 1];
                rhs[c] -= f * rhs[c - 1];
            }
            let pivot = diag[c];
            if pivot.is_nan() || pivot <= 1e-10 * scale {
                return false;
            }
            diag[c] = 1.0 / pivot;
        }
        for c in (0..m).rev() {
            let next = if c + 1 < m { off[c] * rhs[c + 1] } else { 0.0 };
            rhs[c] = (rhs[c] - next) * diag[c];
        }
        true
    }

    /// Moves vertices by -W grad C^T lambda (lambda in `rhs`).
    #[inline(always)]
    fn apply(&self, chain: &Chain, x: &[DVec3], y: &mut [DVec3], contact: &[bool], n: DVec3) {
        let m = x.len() - 2;
        let (x, y, contact, rhs) =
            (&x[..m + 2], &mut y[..m + 2], &contact[..m + 2], &self.rhs[..m]);
        let chain = Chain { rest_len: chain.rest_len, inv_mass: &chain.inv_mass[..m + 2] };
        for (c, &lambda) in rhs.iter().enumerate() {
            let j = c + 1;
            let g = (x[j + 1] - x[j]) * (2.0 * lambda);
            y[j] += chain.w(j, contact, n, g);
            y[j + 1] -= chain.w(j + 1, contact, n, g);
        }
    }

    /// Projects positions onto the constraints; vertices that end below the plane are put on it
    /// and filtered (`contact` set). Returns false if Newton failed (caller falls back).
    pub fn project_positions(
        &mut self,
        chain: &Chain,
        x: &mut [DVec3],
        contact: &mut [bool],
        plane: Option<Plane>,
    ) -> bool {
        match x.len() {
            6 => self.project_positions_n(6, chain, x, contact, plane),
            n => self.project_positions_n(n, chain, x, contact, plane),
        }
    }

    #[inline(always)]
    fn project_positions_n(
        &mut self,
        n: usize,
        chain: &Chain,
        x: &mut [DVec3],
        contact: &mut [bool],
        plane: Option<Plane>,
    ) -> bool {
        let normal = plane.map_or(DVec3::ZERO, |p| p.normal);
        let (x, contact) = (&mut x[..n], &mut contact[..n]);
        let chain = Chain { rest_len: &chain.rest_len[..n - 1], inv_mass: &chain.inv_mass[..n] };
        let chain = &chain;
        if let Some(p) = plane {
            // Contacts slide on the plane; anything that started below it goes onto it.
            for i in 0..n {
                if chain.inv_mass[i] > 0.0 && (contact[i] || p.distance(x[i]) < 0.0) {
                    x[i] = p.snap(x[i]);
                    contact[i] = true;
                }
            }
        }
        for _round in 0..MAX_ROUNDS.min(n) {
            let mut converged = false;
            for _ in 0..MAX_ITERATIONS {
                let mut worst: f64 = 0.0;
                for (c, r) in self.rhs[..n - 2].iter_mut().enumerate() {
                    let j = c + 1;
                    let l2 = chain.rest_len[j] * chain.rest_len[j];
                    let cj = (x[j + 1] - x[j]).length_squared() - l2;
                    *r = cj;
                    worst = worst.max(cj.abs() / l2);
                }
                if !worst.is_finite() {
                    return false;
                }
                if worst < PROJECTION_TOLERANCE {
                    converged = true;
                    break;
                }
                self.assemble(chain, x, contact, normal);
                if !self.solve() {
                    return false;
                }
                self.apply_in_place(chain, x, contact, normal);
            }
            if !converged {
                return false;
            }
            let Some(p) = plane else { return true };
            let mut changed = false;
            for i in 0..n {
                if chain.inv_mass[i] > 0.0 && !contact[i] && p.distance(x[i]) < 0.0 {
                    x[i] = p.snap(x[i]);
                    contact[i] = true;
                    changed = true;
                }
            }
            if !changed {
                return true;
            }
        }
        false
    }

    /// `apply` with gradients taken before any vertex moves: walk constraints from the tip,
    /// keeping the old position of the shared vertex.
    #[inline(always)]
    fn apply_in_place(&self, chain: &Chain, x: &mut [DVec3], contact: &[bool], n: DVec3) {
        let m = x.len() - 2;
        if m == 0 {
            return;
        }
        let (x, contact) = (&mut x[..m + 2], &contact[..m + 2]);
        let chain = Chain { rest_len: chain.rest_len, inv_mass: &chain.inv_mass[..m + 2] };
        let chain = &chain;
        // Old position of vertex j+1 (already moved by constraint c+1) is needed by constraint c.
        let mut old_next = x[m + 1];
        for c in (0..m).rev() {
            let j = c + 1;
            let old_j = x[j];
            let g = (old_next - old_j) * (2.0 * self.rhs[c]);
            x[j] += chain.w(j, contact, n, g);
            x[j + 1] -= chain.w(j + 1, contact, n, g);
            old_next = old_j;
        }
    }

    /// Removes from accelerations `a` what the edge constraints carry (no edge length
    /// accelerates). The centripetal part of the tension is left to the position projection:
    /// taken explicitly here it feeds back on itself once a step turns an edge by a lot.
    /// False if degenerate.
    pub fn project_accelerations(&mut self, chain: &Chain, x: &[DVec3], a: &mut [DVec3]) -> bool {
        match x.len() {
            6 => self.project_accelerations_n(6, chain, x, a),
            n => self.project_accelerations_n(n, chain, x, a),
        }
    }

    #[inline(always)]
    fn project_accelerations_n(
        &mut self,
        n: usize,
        chain: &Chain,
        x: &[DVec3],
        a: &mut [DVec3],
    ) -> bool {
        let (x, a, rhs) = (&x[..n], &mut a[..n], &mut self.rhs[..n - 2]);
        for (c, r) in rhs.iter_mut().enumerate() {
            let j = c + 1;
            *r = 2.0 * (x[j + 1] - x[j]).dot(a[j + 1] - a[j]);
        }
        if !self.solve_free(chain, x) {
            return false;
        }
        self.apply_free(chain, x, a);
        true
    }

    /// Solves the unfiltered system at `x` for `rhs`, factoring only when `x` changed.
    #[inline(always)]
    fn solve_free(&mut self, chain: &Chain, x: &[DVec3]) -> bool {
        if !(self.free_valid && self.free_x == x) {
            self.assemble_free(chain, x);
            let m = self.diag.len();
            self.free_ok = true;
            for c in 0..m {
                let scale = self.diag[c].abs() + f64::MIN_POSITIVE;
                let mut pivot = self.diag[c];
                if c > 0 {
                    let f = self.off[c - 1] * self.free_inv[c - 1];
                    self.free_mult[c] = f;
                    pivot -= f * self.off[c - 1];
                }
                if pivot.is_nan() || pivot <= 1e-10 * scale {
                    self.free_ok = false;
                    break;
                }
                self.free_inv[c] = 1.0 / pivot;
            }
            self.free_off.copy_from_slice(&self.off);
            self.free_x.copy_from_slice(x);
            self.free_valid = true;
        }
        if !self.free_ok {
            return false;
        }
        self.solves += 1;
        let m = x.len() - 2;
        let rhs = &mut self.rhs[..m];
        let (mult, off, inv) = (&self.free_mult[..m], &self.free_off[..m], &self.free_inv[..m]);
        for c in 1..m {
            rhs[c] -= mult[c] * rhs[c - 1];
        }
        for c in (0..m).rev() {
            let next = if c + 1 < m { off[c] * rhs[c + 1] } else { 0.0 };
            rhs[c] = (rhs[c] - next) * inv[c];
        }
        true
    }

    /// `assemble` without contact filtering.
    fn assemble_free(&mut self, chain: &Chain, x: &[DVec3]) {
        let m = self.diag.len();
        for c in 0..m {
            let j = c + 1;
            let e = x[j + 1] - x[j];
            let l2 = e.length_squared();
            self.diag[c] = 4.0 * l2 * (chain.inv_mass[j] + chain.inv_mass[j + 1]);
            if c + 1 < m {
                self.off[c] = -4.0 * chain.inv_mass[j + 1] * e.dot(x[j + 2] - x[j + 1]);
            }
        }
    }

    /// `apply` without contact filtering.
    #[inline(always)]
    fn apply_free(&self, chain: &Chain, x: &[DVec3], y: &mut [DVec3]) {
        let m = x.len() - 2;
        let (x, y, rhs, inv_mass) =
            (&x[..m + 2], &mut y[..m + 2], &self.rhs[..m], &chain.inv_mass[..m + 2]);
        for (c, &lambda) in rhs.iter().enumerate() {
            let j = c + 1;
            let g = (x[j + 1] - x[j]) * (2.0 * lambda);
            y[j] += g * inv_mass[j];
            y[j + 1] -= g * inv_mass[j + 1];
        }
    }

    /// Projects `v` onto the tangent space of the edge constraints at `x` (with the velocities
    /// of kinematic vertices as given), so no edge is stretching. False if degenerate.
    pub fn project_velocities(
        &mut self,
        chain: &Chain,
        x: &[DVec3],
        v: &mut [DVec3],
        contact: &[bool],
        normal: DVec3,
    ) -> bool {
        // The common 6-vertex bristle gets its own unrolled copy (same arithmetic).
        match x.len() {
            6 => self.project_velocities_n(6, chain, x, v, contact, normal),
            n => self.project_velocities_n(n, chain, x, v, contact, normal),
        }
    }

    #[inline(always)]
    fn project_velocities_n(
        &mut self,
        n: usize,
        chain: &Chain,
        x: &[DVec3],
        v: &mut [DVec3],
        contact: &[bool],
        normal: DVec3,
    ) -> bool {
        let (x, v, contact) = (&x[..n], &mut v[..n], &contact[..n]);
        let rhs = &mut self.rhs[..n - 2];
        for (c, r) in rhs.iter_mut().enumerate() {
            let j = c + 1;
            *r = 2.0 * (x[j + 1] - x[j]).dot(v[j + 1] - v[j]);
        }
        if normal == DVec3::ZERO || !contact.iter().any(|&c| c) {
            if !self.solve_free(chain, x) {
                return false;
            }
            self.apply_free(chain, x, v);
            return true;
        }
        self.assemble(chain, x, contact, normal);
        if !self.solve() {
            return false;
        }
        // A projection cannot speed anything up beyond the roots' drag; a nearly dependent
        // filtered system (an edge almost normal to the canvas between two vertices that cannot
        // leave it) could, so such a result is refused.
        let before = v.iter().map(|u| u.length_squared()).fold(0.0, f64::max);
        self.scratch_v.clear();
        self.scratch_v.extend_from_slice(v);
        self.apply(chain, x, v, contact, normal);
        let after = v.iter().map(|u| u.length_squared()).fold(0.0, f64::max);
        if after.is_nan() || after > 4.0 * before + f64::MIN_POSITIVE {
            v.copy_from_slice(&self.scratch_v);
            return false;
        }
        true
    }
}

/// Exact fallback: places each free vertex at its rest distance from the previous one, in the
/// direction it currently lies, turned onto the plane when that direction points below it.
/// Marks vertices left on the plane as in contact.
pub fn follow_the_leader(
    chain: &Chain,
    x: &mut [DVec3],
    contact: &mut [bool],
    plane: Option<Plane>,
) {
    for j in 1..x.len() - 1 {
        let k = j + 1;
        if chain.inv_mass[k] == 0.0 {
            continue;
        }
        let l = chain.rest_len[j];
        let base = x[j];
        let mut dir = (x[k] - base).normalize_or_zero();
        if dir == DVec3::ZERO {
            dir = (base - x[j - 1]).normalize_or_zero();
        }
        if dir == DVec3::ZERO {
            dir = DVec3::X;
        }
        let mut target = base + dir * l;
        if let Some(p) = plane {
            let h0 = p.distance(base);
            if p.distance(target) < 0.0 {
                if h0 >= l {
                    // Cannot happen geometrically; keep the candidate on the sphere.
                } else if h0 > -l {
                    let mut t = dir - p.normal * p.normal.dot(dir);
                    t = t.normalize_or_zero();
                    if t == DVec3::ZERO {
                        t = p.normal.any_orthonormal_vector();
                    }
                    let r = (l * l - h0 * h0).max(0.0).sqrt();
                    target = base - p.normal * h0 + t * r;
                    contact[k] = true;
                } else {
                    // The previous vertex is deeper than one edge: get as close as possible.
                    target = base + p.normal * l;
                }
            }
        }
        x[k] = target;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_projection_restores_lengths_and_keeps_roots() {
        let rest = [1.0, 1.0, 1.0, 1.0];
        let inv = [0.0, 0.0, 1.0, 1.0, 2.0];
        let chain = Chain { rest_len: &rest, inv_mass: &inv };
        let mut x = vec![
            DVec3::new(-1.0, 0.0, 0.0),
            DVec3::ZERO,
            DVec3::new(1.3, 0.2, 0.0),
            DVec3::new(1.9, 0.9, 0.1),
            DVec3::new(3.4, 1.0, -0.2),
        ];
        let roots = [x[0], x[1]];
        let mut contact = vec![false; 5];
        let mut p = Projector::new(4);
        assert!(p.project_positions(&chain, &mut x, &mut contact, None));
        assert_eq!([x[0], x[1]], roots);
        for j in 1..4 {
            let strain = (x[j + 1] - x[j]).length() - 1.0;
            assert!(strain.abs() < 1e-9, "edge {j}: {strain}");
        }
    }

    #[test]
    fn plane_is_respected_by_projection_and_fallback() {
        let rest = [0.5, 0.5, 0.5, 0.5];
        let inv = [0.0, 0.0, 1.0, 1.0, 1.0];
        let chain = Chain { rest_len: &rest, inv_mass: &inv };
        let plane = Plane { point: DVec3::new(0.0, 0.0, -0.6), normal: DVec3::Z };
        let start = vec![
            DVec3::new(0.0, 0.0, 0.5),
            DVec3::ZERO,
            DVec3::new(0.1, 0.0, -0.5),
            DVec3::new(0.2, 0.0, -1.0),
            DVec3::new(0.3, 0.0, -1.5),
        ];
        let mut x = start.clone();
        let mut contact = vec![false; 5];
        let mut p = Projector::new(4);
        if !p.project_positions(&chain, &mut x, &mut contact, Some(plane)) {
            x = start;
            follow_the_leader(&chain, &mut x, &mut contact, Some(plane));
        }
        for j in 1..4 {
            assert!(((x[j + 1] - x[j]).length() - 0.5).abs() < 1e-9);
        }
        for xi in &x[2..] {
            assert!(plane.distance(*xi) > -1e-12, "{xi}");
        }
        let mut y = x.clone();
        follow_the_leader(&chain, &mut y, &mut contact, Some(plane));
        for j in 1..4 {
            assert!(((y[j + 1] - y[j]).length() - 0.5).abs() < 1e-12);
        }
    }
}
