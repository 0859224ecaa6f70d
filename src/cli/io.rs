//! File I/O for the CLI: reading inputs (or stdin), writing outputs atomically (temporary file
//! in the same folder, then rename, so a failed run leaves no partial file), `--stats`.

use std::io::{Read, Write};
use std::path::Path;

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
        let mut out = std::io::stdout().lock();
        return out
            .write_all(bytes)
            .and_then(|_| out.flush())
            .map_err(|e| BristleError::internal(format!("cannot write standard output: {e}")));
    }
    let target = Path::new(path);
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => Path::new(".").to_path_buf(),
    };
    let file_name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    let tmp = dir.join(format!(".{file_name}.{}.tmp", std::process::id()));
    let fail =
        |e: std::io::Error| BristleError::internal(format!("cannot write: {e}")).in_file(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, target)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(e));
    }
    Ok(())
}

/// Writes a serializable value as pretty JSON to `dest` (`-` for standard output).
pub fn write_json<T: serde::Serialize>(dest: &str, value: &T) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| BristleError::internal(format!("cannot serialize JSON: {e}")))?;
    text.push('\n');
    write_atomic(dest, text.as_bytes())
}
