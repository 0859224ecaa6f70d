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

use super::ellipse::{wrap_pi, Ellipse, Seg};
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
                        outline(&ellipses[stretch_start..], &stretch, &mut chains);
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
                    outline(&ellipses[stretch_start..], &stretch, &mut chains);
                    stretch.clear();
                }
                if !contained_elsewhere(&steps, i) {
                    chains.push(Chain { segs: hull_chain(a, b, other), hull_fallback: true });
                }
            }
        }
    }
    if !stretch.is_empty() {
        outline(&ellipses[stretch_start..], &stretch, &mut chains);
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
    let (theta0, sweep) = match join(prev, next) {
        Join::Through { right, left } if right < left => (prev.0, right),
        Join::Through { left, .. } => (next.1, left),
        Join::Split { front, back } if front < back => (prev.0, front),
        Join::Split { back, .. } => (next.1, back),
    };
    if sweep >= -TURN_BACK_RAD {
        return false;
    }
    // Boundaries that merely cross the arc (as neighbours' always do, at the tangents) are
    // close at a few samples only; one that runs along it is close at most of them.
    [e.get(j - 1), e.get(j + 1)].into_iter().flatten().any(|o| {
        let close = (0..=TURN_BACK_SAMPLES)
            .filter(|&k| {
                let n =
                    super::ellipse::normal(theta0 + sweep * k as f64 / TURN_BACK_SAMPLES as f64);
                ((o.center - e[j].center).dot(n) + o.radial_support(n) - e[j].radial_support(n))
                    .abs()
                    < min_gap_mm
            })
            .count();
        2 * close > TURN_BACK_SAMPLES
    })
}

/// The closed chains of poses `e[0..=steps.len()]` with tangent angles `steps`.
fn outline(e: &[Ellipse], steps: &[(f64, f64)], chains: &mut Vec<Chain>) {
    let m = steps.len();
    let joins: Vec<Join> = (1..m).map(|j| join(steps[j - 1], steps[j])).collect();
    let support = |k: usize, theta: f64| e[k].support_point(super::ellipse::normal(theta));
    // Tangent lines: R_i = 2 i (E_i to E_{i+1}), L_i = 2 i + 1 (E_{i+1} to E_i). For each, the
    // arc after it and the line that follows.
    let line = |id: usize| {
        let i = id / 2;
        if id.is_multiple_of(2) {
            Seg::Line(support(i, steps[i].0), support(i + 1, steps[i].0))
        } else {
            Seg::Line(support(i + 1, steps[i].1), support(i, steps[i].1))
        }
    };
    let after = |id: usize| -> (Seg, usize) {
        let i = id / 2;
        if id.is_multiple_of(2) {
            let j = i + 1;
            let theta = steps[i].0;
            if j == m {
                // End cap: H_{m-1}'s front arc.
                let sweep = (steps[i].1 - theta).rem_euclid(TAU);
                return (Seg::arc_by_normals(e[j], theta, sweep), 2 * i + 1);
            }
            match joins[j - 1] {
                Join::Through { right, .. } => (Seg::arc_by_normals(e[j], theta, right), 2 * j),
                Join::Split { front, .. } => (Seg::arc_by_normals(e[j], theta, front), 2 * i + 1),
            }
        } else {
            let j = i;
            let theta = steps[i].1;
            if j == 0 {
                // Start cap: H_0's back arc.
                let sweep = (steps[0].0 - theta).rem_euclid(TAU);
                return (Seg::arc_by_normals(e[0], theta, sweep), 0);
            }
            match joins[j - 1] {
                Join::Through { left, .. } => {
                    (Seg::arc_by_normals(e[j], theta, left), 2 * (j - 1) + 1)
                }
                Join::Split { back, .. } => (Seg::arc_by_normals(e[j], theta, back), 2 * j),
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
        let mut segs = Vec::new();
        let mut tags = Vec::new();
        let mut id = first;
        while !visited[id] {
            visited[id] = true;
            segs.push(line(id));
            tags.push(Tag::Line(id / 2));
            let (arc, next) = after(id);
            segs.push(arc);
            tags.push(Tag::Arc(arc_pose(id)));
            id = next;
        }
        // End on the first line, so that the arc closing the loop sits between two lines
        // where the fishtail trimming sees it.
        segs.rotate_left(1);
        tags.rotate_left(1);
        trim_fishtails(&mut segs, &mut tags);
        trim_spurs(e, steps, &mut segs, &mut tags);
        chains.push(Chain { segs, hull_fallback: false });
    }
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

/// Pieces searched before and after a backward arc for crossing tangents.
const SPUR_REACH: usize = 4;

/// Removes the backward loops that [`trim_fishtails`] leaves because the tangents next to the
/// backward arc do not cross each other but cross further along: on the inner side of a turn
/// that comes after a short step (stick-slip contacts: a few short steps, then a long one),
/// the tangent after the backward arc of `E_m` crosses the tangent before the previous one.
/// The loop X, ..., arc, ..., X is cut out when it is positively oriented, lies in the two
/// hulls `H_a`, `H_b` whose tangents cross at X and outside `E_m`, with `E_m` an inner pose of
/// `H_a .. H_b`: then every point x of the loop has winding at least 2 (if all hulls from
/// `H_a` to `H_b` contain x, their block counts `b - a + 1` hulls and at most `b - a - 1`
/// ellipses, `E_m` not being one; otherwise `H_a` and `H_b` are in different blocks, each
/// counting at least 1), and cutting it leaves winding at least 1: the fishtail argument over
/// more than one pose. Containment is tested on a polygon enclosing the loop (forward arcs
/// replaced by their tangent wedges, the backward arc by its chord, which the loop lies
/// outside of), whose corners must lie in both (convex) hulls.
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
        let found = spur_at(e, steps, segs, tags, i, used_until);
        let Some((back, fwd, x)) = found else {
            i += 1;
            continue;
        };
        let (Seg::Line(p0, _), Seg::Line(_, q1)) = (segs[i - back], segs[i + fwd]) else {
            i += 1;
            continue;
        };
        replaced[i - back] = Some(Seg::Line(p0, x));
        for k in keep.iter_mut().take(i + fwd).skip(i - back + 1) {
            *k = false;
        }
        replaced[i + fwd] = Some(Seg::Line(x, q1));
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

/// The spur around backward arc `i` (see [`trim_spurs`]): pieces back to the incoming tangent,
/// pieces on to the outgoing one, and their crossing X.
fn spur_at(
    e: &[Ellipse],
    steps: &[(f64, f64)],
    segs: &[Seg],
    tags: &[Tag],
    i: usize,
    used_until: usize,
) -> Option<(usize, usize, kurbo::Point)> {
    let n = segs.len();
    let Seg::Arc { dphi, .. } = segs[i] else {
        return None;
    };
    let Tag::Arc(m) = tags[i] else {
        return None;
    };
    if !(dphi < 0.0 && dphi > -FRAC_PI_2) || i < used_until + 1 || i + 1 >= n {
        return None;
    }
    for back in 1..=SPUR_REACH.min(i - used_until) {
        let (Seg::Line(p0, p1), Tag::Line(a)) = (segs[i - back], tags[i - back]) else {
            continue;
        };
        for fwd in 1..=SPUR_REACH.min(n - 1 - i) {
            let (Seg::Line(q0, q1), Tag::Line(b)) = (segs[i + fwd], tags[i + fwd]) else {
                continue;
            };
            if back == 1 && fwd == 1 {
                // Neighbouring tangents: trim_fishtails' case.
                continue;
            }
            let Some(s) = crossing(p0, p1, q0, q1) else {
                continue;
            };
            let x = p0.lerp(p1, s);
            let (lo, hi) = (a.min(b), a.max(b));
            let inner = (i - back + 1..i + fwd).all(|k| k == i || !segs[k].is_reversed_arc());
            if lo < m && m <= hi && inner && spur_is_cuttable(e, steps, segs, i, back, fwd, x, a, b)
            {
                return Some((back, fwd, x));
            }
            return None;
        }
    }
    None
}

/// The containment and orientation tests of [`trim_spurs`] for the loop from X along
/// `segs[i - back]` to `segs[i + fwd]` back to X.
#[allow(clippy::too_many_arguments)]
fn spur_is_cuttable(
    e: &[Ellipse],
    steps: &[(f64, f64)],
    segs: &[Seg],
    i: usize,
    back: usize,
    fwd: usize,
    x: kurbo::Point,
    a: usize,
    b: usize,
) -> bool {
    let Seg::Arc { e: em, .. } = segs[i] else {
        return false;
    };
    let Some(m) = (a.min(b) + 1..=a.max(b)).find(|&k| e.get(k) == Some(&em)) else {
        return false;
    };
    // Corners of a polygon around the loop, and the pieces of the loop's boundary other than
    // the backward arc, as segments (forward arcs as their chord and tangent wedge).
    let mut corners = vec![x];
    let mut edges: Vec<(kurbo::Point, kurbo::Point)> = Vec::new();
    let mut prev = x;
    for (k, seg) in segs.iter().enumerate().take(i + fwd + 1).skip(i - back) {
        let end = if k == i + fwd { x } else { seg.end() };
        match *seg {
            Seg::Line(..) => {
                if k != i - back {
                    corners.push(seg.start());
                }
                edges.push((prev, end));
            }
            Seg::Arc { .. } if k == i => {
                corners.push(seg.start());
            }
            Seg::Arc { e: ek, .. } => {
                let beta = seg.turning();
                if ek.a * ek.a / ek.b * beta * beta / 8.0 <= NEGLIGIBLE_CAP_MM {
                    // A cap this thin left out of the polygon is a sliver no one sees.
                    corners.push(seg.start());
                    edges.push((seg.start(), seg.end()));
                    prev = end;
                    continue;
                }
                // The tangent wedge of a forward arc turning less than a quarter turn.
                if beta >= FRAC_PI_2 {
                    return false;
                }
                let (s0, s1) = (seg.start(), seg.end());
                let (d0, d1) = (seg.deriv(0.0), seg.deriv(1.0));
                let Some(t) = line_crossing(s0, d0, s1, d1) else {
                    return false;
                };
                let w = s0 + d0 * t;
                corners.extend([s0, w]);
                edges.extend([(s0, w), (w, s1), (s0, s1)]);
            }
        }
        prev = end;
    }
    // Positively oriented (shoelace area of the pieces, arcs sampled).
    let mut pts = vec![x];
    for seg in &segs[i - back..=i + fwd] {
        pts.extend((1..=8).map(|t| seg.eval(t as f64 / 8.0)));
    }
    pts.pop();
    let area: f64 =
        (0..pts.len()).map(|k| pts[k].to_vec2().cross(pts[(k + 1) % pts.len()].to_vec2())).sum();
    if area <= 0.0 {
        return false;
    }
    // Every triangle of a fan over the corners (whose union covers the polygon) in a hull
    // before pose m and in one from pose m on, from some corner.
    let (lo, hi) = (a.min(b), a.max(b));
    let within = |tri: [kurbo::Point; 3], hulls: std::ops::Range<usize>| {
        hulls.into_iter().any(|k| tri.iter().all(|&p| in_hull(e, steps, k, p)))
    };
    let r = corners.len();
    let fan_fits = |base: usize| {
        (1..r - 1).all(|j| {
            let tri = [corners[base], corners[(base + j) % r], corners[(base + j + 1) % r]];
            within(tri, lo..m) && within(tri, m..hi + 1)
        })
    };
    edges.iter().all(|&(p, q)| !enters(&em, p, q)) && (0..r).any(fan_fits)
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
    let (Some(ea), Some(eb), Some(&(right, left))) = (e.get(i), e.get(i + 1), steps.get(i)) else {
        return false;
    };
    if in_ellipse(ea, p) || in_ellipse(eb, p) {
        return true;
    }
    let (nr, nl) = (super::ellipse::normal(right), super::ellipse::normal(left));
    let quad =
        [ea.support_point(nr), eb.support_point(nr), eb.support_point(nl), ea.support_point(nl)];
    // Inside every tangent line and every cap chord, whichever way the quad is oriented.
    let sides: Vec<f64> =
        (0..4).map(|k| (quad[(k + 1) % 4] - quad[k]).cross(p - quad[k])).collect();
    let scale: Vec<f64> = (0..4).map(|k| (quad[(k + 1) % 4] - quad[k]).hypot()).collect();
    let pos = (0..4).all(|k| sides[k] >= -CONTAIN_EPS_MM * scale[k]);
    let neg = (0..4).all(|k| sides[k] <= CONTAIN_EPS_MM * scale[k]);
    pos || neg
}

fn in_ellipse(e: &Ellipse, p: kurbo::Point) -> bool {
    let d = p - e.center;
    let (x, y) = (d.dot(e.u) / e.a, d.dot(e.v()) / e.b);
    x * x + y * y <= 1.0 + 2.0 * CONTAIN_EPS_MM / e.a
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
}
