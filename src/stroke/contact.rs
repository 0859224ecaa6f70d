//! Contact extraction (SPEC.md 8): the ellipse where one bristle's centre-line touches the
//! canvas at one instant.
//!
//! The contact is the part of the centre-line within one bristle radius of the canvas
//! (z <= r, document space, z up from the canvas). Where a segment crosses that band, the
//! crossing point is interpolated inside the segment, so the contact grows and shrinks
//! continuously as the bristle bends instead of by whole segments. The first and last points
//! of the contact along the bristle, projected onto the canvas, are the ends of the major
//! axis; the minor axis is the bristle diameter, and a contact shorter than the diameter is a
//! circle.

use glam::DVec3;

/// A contact ellipse on the canvas, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    pub center_mm: [f64; 2],
    /// Half major axis `a` (along `angle_rad`) and half minor axis `b`, `a >= b > 0`.
    pub radii_mm: [f64; 2],
    pub angle_rad: f64,
}

/// The contact of a centre-line (document space, mm; root first) with the canvas, if any.
pub fn contact_ellipse(points: &[DVec3], radius_mm: f64) -> Option<Ellipse> {
    let band = radius_mm;
    let mut first: Option<DVec3> = None;
    let mut last: Option<DVec3> = None;
    let mut note = |p: DVec3| {
        if first.is_none() {
            first = Some(p);
        }
        last = Some(p);
    };
    if points.len() == 1 && points[0].z <= band {
        note(points[0]);
    }
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        // The sub-interval of the segment with z <= band (z is linear along it).
        let (lo, hi) = match (p.z <= band, q.z <= band) {
            (true, true) => (0.0, 1.0),
            (false, false) => continue,
            (true, false) => (0.0, (band - p.z) / (q.z - p.z)),
            (false, true) => ((p.z - band) / (p.z - q.z), 1.0),
        };
        note(p.lerp(q, lo.clamp(0.0, 1.0)));
        note(p.lerp(q, hi.clamp(0.0, 1.0)));
    }
    let (a, b) = (first?, last?);
    let d = [b.x - a.x, b.y - a.y];
    let half = d[0].hypot(d[1]) / 2.0;
    let angle_rad = if half > 1e-12 {
        d[1].atan2(d[0])
    } else {
        // A point contact: orient along the bristle's last projected direction (any angle
        // would do for a circle; this one stays continuous as the contact starts to grow).
        let n = points.len();
        if n >= 2 {
            let e = points[n - 1] - points[n - 2];
            if e.x.hypot(e.y) > 1e-12 {
                e.y.atan2(e.x)
            } else {
                0.0
            }
        } else {
            0.0
        }
    };
    Some(Ellipse {
        center_mm: [(a.x + b.x) / 2.0, (a.y + b.y) / 2.0],
        radii_mm: [half.max(radius_mm), radius_mm],
        angle_rad,
    })
}

/// How far ellipse `m`, half way in time between `a` and `b`, is from where straight motion
/// from `a` to `b` would put it, mm: the largest distance between an end of `m`'s focal
/// segment (`c +- (a - b) u`) and the mid-point of the matching ends of `a` and `b` (angles
/// matched up to half turns). Zero when the contact moves, turns and grows evenly; then the
/// hull of `a` and `b` is the area swept.
pub fn midpoint_deviation_mm(a: &Ellipse, m: &Ellipse, b: &Ellipse) -> f64 {
    let m_angle = unwrap_half_turn(m.angle_rad, a.angle_rad);
    let b_angle = unwrap_half_turn(b.angle_rad, m_angle);
    let ends = |e: &Ellipse, angle: f64| {
        let (s, c) = angle.sin_cos();
        let h = e.radii_mm[0] - e.radii_mm[1];
        let [x, y] = e.center_mm;
        [[x + h * c, y + h * s], [x - h * c, y - h * s]]
    };
    let (ea, em, eb) = (ends(a, a.angle_rad), ends(m, m_angle), ends(b, b_angle));
    (0..2)
        .map(|k| {
            let dx = em[k][0] - 0.5 * (ea[k][0] + eb[k][0]);
            let dy = em[k][1] - 0.5 * (ea[k][1] + eb[k][1]);
            dx.hypot(dy)
        })
        .fold(0.0, f64::max)
}

/// How far ellipse `inner` reaches beyond ellipse `outer` in any direction, mm (the largest
/// difference of their support functions over 64 directions; <= 0 when `outer` contains it).
pub fn protrusion_mm(inner: &Ellipse, outer: &Ellipse) -> f64 {
    let support = |e: &Ellipse, n: [f64; 2]| {
        let (s, c) = e.angle_rad.sin_cos();
        let (un, vn) = (c * n[0] + s * n[1], -s * n[0] + c * n[1]);
        e.center_mm[0] * n[0]
            + e.center_mm[1] * n[1]
            + ((e.radii_mm[0] * un).powi(2) + (e.radii_mm[1] * vn).powi(2)).sqrt()
    };
    (0..64)
        .map(|k| {
            let (s, c) = (k as f64 * std::f64::consts::TAU / 64.0).sin_cos();
            support(inner, [c, s]) - support(outer, [c, s])
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// `angle` plus or minus a multiple of pi, whichever is nearest `previous` (an ellipse is the
/// same turned by pi; consumers interpolating angles see no jumps).
pub fn unwrap_half_turn(angle: f64, previous: f64) -> f64 {
    let pi = std::f64::consts::PI;
    angle - ((angle - previous) / pi).round() * pi
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    #[test]
    fn vertical_bristle_touching_at_its_tip_is_a_circle() {
        let pts = [v(1.0, 2.0, 5.0), v(1.0, 2.0, 3.0), v(1.0, 2.0, 0.05)];
        let e = contact_ellipse(&pts, 0.1).unwrap();
        assert_eq!(e.radii_mm, [0.1, 0.1]);
        assert!((e.center_mm[0] - 1.0).abs() < 1e-12 && (e.center_mm[1] - 2.0).abs() < 1e-12);
        assert!(contact_ellipse(&[v(0.0, 0.0, 5.0), v(0.0, 0.0, 0.2)], 0.1).is_none());
    }

    #[test]
    fn lying_bristle_gives_its_length_with_interpolated_entry() {
        // Root high at x = 0, bending down to lie along +x from x = 2 to x = 6.
        let pts = [v(0.0, 0.0, 2.0), v(2.0, 0.0, 0.0), v(4.0, 0.0, 0.0), v(6.0, 0.0, 0.0)];
        let e = contact_ellipse(&pts, 0.1).unwrap();
        // Entry where z = 0.1 on the first segment: x = 1.9.
        assert!((e.radii_mm[0] - (6.0 - 1.9) / 2.0).abs() < 1e-12);
        assert!((e.center_mm[0] - (6.0 + 1.9) / 2.0).abs() < 1e-12);
        assert!(e.angle_rad.abs() < 1e-12 && e.radii_mm[1] == 0.1);
    }

    #[test]
    fn contact_grows_continuously_as_the_bristle_descends() {
        let mut last_a: Option<f64> = None;
        for k in 0..200 {
            let drop = k as f64 * 0.01;
            let pts = [v(0.0, 0.0, 3.0 - drop), v(3.0, 0.0, 1.5 - drop), v(6.0, 0.0, 1.0 - drop)];
            let Some(e) = contact_ellipse(&pts, 0.1) else {
                assert!(last_a.is_none());
                continue;
            };
            if let Some(a) = last_a {
                // Each 0.01 mm drop moves the entry by at most 0.01 / slope = 0.06 mm.
                assert!(e.radii_mm[0] - a < 0.031 && e.radii_mm[0] >= a, "{a} -> {e:?}");
            }
            last_a = Some(e.radii_mm[0]);
        }
        assert!(last_a.unwrap() > 2.0);
    }

    #[test]
    fn protrusion_is_how_far_one_ellipse_leaves_another() {
        let e =
            |x: f64, a: f64| Ellipse { center_mm: [x, 0.0], radii_mm: [a, 0.1], angle_rad: 0.0 };
        assert!((protrusion_mm(&e(0.0, 0.1), &e(0.0, 0.5)) - 0.0).abs() < 1e-12);
        assert!((protrusion_mm(&e(0.3, 0.1), &e(0.0, 0.3)) - 0.1).abs() < 1e-12);
        assert!((protrusion_mm(&e(0.0, 0.5), &e(0.0, 0.3)) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn straight_even_motion_does_not_deviate() {
        let e = |x: f64, a: f64, ang: f64| Ellipse {
            center_mm: [x, 1.0],
            radii_mm: [a, 0.1],
            angle_rad: ang,
        };
        assert!(
            midpoint_deviation_mm(&e(0.0, 0.3, 0.1), &e(1.0, 0.4, 0.1), &e(2.0, 0.5, 0.1)) < 1e-12
        );
        // A centre 0.2 mm off the chord, and a half turn of the angle (the same ellipse).
        let off = Ellipse { center_mm: [1.0, 1.2], ..e(1.0, 0.4, 0.1 + std::f64::consts::PI) };
        assert!(
            (midpoint_deviation_mm(&e(0.0, 0.3, 0.1), &off, &e(2.0, 0.5, 0.1)) - 0.2).abs() < 1e-9
        );
    }

    #[test]
    fn half_turns_unwrap_to_the_nearest() {
        let pi = std::f64::consts::PI;
        assert!((unwrap_half_turn(-pi + 0.1, 0.0) - 0.1).abs() < 1e-12);
        assert!((unwrap_half_turn(0.2, 3.0) - (0.2 + pi)).abs() < 1e-12);
    }
}
