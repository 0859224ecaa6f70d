//! Bristle physics: a torsion-free discrete elastic rod (SPEC.md 6), no I/O.
//!
//! A bristle is a polyline of n vertices: two root particles that follow the brush (kinematic)
//! and free vertices out to the tip. Bending is the only elastic energy (straight, isotropic
//! rest shape, so twist decouples); inextensibility and non-penetration of the canvas are
//! enforced by projection. One [`Rod::step`] follows the paper's scheme (section 3.2); the model,
//! units and tolerances are described in `docs/PHYSICS.md`.
//!
//! Files: [`rod`] (state and step), `bending` (curvature binormal and its Jacobian), `solver`
//! (block L D L^T of the block-pentadiagonal implicit system), `project` (fast projection
//! and velocity filtering), [`scenario`] (the `bristle rod` command's model).

mod bending;
mod project;
pub mod rod;
pub mod scenario;
mod solver;

use glam::DVec3;

pub use rod::Rod;

/// Material and cross-section of a bristle, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E, Pa (nylon: about 3e9).
    pub youngs_modulus_pa: f64,
    /// Density rho, kg/m^3 (nylon: about 1150).
    pub density_kg_m3: f64,
    /// Radius of the circular cross-section, m.
    pub radius_m: f64,
}

impl Material {
    /// Cross-section area A = pi r^2, m^2.
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.radius_m * self.radius_m
    }
    /// Bending stiffness E I with I = pi r^4 / 4, N m^2.
    pub fn bending_stiffness_n_m2(&self) -> f64 {
        self.youngs_modulus_pa * std::f64::consts::PI * self.radius_m.powi(4) / 4.0
    }
}

/// The canvas: a plane the rod's free vertices may not go below.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanvasPlane {
    /// Any point of the plane, m (rod frame).
    pub point_m: DVec3,
    /// Unit normal, pointing to the side the rod lives on (normalised again on use).
    pub normal: DVec3,
    /// Coulomb friction coefficient mu (>= 0).
    pub friction: f64,
    /// Velocity of the canvas surface in the rod's frame, m/s (friction acts on the velocity
    /// relative to it).
    pub velocity_m_s: DVec3,
}

/// Artificial plasticity (paper eq. 4): where the bending energy density reaches
/// `yield_energy_density` (J/m^3), the rest curvature yields toward the current one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plasticity {
    /// Threshold on the bending energy per unit volume, J/m^3 (= Pa).
    pub yield_energy_density: f64,
    /// Yield rate, 1/s: per step the rest curvature moves a fraction `1 - exp(-rate h)` of the
    /// way to the current curvature (step-size independent form of the paper's alpha).
    pub rate: f64,
}

/// Everything outside the rod that acts on it during a step, in the rod's frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Environment {
    /// Gravity (or any uniform body acceleration), m/s^2.
    pub gravity_m_s2: DVec3,
    /// The canvas, if any.
    pub canvas: Option<CanvasPlane>,
    /// Viscous damping c, 1/s: force -c m (v - v_clamp) on every free vertex, implicit.
    pub damping_per_s: f64,
    /// Constant force on the tip vertex, N.
    pub tip_force_n: DVec3,
    /// Optional plasticity; `None` keeps the rest shape.
    pub plasticity: Option<Plasticity>,
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepReport {
    /// The rod was asleep and nothing was computed.
    pub skipped_asleep: bool,
    /// Free vertices that touched the canvas during the step.
    pub vertices_in_contact: u32,
}

/// How a quasi-static step ([`Rod::settle`]) relaxes the rod to equilibrium.
///
/// Each iteration is one [`Rod::step`] of pseudo-time `pseudo_step_s` from rest: the implicit
/// kick is then a Levenberg-Marquardt step toward equilibrium (regularised by the mass term
/// `M / (tau^2 / 2)`), contacts and Coulomb friction act on its displacement, the projection
/// keeps the edges and the canvas exact, and the velocity is discarded. Nothing depends on
/// wall-clock time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relaxation {
    /// Pseudo-time of one iteration, s (not the recording's time).
    pub pseudo_step_s: f64,
    /// Iterations per quasi-static step, at most (at least one is done).
    pub max_iterations: u32,
    /// The step stops once an iteration moved no vertex further than this, m.
    pub tolerance_m: f64,
    /// How the canvas drags the bristle. `false` (default): the first iteration sees the
    /// canvas move at `slide / pseudo_step_s` and Coulomb friction acts on that relative
    /// velocity. `true`: the vertices touching the canvas are first moved with it by the
    /// slide, and the relaxation lets those whose kick leaves the friction cone slip back.
    /// `true` is independent of the pseudo step and stops a pressed, nearly upright bristle
    /// dragged sideways from whirling round the clamp, but its tips converge less well
    /// with the physics step on the bundled recordings (docs/PHYSICS.md).
    pub carry_contacts: bool,
    /// Solve the contacts inside the kick (`false` by default): a vertex the kick would take
    /// through the canvas is held on it by a reaction found in the linearised system (through
    /// the edges, like every load), and Coulomb's law is decided on that reaction (stick while
    /// `|T| <= mu N`, else slip with friction `mu N`). With `false`, the collision phase
    /// removes the kick's normal component and reduces its tangential one by `mu` times it,
    /// which makes a slipping contact creep and stick-slip at the step scale
    /// (docs/PHYSICS.md, "Quasi-static step").
    pub solve_contacts: bool,
}

impl Default for Relaxation {
    fn default() -> Self {
        Self {
            pseudo_step_s: 0.01,
            max_iterations: 12,
            tolerance_m: 1e-7,
            carry_contacts: false,
            solve_contacts: false,
        }
    }
}

/// What one quasi-static step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SettleReport {
    /// Relaxation iterations done (0 when the rod was asleep).
    pub iterations: u32,
    /// The last iteration moved no vertex further than the tolerance (or the rod slept).
    pub converged: bool,
    /// Free vertices on the canvas after the step.
    pub vertices_in_contact: u32,
    /// The rod was asleep and nothing was computed.
    pub skipped_asleep: bool,
}
