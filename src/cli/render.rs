//! `bristle render`.

use bristle::error::{BristleError, Result};

#[derive(clap::Args)]
pub struct RenderArgs {}

pub fn run(_args: RenderArgs) -> Result<i32> {
    Err(BristleError::usage("`bristle render` is not implemented yet"))
}
