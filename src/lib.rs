//! bristle: tablet stylus recordings to natural-media bristle-brush strokes.
//!
//! The pipeline flows one way (see `docs/DESIGN.md` and SPEC.md section 2):
//! recording ([`input`]) -> smooth brush path ([`path`]) -> brush ([`brush`]) ->
//! bristle physics ([`physics`]) driven along the path ([`stroke`]) -> contact poses ->
//! vector sweeps ([`vector`], SVG/PDF) and raster stamps ([`raster`], PNG/TIFF).
//! No module here reads or writes files; the `bristle` binary does all I/O.

pub mod bench;
pub mod brush;
pub mod error;
pub mod input;
pub mod path;
pub mod physics;
pub mod pipeline;
pub mod raster;
pub mod stats;
pub mod stroke;
pub mod vector;

pub use error::{BristleError, ErrorKind};
