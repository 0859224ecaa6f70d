//! The `Rod` API the stroke driver uses: root placement, sleeping and waking, plasticity,
//! determinism.

use bristle::physics::{CanvasPlane, Environment, Material, Plasticity, Rod};
use glam::DVec3;

const NYLON: Material = Material { youngs_modulus_pa: 3e9, density_kg_m3: 1150.0, radius_m: 5e-5 };

#[test]
fn straight_rod_places_roots_behind_the_clamp() {
    let dir = DVec3::new(0.0, 0.6, -0.8);
    let rod = Rod::straight(DVec3::new(1.0, 2.0, 3.0), dir, 0.02, 4, NYLON).unwrap();
    let x = rod.positions();
    assert_eq!(x.len(), 6);
    assert!((x[1] - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-15);
    assert!((x[0] - (x[1] - dir * 0.005)).length() < 1e-15);
    assert!((x[5] - (x[1] + dir * 0.02)).length() < 1e-15);
    assert_eq!(rod.masses()[0], 0.0);
    assert_eq!(rod.masses()[1], 0.0);
    // Free vertices carry rho A times their Voronoi share; the tip half an edge.
    let rho_a = 1150.0 * std::f64::consts::PI * 5e-5f64.powi(2);
    assert!((rod.masses()[2] / (rho_a * 0.005) - 1.0).abs() < 1e-12);
    assert!((rod.masses()[5] / (rho_a * 0.0025) - 1.0).abs() < 1e-12);
    assert!(Rod::straight(DVec3::ZERO, DVec3::ZERO, 0.02, 4, NYLON).is_err());
    assert!(Rod::straight(DVec3::ZERO, DVec3::X, -0.02, 4, NYLON).is_err());
    assert!(Rod::straight(DVec3::ZERO, DVec3::X, 0.02, 0, NYLON).is_err());
}

#[test]
fn resting_rod_sleeps_and_wakes_on_pose_or_environment_change() {
    let mut rod = Rod::straight(DVec3::ZERO, DVec3::X, 0.02, 4, NYLON).unwrap();
    let env = Environment {
        gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
        damping_per_s: 300.0,
        ..Default::default()
    };
    let mut steps = 0;
    while !rod.asleep() {
        let report = rod.step(&env, 1e-3);
        assert!(!report.skipped_asleep);
        steps += 1;
        assert!(steps < 5000, "never fell asleep");
    }
    assert_eq!(rod.kinetic_energy_j(), 0.0);
    let rest = rod.positions().to_vec();
    // Same pose, same environment: skipped, nothing moves.
    rod.set_roots(rest[0], rest[1]);
    assert!(rod.step(&env, 1e-3).skipped_asleep);
    assert_eq!(rod.positions(), &rest[..]);
    // A different environment wakes it.
    let heavier = Environment { gravity_m_s2: DVec3::new(0.0, 0.0, -20.0), ..env };
    assert!(!rod.step(&heavier, 1e-3).skipped_asleep);
    assert!(!rod.asleep());
    // Back asleep, then a new root pose wakes it.
    while !rod.asleep() {
        rod.step(&heavier, 1e-3);
    }
    rod.set_roots(rest[0] + DVec3::Y * 1e-4, rest[1] + DVec3::Y * 1e-4);
    assert!(!rod.asleep());
    assert!(!rod.step(&heavier, 1e-3).skipped_asleep);
    rod.wake();
    assert!(!rod.asleep());
}

#[test]
fn rod_on_the_canvas_never_sleeps() {
    let mut rod = Rod::straight(DVec3::new(0.0, 0.0, 0.01), -DVec3::Z, 0.02, 6, NYLON).unwrap();
    let env = Environment {
        gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
        canvas: Some(CanvasPlane {
            point_m: DVec3::ZERO,
            normal: DVec3::Z,
            friction: 0.5,
            velocity_m_s: DVec3::ZERO,
        }),
        damping_per_s: 300.0,
        ..Default::default()
    };
    for _ in 0..2000 {
        let r = rod.step(&env, 1e-3);
        assert!(r.vertices_in_contact > 0);
    }
    assert!(!rod.asleep());
    for x in &rod.positions()[2..] {
        assert!(x.z > -1e-9, "{x} {}", rod.projection_fallbacks());
    }
}

fn tip_after_release(plasticity: Option<Plasticity>) -> f64 {
    let mut rod = Rod::straight(DVec3::ZERO, DVec3::X, 0.02, 10, NYLON).unwrap();
    let ei = NYLON.bending_stiffness_n_m2();
    let loaded = Environment {
        tip_force_n: DVec3::new(0.0, 0.0, -2.0 * ei / 0.02f64.powi(2)),
        damping_per_s: 300.0,
        plasticity,
        ..Default::default()
    };
    for _ in 0..500 {
        rod.step(&loaded, 1e-3);
    }
    let free = Environment { damping_per_s: 300.0, ..Default::default() };
    for _ in 0..2000 {
        rod.step(&free, 1e-3);
    }
    rod.positions()[rod.positions().len() - 1].z
}

#[test]
fn plasticity_keeps_part_of_a_bend_and_elasticity_does_not() {
    let elastic = tip_after_release(None);
    assert!(elastic.abs() < 1e-6, "elastic rod springs back: {elastic}");
    let plastic = tip_after_release(Some(Plasticity { yield_energy_density: 1e3, rate: 20.0 }));
    assert!(plastic < -1e-3, "plastic rod keeps a bend: {plastic}");
}

#[test]
fn steps_are_deterministic() {
    let run = || {
        let mut rod =
            Rod::straight(DVec3::new(0.0, 0.0, 0.01), DVec3::new(0.3, 0.0, -1.0), 0.02, 8, NYLON)
                .unwrap();
        let env = Environment {
            gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
            canvas: Some(CanvasPlane {
                point_m: DVec3::ZERO,
                normal: DVec3::Z,
                friction: 0.4,
                velocity_m_s: DVec3::new(-0.2, 0.05, 0.0),
            }),
            damping_per_s: 20.0,
            ..Default::default()
        };
        for k in 0..300 {
            let c = DVec3::new(0.0, 0.0, 0.01 - 1e-5 * k as f64);
            rod.set_roots(c - DVec3::new(0.3, 0.0, -1.0).normalize() * 0.0025, c);
            rod.step(&env, 1e-3);
        }
        rod.positions().to_vec()
    };
    assert_eq!(run(), run());
}
