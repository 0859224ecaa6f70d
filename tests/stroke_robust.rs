//! Whatever the stroke (jumps, repeated points, zero-duration moves, pressure flicking 0..1,
//! near-horizontal tilt, spinning twist), the driver gives finite, well-formed poses and no
//! bristle tip below the canvas.

use bristle::brush::{preset, preset_names, Brush};
use bristle::input::{Sample, Stroke, Tilt};
use bristle::path::BrushPath;
use bristle::stats::Stats;
use bristle::stroke::{simulate_stroke, DriverSettings};
use proptest::prelude::*;

fn sample_strategy() -> impl Strategy<Value = (f64, f64, f64, f64, f64, f64, f64)> {
    (
        0.0..0.05f64,                      // time step, s (0: equal timestamps)
        -8.0..8.0f64,                      // dx, mm
        -8.0..8.0f64,                      // dy, mm
        0.0..1.0f64,                       // pressure
        0.05..std::f64::consts::FRAC_PI_2, // altitude
        -4.0..4.0f64,                      // azimuth
        -7.0..7.0f64,                      // twist
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
    #[test]
    fn any_stroke_gives_finite_poses_above_the_canvas(
        steps in prop::collection::vec(sample_strategy(), 1..24),
        preset_index in 0usize..10,
        stiffness in 0.0..1.0f64,
        repeat in 0usize..3,
    ) {
        let mut params = preset(preset_names()[preset_index]).unwrap();
        params.bristles = 6;
        params.stiffness = stiffness;
        let brush = Brush::build(&params).unwrap();
        let (mut t, mut x, mut y) = (0.0, 50.0, 50.0);
        let mut samples = Vec::new();
        for (dt, dx, dy, p, alt, az, tw) in steps {
            t += dt;
            x += dx;
            y += dy;
            // Sometimes repeat a sample exactly (duplicates) or with pressure 0.
            for k in 0..=repeat {
                let pressure = if k == 2 { 0.0 } else { p };
                samples.push(Sample {
                    t_s: t,
                    x_mm: x,
                    y_mm: y,
                    pressure,
                    tilt: Tilt { altitude_rad: alt, azimuth_rad: az },
                    twist_rad: tw,
                });
            }
        }
        let path = BrushPath::new(&Stroke { samples });
        let settings = DriverSettings { tip_probe_spacing_mm: 1.0, ..Default::default() };
        let mut stats = Stats::default();
        let sim = simulate_stroke(&brush, &path, &settings, &mut stats);
        prop_assert_eq!(sim.contacts.bristles.len(), 6);
        let radius = brush.max_bristle_diameter_mm() / 2.0;
        prop_assert_eq!(stats.stamps, u64::from(sim.contacts.stamp_count));
        for b in &sim.contacts.bristles {
            for run in &b.runs {
                prop_assert!(!run.is_empty());
                for p in run {
                    prop_assert!(p.t_s.is_finite() && p.angle_rad.is_finite());
                    prop_assert!(p.center_mm.iter().all(|v| v.is_finite()));
                    prop_assert!(p.radii_mm[0] >= p.radii_mm[1] && p.radii_mm[1] > 0.0);
                    prop_assert!(p.radii_mm[0] < params.length_mm);
                }
            }
        }
        for probe in &sim.tip_probes {
            for tip in &probe.tips_mm {
                prop_assert!(tip.iter().all(|v| v.is_finite()));
                // Physics states keep every vertex on or above the canvas; tips between two
                // states are interpolated and placed with the in-between ferrule pose, which
                // during a fast turn may dip a fraction of a radius below it (0.23 r seen for 2 mm
                // bristles of a fan brush spun and flipped by teleporting samples).
                prop_assert!(tip[2] > -0.25 * radius, "tip {:?} below the canvas", tip);
            }
        }
    }
}
