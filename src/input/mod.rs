//! Recordings: every supported stylus format read into one in-memory model.
//!
//! Owns [`Recording`] (strokes of [`Sample`]s in document millimetres, seconds, pressure 0..1,
//! tilt, twist) and the readers that build it from bytes. Readers never touch the file system:
//! the CLI reads the bytes and names the file for error messages.
//!
//! Each reader (one file per format) turns its file into [`RawStroke`]s in document space and
//! hands them to [`finish`], which applies the rules shared by every format: pressure 0 is
//! hover and splits strokes, empty strokes are dropped, missing time is synthesised from arc
//! length at [`SYNTHETIC_SPEED_MM_PER_S`], every value must be finite and time must not run
//! backwards. docs/INPUT.md describes the formats, units and defaults for users.

mod excalidraw;
mod freehand;
mod inkml;
mod json;
mod jsonish;
mod mypaint;
mod remarkable;
mod rnote;
mod sniff;
pub mod summary;
mod svg;
mod tldraw;
mod uim;
mod uim_schema;
mod xopp;

use serde::{Deserialize, Serialize};

use crate::error::{BristleError, Result};

/// Pressure given to samples of a file without a pressure channel.
pub const DEFAULT_PRESSURE: f64 = 0.5;
/// Pen speed used to synthesise time for files without a time channel, mm/s.
pub const SYNTHETIC_SPEED_MM_PER_S: f64 = 100.0;
/// Pixels per inch for formats that store pixels (MyPaint, SVG user units, JSON "px" default).
pub const DEFAULT_DPI: f64 = 96.0;
pub const MM_PER_IN: f64 = 25.4;
/// Most samples one recording may hold: about 6 hours of pen-down time at 240 Hz (an hour of
/// handwriting holds well under a million). Reading takes about 200 bytes a sample, so a file
/// at the cap takes about 1 GB.
pub const MAX_SAMPLES: usize = 5_000_000;
/// Most strokes one recording may hold, empty ones included: an hour of handwriting holds
/// about ten thousand.
pub const MAX_STROKES: usize = 1_000_000;
/// Most bytes one input may hold, after inflating when it is gzip (a guard against gzip
/// bombs): room for [`MAX_SAMPLES`] samples at 100 bytes each, more than our JSON with every
/// channel needs.
pub const MAX_INPUT_BYTES: u64 = 512 << 20;

/// Caps on what one input may hold, so that an untrusted file is refused rather than
/// exhausting memory: its bytes (after inflating), its strokes and its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadLimits {
    pub max_bytes: u64,
    pub max_strokes: usize,
    pub max_samples: usize,
}

impl ReadLimits {
    /// [`MAX_INPUT_BYTES`], [`MAX_STROKES`], [`MAX_SAMPLES`].
    pub const DEFAULT: ReadLimits = ReadLimits {
        max_bytes: MAX_INPUT_BYTES,
        max_strokes: MAX_STROKES,
        max_samples: MAX_SAMPLES,
    };
    /// No caps (`--no-limits`): a file is read whatever it holds.
    pub const NONE: ReadLimits =
        ReadLimits { max_bytes: u64::MAX, max_strokes: usize::MAX, max_samples: usize::MAX };
}

impl Default for ReadLimits {
    fn default() -> Self {
        ReadLimits::DEFAULT
    }
}

/// JSON values a file of a format read as a JSON tree may hold per sample of the sample cap
/// (a point is an array or object of 3 or 4 values): at most 20 M values, about 1.4 GB as a
/// tree, at the default caps.
pub const JSON_VALUES_PER_SAMPLE: usize = 4;

/// Counts the samples and strokes a reader makes against the [`ReadLimits`], so that a file is
/// refused as soon as it passes a cap, before the rest of it is turned into samples (a 512 MiB
/// file of four-byte InkML points would otherwise become 134 million samples, 25 GB, before
/// [`finish`] counted them).
pub(crate) struct Budget {
    limits: ReadLimits,
    samples: usize,
    strokes: usize,
}

impl Budget {
    pub(crate) fn new(limits: &ReadLimits) -> Budget {
        Budget { limits: *limits, samples: 0, strokes: 0 }
    }

    /// Counts `n` more samples.
    pub(crate) fn samples(&mut self, n: usize) -> Result<()> {
        self.samples = self.samples.saturating_add(n);
        if self.samples > self.limits.max_samples {
            return Err(past_limit(self.limits.max_samples, "samples"));
        }
        Ok(())
    }

    /// Counts one more stroke.
    pub(crate) fn stroke(&mut self) -> Result<()> {
        self.strokes = self.strokes.saturating_add(1);
        if self.strokes > self.limits.max_strokes {
            return Err(past_limit(self.limits.max_strokes, "strokes"));
        }
        Ok(())
    }

    /// Most XML elements a file may hold before it is parsed into a tree (about 100 bytes an
    /// element): four a stroke, and 10,000 more.
    fn max_xml_elements(&self) -> usize {
        self.limits.max_strokes.saturating_mul(4).saturating_add(10_000)
    }
}

/// The error of an input found past one of its [`ReadLimits`] while it is read.
pub(crate) fn past_limit(limit: usize, what: &str) -> BristleError {
    BristleError::input(format!(
        "more than {limit} {what}, the limit; pass --no-limits to read it anyway"
    ))
}

/// The error of an input past one of its [`ReadLimits`].
pub(crate) fn over_limit(
    count: impl std::fmt::Display,
    what: &str,
    limit: impl std::fmt::Display,
) -> BristleError {
    BristleError::input(format!(
        "{count} {what}, more than the limit of {limit}; pass --no-limits to read it anyway"
    ))
}

/// Pen tilt: altitude above the canvas plane and azimuth within it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tilt {
    /// Angle between the pen axis and the canvas plane, rad: pi/2 is a vertical pen.
    pub altitude_rad: f64,
    /// Direction the pen leans toward, in the canvas plane, rad from +x toward +y
    /// (document space, y down).
    pub azimuth_rad: f64,
}

impl Tilt {
    pub const VERTICAL: Tilt = Tilt { altitude_rad: std::f64::consts::FRAC_PI_2, azimuth_rad: 0.0 };

    /// Unit vector along the pen from its tip toward its back end, in document space
    /// (x right, y down, z out of the canvas toward the artist).
    pub fn axis(&self) -> [f64; 3] {
        let (sa, ca) = self.altitude_rad.sin_cos();
        let (sz, cz) = self.azimuth_rad.sin_cos();
        [ca * cz, ca * sz, sa]
    }

    /// Tilt from the two plane angles tablets report (InkML OTx/OTy, our JSON tilt_x/tilt_y):
    /// the angle of the pen from the canvas normal within the x-z and the y-z plane, rad,
    /// positive when the back end of the pen leans toward +x (+y).
    pub fn from_plane_angles(tilt_x_rad: f64, tilt_y_rad: f64) -> Tilt {
        let (dx, dy) = (tilt_x_rad.tan(), tilt_y_rad.tan());
        let lean = dx.hypot(dy);
        if !lean.is_finite() {
            // A plane angle of 90 deg: the pen lies on the canvas.
            let azimuth = if lean.is_nan() { 0.0 } else { dy.atan2(dx) };
            return Tilt { altitude_rad: 0.0, azimuth_rad: azimuth };
        }
        let azimuth = if lean == 0.0 { 0.0 } else { dy.atan2(dx) };
        Tilt { altitude_rad: 1.0f64.atan2(lean), azimuth_rad: azimuth }
    }
}

/// One stylus sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time since the recording's start, s (non-decreasing within a stroke).
    pub t_s: f64,
    /// Position in document space, mm (origin top-left, y down).
    pub x_mm: f64,
    pub y_mm: f64,
    /// Normalised pressure, 0..1.
    pub pressure: f64,
    pub tilt: Tilt,
    /// Barrel rotation, rad.
    pub twist_rad: f64,
}

/// One pen-down stroke. A stroke of one sample is kept: it is a dab.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Stroke {
    pub samples: Vec<Sample>,
}

/// Which channels a file supplied (true) and which were filled with defaults (false). A channel
/// counts as supplied only when every stroke of the recording carries it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Channels {
    pub time: bool,
    pub pressure: bool,
    pub tilt: bool,
    pub twist: bool,
}

/// The input formats we read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InputFormat {
    Json,
    Inkml,
    Mypaint,
    Xopp,
    Svg,
    Rnote,
    Uim,
    Tldraw,
    Excalidraw,
    Remarkable,
    #[serde(rename = "perfect-freehand")]
    Freehand,
}

impl InputFormat {
    /// Formats whose reader parses the whole file into a JSON tree first.
    fn is_json_tree(self) -> bool {
        matches!(
            self,
            InputFormat::Rnote
                | InputFormat::Tldraw
                | InputFormat::Excalidraw
                | InputFormat::Freehand
        )
    }

    pub const ALL: [InputFormat; 11] = [
        InputFormat::Json,
        InputFormat::Inkml,
        InputFormat::Mypaint,
        InputFormat::Xopp,
        InputFormat::Svg,
        InputFormat::Rnote,
        InputFormat::Uim,
        InputFormat::Tldraw,
        InputFormat::Excalidraw,
        InputFormat::Remarkable,
        InputFormat::Freehand,
    ];

    /// The name used on the command line (`--input-format`) and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            InputFormat::Json => "json",
            InputFormat::Inkml => "inkml",
            InputFormat::Mypaint => "mypaint",
            InputFormat::Xopp => "xopp",
            InputFormat::Svg => "svg",
            InputFormat::Rnote => "rnote",
            InputFormat::Uim => "uim",
            InputFormat::Tldraw => "tldraw",
            InputFormat::Excalidraw => "excalidraw",
            InputFormat::Remarkable => "remarkable",
            InputFormat::Freehand => "perfect-freehand",
        }
    }

    /// Every format name, comma separated, for messages.
    pub fn names() -> String {
        InputFormat::ALL.map(InputFormat::name).join(", ")
    }

    /// Parses a format name (case-insensitive), as given to `--input-format`.
    pub fn from_name(name: &str) -> Result<InputFormat> {
        let lower = name.to_ascii_lowercase();
        let lower = if lower == "freehand" { "perfect-freehand".to_string() } else { lower };
        InputFormat::ALL.into_iter().find(|f| f.name() == lower).ok_or_else(|| {
            BristleError::usage(format!(
                "unknown input format `{name}` (known: {})",
                InputFormat::names()
            ))
        })
    }

    /// The format a file extension stands for (case-insensitive, without the dot).
    pub fn from_extension(ext: &str) -> Option<InputFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "json" => Some(InputFormat::Json),
            "inkml" | "ink" => Some(InputFormat::Inkml),
            "dat" | "events" => Some(InputFormat::Mypaint),
            "xopp" | "xoj" => Some(InputFormat::Xopp),
            "svg" | "svgz" => Some(InputFormat::Svg),
            "rnote" => Some(InputFormat::Rnote),
            "uim" => Some(InputFormat::Uim),
            "tldr" => Some(InputFormat::Tldraw),
            "excalidraw" | "excalidrawlib" => Some(InputFormat::Excalidraw),
            "rm" => Some(InputFormat::Remarkable),
            _ => None,
        }
    }
}

impl std::fmt::Display for InputFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for InputFormat {
    type Err = BristleError;
    fn from_str(s: &str) -> Result<InputFormat> {
        InputFormat::from_name(s)
    }
}

/// A whole recording: strokes in drawing order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recording {
    pub strokes: Vec<Stroke>,
    /// Page size in mm when the file states one.
    pub document_size_mm: Option<[f64; 2]>,
    pub channels: Channels,
    pub format: InputFormat,
}

impl Recording {
    /// Number of samples over all strokes.
    pub fn sample_count(&self) -> usize {
        self.strokes.iter().map(|s| s.samples.len()).sum()
    }
}

/// Reads a recording from `bytes` within the default [`ReadLimits`]. `name` is the file name
/// (used to choose the format by extension when `format` is `None` and the content does not
/// tell); errors carry it.
pub fn read_recording(bytes: &[u8], name: &str, format: Option<InputFormat>) -> Result<Recording> {
    read_recording_with(bytes, name, format, &ReadLimits::DEFAULT)
}

/// [`read_recording`] within `limits`.
pub fn read_recording_with(
    bytes: &[u8],
    name: &str,
    format: Option<InputFormat>,
    limits: &ReadLimits,
) -> Result<Recording> {
    read_described_with(bytes, name, format, limits).map(|d| d.recording)
}

/// A recording with what its reader found on the way (shapes, elements, point encodings,
/// units, what was skipped), for `bristle inspect`.
#[derive(Debug, Clone, PartialEq)]
pub struct Described {
    pub recording: Recording,
    /// One line each, e.g. "5 draw shapes, 0 highlight shapes".
    pub found: Vec<String>,
}

/// [`read_recording`], keeping the reader's notes of what it found.
pub fn read_described(bytes: &[u8], name: &str, format: Option<InputFormat>) -> Result<Described> {
    read_described_with(bytes, name, format, &ReadLimits::DEFAULT)
}

/// [`read_described`] within `limits`.
pub fn read_described_with(
    bytes: &[u8],
    name: &str,
    format: Option<InputFormat>,
    limits: &ReadLimits,
) -> Result<Described> {
    read_any(bytes, name, format, limits).map_err(|e| e.in_file(name))
}

fn read_any(
    bytes: &[u8],
    name: &str,
    format: Option<InputFormat>,
    limits: &ReadLimits,
) -> Result<Described> {
    if bytes.is_empty() {
        return Err(BristleError::input("file is empty").at("line 1"));
    }
    if bytes.len() as u64 > limits.max_bytes {
        return Err(over_limit(bytes.len(), "bytes", limits.max_bytes));
    }
    let inflated;
    let mut sniffed = None;
    let content: &[u8] = if sniff::is_gzip(bytes) {
        inflated = sniff::gunzip(bytes, limits.max_bytes)?;
        &inflated
    } else {
        // Xournal++ always writes gzip; uncompressed Xournal XML is accepted too. Content of
        // another known format in a file named .xopp is read as that format.
        let found = sniff::sniff(bytes);
        sniffed = Some(found);
        let found = found.map(|s| s.format);
        let forced_xopp = format == Some(InputFormat::Xopp) && found != Some(InputFormat::Xopp);
        let named_xopp = format.is_none()
            && found.is_none()
            && sniff::format_of_extension(name) == Some(InputFormat::Xopp);
        if forced_xopp || named_xopp {
            return Err(BristleError::input(
                "not a gzip file (an .xopp file is gzip-compressed Xournal++ XML)",
            )
            .at("byte 0"));
        }
        bytes
    };
    let format = match format {
        Some(f) => f,
        None => sniff::choose(sniffed.unwrap_or_else(|| sniff::sniff(content)), name)?,
    };
    let budget = &mut Budget::new(limits);
    // The readers of the five older formats stop at the first stroke or sample past a cap;
    // the others are capped by `finish` once read. Those that parse JSON into a tree are
    // bounded before it is built: the tree costs about 70 bytes a value (a 112 MB array of
    // 8 M points took 2.3 GB), and every value but the file's is preceded by a comma or opens
    // a container, so those bytes bound the values.
    if format.is_json_tree() {
        let values = content.iter().filter(|&&b| matches!(b, b',' | b'[' | b'{')).count();
        let allowed = limits.max_samples.saturating_mul(JSON_VALUES_PER_SAMPLE);
        if values > allowed {
            return Err(over_limit(
                values,
                "JSON values",
                format!("{allowed} ({JSON_VALUES_PER_SAMPLE} per sample of the sample limit)"),
            ));
        }
    }
    let (raw, found) = match format {
        InputFormat::Json => (json::read(content, budget)?, Vec::new()),
        InputFormat::Inkml => (inkml::read(content, budget)?, Vec::new()),
        InputFormat::Mypaint => (mypaint::read(content, budget)?, Vec::new()),
        InputFormat::Xopp => (xopp::read(content, budget)?, Vec::new()),
        InputFormat::Svg => (svg::read(content, budget)?, Vec::new()),
        InputFormat::Rnote => rnote::read(content)?,
        InputFormat::Uim => uim::read(content)?,
        InputFormat::Tldraw => tldraw::read(content)?,
        InputFormat::Excalidraw => excalidraw::read(content)?,
        InputFormat::Remarkable => remarkable::read(content)?,
        InputFormat::Freehand => freehand::read(content)?,
    };
    Ok(Described { recording: finish(raw, format, limits)?, found })
}

/// What a reader noted about a file, one line each (see [`Described::found`]).
pub(crate) type Found = Vec<String>;

/// A stroke as a reader produced it, with the channels it really carried. Samples whose
/// channel was absent hold the default value (time is filled in by [`finish`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct RawStroke {
    pub samples: Vec<Sample>,
    /// Where the stroke came from, for error messages ("trace 3", "line 12").
    pub place: String,
    /// For each sample, where it came from when that differs from "sample i" (e.g. MyPaint
    /// line numbers); empty otherwise.
    pub sample_places: Vec<String>,
    pub has_time: bool,
    pub has_pressure: bool,
    pub has_tilt: bool,
    pub has_twist: bool,
}

impl RawStroke {
    pub fn new(place: impl Into<String>) -> RawStroke {
        RawStroke { place: place.into(), ..RawStroke::default() }
    }

    fn sample_place(&self, i: usize) -> String {
        match self.sample_places.get(i) {
            Some(p) => p.clone(),
            None => format!("{}, sample {}", self.place, i + 1),
        }
    }
}

/// What a reader found in a file.
#[derive(Debug, Clone, Default)]
pub(crate) struct RawRecording {
    pub strokes: Vec<RawStroke>,
    pub document_size_mm: Option<[f64; 2]>,
}

/// The rules every format shares: validation, hover splitting, dropping empty strokes,
/// synthetic time, channel bookkeeping.
fn finish(raw: RawRecording, format: InputFormat, limits: &ReadLimits) -> Result<Recording> {
    if raw.strokes.len() > limits.max_strokes {
        return Err(over_limit(raw.strokes.len(), "strokes", limits.max_strokes));
    }
    let total: usize = raw.strokes.iter().map(|s| s.samples.len()).sum();
    if total > limits.max_samples {
        return Err(over_limit(total, "samples", limits.max_samples));
    }
    if let Some([w, h]) = raw.document_size_mm {
        if !(w.is_finite() && h.is_finite() && w >= 0.0 && h >= 0.0) {
            return Err(BristleError::input(format!("invalid document size {w} x {h} mm")));
        }
    }
    let mut channels = Channels { time: true, pressure: true, tilt: true, twist: true };
    let mut strokes: Vec<Stroke> = Vec::new();
    let mut timed: Vec<bool> = Vec::new();
    let mut any = false;
    for raw_stroke in &raw.strokes {
        validate(raw_stroke)?;
        let mut current = Stroke::default();
        for s in &raw_stroke.samples {
            if raw_stroke.has_pressure && s.pressure <= 0.0 {
                // Hover: the pen is above the canvas; a stroke ends here.
                if !current.samples.is_empty() {
                    strokes.push(std::mem::take(&mut current));
                    timed.push(raw_stroke.has_time);
                }
                continue;
            }
            current.samples.push(*s);
        }
        if !current.samples.is_empty() {
            strokes.push(current);
            timed.push(raw_stroke.has_time);
        }
        if !raw_stroke.samples.is_empty() {
            any = true;
            channels.time &= raw_stroke.has_time;
            channels.pressure &= raw_stroke.has_pressure;
            channels.tilt &= raw_stroke.has_tilt;
            channels.twist &= raw_stroke.has_twist;
        }
    }
    if !any {
        channels = Channels::default();
    }
    synthesize_time(&mut strokes, &timed);
    Ok(Recording { strokes, document_size_mm: raw.document_size_mm, channels, format })
}

fn validate(stroke: &RawStroke) -> Result<()> {
    let mut last_t: Option<f64> = None;
    for (i, s) in stroke.samples.iter().enumerate() {
        let values = [
            ("x", s.x_mm),
            ("y", s.y_mm),
            ("time", s.t_s),
            ("pressure", s.pressure),
            ("tilt altitude", s.tilt.altitude_rad),
            ("tilt azimuth", s.tilt.azimuth_rad),
            ("twist", s.twist_rad),
        ];
        for (what, v) in values {
            if !v.is_finite() {
                return Err(BristleError::input(format!("{what} is {v}, not a finite number"))
                    .at(stroke.sample_place(i)));
            }
        }
        if !(0.0..=1.0).contains(&s.pressure) {
            return Err(BristleError::input(format!(
                "pressure {} is outside 0..1 after normalisation",
                s.pressure
            ))
            .at(stroke.sample_place(i)));
        }
        if stroke.has_time {
            if s.t_s < 0.0 {
                return Err(BristleError::input(format!("negative time {} s", shown(s.t_s)))
                    .at(stroke.sample_place(i)));
            }
            if let Some(prev) = last_t {
                if s.t_s < prev {
                    return Err(BristleError::input(format!(
                        "time runs backwards ({} s after {} s)",
                        shown(s.t_s),
                        shown(prev)
                    ))
                    .at(stroke.sample_place(i)));
                }
            }
            last_t = Some(s.t_s);
        }
    }
    Ok(())
}

/// Gives strokes without a time channel the time a pen moving at [`SYNTHETIC_SPEED_MM_PER_S`]
/// would take, including the pen-up travel from the previous stroke's end.
fn synthesize_time(strokes: &mut [Stroke], timed: &[bool]) {
    let mut clock = 0.0;
    let mut last: Option<(f64, f64)> = None;
    for (stroke, &has_time) in strokes.iter_mut().zip(timed) {
        if has_time {
            if let Some(s) = stroke.samples.last() {
                clock = s.t_s;
                last = Some((s.x_mm, s.y_mm));
            }
            continue;
        }
        for s in &mut stroke.samples {
            if let Some((x, y)) = last {
                clock += (s.x_mm - x).hypot(s.y_mm - y) / SYNTHETIC_SPEED_MM_PER_S;
            }
            s.t_s = clock;
            last = Some((s.x_mm, s.y_mm));
        }
    }
}

/// A number for a message: rounded to 9 decimals so unit conversions do not show as
/// 0.004999999999999999.
pub(crate) fn shown(v: f64) -> f64 {
    if v.is_finite() && v.abs() < 1e9 {
        (v * 1e9).round() / 1e9
    } else {
        v
    }
}

/// A sample at a position with every other channel at its default (time 0 until
/// [`finish`] fills it in).
pub(crate) fn default_sample(x_mm: f64, y_mm: f64) -> Sample {
    Sample {
        t_s: 0.0,
        x_mm,
        y_mm,
        pressure: DEFAULT_PRESSURE,
        tilt: Tilt::VERTICAL,
        twist_rad: 0.0,
    }
}

/// Line number (1-based) of byte offset `pos` in `text`.
pub(crate) fn line_of(text: &str, pos: usize) -> usize {
    let end = pos.min(text.len());
    text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Decodes UTF-8 (skipping a byte-order mark) with a clear error.
pub(crate) fn utf8(bytes: &[u8]) -> Result<&str> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    std::str::from_utf8(bytes).map_err(|e| {
        let text = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or("");
        BristleError::input("text is not valid UTF-8").at(format!(
            "line {}, byte {}",
            line_of(text, text.len()),
            e.valid_up_to()
        ))
    })
}

/// Parses XML with roxmltree, turning its error into "line L, column C: message".
pub(crate) fn parse_xml<'a>(text: &'a str, budget: &Budget) -> Result<roxmltree::Document<'a>> {
    check_xml(text, budget)?;
    let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    roxmltree::Document::parse_with_options(text, opts).map_err(|e| xml_error(text, &e))
}

/// Deepest element nesting we accept; real recordings use a handful of levels, and far deeper
/// documents would overflow the stack of the recursive XML parsers.
pub const MAX_XML_DEPTH: usize = 1000;

/// Refuses XML nested deeper than [`MAX_XML_DEPTH`] or holding more elements than `budget`
/// allows, by a quick scan of the tags (before any parser builds a tree of it).
pub(crate) fn check_xml(text: &str, budget: &Budget) -> Result<()> {
    check_xml_shape(text, budget.max_xml_elements())
}

/// [`check_xml`] with the element cap given.
fn check_xml_shape(text: &str, max_elements: usize) -> Result<()> {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut elements = 0usize;
    let mut i = 0;
    while let Some(off) = b[i..].iter().position(|&c| c == b'<') {
        i += off + 1;
        let rest = &b[i..];
        let skip_to = |end: &[u8]| {
            rest.windows(end.len()).position(|w| w == end).map_or(b.len(), |p| i + p + end.len())
        };
        match b.get(i) {
            Some(b'/') => depth = depth.saturating_sub(1),
            // Comments, CDATA and processing instructions may hold a `<` that opens nothing.
            Some(b'!') if rest.starts_with(b"!--") => i = skip_to(b"-->"),
            Some(b'!') if rest.starts_with(b"![CDATA[") => i = skip_to(b"]]>"),
            Some(b'?') => i = skip_to(b"?>"),
            Some(b'!') | None => {}
            Some(_) => {
                let end = b[i..].iter().position(|&c| c == b'>').map_or(b.len(), |e| i + e);
                elements += 1;
                if elements > max_elements {
                    return Err(past_limit(max_elements, "XML elements")
                        .at(format!("line {}", line_of(text, i))));
                }
                if end == 0 || b.get(end - 1) != Some(&b'/') {
                    depth += 1;
                    if depth > MAX_XML_DEPTH {
                        return Err(BristleError::input(format!(
                            "elements nested more than {MAX_XML_DEPTH} deep"
                        ))
                        .at(format!("line {}", line_of(text, i))));
                    }
                }
                i = end;
            }
        }
    }
    Ok(())
}

/// A roxmltree error as "line L, column C: malformed XML: ..."; a file that ends too early is
/// placed at its end (roxmltree reports the start).
pub(crate) fn xml_error(text: &str, e: &roxmltree::Error) -> BristleError {
    let (row, col) = match e {
        roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode => {
            let line = text.rsplit('\n').next().unwrap_or("");
            (line_of(text, text.len()), line.chars().count() + 1)
        }
        _ => (e.pos().row as usize, e.pos().col as usize),
    };
    let message = e.to_string();
    let message = message.split(" at ").next().unwrap_or(&message);
    BristleError::input(format!("malformed XML: {message}")).at(format!("line {row}, column {col}"))
}

/// Line of an XML node's start, for error places.
pub(crate) fn node_line(doc: &roxmltree::Document<'_>, node: roxmltree::Node<'_, '_>) -> u32 {
    doc.text_pos_at(node.range().start).row
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(samples: Vec<Sample>, has_pressure: bool, has_time: bool) -> RawRecording {
        let mut s = RawStroke::new("stroke 1");
        s.samples = samples;
        s.has_pressure = has_pressure;
        s.has_time = has_time;
        RawRecording { strokes: vec![s], document_size_mm: None }
    }

    fn at(x: f64, p: f64) -> Sample {
        Sample { pressure: p, ..default_sample(x, 0.0) }
    }

    #[test]
    fn zero_pressure_splits_and_single_samples_are_dabs() {
        let r = raw(vec![at(0.0, 0.2), at(1.0, 0.0), at(2.0, 0.3), at(3.0, 0.0)], true, false);
        let rec = finish(r, InputFormat::Json, &ReadLimits::DEFAULT).unwrap();
        assert_eq!(rec.strokes.len(), 2);
        assert_eq!(rec.strokes[0].samples.len(), 1);
        assert_eq!(rec.strokes[1].samples[0].x_mm, 2.0);
        // Synthetic time: 2 mm of travel at 100 mm/s.
        assert!((rec.strokes[1].samples[0].t_s - 0.02).abs() < 1e-12);
        assert!(rec.channels.pressure && !rec.channels.time);
    }

    #[test]
    fn synthetic_time_follows_arc_length() {
        let r = raw(vec![at(0.0, 0.5), at(3.0, 0.5), at(3.0, 0.5), at(13.0, 0.5)], false, false);
        let rec = finish(r, InputFormat::Json, &ReadLimits::DEFAULT).unwrap();
        let t: Vec<f64> = rec.strokes[0].samples.iter().map(|s| s.t_s).collect();
        assert_eq!(t.len(), 4);
        assert!((t[1] - 0.03).abs() < 1e-12 && (t[2] - 0.03).abs() < 1e-12);
        assert!((t[3] - 0.13).abs() < 1e-12);
    }

    #[test]
    fn backwards_time_names_the_sample() {
        let mut a = at(0.0, 0.5);
        a.t_s = 1.0;
        let mut b = at(1.0, 0.5);
        b.t_s = 0.5;
        let err = finish(raw(vec![a, b], false, true), InputFormat::Json, &ReadLimits::DEFAULT)
            .unwrap_err();
        assert_eq!(err.to_string(), "stroke 1, sample 2: time runs backwards (0.5 s after 1 s)");
    }

    #[test]
    fn strokes_and_samples_past_the_caps_are_refused() {
        let limits = ReadLimits { max_bytes: 1000, max_strokes: 2, max_samples: 3 };
        let mut r = raw(vec![at(0.0, 0.5), at(1.0, 0.5), at(2.0, 0.5)], true, false);
        assert!(finish(r.clone(), InputFormat::Json, &limits).is_ok());
        r.strokes[0].samples.push(at(3.0, 0.5));
        let err = finish(r.clone(), InputFormat::Json, &limits).unwrap_err();
        assert_eq!(
            err.to_string(),
            "4 samples, more than the limit of 3; pass --no-limits to read it anyway"
        );
        assert!(finish(r.clone(), InputFormat::Json, &ReadLimits::NONE).is_ok());
        // Empty strokes count: they cost memory too.
        r.strokes.extend([RawStroke::new("stroke 2"), RawStroke::new("stroke 3")]);
        let err = finish(r, InputFormat::Json, &limits).unwrap_err();
        assert!(err.to_string().starts_with("3 strokes, more than the limit of 2"), "{err}");
        let err = read_recording_with(
            b"{\"strokes\": []}",
            "big.json",
            None,
            &ReadLimits { max_bytes: 10, ..limits },
        )
        .unwrap_err();
        assert!(err.to_string().starts_with("big.json: 15 bytes, more than the limit of 10"));
    }

    #[test]
    fn readers_refuse_as_soon_as_a_cap_is_passed() {
        let limits = ReadLimits { max_bytes: 1 << 20, max_strokes: 2, max_samples: 3 };
        let read = |bytes: &[u8], name: &str| read_recording_with(bytes, name, None, &limits);
        let err = read(b"0 0 0 1\n1 1 1 1\n2 2 2 1\n3 3 3 1\n", "t.dat").unwrap_err();
        assert_eq!(
            err.to_string(),
            "t.dat: line 4: more than 3 samples, the limit; pass --no-limits to read it anyway"
        );
        let xopp = |strokes: &str| {
            format!("<xournal><page width=\"100\" height=\"100\">{strokes}</page></xournal>")
        };
        let one = "<stroke width=\"1\">0 0 1 1</stroke>";
        assert!(read(xopp(one).as_bytes(), "t.xopp").is_ok());
        let err = read(xopp(&one.repeat(2)).as_bytes(), "t.xopp").unwrap_err();
        assert!(err.to_string().contains("stroke 2: more than 3 samples, the limit"), "{err}");
        let err =
            read(xopp("<stroke>0 0</stroke>".repeat(3).as_str()).as_bytes(), "t.xopp").unwrap_err();
        assert!(err.to_string().contains("stroke 3: more than 2 strokes, the limit"), "{err}");
        // JSON: the braces bound samples and strokes before serde builds them, and the exact
        // counts are checked after.
        let json = |n: usize| {
            let samples = vec![r#"{"x": 0, "y": 0}"#; n].join(", ");
            format!(r#"{{"strokes": [{{"samples": [{samples}]}}]}}"#)
        };
        let err = read(json(5).as_bytes(), "t.json").unwrap_err();
        assert!(err.to_string().starts_with("t.json: 7 JSON objects, more than the limit"));
        let err = read(json(4).as_bytes(), "t.json").unwrap_err();
        assert!(err.to_string().starts_with("t.json: 4 samples, more than the limit of 3"));
    }

    #[test]
    fn plane_angles_to_altitude_azimuth() {
        let t = Tilt::from_plane_angles(0.0, 0.0);
        assert_eq!(t, Tilt { altitude_rad: std::f64::consts::FRAC_PI_2, azimuth_rad: 0.0 });
        let t = Tilt::from_plane_angles(45f64.to_radians(), 0.0);
        assert!((t.altitude_rad - 45f64.to_radians()).abs() < 1e-12);
        assert!(t.azimuth_rad.abs() < 1e-12);
        let t = Tilt::from_plane_angles(0.0, 30f64.to_radians());
        assert!((t.altitude_rad - 60f64.to_radians()).abs() < 1e-12);
        assert!((t.azimuth_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // The axis leans toward +y for a positive y tilt.
        assert!(t.axis()[1] > 0.0);
    }

    #[test]
    fn deep_xml_is_refused_before_parsing() {
        let deep = format!("<a>{}{}</a>", "<b>".repeat(MAX_XML_DEPTH), "</b>".repeat(1000));
        let err = check_xml_shape(&deep, usize::MAX).unwrap_err();
        assert_eq!(err.to_string(), "line 1: elements nested more than 1000 deep");
        let flat =
            format!("<a>{}</a>", "<b/><c x='1'></c><!-- <d> --><![CDATA[<e>]]>".repeat(5000));
        assert!(check_xml_shape(&flat, usize::MAX).is_ok());
        let err = check_xml_shape(&flat, 100).unwrap_err();
        assert!(err.to_string().starts_with("line 1: more than 100 XML elements, the limit"));
    }

    #[test]
    fn format_names_round_trip() {
        for f in InputFormat::ALL {
            assert_eq!(InputFormat::from_name(f.name()).unwrap(), f);
        }
        assert_eq!(InputFormat::from_name("InkML").unwrap(), InputFormat::Inkml);
        assert!(InputFormat::from_name("png").is_err());
    }
}
