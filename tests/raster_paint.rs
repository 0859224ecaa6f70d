//! Paint behaviour of the raster preview (issue 6): drying, pickup and smearing, paint
//! conservation with the paint-amount channel, bit-depth agreement, determinism, skips.

use bristle::raster::synthetic::RoundBrush;
use bristle::raster::{BitDepth, Canvas, CanvasSpec, ColorModel, PaintSettings};
use bristle::stats::Stats;
use bristle::stroke::StrokeContacts;

const DPI: f64 = 150.0;
const PX_PER_MM: f64 = DPI / 25.4;

fn spec(model: ColorModel, alpha: bool, depth: BitDepth, amount: bool) -> CanvasSpec {
    let mut s = CanvasSpec::sized(
        [(50.0 * PX_PER_MM) as u32, (10.0 * PX_PER_MM) as u32],
        DPI,
        model,
        alpha,
        depth,
    );
    s.paint_amount = amount;
    s
}

fn paint(rgb: [f32; 3], opacity: f32, load: f32, wetness: f32, mixing: f32) -> PaintSettings {
    PaintSettings { color_rgb: rgb, opacity, load, wetness, mixing }
}

fn brush() -> RoundBrush {
    RoundBrush { diameter_mm: 4.0, bristles: 20, thickness: 1.0 }
}

/// Left to right along the middle of the 50 x 10 mm canvas.
fn stroke() -> StrokeContacts {
    brush().straight_stroke([5.0, 5.0], [45.0, 5.0], 0.05)
}

fn px(mm: f64) -> u32 {
    (mm * PX_PER_MM) as u32
}

/// Mean of `f(pixel)` over columns `x0_mm..x1_mm` and rows within 1 mm of the stroke's axis.
fn mean_over(c: &Canvas, x0_mm: f64, x1_mm: f64, f: impl Fn(&[f32]) -> f32) -> f64 {
    let (mut sum, mut n) = (0.0, 0);
    for y in px(4.0)..px(6.0) {
        for x in px(x0_mm)..px(x1_mm) {
            sum += f(&c.pixel(x, y)) as f64;
            n += 1;
        }
    }
    sum / n as f64
}

fn red_patch_canvas(wetness: f32) -> (Canvas, Stats) {
    let mut c = Canvas::new(spec(ColorModel::Rgb, false, BitDepth::U8, false)).unwrap();
    c.fill_rect_px([px(15.0), 0, px(20.0), c.height()], [1.0, 0.0, 0.0]);
    let paint = paint([0.0, 0.0, 1.0], 1.0, 1.0, wetness, 0.8);
    let mut stats = Stats::default();
    c.paint_stroke(&stroke(), &paint, &mut stats);
    (c, stats)
}

#[test]
fn low_load_runs_dry_along_the_stroke() {
    let paint = paint([0.0; 3], 1.0, 0.3, 0.0, 0.5);
    let mut c = Canvas::new(spec(ColorModel::Rgb, true, BitDepth::U8, false)).unwrap();
    c.paint_stroke(&stroke(), &paint, &mut Stats::default());
    let alpha = |p: &[f32]| p[3];
    let start = mean_over(&c, 8.0, 12.0, alpha);
    let middle = mean_over(&c, 23.0, 27.0, alpha);
    let end = mean_over(&c, 38.0, 42.0, alpha);
    println!(
        "mean alpha along a load 0.3 stroke: start {start:.3} middle {middle:.3} end {end:.3}"
    );
    assert!(start > 0.3, "the stroke starts with paint: {start}");
    assert!(middle < 0.6 * start && end < 0.5 * middle, "{start} {middle} {end}");

    // A full load does not run dry.
    let full = PaintSettings { load: 1.0, ..paint };
    let mut c = Canvas::new(spec(ColorModel::Rgb, true, BitDepth::U8, false)).unwrap();
    c.paint_stroke(&stroke(), &full, &mut Stats::default());
    let (s, e) = (mean_over(&c, 8.0, 12.0, alpha), mean_over(&c, 38.0, 42.0, alpha));
    assert!((s - e).abs() < 0.02 * s, "full load: {s} vs {e}");
}

#[test]
fn a_wet_brush_carries_red_beyond_the_patch_and_a_dry_one_does_not() {
    // Blue over white keeps R == G; red picked up makes R > G.
    let redness = |p: &[f32]| p[0] - p[1];
    let (wet, wet_stats) = red_patch_canvas(0.8);
    let (dry, dry_stats) = red_patch_canvas(0.0);
    let wet_near = mean_over(&wet, 20.5, 23.0, redness);
    let wet_far = mean_over(&wet, 35.0, 40.0, redness);
    println!("redness past the patch: wet {wet_near:.3} (far {wet_far:.3})");
    assert!(wet_near > 0.05, "wet brush drags red: {wet_near}");
    assert!(wet_far < wet_near, "the streak fades: {wet_far} vs {wet_near}");
    assert!(wet_stats.pickup_pixels > 0);

    let mut max_dry = 0.0f32;
    for y in 0..dry.height() {
        for x in px(20.5)..dry.width() {
            max_dry = max_dry.max(redness(&dry.pixel(x, y)));
        }
    }
    assert!(max_dry <= 0.5 / 255.0, "wetness 0 carries no red: {max_dry}");
    // Wetness 0: no pickup work at all, though as many pixels were composited.
    assert_eq!(dry_stats.pickup_pixels, 0);
    assert_eq!(dry_stats.pixels_composited, wet_stats.pixels_composited);
    assert!(dry_stats.pixels_composited > 100_000);
}

#[test]
fn no_pickup_work_on_a_blank_canvas() {
    let paint = PaintSettings { wetness: 1.0, ..PaintSettings::default() };
    for alpha in [false, true] {
        let mut c = Canvas::new(spec(ColorModel::Rgb, alpha, BitDepth::U8, false)).unwrap();
        let mut stats = Stats::default();
        c.paint_stroke(&stroke(), &paint, &mut stats);
        assert_eq!(stats.pickup_pixels, 0);
        assert!(stats.pixels_composited > 100_000);
        // A second stroke across the first one does pick up.
        let mut second = Stats::default();
        let cross = brush().straight_stroke([25.0, 1.0], [25.0, 9.0], 0.05);
        c.paint_stroke(&cross, &paint, &mut second);
        assert!(second.pickup_pixels > 1000, "{}", second.pickup_pixels);
    }
}

#[test]
fn moving_paint_conserves_it_with_the_amount_channel() {
    let mut c = Canvas::new(spec(ColorModel::Rgb, false, BitDepth::F32, true)).unwrap();
    c.fill_rect_px([px(15.0), 0, px(20.0), c.height()], [1.0, 0.0, 0.0]);
    let before = c.total_paint_amount().unwrap();
    // No load: the brush only moves paint.
    let paint = paint([0.0, 0.0, 1.0], 1.0, 0.0, 0.8, 1.0);
    let mut stats = Stats::default();
    let report = c.paint_stroke(&stroke(), &paint, &mut stats);
    let after = c.total_paint_amount().unwrap();
    let total = after + report.brush_paint_after;
    println!(
        "paint before {before:.1}, after: canvas {after:.1} + brush {:.1} = {total:.1}",
        report.brush_paint_after
    );
    assert_eq!(report.brush_paint_before, 0.0);
    assert!((total - before).abs() < 0.01 * before, "{total} vs {before}");
    // Paint really moved: some is now beyond the patch, in red.
    let moved: f64 = (0..c.height())
        .flat_map(|y| (px(21.0)..c.width()).map(move |x| (x, y)))
        .map(|(x, y)| c.paint_amount(x, y).unwrap() as f64)
        .sum();
    assert!(moved > 0.01 * before, "moved {moved} of {before}");
    assert!(mean_over(&c, 20.5, 23.0, |p| p[0] - p[1]) > 0.02);
}

/// Largest difference (8-bit steps) of any channel between the three canvases, comparing
/// colour premultiplied by alpha when the canvas has alpha (the straight colour of a nearly
/// transparent pixel is not defined to 8-bit precision by its 8-bit alpha).
fn largest_difference(canvases: &[Canvas]) -> f32 {
    let alpha = canvases[0].spec().alpha;
    let visible = |mut p: Vec<f32>| {
        if alpha {
            let a = p[p.len() - 1];
            let n = p.len() - 1;
            p[..n].iter_mut().for_each(|v| *v *= a);
        }
        p
    };
    let mut worst = 0.0f32;
    for y in 0..canvases[0].height() {
        for x in 0..canvases[0].width() {
            let p: Vec<Vec<f32>> = canvases.iter().map(|c| visible(c.pixel(x, y))).collect();
            for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                for (a, b) in p[i].iter().zip(&p[j]) {
                    worst = worst.max((a - b).abs() * 255.0);
                }
            }
        }
    }
    worst
}

#[test]
fn eight_sixteen_and_float_canvases_agree_within_one_step() {
    for alpha in [false, true] {
        let render = |depth: BitDepth| {
            let mut c = Canvas::new(spec(ColorModel::Rgb, alpha, depth, false)).unwrap();
            let red = paint([0.9, 0.1, 0.1], 0.8, 0.6, 0.0, 0.5);
            let cross = brush().straight_stroke([25.0, 1.0], [25.0, 9.0], 0.05);
            c.paint_stroke(&cross, &red, &mut Stats::default());
            let blue = paint([0.1, 0.2, 0.9], 0.7, 0.5, 0.7, 0.6);
            c.paint_stroke(&stroke(), &blue, &mut Stats::default());
            c
        };
        let canvases = [render(BitDepth::U8), render(BitDepth::U16), render(BitDepth::F32)];
        let worst = largest_difference(&canvases);
        println!("alpha {alpha}: largest difference between depths {worst:.3} 8-bit steps");
        assert!(worst <= 1.0 + 1e-3, "{worst}");
        assert!(canvases[0].coverage().iter().filter(|&&v| v > 0.2).count() > 4000);
    }
}

#[test]
fn identical_input_gives_identical_bytes_on_any_number_of_threads() {
    let render = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let (c, stats) = red_patch_canvas(0.5);
            (c.encode_png().unwrap(), stats)
        })
    };
    let (one, one_stats) = render(1);
    let (two, two_stats) = render(2);
    assert_eq!(one, two);
    assert_eq!(one_stats, two_stats);
    assert_eq!(render(3).0, one);
}

#[test]
fn hostile_poses_paint_what_is_valid_and_never_panic() {
    use bristle::stroke::{BristleContacts, ContactPose};
    let pose = |stamp: u32, center_mm: [f64; 2], radii_mm: [f64; 2], angle_rad: f64| ContactPose {
        t_s: 0.0,
        stamp,
        center_mm,
        radii_mm,
        angle_rad,
    };
    let runs = vec![vec![
        pose(0, [f64::NAN, 1.0], [1.0, 0.5], 0.0),
        pose(1, [5.0, 5.0], [f64::INFINITY, 0.5], 0.0),
        pose(2, [5.0, 5.0], [0.0, 0.0], 0.0),
        pose(3, [-1e12, 1e12], [1.0, 0.5], 0.0),
        pose(4, [25.0, 5.0], [1e9, 1e9], 0.3),
        pose(4, [25.0, 5.0], [40.0, 30.0], 0.3),
        pose(5, [10.0, 5.0], [0.5, 2.0], f64::NAN),
        pose(6, [10.0, 5.0], [2.0, 1.0], 1e18),
    ]];
    let stroke = StrokeContacts {
        bristles: vec![BristleContacts { id: 7, diameter_mm: 1.0, runs }],
        stamp_count: 7,
    };
    let mut c = Canvas::new(spec(ColorModel::Cmyk, true, BitDepth::U16, true)).unwrap();
    let mut stats = Stats::default();
    let paint =
        PaintSettings { wetness: f32::NAN, load: 7.0, opacity: -1.0, ..PaintSettings::default() };
    assert!(paint.validate().is_err());
    c.paint_stroke(&stroke, &paint, &mut stats);
    c.paint_stroke(&StrokeContacts::default(), &PaintSettings::default(), &mut stats);
    // Opacity clamps to 0: nothing visible, no NaN anywhere.
    assert!(c.coverage().iter().all(|v| v.is_finite()));
    let valid = PaintSettings::default();
    c.paint_stroke(&stroke, &valid, &mut stats);
    // The 40 x 30 mm ellipse covers the whole canvas (the 1e9 mm one is dropped); every value
    // stays finite and in range.
    assert!(c.coverage().iter().all(|&v| (0.0..=1.0).contains(&v)));
    assert_eq!(c.pixel(0, 0)[4], 1.0);
    assert!(c.total_paint_amount().unwrap().is_finite());
}
