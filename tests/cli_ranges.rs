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
const RANGES: [(&str, &str, &str, &str, &str); 4] = [
    ("tolerance", "0.001", "10", "0.0009", "10.5"),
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
