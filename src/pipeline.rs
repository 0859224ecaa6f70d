//! The render pipeline as plain functions, one per stage, so the CLI, the `bench` command, the
//! examples and the tests all run the same code:
//! recording -> contact poses ([`simulate_recording`]) -> sweeps ([`sweep_strokes`]) ->
//! [`Drawing`] (SVG/PDF) and, separately, contact poses -> canvas ([`paint_recording`]).
//! Each stage is only run when an output needs it; nothing here reads or writes files.

use std::time::Instant;

use serde::Serialize;

use crate::brush::{Brush, BrushParams};
use crate::error::{BristleError, Result};
use crate::input::{Recording, Stroke};
use crate::path::BrushPath;
use crate::raster::{Canvas, PaintSettings};
use crate::stats::Stats;
pub use crate::stroke::WINDOW_POSES;
use crate::stroke::{
    simulate_stroke_observed, simulate_stroke_windowed, DriverSettings, StrokeContacts,
    StrokeSimulation,
};
use crate::vector::{
    record_sweep_stats, sweep_stroke_indexed, sweep_stroke_observed, Drawing, Paint, StrokeSweeps,
    Sweep,
};

/// Default curve-fit tolerance of the vector output, mm.
pub const DEFAULT_TOLERANCE_MM: f64 = 0.01;
/// Default blank border around a drawing, mm.
pub const DEFAULT_MARGIN_MM: f64 = 2.0;

/// Work a render of a recording will do, estimated before any of it (so that a setting or an
/// input that would run for hours can be refused at once).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct WorkEstimate {
    /// Physics steps of the whole brush along every stroke's length (and its landing) at
    /// `physics_step_mm`, times the bristles.
    pub bristle_steps: u64,
    /// Stamps along every stroke at the stamp spacing, times the bristles: the contact poses
    /// if every bristle touched at every stamp. Bristles in the air make fewer, extra poses
    /// where the motion strays more (painting30sec at the defaults: 1.5 M estimated, 564 k
    /// made).
    pub poses: u64,
}

/// [`WorkEstimate`] of `recording` rendered with `brush` and `driver`: from the strokes'
/// polyline lengths (the smoothed path is no longer), before the error control refines steps
/// or sleeping bristles and resting brushes are skipped.
pub fn estimate_work(
    recording: &Recording,
    brush: &Brush,
    driver: &DriverSettings,
) -> WorkEstimate {
    let bristles = brush.bristles.len() as f64;
    let step_mm = driver.physics_step_mm.max(1e-9);
    // At least one stamp per physics step, at most `stamp_spacing` mm apart.
    let stamp_mm = driver.stamp_spacing.min(step_mm).max(1e-9);
    // The landing lowers the brush by about its longest bristle.
    let landing_mm = brush.bristles.iter().map(|b| b.rest_length_mm).fold(0.0, f64::max);
    let (mut steps, mut stamps) = (0.0f64, 0.0f64);
    for stroke in &recording.strokes {
        let length_mm = stroke_length_mm(stroke);
        steps += ((length_mm + landing_mm) / step_mm).ceil() + 1.0;
        stamps += (length_mm / stamp_mm).ceil() + 1.0;
    }
    // Saturating: an estimate past u64 is refused like any other large one.
    let count = |v: f64| if v.is_finite() && v < u64::MAX as f64 { v as u64 } else { u64::MAX };
    WorkEstimate { bristle_steps: count(steps * bristles), poses: count(stamps * bristles) }
}

/// Bristle steps a render may be estimated at without `--no-limits`: about 13 minutes of
/// physics on one core (an hour of handwriting with the default brush is about 28 million).
pub const MAX_BRISTLE_STEPS: u64 = 100_000_000;
/// Contact poses a render may be estimated at without `--no-limits`: about 6 minutes of
/// sweeping on one core at 7 us a pose. Poses are streamed (a stroke, and a long stroke in
/// windows), so this bounds time, not memory.
pub const MAX_POSES: u64 = 50_000_000;
/// Raster canvas pixels without `--no-limits`: A4 at 1200 dpi is 140 million; 300 million
/// take 1.2 GB as 8-bit RGBA, 6 GB as 32-bit CMYK with alpha.
pub const MAX_CANVAS_PIXELS: u64 = 300_000_000;

/// Refuses a render whose estimate (and raster canvas, 0 for none) passes a limit, with an
/// error naming the estimate, the limit and the options that bring it down.
pub fn check_work(estimate: &WorkEstimate, canvas_pixels: u64) -> Result<()> {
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

/// Pixels of the raster canvas of `recording` at `dpi`, estimated before simulating: the
/// samples' bounds grown by the brush's reach (its longest bristle plus its size) and the
/// margin on every side. At least the canvas [`view_box_mm`] gives after simulating, which
/// holds only where bristles touched.
pub fn estimate_canvas_px(recording: &Recording, brush: &Brush, margin_mm: f64, dpi: f64) -> u64 {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for s in recording.strokes.iter().flat_map(|s| &s.samples) {
        for (k, v) in [s.x_mm, s.y_mm].into_iter().enumerate() {
            if v.is_finite() {
                lo[k] = lo[k].min(v);
                hi[k] = hi[k].max(v);
            }
        }
    }
    if !(lo[0] <= hi[0] && lo[1] <= hi[1]) {
        return 0;
    }
    let reach_mm =
        brush.bristles.iter().map(|b| b.rest_length_mm).fold(0.0, f64::max) + brush.params.size_mm;
    let grow = 2.0 * (reach_mm + margin_mm.max(0.0));
    let px = |mm: f64| ((mm + grow) * dpi / 25.4).ceil().max(1.0);
    let pixels = px(hi[0] - lo[0]) * px(hi[1] - lo[1]);
    if pixels.is_finite() && pixels < u64::MAX as f64 {
        pixels as u64
    } else {
        u64::MAX
    }
}

/// Length of a stroke's polyline through its samples, mm (the smoothed path is no longer).
pub fn stroke_length_mm(stroke: &Stroke) -> f64 {
    stroke
        .samples
        .windows(2)
        .map(|w| (w[1].x_mm - w[0].x_mm).hypot(w[1].y_mm - w[0].y_mm))
        .filter(|d| d.is_finite())
        .sum()
}

/// [`stroke_length_mm`] of every stroke: what progress is counted in.
pub fn stroke_lengths_mm(recording: &Recording) -> Vec<f64> {
    recording.strokes.iter().map(stroke_length_mm).collect()
}

/// A stage of a render whose progress is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Simulating the bristles along the strokes.
    Physics,
    /// Sweeping the contact ellipses into vector outlines.
    Sweep,
    /// Painting the contact ellipses onto the raster canvas.
    Raster,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Physics => "physics",
            Stage::Sweep => "sweeps",
            Stage::Raster => "raster",
        }
    }
}

/// How far a stage has come, counted in path length ([`stroke_lengths_mm`]): reported when
/// the stage starts and after each stroke; the physics and the sweeps also within a stroke,
/// as its bristles finish it (a stroke's length times the fraction of bristles done).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    pub stage: Stage,
    pub done_mm: f64,
    pub total_mm: f64,
    pub strokes_done: usize,
    pub strokes: usize,
}

/// Receives [`Progress`] (from any thread of the stage, one report at a time, in increasing
/// order). The library never prints: a caller that wants a progress bar draws it here.
/// Observing changes nothing of the result.
pub type Observer<'a> = &'a (dyn Fn(Progress) + Sync);

/// An observer that ignores everything.
pub fn no_observer(_: Progress) {}

/// Reports one stage's progress stroke by stroke.
struct Reporter<'a> {
    stage: Stage,
    lengths_mm: &'a [f64],
    total_mm: f64,
    done_mm: f64,
    observer: Observer<'a>,
}

impl<'a> Reporter<'a> {
    fn start(stage: Stage, lengths_mm: &'a [f64], observer: Observer<'a>) -> Reporter<'a> {
        let total_mm = lengths_mm.iter().sum();
        let reporter = Reporter { stage, lengths_mm, total_mm, done_mm: 0.0, observer };
        reporter.report(0);
        reporter
    }

    fn stroke_done(&mut self, index: usize) {
        self.done_mm += self.lengths_mm.get(index).copied().unwrap_or(0.0);
        self.report(index + 1);
    }

    /// Reports fraction `f` of stroke `index` done (the strokes before it done).
    fn within_stroke(&self, index: usize) -> impl Fn(f64) + Sync + '_ {
        let stroke_mm = self.lengths_mm.get(index).copied().unwrap_or(0.0);
        move |f: f64| self.send(self.done_mm + stroke_mm * f.clamp(0.0, 1.0), index)
    }

    fn report(&self, strokes_done: usize) {
        self.send(self.done_mm, strokes_done);
    }

    fn send(&self, done_mm: f64, strokes_done: usize) {
        (self.observer)(Progress {
            stage: self.stage,
            done_mm,
            total_mm: self.total_mm,
            strokes_done,
            strokes: self.lengths_mm.len(),
        });
    }
}

/// Simulates every stroke of a recording with one brush. Strokes are independent (each starts
/// from a brush at rest above the canvas), so a hover between strokes costs nothing.
pub fn simulate_recording(
    recording: &Recording,
    brush: &Brush,
    driver: &DriverSettings,
    stats: &mut Stats,
) -> Vec<StrokeSimulation> {
    simulate_recording_observed(recording, brush, driver, stats, &no_observer)
}

/// [`simulate_recording`], reporting progress to `observer` after each stroke.
pub fn simulate_recording_observed(
    recording: &Recording,
    brush: &Brush,
    driver: &DriverSettings,
    stats: &mut Stats,
    observer: Observer<'_>,
) -> Vec<StrokeSimulation> {
    let start = Instant::now();
    let lengths = stroke_lengths_mm(recording);
    let mut progress = Reporter::start(Stage::Physics, &lengths, observer);
    let sims = recording
        .strokes
        .iter()
        .enumerate()
        .map(|(i, stroke)| {
            let bristles = brush.bristles.len().max(1);
            let sim = {
                let within = progress.within_stroke(i);
                simulate_stroke_observed(brush, &BrushPath::new(stroke), driver, stats, &|done| {
                    within(done as f64 / bristles as f64)
                })
            };
            progress.stroke_done(i);
            sim
        })
        .collect();
    stats.time_s.physics += start.elapsed().as_secs_f64();
    sims
}

/// The paint of a brush's vector sweeps.
pub fn vector_paint(brush: &Brush) -> Paint {
    Paint { color: brush.color_rgb(), opacity: brush.params.opacity.clamp(0.0, 1.0) }
}

/// Sweeps every bristle that touched the canvas, bristles in parallel (collected in bristle
/// order, so the result does not depend on the thread count). Bristles that never touched get
/// no envelope work at all.
pub fn sweep_strokes(
    contacts: &[&StrokeContacts],
    tolerance_mm: f64,
    paint: Paint,
    stats: &mut Stats,
) -> Vec<StrokeSweeps> {
    sweep_strokes_observed(contacts, &[], tolerance_mm, paint, stats, &no_observer)
}

/// [`sweep_strokes`], reporting progress to `observer` after each stroke (`lengths_mm`: the
/// strokes' [`stroke_lengths_mm`]).
pub fn sweep_strokes_observed(
    contacts: &[&StrokeContacts],
    lengths_mm: &[f64],
    tolerance_mm: f64,
    paint: Paint,
    stats: &mut Stats,
    observer: Observer<'_>,
) -> Vec<StrokeSweeps> {
    let start = Instant::now();
    let mut progress = Reporter::start(Stage::Sweep, lengths_mm, observer);
    let out = contacts
        .iter()
        .enumerate()
        .map(|(i, stroke)| {
            let bristles = stroke.bristles.len().max(1);
            let sweeps = {
                let within = progress.within_stroke(i);
                sweep_stroke_observed(stroke, tolerance_mm, &|done| {
                    within(done as f64 / bristles as f64)
                })
            };
            record_sweep_stats(stats, stroke, &sweeps);
            progress.stroke_done(i);
            StrokeSweeps { sweeps, paint }
        })
        .collect();
    stats.time_s.sweep += start.elapsed().as_secs_f64();
    out
}

/// Receives a streamed render's sweeps ([`render_vector_streamed`]).
pub trait VectorSink {
    /// Sweeps of (part of) stroke `stroke`, each with its bristle's index in the brush, in
    /// bristle order. A long stroke comes in several windows, in order; a bristle's sweeps
    /// of one stroke together are its sweep (their union is the union of its contacts).
    fn sweeps(&mut self, stroke: usize, sweeps: Vec<(usize, Sweep)>) -> Result<()>;
    /// Stroke `stroke` is done; its paint.
    fn stroke_done(&mut self, stroke: usize, paint: Paint) -> Result<()>;
}

/// How [`render_vector_streamed`] sweeps: the fit tolerance, and the contact poses a long
/// stroke's window holds ([`WINDOW_POSES`] by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Streaming {
    pub tolerance_mm: f64,
    pub window_poses: usize,
}

/// Simulates and sweeps a recording stroke by stroke, handing each stroke's sweeps to `sink`
/// and dropping its poses and sweeps before the next: memory is bounded by the largest stroke,
/// and within a stroke by a window of `stream.window_poses` contact poses (see
/// [`simulate_stroke_windowed`]; a stroke under that is swept whole, as
/// [`sweep_strokes`] does). Returns the contacts' bounds, for the view box. The sweeps are
/// those of [`simulate_recording`] and [`sweep_strokes`], except that a bristle's run through
/// a window's end is swept as two runs sharing the pose at the cut. Takes the strokes, and
/// drops each one's samples once its path is built.
pub fn render_vector_streamed(
    strokes: Vec<Stroke>,
    brush: &Brush,
    driver: &DriverSettings,
    stream: Streaming,
    stats: &mut Stats,
    observer: Observer<'_>,
    sink: &mut dyn VectorSink,
) -> Result<ContactBounds> {
    let Streaming { tolerance_mm, window_poses } = stream;
    let lengths: Vec<f64> = strokes.iter().map(stroke_length_mm).collect();
    let paint = vector_paint(brush);
    let mut bounds = ContactBounds::default();
    let mut physics = Reporter::start(Stage::Physics, &lengths, observer);
    let mut sweeping = Reporter::start(Stage::Sweep, &lengths, observer);
    for (i, stroke) in strokes.into_iter().enumerate() {
        let start = Instant::now();
        let path = BrushPath::new(&stroke);
        drop(stroke);
        let mut sweep_s = 0.0;
        let mut swept = vec![false; brush.bristles.len()];
        let mut failed: Option<BristleError> = None;
        let (mut hull_pieces, mut curve_segments) = (0u64, 0u64);
        // The fraction of the stroke the physics has done (f64 bits), for the sweeps' reports.
        let physics_done = std::sync::atomic::AtomicU64::new(0f64.to_bits());
        let mut sweep = |contacts: StrokeContacts, fraction: f64| {
            if failed.is_some() {
                return;
            }
            let start = Instant::now();
            bounds.add(&contacts);
            let sweeps = sweep_stroke_indexed(&contacts, tolerance_mm);
            drop(contacts);
            for (index, sweep) in &sweeps {
                if let Some(flag) = swept.get_mut(*index) {
                    *flag = true;
                }
                hull_pieces += sweep.hull_pieces;
                curve_segments += sweep.curve_segments;
            }
            if let Err(e) = sink.sweeps(i, sweeps) {
                failed = Some(e);
            }
            sweeping.within_stroke(i)(fraction);
            sweep_s += start.elapsed().as_secs_f64();
        };
        let rest = {
            let within = physics.within_stroke(i);
            let done = |f: f64| {
                physics_done.store(f.to_bits(), std::sync::atomic::Ordering::Relaxed);
                within(f);
            };
            simulate_stroke_windowed(brush, &path, driver, stats, window_poses, &done, &mut |w| {
                sweep(w, f64::from_bits(physics_done.load(std::sync::atomic::Ordering::Relaxed)))
            })
        };
        physics.stroke_done(i);
        sweep(rest.contacts, 1.0);
        sweeping.stroke_done(i);
        if let Some(e) = failed {
            return Err(e);
        }
        let swept_count = swept.iter().filter(|&&s| s).count() as u64;
        stats.hull_pieces += hull_pieces;
        stats.curve_segments += curve_segments;
        stats.swept_bristles += swept_count;
        stats.unswept_bristles += brush.bristles.len() as u64 - swept_count;
        stats.time_s.sweep += sweep_s;
        stats.time_s.physics += start.elapsed().as_secs_f64() - sweep_s;
        sink.stroke_done(i, paint)?;
    }
    Ok(bounds)
}

/// Bounds (x, y, w, h, mm) of every contact ellipse of every stroke, grown by `margin_mm`; the
/// vector drawing and the raster canvas both use it, so their pixels line up. `None` when
/// nothing touched the canvas.
pub fn contact_bounds(strokes: &[&StrokeContacts], margin_mm: f64) -> Option<[f64; 4]> {
    let mut bounds = ContactBounds::default();
    for stroke in strokes {
        bounds.add(stroke);
    }
    bounds.view_box(margin_mm)
}

/// The bounds of contact ellipses, gathered stroke by stroke (or window by window): the same
/// as [`contact_bounds`] of them all.
#[derive(Debug, Clone, Copy)]
pub struct ContactBounds {
    lo: [f64; 2],
    hi: [f64; 2],
}

impl Default for ContactBounds {
    fn default() -> Self {
        ContactBounds { lo: [f64::INFINITY; 2], hi: [f64::NEG_INFINITY; 2] }
    }
}

impl ContactBounds {
    /// Takes in every pose of `stroke`.
    pub fn add(&mut self, stroke: &StrokeContacts) {
        for pose in stroke.bristles.iter().flat_map(|b| &b.runs).flatten() {
            // Half extents of a rotated ellipse along x and y.
            let (s, c) = pose.angle_rad.sin_cos();
            let [a, b] = pose.radii_mm;
            let ex = ((a * c).powi(2) + (b * s).powi(2)).sqrt();
            let ey = ((a * s).powi(2) + (b * c).powi(2)).sqrt();
            for (k, e) in [ex, ey].into_iter().enumerate() {
                self.lo[k] = self.lo[k].min(pose.center_mm[k] - e);
                self.hi[k] = self.hi[k].max(pose.center_mm[k] + e);
            }
        }
    }

    /// x, y, w, h (mm) grown by `margin_mm`; `None` when no pose was taken in.
    pub fn view_box(&self, margin_mm: f64) -> Option<[f64; 4]> {
        let ([lo0, lo1], [hi0, hi1]) = (self.lo, self.hi);
        if !(lo0.is_finite() && lo1.is_finite() && hi0.is_finite() && hi1.is_finite()) {
            return None;
        }
        let m = margin_mm.max(0.0);
        Some([lo0 - m, lo1 - m, hi0 - lo0 + 2.0 * m, hi1 - lo1 + 2.0 * m])
    }
}

/// The view box of a render: the contacts' bounds, else the document page, else a 1 mm box.
pub fn view_box_mm(strokes: &[&StrokeContacts], recording: &Recording, margin_mm: f64) -> [f64; 4] {
    view_box_or_page(contact_bounds(strokes, margin_mm), recording.document_size_mm)
}

/// `bounds` (a view box from [`ContactBounds`]), else the document page (`document_size_mm`
/// of the recording), else a 1 mm box.
pub fn view_box_or_page(bounds: Option<[f64; 4]>, document_size_mm: Option<[f64; 2]>) -> [f64; 4] {
    bounds
        .or_else(|| document_size_mm.map(|[w, h]| [0.0, 0.0, w.max(1.0), h.max(1.0)]))
        .unwrap_or([0.0, 0.0, 1.0, 1.0])
}

/// What a drawing's `<metadata>` records, so a file can be re-rendered with the same result.
#[derive(Serialize)]
struct RenderMetadata<'a> {
    generator: String,
    brush: &'a BrushParams,
    physics_step_mm: f64,
    physics_tolerance_mm: f64,
    stamp_spacing_mm: f64,
    vertices_per_bristle: usize,
    tolerance_mm: f64,
}

/// The settings a drawing was made with, as the JSON stored in its metadata.
pub fn metadata_json(brush: &Brush, driver: &DriverSettings, tolerance_mm: f64) -> String {
    let meta = RenderMetadata {
        generator: format!("bristle {}", env!("CARGO_PKG_VERSION")),
        brush: &brush.params,
        physics_step_mm: driver.physics_step_mm,
        physics_tolerance_mm: driver.physics_tolerance_mm,
        stamp_spacing_mm: driver.stamp_spacing,
        vertices_per_bristle: driver.vertices_per_bristle,
        tolerance_mm,
    };
    serde_json::to_string(&meta).unwrap_or_else(|_| "{}".to_string())
}

/// Assembles the drawing the SVG and PDF writers take.
pub fn drawing(
    strokes: Vec<StrokeSweeps>,
    view_box_mm: [f64; 4],
    metadata_json: String,
    tolerance_mm: f64,
) -> Drawing {
    Drawing { view_box_mm, strokes, metadata_json, tolerance_mm }
}

/// The raster paint of a brush with the given paint-transfer settings.
pub fn raster_paint(brush: &Brush, load: f32, wetness: f32, mixing: f32) -> PaintSettings {
    let [r, g, b] = brush.color_rgb();
    PaintSettings {
        color_rgb: [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0],
        opacity: brush.params.opacity.clamp(0.0, 1.0) as f32,
        load,
        wetness,
        mixing,
    }
}

/// Paints the strokes onto `canvas` in order, so later strokes pick up earlier ones.
pub fn paint_recording(
    canvas: &mut Canvas,
    strokes: &[&StrokeContacts],
    paint: &PaintSettings,
    stats: &mut Stats,
) {
    paint_recording_observed(canvas, strokes, &[], paint, stats, &no_observer);
}

/// [`paint_recording`], reporting progress to `observer` after each stroke (`lengths_mm`: the
/// strokes' [`stroke_lengths_mm`]).
pub fn paint_recording_observed(
    canvas: &mut Canvas,
    strokes: &[&StrokeContacts],
    lengths_mm: &[f64],
    paint: &PaintSettings,
    stats: &mut Stats,
    observer: Observer<'_>,
) {
    let start = Instant::now();
    let mut progress = Reporter::start(Stage::Raster, lengths_mm, observer);
    for (i, stroke) in strokes.iter().enumerate() {
        canvas.paint_stroke(stroke, paint, stats);
        progress.stroke_done(i);
    }
    stats.time_s.raster += start.elapsed().as_secs_f64();
}
