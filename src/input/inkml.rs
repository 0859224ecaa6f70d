//! InkML (W3C Ink Markup Language) traces.
//!
//! Handles what real exporters write (Windows Journal, OneNote, Word, CROHME): channels X, Y,
//! F, T, OTx, OTy, OA, OE, OR in any order (other standard channels such as S, B1, Z, W are
//! read and ignored); channel `min`/`max`/`units`; `channelProperty` resolution (0 means "not
//! stated", a known OneNote quirk); the `!` (explicit), `'` (first difference) and `"` (second
//! difference) prefixes, each staying in force for its channel until another prefix appears;
//! values packed without spaces (`1-2'3`); contexts defined in `<definitions>` and chosen per
//! trace with `contextRef` (or by a `<context>` in the stream, or a `traceGroup`'s
//! `contextRef`); default and prefixed namespaces; `id` as well as `xml:id`.

use std::collections::HashMap;

use roxmltree::{Document, Node};

use super::{
    default_sample, node_line, parse_xml, utf8, Budget, RawRecording, RawStroke, Tilt, DEFAULT_DPI,
    MM_PER_IN,
};
use crate::error::{BristleError, Result};

/// Standard InkML channels we read but do not use (tip switch, buttons, height, width, colour).
const IGNORED_CHANNELS: [&str; 6] = ["Z", "S", "W", "C", "CN", "E"];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    X,
    Y,
    F,
    T,
    OTx,
    OTy,
    OA,
    OE,
    OR,
    Ignored,
}

#[derive(Debug, Clone)]
struct Channel {
    name: String,
    kind: Kind,
    min: Option<f64>,
    max: Option<f64>,
    units: Option<String>,
    /// Resolution in counts per unit, with that unit ("1/cm" gives "cm").
    resolution: Option<(f64, Option<String>)>,
    /// An intermittent channel may be left out at the end of a point.
    intermittent: bool,
}

impl Channel {
    /// Raw value to its physical unit: divided by the resolution when one is stated; the unit
    /// is the resolution's, else the channel's.
    fn physical(&self, raw: f64) -> (f64, Option<&str>) {
        match &self.resolution {
            Some((r, ru)) if *r > 0.0 => (raw / r, ru.as_deref().or(self.units.as_deref())),
            _ => (raw, self.units.as_deref()),
        }
    }
}

#[derive(Debug, Clone, Default)]
struct Format {
    channels: Vec<Channel>,
}

impl Format {
    fn default_xy() -> Format {
        let ch = |name: &str, kind| Channel {
            name: name.to_string(),
            kind,
            min: None,
            max: None,
            units: None,
            resolution: None,
            intermittent: false,
        };
        Format { channels: vec![ch("X", Kind::X), ch("Y", Kind::Y)] }
    }
    fn index(&self, kind: Kind) -> Option<usize> {
        self.channels.iter().position(|c| c.kind == kind)
    }
    fn regular_count(&self) -> usize {
        self.channels.iter().filter(|c| !c.intermittent).count()
    }
}

fn local<'a>(node: Node<'a, '_>) -> &'a str {
    node.tag_name().name()
}

fn id_of<'a>(node: Node<'a, '_>) -> Option<&'a str> {
    node.attribute(("http://www.w3.org/XML/1998/namespace", "id")).or(node.attribute("id"))
}

fn strip_hash(r: &str) -> &str {
    r.strip_prefix('#').unwrap_or(r)
}

fn parse_attr_f64(node: Node<'_, '_>, attr: &str, place: &str) -> Result<Option<f64>> {
    match node.attribute(attr) {
        None => Ok(None),
        Some(s) => match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(BristleError::input(format!("{attr}=\"{s}\" is not a finite number"))
                .at(place.to_string())),
        },
    }
}

struct Reader<'a, 'input> {
    doc: &'a Document<'input>,
    ids: HashMap<&'a str, Node<'a, 'input>>,
    cache: HashMap<String, Format>,
}

impl<'a, 'input> Reader<'a, 'input> {
    fn place(&self, node: Node<'_, '_>) -> String {
        format!("line {}", node_line(self.doc, node))
    }

    fn by_ref(&self, r: &str, node: Node<'_, '_>) -> Result<Node<'a, 'input>> {
        self.ids.get(strip_hash(r)).copied().ok_or_else(|| {
            BristleError::input(format!("reference `{r}` names no element")).at(self.place(node))
        })
    }

    fn trace_format(&self, tf: Node<'_, '_>) -> Result<Format> {
        let mut format = Format::default();
        for child in tf.children().filter(Node::is_element) {
            match local(child) {
                "channel" => format.channels.push(self.channel(child, false)?),
                "intermittentChannels" | "regularChannels" => {
                    let intermittent = local(child) == "intermittentChannels";
                    for c in child.children().filter(|c| c.is_element() && local(*c) == "channel") {
                        format.channels.push(self.channel(c, intermittent)?);
                    }
                }
                _ => {}
            }
        }
        Ok(format)
    }

    fn channel(&self, node: Node<'_, '_>, intermittent: bool) -> Result<Channel> {
        let place = self.place(node);
        let name = node.attribute("name").unwrap_or("").to_string();
        let kind = match name.as_str() {
            "X" => Kind::X,
            "Y" => Kind::Y,
            "F" => Kind::F,
            "T" => Kind::T,
            "OTx" => Kind::OTx,
            "OTy" => Kind::OTy,
            "OA" => Kind::OA,
            "OE" => Kind::OE,
            "OR" => Kind::OR,
            n if IGNORED_CHANNELS.contains(&n) => Kind::Ignored,
            n if n.len() > 1
                && n.starts_with('B')
                && n[1..].chars().all(|c| c.is_ascii_digit()) =>
            {
                Kind::Ignored
            }
            _ => {
                return Err(BristleError::input(format!(
                    "unknown channel `{name}` (known: X, Y, F, T, OTx, OTy, OA, OE, OR, and \
                     ignored Z, S, W, C, CN, E, Bn)"
                ))
                .at(place))
            }
        };
        Ok(Channel {
            name,
            kind,
            min: parse_attr_f64(node, "min", &place)?,
            max: parse_attr_f64(node, "max", &place)?,
            units: node.attribute("units").map(str::to_string),
            resolution: None,
            intermittent,
        })
    }

    /// The format of an `inkSource`: its traceFormat plus its channelProperties.
    fn ink_source(&self, src: Node<'_, '_>) -> Result<Format> {
        let mut format = match src.children().find(|c| c.is_element() && local(*c) == "traceFormat")
        {
            Some(tf) => self.trace_format_node(tf)?,
            None => Format::default_xy(),
        };
        let props = src.descendants().filter(|c| c.is_element() && local(*c) == "channelProperty");
        for p in props {
            if p.attribute("name") != Some("resolution") {
                continue;
            }
            let place = self.place(p);
            let Some(ch) = p.attribute("channel") else { continue };
            let value = parse_attr_f64(p, "value", &place)?.unwrap_or(0.0);
            let units = p.attribute("units").map(|u| u.strip_prefix("1/").unwrap_or(u).to_string());
            if let Some(c) = format.channels.iter_mut().find(|c| c.name == ch) {
                c.resolution = Some((value, units));
            }
        }
        Ok(format)
    }

    /// A traceFormat element, following `href` references.
    fn trace_format_node(&self, tf: Node<'_, '_>) -> Result<Format> {
        if tf.children().any(|c| c.is_element()) {
            return self.trace_format(tf);
        }
        match tf.attribute("href") {
            Some(r) => self.trace_format(self.by_ref(r, tf)?),
            None => self.trace_format(tf),
        }
    }

    /// The format a `context` element stands for, inheriting from its `contextRef`.
    fn context(&mut self, ctx: Node<'a, 'input>, depth: usize) -> Result<Format> {
        if depth > 16 {
            return Err(
                BristleError::input("contexts refer to each other in a loop").at(self.place(ctx))
            );
        }
        let key = id_of(ctx).map(str::to_string);
        if let Some(f) = key.as_ref().and_then(|k| self.cache.get(k)) {
            return Ok(f.clone());
        }
        let mut format = match ctx.attribute("contextRef") {
            Some(r) => {
                let base = self.by_ref(r, ctx)?;
                self.context(base, depth + 1)?
            }
            None => Format::default_xy(),
        };
        if let Some(r) = ctx.attribute("inkSourceRef") {
            format = self.ink_source(self.by_ref(r, ctx)?)?;
        }
        if let Some(r) = ctx.attribute("traceFormatRef") {
            format = self.trace_format_node(self.by_ref(r, ctx)?)?;
        }
        for child in ctx.children().filter(Node::is_element) {
            match local(child) {
                "inkSource" => format = self.ink_source(child)?,
                "traceFormat" => format = self.trace_format_node(child)?,
                _ => {}
            }
        }
        if let Some(k) = key {
            self.cache.insert(k, format.clone());
        }
        Ok(format)
    }
}

pub(crate) fn read(bytes: &[u8], budget: &mut Budget) -> Result<RawRecording> {
    let text = utf8(bytes)?;
    let doc = parse_xml(text, budget)?;
    let root = doc.root_element();
    if local(root) != "ink" {
        return Err(BristleError::input(format!(
            "root element is <{}>, not an InkML <ink>",
            root.tag_name().name()
        ))
        .at(format!("line {}", node_line(&doc, root))));
    }
    let ids = doc.descendants().filter_map(|n| id_of(n).map(|id| (id, n))).collect();
    let mut reader = Reader { doc: &doc, ids, cache: HashMap::new() };
    let mut state =
        Stream { current: Format::default_xy(), trace_index: 0, strokes: Vec::new(), budget };
    walk(&mut reader, root, None, &mut state)?;
    Ok(RawRecording { strokes: post_process(state.strokes), document_size_mm: None })
}

struct Stream<'b> {
    current: Format,
    trace_index: usize,
    strokes: Vec<(RawStroke, TraceExtra)>,
    budget: &'b mut Budget,
}

/// What a trace needs after all traces are read.
struct TraceExtra {
    /// The pressure channel had no max: normalise by the file's largest value.
    pressure_without_max: bool,
}

fn walk<'a, 'input>(
    reader: &mut Reader<'a, 'input>,
    parent: Node<'a, 'input>,
    group_format: Option<&Format>,
    state: &mut Stream<'_>,
) -> Result<()> {
    for node in parent.children().filter(Node::is_element) {
        match local(node) {
            "definitions" | "annotation" | "annotationXML" => {}
            "traceFormat" => state.current = reader.trace_format_node(node)?,
            "context" => state.current = reader.context(node, 0)?,
            "traceGroup" => {
                let format = match node.attribute("contextRef") {
                    Some(r) => {
                        let ctx = reader.by_ref(r, node)?;
                        Some(reader.context(ctx, 0)?)
                    }
                    None => group_format.cloned(),
                };
                walk(reader, node, format.as_ref(), state)?;
            }
            "trace" => {
                state.trace_index += 1;
                let mut place =
                    format!("line {}, trace {}", node_line(reader.doc, node), state.trace_index);
                if let Some(id) = id_of(node) {
                    place.push_str(&format!(" (id {id})"));
                }
                if matches!(node.attribute("type"), Some("penUp")) {
                    continue;
                }
                let format = match node.attribute("contextRef") {
                    Some(r) => {
                        let ctx = reader.by_ref(r, node)?;
                        reader.context(ctx, 0)?
                    }
                    None => group_format.cloned().unwrap_or_else(|| state.current.clone()),
                };
                let time_offset = parse_attr_f64(node, "timeOffset", &place)?;
                // Comments or CDATA may split the data into several text nodes.
                let text: String =
                    node.descendants().filter(Node::is_text).filter_map(|n| n.text()).collect();
                // Counted before the points are decoded: they are separated by commas.
                let count = text.bytes().filter(|&b| b == b',').count() + 1;
                let budget = &mut state.budget;
                budget
                    .stroke()
                    .and_then(|_| budget.samples(count))
                    .map_err(|e| e.at(place.clone()))?;
                let points = decode(&text, &format, &place)?;
                state.strokes.push(build_stroke(&format, &points, time_offset, place)?);
            }
            _ => {}
        }
    }
    Ok(())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Explicit,
    First,
    Second,
}

/// Decodes a trace's text into points of raw channel values (NaN for an omitted
/// intermittent value), undoing the difference encodings.
fn decode(text: &str, format: &Format, place: &str) -> Result<Vec<Vec<f64>>> {
    let n = format.channels.len();
    let regular = format.regular_count();
    let mut modes = vec![Mode::Explicit; n];
    let mut last = vec![0.0f64; n];
    let mut velocity = vec![0.0f64; n];
    let mut points = Vec::new();
    let point_count = text.split(',').count();
    for (pi, point_text) in text.split(',').enumerate() {
        let sample_place = || format!("{place}, sample {}", pi + 1);
        let tokens = tokenize(point_text).map_err(|m| BristleError::input(m).at(sample_place()))?;
        if tokens.is_empty() && (text.trim().is_empty() || pi == point_count - 1) {
            // An empty trace, or a trailing comma.
            break;
        }
        if tokens.len() < regular || tokens.len() > n {
            return Err(BristleError::input(format!(
                "{} values for {} channels ({})",
                tokens.len(),
                if tokens.len() < regular { regular } else { n },
                format.channels.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(" ")
            ))
            .at(sample_place()));
        }
        let mut point = vec![f64::NAN; n];
        for (c, token) in tokens.into_iter().enumerate() {
            if let Some(m) = token.mode {
                modes[c] = m;
            }
            let value = match token.value {
                Value::Number(v) => v,
                Value::Same => last[c],
                Value::Missing => {
                    return Err(BristleError::input(format!(
                        "missing value `?` for channel {}",
                        format.channels[c].name
                    ))
                    .at(sample_place()))
                }
            };
            let new = if pi == 0 {
                value
            } else {
                match modes[c] {
                    Mode::Explicit => value,
                    Mode::First => last[c] + value,
                    Mode::Second => last[c] + velocity[c] + value,
                }
            };
            if !new.is_finite() {
                return Err(BristleError::input(format!(
                    "channel {} is {new}, not a finite number",
                    format.channels[c].name
                ))
                .at(sample_place()));
            }
            velocity[c] = if pi == 0 { 0.0 } else { new - last[c] };
            last[c] = new;
            point[c] = new;
        }
        points.push(point);
    }
    Ok(points)
}

enum Value {
    Number(f64),
    /// `*`: the same value as the previous point.
    Same,
    /// `?`: the value is not known.
    Missing,
}

struct Token {
    mode: Option<Mode>,
    value: Value,
}

/// Splits one point's text into values. Values may be packed: a sign or a prefix starts a new
/// value, and so does a second decimal point (`1.5.5` is 1.5 and .5).
fn tokenize(text: &str) -> std::result::Result<Vec<Token>, String> {
    let b = text.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let mode = match c {
            b'!' => Some(Mode::Explicit),
            b'\'' => Some(Mode::First),
            b'"' => Some(Mode::Second),
            _ => None,
        };
        if mode.is_some() {
            i += 1;
            while i < b.len() && b[i].is_ascii_whitespace() {
                i += 1;
            }
        }
        match b.get(i) {
            Some(b'*') => {
                out.push(Token { mode, value: Value::Same });
                i += 1;
                continue;
            }
            Some(b'?') => {
                out.push(Token { mode, value: Value::Missing });
                i += 1;
                continue;
            }
            Some(b'T') | Some(b'F') => {
                out.push(Token { mode, value: Value::Number(f64::from(b[i] == b'T')) });
                i += 1;
                continue;
            }
            _ => {}
        }
        let start = i;
        if i < b.len() && (b[i] == b'-' || b[i] == b'+') {
            i += 1;
        }
        let digits_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i < b.len() && b[i] == b'.' {
            i += 1;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
        }
        if i == digits_start || (i == digits_start + 1 && b[digits_start] == b'.') {
            let shown = text[start..].chars().next().unwrap_or(' ');
            return Err(format!("unexpected character `{shown}` in trace data"));
        }
        if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
            let mut j = i + 1;
            if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
                j += 1;
            }
            if j < b.len() && b[j].is_ascii_digit() {
                while j < b.len() && b[j].is_ascii_digit() {
                    j += 1;
                }
                i = j;
            }
        }
        let number = &text[start..i];
        let v: f64 = number.parse().map_err(|_| format!("`{number}` is not a number"))?;
        out.push(Token { mode, value: Value::Number(v) });
    }
    Ok(out)
}

/// Millimetres per unit of a length unit name.
fn mm_per_unit(unit: Option<&str>) -> std::result::Result<f64, String> {
    Ok(match unit.map(str::trim) {
        // Unitless coordinates are taken as millimetres (docs/INPUT.md).
        None | Some("") | Some("mm") => 1.0,
        Some("cm") => 10.0,
        Some("m") => 1000.0,
        Some("in") => MM_PER_IN,
        Some("pt") => MM_PER_IN / 72.0,
        Some("pc") => MM_PER_IN / 6.0,
        Some("px") | Some("dev") => MM_PER_IN / DEFAULT_DPI,
        Some("himetric") => 0.01,
        Some(u) => return Err(format!("unknown length units `{u}`")),
    })
}

fn seconds_per_unit(unit: Option<&str>) -> std::result::Result<f64, String> {
    Ok(match unit.map(str::trim) {
        // InkML times are milliseconds unless stated otherwise.
        None | Some("") | Some("ms") => 1e-3,
        Some("s") => 1.0,
        Some("us") | Some("µs") => 1e-6,
        Some(u) => return Err(format!("unknown time units `{u}`")),
    })
}

fn radians_per_unit(unit: Option<&str>) -> std::result::Result<f64, String> {
    Ok(match unit.map(str::trim) {
        None | Some("") | Some("deg") => std::f64::consts::PI / 180.0,
        Some("rad") => 1.0,
        Some(u) => return Err(format!("unknown angle units `{u}`")),
    })
}

fn build_stroke(
    format: &Format,
    points: &[Vec<f64>],
    time_offset_ms: Option<f64>,
    place: String,
) -> Result<(RawStroke, TraceExtra)> {
    let err = |m: String| BristleError::input(m).at(place.clone());
    let (Some(ix), Some(iy)) = (format.index(Kind::X), format.index(Kind::Y)) else {
        return Err(err("trace format has no X and Y channels".to_string()));
    };
    let scale = |i: usize, per: fn(Option<&str>) -> std::result::Result<f64, String>| {
        let ch = &format.channels[i];
        let (_, unit) = ch.physical(1.0);
        per(unit).map_err(|m| err(format!("channel {}: {m}", ch.name)))
    };
    let physical = |i: usize, raw: f64| format.channels[i].physical(raw).0;
    let (sx, sy) = (scale(ix, mm_per_unit)?, scale(iy, mm_per_unit)?);
    let f = format.index(Kind::F);
    let t = format.index(Kind::T);
    let st = t.map(|i| scale(i, seconds_per_unit)).transpose()?;
    let angle = |k| format.index(k).map(|i| scale(i, radians_per_unit).map(|s| (i, s)));
    let otx = angle(Kind::OTx).transpose()?;
    let oty = angle(Kind::OTy).transpose()?;
    let oa = angle(Kind::OA).transpose()?;
    let oe = angle(Kind::OE).transpose()?;
    let or = angle(Kind::OR).transpose()?;
    // OneNote and Word write OA/OE columns of zeros when the pen reports no tilt: an elevation
    // of 0 everywhere would be a pen lying flat, so it is read as "no tilt".
    let oe = oe.filter(|&(i, _)| points.iter().any(|p| p[i] != 0.0 && !p[i].is_nan()));

    let mut stroke = RawStroke::new(place.clone());
    stroke.has_pressure = f.is_some();
    stroke.has_time = t.is_some();
    stroke.has_tilt = (otx.is_some() && oty.is_some()) || oe.is_some();
    stroke.has_twist = or.is_some();
    let mut extra = TraceExtra { pressure_without_max: false };
    for p in points {
        let mut s = default_sample(physical(ix, p[ix]) * sx, physical(iy, p[iy]) * sy);
        if let Some(i) = f {
            let ch = &format.channels[i];
            let raw = p[i];
            s.pressure = match ch.max {
                Some(max) => {
                    let min = ch.min.unwrap_or(0.0);
                    if max > min {
                        ((raw - min) / (max - min)).clamp(0.0, 1.0)
                    } else {
                        return Err(err(format!("channel F has max {max} <= min {min}")));
                    }
                }
                None => {
                    extra.pressure_without_max = true;
                    raw.max(0.0)
                }
            };
        }
        if let (Some(i), Some(scale)) = (t, st) {
            s.t_s = physical(i, p[i]) * scale + time_offset_ms.unwrap_or(0.0) * 1e-3;
        }
        if let (Some((ix, kx)), Some((iy, ky))) = (otx, oty) {
            s.tilt = Tilt::from_plane_angles(physical(ix, p[ix]) * kx, physical(iy, p[iy]) * ky);
        } else if let Some((ie, ke)) = oe {
            let azimuth = oa.map(|(ia, ka)| physical(ia, p[ia]) * ka).unwrap_or(0.0);
            let altitude = (physical(ie, p[ie]) * ke).clamp(0.0, std::f64::consts::FRAC_PI_2);
            s.tilt = Tilt { altitude_rad: altitude, azimuth_rad: azimuth };
        }
        if let Some((i, k)) = or {
            s.twist_rad = physical(i, p[i]) * k;
        }
        stroke.samples.push(s);
    }
    Ok((stroke, extra))
}

/// File-wide steps: pressure channels without a max are normalised by the file's largest
/// pressure; times start at 0 at the file's earliest timed sample (InkML times are often
/// absolute clock readings).
fn post_process(traces: Vec<(RawStroke, TraceExtra)>) -> Vec<RawStroke> {
    let max_free = traces
        .iter()
        .filter(|(s, e)| s.has_pressure && e.pressure_without_max)
        .flat_map(|(s, _)| s.samples.iter().map(|x| x.pressure))
        .fold(0.0f64, f64::max);
    let t0 = traces
        .iter()
        .filter(|(s, _)| s.has_time)
        .flat_map(|(s, _)| s.samples.iter().map(|x| x.t_s))
        .fold(f64::INFINITY, f64::min);
    traces
        .into_iter()
        .map(|(mut stroke, extra)| {
            for s in &mut stroke.samples {
                if stroke.has_pressure && extra.pressure_without_max {
                    // Values already in 0..1 are taken as normalised.
                    if max_free > 1.0 {
                        s.pressure /= max_free;
                    }
                }
                if stroke.has_time {
                    s.t_s -= t0;
                }
            }
            stroke
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(text: &str) -> Vec<(Option<Mode>, f64)> {
        tokenize(text)
            .unwrap()
            .into_iter()
            .map(|t| match t.value {
                Value::Number(v) => (t.mode, v),
                Value::Same => (t.mode, f64::INFINITY),
                Value::Missing => (t.mode, f64::NEG_INFINITY),
            })
            .collect()
    }

    #[test]
    fn packed_values_split_at_signs_prefixes_and_second_points() {
        let m = Some(Mode::First);
        assert_eq!(values("1-2'3"), [(None, 1.0), (None, -2.0), (m, 3.0)]);
        assert_eq!(values("1.5.5 +2e2"), [(None, 1.5), (None, 0.5), (None, 200.0)]);
        assert_eq!(
            values("\"-3 !4 * T"),
            [
                (Some(Mode::Second), -3.0),
                (Some(Mode::Explicit), 4.0),
                (None, f64::INFINITY),
                (None, 1.0)
            ]
        );
        assert!(tokenize("1 x").is_err());
    }

    #[test]
    fn prefixes_stay_in_force_per_channel() {
        let format = Format::default_xy();
        // X: explicit, then first differences; Y: second differences from point 3 on.
        let pts = decode("10 100,'1'10,2\"0,3 5", &format, "trace 1").unwrap();
        let xy: Vec<(f64, f64)> = pts.iter().map(|p| (p[0], p[1])).collect();
        assert_eq!(xy, [(10.0, 100.0), (11.0, 110.0), (13.0, 120.0), (16.0, 135.0)]);
    }

    #[test]
    fn trailing_comma_is_tolerated_but_empty_points_are_not() {
        let format = Format::default_xy();
        assert_eq!(decode("1 2, 3 4,", &format, "trace 1").unwrap().len(), 2);
        assert_eq!(decode("  ", &format, "trace 1").unwrap().len(), 0);
        let err = decode("1 2,, 3 4", &format, "trace 1").unwrap_err();
        assert_eq!(err.to_string(), "trace 1, sample 2: 0 values for 2 channels (X Y)");
    }
}
