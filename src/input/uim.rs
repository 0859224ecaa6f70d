//! Wacom Universal Ink Model files (`.uim`, 3.0.0 and 3.1.0; shared/formats/uim): a RIFF
//! container of form `UINK` whose `HEAD` chunk gives the version; 3.0.0 holds one protobuf
//! `InkObject` in a `DATA` chunk, 3.1.0 one protobuf message per chunk (`INPT` input data,
//! `INKD` ink data, `INKS` ink structure; others are skipped), each described by an 8-byte
//! descriptor in `HEAD` (content type 1 protobuf, compression 0 none are read).
//!
//! Strokes are those of the main ink tree, in its pre-order (as Wacom's library shows them; a
//! file without a tree gives every stroke in `INKD` order). Each stroke's samples are its raw
//! sensor record (`SensorData`, found by `sensorDataID`, from `sensorDataOffset` on): every
//! channel stores zigzag deltas, summed in integers and divided once by `resolution x
//! 10^precision` to give SI units, the timestamp channel seeded with the record's
//! `timestamp`. X and Y are lengths in metres (so mm = 1000 x m: a channel resolution of
//! 3779.53/m makes one stored unit a DIP, 1/96 in), time in seconds (shifted so the file starts
//! at 0), pressure NORMALIZED to 0..1 between the channel's min and max, altitude and azimuth
//! in radians (our tilt: altitude above the surface, azimuth from +x toward +y), rotation as
//! twist. A stroke without sensor data falls back to its spline control points (without the
//! repeated phantom end points), in DIP through `InkData.transform`, with defaults elsewhere.

use std::collections::HashMap;

use prost::Message;

use super::jsonish::count;
use super::uim_schema as pb;
use super::{
    default_sample, Found, RawRecording, RawStroke, Tilt, DEFAULT_DPI, MAX_SAMPLES, MM_PER_IN,
};
use crate::error::{BristleError, Result};

const CHANNEL_URI: &str = "will://input/3.0/channel/";
const METRIC_LENGTH: i32 = 0;

/// A RIFF chunk: its id, where it starts, its payload.
struct Chunk<'a> {
    id: [u8; 4],
    offset: usize,
    payload: &'a [u8],
}

impl Chunk<'_> {
    fn name(&self) -> String {
        String::from_utf8_lossy(&self.id).escape_default().to_string()
    }
    fn place(&self) -> String {
        format!("chunk `{}` at byte {}", self.name(), self.offset)
    }
    fn decode<M: Message + Default>(&self, what: &str) -> Result<M> {
        M::decode(self.payload)
            .map_err(|e| BristleError::input(format!("protobuf {what}: {e}")).at(self.place()))
    }
}

fn u32_at(b: &[u8], i: usize) -> u32 {
    u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]])
}

fn riff_chunks(bytes: &[u8]) -> Result<Vec<Chunk<'_>>> {
    if bytes.len() < 12 || !bytes.starts_with(b"RIFF") {
        return Err(BristleError::input("not a RIFF file").at("byte 0"));
    }
    if &bytes[8..12] != b"UINK" {
        return Err(BristleError::input(format!(
            "RIFF form `{}`, not `UINK`",
            String::from_utf8_lossy(&bytes[8..12]).escape_default()
        ))
        .at("byte 8"));
    }
    let declared = u32_at(bytes, 4) as usize;
    if declared < 4 || declared > bytes.len() - 8 {
        return Err(BristleError::input(format!(
            "RIFF size {declared} does not fit the file ({} bytes after the size field)",
            bytes.len() - 8
        ))
        .at("byte 4"));
    }
    let end = 8 + declared;
    let mut chunks = Vec::new();
    let mut pos = 12;
    while pos < end {
        if end - pos < 8 {
            return Err(BristleError::input(format!(
                "{} bytes left, too few for a chunk header",
                end - pos
            ))
            .at(format!("byte {pos}")));
        }
        let id = [bytes[pos], bytes[pos + 1], bytes[pos + 2], bytes[pos + 3]];
        let size = u32_at(bytes, pos + 4) as usize;
        let chunk_end = pos + 8;
        if size > end - chunk_end {
            return Err(BristleError::input(format!(
                "chunk size {size} runs past the end of the RIFF data ({} bytes left)",
                end - chunk_end
            ))
            .at(format!(
                "chunk `{}` at byte {pos}",
                String::from_utf8_lossy(&id).escape_default()
            )));
        }
        chunks.push(Chunk { id, offset: pos, payload: &bytes[chunk_end..chunk_end + size] });
        // Payloads are padded to an even length; the pad is not counted in the size.
        pos = chunk_end + size + (size & 1);
    }
    Ok(chunks)
}

/// A stroke as both versions describe it.
struct StrokeRef {
    sensor_data_id: Vec<u8>,
    offset: usize,
    spline: Vec<(f64, f64)>,
}

/// What both versions decode to.
struct Model {
    version: String,
    input: pb::InputData,
    strokes: Vec<StrokeRef>,
    /// Stroke indexes in tree order, or `None` without a tree.
    order: Option<Vec<usize>>,
    /// x' = a x + b y + c, y' = d x + e y + f.
    transform: [f64; 6],
}

fn transform_of(m: Option<&pb::Matrix>, unit_scale: f32) -> [f64; 6] {
    match m {
        Some(m) if [m.m00, m.m01, m.m03, m.m10, m.m11, m.m13].iter().any(|v| *v != 0.0) => [
            f64::from(m.m00),
            f64::from(m.m01),
            f64::from(m.m03),
            f64::from(m.m10),
            f64::from(m.m11),
            f64::from(m.m13),
        ],
        _ => {
            let s = if unit_scale == 0.0 { 1.0 } else { f64::from(unit_scale) };
            [s, 0.0, 0.0, 0.0, s, 0.0]
        }
    }
}

fn decode_model(bytes: &[u8]) -> Result<Model> {
    let chunks = riff_chunks(bytes)?;
    let Some(head) = chunks.first().filter(|c| &c.id == b"HEAD") else {
        return Err(BristleError::input("the first chunk is not `HEAD`").at("byte 12"));
    };
    if head.payload.len() < 3 {
        return Err(BristleError::input("HEAD holds no version").at(head.place()));
    }
    let v = &head.payload[..3];
    let version = format!("{}.{}.{}", v[0], v[1], v[2]);
    match (v[0], v[1], v[2]) {
        (3, 0, 0) => decode_30(&chunks[1..], version),
        (3, 1, 0) => decode_31(head, &chunks[1..], version),
        _ => Err(BristleError::input(format!("UIM version {version}: known are 3.0.0 and 3.1.0"))
            .at(head.place())),
    }
}

fn decode_30(chunks: &[Chunk<'_>], version: String) -> Result<Model> {
    let Some(data) = chunks.iter().find(|c| &c.id == b"DATA") else {
        return Err(BristleError::input("no `DATA` chunk").at("RIFF data"));
    };
    let obj: pb::InkObject30 = data.decode("InkObject")?;
    let strokes = obj
        .ink_data
        .unwrap_or_default()
        .strokes
        .into_iter()
        .map(|s| StrokeRef {
            sensor_data_id: s.sensor_data_id,
            offset: s.sensor_data_offset as usize,
            spline: s
                .spline_x
                .iter()
                .zip(&s.spline_y)
                .map(|(x, y)| (f64::from(*x), f64::from(*y)))
                .collect(),
        })
        .collect::<Vec<_>>();
    const STROKE_NODE: i32 = 2;
    let order = (!obj.ink_tree.is_empty()).then(|| {
        obj.ink_tree.iter().filter(|n| n.r#type == STROKE_NODE).map(|n| n.index as usize).collect()
    });
    Ok(Model {
        version,
        input: obj.input_data.unwrap_or_default(),
        strokes,
        order,
        transform: transform_of(obj.transform.as_ref(), 0.0),
    })
}

fn decode_31(head: &Chunk<'_>, chunks: &[Chunk<'_>], version: String) -> Result<Model> {
    let descriptors = &head.payload[4.min(head.payload.len())..];
    let (mut input, mut ink, mut structure) = (None, None, None);
    for (i, chunk) in chunks.iter().enumerate() {
        let wanted = matches!(&chunk.id, b"INPT" | b"INKD" | b"INKS");
        if !wanted {
            continue;
        }
        let Some(d) = descriptors.get(8 * i..8 * i + 8) else {
            return Err(BristleError::input(format!(
                "no HEAD descriptor for data chunk {} ({} descriptors)",
                i + 1,
                descriptors.len() / 8
            ))
            .at(chunk.place()));
        };
        if d[3] != 1 {
            return Err(BristleError::input(format!(
                "content type {} (0 binary, 2 JSON, 3 text), not protobuf (1)",
                d[3]
            ))
            .at(chunk.place()));
        }
        if d[4] != 0 {
            let how = match d[4] {
                1 => "ZIP",
                2 => "LZMA",
                _ => "an unknown method",
            };
            return Err(
                BristleError::input(format!("compressed with {how}: not read")).at(chunk.place())
            );
        }
        match &chunk.id {
            b"INPT" => input = Some(chunk.decode::<pb::InputData>("InputData")?),
            b"INKD" => ink = Some((chunk.decode::<pb::InkData31>("InkData")?, chunk.place())),
            _ => {
                structure = Some((chunk.decode::<pb::InkStructure>("InkStructure")?, chunk.place()))
            }
        }
    }
    let (ink, ink_place) = ink.unwrap_or_default();
    let mut strokes = Vec::with_capacity(ink.strokes.len());
    for (i, s) in ink.strokes.iter().enumerate() {
        let spline = match (&s.spline_data, &s.spline_compressed) {
            (Some(d), _) if !d.spline_x.is_empty() => d
                .spline_x
                .iter()
                .zip(&d.spline_y)
                .map(|(x, y)| (f64::from(*x), f64::from(*y)))
                .collect(),
            (_, Some(c)) => {
                // Precision of positions: bits 0..3 of `precisions`.
                let div = 10f64.powi(s.precisions & 0xf);
                let place = format!("{ink_place}, stroke {}", i + 1);
                let xs = prefix_sums(&c.spline_x, 0, &place)?;
                let ys = prefix_sums(&c.spline_y, 0, &place)?;
                xs.iter().zip(&ys).map(|(x, y)| (*x as f64 / div, *y as f64 / div)).collect()
            }
            _ => Vec::new(),
        };
        strokes.push(StrokeRef {
            sensor_data_id: s.sensor_data_id.clone(),
            offset: s.sensor_data_offset as usize,
            spline,
        });
    }
    let order = match structure {
        Some((st, place)) => {
            let tree = st.ink_tree.unwrap_or_default().tree;
            let mut order = Vec::new();
            for (k, node) in tree.iter().enumerate() {
                if let Some(index) = node.index.filter(|_| node.group_id.is_none()) {
                    if index as usize >= strokes.len() {
                        return Err(BristleError::input(format!(
                            "tree node {} names stroke {index} of {}",
                            k + 1,
                            count(strokes.len(), "stroke")
                        ))
                        .at(place));
                    }
                    order.push(index as usize);
                }
            }
            Some(order)
        }
        None => None,
    };
    Ok(Model {
        version,
        input: input.unwrap_or_default(),
        strokes,
        order,
        transform: transform_of(ink.transform.as_ref(), ink.unit_scale_factor),
    })
}

/// Running sums of zigzag deltas, in integers, the first seeded with `start`.
fn prefix_sums(values: &[i32], start: i64, place: &str) -> Result<Vec<i64>> {
    let mut acc = start;
    let mut out = Vec::with_capacity(values.len());
    for v in values {
        acc = acc
            .checked_add(i64::from(*v))
            .ok_or_else(|| BristleError::input("delta sum overflows").at(place.to_string()))?;
        out.push(acc);
    }
    Ok(out)
}

/// A channel's meaning, from the last part of its type URI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Kind {
    X,
    Y,
    Timestamp,
    Pressure,
    Altitude,
    Azimuth,
    Rotation,
    Other,
}

fn kind_of(uri: &str) -> Kind {
    match uri.strip_prefix(CHANNEL_URI).unwrap_or(uri).rsplit('/').next().unwrap_or("") {
        "X" => Kind::X,
        "Y" => Kind::Y,
        "Timestamp" => Kind::Timestamp,
        "Pressure" => Kind::Pressure,
        "Altitude" => Kind::Altitude,
        "Azimuth" => Kind::Azimuth,
        "Rotation" => Kind::Rotation,
        _ => Kind::Other,
    }
}

/// Channel definitions by id, with the provider type of their context.
struct Channels<'a> {
    by_id: HashMap<&'a [u8], (&'a pb::SensorChannel, i32)>,
}

impl<'a> Channels<'a> {
    fn of(input: &'a pb::InputData) -> Channels<'a> {
        let ctx = input.input_context_data.as_ref();
        let providers: HashMap<&[u8], i32> = ctx
            .map(|c| c.ink_input_providers.iter().map(|p| (p.id.as_slice(), p.r#type)).collect())
            .unwrap_or_default();
        let mut by_id = HashMap::new();
        for sc in ctx.map(|c| c.sensor_contexts.as_slice()).unwrap_or_default() {
            for scc in &sc.sensor_channels_context {
                let provider =
                    providers.get(scc.ink_input_provider_id.as_slice()).copied().unwrap_or(-1);
                for ch in &scc.channels {
                    by_id.insert(ch.id.as_slice(), (ch, provider));
                }
            }
        }
        Channels { by_id }
    }
}

#[derive(Default)]
struct Tally {
    from_sensor: usize,
    from_spline: usize,
    providers: std::collections::BTreeMap<&'static str, usize>,
    channels: std::collections::BTreeSet<String>,
    clamped: usize,
}

fn provider_name(t: i32) -> &'static str {
    match t {
        0 => "pen",
        1 => "touch",
        2 => "mouse",
        3 => "controller",
        _ => "unknown provider",
    }
}

pub(crate) fn read(bytes: &[u8]) -> Result<(RawRecording, Found)> {
    let model = decode_model(bytes)?;
    let channels = Channels::of(&model.input);
    let sensor: HashMap<&[u8], (usize, &pb::SensorData)> = model
        .input
        .sensor_data
        .iter()
        .enumerate()
        .map(|(i, s)| (s.id.as_slice(), (i, s)))
        .collect();
    // Where each stroke's samples end: the next offset into the same record, or its end.
    let mut offsets: HashMap<&[u8], Vec<usize>> = HashMap::new();
    for s in &model.strokes {
        offsets.entry(s.sensor_data_id.as_slice()).or_default().push(s.offset);
    }
    for o in offsets.values_mut() {
        o.sort_unstable();
        o.dedup();
    }
    // Each record is decoded once, however many strokes share it.
    let mut decoded: HashMap<usize, Option<Decoded>> = HashMap::new();
    let mut total = 0usize;
    let order: Vec<usize> =
        model.order.clone().unwrap_or_else(|| (0..model.strokes.len()).collect());
    let t0_s = first_time(&model.input, &channels);
    let mut tally = Tally::default();
    let mut out = RawRecording::default();
    for &i in &order {
        let s = &model.strokes[i];
        let place = format!("stroke {} (INKD index {i})", out.strokes.len() + 1);
        let stroke = match sensor.get(s.sensor_data_id.as_slice()) {
            Some(&(k, record)) => {
                let next = offsets
                    .get(s.sensor_data_id.as_slice())
                    .and_then(|o| o.get(o.partition_point(|&x| x <= s.offset)).copied());
                let d = match decoded.entry(k) {
                    std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
                    std::collections::hash_map::Entry::Vacant(e) => {
                        e.insert(decode_record(record, k, &channels, t0_s, &mut tally)?)
                    }
                };
                match d {
                    Some(d) => Some(sensor_stroke(d, (s.offset, next), &place, &mut tally)?),
                    None => None,
                }
            }
            None => None,
        };
        total += stroke.as_ref().map_or(s.spline.len(), |st| st.samples.len());
        if total > MAX_SAMPLES {
            return Err(BristleError::input(format!(
                "more than the limit of {MAX_SAMPLES} samples"
            ))
            .at(place));
        }
        match stroke {
            Some(st) => {
                tally.from_sensor += 1;
                out.strokes.push(st);
            }
            None => {
                tally.from_spline += 1;
                out.strokes.push(spline_stroke(s, &model.transform, place));
            }
        }
    }
    // Time since the first sample of the file.
    let t0 = out
        .strokes
        .iter()
        .filter(|s| s.has_time)
        .filter_map(|s| s.samples.first().map(|x| x.t_s))
        .fold(f64::INFINITY, f64::min);
    if t0.is_finite() {
        for s in out.strokes.iter_mut().filter(|s| s.has_time) {
            for x in &mut s.samples {
                x.t_s -= t0;
            }
        }
    }
    let providers: Vec<String> = tally.providers.iter().map(|(p, n)| format!("{n} {p}")).collect();
    let mut found = vec![
        format!(
            "UIM {}: {} ({}), {} from sensor data, {} from spline points",
            model.version,
            count(out.strokes.len(), "stroke"),
            if model.order.is_some() { "main ink tree" } else { "no ink tree: all of INKD" },
            tally.from_sensor,
            tally.from_spline
        ),
        format!(
            "{}; input providers: {}",
            count(model.input.sensor_data.len(), "sensor record"),
            if providers.is_empty() { "none".to_string() } else { providers.join(", ") }
        ),
    ];
    if !tally.channels.is_empty() {
        let list: Vec<&str> = tally.channels.iter().map(String::as_str).collect();
        found.push(format!("channels: {}", list.join("; ")));
    }
    if tally.clamped > 0 {
        found.push(format!("{} outside the channel range clamped", count(tally.clamped, "value")));
    }
    Ok((out, found))
}

/// The earliest sample time of the file, s (0 without time channels).
fn first_time(input: &pb::InputData, channels: &Channels<'_>) -> f64 {
    let mut t0 = f64::INFINITY;
    for record in &input.sensor_data {
        for data in &record.data_channels {
            let Some(&(ch, _)) = channels.by_id.get(data.sensor_channel_id.as_slice()) else {
                continue;
            };
            let divisor = ch.resolution * 10f64.powi(ch.precision.min(30) as i32);
            if kind_of(&ch.r#type) == Kind::Timestamp && divisor.is_finite() && divisor > 0.0 {
                let first =
                    record.timestamp as f64 + data.values.first().map_or(0.0, |v| f64::from(*v));
                t0 = t0.min(first / divisor);
            }
        }
    }
    if t0.is_finite() {
        t0
    } else {
        0.0
    }
}

/// A stroke from its sensor record, or `None` when the record has no X and Y.
/// A sensor record's channels in SI units, with what slicing it into strokes needs.
struct Decoded {
    values: HashMap<Kind, Vec<f64>>,
    range: HashMap<Kind, (f64, f64)>,
    provider: i32,
    mm_per_unit: f64,
    /// "sensor record N", for error places.
    place: String,
}

/// Decodes a sensor record, or `None` when it has no X and Y.
fn decode_record(
    record: &pb::SensorData,
    record_index: usize,
    channels: &Channels<'_>,
    t0_s: f64,
    tally: &mut Tally,
) -> Result<Option<Decoded>> {
    let rp = format!("sensor record {}", record_index + 1);
    let mut values: HashMap<Kind, Vec<f64>> = HashMap::new();
    let mut provider = -1;
    let mut range: HashMap<Kind, (f64, f64)> = HashMap::new();
    let mut metric_x = METRIC_LENGTH;
    for (c, data) in record.data_channels.iter().enumerate() {
        let cp = format!("{rp}, channel {}", c + 1);
        let Some(&(ch, prov)) = channels.by_id.get(data.sensor_channel_id.as_slice()) else {
            return Err(
                BristleError::input("channel id is not defined in the input context").at(cp)
            );
        };
        let kind = kind_of(&ch.r#type);
        if kind == Kind::Other {
            continue;
        }
        provider = prov;
        let divisor = ch.resolution * 10f64.powi(ch.precision.min(30) as i32);
        if !(divisor.is_finite() && divisor > 0.0) {
            return Err(BristleError::input(format!(
                "channel {} has resolution {} and precision {}: no scale",
                ch.r#type, ch.resolution, ch.precision
            ))
            .at(cp));
        }
        // Time is counted from the file's first sample, in stored units, before dividing
        // (seconds since 1970 in an f64 would keep only about 0.2 us).
        let start = if kind == Kind::Timestamp {
            let t = i64::try_from(record.timestamp).map_err(|_| {
                BristleError::input(format!("timestamp {} is too large", record.timestamp))
                    .at(rp.clone())
            })?;
            t - (t0_s * divisor).round().clamp(i64::MIN as f64, i64::MAX as f64) as i64
        } else {
            0
        };
        let sums = prefix_sums(&data.values, start, &cp)?;
        if kind == Kind::X {
            metric_x = ch.metric;
        }
        let name = ch.r#type.rsplit('/').next().unwrap_or("?");
        let unit = match ch.metric {
            0 => "/m",
            1 => "/s",
            2 => "/N",
            3 => "/rad",
            _ => "",
        };
        tally.channels.insert(format!("{name} {}{unit} p{}", ch.resolution, ch.precision));
        range.insert(kind, (f64::from(ch.min), f64::from(ch.max)));
        values.insert(kind, sums.iter().map(|v| *v as f64 / divisor).collect());
    }
    let (Some(xs), Some(_)) = (values.get(&Kind::X), values.get(&Kind::Y)) else {
        return Ok(None);
    };
    let n = xs.len();
    for (kind, v) in &values {
        if v.len() != n {
            return Err(BristleError::input(format!(
                "channel {kind:?} has {} values, X has {n}",
                v.len()
            ))
            .at(rp));
        }
    }
    // Lengths are metres; any other metric is taken as DIP (1/96 in).
    let mm_per_unit = if metric_x == METRIC_LENGTH { 1000.0 } else { MM_PER_IN / DEFAULT_DPI };
    Ok(Some(Decoded { values, range, provider, mm_per_unit, place: rp }))
}

/// The samples `from..to` (`to` the record's end when `None`) of a decoded record as a stroke.
fn sensor_stroke(
    d: &Decoded,
    (from, to): (usize, Option<usize>),
    place: &str,
    tally: &mut Tally,
) -> Result<RawStroke> {
    let (values, range, mm_per_unit) = (&d.values, &d.range, d.mm_per_unit);
    let (Some(xs), Some(ys)) = (values.get(&Kind::X), values.get(&Kind::Y)) else {
        return Err(BristleError::input("no X and Y channels").at(d.place.clone()));
    };
    let n = xs.len();
    let to = to.unwrap_or(n).min(n);
    if from > to {
        return Err(BristleError::input(format!(
            "sensorDataOffset {from} is past the {n} samples of {}",
            d.place
        ))
        .at(place.to_string()));
    }
    *tally.providers.entry(provider_name(d.provider)).or_default() += 1;
    let mut stroke = RawStroke::new(place.to_string());
    let get = |k: Kind| values.get(&k);
    stroke.has_time = get(Kind::Timestamp).is_some();
    stroke.has_pressure = get(Kind::Pressure).is_some();
    stroke.has_tilt = get(Kind::Altitude).is_some() && get(Kind::Azimuth).is_some();
    stroke.has_twist = get(Kind::Rotation).is_some();
    for j in from..to {
        let mut s = default_sample(xs[j] * mm_per_unit, ys[j] * mm_per_unit);
        if let Some(t) = get(Kind::Timestamp) {
            s.t_s = t[j];
        }
        if let Some(p) = get(Kind::Pressure) {
            let (lo, hi) = range.get(&Kind::Pressure).copied().unwrap_or((0.0, 1.0));
            let v = if hi > lo { (p[j] - lo) / (hi - lo) } else { p[j] };
            if !(0.0..=1.0).contains(&v) && v.is_finite() {
                tally.clamped += 1;
            }
            s.pressure = v.clamp(0.0, 1.0);
        }
        if let (Some(alt), Some(az)) = (get(Kind::Altitude), get(Kind::Azimuth)) {
            let a = alt[j];
            if !(0.0..=std::f64::consts::FRAC_PI_2).contains(&a) && a.is_finite() {
                tally.clamped += 1;
            }
            s.tilt = Tilt {
                altitude_rad: a.clamp(0.0, std::f64::consts::FRAC_PI_2),
                azimuth_rad: az[j],
            };
        }
        if let Some(r) = get(Kind::Rotation) {
            s.twist_rad = r[j];
        }
        stroke.samples.push(s);
    }
    Ok(stroke)
}

/// A stroke from its spline control points (DIP, through the ink transform).
fn spline_stroke(s: &StrokeRef, m: &[f64; 6], place: String) -> RawStroke {
    let mut pts: &[(f64, f64)] = &s.spline;
    // Producers repeat the first and last point as phantom Catmull-Rom end points.
    if pts.len() >= 2 && pts[0] == pts[1] {
        pts = &pts[1..];
    }
    if pts.len() >= 2 && pts[pts.len() - 1] == pts[pts.len() - 2] {
        pts = &pts[..pts.len() - 1];
    }
    let mm = MM_PER_IN / DEFAULT_DPI;
    let mut stroke = RawStroke::new(place);
    for &(x, y) in pts {
        let (tx, ty) = (m[0] * x + m[1] * y + m[2], m[3] * x + m[4] * y + m[5]);
        stroke.samples.push(default_sample(tx * mm, ty * mm));
    }
    stroke
}

#[cfg(test)]
mod tests {
    use super::super::{read_described, InputFormat};
    use super::*;

    /// A RIFF UINK file of `chunks` (id, payload), 3.1.0 descriptors for each.
    pub(super) fn riff(chunks: &[(&[u8; 4], Vec<u8>)]) -> Vec<u8> {
        let mut head = vec![3, 1, 0, 0];
        for _ in chunks {
            head.extend_from_slice(&[3, 1, 0, 1, 0, 0, 0, 0]);
        }
        let mut body = b"UINK".to_vec();
        for (id, payload) in
            std::iter::once((b"HEAD", head)).chain(chunks.iter().map(|(i, p)| (*i, p.clone())))
        {
            body.extend_from_slice(id);
            body.extend_from_slice(&(payload.len() as u32).to_le_bytes());
            body.extend_from_slice(&payload);
            if payload.len() % 2 == 1 {
                body.push(0);
            }
        }
        let mut f = b"RIFF".to_vec();
        f.extend_from_slice(&(body.len() as u32).to_le_bytes());
        f.extend_from_slice(&body);
        f
    }

    fn channel(id: u8, kind: &str, resolution: f64, precision: u32, max: f32) -> pb::SensorChannel {
        pb::SensorChannel {
            id: vec![id],
            r#type: format!("{CHANNEL_URI}{kind}"),
            metric: if kind == "X" || kind == "Y" { 0 } else { 4 },
            resolution,
            min: 0.0,
            max,
            precision,
        }
    }

    /// One pen stroke of three samples, X/Y at 1 DIP per unit, p2.
    fn sample_file() -> Vec<u8> {
        let dip = 96.0 / 0.0254;
        let input = pb::InputData {
            input_context_data: Some(pb::InputContextData {
                input_contexts: vec![pb::InputContext {
                    id: vec![9],
                    environment_id: vec![],
                    sensor_context_id: vec![8],
                }],
                ink_input_providers: vec![pb::InkInputProvider { id: vec![7], r#type: 0 }],
                sensor_contexts: vec![pb::SensorContext {
                    id: vec![8],
                    sensor_channels_context: vec![pb::SensorChannelsContext {
                        id: vec![6],
                        ink_input_provider_id: vec![7],
                        channels: vec![
                            channel(1, "X", dip, 2, 0.0),
                            channel(2, "Y", dip, 2, 0.0),
                            channel(3, "Timestamp", 1000.0, 0, 0.0),
                            channel(4, "Pressure", 1.0, 2, 1.0),
                        ],
                    }],
                }],
            }),
            sensor_data: vec![pb::SensorData {
                id: vec![5],
                input_context_id: vec![9],
                state: 0,
                timestamp: 1_700_000_000_000,
                data_channels: vec![
                    pb::ChannelData { sensor_channel_id: vec![1], values: vec![9600, 9600, 0] },
                    pb::ChannelData { sensor_channel_id: vec![2], values: vec![0, 0, 9600] },
                    pb::ChannelData { sensor_channel_id: vec![3], values: vec![0, 8, 16] },
                    pb::ChannelData { sensor_channel_id: vec![4], values: vec![7, 4, -10] },
                ],
            }],
        };
        let ink = pb::InkData31 {
            strokes: vec![pb::Stroke31 { sensor_data_id: vec![5], ..Default::default() }],
            unit_scale_factor: 1.0,
            transform: None,
        };
        let tree = pb::InkStructure {
            ink_tree: Some(pb::InkTree {
                name: String::new(),
                tree: vec![
                    pb::Node31 { depth: 0, group_id: Some(vec![1; 16]), index: None },
                    pb::Node31 { depth: 1, group_id: None, index: Some(0) },
                ],
            }),
        };
        riff(&[
            (b"INPT", input.encode_to_vec()),
            (b"INKD", ink.encode_to_vec()),
            (b"INKS", tree.encode_to_vec()),
        ])
    }

    #[test]
    fn sensor_samples_in_si_units() {
        let d = read_described(&sample_file(), "s.uim", None).unwrap();
        let rec = d.recording;
        assert_eq!(rec.format, InputFormat::Uim);
        let s = &rec.strokes[0].samples;
        assert_eq!(s.len(), 3);
        // 9600 / (3779.53 x 100) m = 96 DIP = 25.4 mm; then 192 DIP.
        assert!((s[0].x_mm - 25.4).abs() < 1e-9 && (s[1].x_mm - 50.8).abs() < 1e-9);
        assert!((s[2].y_mm - 25.4).abs() < 1e-9);
        assert_eq!((s[0].t_s, s[1].t_s, s[2].t_s), (0.0, 0.008, 0.024));
        assert!((s[0].pressure - 0.07).abs() < 1e-12 && (s[2].pressure - 0.01).abs() < 1e-12);
        assert!(rec.channels.time && rec.channels.pressure && !rec.channels.tilt);
        assert!(
            d.found[0].starts_with("UIM 3.1.0: 1 stroke (main ink tree), 1 from sensor data"),
            "{:?}",
            d.found
        );
    }

    #[test]
    fn version_3_0_and_the_spline_fallback() {
        // 3.0.0: HEAD of 3 version bytes (padded), one DATA chunk with the InkObject; ids are
        // strings. Stroke 1 has sensor data, stroke 2 only spline points (DIP, with phantom
        // end points), and the tree lists stroke 2 first.
        let dip = 96.0 / 0.0254;
        let mut input = pb::InputData::decode(&riff_payload_of_sample()[..]).unwrap();
        input.sensor_data[0].id = b"sd-1".to_vec();
        let obj = pb::InkObject30 {
            input_data: Some(input),
            ink_data: Some(pb::InkData30 {
                strokes: vec![
                    pb::Stroke30 { sensor_data_id: b"sd-1".to_vec(), ..Default::default() },
                    pb::Stroke30 {
                        spline_x: vec![0.0, 0.0, 96.0, 96.0],
                        spline_y: vec![0.0, 0.0, 48.0, 48.0],
                        ..Default::default()
                    },
                ],
            }),
            ink_tree: vec![
                pb::Node30 { depth: 0, index: 0, r#type: 0 },
                pb::Node30 { depth: 1, index: 1, r#type: 2 },
                pb::Node30 { depth: 1, index: 0, r#type: 2 },
            ],
            transform: None,
        };
        let payload = obj.encode_to_vec();
        let mut body = b"UINKHEAD\x03\0\0\0\x03\0\0\0DATA".to_vec();
        body.extend_from_slice(&(payload.len() as u32).to_le_bytes());
        body.extend_from_slice(&payload);
        let mut f = b"RIFF".to_vec();
        f.extend_from_slice(&(body.len() as u32).to_le_bytes());
        f.extend_from_slice(&body);
        let d = read_described(&f, "old.uim", None).unwrap();
        assert!(
            d.found[0].starts_with(
                "UIM 3.0.0: 2 strokes (main ink tree), 1 from sensor data, 1 from spline"
            ),
            "{:?}",
            d.found
        );
        let rec = d.recording;
        let s = &rec.strokes[0].samples;
        assert_eq!(s.len(), 2, "phantom end points dropped");
        assert!((s[1].x_mm - 25.4).abs() < 1e-9 && (s[1].y_mm - 12.7).abs() < 1e-9);
        assert!((rec.strokes[1].samples[1].x_mm - 19200.0 / (dip * 100.0) * 1000.0).abs() < 1e-9);
        assert!(!rec.channels.time, "the spline stroke has no time");
    }

    #[test]
    fn strokes_sharing_a_sensor_record_take_their_slices() {
        // No INKS chunk: every stroke of INKD, in order. Offsets 1 and 0 into one record of 3.
        let ink = pb::InkData31 {
            strokes: vec![
                pb::Stroke31 {
                    sensor_data_id: vec![5],
                    sensor_data_offset: 1,
                    ..Default::default()
                },
                pb::Stroke31 {
                    sensor_data_id: vec![5],
                    sensor_data_offset: 0,
                    ..Default::default()
                },
            ],
            unit_scale_factor: 1.0,
            transform: None,
        };
        let f = riff(&[(b"INPT", riff_payload_of_sample()), (b"INKD", ink.encode_to_vec())]);
        let d = read_described(&f, "s.uim", None).unwrap();
        let counts: Vec<usize> = d.recording.strokes.iter().map(|s| s.samples.len()).collect();
        assert_eq!(counts, [2, 1]);
        assert!(d.found[0].contains("(no ink tree: all of INKD)"), "{:?}", d.found);
        assert!((d.recording.strokes[1].samples[0].x_mm - 25.4).abs() < 1e-9);
    }

    /// The INPT payload of [`sample_file`].
    fn riff_payload_of_sample() -> Vec<u8> {
        let f = sample_file();
        let chunks = riff_chunks(&f).unwrap();
        chunks.iter().find(|c| &c.id == b"INPT").unwrap().payload.to_vec()
    }

    #[test]
    fn bad_containers_are_placed() {
        let good = sample_file();
        let e = read_described(&good[..40], "s.uim", None).unwrap_err();
        assert!(e.to_string().starts_with("s.uim: byte 4: RIFF size "), "{e}");
        // A chunk claiming more than there is (the RIFF size fixed up to match the cut).
        let mut cut = good[..good.len() - 10].to_vec();
        let n = (cut.len() - 8) as u32;
        cut[4..8].copy_from_slice(&n.to_le_bytes());
        let e = read_described(&cut, "s.uim", None).unwrap_err();
        assert!(e.to_string().contains(": chunk size "), "{e}");
        assert!(e.to_string().starts_with("s.uim: chunk `INKS` at byte "), "{e}");
        // A bad varint inside a protobuf chunk.
        let bad = riff(&[(
            b"INPT",
            vec![0x12, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff],
        )]);
        let e = read_described(&bad, "s.uim", None).unwrap_err();
        assert!(
            e.to_string().starts_with("s.uim: chunk `INPT` at byte 32: protobuf InputData: "),
            "{e}"
        );
        let mut v = good.clone();
        v[20] = 4;
        let e = read_described(&v, "s.uim", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "s.uim: chunk `HEAD` at byte 12: UIM version 4.1.0: known are 3.0.0 and 3.1.0"
        );
    }
}
