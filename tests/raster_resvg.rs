//! Agreement of the stamp rasterizer with resvg: the same contact ellipses, rasterized by us
//! (wetness 0, full load, opacity 1) and drawn by resvg as SVG paths, at 300 dpi.

use bristle::raster::synthetic::RoundBrush;
use bristle::raster::{coverage_from_rgba8, coverage_iou, painted_iou};
use bristle::raster::{BitDepth, Canvas, CanvasSpec, ColorModel, PaintSettings};
use bristle::stats::Stats;
use bristle::stroke::StrokeContacts;
use resvg::{tiny_skia, usvg};

const DPI: f64 = 300.0;
const SIZE_MM: [f64; 2] = [30.0, 20.0];

fn size_px() -> [u32; 2] {
    SIZE_MM.map(|mm| (mm * DPI / 25.4).ceil() as u32)
}

/// Ellipses between consecutive poses in the reference drawing (a dense stand-in for the
/// vector sweep's hulls, independent of the rasterizer's own adaptive in-betweens).
const REFERENCE_STEPS: usize = 24;

fn ellipse_subpath(svg: &mut String, center: [f64; 2], radii: [f64; 2], angle_rad: f64) {
    let [cx, cy] = center;
    let [a, b] = radii;
    let (s, c) = angle_rad.sin_cos();
    let deg = angle_rad.to_degrees();
    let (x1, y1, x2, y2) = (cx + a * c, cy + a * s, cx - a * c, cy - a * s);
    svg.push_str(&format!(
        "M {x1} {y1} A {a} {b} {deg} 0 1 {x2} {y2} A {a} {b} {deg} 0 1 {x1} {y1} Z "
    ));
}

/// Every bristle's swept contact as one nonzero SVG path: its pose ellipses and
/// REFERENCE_STEPS interpolated ellipses between consecutive poses, all wound the same way
/// (so the fill is their union, applied once, like the vector output), in mm (the viewBox).
fn svg_of(contacts: &StrokeContacts) -> String {
    let [w, h] = size_px();
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {} {}\">\n",
        w as f64 * 25.4 / DPI,
        h as f64 * 25.4 / DPI
    );
    for bristle in &contacts.bristles {
        svg.push_str("<path fill-rule=\"nonzero\" d=\"");
        for run in &bristle.runs {
            for (k, q) in run.iter().enumerate() {
                ellipse_subpath(&mut svg, q.center_mm, q.radii_mm, q.angle_rad);
                let Some(p) = k.checked_sub(1).map(|i| &run[i]) else { continue };
                let mut turn = q.angle_rad - p.angle_rad;
                turn -= std::f64::consts::PI * (turn / std::f64::consts::PI).round();
                for j in 1..REFERENCE_STEPS {
                    let t = j as f64 / REFERENCE_STEPS as f64;
                    let lerp = |u: f64, v: f64| u + t * (v - u);
                    let c = [
                        lerp(p.center_mm[0], q.center_mm[0]),
                        lerp(p.center_mm[1], q.center_mm[1]),
                    ];
                    let r =
                        [lerp(p.radii_mm[0], q.radii_mm[0]), lerp(p.radii_mm[1], q.radii_mm[1])];
                    ellipse_subpath(&mut svg, c, r, p.angle_rad + t * turn);
                }
            }
        }
        svg.push_str("\"/>\n");
    }
    svg.push_str("</svg>\n");
    svg
}

fn resvg_coverage(svg: &str) -> Vec<f32> {
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).unwrap();
    let [w, h] = size_px();
    let mut pixmap = tiny_skia::Pixmap::new(w, h).unwrap();
    resvg::render(&tree, tiny_skia::Transform::identity(), &mut pixmap.as_mut());
    coverage_from_rgba8(pixmap.data())
}

fn our_coverage(contacts: &StrokeContacts) -> Vec<f32> {
    let spec = CanvasSpec::sized(size_px(), DPI, ColorModel::Gray, true, BitDepth::F32);
    let mut canvas = Canvas::new(spec).unwrap();
    let paint = PaintSettings { opacity: 1.0, load: 1.0, wetness: 0.0, ..Default::default() };
    canvas.paint_stroke(contacts, &paint, &mut Stats::default());
    canvas.coverage()
}

/// A 10 mm, 50-bristle round brush dragged diagonally over 12 mm, a stamp every
/// `spacing_mm`.
fn stroke(thickness: f64, spacing_mm: f64) -> StrokeContacts {
    let brush = RoundBrush { diameter_mm: 10.0, bristles: 50, thickness };
    brush.straight_stroke([8.0, 7.0], [19.0, 12.0], spacing_mm)
}

#[test]
fn painted_pixels_agree_with_resvg() {
    let cases = [
        (1.0, 0.25, 0.97),
        (0.5, 0.25, 0.97),
        (0.2, 0.25, 0.97),
        (0.01, 0.25, 0.93),
        (1.0, 1.0, 0.97),
        (0.2, 1.0, 0.97),
    ];
    for (thickness, spacing_mm, min_iou) in cases {
        let contacts = stroke(thickness, spacing_mm);
        let ours = our_coverage(&contacts);
        let theirs = resvg_coverage(&svg_of(&contacts));
        let soft = coverage_iou(&ours, &theirs);
        let half = painted_iou(&ours, &theirs, 0.5);
        let any = painted_iou(&ours, &theirs, 0.0);
        let area = |v: &[f32]| v.iter().map(|&c| c as f64).sum::<f64>();
        println!(
            "thickness {thickness}, stamps every {spacing_mm} mm: soft IoU {soft:.4}, \
             IoU(>0.5) {half:.4}, IoU(>0) {any:.4}, area ours {:.0} resvg {:.0} px",
            area(&ours),
            area(&theirs)
        );
        assert!(area(&theirs) > 1000.0);
        // Hairlines: resvg stacks the anti-aliasing of overlapping bristle paths, which
        // only matters where nearly every pixel is partly covered.
        let area_tolerance = if thickness >= 0.2 { 0.03 } else { 0.08 };
        assert!((area(&ours) - area(&theirs)).abs() < area_tolerance * area(&theirs));
        assert!(soft >= min_iou, "thickness {thickness}: soft IoU {soft}");
        if thickness >= 0.2 {
            assert!(half >= 0.97, "thickness {thickness}: IoU of pixels over half covered {half}");
        }
    }
}
