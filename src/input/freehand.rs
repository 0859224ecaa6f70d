//! perfect-freehand point arrays: the input of its `getStroke`, as apps and its own tests keep
//! them. Three layouts:
//! - `[[x, y, pressure?], ...]`: one stroke; a fourth value, where present, is the time in ms
//!   (perfect-freehand's test captures record it there);
//! - `[{"x": .., "y": .., "pressure": ..?}, ...]`: one stroke;
//! - `{"name": [points...], ...}`: named captures (perfect-freehand's `inputs.json`), one
//!   stroke per name in file order.
//!
//! Coordinates are screen pixels, taken at [`DEFAULT_DPI`] (25.4/96 mm each); y points down.
//! Pressure is 0..1 where given (perfect-freehand's default for a missing one is 0.5, as is
//! ours); a capture counts as having pressure or time only when every point gives it.

use serde_json::Value;

use super::jsonish::{self, count, OrderedObject};
use super::{default_sample, Found, RawRecording, RawStroke, DEFAULT_DPI, MM_PER_IN};
use crate::error::{BristleError, Result};

const MM_PER_PX: f64 = MM_PER_IN / DEFAULT_DPI;

pub(crate) fn read(bytes: &[u8]) -> Result<(RawRecording, Found)> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let trimmed =
        bytes.iter().position(|b| !b.is_ascii_whitespace()).map_or(&[][..], |i| &bytes[i..]);
    let captures: Vec<(Option<String>, Value)> = if trimmed.first() == Some(&b'{') {
        let obj: OrderedObject = serde_json::from_slice(bytes)
            .map_err(|e| jsonish::syntax_error(&e, "perfect-freehand"))?;
        obj.0.into_iter().map(|(k, v)| (Some(k), v)).collect()
    } else {
        vec![(None, jsonish::parse(bytes, "perfect-freehand")?)]
    };
    let mut out = RawRecording::default();
    let mut found = Vec::new();
    let (mut with_pressure, mut with_time) = (0, 0);
    for (name, points) in &captures {
        let place = match name {
            Some(n) => format!("capture `{n}`"),
            None => "top level".to_string(),
        };
        let stroke = capture(points, &place)?;
        with_pressure += usize::from(stroke.has_pressure);
        with_time += usize::from(stroke.has_time);
        out.strokes.push(stroke);
    }
    if captures.len() == 1 && captures[0].0.is_none() {
        found.push(format!("one point array of {}", count(out.strokes[0].samples.len(), "point")));
    } else {
        let names: Vec<String> = captures
            .iter()
            .zip(&out.strokes)
            .map(|((n, _), s)| format!("{} ({})", n.as_deref().unwrap_or(""), s.samples.len()))
            .collect();
        found.push(format!("{}: {}", count(captures.len(), "named capture"), names.join(", ")));
    }
    found.push(format!(
        "pressure in {with_pressure} of {}, time (4th value, ms) in {with_time}; px at 96 dpi",
        count(out.strokes.len(), "stroke")
    ));
    Ok((out, found))
}

/// One point array as a stroke.
fn capture(points: &Value, place: &str) -> Result<RawStroke> {
    let Some(points) = points.as_array() else {
        return Err(BristleError::input(format!(
            "a capture is an array of points, not {}",
            jsonish::type_name(points)
        ))
        .at(place.to_string()));
    };
    let mut stroke = RawStroke::new(place.to_string());
    stroke.has_pressure = !points.is_empty();
    stroke.has_time = !points.is_empty();
    let mut parsed = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        let place = format!("{place}, point {}", i + 1);
        let (x, y, pressure, t_ms) = point(p, &place)?;
        stroke.has_pressure &= pressure.is_some();
        stroke.has_time &= t_ms.is_some();
        parsed.push((x, y, pressure, t_ms));
    }
    for (x, y, pressure, t_ms) in parsed {
        let mut s = default_sample(x * MM_PER_PX, y * MM_PER_PX);
        if stroke.has_pressure {
            s.pressure = pressure.unwrap_or(s.pressure);
        }
        if stroke.has_time {
            s.t_s = t_ms.unwrap_or(0.0) / 1000.0;
        }
        stroke.samples.push(s);
    }
    Ok(stroke)
}

type Point = (f64, f64, Option<f64>, Option<f64>);

fn point(p: &Value, place: &str) -> Result<Point> {
    let bad = |m: String| BristleError::input(m).at(place.to_string());
    match p {
        Value::Array(values) => {
            if !(2..=4).contains(&values.len()) {
                return Err(bad(format!(
                    "a point is [x, y, pressure?, time_ms?], not {} values",
                    values.len()
                )));
            }
            let mut v = [None; 4];
            for (i, value) in values.iter().enumerate() {
                v[i] = Some(value.as_f64().ok_or_else(|| {
                    bad(format!("value {} is {}, not a number", i + 1, jsonish::type_name(value)))
                })?);
            }
            Ok((v[0].unwrap_or(0.0), v[1].unwrap_or(0.0), v[2], v[3]))
        }
        Value::Object(_) => {
            let x = jsonish::num(p, "x", place)?;
            let y = jsonish::num(p, "y", place)?;
            let pressure = match p.get("pressure") {
                None | Some(Value::Null) => None,
                Some(_) => Some(jsonish::num(p, "pressure", place)?),
            };
            Ok((x, y, pressure, None))
        }
        other => Err(bad(format!(
            "a point is [x, y, pressure?] or {{x, y, pressure?}}, not {}",
            jsonish::type_name(other)
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::super::{read_described, InputFormat};

    const MM: f64 = 25.4 / 96.0;

    #[test]
    fn arrays_objects_and_named_captures() {
        let d = read_described(b"[[96, 0, 0.25], [192, 96, 0.75]]", "p.json", None).unwrap();
        let rec = d.recording;
        assert_eq!(rec.format, InputFormat::Freehand);
        let s = &rec.strokes[0].samples;
        assert_eq!(s.len(), 2);
        assert!((s[0].x_mm - 25.4).abs() < 1e-12 && (s[1].y_mm - 25.4).abs() < 1e-12);
        assert_eq!((s[0].pressure, s[1].pressure), (0.25, 0.75));
        assert!(rec.channels.pressure && !rec.channels.time);

        let rec = read_described(br#"[{"x": 1, "y": 2}, {"x": 3, "y": 4}]"#, "p.json", None)
            .unwrap()
            .recording;
        assert_eq!(rec.format, InputFormat::Freehand);
        assert!((rec.strokes[0].samples[1].x_mm - 3.0 * MM).abs() < 1e-12);
        assert!(!rec.channels.pressure);

        let data = br#"{"zeta": [[0, 0, 0.5, 0], [10, 0, 0.5, 20]], "alpha": [[5, 5]]}"#;
        let d = read_described(data, "inputs.json", None).unwrap();
        assert_eq!(d.recording.strokes.len(), 2);
        // File order, not sorted: "zeta" first.
        assert_eq!(d.recording.strokes[0].samples[1].t_s, 0.02);
        assert!((d.recording.strokes[1].samples[0].x_mm - 5.0 * MM).abs() < 1e-12);
        assert_eq!(d.found[0], "2 named captures: zeta (2), alpha (1)");
    }

    #[test]
    fn bad_points_are_placed() {
        let err = read_described(br#"{"a": [[1, 2], [1]]}"#, "p.json", None).unwrap_err();
        assert_eq!(
            err.to_string(),
            "p.json: capture `a`, point 2: a point is [x, y, pressure?, time_ms?], not 1 values"
        );
        let err = read_described(br#"[[1, 2], [1, "y"]]"#, "p.json", None).unwrap_err();
        assert_eq!(
            err.to_string(),
            "p.json: top level, point 2: value 2 is a string, not a number"
        );
        let err = read_described(br#"[{"x": 1}]"#, "p.json", None).unwrap_err();
        assert_eq!(err.to_string(), "p.json: top level, point 1: `y` is missing");
        let deep = format!("{}{}", "[".repeat(20_000), "]".repeat(20_000));
        let err = read_described(deep.as_bytes(), "p.json", None).unwrap_err();
        assert!(err.to_string().contains("recursion limit exceeded"), "{err}");
    }
}
