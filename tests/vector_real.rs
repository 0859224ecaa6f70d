//! Sweeps of real contact poses (cut from the stroke driver's output for
//! fixtures/json/perfect_freehand_hey.json): exact and small.

mod vector_support;

use std::time::Instant;

use vector_support::{check_exact, TOL};

/// 2 bristles x 400 poses (stamps 1480-1879 of bristles 0 and 3): nearly round, smoothly
/// turning contacts 0.24 mm apart, as the stroke driver makes them.
fn real_poses() -> PosesFile {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/hey-2x400-poses.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn real_poses_are_exact_and_small() {
    let poses = real_poses();
    let (mut segments, mut hulls) = (0, 0);
    for b in &poses.strokes[0].bristles {
        let (sweep, _) = check_exact(&format!("real bristle {}", b.id), b, TOL);
        assert_eq!(sweep.hull_pieces, 399);
        segments += sweep.curve_segments;
        hulls += sweep.hull_pieces;
    }
    assert_eq!(poses.strokes[0].bristles.len(), 2);
    let ratio = segments as f64 / hulls as f64;
    println!("real poses: {segments} segments for {hulls} hulls, ratio {ratio:.3}");
    assert!(ratio <= 0.15, "ratio {ratio}");
}

use bristle::stroke::PosesFile;
use bristle::vector::envelope::run_chains;
use bristle::vector::fit::{clean_chain, fit_clean_chain, head_on_marks};
use bristle::vector::hull::{pair_hull, run_ellipses, PairHull};

/// Diagnostics over a poses file named by BRISTLE_POSES (ignored: for profiling by hand): per
/// run, the kinds of steps, the chains and their pieces, head-on marks, segments written and
/// the time of each stage.
#[test]
#[ignore]
fn diagnose_poses_file() {
    let Ok(path) = std::env::var("BRISTLE_POSES") else {
        println!("SKIP: set BRISTLE_POSES");
        return;
    };
    let poses: PosesFile = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for stroke in &poses.strokes {
        for b in &stroke.bristles {
            for run in &b.runs {
                let e = run_ellipses(run);
                let t0 = Instant::now();
                let steps: Vec<PairHull> = e.windows(2).map(|w| pair_hull(&w[0], &w[1])).collect();
                let t_pairs = t0.elapsed();
                let regular =
                    steps.iter().filter(|s| matches!(s, PairHull::Regular { .. })).count();
                let contained =
                    steps.iter().filter(|s| matches!(s, PairHull::Contained { .. })).count();
                let t1 = Instant::now();
                let chains = run_chains(&e, TOL);
                let t_chains = t1.elapsed();
                let fallbacks = chains.iter().filter(|c| c.hull_fallback).count();
                let clean: Vec<_> = chains.iter().map(|c| clean_chain(&c.segs)).collect();
                let t2 = Instant::now();
                let marks = head_on_marks(&clean, TOL);
                let t_marks = t2.elapsed();
                let marked: usize = marks.iter().map(|m| m.iter().filter(|&&x| x).count()).sum();
                let pieces: usize = clean.iter().map(|c| c.len()).sum();
                let reversed: usize =
                    clean.iter().flatten().filter(|s| s.is_reversed_arc()).count();
                let t3 = Instant::now();
                let mut path = kurbo::BezPath::new();
                let (mut exact_ranges, mut exact_segments) = (0, 0);
                for (c, m) in clean.iter().zip(&marks) {
                    let r = fit_clean_chain(c, m, TOL, &mut path);
                    exact_ranges += r.exact_ranges;
                    exact_segments += r.exact_segments;
                }
                let t_fit = t3.elapsed();
                println!(
                    "b{} poses {} steps: regular {regular} contained {contained} general {} | \
                     chains {} (hull fallbacks {fallbacks}) pieces {pieces} reversed arcs \
                     {reversed} head-on marked {marked} | segments {} (exact {exact_segments}, \
                     exact ranges {exact_ranges}) | pairs {t_pairs:?} chains {t_chains:?} marks \
                     {t_marks:?} fit {t_fit:?}",
                    b.id,
                    e.len(),
                    steps.len() - regular - contained,
                    chains.len(),
                    bristle::vector::segment_count(&path),
                );
            }
        }
    }
}

/// Where a dumped failing case's winding goes negative (ignored: for debugging by hand).
#[test]
#[ignore]
fn diagnose_negative_winding() {
    let Ok(path) = std::env::var("BRISTLE_CASE") else {
        return;
    };
    let contacts: bristle::stroke::BristleContacts =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let sweep = bristle::vector::sweep_bristle(&contacts, 0.01).unwrap();
    let flat = bristle::vector::check::Flat::new(&sweep.path, 0.0002);
    let b = kurbo::Shape::bounding_box(&sweep.path);
    let step = 0.0005;
    let mut found = Vec::new();
    let mut y = b.y0;
    while y < b.y1 {
        let mut x = b.x0;
        while x < b.x1 {
            if flat.winding_at(kurbo::Point::new(x, y)) < 0 {
                found.push((x, y));
            }
            x += step;
        }
        y += step;
    }
    println!("negative at {} grid points, first {:?}", found.len(), found.first());
    println!("{}", sweep.path.to_svg());
}

/// Bristle 20 of stroke 0 of fixtures/json/example.json at default settings (387 poses): a long
/// contact (a = 1.59 mm, b = 0.31 mm) sliding along its own major axis, stopping and creeping
/// back 0.014 mm while it shrinks. The next contact then pokes only 0.002 mm out of this one,
/// and the outline's turn-back arc ran backward within micrometres of the next contact's front
/// arc: fits swapped them and opened a hairline hole 0.196 mm from the true boundary. The
/// outline now ends and restarts at such a pose (envelope.rs, `turns_back_closely`): measured
/// 0.0036 mm with fits at half the tolerance, 0.0087 mm at 0.9 tolerances (vec8); the bound
/// (one tolerance) is still 20 times below the hole.
#[test]
fn elongated_contact_sliding_along_its_axis_is_exact() {
    for b in &data_poses("example-b20-poses.json").strokes[0].bristles {
        let (sweep, c) = check_exact(&format!("example.json bristle {}", b.id), b, TOL);
        assert_eq!(sweep.hull_pieces, 386);
        assert!(c.hausdorff_mm < TOL, "{}", c.hausdorff_mm);
    }
}

/// Bristle 0 of stroke 0 of fixtures/xopp/synthetic.xopp at default settings (16 bristles,
/// quasi-static physics; 535 poses): the stroke comes back along itself, and two passes' hulls
/// abut along nearly the same line. Their union keeps a crack 40 nm wide and 3 mm long (with
/// pinholes up to 0.6 um) that the sweep fills: the check counted its sides as boundary
/// (Hausdorff 3.12 mm). It now skips reference boundary points inside such cracks
/// (check.rs, `compare`): measured 0.0060 mm with fits at half the tolerance, 0.0088 mm at 0.9
/// tolerances (vec8).
#[test]
fn returning_pass_abutting_an_earlier_one_is_exact() {
    for b in &data_poses("xopp-b0-poses.json").strokes[0].bristles {
        let (sweep, c) = check_exact(&format!("synthetic.xopp bristle {}", b.id), b, TOL);
        assert_eq!(sweep.hull_pieces, 534);
        assert!(c.hausdorff_mm < TOL, "{}", c.hausdorff_mm);
        // 0.0010 mm with fits at 0.9 tolerances and the 1/8 search slack (the issue allows
        // one tolerance; the crack read 3.12 mm).
        assert!(c.area_error_mm() < 0.2 * TOL, "{}", c.area_error_mm());
    }
}

/// Bristle 3 of stroke 0 of fixtures/inkml/synthetic_journal_style.inkml at default settings
/// (30 poses, round contacts of radius 0.614 mm): the contact creeps 3-6 micrometres a step
/// while its motion turns left and then right, so three backward arcs follow one another on
/// the outer side, a fishtail longer than the spur search reaches. Its two sides ran in
/// opposite directions 60 nm apart (the exact arcs' accuracy is 100 nm) and the fit swapped
/// them: a crack 0.2 mm deep (Hausdorff 0.198 mm). The outline now splits at such a needle
/// (envelope.rs, `outline_split`): 0.0034 mm.
#[test]
fn creeping_turn_leaves_no_needle_crack() {
    let b = data_contacts("inkml-journal-b3-poses.json");
    let (sweep, c) = check_exact("synthetic_journal_style.inkml bristle 3", &b, TOL);
    assert_eq!(sweep.hull_pieces, 29);
    assert!(c.hausdorff_mm < TOL, "{}", c.hausdorff_mm);
}

/// One bristle's contacts (a serialized `BristleContacts`) of tests/data.
fn data_contacts(name: &str) -> bristle::stroke::BristleContacts {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A poses file of tests/data.
fn data_poses(name: &str) -> PosesFile {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}
