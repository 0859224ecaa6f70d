//! Contact ellipses and the exact boundary pieces the sweeps are built from.
//!
//! Convention used throughout `vector`: a normal angle `theta` gives the unit normal
//! `n = (cos theta, sin theta)` in document coordinates, and boundaries are traversed with
//! `theta` increasing. That is a positive (shoelace area > 0) orientation; on a y-down page it
//! looks clockwise, which does not matter for nonzero fill as long as every piece agrees.

use kurbo::{Arc, BezPath, Point, Vec2};

use super::trig::{atan2, sin_cos};
use crate::stroke::ContactPose;

/// Smallest half axis accepted, mm: keeps degenerate poses finite.
const MIN_RADIUS_MM: f64 = 1e-9;

/// An ellipse: centre, unit major axis `u`, half axes `a` (along `u`) and `b`, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    pub center: Point,
    pub u: Vec2,
    pub a: f64,
    pub b: f64,
}

impl Ellipse {
    /// The pose's ellipse, or None for a pose with non-finite numbers.
    pub fn from_pose(pose: &ContactPose) -> Option<Ellipse> {
        let [x, y] = pose.center_mm;
        let [ra, rb] = pose.radii_mm;
        let all_finite = [x, y, ra, rb, pose.angle_rad].iter().all(|v| v.is_finite());
        if !all_finite {
            return None;
        }
        let b = rb.abs().min(ra.abs()).max(MIN_RADIUS_MM);
        let a = rb.abs().max(ra.abs()).max(b);
        // Keep `a` along `angle_rad` even if the radii came swapped.
        let angle = if ra.abs() >= rb.abs() {
            pose.angle_rad
        } else {
            pose.angle_rad + std::f64::consts::FRAC_PI_2
        };
        Some(Ellipse { center: Point::new(x, y), u: Vec2::new(angle.cos(), angle.sin()), a, b })
    }

    /// The minor axis direction, `u` turned by +90 degrees.
    pub fn v(&self) -> Vec2 {
        Vec2::new(-self.u.y, self.u.x)
    }

    /// `sqrt(a^2 (u.n)^2 + b^2 (v.n)^2)`: the support of the centred ellipse.
    pub fn radial_support(&self, n: Vec2) -> f64 {
        let nu = self.u.dot(n);
        let nv = self.v().dot(n);
        (self.a * self.a * nu * nu + self.b * self.b * nv * nv).sqrt()
    }

    /// Support function `h(n) = c.n + sqrt(a^2 (u.n)^2 + b^2 (v.n)^2)`.
    pub fn support(&self, n: Vec2) -> f64 {
        self.center.to_vec2().dot(n) + self.radial_support(n)
    }

    /// The boundary point whose outward normal is `n` (unit):
    /// `c + (a^2 (u.n) u + b^2 (v.n) v) / sqrt(a^2 (u.n)^2 + b^2 (v.n)^2)`.
    pub fn support_point(&self, n: Vec2) -> Point {
        let v = self.v();
        let (nu, nv) = (self.u.dot(n), v.dot(n));
        let (a2, b2) = (self.a * self.a, self.b * self.b);
        let s = (a2 * nu * nu + b2 * nv * nv).sqrt();
        self.center + (self.u * (a2 * nu) + v * (b2 * nv)) / s
    }

    /// Ellipse parameter `phi` (point `c + a cos(phi) u + b sin(phi) v`) of the boundary point
    /// with outward normal `n`.
    pub fn phi_of_normal(&self, n: Vec2) -> f64 {
        atan2(self.b * self.v().dot(n), self.a * self.u.dot(n))
    }

    pub fn point_at(&self, phi: f64) -> Point {
        let (s, c) = sin_cos(phi);
        self.center + self.u * (self.a * c) + self.v() * (self.b * s)
    }

    /// d point / d phi.
    pub fn deriv_at(&self, phi: f64) -> Vec2 {
        let (s, c) = sin_cos(phi);
        self.u * (-self.a * s) + self.v() * (self.b * c)
    }

    /// Rotation of the major axis, rad.
    pub fn angle(&self) -> f64 {
        atan2(self.u.y, self.u.x)
    }
}

/// Unit normal of angle `theta`.
pub fn normal(theta: f64) -> Vec2 {
    let (s, c) = sin_cos(theta);
    Vec2::new(c, s)
}

/// `x` wrapped into (-pi, pi].
pub fn wrap_pi(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let y = x + PI;
    // `rem_euclid` calls fmod; on [0, 2 pi) it is the identity (fmod is exact), which covers
    // most differences of two angles in (-pi, pi].
    let r = if (0.0..TAU).contains(&y) { y - PI } else { y.rem_euclid(TAU) - PI };
    if r <= -PI {
        r + TAU
    } else {
        r
    }
}

/// One exact piece of a boundary chain: a straight segment or an elliptic arc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Seg {
    Line(Point, Point),
    /// Arc of `e` from parameter `phi0` through the signed sweep `dphi` (rad).
    Arc {
        e: Ellipse,
        phi0: f64,
        dphi: f64,
    },
}

impl Seg {
    /// The arc of `e` from normal angle `theta0` through the signed normal-angle sweep
    /// `dtheta` (any number of turns).
    pub fn arc_by_normals(e: Ellipse, theta0: f64, dtheta: f64) -> Seg {
        Seg::arc_from_normal(e, theta0, normal(theta0), dtheta)
    }

    /// [`Seg::arc_by_normals`] with `n0 = normal(theta0)` already at hand.
    pub fn arc_from_normal(e: Ellipse, theta0: f64, n0: Vec2, dtheta: f64) -> Seg {
        let phi0 = e.phi_of_normal(n0);
        let phi1 = e.phi_of_normal(normal(theta0 + dtheta));
        // phi - theta stays within (-pi/2, pi/2) along the ellipse, so the parameter sweep is the
        // normal sweep corrected by less than pi.
        let dphi = dtheta + wrap_pi(phi1 - phi0 - dtheta);
        Seg::Arc { e, phi0, dphi }
    }

    pub fn eval(&self, t: f64) -> Point {
        match *self {
            Seg::Line(p0, p1) => p0.lerp(p1, t),
            Seg::Arc { e, phi0, dphi } => e.point_at(phi0 + dphi * t),
        }
    }

    /// `(self.eval(t), self.deriv(t))`, bit for bit, from one sine and cosine.
    pub fn eval_deriv(&self, t: f64) -> (Point, Vec2) {
        match *self {
            Seg::Line(p0, p1) => (p0.lerp(p1, t), p1 - p0),
            Seg::Arc { e, phi0, dphi } => {
                let (s, c) = sin_cos(phi0 + dphi * t);
                let v = e.v();
                let p = e.center + e.u * (e.a * c) + v * (e.b * s);
                (p, (e.u * (-e.a * s) + v * (e.b * c)) * dphi)
            }
        }
    }

    /// The points `self.eval(j / n)` for j = 0 to n (n >= 1): the first and the last as
    /// `eval` computes them, an arc's others by rotating the one before by the step's angle
    /// (one sine and cosine for the step instead of one a point). The rotation's rounding grows
    /// by about an ulp a step (a few 1e-13 of the arc's size after 4096 steps); lines are
    /// `eval`'s to the bit.
    pub fn uniform_points(&self, n: usize) -> UniformPoints {
        UniformPoints { seg: *self, n: n.max(1), j: 0, sc: (0.0, 1.0), step: None }
    }

    /// Segments [`Seg::append_to`] writes at `accuracy_mm`, without writing them: kurbo's arc
    /// subdivision count (`Arc::append_iter`), the same expression.
    pub fn appended_segments(&self, accuracy_mm: f64) -> u64 {
        match *self {
            Seg::Line(..) => 1,
            Seg::Arc { e, dphi, .. } => {
                let scaled_err = e.a.max(e.b) / accuracy_mm;
                let n_err = (1.1163 * scaled_err).powf(1.0 / 6.0).max(3.999_999);
                (n_err * dphi.abs() * (1.0 / (2.0 * std::f64::consts::PI))).ceil() as u64
            }
        }
    }

    /// d point / d t.
    pub fn deriv(&self, t: f64) -> Vec2 {
        match *self {
            Seg::Line(p0, p1) => p1 - p0,
            Seg::Arc { e, phi0, dphi } => e.deriv_at(phi0 + dphi * t) * dphi,
        }
    }

    pub fn start(&self) -> Point {
        match *self {
            Seg::Line(p0, _) => p0,
            Seg::Arc { .. } => self.eval(0.0),
        }
    }

    pub fn end(&self) -> Point {
        match *self {
            Seg::Line(_, p1) => p1,
            Seg::Arc { .. } => self.eval(1.0),
        }
    }

    /// Length, mm (arcs by an 8-point midpoint rule: ample for parametrizing a chain).
    pub fn length(&self) -> f64 {
        match *self {
            Seg::Line(p0, p1) => (p1 - p0).hypot(),
            Seg::Arc { e, phi0, dphi } => {
                // Midpoint rule over N pieces of the speed |d point / d phi| =
                // sqrt(a^2 sin^2 + b^2 cos^2) (the axes are orthonormal), the angles stepped
                // by rotation: two sin_cos calls instead of N.
                const N: usize = 8;
                let h = dphi / N as f64;
                let (mut s, mut c) = sin_cos(phi0 + 0.5 * h);
                let (sh, ch) = sin_cos(h);
                let (a2, b2) = (e.a * e.a, e.b * e.b);
                let mut sum = 0.0;
                for _ in 0..N {
                    sum += (a2 * s * s + b2 * c * c).sqrt();
                    (s, c) = (s * ch + c * sh, c * ch - s * sh);
                }
                sum * h.abs()
            }
        }
    }

    /// The piece between local parameters `t0 < t1`.
    pub fn sub(&self, t0: f64, t1: f64) -> Seg {
        match *self {
            Seg::Line(..) => Seg::Line(self.eval(t0), self.eval(t1)),
            Seg::Arc { e, phi0, dphi } => {
                Seg::Arc { e, phi0: phi0 + dphi * t0, dphi: dphi * (t1 - t0) }
            }
        }
    }

    /// The piece moved by `d`.
    pub fn translated(&self, d: Vec2) -> Seg {
        match *self {
            Seg::Line(p0, p1) => Seg::Line(p0 + d, p1 + d),
            Seg::Arc { e, phi0, dphi } => {
                Seg::Arc { e: Ellipse { center: e.center + d, ..e }, phi0, dphi }
            }
        }
    }

    /// Absolute tangent turning along the piece, rad.
    pub fn turning(&self) -> f64 {
        match *self {
            Seg::Line(..) => 0.0,
            Seg::Arc { e, phi0, dphi } => {
                // Normal angle in the ellipse frame; it stays within pi/2 of phi.
                let theta = |phi: f64| {
                    let (s, c) = sin_cos(phi);
                    atan2(s / e.b, c / e.a)
                };
                (dphi + wrap_pi(theta(phi0 + dphi) - theta(phi0) - dphi)).abs()
            }
        }
    }

    /// Arcs traversed against the positive orientation (fishtails and turn-back loops).
    pub fn is_reversed_arc(&self) -> bool {
        matches!(*self, Seg::Arc { dphi, .. } if dphi < 0.0)
    }

    /// Appends this piece to `path` (which must already be at `self.start()`); arcs become
    /// cubics within `accuracy_mm`.
    pub fn append_to(&self, path: &mut BezPath, accuracy_mm: f64) {
        match *self {
            Seg::Line(_, p1) => path.line_to(p1),
            Seg::Arc { e, phi0, dphi } => {
                let arc = Arc {
                    center: e.center,
                    radii: Vec2::new(e.a, e.b),
                    start_angle: phi0,
                    sweep_angle: dphi,
                    x_rotation: e.angle(),
                };
                for el in arc.append_iter(accuracy_mm) {
                    path.push(el);
                }
            }
        }
    }
}

/// [`Seg::uniform_points`].
pub struct UniformPoints {
    seg: Seg,
    n: usize,
    j: usize,
    /// Sine and cosine of the ellipse parameter at the point before (arcs).
    sc: (f64, f64),
    /// Of the step, once a point inside is asked for.
    step: Option<(f64, f64)>,
}

impl Iterator for UniformPoints {
    type Item = Point;

    fn next(&mut self) -> Option<Point> {
        let (j, n) = (self.j, self.n);
        if j > n {
            return None;
        }
        self.j += 1;
        let Seg::Arc { e, phi0, dphi } = self.seg else {
            return Some(self.seg.eval(j as f64 / n as f64));
        };
        // The ends as `eval` computes them (`phi0 + dphi * t`), to the bit.
        let (s, c) = if j == 0 {
            sin_cos(phi0 + dphi * 0.0)
        } else if j == n {
            sin_cos(phi0 + dphi * 1.0)
        } else {
            let (sh, ch) = *self.step.get_or_insert_with(|| sin_cos(dphi / n as f64));
            let (s, c) = self.sc;
            (s * ch + c * sh, c * ch - s * sh)
        };
        self.sc = (s, c);
        Some(e.center + e.u * (e.a * c) + e.v() * (e.b * s))
    }
}

/// Segments [`append_chain`] writes for `chain` at `accuracy_mm`.
pub fn chain_segments(chain: &[Seg], accuracy_mm: f64) -> u64 {
    chain.iter().map(|s| s.appended_segments(accuracy_mm)).sum()
}

/// Appends a closed chain of pieces to `path` as one subpath.
pub fn append_chain(chain: &[Seg], path: &mut BezPath, accuracy_mm: f64) {
    let Some(first) = chain.first() else {
        return;
    };
    path.move_to(first.start());
    for seg in chain {
        seg.append_to(path, accuracy_mm);
    }
    path.close_path();
}

/// A random ellipse for the randomized tests: any orientation, half axes 0.001 to 2 mm, its
/// centre's coordinates uniform in `centre_mm` (from `r`, uniform in [0, 1)).
#[cfg(test)]
pub(crate) fn random_ellipse(r: &mut impl FnMut() -> f64, centre_mm: (f64, f64)) -> Ellipse {
    let angle = (r() - 0.5) * 20.0;
    let (ra, rb) = (1e-3 + 2.0 * r(), 1e-3 + 2.0 * r());
    let (lo, hi) = centre_mm;
    let mut coordinate = || lo + (hi - lo) * r();
    Ellipse {
        center: Point::new(coordinate(), coordinate()),
        u: Vec2::new(angle.cos(), angle.sin()),
        a: ra.max(rb),
        b: ra.min(rb),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::SplitMix64;
    use std::f64::consts::PI;

    fn ellipse() -> Ellipse {
        Ellipse::from_pose(&ContactPose {
            t_s: 0.0,
            stamp: 0,
            center_mm: [1.0, 2.0],
            radii_mm: [3.0, 1.0],
            angle_rad: 0.5,
        })
        .unwrap()
    }

    /// The fast path is bit-for-bit the `rem_euclid` formula.
    #[test]
    fn wrap_pi_is_the_rem_euclid_formula() {
        let reference = |x: f64| {
            let r = (x + PI).rem_euclid(2.0 * PI) - PI;
            if r <= -PI {
                r + 2.0 * PI
            } else {
                r
            }
        };
        let mut rng = SplitMix64::new(1);
        let mut xs = vec![0.0, -0.0, PI, -PI, 2.0 * PI, -2.0 * PI, 3.0 * PI, 1e-300, -1e-300];
        for _ in 0..100_000 {
            xs.push((rng.next_f64() - 0.5) * 30.0);
        }
        for x in xs {
            assert_eq!(wrap_pi(x).to_bits(), reference(x).to_bits(), "{x}");
        }
    }

    /// Random pieces: `eval_deriv` is `eval` and `deriv` to the bit, and `appended_segments`
    /// counts what `append_to` writes.
    #[test]
    fn eval_deriv_and_segment_count_agree_with_the_pieces() {
        let mut rng = SplitMix64::new(5);
        let mut r = || rng.next_f64();
        for case in 0..20_000 {
            let e = random_ellipse(&mut r, (0.0, 200.0));
            let seg = if case % 5 == 0 {
                Seg::Line(Point::new(r(), r()), Point::new(r(), r()))
            } else {
                let dphi = if case % 7 == 0 { 0.0 } else { (r() - 0.5) * 4.0 * PI };
                Seg::Arc { e, phi0: (r() - 0.5) * 20.0, dphi }
            };
            let t = r();
            let (p, d) = seg.eval_deriv(t);
            assert_eq!((p, d), (seg.eval(t), seg.deriv(t)), "{seg:?} at {t}");
            let accuracy = [1e-4, 1e-3, 0.01, 0.1][case % 4];
            let mut path = BezPath::new();
            path.move_to(seg.start());
            seg.append_to(&mut path, accuracy);
            assert_eq!(
                seg.appended_segments(accuracy),
                path.elements().len() as u64 - 1,
                "{seg:?} at {accuracy}"
            );
        }
    }

    /// Random arcs (up to several turns, up to 4096 steps) and lines: every uniform point
    /// within 8 (n + 1) ulps plus 1e-14 (eval's own rounding of the angle) of the arc's size
    /// (centre offset plus major half axis) of `eval`'s, the ends and lines `eval`'s exactly.
    #[test]
    fn uniform_points_follow_eval() {
        let mut rng = SplitMix64::new(29);
        let mut r = || rng.next_f64();
        for case in 0..3000 {
            let e = random_ellipse(&mut r, (0.0, 200.0));
            let seg = if case % 5 == 0 {
                Seg::Line(e.center, Point::new(r(), r()))
            } else {
                Seg::Arc { e, phi0: (r() - 0.5) * 20.0, dphi: (r() - 0.5) * 8.0 * PI }
            };
            let n = [1, 2, 7, 16, 256, 4096][case % 6];
            let points: Vec<Point> = seg.uniform_points(n).collect();
            assert_eq!(points.len(), n + 1);
            let size = e.center.to_vec2().hypot() + e.a;
            let bound = (8.0 * (n + 1) as f64 * f64::EPSILON + 1e-14) * size;
            for (j, p) in points.iter().enumerate() {
                let want = seg.eval(j as f64 / n as f64);
                assert!((*p - want).hypot() <= bound, "{seg:?} {j}/{n}: {p:?} {want:?}");
                if matches!(seg, Seg::Line(..)) || j == 0 || j == n {
                    assert_eq!(*p, want);
                }
            }
        }
    }

    #[test]
    fn support_point_attains_support_and_has_that_normal() {
        let e = ellipse();
        for k in 0..32 {
            let theta = k as f64 * PI / 16.0;
            let n = normal(theta);
            let p = e.support_point(n);
            assert!((p.to_vec2().dot(n) - e.support(n)).abs() < 1e-12);
            // The tangent at the support point is perpendicular to n.
            let d = e.deriv_at(e.phi_of_normal(n));
            assert!(d.dot(n).abs() < 1e-12 * d.hypot());
            // and turns positively: n x d > 0.
            assert!(n.cross(d) > 0.0);
        }
    }

    #[test]
    fn arc_by_normals_keeps_turns() {
        let e = ellipse();
        for &(t0, dt) in &[(0.3, 2.0 * PI), (1.0, -0.2), (-3.0, 4.0), (2.0, 0.0)] {
            let Seg::Arc { dphi, .. } = Seg::arc_by_normals(e, t0, dt) else { unreachable!() };
            assert!((dphi - dt).abs() < PI / 2.0, "{t0} {dt} {dphi}");
            let s = Seg::arc_by_normals(e, t0, dt);
            assert!((s.end() - e.support_point(normal(t0 + dt))).hypot() < 1e-12);
        }
    }

    #[test]
    fn swapped_radii_keep_major_along_angle() {
        let pose = ContactPose {
            t_s: 0.0,
            stamp: 0,
            center_mm: [0.0, 0.0],
            radii_mm: [1.0, 3.0],
            angle_rad: 0.0,
        };
        let e = Ellipse::from_pose(&pose).unwrap();
        assert_eq!(e.a, 3.0);
        assert!((e.point_at(0.0) - Point::new(0.0, 3.0)).hypot() < 1e-12);
    }
}
