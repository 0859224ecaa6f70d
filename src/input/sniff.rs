//! Choosing a reader: gzip detection, content sniffing, then the file extension.

use std::io::Read;

use super::{jsonish, InputFormat};
use crate::error::{BristleError, Result};

pub(crate) fn is_gzip(bytes: &[u8]) -> bool {
    bytes.starts_with(&[0x1f, 0x8b])
}

/// Inflates a gzip stream (all members), refusing more than `max_bytes`. The stream is first
/// inflated into nothing, only counting, so refusing a gzip bomb holds no memory (a 2.4 MB
/// bomb inflates to 2.4 GB); a stream within the limit is then inflated into a buffer of its
/// exact size.
pub(crate) fn gunzip(bytes: &[u8], max_bytes: u64) -> Result<Vec<u8>> {
    let corrupt = |e: std::io::Error| {
        BristleError::input(format!("corrupt gzip data: {e}")).at("gzip stream")
    };
    let mut counting = flate2::read::MultiGzDecoder::new(bytes).take(max_bytes.saturating_add(1));
    let size = std::io::copy(&mut counting, &mut std::io::sink()).map_err(corrupt)?;
    if size > max_bytes {
        return Err(BristleError::input(format!(
            "gzip data inflates to more than the limit of {max_bytes} bytes; pass --no-limits \
             to read it anyway"
        ))
        .at("gzip stream"));
    }
    let mut out = Vec::new();
    out.try_reserve_exact(size as usize).map_err(|_| {
        BristleError::input(format!("gzip data inflates to {size} bytes, more than memory holds"))
            .at("gzip stream")
    })?;
    flate2::read::MultiGzDecoder::new(bytes).read_to_end(&mut out).map_err(corrupt)?;
    Ok(out)
}

fn extension(name: &str) -> Option<&str> {
    let file = name.rsplit(['/', '\\']).next().unwrap_or(name);
    file.rsplit_once('.').map(|(_, ext)| ext).filter(|e| !e.is_empty())
}

/// The format named by the file's extension, if it names one.
pub(crate) fn format_of_extension(name: &str) -> Option<InputFormat> {
    extension(name).and_then(InputFormat::from_extension)
}

/// What the content alone shows of its format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Sniffed {
    pub format: InputFormat,
    /// False for JSON whose top level does not tell which app wrote it (read as our JSON
    /// unless the extension names another JSON-based format).
    pub decided: bool,
}

/// Picks the reader for (already inflated) content from what [`sniff`] found in it, then the
/// extension of `name`.
pub(crate) fn choose(sniffed: Option<Sniffed>, name: &str) -> Result<InputFormat> {
    if let Some(s) = sniffed {
        match format_of_extension(name) {
            Some(ext) if !s.decided && is_json_based(ext) => return Ok(ext),
            _ => return Ok(s.format),
        }
    }
    if let Some(f) = format_of_extension(name) {
        return Ok(f);
    }
    let what = match extension(name) {
        Some(ext) => format!("unknown extension `.{ext}`"),
        None => "no extension".to_string(),
    };
    Err(BristleError::input(format!(
        "{what} and content of no known format; choose one with --input-format ({})",
        InputFormat::names()
    )))
}

/// Formats stored as JSON text (possibly inside gzip).
fn is_json_based(f: InputFormat) -> bool {
    matches!(
        f,
        InputFormat::Json
            | InputFormat::Rnote
            | InputFormat::Tldraw
            | InputFormat::Excalidraw
            | InputFormat::Freehand
    )
}

fn strip_bom(content: &[u8]) -> &[u8] {
    content.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(content)
}

/// Recognises a format from the content alone: magic bytes, the XML root, the top-level keys
/// of JSON, a MyPaint data line.
/// The top-level keys of JSON are read once, by a scan of the whole text.
pub(crate) fn sniff(content: &[u8]) -> Option<Sniffed> {
    let decided = |format| Sniffed { format, decided: true };
    if content.len() >= 12 && content.starts_with(b"RIFF") && &content[8..12] == b"UINK" {
        return Some(decided(InputFormat::Uim));
    }
    if content.starts_with(b"reMarkable .lines file") {
        return Some(decided(InputFormat::Remarkable));
    }
    let head = &content[..content.len().min(64 * 1024)];
    let head = head.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(head);
    let text = String::from_utf8_lossy(head);
    let trimmed = text.trim_start();
    match trimmed.as_bytes().first()? {
        b'{' | b'[' => Some(match jsonish::kind(strip_bom(content)) {
            Some(format) => decided(format),
            None => Sniffed { format: InputFormat::Json, decided: false },
        }),
        b'<' => match root_element(trimmed)?.as_str() {
            "ink" => Some(decided(InputFormat::Inkml)),
            "svg" => Some(decided(InputFormat::Svg)),
            "xournal" => Some(decided(InputFormat::Xopp)),
            _ => None,
        },
        _ => looks_like_mypaint(trimmed).then(|| decided(InputFormat::Mypaint)),
    }
}

/// Local name of the first element, skipping declarations, comments and a doctype.
fn root_element(mut text: &str) -> Option<String> {
    loop {
        text = text.trim_start();
        if let Some(rest) = text.strip_prefix("<?") {
            text = &rest[rest.find("?>")? + 2..];
        } else if let Some(rest) = text.strip_prefix("<!--") {
            text = &rest[rest.find("-->")? + 3..];
        } else if let Some(rest) = text.strip_prefix("<!") {
            text = &rest[rest.find('>')? + 1..];
        } else {
            let rest = text.strip_prefix('<')?;
            let end = rest
                .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
                .unwrap_or(rest.len());
            let name = &rest[..end];
            let local = name.rsplit(':').next().unwrap_or(name);
            return Some(local.to_ascii_lowercase());
        }
    }
}

/// The first data line holds exactly four numbers.
fn looks_like_mypaint(text: &str) -> bool {
    let line = text.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with('#'));
    line.is_some_and(|l| {
        let fields: Vec<&str> = l.split_whitespace().collect();
        fields.len() == 4 && fields.iter().all(|f| f.parse::<f64>().is_ok())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sniffed(content: &[u8]) -> Option<InputFormat> {
        sniff(content).map(|s| s.format)
    }

    #[test]
    fn sniffs_by_content() {
        assert_eq!(sniffed(b"  {\"strokes\": []}"), Some(InputFormat::Json));
        assert_eq!(
            sniffed(b"<?xml version=\"1.0\"?>\n<!-- c --><inkml:ink xmlns:inkml=\"x\">"),
            Some(InputFormat::Inkml)
        );
        assert_eq!(
            sniffed(b"<ink xmlns=\"http://www.w3.org/2003/InkML\">"),
            Some(InputFormat::Inkml)
        );
        assert_eq!(sniffed(b"<!DOCTYPE svg><svg>"), Some(InputFormat::Svg));
        assert_eq!(sniffed(b"<xournal creator=\"x\">"), Some(InputFormat::Xopp));
        assert_eq!(sniffed(b"0.0 1.5e2 2 0.5\n"), Some(InputFormat::Mypaint));
        assert_eq!(sniffed(b"RIFF\x04\0\0\0UINK"), Some(InputFormat::Uim));
        assert_eq!(sniffed(b"RIFF\x04\0\0\0WAVE"), None);
        assert_eq!(sniffed(b"reMarkable .lines file, version=6   "), Some(InputFormat::Remarkable));
        assert_eq!(sniffed(b"\n {\"tldrawFileFormatVersion\": 1}"), Some(InputFormat::Tldraw));
        assert_eq!(sniffed(b"[[1, 2, 0.5]]"), Some(InputFormat::Freehand));
        assert_eq!(sniffed(b"hello world"), None);
        assert_eq!(sniffed(b"<html>"), None);
    }

    #[test]
    fn extension_decides_when_content_does_not() {
        assert_eq!(choose(sniff(b"garbage"), "a/b.inkml").unwrap(), InputFormat::Inkml);
        assert_eq!(choose(sniff(b"{}"), "a/b.inkml").unwrap(), InputFormat::Json);
        // JSON whose keys do not tell: a JSON-based format's extension decides.
        assert_eq!(choose(sniff(b"{}"), "a/b.tldr").unwrap(), InputFormat::Tldraw);
        assert_eq!(choose(sniff(b"{\"x\": 1}"), "b.excalidraw").unwrap(), InputFormat::Excalidraw);
        // Keys that tell win over the extension.
        assert_eq!(choose(sniff(b"{\"strokes\": []}"), "b.tldr").unwrap(), InputFormat::Json);
        let err = choose(sniff(b"garbage"), "dir.v2/file.foo").unwrap_err();
        assert!(err.to_string().starts_with("unknown extension `.foo`"), "{err}");
        let err = choose(sniff(b"garbage"), "dir.v2/file").unwrap_err();
        assert!(err.to_string().starts_with("no extension"), "{err}");
    }
}
