//! One bristle: state, parameters and the time step (paper section 3.2, SPEC.md 6).
//!
//! Vertices 0 and 1 are the kinematic root particles (1 is the clamp point); 2.. are free, the
//! last is the tip. Edge j joins vertices j and j+1; bending term t sits at vertex t + 1 and
//! couples vertices t, t+1, t+2.

use glam::{DMat3, DVec3};

use super::bending::{curvature, curvature_of_edges};
use super::contact::ContactLaw;
use super::project::{follow_the_leader, Chain, Plane, Projector};
use super::solver::BlockPentadiagonal;
use super::statics::{
    settle_rod, CanvasMotion, Loads, RodShape, SettleReport, Statics, StaticsState,
};
use super::{Environment, Material, StepReport};
use crate::error::{BristleError, Result};

/// A rod out of contact sleeps when every free vertex is slower than this, m/s ...
pub const SLEEP_SPEED_M_S: f64 = 1e-6;
/// ... and the residual acceleration (force / mass, minus what the inextensibility constraints
/// carry) of every free vertex is below this, m/s^2.
pub const SLEEP_ACCELERATION_M_S2: f64 = 1e-4;
/// Jacobian blocks and residual of one bending term at the positions last evaluated.
#[derive(Debug, Clone, Copy, Default)]
struct BendTerm {
    /// d kb / d e for the incoming and outgoing edge: d kb / d x is (-d_e0, d_e0 - d_e1, d_e1)
    /// for vertices t, t+1, t+2.
    d_e0: DMat3,
    d_e1: DMat3,
    /// kb - kb_rest.
    residual: DVec3,
}

/// `k a^T b` from column dot products (no transposed copies; symmetric when `a` is `b`).
#[inline]
fn gram(a: &DMat3, b: &DMat3, k: f64) -> DMat3 {
    let col = |c: DVec3| DVec3::new(a.x_axis.dot(c), a.y_axis.dot(c), a.z_axis.dot(c)) * k;
    DMat3::from_cols(col(b.x_axis), col(b.y_axis), col(b.z_axis))
}

/// `k a^T a`: `gram(a, a, k)` with the lower triangle mirrored (the same bits: each entry is
/// the same dot product).
#[inline]
fn gram_symmetric(a: &DMat3, k: f64) -> DMat3 {
    let (x, y, z) = (a.x_axis, a.y_axis, a.z_axis);
    let (xy, xz, yz) = (x.dot(y) * k, x.dot(z) * k, y.dot(z) * k);
    DMat3::from_cols(
        DVec3::new(x.dot(x) * k, xy, xz),
        DVec3::new(xy, y.dot(y) * k, yz),
        DVec3::new(xz, yz, z.dot(z) * k),
    )
}

impl BendTerm {
    /// (A0^T w, A1^T w), without forming transposes.
    #[inline]
    fn transpose_mul(&self, w: DVec3) -> (DVec3, DVec3) {
        let t = |m: &DMat3| DVec3::new(m.x_axis.dot(w), m.y_axis.dot(w), m.z_axis.dot(w));
        (t(&self.d_e0), t(&self.d_e1))
    }
}

/// What a quasi-static step changes, so the step can be undone ([`Rod::save`],
/// [`Rod::restore`]): the stroke driver redoes a step in halves where its error estimate asks.
#[derive(Debug, Clone, Default)]
pub struct RodSnapshot {
    x: Vec<DVec3>,
    normal_force_n: Vec<f64>,
    history: Vec<DVec3>,
    history_dirs: Vec<DVec3>,
    history_step_m: f64,
    heights_m: Vec<f64>,
    contact: Vec<bool>,
    asleep: bool,
    last_env: Option<Environment>,
}

/// A torsion-free discrete elastic rod with two kinematic root particles.
#[derive(Debug, Clone)]
pub struct Rod {
    material: Material,
    x: Vec<DVec3>,
    v: Vec<DVec3>,
    rest_len: Vec<f64>,
    mass: Vec<f64>,
    inv_mass: Vec<f64>,
    /// EI / D per bending term, N m^2 / m.
    stiffness: Vec<f64>,
    /// Voronoi length D per bending term, m.
    voronoi: Vec<f64>,
    kb_rest: Vec<DVec3>,
    /// Shortest free edge, m.
    min_rest_len: f64,
    root_target: [DVec3; 2],
    asleep: bool,
    /// Steps whose Newton projection did not converge and used follow-the-leader.
    projection_fallbacks: u64,
    last_env: Option<Environment>,
    /// (h/2, h, damping) for which `system` holds the factorisation at the current positions.
    factored_for: Option<(f64, f64, f64)>,
    // Scratch, sized once: no allocation per step.
    terms: Vec<BendTerm>,
    /// Unit direction of each edge at the positions last evaluated.
    edge_dir: Vec<DVec3>,
    /// Edge vectors x[j+1] - x[j] and their lengths at the positions last evaluated, m.
    edges: Vec<DVec3>,
    edge_len: Vec<f64>,
    /// Axial stiffness EA / l of each edge, N/m.
    axial_stiffness: Vec<f64>,
    /// The axial stiffness used in the current factorisation (capped for conditioning).
    axial_k: Vec<f64>,
    elastic_force: Vec<DVec3>,
    system: BlockPentadiagonal,
    rhs: Vec<DVec3>,
    projector: Projector,
    x_start: Vec<DVec3>,
    v_start: Vec<DVec3>,
    /// Factor on every implicit kick (below 1 only while a closed step is redone).
    kick_scale: f64,
    x_drift: Vec<DVec3>,
    scratch: Vec<DVec3>,
    accel: Vec<DVec3>,
    accel_scratch: Vec<DVec3>,
    /// `accel` holds the projected accelerations for the current positions and these loads
    /// (gravity, tip force); cleared whenever the bending terms are evaluated again.
    accel_valid: bool,
    /// Per vertex: time of free flight before touching the canvas in this step, s.
    free_flight: Vec<f64>,
    accel_loads: (DVec3, DVec3),
    contact: Vec<bool>,
    /// The quasi-static step's scratch and lagged normal forces.
    statics: StaticsState,
    /// `EI / L^2` plus weight, N (the scale of the rod's forces).
    force_scale_n: f64,
}

fn finite3(v: DVec3) -> bool {
    v.is_finite()
}

/// Replaces non-finite or meaningless environment values so a step can never produce NaN.
fn sanitize(env: &Environment) -> Environment {
    let vec_or_zero = |v: DVec3| if finite3(v) { v } else { DVec3::ZERO };
    let canvas = env.canvas.and_then(|mut c| {
        let n = c.normal.normalize_or_zero();
        if n == DVec3::ZERO || !finite3(c.point_m) {
            return None;
        }
        c.normal = n;
        c.friction = if c.friction.is_finite() { c.friction.max(0.0) } else { 0.0 };
        c.velocity_m_s = vec_or_zero(c.velocity_m_s);
        Some(c)
    });
    let plasticity = env
        .plasticity
        .filter(|p| p.rate.is_finite() && p.rate > 0.0 && p.yield_energy_density.is_finite());
    Environment {
        gravity_m_s2: vec_or_zero(env.gravity_m_s2),
        canvas,
        damping_per_s: if env.damping_per_s.is_finite() { env.damping_per_s.max(0.0) } else { 0.0 },
        tip_force_n: vec_or_zero(env.tip_force_n),
        plasticity,
    }
}

/// Velocity after a plastic collision with Coulomb friction: relative normal velocity removed,
/// relative tangential velocity reduced by mu times the removed normal speed.
#[inline]
fn collide(v: DVec3, canvas_v: DVec3, n: DVec3, mu: f64) -> DVec3 {
    let rel = v - canvas_v;
    let vn = n.dot(rel);
    let vt = rel - n * vn;
    let vt_len = vt.length();
    let keep = if vt_len > 0.0 { (1.0 - mu * (-vn) / vt_len).max(0.0) } else { 0.0 };
    canvas_v + vt * keep
}

impl Rod {
    /// Root particles at `clamp - direction * seg` and `clamp`; free vertices along
    /// `direction`, `seg = free_length / free_segments`.
    pub fn straight(
        clamp_m: DVec3,
        direction: DVec3,
        free_length_m: f64,
        free_segments: usize,
        material: Material,
    ) -> Result<Rod> {
        let dir = direction.normalize_or_zero();
        if !finite3(clamp_m) {
            return Err(BristleError::input("clamp position must be finite"));
        }
        if dir == DVec3::ZERO || !dir.is_finite() {
            return Err(BristleError::input("clamp direction must be a non-zero finite vector"));
        }
        if !(free_length_m.is_finite() && free_length_m > 0.0) {
            return Err(BristleError::input(format!(
                "rod length must be positive and finite (got {free_length_m} m)"
            )));
        }
        if free_segments == 0 {
            return Err(BristleError::input("a rod needs at least one free segment"));
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(material.youngs_modulus_pa) {
            return Err(BristleError::input("Young's modulus must be positive and finite"));
        }
        if !positive(material.density_kg_m3) {
            return Err(BristleError::input("density must be positive and finite"));
        }
        if !positive(material.radius_m) {
            return Err(BristleError::input("radius must be positive and finite"));
        }
        let seg = free_length_m / free_segments as f64;
        let n = free_segments + 2;
        let x: Vec<DVec3> = (0..n).map(|i| clamp_m + dir * (seg * (i as f64 - 1.0))).collect();
        let rest_len = vec![seg; n - 1];
        let line_density = material.density_kg_m3 * material.area_m2();
        let mut mass = vec![0.0; n];
        for (i, m) in mass.iter_mut().enumerate().skip(2) {
            // Voronoi share of the free edges on either side.
            let right = if i + 1 < n { rest_len[i] } else { 0.0 };
            *m = line_density * 0.5 * (rest_len[i - 1] + right);
        }
        let inv_mass = mass.iter().map(|&m| if m > 0.0 { 1.0 / m } else { 0.0 }).collect();
        // The root edge lies inside the ferrule: the clamp vertex's Voronoi cell is only the
        // free half edge, so the bending energy integrates over the free length [0, L] exactly.
        let voronoi: Vec<f64> = (1..n - 1)
            .map(|i| if i == 1 { 0.5 * rest_len[1] } else { 0.5 * (rest_len[i - 1] + rest_len[i]) })
            .collect();
        let ei = material.bending_stiffness_n_m2();
        let stiffness = voronoi.iter().map(|d| ei / d).collect();
        let terms = n - 2;
        let free = n - 2;
        let ea = material.youngs_modulus_pa * material.area_m2();
        let axial_stiffness = rest_len.iter().map(|l| ea / l).collect();
        let weight_n: f64 = mass.iter().sum::<f64>() * 9.81;
        let force_scale_n = ei / (free_length_m * free_length_m) + weight_n;
        Ok(Rod {
            material,
            root_target: [x[0], x[1]],
            v: vec![DVec3::ZERO; n],
            rest_len,
            mass,
            inv_mass,
            stiffness,
            voronoi,
            kb_rest: vec![DVec3::ZERO; terms],
            min_rest_len: seg,
            asleep: false,
            projection_fallbacks: 0,
            last_env: None,
            factored_for: None,
            terms: vec![BendTerm::default(); terms],
            edge_dir: vec![DVec3::ZERO; n - 1],
            edges: vec![DVec3::ZERO; n - 1],
            edge_len: vec![0.0; n - 1],
            axial_stiffness,
            axial_k: vec![0.0; n - 1],
            elastic_force: vec![DVec3::ZERO; n],
            system: BlockPentadiagonal::new(free),
            rhs: vec![DVec3::ZERO; free],
            projector: Projector::new(n - 1),
            x_start: x.clone(),
            v_start: vec![DVec3::ZERO; n],
            kick_scale: 1.0,
            x_drift: x.clone(),
            scratch: vec![DVec3::ZERO; n],
            accel: vec![DVec3::ZERO; n],
            accel_scratch: vec![DVec3::ZERO; n],
            accel_valid: false,
            free_flight: vec![0.0; n],
            accel_loads: (DVec3::ZERO, DVec3::ZERO),
            contact: vec![false; n],
            statics: StaticsState::new(n),
            force_scale_n,
            x,
        })
    }

    /// Keeps the state a quasi-static step changes in `snapshot` (its buffers are reused).
    pub fn save(&self, snapshot: &mut RodSnapshot) {
        snapshot.x.clone_from(&self.x);
        snapshot.normal_force_n.clone_from(&self.statics.normal_force_n);
        snapshot.history.clone_from(&self.statics.history);
        snapshot.history_dirs.clone_from(&self.statics.history_dirs);
        snapshot.heights_m.clone_from(&self.statics.heights_m);
        snapshot.history_step_m = self.statics.history_step_m;
        snapshot.contact.clone_from(&self.contact);
        snapshot.asleep = self.asleep;
        snapshot.last_env = self.last_env;
    }

    /// Puts back a state kept by [`Rod::save`] (of this rod), at rest.
    pub fn restore(&mut self, snapshot: &RodSnapshot) {
        if snapshot.x.len() != self.x.len() {
            return;
        }
        self.x.copy_from_slice(&snapshot.x);
        self.statics.normal_force_n.copy_from_slice(&snapshot.normal_force_n);
        self.statics.history.copy_from_slice(&snapshot.history);
        self.statics.history_dirs.copy_from_slice(&snapshot.history_dirs);
        self.statics.heights_m.copy_from_slice(&snapshot.heights_m);
        self.statics.history_step_m = snapshot.history_step_m;
        self.contact.copy_from_slice(&snapshot.contact);
        self.asleep = snapshot.asleep;
        self.last_env = snapshot.last_env;
        self.v.fill(DVec3::ZERO);
        self.factored_for = None;
        self.accel_valid = false;
    }

    /// Vertex positions, m: [0], [1] root particles ([1] = clamp point), last = tip.
    pub fn positions(&self) -> &[DVec3] {
        &self.x
    }

    /// Vertex velocities, m/s (roots: their velocity during the last step).
    pub fn velocities(&self) -> &[DVec3] {
        &self.v
    }

    pub fn material(&self) -> &Material {
        &self.material
    }

    /// Rest length of edge j (joining vertices j and j+1), m.
    pub fn rest_lengths(&self) -> &[f64] {
        &self.rest_len
    }

    /// Lumped mass of each vertex, kg (0 for the kinematic roots).
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }

    /// Sets the velocity of free vertex `i` (ignored for the roots or non-finite values).
    pub fn set_velocity(&mut self, i: usize, v: DVec3) {
        if i >= 2 && i < self.x.len() && finite3(v) {
            self.v[i] = v;
            self.asleep = false;
        }
    }

    /// Where the root particles are at the end of the next step; they move linearly during it
    /// and their velocity follows. Non-finite poses are ignored.
    pub fn set_roots(&mut self, root0: DVec3, root1: DVec3) {
        if !(finite3(root0) && finite3(root1)) {
            return;
        }
        if root0 != self.x[0] || root1 != self.x[1] {
            self.asleep = false;
        }
        self.root_target = [root0, root1];
    }

    /// Out of contact, with kinetic energy and residual force below the sleep thresholds.
    pub fn asleep(&self) -> bool {
        self.asleep
    }

    /// Tridiagonal constraint solves so far (a work counter for benchmarks).
    pub fn constraint_solves(&self) -> u64 {
        self.projector.solves
    }

    /// Steps so far whose Newton projection fell back to follow-the-leader.
    pub fn projection_fallbacks(&self) -> u64 {
        self.projection_fallbacks
    }

    /// Wakes a sleeping rod; its next quasi-static step has no history to go on (first order).
    pub fn wake(&mut self) {
        self.asleep = false;
        self.statics.history_step_m = 0.0;
    }

    /// Kinetic energy of the free vertices, J.
    pub fn kinetic_energy_j(&self) -> f64 {
        0.5 * self
            .x
            .iter()
            .zip(&self.v)
            .enumerate()
            .skip(2)
            .map(|(i, (_, v))| self.mass[i] * v.length_squared())
            .sum::<f64>()
    }

    /// Bending energy sum_i EI / (2 D_i) |kb_i - kb_rest_i|^2, J.
    pub fn bending_energy_j(&self) -> f64 {
        let mut e = 0.0;
        for (t, k) in self.stiffness.iter().enumerate() {
            if let Some(c) = curvature(self.x[t + 1] - self.x[t], self.x[t + 2] - self.x[t + 1]) {
                e += 0.5 * k * (c.kb - self.kb_rest[t]).length_squared();
            }
        }
        e
    }

    /// Kinetic + bending + potential energy of gravity and the (constant) tip force, J, with
    /// potentials measured from the origin of the rod frame.
    pub fn mechanical_energy_j(&self, env: &Environment) -> f64 {
        let mut potential = -env.tip_force_n.dot(self.x[self.x.len() - 1]);
        for i in 2..self.x.len() {
            potential -= self.mass[i] * env.gravity_m_s2.dot(self.x[i]);
        }
        self.kinetic_energy_j() + self.bending_energy_j() + potential
    }

    /// Largest |edge length / rest length - 1| over the free edges.
    pub fn max_edge_strain(&self) -> f64 {
        (1..self.rest_len.len())
            .map(|j| ((self.x[j + 1] - self.x[j]).length() / self.rest_len[j] - 1.0).abs())
            .fold(0.0, f64::max)
    }

    /// Bending Jacobians, residuals and elastic forces at the current positions.
    fn evaluate_bending(&mut self) {
        // The common 6-vertex bristle gets its own unrolled copy (same arithmetic, same bits).
        match self.x.len() {
            6 => self.evaluate_bending_n(6),
            n => self.evaluate_bending_n(n),
        }
    }

    #[inline(always)]
    fn evaluate_bending_n(&mut self, n: usize) {
        self.accel_valid = false;
        self.elastic_force[..n].fill(DVec3::ZERO);
        // Each edge vector and length once (the bending terms on either side and the axial
        // spring all use them).
        let x = &self.x[..n];
        let edges = &mut self.edges[..n - 1];
        let edge_len = &mut self.edge_len[..n - 1];
        for j in 0..n - 1 {
            let e = x[j + 1] - x[j];
            edges[j] = e;
            edge_len[j] = e.length();
        }
        let force = &mut self.elastic_force[..n];
        let terms = &mut self.terms[..n - 2];
        let (kb_rest, stiffness) = (&self.kb_rest[..n - 2], &self.stiffness[..n - 2]);
        for t in 0..n - 2 {
            let term =
                match curvature_of_edges(edges[t], edge_len[t], edges[t + 1], edge_len[t + 1]) {
                    Some(c) => BendTerm { d_e0: c.d_e0, d_e1: c.d_e1, residual: c.kb - kb_rest[t] },
                    None => BendTerm::default(),
                };
            let (g0, g1) = term.transpose_mul(term.residual * stiffness[t]);
            force[t] += g0;
            force[t + 1] -= g0 - g1;
            force[t + 2] -= g1;
            terms[t] = term;
        }
        // Axial springs of the true stiffness EA/l: they keep the implicit velocity nearly
        // inextensible (so the explicit position update stays close to the constraints); the
        // projection then makes the lengths exact, so their force is tiny.
        let edge_dir = &mut self.edge_dir[..n - 1];
        let (axial, rest_len) = (&self.axial_stiffness[..n - 1], &self.rest_len[..n - 1]);
        for j in 1..n - 1 {
            let (e, len) = (edges[j], edge_len[j]);
            let dir = if len > 0.0 { e / len } else { DVec3::ZERO };
            edge_dir[j] = dir;
            let f = dir * (axial[j] * (len - rest_len[j]));
            force[j] += f;
            force[j + 1] -= f;
        }
    }

    /// Assembles and factors M (1 + hh c) + hh h H over the free vertices (H: Gauss-Newton
    /// bending Hessian sum k J^T J plus the axial springs).
    fn factor_system(&mut self, hh: f64, h: f64, damping: f64) {
        match self.x.len() {
            6 => self.factor_system_n(6, hh, h, damping),
            n => self.factor_system_n(n, hh, h, damping),
        }
    }

    #[inline(always)]
    fn factor_system_n(&mut self, n: usize, hh: f64, h: f64, damping: f64) {
        self.system.clear();
        let mass_scale = 1.0 + hh * damping;
        for a in 2..n {
            self.system.diag[a - 2] = DMat3::from_diagonal(DVec3::splat(self.mass[a] * mass_scale));
        }
        let free = n - 2;
        let diag = &mut self.system.diag[..free];
        let sub1 = &mut self.system.sub1[..free];
        let sub2 = &mut self.system.sub2[..free];
        let stiffness = &self.stiffness[..free];
        for (t, term) in self.terms[..free].iter().enumerate() {
            // k J^T J from three products of the edge Jacobians A0 = d_e0, A1 = d_e1, with
            // J = (-A0, A0 - A1, A1) over vertices t, t+1, t+2 (free blocks t-2, t-1, t).
            let k = stiffness[t] * hh * h;
            let a0 = term.d_e0;
            let a1 = term.d_e1;
            let p = gram_symmetric(&a0, k);
            let q = gram(&a1, &a0, k); // A1^T A0
            let r = gram_symmetric(&a1, k);
            if t >= 2 {
                diag[t - 2] += p;
                sub1[t - 1] += q - p;
                sub2[t] += -q;
            }
            if t >= 1 {
                diag[t - 1] += p - q - q.transpose() + r;
                sub1[t] += q - r;
            }
            diag[t] += r;
        }
        for j in 1..self.edge_dir.len() {
            // Capped so that hh h k / m stays below 1e8: enough to suppress stretching, and
            // keeps the factorisation well away from round-off trouble.
            let k = self.axial_stiffness[j].min(1e8 * self.mass[j + 1] / (hh * h));
            self.axial_k[j] = k;
            let d = self.edge_dir[j];
            let block = DMat3::from_cols(d * d.x, d * d.y, d * d.z) * (k * hh * h);
            self.system.diag[j - 1] += block;
            if j >= 2 {
                self.system.diag[j - 2] += block;
                self.system.sub1[j - 1] -= block;
            }
        }
        let mass = &self.mass;
        self.system.factor(|i| mass[i + 2] * mass_scale);
        self.factored_for = Some((hh, h, damping));
    }

    /// Half kick of length `hh` with the force taken at the end of the step, x + h v_new (the
    /// paper's f^{n+1}), linearised: solves
    /// (M(1 + hh c) + hh h H) dv = hh (f - h H v - c M (v - v_clamp)) and adds dv.
    /// Looking ahead a full step makes stiff modes decay instead of flipping sign every step
    /// (the h/2 look-ahead would be the implicit midpoint rule, which does not damp them).
    fn implicit_half_step(&mut self, env: &Environment, hh: f64, h: f64) {
        let c = env.damping_per_s;
        if self.factored_for != Some((hh, h, c)) {
            self.evaluate_bending();
            self.factor_system(hh, h, c);
        }
        match self.x.len() {
            6 => self.kick_n(6, env, hh, h),
            n => self.kick_n(n, env, hh, h),
        }
    }

    /// The kick of `implicit_half_step` with the system factored, for `n` vertices.
    #[inline(always)]
    fn kick_n(&mut self, n: usize, env: &Environment, hh: f64, h: f64) {
        let c = env.damping_per_s;
        // scratch = H v over all vertices (roots move with their prescribed velocity).
        let v = &self.v[..n];
        let hv = &mut self.scratch[..n];
        hv.fill(DVec3::ZERO);
        let (terms, stiffness) = (&self.terms[..n - 2], &self.stiffness[..n - 2]);
        for t in 0..n - 2 {
            let term = &terms[t];
            let w = term.d_e0 * (v[t + 1] - v[t]) + term.d_e1 * (v[t + 2] - v[t + 1]);
            let (g0, g1) = term.transpose_mul(w * stiffness[t]);
            hv[t] -= g0;
            hv[t + 1] += g0 - g1;
            hv[t + 2] += g1;
        }
        let (edge_dir, axial_k) = (&self.edge_dir[..n - 1], &self.axial_k[..n - 1]);
        for j in 1..n - 1 {
            let d = edge_dir[j];
            let w = d * (axial_k[j] * d.dot(v[j + 1] - v[j]));
            hv[j + 1] += w;
            hv[j] -= w;
        }
        // Accelerations the constraints let through (the rest the edges carry as tension):
        // without this the explicit update would be thrown far off the constraints by loads
        // along the rod, and a rod at equilibrium would keep a velocity of order h f / m.
        // They depend on positions and loads only: the second kick's are reused by the next
        // step's first kick.
        let loads = (env.gravity_m_s2, env.tip_force_n);
        if !(self.accel_valid && self.accel_loads == loads) {
            self.accel[0] = DVec3::ZERO;
            self.accel[1] = DVec3::ZERO;
            for a in 2..n {
                let mut f = self.elastic_force[a] + env.gravity_m_s2 * self.mass[a];
                if a == n - 1 {
                    f += env.tip_force_n;
                }
                self.accel[a] = f * self.inv_mass[a];
            }
            let chain = Chain { rest_len: &self.rest_len, inv_mass: &self.inv_mass };
            self.accel_scratch.copy_from_slice(&self.accel);
            if self.projector.project_accelerations(&chain, &self.x, &mut self.accel_scratch) {
                std::mem::swap(&mut self.accel, &mut self.accel_scratch);
            }
            self.accel_valid = true;
            self.accel_loads = loads;
        }
        let v_clamp = self.v[1];
        let (accel, mass, v, hv) =
            (&self.accel[..n], &self.mass[..n], &self.v[..n], &self.scratch[..n]);
        for (a, r) in (2..n).zip(&mut self.rhs) {
            let m = mass[a];
            let f = accel[a] * m - (v[a] - v_clamp) * (c * m);
            *r = (f - hv[a] * h) * hh;
        }
        self.system.solve(&mut self.rhs);
        // Trust region: one kick may not move a vertex by more than the shortest edge over the
        // step. Only unresolvable steps hit it (kinks the linearisation cannot follow, where the
        // Newton-like kick would otherwise overshoot and feed on itself).
        let largest =
            self.rhs[..n - 2].iter().map(|dv| dv.length_squared()).fold(0.0, f64::max).sqrt();
        let reach = self.min_rest_len / h;
        let scale = self.kick_scale * if largest > reach { reach / largest } else { 1.0 };
        for (v, dv) in self.v[2..n].iter_mut().zip(&self.rhs[..n - 2]) {
            let dv = *dv * scale;
            if dv.is_finite() {
                *v += dv;
            }
        }
    }

    /// One time step of `h_s` seconds (no-op for a non-positive or non-finite `h_s`).
    pub fn step(&mut self, env: &Environment, h_s: f64) -> StepReport {
        if !(h_s.is_finite() && h_s > 0.0) {
            return StepReport::default();
        }
        let env = sanitize(env);
        if self.asleep {
            let roots_still = self.root_target == [self.x[0], self.x[1]];
            if roots_still && self.last_env == Some(env) {
                return StepReport { skipped_asleep: true, vertices_in_contact: 0 };
            }
            self.asleep = false;
        }
        self.last_env = Some(env);
        let h = h_s;
        self.x_start.copy_from_slice(&self.x);
        for r in 0..2 {
            self.v[r] = (self.root_target[r] - self.x[r]) / h;
        }

        // With the roots and the canvas still nothing can add energy, so a step that would
        // (a kick overshooting in a strongly nonlinear, badly resolved step) is redone with a
        // shorter kick; kinetic energy is trimmed when that suffices; as a last resort the rod
        // stays where it was, at rest.
        // The start must satisfy the constraints: lifting a rod out of the canvas or
        // restoring a stretched edge rightly costs energy.
        let closed = self.v[0] == DVec3::ZERO
            && self.v[1] == DVec3::ZERO
            && env.canvas.is_none_or(|c| c.velocity_m_s == DVec3::ZERO)
            && env.plasticity.is_none()
            && self.feasible(&env);
        if !closed {
            self.advance(&env, h);
        } else {
            self.v_start.copy_from_slice(&self.v);
            let kinetic_start = self.kinetic_energy_j();
            let bending_start = self.bending_energy_j();
            let potential_start = self.potential_energy_j(&env);
            let start = kinetic_start + bending_start + potential_start;
            let mass: f64 = self.mass.iter().sum();
            let length: f64 = self.rest_len[1..].iter().sum();
            let tolerance = 1e-9
                * (kinetic_start
                    + bending_start
                    + (mass * env.gravity_m_s2.length() + env.tip_force_n.length()) * length)
                + 1e-300;
            for attempt in 0..4 {
                self.kick_scale = 0.25f64.powi(attempt);
                self.advance(&env, h);
                let kinetic = self.kinetic_energy_j();
                let positional = self.stored_energy(&env);
                if kinetic + positional <= start + tolerance {
                    break;
                }
                if positional <= start + tolerance && kinetic > 0.0 {
                    let scale = ((start - positional).max(0.0) / kinetic).sqrt();
                    for v in &mut self.v[2..] {
                        *v *= scale;
                    }
                    break;
                }
                self.x.copy_from_slice(&self.x_start);
                self.v.copy_from_slice(&self.v_start);
                self.factored_for = None;
                if attempt == 3 {
                    for v in &mut self.v[2..] {
                        *v = DVec3::ZERO;
                    }
                }
            }
            self.kick_scale = 1.0;
        }
        if let Some(p) = env.plasticity {
            self.yield_rest_shape(&p, h);
        }
        self.guard_finite();

        let in_contact = self.contact[2..].iter().filter(|&&c| c).count() as u32;
        if in_contact == 0 {
            self.asleep = self.settled(&env);
            if self.asleep {
                for v in &mut self.v[2..] {
                    *v = DVec3::ZERO;
                }
            }
        }
        StepReport { skipped_asleep: false, vertices_in_contact: in_contact }
    }

    /// Quasi-static step (SPEC.md 6): moves the rod to its equilibrium with the roots at
    /// their targets (`set_roots`), under the loads of `env` (gravity, tip force) and the canvas
    /// of `env` (where it is at the end of the step), the canvas having moved by `motion` in
    /// the rod's frame during the step. One incremental minimization of bending, gravity and
    /// tip-force energy, a barrier that keeps the free vertices above the canvas, and
    /// friction as a dissipation potential on each contact's slip relative to the canvas
    /// point under it (`physics::contact`). The rod starts and ends at rest: the result
    /// depends on the path of the roots and the canvas, not on how fast they moved.
    /// Damping and plasticity of `env` play no part.
    pub fn settle(
        &mut self,
        env: &Environment,
        motion: &CanvasMotion,
        settings: &Statics,
    ) -> SettleReport {
        self.settle_with(env, motion, settings, false)
    }

    /// [`Rod::settle`] through a snap: where the step's start has no equilibrium nearby (the
    /// stroke driver finds a step whose change stays far from the smooth prediction however
    /// finely it is split), the rod first follows the gradient flow of the step's objective
    /// in small implicit steps until it has fallen into a basin, and then settles there. The
    /// basin reached is then a continuous function of the state before the snap (a single
    /// Newton minimization from there lands wherever its first long steps carry it).
    pub fn settle_through_snap(
        &mut self,
        env: &Environment,
        motion: &CanvasMotion,
        settings: &Statics,
    ) -> SettleReport {
        self.settle_with(env, motion, settings, true)
    }

    fn settle_with(
        &mut self,
        env: &Environment,
        motion: &CanvasMotion,
        settings: &Statics,
        flow: bool,
    ) -> SettleReport {
        let env = sanitize(env);
        let motion = if motion.is_finite() { *motion } else { CanvasMotion::NONE };
        let law = env.canvas.map(|c| ContactLaw {
            point_m: c.point_m,
            normal: c.normal,
            friction: c.friction,
            gap_m: 0.0,
            stiffness_n_m: 0.0,
            smoothing_m: 0.0,
        });
        let roots_moved = self.root_target != [self.x[0], self.x[1]];
        if self.asleep && !roots_moved {
            // At equilibrium out of contact: unchanged loads, and a canvas still beyond every
            // vertex's reach, leave it there.
            let same_loads = self.last_env.is_some_and(|e| {
                e.gravity_m_s2 == env.gravity_m_s2 && e.tip_force_n == env.tip_force_n
            });
            let clear = law.is_none_or(|l| {
                let reach = settings.barrier_gap * self.material.radius_m;
                self.x[2..].iter().all(|p| l.height_m(*p) > reach)
            });
            if same_loads && clear {
                self.statics.history_step_m = 0.0;
                return SettleReport {
                    skipped_asleep: true,
                    converged: true,
                    ..Default::default()
                };
            }
        }
        self.last_env = Some(env);
        self.x_start.copy_from_slice(&self.x);
        self.x[0] = self.root_target[0];
        self.x[1] = self.root_target[1];
        // The chain moves with its clamp.
        let shift = self.x[1] - self.x_start[1];
        for p in &mut self.x[2..] {
            *p += shift;
        }
        let shape = RodShape {
            rest_len: &self.rest_len,
            mass: &self.mass,
            stiffness: &self.stiffness,
            kb_rest: &self.kb_rest,
            radius_m: self.material.radius_m,
            force_scale_n: self.force_scale_n + env.tip_force_n.length(),
        };
        let loads =
            Loads { gravity_m_s2: env.gravity_m_s2, tip_force_n: env.tip_force_n, canvas: law };
        let (solve, in_contact) = settle_rod(
            &shape,
            &loads,
            &self.x_start,
            &motion,
            settings,
            flow,
            &mut self.x,
            &mut self.statics,
        );
        for v in &mut self.v {
            *v = DVec3::ZERO;
        }
        for (i, c) in self.contact.iter_mut().enumerate() {
            *c = i >= 2 && self.statics.normal_force_n[i] > 0.0;
        }
        self.factored_for = None;
        self.accel_valid = false;
        self.guard_finite();
        self.asleep = solve.converged && in_contact == 0;
        SettleReport {
            newton_iterations: solve.newton_iterations,
            lag_iterations: solve.lag_iterations,
            converged: solve.converged,
            vertices_in_contact: in_contact,
            skipped_asleep: false,
        }
    }

    /// Steps a) to h) and the end-of-step velocity filters (see `step`).
    fn advance(&mut self, env: &Environment, h: f64) {
        // The common 6-vertex bristle gets its own unrolled copy (same arithmetic, same bits).
        match self.x.len() {
            6 => self.advance_n(6, env, h),
            n => self.advance_n(n, env, h),
        }
    }

    #[inline(always)]
    fn advance_n(&mut self, n: usize, env: &Environment, h: f64) {
        let env = *env;
        let hh = 0.5 * h;
        // a) implicit half step.
        self.implicit_half_step(&env, hh, h);

        // b-d) collision impulses with continuous detection.
        let plane = env.canvas.map(|c| Plane { point: c.point_m, normal: c.normal });
        let mut any_contact = false;
        for i in 2..n {
            let v = self.v[i];
            self.contact[i] = false;
            self.free_flight[i] = 0.0;
            if let (Some(c), Some(p)) = (env.canvas, plane) {
                let d = p.distance(self.x[i]);
                let vn = c.normal.dot(v - c.velocity_m_s);
                if vn < 0.0 && d + h * vn < 0.0 {
                    // In contact from the crossing time on: free flight until then, then the
                    // post-collision velocity.
                    self.free_flight[i] = if d > 0.0 { (d / -vn).min(h) } else { 0.0 };
                    self.scratch[i] = v;
                    self.v[i] = collide(v, c.velocity_m_s, c.normal, c.friction);
                    self.contact[i] = true;
                    any_contact = true;
                }
            }
        }
        // The impulses act on the chain, not on single vertices: pass them on through the
        // edges (velocity projection, contacts sliding in the plane), so that the position
        // update below barely stretches an edge and the projection has little left to do.
        if any_contact {
            let normal = env.canvas.map_or(DVec3::ZERO, |c| c.normal);
            let chain = Chain { rest_len: &self.rest_len, inv_mass: &self.inv_mass };
            self.projector.project_velocities(&chain, &self.x, &mut self.v, &self.contact, normal);
        }
        // e) explicit position update.
        for i in 2..n {
            let t = self.free_flight[i];
            if t > 0.0 {
                self.x[i] += self.scratch[i] * t + self.v[i] * (h - t);
            } else {
                self.x[i] += self.v[i] * h;
            }
        }
        self.x[0] = self.root_target[0];
        self.x[1] = self.root_target[1];
        self.factored_for = None;

        // f) projection for inextensibility and non-penetration.
        self.x_drift[..n].copy_from_slice(&self.x[..n]);
        let chain = Chain { rest_len: &self.rest_len, inv_mass: &self.inv_mass };
        if !self.projector.project_positions(&chain, &mut self.x, &mut self.contact, plane) {
            self.x.copy_from_slice(&self.x_drift);
            self.projection_fallbacks += 1;
            follow_the_leader(&chain, &mut self.x, &mut self.contact, plane);
        }

        // g) velocity correction. Contacts are plastic: lifting a vertex back onto the canvas
        // must not make it bounce off, so no outward normal velocity is kept from it.
        for i in 2..n {
            self.v[i] += (self.x[i] - self.x_drift[i]) / h;
            if let (true, Some(c)) = (self.contact[i], env.canvas) {
                let vn = c.normal.dot(self.v[i] - c.velocity_m_s);
                if vn > 0.0 {
                    self.v[i] -= c.normal * vn;
                }
            }
        }

        // h) second implicit half step, at the new positions.
        self.implicit_half_step(&env, hh, h);

        // End of step: the velocity must not push into the canvas nor stretch an edge (the
        // removed normal velocity pays for friction as in b-d).
        if let Some(c) = env.canvas {
            for i in 2..n {
                if self.contact[i] && c.normal.dot(self.v[i] - c.velocity_m_s) < 0.0 {
                    self.v[i] = collide(self.v[i], c.velocity_m_s, c.normal, c.friction);
                }
            }
        }
        let normal = env.canvas.map_or(DVec3::ZERO, |c| c.normal);
        let chain = Chain { rest_len: &self.rest_len, inv_mass: &self.inv_mass };
        // On failure the velocities are left as they are (the guard below catches non-finite).
        self.projector.project_velocities(&chain, &self.x, &mut self.v, &self.contact, normal);
    }

    /// Whether the current positions satisfy the constraints (edge strain, canvas).
    fn feasible(&self, env: &Environment) -> bool {
        if self.max_edge_strain() > 1e-6 {
            return false;
        }
        env.canvas.is_none_or(|c| self.x[2..].iter().all(|x| c.normal.dot(*x - c.point_m) > -1e-9))
    }

    /// Potential energy of gravity and the tip force, J (origin of the rod frame as reference).
    fn potential_energy_j(&self, env: &Environment) -> f64 {
        let mut e = -env.tip_force_n.dot(self.x[self.x.len() - 1]);
        for i in 2..self.x.len() {
            e -= self.mass[i] * env.gravity_m_s2.dot(self.x[i]);
        }
        e
    }

    /// Bending energy (from the last evaluated terms) plus the potential of gravity and the tip
    /// force at the current positions, J.
    fn stored_energy(&self, env: &Environment) -> f64 {
        let mut e = -env.tip_force_n.dot(self.x[self.x.len() - 1]);
        for (t, term) in self.terms.iter().enumerate() {
            e += 0.5 * self.stiffness[t] * term.residual.length_squared();
        }
        for i in 2..self.x.len() {
            e -= self.mass[i] * env.gravity_m_s2.dot(self.x[i]);
        }
        e
    }

    /// Paper eq. 4: where the bending energy density reaches the threshold, move the rest
    /// curvature toward the current one.
    fn yield_rest_shape(&mut self, p: &super::Plasticity, h: f64) {
        let alpha = 1.0 - (-p.rate * h).exp();
        let area = self.material.area_m2();
        let mut changed = false;
        for t in 0..self.terms.len() {
            let r = self.terms[t].residual;
            let density = 0.5 * self.stiffness[t] * r.length_squared() / (area * self.voronoi[t]);
            if density >= p.yield_energy_density {
                self.kb_rest[t] += r * alpha;
                changed = true;
            }
        }
        if changed {
            self.evaluate_bending();
            self.factored_for = None;
        }
    }

    /// Last line of defence for the "never NaN" promise: a step that produced a non-finite
    /// value is undone (free vertices back where they were, at rest, re-projected).
    fn guard_finite(&mut self) {
        // One sum instead of a test per component: it is finite exactly when every component
        // is (or, harmlessly, when finite values so large that they overflow it appear).
        let sum: f64 = self.x.iter().chain(&self.v).map(|p| p.x + p.y + p.z).sum();
        if sum.is_finite() {
            return;
        }
        let roots = [self.x[0], self.x[1]];
        self.x.copy_from_slice(&self.x_start);
        self.x[0] = roots[0];
        self.x[1] = roots[1];
        for v in &mut self.v[2..] {
            *v = DVec3::ZERO;
        }
        let plane = self
            .last_env
            .and_then(|e| e.canvas)
            .map(|c| Plane { point: c.point_m, normal: c.normal });
        let chain = Chain { rest_len: &self.rest_len, inv_mass: &self.inv_mass };
        follow_the_leader(&chain, &mut self.x, &mut self.contact, plane);
        self.factored_for = None;
    }

    /// Sleep test: roots still, free vertices slow, residual acceleration small.
    fn settled(&mut self, env: &Environment) -> bool {
        if self.v[0] != DVec3::ZERO || self.v[1] != DVec3::ZERO {
            return false;
        }
        let n = self.x.len();
        if self.v[2..].iter().any(|v| v.length_squared() >= SLEEP_SPEED_M_S * SLEEP_SPEED_M_S) {
            return false;
        }
        // Forces at the end positions were evaluated by the second half step.
        if self.factored_for.is_none() {
            self.evaluate_bending();
        }
        self.scratch[0] = DVec3::ZERO;
        self.scratch[1] = DVec3::ZERO;
        for a in 2..n {
            let mut f = self.elastic_force[a] + env.gravity_m_s2 * self.mass[a];
            if a == n - 1 {
                f += env.tip_force_n;
            }
            self.scratch[a] = f * self.inv_mass[a];
        }
        let chain = Chain { rest_len: &self.rest_len, inv_mass: &self.inv_mass };
        if !self.projector.project_velocities(
            &chain,
            &self.x,
            &mut self.scratch,
            &self.contact,
            DVec3::ZERO,
        ) {
            return false;
        }
        self.scratch[2..]
            .iter()
            .all(|a| a.length_squared() < SLEEP_ACCELERATION_M_S2 * SLEEP_ACCELERATION_M_S2)
    }
}
