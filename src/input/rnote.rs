//! Rnote documents (`.rnote`: gzip-compressed JSON, inflated before we get here):
//! `{"version": "0.9.4", "data": {"engine_snapshot": {"document": {"format": {"dpi"}},
//! "stroke_components": [...], "chrono_components": [...]}}}`.
//!
//! Every `brushstroke` is one stroke: its path's `start` element and the `end` element of each
//! segment (`lineto`, `quadbezto`, `cubbezto`; Bezier control points are not pen samples),
//! each `{"pos": [x, y], "pressure": p}`. Other strokes (shapes, text, images) are skipped, as
//! are emptied slots (`"value": null`). Strokes are taken in drawing order, by the chrono
//! counter `t` Rnote keeps beside each stroke. Positions are document pixels, converted with
//! the document format's `dpi` (96 unless the file says otherwise): 25.4/dpi mm each, y down.
//! Rnote stores no time.

use serde_json::Value;

use super::jsonish::{self, count};
use super::{default_sample, Found, RawRecording, RawStroke, DEFAULT_DPI, MM_PER_IN};
use crate::error::{BristleError, Result};

pub(crate) fn read(bytes: &[u8]) -> Result<(RawRecording, Found)> {
    let doc = jsonish::parse(bytes, "Rnote")?;
    let version = match doc.get("version") {
        Some(Value::String(v)) => v.clone(),
        Some(v) => {
            return Err(BristleError::input(format!(
                "`version` is {}, not a version string",
                jsonish::type_name(v)
            ))
            .at("top level"))
        }
        None => return Err(BristleError::input("`version` is missing").at("top level")),
    };
    let data = jsonish::object(&doc, "data", "top level")?;
    let snapshot = match data.get("engine_snapshot") {
        Some(s) => s,
        None => data,
    };
    let place = "data.engine_snapshot";
    let dpi = match snapshot.pointer("/document/format") {
        Some(format) => jsonish::num_or(format, "dpi", DEFAULT_DPI, "document.format")?,
        None => DEFAULT_DPI,
    };
    if !(dpi.is_finite() && dpi > 0.0) {
        return Err(BristleError::input(format!("dpi {dpi} is not positive")).at("document.format"));
    }
    let mm_per_unit = MM_PER_IN / dpi;
    let components = jsonish::array(snapshot, "stroke_components", place)?;
    let chrono = snapshot.get("chrono_components").and_then(Value::as_array);
    let mut order: Vec<(f64, usize)> = Vec::new();
    let mut skipped = std::collections::BTreeMap::<String, usize>::new();
    for (i, c) in components.iter().enumerate() {
        match c.get("value") {
            None | Some(Value::Null) => {}
            Some(Value::Object(v)) if v.contains_key("brushstroke") => {
                let t = chrono
                    .and_then(|ch| ch.get(i))
                    .and_then(|ch| ch.pointer("/value/t"))
                    .and_then(Value::as_f64)
                    .unwrap_or(i as f64);
                order.push((t, i));
            }
            Some(Value::Object(v)) => {
                let kind = v.keys().next().cloned().unwrap_or_else(|| "(empty)".to_string());
                *skipped.entry(kind).or_default() += 1;
            }
            Some(other) => {
                return Err(BristleError::input(format!(
                    "a stroke is an object, not {}",
                    jsonish::type_name(other)
                ))
                .at(format!("stroke_components[{i}]")))
            }
        }
    }
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = RawRecording::default();
    let mut segment_kinds = std::collections::BTreeMap::<String, usize>::new();
    for &(_, i) in &order {
        let place = format!("stroke_components[{i}] (brushstroke)");
        let path = components[i]
            .pointer("/value/brushstroke/path")
            .ok_or_else(|| BristleError::input("`path` is missing").at(place.clone()))?;
        let mut stroke = RawStroke::new(place.clone());
        stroke.has_pressure = true;
        let start = jsonish::object(path, "start", &place)?;
        stroke.samples.push(element(start, mm_per_unit, &format!("{place}, start"))?);
        for (k, seg) in jsonish::array(path, "segments", &place)?.iter().enumerate() {
            let sp = format!("{place}, segment {}", k + 1);
            let Some((kind, body)) = seg.as_object().and_then(|o| o.iter().next()) else {
                return Err(BristleError::input(format!(
                    "a segment is {{\"lineto\": {{...}}}} or similar, not {}",
                    jsonish::type_name(seg)
                ))
                .at(sp));
            };
            *segment_kinds.entry(kind.clone()).or_default() += 1;
            let end = jsonish::object(body, "end", &format!("{sp} ({kind})"))?;
            stroke.samples.push(element(end, mm_per_unit, &sp)?);
        }
        out.strokes.push(stroke);
    }
    let kinds: Vec<String> = segment_kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    let mut found = vec![
        format!("Rnote {version}: {}", count(out.strokes.len(), "brushstroke")),
        format!(
            "segments: {}; units: px at {dpi} dpi (document format)",
            if kinds.is_empty() { "none".to_string() } else { kinds.join(", ") }
        ),
    ];
    if !skipped.is_empty() {
        let s: Vec<String> = skipped.iter().map(|(k, n)| format!("{n} {k}")).collect();
        found.push(format!("skipped: {}", s.join(", ")));
    }
    Ok((out, found))
}

/// One `{"pos": [x, y], "pressure": p}` element.
fn element(e: &Value, mm_per_unit: f64, place: &str) -> Result<super::Sample> {
    let pos = jsonish::array(e, "pos", place)?;
    let coord = |i: usize| pos.get(i).and_then(Value::as_f64);
    let (Some(x), Some(y), 2) = (coord(0), coord(1), pos.len()) else {
        return Err(BristleError::input("`pos` is not [x, y]").at(place.to_string()));
    };
    let mut s = default_sample(x * mm_per_unit, y * mm_per_unit);
    s.pressure = jsonish::num(e, "pressure", place)?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    use super::super::{read_described, InputFormat};

    fn gzip(text: &str) -> Vec<u8> {
        let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        enc.write_all(text.as_bytes()).unwrap();
        enc.finish().unwrap()
    }

    const DOC: &str = r#"{"version": "0.9.4", "data": {"engine_snapshot": {
        "document": {"format": {"width": 793.701, "height": 1122.52, "dpi": 254.0}},
        "stroke_components": [
          {"value": null, "version": 0},
          {"value": {"brushstroke": {"path": {"start": {"pos": [254, 508], "pressure": 0.25},
            "segments": [{"lineto": {"end": {"pos": [508, 508], "pressure": 0.5}}},
                         {"cubbezto": {"cp1": {"pos": [0, 0], "pressure": 0},
                                       "cp2": {"pos": [0, 0], "pressure": 0},
                                       "end": {"pos": [508, 762], "pressure": 0.75}}}]}}},
           "version": 3},
          {"value": {"shapestroke": {}}, "version": 3},
          {"value": {"brushstroke": {"path": {"start": {"pos": [0, 0], "pressure": 0.1},
            "segments": []}}}, "version": 3}],
        "chrono_components": [{"value": null}, {"value": {"t": 9}}, {"value": {"t": 4}},
                              {"value": {"t": 2}}]}}}"#;

    #[test]
    fn brushstrokes_in_drawing_order_with_the_files_dpi() {
        let d = read_described(&gzip(DOC), "n.rnote", None).unwrap();
        let rec = d.recording;
        assert_eq!(rec.format, InputFormat::Rnote);
        assert_eq!(rec.strokes.len(), 2);
        // Chrono t 2 before t 9.
        assert_eq!(rec.strokes[0].samples.len(), 1);
        let s = &rec.strokes[1].samples;
        assert_eq!(s.len(), 3, "control points are not samples");
        assert!((s[0].x_mm - 25.4).abs() < 1e-12 && (s[2].y_mm - 76.2).abs() < 1e-12);
        assert_eq!((s[0].pressure, s[2].pressure), (0.25, 0.75));
        assert!(rec.channels.pressure && !rec.channels.time);
        assert_eq!(d.found[0], "Rnote 0.9.4: 2 brushstrokes");
        assert_eq!(d.found[2], "skipped: 1 shapestroke");
    }

    #[test]
    fn bad_documents_are_placed() {
        let bad = DOC.replace("[508, 762]", "[508]");
        let e = read_described(&gzip(&bad), "n.rnote", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "n.rnote: stroke_components[1] (brushstroke), segment 2: `pos` is not [x, y]"
        );
        let bad = DOC.replace("\"pressure\": 0.5", "\"pressure\": \"hard\"");
        let e = read_described(&gzip(&bad), "n.rnote", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "n.rnote: stroke_components[1] (brushstroke), segment 1: `pressure` is a string, not a number"
        );
        let mut cut = gzip(DOC);
        cut.truncate(cut.len() / 2);
        let e = read_described(&cut, "n.rnote", None).unwrap_err();
        assert!(e.to_string().starts_with("n.rnote: gzip stream: corrupt gzip data"), "{e}");
    }
}
