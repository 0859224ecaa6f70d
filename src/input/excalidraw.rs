//! Excalidraw scenes (`.excalidraw`, `"type": "excalidraw"`, also clipboard payloads) and
//! libraries (`.excalidrawlib`: v2 `libraryItems[].elements`, v1 `library[][]`): every
//! `freedraw` element is one stroke, in file (z-) order; other element types and deleted
//! elements (`isDeleted: true`) are skipped.
//!
//! A freedraw element's `points` are `[dx, dy]` relative to its `x, y`, in scene units (CSS
//! px at zoom 1, taken at [`DEFAULT_DPI`]: 25.4/96 mm each), y down; `angle` (rad, clockwise
//! on screen) turns them about the centre of the points' bounding box, as Excalidraw renders
//! it. `pressures` runs parallel to `points` and is used when `simulatePressure` is false
//! (missing entries are 0.5, as Excalidraw's own loader has them); with
//! `simulatePressure: true` (a mouse) pressure is defaulted. Excalidraw stores no time.

use serde_json::Value;

use super::jsonish::{self, count};
use super::{default_sample, Found, RawRecording, RawStroke, DEFAULT_DPI, MM_PER_IN};
use crate::error::{BristleError, Result};

const MM_PER_PX: f64 = MM_PER_IN / DEFAULT_DPI;

#[derive(Default)]
struct Tally {
    freedraw: usize,
    with_pressure: usize,
    rotated: usize,
    deleted: usize,
    other: std::collections::BTreeMap<String, usize>,
}

pub(crate) fn read(bytes: &[u8]) -> Result<(RawRecording, Found)> {
    let doc = jsonish::parse(bytes, "Excalidraw")?;
    let kind = jsonish::str_of(&doc, "type").unwrap_or("");
    let mut out = RawRecording::default();
    let mut tally = Tally::default();
    let container = if doc.get("libraryItems").is_some() || doc.get("library").is_some() {
        // parseLibraryJSON reads `libraryItems || library`.
        let (key, v1) = match doc.get("libraryItems") {
            Some(v) if !v.is_null() => ("libraryItems", false),
            _ => ("library", true),
        };
        let items = jsonish::array(&doc, key, "top level")?;
        for (i, item) in items.iter().enumerate() {
            let place = format!("library item {}", i + 1);
            let elements = if v1 {
                item.as_array().ok_or_else(|| {
                    BristleError::input(format!(
                        "a v1 library item is an array of elements, not {}",
                        jsonish::type_name(item)
                    ))
                    .at(place.clone())
                })?
            } else {
                jsonish::array(item, "elements", &place)?
            };
            elements_of(elements, &format!("{place}, "), &mut out, &mut tally)?;
        }
        let version =
            doc.get("version").and_then(Value::as_f64).unwrap_or(if v1 { 1.0 } else { 2.0 });
        format!("library v{version} ({})", count(items.len(), "item"))
    } else {
        if !kind.starts_with("excalidraw") && doc.get("elements").is_none() {
            return Err(BristleError::input(
                "neither `\"type\": \"excalidraw\"` nor `elements`: not an Excalidraw scene",
            )
            .at("top level"));
        }
        if !kind.is_empty() && !kind.starts_with("excalidraw") {
            return Err(BristleError::input(format!(
                "`type` is \"{kind}\", not an Excalidraw scene or library"
            ))
            .at("top level"));
        }
        let elements = match doc.get("elements") {
            None | Some(Value::Null) => &[][..],
            Some(_) => jsonish::array(&doc, "elements", "top level")?.as_slice(),
        };
        elements_of(elements, "", &mut out, &mut tally)?;
        format!("scene ({})", count(elements.len(), "element"))
    };
    let mut found = vec![format!(
        "{container}: {}, {} with pen pressures, {} rotated",
        count(tally.freedraw, "freedraw element"),
        tally.with_pressure,
        tally.rotated
    )];
    if tally.deleted > 0 || !tally.other.is_empty() {
        let other: Vec<String> = tally.other.iter().map(|(k, n)| format!("{n} {k}")).collect();
        let other = if other.is_empty() { "none".to_string() } else { other.join(", ") };
        found.push(format!("skipped: {} deleted; other types: {other}", tally.deleted));
    }
    found.push("scene units: px at 96 dpi".to_string());
    Ok((out, found))
}

fn elements_of(
    elements: &[Value],
    prefix: &str,
    out: &mut RawRecording,
    tally: &mut Tally,
) -> Result<()> {
    for (i, e) in elements.iter().enumerate() {
        let id = jsonish::str_of(e, "id");
        let place = match id {
            Some(id) => format!("{prefix}element {} (id {id})", i + 1),
            None => format!("{prefix}element {}", i + 1),
        };
        if !e.is_object() {
            return Err(BristleError::input(format!(
                "an element is an object, not {}",
                jsonish::type_name(e)
            ))
            .at(place));
        }
        if jsonish::bool_or(e, "isDeleted", false, &place)? {
            tally.deleted += 1;
            continue;
        }
        let kind = jsonish::str_of(e, "type").unwrap_or("(no type)");
        if kind != "freedraw" {
            *tally.other.entry(kind.to_string()).or_default() += 1;
            continue;
        }
        tally.freedraw += 1;
        let stroke = freedraw(e, &place)?;
        tally.with_pressure += usize::from(stroke.has_pressure);
        tally.rotated += usize::from(jsonish::num_or(e, "angle", 0.0, &place)? != 0.0);
        out.strokes.push(stroke);
    }
    Ok(())
}

fn freedraw(e: &Value, place: &str) -> Result<RawStroke> {
    let x = jsonish::num(e, "x", place)?;
    let y = jsonish::num(e, "y", place)?;
    let angle = jsonish::num_or(e, "angle", 0.0, place)?;
    let simulate = jsonish::bool_or(e, "simulatePressure", false, place)?;
    let points = jsonish::array(e, "points", place)?;
    let pressures = match e.get("pressures") {
        None | Some(Value::Null) => &[][..],
        Some(_) => jsonish::array(e, "pressures", place)?.as_slice(),
    };
    let mut local = Vec::with_capacity(points.len());
    for (k, p) in points.iter().enumerate() {
        let pp = || format!("{place}, point {}", k + 1);
        let pair = p.as_array().filter(|a| a.len() >= 2).ok_or_else(|| {
            BristleError::input(format!("a point is [dx, dy], not {}", jsonish::type_name(p)))
                .at(pp())
        })?;
        let coord = |v: &Value, what: &str| {
            v.as_f64().ok_or_else(|| {
                BristleError::input(format!("{what} is {}, not a number", jsonish::type_name(v)))
                    .at(pp())
            })
        };
        local.push((coord(&pair[0], "dx")?, coord(&pair[1], "dy")?));
    }
    let mut stroke = RawStroke::new(place.to_string());
    stroke.has_pressure = !simulate && !pressures.is_empty();
    // Rotation about the centre of the points' bounding box (getFreeDrawElementAbsoluteCoords).
    let (mut lo, mut hi) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    for &(px, py) in &local {
        lo = (lo.0.min(px), lo.1.min(py));
        hi = (hi.0.max(px), hi.1.max(py));
    }
    let (cx, cy) = (x + (lo.0 + hi.0) / 2.0, y + (lo.1 + hi.1) / 2.0);
    let (sin, cos) = angle.sin_cos();
    for (k, &(px, py)) in local.iter().enumerate() {
        let (ax, ay) = (x + px, y + py);
        let (sx, sy) = if angle == 0.0 {
            (ax, ay)
        } else {
            (cx + (ax - cx) * cos - (ay - cy) * sin, cy + (ax - cx) * sin + (ay - cy) * cos)
        };
        let mut s = default_sample(sx * MM_PER_PX, sy * MM_PER_PX);
        if stroke.has_pressure {
            if let Some(p) = pressures.get(k) {
                s.pressure = p.as_f64().ok_or_else(|| {
                    BristleError::input(format!(
                        "pressure is {}, not a number",
                        jsonish::type_name(p)
                    ))
                    .at(format!("{place}, point {}", k + 1))
                })?;
            }
        }
        stroke.samples.push(s);
    }
    Ok(stroke)
}

#[cfg(test)]
mod tests {
    use super::super::{read_described, InputFormat};

    const MM: f64 = 25.4 / 96.0;

    /// The worked example of shared/formats/excalidraw section 3.5.
    const EXAMPLE: &str = r#"{"type": "excalidraw", "version": 2, "elements": [
        {"id": "gone", "type": "freedraw", "isDeleted": true, "x": 0, "y": 0, "points": [[0, 0]]},
        {"id": "r", "type": "rectangle", "x": 0, "y": 0},
        {"id": "f1", "type": "freedraw", "x": 100, "y": 50, "angle": 0.5,
         "points": [[0, 0], [10, -4], [30, 8]], "pressures": [0.31, 0.52, 0.47],
         "simulatePressure": false}]}"#;

    #[test]
    fn rotation_about_the_points_centre() {
        let d = read_described(EXAMPLE.as_bytes(), "a.excalidraw", None).unwrap();
        let rec = d.recording;
        assert_eq!(rec.format, InputFormat::Excalidraw);
        assert_eq!(rec.strokes.len(), 1);
        let s = &rec.strokes[0].samples;
        // [10, -4] is (110, 46) unrotated; 0.5 rad about (115, 52).
        let (c, n) = (0.5f64.cos(), 0.5f64.sin());
        let (ex, ey) = (115.0 + (-5.0) * c - (-6.0) * n, 52.0 + (-5.0) * n + (-6.0) * c);
        assert!((s[1].x_mm - ex * MM).abs() < 1e-12 && (s[1].y_mm - ey * MM).abs() < 1e-12);
        assert!((ex - 113.49).abs() < 0.01 && (ey - 44.34).abs() < 0.01);
        assert_eq!((s[0].pressure, s[2].pressure), (0.31, 0.47));
        assert!(rec.channels.pressure && !rec.channels.time);
        assert_eq!(
            d.found[0],
            "scene (3 elements): 1 freedraw element, 1 with pen pressures, 1 rotated"
        );
        assert_eq!(d.found[1], "skipped: 1 deleted; other types: 1 rectangle");
    }

    #[test]
    fn libraries_v1_and_v2_and_mouse_strokes() {
        let v1 = r#"{"type": "excalidrawlib", "version": 1, "library": [[
            {"type": "freedraw", "x": 96, "y": 0, "points": [[0, 0], [96, 0, 0.5]],
             "simulatePressure": true, "pressures": []}]]}"#;
        let rec = read_described(v1.as_bytes(), "l.excalidrawlib", None).unwrap().recording;
        let s = &rec.strokes[0].samples;
        assert!((s[0].x_mm - 25.4).abs() < 1e-12 && (s[1].x_mm - 50.8).abs() < 1e-12);
        assert!(!rec.channels.pressure);
        let v2 = r#"{"type": "excalidrawlib", "version": 2, "libraryItems": [
            {"id": "a", "elements": [{"type": "freedraw", "x": 0, "y": 0, "points": [[0, 0], [1, 1]],
              "pressures": [0.2], "simulatePressure": false}]}]}"#;
        let rec = read_described(v2.as_bytes(), "l.excalidrawlib", None).unwrap().recording;
        // A pressure missing at the end is 0.5, as Excalidraw restores it.
        assert_eq!(rec.strokes[0].samples[1].pressure, 0.5);
    }

    #[test]
    fn bad_elements_are_placed() {
        let bad = r#"{"type": "excalidraw", "elements": [{"type": "text"},
            {"id": "q", "type": "freedraw", "x": 0, "y": 0, "points": [[0, 0], [1, "a"]]}]}"#;
        let err = read_described(bad.as_bytes(), "b.excalidraw", None).unwrap_err();
        assert_eq!(
            err.to_string(),
            "b.excalidraw: element 2 (id q), point 2: dy is a string, not a number"
        );
        let bad =
            r#"{"type": "excalidraw", "elements": [{"type": "freedraw", "y": 0, "points": []}]}"#;
        let err = read_described(bad.as_bytes(), "b.excalidraw", None).unwrap_err();
        assert_eq!(err.to_string(), "b.excalidraw: element 1: `x` is missing");
    }
}
