//! The numeric options' ranges: at each end and just inside it a render runs, just outside it
//! `bristle render` refuses at once (exit 2, one line naming the option, the value and the
//! range) instead of running away (a 1e-9 mm fit tolerance once filled 23 GB). Brush files
//! get the same ranges, the error naming the file and the field.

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

/// A one-sample dab with two bristles (unless the option is `bristles`): the cheapest real
/// render, to SVG, or to PNG for the raster options.
fn render(option: &str, value: &str) -> (std::process::Output, Duration, PathBuf) {
    let input =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/json/perfect_freehand_onePoint.json");
    let raster = ["dpi", "load", "wetness", "mixing"].contains(&option);
    let name = format!("{option}-{}", value.replace('/', "of"));
    let out = out_file(&format!("{name}.{}", if raster { "png" } else { "svg" }));
    let _ = std::fs::remove_file(&out);
    // `--option=value`, so that a negative value reaches the check instead of clap's parser.
    let flag = format!("--{option}={value}");
    let mut args = vec!["render", input.to_str().unwrap(), "-o", out.to_str().unwrap(), &flag];
    if option != "bristles" {
        args.extend(["--bristles", "2"]);
    }
    if option == "dpi" {
        // A small brush and no margin keep the 4800 dpi canvas small.
        args.extend(["--margin", "0", "--size", "1", "--length", "1"]);
    }
    let (o, t) = bristle(&args);
    (o, t, out)
}

/// Every numeric option of `render`: (option, lowest, highest, just inside each end, just
/// outside each end).
type Range = (&'static str, [&'static str; 2], [&'static str; 2], [&'static str; 2]);
const RANGES: [Range; 19] = [
    ("tolerance", ["0.001", "10"], ["0.0011", "9.9"], ["0.0009", "10.5"]),
    ("margin", ["0", "1000"], ["0.1", "999"], ["-1", "1001"]),
    ("physics-step", ["0.001", "10"], ["0.0011", "9.9"], ["1e-9", "11"]),
    ("physics-tolerance", ["0.0001", "10"], ["0.00011", "9.9"], ["0.00009", "20"]),
    ("stamp-spacing", ["0.001", "10"], ["0.0011", "9.9"], ["0.0009", "10.5"]),
    ("vertices", ["3", "64"], ["4", "63"], ["2", "65"]),
    ("window-poses", ["1000", "100000000"], ["1001", "99999999"], ["999", "100000001"]),
    ("dpi", ["10", "4800"], ["11", "4799"], ["9.9", "4801"]),
    ("load", ["0", "1"], ["0.01", "0.99"], ["-0.01", "1.01"]),
    ("wetness", ["0", "1"], ["0.01", "0.99"], ["-0.01", "1.01"]),
    ("mixing", ["0", "1"], ["0.01", "0.99"], ["-0.01", "1.01"]),
    ("size", ["0.1", "300"], ["0.11", "299"], ["0.09", "301"]),
    ("length", ["0.5", "300"], ["0.51", "299"], ["0.49", "301"]),
    ("bristles", ["1", "4096"], ["2", "4095"], ["0", "4097"]),
    ("stiffness", ["0", "1"], ["0.01", "0.99"], ["-0.01", "1.01"]),
    ("thickness", ["0", "1"], ["0.01", "0.99"], ["-0.01", "1.01"]),
    ("opacity", ["0", "1"], ["0.01", "0.99"], ["-0.01", "1.01"]),
    // Any 64-bit seed is a seed; outside u64 the parser refuses it (no range to name).
    ("seed", ["0", "18446744073709551615"], ["1", "18446744073709551614"], ["-1", "1e3"]),
    // Shard K of N: K from 1 to N.
    ("shard", ["1/1", "3/3"], ["1/2", "2/3"], ["0/1", "2/1"]),
];

#[test]
fn each_option_renders_at_and_just_inside_the_ends_of_its_range() {
    for (option, ends, inside, _) in RANGES {
        for value in ends.into_iter().chain(inside) {
            let (o, _, out) = render(option, value);
            assert!(
                o.status.success(),
                "--{option} {value}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            // A shard other than the first of a one-input run selects nothing to render.
            let selected = option != "shard" || value.starts_with("1/");
            assert_eq!(out.exists(), selected, "--{option} {value}");
            if selected {
                assert!(std::fs::metadata(&out).unwrap().len() > 0, "--{option} {value}");
            }
        }
    }
}

#[test]
fn each_option_outside_its_range_is_refused_at_once() {
    let mut cases: Vec<(&str, &str)> =
        RANGES.iter().flat_map(|r| [(r.0, r.3[0]), (r.0, r.3[1])]).collect();
    cases.extend([
        ("tolerance", "1e-9"),
        ("stamp-spacing", "1e-9"),
        ("dpi", "1e9"),
        ("tolerance", "NaN"),
        ("physics-step", "-1"),
        ("size", "inf"),
    ]);
    for (option, value) in cases {
        let (o, took, out) = render(option, value);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--{option} {value}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "--{option} {value}: {err}");
        assert!(err.contains(&format!("--{option}")), "--{option} {value}: {err}");
        // The value as typed, or as the number it parses to (1e-9 shows as 0.000000001).
        let parsed = value.parse::<f64>().map(|v| v.to_string()).unwrap_or_default();
        assert!(err.contains(value) || err.contains(&parsed), "--{option} {value}: {err}");
        if !["seed", "shard"].contains(&option) {
            assert!(err.contains(" must be in ") && err.contains(" ..= "), "{err}");
        }
        assert!(took < Duration::from_secs(1), "--{option} {value} took {took:?}");
        assert!(!out.exists(), "--{option} {value} left {}", out.display());
    }
}

#[test]
fn bench_checks_its_options_before_any_work() {
    for (flag, value) in [("--repeats", "0"), ("--repeats", "101"), ("--physics-step", "1e-9")] {
        let out_dir = out_file(&format!("bench{flag}{value}"));
        let args = ["bench", "--quick", "--out", out_dir.to_str().unwrap(), flag, value];
        let (o, took) = bristle(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(flag) && err.contains(" must be in "), "{err}");
        assert!(took < Duration::from_secs(1), "{flag} {value} took {took:?}");
        assert!(!out_dir.exists());
    }
}

#[test]
fn the_thread_count_has_a_range_too() {
    let input =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/json/perfect_freehand_onePoint.json");
    let out = out_file("threads.svg");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let most = cores.max(256);
    let run = |threads: &str| {
        let _ = std::fs::remove_file(&out);
        let start = Instant::now();
        let o = Command::new(env!("CARGO_BIN_EXE_bristle"))
            .args(["render", input.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        (o, start.elapsed())
    };
    // 0 is rayon's "one thread per core".
    for threads in ["0".to_string(), "1".into(), most.to_string()] {
        let (o, _) = run(&threads);
        assert!(o.status.success(), "{threads}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(out.exists(), "{threads}");
    }
    for threads in [(most + 1).to_string(), "5000".into(), "-1".into(), "many".into()] {
        let (o, took) = run(&threads);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{threads}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        let expected = format!("RAYON_NUM_THREADS must be in 0 ..= {most} threads, got {threads}");
        assert!(err.contains(&expected), "{err}");
        assert!(took < Duration::from_secs(1), "{threads} took {took:?}");
        assert!(!out.exists());
    }
}

/// The round-point preset as JSON, with `field` (a dotted path) set to `value`.
fn brush_file(field: &str, value: serde_json::Value) -> PathBuf {
    let (o, _) = bristle(&["brushes", "--save", "round-point"]);
    assert!(o.status.success());
    let mut brush: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut slot = &mut brush;
    for key in field.split('.') {
        slot = &mut slot[key];
    }
    *slot = value;
    let path = out_file(&format!("brush-{field}-{}.json", slot));
    std::fs::write(&path, serde_json::to_vec_pretty(&brush).unwrap()).unwrap();
    path
}

#[test]
fn brush_files_get_the_same_ranges_naming_the_file_and_the_field() {
    use serde_json::json;
    let input =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/json/perfect_freehand_onePoint.json");
    // (field, in range at the ends, just outside).
    let cases: [(&str, [serde_json::Value; 2], [serde_json::Value; 2]); 8] = [
        ("size_mm", [json!(0.1), json!(300)], [json!(0.09), json!(301)]),
        ("length_mm", [json!(0.5), json!(300)], [json!(0.49), json!(301)]),
        ("bristles", [json!(1), json!(4)], [json!(0), json!(4097)]),
        ("stiffness", [json!(0), json!(1)], [json!(-0.01), json!(1.01)]),
        ("thickness", [json!(0), json!(1)], [json!(-0.01), json!(1.01)]),
        ("opacity", [json!(0), json!(1)], [json!(-0.01), json!(1.01)]),
        ("jitter_deg", [json!(0), json!(30)], [json!(-1), json!(31)]),
        ("tip.fan_spread_deg", [json!(0), json!(170)], [json!(-1), json!(171)]),
    ];
    let out = out_file("brush-file.svg");
    for (field, inside, outside) in cases {
        for (value, ok) in inside.into_iter().map(|v| (v, true)).chain(outside.map(|v| (v, false)))
        {
            let _ = std::fs::remove_file(&out);
            let brush = brush_file(field, value.clone());
            let mut args = vec!["render", input.to_str().unwrap(), "-o", out.to_str().unwrap()];
            args.extend(["--brush", brush.to_str().unwrap()]);
            if field != "bristles" {
                args.extend(["--bristles", "2"]);
            }
            let (o, took) = bristle(&args);
            let err = String::from_utf8_lossy(&o.stderr);
            if ok {
                assert!(o.status.success(), "{field} {value}: {err}");
                assert!(out.exists(), "{field} {value}");
                continue;
            }
            assert_eq!(o.status.code(), Some(2), "{field} {value}: {err}");
            assert_eq!(err.trim().lines().count(), 1, "{err}");
            let expected = format!("{}: {field}: must be in ", brush.display());
            assert!(err.contains(&expected), "{field} {value}: {err}");
            assert!(err.contains(&format!("got {value}")), "{field} {value}: {err}");
            assert!(took < Duration::from_secs(1), "{field} {value} took {took:?}");
            assert!(!out.exists());
        }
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
fn bench_refuses_a_setting_estimated_past_the_limits_before_any_work() {
    // 100 m: 25.6 million bristle steps and poses at the default 0.25 mm step; at the quick
    // bench's 0.125 mm setting a stamp falls at each step, 51.2 million poses.
    let input = out_file("hundred-metres.json");
    let json = r#"{"version": 1, "units": "mm", "strokes": [{"samples": [
        {"x": 0, "y": 0, "pressure": 0.5}, {"x": 100000, "y": 0, "pressure": 0.5}]}]}"#;
    std::fs::write(&input, json).unwrap();
    let out_dir = out_file("bench-hundred-metres");
    let args = ["bench", input.to_str().unwrap(), "--quick", "--out", out_dir.to_str().unwrap()];
    let (o, took) = bristle(&[&args[..], &["--knobs", "physics_step_mm"]].concat());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("hundred-metres.json: the bench's physics_step_mm 0.125 run"), "{err}");
    assert!(
        err.contains("51200064 contact poses (limit 50000000)") && err.contains("--no-limits"),
        "{err}"
    );
    assert!(took < Duration::from_secs(1), "took {took:?}");
    assert!(!out_dir.exists());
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
