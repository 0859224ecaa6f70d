//! The stroke driver and contact poses (SPEC.md 7, 8): steps every bristle of a brush along a
//! brush path and reports, per bristle per stamp, the ellipse where it touches the canvas.
//!
//! Output: [`StrokeContacts`], consumed by both the vector sweeps and the raster stamps.

pub mod contact;
// The driver needs src/physics (branch `physics`); declared once that lands.

use serde::{Deserialize, Serialize};

/// One bristle's contact with the canvas at one stamp: an ellipse in document space.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactPose {
    /// Time of the stamp, s.
    pub t_s: f64,
    /// Index of the stamp within the stroke (shared by all bristles at that instant).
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
    /// Each run is a maximal sequence of consecutive stamps in contact.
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

/// The poses file: `{"strokes": [...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct PosesFile {
    pub strokes: Vec<StrokeContacts>,
}
