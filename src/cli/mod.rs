//! Subcommands of the `bristle` binary. Each `run` returns the process exit code on success
//! (0, or non-zero when e.g. some files of a batch failed) or a `BristleError`.
pub mod bench;
pub mod brush_args;
pub mod brushes;
pub mod inspect;
pub mod interrupt;
pub mod io;
pub mod render;
pub mod rod;
