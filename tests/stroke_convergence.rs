//! Convergence of the quasi-static stroke driver (issue 7): bristle tips at fixed arc lengths
//! converge as the physics step is refined, and do not depend on how fast the pen moved.

use bristle::brush::{preset, Brush};
use bristle::input::{Sample, Stroke, Tilt};
use bristle::path::BrushPath;
use bristle::stats::Stats;
use bristle::stroke::{simulate_stroke, DriverSettings, StrokeSimulation};

fn brush() -> Brush {
    let mut p = preset("round-point").unwrap();
    p.bristles = 24;
    Brush::build(&p).unwrap()
}

/// An S-curve 24 mm long at `speed` mm/s, pressure swelling from 0.3 to 0.8 and back.
fn curve(speed: f64) -> Stroke {
    let samples = (0..=48)
        .map(|i| {
            let u = i as f64 / 48.0;
            let x = 10.0 + 24.0 * u;
            Sample {
                t_s: 24.0 * u / speed,
                x_mm: x,
                y_mm: 30.0 + 3.0 * (u * std::f64::consts::TAU).sin(),
                pressure: 0.3 + 0.5 * (u * std::f64::consts::PI).sin(),
                tilt: Tilt::VERTICAL,
                twist_rad: 0.0,
            }
        })
        .collect();
    Stroke { samples }
}

fn simulate(stroke: &Stroke, settings: DriverSettings) -> (StrokeSimulation, Stats) {
    let mut stats = Stats::default();
    let settings = DriverSettings { tip_probe_spacing_mm: 1.0, ..settings };
    let sim = simulate_stroke(&brush(), &BrushPath::new(stroke), &settings, &mut stats);
    (sim, stats)
}

fn with_step(step_mm: f64) -> DriverSettings {
    DriverSettings { physics_step_mm: step_mm, ..Default::default() }
}

/// RMS and largest distance between matching tips, mm.
fn tip_error(a: &StrokeSimulation, b: &StrokeSimulation) -> (f64, f64) {
    let (mut sum, mut worst, mut n) = (0.0, 0.0f64, 0);
    assert_eq!(a.tip_probes.len(), b.tip_probes.len());
    for (pa, pb) in a.tip_probes.iter().zip(&b.tip_probes) {
        for (ta, tb) in pa.tips_mm.iter().zip(&pb.tips_mm) {
            let d2: f64 = (0..3).map(|k| (ta[k] - tb[k]).powi(2)).sum();
            sum += d2;
            worst = worst.max(d2.sqrt());
            n += 1;
        }
    }
    assert!(n > 400, "{n} tips compared");
    ((sum / n as f64).sqrt(), worst)
}

/// The bundled example recording (two strokes with pressure, tilt and twist), one path per
/// stroke.
fn example() -> Vec<BrushPath> {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/json/example.json");
    let bytes = std::fs::read(file).unwrap();
    let recording = bristle::input::read_recording(&bytes, file, None).unwrap();
    recording.strokes.iter().map(BrushPath::new).collect()
}

/// RMS and largest tip distance over all strokes of `paths` between two settings, mm.
fn example_error(paths: &[BrushPath], a: &DriverSettings, b: &DriverSettings) -> (f64, f64) {
    let brush = brush();
    let (mut sum, mut worst, mut n) = (0.0, 0.0f64, 0usize);
    for path in paths {
        let run = |s: &DriverSettings| {
            let s = DriverSettings { tip_probe_spacing_mm: 0.5, ..s.clone() };
            simulate_stroke(&brush, path, &s, &mut Stats::default())
        };
        let (rms, max) = tip_error(&run(a), &run(b));
        let count = path.length_mm() / 0.5;
        sum += rms * rms * count;
        n += count as usize;
        worst = worst.max(max);
    }
    ((sum / n as f64).sqrt(), worst)
}

#[test]
fn tips_converge_as_the_physics_step_is_refined() {
    let paths = example();
    let reference = with_step(0.0625);
    let errors: Vec<(f64, f64)> =
        [0.25, 0.125].iter().map(|&s| example_error(&paths, &with_step(s), &reference)).collect();
    let dynamic = |s: f64| DriverSettings { relaxation: None, ..with_step(s) };
    let dynamic_error = example_error(&paths, &dynamic(0.25), &dynamic(0.0625));
    println!(
        "example.json, tip RMS and max against 0.0625 mm: quasi-static at 0.25, 0.125 mm \
         {errors:?}; dynamic at 0.25 mm {dynamic_error:?}"
    );
    // Measured 2026-12-12 (24 bristles): RMS 0.054 and 0.019 mm at 0.25 and 0.125 mm, max
    // 0.39 and 0.27 mm (a bristle's stick-slip event shifting by a step); the dynamics: RMS
    // 0.29 mm, max 1.71 mm at 0.25 mm.
    assert!(errors[0].0 < 0.065 && errors[1].0 < 0.6 * errors[0].0, "{errors:?}");
    assert!(errors[0].1 < 0.55 && errors[1].1 < 0.4, "{errors:?}");
    assert!(errors[0].0 < 0.3 * dynamic_error.0, "{errors:?} {dynamic_error:?}");
}

#[test]
fn tips_do_not_depend_on_the_pen_speed() {
    // Above 30 mm/s the steps fall by arc length only (0.25 mm before 1/120 s), so a pen
    // twice as fast walks the same physics steps: quasi-static bristles then end up exactly
    // where they did, while the dynamics (h = the recording's time) fling them elsewhere.
    let (slow, _) = simulate(&curve(100.0), DriverSettings::default());
    let (fast, _) = simulate(&curve(200.0), DriverSettings::default());
    assert_eq!(tip_error(&slow, &fast), (0.0, 0.0));
    assert!(slow.contacts.bristles.iter().any(|b| !b.runs.is_empty()));
    let dynamic = DriverSettings { relaxation: None, ..Default::default() };
    let (slow_dynamic, _) = simulate(&curve(100.0), dynamic.clone());
    let (fast_dynamic, _) = simulate(&curve(200.0), dynamic);
    let (rms, _) = tip_error(&slow_dynamic, &fast_dynamic);
    println!("dynamic bristles: tip RMS {rms:.3} mm between 100 and 200 mm/s");
    assert!(rms > 0.01, "{rms}");
}
