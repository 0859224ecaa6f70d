//! Work counters: what each stage did, so skips can be seen and speed explained.
//!
//! Stages add to a `Stats` they are handed; counters are plain integers summed over a run,
//! timings are seconds of wall time per stage. Serialized as the `--stats` JSON object.

use serde::Serialize;

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Work estimated before simulating ([`crate::pipeline::estimate_work`]): bristle steps
    /// at the largest physics step, without the error control's refinements or the skips.
    pub estimated_bristle_steps: u64,
    /// Contact poses estimated before simulating: stamps times bristles.
    pub estimated_poses: u64,
    /// Raster canvas pixels estimated before simulating (0 without a raster output).
    pub estimated_canvas_pixels: u64,
    /// Brush-level physics steps taken by the stroke driver.
    pub physics_steps: u64,
    /// Bristle steps actually integrated (physics_steps x awake bristles).
    pub bristle_steps: u64,
    /// Newton iterations of the quasi-static bristle steps (over every minimization).
    pub newton_iterations: u64,
    /// Quasi-static bristle steps redone in halves because their error estimate passed the
    /// physics tolerance (each such step's halves are in `bristle_steps`).
    pub refined_bristle_steps: u64,
    /// Bristle steps split as finely as allowed whose change still left the prediction (a
    /// snap between equilibria), settled through the snap along the gradient flow.
    pub snaps: u64,
    /// Bristle steps skipped because the bristle was asleep.
    pub sleeping_bristle_steps_skipped: u64,
    /// Bristle steps skipped because the whole brush rested in the air.
    pub resting_brush_steps_skipped: u64,
    /// Contact tests skipped because the bristle could not reach the canvas.
    pub contact_tests_skipped: u64,
    /// Contact tests half way between two stamps at neither of which a bristle touched (a
    /// touch between them would be missed).
    pub half_way_contact_tests: u64,
    /// Such half-way tests skipped because the bristle's heights at the two stamps ruled a
    /// touch out.
    pub half_way_contact_tests_skipped: u64,
    /// Stamps placed along the strokes.
    pub stamps: u64,
    /// Contact ellipses produced (bristle x stamp in contact).
    pub contacts: u64,
    /// Convex-hull pieces (pairs of consecutive poses) in the sweeps.
    pub hull_pieces: u64,
    /// Curve segments written for all sweeps.
    pub curve_segments: u64,
    /// Bristles that touched the canvas and got an envelope.
    pub swept_bristles: u64,
    /// Bristles that never touched and were not swept.
    pub unswept_bristles: u64,
    /// Bytes of vector output (0 when none).
    pub output_bytes: u64,
    /// Pixels composited onto a raster canvas.
    pub pixels_composited: u64,
    /// Pixels at which paint was picked up from the canvas.
    pub pickup_pixels: u64,
    /// Wall time per stage, s.
    pub time_s: StageTimes,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StageTimes {
    pub read: f64,
    pub physics: f64,
    pub sweep: f64,
    pub raster: f64,
    pub write: f64,
}

impl Stats {
    /// Adds every counter and timing of `other` to `self`.
    pub fn add(&mut self, other: &Stats) {
        self.physics_steps += other.physics_steps;
        self.bristle_steps += other.bristle_steps;
        self.newton_iterations += other.newton_iterations;
        self.refined_bristle_steps += other.refined_bristle_steps;
        self.snaps += other.snaps;
        self.sleeping_bristle_steps_skipped += other.sleeping_bristle_steps_skipped;
        self.resting_brush_steps_skipped += other.resting_brush_steps_skipped;
        self.contact_tests_skipped += other.contact_tests_skipped;
        self.half_way_contact_tests += other.half_way_contact_tests;
        self.half_way_contact_tests_skipped += other.half_way_contact_tests_skipped;
        self.stamps += other.stamps;
        self.contacts += other.contacts;
        self.hull_pieces += other.hull_pieces;
        self.curve_segments += other.curve_segments;
        self.swept_bristles += other.swept_bristles;
        self.unswept_bristles += other.unswept_bristles;
        self.output_bytes += other.output_bytes;
        self.pixels_composited += other.pixels_composited;
        self.pickup_pixels += other.pickup_pixels;
        self.time_s.read += other.time_s.read;
        self.time_s.physics += other.time_s.physics;
        self.time_s.sweep += other.time_s.sweep;
        self.time_s.raster += other.time_s.raster;
        self.time_s.write += other.time_s.write;
    }
}
