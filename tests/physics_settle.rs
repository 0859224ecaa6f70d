//! Quasi-static steps (`Rod::settle`): equilibrium without wall-clock time, friction that
//! depends on how far the canvas slid rather than how fast, convergence with the step and
//! with the vertex count, and the usual guarantees.

use bristle::physics::{CanvasMotion, CanvasPlane, Environment, Material, Rod, Statics};
use glam::DVec3;

const NYLON: Material = Material { youngs_modulus_pa: 3e9, density_kg_m3: 1150.0, radius_m: 1e-4 };
const LENGTH_M: f64 = 0.014;

/// A bristle hanging down (-z) from the clamp at the origin, tip force along +x.
fn cantilever_env(tip_force_n: f64) -> Environment {
    Environment { tip_force_n: DVec3::new(tip_force_n, 0.0, 0.0), ..Default::default() }
}

#[test]
fn settle_reaches_the_static_cantilever_deflection_from_rest() {
    // Tip x = P L^3 / (3 E I) (beam theory) for a deflection of 7 % of L, 20 segments.
    let ei = NYLON.bending_stiffness_n_m2();
    let p = 1e-3 * 3.0 * ei / LENGTH_M.powi(3);
    let mut rod = Rod::straight(DVec3::ZERO, DVec3::NEG_Z, LENGTH_M, 20, NYLON).unwrap();
    let report = rod.settle(&cantilever_env(p), &CanvasMotion::NONE, &Statics::default());
    let tip = *rod.positions().last().unwrap();
    let expected = p * LENGTH_M.powi(3) / (3.0 * ei);
    println!("{report:?}: tip x {:.6e} m, beam theory {expected:.6e} m", tip.x);
    assert!(report.converged && report.newton_iterations <= 10, "{report:?}");
    assert!((tip.x / expected - 1.0).abs() < 0.01, "{} vs {expected}", tip.x);
    assert!(rod.velocities().iter().all(|v| *v == DVec3::ZERO));
    assert!(rod.max_edge_strain() < 1e-12, "{}", rod.max_edge_strain());
    // Nothing changed: the rod rests, nothing is computed.
    let again = rod.settle(&cantilever_env(p), &CanvasMotion::NONE, &Statics::default());
    assert!(again.skipped_asleep, "{again:?}");
}

/// Height of the canvas below the clamp, m.
const CANVAS_Z_M: f64 = -0.6 * LENGTH_M;

/// Gravity and a canvas at height `z_m` (mu = 0.4).
fn canvas_env(z_m: f64, friction: f64) -> Environment {
    let canvas = CanvasPlane {
        point_m: DVec3::new(0.0, 0.0, z_m),
        normal: DVec3::Z,
        friction,
        velocity_m_s: DVec3::ZERO,
    };
    Environment {
        gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
        canvas: Some(canvas),
        ..Default::default()
    }
}

/// A bristle of `vertices` vertices leaning 30 degrees toward -x, pressed by raising the
/// canvas 4 mm (from below its tip) to 0.6 bristle lengths below the clamp, in steps of
/// `step_mm` (its outer part then lies on the canvas). 4 mm is a whole number of every step
/// the tests take, so every run's history is alike.
fn pressed(vertices: usize, step_mm: f64, friction: f64) -> Rod {
    let lean = DVec3::new(-0.5, 0.0, -0.75f64.sqrt());
    let mut rod = Rod::straight(DVec3::ZERO, lean, LENGTH_M, vertices - 2, NYLON).unwrap();
    let mut z = CANVAS_Z_M - 4e-3;
    while z < CANVAS_Z_M - 1e-12 {
        let next = (z + step_mm * 1e-3).min(CANVAS_Z_M);
        let up = CanvasMotion::slide(DVec3::new(0.0, 0.0, next - z));
        let report = rod.settle(&canvas_env(next, friction), &up, &tight());
        assert!(report.converged, "pressing: {report:?}");
        z = next;
    }
    rod
}

/// Solver tolerances far below the discretisation error being measured: the step's error is
/// a few micrometres (second order), the default solver tolerances (lag 1e-4 of the force
/// scale, Newton 1e-9 m) about a micrometre.
fn tight() -> Statics {
    Statics { tolerance_m: 1e-12, lag_tolerance: 1e-10, ..Statics::default() }
}

/// The pressed bristle of [`pressed`] dragged 4 mm sideways (the canvas slides along +y
/// under it) in steps of `step_mm`: the tip (mm) after each mm.
fn sideways_drag(vertices: usize, step_mm: f64) -> Vec<DVec3> {
    sideways_drag_with(vertices, step_mm, &tight())
}

fn sideways_drag_with(vertices: usize, step_mm: f64, statics: &Statics) -> Vec<DVec3> {
    let mut rod = pressed(vertices, step_mm, 0.4);
    let per_mm = (1.0 / step_mm).round() as usize;
    let slide = CanvasMotion::slide(DVec3::new(0.0, step_mm * 1e-3, 0.0));
    let mut tips = Vec::new();
    for k in 1..=4 * per_mm {
        let report = rod.settle(&canvas_env(CANVAS_Z_M, 0.4), &slide, statics);
        assert!(report.converged && report.vertices_in_contact >= 1, "step {k}: {report:?}");
        for x in &rod.positions()[2..] {
            assert!(x.z > CANVAS_Z_M, "{x}");
        }
        if k % per_mm == 0 {
            tips.push(*rod.positions().last().unwrap() * 1e3);
        }
    }
    tips
}

/// Observed orders of convergence `log2(|y_h - y_h/2| / |y_h/2 - y_h/4|)` of a sequence of
/// results at successively halved refinements.
fn observed_orders(results: &[DVec3]) -> Vec<f64> {
    let gaps: Vec<f64> = results.windows(2).map(|w| (w[1] - w[0]).length()).collect();
    gaps.windows(2).map(|g| (g[0] / g[1]).log2()).collect()
}

#[test]
fn a_sideways_drag_converges_with_the_step_and_the_vertex_count() {
    // The whole history, the press included, at steps of 0.25 .. 0.015625 mm: the tip after
    // 1 mm and after 4 mm converges at least at first order.
    let steps = [0.25, 0.125, 0.0625, 0.03125, 0.015625];
    let runs: Vec<Vec<DVec3>> = steps.iter().map(|&s| sideways_drag(6, s)).collect();
    for (step, tips) in steps.iter().zip(&runs) {
        let ys: Vec<String> = tips.iter().map(|p| format!("{:.5}", p.y)).collect();
        println!("6 vertices, step {step} mm: tip y {}", ys.join(" "));
    }
    for mm in [0, 3] {
        let tips: Vec<DVec3> = runs.iter().map(|r| r[mm]).collect();
        let orders = observed_orders(&tips);
        println!("after {} mm: observed orders {orders:?}", mm + 1);
        assert!(orders.iter().all(|&p| p >= 0.9), "after {} mm: {orders:?}", mm + 1);
    }
    // The canvas drags the tip along: it trails, well behind the canvas's 4 mm.
    let tip = runs[4][3];
    assert!(tip.y > 1.0 && tip.y < 4.0, "{tip}");
    // The vertex count: 6, 12, 24, 48 vertices at 0.0625 mm steps.
    let counts = [6, 12, 24, 48];
    let by_count: Vec<Vec<DVec3>> = counts.iter().map(|&v| sideways_drag(v, 0.0625)).collect();
    for mm in [0, 3] {
        let tips: Vec<DVec3> = by_count.iter().map(|r| r[mm]).collect();
        let orders = observed_orders(&tips);
        println!("after {} mm, 6/12/24/48 vertices: tips {tips:?}, orders {orders:?}", mm + 1);
        assert!(orders.iter().all(|&p| p >= 0.9), "after {} mm: {orders:?}", mm + 1);
    }
}

#[test]
fn the_first_order_anchor_converges_at_first_order_and_prediction_only_saves_iterations() {
    // Backward-Euler friction anchors (no BDF2): still convergent, at about first order, and
    // less accurate than the default's at the same step.
    let first_order = Statics { second_order: false, ..tight() };
    let steps = [0.25, 0.125, 0.0625, 0.03125];
    let runs: Vec<DVec3> =
        steps.iter().map(|&s| sideways_drag_with(6, s, &first_order)[3]).collect();
    let orders = observed_orders(&runs);
    println!("first-order anchors, tip after 4 mm: {runs:?}, orders {orders:?}");
    assert!(orders.iter().all(|&p| p >= 0.8), "{orders:?}");
    let reference = sideways_drag(6, 0.015625)[3];
    let default_error = (sideways_drag(6, 0.0625)[3] - reference).length();
    let first_order_error = (runs[2] - reference).length();
    println!("at 0.0625 mm: error {default_error:.2e} mm (BDF2), {first_order_error:.2e} mm (BE)");
    assert!(first_order_error > 2.0 * default_error, "{first_order_error} vs {default_error}");
    // The predicted start changes where Newton begins, not the equilibrium it finds.
    let unpredicted = Statics { predict: false, ..tight() };
    for (a, b) in sideways_drag_with(6, 0.125, &unpredicted).iter().zip(sideways_drag(6, 0.125)) {
        assert!((*a - b).length() < 1e-6, "{a} vs {b}");
    }
}

#[test]
fn without_friction_the_sliding_canvas_leaves_a_pressed_bristle_as_it_is() {
    let mut rod = pressed(6, 0.25, 0.0);
    let before = rod.positions().to_vec();
    let slide = CanvasMotion::slide(DVec3::new(0.0, 2.5e-4, 0.0));
    for _ in 0..16 {
        rod.settle(&canvas_env(CANVAS_Z_M, 0.0), &slide, &Statics::default());
    }
    for (a, b) in rod.positions().iter().zip(&before) {
        assert!((*a - *b).length() < 1e-9, "{a} vs {b}");
    }
}

/// Tip angle about the clamp, degrees from +x toward +y.
fn tip_angle_deg(rod: &Rod) -> f64 {
    let tip = *rod.positions().last().unwrap();
    tip.y.atan2(tip.x).to_degrees()
}

#[test]
fn a_bristle_dragged_sideways_swings_round_to_trail_and_stays() {
    // A thick bristle (r = 0.3 mm) hanging almost straight down (1 degree toward +x), pressed
    // 37.5 % of its length: its outer part lies on the canvas toward +x. The canvas then
    // slides 25 mm along +y under it. Friction swings the lying part round toward trailing
    // along +y (90 degrees), steadily and never past it (no whirl round the clamp), the same
    // at either step. Measured: 77.4 degrees after 25 mm.
    let thick = Material { radius_m: 3e-4, ..NYLON };
    let run = |step_mm: f64| {
        let lean = 1f64.to_radians();
        let dir = DVec3::new(lean.sin(), 0.0, -lean.cos());
        let mut rod = Rod::straight(DVec3::ZERO, dir, LENGTH_M, 4, thick).unwrap();
        let floor = -0.625 * LENGTH_M + 3e-4;
        let mut z = -LENGTH_M - 1e-3;
        while z < floor {
            let next = (z + 5e-5).min(floor);
            let up = CanvasMotion::slide(DVec3::new(0.0, 0.0, next - z));
            rod.settle(&canvas_env(next, 0.4), &up, &Statics::default());
            z = next;
        }
        assert!(tip_angle_deg(&rod).abs() < 5.0, "{}", tip_angle_deg(&rod));
        let slide = CanvasMotion::slide(DVec3::new(0.0, step_mm * 1e-3, 0.0));
        let mut angles = Vec::new();
        for _ in 0..(25.0 / step_mm) as usize {
            rod.settle(&canvas_env(z, 0.4), &slide, &Statics::default());
            for x in &rod.positions()[2..] {
                assert!(x.z > floor, "{x}");
            }
            angles.push(tip_angle_deg(&rod));
        }
        angles
    };
    let last: Vec<f64> = [0.0625, 0.25]
        .into_iter()
        .map(|step_mm| {
            let angles = run(step_mm);
            let widest = angles.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let second_half = &angles[angles.len() / 2..];
            let (lo, hi) = second_half
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &a| (lo.min(a), hi.max(a)));
            println!("step {step_mm} mm: widest {widest:.2}, second half {lo:.2}..{hi:.2} degrees");
            assert!(angles.windows(2).all(|w| w[1] > w[0] - 1e-6), "{angles:?}");
            assert!(widest < 92.0 && lo > 45.0, "{angles:?}");
            let last = *angles.last().unwrap();
            assert!(last > 70.0, "{angles:?}");
            last
        })
        .collect();
    assert!((last[0] - last[1]).abs() < 1.0, "{last:?}");
}

#[test]
fn settle_never_produces_nan_and_ignores_garbage() {
    let mut rod = pressed(6, 0.25, 0.4);
    let env = canvas_env(CANVAS_Z_M, 0.4);
    let huge = CanvasMotion::slide(DVec3::new(1.0, 0.0, 0.0));
    let nan = CanvasMotion::slide(DVec3::splat(f64::NAN));
    let infinite = CanvasMotion::slide(DVec3::splat(f64::INFINITY));
    for motion in [nan, infinite, huge, CanvasMotion::NONE] {
        for friction in [0.0, 0.4, 100.0] {
            rod.settle(&canvas_env(CANVAS_Z_M, friction), &motion, &Statics::default());
            assert!(rod.positions().iter().all(|x| x.is_finite()));
            assert!(rod.positions()[2..].iter().all(|x| x.z > CANVAS_Z_M), "{:?}", rod.positions());
            assert!(rod.max_edge_strain() < 1e-9, "{}", rod.max_edge_strain());
            assert!(rod.velocities().iter().all(|v| *v == DVec3::ZERO));
        }
    }
    // A canvas above the clamp by more than the rod's length: no feasible place, the rod goes
    // as close as it can (straight up), still finite and exact.
    let deep = canvas_env(0.03, 0.4);
    rod.settle(&deep, &CanvasMotion::NONE, &Statics::default());
    assert!(rod.positions().iter().all(|x| x.is_finite()));
    assert!(rod.max_edge_strain() < 1e-9);
    // Settled again where it was pressed, part of it lies on the canvas.
    let report = rod.settle(&env, &CanvasMotion::NONE, &Statics::default());
    assert!(report.vertices_in_contact >= 1, "{report:?}");
}

#[test]
fn the_same_drag_twice_gives_the_same_bits() {
    let drag = || {
        let mut rod = pressed(6, 0.25, 0.4);
        let slide = CanvasMotion::slide(DVec3::new(0.0, 2.5e-4, 0.0));
        for _ in 0..40 {
            rod.settle(&canvas_env(CANVAS_Z_M, 0.4), &slide, &Statics::default());
        }
        rod.positions().to_vec()
    };
    assert_eq!(drag(), drag());
}
