//! Convergence of the physics knobs at the default settings: for each recording given, the
//! default run against the reference run (physics step 0.0625 mm; 12 vertices), errors as in
//! `bristle bench` (union Hausdorff, area error, tip RMS, mm). Optional env `CONVERGE_STEPS`
//! (comma-separated physics steps, mm) and `CONVERGE_VERTICES` (vertex counts) replace the
//! single default setting. Run: `cargo run --release --example converge -- FILE...`.

use bristle::bench::{sweep_knob, Knob, KnobSweep, Settings};
use bristle::brush::preset;
use bristle::input::read_recording;
use bristle::stroke::DriverSettings;

fn list(var: &str, default: f64) -> Vec<f64> {
    std::env::var(var)
        .ok()
        .map(|s| s.split(',').filter_map(|v| v.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![default])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let defaults = Settings {
        brush: preset("round-point").ok_or("no round-point preset")?,
        driver: DriverSettings {
            // CONVERGE_DYNAMIC=1: the old dynamic stepping (h = the recording's time).
            relaxation: if std::env::var("CONVERGE_DYNAMIC").is_ok() {
                None
            } else {
                DriverSettings::default().relaxation
            },
            ..DriverSettings::default()
        },
        tolerance_mm: bristle::pipeline::DEFAULT_TOLERANCE_MM,
    };
    let sweeps = [
        KnobSweep {
            knob: Knob::PhysicsStep,
            settings: list("CONVERGE_STEPS", defaults.driver.physics_step_mm),
            default: defaults.driver.physics_step_mm,
            reference: 0.0625,
        },
        KnobSweep {
            knob: Knob::Vertices,
            settings: list("CONVERGE_VERTICES", defaults.driver.vertices_per_bristle as f64),
            default: defaults.driver.vertices_per_bristle as f64,
            reference: 12.0,
        },
    ];
    let only = std::env::var("CONVERGE_KNOB").unwrap_or_default();
    for input in std::env::args().skip(1) {
        let bytes = std::fs::read(&input)?;
        let recording = read_recording(&bytes, &input, None)?;
        for sweep in &sweeps {
            if !only.is_empty() && only != sweep.knob.name() {
                continue;
            }
            for r in sweep_knob(&input, &recording, &defaults, sweep, 1)? {
                println!(
                    "{:<28} {:<16} {:>7} wall {:>7.3} s  hausdorff {:>8.4}  area {:>8.5}  tip_rms {:>8.4}",
                    std::path::Path::new(&input).file_stem().unwrap_or_default().to_string_lossy(),
                    r.knob.name(),
                    r.setting,
                    r.wall_s,
                    r.hausdorff_mm,
                    r.area_error_mm,
                    r.tip_rms_mm.unwrap_or(f64::NAN)
                );
            }
        }
    }
    Ok(())
}
