//! SVG writer: mm-sized document with a matching viewBox, one `<g>` per stroke (paint on the
//! group, inherited), one nonzero `<path id="s<stroke>-b<bristle>">` per bristle, the settings
//! JSON in `<metadata>`.
//!
//! Path data is relative (`c`, `l`) over coordinates rounded once to a fixed grid of
//! [`decimals`] digits, so rounding never accumulates and numbers stay short.

use std::fmt::Write;

use kurbo::{BezPath, PathEl, Point};

use super::{Drawing, Paint};

/// Decimal digits for coordinates: rounding moves a point at most a twentieth of the tolerance.
pub fn decimals(tolerance_mm: f64) -> usize {
    let tol = if tolerance_mm.is_finite() && tolerance_mm > 0.0 {
        tolerance_mm
    } else {
        super::DEFAULT_TOLERANCE_MM
    };
    (10.0 / tol).log10().ceil().clamp(0.0, 9.0) as usize
}

/// Integer coordinates on the 10^-digits grid.
struct Grid {
    scale: f64,
    digits: usize,
}

impl Grid {
    fn new(digits: usize) -> Grid {
        Grid { scale: 10f64.powi(digits as i32), digits }
    }

    fn snap(&self, p: Point) -> (i64, i64) {
        ((p.x * self.scale).round() as i64, (p.y * self.scale).round() as i64)
    }

    /// Writes `v` grid units as a short decimal ("-.25", "3", "1.5").
    fn push(&self, out: &mut String, v: i64) {
        if !out.is_empty() && !out.ends_with(|c: char| c.is_ascii_alphabetic()) && v >= 0 {
            out.push(' ');
        }
        if v < 0 {
            out.push('-');
        }
        let a = v.unsigned_abs();
        let unit = 10u64.pow(self.digits as u32);
        let (int, frac) = (a / unit, a % unit);
        if frac == 0 {
            let _ = write!(out, "{int}");
            return;
        }
        let mut frac_s = format!("{frac:0width$}", width = self.digits);
        while frac_s.ends_with('0') {
            frac_s.pop();
        }
        if int == 0 {
            let _ = write!(out, ".{frac_s}");
        } else {
            let _ = write!(out, "{int}.{frac_s}");
        }
    }

    fn push_pair(&self, out: &mut String, d: (i64, i64)) {
        self.push(out, d.0);
        self.push(out, d.1);
    }
}

/// SVG path data of `path` with coordinates on a `digits` grid.
pub fn path_data(path: &BezPath, digits: usize) -> String {
    let grid = Grid::new(digits);
    let mut out = String::new();
    let mut cur = (0i64, 0i64);
    let mut start = (0i64, 0i64);
    let rel = |p: (i64, i64), from: (i64, i64)| (p.0 - from.0, p.1 - from.1);
    for el in path.elements() {
        match *el {
            PathEl::MoveTo(p) => {
                let q = grid.snap(p);
                out.push('M');
                grid.push_pair(&mut out, q);
                cur = q;
                start = q;
            }
            PathEl::LineTo(p) => {
                let q = grid.snap(p);
                out.push('l');
                grid.push_pair(&mut out, rel(q, cur));
                cur = q;
            }
            PathEl::QuadTo(p1, p2) => {
                let (q1, q2) = (grid.snap(p1), grid.snap(p2));
                out.push('q');
                grid.push_pair(&mut out, rel(q1, cur));
                grid.push_pair(&mut out, rel(q2, cur));
                cur = q2;
            }
            PathEl::CurveTo(p1, p2, p3) => {
                let (q1, q2, q3) = (grid.snap(p1), grid.snap(p2), grid.snap(p3));
                out.push('c');
                grid.push_pair(&mut out, rel(q1, cur));
                grid.push_pair(&mut out, rel(q2, cur));
                grid.push_pair(&mut out, rel(q3, cur));
                cur = q3;
            }
            PathEl::ClosePath => {
                out.push('z');
                cur = start;
            }
        }
    }
    out
}

/// Escapes text for XML character data.
fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            _ => out.push(c),
        }
    }
    out
}

/// Shortest decimal for a view-box number (mm), on the same grid as the paths.
fn number(v: f64, digits: usize) -> String {
    let grid = Grid::new(digits);
    let mut s = String::new();
    grid.push(&mut s, (v * grid.scale).round() as i64);
    if s.starts_with('.') {
        s.insert(0, '0');
    } else if s.starts_with("-.") {
        s.insert(1, '0');
    }
    s
}

/// The document's head: the XML declaration, the `<svg>` element with the view box, and the
/// metadata. [`write_svg`] and [`SvgStream`] both start with it.
pub fn svg_head(view_box_mm: [f64; 4], metadata_json: &str, tolerance_mm: f64) -> String {
    let digits = decimals(tolerance_mm);
    let [x, y, w, h] = view_box_mm;
    let (xs, ys, ws, hs) =
        (number(x, digits), number(y, digits), number(w, digits), number(h, digits));
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{ws}mm\" height=\"{hs}mm\" \
         viewBox=\"{xs} {ys} {ws} {hs}\">"
    );
    let _ = writeln!(out, "<metadata>{}</metadata>", escape_xml(metadata_json));
    out
}

/// The end of the document.
pub const SVG_TAIL: &str = "</svg>\n";

/// Stroke `si`'s group: its paint, then one path per bristle (`(bristle id, path data)` in
/// bristle order).
fn push_group<'a>(
    out: &mut String,
    si: usize,
    paint: &Paint,
    paths: impl Iterator<Item = (u32, &'a str)>,
) {
    let [r, g, b] = paint.color;
    let opacity = paint.opacity.clamp(0.0, 1.0);
    let _ = writeln!(
        out,
        "<g id=\"s{si}\" fill=\"#{r:02x}{g:02x}{b:02x}\" fill-opacity=\"{}\">",
        number(opacity, 4)
    );
    for (id, data) in paths {
        let _ = writeln!(out, "<path id=\"s{si}-b{id}\" fill-rule=\"nonzero\" d=\"{data}\"/>");
    }
    out.push_str("</g>\n");
}

/// The drawing as an SVG document.
pub fn write_svg(d: &Drawing) -> String {
    let digits = decimals(d.tolerance_mm);
    let mut out = svg_head(d.view_box_mm, &d.metadata_json, d.tolerance_mm);
    for (si, stroke) in d.strokes.iter().enumerate() {
        let paths: Vec<(u32, String)> = stroke
            .sweeps
            .iter()
            .filter(|sweep| !sweep.path.elements().is_empty())
            .map(|sweep| (sweep.id, path_data(&sweep.path, digits)))
            .collect();
        push_group(&mut out, si, &stroke.paint, paths.iter().map(|(id, d)| (*id, d.as_str())));
    }
    out.push_str(SVG_TAIL);
    out
}

/// The strokes' groups of an SVG document, written to `out` stroke by stroke as their sweeps
/// come (a stroke's in windows, see [`crate::pipeline::render_vector_streamed`]): the same
/// bytes [`write_svg`] writes between [`svg_head`] and [`SVG_TAIL`]. A bristle's windows are
/// joined into its one path (the path data of subpaths that each start with a move is the data
/// of each, one after another). Until its stroke ends, path data is held in memory, or with
/// [`SvgStream::with_spill`] in a file (so a long stroke holds only an index of its pieces).
pub struct SvgStream<W: std::io::Write> {
    out: W,
    digits: usize,
    /// The current stroke's paths by bristle index: its id and its pieces of path data (in
    /// memory, or offsets and lengths in the spill file).
    paths: std::collections::BTreeMap<usize, (u32, Vec<Piece>)>,
    spill: Option<(std::fs::File, u64)>,
    /// Bytes written so far.
    pub bytes: u64,
}

/// A piece of a bristle's path data.
enum Piece {
    Text(String),
    Spilled { offset: u64, len: usize },
}

fn write_error(e: std::io::Error) -> crate::error::BristleError {
    crate::error::BristleError::internal(format!("cannot write the SVG: {e}"))
}

impl<W: std::io::Write> SvgStream<W> {
    pub fn new(out: W, tolerance_mm: f64) -> SvgStream<W> {
        SvgStream {
            out,
            digits: decimals(tolerance_mm),
            paths: Default::default(),
            spill: None,
            bytes: 0,
        }
    }

    /// Holds the path data waiting for its stroke's end in `file` (read, written and
    /// truncated here) instead of in memory.
    pub fn with_spill(mut self, file: std::fs::File) -> SvgStream<W> {
        self.spill = Some((file, 0));
        self
    }

    /// The writer, once every stroke is done.
    pub fn into_inner(self) -> W {
        self.out
    }

    fn emit(&mut self, text: &[u8]) -> std::io::Result<()> {
        self.bytes += text.len() as u64;
        self.out.write_all(text)
    }

    fn write_group(&mut self, si: usize, paint: &Paint) -> std::io::Result<()> {
        use std::io::{Read, Seek, SeekFrom};
        let mut head = String::new();
        push_group(&mut head, si, paint, std::iter::empty());
        // push_group wrote the group's opening line and "</g>\n".
        let open = head.len() - "</g>\n".len();
        self.emit(&head.as_bytes()[..open])?;
        let paths = std::mem::take(&mut self.paths);
        let mut buf = Vec::new();
        for (id, pieces) in paths.into_values() {
            self.emit(format!("<path id=\"s{si}-b{id}\" fill-rule=\"nonzero\" d=\"").as_bytes())?;
            for piece in pieces {
                match piece {
                    Piece::Text(text) => self.emit(text.as_bytes())?,
                    Piece::Spilled { offset, len } => {
                        let Some((file, _)) = self.spill.as_mut() else {
                            continue;
                        };
                        buf.resize(len, 0);
                        file.seek(SeekFrom::Start(offset))?;
                        file.read_exact(&mut buf)?;
                        let data = std::mem::take(&mut buf);
                        self.emit(&data)?;
                        buf = data;
                    }
                }
            }
            self.emit(b"\"/>\n")?;
        }
        self.emit(b"</g>\n")?;
        if let Some((file, end)) = self.spill.as_mut() {
            file.set_len(0)?;
            *end = 0;
        }
        Ok(())
    }
}

impl<W: std::io::Write> crate::pipeline::VectorSink for SvgStream<W> {
    fn sweeps(
        &mut self,
        _stroke: usize,
        sweeps: Vec<(usize, super::Sweep)>,
    ) -> crate::error::Result<()> {
        use std::io::{Seek, SeekFrom};
        for (index, sweep) in sweeps {
            if sweep.path.elements().is_empty() {
                continue;
            }
            let data = path_data(&sweep.path, self.digits);
            let piece = match self.spill.as_mut() {
                Some((file, end)) => {
                    file.seek(SeekFrom::Start(*end))
                        .and_then(|_| std::io::Write::write_all(file, data.as_bytes()))
                        .map_err(write_error)?;
                    let piece = Piece::Spilled { offset: *end, len: data.len() };
                    *end += data.len() as u64;
                    piece
                }
                None => Piece::Text(data),
            };
            self.paths.entry(index).or_insert_with(|| (sweep.id, Vec::new())).1.push(piece);
        }
        Ok(())
    }

    fn stroke_done(&mut self, stroke: usize, paint: Paint) -> crate::error::Result<()> {
        self.write_group(stroke, &paint).map_err(write_error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stream writes the bytes of `write_svg` between the head and the tail, also when a
    /// bristle's sweep comes in several windows (joined into its one path) and a stroke has
    /// none.
    #[test]
    fn the_stream_writes_the_documents_bytes() {
        use crate::pipeline::VectorSink;
        use crate::vector::{StrokeSweeps, Sweep};
        let square = |x: f64| {
            let mut p = BezPath::new();
            p.move_to((x, 0.0));
            p.line_to((x + 1.0, 0.0));
            p.line_to((x + 1.0, 1.0));
            p.close_path();
            p
        };
        let sweep = |id: u32, path: BezPath| Sweep {
            id,
            path,
            hull_pieces: 1,
            curve_segments: 2,
            fell_back: false,
        };
        let mut joined = square(0.0);
        joined.extend(square(2.0));
        let paint = Paint { color: [10, 20, 30], opacity: 0.4 };
        let drawing = Drawing {
            view_box_mm: [-1.0, -1.0, 5.0, 3.0],
            strokes: vec![
                StrokeSweeps { sweeps: vec![sweep(7, joined), sweep(9, square(5.0))], paint },
                StrokeSweeps { sweeps: vec![], paint },
            ],
            metadata_json: "{\"a\":1}".into(),
            tolerance_mm: 0.01,
        };
        let mut stream = SvgStream::new(Vec::new(), 0.01);
        stream.sweeps(0, vec![(0, sweep(7, square(0.0))), (3, sweep(9, square(5.0)))]).unwrap();
        stream.sweeps(0, vec![(0, sweep(7, square(2.0)))]).unwrap();
        stream.stroke_done(0, paint).unwrap();
        stream.stroke_done(1, paint).unwrap();
        let bytes = stream.bytes;
        let groups = String::from_utf8(stream.into_inner()).unwrap();
        assert_eq!(bytes as usize, groups.len());
        let streamed =
            svg_head(drawing.view_box_mm, &drawing.metadata_json, 0.01) + &groups + SVG_TAIL;
        assert_eq!(streamed, write_svg(&drawing));
        assert_eq!(groups.matches("<path id=\"s0-b7\"").count(), 1);
        // The same through a spill file.
        let spill_path =
            std::env::temp_dir().join(format!("bristle-svg-spill-{}", std::process::id()));
        let spill = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(&spill_path)
            .unwrap();
        let mut stream = SvgStream::new(Vec::new(), 0.01).with_spill(spill);
        stream.sweeps(0, vec![(0, sweep(7, square(0.0))), (3, sweep(9, square(5.0)))]).unwrap();
        stream.sweeps(0, vec![(0, sweep(7, square(2.0)))]).unwrap();
        stream.stroke_done(0, paint).unwrap();
        stream.stroke_done(1, paint).unwrap();
        let spilled = String::from_utf8(stream.into_inner()).unwrap();
        let _ = std::fs::remove_file(&spill_path);
        assert_eq!(spilled, groups);
    }

    #[test]
    fn digits_follow_the_tolerance() {
        assert_eq!(decimals(0.01), 3);
        assert_eq!(decimals(0.1), 2);
        assert_eq!(decimals(0.001), 4);
        assert_eq!(decimals(f64::NAN), 3);
    }

    #[test]
    fn relative_data_does_not_accumulate_rounding() {
        let mut p = BezPath::new();
        p.move_to((0.0004, 1.2344));
        for k in 1..=1000 {
            p.line_to((0.0004 + 0.0013 * k as f64, 1.2344));
        }
        p.close_path();
        let d = path_data(&p, 3);
        assert!(d.starts_with("M0 1.234l"), "{d}");
        // Sum of the relative x steps lands on the rounded absolute end, 1.3004 -> 1.3.
        let steps: i64 = d
            .trim_start_matches("M0 1.234")
            .split('l')
            .filter(|s| !s.is_empty())
            .map(|s| {
                let x = s.trim_end_matches('z').split(' ').next().unwrap_or("0");
                (x.parse::<f64>().unwrap() * 1000.0).round() as i64
            })
            .sum();
        assert_eq!(steps, 1300);
        assert_eq!(number(-0.25, 3), "-0.25");
        assert_eq!(number(12.0, 3), "12");
    }
}
