//! The smooth brush path: a C2 curve through a stroke's samples, with pressure, tilt and
//! twist interpolated along it, queryable by arc length and by time (SPEC.md 4).

use crate::input::{Stroke, Tilt};

/// The brush pose the stylus asks for at one point of the path (document space, mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPose {
    /// Arc length from the start, mm.
    pub s_mm: f64,
    pub t_s: f64,
    pub position_mm: [f64; 2],
    /// Unit tangent of the path (x, y); (1, 0) where the path has no direction yet.
    pub tangent: [f64; 2],
    pub pressure: f64,
    pub tilt: Tilt,
    pub twist_rad: f64,
}

/// A smooth path through one stroke.
#[derive(Debug, Clone)]
pub struct BrushPath {
    // filled in by the path module
}

impl BrushPath {
    pub fn new(_stroke: &Stroke) -> BrushPath {
        BrushPath {}
    }
    /// Total arc length, mm.
    pub fn length_mm(&self) -> f64 {
        0.0
    }
    /// Start and end time, s.
    pub fn time_range_s(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
    /// Pose at arc length `s_mm` (clamped to the path).
    pub fn pose_at_length(&self, _s_mm: f64) -> PathPose {
        unimplemented_pose()
    }
    /// Pose at time `t_s` (clamped to the path's time range).
    pub fn pose_at_time(&self, _t_s: f64) -> PathPose {
        unimplemented_pose()
    }
}

fn unimplemented_pose() -> PathPose {
    PathPose {
        s_mm: 0.0,
        t_s: 0.0,
        position_mm: [0.0, 0.0],
        tangent: [1.0, 0.0],
        pressure: 0.0,
        tilt: Tilt::VERTICAL,
        twist_rad: 0.0,
    }
}
