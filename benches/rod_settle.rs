//! One quasi-static step (`Rod::settle`, what renders use) of a 6-vertex bristle pressed 2 mm
//! into the canvas and dragged sideways 0.25 mm per step (the default physics step), with
//! friction: mostly 1-3 Newton iterations from the predictor, the normal forces lagged.
//! Reproduce: `cargo bench --bench rod_settle`.

use bristle::physics::{CanvasMotion, CanvasPlane, Environment, Material, Rod, Statics};
use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;

const NYLON: Material = Material { youngs_modulus_pa: 3e9, density_kg_m3: 1150.0, radius_m: 1e-4 };

/// The canvas 2 mm above the free tip of a 20 mm bristle leaning 30 degrees: pressed.
fn env(canvas_z_m: f64) -> Environment {
    Environment {
        gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
        canvas: Some(CanvasPlane {
            point_m: DVec3::new(0.0, 0.0, canvas_z_m),
            normal: DVec3::Z,
            friction: 0.2,
            velocity_m_s: DVec3::ZERO,
        }),
        ..Default::default()
    }
}

fn pressed_bristle() -> (Rod, Environment) {
    let lean = DVec3::new(-0.5, 0.0, -0.75f64.sqrt());
    let mut rod = Rod::straight(DVec3::ZERO, lean, 0.02, 4, NYLON).unwrap();
    let target = -0.02 * 0.75f64.sqrt() + 2e-3;
    let mut z = target - 2e-3;
    while z < target {
        let next = (z + 2.5e-4).min(target);
        rod.settle(
            &env(next),
            &CanvasMotion::slide(DVec3::new(0.0, 0.0, next - z)),
            &Statics::default(),
        );
        z = next;
    }
    (rod, env(target))
}

fn rod_settle(c: &mut Criterion) {
    let (mut rod, env) = pressed_bristle();
    let drag = CanvasMotion::slide(DVec3::new(0.0, 2.5e-4, 0.0));
    let statics = Statics::default();
    assert!(
        rod.settle(&env, &drag, &statics).vertices_in_contact > 0,
        "the benchmark bristle touches"
    );
    c.bench_function("rod_settle_6_vertices_dragged_0_25_mm", |b| {
        b.iter(|| std::hint::black_box(rod.settle(&env, &drag, &statics)))
    });
}

criterion_group!(benches, rod_settle);
criterion_main!(benches);
