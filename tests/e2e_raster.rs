//! Issue 6 end to end: the `--preview` PNG of a render (wetness 0, full load) paints the same
//! pixels as resvg's render of the SVG written beside it, at 300 dpi on the fixtures (the
//! render CLI uses one view box for both); vector-only renders composite no pixels.

mod common;
mod e2e_support;

use std::path::Path;

use bristle::raster::{coverage_iou, painted_iou};
use common::*;
use e2e_support::{render_stats, resvg_render};

const DPI: f64 = 300.0;

/// Fixtures checked (the long captures are left to the vector tests: same code, more time).
const FIXTURES: [&str; 5] = [
    "json/example.json",
    "json/perfect_freehand_withDuplicates.json",
    "json/perfect_freehand_onePoint.json",
    "inkml/synthetic_journal_style.inkml",
    "inkml/synthetic_onenote_style.inkml",
];

/// Alpha (0..1) of an 8-bit RGBA PNG, with its size.
fn png_alpha(path: &Path) -> (u32, u32, Vec<f32>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba, "{}", path.display());
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let alpha = buf[..info.buffer_size()].chunks_exact(4).map(|p| p[3] as f32 / 255.0).collect();
    (info.width, info.height, alpha)
}

/// Alpha (0..1) of resvg's render of an SVG at [`DPI`], with its size.
fn svg_alpha(path: &Path) -> (u32, u32, Vec<f32>) {
    let pixmap = resvg_render(&std::fs::read(path).unwrap(), DPI);
    // To look at what resvg draws: BRISTLE_E2E_DUMP=DIR keeps every render as a PNG.
    if let Ok(dir) = std::env::var("BRISTLE_E2E_DUMP") {
        let stem = path.file_stem().unwrap().to_string_lossy();
        let _ = pixmap.save_png(Path::new(&dir).join(format!("{stem}-resvg.png")));
        let preview = Path::new(&dir).join(format!("{stem}-preview.png"));
        let _ = std::fs::copy(path.with_extension("png"), preview);
    }
    let alpha = pixmap.data().chunks_exact(4).map(|p| p[3] as f32 / 255.0).collect();
    (pixmap.width(), pixmap.height(), alpha)
}

/// The preview's alpha and the SVG's render on the same pixel grid, cropped to the common
/// size (the two round the view box to pixels independently, at most one pixel apart).
fn preview_and_svg(name: &str, dir: &Path) -> (Vec<f32>, Vec<f32>, serde_json::Value) {
    let f = fixture(name);
    let stem = f.file_stem().unwrap().to_string_lossy().into_owned();
    let (svg, png) = (dir.join(format!("{stem}.svg")), dir.join(format!("{stem}.png")));
    let stats = render_stats(
        &[
            f.to_str().unwrap(),
            "--bristles",
            "16",
            "--wetness",
            "0",
            "--load",
            "1",
            "-o",
            svg.to_str().unwrap(),
            "--preview",
            png.to_str().unwrap(),
        ],
        dir,
    );
    let (pw, ph, ours) = png_alpha(&png);
    let (sw, sh, theirs) = svg_alpha(&svg);
    assert!(pw.abs_diff(sw) <= 1 && ph.abs_diff(sh) <= 1, "{name}: {pw}x{ph} vs {sw}x{sh}");
    let (w, h) = (pw.min(sw), ph.min(sh));
    let crop = |v: &[f32], stride: u32| {
        (0..h).flat_map(|y| (0..w).map(move |x| (y * stride + x) as usize)).map(|i| v[i]).collect()
    };
    (crop(&ours, pw), crop(&theirs, sw), stats)
}

#[test]
fn preview_paints_the_pixels_of_the_svg() {
    check_preview_agreement(&FIXTURES, "e2e_preview");
}

/// The Xournal++ fixture's strokes have bristles whirling in ~2.5 mm loops (moving more than
/// their diameter between stamps); the in-between ellipses (at most a half axis apart) fill
/// what the vector sweep's hulls fill between consecutive poses: painted IoU 0.964 on main at
/// 19:40, 0.994 since.
#[test]
fn preview_paints_the_pixels_of_the_svg_with_fast_bristles() {
    check_preview_agreement(&["xopp/synthetic.xopp"], "e2e_preview_fast");
}

fn check_preview_agreement(fixtures: &[&str], scratch: &str) {
    let dir = scratch_dir(scratch);
    for &name in fixtures {
        let (ours, theirs, stats) = preview_and_svg(name, &dir);
        let painted = |v: &[f32]| v.iter().filter(|&&a| a > 0.0).count();
        let iou = painted_iou(&ours, &theirs, 0.0);
        // Pixels at least half as opaque as one bristle layer (opacity 0.4 by default):
        // resvg anti-aliases with 4x4 sub-samples less finely than our 8x8 masks, so the faint
        // rim differs; the painted body must agree.
        let iou_body = painted_iou(&ours, &theirs, 0.2);
        let soft = coverage_iou(&ours, &theirs);
        println!(
            "{name}: painted IoU {iou:.4} (alpha > 0.2: {iou_body:.4}), soft IoU {soft:.4}, painted \
             px ours {} resvg {}",
            painted(&ours),
            painted(&theirs)
        );
        assert!(painted(&theirs) > 20, "{name}");
        assert!(stats["pixels_composited"].as_u64().unwrap() > 0, "{name}");
        assert!(iou_body >= 0.97, "{name}: IoU {iou_body}");
        // A dab of ~200 px is mostly anti-aliased rim: 7 faint rim pixels more are 3.5%.
        let min_iou = if painted(&theirs) < 1000 { 0.95 } else { 0.97 };
        assert!(iou >= min_iou, "{name}: painted IoU {iou}");
        // Alpha itself: the SVG composites each bristle's path at the paint opacity (overlaps
        // of different bristles compound), and so does the preview, bristle by bristle.
        // Measured 0.990 to 0.997 (0.59 to 0.62 when the preview painted the union once).
        assert!(soft >= 0.98, "{name}: soft IoU {soft}");
    }
}

#[test]
fn vector_only_renders_composite_no_pixels() {
    let dir = scratch_dir("e2e_vector_only");
    for (name, ext) in [("json/example.json", "svg"), ("xopp/synthetic.xopp", "pdf")] {
        let out = dir.join(format!("d.{ext}"));
        let f = fixture(name);
        let args = [f.to_str().unwrap(), "--bristles", "16", "-o", out.to_str().unwrap()];
        let st = render_stats(&args, &dir);
        assert_eq!(st["pixels_composited"].as_u64(), Some(0), "{name}: {st}");
        assert_eq!(st["pickup_pixels"].as_u64(), Some(0), "{name}: {st}");
        assert_eq!(st["time_s"]["raster"].as_f64(), Some(0.0), "{name}: {st}");
        assert!(st["contacts"].as_u64().unwrap() > 0, "{name}: {st}");
    }
}
