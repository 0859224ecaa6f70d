//! The numeric knobs' ranges: at each end a render runs, just outside it `bristle render`
//! refuses at once (exit 2, one line naming the option, the value and the range) instead of
//! running away (a 1e-9 mm fit tolerance once filled 23 GB).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn bristle(args: &[&str]) -> (std::process::Output, Duration) {
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_bristle")).args(args).output().unwrap();
    (out, start.elapsed())
}

fn out_file(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bristle-cli-ranges-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A one-sample dab with two bristles: the cheapest real render.
fn render(option: &str, value: &str) -> (std::process::Output, Duration, PathBuf) {
    let input =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/json/perfect_freehand_onePoint.json");
    let out = out_file(&format!("{option}-{value}.svg"));
    let _ = std::fs::remove_file(&out);
    // `--option=value`, so that a negative value reaches the check instead of clap's parser.
    let flag = format!("--{option}={value}");
    let args =
        ["render", input.to_str().unwrap(), "-o", out.to_str().unwrap(), "--bristles", "2", &flag];
    let (o, t) = bristle(&args);
    (o, t, out)
}

/// (option, lowest, highest, a value below, a value above).
const RANGES: [(&str, &str, &str, &str, &str); 5] = [
    ("tolerance", "0.001", "10", "0.0009", "10.5"),
    ("margin", "0", "1000", "-1", "1001"),
    ("physics-step", "0.001", "10", "1e-9", "11"),
    ("physics-tolerance", "0.0001", "10", "0.00009", "20"),
    ("stamp-spacing", "0.01", "4", "1e-9", "4.5"),
];

#[test]
fn each_knob_renders_at_the_ends_of_its_range() {
    for (option, lo, hi, _, _) in RANGES {
        for value in [lo, hi] {
            let (o, _, out) = render(option, value);
            assert!(
                o.status.success(),
                "--{option} {value}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(std::fs::metadata(&out).unwrap().len() > 0, "--{option} {value}");
        }
    }
}

#[test]
fn each_knob_outside_its_range_is_refused_at_once() {
    let mut cases: Vec<(&str, &str)> =
        RANGES.iter().flat_map(|r| [(r.0, r.3), (r.0, r.4)]).collect();
    cases.extend([
        ("tolerance", "1e-9"),
        ("dpi", "1e9"),
        ("tolerance", "NaN"),
        ("physics-step", "-1"),
    ]);
    for (option, value) in cases {
        let (o, took, out) = render(option, value);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--{option} {value}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "--{option} {value}: {err}");
        assert!(err.contains(&format!("--{option}")), "--{option} {value}: {err}");
        assert!(took < Duration::from_secs(1), "--{option} {value} took {took:?}");
        assert!(!out.exists(), "--{option} {value} left {}", out.display());
    }
}

/// A stroke a kilometre long: 256 million bristle steps at the defaults.
fn kilometre_stroke() -> PathBuf {
    let path = out_file("kilometre.json");
    let json = r#"{"version": 1, "units": "mm", "strokes": [{"samples": [
        {"x": 0, "y": 0, "pressure": 0.5}, {"x": 1000000, "y": 0, "pressure": 0.5}]}]}"#;
    std::fs::write(&path, json).unwrap();
    path
}

#[test]
fn a_render_estimated_past_the_limits_is_refused_at_once() {
    let input = kilometre_stroke();
    let out = out_file("kilometre.svg");
    let _ = std::fs::remove_file(&out);
    let (o, took) = bristle(&["render", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("kilometre.json") && err.contains("256003648 bristle steps"), "{err}");
    assert!(err.contains("--physics-step") && err.contains("--no-limits"), "{err}");
    assert!(took < Duration::from_secs(1), "took {took:?}");
    assert!(!out.exists());
    // Fewer bristles bring it under the step limit (64 million), but at a fine stamp spacing
    // the poses (over 4 million stamps a bristle) still pass theirs.
    let (o, _) = bristle(&[
        "render",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--bristles",
        "16",
        "--stamp-spacing",
        "0.05",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("contact poses") && err.contains("--stamp-spacing"), "{err}");
}

#[test]
fn the_work_estimate_is_in_the_stats_and_near_the_work_done() {
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/json/example.json");
    let stats = out_file("example-stats.json");
    let svg = out_file("example.svg");
    let args = [
        "render",
        input.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--stats",
        stats.to_str().unwrap(),
    ];
    let (o, _) = bristle(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    let n = |k: &str| s[k].as_u64().unwrap_or_else(|| panic!("{k} in {s}")) as f64;
    // Measured: 39,040 estimated against 39,988 bristle steps, 25,984 against 21,890 poses.
    let (steps, poses) =
        (n("estimated_bristle_steps") / n("bristle_steps"), n("estimated_poses") / n("contacts"));
    assert!((0.5..2.0).contains(&steps) && (0.5..2.0).contains(&poses), "{steps} {poses}");
}

#[test]
fn a_raster_canvas_estimated_past_the_limit_is_refused_at_once() {
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/json/example.json");
    let png = out_file("huge.png");
    let _ = std::fs::remove_file(&png);
    let args = [
        "render",
        input.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--dpi",
        "4800",
        "--margin",
        "1000",
    ];
    let (o, took) = bristle(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("canvas pixels") && err.contains("--dpi"), "{err}");
    assert!(took < Duration::from_secs(1), "took {took:?}");
    assert!(!png.exists());
    // The same margin for SVG output needs no canvas and renders.
    let svg = out_file("huge-margin.svg");
    let (o, _) = bristle(&[
        "render",
        input.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--margin",
        "1000",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
