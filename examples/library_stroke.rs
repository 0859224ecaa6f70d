//! Using bristle as a library: build a brush, feed it stylus samples, get each bristle's
//! sweep and write the SVG. Run with `cargo run --example library_stroke > stroke.svg`.

use bristle::brush::{preset, Brush};
use bristle::input::{Sample, Stroke, Tilt};
use bristle::path::BrushPath;
use bristle::pipeline;
use bristle::stats::Stats;
use bristle::stroke::{simulate_stroke, DriverSettings};
use bristle::vector::write_svg;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A soft round brush, 6 mm across, 48 bristles, in a deep blue.
    let mut params = preset("round-point").ok_or("the round-point preset is missing")?;
    params.size_mm = 6.0;
    params.bristles = 48;
    params.color = "#1d3f8f".to_string();
    let brush = Brush::build(&params)?;

    // One S-shaped stroke over 0.6 s: pressure swells in the middle and fades at the end.
    let samples: Vec<Sample> = (0..=60)
        .map(|i| {
            let u = i as f64 / 60.0;
            Sample {
                t_s: 0.6 * u,
                x_mm: 10.0 + 60.0 * u,
                y_mm: 20.0 + 8.0 * (u * std::f64::consts::TAU).sin(),
                pressure: 0.2 + 0.7 * (u * std::f64::consts::PI).sin(),
                tilt: Tilt::VERTICAL,
                twist_rad: 0.0,
            }
        })
        .collect();
    let path = BrushPath::new(&Stroke { samples });

    // Physics along the path, then one exact, curve-fitted sweep per bristle.
    let driver = DriverSettings::default();
    let mut stats = Stats::default();
    let sim = simulate_stroke(&brush, &path, &driver, &mut stats);
    let contacts = [&sim.contacts];
    let tolerance_mm = pipeline::DEFAULT_TOLERANCE_MM;
    let sweeps = pipeline::sweep_strokes(
        &contacts,
        tolerance_mm,
        pipeline::vector_paint(&brush),
        &mut stats,
    );
    let view_box = pipeline::contact_bounds(&contacts, 2.0).unwrap_or([0.0, 0.0, 80.0, 40.0]);
    let meta = pipeline::metadata_json(&brush, &driver, tolerance_mm);
    let drawing = pipeline::drawing(sweeps, view_box, meta, tolerance_mm);

    print!("{}", write_svg(&drawing));
    eprintln!(
        "{} bristles touched the canvas, {} curve segments ({} hull pieces)",
        stats.swept_bristles, stats.curve_segments, stats.hull_pieces
    );
    Ok(())
}
