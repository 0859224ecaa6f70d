//! `bristle rod SCENARIO.json`: runs one rod scenario (SI units, see docs/PHYSICS.md) and prints
//! the result as JSON.

use bristle::error::Result;
use bristle::physics::scenario::Scenario;

use super::io::{read_input, write_json};

#[derive(clap::Args)]
pub struct RodArgs {
    /// Scenario JSON file (`-` for standard input).
    pub scenario: String,
    /// Where to write the result JSON (`-` for standard output).
    #[arg(short, long, default_value = "-")]
    pub output: String,
}

pub fn run(args: RodArgs) -> Result<i32> {
    let bytes = read_input(&args.scenario)?;
    let scenario = Scenario::from_json(&bytes).map_err(|e| e.in_file(&args.scenario))?;
    let result = scenario.run().map_err(|e| e.in_file(&args.scenario))?;
    write_json(&args.output, &result)?;
    Ok(0)
}
