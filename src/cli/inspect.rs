//! `bristle inspect`.

use bristle::error::{BristleError, Result};

#[derive(clap::Args)]
pub struct InspectArgs {}

pub fn run(_args: InspectArgs) -> Result<i32> {
    Err(BristleError::usage("`bristle inspect` is not implemented yet"))
}
