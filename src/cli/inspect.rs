//! `bristle inspect FILE...`: what each recording holds (strokes, samples, time, bounds,
//! channels present or defaulted), as text or JSON. A file that fails is reported on stderr
//! and the others are still inspected; the exit code is then 2.

use bristle::error::Result;
use bristle::input::summary::{summarize, RecordingSummary};
use bristle::input::{read_described, InputFormat};
use serde::Serialize;

use super::io::{print_out, read_input_limited, write_json};

#[derive(clap::Args)]
pub struct InspectArgs {
    /// Recordings to inspect (`-` for standard input).
    #[arg(required = true)]
    pub files: Vec<String>,
    /// Print JSON (an array with one object per file) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Read every file as this format instead of sniffing it (json, inkml, mypaint, xopp, svg,
    /// rnote, uim, tldraw, excalidraw, remarkable, perfect-freehand).
    #[arg(long, value_name = "FORMAT", value_parser = InputFormat::from_name)]
    pub input_format: Option<InputFormat>,
    /// Leave out the per-stroke lines (text) or list (JSON).
    #[arg(long)]
    pub summary: bool,
}

#[derive(Serialize)]
struct FileReport {
    file: String,
    #[serde(flatten)]
    summary: RecordingSummary,
}

pub fn run(args: InspectArgs) -> Result<i32> {
    let mut reports = Vec::new();
    let mut failed = false;
    for file in &args.files {
        let result = read_input_limited(file, bristle::input::MAX_INPUT_BYTES)
            .and_then(|b| read_described(&b, file, args.input_format));
        match result {
            Ok(described) => {
                let mut summary = summarize(&described.recording);
                summary.found = described.found;
                if args.summary {
                    summary.stroke_list.clear();
                }
                if !args.json {
                    print_out(text_report(file, &summary).as_bytes())?;
                }
                reports.push(FileReport { file: file.clone(), summary });
            }
            Err(e) => {
                eprintln!("bristle: {e}");
                failed = true;
            }
        }
    }
    if args.json {
        write_json("-", &reports)?;
    }
    Ok(if failed { 2 } else { 0 })
}

fn text_report(file: &str, s: &RecordingSummary) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{file}: {}, {} strokes, {} samples, {:.3} s",
        s.format, s.strokes, s.samples, s.duration_s
    );
    if let Some(b) = &s.bounds_mm {
        let _ = writeln!(
            out,
            "  bounds: x {:.3}..{:.3} mm, y {:.3}..{:.3} mm",
            b.min_x, b.max_x, b.min_y, b.max_y
        );
    }
    if let Some([w, h]) = s.document_size_mm {
        let _ = writeln!(out, "  document: {w:.3} x {h:.3} mm");
    }
    if let Some([lo, hi]) = s.pressure_range {
        let _ = writeln!(out, "  pressure: {lo:.4}..{hi:.4}");
    }
    let _ = writeln!(
        out,
        "  channels present: {}; defaulted: {}",
        s.channels.present.join(", "),
        if s.channels.defaulted.is_empty() {
            "none".to_string()
        } else {
            s.channels.defaulted.join(", ")
        }
    );
    for line in &s.found {
        let _ = writeln!(out, "  found: {line}");
    }
    for (i, st) in s.stroke_list.iter().enumerate() {
        let bounds = st.bounds_mm.map_or(String::new(), |b| {
            format!(", x {:.3}..{:.3} y {:.3}..{:.3} mm", b.min_x, b.max_x, b.min_y, b.max_y)
        });
        let _ = writeln!(
            out,
            "  stroke {}: {} samples, {:.3}..{:.3} s ({:.3} s), {:.3} mm long, pressure \
             {:.4}..{:.4}{bounds}",
            i + 1,
            st.samples,
            st.start_s,
            st.end_s,
            st.duration_s,
            st.length_mm,
            st.pressure_range[0],
            st.pressure_range[1]
        );
    }
    out
}
