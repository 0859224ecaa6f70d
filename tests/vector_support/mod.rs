//! Synthetic contact sequences for the vector tests, and the exactness check they all pass.
#![allow(dead_code)]

use std::f64::consts::{PI, TAU};

use bristle::stroke::{BristleContacts, ContactPose};
use bristle::vector::check::{compare, min_winding_on_grid, Comparison, Resolution};
use bristle::vector::{hull_union_path, sweep_bristle, Sweep};
use kurbo::{BezPath, PathEl, Point};
use lyon_tessellation::{
    math::point, path::Path, BuffersBuilder, FillOptions, FillRule, FillTessellator, FillVertex,
    VertexBuffers,
};

pub const TOL: f64 = 0.01;

pub fn pose(i: usize, x: f64, y: f64, a: f64, b: f64, angle: f64) -> ContactPose {
    ContactPose {
        t_s: i as f64 * 0.005,
        stamp: i as u32,
        center_mm: [x, y],
        radii_mm: [a.max(b), b.min(a)],
        angle_rad: angle,
    }
}

pub fn bristle(runs: Vec<Vec<ContactPose>>) -> BristleContacts {
    BristleContacts { id: 7, diameter_mm: 0.1, runs }
}

/// 200 poses over 20 mm, a flattened contact breathing slowly.
pub fn straight_drag() -> BristleContacts {
    let run = (0..200)
        .map(|i| {
            let s = i as f64;
            pose(i, 0.1 * s, 0.0, 0.5 + 0.1 * (s / 20.0).sin(), 0.08, 0.05 * (s / 30.0).sin())
        })
        .collect();
    bristle(vec![run])
}

/// 200 poses along 120 degrees of an 8 mm circle, major axis along the motion.
pub fn curve() -> BristleContacts {
    let run = (0..200)
        .map(|i| {
            let t = i as f64 / 199.0 * TAU / 3.0;
            pose(i, 8.0 * t.cos(), 8.0 * t.sin(), 0.6, 0.1, t + PI / 2.0)
        })
        .collect();
    bristle(vec![run])
}

/// Back and forth along x with exact 180-degree turns.
pub fn zigzag() -> BristleContacts {
    let mut run = Vec::new();
    for leg in 0..4 {
        for k in 0..30 {
            let f = k as f64 / 30.0;
            let x = if leg % 2 == 0 { 3.0 * f } else { 3.0 * (1.0 - f) };
            run.push(pose(run.len(), x, 0.0, 0.3, 0.1, 0.3));
        }
    }
    bristle(vec![run])
}

/// One and a half turns of a 1 mm circle with a wide contact across the motion.
pub fn loop_stroke() -> BristleContacts {
    let run = (0..150)
        .map(|i| {
            let t = i as f64 / 100.0 * TAU;
            pose(i, t.cos(), t.sin(), 0.6, 0.15, t)
        })
        .collect();
    bristle(vec![run])
}

/// Moves, stops and grows in place (pressure rising), then moves on.
pub fn grow_in_place() -> BristleContacts {
    let mut run = Vec::new();
    for k in 0..40 {
        run.push(pose(run.len(), 0.05 * k as f64, 0.0, 0.2, 0.08, 0.0));
    }
    for k in 0..30 {
        let r = 0.2 + 0.4 * k as f64 / 29.0;
        run.push(pose(run.len(), 2.0, 0.0, r, 0.08 + 0.1 * k as f64 / 29.0, 0.0));
    }
    for k in 1..40 {
        run.push(pose(run.len(), 2.0 + 0.05 * k as f64, 0.03 * k as f64, 0.6, 0.18, 0.0));
    }
    bristle(vec![run])
}

/// Touch-down and lift-off mid-stroke: three runs, one of a single pose.
pub fn several_runs() -> BristleContacts {
    let run = |i0: usize, n: usize, y: f64| -> Vec<ContactPose> {
        (i0..i0 + n)
            .map(|i| pose(i, 0.07 * i as f64, y + 0.2 * (i as f64 * 0.1).sin(), 0.25, 0.1, 0.2))
            .collect()
    };
    bristle(vec![run(0, 40, 0.0), run(55, 1, 0.0), run(70, 50, 0.1)])
}

/// A flat brush spinning fast while it creeps.
pub fn spinning_flat() -> BristleContacts {
    let run = (0..120).map(|i| pose(i, 0.01 * i as f64, 0.0, 1.5, 0.05, 0.15 * i as f64)).collect();
    bristle(vec![run])
}

pub fn single_pose() -> BristleContacts {
    bristle(vec![vec![pose(0, 1.0, 2.0, 0.4, 0.1, 0.7)]])
}

/// A 90-degree corner with a contact much wider than the step: swallowtails inside.
pub fn sharp_corner() -> BristleContacts {
    let mut run = Vec::new();
    for k in 0..30 {
        run.push(pose(run.len(), 0.05 * k as f64, 0.0, 0.8, 0.3, 0.4));
    }
    for k in 0..30 {
        run.push(pose(run.len(), 1.5, 0.05 * k as f64, 0.8, 0.3, 0.4));
    }
    bristle(vec![run])
}

pub fn all_cases() -> Vec<(&'static str, BristleContacts)> {
    vec![
        ("straight drag", straight_drag()),
        ("curve", curve()),
        ("zig-zag", zigzag()),
        ("loop", loop_stroke()),
        ("grow in place", grow_in_place()),
        ("several runs", several_runs()),
        ("spinning flat", spinning_flat()),
        ("single pose", single_pose()),
        ("sharp corner", sharp_corner()),
    ]
}

/// Sweeps `contacts` and checks it against the union of hulls; panics with the numbers if any
/// bound fails.
pub fn check_exact(name: &str, contacts: &BristleContacts, tol: f64) -> (Sweep, Comparison) {
    check_exact_at(name, contacts, tol, Resolution::for_tolerance(tol))
}

/// [`check_exact`] with scanlines `tol / 4` apart: Hausdorff resolved to about `tol / 8`, far
/// below its `2 tol` bound, at 2.5 times less cost (it grows with the sweep's perimeter: a
/// 7000-pose bristle of perfect_freehand_waves.json has 3000 mm).
pub fn check_exact_coarse(name: &str, contacts: &BristleContacts, tol: f64) -> (Sweep, Comparison) {
    check_exact_at(name, contacts, tol, Resolution { flatten_mm: tol / 50.0, row_mm: tol / 4.0 })
}

fn check_exact_at(
    name: &str,
    contacts: &BristleContacts,
    tol: f64,
    res: Resolution,
) -> (Sweep, Comparison) {
    let sweep = sweep_bristle(contacts, tol).expect("bristle touched");
    let reference = hull_union_path(contacts);
    let c = compare(&sweep.path, &reference, res);
    // The scanlines of `compare` already see every interval; the grid is a second opinion,
    // capped at about 250k points so that long strokes stay cheap.
    let bounds = kurbo::Shape::bounding_box(&sweep.path);
    let grid_step = (tol * 5.0).max((bounds.area() / 250_000.0).sqrt());
    let grid_min = min_winding_on_grid(&sweep.path, grid_step, tol / 50.0);
    println!(
        "{name}: hausdorff {:.5} mm, symdiff/perimeter {:.6} mm (area {:.6} mm2, perimeter \
         {:.3} mm), min winding {} (grid {}), hull pieces {}, curve segments {}, fell back {}",
        c.hausdorff_mm,
        c.area_error_mm(),
        c.symmetric_difference_mm2,
        c.reference_perimeter_mm,
        c.min_winding,
        grid_min,
        sweep.hull_pieces,
        sweep.curve_segments,
        sweep.fell_back
    );
    // A second opinion on the area, from other code: lyon's nonzero tessellation gives each
    // region's area exactly (for its flattening), and since the sweep's winding is never
    // negative and the hulls are positively oriented, the two paths together fill the union,
    // so the symmetric difference is 2 |S u R| - |S| - |R|.
    let origin = Point::new(bounds.x0, bounds.y0);
    let flatten = res.flatten_mm;
    let (s_area, r_area) =
        (fill_area(&[&sweep.path], origin, flatten), fill_area(&[&reference], origin, flatten));
    let u_area = fill_area(&[&sweep.path, &reference], origin, flatten);
    let xor_mm2 = 2.0 * u_area - s_area - r_area;
    println!(
        "{name}: lyon: areas {s_area:.6} / {r_area:.6} mm2, symdiff {xor_mm2:.6} mm2 against \
         the scanlines' {:.6}",
        c.symmetric_difference_mm2
    );
    let failed = c.hausdorff_mm > 2.0 * tol || c.area_error_mm() > tol || c.min_winding < 0;
    if let (true, Ok(dir)) = (failed, std::env::var("VECTOR_DUMP_DIR")) {
        let json = serde_json::to_string(contacts).unwrap_or_default();
        let _ =
            std::fs::write(format!("{dir}/failed-{}.json", name.replace([' ', '/'], "_")), json);
    }
    assert!(c.hausdorff_mm <= 2.0 * tol, "{name}: hausdorff {}", c.hausdorff_mm);
    assert!(c.area_error_mm() <= tol, "{name}: area error {}", c.area_error_mm());
    assert!(c.min_winding >= 0, "{name}: winding {}", c.min_winding);
    assert!(grid_min >= 0, "{name}: grid winding {grid_min}");
    assert!(c.reference_perimeter_mm > 0.0);
    // lyon tessellates in f32, and where the sweep's edges run within nanometres of the
    // hulls' (the wild walks) its union can come out below a part: by up to a band 17 nm wide
    // along the boundary (6.9e-5 mm2 on a 4.1 mm perimeter, where the scanlines put the area
    // error at 84 nm and the Hausdorff distance at 0.95 um). A band of tol / 100 is allowed,
    // a hundredth of what the area bound above allows.
    let lyon_slack_mm2 = 1e-2 * tol * c.reference_perimeter_mm;
    assert!(
        u_area >= s_area.max(r_area) - lyon_slack_mm2,
        "{name}: union {u_area} < {s_area}, {r_area}"
    );
    let lyon_error_mm = xor_mm2.max(0.0) / c.reference_perimeter_mm;
    assert!(lyon_error_mm <= tol, "{name}: area error by lyon's tessellation {lyon_error_mm}");
    // The two measures of the area error agree to a tenth of the tolerance (measured: within
    // 4e-5 mm on the hard cases, 1.2 % of the straight drag's).
    let disagreement_mm = (xor_mm2 - c.symmetric_difference_mm2).abs() / c.reference_perimeter_mm;
    assert!(
        disagreement_mm <= tol / 10.0,
        "{name}: lyon and the scanlines differ by {disagreement_mm} mm"
    );
    (sweep, c)
}

/// The area of the nonzero fill of `paths` together, mm2, by lyon's fill tessellator: the sum
/// of its triangles. Coordinates go to lyon's f32 relative to `origin` (near the paths, so
/// that they keep about 1e-5 mm); curves are flattened by lyon to `flatten_mm`.
pub fn fill_area(paths: &[&BezPath], origin: Point, flatten_mm: f64) -> f64 {
    let at = |p: Point| point((p.x - origin.x) as f32, (p.y - origin.y) as f32);
    let mut builder = Path::builder();
    let mut open = false;
    for el in paths.iter().flat_map(|p| p.elements()) {
        match *el {
            PathEl::MoveTo(p) => {
                if open {
                    builder.end(true);
                }
                builder.begin(at(p));
                open = true;
            }
            PathEl::LineTo(p) => {
                builder.line_to(at(p));
            }
            PathEl::QuadTo(a, p) => {
                builder.quadratic_bezier_to(at(a), at(p));
            }
            PathEl::CurveTo(a, b, p) => {
                builder.cubic_bezier_to(at(a), at(b), at(p));
            }
            PathEl::ClosePath => {
                if open {
                    builder.end(true);
                }
                open = false;
            }
        }
    }
    if open {
        builder.end(true);
    }
    let path = builder.build();
    let mut buffers: VertexBuffers<[f64; 2], u32> = VertexBuffers::new();
    let options = FillOptions::tolerance(flatten_mm as f32).with_fill_rule(FillRule::NonZero);
    FillTessellator::new()
        .tessellate_path(
            &path,
            &options,
            &mut BuffersBuilder::new(&mut buffers, |v: FillVertex| {
                let p = v.position();
                [f64::from(p.x), f64::from(p.y)]
            }),
        )
        .unwrap_or_else(|e| panic!("lyon cannot fill the path: {e:?}"));
    buffers
        .indices
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| buffers.vertices[t[k] as usize]);
            0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs()
        })
        .sum()
}
