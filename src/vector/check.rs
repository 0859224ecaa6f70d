//! Exactness metrics for filled paths (nonzero rule), used by the tests and by `bench`.
//!
//! Paths are flattened finely into edges. Winding numbers come from horizontal scanlines over
//! an edge index bucketed by y, so every row is exact along x: the symmetric-difference area is
//! the integral over rows of the length where exactly one region is filled, and the minimum
//! winding is taken over every interval of every row. Region boundaries are found by sampling
//! each edge and testing the winding just to its left and right (filled on exactly one side);
//! each sample weighs 1/|winding jump| so coincident edges count once in the perimeter. The
//! Hausdorff distance is between the two boundary sample sets, via a hash grid.

use std::collections::HashMap;

use kurbo::{BezPath, PathEl, Point, Rect, Vec2};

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
        let bbox = edges
            .iter()
            .map(|&(a, b)| Rect::from_points(a, b))
            .reduce(|a, b| a.union(b))
            .unwrap_or(Rect::ZERO);
        let n_rows = ((edges.len() as f64).sqrt().ceil() as usize).clamp(1, 4096);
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

    /// Boundary samples of the filled region, spaced about `spacing_mm`, each with the length of
    /// boundary it stands for.
    fn boundary_samples(&self, spacing_mm: f64) -> Vec<(Point, f64)> {
        let mut out = Vec::new();
        for &(a, b) in &self.edges {
            let d = b - a;
            let len = d.hypot();
            if len == 0.0 {
                continue;
            }
            let k = (len / spacing_mm).ceil().max(1.0) as usize;
            let n = Vec2::new(-d.y, d.x) / len;
            let eps = 1e-7 * (1.0 + a.to_vec2().hypot());
            for j in 0..k {
                let p = a.lerp(b, (j as f64 + 0.5) / k as f64);
                let w_left = self.winding_at(p + n * eps);
                let w_right = self.winding_at(p - n * eps);
                if (w_left != 0) != (w_right != 0) {
                    let jump = (w_left - w_right).unsigned_abs().max(1) as f64;
                    out.push((p, len / k as f64 / jump));
                }
            }
        }
        out
    }
}

/// Nearest-point queries over a point set.
struct PointGrid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<Point>>,
    points: Vec<Point>,
}

impl PointGrid {
    fn new(points: Vec<Point>, cell: f64) -> PointGrid {
        let mut cells: HashMap<(i64, i64), Vec<Point>> = HashMap::new();
        for &p in &points {
            cells.entry(Self::key(p, cell)).or_default().push(p);
        }
        PointGrid { cell, cells, points }
    }

    fn key(p: Point, cell: f64) -> (i64, i64) {
        ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64)
    }

    fn nearest_distance(&self, q: Point) -> f64 {
        if self.points.is_empty() {
            return f64::INFINITY;
        }
        let (cx, cy) = Self::key(q, self.cell);
        let mut best = f64::INFINITY;
        for ring in 0..64i64 {
            // Everything in rings beyond this one is at least (ring - 1) cells away... so stop
            // once the best found beats that.
            if best <= (ring - 1).max(0) as f64 * self.cell {
                return best;
            }
            for x in cx - ring..=cx + ring {
                for y in cy - ring..=cy + ring {
                    if (x - cx).abs() != ring && (y - cy).abs() != ring {
                        continue;
                    }
                    if let Some(ps) = self.cells.get(&(x, y)) {
                        for p in ps {
                            best = best.min((*p - q).hypot());
                        }
                    }
                }
            }
        }
        if best.is_finite() {
            return best;
        }
        self.points.iter().map(|p| (*p - q).hypot()).fold(f64::INFINITY, f64::min)
    }
}

/// How a filled path compares with a reference region (both nonzero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// Hausdorff distance between the two regions' boundaries, mm.
    pub hausdorff_mm: f64,
    /// Area filled by exactly one of the two, mm^2.
    pub symmetric_difference_mm2: f64,
    /// Boundary length of the reference region, mm.
    pub reference_perimeter_mm: f64,
    /// Smallest winding number of the path anywhere on the scanlines.
    pub min_winding: i32,
}

impl Comparison {
    /// Symmetric difference over the reference perimeter, mm: a mean boundary distance.
    pub fn area_error_mm(&self) -> f64 {
        self.symmetric_difference_mm2 / self.reference_perimeter_mm.max(1e-300)
    }
}

/// Resolution of a comparison: flattening accuracy, scanline spacing and boundary sample
/// spacing, all mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    pub flatten_mm: f64,
    pub row_mm: f64,
    pub sample_mm: f64,
}

impl Resolution {
    /// Fine enough to resolve errors of `tolerance_mm`: a twentieth of it or finer.
    pub fn for_tolerance(tolerance_mm: f64) -> Resolution {
        Resolution {
            flatten_mm: tolerance_mm / 50.0,
            row_mm: tolerance_mm / 20.0,
            sample_mm: tolerance_mm / 20.0,
        }
    }
}

/// Filled length along one scanline of `a` xor `b`, and the smallest winding of `a` there.
fn row_xor(a: &[(f64, i32)], b: &[(f64, i32)]) -> (f64, i32) {
    let (mut i, mut j) = (0, 0);
    let (mut wa, mut wb) = (0i32, 0i32);
    let mut min_wa = 0;
    let mut x_prev = f64::NEG_INFINITY;
    let mut len = 0.0;
    while i < a.len() || j < b.len() {
        let take_a = j >= b.len() || (i < a.len() && a[i].0 <= b[j].0);
        let x = if take_a { a[i].0 } else { b[j].0 };
        if (wa != 0) != (wb != 0) && x_prev.is_finite() {
            len += x - x_prev;
        }
        if take_a {
            wa += a[i].1;
            i += 1;
            min_wa = min_wa.min(wa);
        } else {
            wb += b[j].1;
            j += 1;
        }
        x_prev = x;
    }
    (len, min_wa)
}

/// Compares the nonzero fill of `path` with that of `reference`.
pub fn compare(path: &BezPath, reference: &BezPath, res: Resolution) -> Comparison {
    let fa = Flat::new(path, res.flatten_mm);
    let fb = Flat::new(reference, res.flatten_mm);
    let bounds = fa.bounds().union(fb.bounds());
    let n_rows = ((bounds.height() / res.row_mm).ceil() as usize).max(1);
    let h = bounds.height() / n_rows as f64;
    let mut area = 0.0;
    let mut min_winding = 0;
    for k in 0..n_rows {
        let y = bounds.y0 + (k as f64 + 0.5) * h;
        let (len, min_w) = row_xor(&fa.crossings(y), &fb.crossings(y));
        area += len * h;
        min_winding = min_winding.min(min_w);
    }
    let sa = fa.boundary_samples(res.sample_mm);
    let sb = fb.boundary_samples(res.sample_mm);
    let perimeter: f64 = sb.iter().map(|s| s.1).sum();
    let cell = (res.sample_mm * 4.0).max(bounds.width().max(bounds.height()) / 4096.0);
    let grid_a = PointGrid::new(sa.iter().map(|s| s.0).collect(), cell);
    let grid_b = PointGrid::new(sb.iter().map(|s| s.0).collect(), cell);
    let ab = sa.iter().map(|s| grid_b.nearest_distance(s.0)).fold(0.0f64, f64::max);
    let ba = sb.iter().map(|s| grid_a.nearest_distance(s.0)).fold(0.0f64, f64::max);
    Comparison {
        hausdorff_mm: ab.max(ba),
        symmetric_difference_mm2: area,
        reference_perimeter_mm: perimeter,
        min_winding,
    }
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
    compare(path, &BezPath::new(), Resolution { flatten_mm, row_mm, sample_mm: f64::INFINITY })
        .symmetric_difference_mm2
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
        // Lune area of two unit circles 0.05 apart: ~ 2 * 2 * 0.05 = 0.2.
        assert!((c.symmetric_difference_mm2 - 0.2).abs() < 0.005, "{c:?}");
        assert!((c.reference_perimeter_mm - std::f64::consts::TAU).abs() < 0.01, "{c:?}");
        assert!(c.min_winding >= 0);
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
