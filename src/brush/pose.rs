//! Stylus to brush: the ferrule's position and orientation for a pose of the brush path, and
//! pressure to ferrule height (paper section 3.6 and figure 3).
//!
//! Orientation: the brush's +z (toward the tip) points along the pen from its back end to
//! its tip, so a vertical pen has +z into the canvas. Twist turns the brush about its own
//! axis; with a vertical pen the brush's +x (a flat brush's width) then points at
//! `twist_rad` (from +x toward +y in document space). Tilt leans the handle toward the
//! azimuth by `pi/2 - altitude`.
//!
//! Height: the ferrule sits on the pen axis through the stylus point, so that the longest
//! bristle's rest tip would be pushed `depth` past the stylus point along the axis:
//!
//! `depth(p) = D(stiffness) * L * c(p) - 1.05 r`, with `D(s) = 0.6 - 0.45 s`,
//!
//! `L` the brush's reach along its axis, `c` the user pressure curve (identity by default)
//! and `r` the bristle radius (the contact band's height: the lightest touch just clears it,
//! so contact grows from nothing as pressure rises). A soft brush
//! (stiffness 0) is pushed down 60 % of its length at full pressure, nylon (0.5) 37.5 %, a
//! stiff one (1) 15 %: stiff bristles deform less for the same pressure. Pressure 0 is a
//! hover: the ferrule is lifted until no bristle can reach the canvas; between 0 and
//! [`HOVER_PRESSURE`] it moves smoothly between the two.

use glam::{DQuat, DVec3};

use super::{profile_value, Brush, BrushParams};
use crate::path::PathPose;

/// Below this stylus pressure the ferrule rises smoothly to the hover height (reached at 0),
/// so lifting the pen is a motion the driver can follow, not a jump.
pub const HOVER_PRESSURE: f64 = 0.02;

/// Height of the lightest touch above the canvas, in bristle radii.
const LIFT_RADII: f64 = 1.05;

/// Pressure to press depth (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PressureMapping {
    /// Fraction of the reach the ferrule goes down at full effective pressure.
    pub max_depth_fraction: f64,
    /// User curve points (stylus, effective), joined from (0, 0) to (1, 1).
    pub curve: Vec<[f64; 2]>,
}

impl PressureMapping {
    pub fn new(params: &BrushParams) -> Self {
        Self {
            max_depth_fraction: max_depth_fraction(params.stiffness),
            curve: params.pressure_curve.clone(),
        }
    }

    /// Effective pressure after the user curve, 0..1.
    pub fn effective(&self, stylus: f64) -> f64 {
        let p = if stylus.is_finite() { stylus.clamp(0.0, 1.0) } else { 0.0 };
        if self.curve.is_empty() {
            return p;
        }
        let mut points = Vec::with_capacity(self.curve.len() + 2);
        points.push([0.0, 0.0]);
        points.extend(self.curve.iter().copied());
        points.push([1.0, 1.0]);
        profile_value(&points, p).clamp(0.0, 1.0)
    }
}

/// `D(stiffness)`: how far full pressure pushes the ferrule down, as a fraction of the reach.
pub fn max_depth_fraction(stiffness: f64) -> f64 {
    0.6 - 0.45 * stiffness.clamp(0.0, 1.0)
}

/// The ferrule in document space: position (mm) and the rotation taking brush-frame vectors
/// to document-frame vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FerrulePose {
    pub position_mm: DVec3,
    pub orientation: DQuat,
}

impl FerrulePose {
    /// Brush-frame point (mm) to document space (mm).
    pub fn to_document(&self, brush_mm: DVec3) -> DVec3 {
        self.position_mm + self.orientation * brush_mm
    }

    /// Document-space direction to the brush frame.
    pub fn direction_to_brush(&self, doc: DVec3) -> DVec3 {
        self.orientation.inverse() * doc
    }

    /// Document-space point (mm) to the brush frame (mm).
    pub fn point_to_brush(&self, doc_mm: DVec3) -> DVec3 {
        self.orientation.inverse() * (doc_mm - self.position_mm)
    }
}

/// Brush orientation for a pen tilt and twist.
pub fn orientation(altitude_rad: f64, azimuth_rad: f64, twist_rad: f64) -> DQuat {
    // Vertical pen: brush z -> document -z, brush x -> document x, brush y -> document -y.
    let base = DQuat::from_rotation_x(std::f64::consts::PI);
    // Minus: the base flips y, so this makes brush +x end up at +twist in document space.
    let twist = DQuat::from_rotation_z(-twist_rad);
    let lean = std::f64::consts::FRAC_PI_2 - altitude_rad.clamp(0.0, std::f64::consts::FRAC_PI_2);
    let tilt = if lean > 0.0 {
        let axis = DVec3::new(-azimuth_rad.sin(), azimuth_rad.cos(), 0.0);
        DQuat::from_axis_angle(axis, lean)
    } else {
        DQuat::IDENTITY
    };
    (tilt * base * twist).normalize()
}

impl Brush {
    /// How far the ferrule is pushed past touching along its axis, mm (negative: above).
    pub fn press_depth_mm(&self, stylus_pressure: f64) -> f64 {
        let c = self.pressure.effective(stylus_pressure);
        self.pressure.max_depth_fraction * self.reach_along_axis_mm() * c
            - LIFT_RADII * self.max_bristle_diameter_mm() / 2.0
    }

    /// The ferrule pose for a pose of the brush path.
    pub fn ferrule_pose(&self, pose: &PathPose) -> FerrulePose {
        let orientation =
            orientation(pose.tilt.altitude_rad, pose.tilt.azimuth_rad, pose.twist_rad);
        // Pen axis from tip to back end = -(brush +z).
        let up_axis = -(orientation * DVec3::Z);
        let stylus = DVec3::new(pose.position_mm[0], pose.position_mm[1], 0.0);
        let reach = self.reach_along_axis_mm();
        // The ferrule itself never goes into the canvas (a pen held almost flat): its lowest
        // rim point stays a bristle radius above it.
        let rim_drop = self
            .outline_mm
            .iter()
            .map(|p| (orientation * DVec3::new(p[0], p[1], 0.0)).z)
            .fold(0.0, f64::min);
        let clearance = self.max_bristle_diameter_mm() / 2.0 - rim_drop;
        let touching = |pressure: f64| {
            let mut p = stylus + up_axis * (reach - self.press_depth_mm(pressure));
            p.z = p.z.max(clearance);
            p
        };
        if pose.pressure >= HOVER_PRESSURE {
            return FerrulePose { position_mm: touching(pose.pressure), orientation };
        }
        let mut hover = stylus + up_axis * (reach + self.max_bristle_diameter_mm());
        // Lifted until no bristle can reach the canvas whatever its shape.
        hover.z = hover.z.max(self.reach_radius_mm() + self.max_bristle_diameter_mm());
        let w = if pose.pressure > 0.0 { pose.pressure / HOVER_PRESSURE } else { 0.0 };
        FerrulePose { position_mm: hover.lerp(touching(HOVER_PRESSURE), w), orientation }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::preset;
    use crate::input::Tilt;

    fn pose(pressure: f64, tilt: Tilt, twist: f64) -> PathPose {
        PathPose {
            s_mm: 0.0,
            t_s: 0.0,
            position_mm: [10.0, 20.0],
            tangent: [1.0, 0.0],
            pressure,
            tilt,
            twist_rad: twist,
        }
    }

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 1e-12
    }

    #[test]
    fn vertical_pen_points_the_brush_into_the_canvas_and_twist_turns_it() {
        let q = orientation(std::f64::consts::FRAC_PI_2, 1.0, 0.0);
        assert!(close(q * DVec3::Z, -DVec3::Z));
        assert!(close(q * DVec3::X, DVec3::X));
        let q = orientation(std::f64::consts::FRAC_PI_2, 0.0, std::f64::consts::FRAC_PI_2);
        assert!(close(q * DVec3::X, DVec3::Y), "{:?}", q * DVec3::X);
    }

    #[test]
    fn tilt_leans_the_handle_toward_the_azimuth() {
        // Altitude 60 deg toward +y: the handle (from tip to back) leans toward +y, so the
        // bristles point down and toward -y.
        let alt = 60f64.to_radians();
        let q = orientation(alt, std::f64::consts::FRAC_PI_2, 0.0);
        let axis = Tilt { altitude_rad: alt, azimuth_rad: std::f64::consts::FRAC_PI_2 }.axis();
        assert!(close(-(q * DVec3::Z), DVec3::from_array(axis)));
    }

    #[test]
    fn pressure_pushes_soft_brushes_further_and_follows_the_user_curve() {
        let mut soft = preset("round-blunt").unwrap();
        soft.stiffness = 0.0;
        let mut stiff = soft.clone();
        stiff.stiffness = 1.0;
        let soft = Brush::build(&soft).unwrap();
        let stiff = Brush::build(&stiff).unwrap();
        let reach = soft.reach_along_axis_mm();
        let d = 1.05 * soft.max_bristle_diameter_mm() / 2.0;
        assert!((soft.press_depth_mm(1.0) - (0.6 * reach - d)).abs() < 1e-12);
        assert!((stiff.press_depth_mm(1.0) - (0.15 * reach - d)).abs() < 1e-12);
        let mut last = f64::NEG_INFINITY;
        for k in 0..=10 {
            let depth = soft.press_depth_mm(k as f64 / 10.0);
            assert!(depth > last);
            last = depth;
        }
        let mut curved = soft.params.clone();
        curved.pressure_curve = vec![[0.5, 0.2]];
        let curved = Brush::build(&curved).unwrap();
        assert!((curved.pressure.effective(0.5) - 0.2).abs() < 1e-12);
        assert!((curved.pressure.effective(0.75) - 0.6).abs() < 1e-12);
        // The ferrule of a vertical pen sits reach - depth above the stylus point.
        let f = soft.ferrule_pose(&pose(1.0, Tilt::VERTICAL, 0.0));
        assert!(close(f.position_mm, DVec3::new(10.0, 20.0, reach - soft.press_depth_mm(1.0))));
    }

    #[test]
    fn hover_lifts_the_brush_out_of_reach() {
        let brush = Brush::build(&preset("flat-fan").unwrap()).unwrap();
        for alt in [20f64, 45.0, 90.0] {
            let tilt = Tilt { altitude_rad: alt.to_radians(), azimuth_rad: 0.4 };
            let f = brush.ferrule_pose(&pose(0.0, tilt, 0.3));
            assert!(f.position_mm.z > brush.reach_radius_mm());
        }
    }
}
