//! The stroke driver (SPEC.md 7): walks a brush along a brush path, steps every bristle's rod
//! in the brush (ferrule) frame and extracts contact poses at finely spaced stamps.
//!
//! Schedule: physics instants are spaced by arc length (`physics_step_mm`) and, where the pen
//! moves slowly or stands still while pressure or tilt change, by time
//! (`max_physics_interval_s`); h is the recording's time between instants, clamped to
//! `[min_step_s, max_step_s]`. Stamps subdivide each physics interval by arc length, at most
//! `stamp_spacing` mm apart (at least one stamp per interval, at its end), whatever the
//! bristles' diameters. At a stamp, each bristle's shape is linearly interpolated between the
//! two physics states around it (brush frame) and placed with the ferrule pose of the smooth
//! path at the stamp.
//!
//! Stamps are placed by error, not by bristle size. The hull of two consecutive poses is exact
//! for the motion interpolated between them; the motion the stamps sample (the interpolated
//! shape carried along the curved, turning path, and cut by the contact band) strays from that.
//! Between every two consecutive poses of a run the contact half way is computed, and where
//! an end of its major axis lies further than [`motion_error_mm`] (a tenth of the stamp
//! spacing: 0.025 mm at the default 0.25 mm) from the mid-point of the two poses' ends, poses
//! are bisected in (up to [`REFINE_DEPTH`] times). For motion smooth between two poses (second
//! order in the arc length) the half-way deviation is the largest, so every pose pair's hull
//! lies within that bound of what the bristle swept between them. The bound is in mm, so the
//! poses per bristle do not grow with the bristle count.
//!
//! Each stroke starts from a brush at rest, lowered onto the first pose (pre-roll: at 45
//! degrees along the stroke's first direction, straight down for a dab), without stamps.
//! Physics steps are split so the ferrule moves and turns at most `physics_step_mm` per step,
//! and so the path's tangent turns at most [`MAX_PATH_TURN_RAD`] at the default step (in
//! proportion to it); each bristle's step is then checked against the change its previous
//! step predicts and redone in halves where it is over the tolerance (error control; a snap
//! is settled through by gradient flow). Every part's end is a knot with its own pose.
//!
//! Skips: a sleeping (or motionless, out-of-reach) bristle is not stepped until the canvas
//! comes within its reach or gravity turns in the brush frame; a step every bristle skips is a
//! resting brush and counts as no physics step; a bristle whose root is further above the
//! canvas than its length is not tested for contact. A bristle touching at neither of two
//! consecutive stamps is tested half way between them (a touch there would be missed) unless
//! its heights at the two stamps bound it off the canvas half way.
//!
//! Bristles are independent: the stroke's plan (steps, stamps, probes) is built once, then
//! each bristle runs it on its own, in parallel with rayon for brushes of at least
//! `parallel_min_bristles`. Each bristle's work is sequential in time and results stay in
//! bristle order, so output is identical on any number of threads.

use glam::DVec3;
use rayon::prelude::*;

use super::contact::{
    contact_ellipse, midpoint_deviation_mm, protrusion_mm, unwrap_half_turn, Ellipse,
};
use super::{
    BristleContacts, ContactPose, DriverSettings, StrokeContacts, StrokeSimulation, TipProbe,
};
use crate::brush::{BristleSpec, Brush, FerrulePose};
use crate::path::{BrushPath, PathPose};
use crate::physics::{CanvasMotion, CanvasPlane, Environment, Material, Rod, RodSnapshot, Statics};
use crate::stats::Stats;

const MM: f64 = 1e-3;
/// A bristle out of the canvas's reach whose vertices all moved less than this in a step is
/// at rest, mm (1 nm: far below anything visible; the physics' own sleep test may take
/// longer to trigger for a bristle bent by gravity).
const REST_MM: f64 = 1e-6;

/// A stroke lands along its direction this far into it, mm.
const LANDING_DIRECTION_MM: f64 = 0.5;

/// Bisection steps placing a bristle's touch-down or lift-off between two stamps: the
/// instant is found to 2^-10 of the stamp interval (well under a micrometre at the default
/// spacing).
const CROSSING_BISECTIONS: usize = 10;

/// Extra poses go between two poses of a run where the contact half way between them is
/// further than this fraction of the stamp spacing from where straight motion would put it
/// (see [`motion_error_mm`]).
const REFINE_FRACTION_OF_SPACING: f64 = 0.1;
/// Relative slack of the stamp count of an interval: a physics interval of exactly the stamp
/// spacing (up to rounding; the schedule allows `1.000_001` steps) gets one stamp, not two.
const STAMP_SLACK: f64 = 1e-6;
/// A touch-down or lift-off pose is kept where it reaches beyond the stamp pose next to it by
/// more than this fraction of the bristle radius, or than [`motion_error_mm`] where that is
/// less (else it adds no area, only a growth-in-place step that the envelope must write as a
/// hull).
const CROSSING_FRACTION: f64 = 0.05;
/// At most this many bisections between two stamps (up to 2^depth - 1 extra poses).
const REFINE_DEPTH: usize = 5;
/// At most this many halvings of a physics step where its error estimate asks (1/64 of the
/// step: 0.004 mm at the default 0.25 mm).
const MAX_REFINEMENT: u32 = 6;
/// A step split as finely as allowed whose bristle moved more than this many times the
/// step's length, and more than `SNAP_RADII` of its radius, snapped between equilibria.
const SNAP_FACTOR: f64 = 100.0;
const SNAP_RADII: f64 = 0.1;
/// The step length the physics tolerance and the path-turn limit are stated for, mm (the
/// default physics step).
const TOLERANCE_STEP_MM: f64 = 0.25;
/// The most the path's tangent turns over one physics step at a physics step of
/// [`TOLERANCE_STEP_MM`], radians, in proportion to the physics step. Friction's anchors take
/// the canvas's motion under a contact as the step's chord (to second order, with the step
/// before); inside a tight turn or a U-turn of the pen the slip turns within the step, and a
/// step straddling the turn puts the tip where the turn falls within it, an error that does
/// not shrink in step with the physics step (the turn's place in the step changes with it).
/// So tight turns are walked in steps that refine with the knob: 0.2 rad limits paths curved
/// tighter than a 1.25 mm radius at the default step.
const MAX_PATH_TURN_RAD: f64 = 0.2;
/// A quasi-static part (or step) is at most this many times as long as the one before it;
/// longer, it is split first (see [`BristleState::settle_part`]), so that after a finely
/// split stretch the parts grow back geometrically.
const MAX_PART_GROWTH: f64 = 2.0;

/// The error a quasi-static step (or part of one) may have before it is split, mm:
/// `physics_tolerance_mm` at a physics step of [`TOLERANCE_STEP_MM`], in proportion to the
/// physics step. Events where the motion kinks (a contact starting or stopping to slide) have
/// an error proportional to the part they fall in and are split until it is within this; a
/// jump (a snap) is split as far as allowed. Between events the steps are second order and
/// the estimate (the second difference) stays far below. Proportional to the physics step, so
/// that refining the physics step refines the events too: the knob converges on its own.
fn error_allowed_mm(settings: &DriverSettings) -> f64 {
    settings.physics_tolerance_mm * settings.physics_step_mm / TOLERANCE_STEP_MM
}

/// How far, mm, the contact half way between two consecutive poses of a run may lie from
/// the straight motion their hull stands for before a pose is added between them: a tenth of
/// the stamp spacing (in mm, so it does not shrink with the bristles' diameters).
fn motion_error_mm(settings: &DriverSettings) -> f64 {
    REFINE_FRACTION_OF_SPACING * settings.stamp_spacing
}

/// One stamp (or tip probe) inside a physics interval.
#[derive(Clone, Copy)]
struct Sample {
    /// Interpolation weight of the interval's end state.
    alpha: f64,
    pose: FerrulePose,
    t_s: f64,
    /// Arc length of the path at the sample, mm.
    s_mm: f64,
    index: u32,
}

/// The half-way sample of a stamp interval, with what a bristle needs to bound its height
/// there from its heights at the two stamps (see [`BristleState::may_touch_half_way`]).
#[derive(Clone, Copy)]
struct HalfWay {
    sample: Sample,
    /// How far the ferrule at the half-way sample is below the mean of its heights at the two
    /// stamps, mm (>= 0).
    ferrule_drop_mm: f64,
    /// Half the sum of the distances of the brush-frame up direction at the half-way sample
    /// from that at either stamp (unit vectors; zero when the pen does not tilt).
    up_change: f64,
}

impl HalfWay {
    fn new(a: &Sample, m: Sample, b: &Sample) -> HalfWay {
        let up = |s: &Sample| s.pose.direction_to_brush(DVec3::Z);
        let ferrule_z = |s: &Sample| s.pose.position_mm.z;
        let up_m = up(&m);
        HalfWay {
            sample: m,
            ferrule_drop_mm: (0.5 * (ferrule_z(a) + ferrule_z(b)) - ferrule_z(&m)).max(0.0),
            up_change: 0.5 * ((up_m - up(a)).length() + (up_m - up(b)).length()),
        }
    }
}

/// The stroke's brush and path, for samples between stamps.
struct StrokeGeometry<'a> {
    brush: &'a Brush,
    path: &'a BrushPath,
}

impl StrokeGeometry<'_> {
    /// The sample at fraction `u` of the way from stamp `a` to stamp `b` (same physics
    /// interval): by arc length where the pen moves, by time where it stands still.
    fn between(&self, a: &Sample, b: &Sample, u: f64) -> Sample {
        let pose = if b.s_mm > a.s_mm {
            let mut p = self.path.pose_at_length(a.s_mm + u * (b.s_mm - a.s_mm));
            p.t_s = p.t_s.clamp(a.t_s.min(b.t_s), b.t_s.max(a.t_s));
            p
        } else {
            self.path.pose_at_time(a.t_s + u * (b.t_s - a.t_s))
        };
        Sample {
            alpha: a.alpha + u * (b.alpha - a.alpha),
            pose: self.brush.ferrule_pose(&pose),
            t_s: pose.t_s,
            s_mm: pose.s_mm,
            index: b.index,
        }
    }
}

/// Where a physics step's ends lie on the stroke, so that a bristle can split the step.
#[derive(Clone, Copy)]
enum Span {
    /// Along the brush path, between two of its poses.
    Path(PathPose, PathPose),
    /// A straight move of the ferrule (the pre-roll lowering the brush).
    Straight,
}

/// Environment of one physics step, shared by all bristles.
#[derive(Clone, Copy)]
struct StepInput {
    h_s: f64,
    span: Span,
    /// How far the step moves and turns the ferrule (the larger, turning measured at the
    /// brush's reach), mm: the scale of the bristles' motion over the step.
    length_mm: f64,
    /// Quasi-static stepping: how, and the canvas's motion in the brush frame over the step
    /// (friction acts on each contact's slip relative to the canvas point under it).
    statics: Option<Statics>,
    canvas_motion: CanvasMotion,
    from: FerrulePose,
    to: FerrulePose,
    env_with_canvas: Environment,
    env_in_air: Environment,
    gravity_brush: DVec3,
}

struct BristleState {
    spec: BristleSpec,
    rod: Rod,
    radius_mm: f64,
    /// [`motion_error_mm`] of the settings.
    motion_error_mm: f64,
    /// The shape (brush frame, mm) when the current physics interval began, and when it
    /// ended.
    previous_mm: Vec<DVec3>,
    current_mm: Vec<DVec3>,
    /// Where the interval was split (see [`BristleState::step`]): the fractions of the way
    /// at which the shapes in `knot_mm` (one shape of `current_mm.len()` after another) were
    /// reached; the last is 1 and its shape is `current_mm`. Shapes between are interpolated
    /// linearly between neighbouring knots.
    knot_alpha: Vec<f64>,
    knot_mm: Vec<DVec3>,
    /// The bristle's change of shape over its last physics step (brush frame, mm), and that
    /// step's `length_mm`: the prediction each step's error is measured against.
    last_change_mm: Vec<DVec3>,
    last_length_mm: f64,
    snapshot: RodSnapshot,
    /// Scratch: the shape at the start of the part being stepped (brush frame, mm).
    part_start_mm: Vec<DVec3>,
    /// Gravity (brush frame) of the last integrated step.
    gravity_brush: DVec3,
    /// Out of reach and (practically) motionless in its last step: not stepped again until
    /// the canvas comes within reach or gravity turns.
    at_rest: bool,
    runs: Vec<Vec<ContactPose>>,
    in_run: bool,
    /// The sample and ellipse of the last pose of the current run (its `alpha` relative to
    /// the interval it was in); `None` outside contact.
    last_pose: Option<(Sample, Ellipse)>,
    probe_tips: Vec<[f64; 3]>,
    probe_contacts: Vec<Option<[f64; 2]>>,
    last_stamp_mm: Option<Vec<DVec3>>,
    /// The last stamp recorded (its `alpha` relative to the interval it was in).
    last_stamp: Option<Sample>,
    /// A lower bound of the bristle's height over the contact band at the last stamp, mm;
    /// `None` where it touched there (or before the first stamp).
    last_clearance_mm: Option<f64>,
    /// Farthest any vertex can be from the ferrule (brush-frame origin), mm, with the
    /// stretch allowance of [`BristleState::can_reach`].
    extent_mm: f64,
    own_motion_mm: Vec<f64>,
    /// Scratch: the shape at a stamp, document space, mm.
    shape_mm: Vec<DVec3>,
    /// Plan entries (first, last) this bristle skipped at rest.
    skipped_runs: Vec<(usize, usize)>,
    counters: Counters,
}

/// What every part of a bristle's step shares.
struct PartContext<'a> {
    statics: &'a Statics,
    geometry: &'a StrokeGeometry<'a>,
    settings: &'a DriverSettings,
}

/// Whether a (split) step was computed, and whether some part of it rested.
#[derive(Clone, Copy)]
struct PartOutcome {
    stepped: bool,
    skipped: bool,
}

#[derive(Default, Clone, Copy)]
struct Counters {
    bristle_steps: u64,
    refined_steps: u64,
    snaps: u64,
    newton_iterations: u64,
    sleeping_skipped: u64,
    contact_tests_skipped: u64,
    half_way_tests: u64,
    half_way_tests_skipped: u64,
    contacts: u64,
}

/// Simulates `brush` along `path` and returns every bristle's contact runs (and tip probes
/// when `settings.tip_probe_spacing_mm > 0`). Adds its work to `stats`.
pub fn simulate_stroke(
    brush: &Brush,
    path: &BrushPath,
    settings: &DriverSettings,
    stats: &mut Stats,
) -> StrokeSimulation {
    simulate_stroke_observed(brush, path, settings, stats, &|_| {})
}

/// [`simulate_stroke`], calling `bristles_done` with the number of bristles that have run the
/// whole stroke each time one more has (from the worker threads, in increasing order). The
/// result is the same.
pub fn simulate_stroke_observed(
    brush: &Brush,
    path: &BrushPath,
    settings: &DriverSettings,
    stats: &mut Stats,
    bristles_done: &(dyn Fn(usize) + Sync),
) -> StrokeSimulation {
    // One chunk: the whole plan is built, then every bristle runs it on its own.
    let mut never = |_: StrokeContacts| {};
    let windows = Windows { chunk_entries: usize::MAX, max_poses: usize::MAX, sink: &mut never };
    simulate(brush, path, settings, stats, bristles_done, &|_| {}, windows)
}

/// Contact poses a windowed simulation lets the bristles hold (finished runs and the open
/// runs so far, all bristles together) before it hands them on: 2^17 poses are 6.3 MB, and
/// sweeping them takes several times that (a 10 m stroke at the default brush peaks at
/// about 50 MB resident).
pub const WINDOW_POSES: usize = 1 << 17;

/// [`simulate_stroke`] with memory bounded by a window rather than by the stroke's length:
/// the stroke's plan is built and run a chunk at a time (all bristles run a chunk before the
/// next is built), and whenever the bristles hold more than `max_poses` contact poses they are
/// handed to `window` (each bristle's finished runs, and its open run cut at its last pose,
/// which stays as the first pose of the rest of the run: the two hulls' unions are the
/// run's). The returned simulation holds what is left; together with the windows, in order,
/// these are the runs of [`simulate_stroke`] with some runs cut in two. `done` receives the
/// fraction of the stroke's arc length done after each chunk. The chunks and cuts depend on
/// the pose counts only, not on the threads, so results do not either.
pub fn simulate_stroke_windowed(
    brush: &Brush,
    path: &BrushPath,
    settings: &DriverSettings,
    stats: &mut Stats,
    max_poses: usize,
    done: &(dyn Fn(f64) + Sync),
    window: &mut dyn FnMut(StrokeContacts),
) -> StrokeSimulation {
    // A chunk holds about a quarter of the window's poses at one pose per stamp per bristle.
    let per_chunk = max_poses / (4 * brush.bristles.len().max(1));
    let chunk_entries = per_chunk.clamp(16, 4096);
    let windows = Windows { chunk_entries, max_poses, sink: window };
    simulate(brush, path, settings, stats, &|_| {}, done, windows)
}

/// How a simulation hands its poses on: plan entries per chunk, poses held before a window is
/// handed to `sink`.
struct Windows<'a> {
    chunk_entries: usize,
    max_poses: usize,
    sink: &'a mut dyn FnMut(StrokeContacts),
}

fn simulate(
    brush: &Brush,
    path: &BrushPath,
    settings: &DriverSettings,
    stats: &mut Stats,
    bristles_done: &(dyn Fn(usize) + Sync),
    chunk_done: &(dyn Fn(f64) + Sync),
    windows: Windows<'_>,
) -> StrokeSimulation {
    let settings = sanitized(settings);
    let mut bristles: Vec<BristleState> =
        brush.bristles.iter().map(|b| BristleState::new(brush, b, &settings)).collect();
    let record_motion = settings.record_motion;
    let geometry = StrokeGeometry { brush, path };
    let mut planner = Planner::new(brush, path, &settings);
    let length_mm = path.length_mm();

    // Bristles are independent: each runs a chunk of the plan on its own (one parallel task
    // per bristle, sequential in time), so results do not depend on the number of threads.
    let finished = std::sync::Mutex::new(0usize);
    let mut plan: Vec<Planned> = Vec::new();
    // Per plan entry of the whole stroke, whether it is a physics step.
    let mut has_input: Vec<bool> = Vec::new();
    let mut held_poses = 0usize;
    let sink = windows.sink;
    loop {
        plan.clear();
        planner.fill(&geometry, &mut plan, windows.chunk_entries);
        if plan.is_empty() {
            break;
        }
        let offset = has_input.len();
        has_input.extend(plan.iter().map(|p| p.input.is_some()));
        let last_chunk = planner.exhausted();
        let run = |b: &mut BristleState| {
            let poses_before = b.counters.contacts;
            for (index, planned) in plan.iter().enumerate() {
                if let Some(input) = &planned.input {
                    b.step(input, offset + index, &geometry, &settings);
                }
                b.record(planned, record_motion, &geometry);
                b.start_interval();
            }
            // Counted and reported under one lock, so reports come in increasing order.
            if last_chunk {
                if let Ok(mut done) = finished.lock() {
                    *done += 1;
                    bristles_done(*done);
                }
            }
            (b.counters.contacts - poses_before) as usize
        };
        held_poses += if bristles.len() >= settings.parallel_min_bristles {
            bristles.par_iter_mut().map(run).sum::<usize>()
        } else {
            bristles.iter_mut().map(run).sum::<usize>()
        };
        if held_poses > windows.max_poses && !last_chunk {
            sink(StrokeContacts {
                bristles: bristles.iter_mut().map(BristleState::take_window).collect(),
                stamp_count: planner.stamp_count,
            });
            held_poses = bristles.iter().map(BristleState::held_poses).sum();
        }
        if !last_chunk && length_mm > 0.0 {
            chunk_done((planner.s_mm / length_mm).clamp(0.0, 1.0));
        }
    }

    // A step that every bristle skipped is a resting brush: no physics at all.
    let physics_plans = has_input.iter().filter(|&&p| p).count() as u64;
    // Where the bristles' skipped runs start and end (held per run, not per plan entry: a
    // long stroke has many entries), swept in order.
    let mut events: Vec<(usize, i64)> = Vec::new();
    for b in &bristles {
        for &(first, last) in &b.skipped_runs {
            events.push((first, 1));
            events.push((last + 1, -1));
        }
    }
    events.sort_unstable();
    let n = bristles.len() as i64;
    let mut resting_steps = 0u64;
    let mut count = 0i64;
    for (k, &(index, delta)) in events.iter().enumerate() {
        count += delta;
        let next = events.get(k + 1).map_or(has_input.len(), |e| e.0).min(has_input.len());
        if count == n && index < next {
            resting_steps += has_input[index..next].iter().filter(|&&p| p).count() as u64;
        }
    }
    stats.physics_steps += physics_plans - resting_steps;
    stats.resting_brush_steps_skipped += resting_steps * n as u64;
    let stamp_count = planner.stamp_count;
    stats.stamps += u64::from(stamp_count);
    let mut tip_probes: Vec<TipProbe> = planner
        .probe_s
        .iter()
        .map(|&s_mm| TipProbe { s_mm, tips_mm: Vec::new(), contact_centers_mm: Vec::new() })
        .collect();
    let mut out = Vec::with_capacity(bristles.len());
    let mut own_motion_mm = Vec::new();
    let mut sleeping_skipped = 0u64;
    for b in bristles {
        if record_motion {
            own_motion_mm.push(b.own_motion_mm);
        }
        stats.bristle_steps += b.counters.bristle_steps;
        stats.newton_iterations += b.counters.newton_iterations;
        stats.refined_bristle_steps += b.counters.refined_steps;
        stats.snaps += b.counters.snaps;
        sleeping_skipped += b.counters.sleeping_skipped;
        stats.contact_tests_skipped += b.counters.contact_tests_skipped;
        stats.half_way_contact_tests += b.counters.half_way_tests;
        stats.half_way_contact_tests_skipped += b.counters.half_way_tests_skipped;
        stats.contacts += b.counters.contacts;
        for ((probe, tip), contact) in
            tip_probes.iter_mut().zip(&b.probe_tips).zip(&b.probe_contacts)
        {
            probe.tips_mm.push(*tip);
            probe.contact_centers_mm.push(*contact);
        }
        out.push(BristleContacts { id: b.spec.id, diameter_mm: b.spec.diameter_mm, runs: b.runs });
    }
    // Skips of a resting brush are counted there, not as sleeping bristles.
    stats.sleeping_bristle_steps_skipped += sleeping_skipped - resting_steps * n as u64;
    StrokeSimulation {
        contacts: StrokeContacts { bristles: out, stamp_count },
        tip_probes,
        own_motion_mm,
    }
}

/// Builds a stroke's plan, shared by all bristles, a chunk at a time: the pre-roll (the brush
/// lowered from just above the canvas to the first pose, so bristles meet the canvas
/// gradually), stamp 0 at the start, then every physics interval with its stamps and probes.
struct Planner<'a> {
    brush: &'a Brush,
    path: &'a BrushPath,
    settings: &'a DriverSettings,
    schedule: Schedule<'a>,
    /// The last physics instant planned and its ferrule pose; `None` before the first.
    previous: Option<(PathPose, FerrulePose)>,
    last_stamp: Option<Sample>,
    stamp_count: u32,
    probe_s: Vec<f64>,
    /// Arc length planned so far, mm.
    s_mm: f64,
    done: bool,
}

impl<'a> Planner<'a> {
    fn new(brush: &'a Brush, path: &'a BrushPath, settings: &'a DriverSettings) -> Planner<'a> {
        Planner {
            brush,
            path,
            settings,
            schedule: Schedule::new(brush, path, settings),
            previous: None,
            last_stamp: None,
            stamp_count: 1,
            probe_s: Vec::new(),
            s_mm: 0.0,
            done: false,
        }
    }

    /// Whether the whole stroke is planned.
    fn exhausted(&self) -> bool {
        self.done
    }

    /// Appends up to `max` physics intervals (the first call also the pre-roll and stamp 0).
    fn fill(&mut self, geometry: &StrokeGeometry, plan: &mut Vec<Planned>, max: usize) {
        let (brush, path, settings) = (self.brush, self.path, self.settings);
        let probe_ds = settings.tip_probe_spacing_mm;
        if self.previous.is_none() {
            let Some(start) = self.schedule.next() else {
                self.done = true;
                return;
            };
            let start_pose = brush.ferrule_pose(&start);
            let mut previous: Option<FerrulePose> = None;
            // A moving stroke lands along its first direction; a dab comes straight down.
            let landing = (path.length_mm() > 1e-6).then(|| {
                let t = path.pose_at_length(path.length_mm().min(LANDING_DIRECTION_MM)).tangent;
                DVec3::new(t[0], t[1], 0.0)
            });
            for (pose, h_s) in pre_roll(brush, &start_pose, landing, settings) {
                let input = step_input(
                    brush,
                    &previous.unwrap_or(pose),
                    &pose,
                    h_s,
                    Span::Straight,
                    settings,
                );
                previous = Some(pose);
                plan.push(Planned {
                    input: Some(input),
                    stamps: Vec::new(),
                    mids: Vec::new(),
                    probes: Vec::new(),
                });
            }
            let first =
                Sample { alpha: 1.0, pose: start_pose, t_s: start.t_s, s_mm: start.s_mm, index: 0 };
            if probe_ds > 0.0 {
                self.probe_s.push(0.0);
            }
            plan.push(Planned {
                input: None,
                stamps: vec![first],
                mids: vec![HalfWay { sample: first, ferrule_drop_mm: 0.0, up_change: 0.0 }],
                probes: if probe_ds > 0.0 { vec![first] } else { Vec::new() },
            });
            self.previous = Some((start, start_pose));
            self.last_stamp = Some(first);
            self.s_mm = start.s_mm;
        }
        let stamp_ds = settings.stamp_spacing;
        for _ in 0..max {
            let (Some((a, a_pose)), Some(last_stamp)) = (self.previous, self.last_stamp) else {
                break;
            };
            let Some(b) = self.schedule.next() else {
                self.done = true;
                return;
            };
            let b_pose = brush.ferrule_pose(&b);
            let h_s = (b.t_s - a.t_s).clamp(settings.min_step_s, settings.max_step_s);
            let stamps = interval_stamps(brush, path, &a, &b, stamp_ds, &mut self.stamp_count);
            let mut before = Sample { alpha: 0.0, ..last_stamp };
            let mids = stamps
                .iter()
                .map(|stamp| {
                    let a = std::mem::replace(&mut before, *stamp);
                    HalfWay::new(&a, geometry.between(&a, stamp, 0.5), stamp)
                })
                .collect();
            self.last_stamp = Some(*stamps.last().unwrap_or(&last_stamp));
            plan.push(Planned {
                input: Some(step_input(brush, &a_pose, &b_pose, h_s, Span::Path(a, b), settings)),
                stamps,
                mids,
                probes: interval_probes(brush, path, &a, &b, probe_ds, &mut self.probe_s),
            });
            self.previous = Some((b, b_pose));
            self.s_mm = b.s_mm;
        }
        if self.schedule.peek_done() {
            self.done = true;
        }
    }
}

/// One entry of a stroke's plan: a physics step (none for the first stamp) and the stamps
/// and tip probes that follow it.
struct Planned {
    input: Option<StepInput>,
    stamps: Vec<Sample>,
    /// Per stamp, the sample half way from the previous stamp (shared by all bristles: the
    /// first test of [`BristleState::refine`], and the test for a touch between two stamps
    /// neither of which touches).
    mids: Vec<HalfWay>,
    probes: Vec<Sample>,
}

/// Settings with every knob in a range the driver can work with (no NaN, no zero spacing).
fn sanitized(s: &DriverSettings) -> DriverSettings {
    let pick = |v: f64, default: f64, lo: f64, hi: f64| {
        if v.is_finite() {
            v.clamp(lo, hi)
        } else {
            default
        }
    };
    let d = DriverSettings::default();
    DriverSettings {
        physics_step_mm: pick(s.physics_step_mm, d.physics_step_mm, 1e-3, 100.0),
        physics_tolerance_mm: pick(s.physics_tolerance_mm, d.physics_tolerance_mm, 1e-6, 1e3),
        stamp_spacing: pick(s.stamp_spacing, d.stamp_spacing, 1e-3, 100.0),
        vertices_per_bristle: s.vertices_per_bristle.clamp(3, 64),
        tip_probe_spacing_mm: pick(s.tip_probe_spacing_mm, 0.0, 0.0, 1e6),
        record_motion: s.record_motion,
        max_physics_interval_s: pick(s.max_physics_interval_s, d.max_physics_interval_s, 1e-4, 1.0),
        min_step_s: pick(s.min_step_s, d.min_step_s, 1e-6, 1.0),
        max_step_s: pick(s.max_step_s, d.max_step_s, 1e-6, 1.0).max(pick(
            s.min_step_s,
            d.min_step_s,
            1e-6,
            1.0,
        )),
        friction: pick(s.friction, d.friction, 0.0, 10.0),
        damping_per_s: pick(s.damping_per_s, d.damping_per_s, 0.0, 1e4),
        gravity_m_s2: pick(s.gravity_m_s2, d.gravity_m_s2, 0.0, 1e3),
        parallel_min_bristles: s.parallel_min_bristles.max(1),
        statics: s.statics.map(|q| {
            let d = Statics::default();
            Statics {
                friction_smoothing: pick(q.friction_smoothing, d.friction_smoothing, 1e-6, 1.0),
                second_order: q.second_order,
                predict: q.predict,
                barrier_gap: pick(q.barrier_gap, d.barrier_gap, 1e-9, 0.1),
                tolerance_m: pick(q.tolerance_m, d.tolerance_m, 1e-15, 1e-3),
                max_newton_iterations: q.max_newton_iterations.clamp(1, 1000),
                max_lag_iterations: q.max_lag_iterations.clamp(1, 100),
                lag_tolerance: pick(q.lag_tolerance, d.lag_tolerance, 1e-15, 1.0),
            }
        }),
    }
}

/// Path poses of the physics instants, one at a time: the start, then whichever of
/// `physics_step_mm` of arc length or `max_physics_interval_s` of time comes first, up to the
/// end.
struct Schedule<'a> {
    brush: &'a Brush,
    path: &'a BrushPath,
    settings: &'a DriverSettings,
    /// The last instant given, and the one after it once worked out (`None` inside: the end).
    current: Option<PathPose>,
    upcoming: Option<Option<PathPose>>,
    count: usize,
}

impl<'a> Schedule<'a> {
    /// Far more instants than any sane recording needs; guards against absurd input.
    const CAP: usize = 4_000_000;

    fn new(brush: &'a Brush, path: &'a BrushPath, settings: &'a DriverSettings) -> Schedule<'a> {
        Schedule { brush, path, settings, current: None, upcoming: None, count: 0 }
    }

    /// The instant after `current`, or `None` at the end.
    fn after(&self, current: &PathPose) -> Option<PathPose> {
        let path = self.path;
        let (_, t_end) = path.time_range_s();
        let length = path.length_mm();
        let step = self.settings.physics_step_mm;
        if self.count >= Self::CAP || (current.t_s >= t_end && current.s_mm >= length - 1e-9) {
            return None;
        }
        let by_time =
            path.pose_at_time((current.t_s + self.settings.max_physics_interval_s).min(t_end));
        let next = if by_time.s_mm > current.s_mm + step {
            path.pose_at_length(current.s_mm + step)
        } else {
            by_time
        };
        let next = if next.s_mm <= current.s_mm && next.t_s <= current.t_s {
            // No progress in time (equal timestamps): move on by distance.
            path.pose_at_length((current.s_mm + step).min(length))
        } else {
            next
        };
        if next.s_mm <= current.s_mm && next.t_s <= current.t_s {
            return None;
        }
        let max_path_turn_rad = MAX_PATH_TURN_RAD * step / TOLERANCE_STEP_MM;
        Some(limit_pose_change(self.brush, path, current, next, step, max_path_turn_rad))
    }

    /// Whether no instant follows the last one given.
    fn peek_done(&mut self) -> bool {
        let Some(current) = self.current else {
            return false;
        };
        if self.upcoming.is_none() {
            self.upcoming = Some(self.after(&current));
        }
        matches!(self.upcoming, Some(None))
    }
}

impl Iterator for Schedule<'_> {
    type Item = PathPose;

    fn next(&mut self) -> Option<PathPose> {
        let next = match (self.current, self.upcoming.take()) {
            (None, _) => Some(self.path.pose_at_time(self.path.time_range_s().0)),
            (Some(_), Some(known)) => known,
            (Some(current), None) => self.after(&current),
        }?;
        self.current = Some(next);
        self.count += 1;
        Some(next)
    }
}

/// Brings `next` back toward `current` (halving the time or arc length between them) until
/// the ferrule moves at most `step_mm` (height changes from pressure included) and turns by
/// at most `step_mm` at the reach of the brush, so a quick twist, tilt or press is split into
/// small steps too; and until the path's tangent turns at most `max_path_turn_rad`, so a
/// tight turn of the pen is too.
fn limit_pose_change(
    brush: &Brush,
    path: &BrushPath,
    current: &PathPose,
    mut next: PathPose,
    step_mm: f64,
    max_path_turn_rad: f64,
) -> PathPose {
    let from = brush.ferrule_pose(current);
    let lever_mm = brush.reach_radius_mm().max(1e-3);
    let shortest_turn_mm = step_mm / f64::from(1u32 << MAX_REFINEMENT);
    for _ in 0..40 {
        let to = brush.ferrule_pose(&next);
        let moved = (to.position_mm - from.position_mm).length();
        let turned = from.orientation.angle_between(to.orientation) * lever_mm;
        // A cusp (the pen reversing exactly) turns the tangent at a point: crossed in the
        // shortest part a step is split into, not chased down to nothing.
        let turn_ok = next.s_mm - current.s_mm <= shortest_turn_mm
            || tangent_angle_rad(current.tangent, next.tangent) <= max_path_turn_rad * 1.000_001;
        if moved.max(turned) <= step_mm * 1.000_001 && turn_ok {
            break;
        }
        let candidate = if next.t_s - current.t_s > 1e-7 {
            path.pose_at_time(0.5 * (current.t_s + next.t_s))
        } else if next.s_mm - current.s_mm > 1e-7 {
            path.pose_at_length(0.5 * (current.s_mm + next.s_mm))
        } else {
            break;
        };
        if candidate.t_s <= current.t_s && candidate.s_mm <= current.s_mm {
            break;
        }
        next = candidate;
    }
    next
}

/// The angle between two unit tangents of the path, radians (0 to pi).
fn tangent_angle_rad(a: [f64; 2], b: [f64; 2]) -> f64 {
    let cross = a[0] * b[1] - a[1] * b[0];
    let dot = a[0] * b[0] + a[1] * b[1];
    cross.abs().atan2(dot)
}

/// Stamps of the interval from `a` to `b`: by arc length, at least one (at `b`).
fn interval_stamps(
    brush: &Brush,
    path: &BrushPath,
    a: &PathPose,
    b: &PathPose,
    stamp_ds: f64,
    count: &mut u32,
) -> Vec<Sample> {
    let ds = b.s_mm - a.s_mm;
    let n = if ds > 0.0 { (ds / stamp_ds - STAMP_SLACK).ceil().max(1.0) as usize } else { 1 };
    (1..=n)
        .map(|j| {
            let alpha = j as f64 / n as f64;
            let pose = if j == n {
                *b
            } else {
                let mut p = path.pose_at_length(a.s_mm + alpha * ds);
                p.t_s = p.t_s.clamp(a.t_s, b.t_s);
                p
            };
            let index = *count;
            *count += 1;
            Sample { alpha, pose: brush.ferrule_pose(&pose), t_s: pose.t_s, s_mm: pose.s_mm, index }
        })
        .collect()
}

/// Tip probes at multiples of `probe_ds` inside (a, b].
fn interval_probes(
    brush: &Brush,
    path: &BrushPath,
    a: &PathPose,
    b: &PathPose,
    probe_ds: f64,
    probe_s: &mut Vec<f64>,
) -> Vec<Sample> {
    if probe_ds <= 0.0 || b.s_mm <= a.s_mm {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut j = (a.s_mm / probe_ds).floor() as u64 + 1;
    while (j as f64) * probe_ds <= b.s_mm {
        let s = j as f64 * probe_ds;
        let pose = path.pose_at_length(s);
        let alpha = ((s - a.s_mm) / (b.s_mm - a.s_mm)).clamp(0.0, 1.0);
        out.push(Sample {
            alpha,
            pose: brush.ferrule_pose(&pose),
            t_s: pose.t_s,
            s_mm: pose.s_mm,
            index: 0,
        });
        probe_s.push(s);
        j += 1;
    }
    out
}

/// Ferrule poses (with h) bringing the brush down onto the first pose, one physics step
/// apart: along `landing` (the stroke's first direction, document space) at 45 degrees as a
/// hand lands a moving brush, so the bristles touch down already dragged the way the stroke
/// goes; straight down for a dab (`None`), where they splay all round.
fn pre_roll(
    brush: &Brush,
    first: &FerrulePose,
    landing: Option<DVec3>,
    settings: &DriverSettings,
) -> Vec<(FerrulePose, f64)> {
    // How far the first pose is pressed below just touching, along the axis.
    let lowest = brush
        .bristles
        .iter()
        .map(|b| first.to_document(DVec3::from_array(b.rest_tip_mm())).z - b.diameter_mm / 2.0)
        .fold(f64::INFINITY, f64::min);
    let depth = -lowest;
    if depth.is_nan() || depth <= 0.0 {
        return Vec::new();
    }
    let up = first.orientation * DVec3::NEG_Z;
    let axis_up = if up.z > 1e-3 { up / up.z } else { DVec3::Z };
    // Per unit of height: the way back up the approach.
    let back = axis_up - landing.unwrap_or(DVec3::ZERO);
    let step_mm = settings.physics_step_mm;
    let n = (depth * back.length() / step_mm).ceil() as usize;
    // Brought down at 50 mm/s, then three steps to settle at the first pose.
    let h = (step_mm / 50.0).clamp(settings.min_step_s, settings.max_step_s);
    let mut out: Vec<(FerrulePose, f64)> = (0..n)
        .map(|i| {
            let lift = depth * (1.0 - i as f64 / n as f64);
            (FerrulePose { position_mm: first.position_mm + back * lift, ..*first }, h)
        })
        .collect();
    out.extend((0..3).map(|_| (*first, h)));
    out
}

fn step_input(
    brush: &Brush,
    from: &FerrulePose,
    to: &FerrulePose,
    h_s: f64,
    span: Span,
    s: &DriverSettings,
) -> StepInput {
    let gravity_brush = to.direction_to_brush(DVec3::new(0.0, 0.0, -s.gravity_m_s2));
    // The canvas is fixed in document space and the brush moves. The rod's plane is where the
    // canvas is at the end of the step (the solver puts every vertex that ends below it back
    // onto it); its velocity, for friction, is that of the canvas point under the ferrule in
    // the brush frame, along the plane (normal motion is already in the plane's position).
    // The canvas is fixed in document space and the brush moves. The rod's plane is where the
    // canvas is at the end of the step; its motion in the brush frame over the step carries
    // each contact's canvas point (`to` after `from`); its velocity, for the dynamics'
    // friction, is that of the canvas point under the ferrule, along the plane.
    let rotation = glam::DMat3::from_quat(to.orientation.inverse() * from.orientation);
    let canvas_motion = CanvasMotion {
        rotation,
        translation_m: to.direction_to_brush(from.position_mm - to.position_mm) * MM,
    };
    let foot = DVec3::new(to.position_mm.x, to.position_mm.y, 0.0);
    let foot_end = to.point_to_brush(foot);
    let normal = to.direction_to_brush(DVec3::Z);
    let slide = (foot_end - from.point_to_brush(foot)) * MM;
    let slide = slide - normal * normal.dot(slide);
    let canvas = CanvasPlane {
        point_m: foot_end * MM,
        normal,
        friction: s.friction,
        velocity_m_s: slide / h_s,
    };
    let base = Environment {
        gravity_m_s2: gravity_brush,
        damping_per_s: s.damping_per_s,
        ..Environment::default()
    };
    let lever_mm = brush.reach_radius_mm().max(1e-3);
    let length_mm = (to.position_mm - from.position_mm)
        .length()
        .max(from.orientation.angle_between(to.orientation) * lever_mm);
    StepInput {
        h_s,
        span,
        length_mm,
        statics: s.statics,
        canvas_motion,
        from: *from,
        to: *to,
        env_with_canvas: Environment { canvas: Some(canvas), ..base },
        env_in_air: base,
        gravity_brush,
    }
}

impl StepInput {
    /// The part of this step from fraction `a` to `b` of the way (along the path where it
    /// follows the path, by arc length where the pen moves and by time where it stands).
    fn part(&self, a: f64, b: f64, geometry: &StrokeGeometry, settings: &DriverSettings) -> Self {
        let at = |u: f64| -> (FerrulePose, Option<PathPose>) {
            if u <= 0.0 {
                return (self.from, None);
            }
            if u >= 1.0 {
                return (self.to, None);
            }
            match self.span {
                Span::Path(p, q) => {
                    let pose = if q.s_mm > p.s_mm {
                        let mut pose = geometry.path.pose_at_length(p.s_mm + u * (q.s_mm - p.s_mm));
                        pose.t_s = pose.t_s.clamp(p.t_s.min(q.t_s), q.t_s.max(p.t_s));
                        pose
                    } else {
                        geometry.path.pose_at_time(p.t_s + u * (q.t_s - p.t_s))
                    };
                    (geometry.brush.ferrule_pose(&pose), Some(pose))
                }
                Span::Straight => {
                    let position_mm = self.from.position_mm.lerp(self.to.position_mm, u);
                    let orientation = self.from.orientation.slerp(self.to.orientation, u);
                    (FerrulePose { position_mm, orientation }, None)
                }
            }
        };
        let ((from, path_a), (to, path_b)) = (at(a), at(b));
        let span = match self.span {
            Span::Path(p, q) => Span::Path(path_a.unwrap_or(p), path_b.unwrap_or(q)),
            Span::Straight => Span::Straight,
        };
        let h_s = self.h_s * (b - a);
        step_input(geometry.brush, &from, &to, h_s, span, settings)
    }
}

impl BristleState {
    fn new(brush: &Brush, spec: &BristleSpec, settings: &DriverSettings) -> BristleState {
        let material = Material {
            youngs_modulus_pa: brush.youngs_modulus_pa,
            density_kg_m3: brush.density_kg_m3,
            radius_m: spec.diameter_mm / 2.0 * MM,
        };
        let root = DVec3::from_array(spec.root_mm) * MM;
        let direction = DVec3::from_array(spec.direction);
        let rod = Rod::straight(
            root,
            direction,
            spec.rest_length_mm * MM,
            settings.vertices_per_bristle - 2,
            material,
        )
        .unwrap_or_else(|_| unreachable!("brush validation keeps rod parameters valid"));
        let current_mm: Vec<DVec3> = rod.positions().iter().map(|p| *p / MM).collect();
        BristleState {
            spec: spec.clone(),
            rod,
            radius_mm: spec.diameter_mm / 2.0,
            motion_error_mm: motion_error_mm(settings),
            previous_mm: current_mm.clone(),
            knot_alpha: vec![1.0],
            knot_mm: current_mm.clone(),
            last_change_mm: vec![DVec3::ZERO; current_mm.len()],
            last_length_mm: 0.0,
            snapshot: RodSnapshot::default(),
            part_start_mm: current_mm.clone(),
            current_mm,
            gravity_brush: DVec3::new(0.0, 0.0, 0.0),
            at_rest: false,
            runs: Vec::new(),
            in_run: false,
            last_pose: None,
            probe_tips: Vec::new(),
            probe_contacts: Vec::new(),
            last_stamp_mm: None,
            last_stamp: None,
            last_clearance_mm: None,
            extent_mm: root.length() / MM + spec.rest_length_mm + spec.diameter_mm,
            own_motion_mm: Vec::new(),
            shape_mm: Vec::new(),
            skipped_runs: Vec::new(),
            counters: Counters::default(),
        }
    }

    /// Whether the bristle could touch the canvas (within its radius) at ferrule pose `f`.
    fn can_reach(&self, f: &FerrulePose) -> bool {
        self.reaches_from(self.root_height_mm(f))
    }

    /// Height of the bristle's root over the canvas at ferrule pose `f`, mm.
    fn root_height_mm(&self, f: &FerrulePose) -> f64 {
        f.to_document(DVec3::from_array(self.spec.root_mm)).z
    }

    /// [`BristleState::can_reach`] from the root's height.
    fn reaches_from(&self, root_z: f64) -> bool {
        root_z - self.spec.rest_length_mm <= 2.0 * self.radius_mm
    }

    fn can_reach_during(&self, input: &StepInput) -> bool {
        self.can_reach(&input.from) || self.can_reach(&input.to)
    }

    /// Asleep in the physics, or found at rest by the driver (see `REST_MM`).
    fn resting(&self) -> bool {
        self.at_rest || self.rod.asleep()
    }

    fn gravity_turned(&self, g: DVec3) -> bool {
        (g - self.gravity_brush).length() > 1e-9 * g.length().max(1.0)
    }

    fn note_skip(&mut self, index: usize) {
        self.counters.sleeping_skipped += 1;
        match self.skipped_runs.last_mut() {
            Some(run) if run.1 + 1 == index => run.1 = index,
            _ => self.skipped_runs.push((index, index)),
        }
    }

    /// A new physics interval begins where the last ended.
    fn start_interval(&mut self) {
        self.previous_mm.clone_from(&self.current_mm);
        self.knot_alpha.clear();
        self.knot_alpha.push(1.0);
        self.knot_mm.clone_from(&self.current_mm);
    }

    /// Steps the rod unless it rests (plan entry `index`, for the resting-brush count).
    /// Quasi-static steps are error-controlled: each step's change of shape is compared with
    /// the change the last step's would predict (scaled by the step lengths: a smooth motion
    /// continues), and where they differ by more than `physics_tolerance_mm` (a touch-down,
    /// a lift-off, a contact starting or stopping to slide, a snap between equilibria), the
    /// step is redone in two halves, each checked again, down to 1/2^[`MAX_REFINEMENT`] of it.
    /// The error of a first-order step is about its second difference, so this keeps every
    /// step's error near the tolerance without a uniformly fine step.
    fn step(
        &mut self,
        input: &StepInput,
        index: usize,
        geometry: &StrokeGeometry,
        settings: &DriverSettings,
    ) {
        let reach = self.can_reach_during(input);
        if self.resting() {
            if reach || self.gravity_turned(input.gravity_brush) {
                self.rod.wake();
                self.at_rest = false;
            } else {
                self.note_skip(index);
                self.last_change_mm.fill(DVec3::ZERO);
                self.last_length_mm = 0.0;
                return;
            }
        }
        let Some(statics) = input.statics else {
            let env = if reach { input.env_with_canvas } else { input.env_in_air };
            if self.rod.step(&env, input.h_s).skipped_asleep {
                self.note_skip(index);
                return;
            }
            self.counters.bristle_steps += 1;
            self.finish_step(input, reach);
            return;
        };
        self.knot_alpha.clear();
        self.knot_mm.clear();
        let context = PartContext { statics: &statics, geometry, settings };
        let outcome = self.settle_part(input, 0.0, 1.0, 0, &context);
        if !outcome.stepped && outcome.skipped {
            self.note_skip(index);
        }
        self.finish_step(input, reach);
    }

    /// The part `a..b` of a quasi-static step (`input` is that part when `depth` is 0),
    /// split where its error estimate asks (see [`BristleState::step`]).
    fn settle_part(
        &mut self,
        input: &StepInput,
        a: f64,
        b: f64,
        depth: u32,
        context: &PartContext,
    ) -> PartOutcome {
        let part =
            if depth == 0 { *input } else { input.part(a, b, context.geometry, context.settings) };
        // A part much longer than the one before (after a finely split stretch, or where the
        // pen speeds up out of time-limited steps) is split before it is tried: the friction
        // anchors stay second order only up to a step ratio of 2 (`Statics::second_order`),
        // and a first-order step where the motion is fastest leaves an error that does not
        // shrink in step with the physics step.
        if depth < MAX_REFINEMENT
            && self.last_length_mm > 0.0
            && part.length_mm > MAX_PART_GROWTH * self.last_length_mm
        {
            return self.split_part(input, a, b, depth, context);
        }
        let reach = self.can_reach_during(&part);
        let env = if reach { part.env_with_canvas } else { part.env_in_air };
        self.rod.save(&mut self.snapshot);
        let report = self.rod.settle(&env, &part.canvas_motion, context.statics);
        self.counters.newton_iterations += u64::from(report.newton_iterations);
        if report.skipped_asleep {
            // Nothing moved: no change to predict the next part from, nor to grade it by.
            self.last_length_mm = 0.0;
            self.push_knot(b);
            return PartOutcome { stepped: false, skipped: true };
        }
        self.counters.bristle_steps += 1;
        self.load_part_start(depth, a);
        // The change against the prediction, on the free vertices (brush frame).
        let scale =
            if self.last_length_mm > 0.0 { part.length_mm / self.last_length_mm } else { 0.0 };
        let error = self.largest_change_mm(scale);
        // A step that moves nothing has nothing to split.
        if part.length_mm > 0.0 && error > error_allowed_mm(context.settings) {
            if depth < MAX_REFINEMENT {
                self.rod.restore(&self.snapshot);
                return self.split_part(input, a, b, depth, context);
            }
            // Split as finely as allowed and still far from the prediction: a kink in the
            // motion (a contact starting or stopping to slide, its error now a 64th of the
            // step's), kept; or, where the bristle moved far more than the brush, a snap
            // between equilibria, settled again through the snap.
            let moved = self.largest_change_mm(0.0);
            if moved > (SNAP_FACTOR * part.length_mm).max(SNAP_RADII * self.radius_mm) {
                self.rod.restore(&self.snapshot);
                self.counters.snaps += 1;
                let report =
                    self.rod.settle_through_snap(&env, &part.canvas_motion, context.statics);
                self.counters.newton_iterations += u64::from(report.newton_iterations);
            }
        }
        for ((change, new), old) in
            self.last_change_mm.iter_mut().zip(self.rod.positions()).zip(&self.part_start_mm)
        {
            *change = *new / MM - *old;
        }
        self.last_length_mm = part.length_mm;
        self.push_knot(b);
        PartOutcome { stepped: true, skipped: false }
    }

    /// The part `a..b` settled as its two halves.
    fn split_part(
        &mut self,
        input: &StepInput,
        a: f64,
        b: f64,
        depth: u32,
        context: &PartContext,
    ) -> PartOutcome {
        self.counters.refined_steps += 1;
        let mid = 0.5 * (a + b);
        let first = self.settle_part(input, a, mid, depth + 1, context);
        let second = self.settle_part(input, mid, b, depth + 1, context);
        PartOutcome {
            stepped: first.stepped || second.stepped,
            skipped: first.skipped || second.skipped,
        }
    }

    /// The shape (brush frame, mm) at fraction `a` of the current interval into
    /// `part_start_mm`: the interval's start at depth 0, else the knot at `a`.
    fn load_part_start(&mut self, depth: u32, a: f64) {
        let n = self.previous_mm.len();
        let knot = if depth == 0 { None } else { self.knot_alpha.iter().rposition(|&k| k <= a) };
        match knot {
            Some(k) => self.part_start_mm.clone_from_slice(&self.knot_mm[k * n..(k + 1) * n]),
            None => self.part_start_mm.clone_from_slice(&self.current_mm),
        }
    }

    /// The largest distance, over the free vertices, between the rod's shape and the part's
    /// start moved on by `scale` times the last step's change, mm.
    fn largest_change_mm(&self, scale: f64) -> f64 {
        self.rod
            .positions()
            .iter()
            .zip(&self.part_start_mm)
            .zip(&self.last_change_mm)
            .skip(2)
            .map(|((new, old), last)| (*new / MM - *old - *last * scale).length())
            .fold(0.0, f64::max)
    }

    /// Records the rod's shape as the knot at fraction `b` of the interval.
    fn push_knot(&mut self, b: f64) {
        self.knot_alpha.push(b);
        self.knot_mm.extend(self.rod.positions().iter().map(|p| *p / MM));
    }

    /// After a step: the interval's end shape, and the driver's rest test.
    fn finish_step(&mut self, input: &StepInput, reach: bool) {
        self.gravity_brush = input.gravity_brush;
        let mut moved: f64 = 0.0;
        for (old, new) in self.current_mm.iter_mut().zip(self.rod.positions()) {
            let new = *new / MM;
            moved = moved.max((new - *old).length());
            *old = new;
        }
        if input.statics.is_none() || self.knot_alpha.is_empty() {
            self.knot_alpha.clear();
            self.knot_alpha.push(1.0);
            self.knot_mm.clone_from(&self.current_mm);
        }
        self.at_rest = !reach && moved < REST_MM;
    }

    /// The shape (brush frame, mm) at fraction `alpha` of the current interval.
    fn shape_at_alpha(&self, alpha: f64, out: &mut Vec<DVec3>) {
        let n = self.previous_mm.len();
        let k = self
            .knot_alpha
            .iter()
            .position(|&knot| knot >= alpha)
            .unwrap_or(self.knot_alpha.len() - 1);
        let (a0, start) = if k == 0 {
            (0.0, &self.previous_mm[..])
        } else {
            (self.knot_alpha[k - 1], &self.knot_mm[(k - 1) * n..k * n])
        };
        let (a1, end) = (self.knot_alpha[k], &self.knot_mm[k * n..(k + 1) * n]);
        let u = if a1 > a0 { ((alpha - a0) / (a1 - a0)).clamp(0.0, 1.0) } else { 1.0 };
        out.clear();
        out.extend(start.iter().zip(end).map(|(p, q)| p.lerp(*q, u)));
    }

    fn note_motion(&mut self, alpha: f64) {
        let mut now = Vec::new();
        self.shape_at_alpha(alpha, &mut now);
        let moved = match &self.last_stamp_mm {
            Some(last) => {
                last.iter().zip(&now).map(|(a, b)| (*a - *b).length()).fold(0.0, f64::max)
            }
            None => 0.0,
        };
        self.own_motion_mm.push(moved);
        self.last_stamp_mm = Some(now);
    }

    /// Shape in document space at `sample` (its weight `alpha` in the current interval).
    fn shape_at(&self, sample: &Sample, out: &mut Vec<DVec3>) {
        self.shape_at_alpha(sample.alpha, out);
        for p in out.iter_mut() {
            *p = sample.pose.to_document(*p);
        }
    }

    /// The contact ellipse at `sample`, if the bristle touches there (`shape` is scratch).
    fn contact_at(&self, sample: &Sample, shape: &mut Vec<DVec3>) -> Option<Ellipse> {
        if !self.can_reach(&sample.pose) {
            return None;
        }
        self.shape_at(sample, shape);
        // Roots excluded: they sit inside the ferrule.
        contact_ellipse(&shape[1..], self.radius_mm)
    }

    /// Where contact starts or ends between stamps `a` and `b` (one touching, the other not;
    /// `a_touches` says which): the touching side's last sample found by bisection in time,
    /// with its ellipse. `None` when the crossing lies within the last bisection step of the
    /// touching stamp itself (no extra pose needed).
    fn crossing(
        &self,
        a: &Sample,
        b: &Sample,
        a_touches: bool,
        geometry: &StrokeGeometry,
        shape: &mut Vec<DVec3>,
    ) -> Option<(Sample, Ellipse)> {
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut found = None;
        for _ in 0..CROSSING_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            let sample = geometry.between(a, b, mid);
            let contact = self.contact_at(&sample, shape);
            if contact.is_some() == a_touches {
                lo = mid;
            } else {
                hi = mid;
            }
            // A touching sample always becomes the bracket's touching end.
            if let Some(e) = contact {
                found = Some((sample, e));
            }
        }
        found
    }

    /// Appends a contact pose at `sample` to the current run (a new run if the bristle was
    /// not touching), labelled with stamp `label`.
    fn push_pose(&mut self, sample: &Sample, e: &Ellipse, label: u32) {
        if !self.in_run {
            self.runs.push(Vec::new());
            self.in_run = true;
        }
        let run = self.runs.last_mut().unwrap_or_else(|| unreachable!("run just pushed"));
        let angle_rad = match run.last() {
            Some(prev) => unwrap_half_turn(e.angle_rad, prev.angle_rad),
            None => e.angle_rad,
        };
        run.push(ContactPose {
            t_s: sample.t_s,
            stamp: label,
            center_mm: e.center_mm,
            radii_mm: e.radii_mm,
            angle_rad,
        });
        self.last_pose = Some((*sample, Ellipse { angle_rad, ..*e }));
        self.counters.contacts += 1;
    }

    /// Hands on the runs finished so far and the open run up to its last pose, which stays
    /// as the first pose of the rest of the run (so the run's hulls are all kept, the one
    /// across the cut in the rest). An open run of one pose stays as it is.
    fn take_window(&mut self) -> BristleContacts {
        let mut runs = std::mem::take(&mut self.runs);
        if self.in_run {
            match runs.last() {
                Some(open) if open.len() >= 2 => {
                    self.runs.push(open[open.len() - 1..].to_vec());
                }
                Some(_) => self.runs.extend(runs.pop()),
                None => {}
            }
        }
        BristleContacts { id: self.spec.id, diameter_mm: self.spec.diameter_mm, runs }
    }

    /// Contact poses the bristle holds.
    fn held_poses(&self) -> usize {
        self.runs.iter().map(Vec::len).sum()
    }

    fn end_run(&mut self) {
        self.in_run = false;
        self.last_pose = None;
    }

    /// Poses between the run's last pose (at `a`) and the next one (`eb` at `b`) wherever the
    /// contact half way between them strays from the straight motion their hull stands for by
    /// more than [`motion_error_mm`] (a bristle's own fast or curved motion within a stamp,
    /// or the path's curve and turn), bisecting up to [`REFINE_DEPTH`] times. `mid` is the half-way sample
    /// if already known. Poses are labelled `label`.
    #[allow(clippy::too_many_arguments)]
    fn refine(
        &mut self,
        a: &Sample,
        ea: &Ellipse,
        b: &Sample,
        eb: &Ellipse,
        mid: Option<&Sample>,
        label: u32,
        depth: usize,
        geometry: &StrokeGeometry,
        shape: &mut Vec<DVec3>,
    ) {
        if depth == 0 {
            return;
        }
        let m = mid.copied().unwrap_or_else(|| geometry.between(a, b, 0.5));
        // A contact lost half way (a lift and touch within one stamp) is bridged by the hull.
        let Some(em) = self.contact_at(&m, shape) else {
            return;
        };
        if midpoint_deviation_mm(ea, &em, eb) <= self.motion_error_mm {
            return;
        }
        self.refine(a, ea, &m, &em, None, label, depth - 1, geometry, shape);
        self.push_pose(&m, &em, label);
        let (m, em) = self.last_pose.unwrap_or((m, em));
        self.refine(&m, &em, b, eb, None, label, depth - 1, geometry, shape);
    }

    /// Contact poses at this plan entry's stamps, and tip probes. A run starts and ends at
    /// the instant the bristle touches down or lifts off (found between the stamps around it),
    /// not up to a whole stamp late or early, and gets extra poses where its motion between
    /// stamps is not straight (see [`BristleState::refine`]). A bristle touching at neither of
    /// two consecutive stamps is tested half way between them (unless its heights at the
    /// stamps rule a touch out there, see [`BristleState::may_touch_half_way`]); touching
    /// there, it gets a short run of its own. A pose between stamps k-1 and k is labelled k,
    /// except a touch-down, labelled k-1 (the stamp it follows).
    fn record(&mut self, planned: &Planned, motion: bool, geometry: &StrokeGeometry) {
        let mut shape = std::mem::take(&mut self.shape_mm);
        // The previous stamp and pose, at the start of this entry's interval.
        let mut before = self.last_stamp.map(|s| Sample { alpha: 0.0, ..s });
        if let Some((s, e)) = self.last_pose {
            self.last_pose = Some((Sample { alpha: 0.0, ..s }, e));
        }
        for (stamp, half_way) in planned.stamps.iter().zip(&planned.mids) {
            if motion {
                self.note_motion(stamp.alpha);
            }
            let root_z = self.root_height_mm(&stamp.pose);
            let (contact, clearance_mm) = if self.reaches_from(root_z) {
                let contact = self.contact_at(stamp, &mut shape);
                (contact, contact.is_none().then(|| self.clearance_mm(&shape)))
            } else {
                self.counters.contact_tests_skipped += 1;
                (None, Some(self.clearance_out_of_reach_mm(root_z)))
            };
            if let (Some(a), Some(ca), Some(cb)) = (before, self.last_clearance_mm, clearance_mm) {
                // Neither stamp touches: a touch between them would be missed.
                self.touch_between(&a, half_way, stamp, [ca, cb], geometry, &mut shape);
            }
            self.visit(before, stamp, contact, Some(&half_way.sample), geometry, &mut shape);
            self.last_clearance_mm = clearance_mm;
            before = Some(*stamp);
        }
        self.last_stamp = before;
        for probe in &planned.probes {
            self.shape_at(probe, &mut shape);
            let tip = shape.last().copied().unwrap_or_default();
            self.probe_tips.push(tip.to_array());
            let contact = self.contact_at(probe, &mut shape).map(|e| e.center_mm);
            self.probe_contacts.push(contact);
        }
        self.shape_mm = shape;
    }

    /// Moves the bristle's run on from sample `before` to `sample`, where its contact is
    /// `contact`: a touch-down or lift-off pose between them where contact starts or ends,
    /// extra poses where the run's motion is not straight (`mid`: the half-way sample, if
    /// known), and the pose at `sample`, or the end of the run.
    fn visit(
        &mut self,
        before: Option<Sample>,
        sample: &Sample,
        contact: Option<Ellipse>,
        mut mid: Option<&Sample>,
        geometry: &StrokeGeometry,
        shape: &mut Vec<DVec3>,
    ) {
        // Nor more than the motion's error bound, so that finer stamps keep the crossings.
        let tol = (CROSSING_FRACTION * self.radius_mm).min(self.motion_error_mm);
        match (&contact, before) {
            (Some(ek), Some(a)) if !self.in_run => {
                // A touch-down pose inside the stamp's own (to within CROSSING_FRACTION)
                // adds no area, only a growth-in-place step for the envelope.
                let crossing = self.crossing(&a, sample, false, geometry, shape);
                if let Some((s, e)) = crossing.filter(|(_, e)| protrusion_mm(e, ek) > tol) {
                    self.push_pose(&s, &e, a.index);
                    mid = None;
                }
            }
            (None, Some(a)) if self.in_run => {
                let crossing = self.crossing(&a, sample, true, geometry, shape);
                let last = self.last_pose;
                let outside = |e: &Ellipse| last.is_none_or(|(_, pe)| protrusion_mm(e, &pe) > tol);
                if let Some((s, e)) = crossing.filter(|(_, e)| outside(e)) {
                    if let Some((pa, pe)) = self.last_pose {
                        let depth = REFINE_DEPTH;
                        self.refine(&pa, &pe, &s, &e, None, sample.index, depth, geometry, shape);
                    }
                    self.push_pose(&s, &e, sample.index);
                }
            }
            _ => {}
        }
        match contact {
            Some(e) => {
                if let Some((pa, pe)) = self.last_pose {
                    // Where the physics step was split, the shape is linear only between its
                    // knots: a pose at each knot the poses step over, so each hull stands for
                    // motion that is linear again.
                    let (mut pa, mut pe) = (pa, pe);
                    let mut mid = mid;
                    for k in 0..self.knot_alpha.len().saturating_sub(1) {
                        let knot = self.knot_alpha[k];
                        if knot <= pa.alpha || knot >= sample.alpha {
                            continue;
                        }
                        let u = (knot - pa.alpha) / (sample.alpha - pa.alpha);
                        let m = geometry.between(&pa, sample, u);
                        if let Some(em) = self.contact_at(&m, shape) {
                            let depth = REFINE_DEPTH;
                            self.refine(
                                &pa,
                                &pe,
                                &m,
                                &em,
                                None,
                                sample.index,
                                depth,
                                geometry,
                                shape,
                            );
                            self.push_pose(&m, &em, sample.index);
                            (pa, pe) = self.last_pose.unwrap_or((m, em));
                            mid = None;
                        }
                    }
                    let depth = REFINE_DEPTH;
                    self.refine(&pa, &pe, sample, &e, mid, sample.index, depth, geometry, shape);
                }
                self.push_pose(sample, &e, sample.index);
            }
            None => self.end_run(),
        }
    }

    /// A touch between stamps `a` and `b`, neither of which touches (`clearance_mm`: lower
    /// bounds of the bristle's height over the contact band at each): tested at the half-way
    /// sample; touching there, the bristle gets a run of its own, from the touch-down between
    /// `a` and the half-way sample to the lift-off before `b`.
    fn touch_between(
        &mut self,
        a: &Sample,
        half_way: &HalfWay,
        b: &Sample,
        clearance_mm: [f64; 2],
        geometry: &StrokeGeometry,
        shape: &mut Vec<DVec3>,
    ) {
        let m = &half_way.sample;
        if !self.may_touch_half_way(half_way, clearance_mm) || !self.can_reach(&m.pose) {
            self.counters.half_way_tests_skipped += 1;
            return;
        }
        self.counters.half_way_tests += 1;
        let Some(em) = self.contact_at(m, shape) else {
            return;
        };
        self.visit(Some(*a), m, Some(em), None, geometry, shape);
        self.visit(Some(*m), b, None, None, geometry, shape);
    }

    /// Whether the bristle can touch at the half-way sample of `half_way`, from lower bounds
    /// of its clearance at the stamps around it. Half way, the brush-frame shape is the mean of
    /// those at the stamps (it is interpolated linearly in a physics interval), so a vertex `p`
    /// there is at height `z_m + up_m . (p_a + p_b) / 2`, which is at least the mean of its
    /// heights at the two stamps less the ferrule's drop below the mean of its heights and
    /// the change of the up direction times the vertex's distance from the ferrule.
    fn may_touch_half_way(&self, half_way: &HalfWay, clearance_mm: [f64; 2]) -> bool {
        // The bound needs the shape linear between the stamps: not so in a split interval.
        self.knot_alpha.len() > 1 || self.half_way_clearance_bound_mm(half_way, clearance_mm) <= 0.0
    }

    /// The lower bound of the clearance half way of [`BristleState::may_touch_half_way`], mm.
    fn half_way_clearance_bound_mm(&self, half_way: &HalfWay, clearance_mm: [f64; 2]) -> f64 {
        0.5 * (clearance_mm[0] + clearance_mm[1])
            - half_way.ferrule_drop_mm
            - half_way.up_change * self.extent_mm
    }

    /// Height of the lowest vertex of `shape` (document space; roots excluded) over the
    /// contact band, mm (> 0: no contact).
    fn clearance_mm(&self, shape: &[DVec3]) -> f64 {
        shape[1..].iter().map(|p| p.z).fold(f64::INFINITY, f64::min) - self.radius_mm
    }

    /// A lower bound of the clearance where [`BristleState::can_reach`] says the bristle
    /// cannot touch (its root `root_z` mm up), by the same allowance (no vertex lower than a
    /// radius below the root's height less the bristle's length).
    fn clearance_out_of_reach_mm(&self, root_z: f64) -> f64 {
        root_z - self.spec.rest_length_mm - 2.0 * self.radius_mm
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::preset;
    use glam::DQuat;

    /// The physics instants of a stroke at `step_mm`, the pen moving at 200 mm/s (fast
    /// enough that no step is limited by time).
    fn instants(samples: &[(f64, f64)], step_mm: f64) -> Vec<PathPose> {
        let mut travelled_mm = 0.0;
        let stroke = crate::input::Stroke {
            samples: samples
                .iter()
                .enumerate()
                .map(|(i, &(x_mm, y_mm))| {
                    if i > 0 {
                        let (px, py) = samples[i - 1];
                        travelled_mm += (x_mm - px).hypot(y_mm - py);
                    }
                    (travelled_mm, x_mm, y_mm)
                })
                .map(|(d_mm, x_mm, y_mm)| crate::input::Sample {
                    t_s: d_mm / 200.0,
                    x_mm,
                    y_mm,
                    pressure: 0.5,
                    tilt: crate::input::Tilt::VERTICAL,
                    twist_rad: 0.0,
                })
                .collect(),
        };
        let path = BrushPath::new(&stroke);
        let brush = Brush::build(&preset("round-point").unwrap_or_else(|| unreachable!("preset")))
            .unwrap_or_else(|_| unreachable!("preset builds"));
        let settings = DriverSettings { physics_step_mm: step_mm, ..DriverSettings::default() };
        Schedule::new(&brush, &path, &settings).collect()
    }

    /// A tight turn is walked in steps whose tangent turns at most the limit, as many more
    /// as the step is refined; an exact reversal (a cusp: the tangent flips at a point) is
    /// crossed in one short part instead of being chased down to nothing.
    #[test]
    fn tight_turns_are_walked_in_steps_that_refine_with_the_physics_step() {
        // A hairpin of 0.4 mm radius between two 10 mm straights.
        let mut hairpin: Vec<(f64, f64)> = (0..=20).map(|i| (0.5 * i as f64, 0.0)).collect();
        hairpin.extend((1..12).map(|k| {
            let a = std::f64::consts::PI * k as f64 / 12.0;
            (10.0 + 0.4 * a.sin(), 0.4 - 0.4 * a.cos())
        }));
        hairpin.extend((0..=20).map(|i| (10.0 - 0.5 * i as f64, 0.8)));
        let in_turn = |step: f64| {
            let poses = instants(&hairpin, step);
            for w in poses.windows(2) {
                let turned = tangent_angle_rad(w[0].tangent, w[1].tangent);
                assert!(turned <= MAX_PATH_TURN_RAD * step / TOLERANCE_STEP_MM * 1.001 + 1e-9);
            }
            poses.iter().filter(|p| p.position_mm[0] > 9.9).count()
        };
        let (coarse, fine) = (in_turn(0.25), in_turn(0.125));
        println!("instants in the turn: {coarse} at 0.25 mm, {fine} at 0.125 mm");
        // Measured: 20 instants past x = 9.9 mm at 0.25 mm, 39 at 0.125 mm (half a circle
        // of 0.4 mm radius at 0.2 rad a step is 16 of them); the same 1.3 mm of arc length
        // straight would take 5.
        assert!(coarse >= 14, "{coarse} instants in the turn");
        assert!(fine >= 2 * coarse - 2, "{fine} against {coarse} instants in the turn");

        // Out and exactly back: the tangent reverses at the far end.
        let reversal: Vec<(f64, f64)> =
            (0..=20).chain((0..20).rev()).map(|i| (0.5 * i as f64, 0.0)).collect();
        let poses = instants(&reversal, 0.25);
        println!("{} instants out and back", poses.len());
        let length = 20.0;
        assert!(poses.len() < (length / 0.25) as usize + 40, "{} instants", poses.len());
        let last = poses.last().unwrap_or_else(|| unreachable!("a path has instants"));
        assert!(last.s_mm > length - 1e-6, "the schedule ends at {} mm", last.s_mm);
    }

    /// The half-way bound is a true lower bound: over bent shapes and ferrule poses moved,
    /// lowered and tilted at random between two stamps, the clearance half way is never
    /// below it (so a skipped half-way test never misses a touch), and it is tight enough to
    /// skip a bristle hanging straight a millimetre above the canvas.
    #[test]
    fn half_way_clearance_bound_holds_for_bent_shapes_and_moving_poses() {
        let mut params = preset("round-point").unwrap_or_else(|| unreachable!("preset exists"));
        params.bristles = 8;
        let brush = Brush::build(&params).unwrap_or_else(|_| unreachable!("preset builds"));
        let settings = DriverSettings::default();
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        // xorshift64: a value in [-1, 1).
        let mut random = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let reach = brush.reach_along_axis_mm();
        for trial in 0..400 {
            let spec = &brush.bristles[trial % brush.bristles.len()];
            let mut state = BristleState::new(&brush, spec, &settings);
            // One trial in four: a straight bristle 1 mm up, the pose only shifted and
            // twisted (the bound must skip it); one in four: straight, no tilt, lowered
            // half way (the bound is exact); else bent, tilted, lowered or raised.
            let (still, lowered) = (trial % 4 == 0, trial % 4 == 1);
            let (wiggle, tilt, drop, height) = if still {
                (0.0, 0.0, 0.0, reach + 1.0)
            } else if lowered {
                (0.0, 0.0, 0.1 + 0.1 * random().abs(), reach + 0.3 * random())
            } else {
                (0.3, 0.05, 0.1 * random(), reach + 0.3 * random())
            };
            for (p, q) in state.previous_mm.iter_mut().zip(state.current_mm.iter_mut()).skip(1) {
                *p += DVec3::new(random(), random(), random()) * wiggle;
                *q += DVec3::new(random(), random(), random()) * wiggle;
            }
            let mut sample = |alpha: f64, height_mm: f64| Sample {
                alpha,
                pose: FerrulePose {
                    position_mm: DVec3::new(random(), random(), height_mm + 0.05 * random()),
                    orientation: DQuat::from_rotation_x(std::f64::consts::PI + tilt * random())
                        * DQuat::from_rotation_y(tilt * random())
                        * DQuat::from_rotation_z(random()),
                },
                t_s: alpha,
                s_mm: alpha,
                index: 1,
            };
            let (a, b) = (sample(0.0, height), sample(1.0, height));
            let m = sample(0.5, height - drop);
            let mut shape = Vec::new();
            let mut clearance = |s: &Sample| {
                state.shape_at(s, &mut shape);
                state.clearance_mm(&shape)
            };
            let (ca, cm, cb) = (clearance(&a), clearance(&m), clearance(&b));
            let half_way = HalfWay::new(&a, m, &b);
            let bound = state.half_way_clearance_bound_mm(&half_way, [ca, cb]);
            assert!(bound <= cm + 1e-12, "trial {trial}: bound {bound} above clearance {cm}");
            if still {
                assert!(!state.may_touch_half_way(&half_way, [ca, cb]), "trial {trial}");
            }
            if lowered {
                assert!((cm - bound).abs() < 1e-9, "trial {trial}: {bound} against {cm}");
            }
        }
    }
}
