//! The quasi-static step of a rod (SPEC.md 6): one incremental minimization per step of the
//! ferrule's path,
//! `x_k+1 = argmin E_bend + E_grav + E_tip + sum_c barrier(h_c) + mu lambda_c f0(|P (x_c - a_c)|)`,
//! with the edge lengths exact by construction and the lagged normal forces `lambda_c`
//! iterated to a fixed point (`newton::solve_lagged`).
//!
//! Unknowns: the directions of the free edges (the root edge and the clamp are kinematic), two
//! tangent-plane coordinates each, retracted by normalisation; vertex positions are the
//! running sums `x_i+1 = x_i + l_i d_i`, so no edge can stretch and no projection is needed.
//! Bending couples neighbouring edges only; a point term at vertex i couples every edge
//! before it, so the Hessian is dense in these coordinates. Up to [`DENSE_MAX_VERTICES`] it is
//! assembled and factored dense (8 x 8 for the default 6-vertex bristle); longer rods keep it
//! by its generators and factor it from the tip inward in time linear in the vertex count
//! (`chain`). The Hessian is the exact one (bending's second derivatives, the retraction's
//! geometric term), so Newton converges quadratically near a stable equilibrium; where it is
//! not positive definite a diagonal shift makes the step a descent direction.

use glam::{DMat2, DMat3, DVec2, DVec3};

use super::bending::FOLD_GUARD;
use super::chain::ChainHessian;
use super::contact::ContactLaw;
use super::dense::DenseHessian;
use super::newton::{
    minimize, solve_lagged, Incremental, NewtonScratch, NewtonSettings, NewtonSystem, Solve,
};

/// Rods of up to this many vertices (roots included) solve their Newton system dense: at 6
/// vertices (8 unknowns) the dense assembly and Cholesky are cheaper than the chain factor's
/// per-edge 3 x 3 updates; beyond, the chain factor's linear cost wins.
pub const DENSE_MAX_VERTICES: usize = 6;

/// The rod's Newton matrix: dense for short rods, by its chain structure for long ones.
#[derive(Debug, Clone)]
pub(super) enum RodHessian {
    Dense(DenseHessian),
    Chain(ChainHessian),
}

impl RodHessian {
    /// The representation for a rod of `vertices` vertices.
    fn for_vertices(vertices: usize) -> Self {
        let free_edges = vertices - 2;
        if vertices <= DENSE_MAX_VERTICES {
            RodHessian::Dense(DenseHessian::new(2 * free_edges))
        } else {
            RodHessian::Chain(ChainHessian::new(free_edges))
        }
    }
}

impl Default for RodHessian {
    fn default() -> Self {
        RodHessian::Dense(DenseHessian::default())
    }
}

impl NewtonSystem for RodHessian {
    fn largest_diagonal(&self) -> f64 {
        match self {
            RodHessian::Dense(h) => h.largest_diagonal(),
            RodHessian::Chain(h) => h.largest_diagonal(),
        }
    }

    fn factor(&mut self, shift: f64) -> bool {
        match self {
            RodHessian::Dense(h) => h.factor(shift),
            RodHessian::Chain(h) => h.factor(shift),
        }
    }

    fn solve(&self, b: &mut [f64]) {
        match self {
            RodHessian::Dense(h) => h.solve(b),
            RodHessian::Chain(h) => h.solve(b),
        }
    }
}

/// How the canvas moved in the rod's frame during a quasi-static step: the canvas point at
/// `y` (m) when the step began is at `rotation * y + translation_m` when it ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanvasMotion {
    pub rotation: DMat3,
    pub translation_m: DVec3,
}

impl CanvasMotion {
    /// The canvas did not move.
    pub const NONE: CanvasMotion =
        CanvasMotion { rotation: DMat3::IDENTITY, translation_m: DVec3::ZERO };

    /// The canvas slid by `translation_m` without turning.
    pub fn slide(translation_m: DVec3) -> CanvasMotion {
        CanvasMotion { rotation: DMat3::IDENTITY, translation_m }
    }

    /// Where the canvas point that was at `y` is now, m.
    #[inline]
    pub fn apply(&self, y: DVec3) -> DVec3 {
        self.rotation * y + self.translation_m
    }

    pub(super) fn is_finite(&self) -> bool {
        self.rotation.is_finite() && self.translation_m.is_finite()
    }
}

/// Displacement per implicit Euler step of the flow through a snap, as a fraction of the
/// shortest edge (at a driving force of the rod's force scale).
const FLOW_STEP: f64 = 0.01;
/// Largest ratio of a step's length to the last's for the second-order friction anchor
/// (variable-step BDF2 is zero-stable below 1 + sqrt 2).
const MAX_STEP_RATIO: f64 = 2.0;
/// Implicit Euler steps through one snap, at most.
const MAX_FLOW_STEPS: usize = 300;

/// Settings of the quasi-static step ([`super::Rod::settle`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Statics {
    /// Friction smoothing length as a fraction of the step's motion (`eps = eps_hat * step`,
    /// the step being the farthest any vertex's canvas point or root moved): a sticking
    /// contact creeps at most this fraction of the canvas's motion under it.
    pub friction_smoothing: f64,
    /// Friction anchored to second order in the step (BDF2) where the last step was of
    /// comparable length; else first order (backward Euler).
    pub second_order: bool,
    /// Start each minimization from the last step's change continued (else from the last
    /// state); the minimum found is the same where the motion is smooth, in fewer iterations.
    pub predict: bool,
    /// Barrier gap as a fraction of the rod's radius: contacts rest closer to the canvas
    /// than this, never on or below it.
    pub barrier_gap: f64,
    /// Newton stops once its step moves no vertex further than this, m.
    pub tolerance_m: f64,
    /// Newton iterations per minimization, at most.
    pub max_newton_iterations: u32,
    /// Minimizations per step (normal forces updated in between), at most.
    pub max_lag_iterations: u32,
    /// The lagged normal forces have converged once none changes by more than this fraction
    /// of the rod's force scale (`EI / L^2` plus its weight and tip load).
    pub lag_tolerance: f64,
}

impl Default for Statics {
    fn default() -> Self {
        Statics {
            friction_smoothing: 0.1,
            second_order: true,
            predict: true,
            barrier_gap: 1e-2,
            tolerance_m: 1e-9,
            max_newton_iterations: 60,
            max_lag_iterations: 60,
            lag_tolerance: 1e-4,
        }
    }
}

/// What one quasi-static step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SettleReport {
    /// Newton iterations over all minimizations (0 when the rod rested).
    pub newton_iterations: u32,
    /// Minimizations (one per update of the lagged normal forces).
    pub lag_iterations: u32,
    /// The minimization and the lagging converged (or the rod rested).
    pub converged: bool,
    /// Free vertices within the barrier's gap after the step.
    pub vertices_in_contact: u32,
    /// The rod was at equilibrium for an unchanged environment and nothing was computed.
    pub skipped_asleep: bool,
}

/// The rod's constant data the step needs.
pub(super) struct RodShape<'a> {
    pub rest_len: &'a [f64],
    pub mass: &'a [f64],
    /// EI / D per bending term, N m.
    pub stiffness: &'a [f64],
    pub kb_rest: &'a [DVec3],
    pub radius_m: f64,
    /// `EI / L^2` plus weight: the size of the rod's forces, N.
    pub force_scale_n: f64,
}

/// Scratch and the persistent normal forces of the quasi-static step (sized once per rod).
#[derive(Debug, Clone)]
pub(super) struct StaticsState {
    dirs: Vec<DVec3>,
    basis: Vec<[DVec3; 2]>,
    x: Vec<DVec3>,
    trial_dirs: Vec<DVec3>,
    trial_x: Vec<DVec3>,
    trial_value: f64,
    value: f64,
    anchors: Vec<DVec3>,
    /// Where the canvas points under the vertices were at the end of the last step (its
    /// first-order anchors): the step before, in the canvas's frame, for the second-order
    /// friction anchor; and that step's length, m (0: no history).
    pub history: Vec<DVec3>,
    pub history_step_m: f64,
    /// The edge directions when the last step began (for the predicted start of the next).
    pub history_dirs: Vec<DVec3>,
    start_dirs: Vec<DVec3>,
    /// Heights of the free vertices over the canvas at the end of the last step, m, and the
    /// start heights of the next step's vertices that were in contact.
    pub heights_m: Vec<f64>,
    start_heights: Vec<Option<f64>>,
    be_anchors: Vec<DVec3>,
    /// Lagged normal force per vertex, N (kept from step to step as the next first guess).
    pub normal_force_n: Vec<f64>,
    /// A proximal term `k/2 |x - centre|^2` on every free vertex (k = 0: none), the implicit
    /// Euler step of a gradient flow (see [`settle_rod`]'s `flow`).
    prox_stiffness_n_m: f64,
    prox_centre: Vec<DVec3>,
    point_gradient: Vec<DVec3>,
    point_hessian: Vec<DMat3>,
    beyond_gradient: Vec<DVec3>,
    beyond_hessian: Vec<DMat3>,
    newton: NewtonScratch<RodHessian>,
}

impl StaticsState {
    pub fn new(n: usize) -> Self {
        StaticsState {
            dirs: vec![DVec3::ZERO; n - 1],
            basis: vec![[DVec3::ZERO; 2]; n - 1],
            x: vec![DVec3::ZERO; n],
            trial_dirs: vec![DVec3::ZERO; n - 1],
            trial_x: vec![DVec3::ZERO; n],
            trial_value: 0.0,
            value: 0.0,
            anchors: vec![DVec3::ZERO; n],
            history: vec![DVec3::ZERO; n],
            history_step_m: 0.0,
            history_dirs: vec![DVec3::ZERO; n - 1],
            start_dirs: vec![DVec3::ZERO; n - 1],
            heights_m: vec![0.0; n],
            start_heights: vec![None; n],
            be_anchors: vec![DVec3::ZERO; n],
            normal_force_n: vec![0.0; n],
            prox_stiffness_n_m: 0.0,
            prox_centre: vec![DVec3::ZERO; n],
            point_gradient: vec![DVec3::ZERO; n],
            point_hessian: vec![DMat3::ZERO; n],
            beyond_gradient: vec![DVec3::ZERO; n],
            beyond_hessian: vec![DMat3::ZERO; n],
            newton: NewtonScratch::new(2 * (n - 2), n, RodHessian::for_vertices(n)),
        }
    }
}

/// Loads of the step (rod frame).
#[derive(Debug, Clone, Copy)]
pub(super) struct Loads {
    pub gravity_m_s2: DVec3,
    pub tip_force_n: DVec3,
    pub canvas: Option<ContactLaw>,
}

/// Bending energy of one term `k/2 |kb - r|^2` from its unit edge directions, J.
#[inline]
fn bend_energy(k: f64, da: DVec3, db: DVec3, r: DVec3) -> f64 {
    // 1 - c and 1 + c from the chord lengths: no cancellation for a nearly straight joint
    // (1 - da.db loses all but a few digits there, which the line search near convergence
    // could not see past).
    let one_minus_c = 0.5 * (da - db).length_squared();
    let den = 0.5 * (da + db).length_squared();
    let s = da.cross(db).dot(r);
    let rest = 0.5 * k * r.length_squared();
    if den >= FOLD_GUARD {
        2.0 * k * (one_minus_c - s) / den + rest
    } else {
        let g = FOLD_GUARD;
        2.0 * k * one_minus_c * den / (g * g) - 2.0 * k * s / g + rest
    }
}

/// Gradient and Hessian of [`bend_energy`] over the tangent coordinates (2 per edge) of its
/// two edges, in the order (a0, a1, b0, b1).
#[inline]
fn bend_derivatives(
    k: f64,
    (da, ta): (DVec3, [DVec3; 2]),
    (db, tb): (DVec3, [DVec3; 2]),
    r: DVec3,
) -> ([f64; 4], [[f64; 4]; 4]) {
    let c = da.dot(db);
    let s = da.cross(db).dot(r);
    let den = 1.0 + c;
    // E(c, s): 2k (1 - c - s) / (1 + c); held denominator past the fold guard.
    let (ec, es, ecc, ecs) = if den >= FOLD_GUARD {
        let inv = 1.0 / den;
        (
            2.0 * k * (s - 2.0) * inv * inv,
            -2.0 * k * inv,
            4.0 * k * (2.0 - s) * inv * inv * inv,
            2.0 * k * inv * inv,
        )
    } else {
        let g = FOLD_GUARD;
        (-4.0 * k * c / (g * g), -2.0 * k / g, -4.0 * k / (g * g), 0.0)
    };
    let db_r = db.cross(r);
    let r_da = r.cross(da);
    let gc = [ta[0].dot(db), ta[1].dot(db), tb[0].dot(da), tb[1].dot(da)];
    let gs = [ta[0].dot(db_r), ta[1].dot(db_r), tb[0].dot(r_da), tb[1].dot(r_da)];
    let mut h = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            h[i][j] = ecc * gc[i] * gc[j] + ecs * (gc[i] * gs[j] + gs[i] * gc[j]);
        }
    }
    // Second derivatives of c and s: the retraction d(w) = (d + T w) / |d + T w| curves each
    // direction back by -|w|^2 / 2 d (diagonal blocks); the cross blocks are the bilinear
    // parts.
    for (i, row) in h.iter_mut().enumerate() {
        row[i] += -(ec * c + es * s);
    }
    for i in 0..2 {
        for j in 0..2 {
            let cross = ec * ta[i].dot(tb[j]) + es * ta[i].cross(tb[j]).dot(r);
            h[i][2 + j] += cross;
            h[2 + j][i] += cross;
        }
    }
    let g = std::array::from_fn(|i| ec * gc[i] + es * gs[i]);
    (g, h)
}

/// The rod's step as a model for the minimization.
struct RodProblem<'a> {
    shape: &'a RodShape<'a>,
    loads: &'a Loads,
    st: &'a mut StaticsState,
}

impl RodProblem<'_> {
    fn free_edges(&self) -> usize {
        self.st.x.len() - 2
    }

    /// Positions from the clamp and the directions.
    fn place(rest_len: &[f64], dirs: &[DVec3], x: &mut [DVec3]) {
        for j in 1..dirs.len() {
            x[j + 1] = x[j] + dirs[j] * rest_len[j];
        }
    }

    /// The objective at `dirs`, `x` (`None` if a vertex is at or below the canvas).
    fn energy(&self, dirs: &[DVec3], x: &[DVec3]) -> Option<f64> {
        let (shape, loads, st) = (self.shape, self.loads, &*self.st);
        let n = x.len();
        let mut e = 0.0;
        for t in 0..n - 2 {
            e += bend_energy(shape.stiffness[t], dirs[t], dirs[t + 1], shape.kb_rest[t]);
        }
        for (p, m) in x[2..].iter().zip(&shape.mass[2..]) {
            e -= m * loads.gravity_m_s2.dot(*p);
        }
        e -= loads.tip_force_n.dot(x[n - 1]);
        if let Some(law) = &loads.canvas {
            let lagged = st.anchors[2..n].iter().zip(&st.normal_force_n[2..n]);
            for (p, (anchor, lambda)) in x[2..].iter().zip(lagged) {
                e += law.energy_j(*p, *anchor, *lambda)?;
            }
        }
        if st.prox_stiffness_n_m > 0.0 {
            let k = 0.5 * st.prox_stiffness_n_m;
            e += x[2..]
                .iter()
                .zip(&st.prox_centre[2..])
                .map(|(p, c)| k * (*p - *c).length_squared())
                .sum::<f64>();
        }
        Some(e)
    }

    /// The objective at the iterate, after a change of the objective itself.
    fn refresh_value(&mut self) {
        self.st.value = self.energy(&self.st.dirs, &self.st.x).unwrap_or(f64::INFINITY);
    }

    fn refresh_basis(&mut self) {
        for (d, t) in self.st.dirs.iter().zip(&mut self.st.basis) {
            let (a, b) = d.any_orthonormal_pair();
            *t = [a, b];
        }
    }
}

impl Incremental for RodProblem<'_> {
    type Hessian = RodHessian;

    fn unknowns(&self) -> usize {
        2 * self.free_edges()
    }

    fn value_j(&self) -> f64 {
        self.st.value
    }

    fn assemble(&mut self, gradient: &mut [f64], hessian: &mut RodHessian) {
        let (shape, loads) = (self.shape, self.loads);
        let st = &mut *self.st;
        let n = st.x.len();
        let m = n - 2;
        let dim = 2 * m;
        gradient.fill(0.0);
        match hessian {
            RodHessian::Dense(h) => h.matrix_mut().fill(0.0),
            RodHessian::Chain(h) => h.clear(),
        }
        // Point terms per free vertex, then summed over the vertices beyond each edge: what
        // turning edge j moves.
        for i in 2..n {
            let mut g = -loads.gravity_m_s2 * shape.mass[i];
            if i == n - 1 {
                g -= loads.tip_force_n;
            }
            let mut h = DMat3::ZERO;
            if let Some(law) = &loads.canvas {
                law.add_derivatives(st.x[i], st.anchors[i], st.normal_force_n[i], &mut g, &mut h);
            }
            if st.prox_stiffness_n_m > 0.0 {
                g += (st.x[i] - st.prox_centre[i]) * st.prox_stiffness_n_m;
                h += DMat3::from_diagonal(DVec3::splat(st.prox_stiffness_n_m));
            }
            st.point_gradient[i] = g;
            st.point_hessian[i] = h;
        }
        // The chain factor takes the point Hessians one by one; only the dense assembly needs
        // their sums beyond each edge.
        let dense = matches!(hessian, RodHessian::Dense(_));
        let (mut g_sum, mut h_sum) = (DVec3::ZERO, DMat3::ZERO);
        for j in (1..n - 1).rev() {
            g_sum += st.point_gradient[j + 1];
            st.beyond_gradient[j] = g_sum;
            if dense {
                h_sum += st.point_hessian[j + 1];
                st.beyond_hessian[j] = h_sum;
            }
        }
        for j in 1..=m {
            let (l, t, d) = (shape.rest_len[j], st.basis[j], st.dirs[j]);
            let b = 2 * (j - 1);
            let gs = st.beyond_gradient[j];
            gradient[b] += l * t[0].dot(gs);
            gradient[b + 1] += l * t[1].dot(gs);
            let geometric = -l * d.dot(gs);
            match hessian {
                RodHessian::Dense(h) => {
                    let h = h.matrix_mut();
                    h[b * dim + b] += geometric;
                    h[(b + 1) * dim + b + 1] += geometric;
                }
                RodHessian::Chain(h) => {
                    h.diagonal[j - 1] += DMat2::from_diagonal(DVec2::splat(geometric));
                    h.lever[j - 1] = [t[0] * l, t[1] * l];
                    h.point[j - 1] = st.point_hessian[j + 1];
                }
            }
        }
        if let RodHessian::Dense(h) = hessian {
            // Block (j, j2), j <= j2: l_j l_j2 T_j^T K_j2 T_j2, with K_j2 the point Hessians
            // summed beyond edge j2 (zero beyond the last contact: the sums only shrink
            // outward).
            let hessian = h.matrix_mut();
            for j2 in 1..=m {
                let k = st.beyond_hessian[j2];
                if k == DMat3::ZERO {
                    break;
                }
                let (l2, t2) = (shape.rest_len[j2], st.basis[j2]);
                let b2 = 2 * (j2 - 1);
                let kt = [k * t2[0] * l2, k * t2[1] * l2];
                for j in 1..=j2 {
                    let (l, t) = (shape.rest_len[j], st.basis[j]);
                    let b = 2 * (j - 1);
                    for a in 0..2 {
                        for c in 0..2 {
                            let v = l * t[a].dot(kt[c]);
                            hessian[(b + a) * dim + b2 + c] += v;
                            if j2 != j {
                                hessian[(b2 + c) * dim + b + a] += v;
                            }
                        }
                    }
                }
            }
        }
        for t in 0..m {
            let (g, h) = bend_derivatives(
                shape.stiffness[t],
                (st.dirs[t], st.basis[t]),
                (st.dirs[t + 1], st.basis[t + 1]),
                shape.kb_rest[t],
            );
            // Edge t is unknown block t - 1 (edge 0, the root edge, is kinematic).
            let index = |local: usize| -> Option<usize> {
                let edge = t + local / 2;
                (edge >= 1).then(|| 2 * (edge - 1) + local % 2)
            };
            for (a, value) in g.iter().enumerate() {
                if let Some(ia) = index(a) {
                    gradient[ia] += value;
                }
            }
            match hessian {
                RodHessian::Dense(dense) => {
                    let dense = dense.matrix_mut();
                    for (a, row) in h.iter().enumerate() {
                        let Some(ia) = index(a) else { continue };
                        for (c, value) in row.iter().enumerate() {
                            if let Some(ic) = index(c) {
                                dense[ia * dim + ic] += value;
                            }
                        }
                    }
                }
                RodHessian::Chain(chain) => {
                    let block = |r: usize, c: usize| {
                        DMat2::from_cols_array(&[
                            h[r][c],
                            h[r + 1][c],
                            h[r][c + 1],
                            h[r + 1][c + 1],
                        ])
                    };
                    if t >= 1 {
                        chain.diagonal[t - 1] += block(0, 0);
                        chain.upper[t - 1] += block(0, 2);
                    }
                    chain.diagonal[t] += block(2, 2);
                }
            }
        }
    }

    fn displacement_m(&self, step: &[f64]) -> f64 {
        let st = &*self.st;
        let mut moved = DVec3::ZERO;
        let mut largest: f64 = 0.0;
        for j in 1..st.dirs.len() {
            let b = 2 * (j - 1);
            let t = st.basis[j];
            moved += (t[0] * step[b] + t[1] * step[b + 1]) * self.shape.rest_len[j];
            largest = largest.max(moved.length_squared());
        }
        largest.sqrt()
    }

    fn try_step(&mut self, step: &[f64]) -> Option<f64> {
        let st = &mut *self.st;
        st.trial_dirs[0] = st.dirs[0];
        for j in 1..st.dirs.len() {
            let b = 2 * (j - 1);
            let t = st.basis[j];
            st.trial_dirs[j] = (st.dirs[j] + t[0] * step[b] + t[1] * step[b + 1]).normalize();
        }
        st.trial_x[0] = st.x[0];
        st.trial_x[1] = st.x[1];
        Self::place(self.shape.rest_len, &st.trial_dirs, &mut st.trial_x);
        let value = self.energy(&self.st.trial_dirs, &self.st.trial_x).filter(|v| v.is_finite())?;
        self.st.trial_value = value;
        Some(value)
    }

    fn accept(&mut self) {
        let st = &mut *self.st;
        std::mem::swap(&mut st.dirs, &mut st.trial_dirs);
        std::mem::swap(&mut st.x, &mut st.trial_x);
        st.value = st.trial_value;
        self.refresh_basis();
    }

    fn contact_points(&self) -> usize {
        self.st.x.len()
    }

    fn normal_forces(&self, lagged: &mut [f64], at_iterate: &mut [f64]) {
        let st = &*self.st;
        lagged.copy_from_slice(&st.normal_force_n);
        for (f, p) in at_iterate.iter_mut().zip(&st.x) {
            *f = self.loads.canvas.map_or(0.0, |law| law.normal_force_n(*p));
        }
        at_iterate[..2].fill(0.0);
    }

    fn set_lagged_forces(&mut self, lagged: &[f64]) {
        self.st.normal_force_n.copy_from_slice(lagged);
        self.refresh_value();
    }

    fn force_sensitivities(&self, c: usize, d_gradient: &mut [f64], d_force: &mut [f64]) {
        d_gradient.fill(0.0);
        d_force.fill(0.0);
        let (Some(law), true) = (self.loads.canvas, c >= 2) else {
            return;
        };
        let st = &*self.st;
        let g = law.friction_gradient_per_newton(st.x[c], st.anchors[c]);
        let f = law.normal_force_gradient(st.x[c]);
        // Vertex c moves with every edge before it.
        for j in 1..c {
            let (l, t) = (self.shape.rest_len[j], st.basis[j]);
            let b = 2 * (j - 1);
            for a in 0..2 {
                d_gradient[b + a] = l * t[a].dot(g);
                d_force[b + a] = l * t[a].dot(f);
            }
        }
    }

    fn force_scale_n(&self) -> f64 {
        self.shape.force_scale_n
    }
}

/// Places the chain from the clamp `x[1]` along the edge directions `dirs` (unit; edge 0,
/// the root edge, is kinematic), turning an edge toward or away from the canvas normal,
/// keeping its tangential direction, where its far vertex must be at a given height: exactly
/// `exact_m[i]` where that is set (a vertex that was in contact starts at its last height,
/// near the barrier's equilibrium, so Newton does not have to find it from far), else at
/// least `min_height_m` (the barrier needs a start strictly above the canvas). An edge whose
/// start is too deep for a target points straight toward it.
fn place_on_canvas(
    law: &ContactLaw,
    rest_len: &[f64],
    min_height_m: f64,
    exact_m: &[Option<f64>],
    dirs: &mut [DVec3],
    x: &mut [DVec3],
) {
    let n = law.normal;
    for j in 1..x.len() - 1 {
        let (l, d) = (rest_len[j], dirs[j]);
        let start = law.height_m(x[j]);
        let reached = start + l * n.dot(d);
        let target = match exact_m[j + 1] {
            Some(h) => h,
            None if reached < min_height_m => min_height_m,
            None => {
                x[j + 1] = x[j] + d * l;
                continue;
            }
        };
        let z = ((target - start) / l).clamp(-1.0, 1.0);
        let mut t = (d - n * n.dot(d)).normalize_or_zero();
        if t == DVec3::ZERO {
            t = n.any_orthonormal_vector();
        }
        let dir = n * z + t * (1.0 - z * z).max(0.0).sqrt();
        dirs[j] = dir;
        x[j + 1] = x[j] + dir * l;
    }
}

/// One quasi-static step of the rod in `x` (roots already at their targets, the free
/// vertices where the last step left them): its new equilibrium for the loads, the canvas
/// having moved by `motion`. `x` becomes the result; `start` (the positions when the step
/// began, roots included) gives the canvas points under the contacts.
#[allow(clippy::too_many_arguments)]
pub(super) fn settle_rod(
    shape: &RodShape,
    loads: &Loads,
    start: &[DVec3],
    motion: &CanvasMotion,
    settings: &Statics,
    flow: bool,
    x: &mut [DVec3],
    st: &mut StaticsState,
) -> (Solve, u32) {
    let n = x.len();
    let mut loads = *loads;
    // The step's size: how far the canvas under any vertex, or a root, moved.
    let step_m = start
        .iter()
        .zip(x.iter())
        .map(|(y, now)| (motion.apply(*y) - *y).length().max((*now - *y).length()))
        .fold(0.0, f64::max);
    // Friction's anchors: where the canvas points under the vertices are at the end of the
    // step (backward Euler: the slip is the step's chord), or, with a history of a step of
    // comparable length, the variable-step BDF2 combination of those and the previous step's
    // (the slip direction is then the velocity at the step's end to second order: a trailing
    // tip's pursuit of the ferrule is second-order accurate in the step).
    for (anchor, y) in st.be_anchors.iter_mut().zip(start) {
        *anchor = motion.apply(*y);
    }
    let omega = if st.history_step_m > 0.0 { step_m / st.history_step_m } else { 0.0 };
    let second_order = settings.second_order && omega > 0.0 && omega <= MAX_STEP_RATIO;
    let mut velocity_scale = 1.0;
    if second_order {
        let a0 = (1.0 + 2.0 * omega) / (1.0 + omega);
        let a1 = 1.0 + omega;
        let a2 = omega * omega / (1.0 + omega);
        for i in 0..n {
            st.anchors[i] = (st.be_anchors[i] * a1 - motion.apply(st.history[i]) * a2) / a0;
        }
        velocity_scale = a0;
    } else {
        st.anchors[..n].copy_from_slice(&st.be_anchors[..n]);
    }
    if let Some(law) = &mut loads.canvas {
        law.gap_m = settings.barrier_gap * shape.radius_m;
        law.stiffness_n_m = shape.force_scale_n / law.gap_m;
        let smoothing = settings.friction_smoothing;
        // The same threshold on the slip velocity: the slip from the anchor is the velocity
        // times the step over `velocity_scale`.
        law.smoothing_m = (smoothing * step_m / velocity_scale).max(1e-9);
    }
    // Newton starts from the last step's change of each edge direction continued (scaled by
    // the step ratio): second-order accurate where the motion is smooth, so a step usually
    // takes one or two iterations.
    for j in 0..n - 1 {
        st.start_dirs[j] = (x[j + 1] - x[j]).normalize_or(DVec3::NEG_Z);
    }
    st.dirs.copy_from_slice(&st.start_dirs);
    if settings.predict && omega > 0.0 && omega <= MAX_STEP_RATIO {
        for j in 1..n - 1 {
            let d = st.start_dirs[j];
            st.dirs[j] = (d + (d - st.history_dirs[j]) * omega).normalize_or(d);
        }
    }
    st.x[0] = x[0];
    st.x[1] = x[1];
    match &loads.canvas {
        Some(law) => {
            for i in 0..n {
                let last = st.heights_m[i].max(1e-3 * law.gap_m);
                st.start_heights[i] = (i >= 2 && st.normal_force_n[i] > 0.0).then_some(last);
            }
            place_on_canvas(
                law,
                shape.rest_len,
                0.5 * law.gap_m,
                &st.start_heights,
                &mut st.dirs,
                &mut st.x,
            );
        }
        None => {
            RodProblem::place(shape.rest_len, &st.dirs, &mut st.x);
            st.normal_force_n.fill(0.0);
        }
    }
    let mut problem = RodProblem { shape, loads: &loads, st };
    problem.refresh_basis();
    let Some(value) = problem.energy(&problem.st.dirs, &problem.st.x) else {
        // No feasible start (the clamp is deeper under the canvas than an edge is long):
        // the lifted chain is as close as the rod can get.
        x.copy_from_slice(&problem.st.x);
        return (Solve::default(), 0);
    };
    problem.st.value = value;
    let newton = NewtonSettings {
        tolerance_m: settings.tolerance_m,
        max_iterations: settings.max_newton_iterations,
        max_displacement_m: shape.rest_len[1..].iter().cloned().fold(f64::INFINITY, f64::min),
        lag_tolerance: settings.lag_tolerance,
        max_lag_iterations: settings.max_lag_iterations,
    };
    let mut scratch = std::mem::take(&mut problem.st.newton);
    let mut flow_iterations = 0;
    if flow {
        // Through a snap: the implicit Euler steps of the gradient flow of the objective, each
        // moving the rod about FLOW_STEP of an edge while the driving force is of the rod's
        // force scale, until it is a tenth of that (the rod has reached the basin it falls
        // into); the minimization below then finds that basin's equilibrium.
        let min_edge = shape.rest_len[1..].iter().cloned().fold(f64::INFINITY, f64::min);
        let pseudo_step_m = FLOW_STEP * min_edge;
        problem.st.prox_stiffness_n_m = shape.force_scale_n / pseudo_step_m;
        for _ in 0..MAX_FLOW_STEPS {
            problem.st.prox_centre.copy_from_slice(&problem.st.x);
            problem.refresh_value();
            let (iterations, _) = minimize(&mut problem, &newton, &mut scratch);
            flow_iterations += iterations;
            if let Some(law) = &loads.canvas {
                let st = &mut *problem.st;
                for i in 2..n {
                    st.normal_force_n[i] = law.normal_force_n(st.x[i]);
                }
            }
            let st = &*problem.st;
            let moved =
                st.x.iter()
                    .zip(&st.prox_centre)
                    .map(|(a, b)| (*a - *b).length())
                    .fold(0.0, f64::max);
            if moved < 0.1 * pseudo_step_m {
                break;
            }
        }
        problem.st.prox_stiffness_n_m = 0.0;
        problem.refresh_value();
    }
    let mut solve = solve_lagged(&mut problem, &newton, &mut scratch);
    solve.newton_iterations += flow_iterations;
    problem.st.newton = scratch;
    let st = problem.st;
    st.history[..n].copy_from_slice(&st.be_anchors[..n]);
    st.history_dirs[..n - 1].copy_from_slice(&st.start_dirs[..n - 1]);
    st.history_step_m = step_m;
    let mut in_contact = 0;
    if let Some(law) = &loads.canvas {
        in_contact = st.x[2..].iter().filter(|p| law.height_m(**p) < law.gap_m).count() as u32;
        for (h, p) in st.heights_m.iter_mut().zip(&st.x) {
            *h = law.height_m(*p);
        }
    }
    if st.x.iter().all(|p| p.is_finite()) {
        x.copy_from_slice(&st.x);
    }
    (solve, in_contact)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 14 mm nylon bristle of `vertices` vertices leaning 30 degrees, with its solver state,
    /// the loads of its steps and the step length.
    struct Bristle {
        constants: Constants,
        x: Vec<DVec3>,
        st: StaticsState,
        loads: Loads,
        step_m: f64,
    }

    /// What [`RodShape`] borrows.
    struct Constants {
        rest_len: Vec<f64>,
        mass: Vec<f64>,
        stiffness: Vec<f64>,
        kb_rest: Vec<DVec3>,
    }

    impl Constants {
        fn shape(&self) -> RodShape<'_> {
            let ei = 3e9 * std::f64::consts::PI * RADIUS_M.powi(4) / 4.0;
            let weight: f64 = self.mass.iter().sum::<f64>() * 9.81;
            RodShape {
                rest_len: &self.rest_len,
                mass: &self.mass,
                stiffness: &self.stiffness,
                kb_rest: &self.kb_rest,
                radius_m: RADIUS_M,
                force_scale_n: ei / (LENGTH_M * LENGTH_M) + weight,
            }
        }
    }

    const RADIUS_M: f64 = 1e-4;
    const LENGTH_M: f64 = 0.014;

    impl Bristle {
        fn new(vertices: usize) -> Self {
            let n = vertices;
            let seg = LENGTH_M / (n - 2) as f64;
            let lean = DVec3::new(-0.5, 0.0, -0.75f64.sqrt());
            let area = std::f64::consts::PI * RADIUS_M * RADIUS_M;
            let ei = 3e9 * std::f64::consts::PI * RADIUS_M.powi(4) / 4.0;
            let line_density = 1150.0 * area;
            let mut mass = vec![0.0; n];
            for (i, m) in mass.iter_mut().enumerate().skip(2) {
                *m = line_density * seg * if i + 1 < n { 1.0 } else { 0.5 };
            }
            let stiffness = (1..n - 1).map(|i| ei / if i == 1 { 0.5 * seg } else { seg }).collect();
            let canvas = ContactLaw {
                point_m: DVec3::new(0.0, 0.0, -0.6 * LENGTH_M - 4e-3),
                normal: DVec3::Z,
                friction: 0.2,
                gap_m: 0.0,
                stiffness_n_m: 0.0,
                smoothing_m: 0.0,
            };
            Bristle {
                constants: Constants {
                    rest_len: vec![seg; n - 1],
                    mass,
                    stiffness,
                    kb_rest: vec![DVec3::ZERO; n - 2],
                },
                x: (0..n).map(|i| lean * seg * (i as f64 - 1.0)).collect(),
                st: StaticsState::new(n),
                loads: Loads {
                    gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
                    tip_force_n: DVec3::ZERO,
                    canvas: Some(canvas),
                },
                step_m: 2.5e-4,
            }
        }

        /// One quasi-static step, the canvas moving by `motion_m` under the rod.
        fn step(&mut self, motion_m: DVec3) -> Solve {
            let start = self.x.clone();
            if let Some(law) = &mut self.loads.canvas {
                law.point_m += motion_m;
            }
            self.step_m = motion_m.length();
            let shape = self.constants.shape();
            let motion = CanvasMotion::slide(motion_m);
            let settings = Statics::default();
            let (solve, _) = settle_rod(
                &shape,
                &self.loads,
                &start,
                &motion,
                &settings,
                false,
                &mut self.x,
                &mut self.st,
            );
            solve
        }

        /// Pressed `press_mm` into the canvas (from 4 mm below the point 0.6 bristle lengths
        /// below the clamp) and dragged `drag_mm` along +y, 0.25 mm a step.
        fn pressed_and_dragged(vertices: usize, press_mm: f64, drag_mm: f64) -> Self {
            let mut bristle = Bristle::new(vertices);
            for _ in 0..(press_mm / 0.25).round() as usize {
                assert!(bristle.step(DVec3::new(0.0, 0.0, 2.5e-4)).converged);
            }
            for _ in 0..(drag_mm / 0.25).round() as usize {
                assert!(bristle.step(DVec3::new(0.0, -2.5e-4, 0.0)).converged);
            }
            bristle
        }

        /// The canvas as the last step saw it (barrier and smoothing set as `settle_rod`
        /// sets them, without the BDF2 scaling of the smoothing).
        fn stepped_loads(&self) -> Loads {
            let mut loads = self.loads;
            if let Some(law) = &mut loads.canvas {
                let settings = Statics::default();
                law.gap_m = settings.barrier_gap * RADIUS_M;
                law.stiffness_n_m = self.constants.shape().force_scale_n / law.gap_m;
                law.smoothing_m = settings.friction_smoothing * self.step_m;
            }
            loads
        }
    }

    /// Newton's step (`H p = -g`) and the lagged forces' back-substitutions (`H x = B_c`)
    /// at the bristle's state, through `hessian`; and the shift the factor took.
    fn newton_solves(bristle: &mut Bristle, hessian: &mut RodHessian) -> (Vec<f64>, Option<f64>) {
        let loads = bristle.stepped_loads();
        let shape = bristle.constants.shape();
        let mut problem = RodProblem { shape: &shape, loads: &loads, st: &mut bristle.st };
        problem.refresh_basis();
        let (n, c) = (problem.unknowns(), problem.contact_points());
        let mut gradient = vec![0.0; n];
        problem.assemble(&mut gradient, hessian);
        let shift = hessian.factor_shifted();
        let mut out: Vec<f64> = gradient.iter().map(|g| -g).collect();
        hessian.solve(&mut out);
        let (mut d_gradient, mut d_force) = (vec![0.0; n], vec![0.0; n]);
        for k in 2..c {
            problem.force_sensitivities(k, &mut d_gradient, &mut d_force);
            hessian.solve(&mut d_gradient);
            out.extend_from_slice(&d_gradient);
        }
        (out, shift)
    }

    /// The chain factor against the dense Cholesky on the Newton systems of real steps: a
    /// bristle pressed onto the canvas (its tip, or with a deeper press its outer part, in
    /// contact) and dragged (sticking, then sliding), at 6, 12 and 24 vertices; at the
    /// equilibrium a step ends in, and with its edges turned off it (where the Hessian may
    /// need its shift).
    #[test]
    fn the_chain_factor_agrees_with_the_dense_one_on_rod_steps() {
        let cases = [(4.0, 0.0), (4.0, 1.0), (4.0, 3.0), (9.0, 0.0), (9.0, 3.0)];
        let mut shifted = 0;
        for vertices in [6, 12, 24] {
            for (press_mm, drag_mm) in cases {
                // Off equilibrium: each edge turned a little, or the rod folded in a zigzag
                // (joints of about 110 degrees: an indefinite Hessian, factored shifted).
                for (turn, zigzag) in [(0.0, 0.0), (0.05, 0.0), (0.0, 1.5)] {
                    let mut bristle = Bristle::pressed_and_dragged(vertices, press_mm, drag_mm);
                    let st = &mut bristle.st;
                    for (j, d) in st.dirs.iter_mut().enumerate().skip(1) {
                        let angle = 0.1 * j as f64;
                        let side = if j % 2 == 0 { zigzag } else { -zigzag };
                        let push = DVec3::new(angle.cos(), angle.sin(), 0.3) * turn
                            + d.any_orthonormal_vector() * side;
                        *d = (*d + push).normalize();
                    }
                    RodProblem::place(&bristle.constants.rest_len, &st.dirs, &mut st.x);
                    let case = format!(
                        "{vertices} vertices, pressed {press_mm} mm, dragged {drag_mm} mm, \
                         turned {turn}, zigzag {zigzag}"
                    );
                    if compare_solves(&mut bristle, case).is_some_and(|s| s > 0.0) {
                        shifted += 1;
                    }
                }
            }
        }
        // The shifted factors were compared too.
        assert!(shifted > 0);
    }

    /// Compares the dense and chain solves of one step's Newton system; returns the shift.
    fn compare_solves(bristle: &mut Bristle, case: String) -> Option<f64> {
        let edges = bristle.x.len() - 2;
        let mut dense = RodHessian::Dense(DenseHessian::new(2 * edges));
        let mut chain = RodHessian::Chain(ChainHessian::new(edges));
        let (x_dense, shift_dense) = newton_solves(bristle, &mut dense);
        let (x_chain, shift_chain) = newton_solves(bristle, &mut chain);
        // The same step of the shift series (its scale, the largest diagonal entry, may differ
        // in the last digit between the two representations).
        let same_shift = match (shift_dense, shift_chain) {
            (Some(a), Some(b)) => (a - b).abs() <= 1e-12 * a.abs().max(b.abs()),
            (a, b) => a == b,
        };
        assert!(same_shift, "{case}: dense {shift_dense:?} chain {shift_chain:?}");
        // `max` skips NaN: a non-finite solve must fail here, not pass as no difference.
        assert!(x_dense.iter().chain(&x_chain).all(|v| v.is_finite()), "{case}");
        // Each solve against its own scale (the Newton step is tiny at equilibrium).
        let mut worst: f64 = 0.0;
        for (a, b) in x_dense.chunks(2 * edges).zip(x_chain.chunks(2 * edges)) {
            let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let difference = a.iter().zip(b).fold(0.0f64, |s, (x, y)| s.max((x - y).abs()));
            if scale > 0.0 {
                worst = worst.max(difference / scale);
            }
        }
        let touching = bristle.st.normal_force_n.iter().filter(|f| **f > 0.0).count();
        println!(
                    "{case}: {touching} touching, shift {shift_dense:?}, worst relative difference {worst:.1e}"
                );
        assert!(touching > 0);
        assert!(worst < 1e-11, "{case}: {worst:e}");
        shift_dense
    }

    /// The bending term's gradient and Hessian against central differences of its energy
    /// along the retraction, bent, with and without a rest curvature, and past the fold
    /// guard.
    #[test]
    fn bending_derivatives_match_finite_differences() {
        let cases = [
            (DVec3::new(0.0, 0.0, -1.0), DVec3::new(0.6, 0.0, -0.8), DVec3::ZERO),
            (DVec3::new(0.3, 0.2, -0.9), DVec3::new(-0.5, 0.7, 0.2), DVec3::new(0.2, -0.4, 0.1)),
            (DVec3::X, DVec3::new(-1.0, 1e-3, 0.0), DVec3::ZERO),
        ];
        let k = 2.5;
        for (da, db, r) in cases {
            let (da, db) = (da.normalize(), db.normalize());
            let basis = |d: DVec3| {
                let (a, b) = d.any_orthonormal_pair();
                [a, b]
            };
            let (ta, tb) = (basis(da), basis(db));
            let energy = |w: [f64; 4]| {
                let a = (da + ta[0] * w[0] + ta[1] * w[1]).normalize();
                let b = (db + tb[0] * w[2] + tb[1] * w[3]).normalize();
                bend_energy(k, a, b, r)
            };
            let (g, h) = bend_derivatives(k, (da, ta), (db, tb), r);
            let step = 1e-5;
            let scale = h.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs())).max(1.0);
            for i in 0..4 {
                let mut wp = [0.0; 4];
                let mut wm = [0.0; 4];
                wp[i] = step;
                wm[i] = -step;
                let fd = (energy(wp) - energy(wm)) / (2.0 * step);
                assert!((fd - g[i]).abs() < 1e-6 * scale, "gradient {i}: {fd} vs {}", g[i]);
                for j in 0..4 {
                    let mut w = [[0.0; 4]; 4];
                    let signs = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];
                    for (q, (si, sj)) in signs.iter().enumerate() {
                        w[q][i] += si * step;
                        w[q][j] += sj * step;
                    }
                    let fd = (energy(w[0]) - energy(w[1]) - energy(w[2]) + energy(w[3]))
                        / (4.0 * step * step);
                    assert!(
                        (fd - h[i][j]).abs() < 1e-4 * scale,
                        "hessian {i}{j}: {fd} vs {}",
                        h[i][j]
                    );
                }
            }
        }
    }
}
