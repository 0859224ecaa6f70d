//! A long stroke renders to SVG in bounded memory: the pipeline simulates, sweeps and writes
//! a stroke at a time, and within one stroke hands its poses on in windows
//! (`--window-poses`), so a stroke five times longer peaks at about the same resident memory.
//!
//! A child's peak (`wait4`'s `ru_maxrss`) counts the memory of this test process at the
//! moment it started the child, so these tests live in a binary of their own and write their
//! inputs a line at a time: nothing here holds more than a few kB.

mod common;

use std::io::Write;
use std::path::Path;

/// Writes a one-stroke JSON recording `length_mm` long: rows 150 mm long, 12 mm apart, joined
/// by half circles, a sample every millimetre at 100 mm/s, pressed at 0.55 but for a 20 mm
/// landing and lift.
fn serpentine(path: &Path, length_mm: usize) {
    let (row, gap) = (150.0f64, 12.0f64);
    let per_row = row + std::f64::consts::PI * gap / 2.0;
    let mut file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    write!(file, r#"{{"version": 1, "units": "mm", "strokes": [{{"samples": ["#).unwrap();
    for i in 0..=length_mm {
        let s = i as f64;
        let k = (s / per_row).floor();
        let u = s - k * per_row;
        let forward = (k as usize).is_multiple_of(2);
        let y0 = 10.0 + k * gap;
        let (x, y) = if u < row {
            (10.0 + if forward { u } else { row - u }, y0)
        } else {
            let a = (u - row) / (gap / 2.0);
            let side = if forward { 1.0 } else { -1.0 };
            let cx = 10.0 + if forward { row } else { 0.0 };
            (cx + side * gap / 2.0 * a.sin(), y0 + gap / 2.0 - gap / 2.0 * a.cos())
        };
        let ramp = (i.min(length_mm - i) as f64 / 20.0).min(1.0);
        let pressure = 0.05 + 0.5 * ramp;
        let comma = if i == 0 { "" } else { "," };
        write!(
            file,
            r#"{comma}{{"t": {:.3}, "x": {x:.4}, "y": {y:.4}, "pressure": {pressure:.3}}}"#,
            s / 100.0
        )
        .unwrap();
    }
    write!(file, "]}}]}}").unwrap();
    file.flush().unwrap();
}

/// Renders `input` to `out` with a light schedule (1 mm physics steps and stamps) and a small
/// window, returning the peak resident memory in bytes.
fn render_measured(input: &Path, out: &Path, window: &str) -> u64 {
    let args = [
        "render",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--physics-step",
        "1",
        "--stamp-spacing",
        "1",
        "--window-poses",
        window,
    ];
    let (ended, err) = common::wait_with_stderr(common::spawn_bristle(&args));
    assert_eq!(ended.code, Some(0), "{err}");
    ended.max_rss_bytes
}

/// Here 0.5 m against 2.5 m, 64 bristles, 8192-pose windows; measured (dev build): 13.2 and
/// 14.7 MB (1.11x), and with one window for the whole stroke 14.7 and 46.3 MB (3.1x). In
/// release at 1 m and 5 m: 12.6 and 16.7 MB, without windows 21.6 and 87 MB.
#[test]
fn a_stroke_five_times_longer_peaks_at_under_one_and_a_half_times_the_memory() {
    let dir = common::scratch_dir("render_memory_long");
    let (short, long) = (dir.join("short.json"), dir.join("long.json"));
    serpentine(&short, 500);
    serpentine(&long, 2500);
    let short_rss = render_measured(&short, &dir.join("short.svg"), "8192");
    let long_rss = render_measured(&long, &dir.join("long.svg"), "8192");
    let ratio = long_rss as f64 / short_rss as f64;
    println!(
        "peak resident: 0.5 m {:.1} MB, 2.5 m {:.1} MB ({ratio:.2}x)",
        short_rss as f64 / 1e6,
        long_rss as f64 / 1e6
    );
    assert!(ratio <= 1.5, "2.5 m peaked at {ratio:.2}x the memory of 0.5 m");
    // Every bristle that touched is one path, written once, whatever the windows.
    let svg = std::fs::read_to_string(dir.join("long.svg")).unwrap();
    let ids: Vec<&str> =
        svg.split("<path id=\"").skip(1).filter_map(|s| s.split('"').next()).collect();
    let unique: std::collections::BTreeSet<&&str> = ids.iter().collect();
    assert!(ids.len() >= 10, "{} paths", ids.len());
    assert_eq!(unique.len(), ids.len(), "a bristle's windows are joined into one path");
    assert!(svg.starts_with("<?xml") && svg.ends_with("</svg>\n"));
}

/// The windows and cuts depend on pose counts only: the bytes are the same on one thread and
/// on two.
#[test]
fn windowed_output_is_the_same_on_any_number_of_threads() {
    let dir = common::scratch_dir("render_memory_threads");
    let input = dir.join("stroke.json");
    serpentine(&input, 600);
    let outputs: Vec<Vec<u8>> = ["1", "2"]
        .iter()
        .map(|threads| {
            let out = dir.join(format!("{threads}.svg"));
            let status = std::process::Command::new(env!("CARGO_BIN_EXE_bristle"))
                .args(["render", input.to_str().unwrap(), "-o", out.to_str().unwrap()])
                .args(["--physics-step", "1", "--stamp-spacing", "1", "--window-poses", "4096"])
                .env("RAYON_NUM_THREADS", threads)
                .status()
                .unwrap();
            assert!(status.success());
            std::fs::read(&out).unwrap()
        })
        .collect();
    assert!(outputs[0].len() > 1000);
    assert!(outputs[0] == outputs[1], "one thread and two wrote different bytes");
}
