//! Contact poses as JSON: `bristle poses INPUT --out FILE.json` (hidden; the lead's
//! `bristle render --poses FILE.json` calls [`write_poses`]). Format (compact JSON):
//! `{"strokes": [{"bristles": [{"id", "diameter_mm", "runs": [[{"t_s", "stamp", "center_mm",
//! "radii_mm", "angle_rad"}, ...], ...]}], "stamp_count"}]}`.

use std::time::Instant;

use bristle::error::{BristleError, Result};
use bristle::input::read_recording;
use bristle::stats::Stats;
use bristle::stroke::poses_for_recording;

use super::brush_args::{BrushArgs, DriverArgs};
use super::io::{read_input, write_atomic, write_json};

#[derive(clap::Args)]
pub struct PosesArgs {
    /// Recording to read (`-` for standard input).
    pub input: String,
    /// Where to write the poses JSON (`-` for standard output).
    #[arg(long, value_name = "FILE.json")]
    pub out: String,
    #[command(flatten)]
    pub brush: BrushArgs,
    #[command(flatten)]
    pub driver: DriverArgs,
    /// Write work counters as JSON to this file (`-` for standard output).
    #[arg(long, value_name = "FILE.json|-")]
    pub stats: Option<String>,
}

pub fn run(args: PosesArgs) -> Result<i32> {
    write_poses(&args.input, &args.out, &args.brush, &args.driver, args.stats.as_deref())?;
    Ok(0)
}

/// Reads `input`, simulates the brush over every stroke and writes the poses to `out`
/// (atomically), and the counters to `stats_out` when given.
pub fn write_poses(
    input: &str,
    out: &str,
    brush: &BrushArgs,
    driver: &DriverArgs,
    stats_out: Option<&str>,
) -> Result<()> {
    let brush = brush.build()?;
    let settings = driver.settings()?;
    let mut stats = Stats::default();
    let started = Instant::now();
    let recording = read_recording(&read_input(input)?, input, None)?;
    stats.time_s.read = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let poses = poses_for_recording(&recording, &brush, &settings, &mut stats);
    stats.time_s.physics = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let mut bytes = serde_json::to_vec(&poses)
        .map_err(|e| BristleError::internal(format!("cannot serialize poses: {e}")))?;
    bytes.push(b'\n');
    write_atomic(out, &bytes)?;
    stats.time_s.write = started.elapsed().as_secs_f64();
    if let Some(dest) = stats_out {
        write_json(dest, &stats)?;
    }
    Ok(())
}
