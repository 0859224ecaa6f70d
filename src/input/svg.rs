//! Centre-lines from SVG: every subpath of every visible path is a stroke, flattened with
//! kurbo to [`FLATTEN_TOLERANCE_MM`]. usvg resolves transforms, units and shapes (rect,
//! circle, ...) into paths in user units, which are CSS pixels at [`DEFAULT_DPI`]. Pressure is
//! the path's stroke width over the widest stroke width in the file (so the widest is 1); paths
//! without a stroke get [`DEFAULT_PRESSURE`]. Time is synthetic (arc length at
//! [`SYNTHETIC_SPEED_MM_PER_S`]).
//!
//! [`DEFAULT_PRESSURE`]: super::DEFAULT_PRESSURE
//! [`SYNTHETIC_SPEED_MM_PER_S`]: super::SYNTHETIC_SPEED_MM_PER_S

use kurbo::{BezPath, PathEl, Point};

use super::{
    check_xml, default_sample, xml_error, Budget, RawRecording, RawStroke, DEFAULT_DPI, MM_PER_IN,
};
use crate::error::{BristleError, Result};

/// Largest distance between the flattened polyline and the curve, mm.
pub const FLATTEN_TOLERANCE_MM: f64 = 0.01;

struct Found {
    path: BezPath,
    stroke_width_mm: Option<f64>,
    place: String,
}

pub(crate) fn read(bytes: &[u8], budget: &mut Budget) -> Result<RawRecording> {
    check_xml(&String::from_utf8_lossy(bytes), budget)?;
    let tree = usvg::Tree::from_data(bytes, &usvg::Options::default()).map_err(|e| match e {
        usvg::Error::ParsingFailed(xml) => {
            let text = String::from_utf8_lossy(bytes);
            xml_error(&text, &xml)
        }
        other => BristleError::input(format!("cannot read SVG: {other}")).at("root <svg>"),
    })?;
    let mm_per_px = MM_PER_IN / DEFAULT_DPI;
    let mut found = Vec::new();
    collect(tree.root(), mm_per_px, &mut found);
    let widest = found.iter().filter_map(|f| f.stroke_width_mm).fold(0.0f64, f64::max);
    let mut out = RawRecording::default();
    let size = tree.size();
    out.document_size_mm =
        Some([f64::from(size.width()) * mm_per_px, f64::from(size.height()) * mm_per_px]);
    for f in found {
        let pressure = match f.stroke_width_mm {
            Some(w) if widest > 0.0 => Some((w / widest).clamp(0.0, 1.0)),
            _ => None,
        };
        for stroke in flatten(&f, pressure) {
            budget.stroke().map_err(|e| e.at(stroke.place.clone()))?;
            budget.samples(stroke.samples.len()).map_err(|e| e.at(stroke.place.clone()))?;
            out.strokes.push(stroke);
        }
    }
    Ok(out)
}

/// One stroke per subpath of the flattened path; repeated points are merged.
fn flatten(f: &Found, pressure: Option<f64>) -> Vec<RawStroke> {
    let mut strokes: Vec<RawStroke> = Vec::new();
    kurbo::flatten(f.path.iter(), FLATTEN_TOLERANCE_MM, |el| {
        let p = match el {
            PathEl::MoveTo(p) => {
                let mut s = RawStroke::new(format!("{}, subpath {}", f.place, strokes.len() + 1));
                s.has_pressure = pressure.is_some();
                strokes.push(s);
                p
            }
            PathEl::LineTo(p) => p,
            // Back to the subpath's first point.
            PathEl::ClosePath => match strokes.last().and_then(|s| s.samples.first()) {
                Some(first) => Point::new(first.x_mm, first.y_mm),
                None => return,
            },
            _ => return,
        };
        let Some(stroke) = strokes.last_mut() else { return };
        if stroke.samples.last().map(|l| (l.x_mm, l.y_mm)) != Some((p.x, p.y)) {
            let mut sample = default_sample(p.x, p.y);
            sample.pressure = pressure.unwrap_or(sample.pressure);
            stroke.samples.push(sample);
        }
    });
    strokes
}

fn collect(group: &usvg::Group, mm_per_px: f64, out: &mut Vec<Found>) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => collect(g, mm_per_px, out),
            usvg::Node::Path(p) if p.is_visible() => {
                let t = p.abs_transform();
                let map = |pt: usvg::tiny_skia_path::Point| {
                    let (x, y) = (f64::from(pt.x), f64::from(pt.y));
                    let (sx, kx, tx) = (f64::from(t.sx), f64::from(t.kx), f64::from(t.tx));
                    let (ky, sy, ty) = (f64::from(t.ky), f64::from(t.sy), f64::from(t.ty));
                    Point::new(
                        (sx * x + kx * y + tx) * mm_per_px,
                        (ky * x + sy * y + ty) * mm_per_px,
                    )
                };
                let mut path = BezPath::new();
                use usvg::tiny_skia_path::PathSegment as Seg;
                for seg in p.data().segments() {
                    match seg {
                        Seg::MoveTo(a) => path.move_to(map(a)),
                        Seg::LineTo(a) => path.line_to(map(a)),
                        Seg::QuadTo(a, b) => path.quad_to(map(a), map(b)),
                        Seg::CubicTo(a, b, c) => path.curve_to(map(a), map(b), map(c)),
                        Seg::Close => path.close_path(),
                    }
                }
                // A stroke width scales with the transform's mean scale.
                let scale = (f64::from(t.sx * t.sy - t.kx * t.ky)).abs().sqrt();
                let stroke_width_mm =
                    p.stroke().map(|s| f64::from(s.width().get()) * scale * mm_per_px);
                let id = p.id();
                let place = if id.is_empty() {
                    format!("path {}", out.len() + 1)
                } else {
                    format!("path {} (id {id})", out.len() + 1)
                };
                out.push(Found { path, stroke_width_mm, place });
            }
            _ => {}
        }
    }
}
