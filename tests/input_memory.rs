//! Refusing untrusted inputs holds little memory: a gzip bomb, a file past the byte cap and a
//! stroke past the sample cap, each measured as the real binary's peak resident memory.
//!
//! A child's peak (`wait4`'s `ru_maxrss`) counts the memory of this test process at the
//! moment it started the child (the child shares it until it execs), so these tests live in
//! a binary of their own and build their inputs in small pieces: nothing here holds more
//! than a few MB.

mod common;

use std::io::Write;
use std::path::Path;

use bristle::input::{MAX_INPUT_BYTES, MAX_SAMPLES};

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
    let zeros = vec![0u8; 1 << 20];
    for _ in 0..24 {
        encoder.write_all(&zeros).unwrap();
    }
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
fn samples_past_the_cap_are_refused_before_they_are_built() {
    let dir = common::scratch_dir("input_limits_samples");
    // One stroke of MAX_SAMPLES + 1 points: 20 MB of text, 280 MB once built as samples.
    let file = dir.join("long.xopp");
    let mut xml = std::io::BufWriter::new(std::fs::File::create(&file).unwrap());
    xml.write_all(b"<xournal><page width=\"100\" height=\"100\"><stroke width=\"1\">").unwrap();
    for _ in 0..=MAX_SAMPLES {
        xml.write_all(b"0 0 ").unwrap();
    }
    xml.write_all(b"</stroke></page></xournal>").unwrap();
    xml.flush().unwrap();
    drop(xml);
    let out = dir.join("long.svg");
    let (code, err, rss) =
        run_measured(&["render", file.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    println!("{MAX_SAMPLES} + 1 samples refused at a peak of {:.1} MB", rss as f64 / 1e6);
    assert_eq!(code, Some(2), "{err}");
    let expected = format!("long.xopp: line 1, stroke 1: more than {MAX_SAMPLES} samples");
    assert!(err.contains(&expected) && err.contains("--no-limits"), "{err}");
    assert!(rss < 150_000_000, "peak resident {rss} bytes");
}

#[test]
fn json_trees_past_the_value_cap_are_refused_before_they_are_built() {
    use bristle::input::JSON_VALUES_PER_SAMPLE;
    let dir = common::scratch_dir("input_memory_json_values");
    // A perfect-freehand point array of MAX_SAMPLES + 1 points, four JSON values each: 75 MB of
    // text that would be 5 GB as a tree.
    let file = dir.join("points.json");
    let mut json = std::io::BufWriter::new(std::fs::File::create(&file).unwrap());
    json.write_all(b"[[1.5,2.5,0.5]").unwrap();
    for _ in 0..MAX_SAMPLES {
        json.write_all(b",[1.5,2.5,0.5]").unwrap();
    }
    json.write_all(b"]").unwrap();
    json.flush().unwrap();
    drop(json);
    let out = dir.join("points.svg");
    let (code, err, rss) =
        run_measured(&["render", file.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    println!(
        "a JSON tree of {MAX_SAMPLES} + 1 points refused at a peak of {:.1} MB",
        rss as f64 / 1e6
    );
    assert_eq!(code, Some(2), "{err}");
    let values = 4 * (MAX_SAMPLES + 1);
    let expected = format!(
        "points.json: {values} JSON values, more than the limit of {}",
        JSON_VALUES_PER_SAMPLE * MAX_SAMPLES
    );
    assert!(err.contains(&expected) && err.contains("--no-limits"), "{err}");
    assert!(rss < 200_000_000, "peak resident {rss} bytes");
    assert!(!out.exists());
}
