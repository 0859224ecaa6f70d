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

/// Per-bristle largest tip distance between two runs of the same path, mm.
fn per_bristle_max(a: &StrokeSimulation, b: &StrokeSimulation) -> Vec<f64> {
    let count = a.tip_probes.first().map_or(0, |p| p.tips_mm.len());
    (0..count)
        .map(|i| {
            a.tip_probes
                .iter()
                .zip(&b.tip_probes)
                .map(|(pa, pb)| {
                    (0..3).map(|k| (pa.tips_mm[i][k] - pb.tips_mm[i][k]).powi(2)).sum::<f64>()
                })
                .fold(0.0, f64::max)
                .sqrt()
        })
        .collect()
}

/// Sum over bristles and probes of |second difference| of the tip path, mm.
fn roughness(sim: &StrokeSimulation) -> f64 {
    let count = sim.tip_probes.first().map_or(0, |p| p.tips_mm.len());
    let mut total = 0.0;
    for i in 0..count {
        for w in sim.tip_probes.windows(3) {
            let t = |j: usize| w[j].tips_mm[i];
            total +=
                (0..3).map(|k| (t(2)[k] - 2.0 * t(1)[k] + t(0)[k]).powi(2)).sum::<f64>().sqrt();
        }
    }
    total
}

#[test]
fn solved_contacts_slide_smoothly_and_converge_bristle_by_bristle() {
    // `Relaxation::solve_contacts`: friction decided on the contact reaction instead of the
    // kick's displacement. Tips then slide without the step-scale stick-slip sawtooth (probed
    // every physics step), and bristle by bristle the tips at 0.25 mm steps match those at
    // 0.0625 mm, except the few that flip (snap from leading to trailing) at a place that
    // moves with the step.
    let paths = example();
    let brush = brush();
    let settings = |step_mm: f64, solve_contacts: bool| {
        let mut s = DriverSettings { tip_probe_spacing_mm: 0.0625, ..with_step(step_mm) };
        if let Some(r) = &mut s.relaxation {
            r.solve_contacts = solve_contacts;
        }
        s
    };
    let run = |path: &BrushPath, s: &DriverSettings| {
        simulate_stroke(&brush, path, s, &mut Stats::default())
    };
    let (mut rough_old, mut rough_new) = (0.0, 0.0);
    let (mut maxima, mut maxima_old) = (Vec::new(), Vec::new());
    for path in &paths {
        let fine_old = run(path, &settings(0.0625, false));
        let fine = run(path, &settings(0.0625, true));
        let coarse = run(path, &settings(0.25, true));
        rough_old += roughness(&fine_old);
        rough_new += roughness(&fine);
        maxima.extend(per_bristle_max(&coarse, &fine));
        maxima_old.extend(per_bristle_max(&run(path, &settings(0.25, false)), &fine_old));
    }
    maxima.sort_by(f64::total_cmp);
    maxima_old.sort_by(f64::total_cmp);
    let median = maxima[maxima.len() / 2];
    let median_old = maxima_old[maxima_old.len() / 2];
    let within = maxima.iter().filter(|&&m| m < 0.02).count();
    println!(
        "tip roughness at 0.0625 mm: {rough_old:.2} mm (kick friction), {rough_new:.2} mm \
         (solved contacts); per-bristle max tip distance 0.25 vs 0.0625 mm: median {median:.4} \
         mm (kick friction {median_old:.4} mm), {within} of {} below 0.02 mm, largest {:?}",
        maxima.len(),
        &maxima[maxima.len() - 3..]
    );
    // Measured 2026-12-13 (24 bristles, both strokes): roughness 25.0 mm (kick friction) and
    // 14.6 mm (solved contacts); per-bristle max median 0.0031 mm (kick friction 0.0063 mm),
    // 47 of 48 bristles below 0.02 mm, the last one flipping (6.2 mm).
    assert!(rough_new < 0.65 * rough_old, "{rough_new} {rough_old}");
    assert!(median < 0.005 && median < 0.6 * median_old, "{median} {median_old}");
    assert!(within + 2 >= maxima.len(), "{maxima:?}");
}
