//! Canvas contact: friction makes a dragged rod trail, no friction does not, and nothing goes
//! through the canvas. Runs through the scenario runner the CLI uses.

use bristle::physics::scenario::{RodRunResult, Scenario};
use serde_json::json;

const L: f64 = 0.02;

fn drag(friction: f64) -> RodRunResult {
    let dir = [0.0, 0.3, -1.0];
    let v = json!({
        "rod": {"length_m": L, "segments": 12, "radius_m": 1e-4,
                "youngs_modulus_pa": 3e9, "density_kg_m3": 1150},
        "clamp": {"position_m": [0, 0, 0.012], "direction": dir},
        "canvas": {"point_m": [0, 0, 0], "normal": [0, 0, 1], "friction": friction},
        "clamp_motion": [
            {"t_s": 0.0, "position_m": [0, 0, 0.012], "direction": dir},
            {"t_s": 0.2, "position_m": [0.02, 0, 0.012], "direction": dir}
        ],
        "damping_per_s": 100.0,
        "dt_s": 1e-4,
        "duration_s": 0.2
    });
    Scenario::from_json(&serde_json::to_vec(&v).unwrap()).unwrap().run().unwrap()
}

#[test]
fn dragged_rod_trails_with_friction_and_not_without() {
    for friction in [0.0, 0.5] {
        let r = drag(friction);
        let clamp_x = r.positions_m[1][0];
        let lag = (r.tip_m[0] - clamp_x) / L;
        let min_d = r.min_canvas_distance_m.unwrap();
        eprintln!("mu {friction}: lag {lag}, min distance {min_d}, strain {}", r.max_edge_strain);
        assert!((clamp_x - 0.02).abs() < 1e-12);
        if friction == 0.0 {
            assert!(lag.abs() < 0.01, "no friction, no trailing: {lag}");
        } else {
            assert!(lag < -0.1, "friction makes the tip trail: {lag}");
        }
        assert!(min_d > -1e-9, "below the canvas by {min_d}");
        assert!(min_d < 1e-6, "the rod touches the canvas: {min_d}");
        assert!(r.max_edge_strain < 1e-6);
    }
}
