//! reMarkable v6 lines files (`.rm`, header "reMarkable .lines file, version=6"): a stream of
//! blocks, each `u32 LE length, u8 0, u8 min version, u8 current version, u8 type`, then the
//! body. The bodies are tagged values: a varint tag `index << 4 | kind` (kind 0xF a CRDT id:
//! u8 + varint, 0x4 four bytes, 0x8 eight bytes, 0xC a u32-length sub-block, 0x1 one byte).
//!
//! Every line item block (type 5) that is not deleted and holds a line is one stroke: tool (1),
//! colour (2), thickness scale (3), starting length (4), then the points (sub-block 5). A point
//! is `x, y, speed, direction, width, pressure` as six f32 in block version 1 (pressure 0..1,
//! width px), or `x, y: f32, speed, width: u16, direction, pressure: u8` in version 2
//! (pressure / 255, width / 4 px). Eraser strokes (tools 6 and 8) are not ink and are skipped.
//!
//! Units: the tablet's screen pixels at [`REMARKABLE_DPI`] (25.4/226 mm each), the unit rmc
//! and other converters use; x = 0 is the middle of the 1404 px wide page, so x is shifted by
//! 702 px to put the page's left edge at 0, y down from the top. The page is 1404 x 1872 px.
//! Width has no place in our model (it is reported by `inspect`); there are no timestamps,
//! so time is defaulted from path length.

use super::jsonish::count;
use super::{default_sample, Found, RawRecording, RawStroke, MM_PER_IN};
use crate::error::{BristleError, Result};

/// Pixels per inch of the reMarkable screen (1404 x 1872 px).
pub const REMARKABLE_DPI: f64 = 226.0;
const PAGE_PX: [f64; 2] = [1404.0, 1872.0];
const HEADER: &[u8] = b"reMarkable .lines file, version=";
const HEADER_LEN: usize = 43;
const LINE_ITEM_BLOCK: u8 = 5;
const ERASERS: [u32; 2] = [6, 8];

/// Bytes read with a cursor; every read is checked against the end.
struct Cursor<'a> {
    b: &'a [u8],
    pos: usize,
    /// Offset of `b` in the file, for error places.
    base: usize,
}

impl<'a> Cursor<'a> {
    fn err(&self, m: impl Into<String>) -> BristleError {
        BristleError::input(m).at(format!("byte {}", self.base + self.pos))
    }
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8]> {
        if self.b.len() - self.pos < n {
            return Err(
                self.err(format!("{what} needs {n} bytes, {} are left", self.b.len() - self.pos))
            );
        }
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn u8(&mut self, what: &str) -> Result<u8> {
        Ok(self.take(1, what)?[0])
    }
    fn u32(&mut self, what: &str) -> Result<u32> {
        let s = self.take(4, what)?;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    fn varint(&mut self, what: &str) -> Result<u64> {
        let mut v = 0u64;
        for shift in (0..64).step_by(7) {
            let c = self.u8(what)?;
            v |= u64::from(c & 0x7f) << shift;
            if c < 0x80 {
                return Ok(v);
            }
        }
        Err(self.err(format!("{what}: varint longer than 10 bytes")))
    }
    fn at_end(&self) -> bool {
        self.pos >= self.b.len()
    }
    /// Reads a tag and checks it is `index` of `kind`.
    fn tag(&mut self, index: u64, kind: u8, what: &str) -> Result<()> {
        let start = self.pos;
        let tag = self.varint(what)?;
        if tag >> 4 != index || (tag & 0xf) as u8 != kind {
            self.pos = start;
            return Err(self.err(format!(
                "expected {what} (tag {index}/{kind:#x}), found tag {}/{:#x}",
                tag >> 4,
                tag & 0xf
            )));
        }
        Ok(())
    }
    /// Peeks whether the next tag is `index` of `kind`.
    fn has_tag(&self, index: u64, kind: u8) -> bool {
        let mut c = Cursor { b: self.b, pos: self.pos, base: self.base };
        c.varint("tag").is_ok_and(|t| t >> 4 == index && (t & 0xf) as u8 == kind)
    }
    fn id(&mut self, index: u64, what: &str) -> Result<(u8, u64)> {
        self.tag(index, 0xf, what)?;
        Ok((self.u8(what)?, self.varint(what)?))
    }
    fn int(&mut self, index: u64, what: &str) -> Result<u32> {
        self.tag(index, 0x4, what)?;
        self.u32(what)
    }
    fn f32(&mut self, index: u64, what: &str) -> Result<f32> {
        self.tag(index, 0x4, what)?;
        Ok(f32::from_bits(self.u32(what)?))
    }
    fn f64(&mut self, index: u64, what: &str) -> Result<f64> {
        self.tag(index, 0x8, what)?;
        let s = self.take(8, what)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(s);
        Ok(f64::from_le_bytes(a))
    }
    fn sub_block(&mut self, index: u64, what: &str) -> Result<Cursor<'a>> {
        self.tag(index, 0xc, what)?;
        let len = self.u32(what)? as usize;
        let base = self.base + self.pos;
        let body = self.take(len, what)?;
        Ok(Cursor { b: body, pos: 0, base })
    }
}

#[derive(Default)]
struct Tally {
    blocks: usize,
    lines: usize,
    erasers: usize,
    deleted: usize,
    width: Option<(f64, f64)>,
    versions: std::collections::BTreeSet<u8>,
}

pub(crate) fn read(bytes: &[u8]) -> Result<(RawRecording, Found)> {
    if !bytes.starts_with(HEADER) {
        return Err(
            BristleError::input("no \"reMarkable .lines file, version=\" header").at("byte 0")
        );
    }
    let header =
        String::from_utf8_lossy(&bytes[..bytes.len().min(HEADER_LEN)]).trim_end().to_string();
    let version = header[HEADER.len()..].trim();
    if version != "6" {
        return Err(BristleError::input(format!(
            "lines file version {version}: only version 6 is read"
        ))
        .at("byte 0"));
    }
    if bytes.len() < HEADER_LEN {
        return Err(BristleError::input("the file ends inside its 43-byte header").at("byte 0"));
    }
    let mut c = Cursor { b: bytes, pos: HEADER_LEN, base: 0 };
    let mut out = RawRecording {
        strokes: Vec::new(),
        document_size_mm: Some(PAGE_PX.map(|v| v * MM_PER_IN / REMARKABLE_DPI)),
    };
    let mut tally = Tally::default();
    while !c.at_end() {
        let start = c.pos;
        let len = c.u32("block length")? as usize;
        let _unknown = c.u8("block header")?;
        let _min_version = c.u8("block header")?;
        let version = c.u8("block header")?;
        let kind = c.u8("block header")?;
        let base = c.pos;
        if len > c.b.len() - c.pos {
            return Err(BristleError::input(format!(
                "block of type {kind} needs {len} bytes, {} are left",
                c.b.len() - c.pos
            ))
            .at(format!("block at byte {start}")));
        }
        let body = c.take(len, "block")?;
        tally.blocks += 1;
        if kind != LINE_ITEM_BLOCK {
            continue;
        }
        let mut body = Cursor { b: body, pos: 0, base };
        if let Some(stroke) = line_item(&mut body, version, start, &mut tally)? {
            out.strokes.push(stroke);
        }
    }
    let versions: Vec<String> = tally.versions.iter().map(|v| v.to_string()).collect();
    let mut found = vec![format!(
        "{} in {}, line block version {}; {} eraser, {} deleted skipped",
        count(tally.lines, "line"),
        count(tally.blocks, "block"),
        if versions.is_empty() { "-".to_string() } else { versions.join(", ") },
        tally.erasers,
        tally.deleted
    )];
    if let Some((lo, hi)) = tally.width {
        found.push(format!("point width {lo:.3}..{hi:.3} px (not used: no width channel)"));
    }
    found.push("units: screen px at 226 dpi, x shifted by 702 px to the page's left edge".into());
    Ok((out, found))
}

fn line_item(
    c: &mut Cursor<'_>,
    version: u8,
    block_start: usize,
    tally: &mut Tally,
) -> Result<Option<RawStroke>> {
    let place = format!("line block at byte {block_start}");
    let _parent = c.id(1, "parent id")?;
    let _item = c.id(2, "item id")?;
    let _left = c.id(3, "left id")?;
    let _right = c.id(4, "right id")?;
    let deleted = c.int(5, "deleted length")?;
    if deleted > 0 || !c.has_tag(6, 0xc) {
        tally.deleted += 1;
        return Ok(None);
    }
    let mut value = c.sub_block(6, "item value")?;
    let item_type = value.u8("item type")?;
    if item_type != 3 {
        return Err(value.err(format!("line block holds item type {item_type}, not a line (3)")));
    }
    let tool = value.int(1, "tool")?;
    let _color = value.int(2, "colour")?;
    let _thickness = value.f64(3, "thickness scale")?;
    let _starting_length = value.f32(4, "starting length")?;
    let mut points = value.sub_block(5, "points")?;
    if ERASERS.contains(&tool) {
        tally.erasers += 1;
        return Ok(None);
    }
    let size = match version {
        1 => 24,
        2 => 14,
        v => return Err(points.err(format!("line block version {v}: known are 1 and 2"))),
    };
    if !points.b.len().is_multiple_of(size) {
        return Err(points.err(format!(
            "{} bytes of points: not a whole number of {size}-byte points",
            points.b.len()
        )));
    }
    tally.lines += 1;
    tally.versions.insert(version);
    let mut stroke = RawStroke::new(place);
    stroke.has_pressure = true;
    let mm = MM_PER_IN / REMARKABLE_DPI;
    let f =
        |s: &[u8], i: usize| f64::from(f32::from_le_bytes([s[i], s[i + 1], s[i + 2], s[i + 3]]));
    while !points.at_end() {
        let p = points.take(size, "point")?;
        let (x, y) = (f(p, 0), f(p, 4));
        let (width, pressure) = if version == 1 {
            (f(p, 16), f(p, 20))
        } else {
            (f64::from(u16::from_le_bytes([p[10], p[11]])) / 4.0, f64::from(p[13]) / 255.0)
        };
        let w = tally.width.get_or_insert((width, width));
        *w = (w.0.min(width), w.1.max(width));
        let mut s = default_sample((x + PAGE_PX[0] / 2.0) * mm, y * mm);
        s.pressure = pressure;
        stroke.samples.push(s);
    }
    Ok(Some(stroke))
}

#[cfg(test)]
mod tests {
    use super::super::{read_described, InputFormat};
    use super::*;

    fn varint(mut v: u64, out: &mut Vec<u8>) {
        while v >= 0x80 {
            out.push((v as u8) | 0x80);
            v >>= 7;
        }
        out.push(v as u8);
    }
    fn tag(index: u64, kind: u8, out: &mut Vec<u8>) {
        varint(index << 4 | u64::from(kind), out);
    }
    fn id(index: u64, out: &mut Vec<u8>) {
        tag(index, 0xf, out);
        out.push(0);
        varint(7, out);
    }

    /// A file with one line block of `points` (x, y, pressure) in `version`, tool `tool`.
    pub(super) fn file(version: u8, tool: u32, points: &[(f32, f32, f32)]) -> Vec<u8> {
        let mut pts = Vec::new();
        for &(x, y, p) in points {
            pts.extend_from_slice(&x.to_le_bytes());
            pts.extend_from_slice(&y.to_le_bytes());
            if version == 1 {
                for v in [1.0f32, 0.0, 2.0, p] {
                    pts.extend_from_slice(&v.to_le_bytes());
                }
            } else {
                pts.extend_from_slice(&5u16.to_le_bytes());
                pts.extend_from_slice(&8u16.to_le_bytes());
                pts.push(0);
                pts.push((p * 255.0).round() as u8);
            }
        }
        let mut value = vec![3u8];
        tag(1, 4, &mut value);
        value.extend_from_slice(&tool.to_le_bytes());
        tag(2, 4, &mut value);
        value.extend_from_slice(&0u32.to_le_bytes());
        tag(3, 8, &mut value);
        value.extend_from_slice(&2.0f64.to_le_bytes());
        tag(4, 4, &mut value);
        value.extend_from_slice(&0f32.to_le_bytes());
        tag(5, 0xc, &mut value);
        value.extend_from_slice(&(pts.len() as u32).to_le_bytes());
        value.extend_from_slice(&pts);
        let mut body = Vec::new();
        for i in 1..=4 {
            id(i, &mut body);
        }
        tag(5, 4, &mut body);
        body.extend_from_slice(&0u32.to_le_bytes());
        tag(6, 0xc, &mut body);
        body.extend_from_slice(&(value.len() as u32).to_le_bytes());
        body.extend_from_slice(&value);
        let mut f = format!("{:<43}", "reMarkable .lines file, version=6").into_bytes();
        // An unrelated block first (type 9, author ids), then the line.
        f.extend_from_slice(&[2, 0, 0, 0, 0, 1, 1, 9, 0xAA, 0xBB]);
        f.extend_from_slice(&(body.len() as u32).to_le_bytes());
        f.extend_from_slice(&[0, 1, version, LINE_ITEM_BLOCK]);
        f.extend_from_slice(&body);
        f
    }

    #[test]
    fn line_blocks_of_both_point_versions() {
        for version in [1, 2] {
            let bytes = file(version, 13, &[(-702.0, 0.0, 0.2), (0.0, 226.0, 1.0)]);
            let d = read_described(&bytes, "a.rm", None).unwrap();
            let rec = d.recording;
            assert_eq!(rec.format, InputFormat::Remarkable);
            let s = &rec.strokes[0].samples;
            assert_eq!(s.len(), 2);
            assert!(s[0].x_mm.abs() < 1e-12 && (s[1].x_mm - 702.0 * 25.4 / 226.0).abs() < 1e-9);
            assert!((s[1].y_mm - 25.4).abs() < 1e-9);
            assert!((s[0].pressure - 0.2).abs() < 0.003 && s[1].pressure == 1.0);
            assert!(rec.channels.pressure && !rec.channels.time);
            // Time from path length at 100 mm/s.
            let len = (s[1].x_mm - s[0].x_mm).hypot(s[1].y_mm - s[0].y_mm);
            assert!((s[1].t_s - len / 100.0).abs() < 1e-12);
            assert!(d.found[1].starts_with("point width 2.000..2.000 px"), "{:?}", d.found);
        }
        let erased = file(2, 6, &[(0.0, 0.0, 0.5)]);
        assert!(read_described(&erased, "a.rm", None).unwrap().recording.strokes.is_empty());
    }

    #[test]
    fn truncated_and_overlong_blocks_are_placed() {
        let bytes = file(1, 13, &[(0.0, 0.0, 0.5), (1.0, 1.0, 0.5)]);
        let cut = &bytes[..bytes.len() - 3];
        let e = read_described(cut, "a.rm", None).unwrap_err();
        assert!(e.to_string().starts_with("a.rm: block at byte 53: block of type 5 needs "), "{e}");
        let mut long = bytes.clone();
        // The points sub-block claims one byte more than its block holds.
        let at = long.len() - 48 - 4;
        long[at] += 1;
        let e = read_described(&long, "a.rm", None).unwrap_err();
        assert!(e.to_string().contains("points needs 49 bytes, 48 are left"), "{e}");
        let e = read_described(b"reMarkable .lines file, version=5          ", "a.rm", None)
            .unwrap_err();
        assert_eq!(e.to_string(), "a.rm: byte 0: lines file version 5: only version 6 is read");
    }
}
