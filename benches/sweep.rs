//! The vector stage alone: every bristle of hey's stroke (perfect-freehand "hey", the default
//! brush) swept and curve-fitted on one thread (`vector::sweep_bristle`), from contact poses
//! simulated once beforehand. Throughput is per contact pose (the unit: 1.5 us a pose
//! is the goal). Reproduce: `cargo bench --bench sweep`.

use bristle::brush::{preset, Brush};
use bristle::stats::Stats;
use bristle::stroke::DriverSettings;
use bristle::vector::{sweep_bristle, DEFAULT_TOLERANCE_MM};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn sweep(c: &mut Criterion) {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/json/perfect_freehand_hey.json");
    let bytes = std::fs::read(file).expect("the hey fixture is bundled");
    let recording = bristle::input::read_recording(&bytes, file, None).expect("hey parses");
    let brush = Brush::build(&preset("round-point").expect("a preset")).expect("a valid brush");
    let mut stats = Stats::default();
    let simulations = bristle::pipeline::simulate_recording(
        &recording,
        &brush,
        &DriverSettings::default(),
        &mut stats,
    );
    let strokes: Vec<_> = simulations.iter().map(|s| &s.contacts).collect();
    let poses: usize = strokes
        .iter()
        .flat_map(|s| &s.bristles)
        .map(|b| b.runs.iter().map(Vec::len).sum::<usize>())
        .sum();
    assert!(poses > 10_000, "hey's stroke touches: {poses} poses");
    let mut group = c.benchmark_group("sweep");
    group.throughput(Throughput::Elements(poses as u64));
    group.sample_size(10);
    group.bench_function("hey_every_bristle_one_thread", |b| {
        b.iter(|| {
            let mut segments = 0;
            for bristle in strokes.iter().flat_map(|s| &s.bristles) {
                if let Some(sweep) = sweep_bristle(bristle, DEFAULT_TOLERANCE_MM) {
                    segments += sweep.curve_segments;
                }
            }
            std::hint::black_box(segments)
        })
    });
    group.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
