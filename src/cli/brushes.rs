//! `bristle brushes`.

use bristle::error::{BristleError, Result};

#[derive(clap::Args)]
pub struct BrushesArgs {}

pub fn run(_args: BrushesArgs) -> Result<i32> {
    Err(BristleError::usage("`bristle brushes` is not implemented yet"))
}
