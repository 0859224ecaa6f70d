//! Sweeps the contact poses of a `bristle render --poses FILE.json` on one thread, without the
//! physics: a profiling harness for the vector stage (callgrind with
//! `--toggle-collect='bristle::vector::sweep_bristle*'`) and a quick check that a change to it
//! leaves every path unchanged (the digest covers every coordinate's bits).
//!
//! `cargo run --release --example sweep_poses -- poses.json [tolerance_mm]`

use std::hash::{Hash, Hasher};

use bristle::stroke::StrokeContacts;
use bristle::vector::{segment_count, sweep_bristle, DEFAULT_TOLERANCE_MM};
use kurbo::PathEl;

#[derive(serde::Deserialize)]
struct PosesFile {
    strokes: Vec<StrokeContacts>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let file = args.next().ok_or("usage: sweep_poses POSES.json [TOLERANCE_MM]")?;
    let tol = match args.next() {
        Some(t) => t.parse::<f64>()?,
        None => DEFAULT_TOLERANCE_MM,
    };
    let poses: PosesFile = serde_json::from_slice(&std::fs::read(&file)?)?;
    let start = std::time::Instant::now();
    let mut digest = std::collections::hash_map::DefaultHasher::new();
    let (mut contacts, mut segments, mut sweeps) = (0usize, 0u64, 0usize);
    for stroke in &poses.strokes {
        for bristle in &stroke.bristles {
            contacts += bristle.runs.iter().map(Vec::len).sum::<usize>();
            let Some(sweep) = sweep_bristle(bristle, tol) else {
                continue;
            };
            sweeps += 1;
            segments += segment_count(&sweep.path);
            sweep.id.hash(&mut digest);
            for el in sweep.path.elements() {
                let z = kurbo::Point::ZERO;
                let (pts, n) = match *el {
                    PathEl::MoveTo(p) | PathEl::LineTo(p) => ([p, z, z], 1),
                    PathEl::QuadTo(a, b) => ([a, b, z], 2),
                    PathEl::CurveTo(a, b, c) => ([a, b, c], 3),
                    PathEl::ClosePath => ([z, z, z], 0),
                };
                let pts = &pts[..n];
                pts.len().hash(&mut digest);
                for p in pts {
                    p.x.to_bits().hash(&mut digest);
                    p.y.to_bits().hash(&mut digest);
                }
            }
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "contacts {contacts} sweeps {sweeps} segments {segments} digest {:016x} sweep_s {secs:.3} \
         us_per_pose {:.3}",
        digest.finish(),
        1e6 * secs / contacts.max(1) as f64
    );
    Ok(())
}
