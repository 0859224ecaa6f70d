//! Diagnostics: where a fixture's curve segments go, by cause (issue 5's size bound), with the
//! 16-bristle brush of the e2e size test. `cargo run --release --example segcause FILE...`
//! prints per file: hull pieces, segments fitted at the tolerance, fitted finely (head-on),
//! written exactly near cusps, exact fallbacks (no cubic found), chains written as they are
//! (hull fallbacks of containment and 4-tangent steps, small chains), and the runs fitted
//! separately. SEGCAUSE_BRISTLES sets the bristle count (default 16), SEGCAUSE_TOL the
//! tolerance in mm (default 0.01).

use bristle::brush::{preset, Brush};
use bristle::input::read_recording;
use bristle::stats::Stats;
use bristle::stroke::DriverSettings;
use bristle::vector::envelope::run_chains;
use bristle::vector::fit::{clean_chain, fit_clean_chain, head_on_marks, FitReport};
use bristle::vector::hull::run_ellipses;

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut params = preset("round-point").ok_or("preset")?;
    params.bristles = env_or("SEGCAUSE_BRISTLES", 16);
    let brush = Brush::build(&params)?;
    let tol: f64 = env_or("SEGCAUSE_TOL", bristle::vector::DEFAULT_TOLERANCE_MM);
    for input in std::env::args().skip(1) {
        let rec = read_recording(&std::fs::read(&input)?, &input, None)?;
        let sims = bristle::pipeline::simulate_recording(
            &rec,
            &brush,
            &DriverSettings::default(),
            &mut Stats::default(),
        );
        let (mut hulls, mut total, mut hull_chains, mut hull_chain_segs) = (0u64, 0u64, 0u64, 0);
        let mut sum = FitReport::default();
        let mut by_id: std::collections::BTreeMap<u32, (u64, u64, u64)> = Default::default();
        for (sim_index, sim) in sims.iter().enumerate() {
            for b in &sim.contacts.bristles {
                if let Ok(spec) = std::env::var("SEGCAUSE_DUMP") {
                    if spec == format!("{sim_index},{}", b.id) {
                        std::fs::write("/tmp/segcause_dump.json", serde_json::to_string(b)?)?;
                    }
                }
                if let Ok(spec) = std::env::var("SEGCAUSE_ONLY") {
                    if spec != format!("{sim_index},{}", b.id) {
                        continue;
                    }
                }
                let hulls_before = hulls;
                let mut chains = Vec::new();
                let mut fallback = Vec::new();
                for run in &b.runs {
                    let e = run_ellipses(run);
                    hulls += match e.len() {
                        0 => 0,
                        1 => 1,
                        n => n as u64 - 1,
                    };
                    for c in run_chains(&e, tol) {
                        fallback.push(c.hull_fallback);
                        chains.push(clean_chain(&c.segs));
                    }
                }
                let total_before = total;
                let cusp_before = sum.cusp_segments;
                let marks = head_on_marks(&chains, tol);
                if let Ok(view) = std::env::var("SEGCAUSE_VIEW") {
                    draw_chains(&chains, b, &view)?;
                }
                for ((c, m), fb) in chains.iter().zip(&marks).zip(&fallback) {
                    let mut path = kurbo::BezPath::new();
                    let r = fit_clean_chain(c, m, tol, &mut path);
                    let n = bristle::vector::segment_count(&path);
                    total += n;
                    if std::env::var("SEGCAUSE_VERBOSE").is_ok() {
                        let len: f64 = c.iter().map(|s| s.length()).sum();
                        let turn: f64 = c.iter().map(|s| s.turning()).sum();
                        println!(
                            "  s{} b{} chain: pieces {} length {len:.2} mm turning {turn:.2} | \
                             segments {n}: plain {} ({} runs) head-on {} ({} runs) cusp {} \
                             raw {} | starts at {:?}",
                            sim_index,
                            b.id,
                            c.len(),
                            r.plain_segments,
                            r.plain_runs,
                            r.head_on_segments,
                            r.head_on_runs,
                            r.cusp_segments,
                            r.raw_segments,
                            c.first().map(|s| s.start())
                        );
                    }
                    if *fb {
                        hull_chains += 1;
                        hull_chain_segs += n;
                    }
                    sum.plain_segments += r.plain_segments;
                    sum.head_on_segments += r.head_on_segments;
                    sum.cusp_segments += r.cusp_segments;
                    sum.fallback_segments += r.fallback_segments;
                    sum.raw_segments += r.raw_segments;
                    sum.plain_runs += r.plain_runs;
                    sum.head_on_runs += r.head_on_runs;
                    sum.exact_ranges += r.exact_ranges;
                }
                let entry = by_id.entry(b.id).or_default();
                entry.0 += hulls - hulls_before;
                entry.1 += total - total_before;
                entry.2 += sum.cusp_segments - cusp_before;
            }
        }
        for (id, (h, n, c)) in by_id.iter().filter(|b| b.1 .0 > 0) {
            println!(
                "  bristle {id}: hulls {h} segments {n} ({:.3}), cusp {c}",
                *n as f64 / *h as f64
            );
        }
        let h = hulls as f64;
        let share = |x: u64| x as f64 / h;
        println!(
            "{input}: hulls {hulls} segments {total} ({:.3}) | plain {} ({:.3}, {} runs) head-on \
             {} ({:.3}, {} runs) cusp {} ({:.3}) fallback {} ({:.3}, {} ranges) raw {} ({:.3}; \
             hull chains {hull_chains}: {hull_chain_segs})",
            share(total),
            sum.plain_segments,
            share(sum.plain_segments),
            sum.plain_runs,
            sum.head_on_segments,
            share(sum.head_on_segments),
            sum.head_on_runs,
            sum.cusp_segments,
            share(sum.cusp_segments),
            sum.fallback_segments,
            share(sum.fallback_segments),
            sum.exact_ranges,
            sum.raw_segments,
            share(sum.raw_segments),
        );
    }
    Ok(())
}

/// Writes /tmp/segcause_chain.svg: the chains (lines blue, forward arcs green, backward arcs
/// red, joints as dots) and the contact ellipses (grey) in the box "x,y,w" (mm).
fn draw_chains(
    chains: &[Vec<bristle::vector::ellipse::Seg>],
    b: &bristle::stroke::BristleContacts,
    view: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    use bristle::vector::ellipse::Seg;
    use std::fmt::Write;
    let v: Vec<f64> = view.split(',').filter_map(|x| x.parse().ok()).collect();
    let (x, y, w) = (v[0], v[1], v[2]);
    let sw = w / 800.0;
    let mut out = String::new();
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="1000" height="1000" viewBox="{x} {y} {w} {w}"><rect x="{x}" y="{y}" width="{w}" height="{w}" fill="white"/>"#
    )?;
    for run in &b.runs {
        for e in run_ellipses(run) {
            if (e.center.x - x - w / 2.0).abs() > w || (e.center.y - y - w / 2.0).abs() > w {
                continue;
            }
            let mut q = kurbo::BezPath::new();
            let arc = Seg::arc_by_normals(e, 0.0, std::f64::consts::TAU);
            q.move_to(arc.start());
            arc.append_to(&mut q, 1e-4);
            writeln!(
                out,
                r##"<path d="{}" fill="none" stroke="#bbb" stroke-width="{}"/>"##,
                q.to_svg(),
                sw * 0.5
            )?;
        }
    }
    for chain in chains {
        for seg in chain {
            let (s0, s1) = (seg.start(), seg.end());
            let inside = |p: kurbo::Point| {
                p.x > x - w * 0.2 && p.x < x + w * 1.2 && p.y > y - w * 0.2 && p.y < y + w * 1.2
            };
            if !inside(s0) && !inside(s1) {
                continue;
            }
            let mut q = kurbo::BezPath::new();
            q.move_to(s0);
            seg.append_to(&mut q, 1e-5);
            let color = match seg {
                Seg::Line(..) => "blue",
                _ if seg.is_reversed_arc() => "red",
                _ => "green",
            };
            writeln!(
                out,
                r#"<path d="{}" fill="none" stroke="{color}" stroke-width="{sw}"/><circle cx="{}" cy="{}" r="{}" fill="black"/>"#,
                q.to_svg(),
                s0.x,
                s0.y,
                sw * 1.5
            )?;
        }
    }
    out.push_str("</svg>\n");
    std::fs::write("/tmp/segcause_chain.svg", out)?;
    Ok(())
}
