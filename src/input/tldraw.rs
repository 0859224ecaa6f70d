//! tldraw documents (`.tldr` files, store and editor snapshots, and tldraw v1 files): every
//! `draw` and `highlight` shape is one stroke (its segments joined), in record order.
//!
//! Point encodings (shared/formats/tldraw, section 3), chosen by the JSON type of the field and
//! the file's `com.tldraw.shape.draw` / `.highlight` schema sequence:
//! - `points: [{x, y, z?}]` (draw props 0..2): plain JSON, a missing z is 0.5;
//! - `points: "<base64>"`: absolute little-endian Float16 x, y, z triples (pre-release data);
//! - `path: "<base64>"` (draw 3..5, highlight 2..4): a Float32 first point, then Float16
//!   deltas, 3D, or 2D with `dim: 2` (z = 0.5);
//! - `path` at draw 6 / highlight 5 and later (the "predictive" encoding of tldraw's main
//!   branch; the step number is not in any release, so it is our reading): 5-bit varints
//!   written straight as base64 characters, zigzag residuals of a constant-velocity
//!   prediction on a 0.01 grid.
//!
//! Points are in shape space: multiplied by `props.scaleX/scaleY`, turned by `rotation` (rad)
//! about the shape's origin `x, y`, then through each parent shape (group, frame) up to the
//! page. Units are tldraw's page units, CSS px at [`DEFAULT_DPI`] (25.4/96 mm each), y down.
//! `z` is pressure only where `props.isPen` is true (tldraw's renderer ignores it otherwise);
//! z above 1 (tldraw 5 records 1.25 x the pen's pressure) is clipped to 1. No time is stored.
//! tldraw v1 files (`document.version`): `draw` shapes with `point` and `points: [[x, y, p?]]`
//! relative to it, `rotation` about the centre of the points' bounds.

use std::collections::HashMap;

use base64::Engine;
use serde_json::Value;

use super::jsonish::{self, count};
use super::{default_sample, Found, RawRecording, RawStroke, DEFAULT_DPI, MM_PER_IN};
use crate::error::{BristleError, Result};

const MM_PER_PX: f64 = MM_PER_IN / DEFAULT_DPI;
/// Deepest chain of parent shapes followed up to the page.
const MAX_PARENT_DEPTH: usize = 100;

/// How one segment's points were stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Encoding {
    JsonPoints,
    Float16Points,
    DeltaPath3,
    DeltaPath2,
    Predictive,
}

impl Encoding {
    fn name(self) -> &'static str {
        match self {
            Encoding::JsonPoints => "JSON points",
            Encoding::Float16Points => "base64 Float16 points",
            Encoding::DeltaPath3 => "Float32+Float16-delta path (3D)",
            Encoding::DeltaPath2 => "Float32+Float16-delta path (2D)",
            Encoding::Predictive => "predictive varint path",
        }
    }
}

/// Schema sequence numbers of the draw and highlight shape props.
struct Schema {
    draw: Option<u64>,
    highlight: Option<u64>,
}

impl Schema {
    fn of(doc: &Value) -> Schema {
        let schema = doc.get("schema").or_else(|| doc.pointer("/document/schema"));
        let seq = |name: &str, sub: &str| {
            schema.and_then(|s| {
                s.pointer(&format!("/sequences/com.tldraw.shape.{name}"))
                    .or_else(|| s.pointer(&format!("/recordVersions/shape/subTypeVersions/{sub}")))
                    .and_then(Value::as_u64)
            })
        };
        Schema { draw: seq("draw", "draw"), highlight: seq("highlight", "highlight") }
    }

    /// Whether `path` strings of this shape type use the predictive encoding.
    fn predictive(&self, highlight: bool) -> bool {
        if highlight {
            self.highlight.is_some_and(|v| v >= 5)
        } else {
            self.draw.is_some_and(|v| v >= 6)
        }
    }
}

#[derive(Default)]
struct Tally {
    draw: usize,
    highlight: usize,
    pen: usize,
    nested: usize,
    encodings: std::collections::BTreeMap<Encoding, usize>,
    clipped: usize,
}

pub(crate) fn read(bytes: &[u8]) -> Result<(RawRecording, Found)> {
    let doc = jsonish::parse(bytes, "tldraw")?;
    if let Some(v) =
        doc.pointer("/document/version").filter(|_| doc.pointer("/document/pages").is_some())
    {
        return read_v1(&doc, v.as_f64().unwrap_or(0.0));
    }
    if let Some(v) = doc.get("tldrawFileFormatVersion").and_then(Value::as_u64) {
        if v > 1 {
            return Err(BristleError::input(format!(
                "tldrawFileFormatVersion {v} is newer than the known 1"
            ))
            .at("top level"));
        }
    }
    let records: Vec<&Value> = if let Some(r) = doc.get("records") {
        let r = r.as_array().ok_or_else(|| {
            BristleError::input(format!("`records` is {}, not an array", jsonish::type_name(r)))
                .at("top level")
        })?;
        r.iter().collect()
    } else {
        let store = doc.get("store").or_else(|| doc.pointer("/document/store"));
        match store.and_then(Value::as_object) {
            Some(m) => {
                // A store is keyed by id, which says nothing of order: take the fractional
                // `index` (tldraw's z-order among siblings, ordered as plain strings).
                let mut v: Vec<&Value> = m.values().collect();
                v.sort_by(|a, b| jsonish::str_of(a, "index").cmp(&jsonish::str_of(b, "index")));
                v
            }
            None => {
                return Err(BristleError::input(
                    "no `records` array nor `store` object: not a tldraw document",
                )
                .at("top level"))
            }
        }
    };
    let schema = Schema::of(&doc);
    let by_id: HashMap<&str, &Value> =
        records.iter().filter_map(|r| jsonish::str_of(r, "id").map(|id| (id, *r))).collect();
    let pages = records.iter().filter(|r| jsonish::str_of(r, "typeName") == Some("page")).count();
    let mut out = RawRecording::default();
    let mut tally = Tally::default();
    for (i, r) in records.iter().enumerate() {
        if jsonish::str_of(r, "typeName") != Some("shape") {
            continue;
        }
        let kind = jsonish::str_of(r, "type");
        if kind != Some("draw") && kind != Some("highlight") {
            continue;
        }
        let highlight = kind == Some("highlight");
        let place = match jsonish::str_of(r, "id") {
            Some(id) => format!("shape {id}"),
            None => format!("record {}", i + 1),
        };
        let stroke = shape(r, &schema, highlight, &by_id, &place, &mut tally)?;
        if highlight {
            tally.highlight += 1;
        } else {
            tally.draw += 1;
        }
        out.strokes.push(stroke);
    }
    let encodings: Vec<String> =
        tally.encodings.iter().map(|(e, n)| format!("{} x{n}", e.name())).collect();
    let seq = |v: Option<u64>| v.map_or("?".to_string(), |v| v.to_string());
    let mut found = vec![
        format!(
            "{}, {} ({} with isPen) on {}",
            count(tally.draw, "draw shape"),
            count(tally.highlight, "highlight shape"),
            tally.pen,
            count(pages, "page")
        ),
        format!(
            "segment encodings: {}; schema draw {}, highlight {}",
            if encodings.is_empty() { "none".to_string() } else { encodings.join(", ") },
            seq(schema.draw),
            seq(schema.highlight)
        ),
    ];
    if tally.nested > 0 {
        found.push(format!("{} inside groups or frames", count(tally.nested, "shape")));
    }
    if tally.clipped > 0 {
        found.push(format!(
            "{} with z above 1 clipped to pressure 1",
            count(tally.clipped, "point")
        ));
    }
    found.push("page units: px at 96 dpi".to_string());
    Ok((out, found))
}

/// A 2D rigid transform: rotation `r` then translation `(x, y)`.
#[derive(Clone, Copy)]
struct Frame {
    x: f64,
    y: f64,
    sin: f64,
    cos: f64,
}

impl Frame {
    fn of(r: &Value, place: &str) -> Result<Frame> {
        let rotation = jsonish::num_or(r, "rotation", 0.0, place)?;
        let (sin, cos) = rotation.sin_cos();
        Ok(Frame {
            x: jsonish::num_or(r, "x", 0.0, place)?,
            y: jsonish::num_or(r, "y", 0.0, place)?,
            sin,
            cos,
        })
    }
    fn apply(&self, (px, py): (f64, f64)) -> (f64, f64) {
        (self.x + self.cos * px - self.sin * py, self.y + self.sin * px + self.cos * py)
    }
}

fn shape(
    r: &Value,
    schema: &Schema,
    highlight: bool,
    by_id: &HashMap<&str, &Value>,
    place: &str,
    tally: &mut Tally,
) -> Result<RawStroke> {
    let props = jsonish::object(r, "props", place)?;
    let is_pen = jsonish::bool_or(props, "isPen", false, place)?;
    let scale_x = jsonish::num_or(props, "scaleX", 1.0, place)?;
    let scale_y = jsonish::num_or(props, "scaleY", 1.0, place)?;
    // The chain of frames from the shape up to its page.
    let mut frames = vec![Frame::of(r, place)?];
    let mut parent = jsonish::str_of(r, "parentId");
    while let Some(pid) = parent.filter(|p| p.starts_with("shape:")) {
        if frames.len() > MAX_PARENT_DEPTH {
            return Err(BristleError::input(format!(
                "parent shapes nested more than {MAX_PARENT_DEPTH} deep (or in a loop)"
            ))
            .at(place.to_string()));
        }
        let Some(p) = by_id.get(pid) else {
            return Err(BristleError::input(format!("parent `{pid}` is not in the file"))
                .at(place.to_string()));
        };
        frames.push(Frame::of(p, &format!("shape {pid}"))?);
        parent = jsonish::str_of(p, "parentId");
    }
    if frames.len() > 1 {
        tally.nested += 1;
    }
    let segments = jsonish::array(props, "segments", place)?;
    let mut points: Vec<[f64; 3]> = Vec::new();
    for (k, seg) in segments.iter().enumerate() {
        let sp = format!("{place}, segment {}", k + 1);
        let (decoded, enc) = segment(seg, schema.predictive(highlight), &sp)?;
        *tally.encodings.entry(enc).or_default() += 1;
        for (j, p) in decoded.into_iter().enumerate() {
            // Consecutive segments share their joining point.
            if j == 0 && k > 0 && points.last() == Some(&p) {
                continue;
            }
            points.push(p);
        }
    }
    let mut stroke = RawStroke::new(place.to_string());
    stroke.has_pressure = is_pen;
    tally.pen += usize::from(is_pen);
    for [px, py, z] in points {
        let mut q = (px * scale_x, py * scale_y);
        for f in &frames {
            q = f.apply(q);
        }
        let mut s = default_sample(q.0 * MM_PER_PX, q.1 * MM_PER_PX);
        if is_pen {
            if z > 1.0 {
                tally.clipped += 1;
            }
            s.pressure = z.min(1.0);
        }
        stroke.samples.push(s);
    }
    Ok(stroke)
}

/// One segment's points as (x, y, z), and how they were stored.
fn segment(seg: &Value, predictive: bool, place: &str) -> Result<(Vec<[f64; 3]>, Encoding)> {
    let bad = |m: String| BristleError::input(m).at(place.to_string());
    let dim = jsonish::num_or(seg, "dim", 3.0, place)?;
    let dim = match dim {
        2.0 => 2,
        3.0 => 3,
        d => return Err(bad(format!("`dim` is {d}, not 2 or 3"))),
    };
    match (seg.get("points"), seg.get("path")) {
        (Some(Value::Array(points)), _) => {
            let mut out = Vec::with_capacity(points.len());
            for (i, p) in points.iter().enumerate() {
                let pp = format!("{place}, point {}", i + 1);
                out.push([
                    jsonish::num(p, "x", &pp)?,
                    jsonish::num(p, "y", &pp)?,
                    jsonish::num_or(p, "z", 0.5, &pp)?,
                ]);
            }
            Ok((out, Encoding::JsonPoints))
        }
        (Some(Value::String(s)), _) => Ok((float16_points(s, place)?, Encoding::Float16Points)),
        (_, Some(Value::String(s))) if predictive => {
            Ok((predictive_path(s, dim, place)?, Encoding::Predictive))
        }
        (_, Some(Value::String(s))) => {
            let enc = if dim == 2 { Encoding::DeltaPath2 } else { Encoding::DeltaPath3 };
            Ok((delta_path(s, dim, place)?, enc))
        }
        (Some(v), _) | (None, Some(v)) => Err(bad(format!(
            "segment points are {}, not an array or a base64 string",
            jsonish::type_name(v)
        ))),
        (None, None) => Err(bad("segment has neither `points` nor `path`".to_string())),
    }
}

fn base64_bytes(s: &str, place: &str) -> Result<Vec<u8>> {
    let engine = base64::engine::GeneralPurpose::new(
        &base64::alphabet::STANDARD,
        base64::engine::GeneralPurposeConfig::new()
            .with_decode_padding_mode(base64::engine::DecodePaddingMode::Indifferent),
    );
    engine.decode(s).map_err(|e| {
        BristleError::input(format!("bad base64 ({} characters): {e}", s.len()))
            .at(place.to_string())
    })
}

fn f16_at(b: &[u8], i: usize) -> f64 {
    half::f16::from_bits(u16::from_le_bytes([b[i], b[i + 1]])).to_f64()
}

fn f32_at(b: &[u8], i: usize) -> f64 {
    f64::from(f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]))
}

fn finite(p: [f64; 3], i: usize, what: &str, place: &str) -> Result<[f64; 3]> {
    for (v, axis) in p.iter().zip(["x", "y", "z"]) {
        if !v.is_finite() {
            return Err(BristleError::input(format!("{what} {axis} is {v}, not a finite number"))
                .at(format!("{place}, point {}", i + 1)));
        }
    }
    Ok(p)
}

/// Absolute Float16 x, y, z triples.
fn float16_points(s: &str, place: &str) -> Result<Vec<[f64; 3]>> {
    let b = base64_bytes(s, place)?;
    if !b.len().is_multiple_of(6) {
        return Err(BristleError::input(format!(
            "{} bytes of base64 points: not a whole number of 6-byte Float16 triples",
            b.len()
        ))
        .at(place.to_string()));
    }
    (0..b.len() / 6)
        .map(|i| {
            let p = [f16_at(&b, 6 * i), f16_at(&b, 6 * i + 2), f16_at(&b, 6 * i + 4)];
            finite(p, i, "Float16", place)
        })
        .collect()
}

/// A Float32 first point, then Float16 deltas; `dim` 2 leaves z out (0.5).
fn delta_path(s: &str, dim: usize, place: &str) -> Result<Vec<[f64; 3]>> {
    let b = base64_bytes(s, place)?;
    if b.is_empty() {
        return Ok(Vec::new());
    }
    let (head, step) = (4 * dim, 2 * dim);
    if b.len() < head || !(b.len() - head).is_multiple_of(step) {
        return Err(BristleError::input(format!(
            "{} bytes of path: not a {head}-byte Float32 point and {step}-byte Float16 deltas",
            b.len()
        ))
        .at(place.to_string()));
    }
    let z0 = if dim == 3 { f32_at(&b, 8) } else { 0.5 };
    let mut p = finite([f32_at(&b, 0), f32_at(&b, 4), z0], 0, "Float32", place)?;
    let mut out = vec![p];
    for (i, at) in (head..b.len()).step_by(step).enumerate() {
        let dz = if dim == 3 { f16_at(&b, at + 4) } else { 0.0 };
        let d = finite([f16_at(&b, at), f16_at(&b, at + 2), dz], i + 1, "Float16 delta", place)?;
        p = [p[0] + d[0], p[1] + d[1], p[2] + d[2]];
        out.push(p);
    }
    Ok(out)
}

/// The predictive residual varint encoding (shared/formats/tldraw section 3.5).
fn predictive_path(s: &str, dim: usize, place: &str) -> Result<Vec<[f64; 3]>> {
    let bad = |m: String| BristleError::input(m).at(place.to_string());
    let mut values: Vec<i64> = Vec::new();
    let (mut acc, mut shift) = (0u64, 0u32);
    for (i, c) in s.bytes().enumerate() {
        let index = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => {
                return Err(bad(format!(
                    "character {} `{}` is not in the base64 alphabet",
                    i + 1,
                    char::from(c).escape_default()
                )))
            }
        };
        if shift > 55 {
            return Err(bad(format!("varint ending at character {} is too long", i + 1)));
        }
        acc |= u64::from(index & 31) << shift;
        shift += 5;
        if index < 32 {
            // Zigzag: 2n for n >= 0, -2n - 1 for n < 0.
            let n = (acc >> 1) as i64 ^ -((acc & 1) as i64);
            values.push(n);
            acc = 0;
            shift = 0;
        }
    }
    if shift > 0 {
        return Err(bad("the path ends inside a varint (a continuation character last)".into()));
    }
    if !values.len().is_multiple_of(dim) {
        return Err(bad(format!(
            "{} values do not make whole {dim}-D points: the path ends partway through a point",
            values.len()
        )));
    }
    let (mut vel, mut pos) = ([0i64; 3], [0i64; 3]);
    let mut out = Vec::with_capacity(values.len() / dim);
    for (i, chunk) in values.chunks_exact(dim).enumerate() {
        for (k, r) in chunk.iter().enumerate() {
            let next = vel[k].checked_add(*r).and_then(|v| pos[k].checked_add(v).map(|p| (v, p)));
            let Some((v, p)) = next.filter(|(_, p)| p.unsigned_abs() <= 1 << 53) else {
                return Err(BristleError::input("coordinate overflows")
                    .at(format!("{place}, point {}", i + 1)));
            };
            vel[k] = v;
            pos[k] = p;
        }
        let z = if dim == 3 { pos[2] as f64 / 100.0 } else { 0.5 };
        out.push([pos[0] as f64 / 100.0, pos[1] as f64 / 100.0, z]);
    }
    Ok(out)
}

/// tldraw v1: `document.pages.<id>.shapes.<id>` with `point`, `points` and `rotation`.
fn read_v1(doc: &Value, version: f64) -> Result<(RawRecording, Found)> {
    let pages = doc.pointer("/document/pages").and_then(Value::as_object);
    let mut out = RawRecording::default();
    let mut n_pages = 0;
    for (pid, page) in pages.into_iter().flatten() {
        n_pages += 1;
        let Some(shapes) = page.get("shapes").and_then(Value::as_object) else { continue };
        let mut list: Vec<(&String, &Value)> = shapes.iter().collect();
        // Drawing order: the shapes' childIndex.
        list.sort_by(|a, b| {
            let ci = |v: &Value| v.get("childIndex").and_then(Value::as_f64).unwrap_or(0.0);
            ci(a.1).total_cmp(&ci(b.1))
        });
        for (id, s) in list {
            if jsonish::str_of(s, "type") != Some("draw") {
                continue;
            }
            let place = format!("page {pid}, shape {id}");
            let origin = jsonish::array(s, "point", &place)?;
            let coord = |v: Option<&Value>| v.and_then(Value::as_f64);
            let (Some(ox), Some(oy)) = (coord(origin.first()), coord(origin.get(1))) else {
                return Err(BristleError::input("`point` is not [x, y]").at(place));
            };
            let rotation = jsonish::num_or(s, "rotation", 0.0, &place)?;
            let mut pts = Vec::new();
            for (i, p) in jsonish::array(s, "points", &place)?.iter().enumerate() {
                let v: Option<Vec<f64>> =
                    p.as_array().map(|a| a.iter().filter_map(Value::as_f64).collect());
                match v {
                    Some(v) if v.len() >= 2 && v.len() == p.as_array().map_or(0, Vec::len) => {
                        pts.push((v[0], v[1], v.get(2).copied()))
                    }
                    _ => {
                        return Err(BristleError::input("a point is not [x, y, pressure?]")
                            .at(format!("{place}, point {}", i + 1)))
                    }
                }
            }
            let (mut lo, mut hi) =
                ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
            for &(x, y, _) in &pts {
                lo = (lo.0.min(x), lo.1.min(y));
                hi = (hi.0.max(x), hi.1.max(y));
            }
            let (cx, cy) = ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0);
            let (sin, cos) = rotation.sin_cos();
            let mut stroke = RawStroke::new(place);
            stroke.has_pressure = !pts.is_empty() && pts.iter().all(|p| p.2.is_some());
            for (x, y, p) in pts {
                let (dx, dy) = (x - cx, y - cy);
                let (rx, ry) = (ox + cx + cos * dx - sin * dy, oy + cy + sin * dx + cos * dy);
                let mut s = default_sample(rx * MM_PER_PX, ry * MM_PER_PX);
                if stroke.has_pressure {
                    s.pressure = p.unwrap_or(0.5).min(1.0);
                }
                stroke.samples.push(s);
            }
            out.strokes.push(stroke);
        }
    }
    let found = vec![
        format!(
            "tldraw v1 document (version {version}): {} on {}",
            count(out.strokes.len(), "draw shape"),
            count(n_pages, "page")
        ),
        "page units: px at 96 dpi".to_string(),
    ];
    Ok((out, found))
}

#[cfg(test)]
mod tests {
    use super::super::{read_described, InputFormat};
    use super::*;

    const A: [[f64; 3]; 3] = [[0.0, 0.0, 0.5], [10.25, -3.5, 0.62], [12.5, 1.0, 0.71]];

    #[track_caller]
    fn close(got: &[[f64; 3]], want: &[[f64; 3]], tol: f64) {
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            for k in 0..3 {
                assert!((g[k] - w[k]).abs() <= tol, "{g:?} vs {w:?}");
            }
        }
    }

    /// The test vectors of shared/formats/tldraw section 4 (made with tldraw's own encoder).
    #[test]
    fn the_four_encodings_decode_the_test_vectors() {
        let p = float16_points("AAAAAAA4IEkAw/Y4QEoAPK45", "s").unwrap();
        close(&p, &[[0.0, 0.0, 0.5], [10.25, -3.5, 0.6201171875], [12.5, 1.0, 0.7099609375]], 0.0);
        let p = delta_path("AAAAAAAAAAAAAAA/IEkAw64vgECARMMt", 3, "s").unwrap();
        close(
            &p,
            &[[0.0, 0.0, 0.5], [10.25, -3.5, 0.6199951171875], [12.5, 1.0, 0.71002197265625]],
            0.0,
        );
        let p = delta_path("AAAAAAAAAAAAQgBEgERARctkocg=", 2, "s").unwrap();
        close(
            &p,
            &[[0.0, 0.0, 0.5], [3.0, 4.0, 0.5], [7.5, 9.25, 0.5], [1234.5, -0.0078125, 0.5]],
            0.0,
        );
        close(&predictive_path("AAkDigC7VrC/xBgyBF", 3, "s").unwrap(), &A, 1e-12);
        let b = [[0.0, 0.0, 0.5], [3.0, 4.0, 0.5], [7.5, 9.25, 0.5], [1234.56, -0.01, 0.5]];
        close(&predictive_path("AA4SgZsJ6Hg5uH16C", 2, "s").unwrap(), &b, 1e-12);
    }

    #[test]
    fn bad_encodings_are_refused() {
        let e = float16_points("AAAAAAA4IEk", "shape x").unwrap_err();
        assert!(e.to_string().starts_with("shape x: "), "{e}");
        // 8 base64 characters = 6 bytes, but 7 bytes is no whole triple.
        let e = float16_points("AAAAAAAAAA==", "s").unwrap_err();
        assert_eq!(
            e.to_string(),
            "s: 7 bytes of base64 points: not a whole number of 6-byte Float16 triples"
        );
        // 0x7E00 is a Float16 NaN, 0x7C00 infinity.
        let nan = base64::engine::general_purpose::STANDARD.encode([0, 0x7E, 0, 0, 0, 0]);
        let e = float16_points(&nan, "s").unwrap_err();
        assert_eq!(e.to_string(), "s, point 1: Float16 x is NaN, not a finite number");
        let inf = base64::engine::general_purpose::STANDARD.encode([0, 0, 0, 0x7C, 0, 0]);
        assert!(float16_points(&inf, "s").unwrap_err().to_string().contains("y is inf"));
        let e = predictive_path("AAk", 3, "s").unwrap_err();
        assert!(e.to_string().contains("ends inside a varint"), "{e}");
        let e = predictive_path("AAkDigC", 3, "s").unwrap_err();
        assert!(e.to_string().contains("partway through a point"), "{e}");
        let e = predictive_path("AA*A", 2, "s").unwrap_err();
        assert!(e.to_string().contains("character 3 `*`"), "{e}");
        let e = predictive_path(&"g".repeat(40), 2, "s").unwrap_err();
        assert!(e.to_string().contains("too long"), "{e}");
    }

    #[test]
    fn shapes_are_placed_scaled_rotated_and_nested() {
        let doc = r#"{"tldrawFileFormatVersion": 1,
          "schema": {"schemaVersion": 2, "sequences": {"com.tldraw.shape.draw": 2}},
          "records": [
            {"id": "page:p", "typeName": "page"},
            {"id": "shape:g", "typeName": "shape", "type": "group", "parentId": "page:p",
             "x": 100, "y": 0, "rotation": 0},
            {"id": "shape:d", "typeName": "shape", "type": "draw", "parentId": "shape:g",
             "x": 96, "y": 96, "rotation": 1.5707963267948966,
             "props": {"isPen": true, "scaleX": 2, "scaleY": 1, "segments": [
               {"type": "free", "points": [{"x": 0, "y": 0, "z": 0.25}, {"x": 48, "y": 0, "z": 1.2}]},
               {"type": "straight", "points": [{"x": 48, "y": 0, "z": 1.2}, {"x": 48, "y": 96}]}]}}]}"#;
        let d = read_described(doc.as_bytes(), "t.tldr", None).unwrap();
        let rec = d.recording;
        assert_eq!(rec.format, InputFormat::Tldraw);
        let s = &rec.strokes[0].samples;
        assert_eq!(s.len(), 3, "the shared joint point is not repeated");
        // (48, 0) scaled to (96, 0), turned 90 deg to (0, 96), + (96, 96) + (100, 0).
        assert!((s[1].x_mm - 196.0 * MM_PER_PX).abs() < 1e-9);
        assert!((s[1].y_mm - 192.0 * MM_PER_PX).abs() < 1e-9);
        assert_eq!((s[0].pressure, s[1].pressure, s[2].pressure), (0.25, 1.0, 0.5));
        assert!(
            d.found.iter().any(|f| f == "1 point with z above 1 clipped to pressure 1"),
            "{:?}",
            d.found
        );
        assert!(d.found.iter().any(|f| f == "1 shape inside groups or frames"));
    }

    #[test]
    fn store_snapshots_in_index_order() {
        let doc = r#"{"document": {"schema": {"sequences": {"com.tldraw.shape.draw": 2}},
          "store": {
            "shape:a": {"id": "shape:a", "typeName": "shape", "type": "draw", "index": "a2",
              "x": 0, "y": 0, "props": {"segments": [{"type": "free", "points": [{"x": 2, "y": 0}]}]}},
            "shape:b": {"id": "shape:b", "typeName": "shape", "type": "draw", "index": "a1",
              "x": 0, "y": 0, "props": {"segments": [{"type": "free", "points": [{"x": 1, "y": 0}]}]}}}},
          "session": {}}"#;
        let rec = read_described(doc.as_bytes(), "s.tldr", None).unwrap().recording;
        assert_eq!(rec.format, InputFormat::Tldraw);
        assert!((rec.strokes[0].samples[0].x_mm - MM_PER_PX).abs() < 1e-12);
        assert!((rec.strokes[1].samples[0].x_mm - 2.0 * MM_PER_PX).abs() < 1e-12);
    }

    #[test]
    fn version_1_documents() {
        // A v1 draw shape at (96, 0) with points relative to it, turned half a turn about the
        // centre of its points' bounds (48, 0): (0, 0) lands on (96 + 96, 0).
        let doc = r#"{"name": "x", "fileHandle": null, "document": {"id": "doc", "version": 15.5,
          "pages": {"page": {"shapes": {
            "s1": {"type": "draw", "childIndex": 1, "point": [96, 0], "rotation": 3.141592653589793,
                   "points": [[0, 0, 0.25], [96, 0, 0.75]]},
            "s2": {"type": "rectangle", "point": [0, 0]}}}}}}"#;
        let d = read_described(doc.as_bytes(), "v1.tldr", None).unwrap();
        let s = &d.recording.strokes[0].samples;
        assert!((s[0].x_mm - 192.0 * MM_PER_PX).abs() < 1e-9 && s[0].y_mm.abs() < 1e-9);
        assert!((s[1].x_mm - 96.0 * MM_PER_PX).abs() < 1e-9);
        assert_eq!((s[0].pressure, s[1].pressure), (0.25, 0.75));
        assert_eq!(d.found[0], "tldraw v1 document (version 15.5): 1 draw shape on 1 page");
    }

    #[test]
    fn missing_fields_name_the_shape() {
        let doc = r#"{"tldrawFileFormatVersion": 1, "schema": {}, "records": [
            {"id": "shape:q", "typeName": "shape", "type": "draw", "props": {"isPen": false}}]}"#;
        let e = read_described(doc.as_bytes(), "t.tldr", None).unwrap_err();
        assert_eq!(e.to_string(), "t.tldr: shape shape:q: `segments` is missing");
        let doc = r#"{"tldrawFileFormatVersion": 1, "schema": {"sequences": {"com.tldraw.shape.draw": 4}},
            "records": [{"id": "shape:q", "typeName": "shape", "type": "draw",
            "props": {"segments": [{"type": "free", "path": "AAAAAAAAAAAAAAA/IEk"}]}}]}"#;
        let e = read_described(doc.as_bytes(), "t.tldr", None).unwrap_err();
        assert!(
            e.to_string().starts_with("t.tldr: shape shape:q, segment 1: 14 bytes of path"),
            "{e}"
        );
    }
}
