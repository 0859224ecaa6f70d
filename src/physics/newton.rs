//! The incremental minimization of one quasi-static step (SPEC.md 6): Newton's method with a
//! backtracking line search on a smooth objective, inside a fixed-point loop on the lagged
//! normal forces of friction. Models implement [`Incremental`] and give their Hessian as a
//! [`NewtonSystem`] (dense, or structured where the model has structure); the rod (`statics`)
//! is the one the renderer uses.

use super::dense::solve_general;

/// Series of diagonal shifts tried, as fractions of the largest diagonal entry: the first
/// (none) and then a factor of 100 more each time, until the matrix factors.
const SHIFT_START: f64 = 1e-12;
const SHIFT_GROWTH: f64 = 100.0;
const SHIFT_TRIES: usize = 12;
/// Geometric bisections narrowing a shift that factors toward the smallest that does.
const SHIFT_BISECTIONS: usize = 3;

/// A symmetric Newton matrix the minimization factors once per iteration and solves against
/// several right-hand sides (the step, then one per contact for the lagged forces' update).
pub trait NewtonSystem {
    /// Largest absolute diagonal entry (the scale of the shifts).
    fn largest_diagonal(&self) -> f64;
    /// Factors the matrix plus `shift` times the identity; false if that is not (numerically)
    /// positive definite. The factor replaces any earlier one.
    fn factor(&mut self, shift: f64) -> bool;
    /// Solves (matrix + shift I) x = b in place; valid only after `factor` returned true.
    fn solve(&self, b: &mut [f64]);

    /// Factors the matrix with the smallest shift of the series 0, 1e-12, 1e-10, ... times the
    /// largest diagonal entry that makes it positive definite (a Levenberg-Marquardt damping
    /// that vanishes near a stable equilibrium, where the Hessian is positive definite).
    /// Returns the shift used, or `None` if no shift helps (non-finite entries).
    fn factor_shifted(&mut self) -> Option<f64> {
        // A matrix that factors unshifted has a positive finite diagonal: the scale is needed
        // only when it does not.
        if self.factor(0.0) {
            return Some(0.0);
        }
        let scale = self.largest_diagonal();
        if !(scale.is_finite() && scale > 0.0) {
            return None;
        }
        let mut shift = SHIFT_START * scale;
        for _ in 1..SHIFT_TRIES {
            if self.factor(shift) {
                // The first shift is negligible: nothing to narrow.
                if shift <= SHIFT_START * scale {
                    return Some(shift);
                }
                return Some(self.narrow_shift(shift / SHIFT_GROWTH, shift));
            }
            shift *= SHIFT_GROWTH;
        }
        None
    }

    /// Between a shift that fails (`low`) and one that factors (`high`, the current factor),
    /// the smallest that factors to within a factor of [`SHIFT_GROWTH`]^(1/2^n) for
    /// [`SHIFT_BISECTIONS`] geometric bisections; leaves it factored and returns it. Near a
    /// saddle the shifted step's component along the negative-curvature direction is the
    /// gradient's over (shift - |lambda_min|): with a shift 100 times too large the iterate
    /// crawls off the saddle by about 1 % per iteration, with one within a factor 1.8 it
    /// leaves it in a few (the trust region bounds the step).
    fn narrow_shift(&mut self, mut low: f64, mut high: f64) -> f64 {
        let mut factored_high = true;
        for _ in 0..SHIFT_BISECTIONS {
            let mid = (low * high).sqrt();
            if self.factor(mid) {
                high = mid;
                factored_high = true;
            } else {
                low = mid;
                factored_high = false;
            }
        }
        if !factored_high {
            // The factor of `high` was replaced by the failed attempt.
            let _ = self.factor(high);
        }
        high
    }
}

/// What the minimization needs of a model: an objective over a few unknowns (a step from the
/// current iterate), with its gradient and Hessian, and the normal forces friction lags.
pub trait Incremental {
    /// The Hessian's representation.
    type Hessian: NewtonSystem + Default;
    /// Number of unknowns.
    fn unknowns(&self) -> usize;
    /// Objective at the current iterate, J.
    fn value_j(&self) -> f64;
    /// Gradient and Hessian of the objective at the current iterate.
    fn assemble(&mut self, gradient: &mut [f64], hessian: &mut Self::Hessian);
    /// Largest displacement of any point of the model that `step` causes to first order, m.
    fn displacement_m(&self, step: &[f64]) -> f64;
    /// Objective at the iterate moved by `step` (remembered as the trial), or `None` where
    /// that is infeasible (a point at or through the canvas).
    fn try_step(&mut self, step: &[f64]) -> Option<f64>;
    /// Makes the last trial the iterate.
    fn accept(&mut self);
    /// Number of lagged normal forces (one per point that may touch).
    fn contact_points(&self) -> usize;
    /// The lagged normal forces, and the normal forces at the iterate, N.
    fn normal_forces(&self, lagged: &mut [f64], at_iterate: &mut [f64]);
    /// Makes `lagged` the lagged normal forces (the objective changes with them).
    fn set_lagged_forces(&mut self, lagged: &[f64]);
    /// At the iterate, for contact point `c`: how the objective's gradient changes with the
    /// point's lagged normal force (`d_gradient`), and how its normal force at the iterate
    /// changes with the unknowns (`d_force`).
    fn force_sensitivities(&self, c: usize, d_gradient: &mut [f64], d_force: &mut [f64]);
    /// The size of force below which a change of normal force is negligible, N.
    fn force_scale_n(&self) -> f64;
}

/// Tolerances of the minimization.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Newton stops once its step moves no point further than this, m.
    pub tolerance_m: f64,
    /// Newton iterations per minimization, at most.
    pub max_iterations: u32,
    /// Largest displacement of a point per Newton iteration, m (a trust region for the
    /// far-from-equilibrium start of a large step).
    pub max_displacement_m: f64,
    /// The lagging stops once no normal force changed by more than this fraction of the
    /// force scale.
    pub lag_tolerance: f64,
    /// Minimizations (with updated normal forces) per step, at most.
    pub max_lag_iterations: u32,
}

/// What one lagged minimization did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Solve {
    pub newton_iterations: u32,
    pub lag_iterations: u32,
    /// Both the last minimization and the lagging converged.
    pub converged: bool,
}

/// Scratch of the minimization (sized once per model).
#[derive(Debug, Clone, Default)]
pub struct NewtonScratch<H> {
    gradient: Vec<f64>,
    /// The Hessian, and after each iteration its (shifted) factor.
    hessian: H,
    step: Vec<f64>,
    trial: Vec<f64>,
    /// Lagged normal forces and the forces at the minimizer they led to; the contact points
    /// in play and the Newton update of the lagged forces (sensitivities, Jacobian, step).
    lagged: Vec<f64>,
    result: Vec<f64>,
    active: Vec<usize>,
    d_gradient: Vec<f64>,
    d_force: Vec<f64>,
    jacobian: Vec<f64>,
    column: Vec<f64>,
    delta: Vec<f64>,
    /// Per contact, the largest lagged force seen that was too small (its minimizer pressed
    /// harder) and the smallest that was too large, with those residuals: a bracket of the
    /// fixed point.
    too_small: Vec<(f64, f64)>,
    too_large: Vec<(f64, f64)>,
    /// Which end of the bracket moved last (+1 too small, -1 too large, 0 none).
    moved_end: Vec<i8>,
}

impl<H> NewtonScratch<H> {
    /// Scratch for a model of `unknowns` unknowns and `contact_points` lagged forces, with
    /// `hessian` sized for it.
    pub fn new(unknowns: usize, contact_points: usize, hessian: H) -> Self {
        let n = unknowns;
        let c = contact_points;
        NewtonScratch {
            gradient: vec![0.0; n],
            hessian,
            step: vec![0.0; n],
            trial: vec![0.0; n],
            lagged: vec![0.0; c],
            result: vec![0.0; c],
            active: Vec::with_capacity(c),
            d_gradient: vec![0.0; c * n],
            d_force: vec![0.0; c * n],
            jacobian: vec![0.0; c * c],
            column: vec![0.0; n],
            delta: vec![0.0; c],
            too_small: vec![(f64::NEG_INFINITY, 0.0); c],
            too_large: vec![(f64::INFINITY, 0.0); c],
            moved_end: vec![0; c],
        }
    }
}

/// Armijo's sufficient-decrease constant.
const ARMIJO: f64 = 1e-4;
/// Backtracking halvings per line search, at most.
const LINE_SEARCH_HALVINGS: u32 = 40;

/// Minimizes the model's objective from its current iterate. Returns the iterations and
/// whether the last Newton step was below the tolerance.
pub fn minimize<P: Incremental>(
    model: &mut P,
    settings: &NewtonSettings,
    scratch: &mut NewtonScratch<P::Hessian>,
) -> (u32, bool) {
    let n = model.unknowns();
    if n == 0 {
        return (0, true);
    }
    let s = scratch;
    let mut value = model.value_j();
    for iteration in 1..=settings.max_iterations {
        model.assemble(&mut s.gradient[..n], &mut s.hessian);
        for (p, g) in s.step[..n].iter_mut().zip(&s.gradient[..n]) {
            *p = -g;
        }
        if s.hessian.factor_shifted().is_none() {
            return (iteration, false);
        }
        s.hessian.solve(&mut s.step[..n]);
        if !s.step[..n].iter().all(|v| v.is_finite()) {
            return (iteration, false);
        }
        let moved = model.displacement_m(&s.step[..n]);
        if !moved.is_finite() {
            return (iteration, false);
        }
        // Decreases below round-off of the objective cannot be resolved by a line search.
        let noise = 1e-13 * value.abs() + f64::MIN_POSITIVE;
        if moved <= settings.tolerance_m {
            if let Some(v) = model.try_step(&s.step[..n]) {
                if v <= value + noise {
                    model.accept();
                }
            }
            return (iteration, true);
        }
        let slope: f64 = s.gradient[..n].iter().zip(&s.step[..n]).map(|(g, p)| g * p).sum();
        let mut alpha = if moved > settings.max_displacement_m {
            settings.max_displacement_m / moved
        } else {
            1.0
        };
        let mut accepted = false;
        for _ in 0..LINE_SEARCH_HALVINGS {
            for (t, p) in s.trial[..n].iter_mut().zip(&s.step[..n]) {
                *t = p * alpha;
            }
            if let Some(v) = model.try_step(&s.trial[..n]) {
                let unresolvable = -slope * alpha <= noise && v <= value + noise;
                if v <= value + ARMIJO * alpha * slope || unresolvable {
                    model.accept();
                    value = v;
                    accepted = true;
                    break;
                }
            }
            alpha *= 0.5;
        }
        if !accepted {
            return (iteration, false);
        }
    }
    (settings.max_iterations, false)
}

/// Largest factor by which a lagged normal force may grow in one round (see [`solve_lagged`]).
const LAG_GROWTH: f64 = 4.0;

/// One quasi-static step: minimizations with the normal forces of friction lagged, repeated
/// with updated forces until the forces a minimization ends with are the ones it was given
/// (a fixed point `Lambda(lambda) = lambda`).
///
/// Friction feeds back into the normal force, strongly where a bristle meets the canvas
/// inside its friction cone: pushed along, it jams, and while it slides the normal force it
/// ends with is the one it was given plus a constant (slope 1), so plain repetition creeps
/// toward the fixed point by a constant per round and mixing schemes overshoot. The update is
/// Newton's method on `Lambda(lambda) - lambda`, with the Jacobian `dLambda/dlambda = -C H^-1
/// B` from the factorised Hessian H of the last minimization (B: how the gradient depends on
/// each lagged force, C: how each normal force depends on the unknowns), one back-substitution
/// per contact. Where the forces grow at least as fast as they are lagged (the jammed slide:
/// the Newton step then points against the residual, or far beyond), a force grows by
/// [`LAG_GROWTH`] per round until the contact sticks.
pub fn solve_lagged<P: Incremental>(
    model: &mut P,
    settings: &NewtonSettings,
    scratch: &mut NewtonScratch<P::Hessian>,
) -> Solve {
    let mut report = Solve::default();
    let c = model.contact_points();
    let n = model.unknowns();
    let scale = model.force_scale_n();
    let tolerance = settings.lag_tolerance * scale;
    let rounds = settings.max_lag_iterations.max(1);
    scratch.too_small[..c].fill((f64::NEG_INFINITY, 0.0));
    scratch.too_large[..c].fill((f64::INFINITY, 0.0));
    scratch.moved_end[..c].fill(0);
    for round in 0..rounds {
        let (iterations, converged) = minimize(model, settings, scratch);
        report.newton_iterations += iterations;
        report.lag_iterations += 1;
        let s = &mut *scratch;
        model.normal_forces(&mut s.lagged[..c], &mut s.result[..c]);
        // Bracket the fixed point per contact. Where the forces a minimization ends with fall
        // as the lagged ones rise past a jam (friction lifts the tip it presses), the updates
        // below can cycle between a small force and a large one; the bracket then closes on
        // the fixed point by false position, and a bracket narrower than the tolerance is a
        // fixed point as far as the tolerance can tell (where the forces jump across it).
        // Settled: every force is within the tolerance of the one it led to, or bracketed
        // that closely.
        let mut settled = true;
        for k in 0..c {
            let (lagged, residual) = (s.lagged[k], s.result[k] - s.lagged[k]);
            // Only a converged minimization tells which side of the fixed point it was on.
            // Illinois: an end that stays while the other moves twice has its residual
            // halved, so false position does not creep toward a jump in the forces.
            if converged && residual > tolerance && lagged > s.too_small[k].0 {
                s.too_small[k] = (lagged, residual);
                if s.moved_end[k] == 1 {
                    s.too_large[k].1 *= 0.5;
                }
                s.moved_end[k] = 1;
            } else if converged && residual < -tolerance && lagged < s.too_large[k].0 {
                s.too_large[k] = (lagged, residual);
                if s.moved_end[k] == -1 {
                    s.too_small[k].1 *= 0.5;
                }
                s.moved_end[k] = -1;
            }
            let width = s.too_large[k].0 - s.too_small[k].0.max(0.0);
            let within = residual.abs() <= tolerance || (width >= 0.0 && width <= tolerance);
            settled &= within;
        }
        report.converged = converged && settled;
        if report.converged || round + 1 == rounds {
            break;
        }
        s.active.clear();
        s.active.extend((0..c).filter(|&k| s.lagged[k] > 0.0 || s.result[k] > 0.0));
        let m = s.active.len();
        let sensitivities = converged && n > 0;
        if sensitivities {
            // The gradient the changed forces add, summed below.
            s.step[..n].fill(0.0);
        }
        let mut newton = sensitivities;
        if newton {
            for (a, &k) in s.active.iter().enumerate() {
                let (g, f) =
                    (&mut s.d_gradient[a * n..(a + 1) * n], &mut s.d_force[a * n..(a + 1) * n]);
                model.force_sensitivities(k, g, f);
            }
            // Jacobian of the residual r = Lambda(lambda) - lambda: M - I, M = -C H^-1 B.
            for b in 0..m {
                s.column[..n].copy_from_slice(&s.d_gradient[b * n..(b + 1) * n]);
                s.hessian.solve(&mut s.column[..n]);
                for a in 0..m {
                    let f = &s.d_force[a * n..(a + 1) * n];
                    let dm: f64 = f.iter().zip(&s.column[..n]).map(|(x, y)| x * y).sum();
                    s.jacobian[a * m + b] = dm + if a == b { 1.0 } else { 0.0 };
                }
            }
            for (a, &k) in s.active.iter().enumerate() {
                s.delta[a] = s.result[k] - s.lagged[k];
            }
            newton = solve_general(&mut s.jacobian[..m * m], m, &mut s.delta[..m]);
        }
        for (a, &k) in s.active.iter().enumerate() {
            let plain = s.result[k];
            let residual = plain - s.lagged[k];
            let cap = LAG_GROWTH * s.lagged[k].max(plain).max(tolerance);
            // A Newton step against the residual's sign means the forces grow at least as fast
            // as they are lagged (a jam): the fixed point is beyond, where the contact sticks.
            // Falling the same way (the forces fall at least as fast as they are lagged: a
            // jammed contact letting go), plain repetition creeps down by a constant per
            // round: the force then shrinks by LAG_GROWTH per round at least, and the bracket
            // catches an overshoot.
            let finite = newton && s.delta[a].is_finite();
            let next = match finite {
                true if s.delta[a] * residual >= 0.0 => s.lagged[k] + s.delta[a],
                _ if residual > 0.0 => cap,
                true => plain.min(s.lagged[k] / LAG_GROWTH),
                false => plain,
            };
            let mut next = next.clamp(0.0, cap);
            let ((lo, r_lo), (hi, r_hi)) = (s.too_small[k], s.too_large[k]);
            if hi.is_finite() && lo.is_finite() && !(next > lo && next < hi) {
                // False position between the bracket's ends, kept off them.
                let t = (r_lo / (r_lo - r_hi)).clamp(0.01, 0.99);
                next = lo + t * (hi - lo);
            }
            if sensitivities {
                let change = next - s.lagged[k];
                for (p, g) in s.step[..n].iter_mut().zip(&s.d_gradient[a * n..(a + 1) * n]) {
                    *p -= g * change;
                }
            }
            s.lagged[k] = next;
        }
        model.set_lagged_forces(&s.lagged[..c]);
        // The next minimization's first Newton step, from the factor at hand: at the last
        // minimizer the gradient is zero but for what the changed forces add (`d_gradient`
        // times the change). One back-substitution instead of an assembly and a factor.
        if sensitivities && m > 0 {
            s.hessian.solve(&mut s.step[..n]);
            let moved = model.displacement_m(&s.step[..n]);
            if moved.is_finite() && moved <= settings.max_displacement_m {
                let value = model.value_j();
                if let Some(v) = model.try_step(&s.step[..n]) {
                    if v < value {
                        model.accept();
                    }
                }
            }
        }
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::contact::ContactLaw;
    use crate::physics::dense::DenseHessian;
    use glam::{DMat3, DVec3};

    /// An indefinite matrix (eigenvalues -lambda, 1, 4 in a rotated basis) gets a shift just
    /// above lambda, within the bisections' factor of it (not the series' factor of 100), and
    /// the factor left in place is that shift's: the solve inverts A + shift I.
    #[test]
    fn the_shift_of_an_indefinite_matrix_is_narrowed_to_just_above_its_negative_eigenvalue() {
        let narrowing = SHIFT_GROWTH.powf(0.5f64.powi(SHIFT_BISECTIONS as i32));
        for lambda in [3e-9, 2e-5, 0.37, 0.9] {
            let (c, s) = (0.6, 0.8);
            // Q diag(-lambda, 1, 4) Q^T with Q a rotation about the third axis then the first.
            let q = [[c, -s, 0.0], [s * c, c * c, -s], [s * s, c * s, c]];
            let eig = [-lambda, 1.0, 4.0];
            let mut a = [0.0; 9];
            for i in 0..3 {
                for j in 0..3 {
                    a[i * 3 + j] = (0..3).map(|k| q[i][k] * eig[k] * q[j][k]).sum();
                }
            }
            let mut system = DenseHessian::new(3);
            system.matrix_mut().copy_from_slice(&a);
            let shift = system.factor_shifted().unwrap_or(f64::NAN);
            assert!(shift > lambda && shift <= lambda * narrowing * 1.000_001, "{lambda}: {shift}");
            let x = [0.3, -1.1, 0.7];
            let mut b: Vec<f64> = (0..3)
                .map(|i| {
                    (0..3).map(|j| (a[i * 3 + j] + if i == j { shift } else { 0.0 }) * x[j]).sum()
                })
                .collect();
            system.solve(&mut b);
            for (got, want) in b.iter().zip(x) {
                assert!((got - want).abs() < 1e-6 * want.abs().max(1.0), "{lambda}: {b:?}");
            }
        }
    }

    /// One point on the canvas z = 0, on a linear spring (in the plane) to an anchor dragged
    /// along the canvas, pressed by a normal load: the model of the friction test.
    struct PointOnSpring {
        law: ContactLaw,
        stiffness_n_m: f64,
        load_n: f64,
        spring_anchor: DVec3,
        friction_anchor: DVec3,
        lambda_n: f64,
        q: DVec3,
        trial: DVec3,
    }

    impl PointOnSpring {
        fn energy(&self, q: DVec3) -> Option<f64> {
            let d = q - self.spring_anchor;
            let spring = 0.5 * self.stiffness_n_m * (d.x * d.x + d.y * d.y);
            let load = self.load_n * self.law.height_m(q);
            Some(spring + load + self.law.energy_j(q, self.friction_anchor, self.lambda_n)?)
        }
    }

    impl Incremental for PointOnSpring {
        type Hessian = DenseHessian;
        fn unknowns(&self) -> usize {
            3
        }
        fn value_j(&self) -> f64 {
            self.energy(self.q).unwrap_or(f64::INFINITY)
        }
        fn assemble(&mut self, gradient: &mut [f64], hessian: &mut DenseHessian) {
            let d = self.q - self.spring_anchor;
            let k = self.stiffness_n_m;
            let mut g = DVec3::new(k * d.x, k * d.y, self.load_n);
            let mut h = DMat3::from_diagonal(DVec3::new(k, k, 0.0));
            self.law.add_derivatives(self.q, self.friction_anchor, self.lambda_n, &mut g, &mut h);
            gradient.copy_from_slice(&g.to_array());
            for r in 0..3 {
                for c in 0..3 {
                    hessian.matrix_mut()[r * 3 + c] = h.col(c)[r];
                }
            }
        }
        fn displacement_m(&self, step: &[f64]) -> f64 {
            DVec3::from_slice(step).length()
        }
        fn try_step(&mut self, step: &[f64]) -> Option<f64> {
            self.trial = self.q + DVec3::from_slice(step);
            self.energy(self.trial)
        }
        fn accept(&mut self) {
            self.q = self.trial;
        }
        fn contact_points(&self) -> usize {
            1
        }
        fn normal_forces(&self, lagged: &mut [f64], at_iterate: &mut [f64]) {
            lagged[0] = self.lambda_n;
            at_iterate[0] = self.law.normal_force_n(self.q);
        }
        fn set_lagged_forces(&mut self, lagged: &[f64]) {
            self.lambda_n = lagged[0];
        }
        fn force_sensitivities(&self, _c: usize, d_gradient: &mut [f64], d_force: &mut [f64]) {
            let g = self.law.friction_gradient_per_newton(self.q, self.friction_anchor);
            d_gradient.copy_from_slice(&g.to_array());
            d_force.copy_from_slice(&self.law.normal_force_gradient(self.q).to_array());
        }
        fn force_scale_n(&self) -> f64 {
            self.load_n
        }
    }

    /// The point's lag behind the spring's anchor along x after each step of a drag 6 mm
    /// along +x and back 12 mm, in steps of `step_m`.
    fn drag_there_and_back(step_m: f64) -> Vec<(f64, f64)> {
        let (mu, k, load) = (0.4, 50.0, 0.02);
        let gap = 1e-7;
        let mut model = PointOnSpring {
            law: ContactLaw {
                point_m: DVec3::ZERO,
                normal: DVec3::Z,
                friction: mu,
                gap_m: gap,
                stiffness_n_m: load / gap,
                // The stroke driver's default smoothing, 0.1 of the step.
                smoothing_m: 0.1 * step_m,
            },
            stiffness_n_m: k,
            load_n: load,
            spring_anchor: DVec3::ZERO,
            friction_anchor: DVec3::ZERO,
            lambda_n: 0.0,
            q: DVec3::new(0.0, 0.0, 0.5 * gap),
            trial: DVec3::ZERO,
        };
        let settings = NewtonSettings {
            tolerance_m: 1e-13,
            max_iterations: 100,
            max_displacement_m: 1e-3,
            lag_tolerance: 1e-12,
            max_lag_iterations: 20,
        };
        let mut scratch = NewtonScratch::new(3, 1, DenseHessian::new(3));
        let steps = (6e-3 / step_m).round() as usize;
        let mut out = Vec::new();
        for k in 0..3 * steps {
            let direction = if k < steps { 1.0 } else { -1.0 };
            model.spring_anchor.x += direction * step_m;
            model.friction_anchor = model.q;
            let solve = solve_lagged(&mut model, &settings, &mut scratch);
            assert!(solve.converged, "step {k}: {solve:?}");
            out.push((model.spring_anchor.x, model.spring_anchor.x - model.q.x));
        }
        out
    }

    #[test]
    fn a_point_on_a_spring_lags_mu_n_over_k_and_traces_a_loop_2_mu_n_over_k_wide() {
        let expected = 0.4 * 0.02 / 50.0;
        for step_mm in [0.25, 0.125, 0.0625] {
            let drag = drag_there_and_back(step_mm * 1e-3);
            let n = drag.len() / 3;
            // Sliding forward (the last mm of the way out) and back (the last 4 mm).
            let forward = &drag[n - (1.0 / step_mm) as usize..n];
            let back = &drag[3 * n - (4.0 / step_mm) as usize..];
            for &(_, lag) in forward {
                assert!(
                    (lag / expected - 1.0).abs() < 1e-6,
                    "step {step_mm}: lag {lag} vs {expected}"
                );
            }
            for &(_, lag) in back {
                assert!(
                    (-lag / expected - 1.0).abs() < 1e-6,
                    "step {step_mm}: lag {lag} vs {expected}"
                );
            }
            let width = forward[0].1 - back[0].1;
            assert!((width / (2.0 * expected) - 1.0).abs() < 1e-6, "step {step_mm}: loop {width}");
            // Between: the point sticks until the spring has turned its force round, 2 mu N / k
            // of the anchor's way back (within a step), then slides.
            let turned = drag[n..].iter().position(|&(_, lag)| lag < 0.0).unwrap_or(0);
            let sticking = turned as f64 * step_mm * 1e-3;
            assert!(
                (sticking - expected).abs() <= 1.01 * step_mm * 1e-3,
                "step {step_mm}: {sticking}"
            );
        }
    }

    /// One unknown `q` drawn to `response(lambda)` of its lagged force: its normal force at
    /// the minimizer is `q`, so `Lambda = response`. A stand-in for a bristle whose friction
    /// first presses its tip harder (a jam, slope above 1) and then lifts it.
    struct LaggedResponse {
        response: fn(f64) -> f64,
        lambda_n: f64,
        q: f64,
        trial: f64,
    }

    impl Incremental for LaggedResponse {
        type Hessian = DenseHessian;
        fn unknowns(&self) -> usize {
            1
        }
        fn value_j(&self) -> f64 {
            0.5 * (self.q - (self.response)(self.lambda_n)).powi(2)
        }
        fn assemble(&mut self, gradient: &mut [f64], hessian: &mut DenseHessian) {
            gradient[0] = self.q - (self.response)(self.lambda_n);
            hessian.matrix_mut()[0] = 1.0;
        }
        fn displacement_m(&self, step: &[f64]) -> f64 {
            step[0].abs()
        }
        fn try_step(&mut self, step: &[f64]) -> Option<f64> {
            self.trial = self.q + step[0];
            Some(0.5 * (self.trial - (self.response)(self.lambda_n)).powi(2))
        }
        fn accept(&mut self) {
            self.q = self.trial;
        }
        fn contact_points(&self) -> usize {
            1
        }
        fn normal_forces(&self, lagged: &mut [f64], at_iterate: &mut [f64]) {
            lagged[0] = self.lambda_n;
            at_iterate[0] = self.q;
        }
        fn set_lagged_forces(&mut self, lagged: &[f64]) {
            self.lambda_n = lagged[0];
        }
        fn force_sensitivities(&self, _c: usize, d_gradient: &mut [f64], d_force: &mut [f64]) {
            let h = 1e-7;
            let slope = ((self.response)(self.lambda_n + h) - (self.response)(self.lambda_n)) / h;
            d_gradient[0] = -slope;
            d_force[0] = 1.0;
        }
        fn force_scale_n(&self) -> f64 {
            1.0
        }
    }

    fn lag_to_fixed_point(response: fn(f64) -> f64, start_n: f64) -> (Solve, f64) {
        let mut model = LaggedResponse { response, lambda_n: start_n, q: start_n, trial: 0.0 };
        let settings = NewtonSettings {
            tolerance_m: 1e-12,
            max_iterations: 50,
            max_displacement_m: 100.0,
            lag_tolerance: 1e-4,
            max_lag_iterations: 60,
        };
        let mut scratch = NewtonScratch::new(1, 1, DenseHessian::new(1));
        let solve = solve_lagged(&mut model, &settings, &mut scratch);
        (solve, model.lambda_n)
    }

    #[test]
    fn lagged_forces_that_jam_and_then_lift_off_are_bracketed_to_their_fixed_point() {
        // Jammed below 0.5 (Lambda = 0.3 + 2 lambda), falling through lambda at 13/18 above.
        let (solve, lambda) = lag_to_fixed_point(
            |l| if l < 0.5 { 0.3 + 2.0 * l } else { (1.3 - 2.6 * (l - 0.5)).max(0.0) },
            0.0,
        );
        assert!(solve.converged, "{solve:?}");
        assert!((lambda - 13.0 / 18.0).abs() < 1e-4, "{lambda}");
        assert!(solve.lag_iterations < 30, "{solve:?}");
        // Lifted off entirely above 0.5: no fixed point, the forces jump across 0.5, and the
        // lagging ends there instead of cycling between 0 and the jam.
        let (solve, lambda) =
            lag_to_fixed_point(|l| if l < 0.5 { 0.3 + 2.0 * l } else { 0.0 }, 0.0);
        assert!(solve.converged, "{solve:?}");
        assert!((lambda - 0.5).abs() < 1e-4, "{lambda}");
        assert!(solve.lag_iterations < 40, "{solve:?}");
        // A jam letting go: below the unstable fixed point at 100 the forces fall a little
        // faster than they are lagged (slope 1.0001, 0.01 a round at first), down to a contact
        // that holds 0.2. Repetition would take some 500 rounds; the forces fall by quarters.
        let (solve, lambda) = lag_to_fixed_point(|l| (1.0001 * l - 0.01).max(0.2), 5.0);
        assert!(solve.converged, "{solve:?}");
        assert!((lambda - 0.2).abs() < 1e-4, "{lambda}");
        assert!(solve.lag_iterations < 30, "{solve:?}");
    }
}
