//! Exactness metrics for filled paths (nonzero rule), used by the tests and by `bench`.
//!
//! Paths are flattened finely into edges. Winding numbers come from scanlines over an edge
//! index bucketed by rows, so every line is exact along its length: the symmetric-difference
//! area is the integral over rows of the length where exactly one region is filled, and the
//! minimum winding is taken over every interval of every line. Region boundary points are where
//! a line passes between winding 0 and non-zero; four families of lines 45 degrees apart give
//! boundary points about a line spacing apart (for the Hausdorff distance, via a 2-d tree) and
//! the perimeter by the Cauchy-Crofton formula. Interior edges (overlapping hulls, loops) are
//! never boundary points, so these measure the filled regions, not the path data.
//!
//! Two Hausdorff distances: between the boundaries (the exactness tests' measure, which
//! counts a hole or crack by its distance to the outline), and between the filled regions as point sets (points sampled inside the runs
//! filled by one region only, against the other's boundary), which is what `bench` compares
//! runs by: an unfilled sliver between two bristle tracks costs half its width there, and its
//! distance to the nearest outer boundary in the other.

use kurbo::{BezPath, PathEl, Point, Rect};

/// A flattened path: its closed polygon edges, indexed by rows of y.
pub struct Flat {
    edges: Vec<(Point, Point)>,
    bbox: Rect,
    row_height: f64,
    rows: Vec<Vec<u32>>,
}

impl Flat {
    /// Flattens `path` to within `accuracy_mm`, closing every subpath.
    pub fn new(path: &BezPath, accuracy_mm: f64) -> Flat {
        let mut edges = Vec::new();
        let mut start = Point::ZERO;
        let mut last = Point::ZERO;
        let mut open = false;
        kurbo::flatten(path, accuracy_mm, |el| match el {
            PathEl::MoveTo(p) => {
                if open && last != start {
                    edges.push((last, start));
                }
                start = p;
                last = p;
                open = true;
            }
            PathEl::LineTo(p) => {
                edges.push((last, p));
                last = p;
            }
            PathEl::ClosePath => {
                if last != start {
                    edges.push((last, start));
                }
                last = start;
                open = false;
            }
            _ => {}
        });
        if open && last != start {
            edges.push((last, start));
        }
        Flat::from_edges(edges)
    }

    /// Indexes closed polygon edges.
    fn from_edges(edges: Vec<(Point, Point)>) -> Flat {
        let bbox = edges
            .iter()
            .map(|&(a, b)| Rect::from_points(a, b))
            .reduce(|a, b| a.union(b))
            .unwrap_or(Rect::ZERO);
        let n_rows = edges.len().clamp(1, 1 << 18);
        let row_height = (bbox.height() / n_rows as f64).max(1e-12);
        let mut rows = vec![Vec::new(); n_rows];
        for (i, &(a, b)) in edges.iter().enumerate() {
            let r0 = ((a.y.min(b.y) - bbox.y0) / row_height).floor() as isize;
            let r1 = ((a.y.max(b.y) - bbox.y0) / row_height).floor() as isize;
            for r in r0.max(0)..=r1.min(n_rows as isize - 1) {
                rows[r as usize].push(i as u32);
            }
        }
        Flat { edges, bbox, row_height, rows }
    }

    /// The same edges turned by `-angle` about the origin (so lines at `angle` become rows).
    fn rotated(&self, angle: f64) -> Flat {
        let (s, c) = angle.sin_cos();
        let rot = |p: Point| Point::new(c * p.x + s * p.y, -s * p.x + c * p.y);
        Flat::from_edges(self.edges.iter().map(|&(a, b)| (rot(a), rot(b))).collect())
    }

    pub fn bounds(&self) -> Rect {
        self.bbox
    }

    fn row_edges(&self, y: f64) -> &[u32] {
        if y < self.bbox.y0 || y > self.bbox.y1 {
            return &[];
        }
        let r = ((y - self.bbox.y0) / self.row_height).floor() as usize;
        &self.rows[r.min(self.rows.len() - 1)]
    }

    /// Crossings of the line at height `y`: (x, winding change when passing left to right),
    /// sorted by x.
    fn crossings(&self, y: f64) -> Vec<(f64, i32)> {
        let mut out: Vec<(f64, i32)> = self
            .row_edges(y)
            .iter()
            .filter_map(|&i| {
                let (a, b) = self.edges[i as usize];
                ((a.y <= y) != (b.y <= y)).then(|| {
                    let x = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
                    // Passing an upward edge (positive orientation's right side) leaves it.
                    (x, if b.y > a.y { -1 } else { 1 })
                })
            })
            .collect();
        out.sort_by(|p, q| p.0.total_cmp(&q.0));
        out
    }

    /// Winding number at `p` (positive orientation counts +1 inside).
    pub fn winding_at(&self, p: Point) -> i32 {
        self.row_edges(p.y)
            .iter()
            .map(|&i| {
                let (a, b) = self.edges[i as usize];
                if (a.y <= p.y) == (b.y <= p.y) {
                    return 0;
                }
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                match (x > p.x, b.y > a.y) {
                    (true, true) => 1,
                    (true, false) => -1,
                    _ => 0,
                }
            })
            .sum()
    }
}

/// Nearest-point queries over a point set: a 2-d tree stored in one array (each range's
/// median point splits it, on x and y by turns). Exact, and about log2(n) steps for near and
/// far queries alike: a bristle's region present in one run only puts query points
/// millimetres from the other run's boundary, where grid rings or band scans read
/// thousands of points per query.
struct PointTree {
    points: Vec<Point>,
}

impl PointTree {
    fn new(mut points: Vec<Point>) -> PointTree {
        fn build(pts: &mut [Point], depth: usize) {
            if pts.len() <= 1 {
                return;
            }
            let mid = pts.len() / 2;
            let key = |p: &Point| if depth.is_multiple_of(2) { p.x } else { p.y };
            pts.select_nth_unstable_by(mid, |a, b| key(a).total_cmp(&key(b)));
            let (lo, hi) = pts.split_at_mut(mid);
            build(lo, depth + 1);
            build(&mut hi[1..], depth + 1);
        }
        build(&mut points, 0);
        PointTree { points }
    }

    /// The distance from `q` to the nearest point if it exceeds `floor`, else some distance
    /// at most `floor` (the search stops at the first point that close): a farthest-point
    /// search needs exact distances only for the points that could raise its maximum.
    fn nearest_distance_above(&self, q: Point, floor: f64) -> f64 {
        fn search(pts: &[Point], depth: usize, q: Point, floor2: f64, best2: &mut f64) {
            if pts.is_empty() || *best2 <= floor2 {
                return;
            }
            let mid = pts.len() / 2;
            let p = pts[mid];
            *best2 = best2.min((p - q).hypot2());
            let diff = if depth.is_multiple_of(2) { q.x - p.x } else { q.y - p.y };
            let (near, far) = if diff < 0.0 {
                (&pts[..mid], &pts[mid + 1..])
            } else {
                (&pts[mid + 1..], &pts[..mid])
            };
            search(near, depth + 1, q, floor2, best2);
            if diff * diff < *best2 {
                search(far, depth + 1, q, floor2, best2);
            }
        }
        let mut best2 = f64::INFINITY;
        search(&self.points, 0, q, floor * floor, &mut best2);
        best2.sqrt()
    }
}

/// How a filled path compares with a reference region (both nonzero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// Hausdorff distance between the two regions' boundaries, mm.
    pub hausdorff_mm: f64,
    /// Hausdorff distance between the two filled regions as point sets, mm: how far a point
    /// filled by one lies from the other's fill. A sliver left unfilled by one and filled by
    /// the other costs half its width here, but its distance to the outer boundary in
    /// `hausdorff_mm`.
    pub region_hausdorff_mm: f64,
    /// Area filled by exactly one of the two, mm^2.
    pub symmetric_difference_mm2: f64,
    /// Boundary length of the reference region, mm.
    pub reference_perimeter_mm: f64,
    /// Smallest winding number of the path anywhere on the scanlines.
    pub min_winding: i32,
    /// A boundary point where the Hausdorff distance is attained.
    pub worst_at: Point,
    /// A point filled by one region only where the region Hausdorff distance is attained.
    pub region_worst_at: Point,
}

impl Comparison {
    /// Symmetric difference over the reference perimeter, mm: a mean boundary distance.
    pub fn area_error_mm(&self) -> f64 {
        self.symmetric_difference_mm2 / self.reference_perimeter_mm.max(1e-300)
    }
}

/// Resolution of a comparison: flattening accuracy and scanline spacing, mm. Boundary points
/// lie about `row_mm` apart, so distances are resolved to about half of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    pub flatten_mm: f64,
    pub row_mm: f64,
}

impl Resolution {
    /// Fine enough to resolve errors of `tolerance_mm`: a tenth of it, flattening a fiftieth.
    pub fn for_tolerance(tolerance_mm: f64) -> Resolution {
        Resolution { flatten_mm: tolerance_mm / 50.0, row_mm: tolerance_mm / 10.0 }
    }
}

/// What one scanline shows of two fills `a` and `b`: length filled by exactly one, smallest
/// winding of `a`, and the x of every boundary point of each (filled on one side only).
struct RowScan {
    xor_len: f64,
    /// Runs filled by `a` only (`true`) or by `b` only (`false`): (x0, x1, by_a).
    xor_runs: Vec<(f64, f64, bool)>,
    min_winding_a: i32,
    boundary_a: Vec<f64>,
    boundary_b: Vec<f64>,
}

fn scan_row(a: &[(f64, i32)], b: &[(f64, i32)], min_run: f64) -> RowScan {
    let (mut i, mut j) = (0, 0);
    let (mut wa, mut wb) = (0i32, 0i32);
    let mut scan = RowScan {
        xor_len: 0.0,
        xor_runs: Vec::new(),
        min_winding_a: 0,
        boundary_a: Vec::new(),
        boundary_b: Vec::new(),
    };
    let mut x_prev = f64::NEG_INFINITY;
    while i < a.len() || j < b.len() {
        let x = match (a.get(i), b.get(j)) {
            (Some(p), Some(q)) => p.0.min(q.0),
            (Some(p), None) => p.0,
            (None, Some(q)) => q.0,
            (None, None) => break,
        };
        if (wa != 0) != (wb != 0) && x_prev.is_finite() {
            scan.xor_len += x - x_prev;
            if x - x_prev >= min_run {
                scan.xor_runs.push((x_prev, x, wa != 0));
            }
        }
        // All crossings at this x at once: coincident edges must not leave a false interval.
        let (before_a, before_b) = (wa != 0, wb != 0);
        while i < a.len() && a[i].0 == x {
            wa += a[i].1;
            i += 1;
        }
        while j < b.len() && b[j].0 == x {
            wb += b[j].1;
            j += 1;
        }
        scan.min_winding_a = scan.min_winding_a.min(wa);
        if before_a != (wa != 0) {
            scan.boundary_a.push(x);
        }
        if before_b != (wb != 0) {
            scan.boundary_b.push(x);
        }
        x_prev = x;
    }
    drop_short_runs(&mut scan.boundary_a, min_run);
    drop_short_runs(&mut scan.boundary_b, min_run);
    scan
}

/// Removes pairs of consecutive boundary points closer than `min_run` (a filled or empty run
/// that short). Flattening puts chords inside convex arcs, so regions shrink by up to the
/// flattening accuracy: where hulls barely overlap, or two curves run within it of each other
/// in opposite directions, the flattened fill shows pinholes and hairline cracks that the
/// curves do not have. They are far from the true boundary and would count as Hausdorff
/// error; runs shorter than twice the flattening accuracy cannot be resolved anyway.
fn drop_short_runs(xs: &mut Vec<f64>, min_run: f64) {
    let mut out: Vec<f64> = Vec::with_capacity(xs.len());
    for &x in xs.iter() {
        match out.last() {
            Some(&last) if x - last < min_run => {
                out.pop();
            }
            _ => out.push(x),
        }
    }
    *xs = out;
}

/// Scanline directions: boundary points from four families of lines 45 degrees apart, which
/// also give the perimeter by Cauchy-Crofton (exact for circles, within 4% for any segment).
const DIRECTIONS: usize = 4;

/// Rows and row spacings between the sample points of the region Hausdorff distance.
const REGION_SAMPLE_STRIDE: usize = 4;

/// Directions probed around a reference boundary point to tell a crack from a boundary.
const CRACK_DIRECTIONS: usize = 16;

/// Compares the nonzero fill of `path` with that of `reference`.
pub fn compare(path: &BezPath, reference: &BezPath, res: Resolution) -> Comparison {
    let fa = Flat::new(path, res.flatten_mm);
    let fb = Flat::new(reference, res.flatten_mm);
    let h = res.row_mm;
    // The scan directions are independent: scanned in parallel, combined in direction order
    // (the result does not depend on the number of threads).
    use rayon::prelude::*;
    let per_direction: Vec<_> = (0..DIRECTIONS)
        .into_par_iter()
        .map(|k| {
            let angle = std::f64::consts::PI * k as f64 / DIRECTIONS as f64;
            let (ra, rb) = if k == 0 {
                (None, None)
            } else {
                (Some(fa.rotated(angle)), Some(fb.rotated(angle)))
            };
            let (ga, gb) = (ra.as_ref().unwrap_or(&fa), rb.as_ref().unwrap_or(&fb));
            let bounds = ga.bounds().union(gb.bounds());
            let n_rows = ((bounds.height() / h).ceil() as usize).max(1);
            let row_h = bounds.height() / n_rows as f64;
            let (s, c) = angle.sin_cos();
            let unrotate = |x: f64, y: f64| Point::new(c * x - s * y, s * x + c * y);
            let (mut area, mut min_winding, mut crossings_b) = (0.0, 0, 0usize);
            let (mut pts_a, mut pts_b) = (Vec::new(), Vec::new());
            // Points a row spacing apart inside the runs filled by one region only (from the
            // unrotated rows: they sample the difference sets as a grid).
            let (mut only_a, mut only_b) = (Vec::new(), Vec::new());
            for r in 0..n_rows {
                let y = bounds.y0 + (r as f64 + 0.5) * row_h;
                let scan = scan_row(&ga.crossings(y), &gb.crossings(y), 2.0 * res.flatten_mm);
                if k == 0 {
                    area += scan.xor_len * row_h;
                    // Every fourth row, samples four row spacings apart: distances resolve to
                    // 3 row spacings at a 16th of the cost (a bristle filled in one run only
                    // would give millions of points).
                    let runs = if r % REGION_SAMPLE_STRIDE == 0 { &scan.xor_runs[..] } else { &[] };
                    let spacing = h * REGION_SAMPLE_STRIDE as f64;
                    for &(x0, x1, by_a) in runs {
                        let n = ((x1 - x0) / spacing).ceil().max(1.0) as usize;
                        let samples = (0..n)
                            .map(|i| Point::new(x0 + (i as f64 + 0.5) * (x1 - x0) / n as f64, y));
                        if by_a {
                            only_a.extend(samples);
                        } else {
                            only_b.extend(samples);
                        }
                    }
                }
                min_winding = min_winding.min(scan.min_winding_a);
                crossings_b += scan.boundary_b.len();
                pts_a.extend(scan.boundary_a.iter().map(|&x| unrotate(x, y)));
                pts_b.extend(scan.boundary_b.iter().map(|&x| unrotate(x, y)));
            }
            (area, min_winding, crossings_b, pts_a, pts_b, only_a, only_b)
        })
        .collect();
    let mut area = 0.0;
    let mut min_winding = 0;
    let mut crossings_b = 0usize;
    let (mut pts_a, mut pts_b) = (Vec::new(), Vec::new());
    let (mut only_a, mut only_b) = (Vec::new(), Vec::new());
    for (a, w, cb, pa, pb, oa, ob) in per_direction {
        area += a;
        min_winding = min_winding.min(w);
        crossings_b += cb;
        pts_a.extend(pa);
        pts_b.extend(pb);
        only_a.extend(oa);
        only_b.extend(ob);
    }
    // Crofton: L = 1/2 * integral over directions of (crossings x line spacing).
    let perimeter = 0.5 * std::f64::consts::PI / DIRECTIONS as f64 * h * crossings_b as f64;
    let tree_a = PointTree::new(pts_a.clone());
    let tree_b = PointTree::new(pts_b.clone());
    let (ab, at_a) = farthest_point(&pts_a, &tree_b, &|_, _| true);
    // Where hulls of two passes abut along nearly the same line, their union keeps a crack
    // far narrower than any resolution (xopp/synthetic.xopp bristle 0: 40 nm wide, 3 mm
    // long, with pinholes up to 0.6 um) that scanlines running along it still cross as long
    // runs. A reference boundary point inside such a crack (filled a row spacing away on both
    // sides in 3/4 of the directions: a real boundary passes only within about asin(h / 2R)
    // of its tangent, R its radius of curvature) is no boundary.
    let r = h;
    let in_crack = |p: Point| {
        let both = (0..CRACK_DIRECTIONS)
            .filter(|&k| {
                let a = std::f64::consts::PI * k as f64 / CRACK_DIRECTIONS as f64;
                let d = kurbo::Vec2::new(a.cos(), a.sin()) * r;
                fb.winding_at(p + d) != 0 && fb.winding_at(p - d) != 0
            })
            .count();
        4 * both >= 3 * CRACK_DIRECTIONS
    };
    let (ba, at_b) = farthest_point(&pts_b, &tree_a, &|p, d| d <= 2.0 * h || !in_crack(p));
    let (hausdorff, worst_at) = if ab >= ba { (ab, at_a) } else { (ba, at_b) };
    // A point filled by one region only is outside the other, so its distance to the other's
    // fill is its distance to the other's boundary.
    let (region_a, region_at_a) = farthest_point(&only_a, &tree_b, &|_, _| true);
    let (region_b, region_at_b) = farthest_point(&only_b, &tree_a, &|_, _| true);
    let (region_hausdorff, region_worst_at) =
        if region_a >= region_b { (region_a, region_at_a) } else { (region_b, region_at_b) };
    Comparison {
        hausdorff_mm: hausdorff,
        region_hausdorff_mm: region_hausdorff,
        symmetric_difference_mm2: area,
        reference_perimeter_mm: perimeter,
        min_winding,
        worst_at,
        region_worst_at,
    }
}

/// The farthest of the `pts` that `accept` (given the point and its distance) from the nearest
/// point of `tree`, and its distance; the first such in order on ties. Chunks in parallel,
/// each searching with its own running maximum as the floor (points nearer than it cannot
/// raise it, so only the rest need exact distances): exact, and the same on any number of
/// threads (rayon's reduce combines neighbours left before right).
fn farthest_point(
    pts: &[Point],
    tree: &PointTree,
    accept: &(dyn Fn(Point, f64) -> bool + Sync),
) -> (f64, Point) {
    use rayon::prelude::*;
    pts.par_chunks(4096)
        .map(|chunk| {
            chunk.iter().fold((0.0f64, Point::ZERO), |m, &p| {
                let d = tree.nearest_distance_above(p, m.0);
                if d > m.0 && accept(p, d) {
                    (d, p)
                } else {
                    m
                }
            })
        })
        .reduce(|| (0.0f64, Point::ZERO), |m, v| if v.0 > m.0 { v } else { m })
}

/// Smallest winding number of `path`, sampled on a `step_mm` grid over its bounds.
pub fn min_winding_on_grid(path: &BezPath, step_mm: f64, flatten_mm: f64) -> i32 {
    let flat = Flat::new(path, flatten_mm);
    let b = flat.bounds();
    let nx = ((b.width() / step_mm).ceil() as usize).clamp(1, 4096);
    let ny = ((b.height() / step_mm).ceil() as usize).clamp(1, 4096);
    let mut min_w = 0;
    for j in 0..ny {
        let y = b.y0 + (j as f64 + 0.5) * b.height() / ny as f64;
        for i in 0..nx {
            let x = b.x0 + (i as f64 + 0.5) * b.width() / nx as f64;
            min_w = min_w.min(flat.winding_at(Point::new(x, y)));
        }
    }
    min_w
}

/// Area of the nonzero fill of `path`, mm^2 (scanlines `row_mm` apart).
pub fn filled_area(path: &BezPath, flatten_mm: f64, row_mm: f64) -> f64 {
    compare(path, &BezPath::new(), Resolution { flatten_mm, row_mm }).symmetric_difference_mm2
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{Circle, Shape};

    #[test]
    fn shifted_circles_measure_their_offset() {
        let a = Circle::new((0.0, 0.0), 1.0).to_path(1e-9);
        let b = Circle::new((0.05, 0.0), 1.0).to_path(1e-9);
        let c = compare(&a, &b, Resolution::for_tolerance(0.01));
        assert!((c.hausdorff_mm - 0.05).abs() < 0.002, "{c:?}");
        assert!((c.region_hausdorff_mm - 0.05).abs() < 0.004, "{c:?}");
        // Lune area of two unit circles 0.05 apart: ~ 2 * 2 * 0.05 = 0.2.
        assert!((c.symmetric_difference_mm2 - 0.2).abs() < 0.005, "{c:?}");
        assert!((c.reference_perimeter_mm - std::f64::consts::TAU).abs() < 0.01, "{c:?}");
        assert!(c.min_winding >= 0);
    }

    #[test]
    fn flattening_pinholes_are_ignored_but_real_cracks_count() {
        use kurbo::Rect;
        // Two squares abutting with a gap: 0.0001 mm (below the 0.0002 mm flattening of a
        // 0.01 mm comparison) is not resolved, 0.002 mm is a crack 0.5 mm from the boundary.
        let whole = Rect::new(0.0, 0.0, 2.0, 1.0).to_path(1e-9);
        for (gap, want) in [(0.0001, 0.0), (0.002, 0.5)] {
            let mut split = Rect::new(0.0, 0.0, 1.0, 1.0).to_path(1e-9);
            split.extend(Rect::new(1.0 + gap, 0.0, 2.0, 1.0).to_path(1e-9).iter());
            let c = compare(&split, &whole, Resolution::for_tolerance(0.01));
            assert!((c.hausdorff_mm - want).abs() < 0.01, "gap {gap}: {c:?}");
            // As point sets, the crack's middle is half its width from either side.
            assert!((c.region_hausdorff_mm - gap / 2.0).abs() < 0.001, "gap {gap}: {c:?}");
        }
    }

    #[test]
    fn region_hausdorff_finds_the_farthest_point_inside_a_difference() {
        use kurbo::Rect;
        // A square with a 0.4 mm square hole against the whole square: the hole's centre is
        // 0.2 mm from the holed fill, whose boundary lies 0.8 mm from the whole's boundary.
        let whole = Rect::new(0.0, 0.0, 2.0, 2.0).to_path(1e-9);
        let mut holed = whole.clone();
        holed.extend(
            kurbo::BezPath::from_vec(
                Rect::new(0.8, 0.8, 1.2, 1.2).to_path(1e-9).reverse_subpaths().elements().to_vec(),
            )
            .iter(),
        );
        let c = compare(&holed, &whole, Resolution::for_tolerance(0.01));
        assert!((c.hausdorff_mm - 0.8).abs() < 0.002, "{c:?}");
        // Resolved to a few row spacings (0.001 mm here).
        assert!((c.region_hausdorff_mm - 0.2).abs() < 0.004, "{c:?}");
        // And a region reaching 0.3 mm past the other: both measures read 0.3.
        let longer = Rect::new(0.0, 0.0, 2.3, 2.0).to_path(1e-9);
        let c = compare(&longer, &whole, Resolution::for_tolerance(0.01));
        assert!((c.region_hausdorff_mm - 0.3).abs() < 0.004, "{c:?}");
        assert!((c.hausdorff_mm - 0.3).abs() < 0.002, "{c:?}");
    }

    #[test]
    fn sub_resolution_cracks_of_the_reference_are_ignored() {
        use kurbo::{Affine, Rect};
        // A reference of two rectangles abutting along a line tilted 0.05 rad off the rows
        // (so rows run along the crack for 20 um): a 40 nm crack is no boundary, a 0.002 mm
        // one is (0.5 mm from the boundary).
        let tilt = Affine::rotate(0.05);
        let whole = tilt * Rect::new(0.0, 0.0, 2.0, 1.0).to_path(1e-9);
        for (gap, want) in [(0.00004, 0.0), (0.002, 0.5)] {
            let mut split = tilt * Rect::new(0.0, 0.0, 2.0, 0.5).to_path(1e-9);
            split.extend((tilt * Rect::new(0.0, 0.5 + gap, 2.0, 1.0).to_path(1e-9)).iter());
            let c = compare(&whole, &split, Resolution::for_tolerance(0.01));
            assert!((c.hausdorff_mm - want).abs() < 0.01, "gap {gap}: {c:?}");
        }
    }

    #[test]
    fn doubled_region_counts_once_and_reversed_goes_negative() {
        let a = Circle::new((0.0, 0.0), 1.0).to_path(1e-9);
        let mut twice = a.clone();
        twice.extend(a.iter());
        let c = compare(&twice, &a, Resolution::for_tolerance(0.01));
        assert!(c.hausdorff_mm < 1e-3 && c.symmetric_difference_mm2 < 1e-6, "{c:?}");
        assert!((c.reference_perimeter_mm - std::f64::consts::TAU).abs() < 0.01);
        let reversed = kurbo::BezPath::from_vec(a.reverse_subpaths().elements().to_vec());
        assert_eq!(min_winding_on_grid(&reversed, 0.1, 1e-4), -1);
        assert!((filled_area(&a, 1e-5, 1e-3) - std::f64::consts::PI).abs() < 1e-4);
        assert!((a.area() - std::f64::consts::PI).abs() < 1e-6);
    }
}
