//! Curve fitting of exact chains with kurbo, verified piece by piece.
//!
//! A closed chain is cut at its corners (tangent turning more than [`CORNER_RAD`]) and around
//! backward arcs (cusps; a smooth run of backward arcs is cut around as a whole), and each
//! smooth run of pieces is fitted by kurbo's `fit_to_cubic` under recursive halving (the
//! scheme of `fit_to_bezpath`, kept here so each cubic's source range is known). Every cubic
//! is then checked both ways against its source range: source samples to the cubic (kurbo
//! nearest) and cubic samples to the source (local search). A cubic that fails is split
//! again; below [`MAX_DEPTH`] halvings the exact pieces are written instead, so the output
//! never strays more than the tolerance from the exact chain.

use kurbo::{
    fit_to_cubic, BezPath, CubicBez, CurveFitSample, ParamCurve, ParamCurveDeriv, ParamCurveFit,
    PathEl, Point, Vec2,
};

use super::ellipse::{append_chain, chain_segments, Seg};
use super::segment_count;
use super::trig::{atan2, sin_cos};

/// Tangent turn (rad) at a joint beyond which the chain is cut instead of fitted across.
pub const CORNER_RAD: f64 = 0.3;
/// Chains whose exact form has at most this many segments are written exactly.
const SMALL_CHAIN_SEGMENTS: u64 = 8;
/// Ranges turning more than this (rad) are split without trying a cubic.
const MAX_CUBIC_TURN_RAD: f64 = 3.3;
/// Halvings before a range is written exactly.
const MAX_DEPTH: u32 = 12;

/// What fitting one chain produced.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FitReport {
    /// Ranges written as exact pieces because no verified cubic was found.
    pub exact_ranges: u64,
    /// Segments written as exact pieces (near cusps, where the boundary meets itself head-on).
    pub exact_segments: u64,
    /// Segments by cause (diagnostics): fitted at the tolerance, fitted finely where the
    /// boundary meets itself head-on, written exactly near cusps, written exactly because no
    /// cubic was found, the whole chain written exactly (small, or fewer than the fit).
    pub plain_segments: u64,
    pub head_on_segments: u64,
    pub cusp_segments: u64,
    pub fallback_segments: u64,
    pub raw_segments: u64,
    /// Runs of pieces fitted separately (a new cubic starts at each): plain, head-on.
    pub plain_runs: u64,
    pub head_on_runs: u64,
}

/// Sagitta allowed when flattening arcs for the verification, as a fraction of the fit
/// accuracy (the cubic-to-source check is made that much tighter).
const FLAT_SAGITTA_FRACTION: f64 = 0.05;
/// Spacing of verification samples along lines, in fit accuracies.
const LINE_SAMPLE_SPACING: f64 = 16.0;
/// Probing for the longest cubic stops once the bracket is within this fraction of it: 1/32
/// writes 1-4 % fewer segments than 1/8 (painting30sec 98532 -> 96783 with the default brush)
/// for 6-10 % more sweep time. (It once made perfect_freehand_withDuplicates at
/// --stamp-spacing 0.0625 run for more than 10 minutes: kurbo#602, patched in vendor/kurbo.)
const SEARCH_SLACK: f64 = 0.03125;
/// Pieces of the first probe from each knot, at least.
const MIN_FIRST_PROBE: usize = 8;

/// A tangent sample (point, tangent) at a piece's start or end, once computed.
type EndSample = Option<(Point, Vec2)>;

/// A smooth run of chain pieces, parametrized over [0, 1] by approximate arc length.
struct SmoothRun<'a> {
    segs: &'a [Seg],
    /// Parameter at the start of each piece, plus 1.0 at the end.
    knots: Vec<f64>,
    /// Tangent turning from the start to each knot, rad (absolute, summed).
    turning: Vec<f64>,
    /// kurbo's moment integrals (y dx, x y dx, y^2 dx) from the start to each knot, so that
    /// the integrals over any range are exact and O(1) however many pieces it spans.
    moments: Vec<[f64; 3]>,
    /// Each piece's own moment integrals (`piece_moments` over [0, 1]): a range from or to a
    /// knot, as every probe of the fit is, reads its end pieces' from here.
    piece_moments: Vec<[f64; 3]>,
    /// Each piece's [`ParamCurveFit::sample_pt_tangent`] at its start and end, once asked
    /// for: the fit samples every probe's ends, and probes share their start.
    end_samples: Vec<std::cell::Cell<[EndSample; 2]>>,
    /// Points on the run for the verification: each piece's start and interior samples (arcs
    /// flattened to a small sagitta, lines sampled every few tolerances), then the end.
    flat: Vec<Point>,
    /// Index in `flat` of each piece's start, plus the index of the end point.
    flat_at: Vec<usize>,
    /// Largest distance between the polyline `flat` and the pieces, mm.
    flat_sagitta: f64,
    /// The piece [`SmoothRun::locate`] found last: kurbo samples a range in increasing
    /// order, so the next answer is usually at or just after it.
    hint: std::cell::Cell<usize>,
}

impl<'a> SmoothRun<'a> {
    /// `joints[k]` is [`joint_turn`] of pieces k-1 and k (`joints[0]` is not read), and
    /// `turnings[k]` is piece k's [`Seg::turning`]: the chain computes each once for its cuts
    /// and the head-on marks, and hands the run its stretch.
    fn new(
        segs: &'a [Seg],
        lengths: &[f64],
        joints: &[f64],
        turnings: &[f64],
        accuracy: f64,
    ) -> SmoothRun<'a> {
        let total: f64 = lengths.iter().sum();
        let mut knots = Vec::with_capacity(segs.len() + 1);
        let mut acc = 0.0;
        for l in lengths {
            knots.push(acc / total);
            acc += l;
        }
        knots.push(1.0);
        let mut turning = Vec::with_capacity(segs.len() + 1);
        let mut moments = Vec::with_capacity(segs.len() + 1);
        let mut own_moments = Vec::with_capacity(segs.len());
        let mut acc = 0.0;
        let mut moment = [0.0; 3];
        let flat_sagitta = FLAT_SAGITTA_FRACTION * accuracy;
        let mut flat = Vec::with_capacity(2 * segs.len() + 1);
        let mut flat_at = Vec::with_capacity(segs.len() + 1);
        for (i, seg) in segs.iter().enumerate() {
            if i > 0 {
                acc += joints[i];
            }
            turning.push(acc);
            moments.push(moment);
            let seg_turning = turnings[i];
            acc += seg_turning;
            let m = piece_moments(seg, 0.0, 1.0);
            own_moments.push(m);
            for k in 0..3 {
                moment[k] += m[k];
            }
            flat_at.push(flat.len());
            let samples = match *seg {
                Seg::Line(..) => (lengths[i] / (LINE_SAMPLE_SPACING * accuracy)).ceil(),
                Seg::Arc { e, .. } => {
                    // A chord over a turn `beta` of curvature radius rho has sagitta rho beta^2 / 8.
                    let rho = e.a * e.a / e.b;
                    (seg_turning / (8.0 * flat_sagitta / rho).sqrt()).ceil()
                }
            };
            let samples = samples.clamp(1.0, 4096.0) as usize;
            flat.extend(seg.uniform_points(samples).take(samples));
        }
        turning.push(acc);
        moments.push(moment);
        flat_at.push(flat.len());
        if let Some(last) = segs.last() {
            flat.push(last.end());
        }
        SmoothRun {
            segs,
            knots,
            turning,
            moments,
            piece_moments: own_moments,
            end_samples: vec![std::cell::Cell::new([None; 2]); segs.len()],
            flat,
            flat_at,
            flat_sagitta,
            hint: std::cell::Cell::new(0),
        }
    }

    /// [`piece_moments`] of piece `i` over `u0..u1`, the whole piece's from the table.
    fn moments_within(&self, i: usize, u0: f64, u1: f64) -> [f64; 3] {
        if u0 == 0.0 && u1 == 1.0 {
            self.piece_moments[i]
        } else {
            piece_moments(&self.segs[i], u0, u1)
        }
    }

    /// Tangent turning between parameters t0 < t1, interpolated within pieces, rad.
    fn turning_between(&self, t0: f64, t1: f64) -> f64 {
        let at = |t: f64| {
            let (i, u) = self.locate(t, 1.0);
            self.turning[i] + u * (self.turning[i + 1] - self.turning[i])
        };
        at(t1) - at(t0)
    }

    /// Piece index and local parameter at `t`; at a knot, `sign < 0` picks the piece before.
    fn locate(&self, t: f64, sign: f64) -> (usize, f64) {
        let n = self.segs.len();
        let t = t.clamp(0.0, 1.0);
        // First knot strictly greater than t (or >= for the left side).
        let hint = self.hint.get();
        let idx = if sign < 0.0 {
            partition_point_from(&self.knots[1..n], hint, |&k| k < t)
        } else {
            partition_point_from(&self.knots[1..n], hint, |&k| k <= t)
        };
        self.hint.set(idx);
        let (k0, k1) = (self.knots[idx], self.knots[idx + 1]);
        let local = if k1 > k0 { (t - k0) / (k1 - k0) } else { 0.0 };
        (idx, local.clamp(0.0, 1.0))
    }

    fn point(&self, t: f64) -> Point {
        let (i, u) = self.locate(t, 1.0);
        self.segs[i].eval(u)
    }

    /// The exact pieces between parameters t0 < t1, appended to `path`.
    fn append_exact(&self, t0: f64, t1: f64, path: &mut BezPath, accuracy_mm: f64) {
        let (i0, u0) = self.locate(t0, 1.0);
        let (i1, u1) = self.locate(t1, -1.0);
        for i in i0..=i1 {
            let a = if i == i0 { u0 } else { 0.0 };
            let b = if i == i1 { u1 } else { 1.0 };
            if b > a {
                self.segs[i].sub(a, b).append_to(path, accuracy_mm);
            }
        }
    }

    /// Verification points of the run between parameters t0 < t1: the exact points at both
    /// ends and the `flat` points strictly inside.
    fn check_points(&self, t0: f64, t1: f64) -> Vec<Point> {
        let (i0, u0) = self.locate(t0, 1.0);
        let (i1, u1) = self.locate(t1, -1.0);
        let first = self.flat_at[i0] + self.flat_offset(i0, u0, true);
        let last = self.flat_at[i1] + self.flat_offset(i1, u1, false);
        let mut pts = Vec::with_capacity(last.saturating_sub(first) + 3);
        pts.push(self.segs[i0].eval(u0));
        if first <= last {
            pts.extend_from_slice(&self.flat[first..=last]);
        }
        pts.push(self.segs[i1].eval(u1));
        pts
    }

    /// Index offset within piece i's flat samples of the first sample after local parameter u
    /// (`after`), or of the last one before it.
    fn flat_offset(&self, i: usize, u: f64, after: bool) -> usize {
        let k = (self.flat_at[i + 1] - self.flat_at[i]) as f64;
        if after {
            (u * k).floor() as usize + 1
        } else {
            ((u * k).ceil() as usize).max(1) - 1
        }
    }

    /// Whether the cubic `c` stands for the run between t0 and t1 within `tol`, both ways:
    /// every verification point of the run lies within `tol` of the cubic, and every point of
    /// a dense sampling of the cubic lies within `tol` of the run. Nearest points are followed
    /// along both curves as they advance (linear time), with a full search before rejecting;
    /// a local minimum can only overstate a distance, which makes the check stricter.
    fn cubic_within(&self, c: &CubicBez, t0: f64, t1: f64, tol: f64) -> bool {
        let pts = self.check_points(t0, t1);
        let poly = PowerCubic::new(c);
        // Source to cubic.
        let mut tc = 0.0;
        for q in &pts {
            let mut t = tc;
            // Once a step leaves t unchanged (to the bit) the remaining ones would too, and
            // the offset just computed is the one at the final t.
            let mut at_t = None;
            for _ in 0..4 {
                let (p, v, dv) = poly.eval_derivs(t);
                let r = p - *q;
                let denom = v.hypot2() + r.dot(dv);
                let step = if denom > 0.0 { r.dot(v) / denom } else { 0.0 };
                let next = (t - step).clamp(0.0, 1.0);
                if next.to_bits() == t.to_bits() {
                    at_t = Some(r);
                    break;
                }
                t = next;
            }
            if at_t.unwrap_or_else(|| poly.eval(t) - *q).hypot() <= tol {
                tc = t;
            } else if cubic_distance(c, *q) > tol {
                return false;
            }
        }
        // Cubic to the polyline through the points (within `flat_sagitta` of the run).
        let limit = tol - self.flat_sagitta;
        let segs = pts.len() - 1;
        let samples = (2 * segs).clamp(16, 2048);
        let mut cur = 0;
        for k in 1..samples {
            let p = poly.eval(k as f64 / samples as f64);
            let dist = |j: usize| point_segment_distance(p, pts[j], pts[j + 1]);
            let mut best = dist(cur);
            // A sample passes exactly when some segment is within `limit`, however it is
            // found: walk downhill from the last nearest and stop there when it is close
            // enough (two distances per sample, not six); the search below only runs for
            // samples that would otherwise fail.
            while cur + 1 < segs {
                let d = dist(cur + 1);
                if d >= best {
                    break;
                }
                (best, cur) = (d, cur + 1);
            }
            if best <= limit {
                continue;
            }
            if cur > 0 && dist(cur - 1) < best {
                cur -= 1;
                best = dist(cur);
            }
            let (mut j, mut misses) = (cur + 1, 0);
            while j < segs && misses < 4 {
                let d = dist(j);
                if d < best {
                    (best, cur, misses) = (d, j, 0);
                } else {
                    misses += 1;
                }
                j += 1;
            }
            if best > limit && (0..segs).all(|j| dist(j) > limit) {
                return false;
            }
        }
        true
    }
}

/// `slice.partition_point(pred)` (`pred` true on a prefix, false after it), searched by
/// galloping from `hint` both ways: a few probes when the answer is near the hint instead of
/// a bisection of the whole slice. The same index for every input.
fn partition_point_from<T>(slice: &[T], hint: usize, pred: impl Fn(&T) -> bool) -> usize {
    let len = slice.len();
    let h = hint.min(len);
    if h > 0 && !pred(&slice[h - 1]) {
        // The answer is below h: everything from `hi` on is false.
        let (mut hi, mut step) = (h - 1, 1);
        while hi >= step && !pred(&slice[hi - step]) {
            hi -= step;
            step *= 2;
        }
        let lo = if hi >= step { hi - step + 1 } else { 0 };
        lo + slice[lo..hi].partition_point(pred)
    } else if h < len && pred(&slice[h]) {
        // The answer is above h: everything below `lo` is true.
        let (mut lo, mut step) = (h + 1, 1);
        while lo + step - 1 < len && pred(&slice[lo + step - 1]) {
            lo += step;
            step *= 2;
        }
        let hi = (lo + step - 1).min(len);
        lo + slice[lo..hi].partition_point(pred)
    } else {
        h
    }
}

/// A cubic in the power basis, `a + b t + c t^2 + d t^3`: a point with its first and second
/// derivatives costs about half the operations of kurbo's Bernstein forms of the cubic, its
/// derivative and its second derivative (the checks' nearest-point steps make about 40 % of
/// `cubic_within`'s evaluations). It rounds differently, by about an ulp of the control
/// points' size.
struct PowerCubic {
    a: Vec2,
    b: Vec2,
    c: Vec2,
    d: Vec2,
}

impl PowerCubic {
    fn new(c: &CubicBez) -> PowerCubic {
        let (p0, p1, p2, p3) = (c.p0.to_vec2(), c.p1.to_vec2(), c.p2.to_vec2(), c.p3.to_vec2());
        PowerCubic {
            a: p0,
            b: (p1 - p0) * 3.0,
            c: (p2 - p1 * 2.0 + p0) * 3.0,
            d: p3 - p0 + (p1 - p2) * 3.0,
        }
    }

    fn eval(&self, t: f64) -> Point {
        (self.a + (self.b + (self.c + self.d * t) * t) * t).to_point()
    }

    /// The point, first and second derivatives at `t`.
    fn eval_derivs(&self, t: f64) -> (Point, Vec2, Vec2) {
        let c2 = self.c * 2.0;
        let d3 = self.d * 3.0;
        (self.eval(t), self.b + (c2 + d3 * t) * t, c2 + d3 * (2.0 * t))
    }
}

/// Distance from `p` to the segment a-b.
fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let d = b - a;
    let len2 = d.hypot2();
    let t = if len2 > 0.0 { ((p - a).dot(d) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + d * t)).hypot()
}

/// kurbo's moment integrals (y dx, x y dx, y^2 dx) over local parameters u0..u1 of `seg`:
/// exact for lines, Gauss-Legendre over short stretches of arcs.
fn piece_moments(seg: &Seg, u0: f64, u1: f64) -> [f64; 3] {
    match *seg {
        Seg::Line(..) => {
            let (p0, p1) = (seg.eval(u0), seg.eval(u1));
            let dx = p1.x - p0.x;
            [
                dx * (p0.y + p1.y) / 2.0,
                dx * (2.0 * p0.x * p0.y + p0.x * p1.y + p1.x * p0.y + 2.0 * p1.x * p1.y) / 6.0,
                dx * (p0.y * p0.y + p0.y * p1.y + p1.y * p1.y) / 3.0,
            ]
        }
        Seg::Arc { e, phi0, dphi } => {
            let parts = ((dphi * (u1 - u0)).abs() / 0.5).ceil().max(1.0) as usize;
            let width = (u1 - u0) / parts as f64;
            let half = 0.5 * width;
            // The parts are equally wide: the nodes' angle offsets from a part's middle are
            // the same in every part, and the middles a rotation apart, so the 8 points of a
            // part cost one rotation instead of 8 sines and cosines (hey: 0.06 G).
            let offsets: [(f64, f64, f64); 4] = std::array::from_fn(|k| {
                let (w, x) = kurbo::common::GAUSS_LEGENDRE_COEFFS_8_HALF[k];
                let (sd, cd) = sin_cos(dphi * half * x);
                (w, sd, cd)
            });
            let (mut sm, mut cm) = sin_cos(phi0 + dphi * (u0 + half));
            let (sw, cw) = sin_cos(dphi * width);
            let (au, bv) = (e.u * e.a, e.v() * e.b);
            let mut m = [0.0; 3];
            for _ in 0..parts {
                for &(w, sd, cd) in &offsets {
                    for (s, c) in [
                        (sm * cd - cm * sd, cm * cd + sm * sd),
                        (sm * cd + cm * sd, cm * cd - sm * sd),
                    ] {
                        let p = e.center + au * c + bv * s;
                        let dx = (bv.x * c - au.x * s) * dphi;
                        let ydx = w * half * dx * p.y;
                        m[0] += ydx;
                        m[1] += p.x * ydx;
                        m[2] += p.y * ydx;
                    }
                }
                (sm, cm) = (sm * cw + cm * sw, cm * cw - sm * sw);
            }
            m
        }
    }
}

/// Distance from `q` to the cubic: 16 samples, then Gauss-Newton from the nearest. (kurbo's
/// `nearest` loses its way on nearly straight cubics, which our straight stretches fit to.) A
/// local minimum can only overstate the distance.
fn cubic_distance(c: &CubicBez, q: Point) -> f64 {
    const N: usize = 16;
    let dist2 = |t: f64| (c.eval(t) - q).hypot2();
    let (mut best_t, mut best) = (0.0, dist2(0.0));
    for k in 1..=N {
        let t = k as f64 / N as f64;
        let d = dist2(t);
        if d < best {
            (best_t, best) = (t, d);
        }
    }
    let deriv = c.deriv();
    let mut t = best_t;
    for k in 0..4 {
        let d = deriv.eval(t).to_vec2();
        let dd = d.hypot2();
        if dd == 0.0 {
            break;
        }
        let next = (t - (c.eval(t) - q).dot(d) / dd).clamp(0.0, 1.0);
        if next.to_bits() == t.to_bits() && k > 0 {
            // A fixed point: the remaining steps would add the same distance again.
            break;
        }
        t = next;
        best = best.min(dist2(t));
    }
    best.sqrt()
}

impl ParamCurveFit for SmoothRun<'_> {
    /// At a knot inside the run the tangent is the bisector of the two pieces' tangents: the
    /// inner envelope is a polyline of tangents with small corners, and a cubic held to one
    /// side's direction would fail where the smooth curve it stands for does not.
    fn sample_pt_tangent(&self, t: f64, sign: f64) -> CurveFitSample {
        let (i, u) = self.locate(t, sign);
        // A pure function of (i, u): at a piece's ends it is kept.
        let end = if u == 0.0 {
            Some(0)
        } else if u == 1.0 {
            Some(1)
        } else {
            None
        };
        if let Some(k) = end {
            if let Some((p, tangent)) = self.end_samples[i].get()[k] {
                return CurveFitSample { p, tangent };
            }
        }
        let seg = &self.segs[i];
        let unit = |v: Vec2| v / v.hypot().max(1e-300);
        let (p, d) = seg.eval_deriv(u);
        let tangent = if u == 0.0 && i > 0 {
            unit(self.segs[i - 1].deriv(1.0)) + unit(d)
        } else if u == 1.0 && i + 1 < self.segs.len() {
            unit(d) + unit(self.segs[i + 1].deriv(0.0))
        } else {
            d
        };
        if let Some(k) = end {
            let mut ends = self.end_samples[i].get();
            ends[k] = Some((p, tangent));
            self.end_samples[i].set(ends);
        }
        CurveFitSample { p, tangent }
    }

    fn sample_pt_deriv(&self, t: f64) -> (Point, Vec2) {
        let (i, u) = self.locate(t, 1.0);
        let seg = &self.segs[i];
        let scale = 1.0 / (self.knots[i + 1] - self.knots[i]).max(1e-300);
        let (p, d) = seg.eval_deriv(u);
        (p, d * scale)
    }

    /// Exact per piece (kurbo's default quadrature over a range of many pieces with small
    /// corners is off by more than the tolerance, and its fits then fail).
    fn moment_integrals(&self, range: std::ops::Range<f64>) -> (f64, f64, f64) {
        let (i0, u0) = self.locate(range.start, 1.0);
        let (i1, u1) = self.locate(range.end, -1.0);
        let m = if i0 == i1 {
            self.moments_within(i0, u0, u1)
        } else {
            let a = self.moments_within(i0, u0, 1.0);
            let b = self.moments_within(i1, 0.0, u1);
            let (lo, hi) = (self.moments[i0 + 1], self.moments[i1]);
            std::array::from_fn(|k| a[k] + (hi[k] - lo[k]) + b[k])
        };
        (m[0], m[1], m[2])
    }

    fn break_cusp(&self, _range: std::ops::Range<f64>) -> Option<f64> {
        // Runs are cut at corners and cusps before fitting.
        None
    }
}

/// Tangent turning a cubic may have beyond its source range's, rad. A cubic with a small loop
/// (long crossed control arms) can stay within the tolerance of its source both ways, yet the
/// loop winds the other way: such a cubic turns a full extra half turn at least.
const EXTRA_TURN_RAD: f64 = 0.5;

/// The consecutive nonzero tangents of a cubic over 32 equal steps of its parameter, in pairs
/// (a zero tangent, at a cusp, or a non-finite one is skipped).
fn tangent_steps(c: &CubicBez) -> impl Iterator<Item = (Vec2, Vec2)> {
    const N: usize = 32;
    let d = c.deriv();
    let mut prev = d.eval(0.0).to_vec2();
    (1..=N).filter_map(move |k| {
        let v = d.eval(k as f64 / N as f64).to_vec2();
        if v.hypot2() > 0.0 {
            let pair = (prev.hypot2() > 0.0).then_some((prev, v));
            prev = v;
            pair
        } else {
            None
        }
    })
}

/// Absolute tangent turning of a cubic, rad, summed over 32 steps (a cusp shows as a half
/// turn).
fn cubic_turning(c: &CubicBez) -> f64 {
    tangent_steps(c).fold(0.0, |total, (prev, v)| total + atan2(prev.cross(v), prev.dot(v)).abs())
}

/// Whether [`cubic_turning`] of `c` is at most `limit`, decided without its 32 atan2 calls when
/// a bound settles it: over the same steps, `atan2(|cross|, dot) <= |cross| / dot` while
/// `dot > 0` (tan x >= x), so a bound sum at most `limit` proves the exact sum is too. Within
/// a margin of `limit` (and where a step turns 90 degrees or more) the exact sum decides, so
/// the answer is always the exact one: the bound exceeds the sum by at least the sum of
/// x^3 / 3 over the steps, far above the rounding of either sum wherever it matters (the limit
/// is at least [`EXTRA_TURN_RAD`]).
fn cubic_turning_within(c: &CubicBez, limit: f64) -> bool {
    const MARGIN: f64 = 1e-9;
    let mut bound = 0.0;
    for (prev, v) in tangent_steps(c) {
        let dot = prev.dot(v);
        if dot <= 0.0 {
            return cubic_turning(c) <= limit;
        }
        bound += prev.cross(v).abs() / dot;
    }
    bound <= limit - MARGIN || cubic_turning(c) <= limit
}

/// A verified piece of output standing for a range of the run.
#[derive(Clone)]
enum Fitted {
    Line(Point),
    Cubic(CubicBez),
}

impl Fitted {
    fn append_to(&self, path: &mut BezPath) {
        match self {
            Fitted::Line(p) => path.line_to(*p),
            Fitted::Cubic(c) => path.curve_to(c.p1, c.p2, c.p3),
        }
    }
}

/// A verified cubic (or the line itself) for the run between parameters t0 and t1.
fn fit_between(run: &SmoothRun, t0: f64, t1: f64, tol: f64) -> Option<Fitted> {
    let fitted = candidate(run, t0, t1, tol)?;
    match &fitted {
        Fitted::Line(_) => Some(fitted),
        Fitted::Cubic(c) => run.cubic_within(c, t0, t1, tol).then_some(fitted),
    }
}

/// A cubic (or the line itself) for the run between t0 and t1 that passes the cheap checks
/// (kurbo's own error estimate, or a few source samples, and the turning bound); the full
/// two-way verification is left to the caller.
fn candidate(run: &SmoothRun, t0: f64, t1: f64, tol: f64) -> Option<Fitted> {
    let (i0, _) = run.locate(t0, 1.0);
    let (i1, _) = run.locate(t1, -1.0);
    if i0 == i1 {
        if let Seg::Line(..) = run.segs[i0] {
            return Some(Fitted::Line(run.point(t1)));
        }
    }
    // A cubic cannot follow more than about a half turn; skip hopeless (and slow) attempts.
    let source_turning = run.turning_between(t0, t1);
    if source_turning > MAX_CUBIC_TURN_RAD {
        return None;
    }
    let tame = |c: &CubicBez| cubic_turning_within(c, source_turning + EXTRA_TURN_RAD);
    if let Some((c, _)) = fit_to_cubic(run, t0..t1, tol).filter(|(c, _)| tame(c)) {
        return Some(Fitted::Cubic(c));
    }
    // kurbo's candidates for a nearly straight range can double back on themselves (an arm
    // pointing backwards); the cubic with arms of a third of the chord along the end tangents
    // is the natural one there.
    let (a, b) = (run.sample_pt_tangent(t0, 1.0), run.sample_pt_tangent(t1, -1.0));
    let third = (b.p - a.p).hypot() / 3.0;
    let unit = |v: Vec2| v / v.hypot().max(1e-300);
    let c = CubicBez::new(a.p, a.p + unit(a.tangent) * third, b.p - unit(b.tangent) * third, b.p);
    // Middle first: a cubic that strays usually does so most there (all eighths are checked
    // before it is accepted, so the order changes nothing else).
    let close = [4, 2, 6, 1, 3, 5, 7].iter().all(|&k| {
        let f = k as f64 / 8.0;
        cubic_distance(&c, run.point(t0 + (t1 - t0) * f)) <= tol
    });
    (close && tame(&c)).then_some(Fitted::Cubic(c))
}

/// Fits the whole run greedily: from each knot, the longest range (to a later knot, within
/// [`SEARCH_SLACK`]) that one verified cubic covers, found by probing around the previous
/// cubic's length, then doubling or bisecting. Probes pass on the cheap checks; the range
/// found is then verified in full, and the search goes on below it if that fails. A piece
/// that no cubic covers on its own is split by [`fit_range`].
fn fit_run(run: &SmoothRun, tol: f64, path: &mut BezPath, report: &mut FitReport) {
    let n = run.segs.len();
    let mut start = 0;
    let mut guess = n;
    while start < n {
        let mut good: Option<(usize, Fitted)> = None;
        let mut bad = n + 1;
        // Never probe below a few pieces first: one short cubic must not pin the rest.
        let mut end = (start + guess.max(MIN_FIRST_PROBE)).min(n);
        // Candidates probed from this start: after a failed verification the bisection below
        // it comes back to ends it has already probed, and a candidate is a pure function of
        // its range.
        let mut probed: Vec<(usize, Option<Fitted>)> = Vec::new();
        let accepted = loop {
            let fitted = match probed.iter().find(|p| p.0 == end) {
                Some(p) => p.1.clone(),
                None => {
                    let f = candidate(run, run.knots[start], run.knots[end], tol);
                    probed.push((end, f.clone()));
                    f
                }
            };
            match fitted {
                Some(f) => good = Some((end, f)),
                None => bad = end,
            }
            let reached = good.as_ref().map_or(start, |g| g.0);
            let slack = ((reached - start) as f64 * SEARCH_SLACK) as usize;
            if bad <= reached + 1 + slack {
                let Some((e, f)) = good.take() else {
                    break None;
                };
                let verified = match &f {
                    Fitted::Line(_) => true,
                    Fitted::Cubic(c) => run.cubic_within(c, run.knots[start], run.knots[e], tol),
                };
                if verified {
                    break Some((e, f));
                }
                bad = e;
                if bad == start + 1 {
                    break None;
                }
                end = (start + bad) / 2;
                continue;
            }
            end =
                if bad > n { (start + 2 * (reached - start)).min(n) } else { (reached + bad) / 2 };
        };
        match accepted {
            Some((end, fitted)) => {
                fitted.append_to(path);
                guess = end - start;
                start = end;
            }
            None => {
                fit_range(run, run.knots[start], run.knots[start + 1], tol, 0, path, report);
                guess = 1;
                start += 1;
            }
        }
    }
}

/// Recursive halving for a range no single cubic covers (within one piece: a long line never
/// gets here, a sharp arc does).
fn fit_range(
    run: &SmoothRun,
    t0: f64,
    t1: f64,
    tol: f64,
    depth: u32,
    path: &mut BezPath,
    report: &mut FitReport,
) {
    if let Some(f) = fit_between(run, t0, t1, tol) {
        f.append_to(path);
        return;
    }
    if depth >= MAX_DEPTH {
        let before = segment_count(path);
        run.append_exact(t0, t1, path, tol * EXACT_ARC_FRACTION);
        report.exact_ranges += 1;
        report.fallback_segments += segment_count(path) - before;
        return;
    }
    let mid = 0.5 * (t0 + t1);
    fit_range(run, t0, mid, tol, depth + 1, path, report);
    fit_range(run, mid, t1, tol, depth + 1, path, report);
}

/// Tangent turn between the end of `a` and the start of `b`, rad (pi for a reversal).
fn joint_turn(a: &Seg, b: &Seg) -> f64 {
    let da = a.deriv(1.0);
    let db = b.deriv(0.0);
    if da.hypot2() == 0.0 || db.hypot2() == 0.0 {
        return 0.0;
    }
    atan2(da.cross(db), da.dot(db)).abs()
}

/// Fit accuracy of marked pieces (where the bristle's boundary meets itself at more than 120
/// degrees, see [`head_on_marks`]) as a fraction of the tolerance, at most. Where the two
/// sides of an empty wedge of angle `w` both move by `d`, its tip moves by `d / sin(w / 2)`;
/// wedges narrower than 26 degrees are head-on encounters, fitted finer still.
const FIT_FRACTION: f64 = 0.5;
/// Fit accuracy of every other piece as a fraction of the tolerance: the boundary moves at
/// most that far, and the corners of wedges of 60 degrees or more at most twice that (1.8
/// tolerances). (Half the tolerance before vec8: centerlines 0.230 -> 0.184 segments per hull
/// piece, xopp 0.218 -> 0.191, painting30sec 0.191 -> 0.197 with the extra marks.)
const PLAIN_FIT_FRACTION: f64 = 0.9;
/// Pieces whose directions are more than 120 degrees apart (cosine below -0.5) and are closer
/// than [`MEDIUM_NEAR_TOLS`] tolerances (two sides each moving 0.9 tolerances can close a gap
/// of 1.8) are marked over [`MEDIUM_REACH_TOLS`] tolerances around the encounter and fitted at
/// [`FIT_FRACTION`].
const MEDIUM_COS: f64 = 0.5;
const MEDIUM_NEAR_TOLS: f64 = 2.0;
const MEDIUM_REACH_TOLS: f64 = 2.0;
/// Joints turning more than this (rad) are cusps: the boundary doubles back on itself.
const CUSP_RAD: f64 = 2.5;
/// Accuracy of exact arcs as a fraction of the tolerance: cubic arcs are nearly free at any
/// accuracy (the count grows with its sixth root), and near cusps every bit counts.
const EXACT_ARC_FRACTION: f64 = 0.01;

/// Appends the closed `chain`, curve-fitted within `tol` mm, to `path` as one subpath.
///
/// Near a cusp the two sides of the boundary meet at a tangent wedge, where a fit error of
/// `d` would move the wedge tip by about `sqrt(2 R d)` (R the curvature radius): pieces within
/// that distance of a cusp are written exactly.
pub fn fit_chain(chain: &[Seg], tol: f64, path: &mut BezPath) -> FitReport {
    let segs = clean_chain(chain);
    let marks = head_on_marks(std::slice::from_ref(&segs), tol);
    fit_clean_chain(&segs, &marks[0], tol, path)
}

/// [`fit_chain`] for a chain from [`clean_chain`] with its [`head_on_marks`].
pub fn fit_clean_chain(segs: &[Seg], head_on: &HeadOn, tol: f64, path: &mut BezPath) -> FitReport {
    let Some(first) = segs.first() else {
        return FitReport::default();
    };
    // Fit near the origin: kurbo's moment integrals lose digits far from it.
    let origin = first.start().to_vec2();
    let local: Vec<Seg> = segs.iter().map(|s| s.translated(-origin)).collect();
    let mut out = BezPath::new();
    let report = fit_local_chain(&local, head_on, tol, &mut out);
    path.extend(out.iter().map(|el| translate_el(el, origin)));
    report
}

fn translate_el(el: PathEl, d: Vec2) -> PathEl {
    match el {
        PathEl::MoveTo(p) => PathEl::MoveTo(p + d),
        PathEl::LineTo(p) => PathEl::LineTo(p + d),
        PathEl::QuadTo(p1, p2) => PathEl::QuadTo(p1 + d, p2 + d),
        PathEl::CurveTo(p1, p2, p3) => PathEl::CurveTo(p1 + d, p2 + d, p3 + d),
        PathEl::ClosePath => PathEl::ClosePath,
    }
}

fn fit_local_chain(segs: &[Seg], head_on: &HeadOn, tol: f64, path: &mut BezPath) -> FitReport {
    let mut report = FitReport::default();
    if segs.is_empty() {
        return report;
    }
    let n = segs.len();
    let exact_acc = tol * EXACT_ARC_FRACTION;
    if let [arc @ Seg::Arc { .. }] = segs[..] {
        // A lone ellipse (a single pose, growth in place): kurbo's arc subdivision already
        // meets an accuracy bound; nothing to fit.
        path.move_to(arc.start());
        let before = segment_count(path);
        arc.append_to(path, tol * FIT_FRACTION);
        path.close_path();
        report.raw_segments = segment_count(path) - before;
        return report;
    }
    // A cut before piece i when the joint is a corner, or around a backward arc.
    // Each joint's turn once (two atan2 and four sin_cos): the cuts, the cusps and every run's
    // turning all read it.
    let turn_before: Vec<f64> =
        (0..n).map(|i| joint_turn(&segs[(i + n - 1) % n], &segs[i])).collect();
    // Backward arcs in a row (a contact turning faster than it moves, its spikes trimmed)
    // make one smooth run; a run starts and ends with a cut either way.
    let cut_before = |i: usize| {
        let prev = &segs[(i + n - 1) % n];
        let cur = &segs[i];
        prev.is_reversed_arc() != cur.is_reversed_arc() || turn_before[i] > CORNER_RAD
    };
    let cuts: Vec<usize> = (0..n).filter(|&i| cut_before(i)).collect();
    let first = cuts.first().copied().unwrap_or(0);
    let rotated: Vec<Seg> = segs[first..].iter().chain(&segs[..first]).copied().collect();
    let turns: Vec<f64> = (0..n).map(|i| turn_before[(i + first) % n]).collect();
    let mut bounds: Vec<usize> = cuts.iter().map(|&c| (c + n - first) % n).collect();
    if bounds.is_empty() {
        bounds.push(0);
    }
    bounds.push(n);
    // The exact chain itself when it is already small (hulls of flat contacts: four lines and
    // four sharp tips); otherwise whichever of exact and fitted has fewer segments.
    // Counted without writing it: most chains are fitted.
    let raw_count = chain_segments(&rotated, exact_acc);
    if n > 1 && raw_count <= SMALL_CHAIN_SEGMENTS {
        append_chain(&rotated, path, exact_acc);
        report.raw_segments = raw_count;
        return report;
    }
    // Each piece's length and turning: an arc's from the head-on marks (they depend on its
    // axes and angles, not on where it lies, so the translated arc's are the same to the bit;
    // each costs sine and cosine calls), a line's in this frame.
    let (lengths, turnings): (Vec<f64>, Vec<f64>) = rotated
        .iter()
        .enumerate()
        .map(|(k, seg)| match seg {
            Seg::Line(..) => (seg.length().max(1e-300), 0.0),
            Seg::Arc { .. } => {
                let (length, turning) = head_on
                    .measures((k + first) % n)
                    .unwrap_or_else(|| (seg.length(), seg.turning()));
                (length.max(1e-300), turning)
            }
        })
        .unzip();
    let fit_stretch = |range: std::ops::Range<usize>,
                       accuracy: f64,
                       out: &mut BezPath,
                       report: &mut FitReport| {
        let (i, j) = (range.start, range.end);
        let run =
            SmoothRun::new(&rotated[i..j], &lengths[i..j], &turns[i..j], &turnings[i..j], accuracy);
        fit_run(&run, accuracy, out, report);
    };
    // How each piece is written: 0 fitted at the tolerance, 1 fitted finely (head-on), 2
    // exactly (near cusps).
    let near_cusp = exact_near_cusps(&rotated, &turns, tol);
    let class: Vec<u8> =
        (0..n).map(|k| if near_cusp[k] { 2 } else { u8::from(head_on[(k + first) % n]) }).collect();
    let mut fitted = BezPath::new();
    fitted.move_to(rotated[0].start());
    for w in bounds.windows(2) {
        let mut i = w[0];
        while i < w[1] {
            // Maximal runs of pieces of one class.
            let mut j = i + 1;
            while j < w[1] && class[j] == class[i] {
                j += 1;
            }
            let before = fitted.elements().len();
            let fallback_before = report.fallback_segments;
            if class[i] == 2 {
                // Near a cusp: fitted at the accuracy of the exact arcs (as exact as writing
                // the pieces, and one cubic can stand for several short ones), or the exact
                // pieces where they are fewer.
                let mut exact = BezPath::new();
                exact.move_to(rotated[i].start());
                for seg in &rotated[i..j] {
                    seg.append_to(&mut exact, exact_acc);
                }
                let mut fine = BezPath::new();
                let mut fine_report = FitReport::default();
                if j > i + 1 {
                    fine.move_to(rotated[i].start());
                    fit_stretch(i..j, exact_acc, &mut fine, &mut fine_report);
                }
                let use_fit = j > i + 1
                    && fine_report.exact_ranges == 0
                    && segment_count(&fine) < segment_count(&exact);
                let chosen = if use_fit { fine } else { exact };
                fitted.extend(chosen.elements().iter().skip(1).copied());
            } else {
                // Head-on stretches are fitted at the finest accuracy any encounter along
                // them allows (see `head_on_marks`), at least that of the exact arcs.
                let accuracy = if class[i] == 1 {
                    let finest = (i..j)
                        .map(|k| head_on.accuracy[(k + first) % n])
                        .fold(f64::INFINITY, f64::min);
                    finest.clamp(exact_acc, tol * FIT_FRACTION)
                } else {
                    tol * PLAIN_FIT_FRACTION
                };
                fit_stretch(i..j, accuracy, &mut fitted, &mut report);
            }
            let added = (fitted.elements().len() - before) as u64;
            if class[i] != 0 {
                report.exact_segments += added;
            }
            let own = added - (report.fallback_segments - fallback_before);
            match class[i] {
                0 => {
                    (report.plain_segments, report.plain_runs) =
                        (report.plain_segments + own, report.plain_runs + 1)
                }
                1 => {
                    (report.head_on_segments, report.head_on_runs) =
                        (report.head_on_segments + own, report.head_on_runs + 1)
                }
                _ => report.cusp_segments += own,
            }
            i = j;
        }
    }
    fitted.close_path();
    let chosen = if raw_count < segment_count(&fitted) {
        report = FitReport {
            exact_ranges: report.exact_ranges,
            exact_segments: report.exact_segments,
            raw_segments: raw_count,
            ..FitReport::default()
        };
        let mut raw = BezPath::new();
        append_chain(&rotated, &mut raw, exact_acc);
        raw
    } else {
        fitted
    };
    path.extend(chosen);
    report
}

/// Head-on encounters of one chain, from [`head_on_marks`]: per piece, whether it is marked
/// (the slice this derefs to) and the loosest fit accuracy (mm) the encounters marking it
/// encounters marking it (infinite where unmarked).
#[derive(Debug, Clone, PartialEq)]
pub struct HeadOn {
    marked: Vec<bool>,
    /// Per piece, the loosest fit accuracy its encounters allow, mm (infinite: unmarked).
    pub accuracy: Vec<f64>,
    /// Per piece, its length and turning as the marking computed them, for the fit (empty
    /// where the marking had no need of them).
    measures: Vec<(f64, f64)>,
}

impl HeadOn {
    fn unmarked(n: usize) -> HeadOn {
        HeadOn { marked: vec![false; n], accuracy: vec![f64::INFINITY; n], measures: Vec::new() }
    }

    /// Piece `i`'s [`Seg::length`] and [`Seg::turning`], when the marking has them.
    fn measures(&self, i: usize) -> Option<(f64, f64)> {
        self.measures.get(i).copied()
    }
}

impl std::ops::Deref for HeadOn {
    type Target = [bool];

    fn deref(&self) -> &[bool] {
        &self.marked
    }
}

/// Whether [`fit_clean_chain`] writes `segs` as they are (a lone ellipse, or a chain whose
/// exact form is at most [`SMALL_CHAIN_SEGMENTS`] long).
fn written_exactly(segs: &[Seg], tol: f64) -> bool {
    match segs {
        [] | [Seg::Arc { .. }] => true,
        _ if segs.len() as u64 <= SMALL_CHAIN_SEGMENTS => {
            chain_segments(segs, tol * EXACT_ARC_FRACTION) <= SMALL_CHAIN_SEGMENTS
        }
        _ => false,
    }
}

/// Drops pieces too short to carry a direction; chains go through this before marking and
/// fitting so that piece indices agree.
pub fn clean_chain(chain: &[Seg]) -> Vec<Seg> {
    chain.iter().copied().filter(|s| longer_than(s, 1e-12)).collect()
}

/// `seg.length() > min`, without the length's sine and cosine calls for an arc when its sweep
/// alone settles it: the midpoint rule's every speed sample `sqrt(a^2 sin^2 + b^2 cos^2)` is at
/// at least the smaller half axis `b`, so the length is at least `|dphi| b`; the slack covers
/// rounding in both.
fn longer_than(seg: &Seg, min: f64) -> bool {
    match *seg {
        Seg::Arc { e, dphi, .. } if dphi.abs() * e.a.min(e.b) > min * (1.0 + 1e-6) => true,
        _ => seg.length() > min,
    }
}

/// Pieces to write exactly because a bristle's boundary meets itself head-on there: pieces of
/// the bristle's (cleaned) chains within a tolerance of each other, directions within 25
/// degrees of opposite, and (within one chain) not neighbours and more than eight tolerances
/// apart along it. There the filled region has a thin wedge or gap between two boundary
/// curves, and a fit error `d` moves its tip by `d / sin a` for an angle `a` between them:
/// both sides are fitted finely over that reach (at most [`HEAD_ON_REACH_TOLS`]) around the
/// encounter. Chains of one bristle are taken together because abutting pieces (split joins,
/// overlapping runs) meet across chains too.
pub fn head_on_marks(chains: &[Vec<Seg>], tol: f64) -> Vec<HeadOn> {
    let mut marks: Vec<HeadOn> = chains.iter().map(|c| HeadOn::unmarked(c.len())).collect();
    // Chains written exactly anyway still count as the other side of an encounter, but two of
    // them need no check against each other.
    let exact_chain: Vec<bool> = chains.iter().map(|c| written_exactly(c, tol)).collect();
    if exact_chain.iter().all(|&e| e) {
        return marks;
    }
    // Short straight pieces along the chains: (start, end), the length along the chain at each
    // piece's start, and each chain's length; per chain piece (seg), its range of pieces, its
    // box and its cone of directions (chord angle and half width).
    let step = 4.0 * tol;
    let near = tol;
    let medium_near = MEDIUM_NEAR_TOLS * tol;
    let pad = 0.5 * medium_near.max(near);
    /// A short straight piece a0-a1: its direction `a1 - a0`, length and the length along
    /// the chain at its start, in one place for the pair loops.
    struct Piece {
        a0: Point,
        a1: Point,
        d: Vec2,
        len: f64,
        along: f64,
    }
    let mut pieces: Vec<Piece> = Vec::new();
    let mut totals: Vec<f64> = Vec::with_capacity(chains.len());
    struct SegInfo {
        chain: usize,
        seg: usize,
        pieces: std::ops::Range<usize>,
        rect: kurbo::Rect,
        angle: f64,
        half: f64,
        /// Largest distance between the short pieces and the chain piece, mm.
        sagitta: f64,
    }
    let segs: usize = chains.iter().map(Vec::len).sum();
    let mut infos: Vec<SegInfo> = Vec::with_capacity(segs);
    // An arc's length, start and end each cost sine and cosine calls: computed once (the end
    // is the last piece's, as `Seg::end` computes it; the points between by rotation). The
    // lengths first, so that the pieces are allocated once.
    let sized: Vec<(f64, usize)> = chains
        .iter()
        .flatten()
        .map(|seg| {
            let length = seg.length();
            (length, ((length / step).ceil() as usize).clamp(1, 256))
        })
        .collect();
    let total_pieces: usize = sized.iter().map(|&(_, k)| k).sum();
    pieces.reserve(total_pieces);
    // One entry per segment of every chain, in the order walked below.
    let mut sized = sized.into_iter();
    for (c, chain) in chains.iter().enumerate() {
        let mut total = 0.0;
        for ((i, seg), (length, k)) in chain.iter().enumerate().zip(sized.by_ref()) {
            let first = pieces.len();
            let mut points = seg.uniform_points(k);
            let start = points.next().unwrap_or_else(|| seg.start());
            let mut prev = start;
            let mut rect = kurbo::Rect::from_points(prev, prev);
            for p in points {
                let d = p - prev;
                let l = d.hypot();
                pieces.push(Piece { a0: prev, a1: p, d, len: l, along: total });
                total += l;
                rect = rect.union_pt(p);
                prev = p;
            }
            let end = match seg {
                Seg::Line(_, p1) => *p1,
                Seg::Arc { .. } => prev,
            };
            let chord = end - start;
            // Every tangent of an arc, and so every piece's chord, is within the arc's turning
            // of its chord direction.
            let half = seg.turning();
            let angle = atan2(chord.y, chord.x);
            marks[c].measures.push((length, half));
            // A chord of length l on a curve of curvature radius at least rho: sagitta at most
            // l^2 / (8 rho) (an ellipse's smallest curvature radius is b^2 / a).
            let sagitta = match seg {
                Seg::Line(..) => 0.0,
                Seg::Arc { e, .. } => {
                    let l = length / k as f64;
                    let rho = e.b * e.b / e.a.max(1e-300);
                    (l * l / (8.0 * rho.max(1e-300))).min(l)
                }
            };
            infos.push(SegInfo {
                chain: c,
                seg: i,
                pieces: first..pieces.len(),
                rect: rect.inflate(pad, pad),
                angle,
                half,
                sagitta,
            });
        }
        totals.push(total);
    }
    // Closer than this along a chain, the two sides belong to one smooth turn (a contact's
    // tip) that a fit follows as a whole.
    let min_along = 8.0 * tol;
    // Broad phase over chain pieces: a grid of cells a few steps wide; each pair is looked at
    // in the cell holding the low corner of their boxes' overlap.
    let cell = (4.0 * step).max(near);
    let key = |x: f64, y: f64| (floor_i64(x / cell), floor_i64(y / cell));
    // Each cell's members as a list threaded through one vector of (piece, previous entry)
    // from the cell's last entry: a vector per cell cost more in allocation than the pairs
    // did (hey.json: 0.16 G of 0.65 G), and sorting the entries more still.
    // Each box's low corner cell: the cell of the low corner of two boxes' overlap is the
    // larger of theirs on each axis (floor is monotone), with no division per pair.
    let corners: Vec<(CellKey, CellKey)> = infos
        .iter()
        .map(|info| (key(info.rect.x0, info.rect.y0), key(info.rect.x1, info.rect.y1)))
        .collect();
    let mut cells = Cells::new(&corners);
    let mut entries: Vec<(u32, u32)> = Vec::with_capacity(4 * infos.len());
    for (idx, &(k0, k1)) in corners.iter().enumerate() {
        for x in k0.0..=k1.0 {
            for y in k0.1..=k1.1 {
                let at = entries.len() as u32;
                let prev = cells.insert((x, y), at);
                entries.push((idx as u32, prev));
            }
        }
    }
    let mut members: Vec<u32> = Vec::new();
    // Far above the rounding of the boxes' corners, far below a cell.
    let slack = 1e-3 * tol;
    // Pieces this much closer than 120 degrees apart are never marked (cos 60 degrees = 0.5;
    // head-on: cos 25.8 degrees = 0.9).
    let opposite = std::f64::consts::PI - MEDIUM_COS.acos();
    // Per marked chain piece: (reach, accuracy allowed).
    let mut zones: FastMap<(usize, usize), (f64, f64)> = FastMap::default();
    for (cell_key, tail) in cells.occupied() {
        members.clear();
        let mut at = tail;
        while at != NONE {
            let (idx, prev) = entries[at as usize];
            members.push(idx);
            at = prev;
        }
        // In piece order, as the per-cell vectors had them: a pair's two sides then come in
        // the same order (`dist - a.sagitta - b.sagitta` rounds differently the other way).
        members.reverse();
        for (u, &sa) in members.iter().enumerate() {
            let a = &infos[sa as usize];
            for &sb in &members[u + 1..] {
                let b = &infos[sb as usize];
                if exact_chain[a.chain] && exact_chain[b.chain] {
                    continue;
                }
                // Boxes apart by more than `slack` hold pieces more than 2 pad (the largest
                // distance that marks) apart. (`Rect::intersect` clamps to an empty rectangle,
                // so the width test this replaces never skipped a pair.)
                let (ra, rb) = (&a.rect, &b.rect);
                if ra.x0 > rb.x1 + slack
                    || rb.x0 > ra.x1 + slack
                    || ra.y0 > rb.y1 + slack
                    || rb.y0 > ra.y1 + slack
                {
                    continue;
                }
                let (ca, cb) = (corners[sa as usize].0, corners[sb as usize].0);
                if (ca.0.max(cb.0), ca.1.max(cb.1)) != cell_key {
                    continue;
                }
                let spread = crate::vector::ellipse::wrap_pi(a.angle - b.angle).abs();
                if a.half + b.half < 1.5 && spread + a.half + b.half < opposite {
                    continue;
                }
                if a.chain == b.chain {
                    let n = chains[a.chain].len();
                    let apart = (a.seg + n - b.seg) % n;
                    if apart <= 1 || apart >= n - 1 {
                        continue;
                    }
                }
                for pa in &pieces[a.pieces.clone()] {
                    for pb in &pieces[b.pieces.clone()] {
                        let (a0, a1, b0, b1) = (pa.a0, pa.a1, pb.a0, pb.a1);
                        let (da, db) = (pa.d, pb.d);
                        let (la, lb) = (pa.len, pb.len);
                        if la == 0.0 || lb == 0.0 || da.dot(db) > -MEDIUM_COS * la * lb {
                            continue;
                        }
                        let medium = da.dot(db) > -0.9 * la * lb;
                        if a.chain == b.chain {
                            let gap = (pa.along - pb.along).abs();
                            let total = totals[a.chain];
                            if gap.min(total - gap) < min_along {
                                continue;
                            }
                        }
                        let dist = segment_distance(a0, a1, b0, b1);
                        if medium {
                            // Sides more than 120 degrees apart (a wedge or gap narrower than
                            // 60 degrees) within reach of each other: fitted at FIT_FRACTION,
                            // which keeps the corner they make within tol / (2 sin 13 deg),
                            // as everywhere before vec8.
                            if dist <= medium_near {
                                let reach = MEDIUM_REACH_TOLS * tol;
                                for k in [(a.chain, a.seg), (b.chain, b.seg)] {
                                    let r = zones.entry(k).or_insert((0.0, f64::INFINITY));
                                    *r = (r.0.max(reach), r.1.min(tol * FIT_FRACTION));
                                }
                            }
                            continue;
                        }
                        if dist > near {
                            continue;
                        }
                        let sin = (da.cross(db) / (la * lb)).abs().max(0.02);
                        // The curves are at least `gap` apart here: each fitted within a
                        // third of it, they can neither touch nor swap. Fitted within
                        // `d = tol sin / 4`, where they cross (or come to) they do so within
                        // `2 d / sin = tol / 2` of where the exact curves do (or come
                        // closest), the bound exact writing at tol/100 gives at sin 0.02.
                        let gap = (dist - a.sagitta - b.sagitta).max(0.0);
                        let accuracy = (gap / 3.0).max(0.25 * tol * sin);
                        // The crossing stays within tol/2 of the encounter; further along,
                        // wherever the sides are still within a tolerance they meet as
                        // encounters of their own.
                        let reach = (tol / sin).min(HEAD_ON_REACH_TOLS * tol);
                        for k in [(a.chain, a.seg), (b.chain, b.seg)] {
                            let r = zones.entry(k).or_insert((0.0, f64::INFINITY));
                            *r = (r.0.max(reach), r.1.min(accuracy));
                        }
                    }
                }
            }
        }
    }
    // Marking is a union (accuracies a minimum), so the order zones come in does not matter.
    for ((c, i), (reach, accuracy)) in zones {
        mark_around(&chains[c], i, reach, accuracy, &mut marks[c]);
    }
    marks
}

/// A cell of the head-on grid: column and row.
type CellKey = (i64, i64);

/// No entry (the end of a cell's list in [`head_on_marks`]).
const NONE: u32 = u32::MAX;

/// The head-on grid's cells, each with its last entry: an array over the boxes' range of
/// cells where that is at most a few times the boxes' count (hashing every insertion cost
/// hey.json 0.04 G of its 0.40 G of marking), hashed otherwise (a long drawing's bristle
/// spans far more cells than it fills).
enum Cells {
    Dense { low: CellKey, rows: i64, last: Vec<u32>, occupied: Vec<usize> },
    Sparse(FastMap<CellKey, u32>),
}

impl Cells {
    /// Room for the cells of the boxes with (low corner cell, high corner cell) `corners`.
    fn new(corners: &[(CellKey, CellKey)]) -> Cells {
        let low =
            corners.iter().fold((i64::MAX, i64::MAX), |m, c| (m.0.min(c.0 .0), m.1.min(c.0 .1)));
        let high =
            corners.iter().fold((i64::MIN, i64::MIN), |m, c| (m.0.max(c.1 .0), m.1.max(c.1 .1)));
        let span = |lo: i64, hi: i64| hi.checked_sub(lo).and_then(|d| d.checked_add(1));
        let area = span(low.0, high.0).zip(span(low.1, high.1)).and_then(|(w, h)| w.checked_mul(h));
        match area {
            Some(area) if area > 0 && area <= 16 * corners.len() as i64 + 1024 => Cells::Dense {
                low,
                rows: high.1 - low.1 + 1,
                last: vec![NONE; area as usize],
                occupied: Vec::with_capacity(corners.len()),
            },
            _ => {
                Cells::Sparse(FastMap::with_capacity_and_hasher(corners.len(), Default::default()))
            }
        }
    }

    /// Makes `at` the last entry of cell `key` and returns the one before it (or [`NONE`]).
    fn insert(&mut self, key: CellKey, at: u32) -> u32 {
        match self {
            Cells::Dense { low, rows, last, occupied } => {
                let i = ((key.0 - low.0) * *rows + (key.1 - low.1)) as usize;
                let prev = std::mem::replace(&mut last[i], at);
                if prev == NONE {
                    occupied.push(i);
                }
                prev
            }
            Cells::Sparse(map) => map.insert(key, at).unwrap_or(NONE),
        }
    }

    /// Every occupied cell with its last entry (in no particular order).
    fn occupied(&self) -> Vec<(CellKey, u32)> {
        match self {
            Cells::Dense { low, rows, last, occupied } => occupied
                .iter()
                .map(|&i| ((low.0 + i as i64 / rows, low.1 + i as i64 % rows), last[i]))
                .collect(),
            Cells::Sparse(map) => map.iter().map(|(&k, &v)| (k, v)).collect(),
        }
    }
}

/// Longest reach marked around a head-on encounter, in tolerances (50 before: painting30sec
/// 0.250 -> 0.244 segments per hull piece).
const HEAD_ON_REACH_TOLS: f64 = 10.0;

/// A hash map keyed by small integer tuples with a multiply-rotate hash: SipHash took 9% of
/// a sweep's instructions in the head-on grid (callgrind, hey.json). Nothing depends on the
/// iteration order (marks are a union, zones a maximum).
type FastMap<K, V> = std::collections::HashMap<K, V, std::hash::BuildHasherDefault<MulHasher>>;

#[derive(Default)]
struct MulHasher(u64);

impl std::hash::Hasher for MulHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x517c_c1b7_2722_0a95);
    }

    fn write_i64(&mut self, x: i64) {
        self.write_u64(x as u64);
    }

    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

/// Marks piece `i` and its neighbours both ways until `reach` mm of chain is covered, with
/// fit accuracy at most `accuracy`.
fn mark_around(segs: &[Seg], i: usize, reach: f64, accuracy: f64, marks: &mut HeadOn) {
    let n = segs.len();
    let mark = |marks: &mut HeadOn, k: usize| {
        marks.marked[k] = true;
        marks.accuracy[k] = marks.accuracy[k].min(accuracy);
    };
    mark(marks, i);
    for dir in [1, n - 1] {
        let mut covered = 0.0;
        let mut k = i;
        for _ in 0..n {
            k = (k + dir) % n;
            if covered >= reach {
                break;
            }
            mark(marks, k);
            covered += marks.measures(k).map_or_else(|| segs[k].length(), |m| m.0);
        }
    }
}

/// `x.floor() as i64`, without the call to libm's `floor` (x86-64 has no rounding instruction
/// before SSE4.1): the same value for every input, saturating and NaN to 0 included.
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// Distance between segments a0-a1 and b0-b1 (0 when they cross).
fn segment_distance(a0: Point, a1: Point, b0: Point, b1: Point) -> f64 {
    let (da, db) = (a1 - a0, b1 - b0);
    let denom = da.cross(db);
    if denom != 0.0 {
        let s = (b0 - a0).cross(db) / denom;
        let t = (b0 - a0).cross(da) / denom;
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
            return 0.0;
        }
    }
    let to_seg = |p: Point, q0: Point, q1: Point| {
        let d = q1 - q0;
        let t = if d.hypot2() > 0.0 { ((p - q0).dot(d) / d.hypot2()).clamp(0.0, 1.0) } else { 0.0 };
        (p - (q0 + d * t)).hypot()
    };
    to_seg(a0, b0, b1).min(to_seg(a1, b0, b1)).min(to_seg(b0, a0, a1)).min(to_seg(b1, a0, a1))
}

/// Which pieces to write exactly: backward arcs, and pieces within `sqrt(2 R tol)` of a cusp
/// (`turns[i]` is the turn at the joint before piece i; R the largest arc radius in the chain).
/// Backward arcs joined smoothly to one another (the inner side of a contact turning faster
/// than it moves, once [`super::envelope`] has trimmed the spikes between them) are fitted as
/// one run instead, the joints where such a run meets forward pieces counting as cusps: it
/// lies inside the sweep (winding 1 on its ellipses' side, 2 on the other), and only near its
/// ends, where the other side narrows to nothing, does a fit error risk a crack.
fn exact_near_cusps(segs: &[Seg], turns: &[f64], tol: f64) -> Vec<bool> {
    let n = segs.len();
    let radius = segs
        .iter()
        .map(|s| match s {
            Seg::Arc { e, .. } => e.a,
            Seg::Line(..) => 0.0,
        })
        .fold(0.0f64, f64::max);
    let reach = (2.0 * radius * tol).sqrt();
    let reversed = |k: usize| segs[k % n].is_reversed_arc();
    // Backward arcs joined smoothly to another (no cut between them): fitted like any run,
    // with the stretches within reach of its ends exact as at a cusp.
    let in_reversed_run = |k: usize| {
        reversed(k)
            && ((reversed(k + n - 1) && turns[k] <= CORNER_RAD)
                || (reversed(k + 1) && turns[(k + 1) % n] <= CORNER_RAD))
    };
    let mut exact: Vec<bool> = (0..n).map(|k| reversed(k) && !in_reversed_run(k)).collect();
    let run_end = |i: usize| {
        let prev = (i + n - 1) % n;
        reversed(prev) != reversed(i) && (in_reversed_run(prev) || in_reversed_run(i))
    };
    let cusps = (0..n).filter(|&i| turns[i] > CUSP_RAD || run_end(i));
    for i in cusps {
        // Forward from the joint (pieces i, i+1, ...) and backward (i-1, i-2, ...).
        let mut covered = 0.0;
        let mut k = i;
        while covered < reach && !(covered > 0.0 && k == i) {
            exact[k] = true;
            covered += segs[k].length();
            k = (k + 1) % n;
        }
        let mut covered = 0.0;
        let mut k = (i + n - 1) % n;
        while covered < reach {
            exact[k] = true;
            covered += segs[k].length();
            k = (k + n - 1) % n;
            if k == (i + n - 1) % n {
                break;
            }
        }
    }
    exact
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::SplitMix64;
    use crate::vector::ellipse::{random_ellipse, Ellipse};
    use kurbo::Shape;
    use std::f64::consts::PI;

    /// Random cubics (control points up to 10 mm from the origin): the power basis's point
    /// and derivatives within 1e-13 of kurbo's.
    #[test]
    fn power_cubic_agrees_with_kurbo() {
        let mut st = 41;
        for _ in 0..20_000 {
            let mut pt = || Point::new((lcg(&mut st) - 0.5) * 20.0, (lcg(&mut st) - 0.5) * 20.0);
            let c = CubicBez::new(pt(), pt(), pt(), pt());
            let poly = PowerCubic::new(&c);
            let t = lcg(&mut st);
            let (p, v, dv) = poly.eval_derivs(t);
            let (d1, d2) = (c.deriv(), c.deriv().deriv());
            assert!((p - c.eval(t)).hypot() < 1e-13, "{c:?} {t}");
            assert!((poly.eval(t) - c.eval(t)).hypot() < 1e-13, "{c:?} {t}");
            assert!((v - d1.eval(t).to_vec2()).hypot() < 1e-12, "{c:?} {t}");
            assert!((dv - d2.eval(t).to_vec2()).hypot() < 1e-12, "{c:?} {t}");
        }
    }

    /// The rotated Gauss nodes give the moments of the 8-point rule at each node's own sine
    /// and cosine: random arcs (up to two turns, sub-ranges), within 1e-12 of the integrals'
    /// scale (coordinates^3 times the sweep).
    #[test]
    fn arc_moments_agree_with_the_rule_at_every_node() {
        let reference = |seg: &Seg, u0: f64, u1: f64| {
            let Seg::Arc { dphi, .. } = *seg else { unreachable!() };
            let parts = ((dphi * (u1 - u0)).abs() / 0.5).ceil().max(1.0) as usize;
            let mut m = [0.0; 3];
            for k in 0..parts {
                let a = u0 + (u1 - u0) * k as f64 / parts as f64;
                let b = u0 + (u1 - u0) * (k + 1) as f64 / parts as f64;
                let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
                for &(w, x) in kurbo::common::GAUSS_LEGENDRE_COEFFS_8 {
                    let (p, d) = seg.eval_deriv(mid + x * half);
                    let ydx = w * half * d.x * p.y;
                    m = [m[0] + ydx, m[1] + p.x * ydx, m[2] + p.y * ydx];
                }
            }
            m
        };
        let mut rng = SplitMix64::new(23);
        let mut r = || rng.next_f64();
        for _ in 0..20_000 {
            let e = random_ellipse(&mut r, (-2.0, 2.0));
            let seg = Seg::Arc { e, phi0: (r() - 0.5) * 20.0, dphi: (r() - 0.5) * 8.0 * PI };
            let (u0, u1) = if r() < 0.5 { (0.0, 1.0) } else { (0.5 * r(), 0.5 + 0.5 * r()) };
            let (got, want) = (piece_moments(&seg, u0, u1), reference(&seg, u0, u1));
            let Seg::Arc { dphi, .. } = seg else { unreachable!() };
            let size = e.center.to_vec2().hypot() + e.a;
            let scale = size.powi(3) * (dphi * (u1 - u0)).abs();
            for k in 0..3 {
                assert!((got[k] - want[k]).abs() <= 1e-12 * scale, "{seg:?} {k}: {got:?} {want:?}");
            }
        }
    }

    /// kurbo#602: fitting a fold (out along +x, back past the start) at a loose accuracy
    /// made kurbo's ITP root finder loop forever on a candidate with huge arms; our fit hit
    /// the same loop (withDuplicates at --tolerance 0.1). vendor/kurbo bounds it. Run on a
    /// thread so that a regression fails the test instead of hanging it.
    #[test]
    fn kurbo_fit_of_a_fold_returns() {
        let (done, finished) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut path = BezPath::new();
            path.move_to(Point::new(10.0, 2.0));
            path.line_to(Point::new(20.0, 0.0));
            path.line_to(Point::new(0.0, 0.0));
            let source = kurbo::simplify::SimplifyBezPath::new(path);
            let fitted = kurbo::fit_to_bezpath_opt(&source, 2.0);
            let _ = done.send(fitted.elements().len());
        });
        let elements = finished.recv_timeout(std::time::Duration::from_secs(30));
        assert!(matches!(elements, Ok(n) if n >= 2), "{elements:?}");
    }

    /// A small deterministic generator for the randomized cases below.
    fn lcg(state: &mut u64) -> f64 {
        *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn partition_point_from_agrees_with_partition_point() {
        let mut st = 3;
        for len in 0..40 {
            let mut v: Vec<f64> = (0..len).map(|_| (lcg(&mut st) * 8.0).floor()).collect();
            v.sort_by(f64::total_cmp);
            for t in -1..10 {
                let t = t as f64;
                for hint in 0..len + 3 {
                    for pred in [&(|k: &f64| *k <= t) as &dyn Fn(&f64) -> bool, &|k: &f64| *k < t] {
                        let want = v.partition_point(pred);
                        assert_eq!(partition_point_from(&v, hint, pred), want, "{v:?} {t} {hint}");
                    }
                }
            }
        }
    }

    /// The sweep bound only ever answers what the length would.
    #[test]
    fn longer_than_agrees_with_the_length() {
        let mut st = 5;
        for _ in 0..20_000 {
            let b = 10f64.powf(lcg(&mut st) * 10.0 - 12.0);
            let a = b * (1.0 + 5.0 * lcg(&mut st));
            let angle = lcg(&mut st) * 6.0;
            let e = Ellipse {
                center: Point::new(lcg(&mut st) * 100.0, 3.0),
                u: Vec2::new(angle.cos(), angle.sin()),
                a,
                b,
            };
            let dphi = (lcg(&mut st) - 0.5) * 10f64.powf(lcg(&mut st) * 4.0 - 3.0);
            let seg = Seg::Arc { e, phi0: lcg(&mut st) * 7.0 - 3.5, dphi };
            for min in [1e-12, seg.length(), seg.length() * (1.0 - 1e-15), dphi.abs() * b] {
                assert_eq!(longer_than(&seg, min), seg.length() > min, "{seg:?} {min}");
            }
        }
    }

    /// The array of cells answers every insertion as the hash map does, and lists the same
    /// cells with the same last entries.
    #[test]
    fn dense_cells_agree_with_the_hash_map() {
        let mut rng = SplitMix64::new(17);
        for case in 0..200 {
            // At most 22 x 22 cells: within the array's room for any count of boxes.
            let spread = 1 + (rng.next_u64() % 20) as i64;
            let corners: Vec<(CellKey, CellKey)> = (0..1 + case % 50)
                .map(|_| {
                    let mut at = || (rng.next_u64() % spread as u64) as i64 - spread / 2;
                    let (x, y) = (at(), at());
                    let (w, h) = ((rng.next_u64() % 3) as i64, (rng.next_u64() % 3) as i64);
                    ((x, y), (x + w, y + h))
                })
                .collect();
            let mut dense = Cells::new(&corners);
            assert!(matches!(dense, Cells::Dense { .. }), "case {case}");
            let mut sparse = Cells::Sparse(FastMap::default());
            let mut at = 0;
            for &(k0, k1) in &corners {
                for x in k0.0..=k1.0 {
                    for y in k0.1..=k1.1 {
                        assert_eq!(dense.insert((x, y), at), sparse.insert((x, y), at));
                        at += 1;
                    }
                }
            }
            let (mut a, mut b) = (dense.occupied(), sparse.occupied());
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, b, "case {case}");
        }
        // Far more cells than boxes: hashed.
        let far = [((0, 0), (0, 0)), ((1 << 40, 1 << 40), (1 << 40, 1 << 40))];
        assert!(matches!(Cells::new(&far), Cells::Sparse(_)));
    }

    #[test]
    fn floor_i64_agrees_with_floor_everywhere() {
        let mut st = 7;
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            -1.0,
            1.0,
            -2.0,
            3.999999999999999,
            -3.000000000000001,
            1e19,
            -1e19,
            9.3e18,
            -9.3e18,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ];
        xs.extend(
            (0..10_000).map(|_| (lcg(&mut st) - 0.5) * 10f64.powf(lcg(&mut st) * 24.0 - 4.0)),
        );
        for x in xs {
            assert_eq!(floor_i64(x), x.floor() as i64, "{x}");
        }
    }

    /// The bound only ever settles what the exact sum would: on random cubics (tame, loopy,
    /// cusped, degenerate) and limits near their turning, the answer is the exact one.
    #[test]
    fn turning_bound_gives_the_exact_answer() {
        let mut st = 11;
        let mut settled_by_bound = 0;
        for case in 0..20_000 {
            let mut p = || Point::new(lcg(&mut st) * 4.0 - 2.0, lcg(&mut st) * 4.0 - 2.0);
            let (p0, mut p1, mut p2, p3) = (p(), p(), p(), p());
            if case % 4 == 0 {
                // Nearly straight: arms along the chord.
                let d = p3 - p0;
                p1 = p0 + d * 0.3 + Vec2::new(-d.y, d.x) * 0.01;
                p2 = p0 + d * 0.7 - Vec2::new(-d.y, d.x) * 0.02;
            } else if case % 7 == 0 {
                p2 = p1;
            }
            let c = CubicBez::new(p0, p1, p2, p3);
            let exact = cubic_turning(&c);
            for limit in [exact, exact - 1e-12, exact + 1e-12, exact * 1.01, exact * 0.99, 0.5] {
                assert_eq!(cubic_turning_within(&c, limit), exact <= limit, "{c:?} {limit}");
            }
            let loose = exact + 0.05;
            settled_by_bound += usize::from({
                let mut bound = 0.0;
                let d = c.deriv();
                let mut ok = true;
                for k in 1..=32 {
                    let (a, b) = (d.eval((k - 1) as f64 / 32.0), d.eval(k as f64 / 32.0));
                    let (a, b) = (a.to_vec2(), b.to_vec2());
                    ok &= a.dot(b) > 0.0;
                    bound += a.cross(b).abs() / a.dot(b);
                }
                ok && bound <= loose
            });
        }
        // The cheap path is taken for tame cubics (most of them when nearly straight).
        assert!(settled_by_bound > 4000, "{settled_by_bound}");
    }

    #[test]
    fn full_circle_fits_in_few_cubics_and_keeps_area() {
        let e = Ellipse { center: Point::new(1.0, 1.0), u: Vec2::new(1.0, 0.0), a: 2.0, b: 2.0 };
        let chain = [Seg::arc_by_normals(e, 0.0, std::f64::consts::TAU)];
        let mut path = BezPath::new();
        let report = fit_chain(&chain, 0.01, &mut path);
        assert_eq!(report.exact_ranges, 0);
        let cubics = path.segments().count();
        assert!((2..=6).contains(&cubics), "{cubics}");
        let want = std::f64::consts::PI * 4.0;
        assert!((path.area() - want).abs() < 0.01 * 4.0 * std::f64::consts::PI);
    }
}
