//! The stroke driver and contact poses (SPEC.md 7, 8): steps every bristle of a brush along a
//! brush path and reports, per bristle per stamp, the ellipse where it touches the canvas.
//!
//! Output: [`StrokeContacts`], consumed by both the vector sweeps and the raster stamps.

pub mod contact;
mod driver;

use serde::{Deserialize, Serialize};

use crate::physics::Statics;

pub use driver::{
    simulate_stroke, simulate_stroke_observed, simulate_stroke_windowed, WINDOW_POSES,
};

/// One bristle's contact with the canvas at one stamp: an ellipse in document space.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactPose {
    /// Time of the stamp, s.
    pub t_s: f64,
    /// Index of the stamp within the stroke (shared by all bristles at that instant). A pose
    /// between stamps k-1 and k (a touch-down, a lift-off, or an extra pose where the
    /// bristle's motion is not straight; its own `t_s`) carries k, a touch-down k-1, so a
    /// run's indices rise by 0 or 1 from pose to pose.
    #[serde(default)]
    pub stamp: u32,
    /// Ellipse centre, mm (document space, y down).
    pub center_mm: [f64; 2],
    /// Half major axis `a` (along `angle_rad`) and half minor axis `b`, mm; `a >= b > 0`.
    pub radii_mm: [f64; 2],
    /// Direction of the major axis, rad from +x toward +y.
    pub angle_rad: f64,
}

/// All contacts of one bristle over a stroke: separate runs for each touch-down.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BristleContacts {
    pub id: u32,
    pub diameter_mm: f64,
    /// Each run is a maximal sequence of consecutive stamps in contact, from the interpolated
    /// touch-down to the interpolated lift-off.
    pub runs: Vec<Vec<ContactPose>>,
}

/// The contact poses of one stroke.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct StrokeContacts {
    pub bristles: Vec<BristleContacts>,
    /// Number of stamps placed along the stroke.
    #[serde(default)]
    pub stamp_count: u32,
}

/// Knobs of the driver (speed against accuracy; see `docs/BRUSHES.md`).
#[derive(Debug, Clone, PartialEq)]
pub struct DriverSettings {
    /// Arc length between physics steps, mm (the paper: one step per 3 px at 300 dpi): the
    /// largest step; quasi-static steps are split where `physics_tolerance_mm` asks.
    pub physics_step_mm: f64,
    /// Largest difference, mm, between a bristle's change of shape over a quasi-static step
    /// and the change its previous step predicts, before the step is split in halves (the
    /// local error of the step: see the stroke driver).
    pub physics_tolerance_mm: f64,
    /// Largest arc length between stamps, mm (at least one stamp per physics step). A tenth of
    /// it is also the error bound of the motion between two poses: where the contact half way
    /// strays further from straight motion, poses are added between them (see the stroke
    /// driver).
    pub stamp_spacing: f64,
    /// Vertices per bristle, the two root vertices included (at least 3).
    pub vertices_per_bristle: usize,
    /// Arc length between tip probes, mm; 0 records none.
    pub tip_probe_spacing_mm: f64,
    /// Record every bristle's own motion between stamps (diagnostics for tests and bench).
    pub record_motion: bool,
    /// Longest time between physics steps while the pen moves slowly or stands still, s.
    pub max_physics_interval_s: f64,
    /// Range h is clamped to, s.
    pub min_step_s: f64,
    pub max_step_s: f64,
    /// Coulomb friction coefficient between bristles and canvas.
    pub friction: f64,
    /// Velocity damping, 1/s.
    pub damping_per_s: f64,
    /// Gravity along the canvas normal (a canvas lying on a table), m/s^2; 0 disables it.
    pub gravity_m_s2: f64,
    /// Brushes with at least this many bristles are stepped in parallel.
    pub parallel_min_bristles: usize,
    /// Quasi-static bristles (the default): every physics step takes each bristle to the
    /// equilibrium its path leads to (`Rod::settle`, one incremental minimization with
    /// friction), so the result depends on the brush's path, not on the pen's speed or the
    /// step count. `None` integrates the dynamics with h = the recording's time between
    /// steps (bristles then swing and flick).
    pub statics: Option<Statics>,
}

impl Default for DriverSettings {
    fn default() -> Self {
        Self {
            physics_step_mm: 0.25,
            physics_tolerance_mm: 0.03,
            stamp_spacing: 0.25,
            vertices_per_bristle: 6,
            tip_probe_spacing_mm: 0.0,
            record_motion: false,
            max_physics_interval_s: 1.0 / 120.0,
            min_step_s: 1e-4,
            max_step_s: 1.0 / 60.0,
            friction: 0.2,
            damping_per_s: 8.0,
            gravity_m_s2: 9.81,
            parallel_min_bristles: 32,
            statics: Some(Statics::default()),
        }
    }
}

/// Every bristle's tip in document space (mm) at arc length `s_mm`.
#[derive(Debug, Clone, PartialEq)]
pub struct TipProbe {
    pub s_mm: f64,
    pub tips_mm: Vec<[f64; 3]>,
    /// Every bristle's contact ellipse centre (document space, mm) at `s_mm`, where it
    /// touches.
    pub contact_centers_mm: Vec<Option<[f64; 2]>>,
}

/// What the driver produces for one stroke.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokeSimulation {
    pub contacts: StrokeContacts,
    pub tip_probes: Vec<TipProbe>,
    /// With `record_motion`: per bristle, per stamp, the largest distance any vertex moved in
    /// the brush frame since the previous stamp, mm (the bristle's own motion, without the
    /// brush's); empty otherwise.
    pub own_motion_mm: Vec<Vec<f64>>,
}

/// The poses file: `{"strokes": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct PosesFile {
    pub strokes: Vec<StrokeContacts>,
}

/// Contact poses of every stroke of a recording, in stroke order (each stroke simulated from
/// a brush at rest).
pub fn poses_for_recording(
    recording: &crate::input::Recording,
    brush: &crate::brush::Brush,
    settings: &DriverSettings,
    stats: &mut crate::stats::Stats,
) -> PosesFile {
    let strokes = recording
        .strokes
        .iter()
        .map(|stroke| {
            let path = crate::path::BrushPath::new(stroke);
            simulate_stroke(brush, &path, settings, stats).contacts
        })
        .collect();
    PosesFile { strokes }
}
