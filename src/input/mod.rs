//! Recordings: every supported stylus format read into one in-memory model.
//!
//! Owns [`Recording`] (strokes of [`Sample`]s in document millimetres, seconds, pressure 0..1,
//! tilt, twist) and the readers that build it from bytes. Readers never touch the file system:
//! the CLI reads the bytes and names the file for error messages.

use serde::{Deserialize, Serialize};

use crate::error::Result;

/// Pen tilt: altitude above the canvas plane and azimuth within it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tilt {
    /// Angle between the pen axis and the canvas plane, rad: pi/2 is a vertical pen.
    pub altitude_rad: f64,
    /// Direction the pen leans toward, in the canvas plane, rad from +x toward +y
    /// (document space, y down).
    pub azimuth_rad: f64,
}

impl Tilt {
    pub const VERTICAL: Tilt = Tilt { altitude_rad: std::f64::consts::FRAC_PI_2, azimuth_rad: 0.0 };

    /// Unit vector along the pen from its tip toward its back end, in document space
    /// (x right, y down, z out of the canvas toward the artist).
    pub fn axis(&self) -> [f64; 3] {
        let (sa, ca) = self.altitude_rad.sin_cos();
        let (sz, cz) = self.azimuth_rad.sin_cos();
        [ca * cz, ca * sz, sa]
    }
}

/// One stylus sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time since the recording's start, s (non-decreasing within a stroke).
    pub t_s: f64,
    /// Position in document space, mm (origin top-left, y down).
    pub x_mm: f64,
    pub y_mm: f64,
    /// Normalised pressure, 0..1.
    pub pressure: f64,
    pub tilt: Tilt,
    /// Barrel rotation, rad.
    pub twist_rad: f64,
}

/// One pen-down stroke.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Stroke {
    pub samples: Vec<Sample>,
}

/// Which channels a file supplied and which were filled with defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Channels {
    pub time: bool,
    pub pressure: bool,
    pub tilt: bool,
    pub twist: bool,
}

/// The input formats we read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InputFormat {
    Json,
    Inkml,
    Mypaint,
    Xopp,
    Svg,
}

/// A whole recording: strokes in drawing order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recording {
    pub strokes: Vec<Stroke>,
    /// Page size in mm when the file states one.
    pub document_size_mm: Option<[f64; 2]>,
    pub channels: Channels,
    pub format: InputFormat,
}

/// Reads a recording from `bytes`. `name` is the file name (used to choose the format by
/// extension when `format` is `None`, after content sniffing); errors carry it.
pub fn read_recording(bytes: &[u8], name: &str, format: Option<InputFormat>) -> Result<Recording> {
    let _ = (bytes, format);
    Err(crate::error::BristleError::input("no reader yet").in_file(name))
}
