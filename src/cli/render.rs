//! `bristle render`: recordings to SVG, PDF, PNG or TIFF, one file or a whole batch.
//!
//! One input and `-o FILE` renders that file (format from the extension or `--format`);
//! several inputs (or `-o DIR/`) render each to `DIR/<stem>.<format>`, in parallel across
//! files, each failing alone. Only the stages an output needs run: no sweeps without vector
//! output, no rasterization without raster output.

use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use bristle::brush::Brush;
use bristle::error::{BristleError, Result};
use bristle::input::{read_recording, InputFormat};
use bristle::pipeline;
use bristle::raster::{BitDepth, Canvas, CanvasSpec, ColorModel, ImageFormat};
use bristle::stats::Stats;
use bristle::stroke::{DriverSettings, PosesFile, StrokeContacts};
use bristle::vector::{write_pdf, write_svg};

use super::brush_args::{checked, ranges, BrushArgs, DriverArgs};
use super::io::{read_input, write_atomic, write_json};

#[derive(clap::Args)]
pub struct RenderArgs {
    /// Recordings to render (`-` for standard input).
    #[arg(required = true, value_name = "INPUT")]
    pub inputs: Vec<String>,
    /// Output file (.svg, .svgz, .pdf, .png, .tif) or `-` for standard output; with several inputs,
    /// or a name ending in `/`, a folder (created) receiving `<input stem>.<format>`.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<String>,
    /// Output format, when the output name does not say it (default svg).
    #[arg(long, value_enum)]
    pub format: Option<OutputFormat>,
    /// Also write a raster preview (PNG) of the same stamps beside the vector output.
    #[arg(long, value_name = "OUT.png")]
    pub preview: Option<String>,
    /// Also write the contact poses as JSON (single input only).
    #[arg(long, value_name = "FILE.json")]
    pub poses: Option<String>,
    /// Write the work counters as JSON (`-` for standard output).
    #[arg(long, value_name = "FILE.json|-")]
    pub stats: Option<String>,
    /// Write a batch summary (one entry per input) as JSON (`-` for standard output).
    #[arg(long, value_name = "FILE.json|-")]
    pub summary: Option<String>,
    /// Render only shard K of N (1-based): the inputs whose position in name order is K-1
    /// modulo N. Shards 1/N..N/N together render every input exactly once.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Input format instead of sniffing: json, inkml, mypaint, xopp, svg, rnote, uim, tldraw,
    /// excalidraw, remarkable, perfect-freehand.
    #[arg(long, value_name = "FORMAT")]
    pub input_format: Option<String>,
    /// Curve-fit tolerance of the vector sweeps, mm, 0.001..=10.
    #[arg(long, value_name = "MM", default_value_t = pipeline::DEFAULT_TOLERANCE_MM)]
    pub tolerance: f64,
    /// Blank border around the drawing, mm, 0..=1000.
    #[arg(long, value_name = "MM", default_value_t = pipeline::DEFAULT_MARGIN_MM)]
    pub margin: f64,
    /// Render even when the work estimate passes the limits (100 million bristle steps, 50
    /// million contact poses, 300 million canvas pixels).
    #[arg(long)]
    pub no_limits: bool,
    #[command(flatten)]
    pub brush: BrushArgs,
    #[command(flatten)]
    pub driver: DriverArgs,
    #[command(flatten)]
    pub raster: RasterArgs,
}

/// Raster output and paint-transfer options.
#[derive(clap::Args, Clone)]
pub struct RasterArgs {
    /// Raster resolution, pixels per inch.
    #[arg(long, value_name = "DPI", default_value_t = 300.0)]
    pub dpi: f64,
    /// Paint onto this PNG image instead of blank paper (its pixels cover the drawing's view
    /// box from the top-left corner at --dpi).
    #[arg(long, value_name = "BACKGROUND.png")]
    pub canvas: Option<String>,
    /// Canvas channels: gray, rgb, cmyk (CMYK is written as TIFF).
    #[arg(long, value_name = "MODEL", default_value = "rgb")]
    pub color_model: String,
    /// Bits per channel: 8, 16 or 32 (float, written as TIFF).
    #[arg(long, value_name = "BITS", default_value = "8")]
    pub bit_depth: String,
    /// Write the canvas without an alpha channel (paper white).
    #[arg(long)]
    pub no_alpha: bool,
    /// Paint in the brush's reservoir, 0..1 (low runs dry).
    #[arg(long, value_name = "0..1", default_value_t = 1.0)]
    pub load: f32,
    /// How much canvas paint the bristles pick up, 0..1.
    #[arg(long, value_name = "0..1", default_value_t = 0.0)]
    pub wetness: f32,
    /// How fast picked-up paint mixes into the deposit, 0..1.
    #[arg(long, value_name = "0..1", default_value_t = 0.5)]
    pub mixing: f32,
    /// Keep a paint-amount channel so picked-up paint is conserved.
    #[arg(long)]
    pub paint_amount: bool,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    Svg,
    /// Gzip-compressed SVG (Inkscape and Illustrator open it).
    Svgz,
    Pdf,
    Png,
    Tiff,
}

impl OutputFormat {
    fn extension(self) -> &'static str {
        match self {
            OutputFormat::Svg => "svg",
            OutputFormat::Svgz => "svgz",
            OutputFormat::Pdf => "pdf",
            OutputFormat::Png => "png",
            OutputFormat::Tiff => "tif",
        }
    }

    fn from_path(path: &str) -> Option<OutputFormat> {
        let ext = Path::new(path).extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "svg" => Some(OutputFormat::Svg),
            "svgz" => Some(OutputFormat::Svgz),
            "pdf" => Some(OutputFormat::Pdf),
            "png" => Some(OutputFormat::Png),
            "tif" | "tiff" => Some(OutputFormat::Tiff),
            _ => None,
        }
    }

    fn is_raster(self) -> bool {
        matches!(self, OutputFormat::Png | OutputFormat::Tiff)
    }
}

/// What every file of a run shares: the brush, the knobs, the raster setup.
struct Job {
    brush: Brush,
    driver: DriverSettings,
    tolerance_mm: f64,
    margin_mm: f64,
    no_limits: bool,
    input_format: Option<InputFormat>,
    raster: RasterArgs,
    color_model: ColorModel,
    bit_depth: BitDepth,
    background_png: Option<Vec<u8>>,
}

/// Where one input's results go.
struct Targets {
    output: Option<(String, OutputFormat)>,
    preview: Option<String>,
    poses: Option<String>,
}

/// A batch input, its targets, its result (counters and stroke count) and its wall time, s.
type FileOutcome = (String, Targets, Result<(Stats, usize)>, f64);

#[derive(Serialize)]
struct FileSummary {
    input: String,
    output: Option<String>,
    ok: bool,
    error: Option<String>,
    strokes: usize,
    contacts: u64,
    output_bytes: u64,
    seconds: f64,
}

#[derive(Serialize)]
struct BatchSummary {
    rendered: usize,
    failed: usize,
    shard: Option<String>,
    files: Vec<FileSummary>,
}

pub fn run(args: RenderArgs) -> Result<i32> {
    let job = job_from_args(&args)?;
    let inputs = select_shard(&args.inputs, args.shard.as_deref())?;
    let batch = args.inputs.len() > 1
        || args.output.as_deref().is_some_and(|o| o.ends_with('/') || Path::new(o).is_dir());
    if !batch {
        return run_single(&args, &job, &inputs);
    }
    if args.poses.is_some() || args.preview.is_some() {
        return Err(BristleError::usage(
            "--poses and --preview take a single input; use --format png for raster batches",
        ));
    }
    let dir = args.output.clone().unwrap_or_else(|| ".".to_string());
    let format = args.format.unwrap_or(OutputFormat::Svg);
    std::fs::create_dir_all(&dir).map_err(|e| {
        BristleError::usage(format!("cannot create output folder: {e}")).in_file(&dir)
    })?;
    let targets = batch_targets(&inputs, &dir, format)?;

    let progress = progress_bar(targets.len());
    let results: Vec<FileOutcome> = targets
        .into_par_iter()
        .map(|(input, targets)| {
            let start = Instant::now();
            let result = render_one(&input, &targets, &job);
            if let Some(bar) = &progress {
                bar.inc(1);
            }
            (input, targets, result, start.elapsed().as_secs_f64())
        })
        .collect();
    if let Some(bar) = &progress {
        bar.finish_and_clear();
    }

    let mut total = Stats::default();
    let mut files = Vec::new();
    let mut worst_exit = 0;
    for (input, targets, result, seconds) in results {
        let output = targets.output.map(|(path, _)| path);
        match result {
            Ok((stats, strokes)) => {
                total.add(&stats);
                files.push(FileSummary {
                    input,
                    output,
                    ok: true,
                    error: None,
                    strokes,
                    contacts: stats.contacts,
                    output_bytes: stats.output_bytes,
                    seconds,
                });
            }
            Err(err) => {
                eprintln!("bristle: {err}");
                worst_exit = worst_exit.max(err.exit_code());
                files.push(FileSummary {
                    input,
                    output: None,
                    ok: false,
                    error: Some(err.to_string()),
                    strokes: 0,
                    contacts: 0,
                    output_bytes: 0,
                    seconds,
                });
            }
        }
    }
    let failed = files.iter().filter(|f| !f.ok).count();
    if failed > 0 {
        eprintln!("bristle: {failed} of {} inputs failed", files.len());
    }
    if let Some(dest) = &args.stats {
        write_json(dest, &total)?;
    }
    if let Some(dest) = &args.summary {
        let summary = BatchSummary {
            rendered: files.len() - failed,
            failed,
            shard: args.shard.clone(),
            files,
        };
        write_json(dest, &summary)?;
    }
    Ok(worst_exit)
}

fn run_single(args: &RenderArgs, job: &Job, inputs: &[String]) -> Result<i32> {
    let Some(input) = inputs.first() else {
        // The shard selected nothing: nothing to do is not an error.
        return Ok(0);
    };
    let output = match &args.output {
        None => None,
        Some(path) => {
            let format = match (args.format, OutputFormat::from_path(path)) {
                (Some(f), _) => f,
                (None, Some(f)) => f,
                (None, None) if path == "-" => OutputFormat::Svg,
                (None, None) => {
                    return Err(BristleError::usage(format!(
                        "cannot tell the output format of {path:?}: use .svg, .svgz, .pdf, .png, \
                         .tif or --format"
                    )))
                }
            };
            Some((path.clone(), format))
        }
    };
    if output.is_none() && args.preview.is_none() && args.poses.is_none() {
        return Err(BristleError::usage(
            "nothing to write: give -o OUT (.svg, .pdf, .png, .tif), --preview or --poses",
        ));
    }
    let targets = Targets { output, preview: args.preview.clone(), poses: args.poses.clone() };
    let (stats, _) = render_one(input, &targets, job)?;
    if let Some(dest) = &args.stats {
        write_json(dest, &stats)?;
    }
    Ok(0)
}

fn job_from_args(args: &RenderArgs) -> Result<Job> {
    checked(args.tolerance, "tolerance", ranges::TOLERANCE_MM, "mm")?;
    checked(args.margin, "margin", ranges::MARGIN_MM, "mm")?;
    let r = &args.raster;
    if !(r.dpi.is_finite() && r.dpi > 0.0 && r.dpi <= 4800.0) {
        return Err(BristleError::usage(format!("--dpi must be in (0, 4800], got {}", r.dpi)));
    }
    for (name, v) in [("load", r.load), ("wetness", r.wetness), ("mixing", r.mixing)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(BristleError::usage(format!("--{name} must be in 0..1, got {v}")));
        }
    }
    let input_format = match &args.input_format {
        None => None,
        Some(name) => Some(InputFormat::from_name(name)?),
    };
    let background_png = match &r.canvas {
        Some(path) => Some(read_input(path)?),
        None => None,
    };
    Ok(Job {
        brush: args.brush.build()?,
        driver: args.driver.settings()?,
        tolerance_mm: args.tolerance,
        margin_mm: args.margin,
        no_limits: args.no_limits,
        input_format,
        raster: r.clone(),
        color_model: ColorModel::parse(&r.color_model)?,
        bit_depth: BitDepth::parse(&r.bit_depth)?,
        background_png,
    })
}

/// The inputs of shard `K/N` (all of them without `--shard`), in the order given.
fn select_shard(inputs: &[String], shard: Option<&str>) -> Result<Vec<String>> {
    let Some(spec) = shard else {
        return Ok(inputs.to_vec());
    };
    let bad = || BristleError::usage(format!("--shard must be K/N with 1 <= K <= N, got {spec:?}"));
    let (k, n) = spec.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || k == 0 || k > n {
        return Err(bad());
    }
    // Membership by position in name order, so the same set of files splits the same way
    // whatever order a shell or job array lists them in.
    let mut sorted: Vec<&String> = inputs.iter().collect();
    sorted.sort();
    sorted.dedup();
    let chosen: std::collections::HashSet<&String> =
        sorted.into_iter().enumerate().filter(|(i, _)| i % n == k - 1).map(|(_, s)| s).collect();
    Ok(inputs.iter().filter(|s| chosen.contains(s)).cloned().collect())
}

/// `DIR/<stem>.<ext>` for every input; two inputs with the same stem would overwrite each
/// other, so that is an error up front.
fn batch_targets(
    inputs: &[String],
    dir: &str,
    format: OutputFormat,
) -> Result<Vec<(String, Targets)>> {
    let mut seen = std::collections::HashMap::new();
    let mut out = Vec::new();
    for input in inputs {
        if input == "-" {
            return Err(BristleError::usage("standard input (-) cannot be part of a batch"));
        }
        let stem = Path::new(input)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "output".to_string());
        let path = Path::new(dir).join(format!("{stem}.{}", format.extension()));
        let path = path.to_string_lossy().into_owned();
        if let Some(other) = seen.insert(path.clone(), input.clone()) {
            return Err(BristleError::usage(format!(
                "{other} and {input} would both be written to {path}"
            )));
        }
        out.push((
            input.clone(),
            Targets { output: Some((path, format)), preview: None, poses: None },
        ));
    }
    Ok(out)
}

fn progress_bar(len: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(len as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40} {pos}/{len} files, {elapsed} elapsed, {eta} left",
    ) {
        bar.set_style(style);
    }
    Some(bar)
}

/// Renders one input to its targets; returns its counters and stroke count.
/// Bristle steps a render may be estimated at without `--no-limits`: about 13 minutes of
/// physics on one core (an hour of handwriting with the default brush is about 28 million).
const MAX_BRISTLE_STEPS: u64 = 100_000_000;
/// Contact poses a render may be estimated at without `--no-limits`: about 3 GB of poses.
const MAX_POSES: u64 = 50_000_000;
/// Raster canvas pixels without `--no-limits`: A4 at 1200 dpi is 140 million; 300 million
/// take 1.2 GB as 8-bit RGBA, 6 GB as 32-bit CMYK with alpha.
const MAX_CANVAS_PIXELS: u64 = 300_000_000;

/// An error naming the estimate, the limit and the options that bring it down, if the
/// estimate passes a limit.
fn refuse_runaway(estimate: &pipeline::WorkEstimate, canvas_pixels: u64) -> Result<()> {
    let refuse = |what: &str, n: u64, limit: u64, options: &str| {
        Err(BristleError::input(format!(
            "this render is estimated at {n} {what} (limit {limit}); {options}, or pass \
             --no-limits"
        )))
    };
    if estimate.bristle_steps > MAX_BRISTLE_STEPS {
        return refuse(
            "bristle steps",
            estimate.bristle_steps,
            MAX_BRISTLE_STEPS,
            "raise --physics-step or lower --bristles",
        );
    }
    if estimate.poses > MAX_POSES {
        return refuse(
            "contact poses",
            estimate.poses,
            MAX_POSES,
            "raise --stamp-spacing or lower --bristles",
        );
    }
    if canvas_pixels > MAX_CANVAS_PIXELS {
        return refuse(
            "canvas pixels",
            canvas_pixels,
            MAX_CANVAS_PIXELS,
            "lower --dpi or --margin",
        );
    }
    Ok(())
}

fn render_one(input: &str, targets: &Targets, job: &Job) -> Result<(Stats, usize)> {
    let mut stats = Stats::default();
    let start = Instant::now();
    let bytes = read_input(input)?;
    let recording = read_recording(&bytes, input, job.input_format)?;
    if recording.strokes.is_empty() {
        return Err(BristleError::input("the recording holds no strokes").in_file(input));
    }
    stats.time_s.read += start.elapsed().as_secs_f64();
    let estimate = pipeline::estimate_work(&recording, &job.brush, &job.driver);
    stats.estimated_bristle_steps = estimate.bristle_steps;
    stats.estimated_poses = estimate.poses;
    let wants_raster =
        targets.preview.is_some() || targets.output.as_ref().is_some_and(|(_, f)| f.is_raster());
    if wants_raster {
        stats.estimated_canvas_pixels =
            pipeline::estimate_canvas_px(&recording, &job.brush, job.margin_mm, job.raster.dpi);
    }
    if !job.no_limits {
        refuse_runaway(&estimate, stats.estimated_canvas_pixels).map_err(|e| e.in_file(input))?;
    }

    let sims = pipeline::simulate_recording(&recording, &job.brush, &job.driver, &mut stats);
    let contacts: Vec<&StrokeContacts> = sims.iter().map(|s| &s.contacts).collect();
    let view_box = pipeline::view_box_mm(&contacts, &recording, job.margin_mm);

    if let Some(path) = &targets.poses {
        let file = PosesFile { strokes: contacts.iter().map(|c| (*c).clone()).collect() };
        // Compact: a poses file holds one object per bristle per stamp.
        let mut bytes = serde_json::to_vec(&file)
            .map_err(|e| BristleError::internal(format!("cannot serialize poses: {e}")))?;
        bytes.push(b'\n');
        write_atomic(path, &bytes)?;
    }

    let vector = targets.output.as_ref().filter(|(_, f)| !f.is_raster());
    if let Some((path, format)) = vector {
        let paint = pipeline::vector_paint(&job.brush);
        let sweeps = pipeline::sweep_strokes(&contacts, job.tolerance_mm, paint, &mut stats);
        let meta = pipeline::metadata_json(&job.brush, &job.driver, job.tolerance_mm);
        let drawing = pipeline::drawing(sweeps, view_box, meta, job.tolerance_mm);
        let start = Instant::now();
        let bytes = match format {
            OutputFormat::Pdf => write_pdf(&drawing),
            OutputFormat::Svgz => gzip(write_svg(&drawing).as_bytes())?,
            _ => write_svg(&drawing).into_bytes(),
        };
        stats.output_bytes += bytes.len() as u64;
        write_atomic(path, &bytes)?;
        stats.time_s.write += start.elapsed().as_secs_f64();
    }

    let raster_out = targets.output.as_ref().filter(|(_, f)| f.is_raster());
    let raster_targets: Vec<(&str, OutputFormat)> = raster_out
        .map(|(p, f)| (p.as_str(), *f))
        .into_iter()
        .chain(targets.preview.as_deref().map(|p| (p, OutputFormat::Png)))
        .collect();
    if !raster_targets.is_empty() {
        let mut canvas = new_canvas(job, view_box)?;
        let r = &job.raster;
        let paint = pipeline::raster_paint(&job.brush, r.load, r.wetness, r.mixing);
        paint.validate()?;
        pipeline::paint_recording(&mut canvas, &contacts, &paint, &mut stats);
        for (path, format) in raster_targets {
            let start = Instant::now();
            let image = match format {
                OutputFormat::Tiff => ImageFormat::Tiff,
                _ => ImageFormat::Png,
            };
            // The PNG encoder's own error for CMYK already points to TIFF.
            let bytes = canvas.encode(image)?;
            write_atomic(path, &bytes)?;
            stats.time_s.write += start.elapsed().as_secs_f64();
        }
    }
    Ok((stats, recording.strokes.len()))
}

/// Gzip of an SVG document, for `.svgz` output.
fn gzip(bytes: &[u8]) -> Result<Vec<u8>> {
    use std::io::Write;
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    enc.write_all(bytes)
        .and_then(|_| enc.finish())
        .map_err(|e| BristleError::internal(format!("cannot compress the SVG: {e}")))
}

fn new_canvas(job: &Job, view_box: [f64; 4]) -> Result<Canvas> {
    let r = &job.raster;
    let mut spec =
        CanvasSpec::for_area([view_box[0], view_box[1]], [view_box[2], view_box[3]], r.dpi);
    spec.color_model = job.color_model;
    spec.bit_depth = job.bit_depth;
    spec.alpha = !r.no_alpha;
    spec.paint_amount = r.paint_amount;
    match &job.background_png {
        Some(bytes) => Canvas::from_png(bytes, spec).map_err(|e| match &r.canvas {
            Some(name) => e.in_file(name),
            None => e,
        }),
        None => Canvas::new(spec),
    }
}
