//! Brush and driver options shared by `render`, `poses` and `bench`: `--brush` (a preset name
//! or a JSON file as written by `bristle brushes --save`), per-parameter overrides, and the
//! stroke driver's knobs.

use bristle::brush::{preset, preset_names, ranges as brush_ranges, BrushParams};
use bristle::error::{out_of_range, BristleError, Result};

use super::io::read_input;

#[derive(clap::Args, Debug, Clone, Default)]
pub struct BrushArgs {
    /// Brush: a preset name (see `bristle brushes`) or a brush JSON file.
    #[arg(long, value_name = "PRESET|FILE.json", default_value = "round-point")]
    pub brush: String,
    /// Brush size (round diameter, flat width), mm, 0.1..=300.
    #[arg(long, value_name = "MM")]
    pub size: Option<f64>,
    /// Length of the longest bristle, mm, 0.5..=300.
    #[arg(long, value_name = "MM")]
    pub length: Option<f64>,
    /// Number of bristles, 1..=4096.
    #[arg(long, value_name = "N")]
    pub bristles: Option<u32>,
    /// Bristle stiffness, 0 (soft) ..= 1 (stiff).
    #[arg(long, value_name = "0..1")]
    pub stiffness: Option<f64>,
    /// Bristle thickness relative to full coverage, 0..=1.
    #[arg(long, value_name = "0..1")]
    pub thickness: Option<f64>,
    /// Paint opacity, 0..=1.
    #[arg(long, value_name = "0..1")]
    pub opacity: Option<f64>,
    /// Paint colour, #rrggbb.
    #[arg(long, value_name = "#RRGGBB")]
    pub color: Option<String>,
    /// Seed of the bristle placement: any number 0..=18446744073709551615.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
}

impl BrushArgs {
    /// The brush parameters these options ask for: each override range-checked here (the
    /// error names the option), the rest validated by `Brush::build` (naming the file).
    pub fn params(&self) -> Result<BrushParams> {
        let mut params = load_brush(&self.brush)?;
        let fraction = brush_ranges::FRACTION;
        let overrides = [
            (self.size, "size", brush_ranges::SIZE_MM, "mm", &mut params.size_mm),
            (self.length, "length", brush_ranges::LENGTH_MM, "mm", &mut params.length_mm),
            (self.stiffness, "stiffness", fraction, "", &mut params.stiffness),
            (self.thickness, "thickness", fraction, "", &mut params.thickness),
            (self.opacity, "opacity", fraction, "", &mut params.opacity),
        ];
        for (value, option, range, unit, field) in overrides {
            if let Some(v) = value {
                *field = checked(v, option, range, unit)?;
            }
        }
        if let Some(v) = self.bristles {
            params.bristles = checked_count(v, "bristles", brush_ranges::BRISTLES)?;
        }
        if let Some(v) = &self.color {
            params.color = v.clone();
        }
        if let Some(v) = self.seed {
            params.seed = v;
        }
        Ok(params)
    }

    /// Builds the brush; errors name the brush file when there is one.
    pub fn build(&self) -> Result<bristle::brush::Brush> {
        let params = self.params()?;
        bristle::brush::Brush::build(&params).map_err(|e| {
            if preset(&self.brush).is_some() {
                e
            } else {
                e.in_file(&self.brush)
            }
        })
    }
}

/// A preset by name, else a brush JSON file.
pub fn load_brush(name_or_file: &str) -> Result<BrushParams> {
    if let Some(p) = preset(name_or_file) {
        return Ok(p);
    }
    let looks_like_file = name_or_file.ends_with(".json")
        || name_or_file.contains(std::path::MAIN_SEPARATOR)
        || std::path::Path::new(name_or_file).exists();
    if !looks_like_file {
        return Err(BristleError::usage(format!(
            "unknown brush {name_or_file:?}: not a preset ({}) nor a .json file",
            preset_names().join(", ")
        )));
    }
    let bytes = read_input(name_or_file)?;
    serde_json::from_slice::<BrushParams>(&bytes).map_err(|e| {
        let text = e.to_string();
        let message = match text.rfind(" at line ") {
            Some(i) => text[..i].to_string(),
            None => text,
        };
        BristleError::usage(message)
            .at(format!("line {}, column {}", e.line(), e.column()))
            .in_file(name_or_file)
    })
}

/// The stroke driver's knobs.
#[derive(clap::Args, Debug, Clone)]
pub struct DriverArgs {
    /// Arc length between physics steps, mm: the largest step (steps are split where their
    /// error asks). 0.001..=10.
    #[arg(long, value_name = "MM", default_value_t = 0.25)]
    pub physics_step: f64,
    /// Error a physics step of 0.25 mm may have before it is split, mm (scaled with the
    /// physics step). 0.0001..=10.
    #[arg(long, value_name = "MM", default_value_t = 0.03)]
    pub physics_tolerance: f64,
    /// Largest arc length between stamps, mm; a tenth of it bounds the motion's error
    /// between two poses (extra poses go where it strays further). 0.001..=10.
    #[arg(long, value_name = "MM", default_value_t = 0.25)]
    pub stamp_spacing: f64,
    /// Vertices per bristle (two root vertices included), 3..=64.
    #[arg(long, value_name = "N", default_value_t = 6)]
    pub vertices: usize,
}

/// Ranges of the numeric knobs (inclusive): each means something physically, and outside it a
/// render either runs away (a 1 nm physics step, a 1e-9 mm fit tolerance) or is meaningless.
pub mod ranges {
    /// Physics step, mm: from a micrometre (far below any stylus's precision) to 10 mm (most
    /// of a bristle's length).
    pub const PHYSICS_STEP_MM: (f64, f64) = (0.001, 10.0);
    /// Error a 0.25 mm physics step may have before it is split, mm.
    pub const PHYSICS_TOLERANCE_MM: (f64, f64) = (0.0001, 10.0);
    /// Largest stamp spacing, mm: a micrometre up to 10 mm.
    pub const STAMP_SPACING_MM: (f64, f64) = (0.001, 10.0);
    /// Curve-fit tolerance, mm: a micrometre up to 10 mm.
    pub const TOLERANCE_MM: (f64, f64) = (0.001, 10.0);
    /// Contact poses held before a long stroke is swept: a window of a thousand poses still
    /// holds a few stamps of a large brush; 10^8 poses are 4.8 GB.
    pub const WINDOW_POSES: (usize, usize) = (1000, 100_000_000);
    /// Blank border around a drawing, mm: up to a metre.
    pub const MARGIN_MM: (f64, f64) = (0.0, 1000.0);
    /// Vertices per bristle, the two root vertices included: one free segment (a stiff
    /// stick) to 62 (more than any bristle's bending shows; each costs a dense solve).
    pub const VERTICES: (usize, usize) = (3, 64);
    /// Raster resolution, pixels per inch: a 2.5 mm pixel to 5 micrometres.
    pub const DPI: (f64, f64) = (10.0, 4800.0);
    /// Paint load, pick-up wetness and mixing rate: fractions.
    pub const FRACTION: (f64, f64) = (0.0, 1.0);
    /// Timed repeats of each bench setting.
    pub const REPEATS: (usize, usize) = (1, 100);
}

/// `value` if it is a number within `range`, else a usage error naming the option, the value
/// and the range.
pub fn checked(value: f64, option: &str, range: (f64, f64), unit: &str) -> Result<f64> {
    if bristle::error::within(value, range) {
        Ok(value)
    } else {
        Err(BristleError::usage(format!("--{option} {}", out_of_range(value, range, unit))))
    }
}

/// [`checked`] for counts.
pub fn checked_count<T>(value: T, option: &str, range: (T, T)) -> Result<T>
where
    T: PartialOrd + std::fmt::Display + Copy,
{
    if range.0 <= value && value <= range.1 {
        Ok(value)
    } else {
        Err(BristleError::usage(format!("--{option} {}", out_of_range(value, range, ""))))
    }
}

impl DriverArgs {
    pub fn settings(&self) -> Result<bristle::stroke::DriverSettings> {
        checked_count(self.vertices, "vertices", ranges::VERTICES)?;
        let defaults = bristle::stroke::DriverSettings::default();
        Ok(bristle::stroke::DriverSettings {
            physics_step_mm: checked(
                self.physics_step,
                "physics-step",
                ranges::PHYSICS_STEP_MM,
                "mm",
            )?,
            physics_tolerance_mm: checked(
                self.physics_tolerance,
                "physics-tolerance",
                ranges::PHYSICS_TOLERANCE_MM,
                "mm",
            )?,
            stamp_spacing: checked(
                self.stamp_spacing,
                "stamp-spacing",
                ranges::STAMP_SPACING_MM,
                "mm",
            )?,
            vertices_per_bristle: self.vertices,
            ..defaults
        })
    }
}
