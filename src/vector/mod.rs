//! Vector output: each bristle's sweep as one closed nonzero path, SVG and PDF (SPEC.md 9).
//!
//! Owns the geometry from contact poses to fitted paths ([`sweep_bristle`]), the exact reference
//! ([`hull_union_path`]), the exactness metrics ([`check`]) and the writers ([`write_svg`],
//! [`write_pdf`]). Algorithm, tolerance and output structure: docs/VECTOR.md.

pub mod check;
pub mod ellipse;
pub mod envelope;
pub mod fit;
pub mod hull;
pub mod pdf;
pub mod svg;
mod trig;

use kurbo::{BezPath, PathEl, Rect, Shape};

use crate::stats::Stats;
use crate::stroke::{BristleContacts, StrokeContacts};

pub use hull::{hull_piece_count, hull_union_path, hull_union_path_with};
pub use pdf::write_pdf;
pub use svg::write_svg;

/// Default fit tolerance, mm.
pub const DEFAULT_TOLERANCE_MM: f64 = 0.01;

/// One bristle's sweep over a stroke: a closed path per run stretch, nonzero fill.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Bristle id (as in the poses).
    pub id: u32,
    /// Positively oriented subpaths; winding >= 0, non-zero exactly on the swept area.
    pub path: BezPath,
    /// Hulls of consecutive poses the sweep stands for (one per single-pose run).
    pub hull_pieces: u64,
    /// Curve and line segments in `path`.
    pub curve_segments: u64,
    /// True when some step was written as its exact hull or some range as exact pieces.
    pub fell_back: bool,
}

/// Slack of [`hull::thin_ellipses`] as a fraction of the tolerance: the fit's own error plus
/// this stays well inside the Hausdorff bound of twice the tolerance.
pub const THINNING_SLACK: f64 = 0.25;

/// The sweep of one bristle, curve-fitted within `tolerance_mm`; None when it never touched.
///
/// A looser tolerance must never write more segments, but the stretches written exactly
/// (near cusps and where the boundary meets itself head-on) reach further at a looser one. So
/// the bristle is also fitted at every tighter tolerance of the 1-2-5 series down to
/// [`DEFAULT_TOLERANCE_MM`] ([`tolerance_ladder`]) and the result with the fewest segments is
/// written: each is within its own, tighter, bound. Over the series the segment count is then
/// non-increasing in the tolerance; the default costs one fit.
pub fn sweep_bristle(contacts: &BristleContacts, tolerance_mm: f64) -> Option<Sweep> {
    let tol = if tolerance_mm.is_finite() && tolerance_mm > 0.0 {
        tolerance_mm
    } else {
        DEFAULT_TOLERANCE_MM
    };
    let mut fell_back = false;
    let mut hull_pieces = 0;
    let mut chains = Vec::new();
    for run in &contacts.runs {
        let ellipses = hull::run_ellipses(run);
        hull_pieces += match ellipses.len() {
            0 => 0,
            1 => 1,
            n => n as u64 - 1,
        };
        // Poses that differ by less than a quarter of the tolerance (a contact creeping while it
        // sticks) add only loops far below it, which the envelope cannot always trim.
        let ellipses = hull::thin_ellipses(&ellipses, THINNING_SLACK * tol);
        // Split at the loosest tolerance tried: a split outline is exact at any tolerance.
        for chain in envelope::run_chains(&ellipses, tol) {
            fell_back |= chain.hull_fallback;
            chains.push(fit::clean_chain(&chain.segs));
        }
    }
    let mut best: Option<(BezPath, u64, bool)> = None;
    for level in tolerance_ladder(tol) {
        let marks = fit::head_on_marks(&chains, level);
        let mut path = BezPath::new();
        let mut exact = false;
        for (segs, head_on) in chains.iter().zip(&marks) {
            let report = fit::fit_clean_chain(segs, head_on, level, &mut path);
            exact |= report.exact_ranges > 0;
        }
        let count = segment_count(&path);
        if best.as_ref().is_none_or(|b| count < b.1) {
            best = Some((path, count, exact));
        }
    }
    let (path, curve_segments, exact) = best?;
    if path.elements().is_empty() {
        return None;
    }
    Some(Sweep {
        id: contacts.id,
        curve_segments,
        path,
        hull_pieces,
        fell_back: fell_back || exact,
    })
}

/// `tol`, then the tolerances of the 1-2-5 series (mm) below it down to
/// [`DEFAULT_TOLERANCE_MM`], loosest first.
pub fn tolerance_ladder(tol: f64) -> Vec<f64> {
    let mut levels = vec![tol];
    // 5, 2, 1 times 10^e, from 500 mm down to 0.01 mm.
    for e in (-2..=2).rev() {
        for step in [5.0, 2.0, 1.0] {
            let level = step * 10f64.powi(e);
            if level < tol * (1.0 - 1e-9) && level >= DEFAULT_TOLERANCE_MM * (1.0 - 1e-9) {
                levels.push(level);
            }
        }
    }
    levels
}

#[cfg(test)]
mod tests {
    #[test]
    fn tolerance_ladder_walks_the_series_down_to_the_default() {
        assert_eq!(super::tolerance_ladder(0.01), vec![0.01]);
        assert_eq!(super::tolerance_ladder(0.005), vec![0.005]);
        assert_eq!(super::tolerance_ladder(0.2), vec![0.2, 0.1, 0.05, 0.02, 0.01]);
        assert_eq!(super::tolerance_ladder(0.03), vec![0.03, 0.02, 0.01]);
    }
}

/// Sweeps of every bristle of a stroke that touched, in bristle order (bristles in parallel
/// with rayon; the result does not depend on the number of threads).
pub fn sweep_stroke(stroke: &StrokeContacts, tolerance_mm: f64) -> Vec<Sweep> {
    sweep_stroke_observed(stroke, tolerance_mm, &|_| {})
}

/// [`sweep_stroke`], calling `bristles_done` with the number of bristles swept each time one
/// more is (from the worker threads, in increasing order). The result is the same.
pub fn sweep_stroke_observed(
    stroke: &StrokeContacts,
    tolerance_mm: f64,
    bristles_done: &(dyn Fn(usize) + Sync),
) -> Vec<Sweep> {
    sweep_bristles(stroke, tolerance_mm, bristles_done).into_iter().map(|(_, s)| s).collect()
}

/// [`sweep_stroke`], each sweep with its bristle's index in `stroke.bristles`.
pub fn sweep_stroke_indexed(stroke: &StrokeContacts, tolerance_mm: f64) -> Vec<(usize, Sweep)> {
    sweep_bristles(stroke, tolerance_mm, &|_| {})
}

fn sweep_bristles(
    stroke: &StrokeContacts,
    tolerance_mm: f64,
    bristles_done: &(dyn Fn(usize) + Sync),
) -> Vec<(usize, Sweep)> {
    use rayon::prelude::*;
    let finished = std::sync::Mutex::new(0usize);
    stroke
        .bristles
        .par_iter()
        .enumerate()
        .map(|(index, b)| {
            let sweep = sweep_bristle(b, tolerance_mm);
            // Counted and reported under one lock, so reports come in increasing order.
            if let Ok(mut done) = finished.lock() {
                *done += 1;
                bristles_done(*done);
            }
            sweep.map(|s| (index, s))
        })
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect()
}

/// Adds a stroke's sweep counters to `stats`: hull pieces, curve segments, swept and unswept
/// bristles.
pub fn record_sweep_stats(stats: &mut Stats, stroke: &StrokeContacts, sweeps: &[Sweep]) {
    stats.hull_pieces += sweeps.iter().map(|s| s.hull_pieces).sum::<u64>();
    stats.curve_segments += sweeps.iter().map(|s| s.curve_segments).sum::<u64>();
    stats.swept_bristles += sweeps.len() as u64;
    stats.unswept_bristles +=
        (stroke.bristles.len() - sweeps.len().min(stroke.bristles.len())) as u64;
}

/// Drawing segments (lines, quadratics, cubics) of a path.
pub fn segment_count(path: &BezPath) -> u64 {
    path.elements().iter().filter(|el| !matches!(el, PathEl::MoveTo(_) | PathEl::ClosePath)).count()
        as u64
}

/// Fill paint of a stroke: sRGB colour and opacity in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paint {
    pub color: [u8; 3],
    pub opacity: f64,
}

/// The sweeps of one stroke and its paint.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokeSweeps {
    pub sweeps: Vec<Sweep>,
    pub paint: Paint,
}

/// Everything a vector writer needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawing {
    /// x, y, width, height, mm.
    pub view_box_mm: [f64; 4],
    pub strokes: Vec<StrokeSweeps>,
    /// Settings and seed, written into the file so it can be re-rendered.
    pub metadata_json: String,
    /// The fit tolerance, mm: sets how many digits coordinates get.
    pub tolerance_mm: f64,
}

/// View box (x, y, w, h, mm) around all sweeps with `margin_mm` on every side; a 1 mm box at
/// the origin when there is nothing to draw.
pub fn drawing_bounds(strokes: &[StrokeSweeps], margin_mm: f64) -> [f64; 4] {
    let bounds = strokes
        .iter()
        .flat_map(|s| &s.sweeps)
        .filter(|s| !s.path.elements().is_empty())
        .map(|s| s.path.bounding_box())
        .reduce(|a, b| a.union(b));
    let Some(r) = bounds.filter(|r| r.is_finite()) else {
        return [0.0, 0.0, 1.0, 1.0];
    };
    let m = margin_mm.max(0.0);
    let r = Rect::new(r.x0 - m, r.y0 - m, r.x1 + m, r.y1 + m);
    [r.x0, r.y0, r.width().max(1e-3), r.height().max(1e-3)]
}
