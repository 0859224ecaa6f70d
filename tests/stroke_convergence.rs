//! Convergence of the quasi-static stroke driver: contact centres at fixed arc lengths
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

/// A bundled recording, one path per stroke.
fn fixture_paths(name: &str) -> Vec<BrushPath> {
    let file = format!("{}/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    let bytes = std::fs::read(&file).unwrap();
    let recording = bristle::input::read_recording(&bytes, &file, None).unwrap();
    recording.strokes.iter().map(BrushPath::new).collect()
}

/// Every stroke of `paths` simulated with `settings`, contact centres probed every 0.5 mm.
fn simulate_all(
    paths: &[BrushPath],
    brush: &Brush,
    settings: &DriverSettings,
) -> Vec<StrokeSimulation> {
    let s = DriverSettings { tip_probe_spacing_mm: 0.5, ..settings.clone() };
    paths.iter().map(|p| simulate_stroke(brush, p, &s, &mut Stats::default())).collect()
}

/// RMS distance between the contact centres of two runs where both touch, mm, and the
/// number of probes where only one does.
fn contact_rms(a: &[StrokeSimulation], b: &[StrokeSimulation]) -> (f64, usize) {
    let (mut sum, mut n, mut mismatched) = (0.0, 0usize, 0usize);
    for (x, y) in a.iter().zip(b) {
        for (p, q) in x.tip_probes.iter().zip(&y.tip_probes) {
            for (c, d) in p.contact_centers_mm.iter().zip(&q.contact_centers_mm) {
                match (c, d) {
                    (Some(c), Some(d)) => {
                        sum += (c[0] - d[0]).powi(2) + (c[1] - d[1]).powi(2);
                        n += 1;
                    }
                    (None, None) => {}
                    _ => mismatched += 1,
                }
            }
        }
    }
    assert!(n > 1000, "{n} contacts compared");
    ((sum / n as f64).sqrt(), mismatched)
}

/// Contact-centre RMS between runs at successive halvings of the physics step, 0.25 mm down
/// to 0.03125 mm, with `brush` and the settings `at(step)`.
fn halvings_with(name: &str, brush: &Brush, at: impl Fn(f64) -> DriverSettings) -> Vec<f64> {
    let paths = fixture_paths(name);
    let runs: Vec<Vec<StrokeSimulation>> = [0.25, 0.125, 0.0625, 0.03125]
        .iter()
        .map(|&s| simulate_all(&paths, brush, &at(s)))
        .collect();
    let rms: Vec<f64> = runs.windows(2).map(|w| contact_rms(&w[0], &w[1]).0).collect();
    println!("{name}: contact-centre RMS per halving {rms:?} mm");
    rms
}

/// [`halvings_with`] the test brush at the default settings.
fn halvings(name: &str) -> Vec<f64> {
    halvings_with(name, &brush(), with_step)
}

#[test]
fn contacts_converge_as_the_physics_step_is_refined() {
    // The measure: the distance between runs at successive halvings falls by at least
    // 1.6 per halving. Measured (24 bristles): 5.5e-5, 1.5e-5, 4.9e-6 mm. The other fixtures
    // are measured by the bench (BENCHMARKS.md): there single bristles that snap or flip at a
    // place that moves with the step set the RMS at the coarser steps.
    let example = halvings("json/example.json");
    assert!(example[0] < 0.001, "{example:?}");
    assert!(example.windows(2).all(|w| w[1] < w[0] / 1.6), "{example:?}");
}

/// [`halvings_with`] the default brush (64 bristles) at the default settings.
fn default_brush_halvings(name: &str) -> Vec<f64> {
    let brush = Brush::build(&preset("round-point").unwrap()).unwrap();
    halvings_with(name, &brush, with_step)
}

#[test]
fn hey_contacts_converge() {
    // The measure on a real recording: perfect-freehand's "hey", with a U-turn at
    // 320 mm and several tight turns (walked at 0.2 rad of the path's tangent a step at
    // 0.25 mm). Measured: 0.00146, 0.00051, 0.00015 mm (ratios 2.9 and 3.4). With the tight
    // turns in whole steps the step straddling the U-turn left the tip where the turn fell
    // within it, a place that moves with the step (0.0038, 0.0023, 0.0003 mm).
    let rms = default_brush_halvings("json/perfect_freehand_hey.json");
    assert!(rms[0] < 0.003, "{rms:?}");
    assert!(rms.windows(2).all(|w| w[1] < w[0] / 2.0), "{rms:?}");
}

#[test]
fn waves_contacts_converge() {
    // perfect-freehand's "waves": 1.45 m of arc length with a U-turn at 155 mm after which
    // bristle 57 is pushed tip first for 30 mm (an unstable caster that amplifies the
    // turn's error about 250x). Measured: 0.00187, 0.00083, 0.00019 mm (ratios 2.25, 4.4).
    let rms = default_brush_halvings("json/perfect_freehand_waves.json");
    assert!(rms[0] < 0.004, "{rms:?}");
    assert!(rms.windows(2).all(|w| w[1] < w[0] / 1.6), "{rms:?}");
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
fn quasi_static_tips_converge_where_the_dynamics_do_not() {
    let paths = fixture_paths("json/example.json");
    let reference = with_step(0.0625);
    let error = example_error(&paths, &with_step(0.25), &reference);
    let dynamic = |s: f64| DriverSettings { statics: None, ..with_step(s) };
    let dynamic_error = example_error(&paths, &dynamic(0.25), &dynamic(0.0625));
    println!(
        "example.json, tip RMS and max against 0.0625 mm at 0.25 mm: quasi-static {error:?}, \
         dynamic {dynamic_error:?}"
    );
    // Measured: quasi-static RMS 5.2e-5 mm (max 0.0016 mm); the dynamics 0.24 mm (max 1.6 mm).
    assert!(error.0 < 0.001 && error.1 < 0.02, "{error:?}");
    assert!(error.0 < 0.01 * dynamic_error.0, "{error:?} {dynamic_error:?}");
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
    let dynamic = DriverSettings { statics: None, ..Default::default() };
    let (slow_dynamic, _) = simulate(&curve(100.0), dynamic.clone());
    let (fast_dynamic, _) = simulate(&curve(200.0), dynamic);
    let (rms, _) = tip_error(&slow_dynamic, &fast_dynamic);
    println!("dynamic bristles: tip RMS {rms:.3} mm between 100 and 200 mm/s");
    assert!(rms > 0.01, "{rms}");
}
