//! The smooth brush path: a C2 curve through a stroke's samples, with pressure, tilt and
//! twist interpolated along it, queryable by arc length and by time (SPEC.md 4).
//!
//! Positions: a natural cubic spline parametrised by chord length through the distinct
//! sample positions, stored as one kurbo `CubicBez` per pair of consecutive samples (a sample
//! repeated at the same place gives a zero-length piece, so the pen may stand still while
//! pressure or tilt change). Attributes (pressure, tilt axis, unwrapped twist) use monotone
//! cubic Hermite interpolation (Fritsch-Carlson) over the same pieces: smooth, and never
//! overshooting the samples (pressure stays in 0..1). Time is linear within a piece, so it is
//! monotone along the path.

use kurbo::{CubicBez, ParamCurve, ParamCurveArclen, ParamCurveDeriv, Point};

use crate::input::{Stroke, Tilt};

/// Accuracy of arc-length computations, mm.
const ARCLEN_ACCURACY_MM: f64 = 1e-7;
/// Consecutive positions closer than this are one point of the spline, mm: a micrometre,
/// below any stylus's resolution. A repeated sample moved by round-off (or a few nm of
/// noise) would otherwise be a knot a hair's breadth from the last, and the natural spline
/// through it loops (a 10 nm move of one of the MyPaint fixture's duplicated samples made its
/// stroke 0.3 mm longer and turned its start round).
const SAME_POINT_MM: f64 = 1e-3;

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

/// Attribute values at one sample, interpolated with monotone cubics.
const ATTRS: usize = 5; // pressure, tilt axis x, y, z, twist

/// One piece of the path: from sample `i` to sample `i + 1`.
#[derive(Debug, Clone)]
struct Piece {
    curve: CubicBez,
    s0_mm: f64,
    s1_mm: f64,
    t0_s: f64,
    t1_s: f64,
    /// Tangent to report where the curve itself has no direction (stationary pen).
    fallback_tangent: [f64; 2],
}

/// Attribute values and their Hermite slopes (per unit of the piece parameter) at a sample:
/// piece `i` runs from sample `i` to sample `i + 1` (the last sample, for a one-sample path).
/// Kept per sample rather than at both ends of every piece: a long stroke's path is most of
/// what a streamed render holds besides its window.
#[derive(Debug, Clone)]
struct Knot {
    attrs: [f64; ATTRS],
    slopes: [f64; ATTRS],
}

/// A smooth path through one stroke.
#[derive(Debug, Clone)]
pub struct BrushPath {
    pieces: Vec<Piece>,
    knots: Vec<Knot>,
}

impl BrushPath {
    /// Builds the path. Samples with non-finite position or time are dropped, time is made
    /// non-decreasing and pressure is clamped to 0..1, so any stroke gives a usable path (an
    /// empty one gives a single zero-pressure pose at the origin).
    pub fn new(stroke: &Stroke) -> BrushPath {
        let samples = clean_samples(stroke);
        let points: Vec<Point> = samples.iter().map(|s| s.point).collect();
        let curves = spline_pieces(&points);
        let attrs: Vec<[f64; ATTRS]> = samples.iter().map(|s| s.attrs).collect();
        let slopes = monotone_slopes(&attrs);
        let mut pieces = Vec::with_capacity(curves.len());
        let mut s_mm = 0.0;
        for (i, curve) in curves.into_iter().enumerate() {
            let j = (i + 1).min(samples.len() - 1);
            let len = curve.arclen(ARCLEN_ACCURACY_MM);
            pieces.push(Piece {
                curve,
                s0_mm: s_mm,
                s1_mm: s_mm + len,
                t0_s: samples[i].t_s,
                t1_s: samples[j].t_s,
                fallback_tangent: [1.0, 0.0],
            });
            s_mm += len;
        }
        fill_fallback_tangents(&mut pieces);
        let knots =
            attrs.into_iter().zip(slopes).map(|(attrs, slopes)| Knot { attrs, slopes }).collect();
        BrushPath { pieces, knots }
    }

    /// The pose at parameter `u` of piece `idx`, at arc length `s_mm`.
    fn pose_on(&self, idx: usize, u: f64, s_mm: f64) -> PathPose {
        let last = self.knots.len().saturating_sub(1);
        let (a, b) = (&self.knots[idx.min(last)], &self.knots[(idx + 1).min(last)]);
        self.pieces[idx].pose(u, s_mm, a, b)
    }

    /// Total arc length, mm.
    pub fn length_mm(&self) -> f64 {
        self.pieces.last().map_or(0.0, |p| p.s1_mm)
    }

    /// Start and end time, s.
    pub fn time_range_s(&self) -> (f64, f64) {
        match (self.pieces.first(), self.pieces.last()) {
            (Some(a), Some(b)) => (a.t0_s, b.t1_s),
            _ => (0.0, 0.0),
        }
    }

    /// Pose at arc length `s_mm` (clamped to the path). Where the pen stood still at that arc
    /// length, the pose of the first time the path reaches it.
    pub fn pose_at_length(&self, s_mm: f64) -> PathPose {
        if self.pieces.is_empty() {
            return empty_pose();
        }
        let s = if s_mm.is_finite() { s_mm.clamp(0.0, self.length_mm()) } else { 0.0 };
        // First piece whose end reaches s and that has length (or the last piece).
        let mut idx = self.pieces.partition_point(|p| p.s1_mm < s);
        while idx + 1 < self.pieces.len() && self.pieces[idx].s1_mm <= self.pieces[idx].s0_mm {
            idx += 1;
        }
        let idx = idx.min(self.pieces.len() - 1);
        let piece = &self.pieces[idx];
        let local = s - piece.s0_mm;
        let u = if piece.s1_mm > piece.s0_mm {
            piece.curve.inv_arclen(local.max(0.0), ARCLEN_ACCURACY_MM).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.pose_on(idx, u, s)
    }

    /// Pose at time `t_s` (clamped to the path's time range). Where several samples share
    /// one time, the pose of the last of them.
    pub fn pose_at_time(&self, t_s: f64) -> PathPose {
        if self.pieces.is_empty() {
            return empty_pose();
        }
        let (t0, t1) = self.time_range_s();
        let t = if t_s.is_finite() { t_s.clamp(t0, t1) } else { t0 };
        let idx = self.pieces.partition_point(|p| p.t1_s <= t).min(self.pieces.len() - 1);
        let piece = &self.pieces[idx];
        let u = if piece.t1_s > piece.t0_s {
            ((t - piece.t0_s) / (piece.t1_s - piece.t0_s)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let s = if piece.s1_mm > piece.s0_mm {
            (piece.s0_mm + piece.curve.subsegment(0.0..u).arclen(ARCLEN_ACCURACY_MM))
                .min(piece.s1_mm)
        } else {
            piece.s0_mm
        };
        self.pose_on(idx, u, s)
    }

    /// The spline's pieces as kurbo cubics (one per pair of consecutive samples; zero-length
    /// pieces where the pen stood still).
    pub fn curves(&self) -> impl Iterator<Item = &CubicBez> + '_ {
        self.pieces.iter().map(|p| &p.curve)
    }
}

impl Piece {
    /// The pose at parameter `u`, with the attributes of the knots at its ends.
    fn pose(&self, u: f64, s_mm: f64, start: &Knot, end: &Knot) -> PathPose {
        let p = self.curve.eval(u);
        let d = self.curve.deriv().eval(u).to_vec2();
        let len = d.hypot();
        let tangent = if len > 1e-12 { [d.x / len, d.y / len] } else { self.fallback_tangent };
        let t_s = self.t0_s + (self.t1_s - self.t0_s) * u;
        let mut a = [0.0; ATTRS];
        for (k, value) in a.iter_mut().enumerate() {
            *value = hermite(start.attrs[k], end.attrs[k], start.slopes[k], end.slopes[k], u);
        }
        PathPose {
            s_mm,
            t_s,
            position_mm: [p.x, p.y],
            tangent,
            pressure: a[0].clamp(0.0, 1.0),
            tilt: tilt_from_axis([a[1], a[2], a[3]]),
            twist_rad: a[4],
        }
    }
}

struct CleanSample {
    point: Point,
    t_s: f64,
    attrs: [f64; ATTRS],
}

fn clean_samples(stroke: &Stroke) -> Vec<CleanSample> {
    let mut out: Vec<CleanSample> = Vec::with_capacity(stroke.samples.len());
    let mut last_twist: Option<f64> = None;
    for s in &stroke.samples {
        if !(s.x_mm.is_finite() && s.y_mm.is_finite() && s.t_s.is_finite()) {
            continue;
        }
        let t_s = out.last().map_or(s.t_s, |prev| s.t_s.max(prev.t_s));
        let pressure = if s.pressure.is_finite() { s.pressure.clamp(0.0, 1.0) } else { 0.0 };
        let tilt = if s.tilt.altitude_rad.is_finite() && s.tilt.azimuth_rad.is_finite() {
            s.tilt
        } else {
            Tilt::VERTICAL
        };
        let axis = tilt.axis();
        // Unwrap twist so interpolation takes the short way round.
        let raw_twist = if s.twist_rad.is_finite() { s.twist_rad } else { 0.0 };
        let twist = match last_twist {
            Some(prev) => {
                let tau = std::f64::consts::TAU;
                prev + (raw_twist - prev + std::f64::consts::PI).rem_euclid(tau)
                    - std::f64::consts::PI
            }
            None => raw_twist,
        };
        last_twist = Some(twist);
        let point = Point::new(s.x_mm, s.y_mm);
        out.push(CleanSample { point, t_s, attrs: [pressure, axis[0], axis[1], axis[2], twist] });
    }
    if out.is_empty() {
        out.push(CleanSample { point: Point::ORIGIN, t_s: 0.0, attrs: [0.0, 0.0, 0.0, 1.0, 0.0] });
    }
    out
}

/// One cubic per pair of consecutive points (a single point gives one degenerate cubic):
/// a natural cubic spline, chord-length parametrised, through the distinct points.
fn spline_pieces(points: &[Point]) -> Vec<CubicBez> {
    if points.len() == 1 {
        let p = points[0];
        return vec![CubicBez::new(p, p, p, p)];
    }
    // Distinct knots and, per input point, which knot it is.
    let mut knots: Vec<Point> = vec![points[0]];
    let mut knot_of = vec![0usize];
    for &p in &points[1..] {
        let last = knots[knots.len() - 1];
        if (p - last).hypot() > SAME_POINT_MM {
            knots.push(p);
        }
        knot_of.push(knots.len() - 1);
    }
    let derivs = natural_spline_derivatives(&knots);
    let mut pieces = Vec::with_capacity(points.len() - 1);
    for i in 0..points.len() - 1 {
        let (a, b) = (knot_of[i], knot_of[i + 1]);
        if a == b {
            let p = knots[a];
            pieces.push(CubicBez::new(p, p, p, p));
            continue;
        }
        let (p0, p1) = (knots[a], knots[b]);
        let h = (p1 - p0).hypot();
        let c0 = p0 + derivs[a] * (h / 3.0);
        let c1 = p1 - derivs[b] * (h / 3.0);
        pieces.push(CubicBez::new(p0, c0, c1, p1));
    }
    pieces
}

/// First derivatives (d position / d chord length) at the knots of the natural cubic spline:
/// second derivative zero at both ends, continuous second derivative at every interior knot.
fn natural_spline_derivatives(knots: &[Point]) -> Vec<kurbo::Vec2> {
    let n = knots.len();
    if n == 1 {
        return vec![kurbo::Vec2::new(1.0, 0.0)];
    }
    let h: Vec<f64> = knots.windows(2).map(|w| (w[1] - w[0]).hypot()).collect();
    // Tridiagonal system in the derivatives D_i (standard form of the C2 conditions):
    // end:      2 D_0 + D_1 = 3 (P_1 - P_0) / h_0
    // interior: h_i D_{i-1} + 2 (h_{i-1} + h_i) D_i + h_{i-1} D_{i+1}
    //             = 3 (h_i (P_i - P_{i-1}) / h_{i-1} + h_{i-1} (P_{i+1} - P_i) / h_i)
    // end:      D_{n-2} + 2 D_{n-1} = 3 (P_{n-1} - P_{n-2}) / h_{n-2}
    let mut lower = vec![0.0; n];
    let mut diag = vec![0.0; n];
    let mut upper = vec![0.0; n];
    let mut rhs = vec![kurbo::Vec2::ZERO; n];
    diag[0] = 2.0;
    upper[0] = 1.0;
    rhs[0] = (knots[1] - knots[0]) * (3.0 / h[0]);
    for i in 1..n - 1 {
        lower[i] = h[i];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        upper[i] = h[i - 1];
        rhs[i] = ((knots[i] - knots[i - 1]) * (h[i] / h[i - 1])
            + (knots[i + 1] - knots[i]) * (h[i - 1] / h[i]))
            * 3.0;
    }
    lower[n - 1] = 1.0;
    diag[n - 1] = 2.0;
    rhs[n - 1] = (knots[n - 1] - knots[n - 2]) * (3.0 / h[n - 2]);
    // Thomas algorithm; the matrix is strictly diagonally dominant, so no pivoting.
    for i in 1..n {
        let w = lower[i] / diag[i - 1];
        diag[i] -= w * upper[i - 1];
        let prev = rhs[i - 1];
        rhs[i] -= prev * w;
    }
    let mut d = vec![kurbo::Vec2::ZERO; n];
    d[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        d[i] = (rhs[i] - d[i + 1] * upper[i]) / diag[i];
    }
    d
}

/// Fritsch-Carlson slopes over a uniform sample index (one unit per piece): monotone data
/// stays monotone, flat stretches stay flat.
fn monotone_slopes(values: &[[f64; ATTRS]]) -> Vec<[f64; ATTRS]> {
    let n = values.len();
    let mut slopes = vec![[0.0; ATTRS]; n];
    if n < 2 {
        return slopes;
    }
    for k in 0..ATTRS {
        let delta: Vec<f64> = values.windows(2).map(|w| w[1][k] - w[0][k]).collect();
        slopes[0][k] = delta[0];
        slopes[n - 1][k] = delta[n - 2];
        for i in 1..n - 1 {
            let (a, b) = (delta[i - 1], delta[i]);
            slopes[i][k] = if a * b <= 0.0 { 0.0 } else { 2.0 * a * b / (a + b) };
        }
        // Harmonic mean keeps interior slopes within 2x each neighbour's secant; the ends
        // need the same limit.
        for (i, d) in [(0, delta[0]), (n - 1, delta[n - 2])] {
            if d == 0.0 {
                slopes[i][k] = 0.0;
            }
        }
    }
    slopes
}

fn hermite(p0: f64, p1: f64, m0: f64, m1: f64, u: f64) -> f64 {
    let u2 = u * u;
    let u3 = u2 * u;
    (2.0 * u3 - 3.0 * u2 + 1.0) * p0
        + (u3 - 2.0 * u2 + u) * m0
        + (-2.0 * u3 + 3.0 * u2) * p1
        + (u3 - u2) * m1
}

fn tilt_from_axis(axis: [f64; 3]) -> Tilt {
    let horizontal = axis[0].hypot(axis[1]);
    let z = axis[2].max(0.0);
    if horizontal < 1e-12 {
        return Tilt::VERTICAL;
    }
    Tilt { altitude_rad: z.atan2(horizontal), azimuth_rad: axis[1].atan2(axis[0]) }
}

fn fill_fallback_tangents(pieces: &mut [Piece]) {
    let tangent_of = |c: &CubicBez, u: f64| -> Option<[f64; 2]> {
        let d = c.deriv().eval(u).to_vec2();
        let len = d.hypot();
        (len > 1e-12).then(|| [d.x / len, d.y / len])
    };
    // Forward: a stationary piece keeps the direction the pen came from...
    let mut last: Option<[f64; 2]> = None;
    let mut missing = Vec::new();
    for (i, p) in pieces.iter_mut().enumerate() {
        if p.s1_mm > p.s0_mm {
            last = tangent_of(&p.curve, 1.0).or(last);
        } else if let Some(t) = last {
            p.fallback_tangent = t;
        } else {
            missing.push(i);
        }
    }
    // ...and before the first motion, the direction it is about to take.
    if let Some(first) = pieces.iter().find(|p| p.s1_mm > p.s0_mm) {
        if let Some(t) = tangent_of(&first.curve, 0.0) {
            for i in missing {
                pieces[i].fallback_tangent = t;
            }
        }
    }
}

fn empty_pose() -> PathPose {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::Sample;

    fn sample(t: f64, x: f64, y: f64, p: f64) -> Sample {
        Sample { t_s: t, x_mm: x, y_mm: y, pressure: p, tilt: Tilt::VERTICAL, twist_rad: 0.0 }
    }

    fn circle_stroke(n: usize, r: f64) -> Stroke {
        let samples = (0..=n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                sample(i as f64 * 0.01, r * a.cos(), r * a.sin(), 0.5)
            })
            .collect();
        Stroke { samples }
    }

    fn wavy_stroke() -> Stroke {
        let samples = (0..12)
            .map(|i| {
                let x = i as f64 * 2.0 + if i % 3 == 0 { 0.7 } else { 0.0 };
                sample(i as f64 * 0.02, x, (i as f64 * 0.9).sin() * 3.0, i as f64 / 11.0)
            })
            .collect();
        Stroke { samples }
    }

    #[test]
    fn passes_through_every_sample() {
        let stroke = wavy_stroke();
        let path = BrushPath::new(&stroke);
        for (i, s) in stroke.samples.iter().enumerate() {
            let pose = path.pose_at_time(s.t_s);
            let err = (pose.position_mm[0] - s.x_mm).hypot(pose.position_mm[1] - s.y_mm);
            assert!(err < 1e-9, "sample {i} off by {err} mm");
            assert!((pose.pressure - s.pressure).abs() < 1e-12);
            // The same point reached by arc length.
            let by_len = path.pose_at_length(pose.s_mm);
            let err = (by_len.position_mm[0] - s.x_mm).hypot(by_len.position_mm[1] - s.y_mm);
            assert!(err < 1e-5, "sample {i} by arc length off by {err} mm");
        }
    }

    #[test]
    fn second_derivative_is_continuous_at_the_knots() {
        let path = BrushPath::new(&wavy_stroke());
        let pieces = &path.pieces;
        for w in pieces.windows(2) {
            let (a, b) = (&w[0].curve, &w[1].curve);
            let ha = (a.p3 - a.p0).hypot();
            let hb = (b.p3 - b.p0).hypot();
            // d/du of a piece is (d/dλ)/h; second derivative divides by h^2.
            let da = a.deriv().eval(1.0).to_vec2() / ha;
            let db = b.deriv().eval(0.0).to_vec2() / hb;
            let dda = (a.p3.to_vec2() - a.p2.to_vec2() * 2.0 + a.p1.to_vec2()) * 6.0 / (ha * ha);
            let ddb = (b.p0.to_vec2() - b.p1.to_vec2() * 2.0 + b.p2.to_vec2()) * 6.0 / (hb * hb);
            assert!((da - db).hypot() < 1e-9, "first derivative jumps by {}", (da - db).hypot());
            assert!(
                (dda - ddb).hypot() < 1e-8,
                "second derivative jumps by {}",
                (dda - ddb).hypot()
            );
        }
        // Natural end conditions.
        let first = &pieces[0].curve;
        let dd0 = first.p0.to_vec2() - first.p1.to_vec2() * 2.0 + first.p2.to_vec2();
        assert!(dd0.hypot() < 1e-9);
    }

    #[test]
    fn straight_line_arc_length_is_its_length() {
        let stroke = Stroke {
            samples: (0..5)
                .map(|i| sample(i as f64 * 0.1, i as f64 * 3.0, i as f64 * 4.0, 0.5))
                .collect(),
        };
        let path = BrushPath::new(&stroke);
        assert!((path.length_mm() - 20.0).abs() < 1e-9, "{}", path.length_mm());
        let mid = path.pose_at_length(10.0);
        assert!((mid.position_mm[0] - 6.0).abs() < 1e-6 && (mid.position_mm[1] - 8.0).abs() < 1e-6);
        assert!((mid.tangent[0] - 0.6).abs() < 1e-9 && (mid.tangent[1] - 0.8).abs() < 1e-9);
        assert!((mid.t_s - 0.2).abs() < 1e-9);
    }

    #[test]
    fn circle_like_input_has_the_circumference() {
        let path = BrushPath::new(&circle_stroke(64, 10.0));
        let exact = std::f64::consts::TAU * 10.0;
        // Natural ends bend the first and last piece a little; 64 samples keep it within 0.01%.
        let rel = (path.length_mm() - exact).abs() / exact;
        assert!(rel < 1e-4, "length {} vs {exact}", path.length_mm());
        // Points at arc length stay on the circle.
        for k in 1..20 {
            let p = path.pose_at_length(k as f64 * 3.0).position_mm;
            assert!((p[0].hypot(p[1]) - 10.0).abs() < 2e-3);
        }
    }

    #[test]
    fn time_and_arc_length_are_monotone() {
        let path = BrushPath::new(&wavy_stroke());
        let (t0, t1) = path.time_range_s();
        let mut last = path.pose_at_time(t0);
        for k in 1..=200 {
            let pose = path.pose_at_time(t0 + (t1 - t0) * k as f64 / 200.0);
            assert!(pose.s_mm >= last.s_mm - 1e-9 && pose.t_s >= last.t_s);
            last = pose;
        }
        assert!((last.s_mm - path.length_mm()).abs() < 1e-6);
        let mut last_t = t0;
        for k in 0..=200 {
            let pose = path.pose_at_length(path.length_mm() * k as f64 / 200.0);
            assert!(pose.t_s >= last_t - 1e-12);
            last_t = pose.t_s;
        }
    }

    #[test]
    fn duplicates_one_and_two_samples() {
        let one = BrushPath::new(&Stroke { samples: vec![sample(1.0, 2.0, 3.0, 0.4)] });
        assert_eq!(one.length_mm(), 0.0);
        assert_eq!(one.time_range_s(), (1.0, 1.0));
        let p = one.pose_at_length(5.0);
        assert_eq!((p.position_mm, p.pressure, p.tangent), ([2.0, 3.0], 0.4, [1.0, 0.0]));

        let two = BrushPath::new(&Stroke {
            samples: vec![sample(0.0, 0.0, 0.0, 0.2), sample(1.0, 0.0, 5.0, 0.8)],
        });
        assert!((two.length_mm() - 5.0).abs() < 1e-12);
        let mid = two.pose_at_time(0.5);
        assert!((mid.position_mm[1] - 2.5).abs() < 1e-9 && (mid.pressure - 0.5).abs() < 1e-9);
        assert_eq!(mid.tangent, [0.0, 1.0]);

        // Pen standing still while pressure rises: zero-length piece, pressure by time.
        let still = BrushPath::new(&Stroke {
            samples: vec![
                sample(0.0, 0.0, 0.0, 0.1),
                sample(0.1, 4.0, 0.0, 0.2),
                sample(0.2, 4.0, 0.0, 0.6),
                sample(0.2, 4.0, 0.0, 0.6),
                sample(0.3, 8.0, 0.0, 0.6),
            ],
        });
        assert!((still.length_mm() - 8.0).abs() < 1e-9);
        let p = still.pose_at_time(0.15);
        assert!((p.position_mm[0] - 4.0).abs() < 1e-12 && (p.s_mm - 4.0).abs() < 1e-9);
        assert!(p.pressure > 0.2 && p.pressure < 0.6);
        assert_eq!(p.tangent, [1.0, 0.0]);
        assert!(still.pose_at_length(4.0).t_s <= 0.1 + 1e-9);
        for k in 0..=100 {
            let pose = still.pose_at_length(8.0 * k as f64 / 100.0);
            assert!(pose.position_mm.iter().all(|v| v.is_finite()));
        }
    }

    #[test]
    fn bad_values_are_dropped_or_clamped() {
        let mut s = wavy_stroke();
        s.samples[3].x_mm = f64::NAN;
        s.samples[5].pressure = 7.0;
        s.samples[6].t_s = -1.0;
        let path = BrushPath::new(&s);
        assert_eq!(path.pieces.len(), s.samples.len() - 2);
        let (t0, t1) = path.time_range_s();
        for k in 0..=50 {
            let pose = path.pose_at_time(t0 + (t1 - t0) * k as f64 / 50.0);
            assert!((0.0..=1.0).contains(&pose.pressure));
            assert!(pose.position_mm.iter().all(|v| v.is_finite()));
        }
        let empty = BrushPath::new(&Stroke::default());
        assert_eq!(empty.pose_at_time(3.0).pressure, 0.0);
    }

    #[test]
    fn tilt_and_twist_interpolate_the_short_way() {
        let mut s =
            Stroke { samples: vec![sample(0.0, 0.0, 0.0, 0.5), sample(1.0, 10.0, 0.0, 0.5)] };
        s.samples[0].twist_rad = 3.0;
        s.samples[1].twist_rad = -3.0; // 0.28 rad further on, the short way
        s.samples[0].tilt = Tilt { altitude_rad: 1.0, azimuth_rad: 0.3 };
        s.samples[1].tilt = Tilt { altitude_rad: 1.0, azimuth_rad: 0.3 };
        let path = BrushPath::new(&s);
        let mid = path.pose_at_time(0.5);
        let expected = 3.0 + (std::f64::consts::TAU - 6.0) / 2.0;
        assert!((mid.twist_rad - expected).abs() < 1e-9, "{}", mid.twist_rad);
        assert!((mid.tilt.altitude_rad - 1.0).abs() < 1e-12);
        assert!((mid.tilt.azimuth_rad - 0.3).abs() < 1e-12);
    }
}
