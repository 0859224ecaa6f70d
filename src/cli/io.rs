//! File I/O for the CLI: reading inputs (or stdin), writing outputs atomically (temporary file
//! in the same folder, then rename, so a failed or interrupted run leaves no partial file: see
//! `interrupt`), `--stats`.

use std::io::{Read, Write};

use bristle::error::{BristleError, Result};

/// Reads a whole input file, or standard input for `-`.
pub fn read_input(path: &str) -> Result<Vec<u8>> {
    if path == "-" {
        let mut buf = Vec::new();
        std::io::stdin().read_to_end(&mut buf).map_err(|e| {
            BristleError::input(format!("cannot read standard input: {e}")).in_file("-")
        })?;
        return Ok(buf);
    }
    std::fs::read(path).map_err(|e| BristleError::input(format!("cannot read: {e}")).in_file(path))
}

/// Reads a recording's bytes (or standard input for `-`), refusing a file larger than
/// `max_bytes` before reading it (`ReadLimits::max_bytes`).
pub fn read_input_limited(path: &str, max_bytes: u64) -> Result<Vec<u8>> {
    let too_big = |size: u64| {
        BristleError::input(format!(
            "{size} bytes, more than the limit of {max_bytes}; pass --no-limits to read it \
             anyway"
        ))
        .in_file(path)
    };
    if path == "-" {
        let mut buf = Vec::new();
        std::io::stdin().take(max_bytes.saturating_add(1)).read_to_end(&mut buf).map_err(|e| {
            BristleError::input(format!("cannot read standard input: {e}")).in_file("-")
        })?;
        if buf.len() as u64 > max_bytes {
            return Err(too_big(buf.len() as u64));
        }
        return Ok(buf);
    }
    match std::fs::metadata(path) {
        Ok(meta) if meta.is_file() && meta.len() > max_bytes => Err(too_big(meta.len())),
        _ => read_input(path),
    }
}

/// Writes `bytes` to `path` (standard output for `-`) through a temporary file and a rename.
pub fn write_atomic(path: &str, bytes: &[u8]) -> Result<()> {
    if path == "-" {
        return print_out(bytes);
    }
    let staged = super::interrupt::stage(path, bytes)?;
    super::interrupt::commit(vec![staged], || {})
}

/// Writes `bytes` to standard output. A reader that closed the pipe early (`bristle inspect
/// FILE | head`) took all it wanted: that is not an error.
pub fn print_out(bytes: &[u8]) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(BristleError::internal(format!("cannot write standard output: {e}")))
        }
        _ => Ok(()),
    }
}

/// Writes a serializable value as pretty JSON to `dest` (`-` for standard output).
pub fn write_json<T: serde::Serialize>(dest: &str, value: &T) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| BristleError::internal(format!("cannot serialize JSON: {e}")))?;
    text.push('\n');
    write_atomic(dest, text.as_bytes())
}
