//! `bristle poses` (hidden; `render --poses` shares its format) end to end: poses JSON in the
//! documented shape, `--stats`, determinism, brush options, and every fixture and corpus
//! recording yielding poses.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bristle(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bristle")).args(args).output().unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bristle-stroke-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn fixture(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures").join(rel).to_str().unwrap().into()
}

fn poses(input: &str, extra: &[&str]) -> (serde_json::Value, serde_json::Value) {
    let tag =
        format!("{}-{}", Path::new(input).file_name().unwrap().to_string_lossy(), extra.join("_"));
    let out_file = tmp(&format!("poses-{tag}.json"));
    let stats_file = tmp(&format!("stats-{tag}.json"));
    let mut args = vec!["render", input, "--poses", out_file.to_str().unwrap()];
    args.extend(["--stats", stats_file.to_str().unwrap()]);
    args.extend(extra);
    let out = bristle(&args);
    assert!(out.status.success(), "{input}: {}", String::from_utf8_lossy(&out.stderr));
    let poses = serde_json::from_slice(&std::fs::read(&out_file).unwrap()).unwrap();
    let stats = serde_json::from_slice(&std::fs::read(&stats_file).unwrap()).unwrap();
    (poses, stats)
}

#[test]
fn poses_file_has_the_documented_shape_and_stats_count_it() {
    let input = fixture("json/example.json");
    let (poses, stats) = poses(&input, &["--brush", "round-blunt", "--bristles", "20"]);
    let strokes = poses["strokes"].as_array().unwrap();
    assert_eq!(strokes.len(), 2);
    let mut contacts = 0;
    let mut stamps = 0;
    for stroke in strokes {
        let bristles = stroke["bristles"].as_array().unwrap();
        assert_eq!(bristles.len(), 20);
        stamps += stroke["stamp_count"].as_u64().unwrap();
        for (i, b) in bristles.iter().enumerate() {
            assert_eq!(b["id"], i as u64);
            assert!(b["diameter_mm"].as_f64().unwrap() > 0.0);
            for run in b["runs"].as_array().unwrap() {
                for pose in run.as_array().unwrap() {
                    contacts += 1;
                    let r = pose["radii_mm"].as_array().unwrap();
                    let (a, bb) = (r[0].as_f64().unwrap(), r[1].as_f64().unwrap());
                    assert!(a >= bb && bb > 0.0);
                    assert!(pose["t_s"].is_f64() && pose["angle_rad"].is_f64());
                    assert_eq!(pose["center_mm"].as_array().unwrap().len(), 2);
                }
            }
        }
    }
    assert!(contacts > 0);
    for key in ["physics_steps", "bristle_steps", "stamps", "contacts"] {
        assert!(stats[key].is_u64(), "{key} missing in {stats}");
    }
    assert_eq!(stats["contacts"].as_u64().unwrap(), contacts);
    assert_eq!(stats["stamps"].as_u64().unwrap(), stamps);
}

#[test]
fn same_input_same_bytes_and_options_take_effect() {
    let input = fixture("json/perfect_freehand_waves.json");
    let a = tmp("a.json");
    let b = tmp("b.json");
    for out in [&a, &b] {
        let o = bristle(&["render", &input, "--poses", out.to_str().unwrap(), "--bristles", "16"]);
        assert!(o.status.success());
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let (thin, _) = poses(&input, &["--bristles", "16", "--thickness", "0.2", "--seed", "9"]);
    let d = thin["strokes"][0]["bristles"][0]["diameter_mm"].as_f64().unwrap();
    let (full, _) = poses(&input, &["--bristles", "16", "--thickness", "1"]);
    let d_full = full["strokes"][0]["bristles"][0]["diameter_mm"].as_f64().unwrap();
    assert!((d / d_full - 0.28).abs() < 1e-9, "{d} vs {d_full}");
}

#[test]
fn stats_to_stdout_and_bad_options_exit_2() {
    let input = fixture("json/perfect_freehand_onePoint.json");
    let out_file = tmp("one.json");
    let out = bristle(&["render", &input, "--poses", out_file.to_str().unwrap(), "--stats", "-"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stats: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(stats["physics_steps"].as_u64().unwrap() > 0);
    for bad in [&["--stiffness", "2"][..], &["--bristles", "5000"], &["--physics-step", "0"]] {
        let target = tmp("never.json");
        let mut args = vec!["render", &input, "--poses", target.to_str().unwrap()];
        args.extend(bad);
        let out = bristle(&args);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(!target.exists(), "no output on error");
        assert_eq!(String::from_utf8(out.stderr).unwrap().lines().count(), 1);
    }
}

/// Every fixture and corpus recording (fast settings: 8 bristles, 1 mm physics steps).
#[test]
fn every_fixture_and_corpus_file_yields_poses() {
    let mut files: Vec<PathBuf> = Vec::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for dir in
        ["fixtures/json", "fixtures/inkml", "fixtures/mypaint", "fixtures/xopp", "fixtures/svg"]
    {
        files.extend(std::fs::read_dir(root.join(dir)).unwrap().map(|e| e.unwrap().path()));
    }
    // BRISTLE_CORPUS overrides the location (e.g. from a git worktree elsewhere).
    let corpus = std::env::var_os("BRISTLE_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("../shared/corpus"));
    if corpus.is_dir() {
        for dir in ["inkml", "mypaint", "xopp"] {
            files.extend(std::fs::read_dir(corpus.join(dir)).unwrap().map(|e| e.unwrap().path()));
        }
    } else {
        println!("skipping ../shared/corpus: not present");
    }
    files.sort();
    let fast = ["--bristles", "8", "--physics-step", "1", "--stamp-spacing", "2"];
    for file in &files {
        let (poses, stats) = poses(file.to_str().unwrap(), &fast);
        let strokes = poses["strokes"].as_array().unwrap();
        assert!(!strokes.is_empty(), "{}", file.display());
        println!(
            "{}: {} strokes, {} stamps, {} contacts",
            file.file_name().unwrap().to_string_lossy(),
            strokes.len(),
            stats["stamps"],
            stats["contacts"]
        );
        assert!(stats["stamps"].as_u64().unwrap() >= strokes.len() as u64);
    }
    assert!(files.len() >= 11);
}
