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
mod chain;
pub mod contact;
mod dense;
pub mod newton;
mod project;
pub mod rod;
pub mod scenario;
mod solver;
pub mod statics;

use glam::DVec3;

pub use rod::{Rod, RodSnapshot};
pub use statics::{CanvasMotion, SettleReport, Statics};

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
