//! A recording's vital numbers (what `bristle inspect` prints): strokes, samples, time span,
//! bounding box, pressure range, and which channels the file supplied or we defaulted.

use serde::Serialize;

use super::{Channels, InputFormat, Recording, Stroke};

/// Axis-aligned bounds in document space, mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundsMm {
    pub min_x: f64,
    pub min_y: f64,
    pub max_x: f64,
    pub max_y: f64,
}

impl BoundsMm {
    fn of(strokes: &[&Stroke]) -> Option<BoundsMm> {
        let mut it = strokes.iter().flat_map(|s| s.samples.iter());
        let first = it.next()?;
        let mut b =
            BoundsMm { min_x: first.x_mm, min_y: first.y_mm, max_x: first.x_mm, max_y: first.y_mm };
        for s in it {
            b.min_x = b.min_x.min(s.x_mm);
            b.min_y = b.min_y.min(s.y_mm);
            b.max_x = b.max_x.max(s.x_mm);
            b.max_y = b.max_y.max(s.y_mm);
        }
        Some(b)
    }
}

/// Numbers of one stroke.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeSummary {
    pub samples: usize,
    pub start_s: f64,
    pub end_s: f64,
    pub duration_s: f64,
    /// Polyline length through the samples, mm.
    pub length_mm: f64,
    pub bounds_mm: Option<BoundsMm>,
    pub pressure_range: [f64; 2],
}

/// Channel names split by where their values came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelReport {
    pub present: Vec<&'static str>,
    pub defaulted: Vec<&'static str>,
}

impl ChannelReport {
    pub fn of(c: &Channels) -> ChannelReport {
        let mut r = ChannelReport { present: vec!["x", "y"], defaulted: Vec::new() };
        for (name, has) in
            [("time", c.time), ("pressure", c.pressure), ("tilt", c.tilt), ("twist", c.twist)]
        {
            if has {
                r.present.push(name);
            } else {
                r.defaulted.push(name);
            }
        }
        r
    }
}

/// Numbers of a whole recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordingSummary {
    pub format: InputFormat,
    pub strokes: usize,
    pub samples: usize,
    /// From the first sample of the first stroke to the last sample of the last, s.
    pub duration_s: f64,
    pub bounds_mm: Option<BoundsMm>,
    pub document_size_mm: Option<[f64; 2]>,
    pub pressure_range: Option<[f64; 2]>,
    pub channels: ChannelReport,
    /// What the reader found on the way (shapes, elements, encodings, units, skipped items);
    /// empty unless filled from [`super::Described::found`].
    pub found: Vec<String>,
    pub stroke_list: Vec<StrokeSummary>,
}

fn pressure_range(strokes: &[&Stroke]) -> Option<[f64; 2]> {
    let mut it = strokes.iter().flat_map(|s| s.samples.iter()).map(|s| s.pressure);
    let first = it.next()?;
    Some(it.fold([first, first], |[lo, hi], p| [lo.min(p), hi.max(p)]))
}

pub fn summarize(rec: &Recording) -> RecordingSummary {
    let all: Vec<&Stroke> = rec.strokes.iter().collect();
    let stroke_list = rec
        .strokes
        .iter()
        .map(|s| {
            let start_s = s.samples.first().map_or(0.0, |x| x.t_s);
            let end_s = s.samples.last().map_or(0.0, |x| x.t_s);
            let length_mm = s
                .samples
                .windows(2)
                .map(|w| (w[1].x_mm - w[0].x_mm).hypot(w[1].y_mm - w[0].y_mm))
                .fold(0.0, |a, b| a + b);
            StrokeSummary {
                samples: s.samples.len(),
                start_s,
                end_s,
                duration_s: end_s - start_s,
                length_mm,
                bounds_mm: BoundsMm::of(&[s]),
                pressure_range: pressure_range(&[s]).unwrap_or([0.0, 0.0]),
            }
        })
        .collect::<Vec<_>>();
    let start = stroke_list.first().map_or(0.0, |s| s.start_s);
    let end = stroke_list.iter().map(|s| s.end_s).fold(start, f64::max);
    RecordingSummary {
        format: rec.format,
        strokes: rec.strokes.len(),
        samples: rec.sample_count(),
        duration_s: end - start,
        bounds_mm: BoundsMm::of(&all),
        document_size_mm: rec.document_size_mm,
        pressure_range: pressure_range(&all),
        channels: ChannelReport::of(&rec.channels),
        found: Vec::new(),
        stroke_list,
    }
}
