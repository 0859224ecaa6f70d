//! Stamps: the contact ellipses of all bristles at one instant, rasterized with analytic
//! anti-aliased coverage into a mask that covers only the stamp's bounds.
//!
//! Coverage model: 8 x 8 sample points per pixel, kept as a 64-bit mask per pixel, so the
//! union of ellipses is exact at sample resolution (a bitwise OR) however thin and close
//! together the bristles are, across bristles within a stamp and across the stamps of a
//! stroke, like the nonzero fill of the vector output; coverage is `popcount / 64`.
//! Per sub-scanline the ellipse's span is solved analytically; a pixel inside the spans of
//! all 8 sub-scanlines is set whole without per-sample work, and only the pixels at the span
//! ends compute their sample bits (a shift and mask per sub-scanline).

use crate::stroke::{ContactPose, StrokeContacts};

/// Largest half axis of a contact ellipse accepted, mm.
pub const MAX_CONTACT_RADIUS_MM: f64 = 50.0;

/// A contact ellipse in canvas pixels: pixel `(i, j)` is the unit square `[i, i+1] x [j, j+1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipsePx {
    pub center: [f64; 2],
    /// Half axes `a` (along `angle_rad`) and `b`, px.
    pub radii: [f64; 2],
    pub angle_rad: f64,
}

impl EllipsePx {
    /// The pose in pixels of a canvas whose top-left corner is at `origin_mm`, at `px_per_mm`.
    /// `None` for poses that are not finite, have no area, or are larger than any bristle
    /// contact can be ([`MAX_CONTACT_RADIUS_MM`]; they would only cost memory).
    pub fn from_pose(pose: &ContactPose, origin_mm: [f64; 2], px_per_mm: f64) -> Option<Self> {
        if pose.radii_mm.iter().any(|&r| r > MAX_CONTACT_RADIUS_MM) {
            return None;
        }
        let e = EllipsePx {
            center: [
                (pose.center_mm[0] - origin_mm[0]) * px_per_mm,
                (pose.center_mm[1] - origin_mm[1]) * px_per_mm,
            ],
            radii: [pose.radii_mm[0] * px_per_mm, pose.radii_mm[1] * px_per_mm],
            angle_rad: pose.angle_rad,
        };
        let finite =
            e.center.iter().chain(&e.radii).all(|v| v.is_finite()) && e.angle_rad.is_finite();
        (finite && e.radii[0] > 0.0 && e.radii[1] > 0.0).then_some(e)
    }

    /// Area, px^2.
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radii[0] * self.radii[1]
    }

    /// Axis-aligned bounds `[x0, y0, x1, y1]` of the pixels it may touch (x1, y1 exclusive).
    pub fn pixel_bounds(&self) -> [i64; 4] {
        let g = Geometry::new(self);
        [
            (self.center[0] - g.ex).floor() as i64,
            (self.center[1] - g.ey).floor() as i64,
            (self.center[0] + g.ex).ceil() as i64,
            (self.center[1] + g.ey).ceil() as i64,
        ]
    }
}

/// Sample rows (and columns) per pixel.
pub const SUBSAMPLES: usize = 8;

/// The ellipse and its row-span quadratic `A dx^2 + B dx dy + C dy^2 = 1`.
struct Geometry {
    /// `1 / (a b)^2`.
    inv_ab2: f64,
    qa: f64,
    /// `1 / A`.
    inv_qa: f64,
    qb: f64,
    /// Half extents along x and y, px.
    ex: f64,
    ey: f64,
}

impl Geometry {
    fn new(e: &EllipsePx) -> Self {
        let [a, b] = e.radii;
        let (sin, cos) = e.angle_rad.sin_cos();
        let (ia2, ib2) = (1.0 / (a * a), 1.0 / (b * b));
        let qa = cos * cos * ia2 + sin * sin * ib2;
        Geometry {
            inv_ab2: ia2 * ib2,
            qa,
            inv_qa: 1.0 / qa,
            qb: 2.0 * cos * sin * (ia2 - ib2),
            ex: (a * a * cos * cos + b * b * sin * sin).sqrt(),
            ey: (a * a * sin * sin + b * b * cos * cos).sqrt(),
        }
    }

    /// The ellipse's x-span `(left, right)` relative to the centre at row offset `dy`, or
    /// `None` beyond its top and bottom.
    #[inline]
    fn span(&self, dy: f64) -> Option<(f64, f64)> {
        // disc/4 of the row quadratic; 4AC - B^2 = 4 / (a b)^2.
        let disc = self.qa - dy * dy * self.inv_ab2;
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        let mid = -0.5 * self.qb * dy;
        Some(((mid - root) * self.inv_qa, (mid + root) * self.inv_qa))
    }
}

/// A stamp's coverage, `w x h` pixels from canvas pixel `(x0, y0)`, row-major: per pixel a
/// mask of the 8 x 8 sample points inside (bit `8 * row + column`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StampMask {
    pub x0: i64,
    pub y0: i64,
    pub w: usize,
    pub h: usize,
    pub samples: Vec<u64>,
    /// Per row, the half-open range of columns that may be non-zero (empty when `lo >= hi`).
    pub row_spans: Vec<(u32, u32)>,
    /// Per contacting bristle (in bristle order), its id and its own mask: the union above is
    /// the OR of these. Empty for a mask of bare shapes ([`rasterize_stamp`]): the painter
    /// then counts the whole mask as one bristle.
    pub bristles: Vec<(u32, StampMask)>,
}

/// Coverage 0..1 of a sample mask.
#[inline]
pub fn mask_coverage(samples: u64) -> f32 {
    samples.count_ones() as f32 * (1.0 / 64.0)
}

impl StampMask {
    /// Coverage at canvas pixel (x, y), 0 outside the mask.
    pub fn at(&self, x: i64, y: i64) -> f32 {
        let (i, j) = (x - self.x0, y - self.y0);
        if i < 0 || j < 0 || i as usize >= self.w || j as usize >= self.h {
            return 0.0;
        }
        mask_coverage(self.samples[j as usize * self.w + i as usize])
    }

    /// Sum of coverage, px^2.
    pub fn area(&self) -> f64 {
        self.samples.iter().map(|s| s.count_ones() as f64).sum::<f64>() / 64.0
    }

    fn reset(&mut self, bounds: [i64; 4]) {
        self.x0 = bounds[0];
        self.y0 = bounds[1];
        self.w = (bounds[2] - bounds[0]).max(0) as usize;
        self.h = (bounds[3] - bounds[1]).max(0) as usize;
        self.samples.clear();
        self.samples.resize(self.w * self.h, 0);
        self.row_spans.clear();
        self.row_spans.resize(self.h, (u32::MAX, 0));
    }
}

/// Union of the pixel bounds of `ellipses`, clipped to `clip` = `[x0, y0, x1, y1]`.
pub fn stamp_bounds(ellipses: &[EllipsePx], clip: [i64; 4]) -> [i64; 4] {
    let mut b = [i64::MAX, i64::MAX, i64::MIN, i64::MIN];
    for e in ellipses {
        let eb = e.pixel_bounds();
        b = [b[0].min(eb[0]), b[1].min(eb[1]), b[2].max(eb[2]), b[3].max(eb[3])];
    }
    let c = [b[0].max(clip[0]), b[1].max(clip[1]), b[2].min(clip[2]), b[3].min(clip[3])];
    if c[0] >= c[2] || c[1] >= c[3] {
        [clip[0], clip[1], clip[0], clip[1]]
    } else {
        c
    }
}

/// Rasterizes the union of `ellipses` into `mask`, covering only their bounds within `clip`
/// (the canvas, `[x0, y0, x1, y1]` in pixels). The mask's buffers are reused.
pub fn rasterize_stamp(ellipses: &[EllipsePx], clip: [i64; 4], mask: &mut StampMask) {
    mask.reset(stamp_bounds(ellipses, clip));
    mask.bristles.clear();
    if mask.w == 0 || mask.h == 0 {
        return;
    }
    for e in ellipses {
        rasterize_ellipse(e, mask);
    }
    for span in &mut mask.row_spans {
        if span.0 >= span.1 {
            *span = (0, 0);
        }
    }
}

/// Rasterizes a stamp bristle by bristle: each bristle's shapes (its pose and in-betweens)
/// into its own mask in `mask.bristles`, and their union into `mask`. The painter composites
/// each bristle's coverage separately, so bristles compound like the vector output's paths.
pub fn rasterize_stamp_bristles(stamp: &Stamp, clip: [i64; 4], mask: &mut StampMask) {
    mask.reset(stamp_bounds(&stamp.shapes, clip));
    let n = stamp.bristle_ids.len().min(stamp.shape_ends.len());
    let mut parts = std::mem::take(&mut mask.bristles);
    parts.resize_with(n, Default::default);
    let mut start = 0usize;
    for (k, part) in parts.iter_mut().enumerate() {
        let end = (stamp.shape_ends[k] as usize).clamp(start, stamp.shapes.len());
        part.0 = stamp.bristle_ids[k];
        rasterize_stamp(&stamp.shapes[start..end], clip, &mut part.1);
        start = end;
        let b = &part.1;
        if b.w == 0 || mask.w == 0 {
            continue;
        }
        let (dx, dy) = ((b.x0 - mask.x0) as usize, (b.y0 - mask.y0) as usize);
        for row in 0..b.h {
            let (s0, s1) = b.row_spans[row];
            if s0 >= s1 {
                continue;
            }
            let my = row + dy;
            let src = &b.samples[row * b.w + s0 as usize..row * b.w + s1 as usize];
            let o = my * mask.w + dx + s0 as usize;
            for (d, &v) in mask.samples[o..o + src.len()].iter_mut().zip(src) {
                *d |= v;
            }
            let span = &mut mask.row_spans[my];
            span.0 = span.0.min(s0 + dx as u32);
            span.1 = span.1.max(s1 + dx as u32);
        }
    }
    mask.bristles = parts;
    for span in &mut mask.row_spans {
        if span.0 >= span.1 {
            *span = (0, 0);
        }
    }
}

/// `v.ceil() as i64` without a libm call (the baseline x86-64 target has no rounding
/// instruction); saturates like `as`.
#[inline(always)]
fn ceil_i64(v: f64) -> i64 {
    let t = v as i64;
    t.saturating_add(((t as f64) < v) as i64)
}

/// `v.floor() as i64`, see [`ceil_i64`].
#[inline(always)]
fn floor_i64(v: f64) -> i64 {
    let t = v as i64;
    t.saturating_sub(((t as f64) > v) as i64)
}

/// Sample bits of one sub-scanline over a pixel whose samples inside the span are those
/// with indices `lo..=hi` (relative to the pixel's first sample; any range). Branch-free.
#[inline(always)]
fn row_bits(lo: i64, hi: i64) -> u64 {
    let n = SUBSAMPLES as i64;
    let lo = lo.clamp(0, n);
    let end = (hi + 1).clamp(lo, n);
    ((1u64 << end) - (1u64 << lo)) & 0xFF
}

fn rasterize_ellipse(e: &EllipsePx, mask: &mut StampMask) {
    const N: usize = SUBSAMPLES;
    const NF: f64 = SUBSAMPLES as f64;
    let g = Geometry::new(e);
    let [cx, cy] = e.center;
    let row_lo = ((cy - g.ey).floor() as i64).max(mask.y0);
    let row_hi = ((cy + g.ey).ceil() as i64).min(mask.y0 + mask.h as i64);
    let (mx0, mx1) = (mask.x0, mask.x0 + mask.w as i64);
    // Per sub-scanline, the global indices (canvas px * 8) of the first and last sample
    // inside the span; sample j sits at (j + 0.5) / 8.
    let (mut first, mut last) = ([0i64; N], [0i64; N]);
    for y in row_lo..row_hi {
        let (mut lo, mut hi) = (i64::MAX, i64::MIN);
        let (mut full_lo, mut full_hi) = (i64::MIN, i64::MAX);
        for s in 0..N {
            let dy = y as f64 + (s as f64 + 0.5) / NF - cy;
            let (f, l) = match g.span(dy) {
                Some((l, r)) => (ceil_i64((cx + l) * NF - 0.5), floor_i64((cx + r) * NF - 0.5)),
                None => (i64::MAX / 4, i64::MIN / 4),
            };
            (first[s], last[s]) = (f, l);
            if f <= l {
                lo = lo.min(f);
                hi = hi.max(l);
            }
            full_lo = full_lo.max(f);
            full_hi = full_hi.min(l);
        }
        if lo > hi {
            continue;
        }
        let x_lo = lo.div_euclid(N as i64).max(mx0);
        let x_hi = (hi.div_euclid(N as i64) + 1).min(mx1);
        if x_lo >= x_hi {
            continue;
        }
        // Pixels whose 64 samples are all inside.
        let (in_lo, in_hi) = if full_lo <= full_hi {
            let in_lo = (-((-full_lo).div_euclid(N as i64))).clamp(x_lo, x_hi);
            let in_hi = ((full_hi - (N as i64 - 1)).div_euclid(N as i64) + 1).clamp(in_lo, x_hi);
            (in_lo, in_hi)
        } else {
            (x_hi, x_hi)
        };
        let row = (y - mask.y0) as usize;
        let cells = &mut mask.samples[row * mask.w..(row + 1) * mask.w];
        for cell in &mut cells[(in_lo - mx0) as usize..(in_hi - mx0) as usize] {
            *cell = u64::MAX;
        }
        // Outside the whole pixels, each sub-scanline sets its bits over its own span only.
        for s in 0..N {
            let (f, l) = (first[s], last[s]);
            if f > l {
                continue;
            }
            let (pf, pl) = (f.div_euclid(N as i64), l.div_euclid(N as i64) + 1);
            let shift = 8 * s;
            for range in [pf.max(x_lo)..pl.min(in_lo), pf.max(in_hi)..pl.min(x_hi)] {
                for x in range {
                    let base = x * N as i64;
                    cells[(x - mx0) as usize] |= row_bits(f - base, l - base) << shift;
                }
            }
        }
        let span = &mut mask.row_spans[row];
        span.0 = span.0.min((x_lo - mx0) as u32);
        span.1 = span.1.max((x_hi - mx0) as u32);
    }
}

/// One stamp of a stroke: its index, the contacting bristles' pose ellipses (with bristle
/// ids, in bristle order), and the shapes to rasterize: the poses plus, for each bristle also
/// in contact at the previous stamp, ellipses interpolated between its two poses.
#[derive(Debug, Clone, PartialEq)]
pub struct Stamp {
    pub index: u32,
    pub bristle_ids: Vec<u32>,
    pub ellipses: Vec<EllipsePx>,
    pub shapes: Vec<EllipsePx>,
    /// Per bristle (as `bristle_ids`), the end of its shapes in `shapes` (they start where
    /// the previous bristle's end).
    pub shape_ends: Vec<u32>,
}

/// Most interpolated ellipses between two poses of one bristle.
const MAX_IN_BETWEEN: usize = 64;

/// Ellipses interpolated between consecutive poses `p` and `q` of one bristle (both
/// excluded), spaced so that consecutive ones are at most a half axis apart along and
/// across the axis (and where rotation moves the tips): their union with the poses fills the
/// area the bristle swept between the two stamps, as the vector sweep's hull does, however
/// far apart the stamps are (up to [`MAX_IN_BETWEEN`] steps).
pub fn in_between(p: &EllipsePx, q: &EllipsePx, out: &mut Vec<EllipsePx>) {
    // Steps finer than the sample spacing (1/8 px) add nothing the samples can see.
    const MIN_HALF: f64 = 1.0 / 8.0;
    let (dx, dy) = (q.center[0] - p.center[0], q.center[1] - p.center[1]);
    let half_turn = std::f64::consts::PI;
    let mut turn = q.angle_rad - p.angle_rad;
    turn -= half_turn * (turn / half_turn).round();
    let (sin, cos) = p.angle_rad.sin_cos();
    let along = (dx * cos + dy * sin).abs();
    let across = (dy * cos - dx * sin).abs();
    let a = p.radii[0].min(q.radii[0]).max(MIN_HALF);
    let b = p.radii[1].min(q.radii[1]).max(MIN_HALF);
    let tip = p.radii[0].max(q.radii[0]) * turn.abs();
    let steps = (along / a).max(across / b).max(tip / b).ceil();
    let n = if steps.is_finite() { (steps as usize).min(MAX_IN_BETWEEN) } else { 0 };
    for j in 1..n {
        let t = j as f64 / n as f64;
        let lerp = |u: f64, v: f64| u + t * (v - u);
        out.push(EllipsePx {
            center: [lerp(p.center[0], q.center[0]), lerp(p.center[1], q.center[1])],
            radii: [lerp(p.radii[0], q.radii[0]), lerp(p.radii[1], q.radii[1])],
            angle_rad: p.angle_rad + t * turn,
        });
    }
}

/// Regroups a stroke's per-bristle contact runs into stamps, in stamp order, converting to
/// canvas pixels, with the in-between shapes of [`in_between`] for consecutive poses of a run
/// (stamp indices one apart or equal). Poses that are not finite or have no area are dropped.
pub fn stamps_from_contacts(
    contacts: &StrokeContacts,
    origin_mm: [f64; 2],
    px_per_mm: f64,
) -> Vec<Stamp> {
    type Entry = (u32, usize, u32, EllipsePx, Vec<EllipsePx>);
    let mut all: Vec<Entry> = Vec::new();
    for (order, bristle) in contacts.bristles.iter().enumerate() {
        for run in &bristle.runs {
            let mut prev: Option<(u32, EllipsePx)> = None;
            for pose in run {
                let Some(e) = EllipsePx::from_pose(pose, origin_mm, px_per_mm) else {
                    prev = None;
                    continue;
                };
                let mut extra = Vec::new();
                // Consecutive poses of a run (labels one apart, or equal for a pose between
                // stamps and the stamp's own): the vector sweep's hull joins them.
                if let Some((stamp, p)) = prev {
                    if pose.stamp == stamp || stamp.checked_add(1) == Some(pose.stamp) {
                        in_between(&p, &e, &mut extra);
                    }
                }
                all.push((pose.stamp, order, bristle.id, e, extra));
                prev = Some((pose.stamp, e));
            }
        }
    }
    // Stable on (stamp, bristle order): deterministic whatever the input order of runs.
    all.sort_by_key(|&(stamp, order, _, _, _)| (stamp, order));
    let mut stamps: Vec<Stamp> = Vec::new();
    for (stamp, _, id, e, extra) in all {
        if stamps.last().map(|s| s.index) != Some(stamp) {
            stamps.push(Stamp {
                index: stamp,
                bristle_ids: Vec::new(),
                ellipses: Vec::new(),
                shapes: Vec::new(),
                shape_ends: Vec::new(),
            });
        }
        if let Some(s) = stamps.last_mut() {
            s.bristle_ids.push(id);
            s.ellipses.push(e);
            s.shapes.push(e);
            s.shapes.extend(extra);
            s.shape_ends.push(s.shapes.len() as u32);
        }
    }
    stamps
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mask_of(e: EllipsePx) -> StampMask {
        let mut m = StampMask::default();
        rasterize_stamp(&[e], [-1000, -1000, 1000, 1000], &mut m);
        m
    }

    #[test]
    fn area_matches_ellipse_for_sizes_and_angles() {
        for &(a, b) in &[(20.0, 8.0), (6.0, 3.0), (40.0, 1.2), (3.0, 0.2)] {
            for k in 0..8 {
                let angle = k as f64 * 0.41;
                let e = EllipsePx { center: [10.3, -4.7], radii: [a, b], angle_rad: angle };
                let m = mask_of(e);
                let rel = (m.area() - e.area()).abs() / e.area();
                let tolerance = if b < 1.0 { 0.1 } else { 0.01 };
                assert!(
                    rel < tolerance,
                    "a {a} b {b} angle {angle}: area {} vs {}",
                    m.area(),
                    e.area()
                );
            }
        }
    }

    #[test]
    fn hairline_area_is_unbiased_over_placements() {
        // A single tiny ellipse hits only a few samples; averaged over placements the area
        // is right.
        let mut total = 0.0;
        let mut exact = 0.0;
        for k in 0..200 {
            let f = k as f64;
            let e = EllipsePx {
                center: [(f * 0.618).fract() * 3.0, (f * 0.414).fract() * 3.0],
                radii: [0.6, 0.08],
                angle_rad: f * 0.37,
            };
            total += mask_of(e).area();
            exact += e.area();
        }
        assert!((total - exact).abs() / exact < 0.03, "{total} vs {exact}");
    }

    #[test]
    fn fast_rounding_matches_std() {
        for v in [-2.5, -2.0, -0.3, 0.0, 0.3, 1.0, 7.999, 1e300, -1e300] {
            assert_eq!(ceil_i64(v), v.ceil() as i64, "{v}");
            assert_eq!(floor_i64(v), v.floor() as i64, "{v}");
        }
    }

    #[test]
    fn sample_bits_of_a_span() {
        assert_eq!(row_bits(0, 7), 0xFF);
        assert_eq!(row_bits(4, 9), 0xF0);
        assert_eq!(row_bits(2, 2), 0b100);
        assert_eq!(row_bits(3, 2), 0);
        assert_eq!(row_bits(-40, 0), 1);
        assert_eq!(row_bits(8, 20), 0);
    }

    #[test]
    fn interior_is_one_and_far_outside_is_zero() {
        let e = EllipsePx { center: [0.0, 0.0], radii: [10.0, 5.0], angle_rad: 0.3 };
        let m = mask_of(e);
        assert_eq!(m.at(0, 0), 1.0);
        assert_eq!(m.at(-1, -1), 1.0);
        assert_eq!(m.at(0, 12), 0.0);
        assert_eq!(m.at(14, 0), 0.0);
        // A boundary pixel has partial coverage.
        let edge = m.at(-10, -4);
        assert!(edge > 0.0 && edge < 1.0, "{edge}");
    }

    #[test]
    fn union_is_max_not_sum() {
        let e = EllipsePx { center: [0.0, 0.0], radii: [3.0, 0.2], angle_rad: 0.0 };
        let mut m = StampMask::default();
        rasterize_stamp(&[e], [-100, -100, 100, 100], &mut m);
        let single = m.area();
        rasterize_stamp(&[e, e], [-100, -100, 100, 100], &mut m);
        assert_eq!(m.area(), single);
    }

    #[test]
    fn in_betweens_fill_the_gap_between_far_poses() {
        let p = EllipsePx { center: [0.0, 0.0], radii: [4.0, 1.0], angle_rad: 0.0 };
        // Sideways by 10 px: steps of at most 1 px (the minor half axis) across.
        let q = EllipsePx { center: [0.0, 10.0], ..p };
        let mut out = Vec::new();
        in_between(&p, &q, &mut out);
        assert_eq!(out.len(), 9);
        let mut m = StampMask::default();
        let mut all = vec![p, q];
        all.extend(&out);
        rasterize_stamp(&all, [-50, -50, 50, 50], &mut m);
        // The band between the two poses is covered.
        for y in 0..10 {
            assert_eq!(m.at(0, y), 1.0, "y {y}");
        }
        // Along the axis by 3 px: the ellipses overlap already.
        out.clear();
        in_between(&p, &EllipsePx { center: [3.0, 0.0], ..p }, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn bounds_are_clipped_to_the_canvas() {
        let e = EllipsePx { center: [2.0, 2.0], radii: [10.0, 10.0], angle_rad: 0.0 };
        let mut m = StampMask::default();
        rasterize_stamp(&[e], [0, 0, 50, 50], &mut m);
        assert_eq!((m.x0, m.y0, m.w, m.h), (0, 0, 12, 12));
        assert_eq!(m.samples[0], u64::MAX);
        assert_eq!(m.at(0, 0), 1.0);
    }
}
