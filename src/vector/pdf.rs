//! PDF writer (pdf-writer): one page sized from the view box (mm -> pt), the same paths as the
//! SVG, each bristle filled on its own with the nonzero rule (`f`), stroke opacity through an
//! ExtGState, content stream Flate-compressed (miniz_oxide). The settings JSON goes into the
//! document information dictionary under `BristleSettings`.

use kurbo::{BezPath, PathEl, Point};
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, TextStr};

use super::svg::decimals;
use super::Drawing;

/// PostScript points per millimetre.
const PT_PER_MM: f64 = 72.0 / 25.4;

/// Appends `path`, translated by `-origin` and rounded to `digits` decimals (mm), to `content`.
fn push_path(content: &mut Content, path: &BezPath, origin: Point, digits: usize) {
    let scale = 10f64.powi(digits as i32);
    let q = |p: Point| {
        (
            (((p.x - origin.x) * scale).round() / scale) as f32,
            (((p.y - origin.y) * scale).round() / scale) as f32,
        )
    };
    let (mut last, mut start) = (Point::ZERO, Point::ZERO);
    for el in path.elements() {
        match *el {
            PathEl::MoveTo(p) => {
                let (x, y) = q(p);
                content.move_to(x, y);
                (last, start) = (p, p);
            }
            PathEl::LineTo(p) => {
                let (x, y) = q(p);
                content.line_to(x, y);
                last = p;
            }
            PathEl::QuadTo(p1, p2) => {
                // PDF has no quadratic segments: raise the degree exactly.
                let c1 = last.lerp(p1, 2.0 / 3.0);
                let c2 = p2.lerp(p1, 2.0 / 3.0);
                let ((x1, y1), (x2, y2), (x3, y3)) = (q(c1), q(c2), q(p2));
                content.cubic_to(x1, y1, x2, y2, x3, y3);
                last = p2;
            }
            PathEl::CurveTo(p1, p2, p3) => {
                let ((x1, y1), (x2, y2), (x3, y3)) = (q(p1), q(p2), q(p3));
                content.cubic_to(x1, y1, x2, y2, x3, y3);
                last = p3;
            }
            PathEl::ClosePath => {
                content.close_path();
                last = start;
            }
        }
    }
}

/// The drawing as a one-page PDF.
pub fn write_pdf(d: &Drawing) -> Vec<u8> {
    let digits = decimals(d.tolerance_mm);
    let [x0, y0, w, h] = d.view_box_mm;
    let origin = Point::new(x0, y0);
    let (w_pt, h_pt) = ((w * PT_PER_MM) as f32, (h * PT_PER_MM) as f32);

    let catalog_id = Ref::new(1);
    let page_tree_id = Ref::new(2);
    let page_id = Ref::new(3);
    let content_id = Ref::new(4);
    let info_id = Ref::new(5);
    let first_gs = 6;

    let mut pdf = Pdf::new();
    pdf.catalog(catalog_id).pages(page_tree_id);
    pdf.pages(page_tree_id).kids([page_id]).count(1);

    // One graphics state per stroke (each carries that stroke's opacity).
    let gs_name = |i: usize| format!("G{i}");
    let mut page = pdf.page(page_id);
    page.media_box(Rect::new(0.0, 0.0, w_pt, h_pt));
    page.parent(page_tree_id);
    page.contents(content_id);
    {
        let mut resources = page.resources();
        let mut states = resources.ext_g_states();
        for i in 0..d.strokes.len() {
            let name = gs_name(i);
            states.pair(Name(name.as_bytes()), Ref::new(first_gs + i as i32));
        }
        states.finish();
        resources.finish();
    }
    page.finish();
    for (i, stroke) in d.strokes.iter().enumerate() {
        let alpha = stroke.paint.opacity.clamp(0.0, 1.0) as f32;
        pdf.ext_graphics(Ref::new(first_gs + i as i32)).non_stroking_alpha(alpha);
    }

    let mut content = Content::new();
    // Millimetres, y down, from the view box corner.
    let k = PT_PER_MM as f32;
    content.transform([k, 0.0, 0.0, -k, 0.0, h_pt]);
    for (i, stroke) in d.strokes.iter().enumerate() {
        let [r, g, b] = stroke.paint.color;
        content.save_state();
        content.set_parameters(Name(gs_name(i).as_bytes()));
        content.set_fill_rgb(r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0);
        for sweep in &stroke.sweeps {
            if sweep.path.elements().is_empty() {
                continue;
            }
            push_path(&mut content, &sweep.path, origin, digits);
            content.fill_nonzero();
        }
        content.restore_state();
    }
    let raw = content.finish();
    let compressed = miniz_oxide::deflate::compress_to_vec_zlib(&raw, 6);
    pdf.stream(content_id, &compressed).filter(Filter::FlateDecode);
    pdf.document_info(info_id)
        .producer(TextStr("bristle"))
        .pair(Name(b"BristleSettings"), TextStr(&d.metadata_json));
    pdf.finish()
}
