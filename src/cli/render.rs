//! `bristle render`: recordings to SVG, PDF, PNG or TIFF, one file or a whole batch.
//!
//! One input and `-o FILE` renders that file (format from the extension or `--format`);
//! several inputs (or `-o DIR/`) render each to `DIR/<stem>.<format>`, in parallel across
//! files, each failing alone. Only the stages an output needs run: no sweeps without vector
//! output, no rasterization without raster output.

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use bristle::brush::Brush;
use bristle::error::{BristleError, Result};
use bristle::input::{read_recording_with, InputFormat, ReadLimits};
use bristle::pipeline;
use bristle::raster::{BitDepth, Canvas, CanvasSpec, ColorModel, ImageFormat};
use bristle::stats::Stats;
use bristle::stroke::{DriverSettings, PosesFile, StrokeContacts};
use bristle::vector::svg::{svg_head, SvgStream, SVG_TAIL};
use bristle::vector::{write_pdf, write_svg};

use super::brush_args::{checked, checked_count, ranges, BrushArgs, DriverArgs};
use super::interrupt;
use super::io::{read_input, read_input_limited, write_atomic};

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
    /// million contact poses, 300 million canvas pixels) or an input passes the caps (512 MiB,
    /// 1 million strokes, 5 million samples).
    #[arg(long)]
    pub no_limits: bool,
    /// Contact poses (all bristles together) a long stroke's simulation holds before they are
    /// swept and written, when writing SVG: memory against a few more segments where a run is
    /// cut. 1000..=100000000.
    #[arg(long, value_name = "N", default_value_t = pipeline::WINDOW_POSES)]
    pub window_poses: usize,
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
    /// Raster resolution, pixels per inch, 10..=4800.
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
    /// Paint in the brush's reservoir, 0..=1 (low runs dry).
    #[arg(long, value_name = "0..1", default_value_t = 1.0)]
    pub load: f64,
    /// How much canvas paint the bristles pick up, 0..=1.
    #[arg(long, value_name = "0..1", default_value_t = 0.0)]
    pub wetness: f64,
    /// How fast picked-up paint mixes into the deposit, 0..=1.
    #[arg(long, value_name = "0..1", default_value_t = 0.5)]
    pub mixing: f64,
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
    window_poses: usize,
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

/// One input's line of a batch summary.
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
    /// The process exit code its error asks for (0 when it rendered).
    #[serde(skip)]
    exit_code: i32,
}

impl FileSummary {
    fn failed(input: &str, error: String, exit_code: i32, seconds: f64) -> FileSummary {
        FileSummary {
            exit_code,
            input: input.to_string(),
            output: None,
            ok: false,
            error: Some(error),
            strokes: 0,
            contacts: 0,
            output_bytes: 0,
            seconds,
        }
    }
}

#[derive(Serialize)]
struct BatchSummary {
    rendered: usize,
    failed: usize,
    /// Inputs not done because the run was interrupted (SIGINT, SIGTERM).
    not_done: usize,
    interrupted: bool,
    shard: Option<String>,
    files: Vec<FileSummary>,
}

/// Per batch input (in input order), its summary line and counters once it is done: filled
/// as each one's outputs are committed, read by the final summary or by an interrupt's.
type Done = std::sync::Arc<std::sync::Mutex<Vec<Option<(FileSummary, Stats)>>>>;

/// The summary of a batch from what is done; inputs not done (only after an interrupt) are
/// listed as such.
fn batch_summary(
    inputs: &[String],
    done: Vec<Option<(FileSummary, Stats)>>,
    shard: Option<String>,
    interrupted: bool,
) -> BatchSummary {
    let not_done = done.iter().filter(|d| d.is_none()).count();
    let files: Vec<FileSummary> = inputs
        .iter()
        .zip(done)
        .map(|(input, d)| match d {
            Some((file, _)) => file,
            None => FileSummary::failed(input, "not done: the run was interrupted".into(), 1, 0.0),
        })
        .collect();
    let rendered = files.iter().filter(|f| f.ok).count();
    BatchSummary {
        rendered,
        failed: files.len() - rendered - not_done,
        not_done,
        interrupted,
        shard,
        files,
    }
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
    let names: Vec<String> = targets.iter().map(|(input, _)| input.clone()).collect();
    let done: Done = std::sync::Arc::new(std::sync::Mutex::new(
        std::iter::repeat_with(|| None).take(targets.len()).collect(),
    ));
    if let Some(dest) = args.summary.clone() {
        // On SIGINT or SIGTERM: the files committed so far stay, the summary says which.
        let (done, names, shard) = (done.clone(), names.clone(), args.shard.clone());
        interrupt::set_hook(Box::new(move || {
            let done = std::mem::take(&mut *done.lock().unwrap_or_else(|e| e.into_inner()));
            let summary = batch_summary(&names, done, shard, true);
            let result = json_bytes(&summary).and_then(|bytes| {
                if dest == "-" {
                    let mut out = std::io::stdout().lock();
                    out.write_all(&bytes)
                        .and_then(|_| out.flush())
                        .map_err(|e| BristleError::internal(e.to_string()))
                } else {
                    interrupt::write_unregistered(&dest, &bytes)
                }
            });
            if let Err(e) = result {
                eprintln!("bristle: {e}");
            }
        }));
    }

    let progress = progress_bar(targets.len());
    targets.into_par_iter().enumerate().for_each(|(i, (input, targets))| {
        let start = Instant::now();
        let result = render_one(&input, &targets, &job, &pipeline::no_observer);
        let seconds = start.elapsed().as_secs_f64();
        let output = targets.output.map(|(path, _)| path);
        let record = |line: FileSummary, stats: Stats| {
            let mut done = done.lock().unwrap_or_else(|e| e.into_inner());
            done[i] = Some((line, stats));
        };
        let committed = match result {
            Ok((stats, strokes, staged)) => {
                let line = FileSummary {
                    input: input.clone(),
                    output,
                    ok: true,
                    error: None,
                    strokes,
                    contacts: stats.contacts,
                    output_bytes: stats.output_bytes,
                    seconds,
                    exit_code: 0,
                };
                // The outputs and their line in the summary, together.
                interrupt::commit(staged, || record(line, stats))
            }
            Err(err) => Err(err),
        };
        if let Err(err) = committed {
            let line = FileSummary::failed(&input, err.to_string(), err.exit_code(), seconds);
            let _ = interrupt::commit(Vec::new(), || record(line, Stats::default()));
        }
        if let Some(bar) = &progress {
            bar.inc(1);
        }
    });
    if let Some(bar) = &progress {
        bar.finish_and_clear();
    }

    let done: Vec<Option<(FileSummary, Stats)>> = {
        let mut slots = done.lock().unwrap_or_else(|e| e.into_inner());
        slots.iter_mut().map(|slot| slot.take()).collect()
    };
    let mut total = Stats::default();
    let mut worst_exit = 0;
    for (file, stats) in done.iter().flatten() {
        total.add(stats);
        if let Some(err) = &file.error {
            eprintln!("bristle: {err}");
            worst_exit = worst_exit.max(file.exit_code);
        }
    }
    let summary = batch_summary(&names, done, args.shard.clone(), false);
    if summary.failed > 0 {
        eprintln!("bristle: {} of {} inputs failed", summary.failed, summary.files.len());
    }
    let mut staged = Vec::new();
    if let Some(dest) = &args.stats {
        stage_output(dest, &json_bytes(&total)?, &mut staged)?;
    }
    if let Some(dest) = &args.summary {
        stage_output(dest, &json_bytes(&summary)?, &mut staged)?;
    }
    interrupt::commit_final(staged)?;
    Ok(worst_exit)
}

/// Pretty JSON and a newline.
fn json_bytes<T: Serialize>(value: &T) -> Result<Vec<u8>> {
    let mut bytes = serde_json::to_vec_pretty(value)
        .map_err(|e| BristleError::internal(format!("cannot serialize JSON: {e}")))?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Writes `bytes` to standard output for `-`, else stages them for `path` (see
/// [`interrupt::commit`]).
fn stage_output(path: &str, bytes: &[u8], staged: &mut Vec<interrupt::Staged>) -> Result<()> {
    if path == "-" {
        write_atomic(path, bytes)
    } else {
        staged.push(interrupt::stage(path, bytes)?);
        Ok(())
    }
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
    let progress = RenderProgress::on_terminal();
    let observe = |p: pipeline::Progress| {
        if let Some(bar) = &progress {
            bar.show(p);
        }
    };
    let rendered = render_one(input, &targets, job, &observe);
    drop(progress);
    let (stats, _, mut staged) = rendered?;
    if let Some(dest) = &args.stats {
        stage_output(dest, &json_bytes(&stats)?, &mut staged)?;
    }
    // Every output of the run at once: an interrupt before this leaves none of them.
    interrupt::commit_final(staged)?;
    Ok(0)
}

fn job_from_args(args: &RenderArgs) -> Result<Job> {
    checked(args.tolerance, "tolerance", ranges::TOLERANCE_MM, "mm")?;
    checked(args.margin, "margin", ranges::MARGIN_MM, "mm")?;
    checked_count(args.window_poses, "window-poses", ranges::WINDOW_POSES)?;
    let r = &args.raster;
    checked(r.dpi, "dpi", ranges::DPI, "pixels per inch")?;
    for (name, v) in [("load", r.load), ("wetness", r.wetness), ("mixing", r.mixing)] {
        checked(v, name, ranges::FRACTION, "")?;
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
        window_poses: args.window_poses,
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

/// The stage a progress bar shows, and when each stage was first shown (a streamed render
/// moves between the physics and the sweeps stroke by stroke; each stage's rate counts from
/// its start).
type Shown = (Option<pipeline::Stage>, Vec<(pipeline::Stage, Instant)>);

/// The progress bar of a single render on a terminal: the stage, the path length it has
/// done, its rate and the time it has left. Cleared when dropped.
struct RenderProgress {
    bar: indicatif::ProgressBar,
    stage: std::sync::Mutex<Shown>,
}

impl RenderProgress {
    /// A bar when standard error is a terminal, else none (scripts' logs stay clean).
    fn on_terminal() -> Option<RenderProgress> {
        if !std::io::stderr().is_terminal() {
            return None;
        }
        let bar = indicatif::ProgressBar::new(1);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{spinner} {elapsed:>4} {prefix:7} {bar:30} {msg}",
        ) {
            bar.set_style(style);
        }
        // The spinner turns while a long stroke is simulated between reports.
        bar.enable_steady_tick(std::time::Duration::from_millis(200));
        Some(RenderProgress { bar, stage: std::sync::Mutex::new((None, Vec::new())) })
    }

    fn show(&self, p: pipeline::Progress) {
        let mut guard = self.stage.lock().unwrap_or_else(|e| e.into_inner());
        let (shown, starts) = &mut *guard;
        if *shown != Some(p.stage) {
            *shown = Some(p.stage);
            self.bar.set_prefix(p.stage.name());
        }
        let started = match starts.iter().find(|(s, _)| *s == p.stage) {
            Some((_, t)) => *t,
            None => {
                let now = Instant::now();
                starts.push((p.stage, now));
                now
            }
        };
        // Micrometres, so that short strokes still move the bar.
        self.bar.set_length(((p.total_mm * 1000.0) as u64).max(1));
        self.bar.set_position((p.done_mm * 1000.0) as u64);
        let seconds = started.elapsed().as_secs_f64();
        let rate = if seconds > 0.0 { p.done_mm / seconds } else { 0.0 };
        let left = if rate > 0.0 {
            let s = ((p.total_mm - p.done_mm) / rate).round() as u64;
            format!("{}:{:02} left", s / 60, s % 60)
        } else {
            "time left unknown".to_string()
        };
        self.bar.set_message(format!(
            "{:.0}/{:.0} mm ({}/{} strokes), {rate:.0} mm/s, {left}",
            p.done_mm, p.total_mm, p.strokes_done, p.strokes
        ));
    }
}

impl Drop for RenderProgress {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

/// Renders one input to its targets; returns its counters, its stroke count and its outputs,
/// staged (standard output is written at once).
fn render_one(
    input: &str,
    targets: &Targets,
    job: &Job,
    observer: pipeline::Observer<'_>,
) -> Result<(Stats, usize, Vec<interrupt::Staged>)> {
    let mut staged = Vec::new();
    let mut stats = Stats::default();
    let start = Instant::now();
    let limits = if job.no_limits { ReadLimits::NONE } else { ReadLimits::DEFAULT };
    let bytes = read_input_limited(input, limits.max_bytes)?;
    let recording = read_recording_with(&bytes, input, job.input_format, &limits)?;
    // The file's bytes are parsed: a long recording's would be held through the render.
    drop(bytes);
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
        pipeline::check_work(&estimate, stats.estimated_canvas_pixels)
            .map_err(|e| e.in_file(input))?;
    }

    let streamed = match &targets.output {
        Some((path, OutputFormat::Svg | OutputFormat::Svgz)) => {
            path != "-" && targets.preview.is_none() && targets.poses.is_none()
        }
        _ => false,
    };
    if let (true, Some((path, format))) = (streamed, &targets.output) {
        let strokes = recording.strokes.len();
        let staged = render_svg_streamed(recording, path, *format, job, &mut stats, observer)?;
        return Ok((stats, strokes, vec![staged]));
    }

    let sims = pipeline::simulate_recording_observed(
        &recording,
        &job.brush,
        &job.driver,
        &mut stats,
        observer,
    );
    let lengths_mm = pipeline::stroke_lengths_mm(&recording);
    let contacts: Vec<&StrokeContacts> = sims.iter().map(|s| &s.contacts).collect();
    let view_box = pipeline::view_box_mm(&contacts, &recording, job.margin_mm);

    if let Some(path) = &targets.poses {
        let file = PosesFile { strokes: contacts.iter().map(|c| (*c).clone()).collect() };
        // Compact: a poses file holds one object per bristle per stamp.
        let mut bytes = serde_json::to_vec(&file)
            .map_err(|e| BristleError::internal(format!("cannot serialize poses: {e}")))?;
        bytes.push(b'\n');
        stage_output(path, &bytes, &mut staged)?;
    }

    let vector = targets.output.as_ref().filter(|(_, f)| !f.is_raster());
    if let Some((path, format)) = vector {
        let paint = pipeline::vector_paint(&job.brush);
        let sweeps = pipeline::sweep_strokes_observed(
            &contacts,
            &lengths_mm,
            job.tolerance_mm,
            paint,
            &mut stats,
            observer,
        );
        let meta = pipeline::metadata_json(&job.brush, &job.driver, job.tolerance_mm);
        let drawing = pipeline::drawing(sweeps, view_box, meta, job.tolerance_mm);
        let start = Instant::now();
        let bytes = match format {
            OutputFormat::Pdf => write_pdf(&drawing),
            OutputFormat::Svgz => gzip(write_svg(&drawing).as_bytes())?,
            _ => write_svg(&drawing).into_bytes(),
        };
        stats.output_bytes += bytes.len() as u64;
        stage_output(path, &bytes, &mut staged)?;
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
        let paint =
            pipeline::raster_paint(&job.brush, r.load as f32, r.wetness as f32, r.mixing as f32);
        paint.validate()?;
        pipeline::paint_recording_observed(
            &mut canvas,
            &contacts,
            &lengths_mm,
            &paint,
            &mut stats,
            observer,
        );
        for (path, format) in raster_targets {
            let start = Instant::now();
            let image = match format {
                OutputFormat::Tiff => ImageFormat::Tiff,
                _ => ImageFormat::Png,
            };
            // The PNG encoder's own error for CMYK already points to TIFF.
            let bytes = canvas.encode(image)?;
            stage_output(path, &bytes, &mut staged)?;
            stats.time_s.write += start.elapsed().as_secs_f64();
        }
    }
    Ok((stats, recording.strokes.len(), staged))
}

/// Renders `recording` to an SVG (or SVGZ) file stroke by stroke: each stroke's groups are
/// written to a scratch file beside `path` as it is swept and then dropped (see
/// [`pipeline::render_vector_streamed`]); once every stroke is done and the view box is
/// known, the head, the groups and the tail are copied into the staged output. Holds one
/// stroke (or one window of a long stroke) at a time; the bytes are those of
/// [`write_svg`].
fn render_svg_streamed(
    recording: bristle::input::Recording,
    path: &str,
    format: OutputFormat,
    job: &Job,
    stats: &mut Stats,
    observer: pipeline::Observer<'_>,
) -> Result<interrupt::Staged> {
    use std::io::{BufWriter, Seek, SeekFrom};
    let scratch = interrupt::scratch(path)?;
    let fail = |e: std::io::Error| {
        BristleError::internal(format!("cannot write the SVG's strokes: {e}")).in_file(path)
    };
    let body = scratch.file.try_clone().map_err(fail)?;
    // A long stroke's bristles come in windows; their path data waits here for the stroke's end.
    let spill = interrupt::scratch(path)?;
    let spill_file = spill.file.try_clone().map_err(fail)?;
    let mut groups = SvgStream::new(BufWriter::new(body), job.tolerance_mm).with_spill(spill_file);
    let document_size_mm = recording.document_size_mm;
    let bounds = pipeline::render_vector_streamed(
        recording.strokes,
        &job.brush,
        &job.driver,
        pipeline::Streaming { tolerance_mm: job.tolerance_mm, window_poses: job.window_poses },
        stats,
        observer,
        &mut groups,
    )
    // The stream's only errors are writes of its scratch files beside the output.
    .map_err(|e| e.in_file(path))?;
    let start = Instant::now();
    let mut body = groups.into_inner().into_inner().map_err(|e| fail(e.into_error()))?;
    body.seek(SeekFrom::Start(0)).map_err(fail)?;
    let view_box = pipeline::view_box_or_page(bounds.view_box(job.margin_mm), document_size_mm);
    let meta = pipeline::metadata_json(&job.brush, &job.driver, job.tolerance_mm);
    let head = svg_head(view_box, &meta, job.tolerance_mm);
    let mut written = 0u64;
    let staged = interrupt::stage_with(path, |out| {
        let mut out = CountingWriter { inner: out, bytes: &mut written };
        let mut document = |w: &mut dyn Write| -> std::io::Result<()> {
            w.write_all(head.as_bytes())?;
            std::io::copy(&mut body, w)?;
            w.write_all(SVG_TAIL.as_bytes())
        };
        if format == OutputFormat::Svgz {
            let mut gz = flate2::write::GzEncoder::new(&mut out, flate2::Compression::default());
            document(&mut gz)?;
            gz.finish()?;
            Ok(())
        } else {
            document(&mut out)
        }
    })?;
    drop((scratch, spill));
    stats.output_bytes += written;
    stats.time_s.write += start.elapsed().as_secs_f64();
    Ok(staged)
}

/// Counts the bytes written through it.
struct CountingWriter<'a, W: Write + ?Sized> {
    inner: &'a mut W,
    bytes: &'a mut u64,
}

impl<W: Write + ?Sized> Write for CountingWriter<'_, W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        *self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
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
