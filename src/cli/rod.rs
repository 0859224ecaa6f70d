//! `bristle rod`.

use bristle::error::{BristleError, Result};

#[derive(clap::Args)]
pub struct RodArgs {}

pub fn run(_args: RodArgs) -> Result<i32> {
    Err(BristleError::usage("`bristle rod` is not implemented yet"))
}
