//! The one error type users see: what went wrong, in which file, at which place.
//!
//! Every failure a user can cause becomes a `BristleError` whose `Display` is a single line
//! `FILE: PLACE: message` (file and place omitted when unknown). The CLI maps
//! [`ErrorKind::Input`] and [`ErrorKind::Usage`] to exit code 2 and [`ErrorKind::Internal`] to 1.

use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The input file is malformed or holds values we cannot accept.
    Input,
    /// The command line or a settings file asks for something invalid.
    Usage,
    /// Writing output or an invariant of ours failed.
    Internal,
}

#[derive(Debug, Clone, PartialEq)]
pub struct BristleError {
    pub kind: ErrorKind,
    /// The file the problem is in, as the user named it.
    pub file: Option<String>,
    /// Where in the file: "line 12", "trace 3, sample 17", "stroke 2".
    pub place: Option<String>,
    pub message: String,
}

impl BristleError {
    pub fn input(message: impl Into<String>) -> Self {
        Self { kind: ErrorKind::Input, file: None, place: None, message: message.into() }
    }
    pub fn usage(message: impl Into<String>) -> Self {
        Self { kind: ErrorKind::Usage, file: None, place: None, message: message.into() }
    }
    pub fn internal(message: impl Into<String>) -> Self {
        Self { kind: ErrorKind::Internal, file: None, place: None, message: message.into() }
    }
    /// Sets the place unless a more precise one was already given.
    pub fn at(mut self, place: impl Into<String>) -> Self {
        if self.place.is_none() {
            self.place = Some(place.into());
        }
        self
    }
    /// Sets the file unless one was already given.
    pub fn in_file(mut self, file: impl Into<String>) -> Self {
        if self.file.is_none() {
            self.file = Some(file.into());
        }
        self
    }
    /// Process exit code for this error: 2 for bad input or usage, 1 for internal failures.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            ErrorKind::Input | ErrorKind::Usage => 2,
            ErrorKind::Internal => 1,
        }
    }
}

impl fmt::Display for BristleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}: ")?;
        }
        if let Some(place) = &self.place {
            write!(f, "{place}: ")?;
        }
        // One line, whatever the message holds.
        write!(f, "{}", self.message.replace(['\n', '\r'], " "))
    }
}

impl std::error::Error for BristleError {}

pub type Result<T> = std::result::Result<T, BristleError>;

/// The one wording of every range error: "must be in LO ..= HI UNIT, got VALUE" (the caller
/// puts the option or field in front).
pub fn out_of_range<T: fmt::Display>(value: T, range: (T, T), unit: &str) -> String {
    let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
    format!("must be in {} ..= {}{unit}, got {value}", range.0, range.1)
}

/// Whether `value` is a number within the inclusive `range` (NaN and infinities never are).
pub fn within(value: f64, range: (f64, f64)) -> bool {
    value.is_finite() && (range.0..=range.1).contains(&value)
}
