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
        sweep(
            Knob::PhysicsStep,
            &[2.0, 1.0, 0.5, 0.25, 0.125],
            &[1.0, 0.5, 0.25],
            d.driver.physics_step_mm,
            0.0625,
        ),
        // Stamps fall at least once per physics step, so spacings much above the physics step
        // (0.25 mm, about half a default bristle diameter) change nothing: sweep below it.
        sweep(
            Knob::StampSpacing,
            &[1.0, 0.5, 0.25, 0.125],
            &[1.0, 0.5, 0.25],
            d.driver.stamp_spacing,
            0.0625,
        ),
        sweep(
            Knob::Vertices,
            &[3.0, 4.0, 6.0, 8.0],
            &[3.0, 4.0, 6.0],
            d.driver.vertices_per_bristle as f64,
            12.0,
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

    fn result(&self, tip_rms_mm: Option<f64>) -> Errors {
        let area = if self.perimeter_mm > 0.0 { self.xor_mm2 / self.perimeter_mm } else { 0.0 };
        Errors {
            hausdorff_mm: self.hausdorff_mm,
            region_hausdorff_mm: self.region_hausdorff_mm,
            area_error_mm: area,
            tip_rms_mm,
        }
    }
}

/// A run's errors against its reference (see [`Row`]).
struct Errors {
    hausdorff_mm: f64,
    region_hausdorff_mm: f64,
    area_error_mm: f64,
    tip_rms_mm: Option<f64>,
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
    sum.result(same_bristles.then(|| tip_rms_mm(&run.sims, &reference.sims)))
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
    sum.result(Some(0.0))
}

/// RMS distance between matching tip probes (same stroke, same arc length, same bristle), mm.
fn tip_rms_mm(run: &[StrokeSimulation], reference: &[StrokeSimulation]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (a, b) in run.iter().zip(reference) {
        for (pa, pb) in a.tip_probes.iter().zip(&b.tip_probes) {
            for (ta, tb) in pa.tips_mm.iter().zip(&pb.tips_mm) {
                sum += (0..3).map(|k| (ta[k] - tb[k]).powi(2)).sum::<f64>();
                n += 1;
            }
        }
    }
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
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
            (out, *wall_s, *cpu_s)
        } else {
            fresh = timed_run(recording, &defaults.with(sweep.knob, value), repeats)?;
            (&fresh.0, fresh.1, fresh.2)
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
            output_bytes: out.output_bytes,
            curve_segments: out.stats.curve_segments,
        });
    }
    Ok(rows)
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
