//! Untrusted inputs stay bounded: inputs past the stroke cap are refused (and read with
//! `--no-limits`), and nothing bundled or in the shared corpus is refused by any cap or work
//! limit. The memory held while refusing is measured in `input_memory.rs`.

mod common;

use std::path::{Path, PathBuf};

use bristle::brush::{preset, Brush};
use bristle::input::{read_recording, InputFormat, MAX_INPUT_BYTES, MAX_SAMPLES, MAX_STROKES};
use bristle::pipeline;
use bristle::stroke::DriverSettings;

/// Runs the real binary, returning its exit code, its standard error and its peak resident
/// memory in bytes.
fn run_measured(args: &[&str]) -> (Option<i32>, String, u64) {
    let (ended, err) = common::wait_with_stderr(common::spawn_bristle(args));
    (ended.code, err, ended.max_rss_bytes)
}

#[test]
fn strokes_past_the_cap_are_refused_unless_no_limits() {
    let dir = common::scratch_dir("input_limits_strokes");
    let many = dir.join("many.json");
    let mut json = String::from("{\"version\": 1, \"units\": \"mm\", \"strokes\": [");
    for i in 0..=MAX_STROKES {
        json.push_str(if i == 0 { "{\"samples\":[]}" } else { ",{\"samples\":[]}" });
    }
    json.push_str("]}");
    std::fs::write(&many, json).unwrap();
    let out = dir.join("many.svg");
    let args = ["render", many.to_str().unwrap(), "-o", out.to_str().unwrap()];
    let (code, err, _) = run_measured(&args);
    assert_eq!(code, Some(2), "{err}");
    let expected =
        format!("many.json: {} strokes, more than the limit of {MAX_STROKES}", MAX_STROKES + 1);
    assert!(err.contains(&expected) && err.contains("--no-limits"), "{err}");
    // With --no-limits it is read, and found to hold nothing to draw.
    let (code, err, _) = run_measured(&[&args[..], &["--no-limits"]].concat());
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("many.json: the recording holds no strokes"), "{err}");
}

/// Every recording we read under `dir` (by extension), recursively.
fn recordings(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            recordings(&path, out);
        } else if path
            .extension()
            .and_then(|e| e.to_str())
            .and_then(InputFormat::from_extension)
            .is_some()
        {
            out.push(path);
        }
    }
}

/// Reads every recording of `dir` within the default caps and checks its work estimate
/// (default brush and settings, canvas at 300 dpi) against the limits; returns the largest
/// sample and stroke counts, steps, poses and pixels seen.
fn check_dir(dir: &Path) -> [u64; 5] {
    let mut files = Vec::new();
    recordings(dir, &mut files);
    assert!(!files.is_empty(), "no recordings under {}", dir.display());
    let brush = Brush::build(&preset("round-point").unwrap()).unwrap();
    let driver = DriverSettings::default();
    let mut max = [0u64; 5];
    for file in files {
        let name = file.to_string_lossy();
        let bytes = std::fs::read(&file).unwrap();
        assert!((bytes.len() as u64) < MAX_INPUT_BYTES, "{name}");
        let rec = match read_recording(&bytes, &name, None) {
            Ok(rec) => rec,
            // Some corpus files are another program's JSON; only a cap would be a failure.
            Err(e) => {
                assert!(!e.to_string().contains("limit"), "{e}");
                println!("not a recording: {e}");
                continue;
            }
        };
        let estimate = pipeline::estimate_work(&rec, &brush, &driver);
        let pixels = pipeline::estimate_canvas_px(&rec, &brush, pipeline::DEFAULT_MARGIN_MM, 300.0);
        pipeline::check_work(&estimate, pixels).unwrap_or_else(|e| panic!("{name}: {e}"));
        let seen = [
            rec.sample_count() as u64,
            rec.strokes.len() as u64,
            estimate.bristle_steps,
            estimate.poses,
            pixels,
        ];
        for (m, v) in max.iter_mut().zip(seen) {
            *m = (*m).max(v);
        }
    }
    println!(
        "{}: at most {} samples, {} strokes, {} bristle steps, {} poses, {} canvas pixels a file",
        dir.display(),
        max[0],
        max[1],
        max[2],
        max[3],
        max[4]
    );
    assert!(max[0] < MAX_SAMPLES as u64 && max[1] < MAX_STROKES as u64);
    max
}

#[test]
fn nothing_bundled_is_refused_by_any_cap_or_limit() {
    check_dir(&common::fixtures_dir());
}

#[test]
fn nothing_in_the_corpus_is_refused_by_any_cap_or_limit() {
    let Some(dir) = common::corpus_dir() else { return };
    check_dir(&dir);
}
