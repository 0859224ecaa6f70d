//! Diagnostics: per-bristle tip differences between two driver settings (env TIPDIFF_A and
//! TIPDIFF_B as "step,vertices,tau,iters[,tolerance]"; tau 0 = the dynamics; CARRY=1 sets
//! `carry_contacts`, SOLVE=1 `solve_contacts`), worst bristles first, and the exact hull-union Hausdorff per stroke.
//! TIPDIFF_TRACE=stroke,bristle prints that bristle's tips; TIPDIFF_PROBE the probe spacing;
//! TIPDIFF_B_NOISE_MM=EPS moves every sample of B's recording by a fixed pseudo-random offset of
//! at most EPS mm in x and y (how much the physics amplifies a tiny change of the input);
//! TIPDIFF_BRISTLES=N uses the round-point preset with N bristles;
//! TIPDIFF_JITTER=1 ranks A's bristles by the roughness of their tip paths.

use bristle::brush::{preset, Brush};
use bristle::input::read_recording;
use bristle::physics::Relaxation;
use bristle::stats::Stats;
use bristle::stroke::DriverSettings;

fn settings(var: &str, default: &str) -> DriverSettings {
    let spec = std::env::var(var).unwrap_or_else(|_| default.to_string());
    let v: Vec<f64> = spec.split(',').filter_map(|x| x.parse().ok()).collect();
    let probe = std::env::var("TIPDIFF_PROBE").ok().and_then(|s| s.parse().ok()).unwrap_or(0.5);
    let mut d = DriverSettings { tip_probe_spacing_mm: probe, ..Default::default() };
    d.physics_step_mm = v[0];
    d.vertices_per_bristle = v[1] as usize;
    if v.len() >= 4 {
        d.relaxation = if v[2] > 0.0 {
            Some(Relaxation {
                pseudo_step_s: v[2],
                max_iterations: v[3] as u32,
                carry_contacts: std::env::var("CARRY").is_ok(),
                ..Default::default()
            })
        } else {
            None
        };
    }
    if std::env::var("SOLVE").is_ok() {
        if let Some(r) = &mut d.relaxation {
            r.solve_contacts = true;
        }
    }
    if v.len() >= 5 {
        if let Some(r) = &mut d.relaxation {
            r.tolerance_m = v[4];
        }
    }
    d
}

/// Moves every sample by a pseudo-random offset in [-eps, eps] mm in x and y (splitmix64 from a
/// fixed seed: the same offsets every run).
fn perturb(rec: &mut bristle::input::Recording, eps: f64) {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for stroke in &mut rec.strokes {
        for s in &mut stroke.samples {
            s.x_mm += eps * uniform();
            s.y_mm += eps * uniform();
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut params = preset("round-point").ok_or("preset")?;
    // TIPDIFF_BRISTLES=N: the preset with N bristles (coverage-preserving diameter).
    if let Some(n) = std::env::var("TIPDIFF_BRISTLES").ok().and_then(|s| s.parse().ok()) {
        params.bristles = n;
    }
    let brush = Brush::build(&params)?;
    let a = settings("TIPDIFF_A", "0.25,6");
    let b = settings("TIPDIFF_B", "0.0625,6");
    for input in std::env::args().skip(1) {
        let rec = read_recording(&std::fs::read(&input)?, &input, None)?;
        let mut rec_b = rec.clone();
        if let Some(noise) = std::env::var("TIPDIFF_B_NOISE_MM").ok().and_then(|s| s.parse().ok()) {
            perturb(&mut rec_b, noise);
        }
        let (mut sa, mut sb) = (Stats::default(), Stats::default());
        let ra = bristle::pipeline::simulate_recording(&rec, &brush, &a, &mut sa);
        let rb = bristle::pipeline::simulate_recording(&rec_b, &brush, &b, &mut sb);
        println!(
            "{input}: A {} bristle steps, {} iterations ({:.2}/step), {} contacts, {:.3} s; B {} steps {} it ({:.2}/step), {} contacts, {:.3} s",
            sa.bristle_steps,
            sa.relaxation_iterations,
            sa.relaxation_iterations as f64 / sa.bristle_steps.max(1) as f64,
            sa.contacts,
            sa.time_s.physics,
            sb.bristle_steps,
            sb.relaxation_iterations,
            sb.relaxation_iterations as f64 / sb.bristle_steps.max(1) as f64,
            sb.contacts,
            sb.time_s.physics
        );
        let unions = std::env::var("TIPDIFF_NO_UNION").is_err();
        for (k, (x, y)) in ra.iter().zip(&rb).enumerate().filter(|_| unions) {
            let union = |sim: &bristle::stroke::StrokeSimulation| {
                let mut p = kurbo::BezPath::new();
                for b in sim.contacts.bristles.iter().filter(|b| !b.runs.is_empty()) {
                    p.extend(bristle::vector::hull_union_path(b).iter());
                }
                p
            };
            let (pa, pb) = (union(x), union(y));
            if pa.elements().is_empty() && pb.elements().is_empty() {
                continue;
            }
            let res = bristle::vector::check::Resolution { flatten_mm: 0.001, row_mm: 0.01 };
            let c = bristle::vector::check::compare(&pa, &pb, res);
            // The poses nearest a worst point, in A and B.
            let nearest = |sim: &bristle::stroke::StrokeSimulation, w: kurbo::Point| {
                let mut best = (f64::INFINITY, 0, 0);
                for b in &sim.contacts.bristles {
                    for run in &b.runs {
                        for p in run {
                            let d =
                                (p.center_mm[0] - w.x).hypot(p.center_mm[1] - w.y) - p.radii_mm[0];
                            if d < best.0 {
                                best = (d, b.id, p.stamp);
                            }
                        }
                    }
                }
                best
            };
            let (w, r) = (c.worst_at, c.region_worst_at);
            println!(
                "  stroke {k}: exact-union hausdorff {:.4} mm area {:.5} at ({:.2}, {:.2}); nearest A {:?} B {:?}",
                c.hausdorff_mm,
                c.area_error_mm(),
                w.x,
                w.y,
                nearest(x, w),
                nearest(y, w)
            );
            println!(
                "  stroke {k}: region hausdorff {:.4} mm at ({:.2}, {:.2}); nearest A {:?} B {:?}",
                c.region_hausdorff_mm,
                r.x,
                r.y,
                nearest(x, r),
                nearest(y, r)
            );
        }
        let mut worst: Vec<(f64, usize, usize, f64)> = Vec::new();
        let (mut sum, mut n) = (0.0, 0);
        for (k, (x, y)) in ra.iter().zip(&rb).enumerate() {
            let nb = x.tip_probes.first().map_or(0, |p| p.tips_mm.len());
            for bi in 0..nb {
                let mut m = (0.0, 0.0);
                for (pa, pb) in x.tip_probes.iter().zip(&y.tip_probes) {
                    let (ta, tb) = (pa.tips_mm[bi], pb.tips_mm[bi]);
                    let d = (0..3).map(|i| (ta[i] - tb[i]).powi(2)).sum::<f64>();
                    sum += d;
                    n += 1;
                    if d.sqrt() > m.0 {
                        m = (d.sqrt(), pa.s_mm);
                    }
                }
                worst.push((m.0, k, bi, m.1));
            }
        }
        if std::env::var("TIPDIFF_JITTER").is_ok() {
            // Roughness of A's tip paths: second differences of the probed tips (with the
            // probe spacing equal to the physics step, a smooth slide gives ~0 and a
            // stick-slip sawtooth gives a jump every few probes).
            let mut rough: Vec<(f64, f64, usize, usize, f64)> = Vec::new();
            for (k, x) in ra.iter().enumerate() {
                let nb = x.tip_probes.first().map_or(0, |p| p.tips_mm.len());
                for bi in 0..nb {
                    let (mut total, mut max, mut at) = (0.0, 0.0, 0.0);
                    for w in x.tip_probes.windows(3) {
                        let t = |j: usize| w[j].tips_mm[bi];
                        let d2 = (0..3)
                            .map(|i| (t(2)[i] - 2.0 * t(1)[i] + t(0)[i]).powi(2))
                            .sum::<f64>()
                            .sqrt();
                        total += d2;
                        if d2 > max {
                            (max, at) = (d2, w[1].s_mm);
                        }
                    }
                    rough.push((total, max, k, bi, at));
                }
            }
            let sum: f64 = rough.iter().map(|r| r.0).sum();
            println!("  A tip roughness: sum |second difference| {sum:.3} mm");
            rough.sort_by(|p, q| q.0.total_cmp(&p.0));
            for r in rough.iter().take(8) {
                println!(
                    "    stroke {} bristle {}: sum {:.3} mm, max {:.4} mm at s = {:.2} mm",
                    r.2, r.3, r.0, r.1, r.4
                );
            }
        }
        worst.sort_by(|p, q| q.0.total_cmp(&p.0));
        println!("  tip rms {:.4} mm", (sum / n.max(1) as f64).sqrt());
        if let Ok(spec) = std::env::var("TIPDIFF_TRACE") {
            let v: Vec<usize> = spec.split(',').filter_map(|x| x.parse().ok()).collect();
            for (pa, pb) in ra[v[0]].tip_probes.iter().zip(&rb[v[0]].tip_probes) {
                let (ta, tb) = (pa.tips_mm[v[1]], pb.tips_mm[v[1]]);
                println!(
                    "  s {:6.1}  A {:8.3} {:8.3} {:7.3}  B {:8.3} {:8.3} {:7.3}",
                    pa.s_mm, ta[0], ta[1], ta[2], tb[0], tb[1], tb[2]
                );
            }
        }
        for w in worst.iter().take(6) {
            println!(
                "  stroke {} bristle {}: max tip diff {:.4} mm at s = {} mm",
                w.1, w.2, w.0, w.3
            );
        }
    }
    Ok(())
}
