//! One step of a 6-vertex bristle (4 free segments) pressed on a moving canvas with friction.
//! Reproduce: `cargo bench --bench rod_step`.

use bristle::physics::{CanvasPlane, Environment, Material, Rod};
use criterion::{criterion_group, Criterion};
use glam::DVec3;
use std::time::{Duration, Instant};

fn bristle_in_contact() -> (Rod, Environment) {
    let material = Material { youngs_modulus_pa: 3e9, density_kg_m3: 1150.0, radius_m: 1e-4 };
    let dir = DVec3::new(0.3, 0.0, -1.0).normalize();
    let mut rod = Rod::straight(DVec3::new(0.0, 0.0, 0.012), dir, 0.02, 4, material).unwrap();
    let env = Environment {
        gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
        canvas: Some(CanvasPlane {
            point_m: DVec3::ZERO,
            normal: DVec3::Z,
            friction: 0.5,
            // The brush moves at 0.1 m/s over the canvas: in the brush frame the canvas moves.
            velocity_m_s: DVec3::new(-0.1, 0.0, 0.0),
        }),
        damping_per_s: 50.0,
        ..Default::default()
    };
    for _ in 0..200 {
        rod.step(&env, 1e-3);
    }
    (rod, env)
}

fn rod_step(c: &mut Criterion) {
    let (mut rod, env) = bristle_in_contact();
    assert!(rod.step(&env, 1e-3).vertices_in_contact > 0, "the benchmark bristle touches");
    c.bench_function("rod_step_6_vertices_contact_friction", |b| {
        b.iter(|| std::hint::black_box(rod.step(std::hint::black_box(&env), 1e-3)))
    });
    // The machine is shared: a sample is also reported as the fastest of its short batches of
    // 64 steps, which other processes are unlikely to have interrupted.
    c.bench_function("rod_step_6_vertices_contact_friction_fastest_batch", |b| {
        b.iter_custom(|iters| {
            let batch = 64;
            let mut best = Duration::MAX;
            for _ in 0..iters.div_ceil(batch) {
                let start = Instant::now();
                for _ in 0..batch {
                    std::hint::black_box(rod.step(std::hint::black_box(&env), 1e-3));
                }
                best = best.min(start.elapsed());
            }
            best.mul_f64(iters as f64 / batch as f64)
        })
    });
}

criterion_group!(benches, rod_step);

/// `ROD_STEP_COUNT=N` runs N steps of the benchmark scene and exits, without criterion: a small
/// driver for `valgrind --tool=callgrind` (instructions per step, independent of machine load).
fn main() {
    if let Some(steps) = std::env::var("ROD_STEP_COUNT").ok().and_then(|s| s.parse::<u64>().ok()) {
        let (mut rod, env) = bristle_in_contact();
        let mut contacts = 0u64;
        for _ in 0..steps {
            contacts +=
                u64::from(std::hint::black_box(&mut rod).step(&env, 1e-3).vertices_in_contact);
        }
        println!("{steps} steps, {contacts} vertex contacts, tip {:?}", rod.positions().last());
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
