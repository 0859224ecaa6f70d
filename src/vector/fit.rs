//! Curve fitting of exact chains with kurbo, verified piece by piece.
//!
//! A closed chain is cut at its corners (tangent turning more than [`CORNER_RAD`]) and around
//! backward arcs (cusps), and each smooth run of pieces is fitted by kurbo's `fit_to_cubic`
//! under recursive halving (the scheme of `fit_to_bezpath`, kept here so each cubic's source
//! range is known). Every cubic is then checked both ways against its source range: source
//! samples to the cubic (kurbo nearest) and cubic samples to the source (local search). A
//! cubic that fails is split again; below [`MAX_DEPTH`] halvings the exact pieces are written
//! instead, so the output never strays more than the tolerance from the exact chain.

use kurbo::{
    fit_to_cubic, BezPath, CubicBez, CurveFitSample, ParamCurve, ParamCurveDeriv, ParamCurveFit,
    PathEl, Point, Vec2,
};

use super::ellipse::{append_chain, Seg};
use super::segment_count;

/// Tangent turn (rad) at a joint beyond which the chain is cut instead of fitted across.
pub const CORNER_RAD: f64 = 0.3;
/// Chains whose exact form has at most this many segments are written exactly.
const SMALL_CHAIN_SEGMENTS: u64 = 8;
/// Ranges turning more than this (rad) are split without trying a cubic.
const MAX_CUBIC_TURN_RAD: f64 = 3.3;
/// Halvings before a range is written exactly.
const MAX_DEPTH: u32 = 12;
/// Samples per cubic in the verification, each way.
const CHECK_SAMPLES: usize = 16;

/// What fitting one chain produced.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FitReport {
    /// Ranges written as exact pieces because no verified cubic was found.
    pub exact_ranges: u64,
}

/// A smooth run of chain pieces, parametrized over [0, 1] by approximate arc length.
struct SmoothRun<'a> {
    segs: &'a [Seg],
    /// Parameter at the start of each piece, plus 1.0 at the end.
    knots: Vec<f64>,
    /// Tangent turning from the start to each knot, rad (absolute, summed).
    turning: Vec<f64>,
}

impl<'a> SmoothRun<'a> {
    fn new(segs: &'a [Seg]) -> SmoothRun<'a> {
        let lengths: Vec<f64> = segs.iter().map(|s| s.length().max(1e-300)).collect();
        let total: f64 = lengths.iter().sum();
        let mut knots = Vec::with_capacity(segs.len() + 1);
        let mut acc = 0.0;
        for l in &lengths {
            knots.push(acc / total);
            acc += l;
        }
        knots.push(1.0);
        let mut turning = Vec::with_capacity(segs.len() + 1);
        let mut acc = 0.0;
        for (i, seg) in segs.iter().enumerate() {
            if i > 0 {
                acc += joint_turn(&segs[i - 1], seg);
            }
            turning.push(acc);
            acc += seg.turning();
        }
        turning.push(acc);
        SmoothRun { segs, knots, turning }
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
        let idx = if sign < 0.0 {
            self.knots[1..n].partition_point(|&k| k < t)
        } else {
            self.knots[1..n].partition_point(|&k| k <= t)
        };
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

    /// Distance from `q` to the run between parameters t0 and t1. A fitted cubic follows its
    /// source in step, so the nearest source point is sought around `guess`: coarse samples
    /// over a window, then Gauss-Newton. A local minimum can only overstate the distance,
    /// which makes the check stricter, never looser.
    fn distance_to(&self, q: Point, guess: f64, t0: f64, t1: f64) -> f64 {
        let half = WINDOW * (t1 - t0);
        let (lo, hi) = ((guess - half).max(t0), (guess + half).min(t1));
        let dist2 = |t: f64| (self.point(t) - q).hypot2();
        let (mut best_t, mut best) = (lo, dist2(lo));
        for k in 1..=COARSE {
            let t = lo + (hi - lo) * k as f64 / COARSE as f64;
            let d = dist2(t);
            if d < best {
                (best_t, best) = (t, d);
            }
        }
        let mut t = best_t;
        for _ in 0..4 {
            let (p, d) = self.sample_pt_deriv(t);
            let dd = d.hypot2();
            if dd == 0.0 {
                break;
            }
            t = (t - (p - q).dot(d) / dd).clamp(lo, hi);
            best = best.min(dist2(t));
        }
        best.sqrt()
    }

    fn cubic_within(&self, c: &CubicBez, t0: f64, t1: f64, tol: f64) -> bool {
        (1..CHECK_SAMPLES).all(|k| {
            let f = k as f64 / CHECK_SAMPLES as f64;
            let p = self.point(t0 + (t1 - t0) * f);
            cubic_distance(c, p) <= tol
                && self.distance_to(c.eval(f), t0 + (t1 - t0) * f, t0, t1) <= tol
        })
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
    for _ in 0..4 {
        let d = deriv.eval(t).to_vec2();
        let dd = d.hypot2();
        if dd == 0.0 {
            break;
        }
        t = (t - (c.eval(t) - q).dot(d) / dd).clamp(0.0, 1.0);
        best = best.min(dist2(t));
    }
    best.sqrt()
}

/// Half-width of the search window for the nearest source point, as a fraction of the range.
const WINDOW: f64 = 0.25;
/// Coarse samples in that window.
const COARSE: usize = 8;

impl ParamCurveFit for SmoothRun<'_> {
    fn sample_pt_tangent(&self, t: f64, sign: f64) -> CurveFitSample {
        let (i, u) = self.locate(t, sign);
        let seg = &self.segs[i];
        CurveFitSample { p: seg.eval(u), tangent: seg.deriv(u) }
    }

    fn sample_pt_deriv(&self, t: f64) -> (Point, Vec2) {
        let (i, u) = self.locate(t, 1.0);
        let seg = &self.segs[i];
        let scale = 1.0 / (self.knots[i + 1] - self.knots[i]).max(1e-300);
        (seg.eval(u), seg.deriv(u) * scale)
    }

    fn break_cusp(&self, _range: std::ops::Range<f64>) -> Option<f64> {
        // Runs are cut at corners and cusps before fitting.
        None
    }
}

fn fit_range(
    run: &SmoothRun,
    t0: f64,
    t1: f64,
    tol: f64,
    depth: u32,
    path: &mut BezPath,
    report: &mut FitReport,
) {
    let (i0, _) = run.locate(t0, 1.0);
    let (i1, _) = run.locate(t1, -1.0);
    if i0 == i1 {
        if let Seg::Line(..) = run.segs[i0] {
            path.line_to(run.point(t1));
            return;
        }
    }
    // A cubic cannot follow more than about a half turn; skip hopeless (and slow) attempts.
    let hopeless = run.turning_between(t0, t1) > MAX_CUBIC_TURN_RAD;
    if let Some((c, _)) = (!hopeless).then(|| fit_to_cubic(run, t0..t1, tol)).flatten() {
        if run.cubic_within(&c, t0, t1, tol) {
            path.curve_to(c.p1, c.p2, c.p3);
            return;
        }
    }
    if depth >= MAX_DEPTH {
        run.append_exact(t0, t1, path, tol * EXACT_ARC_FRACTION);
        report.exact_ranges += 1;
        return;
    }
    // Split at the piece boundary nearest the middle when there is one: lines then come out
    // whole and sharp arcs (a flat contact's tips) get their own cubics.
    let mid = 0.5 * (t0 + t1);
    let split = run.knots[i0 + 1..=i1]
        .iter()
        .copied()
        .filter(|&k| k > t0 && k < t1)
        .min_by(|a, b| (a - mid).abs().total_cmp(&(b - mid).abs()))
        .unwrap_or(mid);
    fit_range(run, t0, split, tol, depth + 1, path, report);
    fit_range(run, split, t1, tol, depth + 1, path, report);
}

/// Tangent turn between the end of `a` and the start of `b`, rad (pi for a reversal).
fn joint_turn(a: &Seg, b: &Seg) -> f64 {
    let da = a.deriv(1.0);
    let db = b.deriv(0.0);
    if da.hypot2() == 0.0 || db.hypot2() == 0.0 {
        return 0.0;
    }
    da.cross(db).atan2(da.dot(db)).abs()
}

/// Fit accuracy as a fraction of the tolerance. Where two boundary curves cross at an angle
/// `a`, moving one by `d` moves the crossing (a corner of the filled region) by `d / sin a`;
/// half the tolerance keeps corners of crossings down to 30 degrees within it.
const FIT_FRACTION: f64 = 0.5;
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
pub fn fit_clean_chain(segs: &[Seg], head_on: &[bool], tol: f64, path: &mut BezPath) -> FitReport {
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

fn fit_local_chain(segs: &[Seg], head_on: &[bool], tol: f64, path: &mut BezPath) -> FitReport {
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
        arc.append_to(path, tol * FIT_FRACTION);
        path.close_path();
        return report;
    }
    // A cut before piece i when the joint is a corner, or around a backward arc.
    let turn_before = |i: usize| joint_turn(&segs[(i + n - 1) % n], &segs[i]);
    let cut_before = |i: usize| {
        let prev = &segs[(i + n - 1) % n];
        let cur = &segs[i];
        prev.is_reversed_arc() || cur.is_reversed_arc() || turn_before(i) > CORNER_RAD
    };
    let cuts: Vec<usize> = (0..n).filter(|&i| cut_before(i)).collect();
    let first = cuts.first().copied().unwrap_or(0);
    let rotated: Vec<Seg> = segs[first..].iter().chain(&segs[..first]).copied().collect();
    let turns: Vec<f64> = (0..n).map(|i| turn_before((i + first) % n)).collect();
    let mut bounds: Vec<usize> = cuts.iter().map(|&c| (c + n - first) % n).collect();
    if bounds.is_empty() {
        bounds.push(0);
    }
    bounds.push(n);
    // The exact chain itself when it is already small (hulls of flat contacts: four lines and
    // four sharp tips); otherwise whichever of exact and fitted has fewer segments.
    let mut raw = BezPath::new();
    append_chain(&rotated, &mut raw, exact_acc);
    let raw_count = segment_count(&raw);
    if n > 1 && raw_count <= SMALL_CHAIN_SEGMENTS {
        path.extend(raw);
        return report;
    }
    let mut exact = exact_near_cusps(&rotated, &turns, tol);
    for (k, e) in exact.iter_mut().enumerate() {
        *e |= head_on[(k + first) % n];
    }
    let mut fitted = BezPath::new();
    fitted.move_to(rotated[0].start());
    for w in bounds.windows(2) {
        let mut i = w[0];
        while i < w[1] {
            // Maximal runs of pieces to write exactly, or to fit.
            let mut j = i + 1;
            while j < w[1] && exact[j] == exact[i] {
                j += 1;
            }
            if exact[i] {
                for seg in &rotated[i..j] {
                    seg.append_to(&mut fitted, exact_acc);
                }
            } else {
                let run = SmoothRun::new(&rotated[i..j]);
                fit_range(&run, 0.0, 1.0, tol * FIT_FRACTION, 0, &mut fitted, &mut report);
            }
            i = j;
        }
    }
    fitted.close_path();
    let chosen = if raw_count < segment_count(&fitted) { raw } else { fitted };
    path.extend(chosen);
    report
}

/// Whether [`fit_clean_chain`] writes `segs` as they are (a lone ellipse, or a chain whose
/// exact form is at most [`SMALL_CHAIN_SEGMENTS`] long).
fn written_exactly(segs: &[Seg], tol: f64) -> bool {
    match segs {
        [] | [Seg::Arc { .. }] => true,
        _ if segs.len() as u64 <= SMALL_CHAIN_SEGMENTS => {
            let mut raw = BezPath::new();
            append_chain(segs, &mut raw, tol * EXACT_ARC_FRACTION);
            segment_count(&raw) <= SMALL_CHAIN_SEGMENTS
        }
        _ => false,
    }
}

/// Drops pieces too short to carry a direction; chains go through this before marking and
/// fitting so that piece indices agree.
pub fn clean_chain(chain: &[Seg]) -> Vec<Seg> {
    chain.iter().copied().filter(|s| s.length() > 1e-12).collect()
}

/// Pieces to write exactly because a bristle's boundary meets itself head-on there: pieces of
/// the bristle's (cleaned) chains within a tolerance of each other, directions within 25
/// degrees of opposite, and (within one chain) not neighbours and more than eight tolerances
/// apart along it. There the filled region has a thin wedge or gap between two boundary
/// curves, and a fit error `d` moves its tip by `d / sin a` for an angle `a` between them:
/// both sides are written exactly over that reach (at most 50 tolerances) around the
/// encounter. Chains of one bristle are taken together because abutting pieces (split joins,
/// overlapping runs) meet across chains too.
pub fn head_on_marks(chains: &[Vec<Seg>], tol: f64) -> Vec<Vec<bool>> {
    let mut marks: Vec<Vec<bool>> = chains.iter().map(|c| vec![false; c.len()]).collect();
    // Chains written exactly anyway still count as the other side of an encounter, but two of
    // them need no check against each other.
    let exact_chain: Vec<bool> = chains.iter().map(|c| written_exactly(c, tol)).collect();
    if exact_chain.iter().all(|&e| e) {
        return marks;
    }
    // Short straight pieces along the chains: (start, end, chain, seg), the length along the
    // chain at each piece's start, and each chain's length.
    let step = 4.0 * tol;
    let mut pieces: Vec<(Point, Point, usize, usize)> = Vec::new();
    let mut along: Vec<f64> = Vec::new();
    let mut totals: Vec<f64> = Vec::with_capacity(chains.len());
    for (c, chain) in chains.iter().enumerate() {
        let mut total = 0.0;
        for (i, seg) in chain.iter().enumerate() {
            let k = ((seg.length() / step).ceil() as usize).clamp(1, 256);
            let mut prev = seg.start();
            for j in 1..=k {
                let p = seg.eval(j as f64 / k as f64);
                pieces.push((prev, p, c, i));
                along.push(total);
                total += (p - prev).hypot();
                prev = p;
            }
        }
        totals.push(total);
    }
    let near = tol;
    // Closer than this along a chain, the two sides belong to one smooth turn (a contact's
    // tip) that a fit follows as a whole.
    let min_along = 8.0 * tol;
    let cell = step.max(near);
    let key = |p: Point| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64);
    let mut grid: std::collections::HashMap<(i64, i64), Vec<u32>> =
        std::collections::HashMap::new();
    let pad = 0.5 * near;
    for (idx, &(a, b, _, _)) in pieces.iter().enumerate() {
        // Pieces within `near` of each other have padded boxes sharing a cell.
        let k0 = key(Point::new(a.x.min(b.x) - pad, a.y.min(b.y) - pad));
        let k1 = key(Point::new(a.x.max(b.x) + pad, a.y.max(b.y) + pad));
        for x in k0.0..=k1.0 {
            for y in k0.1..=k1.1 {
                grid.entry((x, y)).or_default().push(idx as u32);
            }
        }
    }
    // Largest reach per flagged piece (marking is a union, so cell order does not matter).
    let mut zones: std::collections::HashMap<(usize, usize), f64> =
        std::collections::HashMap::new();
    for members in grid.values() {
        for (u, &pi) in members.iter().enumerate() {
            let (a0, a1, ca, i) = pieces[pi as usize];
            let da = a1 - a0;
            // Each pair once: a fitted piece against any later piece, or against any earlier
            // piece of an exactly written chain.
            for (v, &pj) in members.iter().enumerate() {
                let (b0, b1, cb, j) = pieces[pj as usize];
                let wanted = if exact_chain[ca] { false } else { v > u || exact_chain[cb] };
                if !wanted {
                    continue;
                }
                let db = b1 - b0;
                let (la, lb) = (da.hypot(), db.hypot());
                if la == 0.0 || lb == 0.0 || da.dot(db) > -0.9 * la * lb {
                    continue;
                }
                if ca == cb {
                    let n = chains[ca].len();
                    let apart = (i + n - j) % n;
                    let gap = (along[pi as usize] - along[pj as usize]).abs();
                    let total = totals[ca];
                    if apart <= 1 || apart >= n - 1 || gap.min(total - gap) < min_along {
                        continue;
                    }
                }
                if segment_distance(a0, a1, b0, b1) > near {
                    continue;
                }
                let sin = (da.cross(db) / (la * lb)).abs().max(0.02);
                let reach = (tol / sin).min(50.0 * tol);
                for k in [(ca, i), (cb, j)] {
                    let r = zones.entry(k).or_insert(0.0);
                    *r = r.max(reach);
                }
            }
        }
    }
    for ((c, i), reach) in zones {
        mark_around(&chains[c], i, reach, &mut marks[c]);
    }
    marks
}

/// Marks piece `i` and its neighbours both ways until `reach` mm of chain is covered.
fn mark_around(segs: &[Seg], i: usize, reach: f64, exact: &mut [bool]) {
    let n = segs.len();
    exact[i] = true;
    for dir in [1, n - 1] {
        let mut covered = 0.0;
        let mut k = i;
        for _ in 0..n {
            k = (k + dir) % n;
            if covered >= reach {
                break;
            }
            exact[k] = true;
            covered += segs[k].length();
        }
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
    let mut exact: Vec<bool> = segs.iter().map(|s| s.is_reversed_arc()).collect();
    let cusps = (0..n).filter(|&i| turns[i] > CUSP_RAD);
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
    use crate::vector::ellipse::Ellipse;
    use kurbo::Shape;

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
