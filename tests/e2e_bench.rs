//! Issue 7's `bench` on a tiny recording (the real `--quick` run is measured by hand in release
//! mode, see BENCHMARKS.md): the CLI writes its table as CSV, JSON and an SVG plot, the
//! fit tolerance's error falls as it is refined, and the Pareto front is well formed.

mod common;

use bristle::bench::{
    knob_sweeps, pareto_front, summarize, sweep_knob, sweep_knob_with, DefaultRun, Knob, KnobSweep,
    Settings,
};
use bristle::brush::preset;
use bristle::input::read_recording;
use bristle::stroke::DriverSettings;
use common::*;

/// One 20 mm stroke at pressure 0.6, in the JSON recording format.
const TINY: &str = r#"{"version": 1, "units": "mm", "strokes": [{"samples": [
 {"t": 0.00, "x": 10, "y": 20, "pressure": 0.3},
 {"t": 0.05, "x": 15, "y": 21, "pressure": 0.6},
 {"t": 0.10, "x": 20, "y": 23, "pressure": 0.7},
 {"t": 0.15, "x": 25, "y": 22, "pressure": 0.6},
 {"t": 0.20, "x": 30, "y": 20, "pressure": 0.3}]}]}"#;

fn defaults() -> Settings {
    let mut brush = preset("round-point").unwrap();
    brush.bristles = 16;
    Settings { brush, driver: DriverSettings::default(), tolerance_mm: 0.01 }
}

#[test]
fn tolerance_error_falls_as_it_is_refined() {
    let rec = read_recording(TINY.as_bytes(), "tiny.json", None).unwrap();
    let sweep = KnobSweep {
        knob: Knob::Tolerance,
        settings: vec![0.2, 0.05, 0.01],
        default: 0.01,
        reference: 0.0,
    };
    let rows = sweep_knob("tiny", &rec, &defaults(), &sweep, 1).unwrap();
    for r in &rows {
        println!(
            "tolerance {}: hausdorff {:.4} mm, area error {:.5} mm, {} segments, {} bytes",
            r.setting, r.hausdorff_mm, r.area_error_mm, r.curve_segments, r.output_bytes
        );
    }
    assert_eq!(rows.len(), 3);
    assert!(rows[2].is_default && !rows[0].is_default);
    // Each fit is within twice its tolerance, plus the bench's measuring resolution: its
    // scanlines are 0.02 mm apart, so each of the two boundaries is placed to +-0.01 mm
    // (measured bristle by bristle: 0.092 mm at 0.2, 0.024 at 0.05, 0.005 at 0.01; over the
    // union of all bristles, 0.411, 0.097, 0.028, which counted hairlines between abutting
    // bristles).
    for r in &rows {
        assert!(r.hausdorff_mm <= 2.0 * r.setting + 0.02, "{r:?}");
    }
    assert!(rows[0].hausdorff_mm > rows[2].hausdorff_mm, "{rows:?}");
    assert!(rows[0].area_error_mm >= rows[2].area_error_mm, "{rows:?}");
    let refs: Vec<_> = rows.iter().collect();
    let front = pareto_front(&refs);
    assert!(!front.is_empty() && front.len() <= 3);
}

#[test]
fn quick_sweeps_keep_three_settings_coarse_to_fine_around_the_default() {
    let d = defaults();
    let sweeps = knob_sweeps(&d, true);
    assert_eq!(sweeps.len(), Knob::ALL.len());
    for s in &sweeps {
        assert_eq!(s.settings.len(), 3, "{s:?}");
        assert!(s.settings.contains(&s.default), "default not swept: {s:?}");
        // Coarse to fine: settings fall, except the bristle count which rises.
        let rising = s.knob == Knob::Bristles || s.knob == Knob::Vertices;
        for w in s.settings.windows(2) {
            assert!(if rising { w[1] > w[0] } else { w[1] < w[0] }, "{s:?}");
        }
    }
}

#[test]
fn bench_cli_writes_csv_json_and_plot() {
    let dir = scratch_dir("e2e_bench_cli");
    let input = dir.join("tiny.json");
    std::fs::write(&input, TINY).unwrap();
    let out = dir.join("out");
    let result = bristle(&[
        "bench",
        input.to_str().unwrap(),
        "--quick",
        "--knobs",
        "tolerance_mm,bristles",
        "--bristles",
        "8",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    let csv = std::fs::read_to_string(out.join("bench.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 7, "{csv}");
    assert!(lines[0].starts_with("input,knob,accuracy_knob,setting,is_default,wall_s"));
    let field = |l: &str, k: usize| l.split(',').nth(k).unwrap_or("").to_string();
    assert_eq!(lines.iter().filter(|l| field(l, 4) == "true").count(), 2, "{csv}");
    assert!(lines.iter().any(|l| field(l, 1) == "bristles" && field(l, 2) == "false"), "{csv}");
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("bench.json")).unwrap()).unwrap();
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    assert!(rows.iter().all(|r| r["wall_s"].as_f64().unwrap() > 0.0));
    assert_eq!(rows.iter().filter(|r| r["knob"] == "tolerance").count(), 3);
    // The summary: the fit's default checked against 0.05 mm, the bristle count not checked.
    assert_eq!(json["default_error_limit_mm"], 0.05);
    let summary = json["summary"].as_array().unwrap();
    assert_eq!(summary.len(), 2, "{summary:?}");
    // In knob order: the bristle count, then the tolerance.
    let tolerance = &summary[1];
    assert_eq!(tolerance["knob"], "tolerance");
    let worst = tolerance["worst_default_hausdorff_mm"].as_f64().unwrap();
    assert_eq!(tolerance["under_limit"].as_bool().unwrap(), worst < 0.05);
    assert_eq!(summary[0]["knob"], "bristles");
    assert!(summary[0]["under_limit"].is_null() && summary[0]["accuracy_knob"] == false);
    assert_eq!(json["defaults_under_limit"].as_bool().unwrap(), worst < 0.05);
    let svg = std::fs::read(out.join("bench.svg")).unwrap();
    let tree = usvg::Tree::from_data(&svg, &usvg::Options::default()).expect("plot parses");
    assert!(tree.size().width() > 100.0);
    let text = String::from_utf8(svg).unwrap();
    // Six runs (three settings of two knobs) and the two defaults' rings, plus one of each
    // in the legend; tests/bench_plot.rs reads the plot's axes.
    assert_eq!(text.matches("r=\"3\" opacity=\"1\" fill=\"#1F77B4\"").count(), 7, "{text}");
    assert_eq!(text.matches("r=\"7\" opacity=\"1\" fill=\"none\"").count(), 3, "{text}");
    assert!(text.contains("\nbristles: look knob, no order\n"), "{text}");
    // The table goes to standard output.
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(stdout.contains("tolerance_mm") && stdout.contains("0.01*"), "{stdout}");
    assert!(stdout.contains("look knob") && stdout.contains("under 0.05 mm on every input"));
}

/// Stamp spacing only changes where poses are taken, not the physics, and a tenth of it bounds
/// how far the motion between two poses may stray from the straight motion their hull stands
/// for: every spacing's painted region lies within that bound of the finest's (touch-down and
/// lift-off are placed at their interpolated instants, curved motion between stamps gets extra
/// poses). Measured (16 bristles, spacing in mm, against 0.0625): region Hausdorff 0.0231,
/// 0.0231 and 0.0200 mm at 1, 0.5 and 0.25 (boundary 0.0278, 0.0278, 0.0264; 0.011 mm when
/// spacings were fractions of the diameter and the finest dropped more crossing poses).
#[test]
fn stamp_spacing_converges_on_a_short_stroke() {
    let rec = read_recording(TINY.as_bytes(), "tiny.json", None).unwrap();
    let sweep = KnobSweep {
        knob: Knob::StampSpacing,
        settings: vec![1.0, 0.5, 0.25],
        default: 0.25,
        reference: 0.0625,
    };
    let rows = sweep_knob("tiny", &rec, &defaults(), &sweep, 1).unwrap();
    for r in &rows {
        println!(
            "stamp spacing {}: region hausdorff {:.4} mm (boundary {:.4}), area error {:.5} mm",
            r.setting, r.region_hausdorff_mm, r.hausdorff_mm, r.area_error_mm
        );
        assert!(r.region_hausdorff_mm <= 0.1 * r.setting && r.area_error_mm < 0.001, "{r:?}");
        assert_eq!(r.tip_rms_mm, Some(0.0), "stamps do not change the physics");
    }
    let summary = summarize(&rows);
    assert_eq!(summary.len(), 1);
    assert_eq!(summary[0].under_limit, Some(true));
    assert_eq!(summary[0].setting, 0.25);
}

/// A looser fit writes no more segments, over the 1-2-5 series of tolerances, and each is
/// within twice its tolerance bristle by bristle. Before (main at 20:05): 416 segments at
/// 0.2 mm against 242 at 0.01 (exact stretches near cusps and head-on encounters reach
/// further at looser tolerances). Now every bristle is also fitted at the tighter tolerances
/// of the series and the fewest segments win; measured: 207, 221, 227, 239, 242 segments and
/// Hausdorff 0.092, 0.047, 0.023, 0.009, 0.005 mm (per bristle, against its own hulls).
#[test]
fn looser_tolerance_writes_fewer_segments() {
    let rec = read_recording(TINY.as_bytes(), "tiny.json", None).unwrap();
    let sweep = KnobSweep {
        knob: Knob::Tolerance,
        settings: vec![0.2, 0.1, 0.05, 0.02, 0.01],
        default: 0.01,
        reference: 0.0,
    };
    let rows = sweep_knob("tiny", &rec, &defaults(), &sweep, 1).unwrap();
    for r in &rows {
        println!(
            "tolerance {}: {} segments, hausdorff {:.4} mm",
            r.setting, r.curve_segments, r.hausdorff_mm
        );
        assert!(r.hausdorff_mm <= 2.0 * r.setting, "{r:?}");
    }
    for w in rows.windows(2) {
        assert!(w[0].curve_segments <= w[1].curve_segments, "{rows:?}");
    }
    assert!(rows[0].curve_segments < rows[4].curve_segments, "{rows:?}");
}

#[test]
fn the_default_run_is_rendered_once_and_shared_by_every_knob() {
    // Knobs benched on one recording with one `DefaultRun` share the default settings' run:
    // their default rows carry the same timing (one measurement) and the same output, and
    // each knob's rows are those it gets on its own, timings apart.
    let rec = read_recording(TINY.as_bytes(), "tiny.json", None).unwrap();
    let sweeps: Vec<KnobSweep> = knob_sweeps(&defaults(), true)
        .into_iter()
        .filter(|s| matches!(s.knob, Knob::StampSpacing | Knob::Tolerance))
        .collect();
    let mut shared = DefaultRun::default();
    let mut defaults_seen = Vec::new();
    for sweep in &sweeps {
        let with = sweep_knob_with("tiny", &rec, &defaults(), sweep, 1, &mut shared).unwrap();
        let alone = sweep_knob("tiny", &rec, &defaults(), sweep, 1).unwrap();
        assert_eq!(with.len(), alone.len());
        for (a, b) in with.iter().zip(&alone) {
            let untimed = |r: &bristle::bench::Row| (r.setting, r.hausdorff_mm, r.output_bytes);
            assert_eq!(untimed(a), untimed(b));
            assert_eq!(a.region_hausdorff_mm, b.region_hausdorff_mm);
        }
        defaults_seen.extend(with.into_iter().filter(|r| r.is_default));
    }
    assert_eq!(defaults_seen.len(), 2);
    assert_eq!(defaults_seen[0].wall_s, defaults_seen[1].wall_s);
    assert_eq!(defaults_seen[0].output_bytes, defaults_seen[1].output_bytes);
}

/// The physics step's rows carry the distance to the next finer run and the observed order
/// of convergence from three successive refinements, and the noise floor (every sample moved
/// by up to 10 nm) is far below the step's own error. Measured (16 bristles): distances 0.0054,
/// 0.0034, 0.0010 mm (the last against 0.0625 mm), orders 0.68 and 1.75.
#[test]
fn physics_step_reports_observed_orders_and_the_noise_floor() {
    let rec = read_recording(TINY.as_bytes(), "tiny.json", None).unwrap();
    let sweep = KnobSweep {
        knob: Knob::PhysicsStep,
        settings: vec![0.5, 0.25, 0.125],
        default: 0.25,
        reference: 0.0625,
    };
    let mut default_run = DefaultRun::default();
    let rows = sweep_knob_with("tiny", &rec, &defaults(), &sweep, 1, &mut default_run).unwrap();
    for r in &rows {
        println!(
            "physics step {}: contact RMS {:?} mm, next {:?} mm, order {:?}",
            r.setting, r.contact_rms_mm, r.next_distance_mm, r.observed_order
        );
    }
    let next: Vec<f64> = rows.iter().map(|r| r.next_distance_mm.unwrap()).collect();
    assert!(next.windows(2).all(|w| w[1] < w[0]) && next[0] < 0.02, "{next:?}");
    assert!(rows[..2].iter().all(|r| r.observed_order.is_some_and(|p| p > 0.5)), "{rows:?}");
    assert_eq!(rows[2].observed_order, None);
    let floor = bristle::bench::noise_floor("tiny", &rec, &defaults(), &mut default_run).unwrap();
    println!("{floor:?}");
    // Measured: contact RMS 0.0007 mm, region 0.0032 mm.
    assert!(floor.contact_rms_mm < 0.25 * next[0], "{floor:?} {next:?}");
    assert!(floor.region_hausdorff_mm < 0.01, "{floor:?}");
}
