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

/// Tip of the elastica phi'' = -alpha cos(phi), phi(0) = 0, phi'(1) = 0 (phi: downward angle,
/// s in units of L), by shooting on phi'(0) with RK4: returns (x / L, downward deflection / L).
fn elastica_tip(alpha: f64) -> (f64, f64) {
    let integrate = |kappa: f64| {
        let steps = 2000;
        let ds = 1.0 / steps as f64;
        let deriv = |s: [f64; 4]| [s[1], -alpha * s[0].cos(), s[0].cos(), s[0].sin()];
        let mut s = [0.0, kappa, 0.0, 0.0];
        for _ in 0..steps {
            let add = |a: [f64; 4], b: [f64; 4], f: f64| {
                [a[0] + f * b[0], a[1] + f * b[1], a[2] + f * b[2], a[3] + f * b[3]]
            };
            let k1 = deriv(s);
            let k2 = deriv(add(s, k1, ds / 2.0));
            let k3 = deriv(add(s, k2, ds / 2.0));
            let k4 = deriv(add(s, k3, ds));
            for i in 0..4 {
                s[i] += ds / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        s
    };
    let (mut lo, mut hi) = (0.0, alpha);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if integrate(mid)[1] < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let s = integrate(0.5 * (lo + hi));
    (s[2], s[3])
}

#[test]
fn elastica_reference_reproduces_known_values() {
    // Small load: linear theory y = alpha / 3.
    let (_, y) = elastica_tip(0.01);
    assert!((y / (0.01 / 3.0) - 1.0).abs() < 1e-3);
    // Bisshopp & Drucker (1945): alpha = 1 gives y/L = 0.30172, x/L = 0.94342... (tabulated
    // 1 - x/L = 0.05643).
    let (x, y) = elastica_tip(1.0);
    assert!((y - 0.30172).abs() < 2e-4, "{y}");
    assert!((1.0 - x - 0.05643).abs() < 2e-4, "{x}");
}

#[test]
fn large_deflection_matches_the_elastica_up_to_alpha_10() {
    for alpha in [1.0, 4.0, 10.0] {
        let p = alpha * ei() / (L * L);
        let r = run(static_scenario(20, [0.0, 0.0, 0.0], [0.0, 0.0, -p]));
        let (x_ref, y_ref) = elastica_tip(alpha);
        let (x, y) = (r.tip_m[0] / L, -r.tip_m[2] / L);
        eprintln!("alpha {alpha}: x {x} vs {x_ref}, y {y} vs {y_ref} ({} steps)", r.steps);
        assert!((x / x_ref - 1.0).abs() < 0.02, "alpha {alpha}: x {x} vs {x_ref}");
        assert!((y / y_ref - 1.0).abs() < 0.02, "alpha {alpha}: y {y} vs {y_ref}");
    }
}

#[test]
fn first_natural_frequency_matches_beam_theory() {
    let r = run(json!({
        "rod": {"length_m": L, "segments": 20, "radius_m": R,
                "youngs_modulus_pa": E, "density_kg_m3": RHO},
        "clamp": {"position_m": [0, 0, 0], "direction": [1, 0, 0]},
        "initial_velocity_m_s": [0, 0, 0.01],
        "dt_s": 1e-5,
        "duration_s": 0.2,
        "record_every": 1
    }));
    let traj = r.trajectory.unwrap();
    // Zero crossings of the tip's z, linearly interpolated.
    let mut crossings = Vec::new();
    for w in traj.windows(2) {
        let (z0, z1) = (w[0].tip_m[2], w[1].tip_m[2]);
        if z0 != 0.0 && (z0 < 0.0) != (z1 < 0.0) {
            crossings.push(w[0].t_s + (w[1].t_s - w[0].t_s) * z0 / (z0 - z1));
        }
    }
    assert!(crossings.len() >= 10, "{} crossings", crossings.len());
    let half_periods = (crossings.len() - 1) as f64;
    let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / half_periods;
    let omega = 1.8751f64.powi(2) * (ei() / (line_density() * L.powi(4))).sqrt();
    let expected = 2.0 * std::f64::consts::PI / omega;
    eprintln!("period {period} vs {expected}");
    assert!((period / expected - 1.0).abs() < 0.02, "{period} vs {expected}");
}

fn column_lateral_tip(load_over_euler: f64) -> f64 {
    let p_euler = std::f64::consts::PI.powi(2) * ei() / (4.0 * L * L);
    let p = load_over_euler * p_euler;
    // Axial compression along -x with a tiny lateral imperfection.
    let r = run(static_scenario(20, [0.0, 0.0, 0.0], [-p, 0.0, -1e-4 * p]));
    eprintln!("P/Pcr {load_over_euler}: tip {:?} ({} steps)", r.tip_m, r.steps);
    r.tip_m[2].abs() / L
}

#[test]
fn column_buckles_at_the_euler_load() {
    let below = column_lateral_tip(0.97);
    let above = column_lateral_tip(1.03);
    assert!(below < 0.01, "stays straight below the Euler load: {below}");
    assert!(above > 0.1, "buckles above it: {above}");
}
