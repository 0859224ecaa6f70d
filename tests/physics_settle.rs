//! Quasi-static steps (`Rod::settle`): equilibrium without wall-clock time, friction that
//! depends on how far the canvas slid rather than how fast, and the usual guarantees.

use bristle::physics::{CanvasPlane, Environment, Material, Relaxation, Rod};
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
    let relax = Relaxation { max_iterations: 50, ..Relaxation::default() };
    let report = rod.settle(&cantilever_env(p), DVec3::ZERO, &relax);
    let tip = *rod.positions().last().unwrap();
    let expected = p * LENGTH_M.powi(3) / (3.0 * ei);
    println!("{report:?}: tip x {:.6e} m, beam theory {expected:.6e} m", tip.x);
    assert!(report.converged && report.iterations <= 10, "{report:?}");
    assert!((tip.x / expected - 1.0).abs() < 0.01, "{} vs {expected}", tip.x);
    assert!(rod.velocities().iter().all(|v| *v == DVec3::ZERO));
    // Pseudo-time is not time: a tenfold pseudo step finds the same equilibrium.
    let mut other = Rod::straight(DVec3::ZERO, DVec3::NEG_Z, LENGTH_M, 20, NYLON).unwrap();
    let slow = Relaxation { pseudo_step_s: 10.0 * relax.pseudo_step_s, ..relax };
    other.settle(&cantilever_env(p), DVec3::ZERO, &slow);
    let tip_other = *other.positions().last().unwrap();
    assert!((tip_other - tip).length() < 1e-3 * expected, "{tip_other} vs {tip}");
}

/// Height of the canvas below the clamp, m.
const CANVAS_Z_M: f64 = -0.6 * LENGTH_M;

/// A 6-vertex bristle leaning 30 degrees toward -x, pressed into a canvas below it: it bends
/// and its outer part lies on the canvas.
fn pressed() -> (Rod, Environment) {
    let lean = DVec3::new(-0.5, 0.0, -0.75f64.sqrt());
    let mut rod = Rod::straight(DVec3::ZERO, lean, LENGTH_M, 4, NYLON).unwrap();
    let env = pressing_env();
    let relax = Relaxation { max_iterations: 200, ..Relaxation::default() };
    for _ in 0..10 {
        rod.settle(&env, DVec3::ZERO, &relax);
    }
    (rod, env)
}

/// Gravity and the canvas of [`pressed`] (0.6 bristle lengths below the clamp, mu = 0.4).
fn pressing_env() -> Environment {
    let canvas = CanvasPlane {
        point_m: DVec3::new(0.0, 0.0, CANVAS_Z_M),
        normal: DVec3::Z,
        friction: 0.4,
        velocity_m_s: DVec3::ZERO,
    };
    Environment {
        gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
        canvas: Some(canvas),
        ..Default::default()
    }
}

/// Tip angle about the clamp, degrees from +x toward +y, of a rod whose free part lies on
/// the canvas.
fn tip_angle_deg(rod: &Rod) -> f64 {
    let tip = *rod.positions().last().unwrap();
    tip.y.atan2(tip.x).to_degrees()
}

#[test]
fn a_bristle_dragged_sideways_swings_round_to_trail_and_stays() {
    // A thick bristle (r = 0.3 mm) hanging almost straight down (1 degree toward +x), pressed
    // 37.5 % of its length: its outer part lies on the canvas toward +x. The canvas then
    // slides 25 mm along +y under it, in steps of 0.0625 mm or 0.25 mm. Friction swings the
    // lying part round until it trails along +y, and there it stays: it does not keep
    // rotating. That holds with `carry_contacts`; the default canvas-velocity coupling
    // whirls it round and round (checked below, so a fix shows).
    let thick = Material { radius_m: 3e-4, ..NYLON };
    let run = |step_mm: f64, carry_contacts: bool, solve_contacts: bool| {
        let lean = 1f64.to_radians();
        let dir = DVec3::new(lean.sin(), 0.0, -lean.cos());
        let mut rod = Rod::straight(DVec3::ZERO, dir, LENGTH_M, 4, thick).unwrap();
        let relax = Relaxation { carry_contacts, solve_contacts, ..Relaxation::default() };
        let env = |z: f64| Environment {
            gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
            canvas: Some(CanvasPlane {
                point_m: DVec3::new(0.0, 0.0, z),
                normal: DVec3::Z,
                friction: 0.4,
                velocity_m_s: DVec3::ZERO,
            }),
            ..Default::default()
        };
        let floor = -0.625 * LENGTH_M + 3e-4;
        let mut z = -LENGTH_M - 1e-3;
        while z < floor {
            z = (z + 5e-5).min(floor);
            rod.settle(&env(z), DVec3::ZERO, &relax);
        }
        assert!(tip_angle_deg(&rod).abs() < 5.0, "{}", tip_angle_deg(&rod));
        let steps = (25.0 / step_mm) as usize;
        let mut angles = Vec::new();
        for _ in 0..steps {
            rod.settle(&env(z), DVec3::new(0.0, step_mm * 1e-3, 0.0), &relax);
            for x in &rod.positions()[2..] {
                assert!(x.z > floor - 1e-9, "{x}");
            }
            angles.push(tip_angle_deg(&rod));
        }
        angles
    };
    for step_mm in [0.0625, 0.25] {
        let angles = run(step_mm, true, false);
        let widest = angles.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let last_half = &angles[angles.len() / 2..];
        let (lo, hi) = last_half
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &a| (lo.min(a), hi.max(a)));
        println!("step {step_mm} mm: widest {widest:.1} deg, second half {lo:.1}..{hi:.1} deg");
        // Measured: widest 100.6 and 102.6 degrees, second half within 89-103 degrees.
        assert!(widest < 110.0 && lo > 80.0 && hi < 110.0, "{angles:?}");
    }
    let whirling = run(0.0625, false, false);
    let past = whirling.iter().filter(|a| a.abs() > 120.0).count();
    println!("canvas-velocity coupling: {past} of {} steps beyond 120 degrees", whirling.len());
    assert!(past > 50, "{past}");
    // `solve_contacts` (friction on the contact reaction, slipping along the direction of
    // maximum dissipation) with the default coupling: no whirl, the lying part turns steadily
    // toward trailing. Measured after 25 mm: 69.1 and 65.7 degrees (0.0625, 0.25 mm steps),
    // never turning back.
    for step_mm in [0.0625, 0.25] {
        let angles = run(step_mm, false, true);
        let widest = angles.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let last = *angles.last().unwrap();
        println!("solved contacts, step {step_mm} mm: widest {widest:.1}, last {last:.1} deg");
        assert!(angles.iter().all(|a| (0.0..90.0).contains(a)), "{angles:?}");
        assert!(last > 50.0 && widest - last < 0.5, "{angles:?}");
        assert!(angles.windows(2).all(|w| w[1] > w[0] - 1e-9), "{angles:?}");
    }
}

#[test]
fn settle_never_produces_nan_and_ignores_garbage() {
    let (mut rod, env) = pressed();
    let before = rod.positions().to_vec();
    let bad = Relaxation { pseudo_step_s: f64::NAN, ..Relaxation::default() };
    assert_eq!(rod.settle(&env, DVec3::X, &bad).iterations, 0);
    assert_eq!(rod.positions(), &before[..]);
    rod.settle(&env, DVec3::splat(f64::INFINITY), &Relaxation::default());
    rod.settle(&env, DVec3::new(1.0, 0.0, 0.0), &Relaxation::default());
    assert!(rod.positions().iter().all(|x| x.is_finite()));
    assert!(rod.positions()[2..].iter().all(|x| x.z > CANVAS_Z_M - 1e-9));
    assert!(rod.max_edge_strain() < 1e-6);
}

#[test]
fn solved_contacts_keep_the_guarantees() {
    // `solve_contacts`: a pressed bristle dragged 1 m in one step, by an infinite slide, and
    // with friction 0 and 100: never NaN, never through the canvas, edges exact, at rest.
    for friction in [0.0, 0.4, 100.0] {
        let (mut rod, mut env) = pressed();
        if let Some(c) = &mut env.canvas {
            c.friction = friction;
        }
        let relax = Relaxation { solve_contacts: true, ..Relaxation::default() };
        for slide in [DVec3::new(1e-4, 0.0, 0.0), DVec3::splat(f64::INFINITY), DVec3::X] {
            let report = rod.settle(&env, slide, &relax);
            assert!(report.iterations >= 1, "{report:?}");
            assert!(rod.positions().iter().all(|x| x.is_finite()));
            assert!(rod.positions()[2..].iter().all(|x| x.z > CANVAS_Z_M - 1e-9));
            assert!(rod.max_edge_strain() < 1e-6, "{}", rod.max_edge_strain());
            assert!(rod.velocities().iter().all(|v| *v == DVec3::ZERO));
        }
        // Settled again without a slide, the pressed rod keeps part of itself on the canvas.
        let report = rod.settle(&env, DVec3::ZERO, &relax);
        assert!(report.vertices_in_contact >= 1, "mu {friction}: {report:?}");
    }
    // Deterministic: the same drag twice gives the same bits.
    let drag = || {
        let (mut rod, env) = pressed();
        let relax = Relaxation { solve_contacts: true, ..Relaxation::default() };
        for _ in 0..40 {
            rod.settle(&env, DVec3::new(0.0, 2.5e-4, 0.0), &relax);
        }
        rod.positions().to_vec()
    };
    assert_eq!(drag(), drag());
}

/// The pressed bristle of [`pressed`] with `vertices` vertices, dragged 4 mm sideways (the
/// canvas slides along +y) in steps of `step_mm`: the tip (mm) after each mm.
fn sideways_drag(vertices: usize, step_mm: f64, relax: &Relaxation) -> Vec<DVec3> {
    let lean = DVec3::new(-0.5, 0.0, -0.75f64.sqrt());
    let mut rod = Rod::straight(DVec3::ZERO, lean, LENGTH_M, vertices - 2, NYLON).unwrap();
    let env = pressing_env();
    let press = Relaxation { max_iterations: 200, ..Relaxation::default() };
    for _ in 0..10 {
        rod.settle(&env, DVec3::ZERO, &press);
    }
    let per_mm = (1.0 / step_mm).round() as usize;
    let mut tips = Vec::new();
    for k in 1..=4 * per_mm {
        rod.settle(&env, DVec3::new(0.0, step_mm * 1e-3, 0.0), relax);
        if k % per_mm == 0 {
            tips.push(*rod.positions().last().unwrap() * 1e3);
        }
    }
    tips
}

#[test]
fn a_sideways_drag_converges_with_the_step_only_where_friction_is_consistent() {
    // The physics-step knob's error (BENCHMARKS.md) needs a model whose result has a limit as
    // the step shrinks. On the simplest drag, measured (tip y after 1, 2, 3, 4 mm; steps 0.25
    // .. 0.015625 mm; `cargo test --release --test physics_settle drag -- --nocapture`):
    // - `carry_contacts`: tip y within 0.04 mm at every step (1.001-1.003 / 1.982-1.995 /
    //   2.874-2.898 / 3.669-3.705 mm), the whole tip within 0.08 mm.
    // - `solve_contacts`: first order in the step, 0.659 / 0.733 / 0.771 / 0.790 / 0.800 mm after
    //   1 mm; after 4 mm all within 0.004 mm (1.098-1.102).
    // - The default: no limit. The finer the step, the less the canvas drags the tip: 0.991 /
    //   0.988 / 0.967 / -0.137 / -0.340 mm after 1 mm. Traced: the kick of the vertex next to
    //   the tip, both lying on the canvas, is mostly along their edge; Coulomb's budget is
    //   spent on that, the projection then removes it, and the small sideways rest slips
    //   freely, by an amount per iteration rather than per mm of travel. Spending the budget
    //   after the projection fixes it (branch experiment/feasible-friction, docs/PHYSICS.md).
    //   Checked, so that a fix shows.
    // With 12 vertices (printed only) `solve_contacts` converges to 1.49 mm after 4 mm against
    // 1.10 mm with 6: the vertex count changes the drag by 0.4 mm even where the step does not.
    let steps = [0.25, 0.125, 0.0625, 0.03125, 0.015625];
    let models = [
        ("default", Relaxation::default()),
        ("carry_contacts", Relaxation { carry_contacts: true, ..Relaxation::default() }),
        ("solve_contacts", Relaxation { solve_contacts: true, ..Relaxation::default() }),
    ];
    let mut runs = Vec::new();
    for vertices in [6, 12] {
        for (name, relax) in &models {
            let tips: Vec<Vec<DVec3>> =
                steps.iter().map(|&s| sideways_drag(vertices, s, relax)).collect();
            for (step, t) in steps.iter().zip(&tips) {
                let ys: Vec<String> = t.iter().map(|p| format!("{:.3}", p.y)).collect();
                println!("{vertices} vertices, {name}, step {step} mm: tip y {}", ys.join(" "));
            }
            runs.push(tips);
        }
    }
    let (default, carry, solve) = (&runs[0], &runs[1], &runs[2]);
    let finest = |tips: &[Vec<DVec3>], mm: usize| tips[steps.len() - 1][mm];
    for tips in carry {
        for (mm, tip) in tips.iter().enumerate() {
            assert!((*tip - finest(carry, mm)).length() < 0.1, "carry: {carry:?}");
        }
    }
    let gaps: Vec<f64> = solve[..4].iter().map(|t| (t[0] - finest(solve, 0)).length()).collect();
    assert!(gaps.windows(2).all(|w| w[1] < 0.6 * w[0]), "solve after 1 mm: {gaps:?}");
    for tips in solve {
        assert!((tips[3] - finest(solve, 3)).length() < 0.01, "solve: {solve:?}");
    }
    assert!(default[0][0].y > 0.9 && finest(default, 0).y < 0.0, "default: {default:?}");
    assert!((runs[5][4][3].y - solve[4][3].y).abs() > 0.3, "12 against 6 vertices");
}
