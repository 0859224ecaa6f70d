//! Beam theory against `bristle rod` scenarios (run through the same runner as the CLI).

use bristle::physics::scenario::{RodRunResult, Scenario};
use serde_json::json;

const L: f64 = 0.02;
const R: f64 = 5e-5;
const E: f64 = 3e9;
const RHO: f64 = 1150.0;

fn ei() -> f64 {
    E * std::f64::consts::PI * R.powi(4) / 4.0
}

fn line_density() -> f64 {
    RHO * std::f64::consts::PI * R * R
}

fn run(v: serde_json::Value) -> RodRunResult {
    let bytes = serde_json::to_vec(&v).unwrap();
    Scenario::from_json(&bytes).unwrap().run().unwrap()
}

fn static_scenario(segments: usize, gravity: [f64; 3], tip: [f64; 3]) -> serde_json::Value {
    json!({
        "rod": {"length_m": L, "segments": segments, "radius_m": R,
                "youngs_modulus_pa": E, "density_kg_m3": RHO},
        "clamp": {"position_m": [0, 0, 0], "direction": [1, 0, 0]},
        "gravity_m_s2": gravity,
        "tip_force_n": tip,
        "damping_per_s": 400.0,
        "dt_s": 1e-3,
        "duration_s": 20.0,
        "until_rest": true
    })
}

#[test]
fn small_deflection_tip_load_matches_pl3_over_3ei() {
    let p = 1e-3 * ei() / (L * L);
    let r = run(static_scenario(20, [0.0, 0.0, 0.0], [0.0, 0.0, -p]));
    let expected = p * L.powi(3) / (3.0 * ei());
    let got = -r.tip_m[2];
    eprintln!("tip load: {got} vs {expected} ({} steps)", r.steps);
    assert!((got / expected - 1.0).abs() < 0.01, "{got} vs {expected}");
}

#[test]
fn small_deflection_self_weight_matches_ql4_over_8ei() {
    // Choose g so that q L^3 / EI = 1e-3.
    let g = 1e-3 * ei() / (line_density() * L.powi(3));
    let r = run(static_scenario(20, [0.0, 0.0, -g], [0.0, 0.0, 0.0]));
    let q = line_density() * g;
    let expected = q * L.powi(4) / (8.0 * ei());
    let got = -r.tip_m[2];
    eprintln!("self weight: {got} vs {expected} ({} steps)", r.steps);
    assert!((got / expected - 1.0).abs() < 0.01, "{got} vs {expected}");
}
