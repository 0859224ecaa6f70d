//! Xournal++ documents (.xopp: gzip-compressed XML, inflated before we get here).
//!
//! Coordinates are points (1/72 in), y down, per page; pages are stacked top to bottom in one
//! document space. A stroke's `width` attribute is either one nominal width or the nominal
//! width followed by one width per segment (pressure-sensitive strokes); pressure is that
//! per-segment width over the nominal one, scaled down by the stroke's largest ratio when
//! some width exceeds the nominal. A point takes its outgoing segment's width, the last point
//! its incoming one. Eraser strokes are not ink and are skipped. Xournal++ stores no time.

use roxmltree::Node;

use super::{
    default_sample, node_line, parse_xml, utf8, Budget, RawRecording, RawStroke, MM_PER_IN,
};
use crate::error::{BristleError, Result};

const MM_PER_PT: f64 = MM_PER_IN / 72.0;

fn numbers(text: &str, what: &str, place: &str) -> Result<Vec<f64>> {
    text.split_whitespace()
        .enumerate()
        .map(|(i, s)| match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(BristleError::input(format!(
                "{what} value {} `{s}` is not a finite number",
                i + 1
            ))
            .at(place.to_string())),
        })
        .collect()
}

fn page_size(page: Node<'_, '_>, place: &str) -> Result<(f64, f64)> {
    let get =
        |a: &str| -> Result<f64> {
            let s = page.attribute(a).unwrap_or("0");
            match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
                _ => Err(BristleError::input(format!("page {a} `{s}` is not a size"))
                    .at(place.to_string())),
            }
        };
    Ok((get("width")?, get("height")?))
}

pub(crate) fn read(bytes: &[u8], budget: &mut Budget) -> Result<RawRecording> {
    let text = utf8(bytes)?;
    let doc = parse_xml(text, budget)?;
    let root = doc.root_element();
    if root.tag_name().name() != "xournal" {
        return Err(BristleError::input(format!(
            "root element is <{}>, not a Xournal++ <xournal>",
            root.tag_name().name()
        ))
        .at(format!("line {}", node_line(&doc, root))));
    }
    let mut out = RawRecording::default();
    let (mut page_top_pt, mut max_width_pt) = (0.0f64, 0.0f64);
    let mut stroke_index = 0;
    for page in root.children().filter(|n| n.has_tag_name("page")) {
        let (w, h) = page_size(page, &format!("line {}", node_line(&doc, page)))?;
        max_width_pt = max_width_pt.max(w);
        for node in page.descendants().filter(|n| n.has_tag_name("stroke")) {
            stroke_index += 1;
            let place = format!("line {}, stroke {}", node_line(&doc, node), stroke_index);
            if node.attribute("tool") == Some("eraser") {
                continue;
            }
            // Counted before the coordinates are parsed: a point is two numbers.
            let points = node.text().map_or(0, |t| t.split_ascii_whitespace().count() / 2);
            budget
                .stroke()
                .and_then(|_| budget.samples(points))
                .map_err(|e| e.at(place.clone()))?;
            out.strokes.push(stroke(node, page_top_pt, place)?);
        }
        page_top_pt += h;
    }
    if max_width_pt > 0.0 && page_top_pt > 0.0 {
        out.document_size_mm = Some([max_width_pt * MM_PER_PT, page_top_pt * MM_PER_PT]);
    }
    Ok(out)
}

fn stroke(node: Node<'_, '_>, page_top_pt: f64, place: String) -> Result<RawStroke> {
    let coords = numbers(node.text().unwrap_or(""), "coordinate", &place)?;
    if coords.len() % 2 != 0 {
        return Err(BristleError::input(format!(
            "odd number of coordinates ({}): the last point has no y",
            coords.len()
        ))
        .at(place));
    }
    let widths = numbers(node.attribute("width").unwrap_or("1"), "width", &place)?;
    let mut stroke = RawStroke::new(place.clone());
    let n = coords.len() / 2;
    let pressures = match widths.split_first() {
        Some((&nominal, segments)) if !segments.is_empty() && n > 0 => {
            if nominal <= 0.0 {
                return Err(BristleError::input(format!(
                    "nominal width {nominal} is not positive"
                ))
                .at(place));
            }
            stroke.has_pressure = true;
            let last = segments.last().copied().unwrap_or(nominal);
            let ratio: Vec<f64> = (0..n)
                .map(|i| segments.get(i.min(n.saturating_sub(2))).copied().unwrap_or(last))
                .map(|w| w.max(0.0) / nominal)
                .collect();
            let top = ratio.iter().copied().fold(1.0, f64::max);
            Some(ratio.into_iter().map(|r| r / top).collect::<Vec<_>>())
        }
        _ => None,
    };
    for (i, xy) in coords.chunks_exact(2).enumerate() {
        let mut s = default_sample(xy[0] * MM_PER_PT, (xy[1] + page_top_pt) * MM_PER_PT);
        if let Some(p) = &pressures {
            s.pressure = p[i];
        }
        stroke.samples.push(s);
    }
    Ok(stroke)
}
