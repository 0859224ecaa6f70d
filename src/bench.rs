//! Run time against error for every speed/accuracy knob (SPEC.md 12): each knob is swept over
//! a range of settings on the given recordings, every run is timed (wall and CPU) and compared
//! with a reference run at the knob's finest setting. The CLI (`bristle bench`) prints and
//! writes the rows; this module only computes them.
//!
//! Errors: the per-stroke union of the exact (unfitted) envelope sweeps against the reference
//! run's, as the largest Hausdorff distance and the symmetric-difference area over perimeter,
//! mm; and the RMS
//! distance of every bristle tip at fixed arc lengths, mm. For the fit tolerance: each fitted
//! sweep against the exact hull union of its own poses. The summary holds every accuracy
//! knob's default to [`DEFAULT_ERROR_LIMIT_MM`].

pub mod plot;

use std::time::Instant;

use kurbo::BezPath;
use serde::Serialize;

use crate::brush::{Brush, BrushParams};
use crate::error::Result;
use crate::input::Recording;
use crate::pipeline;
use crate::stats::Stats;
use crate::stroke::{BristleContacts, DriverSettings, StrokeSimulation};
use crate::vector::check::{compare, Resolution};
use crate::vector::ellipse::append_chain;
use crate::vector::envelope::run_chains;
use crate::vector::hull::{run_ellipses, REFERENCE_ACCURACY_MM};
use crate::vector::{write_svg, StrokeSweeps};

pub use plot::plot_svg;

/// The most Hausdorff error the default settings may show against a knob's reference, mm
/// (issue 7).
pub const DEFAULT_ERROR_LIMIT_MM: f64 = 0.05;

/// Arc length between tip probes in every bench run, mm.
const TIP_PROBE_SPACING_MM: f64 = 0.5;
/// Scanline and boundary-sample spacing of the error measurement, mm: distances resolve to
/// about 0.01 mm, a fifth of the 0.05 mm error target, at a cost a bench can afford (a finer
/// grid over a whole drawing of 64 bristles took minutes per comparison).
const MEASURE_RESOLUTION: Resolution = Resolution { flatten_mm: 0.0005, row_mm: 0.0025 };

/// A speed/accuracy knob.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Knob {
    /// Arc length between physics steps, mm.
    PhysicsStep,
    /// Stamp spacing, fraction of the bristle diameter.
    StampSpacing,
    /// Vertices per bristle.
    Vertices,
    /// Bristle count (coverage-preserving diameter).
    Bristles,
    /// Curve-fit tolerance, mm.
    Tolerance,
}

impl Knob {
    pub const ALL: [Knob; 5] =
        [Knob::PhysicsStep, Knob::StampSpacing, Knob::Vertices, Knob::Bristles, Knob::Tolerance];

    /// Whether refining the knob should converge on one drawing (an accuracy knob). The
    /// bristle count is not one: a different count places different bristles, so it changes
    /// the brush's look, and its error is not held to [`DEFAULT_ERROR_LIMIT_MM`].
    pub fn is_accuracy(self) -> bool {
        self != Knob::Bristles
    }

    /// The size of the refinement at `setting`, for observed orders: the setting itself, but
    /// for vertices one over the free segments (the segment length).
    pub fn refinement(self, setting: f64) -> f64 {
        match self {
            Knob::Vertices => 1.0 / (setting - 2.0).max(1.0),
            _ => setting,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Knob::PhysicsStep => "physics_step_mm",
            Knob::StampSpacing => "stamp_spacing",
            Knob::Vertices => "vertices",
            Knob::Bristles => "bristles",
            Knob::Tolerance => "tolerance_mm",
        }
    }
}

/// The settings a knob is swept over, coarse to fine, and its reference (finest) setting.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KnobSweep {
    pub knob: Knob,
    pub settings: Vec<f64>,
    pub default: f64,
    pub reference: f64,
}

/// The sweeps of a bench: `quick` keeps three or four settings per knob.
pub fn knob_sweeps(defaults: &Settings, quick: bool) -> Vec<KnobSweep> {
    let d = defaults;
    let bristles = d.brush.bristles as f64;
    let sweep = |knob, full: &[f64], short: &[f64], default: f64, reference: f64| KnobSweep {
        knob,
        settings: if quick { short.to_vec() } else { full.to_vec() },
        default,
        reference,
    };
    vec![
        // Down to the halvings that show convergence: 0.25 / 0.125 / 0.0625 / 0.03125 mm.
        sweep(
            Knob::PhysicsStep,
            &[1.0, 0.5, 0.25, 0.125, 0.0625],
            &[0.5, 0.25, 0.125],
            d.driver.physics_step_mm,
            if quick { 0.0625 } else { 0.03125 },
        ),
        // Stamps fall at least once per physics step (0.25 mm); above it the spacing still
        // sets the motion's error bound between poses (a tenth of it), below it both.
        sweep(
            Knob::StampSpacing,
            &[1.0, 0.5, 0.25, 0.125],
            &[1.0, 0.5, 0.25],
            d.driver.stamp_spacing,
            0.0625,
        ),
        sweep(
            Knob::Vertices,
            &[3.0, 4.0, 6.0, 8.0, 12.0],
            &[3.0, 4.0, 6.0],
            d.driver.vertices_per_bristle as f64,
            if quick { 12.0 } else { 24.0 },
        ),
        sweep(
            Knob::Bristles,
            &[
                (bristles / 8.0).round(),
                (bristles / 4.0).round(),
                (bristles / 2.0).round(),
                bristles,
            ],
            &[(bristles / 4.0).round(), (bristles / 2.0).round(), bristles],
            bristles,
            bristles * 2.0,
        ),
        sweep(
            Knob::Tolerance,
            &[0.1, 0.05, 0.02, 0.01, 0.005],
            &[0.1, 0.03, 0.01],
            d.tolerance_mm,
            0.0,
        ),
    ]
}

/// The settings one bench run renders with.
#[derive(Debug, Clone)]
pub struct Settings {
    pub brush: BrushParams,
    pub driver: DriverSettings,
    pub tolerance_mm: f64,
}

impl Settings {
    fn with(&self, knob: Knob, value: f64) -> Settings {
        let mut s = self.clone();
        match knob {
            Knob::PhysicsStep => s.driver.physics_step_mm = value,
            Knob::StampSpacing => s.driver.stamp_spacing = value,
            Knob::Vertices => s.driver.vertices_per_bristle = value.round().max(3.0) as usize,
            Knob::Bristles => s.brush.bristles = value.round().clamp(1.0, 4096.0) as u32,
            Knob::Tolerance => s.tolerance_mm = value,
        }
        s
    }
}

/// One row of the table: a knob at one setting on one recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    pub input: String,
    pub knob: Knob,
    /// False for the bristle count (see [`Knob::is_accuracy`]).
    pub accuracy_knob: bool,
    pub setting: f64,
    pub is_default: bool,
    /// Median wall time of the run over the repeats, s.
    pub wall_s: f64,
    /// CPU time of that run (all threads), s.
    pub cpu_s: f64,
    /// Largest per-stroke Hausdorff distance between the boundaries of the run's and the
    /// reference's painted regions, mm (a sliver or hole counts by its distance to the
    /// outline: see `region_hausdorff_mm`).
    pub hausdorff_mm: f64,
    /// Largest per-stroke Hausdorff distance between the painted regions as point sets, mm:
    /// how far paint of one run lies from paint of the other. The defaults are held to
    /// [`DEFAULT_ERROR_LIMIT_MM`] in this measure. A sliver left open between two bristle
    /// tracks in one run and closed in the other costs half its width here, but its distance
    /// to the outer boundary in `hausdorff_mm`.
    pub region_hausdorff_mm: f64,
    /// Symmetric-difference area over the reference perimeter, all strokes, mm.
    pub area_error_mm: f64,
    /// RMS distance of the bristle tips to the reference's at fixed arc lengths, mm (absent
    /// where the bristles are not the same ones, i.e. for the bristle count).
    pub tip_rms_mm: Option<f64>,
    /// RMS distance of the contact centres to the reference's at fixed arc lengths (where
    /// both touch), mm; absent as `tip_rms_mm`.
    pub contact_rms_mm: Option<f64>,
    /// Distance to the run at the next finer setting of the sweep (the reference after the
    /// finest): contact-centre RMS for the knobs that change the physics (physics step,
    /// vertices), region Hausdorff for the others, mm.
    pub next_distance_mm: Option<f64>,
    /// Observed order of convergence from this setting and the next two finer runs:
    /// `ln(d_i / d_i+1) / ln(h_i / h_i+1)` of the distances to the next finer run, `h` the
    /// knob's refinement (the setting; for vertices, one over the free segments).
    pub observed_order: Option<f64>,
    pub output_bytes: u64,
    pub curve_segments: u64,
}

impl Row {
    /// Whether this row's error is under [`DEFAULT_ERROR_LIMIT_MM`] (region Hausdorff).
    pub fn within_limit(&self) -> bool {
        self.region_hausdorff_mm < DEFAULT_ERROR_LIMIT_MM
    }
}

/// What one run produced.
struct RunOutput {
    sims: Vec<StrokeSimulation>,
    sweeps: Vec<StrokeSweeps>,
    output_bytes: u64,
    stats: Stats,
}

/// Renders `recording` to SVG bytes in memory with `settings`: the work a user's render does,
/// minus the file write.
fn run_once(recording: &Recording, settings: &Settings) -> Result<RunOutput> {
    let brush = Brush::build(&settings.brush)?;
    let mut driver = settings.driver.clone();
    driver.tip_probe_spacing_mm = TIP_PROBE_SPACING_MM;
    let mut stats = Stats::default();
    let sims = pipeline::simulate_recording(recording, &brush, &driver, &mut stats);
    let contacts: Vec<_> = sims.iter().map(|s| &s.contacts).collect();
    let paint = pipeline::vector_paint(&brush);
    let sweeps = pipeline::sweep_strokes(&contacts, settings.tolerance_mm, paint, &mut stats);
    let view_box = pipeline::view_box_mm(&contacts, recording, pipeline::DEFAULT_MARGIN_MM);
    let meta = pipeline::metadata_json(&brush, &driver, settings.tolerance_mm);
    let drawing = pipeline::drawing(sweeps, view_box, meta, settings.tolerance_mm);
    let output_bytes = write_svg(&drawing).len() as u64;
    Ok(RunOutput { sims, sweeps: drawing.strokes, output_bytes, stats })
}

/// One bristle's exact (unfitted) sweep as the envelope outlines the fit starts from: one
/// outline per stretch instead of one hull per pose pair, so a scanline crosses it a few
/// times rather than once per hull (comparisons about 15x faster than of the hulls).
fn envelope_path(bristle: &BristleContacts) -> BezPath {
    let mut path = BezPath::new();
    for run in &bristle.runs {
        for chain in run_chains(&run_ellipses(run), crate::vector::DEFAULT_TOLERANCE_MM) {
            append_chain(&chain.segs, &mut path, REFERENCE_ACCURACY_MM);
        }
    }
    path
}

/// Every bristle's exact sweep of a stroke as one path.
fn envelope_union(sim: &StrokeSimulation) -> BezPath {
    let mut path = BezPath::new();
    for b in &sim.contacts.bristles {
        path.extend(envelope_path(b).iter());
    }
    path
}

/// Accumulates comparisons: the largest Hausdorff distance, and the symmetric-difference
/// area over the perimeter, mm.
#[derive(Default)]
struct ErrorSum {
    hausdorff_mm: f64,
    region_hausdorff_mm: f64,
    xor_mm2: f64,
    perimeter_mm: f64,
}

impl ErrorSum {
    /// Compares each (path, reference) pair, in parallel, and folds the results in order, so the
    /// sums do not depend on the number of threads.
    fn add_all(&mut self, pairs: Vec<(BezPath, BezPath)>) {
        use rayon::prelude::*;
        let comparisons: Vec<_> = pairs
            .par_iter()
            .filter(|(p, r)| !(p.elements().is_empty() && r.elements().is_empty()))
            .map(|(p, r)| compare(p, r, MEASURE_RESOLUTION))
            .collect();
        for c in comparisons {
            self.hausdorff_mm = self.hausdorff_mm.max(c.hausdorff_mm);
            self.region_hausdorff_mm = self.region_hausdorff_mm.max(c.region_hausdorff_mm);
            self.xor_mm2 += c.symmetric_difference_mm2;
            self.perimeter_mm += c.reference_perimeter_mm;
        }
    }

    fn result(&self, rms: Option<(f64, f64)>) -> Errors {
        let area = if self.perimeter_mm > 0.0 { self.xor_mm2 / self.perimeter_mm } else { 0.0 };
        Errors {
            hausdorff_mm: self.hausdorff_mm,
            region_hausdorff_mm: self.region_hausdorff_mm,
            area_error_mm: area,
            tip_rms_mm: rms.map(|r| r.0),
            contact_rms_mm: rms.map(|r| r.1),
        }
    }
}

/// A run's errors against its reference (see [`Row`]).
struct Errors {
    hausdorff_mm: f64,
    region_hausdorff_mm: f64,
    area_error_mm: f64,
    tip_rms_mm: Option<f64>,
    contact_rms_mm: Option<f64>,
}

/// Errors of a run against a reference: (max Hausdorff, area error, tip RMS), between the
/// per-stroke unions of the exact (unfitted) envelope sweeps, so a knob's error is its own,
/// not the curve fit's (the fit tolerance's rows measure that; the output's error is at most
/// the sum of the two). Unions, not bristle by bristle: an envelope outline that strays from
/// its own hulls (issue 5's known case on example.json, about 0.2 mm whatever the knob) is
/// covered by its neighbours there.
fn errors(run: &RunOutput, reference: &RunOutput, same_bristles: bool) -> Errors {
    let mut sum = ErrorSum::default();
    sum.add_all(
        run.sims
            .iter()
            .zip(&reference.sims)
            .map(|(a, b)| (envelope_union(a), envelope_union(b)))
            .collect(),
    );
    sum.result(same_bristles.then(|| probe_rms_mm(&run.sims, &reference.sims)))
}

/// Errors of a run's fitted sweeps against their own exact envelope outlines (the unfitted
/// sweeps every other knob is measured on, checked against the hull unions by the exactness
/// tests; comparing with the outlines instead of the per-pose hulls is about twice as fast),
/// bristle by bristle (the tolerance is a promise about each path, and a sliver between two
/// bristles, open in one union and closed in the other, would put boundary points of one union
/// far from the other's boundary though the areas differ by a hair).
fn fit_errors(run: &RunOutput) -> Errors {
    let mut pairs = Vec::new();
    for (sim, sweeps) in run.sims.iter().zip(&run.sweeps) {
        for b in sim.contacts.bristles.iter().filter(|b| !b.runs.is_empty()) {
            let fitted = sweeps.sweeps.iter().find(|s| s.id == b.id).map(|s| s.path.clone());
            pairs.push((fitted.unwrap_or_default(), envelope_path(b)));
        }
    }
    let mut sum = ErrorSum::default();
    sum.add_all(pairs);
    sum.result(Some((0.0, 0.0)))
}

/// RMS distances between matching probes (same stroke, same arc length, same bristle), mm:
/// of the tips, and of the contact centres where both runs touch.
pub fn probe_rms_mm(run: &[StrokeSimulation], reference: &[StrokeSimulation]) -> (f64, f64) {
    let (mut tips, mut n, mut contacts, mut m) = (0.0, 0usize, 0.0, 0usize);
    for (a, b) in run.iter().zip(reference) {
        for (pa, pb) in a.tip_probes.iter().zip(&b.tip_probes) {
            for (ta, tb) in pa.tips_mm.iter().zip(&pb.tips_mm) {
                tips += (0..3).map(|k| (ta[k] - tb[k]).powi(2)).sum::<f64>();
                n += 1;
            }
            for (ca, cb) in pa.contact_centers_mm.iter().zip(&pb.contact_centers_mm) {
                if let (Some(ca), Some(cb)) = (ca, cb) {
                    contacts += (ca[0] - cb[0]).powi(2) + (ca[1] - cb[1]).powi(2);
                    m += 1;
                }
            }
        }
    }
    let rms = |sum: f64, count: usize| if count == 0 { 0.0 } else { (sum / count as f64).sqrt() };
    (rms(tips, n), rms(contacts, m))
}

/// CPU time of this process so far (all threads), s.
pub fn process_cpu_s() -> f64 {
    // SAFETY: getrusage only writes the struct we pass it.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut usage) } != 0 {
        return 0.0;
    }
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(usage.ru_utime) + tv(usage.ru_stime)
}

/// Runs `settings` `repeats` times; returns the run of median wall time with its CPU time.
fn timed_run(
    recording: &Recording,
    settings: &Settings,
    repeats: usize,
) -> Result<(RunOutput, f64, f64)> {
    let mut runs = Vec::new();
    for _ in 0..repeats.max(1) {
        let cpu0 = process_cpu_s();
        let start = Instant::now();
        let out = run_once(recording, settings)?;
        let wall = start.elapsed().as_secs_f64();
        runs.push((out, wall, process_cpu_s() - cpu0));
    }
    runs.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mid = runs.len() / 2;
    Ok(runs.swap_remove(mid))
}

/// A recording's run at the default settings, timed once and shared by every knob whose
/// sweep includes the default (all of them): `sweep_knob_with` fills it on first use.
#[derive(Default)]
pub struct DefaultRun(Option<(RunOutput, f64, f64)>);

/// Sweeps one knob on one recording: the rows, coarse to fine.
pub fn sweep_knob(
    input: &str,
    recording: &Recording,
    defaults: &Settings,
    sweep: &KnobSweep,
    repeats: usize,
) -> Result<Vec<Row>> {
    sweep_knob_with(input, recording, defaults, sweep, repeats, &mut DefaultRun::default())
}

/// [`sweep_knob`], with the default settings' run taken from (or kept in) `default_run`, so
/// that benching several knobs on one recording renders the defaults once, not once per knob.
pub fn sweep_knob_with(
    input: &str,
    recording: &Recording,
    defaults: &Settings,
    sweep: &KnobSweep,
    repeats: usize,
    default_run: &mut DefaultRun,
) -> Result<Vec<Row>> {
    let reference = if sweep.knob == Knob::Tolerance {
        None
    } else {
        Some(run_once(recording, &defaults.with(sweep.knob, sweep.reference))?)
    };
    let mut rows = Vec::new();
    // Every setting's run (the default's is in `default_run`), for the distances between
    // successive ones.
    let mut fresh_runs: Vec<Option<RunOutput>> = Vec::new();
    for &value in &sweep.settings {
        let is_default = (value - sweep.default).abs() <= 1e-9 * sweep.default.abs().max(1.0);
        let fresh;
        let (out, wall_s, cpu_s) = if is_default {
            if default_run.0.is_none() {
                default_run.0 = Some(timed_run(recording, defaults, repeats)?);
            }
            let Some((out, wall_s, cpu_s)) = &default_run.0 else {
                unreachable!("the default run was just made")
            };
            fresh = None;
            (out, *wall_s, *cpu_s)
        } else {
            let run = timed_run(recording, &defaults.with(sweep.knob, value), repeats)?;
            fresh = Some(run);
            let Some((out, wall_s, cpu_s)) = &fresh else { unreachable!("just made") };
            (out, *wall_s, *cpu_s)
        };
        let e = match &reference {
            Some(r) => errors(out, r, sweep.knob != Knob::Bristles),
            None => fit_errors(out),
        };
        rows.push(Row {
            input: input.to_string(),
            knob: sweep.knob,
            accuracy_knob: sweep.knob.is_accuracy(),
            setting: value,
            is_default,
            wall_s,
            cpu_s,
            hausdorff_mm: e.hausdorff_mm,
            region_hausdorff_mm: e.region_hausdorff_mm,
            area_error_mm: e.area_error_mm,
            tip_rms_mm: e.tip_rms_mm,
            contact_rms_mm: e.contact_rms_mm,
            next_distance_mm: None,
            observed_order: None,
            output_bytes: out.output_bytes,
            curve_segments: out.stats.curve_segments,
        });
        fresh_runs.push(fresh.map(|f| f.0));
    }
    // Distances between successive runs, the last against the reference; the tolerance's
    // error is already against the exact sweep, so its own errors are the distances.
    let run_at = |i: usize| -> Option<&RunOutput> {
        match &fresh_runs[i] {
            Some(out) => Some(out),
            None => default_run.0.as_ref().map(|d| &d.0),
        }
    };
    for i in 0..rows.len() {
        rows[i].next_distance_mm = match (sweep.knob, &reference) {
            (Knob::Bristles, _) => None,
            (Knob::Tolerance, _) => Some(rows[i].region_hausdorff_mm),
            (knob, Some(r)) => {
                let (Some(a), b) =
                    (run_at(i), if i + 1 < rows.len() { run_at(i + 1) } else { Some(r) })
                else {
                    continue;
                };
                b.map(|b| match knob {
                    Knob::PhysicsStep | Knob::Vertices => probe_rms_mm(&a.sims, &b.sims).1,
                    _ => errors(a, b, false).region_hausdorff_mm,
                })
            }
            (_, None) => None,
        };
    }
    let settings: Vec<f64> = rows.iter().map(|r| r.setting).chain([sweep.reference]).collect();
    for i in 0..rows.len() {
        let (Some(d0), Some(d1)) =
            (rows[i].next_distance_mm, rows.get(i + 1).and_then(|r| r.next_distance_mm))
        else {
            continue;
        };
        let (h0, h1) = (sweep.knob.refinement(settings[i]), sweep.knob.refinement(settings[i + 1]));
        let order = (d0 / d1).ln() / (h0 / h1).ln();
        rows[i].observed_order = (d0 > 0.0 && d1 > 0.0 && order.is_finite()).then_some(order);
    }
    Ok(rows)
}

/// How far a run moves when every input sample is moved by up to 10 nm: the floor below
/// which no knob's error can be resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoiseFloor {
    pub input: String,
    /// Region Hausdorff distance between the default run and the perturbed one, mm.
    pub region_hausdorff_mm: f64,
    /// Contact-centre and tip RMS distance between them, mm.
    pub contact_rms_mm: f64,
    pub tip_rms_mm: f64,
}

/// Largest move of a sample by [`noise_floor`], mm.
pub const NOISE_MM: f64 = 1e-5;

/// The noise floor of the default settings on `recording`: the default run (from
/// `default_run`, made if need be) against the same settings on the recording with every
/// sample's position moved by a fixed pseudo-random offset of at most [`NOISE_MM`] per axis.
pub fn noise_floor(
    input: &str,
    recording: &Recording,
    defaults: &Settings,
    default_run: &mut DefaultRun,
) -> Result<NoiseFloor> {
    if default_run.0.is_none() {
        default_run.0 = Some(timed_run(recording, defaults, 1)?);
    }
    let mut noisy = recording.clone();
    // splitmix64: the same offsets on every machine.
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        ((z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * NOISE_MM
    };
    for sample in noisy.strokes.iter_mut().flat_map(|s| s.samples.iter_mut()) {
        sample.x_mm += next();
        sample.y_mm += next();
    }
    let perturbed = run_once(&noisy, defaults)?;
    let Some((base, _, _)) = &default_run.0 else { unreachable!("the default run was just made") };
    let e = errors(&perturbed, base, true);
    Ok(NoiseFloor {
        input: input.to_string(),
        region_hausdorff_mm: e.region_hausdorff_mm,
        contact_rms_mm: e.contact_rms_mm.unwrap_or(0.0),
        tip_rms_mm: e.tip_rms_mm.unwrap_or(0.0),
    })
}

/// One knob's default over every benched recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KnobSummary {
    pub knob: Knob,
    pub accuracy_knob: bool,
    /// The default setting.
    pub setting: f64,
    /// Largest Hausdorff error (painted regions as point sets) of the default over the
    /// recordings, mm, and where.
    pub worst_default_hausdorff_mm: f64,
    /// Largest boundary Hausdorff error of the default over the recordings, mm.
    pub worst_default_boundary_hausdorff_mm: f64,
    pub worst_input: String,
    /// Recordings measured.
    pub inputs: usize,
    /// Whether the default's error is under [`DEFAULT_ERROR_LIMIT_MM`] on every recording;
    /// `None` for a knob that is not an accuracy knob.
    pub under_limit: Option<bool>,
}

/// Per knob (in [`Knob::ALL`] order), the default rows' worst error over the recordings.
pub fn summarize(rows: &[Row]) -> Vec<KnobSummary> {
    Knob::ALL
        .into_iter()
        .filter_map(|knob| {
            let defaults: Vec<&Row> =
                rows.iter().filter(|r| r.knob == knob && r.is_default).collect();
            let worst = defaults.iter().copied().reduce(|a, b| {
                if b.region_hausdorff_mm > a.region_hausdorff_mm {
                    b
                } else {
                    a
                }
            })?;
            let under = defaults.iter().all(|r| r.within_limit());
            let boundary = defaults.iter().map(|r| r.hausdorff_mm).fold(0.0, f64::max);
            Some(KnobSummary {
                knob,
                accuracy_knob: knob.is_accuracy(),
                setting: worst.setting,
                worst_default_hausdorff_mm: worst.region_hausdorff_mm,
                worst_default_boundary_hausdorff_mm: boundary,
                worst_input: worst.input.clone(),
                inputs: defaults.len(),
                under_limit: knob.is_accuracy().then_some(under),
            })
        })
        .collect()
}

/// Indices of the rows on the Pareto front of (wall time, Hausdorff error): no other row is
/// both faster and more accurate.
pub fn pareto_front(rows: &[&Row]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| {
        rows[a]
            .wall_s
            .total_cmp(&rows[b].wall_s)
            .then(rows[a].region_hausdorff_mm.total_cmp(&rows[b].region_hausdorff_mm))
    });
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in order {
        if rows[i].region_hausdorff_mm < best {
            best = rows[i].region_hausdorff_mm;
            front.push(i);
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(wall_s: f64, hausdorff_mm: f64) -> Row {
        Row {
            input: String::new(),
            knob: Knob::PhysicsStep,
            accuracy_knob: true,
            setting: 0.0,
            is_default: false,
            wall_s,
            cpu_s: wall_s,
            hausdorff_mm,
            region_hausdorff_mm: hausdorff_mm,
            area_error_mm: 0.0,
            tip_rms_mm: None,
            contact_rms_mm: None,
            next_distance_mm: None,
            observed_order: None,
            output_bytes: 0,
            curve_segments: 0,
        }
    }

    #[test]
    fn pareto_front_drops_dominated_rows() {
        let rows = [row(1.0, 0.5), row(2.0, 0.6), row(3.0, 0.1), row(0.5, 0.9)];
        let refs: Vec<&Row> = rows.iter().collect();
        let mut front = pareto_front(&refs);
        front.sort();
        // (2.0, 0.6) is slower and less accurate than (1.0, 0.5).
        assert_eq!(front, vec![0, 2, 3]);
    }

    #[test]
    fn cpu_clock_advances_with_work() {
        let t0 = process_cpu_s();
        let mut x = 0.0f64;
        for i in 0..20_000_000u64 {
            x += (i as f64).sqrt();
        }
        assert!(x > 0.0);
        assert!(process_cpu_s() > t0);
    }
}
