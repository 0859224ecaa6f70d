//! Bristle roots: Poisson-disk (dart-throwing) samples inside the cross-section, exactly the
//! requested count, deterministic per seed.
//!
//! The generator is a self-written SplitMix64 rather than `rand`: ten lines, and its stream
//! can never change under a dependency upgrade, which would silently move every bristle and
//! break byte-identical output for a given seed.

/// SplitMix64 (Steele, Lea, Flood 2014): a small, fast, well-mixed 64-bit generator.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Even-odd point-in-polygon test.
pub(crate) fn inside(polygon: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let n = polygon.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// `count` points inside `polygon`, pairwise at least a radius apart that starts near the
/// best dart throwing can reach and shrinks whenever many darts in a row miss. One point sits
/// at the polygon's centroid (if inside) so a one-bristle brush is centred.
pub(crate) fn poisson_disk(polygon: &[[f64; 2]], count: usize, seed: u64) -> Vec<[f64; 2]> {
    let area = super::polygon_area(polygon).abs();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in polygon {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let centroid = polygon_centroid(polygon);
    let mut points: Vec<[f64; 2]> = Vec::with_capacity(count);
    if count == 0 {
        return points;
    }
    if inside(polygon, centroid) {
        points.push(centroid);
    }
    // Hexagonal spacing for `count` points; random sequential packing saturates near 0.75
    // of it, so start a little above that.
    let hex = (2.0 * area / (3f64.sqrt() * count as f64)).sqrt();
    let mut radius = 0.8 * hex;
    let mut grid = Grid::new(lo, hi, radius, &points);
    let mut rng = SplitMix64::new(seed ^ 0x6272_6973_746c_6521);
    let mut misses = 0;
    while points.len() < count {
        let p =
            [lo[0] + (hi[0] - lo[0]) * rng.next_f64(), lo[1] + (hi[1] - lo[1]) * rng.next_f64()];
        if inside(polygon, p) && grid.far_from_all(p, radius, &points) {
            grid.insert(p, points.len());
            points.push(p);
            misses = 0;
            continue;
        }
        misses += 1;
        if misses > 300 {
            radius *= 0.93;
            grid = Grid::new(lo, hi, radius, &points);
            misses = 0;
        }
    }
    points
}

fn polygon_centroid(polygon: &[[f64; 2]]) -> [f64; 2] {
    let n = polygon.len();
    let (mut cx, mut cy, mut a2) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (polygon[i], polygon[(i + 1) % n]);
        let cross = p[0] * q[1] - q[0] * p[1];
        a2 += cross;
        cx += (p[0] + q[0]) * cross;
        cy += (p[1] + q[1]) * cross;
    }
    if a2.abs() < 1e-300 {
        return polygon[0];
    }
    [cx / (3.0 * a2), cy / (3.0 * a2)]
}

/// Uniform grid of point indices with cells one radius wide: neighbours within a radius are
/// in the 3 x 3 block of cells around a point.
struct Grid {
    lo: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<usize>>,
}

impl Grid {
    fn new(lo: [f64; 2], hi: [f64; 2], radius: f64, points: &[[f64; 2]]) -> Grid {
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-12);
        // Cap the cell count so a tiny radius cannot allocate without bound.
        let cell = radius.max(extent / 512.0);
        let nx = ((hi[0] - lo[0]) / cell).floor() as usize + 1;
        let ny = ((hi[1] - lo[1]) / cell).floor() as usize + 1;
        let mut grid = Grid { lo, cell, nx, ny, cells: vec![Vec::new(); nx * ny] };
        for (i, &p) in points.iter().enumerate() {
            grid.insert(p, i);
        }
        grid
    }

    fn cell_of(&self, p: [f64; 2]) -> (usize, usize) {
        let ix = (((p[0] - self.lo[0]) / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let iy = (((p[1] - self.lo[1]) / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        (ix, iy)
    }

    fn insert(&mut self, p: [f64; 2], index: usize) {
        let (ix, iy) = self.cell_of(p);
        self.cells[iy * self.nx + ix].push(index);
    }

    fn far_from_all(&self, p: [f64; 2], radius: f64, points: &[[f64; 2]]) -> bool {
        let (ix, iy) = self.cell_of(p);
        let reach = (radius / self.cell).ceil() as usize;
        for y in iy.saturating_sub(reach)..=(iy + reach).min(self.ny - 1) {
            for x in ix.saturating_sub(reach)..=(ix + reach).min(self.nx - 1) {
                for &i in &self.cells[y * self.nx + x] {
                    let q = points[i];
                    if (p[0] - q[0]).hypot(p[1] - q[1]) < radius {
                        return false;
                    }
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // First outputs for seed 0 (reference implementation by Vigna).
        let mut rng = SplitMix64::new(0);
        assert_eq!(rng.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(rng.next_u64(), 0x6e78_9e6a_a1b9_65f4);
    }

    #[test]
    fn exact_count_inside_for_all_sizes() {
        let square = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
        for count in [1, 2, 3, 17, 500, 4096] {
            let points = poisson_disk(&square, count, 3);
            assert_eq!(points.len(), count);
            assert!(points.iter().all(|&p| inside(&square, p)));
        }
        assert_eq!(poisson_disk(&square, 1, 9), vec![[2.0, 2.0]]);
    }
}
