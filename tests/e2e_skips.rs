//! Issue 7 end to end: every skip rule read from the `--stats` counters of real renders, the
//! cost of a long hover, and the batch mode (shards, one bad file, summary JSON).

mod common;
mod e2e_support;

use std::path::{Path, PathBuf};

use common::*;
use e2e_support::{count, render_stats};
use serde_json::{json, Value};

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn vector_only_output_rasterizes_nothing() {
    let dir = scratch_dir("e2e_skip_raster");
    let f = fixture("json/example.json");
    let svg = dir.join("a.svg");
    let vector = render_stats(&[path_str(&f), "--bristles", "16", "-o", path_str(&svg)], &dir);
    assert_eq!(count(&vector, "pixels_composited"), 0);
    let png = dir.join("a.png");
    let raster = render_stats(&[path_str(&f), "--bristles", "16", "-o", path_str(&png)], &dir);
    assert!(count(&raster, "pixels_composited") > 1000, "{raster}");
    // A raster-only render does no envelope work either.
    assert_eq!(count(&raster, "hull_pieces"), 0, "{raster}");
    assert_eq!(count(&raster, "curve_segments"), 0, "{raster}");
    // Same physics either way.
    assert_eq!(count(&raster, "bristle_steps"), count(&vector, "bristle_steps"));
}

#[test]
fn no_pickup_on_a_blank_canvas_or_with_wetness_zero() {
    let dir = scratch_dir("e2e_skip_pickup");
    let f = fixture("json/example.json");
    let png = dir.join("a.png");
    let run = |extra: &[&str]| {
        let mut args = vec![path_str(&f), "--bristles", "16", "-o", path_str(&png)];
        args.extend_from_slice(extra);
        render_stats(&args, &dir)
    };
    // Wetness 0: no pickup even where the stroke crosses itself.
    assert_eq!(count(&run(&["--wetness", "0"]), "pickup_pixels"), 0);
    // A wet brush on a blank canvas with one stroke: nothing to pick up.
    let one_stroke = dir.join("one.json");
    std::fs::write(&one_stroke, recording_json(&[stroke_samples(0.0, [10.0, 20.0], 0.6)])).unwrap();
    let wet_blank = render_stats(
        &[path_str(&one_stroke), "--bristles", "16", "-o", path_str(&png), "--wetness", "0.8"],
        &dir,
    );
    assert!(count(&wet_blank, "pixels_composited") > 0);
    assert_eq!(count(&wet_blank, "pickup_pixels"), 0, "{wet_blank}");
    // The same wet brush over paint (a background image) does pick up: the counter is live.
    let bg = dir.join("bg.png");
    let bg_out =
        bristle(&["render", path_str(&one_stroke), "-o", path_str(&bg), "--bristles", "16"]);
    assert!(bg_out.status.success());
    let wet_paint = render_stats(
        &[
            path_str(&one_stroke),
            "--bristles",
            "16",
            "-o",
            path_str(&png),
            "--wetness",
            "0.8",
            "--canvas",
            path_str(&bg),
        ],
        &dir,
    );
    assert!(count(&wet_paint, "pickup_pixels") > 100, "{wet_paint}");
}

#[test]
fn only_touching_bristles_get_envelopes() {
    let dir = scratch_dir("e2e_skip_envelope");
    let svg = dir.join("a.svg");
    for name in ["json/example.json", "xopp/synthetic.xopp", "json/perfect_freehand_hey.json"] {
        let f = fixture(name);
        let st = render_stats(&[path_str(&f), "--bristles", "16", "-o", path_str(&svg)], &dir);
        let strokes = bristle::input::read_recording(&std::fs::read(&f).unwrap(), name, None)
            .unwrap()
            .strokes
            .len() as u64;
        let (swept, unswept) = (count(&st, "swept_bristles"), count(&st, "unswept_bristles"));
        assert_eq!(swept + unswept, 16 * strokes, "{name}: {st}");
        assert!(swept > 0, "{name}");
        // Every path in the SVG is one swept bristle.
        let text = std::fs::read_to_string(&svg).unwrap();
        assert_eq!(text.matches("<path").count() as u64, swept, "{name}");
        // Hull work for swept bristles only: no more pieces than their contacts.
        assert!(count(&st, "hull_pieces") <= count(&st, "contacts"), "{name}: {st}");
        println!("{name}: swept {swept} of {} bristles", swept + unswept);
    }
}

/// One sample of the JSON recording format (mm, s).
fn sample(t: f64, x: f64, y: f64, pressure: f64) -> Value {
    json!({"t": t, "x": x, "y": y, "pressure": pressure, "tilt_x": 0, "tilt_y": 0, "twist": 0})
}

/// A 20 mm stroke at `pressure` from `start`, beginning at `t0` s, 0.2 s long, with pressure
/// ramps at both ends that lift the brush off the canvas.
fn stroke_samples(t0: f64, start: [f64; 2], pressure: f64) -> Vec<Value> {
    (0..=20)
        .map(|i| {
            let u = i as f64 / 20.0;
            let p = if i == 0 || i == 20 { 0.0 } else { pressure };
            sample(t0 + 0.2 * u, start[0] + 20.0 * u, start[1] + 3.0 * (u * 6.0).sin(), p)
        })
        .collect()
}

fn recording_json(strokes: &[Vec<Value>]) -> String {
    let strokes: Vec<Value> = strokes.iter().map(|s| json!({"samples": s})).collect();
    json!({"version": 1, "units": "mm", "strokes": strokes}).to_string()
}

/// A stroke, a 2 s hover at pressure 0 wandering 40 mm around at 120 Hz, another stroke, all in
/// one stroke of the recording (the pen stays in range); and the same with the hover cut out.
fn hover_recordings() -> (String, String) {
    let first = stroke_samples(0.0, [10.0, 20.0], 0.6);
    let hover: Vec<Value> = (1..240)
        .map(|i| {
            let u = i as f64 / 240.0;
            let angle = u * std::f64::consts::TAU * 3.0;
            sample(0.2 + 2.0 * u, 30.0 + 15.0 * angle.cos() * u, 20.0 + 15.0 * angle.sin(), 0.0)
        })
        .collect();
    let shift = |t_shift: f64, samples: Vec<Value>| -> Vec<Value> {
        samples
            .into_iter()
            .map(|mut s| {
                let t = s["t"].as_f64().unwrap() + t_shift;
                s["t"] = json!(t);
                s
            })
            .collect()
    };
    let second_at = |t0: f64| shift(t0, stroke_samples(0.0, [15.0, 35.0], 0.6));
    let mut with_hover = first.clone();
    with_hover.extend(hover);
    with_hover.extend(second_at(2.25));
    let mut cut = first;
    cut.extend(second_at(0.25));
    (recording_json(&[with_hover]), recording_json(&[cut]))
}

/// The file reader ends a stroke at pressure 0 (pen up), so through the CLI the hover is not
/// simulated at all.
#[test]
fn a_long_hover_costs_at_most_ten_percent_more_bristle_steps() {
    let dir = scratch_dir("e2e_hover");
    let (with_hover, cut) = hover_recordings();
    let (a, b) = (dir.join("hover.json"), dir.join("cut.json"));
    std::fs::write(&a, with_hover).unwrap();
    std::fs::write(&b, cut).unwrap();
    let svg = dir.join("out.svg");
    let hover = render_stats(&[path_str(&a), "--bristles", "16", "-o", path_str(&svg)], &dir);
    let cut = render_stats(&[path_str(&b), "--bristles", "16", "-o", path_str(&svg)], &dir);
    let (hs, cs) = (count(&hover, "bristle_steps"), count(&cut, "bristle_steps"));
    println!(
        "CLI: bristle steps with hover {hs}, hover cut out {cs} ({:+.1}%), physics steps {} vs {}",
        100.0 * (hs as f64 / cs as f64 - 1.0),
        count(&hover, "physics_steps"),
        count(&cut, "physics_steps"),
    );
    assert!(cs > 0 && count(&cut, "contacts") > 0);
    assert!(hs as f64 <= 1.10 * cs as f64, "hover {hs} vs cut {cs} bristle steps");
    assert!(count(&hover, "physics_steps") as f64 <= 1.10 * count(&cut, "physics_steps") as f64);
    assert_eq!(count(&hover, "contacts"), count(&cut, "contacts"));
}

/// The same recordings handed to the pipeline as one stroke each, hover samples included (a
/// reader that kept in-range samples would do this): the driver must let the brush rest in the
/// air instead of integrating it.
#[test]
fn a_resting_brush_in_the_air_does_no_physics() {
    use bristle::input::{Channels, InputFormat, Recording, Sample, Stroke, Tilt};
    let to_recording = |text: &str| {
        let v: Value = serde_json::from_str(text).unwrap();
        let samples = v["strokes"][0]["samples"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| Sample {
                t_s: s["t"].as_f64().unwrap(),
                x_mm: s["x"].as_f64().unwrap(),
                y_mm: s["y"].as_f64().unwrap(),
                pressure: s["pressure"].as_f64().unwrap(),
                tilt: Tilt::VERTICAL,
                twist_rad: 0.0,
            })
            .collect();
        Recording {
            strokes: vec![Stroke { samples }],
            document_size_mm: None,
            channels: Channels { time: true, pressure: true, tilt: true, twist: true },
            format: InputFormat::Json,
        }
    };
    let (with_hover, cut) = hover_recordings();
    let mut params = bristle::brush::preset("round-point").unwrap();
    params.bristles = 16;
    let brush = bristle::brush::Brush::build(&params).unwrap();
    let driver = bristle::stroke::DriverSettings::default();
    let stats_of = |rec: &Recording| {
        let mut stats = bristle::stats::Stats::default();
        bristle::pipeline::simulate_recording(rec, &brush, &driver, &mut stats);
        stats
    };
    let (hover, cut) = (stats_of(&to_recording(&with_hover)), stats_of(&to_recording(&cut)));
    println!(
        "library: bristle steps with hover {}, cut {} ({:+.1}%); resting brush steps skipped {} \
         vs {}",
        hover.bristle_steps,
        cut.bristle_steps,
        100.0 * (hover.bristle_steps as f64 / cut.bristle_steps as f64 - 1.0),
        hover.resting_brush_steps_skipped,
        cut.resting_brush_steps_skipped
    );
    assert!(cut.contacts > 0);
    assert!(hover.resting_brush_steps_skipped > cut.resting_brush_steps_skipped);
    assert!(
        hover.bristle_steps as f64 <= 1.10 * cut.bristle_steps as f64,
        "hover {} vs cut {} bristle steps",
        hover.bristle_steps,
        cut.bristle_steps
    );
}

#[test]
fn bristles_far_above_the_canvas_are_not_tested_for_contact() {
    let dir = scratch_dir("e2e_skip_contact");
    let f = fixture("json/example.json");
    let svg = dir.join("a.svg");
    let st = render_stats(&[path_str(&f), "--bristles", "16", "-o", path_str(&svg)], &dir);
    assert!(count(&st, "contact_tests_skipped") > 0, "{st}");
    assert!(count(&st, "contacts") > 0, "{st}");
}

/// The bundled fixtures of InkML, our JSON, SVG and Xournal++, as path strings.
fn fixture_inputs() -> Vec<String> {
    let mut files: Vec<String> = Vec::new();
    for dir in std::fs::read_dir(fixtures_dir()).unwrap().flatten() {
        let name = dir.file_name().to_string_lossy().into_owned();
        if dir.path().is_dir() && ["inkml", "json", "svg", "xopp"].contains(&name.as_str()) {
            for e in dir.path().read_dir().unwrap().flatten() {
                files.push(e.path().to_string_lossy().into_owned());
            }
        }
    }
    files.sort();
    files
}

/// Renders `inputs` into `dir` as a batch with extra `args`; returns the exit code.
fn batch(inputs: &[String], dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut all: Vec<&str> = vec!["render"];
    all.extend(inputs.iter().map(String::as_str));
    all.extend_from_slice(&["--bristles", "8", "-o", path_str(dir)]);
    all.extend_from_slice(args);
    let out = bristle(&all);
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn files_in(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap()))
        .collect();
    files.sort();
    files
}

#[test]
fn shards_together_are_exactly_the_unsharded_batch() {
    let root = scratch_dir("e2e_shards");
    let inputs = fixture_inputs();
    assert_eq!(inputs.len(), 10);
    let (all, s1, s2) = (root.join("all"), root.join("s1"), root.join("s2"));
    // Shards are given the inputs in a different order: membership must not depend on it.
    let mut reversed = inputs.clone();
    reversed.reverse();
    assert_eq!(batch(&inputs, &all, &[]).0, Some(0));
    assert_eq!(batch(&inputs, &s1, &["--shard", "1/2"]).0, Some(0));
    assert_eq!(batch(&reversed, &s2, &["--shard", "2/2"]).0, Some(0));
    let unsharded = files_in(&all);
    let (a, b) = (files_in(&s1), files_in(&s2));
    assert_eq!(unsharded.len(), inputs.len());
    assert_eq!(a.len(), 5);
    assert_eq!(b.len(), 5);
    let mut together: Vec<(String, Vec<u8>)> = a.into_iter().chain(b).collect();
    together.sort();
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|f| f.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&together), names(&unsharded));
    for (x, y) in together.iter().zip(&unsharded) {
        assert!(x.1 == y.1, "{} differs between sharded and unsharded runs", x.0);
    }
}

#[test]
fn one_bad_file_fails_alone_and_the_summary_says_so() {
    let root = scratch_dir("e2e_bad_batch");
    let bad = root.join("broken.json");
    std::fs::write(&bad, "{\"version\": 1, \"strokes\": [{\"samples\": [{\"x\": 1, \"y\": }]}]}")
        .unwrap();
    let mut inputs: Vec<String> =
        ["json/example.json", "xopp/synthetic.xopp", "svg/centerlines.svg"]
            .iter()
            .map(|f| fixture(f).to_string_lossy().into_owned())
            .collect();
    inputs.insert(1, bad.to_string_lossy().into_owned());
    let out = root.join("out");
    let summary = root.join("summary.json");
    let (code, stderr) = batch(&inputs, &out, &["--summary", path_str(&summary)]);
    assert_eq!(code, Some(2), "{stderr}");
    let error_lines: Vec<&str> = stderr.lines().filter(|l| l.contains("broken.json")).collect();
    assert_eq!(error_lines.len(), 1, "{stderr}");
    assert!(error_lines[0].contains("line 1"), "{stderr}");
    let written: Vec<String> = files_in(&out).into_iter().map(|f| f.0).collect();
    assert_eq!(written, ["centerlines.svg", "example.svg", "synthetic.svg"]);
    let s: Value = serde_json::from_slice(&std::fs::read(&summary).unwrap()).unwrap();
    assert_eq!(s["rendered"], 3, "{s}");
    assert_eq!(s["failed"], 1, "{s}");
    let files = s["files"].as_array().unwrap();
    assert_eq!(files.len(), 4);
    let broken: Vec<&Value> = files.iter().filter(|f| f["ok"] == false).collect();
    assert_eq!(broken.len(), 1);
    assert!(broken[0]["input"].as_str().unwrap().ends_with("broken.json"));
    assert!(broken[0]["error"].as_str().unwrap().contains("broken.json"));
    for f in files.iter().filter(|f| f["ok"] == true) {
        let output = PathBuf::from(f["output"].as_str().unwrap());
        assert_eq!(std::fs::metadata(&output).unwrap().len(), f["output_bytes"].as_u64().unwrap());
        assert!(f["contacts"].as_u64().unwrap() > 0, "{f}");
    }
}
