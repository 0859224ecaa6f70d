//! Stability properties of the rod step over random, often extreme, scenarios: fast and
//! jumping clamps, tiny and huge steps, very soft and very stiff bristles, pressing far into a
//! moving canvas. Never a NaN, edge strain below 1e-6 after every step, nothing below the
//! canvas, kinetic energy within what the drive can give while the clamp moves, and no energy
//! growth once the clamp holds still over a still canvas.

use bristle::physics::{CanvasPlane, Environment, Material, Rod};
use glam::DVec3;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    segments: usize,
    stiffness_factor: f64,
    dt: f64,
    direction: DVec3,
    clamp_height: f64,
    clamp_velocity: DVec3,
    initial_velocity: DVec3,
    jump: DVec3,
    jump_direction: DVec3,
    jump_step: usize,
    friction: f64,
    canvas_velocity: DVec3,
    damping: f64,
    gravity: DVec3,
}

fn vec3(max: f64) -> impl Strategy<Value = DVec3> {
    (-max..max, -max..max, -max..max).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn unit() -> impl Strategy<Value = DVec3> {
    vec3(1.0).prop_filter("non-zero", |v| v.length() > 0.05).prop_map(|v| v.normalize())
}

fn case() -> impl Strategy<Value = Case> {
    (
        (2usize..=64, -3.0..3.0f64, -6.0..(0.05f64).log10()),
        (unit(), 0.0..1.0f64, vec3(5.0 / 3f64.sqrt()), vec3(5.0 / 3f64.sqrt())),
        (vec3(0.01), unit(), 0usize..2 * MOVING_STEPS),
        (0.0..1.0f64, vec3(5.0 / 3f64.sqrt()), 0.0..100.0f64, vec3(9.81)),
    )
        .prop_map(|(a, b, c, d)| Case {
            segments: a.0,
            stiffness_factor: 10f64.powf(a.1),
            dt: 10f64.powf(a.2),
            // Mostly pointing into the canvas.
            direction: (b.0 - DVec3::Z * 1.5).normalize(),
            clamp_height: b.1,
            clamp_velocity: DVec3::new(b.2.x, b.2.y, b.2.z.min(0.0)),
            initial_velocity: b.3,
            jump: DVec3::new(c.0.x, c.0.y, c.0.z.min(0.0)),
            jump_direction: c.1,
            jump_step: c.2,
            friction: d.0,
            canvas_velocity: DVec3::new(d.1.x, d.1.y, 0.0),
            damping: d.2,
            gravity: d.3,
        })
}

const LENGTH: f64 = 0.02;

const MOVING_STEPS: usize = 30;
const STILL_STEPS: usize = 20;

fn check_state(rod: &Rod, canvas: &CanvasPlane, what: &str) -> Result<(), TestCaseError> {
    let finite = rod.positions().iter().chain(rod.velocities()).all(|v| v.is_finite());
    prop_assert!(finite, "{}: non-finite state", what);
    prop_assert!(rod.max_edge_strain() < 1e-6, "{}: strain {}", what, rod.max_edge_strain());
    let clamp_height = canvas.normal.dot(rod.positions()[1] - canvas.point_m);
    if clamp_height >= 0.0 {
        for x in &rod.positions()[2..] {
            let d = canvas.normal.dot(*x - canvas.point_m);
            prop_assert!(d > -1e-9, "{}: vertex {} below the canvas", what, d);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn rod_step_is_stable(c in case()) {
        let material = Material {
            youngs_modulus_pa: 3e9 * c.stiffness_factor,
            density_kg_m3: 1150.0,
            radius_m: 5e-5,
        };
        let seg = LENGTH / c.segments as f64;
        let mut clamp = DVec3::new(0.0, 0.0, c.clamp_height * LENGTH);
        let mut dir = c.direction;
        let mut rod = Rod::straight(clamp, dir, LENGTH, c.segments, material).unwrap();
        for i in 2..rod.positions().len() {
            rod.set_velocity(i, c.initial_velocity);
        }
        let mut canvas = CanvasPlane {
            point_m: DVec3::ZERO,
            normal: DVec3::Z,
            friction: c.friction,
            velocity_m_s: c.canvas_velocity,
        };
        let mut env = Environment {
            gravity_m_s2: c.gravity,
            canvas: Some(canvas),
            damping_per_s: c.damping,
            ..Default::default()
        };
        // While driven, the kinetic energy stays within what the drive and the stored energy
        // can give: speeds of the inputs (a jump counts as jump / dt), bending energy, gravity.
        let mass: f64 = rod.masses().iter().sum();
        let speed_in = c.initial_velocity.length()
            + c.clamp_velocity.length()
            + c.canvas_velocity.length()
            + c.jump.length() / c.dt;
        let mut bend_max = rod.bending_energy_j();
        for k in 0..MOVING_STEPS {
            clamp += c.clamp_velocity * c.dt;
            if k == c.jump_step {
                clamp += c.jump;
                dir = c.jump_direction;
            }
            clamp.z = clamp.z.max(0.0);
            rod.set_roots(clamp - dir * seg, clamp);
            rod.step(&env, c.dt);
            check_state(&rod, &canvas, "moving")?;
            bend_max = bend_max.max(rod.bending_energy_j());
            let bound = 100.0
                * (0.5 * mass * speed_in * speed_in
                    + bend_max
                    + mass * c.gravity.length() * LENGTH)
                + 1e-15;
            prop_assert!(
                rod.kinetic_energy_j() <= bound,
                "kinetic energy {} above {}",
                rod.kinetic_energy_j(),
                bound
            );
        }
        // Clamp and canvas at rest: no energy source is left, so the energy may not grow.
        canvas.velocity_m_s = DVec3::ZERO;
        env.canvas = Some(canvas);
        rod.step(&env, c.dt);
        let start = rod.mechanical_energy_j(&env);
        // The natural energy scale: what the rod holds, plus the range of the potential of
        // gravity over its length (the origin of that potential is arbitrary).
        let scale = start.abs()
            + rod.kinetic_energy_j()
            + rod.bending_energy_j()
            + 2.0 * mass * c.gravity.length() * LENGTH
            + 1e-18;
        for _ in 0..STILL_STEPS {
            rod.step(&env, c.dt);
            check_state(&rod, &canvas, "still")?;
            let e = rod.mechanical_energy_j(&env);
            prop_assert!(e <= start + 1e-6 * scale, "energy grew from {} to {}", start, e);
        }
    }
}

#[derive(Debug, Clone)]
struct StaticCase {
    segments: usize,
    stiffness_factor: f64,
    direction: DVec3,
    clamp_height: f64,
    friction: f64,
    gravity: DVec3,
    /// Per step: canvas slide (m), a turn of the canvas about the z axis (rad), and a change
    /// of the canvas height (m).
    moves: Vec<(DVec3, f64, f64)>,
}

fn static_case() -> impl Strategy<Value = StaticCase> {
    (
        (2usize..=64, -3.0..3.0f64, unit(), -0.2..1.0f64),
        (0.0..10.0f64, vec3(20.0)),
        prop::collection::vec((vec3(5e-3), -0.5..0.5f64, -2e-3..2e-3f64), 1..24),
    )
        .prop_map(|(a, b, moves)| StaticCase {
            segments: a.0,
            stiffness_factor: 10f64.powf(a.1),
            direction: (a.2 - DVec3::Z * 1.5).normalize(),
            clamp_height: a.3,
            friction: b.0,
            gravity: b.1,
            moves: moves
                .into_iter()
                .map(|(slide, turn, lift)| (DVec3::new(slide.x, slide.y, 0.0), turn, lift))
                .collect(),
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Quasi-static steps (`Rod::settle`) over extreme bristles and canvas motions: slides of
    /// up to 5 mm per step, turns, the canvas jumping up and down, friction up to 10: never a
    /// NaN, edges exact to 1e-9, nothing below the canvas (where the clamp is above it), at
    /// rest after every step.
    #[test]
    fn rod_settle_is_stable(c in static_case()) {
        use bristle::physics::{CanvasMotion, Statics};
        let material = Material {
            youngs_modulus_pa: 3e9 * c.stiffness_factor,
            density_kg_m3: 1150.0,
            radius_m: 5e-5,
        };
        let clamp = DVec3::new(0.0, 0.0, c.clamp_height * LENGTH);
        let mut rod = Rod::straight(clamp, c.direction, LENGTH, c.segments, material).unwrap();
        let mut canvas = CanvasPlane {
            point_m: DVec3::ZERO,
            normal: DVec3::Z,
            friction: c.friction,
            velocity_m_s: DVec3::ZERO,
        };
        for (k, (slide, turn, lift)) in c.moves.iter().enumerate() {
            canvas.point_m.z = (canvas.point_m.z + lift).min(clamp.z + 0.5 * LENGTH);
            let env = Environment { gravity_m_s2: c.gravity, canvas: Some(canvas), ..Default::default() };
            let motion = CanvasMotion {
                rotation: glam::DMat3::from_rotation_z(*turn),
                translation_m: *slide + DVec3::new(0.0, 0.0, *lift),
            };
            let report = rod.settle(&env, &motion, &Statics::default());
            let what = format!("step {k}: {report:?}");
            prop_assert!(rod.positions().iter().all(|v| v.is_finite()), "{}: non-finite", what);
            prop_assert!(rod.max_edge_strain() < 1e-9, "{}: strain {}", what, rod.max_edge_strain());
            prop_assert!(rod.velocities().iter().all(|v| *v == DVec3::ZERO), "{}", what);
            if canvas.normal.dot(rod.positions()[1] - canvas.point_m) >= 0.0 {
                for x in &rod.positions()[2..] {
                    let d = canvas.normal.dot(*x - canvas.point_m);
                    prop_assert!(d > 0.0, "{}: vertex {} below the canvas", what, d);
                }
            }
        }
    }
}
