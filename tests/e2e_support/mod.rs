//! Helpers shared by the end-to-end tests (tests/e2e_*.rs): renders through the real binary
//! with their `--stats` counters, and resvg renders of the SVGs they write.
#![allow(dead_code)]

use std::path::Path;

use resvg::{tiny_skia, usvg};
use serde_json::Value;

use super::common::bristle;

/// Runs `bristle render` with `args` plus `--stats DIR/stats.json`; panics with its stderr on
/// failure; returns the counters.
pub fn render_stats(args: &[&str], dir: &Path) -> Value {
    let stats = dir.join("stats.json");
    let mut all: Vec<&str> = vec!["render"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--stats", stats.to_str().unwrap()]);
    let out = bristle(&all);
    assert!(out.status.success(), "bristle {all:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap()
}

/// A counter of a `--stats` object.
pub fn count(stats: &Value, name: &str) -> u64 {
    stats[name].as_u64().unwrap_or_else(|| panic!("no counter {name} in {stats}"))
}

/// Renders SVG bytes at `dpi` with resvg (usvg sizes mm at 96 px per inch): premultiplied RGBA.
pub fn resvg_render(svg: &[u8], dpi: f64) -> tiny_skia::Pixmap {
    let tree = usvg::Tree::from_data(svg, &usvg::Options::default()).expect("usvg parses");
    let scale = (dpi / 96.0) as f32;
    let size = tree.size();
    let w = (size.width() * scale).ceil() as u32;
    let h = (size.height() * scale).ceil() as u32;
    let mut pixmap = tiny_skia::Pixmap::new(w.max(1), h.max(1)).expect("pixmap");
    resvg::render(&tree, tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap
}
