//! Envelope outlines: one closed chain per stretch of a run, replacing its many hulls.
//!
//! For a stretch of poses k..=m whose consecutive hulls H_i all have exactly two tangents, the
//! outline is: the start cap (H_k's back arc on E_k), the right tangents forward joined by arcs
//! of the ellipses between them, the end cap (H_{m-1}'s front arc on E_m), and the left tangents
//! backward joined the same way. Where the motion turns back those joining arcs become the
//! turn-back arcs.
//!
//! Why it is exact: at every inner pose j the two joining arcs are chosen so that, as chains,
//! (front arc of H_{j-1}) + (back arc of H_j) = (joining arcs at j) + one positive turn of E_j.
//! Summing hull boundaries then gives `w_outline = #hulls containing x - #inner ellipses
//! containing x`. Each inner ellipse E_j lies in both H_{j-1} and H_j, so within any block of
//! consecutive hulls containing x the ellipses counted are fewer than the hulls: the winding is
//! at least 1 on the union and 0 outside it, never negative. Steps with other than two
//! tangents (one ellipse containing the other: growth in place, a pause; four tangents: a flat
//! ellipse turning fast) break the stretch and are written as their exact hulls.
//!
//! Fishtails: on the inner side of a turn, the joining arc runs backward between two tangents
//! that cross. The little loop (X, P, arc, Q) lies in both neighbouring hulls and outside E_j,
//! where the winding is at least 2, so removing it (cutting both tangents at their crossing X)
//! keeps it at least 1 (the same block argument with the loop subtracted). That leaves a
//! clean inner envelope with small corners, which fits in few curves.

use std::f64::consts::{FRAC_PI_2, TAU};

use kurbo::{Point, Vec2};

use super::ellipse::{normal, wrap_pi, Ellipse, Seg};
use super::hull::{hull_chain, pair_hull, PairHull};

/// A closed chain of a run's sweep, and whether it is an exact hull used as a fallback.
#[derive(Debug, Clone)]
pub struct Chain {
    pub segs: Vec<Seg>,
    /// True for a hull written because the envelope does not apply to that step.
    pub hull_fallback: bool,
}

/// The closed chains (positively oriented) whose nonzero union is the sweep of one run.
/// Outlines are split where the motion turns back and a contact's boundary runs within
/// `min_gap_mm` of its neighbour's in the opposite direction (`turns_back_closely`): use the
/// fit tolerance, so that no fit error can swap two such curves.
pub fn run_chains(ellipses: &[Ellipse], min_gap_mm: f64) -> Vec<Chain> {
    let mut chains = Vec::new();
    if ellipses.len() == 1 {
        chains.push(Chain {
            segs: vec![Seg::arc_by_normals(ellipses[0], 0.0, TAU)],
            hull_fallback: false,
        });
        return chains;
    }
    let steps: Vec<PairHull> = ellipses.windows(2).map(|w| pair_hull(&w[0], &w[1])).collect();
    // Tangent angles (right, left) of the regular steps in the current stretch.
    let mut stretch: Vec<(f64, f64)> = Vec::new();
    let mut stretch_start = 0;
    for (i, step) in steps.iter().enumerate() {
        let (a, b) = (&ellipses[i], &ellipses[i + 1]);
        match step {
            PairHull::Regular { right, left } => {
                if let Some(&prev) = stretch.last() {
                    if turns_back_closely(ellipses, i, prev, (*right, *left), min_gap_mm) {
                        // End the stretch at pose i and start the next one there.
                        outline_split(
                            &ellipses[stretch_start..],
                            &stretch,
                            min_gap_mm,
                            &mut chains,
                        );
                        stretch.clear();
                    }
                }
                if stretch.is_empty() {
                    stretch_start = i;
                }
                stretch.push((*right, *left));
            }
            other => {
                if !stretch.is_empty() {
                    outline_split(&ellipses[stretch_start..], &stretch, min_gap_mm, &mut chains);
                    stretch.clear();
                }
                if !contained_elsewhere(&steps, i) {
                    chains.push(Chain { segs: hull_chain(a, b, other), hull_fallback: true });
                }
            }
        }
    }
    if !stretch.is_empty() {
        outline_split(&ellipses[stretch_start..], &stretch, min_gap_mm, &mut chains);
    }
    chains
}

/// Whether containment step `i` (its hull is one of its two ellipses, E_o) can be left out
/// because another written piece covers E_o: a neighbouring step through pose o that is
/// regular or general (its hull, or its stretch's outline, contains E_o), a neighbouring
/// containment step whose outer ellipse is the other one (which then contains E_o), or an
/// earlier step with the same outer ellipse. Growth in place (pressure rising at touch-down)
/// then costs one ellipse, not one per stamp. Coverage only ever defers to a larger ellipse
/// further along the growth, or to the first copy, so some piece is always written.
fn contained_elsewhere(steps: &[PairHull], i: usize) -> bool {
    let PairHull::Contained { b_outer } = steps[i] else {
        return false;
    };
    let outer = if b_outer { i + 1 } else { i };
    // Steps through pose `outer` are outer - 1 (poses outer-1, outer) and outer (outer, outer+1).
    let neighbours = [outer.checked_sub(1), Some(outer)];
    neighbours.into_iter().flatten().any(|s| {
        if s == i || s >= steps.len() {
            return false;
        }
        match steps[s] {
            PairHull::Regular { .. } | PairHull::General(_) => true,
            PairHull::Contained { b_outer } => {
                let other_outer = if b_outer { s + 1 } else { s };
                other_outer != outer || s < i
            }
        }
    })
}

/// Joining arcs (right, left) at an inner pose between steps `prev` and `next` (tangent angles
/// (right, left) each), in signed normal angle, with one positive turn taken out of the sum of
/// the hulls' front and back arcs.
fn joining_sweeps(prev: (f64, f64), next: (f64, f64)) -> (f64, f64) {
    let (front, back) = front_back(prev, next);
    let mut right = wrap_pi(next.0 - prev.0);
    let mut left = wrap_pi(prev.1 - next.1);
    let turns = ((front + back - TAU - right - left) / TAU).round() as i64;
    for _ in 0..turns.unsigned_abs() {
        // Add (or remove) a full turn where it leaves the smaller arcs.
        if turns > 0 {
            if right <= left {
                right += TAU;
            } else {
                left += TAU;
            }
        } else if right >= left {
            right -= TAU;
        } else {
            left -= TAU;
        }
    }
    (right, left)
}

/// H_{j-1}'s front arc and H_j's back arc on E_j, rad of normal angle in [0, 2 pi).
fn front_back(prev: (f64, f64), next: (f64, f64)) -> (f64, f64) {
    ((prev.1 - prev.0).rem_euclid(TAU), (next.0 - next.1).rem_euclid(TAU))
}

/// How the chain passes an inner pose j. It arrives on E_j at the ends of the right tangent
/// R_{j-1} and of the left tangent L_j, and leaves along R_j and L_{j-1}; both ways of pairing
/// them satisfy the one-turn identity (module notes).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Join {
    /// R_{j-1} -> R_j by `right`, L_j -> L_{j-1} by `left`: one outline passes through.
    Through { right: f64, left: f64 },
    /// R_{j-1} -> L_{j-1} by `front` (H_{j-1}'s front arc), L_j -> R_j by `back`, one of the
    /// two a full turn short: the outline splits in two. Chosen where the through arcs would
    /// run over each other in opposite directions (a contact poking out of its predecessor),
    /// because curve fits of two opposite copies of one arc leave hairline holes.
    Split { front: f64, back: f64 },
}

fn join(prev: (f64, f64), next: (f64, f64)) -> Join {
    let (right, left) = joining_sweeps(prev, next);
    let (front, back) = front_back(prev, next);
    let (front_short, back_short) = (front - TAU, back - TAU);
    let through = right.abs() + left.abs();
    let split_a = front + back_short.abs();
    let split_b = front_short.abs() + back;
    if through <= split_a.min(split_b) {
        Join::Through { right, left }
    } else if split_a <= split_b {
        Join::Split { front, back: back_short }
    } else {
        Join::Split { front: front_short, back }
    }
}

/// Joining arcs running backward by more than this (rad of normal angle) make a turn-back.
const TURN_BACK_RAD: f64 = FRAC_PI_2;
/// Normals sampled along a turn-back arc to measure how close the neighbouring contacts run.
const TURN_BACK_SAMPLES: usize = 16;

/// Whether the outline should end at pose j (between steps `prev` = j-1 -> j and `next` =
/// j -> j+1) and a new one start there: the join would run a long arc of E_j backward (the
/// motion turns back) and a neighbouring contact's boundary runs within `min_gap_mm` of that
/// arc along most of it. The backward arc cancels against the neighbour's forward arcs; when the two are a few
/// micrometres apart (a contact sliding along its own major axis that stops and creeps back,
/// example.json bristle 20) any fit or flattening error swaps them and opens a hairline hole
/// (0.196 mm from the true boundary). Two outlines meeting at E_j have only positive caps
/// there (H_{j-1}'s front arc, H_j's back arc), each has winding >= 1 exactly on its own
/// hulls, and so their nonzero union is still exact with no curves cancelling.
fn turns_back_closely(
    e: &[Ellipse],
    j: usize,
    prev: (f64, f64),
    next: (f64, f64),
    min_gap_mm: f64,
) -> bool {
    match backward_arc(prev, next) {
        Some((theta0, sweep)) if sweep < -TURN_BACK_RAD => {
            runs_along(e, j, theta0, sweep, min_gap_mm)
        }
        _ => false,
    }
}

/// The backward joining arc at an inner pose between steps `prev` and `next`: its start and
/// sweep (rad of normal angle), when the join runs backward.
fn backward_arc(prev: (f64, f64), next: (f64, f64)) -> Option<(f64, f64)> {
    let (theta0, sweep) = match join(prev, next) {
        Join::Through { right, left } if right < left => (prev.0, right),
        Join::Through { left, .. } => (next.1, left),
        Join::Split { front, back } if front < back => (prev.0, front),
        Join::Split { back, .. } => (next.1, back),
    };
    (sweep < 0.0).then_some((theta0, sweep))
}

/// Whether a neighbouring contact's boundary runs within `gap_mm` of E_j's arc of normals
/// `theta0` through `theta0 + sweep` along most of it.
fn runs_along(e: &[Ellipse], j: usize, theta0: f64, sweep: f64, gap_mm: f64) -> bool {
    // Boundaries that merely cross the arc (as neighbours' always do, at the tangents) are
    // close at a few samples only; one that runs along it is close at most of them.
    [e.get(j - 1), e.get(j + 1)].into_iter().flatten().any(|o| {
        let close = (0..=TURN_BACK_SAMPLES)
            .filter(|&k| {
                let n =
                    super::ellipse::normal(theta0 + sweep * k as f64 / TURN_BACK_SAMPLES as f64);
                ((o.center - e[j].center).dot(n) + o.radial_support(n) - e[j].radial_support(n))
                    .abs()
                    < gap_mm
            })
            .count();
        2 * close > TURN_BACK_SAMPLES
    })
}

/// Backward arcs left after trimming split the outline where a neighbour runs this close to
/// them, as a fraction of the tolerance: the finest accuracy anything is fitted or written at
/// (`fit.rs`, `EXACT_ARC_FRACTION`), below which fitted sides can swap. (Three times that,
/// on arcs over one tolerance, split hey.json for no gain: 8401 -> 9431 segments.)
const NEEDLE_GAP_FRACTION: f64 = 0.01;

/// [`outline`], split further at every pose where a backward arc survives the trimming and a
/// neighbouring contact's boundary runs back along it closer than the fits can resolve
/// (`NEEDLE_GAP_FRACTION`), along an arc longer than the Hausdorff bound (twice the tolerance;
/// a crack along a shorter one stays within it). Such an arc is the far side of a
/// needle: a fishtail spanning several backward arcs in a row (a contact creeping micrometres
/// a step while the motion turns left, then right), longer than the spur search reaches.
/// Its two sides run in opposite directions tens of nanometres apart, and fits (even at the
/// exact arcs' accuracy) swap them and open a crack (synthetic_journal_style.inkml bristle 3:
/// 60 nm apart, a crack 0.2 mm deep). Each outline of a split is exact on its own hulls, and
/// where they meet only positive caps overlap.
fn outline_split(e: &[Ellipse], steps: &[(f64, f64)], tol: f64, chains: &mut Vec<Chain>) {
    let start = chains.len();
    let mut needles: Vec<usize> = outline(e, steps, chains)
        .into_iter()
        .filter(|&j| {
            backward_arc(steps[j - 1], steps[j]).is_some_and(|(theta0, sweep)| {
                let arc = Seg::arc_by_normals(e[j], theta0, sweep);
                arc.length() > 2.0 * tol
                    && runs_along(e, j, theta0, sweep, NEEDLE_GAP_FRACTION * tol)
            })
        })
        .collect();
    if needles.is_empty() {
        return;
    }
    // All at once, so that a long stretch with many needles is outlined about twice, not
    // once per needle; a part could still hold one its trimming leaves differently.
    needles.dedup();
    chains.truncate(start);
    let mut from = 0;
    for j in needles.into_iter().chain(std::iter::once(steps.len())) {
        outline_split(&e[from..=j], &steps[from..j], tol, chains);
        from = j;
    }
}

/// The closed chains of poses `e[0..=steps.len()]` with tangent angles `steps`; returns the
/// inner poses whose backward arcs the trimming left, in order.
fn outline(e: &[Ellipse], steps: &[(f64, f64)], chains: &mut Vec<Chain>) -> Vec<usize> {
    let mut backward = Vec::new();
    let m = steps.len();
    let joins: Vec<Join> = (1..m).map(|j| join(steps[j - 1], steps[j])).collect();
    // Each tangent's normal once: both its ends and the arc after it start from it (three
    // sine and cosine calls were one's work).
    let normals: Vec<(Vec2, Vec2)> =
        steps.iter().map(|&(right, left)| (normal(right), normal(left))).collect();
    // Tangent lines: R_i = 2 i (E_i to E_{i+1}), L_i = 2 i + 1 (E_{i+1} to E_i). For each, the
    // arc after it and the line that follows.
    let line = |id: usize| {
        let i = id / 2;
        if id.is_multiple_of(2) {
            let n = normals[i].0;
            Seg::Line(e[i].support_point(n), e[i + 1].support_point(n))
        } else {
            let n = normals[i].1;
            Seg::Line(e[i + 1].support_point(n), e[i].support_point(n))
        }
    };
    let after = |id: usize| -> (Seg, usize) {
        let i = id / 2;
        if id.is_multiple_of(2) {
            let j = i + 1;
            let (theta, n) = (steps[i].0, normals[i].0);
            let arc = |sweep: f64| Seg::arc_from_normal(e[j], theta, n, sweep);
            if j == m {
                // End cap: H_{m-1}'s front arc.
                return (arc((steps[i].1 - theta).rem_euclid(TAU)), 2 * i + 1);
            }
            match joins[j - 1] {
                Join::Through { right, .. } => (arc(right), 2 * j),
                Join::Split { front, .. } => (arc(front), 2 * i + 1),
            }
        } else {
            let j = i;
            let (theta, n) = (steps[i].1, normals[i].1);
            let arc = |sweep: f64| Seg::arc_from_normal(e[j], theta, n, sweep);
            if j == 0 {
                // Start cap: H_0's back arc.
                return (arc((steps[0].0 - theta).rem_euclid(TAU)), 0);
            }
            match joins[j - 1] {
                Join::Through { left, .. } => (arc(left), 2 * (j - 1) + 1),
                Join::Split { back, .. } => (arc(back), 2 * j),
            }
        }
    };
    // The pose whose ellipse carries the arc after tangent `id`: the next pose after a right
    // tangent (the end cap, a through or split join), the pose itself after a left one.
    let arc_pose = |id: usize| if id.is_multiple_of(2) { id / 2 + 1 } else { id / 2 };
    let mut visited = vec![false; 2 * m];
    // Start from L_0 so an unsplit outline begins with the start cap's tangent.
    for first in std::iter::once(1).chain(0..2 * m) {
        if visited[first] {
            continue;
        }
        // An unsplit outline has a line and an arc per tangent; growing a long one by
        // doubling copied it about twice over (hey: 0.02 G).
        let cap = if first == 1 { 4 * m } else { 0 };
        let mut segs = Vec::with_capacity(cap);
        let mut tags = Vec::with_capacity(cap);
        let mut id = first;
        // End on the first line, so that the arc closing the loop sits between two lines
        // where the fishtail trimming sees it (pushed last rather than rotated there: the
        // rotation moved every piece of a long outline).
        let mut first_line = None;
        while !visited[id] {
            visited[id] = true;
            if first_line.is_none() {
                first_line = Some(line(id));
            } else {
                segs.push(line(id));
                tags.push(Tag::Line(id / 2));
            }
            let (arc, next) = after(id);
            segs.push(arc);
            tags.push(Tag::Arc(arc_pose(id)));
            id = next;
        }
        if let Some(l) = first_line {
            segs.push(l);
            tags.push(Tag::Line(first / 2));
        }
        trim_fishtails(&mut segs, &mut tags);
        trim_spurs(e, steps, &mut segs, &mut tags);
        trim_spikes(e, steps, &mut segs, &mut tags);
        for (seg, tag) in segs.iter().zip(&tags) {
            if let (true, Tag::Arc(j)) = (seg.is_reversed_arc(), *tag) {
                if j > 0 && j < m {
                    backward.push(j);
                }
            }
        }
        chains.push(Chain { segs, hull_fallback: false });
    }
    backward.sort_unstable();
    backward
}

/// Where segment p0-p1 crosses segment q0-q1, as the parameter along p0-p1.
fn crossing(p0: kurbo::Point, p1: kurbo::Point, q0: kurbo::Point, q1: kurbo::Point) -> Option<f64> {
    let d = p1 - p0;
    let e = q1 - q0;
    let denom = d.cross(e);
    if denom.abs() <= 1e-300 {
        return None;
    }
    let w = q0 - p0;
    let s = w.cross(e) / denom;
    let t = w.cross(d) / denom;
    ((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t)).then_some(s)
}

/// Backward arcs with ends closer than this are replaced by a corner, mm (far below any
/// tolerance offered; the exact reference draws arcs within 1e-5 mm).
const NEGLIGIBLE_MM: f64 = 1e-4;

/// Removes the small backward loops of the inner envelope (see the module notes).
fn trim_fishtails(segs: &mut Vec<Seg>, tags: &mut Vec<Tag>) {
    let mut out: Vec<Seg> = Vec::with_capacity(segs.len());
    let mut out_tags: Vec<Tag> = Vec::with_capacity(segs.len());
    let mut i = 0;
    while i < segs.len() {
        let seg = segs[i];
        if let (Seg::Arc { dphi, .. }, Some(Seg::Line(p0, p1)), Some(&Seg::Line(q0, q1))) =
            (seg, out.last().copied(), segs.get(i + 1))
        {
            // Normal sweep and parameter sweep share sign and are within pi/2 of each other.
            if dphi < 0.0 && dphi > -FRAC_PI_2 {
                if (q0 - p1).hypot() <= NEGLIGIBLE_MM {
                    // A backward arc too short to matter (nearly parallel tangents of a
                    // near-round contact, which need not cross): meeting halfway moves the
                    // boundary by less than NEGLIGIBLE_MM / 2 and spares the fit a false cusp.
                    let m = p1.midpoint(q0);
                    if let Some(last) = out.last_mut() {
                        *last = Seg::Line(p0, m);
                    }
                    segs[i + 1] = Seg::Line(m, q1);
                    i += 1;
                    continue;
                }
                if let Some(s) = crossing(p0, p1, q0, q1) {
                    let x = p0.lerp(p1, s);
                    // Only a positively oriented loop X, P, Q carries the extra winding.
                    if (p1 - x).cross(q0 - x) >= 0.0 {
                        if let Some(last) = out.last_mut() {
                            *last = Seg::Line(p0, x);
                        }
                        segs[i + 1] = Seg::Line(x, q1);
                        i += 1;
                        continue;
                    }
                }
            }
        }
        out.push(seg);
        out_tags.push(tags[i]);
        i += 1;
    }
    *segs = out;
    *tags = out_tags;
}

/// Where a piece of an outline comes from: a tangent of hull `H_i` (poses i, i+1 of the
/// stretch) or an arc of pose j's ellipse.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Tag {
    Line(usize),
    Arc(usize),
}

/// Pieces searched before and after a backward arc for crossing pieces.
const SPUR_REACH: usize = 4;

/// Removes the backward loops that [`trim_fishtails`] leaves because the tangents next to the
/// backward arc do not cross each other but pieces further along do. On the inner side of a
/// turn that comes after a short step (stick-slip contacts: a few short steps, then a long
/// one), the tangent after the backward arc of `E_m` crosses the tangent before the previous
/// one. Where the contact creeps while it turns (steps shorter than half the backward arc),
/// the tangents are shorter than the arc and it is the arcs on either side that cross: the
/// backward arc then runs between two forward ones a few nanometres from each, which any
/// flattening swaps into winding -1 (perfect_freehand_corners.json stroke 0 bristle 0, five
/// stamps of 1.5 micrometres before a U-turn: a backward arc of 30 micrometres on a 0.614 mm
/// circle, 70 nm from its neighbours' arcs, read as winding -1 at the checker's tol / 50).
/// The loop X, ..., arc, ..., X is cut out when it is positively oriented, and every point x
/// of it lies in a hull `H_k` with `k < m`, in one `H_l` with `l >= m`, and outside `E_m`:
/// then x has winding at least 2 (if all hulls from `H_k` to `H_l` contain x, their block
/// counts `l - k + 1` hulls and at most `l - k - 1` ellipses, `E_m` not being one; otherwise
/// `H_k` and `H_l` are in different blocks, each counting at least 1), and cutting it leaves
/// winding at least 1: the fishtail argument over more than one pose. Containment is tested
/// on a polygon enclosing the loop (forward arcs replaced by tangent wedges, the backward arc
/// by its chord, which the loop lies outside of), whose corners must lie in the (convex)
/// hulls.
fn trim_spurs(e: &[Ellipse], steps: &[(f64, f64)], segs: &mut Vec<Seg>, tags: &mut Vec<Tag>) {
    let n = segs.len();
    if n < 6 {
        return;
    }
    let mut keep = vec![true; n];
    let mut replaced: Vec<Option<Seg>> = vec![None; n];
    // Pieces up to here belong to a loop already cut (or are its new ends): loops stay apart.
    let mut used_until = 0;
    let mut i = 0;
    while i < n {
        let Some((back, fwd, s, t)) = spur_at(e, steps, segs, tags, i, used_until) else {
            i += 1;
            continue;
        };
        replaced[i - back] = Some(segs[i - back].sub(0.0, s));
        for k in keep.iter_mut().take(i + fwd).skip(i - back + 1) {
            *k = false;
        }
        // A tangent after the loop starts exactly where the piece before it now ends.
        replaced[i + fwd] = Some(match segs[i + fwd] {
            Seg::Line(_, q1) => Seg::Line(segs[i - back].eval(s), q1),
            arc => arc.sub(t, 1.0),
        });
        used_until = i + fwd + 1;
        i += fwd + 1;
    }
    if keep.iter().all(|&k| k) {
        return;
    }
    let mut out = Vec::with_capacity(n);
    let mut out_tags = Vec::with_capacity(n);
    for j in 0..n {
        if keep[j] {
            out.push(replaced[j].unwrap_or(segs[j]));
            out_tags.push(tags[j]);
        }
    }
    *segs = out;
    *tags = out_tags;
}

/// Hulls searched on either side of a spike's own hull for one holding the whole spike.
const SPIKE_REACH: usize = 4;
/// Points sampled along each arc of a spike's loop for the containment tests.
const SPIKE_SAMPLES: usize = 16;

/// Removes the spikes between consecutive backward arcs: backward arcs of `E_h` and `E_{h+1}`
/// joined by their common tangent (of `H_h`), which go out along the tangent and straight back
/// over it. Where a contact turns faster than its steps are long (a tight turn sampled finely:
/// the scribble's U-turns in refined physics steps, steps of 6-30 micrometres on a 0.614 mm
/// circle), every pose leaves a backward arc on the inner side and the outline there is a run
/// of them with a spike at every tangent; each spike was two cusps the fit wrote piece by
/// piece. The two arcs cross at X near the tangent, and the loop X, arc, tangent, arc, X is cut
/// (both arcs end at X) when it is positively oriented and every point x of it lies in
/// `H_h`, outside `E_a` and in a hull on the other side of `a` (`a = h + 1` and some `H_l`,
/// `l > h`; or `a = h` and some `H_k`, `k < h`): then x has winding at least 2 (the block
/// argument of [`trim_spurs`] with `m = a`), and cutting leaves at least 1. The loop lies
/// outside `E_a`: its boundary does not enter `E_a` (the tangent touches it, the other arc is
/// sampled) and runs along `E_a`'s backward arc with `E_a` on its outer side. It lies in the
/// polygon of its sampled boundary (the arcs are concave seen from the loop, which is outside
/// both ellipses), so a convex hull holding those samples holds the loop.
fn trim_spikes(e: &[Ellipse], steps: &[(f64, f64)], segs: &mut Vec<Seg>, tags: &mut Vec<Tag>) {
    let n = segs.len();
    if n < 6 || !segs.iter().any(Seg::is_reversed_arc) {
        return;
    }
    let mut out: Vec<Seg> = Vec::with_capacity(n);
    let mut out_tags: Vec<Tag> = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if let (Some(&p), Some(&Tag::Arc(a)), Tag::Line(h), Some(&q), Some(&Tag::Arc(b))) =
            (out.last(), out_tags.last(), tags[i], segs.get(i + 1), tags.get(i + 1))
        {
            let poses = (a == h && b == h + 1) || (a == h + 1 && b == h);
            if poses && p.is_reversed_arc() && q.is_reversed_arc() {
                if let Some((s, t)) = spike_cut(e, steps, &p, &segs[i], &q, h) {
                    if let Some(last) = out.last_mut() {
                        *last = p.sub(0.0, s);
                    }
                    out.push(q.sub(t, 1.0));
                    out_tags.push(Tag::Arc(b));
                    i += 2;
                    continue;
                }
            }
        }
        out.push(segs[i]);
        out_tags.push(tags[i]);
        i += 1;
    }
    *segs = out;
    *tags = out_tags;
}

/// The parameters along `p` and `q` (backward arcs around the tangent `line` of `H_h`) of the
/// crossing X where [`trim_spikes`] cuts the spike, when its tests pass.
fn spike_cut(
    e: &[Ellipse],
    steps: &[(f64, f64)],
    p: &Seg,
    line: &Seg,
    q: &Seg,
    h: usize,
) -> Option<(f64, f64)> {
    let (Seg::Arc { e: ep, .. }, Seg::Arc { e: eq, .. }, Seg::Line(l0, l1)) = (*p, *q, *line)
    else {
        return None;
    };
    let (s, t) = piece_crossing(p, q)?;
    if !(s > 0.0 && s < 1.0 && t > 0.0 && t < 1.0) {
        return None;
    }
    let (tail, head) = (p.sub(s, 1.0), q.sub(0.0, t));
    let x = tail.start();
    // The loop's boundary sampled (relative to X, for the area's digits).
    let mut pts: Vec<Point> = vec![x];
    pts.extend((1..=SPIKE_SAMPLES).map(|k| tail.eval(k as f64 / SPIKE_SAMPLES as f64)));
    pts.extend((0..SPIKE_SAMPLES).map(|k| head.eval(k as f64 / SPIKE_SAMPLES as f64)));
    let r = pts.len();
    let area: f64 = (0..r).map(|k| (pts[k] - x).cross(pts[(k + 1) % r] - x)).sum();
    if area <= 0.0 {
        return None;
    }
    let within = |k: usize| in_hull_all(e, steps, k, &pts);
    if !within(h) {
        return None;
    }
    // Outside E_a: the tangent does not enter it, nor does the loop's other arc.
    let outside = |ea: &Ellipse, other: &Seg| {
        !enters(ea, l0, l1)
            && (0..=SPIKE_SAMPLES)
                .all(|k| !in_ellipse_strictly(ea, other.eval(k as f64 / SPIKE_SAMPLES as f64)))
    };
    let (e_h, e_h1, arc_h, arc_h1) =
        if e.get(h) == Some(&ep) { (ep, eq, &tail, &head) } else { (eq, ep, &head, &tail) };
    if e.get(h) != Some(&e_h) || e.get(h + 1) != Some(&e_h1) {
        return None;
    }
    let after = || (h + 1..=(h + SPIKE_REACH).min(steps.len().saturating_sub(1))).any(within);
    let before = || (h.saturating_sub(SPIKE_REACH)..h).any(within);
    let cuttable = (outside(&e_h1, arc_h) && after()) || (outside(&e_h, arc_h1) && before());
    cuttable.then_some((s, t))
}

/// Whether `p` lies inside `e` by more than the containment slack.
fn in_ellipse_strictly(e: &Ellipse, p: kurbo::Point) -> bool {
    ellipse_level(e, p) < 1.0 - 2.0 * CONTAIN_EPS_MM / e.a
}

/// The hulls (first, last) whose boundaries a loop's end piece lies on, for the tests of
/// [`trim_spurs`]: a tangent's own hull; both hulls through a forward arc's pose (`hulls` of
/// them in the stretch). None for a backward arc.
fn piece_hulls(seg: &Seg, tag: Tag, hulls: usize) -> Option<(usize, usize)> {
    match tag {
        Tag::Line(a) => Some((a, a)),
        Tag::Arc(_) if seg.is_reversed_arc() => None,
        Tag::Arc(k) => Some((k.saturating_sub(1), k.min(hulls.checked_sub(1)?))),
    }
}

/// The spur around backward arc `i` (see [`trim_spurs`]): pieces back to the first piece of
/// its loop, pieces on to the last, and the parameters along those two of their crossing X.
fn spur_at(
    e: &[Ellipse],
    steps: &[(f64, f64)],
    segs: &[Seg],
    tags: &[Tag],
    i: usize,
    used_until: usize,
) -> Option<(usize, usize, f64, f64)> {
    let n = segs.len();
    let Seg::Arc { dphi, .. } = segs[i] else {
        return None;
    };
    if !(dphi < 0.0 && dphi > -FRAC_PI_2) || i < used_until + 1 || i + 1 >= n {
        return None;
    }
    // Tangents crossing first (a stick-slip contact's spurs), the search ending at the first
    // crossing; where that leaves the loop, crossings with the arcs at either end too (a
    // creeping contact's), the search going on past loops that fail the tests.
    spur_search(e, steps, segs, tags, i, used_until, false)
        .or_else(|| spur_search(e, steps, segs, tags, i, used_until, true))
}

/// [`spur_at`]'s search over the pieces before and after backward arc `i`: pairs of tangents,
/// or (`arcs`) pairs with an arc at either end.
fn spur_search(
    e: &[Ellipse],
    steps: &[(f64, f64)],
    segs: &[Seg],
    tags: &[Tag],
    i: usize,
    used_until: usize,
    arcs: bool,
) -> Option<(usize, usize, f64, f64)> {
    let n = segs.len();
    let Tag::Arc(m) = tags[i] else {
        return None;
    };
    for back in 1..=SPUR_REACH.min(i - used_until) {
        let Some((lo_a, hi_a)) = piece_hulls(&segs[i - back], tags[i - back], steps.len()) else {
            continue;
        };
        for fwd in 1..=SPUR_REACH.min(n - 1 - i) {
            if back == 1 && fwd == 1 {
                // Neighbouring tangents: trim_fishtails' case.
                continue;
            }
            let lines = matches!((segs[i - back], segs[i + fwd]), (Seg::Line(..), Seg::Line(..)));
            if lines == arcs {
                continue;
            }
            let Some((lo_b, hi_b)) = piece_hulls(&segs[i + fwd], tags[i + fwd], steps.len()) else {
                continue;
            };
            let (lo, hi) = (lo_a.min(lo_b), hi_a.max(hi_b));
            let inner = (i - back + 1..i + fwd).all(|k| k == i || !segs[k].is_reversed_arc());
            let plausible = lo < m && m <= hi && inner;
            // Searching arcs, a crossing only matters to a loop that passes these tests (the
            // search goes on past any other): the sampled crossing search is skipped.
            // Searching tangents, the first crossing ends the search either way.
            if arcs && !plausible {
                continue;
            }
            let Some((s, t)) = piece_crossing(&segs[i - back], &segs[i + fwd]) else {
                continue;
            };
            if plausible && spur_is_cuttable(e, steps, segs, i, (back, fwd), (s, t), (lo, m, hi)) {
                return Some((back, fwd, s, t));
            }
            if !arcs {
                return None;
            }
        }
    }
    None
}

/// Where piece `p` crosses piece `q`: the parameters along each of the crossing nearest the
/// end of `p` (the smallest loop through the pieces between), if any. Arcs are searched for
/// sign changes of the other piece's implicit function (samples at most 0.01 rad apart, so
/// two crossings closer than that can be missed: no loop is cut there) and refined by
/// bisection.
fn piece_crossing(p: &Seg, q: &Seg) -> Option<(f64, f64)> {
    if let (Seg::Line(p0, p1), Seg::Line(q0, q1)) = (*p, *q) {
        let s = crossing(p0, p1, q0, q1)?;
        let d = q1 - q0;
        return Some((s, ((p0.lerp(p1, s) - q0).dot(d) / d.hypot2()).clamp(0.0, 1.0)));
    }
    if let (Seg::Line(..), Seg::Arc { .. }) = (*p, *q) {
        // Search along the arc, then take the crossing nearest p's end.
        return crossings_along(q, p)
            .into_iter()
            .map(|(t, s)| (s, t))
            .max_by(|a, b| a.0.total_cmp(&b.0));
    }
    crossings_along(p, q).into_iter().max_by(|a, b| a.0.total_cmp(&b.0))
}

/// Every crossing of `p` (an arc) with `q` found by [`piece_crossing`]'s search: parameters
/// along `p` and along `q`.
fn crossings_along(p: &Seg, q: &Seg) -> Vec<(f64, f64)> {
    // Signed: negative inside q's ellipse or to the left of q's line.
    let implicit = |pt: kurbo::Point| match *q {
        Seg::Line(q0, q1) => (q1 - q0).cross(pt - q0) / (q1 - q0).hypot().max(1e-300),
        Seg::Arc { e, .. } => {
            let d = pt - e.center;
            let (x, y) = (d.dot(e.u) / e.a, d.dot(e.v()) / e.b);
            x * x + y * y - 1.0
        }
    };
    // The parameter along q of a point on it, if within q.
    let along_q = |pt: kurbo::Point| match *q {
        Seg::Line(q0, q1) => {
            let d = q1 - q0;
            let t = (pt - q0).dot(d) / d.hypot2().max(1e-300);
            (-1e-9..=1.0 + 1e-9).contains(&t).then_some(t.clamp(0.0, 1.0))
        }
        Seg::Arc { e, phi0, dphi } => {
            let d = pt - e.center;
            let phi = super::trig::atan2(d.dot(e.v()) / e.b, d.dot(e.u) / e.a);
            // Turned from phi0 in the arc's direction, in [0, 2 pi); just before phi0 is its
            // start.
            let turned = ((phi - phi0) * dphi.signum()).rem_euclid(TAU);
            let turned = if TAU - turned < 1e-9 { 0.0 } else { turned };
            let t = turned / dphi.abs().max(1e-300);
            (t <= 1.0 + 1e-9).then_some(t.min(1.0))
        }
    };
    if let (Seg::Arc { e: a, .. }, Seg::Arc { e: b, .. }) = (*p, *q) {
        if a == b {
            return Vec::new();
        }
    }
    let samples = ((p.turning() / 0.01).ceil() as usize).clamp(16, 4096);
    let mut out = Vec::new();
    let mut points = p.uniform_points(samples);
    let mut prev = points.next().map_or(0.0, implicit);
    for (k, point) in (1..=samples).zip(points) {
        let (mut lo, mut hi) = ((k - 1) as f64 / samples as f64, k as f64 / samples as f64);
        let f = implicit(point);
        if (prev > 0.0) != (f > 0.0) {
            let rising = f > 0.0;
            for _ in 0..64 {
                let mid = 0.5 * (lo + hi);
                if (implicit(p.eval(mid)) > 0.0) == rising {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let s = 0.5 * (lo + hi);
            if let Some(t) = along_q(p.eval(s)) {
                out.push((s, t));
            }
        }
        prev = f;
    }
    out
}

/// Sub-wedges per forward arc of a loop, at most, in [`spur_is_cuttable`]'s fine polygon.
const MAX_FINE_WEDGES: usize = 64;

/// The containment and orientation tests of [`trim_spurs`] for the loop from X (parameter
/// `s` along `segs[i - back]`) to parameter `t` along `segs[i + fwd]`, whose backward arc
/// `segs[i]` is on `E_m`, with `lo < m <= hi` the hulls its end pieces bound.
fn spur_is_cuttable(
    e: &[Ellipse],
    steps: &[(f64, f64)],
    segs: &[Seg],
    i: usize,
    (back, fwd): (usize, usize),
    (s, t): (f64, f64),
    (lo, m, hi): (usize, usize, usize),
) -> bool {
    let Seg::Arc { e: em, .. } = segs[i] else {
        return false;
    };
    if e.get(m) != Some(&em) {
        return false;
    }
    let mut pieces = vec![segs[i - back].sub(s, 1.0)];
    pieces.extend_from_slice(&segs[i - back + 1..i + fwd]);
    pieces.push(segs[i + fwd].sub(0.0, t));
    let x = pieces[0].start();
    // Positively oriented (shoelace area of the pieces, arcs sampled, relative to X so that
    // a thin loop far from the origin keeps its digits).
    let mut pts = vec![kurbo::Vec2::ZERO];
    for seg in &pieces {
        pts.extend((1..=8).map(|k| seg.eval(k as f64 / 8.0) - x));
    }
    pts.pop();
    let area: f64 = (0..pts.len()).map(|k| pts[k].cross(pts[(k + 1) % pts.len()])).sum();
    if area <= 0.0 {
        return false;
    }
    // One tangent wedge per forward arc first; where the loop is thinner than those stick out
    // of their arcs (a creeping contact's: a wedge over 0.024 rad of a 0.614 mm circle sticks
    // out 44 nm, the loop is 70 nm thick), wedges that stick out at most a quarter of the
    // containment slack.
    [false, true].into_iter().any(|fine| {
        loop_polygon(&pieces, back, fine).is_some_and(|(corners, edges)| {
            polygon_is_cuttable(e, steps, &em, &corners, &edges, (lo, m, hi))
        })
    })
}

/// A loop's enclosing polygon: its corners and the loop's boundary as segments.
type LoopPolygon = (Vec<Point>, Vec<(Point, Point)>);

/// A polygon around the loop made of `pieces` (`pieces[backward]` the backward arc, taken as
/// its chord): its corners, and the pieces of the loop's boundary other than the backward
/// arc as segments (forward arcs as chords and tangent wedges: one wedge per arc, or with
/// `fine` as many as keep each within a quarter of [`CONTAIN_EPS_MM`] of its arc). None where
/// the wedges would not do (an arc turning a quarter turn, or needing too many).
fn loop_polygon(pieces: &[Seg], backward: usize, fine: bool) -> Option<LoopPolygon> {
    let mut corners = Vec::new();
    let mut edges = Vec::new();
    for (k, seg) in pieces.iter().enumerate() {
        match *seg {
            Seg::Line(p, q) => {
                corners.push(p);
                edges.push((p, q));
            }
            Seg::Arc { .. } if k == backward => corners.push(seg.start()),
            Seg::Arc { e: ek, .. } => {
                let beta = seg.turning();
                let rho = ek.a * ek.a / ek.b;
                if rho * beta * beta / 8.0 <= NEGLIGIBLE_CAP_MM {
                    // A cap this thin left out of the polygon is a sliver no one sees.
                    corners.push(seg.start());
                    edges.push((seg.start(), seg.end()));
                    continue;
                }
                let wedges = if fine {
                    // A wedge over a turn b sticks out of its arc by at most rho b^2 / 8.
                    let most = (2.0 * CONTAIN_EPS_MM / rho).sqrt();
                    let count = (beta / most).ceil() as usize;
                    if count > MAX_FINE_WEDGES {
                        return None;
                    }
                    count.max(1)
                } else {
                    1
                };
                if beta / wedges as f64 >= FRAC_PI_2 {
                    return None;
                }
                for w in 0..wedges {
                    let sub = seg.sub(w as f64 / wedges as f64, (w + 1) as f64 / wedges as f64);
                    let (s0, s1) = (sub.start(), sub.end());
                    let (d0, d1) = (sub.deriv(0.0), sub.deriv(1.0));
                    let apex = s0 + d0 * line_crossing(s0, d0, s1, d1)?;
                    corners.extend([s0, apex]);
                    edges.extend([(s0, apex), (apex, s1), (s0, s1)]);
                }
            }
        }
    }
    Some((corners, edges))
}

/// Whether the polygon with `corners` (and loop boundary `edges`) passes the tests of
/// [`trim_spurs`]: no edge enters `E_m`, and every triangle of a fan over the corners (whose
/// union covers the polygon), from some corner, lies in a hull before pose m and in one from
/// pose m on.
fn polygon_is_cuttable(
    e: &[Ellipse],
    steps: &[(f64, f64)],
    em: &Ellipse,
    corners: &[Point],
    edges: &[(Point, Point)],
    (lo, m, hi): (usize, usize, usize),
) -> bool {
    let within = |tri: [Point; 3], hulls: std::ops::Range<usize>| {
        hulls.into_iter().any(|k| tri.iter().all(|&p| in_hull(e, steps, k, p)))
    };
    let r = corners.len();
    let fan_fits = |base: usize| {
        (1..r - 1).all(|j| {
            let tri = [corners[base], corners[(base + j) % r], corners[(base + j + 1) % r]];
            within(tri, lo..m) && within(tri, m..hi + 1)
        })
    };
    r >= 3 && edges.iter().all(|&(p, q)| !enters(em, p, q)) && (0..r).any(fan_fits)
}

/// Sagitta of a joining arc below which [`spur_is_cuttable`] takes its chord, mm.
const NEGLIGIBLE_CAP_MM: f64 = 1e-5;

/// Parameter t along p + t d where it meets the line q + s f (None if parallel).
fn line_crossing(p: kurbo::Point, d: kurbo::Vec2, q: kurbo::Point, f: kurbo::Vec2) -> Option<f64> {
    let denom = d.cross(f);
    if denom.abs() <= 1e-300 {
        return None;
    }
    Some((q - p).cross(f) / denom)
}

/// Slack of the containment tests, mm: far below any tolerance (a sliver this thin left with
/// winding 0 is no hole anyone or the checker sees), above rounding and the tangent wedges
/// of the tiny joining arcs (a wedge sticks out of its ellipse by about rho beta^2 / 8).
const CONTAIN_EPS_MM: f64 = 1e-6;

/// Whether `p` lies in the hull of poses i, i+1 (their ellipses and the quadrilateral of the
/// four tangent points, which together make up the hull).
fn in_hull(e: &[Ellipse], steps: &[(f64, f64)], i: usize, p: kurbo::Point) -> bool {
    in_hull_all(e, steps, i, &[p])
}

/// Whether every point of `pts` lies in hull `i` ([`in_hull`]), its tangent points computed
/// once.
fn in_hull_all(e: &[Ellipse], steps: &[(f64, f64)], i: usize, pts: &[Point]) -> bool {
    let (Some(ea), Some(eb), Some(&(right, left))) = (e.get(i), e.get(i + 1), steps.get(i)) else {
        return false;
    };
    // The tangent points only once some point is outside both ellipses (most single points
    // tested are inside one).
    let mut quad: Option<([Point; 4], [f64; 4])> = None;
    pts.iter().all(|&p| {
        if in_ellipse(ea, p) || in_ellipse(eb, p) {
            return true;
        }
        let (quad, scale) = quad.get_or_insert_with(|| {
            let (nr, nl) = (super::ellipse::normal(right), super::ellipse::normal(left));
            let quad = [
                ea.support_point(nr),
                eb.support_point(nr),
                eb.support_point(nl),
                ea.support_point(nl),
            ];
            (quad, std::array::from_fn(|k| (quad[(k + 1) % 4] - quad[k]).hypot()))
        });
        // Inside every tangent line and every cap chord, whichever way the quad is oriented.
        let sides: [f64; 4] =
            std::array::from_fn(|k| (quad[(k + 1) % 4] - quad[k]).cross(p - quad[k]));
        let pos = (0..4).all(|k| sides[k] >= -CONTAIN_EPS_MM * scale[k]);
        let neg = (0..4).all(|k| sides[k] <= CONTAIN_EPS_MM * scale[k]);
        pos || neg
    })
}

fn in_ellipse(e: &Ellipse, p: kurbo::Point) -> bool {
    ellipse_level(e, p) <= 1.0 + 2.0 * CONTAIN_EPS_MM / e.a
}

/// `(x/a)^2 + (y/b)^2` of `p` in `e`'s axes: 1 on its boundary.
fn ellipse_level(e: &Ellipse, p: kurbo::Point) -> f64 {
    let d = p - e.center;
    let (x, y) = (d.dot(e.u) / e.a, d.dot(e.v()) / e.b);
    x * x + y * y
}

/// Whether the segment p-q enters the interior of `e` (touching its boundary does not count).
fn enters(e: &Ellipse, p: kurbo::Point, q: kurbo::Point) -> bool {
    // In the ellipse's frame scaled to the unit circle: distance from the origin to the segment.
    let to_unit = |r: kurbo::Point| {
        let d = r - e.center;
        kurbo::Vec2::new(d.dot(e.u) / e.a, d.dot(e.v()) / e.b)
    };
    let (u0, u1) = (to_unit(p), to_unit(q));
    let d = u1 - u0;
    let t = if d.hypot2() > 0.0 { (-u0.dot(d) / d.hypot2()).clamp(0.0, 1.0) } else { 0.0 };
    (u0 + d * t).hypot() < 1.0 - CONTAIN_EPS_MM / e.b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joining_sweeps_straight_motion_are_zero() {
        // Motion along +x twice: right = -pi/2, left = pi/2.
        let s = (-FRAC_PI_2, FRAC_PI_2);
        let (r, l) = joining_sweeps(s, s);
        assert!(r.abs() < 1e-15 && l.abs() < 1e-15);
    }

    #[test]
    fn joining_sweeps_turn_back_sum_to_zero() {
        // +x then -x: right goes -pi/2 -> pi/2; the two arcs must cancel (front + back = 2 pi).
        let (r, l) = joining_sweeps((-FRAC_PI_2, FRAC_PI_2), (FRAC_PI_2, -FRAC_PI_2));
        assert!((r + l).abs() < 1e-12, "{r} {l}");
        assert!((r.abs() - std::f64::consts::PI).abs() < 1e-12);
    }

    /// Poses (t_s, stamp, centre, radii, angle) of perfect_freehand_corners.json stroke 0
    /// bristle 0, mm and rad.
    type Row = (f64, u32, [f64; 2], [f64; 2], f64);

    /// Stamps 275-281: five steps of 1.5 micrometres turning by up to 0.05 rad, then the
    /// U-turn. At stamp 276 the fishtail's tangents (1.5 micrometres) do not cross: its
    /// backward arc (30 micrometres) ran between the forward arcs of stamps 275 and 277, 70 nm
    /// from each, and the checker's flattening (tol / 50) read winding -1 there.
    const CREEP_THEN_U_TURN: [Row; 7] = [
        (0.366822101587341, 275, [42.13503926722923, 33.28105617786766], [R, R], 2.285581545811871),
        (
            0.3751554349206744,
            276,
            [42.13622076772229, 33.28029336262236],
            [R, R],
            2.286851809262195,
        ),
        (
            0.38348876825400774,
            277,
            [42.13743708165691, 33.27942163617102],
            [R, R],
            2.2879822700880386,
        ),
        (
            0.3918221015873411,
            278,
            [42.13876739595056, 33.27848907695269],
            [R, R],
            2.2892682627572714,
        ),
        (
            0.40015543492067446,
            279,
            [42.14009013328203, 33.2776072188327],
            [R, R],
            2.2906452023999124,
        ),
        (
            0.4084887682540078,
            280,
            [42.141326395127265, 33.27683843928576],
            [R, R],
            2.292047560752698,
        ),
        (
            0.4125532646071991,
            281,
            [42.058013169446994, 33.38127770122196],
            [R, R],
            2.308869835598807,
        ),
    ];

    /// Stamps 998-1004 of the same bristle: a U-turn almost exactly onto itself.
    const U_TURN: [Row; 7] = [
        (
            0.6513164669495576,
            998,
            [80.45955599255271, 4.588831893544465],
            [R, R],
            2.3353837565013356,
        ),
        (
            0.6518725807734588,
            999,
            [80.61750537890579, 4.446330001627755],
            [R, R],
            2.3544234307562073,
        ),
        (0.65785776981441, 1000, [80.7673490589969, 4.318631883681188], [R, R], 2.376986047734207),
        (0.6632543446192722, 1001, [80.845015817532, 4.263406110886402], [R, R], 2.410842415451358),
        (
            0.6650948060611117,
            1002,
            [80.83972427129135, 4.280939310234598],
            [R, R],
            2.442822037690343,
        ),
        (
            0.6665111615029979,
            1003,
            [80.70006767084885, 4.411203312785866],
            [R, R],
            2.467524955875148,
        ),
        (
            0.6678021402750547,
            1004,
            [80.54862619749355, 4.544782552638539],
            [R, R],
            2.490003095034474,
        ),
    ];

    /// The bristle's contact radius, mm (round contacts).
    const R: f64 = 0.6141219703577347;

    fn contacts(rows: &[Row]) -> crate::stroke::BristleContacts {
        let run = rows
            .iter()
            .map(|&(t_s, stamp, center_mm, radii_mm, angle_rad)| crate::stroke::ContactPose {
                t_s,
                stamp,
                center_mm,
                radii_mm,
                angle_rad,
            })
            .collect();
        crate::stroke::BristleContacts { id: 0, diameter_mm: 2.0 * R, runs: vec![run] }
    }

    #[test]
    fn creeping_fishtail_is_cut_where_the_neighbouring_arcs_cross() {
        let c = contacts(&CREEP_THEN_U_TURN[..3]);
        let e = crate::vector::hull::run_ellipses(&c.runs[0]);
        let chains = run_chains(&e, 0.01);
        assert_eq!(chains.len(), 1);
        let segs = &chains[0].segs;
        assert!(segs.iter().all(|s| !s.is_reversed_arc()), "{segs:?}");
    }

    #[test]
    fn creep_and_u_turns_have_no_negative_winding() {
        use crate::vector::check::{compare, Resolution};
        let tol = 0.01;
        for rows in [&CREEP_THEN_U_TURN[..3], &CREEP_THEN_U_TURN[..], &U_TURN[..]] {
            let c = contacts(rows);
            let Some(sweep) = crate::vector::sweep_bristle(&c, tol) else {
                panic!("no sweep");
            };
            let reference = crate::vector::hull_union_path(&c);
            let cmp = compare(&sweep.path, &reference, Resolution::for_tolerance(tol));
            let stamp = rows[0].1;
            assert!(cmp.min_winding >= 0, "from stamp {stamp}: {cmp:?}");
            assert!(cmp.hausdorff_mm <= 2.0 * tol, "from stamp {stamp}: {cmp:?}");
            assert!(cmp.area_error_mm() <= tol, "from stamp {stamp}: {cmp:?}");
        }
    }
}
