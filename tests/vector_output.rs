//! The writers against real consumers: usvg/resvg parse and render every SVG written here, the
//! overlap rule holds in resvg's render, and the PDF passes qpdf and renders with poppler like
//! the SVG does (when those tools are on PATH).

mod common;
mod e2e_support;
mod vector_support;

use std::path::{Path, PathBuf};
use std::process::Command;

use bristle::vector::{
    drawing_bounds, hull_union_path, sweep_bristle, write_pdf, write_svg, Drawing, Paint,
    StrokeSweeps, Sweep,
};
use vector_support::*;

/// Rendering resolution shared by resvg and pdftoppm.
const DPI: f64 = 150.0;

fn drawing(strokes: Vec<StrokeSweeps>) -> Drawing {
    Drawing {
        view_box_mm: drawing_bounds(&strokes, 1.0),
        strokes,
        metadata_json: r#"{"brush":"round","seed":42,"note":"a < b & c"}"#.to_string(),
        tolerance_mm: TOL,
    }
}

/// Every synthetic case as its own stroke, laid out in a row, in two paints.
fn all_cases_drawing() -> Drawing {
    let strokes = all_cases()
        .into_iter()
        .enumerate()
        .map(|(k, (_, mut contacts))| {
            for run in &mut contacts.runs {
                for pose in run {
                    pose.center_mm[0] += 25.0 * k as f64;
                }
            }
            contacts.id = k as u32;
            let paint = if k % 2 == 0 {
                Paint { color: [20, 40, 160], opacity: 0.6 }
            } else {
                Paint { color: [200, 30, 10], opacity: 0.35 }
            };
            StrokeSweeps { sweeps: sweep_bristle(&contacts, TOL).into_iter().collect(), paint }
        })
        .collect();
    drawing(strokes)
}

/// Renders SVG text at [`DPI`] with resvg: premultiplied RGBA.
fn render_svg(svg: &str) -> tiny_skia::Pixmap {
    e2e_support::resvg_render(svg.as_bytes(), DPI)
}

#[test]
fn svg_structure_parses_and_renders() {
    let d = all_cases_drawing();
    let svg = write_svg(&d);
    assert!(svg.contains("width=\"") && svg.contains("mm\" height=\""));
    assert!(
        svg.contains("<metadata>{\"brush\":\"round\",\"seed\":42,\"note\":\"a &lt; b &amp; c\"}")
    );
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let groups: Vec<_> = doc.descendants().filter(|n| n.has_tag_name("g")).collect();
    assert_eq!(groups.len(), d.strokes.len());
    for (k, g) in groups.iter().enumerate() {
        let paths: Vec<_> = g.children().filter(|n| n.has_tag_name("path")).collect();
        assert_eq!(paths.len(), 1);
        assert_eq!(paths[0].attribute("id"), Some(format!("s{k}-b{k}").as_str()));
        assert_eq!(paths[0].attribute("fill-rule"), Some("nonzero"));
        let fill_opacity = g.attribute("fill-opacity").unwrap();
        assert!(fill_opacity == "0.6" || fill_opacity == "0.35", "{fill_opacity}");
    }
    // Coordinates carry 3 decimals at most for a 0.01 mm tolerance.
    let data = doc.descendants().filter_map(|n| n.attribute("d")).collect::<Vec<_>>().join(" ");
    let longest_fraction = data
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter_map(|num| num.split('.').nth(1))
        .map(str::len)
        .max()
        .unwrap_or(0);
    assert_eq!(longest_fraction, 3);

    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).expect("usvg parses");
    let mut usvg_paths = 0;
    count_paths(tree.root(), &mut usvg_paths);
    assert_eq!(usvg_paths, d.strokes.len());
    let pixmap = render_svg(&svg);
    let painted = pixmap.pixels().iter().filter(|p| p.alpha() > 0).count();
    println!(
        "all cases: {} bytes of SVG, {}x{} px, {painted} painted",
        svg.len(),
        pixmap.width(),
        pixmap.height()
    );
    assert!(painted > 1000);
    assert_eq!(write_svg(&all_cases_drawing()), svg, "SVG output is deterministic");
}

fn count_paths(group: &usvg::Group, n: &mut usize) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => count_paths(g, n),
            usvg::Node::Path(_) => *n += 1,
            _ => {}
        }
    }
}

fn max_alpha(pixmap: &tiny_skia::Pixmap) -> u8 {
    pixmap.pixels().iter().map(|p| p.alpha()).max().unwrap_or(0)
}

#[test]
fn self_crossing_bristle_does_not_darken_itself() {
    let opacity = 0.5;
    let paint = Paint { color: [0, 0, 0], opacity };
    let contacts = loop_stroke();
    let sweep = sweep_bristle(&contacts, TOL).unwrap();
    let one_path = drawing(vec![StrokeSweeps { sweeps: vec![sweep.clone()], paint }]);
    let alpha = max_alpha(&render_svg(&write_svg(&one_path)));
    let limit = (opacity * 255.0).ceil() as u8;
    println!("loop: max alpha {alpha} (paint opacity {opacity} -> {limit})");
    assert!(alpha <= limit, "alpha {alpha} exceeds {limit}");
    assert!(alpha >= limit - 1, "fully covered pixels reach the opacity: {alpha}");

    // The same hulls written as separate elements do darken: the test can see the difference.
    let pieces: Vec<Sweep> = [hull_union_path(&contacts)]
        .iter()
        .flat_map(|p| {
            let mut subpaths = Vec::new();
            let mut cur = kurbo::BezPath::new();
            for el in p.elements() {
                if let kurbo::PathEl::MoveTo(_) = el {
                    if !cur.elements().is_empty() {
                        subpaths.push(std::mem::take(&mut cur));
                    }
                }
                cur.push(*el);
            }
            subpaths.push(cur);
            subpaths
        })
        .enumerate()
        .map(|(i, path)| Sweep { id: i as u32, path, ..sweep.clone() })
        .collect();
    let separate = drawing(vec![StrokeSweeps { sweeps: pieces, paint }]);
    let darker = max_alpha(&render_svg(&write_svg(&separate)));
    assert!(darker > limit + 60, "separate pieces compound: {darker}");
}

fn tool_available(name: &str) -> bool {
    Command::new(name)
        .arg("-v")
        .output()
        .map(|o| o.status.success() || !o.stderr.is_empty() || !o.stdout.is_empty())
        .unwrap_or(false)
}

/// RGB over white of a premultiplied RGBA pixmap.
fn over_white(pixmap: &tiny_skia::Pixmap) -> Vec<[u8; 3]> {
    pixmap
        .pixels()
        .iter()
        .map(|p| {
            let a = 255 - p.alpha() as u16;
            [
                (p.red() as u16 + a).min(255) as u8,
                (p.green() as u16 + a).min(255) as u8,
                (p.blue() as u16 + a).min(255) as u8,
            ]
        })
        .collect()
}

fn read_png_rgb(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).expect("png written"));
    let mut reader = decoder.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png frame");
    let channels = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| match channels {
            1 | 2 => [c[0]; 3],
            _ => [c[0], c[1], c[2]],
        })
        .collect();
    (info.width, info.height, px)
}

/// qpdf --check, then pdftoppm at [`DPI`] against resvg's render of the same drawing's SVG.
/// Returns the mean absolute difference over the common area, in [0, 1], or None when the
/// tools are missing.
fn check_pdf_with_poppler(d: &Drawing, name: &str) -> Option<f64> {
    if !tool_available("qpdf") || !tool_available("pdftoppm") {
        println!("SKIP {name}: qpdf and pdftoppm not on PATH (apt-get install qpdf poppler-utils)");
        return None;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("vector_output");
    std::fs::create_dir_all(&dir).unwrap();
    let pdf_path = dir.join(format!("{name}.pdf"));
    std::fs::write(&pdf_path, write_pdf(d)).unwrap();
    let check = Command::new("qpdf").arg("--check").arg(&pdf_path).output().unwrap();
    assert!(
        check.status.success(),
        "qpdf --check failed: {}",
        String::from_utf8_lossy(&check.stdout)
    );
    let prefix = dir.join(name);
    let status = Command::new("pdftoppm")
        .args(["-r", &DPI.to_string(), "-png", "-singlefile"])
        .arg(&pdf_path)
        .arg(&prefix)
        .status()
        .unwrap();
    assert!(status.success(), "pdftoppm failed");
    let (pw, ph, poppler) = read_png_rgb(&prefix.with_extension("png"));
    let svg_pixmap = render_svg(&write_svg(d));
    let (sw, sh) = (svg_pixmap.width(), svg_pixmap.height());
    let resvg_rgb = over_white(&svg_pixmap);
    let (w, h) = (pw.min(sw), ph.min(sh));
    assert!(pw.abs_diff(sw) <= 1 && ph.abs_diff(sh) <= 1, "{pw}x{ph} vs {sw}x{sh}");
    let mut total = 0u64;
    for y in 0..h {
        for x in 0..w {
            let a = poppler[(y * pw + x) as usize];
            let b = resvg_rgb[(y * sw + x) as usize];
            total += (0..3).map(|c| a[c].abs_diff(b[c]) as u64).sum::<u64>();
        }
    }
    let mad = total as f64 / (w as f64 * h as f64 * 3.0 * 255.0);
    println!("{name}: pdftoppm vs resvg at {DPI} dpi: mean abs difference {:.5}", mad);
    Some(mad)
}

#[test]
fn pdf_is_valid_and_matches_the_svg_render() {
    let d = all_cases_drawing();
    let pdf = write_pdf(&d);
    assert!(pdf.starts_with(b"%PDF-"));
    assert!(pdf.windows(11).any(|w| w == b"FlateDecode"));
    assert!(pdf.windows(2).any(|w| w == b"ca"), "ExtGState opacity");
    assert_eq!(write_pdf(&all_cases_drawing()), pdf, "PDF output is deterministic");
    println!("all cases: {} bytes of PDF", pdf.len());
    if let Some(mad) = check_pdf_with_poppler(&d, "all_cases") {
        assert!(mad < 0.01, "mean abs difference {mad}");
    }
    let single = drawing(vec![StrokeSweeps {
        sweeps: vec![sweep_bristle(&loop_stroke(), TOL).unwrap()],
        paint: Paint { color: [10, 120, 30], opacity: 0.5 },
    }]);
    if let Some(mad) = check_pdf_with_poppler(&single, "loop") {
        assert!(mad < 0.01, "mean abs difference {mad}");
    }
}

#[test]
fn empty_drawing_is_still_valid() {
    let d = drawing(Vec::new());
    assert_eq!(d.view_box_mm, [0.0, 0.0, 1.0, 1.0]);
    let svg = write_svg(&d);
    usvg::Tree::from_str(&svg, &usvg::Options::default()).expect("usvg parses");
    assert!(write_pdf(&d).starts_with(b"%PDF-"));
}
