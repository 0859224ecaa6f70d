//! `bristle rod` through the real binary: a scenario's JSON result, and one-line errors with
//! exit code 2 for bad scenarios.

use std::path::PathBuf;
use std::process::Command;

fn scenario_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bristle-physics-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn bristle_rod(path: &PathBuf) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bristle")).arg("rod").arg(path).output().unwrap()
}

const GOOD: &str = r#"{
  "rod": {"length_m": 0.02, "segments": 20, "radius_m": 5e-5,
          "youngs_modulus_pa": 3e9, "density_kg_m3": 1150},
  "clamp": {"position_m": [0, 0, 0], "direction": [1, 0, 0]},
  "tip_force_n": [0, 0, -3.6815538909255e-8],
  "damping_per_s": 400,
  "dt_s": 1e-3,
  "duration_s": 20,
  "until_rest": true,
  "record_every": 5
}"#;

#[test]
fn rod_command_prints_the_cantilever_result() {
    let path = scenario_file("cantilever.json", GOOD);
    let out = bristle_rod(&path);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // P L^2 / EI = 1e-3 (EI = 1.4726e-8 N m^2): tip deflection P L^3 / (3 EI).
    let ei = 3e9 * std::f64::consts::PI * 5e-5f64.powi(4) / 4.0;
    let expected = 3.6815538909255e-8 * 0.02f64.powi(3) / (3.0 * ei);
    let tip_z = v["tip_m"][2].as_f64().unwrap();
    assert!((-tip_z / expected - 1.0).abs() < 0.01, "{tip_z} vs {expected}");
    assert_eq!(v["positions_m"].as_array().unwrap().len(), 22);
    let steps = v["steps"].as_u64().unwrap();
    assert!(steps > 0 && steps < 20_000, "until_rest stops early: {steps}");
    assert!(v["max_edge_strain"].as_f64().unwrap() < 1e-9);
    assert!(v.get("min_canvas_distance_m").is_none());
    assert!(v["kinetic_energy_j"].as_f64().unwrap() < 1e-20);
    let traj = v["trajectory"].as_array().unwrap();
    assert_eq!(traj.len() as u64, 1 + steps / 5);
    assert_eq!(traj[0]["t_s"].as_f64(), Some(0.0));
}

#[test]
fn bad_scenarios_fail_with_one_line_and_exit_2() {
    let cases = [
        ("missing.json", GOOD.replace(r#""dt_s": 1e-3,"#, ""), "missing field `dt_s`"),
        (
            "negative.json",
            GOOD.replace(r#""length_m": 0.02"#, r#""length_m": -0.02"#),
            "rod.length_m",
        ),
        ("zero.json", GOOD.replace(r#""segments": 20"#, r#""segments": 0"#), "rod.segments"),
        ("huge.json", GOOD.replace("1e-3,", "1e999,"), "huge.json"),
        ("typo.json", GOOD.replace("until_rest", "until_reset"), "unknown field `until_reset`"),
        ("dir.json", GOOD.replace("[1, 0, 0]", "[0, 0, 0]"), "clamp.direction"),
    ];
    for (name, text, needle) in cases {
        let path = scenario_file(name, &text);
        let out = bristle_rod(&path);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{name}: {stderr}");
        assert!(stderr.contains(name), "{name}: {stderr}");
        assert!(stderr.contains(needle), "{name}: {stderr}");
        assert!(out.stdout.is_empty());
    }
}
