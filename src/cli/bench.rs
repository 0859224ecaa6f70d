//! `bristle bench`.

use bristle::error::{BristleError, Result};

#[derive(clap::Args)]
pub struct BenchArgs {}

pub fn run(_args: BenchArgs) -> Result<i32> {
    Err(BristleError::usage("`bristle bench` is not implemented yet"))
}
