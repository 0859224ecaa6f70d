//! Untrusted inputs stay bounded: a gzip bomb is refused holding little memory, inputs past
//! the byte, stroke and sample caps are refused (and read with `--no-limits`), and nothing
//! bundled or in the shared corpus is refused by any cap or work limit.

mod common;

use std::io::Write;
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

/// A gzip file of `members` members, each 24 MiB of zeros: 100 members make a 2.4 MB file
/// that inflates to 2.4 GiB (gzip readers read every member of a stream).
fn gzip_bomb(path: &Path, members: usize) {
    let mut encoder = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    encoder.write_all(&vec![0u8; 24 << 20]).unwrap();
    let member = encoder.finish().unwrap();
    let mut file = std::fs::File::create(path).unwrap();
    for _ in 0..members {
        file.write_all(&member).unwrap();
    }
}

#[test]
fn a_gzip_bomb_is_refused_holding_under_100_mb() {
    let dir = common::scratch_dir("input_limits_bomb");
    let bomb = dir.join("bomb.xopp");
    gzip_bomb(&bomb, 100);
    let size = std::fs::metadata(&bomb).unwrap().len();
    assert!((2_000_000..3_000_000).contains(&size), "{size} bytes");
    let out = dir.join("bomb.svg");
    let (code, err, rss) =
        run_measured(&["render", bomb.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    println!("{size}-byte gzip bomb refused at a peak of {:.1} MB resident", rss as f64 / 1e6);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("bomb.xopp: gzip stream: gzip data inflates to more than"), "{err}");
    assert!(err.contains(&MAX_INPUT_BYTES.to_string()) && err.contains("--no-limits"), "{err}");
    assert!(rss < 100_000_000, "peak resident {rss} bytes");
    assert!(!out.exists());
    let (code, err, _) = run_measured(&["inspect", bomb.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("gzip data inflates to more than"), "{err}");
}

#[test]
fn a_file_past_the_byte_cap_is_refused_before_reading() {
    let dir = common::scratch_dir("input_limits_bytes");
    let big = dir.join("big.json");
    // Sparse: no disk space, no time; refused from its size alone.
    std::fs::File::create(&big).unwrap().set_len(MAX_INPUT_BYTES + 1).unwrap();
    let out = dir.join("big.svg");
    let (code, err, rss) =
        run_measured(&["render", big.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    let expected = format!(
        "big.json: {} bytes, more than the limit of {MAX_INPUT_BYTES}",
        MAX_INPUT_BYTES + 1
    );
    assert!(err.contains(&expected) && err.contains("--no-limits"), "{err}");
    assert!(rss < 100_000_000, "peak resident {rss} bytes");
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

#[test]
fn samples_past_the_cap_are_refused_before_they_are_built() {
    let dir = common::scratch_dir("input_limits_samples");
    // One stroke of MAX_SAMPLES + 1 points: 20 MB of text, 280 MB once built as samples.
    let file = dir.join("long.xopp");
    let points = "0 0 ".repeat(MAX_SAMPLES + 1);
    let xml = format!(
        "<xournal><page width=\"100\" height=\"100\"><stroke width=\"1\">{points}</stroke>\
         </page></xournal>"
    );
    std::fs::write(&file, xml).unwrap();
    let out = dir.join("long.svg");
    let (code, err, rss) =
        run_measured(&["render", file.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    println!("{MAX_SAMPLES} + 1 samples refused at a peak of {:.1} MB", rss as f64 / 1e6);
    assert_eq!(code, Some(2), "{err}");
    let expected = format!("long.xopp: line 1, stroke 1: more than {MAX_SAMPLES} samples");
    assert!(err.contains(&expected) && err.contains("--no-limits"), "{err}");
    assert!(rss < 150_000_000, "peak resident {rss} bytes");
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
