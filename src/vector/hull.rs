//! The exact hull of two consecutive contact ellipses, from the support function
//! `max(h_A, h_B)` (SPEC.md 9), and the union of such hulls: the exact reference and fallback.
//!
//! The hull's boundary, by increasing normal angle, is arcs of A where `h_A > h_B`, arcs of B
//! where `h_B > h_A`, and common tangents at the roots of `f = h_B - h_A` (0, 2 or 4 of them).

use std::f64::consts::TAU;

use kurbo::BezPath;

use super::ellipse::{append_chain, normal, Ellipse, Seg};
use crate::stroke::BristleContacts;

/// Normal angles sampled to bracket the roots of `h_B - h_A`. Two roots closer than the spacing
/// can be missed only where `h_B - h_A` stays within about `a * (TAU / N)^2 / 8` of zero, far
/// below any tolerance we offer for bristle-sized ellipses.
const ROOT_SAMPLES: usize = 64;
// `pair_hull` notes the sign changes between samples in the bits of a u64.
const _: () = assert!(ROOT_SAMPLES <= 64);

/// Arc accuracy of the reference path, mm.
pub const REFERENCE_ACCURACY_MM: f64 = 1e-5;

/// How the hull of two ellipses A (earlier) and B (later) is bounded.
#[derive(Debug, Clone, PartialEq)]
pub enum PairHull {
    /// One contains the other (`b_outer`: B is the outer one): no common tangents.
    Contained { b_outer: bool },
    /// Two tangents: `right` where `h_B - h_A` turns positive (B's front arc starts), `left`
    /// where it turns negative. The motion's advancing side is B's arc from `right` to `left`.
    Regular { right: f64, left: f64 },
    /// Four or more tangents (a turning flat ellipse): boundary from the sorted roots.
    /// Each root is (theta, rising) with rising = `h_B - h_A` turns positive there.
    General(Vec<(f64, bool)>),
}

/// `h_B(n) - h_A(n)` with the centres taken relative to each other, so that strokes far from
/// the origin keep their digits.
fn gap_at(a: &Ellipse, b: &Ellipse, n: kurbo::Vec2) -> f64 {
    (b.center - a.center).dot(n) + b.radial_support(n) - a.radial_support(n)
}

/// The sample normals, computed once.
fn sample_normals() -> &'static [kurbo::Vec2; ROOT_SAMPLES] {
    static NORMALS: std::sync::OnceLock<[kurbo::Vec2; ROOT_SAMPLES]> = std::sync::OnceLock::new();
    NORMALS.get_or_init(|| std::array::from_fn(|k| normal(TAU * k as f64 / ROOT_SAMPLES as f64)))
}

/// d gap / d theta = (p_B - p_A) . n'(theta), with p the support points, at the normal `n`
/// of theta and its derivative `dn`.
fn gap_slope_at(a: &Ellipse, b: &Ellipse, n: kurbo::Vec2, dn: kurbo::Vec2) -> f64 {
    let offset = |e: &Ellipse| e.support_point(n) - e.center;
    ((b.center - a.center) + offset(b) - offset(a)).dot(dn)
}

/// The root of `gap` in [lo, hi] where it turns positive (`rising`) or non-positive, by
/// safeguarded Newton from the secant of the samples `f_lo`, `f_hi` (of opposite signs, or
/// stand-ins of the same signs) at the ends.
fn refine_root(
    a: &Ellipse,
    b: &Ellipse,
    (mut lo, mut hi): (f64, f64),
    (f_lo, f_hi): (f64, f64),
    rising: bool,
) -> f64 {
    // The secant's root lies in the bracket; a midpoint start took a Newton step or two more.
    let w = f_lo / (f_lo - f_hi);
    let mut x = if w > 0.0 && w < 1.0 { lo + (hi - lo) * w } else { 0.5 * (lo + hi) };
    // A few ulps of the supports' size, mm.
    let noise = 8.0 * f64::EPSILON * (a.a.max(b.a) + (b.center - a.center).hypot());
    for _ in 0..60 {
        // The gap and its slope at one normal.
        let n = normal(x);
        let f = gap_at(a, b, n);
        if f.abs() <= noise {
            // Within the gap's own rounding of zero: further steps only follow that noise
            // (where the contacts barely differ, the slope is small and they wandered on, by
            // more than 1e-14, until the bracket had been halved that far).
            return x;
        }
        if (f <= 0.0) == rising {
            lo = x;
        } else {
            hi = x;
        }
        // n turned a quarter: the normal of x + pi/2 without another sine and cosine.
        let slope = gap_slope_at(a, b, n, kurbo::Vec2::new(-n.y, n.x));
        let newton = x - f / slope;
        let next =
            if slope != 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        if (next - x).abs() < 1e-14 || hi - lo < 1e-14 {
            return next;
        }
        x = next;
    }
    x
}

/// Classifies the hull of `a` then `b`.
pub fn pair_hull(a: &Ellipse, b: &Ellipse) -> PairHull {
    let d = b.center - a.center;
    let scale = a.a.max(b.a) + d.hypot();
    // Only the samples' signs matter below (and whether any is far from zero). The radial
    // supports are |M^T n| with M = [a u, b v], so they differ by at most |M_B - M_A| (the
    // Frobenius norm bounds the operator norm): where the centres' offset `d.n` exceeds that
    // by a margin well above the rounding of `gap_at` (and of the identity test's 1e-12
    // scale), `gap_at` has the sign of `d.n` and is far from zero, and its two square roots
    // are not needed. Moving contacts skip most samples; the signs are exactly `gap_at`'s.
    let shape_change =
        ((b.u * b.a - a.u * a.a).hypot2() + (b.v() * b.b - a.v() * a.b).hypot2()).sqrt();
    let settled = shape_change * (1.0 + 1e-9) + 4e-12 * scale;
    let mut f = [0.0; ROOT_SAMPLES];
    let mut far = false;
    // Samples within rounding of zero take the sign of the larger neighbour side; counting
    // them as positive keeps the bracket logic simple and only affects tangencies. Bit k of
    // `changes`: the sign changes from sample k to sample k + 1 (around the circle), noted as
    // the samples come rather than in a second pass over them.
    let mut changes = 0u64;
    let mut prev_positive = false;
    for (k, (fk, n)) in f.iter_mut().zip(sample_normals()).enumerate() {
        let along = d.dot(*n);
        if along.abs() > settled {
            *fk = along;
            far = true;
        } else {
            *fk = gap_at(a, b, *n);
        }
        let positive = *fk > 0.0;
        if k > 0 && positive != prev_positive {
            changes |= 1 << (k - 1);
        }
        prev_positive = positive;
    }
    if prev_positive != (f[0] > 0.0) {
        changes |= 1 << (ROOT_SAMPLES - 1);
    }
    if !far && f.iter().fold(0.0f64, |m, v| m.max(v.abs())) <= 1e-12 * scale {
        // The same ellipse twice.
        return PairHull::Contained { b_outer: true };
    }
    // Two roots in place, more (a turning flat ellipse) in a vector: a regular step, nearly
    // every one, allocates nothing.
    let mut two = [(0.0, false); 2];
    let mut count = 0;
    let mut more: Vec<(f64, bool)> = Vec::new();
    let mut left = changes;
    while left != 0 {
        // In increasing k, as a pass over the samples finds them.
        let k = left.trailing_zeros() as usize;
        left &= left - 1;
        let k1 = (k + 1) % ROOT_SAMPLES;
        let lo = TAU * k as f64 / ROOT_SAMPLES as f64;
        let hi = lo + TAU / ROOT_SAMPLES as f64;
        let rising = f[k1] > 0.0;
        let root = (refine_root(a, b, (lo, hi), (f[k], f[k1]), rising), rising);
        if count < 2 {
            two[count] = root;
        } else {
            if more.is_empty() {
                more.extend_from_slice(&two);
            }
            more.push(root);
        }
        count += 1;
    }
    match count {
        0 => PairHull::Contained { b_outer: f[0] > 0.0 },
        2 => {
            let (r, l) = if two[0].1 { (two[0].0, two[1].0) } else { (two[1].0, two[0].0) };
            PairHull::Regular { right: r, left: l }
        }
        // (Sign changes around the circle come in pairs: never 1 or 3.)
        1 => PairHull::General(two[..1].to_vec()),
        _ => PairHull::General(more),
    }
}

/// The hull's boundary as a closed, positively oriented chain.
pub fn hull_chain(a: &Ellipse, b: &Ellipse, hull: &PairHull) -> Vec<Seg> {
    let roots: Vec<(f64, bool)> = match hull {
        PairHull::Contained { b_outer } => {
            let e = if *b_outer { *b } else { *a };
            return vec![Seg::arc_by_normals(e, 0.0, TAU)];
        }
        PairHull::Regular { right, left } => vec![(*right, true), (*left, false)],
        PairHull::General(roots) => roots.clone(),
    };
    let mut chain = Vec::with_capacity(2 * roots.len());
    for (i, &(theta, rising)) in roots.iter().enumerate() {
        let n = normal(theta);
        let (from, to) = if rising { (a, b) } else { (b, a) };
        chain.push(Seg::Line(from.support_point(n), to.support_point(n)));
        let next = roots[(i + 1) % roots.len()].0;
        let sweep = (next - theta).rem_euclid(TAU);
        chain.push(Seg::arc_by_normals(*to, theta, sweep));
    }
    chain
}

/// Poses of a run as ellipses (poses with non-finite numbers dropped).
pub fn run_ellipses(run: &[crate::stroke::ContactPose]) -> Vec<Ellipse> {
    run.iter().filter_map(Ellipse::from_pose).collect()
}

/// The ellipses of a run without those within `slack_mm` (Hausdorff) of the last one kept;
/// the first and the last are always kept. The sweep of what is left lies within `slack_mm`
/// of the sweep of all: a dropped pose and the hulls through it lie within `slack_mm` of the
/// kept pose before it and the hull from that pose to the next kept one, and back.
pub fn thin_ellipses(ellipses: &[Ellipse], slack_mm: f64) -> Vec<Ellipse> {
    let Some((last, rest)) = ellipses.split_last() else {
        return Vec::new();
    };
    if slack_mm.is_nan() || slack_mm <= 0.0 {
        return ellipses.to_vec();
    }
    let mut kept: Vec<Ellipse> = Vec::with_capacity(ellipses.len());
    for e in rest {
        match kept.last() {
            Some(k) if hausdorff_bound(k, e) <= slack_mm => {}
            _ => kept.push(*e),
        }
    }
    if kept.last().is_some_and(|k| hausdorff_bound(k, last) == 0.0) {
        kept.pop();
    }
    kept.push(*last);
    kept
}

/// An upper bound on the Hausdorff distance between two ellipses: the largest difference of
/// their support functions, at most the centres' distance plus the radii's changes plus
/// `(a - b)` times the turn of the major axis (the support function's largest derivative in
/// the angle).
fn hausdorff_bound(p: &Ellipse, q: &Ellipse) -> f64 {
    let turn = super::trig::atan2(p.u.cross(q.u), p.u.dot(q.u));
    // An ellipse turned by half a turn is the same ellipse.
    let turn = turn.abs().min(std::f64::consts::PI - turn.abs());
    (q.center - p.center).hypot()
        + (q.a - p.a).abs()
        + (q.b - p.b).abs()
        + (p.a - p.b).max(q.a - q.b).max(0.0) * turn
}

/// Closed, positively oriented chains whose nonzero union is the exact sweep of one run: the
/// hull of every consecutive pair (the single ellipse for a one-pose run).
pub fn run_hull_chains(ellipses: &[Ellipse]) -> Vec<Vec<Seg>> {
    match ellipses {
        [] => Vec::new(),
        [e] => vec![vec![Seg::arc_by_normals(*e, 0.0, TAU)]],
        _ => ellipses
            .windows(2)
            .map(|w| hull_chain(&w[0], &w[1], &pair_hull(&w[0], &w[1])))
            .collect(),
    }
}

/// The exact reference (and last-resort fallback): positively oriented hulls of consecutive
/// poses of every run, arcs as cubics within `accuracy_mm`.
pub fn hull_union_path_with(contacts: &BristleContacts, accuracy_mm: f64) -> BezPath {
    let mut path = BezPath::new();
    for run in &contacts.runs {
        for chain in run_hull_chains(&run_ellipses(run)) {
            append_chain(&chain, &mut path, accuracy_mm);
        }
    }
    path
}

/// [`hull_union_path_with`] at [`REFERENCE_ACCURACY_MM`].
pub fn hull_union_path(contacts: &BristleContacts) -> BezPath {
    hull_union_path_with(contacts, REFERENCE_ACCURACY_MM)
}

/// Hull pieces of a bristle: one per consecutive pair, one per single-pose run.
pub fn hull_piece_count(contacts: &BristleContacts) -> u64 {
    contacts
        .runs
        .iter()
        .map(|r| match run_ellipses(r).len() {
            0 => 0,
            1 => 1,
            n => n as u64 - 1,
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brush::SplitMix64;
    use kurbo::{Point, Shape, Vec2};

    fn circle(x: f64, y: f64, r: f64) -> Ellipse {
        Ellipse { center: Point::new(x, y), u: Vec2::new(1.0, 0.0), a: r, b: r }
    }

    #[test]
    fn thinning_drops_creeping_poses_and_keeps_the_ends() {
        // A contact creeping 0.4 micrometres per pose, then moving on.
        let mut run: Vec<Ellipse> = (0..6).map(|k| circle(0.0004 * k as f64, 0.0, 0.6)).collect();
        run.extend((1..4).map(|k| circle(0.002 + 0.2 * k as f64, 0.0, 0.6)));
        let thin = thin_ellipses(&run, 0.0025);
        // Poses 1-5 lie within 2.5 micrometres of pose 0; pose 6 on is kept, the last always.
        let xs: Vec<f64> = thin.iter().map(|e| (e.center.x * 1e6).round() / 1e6).collect();
        assert_eq!(xs, vec![0.0, 0.202, 0.402, 0.602]);
        // A turning flat contact: 0.01 rad of a 0.5 x 0.1 ellipse moves its boundary 4 micrometres.
        let flat = |angle: f64| Ellipse {
            center: Point::ZERO,
            u: Vec2::new(angle.cos(), angle.sin()),
            a: 0.5,
            b: 0.1,
        };
        assert_eq!(thin_ellipses(&[flat(0.0), flat(0.01), flat(0.02)], 0.0025).len(), 3);
        // Half a turn is the same ellipse.
        assert_eq!(
            thin_ellipses(&[flat(0.0), flat(std::f64::consts::PI), flat(0.5)], 0.0025).len(),
            2
        );
        assert_eq!(thin_ellipses(&run, 0.0), run);
    }

    #[test]
    fn translated_circles_have_tangents_at_right_angles_to_motion() {
        let a = circle(0.0, 0.0, 1.0);
        let b = circle(3.0, 0.0, 1.0);
        let PairHull::Regular { right, left } = pair_hull(&a, &b) else { panic!("not regular") };
        // Motion along +x: right side normal is -y (theta = -pi/2), left +y.
        assert!((normal(right) - Vec2::new(0.0, -1.0)).hypot() < 1e-12);
        assert!((normal(left) - Vec2::new(0.0, 1.0)).hypot() < 1e-12);
        let mut path = BezPath::new();
        append_chain(&hull_chain(&a, &b, &pair_hull(&a, &b)), &mut path, 1e-7);
        // Stadium area: 2 r * d + pi r^2, positive orientation.
        let want = 2.0 * 3.0 + std::f64::consts::PI;
        assert!((path.area() - want).abs() < 1e-6, "{}", path.area());
    }

    /// The skipped samples never change a sign: on random pairs (moving, turning, growing,
    /// nearly identical), the classification equals the one from every `gap_at` sample.
    #[test]
    fn skipped_samples_keep_the_classification() {
        fn every_sample(a: &Ellipse, b: &Ellipse) -> Vec<bool> {
            sample_normals().iter().map(|n| gap_at(a, b, *n) > 0.0).collect()
        }
        let mut rng = SplitMix64::new(9);
        let mut r = || rng.next_f64();
        for case in 0..5000 {
            let (ra, rb) = (0.05 + r(), 0.05 + r());
            let angle = r() * 6.0;
            let a = Ellipse {
                center: kurbo::Point::new(r() * 100.0, r() * 100.0),
                u: kurbo::Vec2::new(angle.cos(), angle.sin()),
                a: ra.max(rb),
                b: ra.min(rb),
            };
            let step = match case % 3 {
                0 => 1e-9 * r(),
                1 => 0.01 * r(),
                _ => r(),
            };
            let turn = angle + (r() - 0.5) * step;
            let b = Ellipse {
                center: a.center + kurbo::Vec2::new(r() - 0.5, r() - 0.5) * step,
                u: kurbo::Vec2::new(turn.cos(), turn.sin()),
                a: a.a * (1.0 + (r() - 0.5) * step),
                b: a.b * (1.0 + (r() - 0.5) * step * 0.5),
            };
            let want = every_sample(&a, &b);
            let got = pair_hull(&a, &b);
            let reference = {
                // The classification as it was, from every sample.
                let f: Vec<f64> = sample_normals().iter().map(|n| gap_at(&a, &b, *n)).collect();
                let scale = a.a.max(b.a) + (b.center - a.center).hypot();
                if f.iter().fold(0.0f64, |m, v| m.max(v.abs())) <= 1e-12 * scale {
                    None
                } else {
                    Some(want.clone())
                }
            };
            match (reference, &got) {
                (None, PairHull::Contained { b_outer: true }) => {}
                (Some(signs), _) => {
                    let changes = (0..ROOT_SAMPLES)
                        .filter(|&k| signs[k] != signs[(k + 1) % ROOT_SAMPLES])
                        .count();
                    let roots = match &got {
                        PairHull::Contained { b_outer } => {
                            assert_eq!(*b_outer, signs[0]);
                            0
                        }
                        PairHull::Regular { .. } => 2,
                        PairHull::General(roots) => roots.len(),
                    };
                    assert_eq!(roots, changes, "{a:?} {b:?}");
                }
                (None, other) => panic!("{other:?} for the same ellipse twice"),
            }
        }
    }

    /// Random moving, turning, growing and creeping pairs: each root is where a bisection of
    /// the gap to the last bit puts it, within the gap's rounding over its slope (plus 1e-14).
    #[test]
    fn roots_stop_at_the_gaps_rounding() {
        let mut rng = SplitMix64::new(31);
        let mut r = || rng.next_f64();
        let mut roots = 0;
        for case in 0..3000 {
            let (ra, rb) = (0.05 + r(), 0.05 + r());
            let angle = r() * 6.0;
            let a = Ellipse {
                center: Point::new(r() * 100.0, r() * 100.0),
                u: Vec2::new(angle.cos(), angle.sin()),
                a: ra.max(rb),
                b: ra.min(rb),
            };
            let step = [1e-4, 0.01, 0.3][case % 3] * r();
            let turn = angle + (r() - 0.5) * step;
            let b = Ellipse {
                center: a.center + Vec2::new(r() - 0.5, r() - 0.5) * step,
                u: Vec2::new(turn.cos(), turn.sin()),
                a: a.a * (1.0 + (r() - 0.5) * step),
                b: a.b * (1.0 + (r() - 0.5) * step * 0.5),
            };
            let found: Vec<(f64, bool)> = match pair_hull(&a, &b) {
                PairHull::Regular { right, left } => vec![(right, true), (left, false)],
                PairHull::General(roots) => roots,
                PairHull::Contained { .. } => continue,
            };
            let noise = 8.0 * f64::EPSILON * (a.a.max(b.a) + (b.center - a.center).hypot());
            for (x, rising) in found {
                // A bracket around x where the gap changes sign, bisected to the last bit.
                let g = |t: f64| gap_at(&a, &b, normal(t));
                let (mut lo, mut hi) = (x - 0.05, x + 0.05);
                if (g(lo) > 0.0) == (g(hi) > 0.0) {
                    continue;
                }
                while hi - lo > 4.0 * f64::EPSILON * hi.abs().max(1.0) {
                    let mid = 0.5 * (lo + hi);
                    if (g(mid) > 0.0) == rising {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                let n = normal(x);
                let slope = gap_slope_at(&a, &b, n, Vec2::new(-n.y, n.x)).abs();
                let bound = 2.0 * noise / slope.max(1e-300) + 1e-14;
                assert!((x - lo).abs() <= bound, "{a:?} {b:?}: {x} against {lo} (bound {bound})");
                roots += 1;
            }
        }
        assert!(roots > 2000, "{roots} roots checked");
    }

    #[test]
    fn growth_in_place_is_containment() {
        let a = circle(0.0, 0.0, 1.0);
        let b = circle(0.1, 0.0, 1.5);
        assert_eq!(pair_hull(&a, &b), PairHull::Contained { b_outer: true });
        assert_eq!(pair_hull(&b, &a), PairHull::Contained { b_outer: false });
        assert_eq!(pair_hull(&a, &a), PairHull::Contained { b_outer: true });
    }

    #[test]
    fn crossed_flat_ellipses_have_four_tangents() {
        let a = Ellipse { center: Point::ZERO, u: Vec2::new(1.0, 0.0), a: 2.0, b: 0.2 };
        let b = Ellipse { u: Vec2::new(0.0, 1.0), ..a };
        let hull = pair_hull(&a, &b);
        let PairHull::General(roots) = &hull else { panic!("{hull:?}") };
        assert_eq!(roots.len(), 4);
        let mut path = BezPath::new();
        append_chain(&hull_chain(&a, &b, &hull), &mut path, 1e-7);
        // Hull of a plus sign: the square with corners cut... check against support: area between
        // the diamond (|x|+|y| <= 2, area 8) and the square of side 4 (16).
        let area = path.area();
        assert!(area > 8.0 && area < 16.0, "{area}");
        // Every boundary point lies on the support of the hull.
        for theta in (0..16).map(|k| k as f64 * TAU / 16.0) {
            let n = normal(theta);
            let h = a.support(n).max(b.support(n));
            let mut hp = f64::MIN;
            kurbo::flatten(&path, 1e-7, |el| {
                if let Some(p) = el.end_point() {
                    hp = hp.max(p.to_vec2().dot(n));
                }
            });
            assert!((hp - h).abs() < 1e-6, "{theta}: {hp} vs {h}");
        }
    }
}
