//! `bristle brushes`: listing (text, JSON), saving a preset, editing it and loading it back,
//! and errors for bad brush files, through the real binary.

use std::process::Command;

fn bristle(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bristle")).args(args).output().unwrap()
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("bristle-brush-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn lists_the_ten_presets_as_text_and_json() {
    let out = bristle(&["brushes"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for name in bristle::brush::preset_names() {
        assert!(text.lines().any(|l| l.starts_with(name)), "{name} missing from\n{text}");
    }
    let out = bristle(&["brushes", "--json"]);
    assert!(out.status.success());
    let list: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let list = list.as_array().unwrap();
    assert_eq!(list.len(), 10);
    assert_eq!(list[0]["name"], "round-point");
    assert_eq!(list[9]["name"], "flat-fan");
    assert_eq!(list[9]["tip"]["fan_spread_deg"], 70.0);
    assert_eq!(list[0]["bristles"], 64);
    assert!(list[0]["bristle_diameter_mm"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_saved_preset_can_be_edited_and_used() {
    let out = bristle(&["brushes", "--save", "flat-angle"]);
    assert!(out.status.success());
    let mut params: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(params["name"], "flat-angle");
    params["bristles"] = 12.into();
    params["color"] = "#ff8800".into();
    let file = tmp("edited.json");
    std::fs::write(&file, serde_json::to_vec_pretty(&params).unwrap()).unwrap();
    let file = file.to_str().unwrap();
    // Loading it back through --save prints the same parameters.
    let out = bristle(&["brushes", "--save", file]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let back: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(back, params);
    // --out writes the file atomically.
    let saved = tmp("saved.json");
    let out = bristle(&["brushes", "--save", "round-fan", "--out", saved.to_str().unwrap()]);
    assert!(out.status.success());
    let saved: serde_json::Value = serde_json::from_slice(&std::fs::read(saved).unwrap()).unwrap();
    assert_eq!(saved["name"], "round-fan");
}

#[test]
fn bad_brushes_are_one_line_errors_with_exit_code_2() {
    let bad_json = tmp("bad.json");
    std::fs::write(&bad_json, "{\n  \"size_mm\": 4,\n  \"bristels\": 3\n}\n").unwrap();
    let bad_value = tmp("zero.json");
    std::fs::write(&bad_value, r#"{"bristles": 0}"#).unwrap();
    let cases: [(&str, &str); 3] = [
        (bad_json.to_str().unwrap(), "line 3"),
        (bad_value.to_str().unwrap(), "zero.json: bristles: must be in 1 ..= 4096, got 0"),
        ("round-pointy", "unknown brush"),
    ];
    for (brush, expected) in cases {
        let out = bristle(&["brushes", "--save", brush]);
        assert_eq!(out.status.code(), Some(2), "{brush}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(expected), "{err}");
        assert!(out.stdout.is_empty());
    }
}
