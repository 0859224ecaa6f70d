//! The stroke driver's "must hold" behaviours (issue 4) on synthetic strokes: footprint
//! against pressure and stiffness, trailing, tilt, twist, hover skips, determinism on any
//! thread count, seeds, pose continuity.

use bristle::brush::{preset, Brush, BrushParams};
use bristle::input::{Sample, Stroke, Tilt};
use bristle::path::BrushPath;
use bristle::stats::Stats;
use bristle::stroke::{simulate_stroke, ContactPose, DriverSettings, StrokeSimulation};

fn brush(name: &str, edit: impl FnOnce(&mut BrushParams)) -> Brush {
    let mut p = preset(name).unwrap();
    p.bristles = 48;
    edit(&mut p);
    Brush::build(&p).unwrap()
}

fn sample(t: f64, x: f64, y: f64, pressure: f64) -> Sample {
    Sample { t_s: t, x_mm: x, y_mm: y, pressure, tilt: Tilt::VERTICAL, twist_rad: 0.0 }
}

/// The pen held still at (50, 50) for `duration_s` with constant pressure.
fn press(pressure: f64, tilt: Tilt, twist: f64, duration_s: f64) -> Stroke {
    let samples = (0..=10)
        .map(|i| Sample {
            tilt,
            twist_rad: twist,
            ..sample(duration_s * i as f64 / 10.0, 50.0, 50.0, pressure)
        })
        .collect();
    Stroke { samples }
}

/// A straight drag along +x from (10, 50) at `speed` mm/s.
fn drag(pressure: f64, length_mm: f64, speed: f64) -> Stroke {
    let n = (length_mm / 1.0).ceil() as usize;
    let samples = (0..=n)
        .map(|i| {
            let x = length_mm * i as f64 / n as f64;
            sample(x / speed, 10.0 + x, 50.0, pressure)
        })
        .collect();
    Stroke { samples }
}

fn run(brush: &Brush, stroke: &Stroke) -> (StrokeSimulation, Stats) {
    let mut stats = Stats::default();
    let sim =
        simulate_stroke(brush, &BrushPath::new(stroke), &DriverSettings::default(), &mut stats);
    (sim, stats)
}

/// Contacts of every bristle at one stamp.
fn at_stamp(sim: &StrokeSimulation, stamp: u32) -> Vec<ContactPose> {
    sim.contacts
        .bristles
        .iter()
        .flat_map(|b| b.runs.iter().flatten())
        .filter(|p| p.stamp == stamp)
        .copied()
        .collect()
}

fn last_stamp(sim: &StrokeSimulation) -> u32 {
    sim.contacts.stamp_count - 1
}

fn inside(p: &ContactPose, x: f64, y: f64) -> bool {
    let (s, c) = p.angle_rad.sin_cos();
    let (dx, dy) = (x - p.center_mm[0], y - p.center_mm[1]);
    let u = (dx * c + dy * s) / p.radii_mm[0];
    let v = (-dx * s + dy * c) / p.radii_mm[1];
    u * u + v * v <= 1.0
}

/// Grid cells (0.05 mm) covered by the union of the ellipses: area (mm^2), centroid and the
/// principal axis angle (rad, mod pi) of the covered region, and its extent along x and y.
struct Footprint {
    area: f64,
    /// Area of the convex hull of the ellipses: the region the marks span, mm^2.
    outline: f64,
    centroid: [f64; 2],
    axis_angle: f64,
    extent: [f64; 2],
}

fn footprint(poses: &[ContactPose]) -> Footprint {
    let cell = 0.05;
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in poses {
        for k in 0..2 {
            lo[k] = lo[k].min(p.center_mm[k] - p.radii_mm[0]);
            hi[k] = hi[k].max(p.center_mm[k] + p.radii_mm[0]);
        }
    }
    let (mut n, mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut ex_lo, mut ex_hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut y = lo[1];
    while y <= hi[1] {
        let mut x = lo[0];
        while x <= hi[0] {
            if poses.iter().any(|p| inside(p, x, y)) {
                n += 1.0;
                sx += x;
                sy += y;
                sxx += x * x;
                syy += y * y;
                sxy += x * y;
                ex_lo = [ex_lo[0].min(x), ex_lo[1].min(y)];
                ex_hi = [ex_hi[0].max(x), ex_hi[1].max(y)];
            }
            x += cell;
        }
        y += cell;
    }
    assert!(n > 0.0, "no footprint");
    let (mx, my) = (sx / n, sy / n);
    let (cxx, cyy, cxy) = (sxx / n - mx * mx, syy / n - my * my, sxy / n - mx * my);
    Footprint {
        area: n * cell * cell,
        outline: hull_area(poses),
        centroid: [mx, my],
        axis_angle: 0.5 * (2.0 * cxy).atan2(cxx - cyy),
        extent: [ex_hi[0] - ex_lo[0], ex_hi[1] - ex_lo[1]],
    }
}

/// Area of the convex hull of the ellipses (32 boundary points each), mm^2.
fn hull_area(poses: &[ContactPose]) -> f64 {
    let mut pts: Vec<[f64; 2]> = Vec::new();
    for p in poses {
        let (s, c) = p.angle_rad.sin_cos();
        for k in 0..32 {
            let t = k as f64 / 32.0 * std::f64::consts::TAU;
            let (u, v) = (p.radii_mm[0] * t.cos(), p.radii_mm[1] * t.sin());
            pts.push([p.center_mm[0] + u * c - v * s, p.center_mm[1] + u * s + v * c]);
        }
    }
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let order: Vec<[f64; 2]> =
            if pass == 0 { pts.clone() } else { pts.iter().rev().copied().collect() };
        for p in order {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    let twice: f64 = (0..hull.len())
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum();
    twice.abs() / 2.0
}

#[test]
fn footprint_grows_with_pressure_and_shrinks_with_stiffness() {
    // A soft brush pressed straight down: its bristles buckle outward and their tips slide
    // out over the canvas, so the region the marks span (their convex hull) grows with the
    // pressure. The area they cover saturates in between: from pressure 0.3 the splayed tips
    // are separate dots, each touching at an angle, until the bristles lie down flat (full
    // pressure). Measured (48 bristles): outlines 31, 203, 310, 414, 490 mm^2, covered areas
    // 12.2, 18.2, 17.7, 29.9, 103.5 mm^2.
    let soft = brush("round-blunt", |p| p.stiffness = 0.0);
    let (mut last, mut first_area, mut last_area) = (0.0, 0.0, 0.0);
    for pressure in [0.15, 0.3, 0.5, 0.75, 1.0] {
        let (sim, _) = run(&soft, &press(pressure, Tilt::VERTICAL, 0.0, 0.15));
        let f = footprint(&at_stamp(&sim, last_stamp(&sim)));
        println!(
            "soft, pressure {pressure}: outline {:.2} mm^2, covered {:.2} mm^2",
            f.outline, f.area
        );
        assert!(f.outline > last * 1.05, "pressure {pressure}: {} after {last}", f.outline);
        last = f.outline;
        if pressure == 0.15 {
            first_area = f.area;
        }
        last_area = f.area;
    }
    assert!(last_area > 3.0 * first_area, "{first_area} {last_area}");
    let stiff = brush("round-blunt", |p| p.stiffness = 1.0);
    let (soft_sim, _) = run(&soft, &press(0.7, Tilt::VERTICAL, 0.0, 0.15));
    let (stiff_sim, _) = run(&stiff, &press(0.7, Tilt::VERTICAL, 0.0, 0.15));
    let soft_f = footprint(&at_stamp(&soft_sim, last_stamp(&soft_sim)));
    let stiff_f = footprint(&at_stamp(&stiff_sim, last_stamp(&stiff_sim)));
    println!(
        "pressure 0.7: soft outline {:.2} mm^2 (covered {:.2}), stiff {:.2} ({:.2})",
        soft_f.outline, soft_f.area, stiff_f.outline, stiff_f.area
    );
    assert!(stiff_f.outline < 0.8 * soft_f.outline);
    assert!(stiff_f.area < soft_f.area);
}

/// Over the given stamps of a vertical-pen stroke: the fraction of contacts lying behind
/// (-x) their own root's projection, the medians of the footprint's lag behind the
/// ferrule (mm) and of its length (x) over width (y), and how much the contacts' long axes
/// line up with the motion (x): the mean of cos^2 of their angle, weighted by how much
/// longer than wide they are (0.5 for no preferred direction, 1 all along x).
fn trailing(b: &Brush, path: &BrushPath, sim: &StrokeSimulation, stamps: &[u32]) -> [f64; 4] {
    let (mut behind, mut count) = (0, 0);
    let (mut aligned, mut elongation) = (0.0, 0.0);
    let (mut ratios, mut lags) = (Vec::new(), Vec::new());
    for &stamp in stamps {
        let mut poses = Vec::new();
        for bristle in &sim.contacts.bristles {
            for p in bristle.runs.iter().flatten().filter(|p| p.stamp == stamp) {
                let stylus_x = path.pose_at_time(p.t_s).position_mm[0];
                let root_x = stylus_x + b.bristles[bristle.id as usize].root_mm[0];
                behind += usize::from(p.center_mm[0] < root_x);
                count += 1;
                let w = p.radii_mm[0] - p.radii_mm[1];
                aligned += w * p.angle_rad.cos().powi(2);
                elongation += w;
                poses.push(*p);
            }
        }
        let f = footprint(&poses);
        ratios.push(f.extent[0] / f.extent[1]);
        lags.push(path.pose_at_time(poses[0].t_s).position_mm[0] - f.centroid[0]);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    [
        behind as f64 / count as f64,
        median(&mut lags),
        median(&mut ratios),
        aligned / elongation.max(1e-300),
    ]
}

#[test]
fn dragged_bristles_trail_and_line_up_with_the_motion() {
    let soft = brush("round-point", |p| p.stiffness = 0.0);
    let still = press(0.9, Tilt::VERTICAL, 0.0, 0.3);
    let still_path = BrushPath::new(&still);
    let (still_sim, _) = run(&soft, &still);
    let [still_behind, still_lag, still_ratio, still_aligned] =
        trailing(&soft, &still_path, &still_sim, &[last_stamp(&still_sim)]);

    let stroke = drag(0.9, 40.0, 100.0);
    let path = BrushPath::new(&stroke);
    let (sim, _) = run(&soft, &stroke);
    // Every fourth stamp from 20 to 38 mm into the stroke (steady motion).
    let mut stamps: Vec<u32> = sim
        .contacts
        .bristles
        .iter()
        .flat_map(|b| b.runs.iter().flatten())
        .filter(|p| (20.0..=38.0).contains(&path.pose_at_time(p.t_s).s_mm) && p.stamp % 4 == 0)
        .map(|p| p.stamp)
        .collect();
    stamps.sort_unstable();
    stamps.dedup();
    let [behind, lag, ratio, aligned] = trailing(&soft, &path, &sim, &stamps);
    println!(
        "pressed still: {:.0}% of contacts behind their root, lag {still_lag:.2} mm, \
         length/width {still_ratio:.2}, aligned {still_aligned:.2}; dragged ({} stamps): \
         {:.0}% behind, lag {lag:.2} mm, length/width {ratio:.2}, aligned {aligned:.2}",
        100.0 * still_behind,
        stamps.len(),
        100.0 * behind
    );
    assert!(stamps.len() > 15);
    assert!(behind > 0.75 && behind > still_behind + 0.15);
    // Pressed 80 % of its length a soft brush splays a little unevenly at rest (~0.6 mm);
    // dragged, the footprint trails by several times that.
    assert!(lag > 1.5 && still_lag.abs() < 1.0 && lag > 3.0 * still_lag.abs());
    // Quasi-static bristles (no inertia flinging them back) do not stretch the footprint as a
    // whole (length/width 0.88 dragged, 1.18 pressed still: a soft brush pressed 80 % splays
    // unevenly); what a drag changes is each bristle's own contact: bent back, it lies along
    // the motion (alignment 0.83 against 0.55 at rest), the streaks of a brush.
    assert!(ratio > 0.7 && ratio < 1.5, "{ratio}");
    assert!(aligned > 0.75 && aligned > still_aligned + 0.2);
}

/// Where the footprint's centroid lies relative to the ferrule's projection on the canvas.
fn offset_from_ferrule(b: &Brush, tilt: Tilt) -> [f64; 2] {
    let stroke = press(0.6, tilt, 0.0, 0.15);
    let (sim, _) = run(b, &stroke);
    let f = footprint(&at_stamp(&sim, last_stamp(&sim)));
    let ferrule = b.ferrule_pose(&BrushPath::new(&stroke).pose_at_time(0.15)).position_mm;
    [f.centroid[0] - ferrule.x, f.centroid[1] - ferrule.y]
}

#[test]
fn tilt_moves_the_footprint_toward_the_tilt_direction() {
    // Tilt direction: where the tilted brush's bristles point, away from the pen's azimuth
    // (the handle leans toward the azimuth, so the ferrule is up there and the tip below).
    let b = brush("round-blunt", |_| {});
    let upright = offset_from_ferrule(&b, Tilt::VERTICAL);
    assert!(upright[0].hypot(upright[1]) < 0.3, "{upright:?}");
    for azimuth in [0.0, 2.0] {
        let altitude = 55f64.to_radians();
        let o = offset_from_ferrule(&b, Tilt { altitude_rad: altitude, azimuth_rad: azimuth });
        let bristle_direction = [-azimuth.cos(), -azimuth.sin()];
        let along = o[0] * bristle_direction[0] + o[1] * bristle_direction[1];
        let across = -o[0] * bristle_direction[1] + o[1] * bristle_direction[0];
        // The ferrule sits (reach - depth) up the pen axis.
        let lever = (b.reach_along_axis_mm() - b.press_depth_mm(0.6)) * altitude.cos();
        println!(
            "tilt, azimuth {azimuth}: footprint {along:.2} mm along the bristles ({lever:.2} \
                  expected from the pose), {across:.2} across"
        );
        // Pressed, the bristles bend and their tips slide out beyond where rigid ones would
        // reach: measured 8.9 mm along against the 6.4 mm lever.
        assert!(along > 0.8 * lever && along < 1.6 * lever && across.abs() < 0.1 * along);
    }
}

#[test]
fn twist_rotates_a_flat_footprint() {
    let flat = brush("flat-blunt", |_| {});
    let mut angles = Vec::new();
    for twist in [0.0, std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_4] {
        let (sim, _) = run(&flat, &press(0.5, Tilt::VERTICAL, twist, 0.15));
        let f = footprint(&at_stamp(&sim, last_stamp(&sim)));
        println!("twist {twist:.3}: footprint axis {:.3} rad, {:.2} mm^2", f.axis_angle, f.area);
        let diff = (f.axis_angle - twist + std::f64::consts::FRAC_PI_2)
            .rem_euclid(std::f64::consts::PI)
            - std::f64::consts::FRAC_PI_2;
        assert!(diff.abs() < 0.1, "twist {twist}: axis {}", f.axis_angle);
        angles.push(f.axis_angle);
    }
}

/// Moves for 0.2 s on the canvas, then hovers (pressure 0) for `hover_s` while still moving.
fn touch_then_hover(hover_s: f64) -> Stroke {
    let mut samples: Vec<Sample> =
        (0..=20).map(|i| sample(i as f64 * 0.01, 10.0 + i as f64, 50.0, 0.5)).collect();
    let n = (hover_s / 0.01).round() as usize;
    samples
        .extend((1..=n).map(|i| sample(0.2 + i as f64 * 0.01, 30.0 + 0.5 * i as f64, 50.0, 0.0)));
    Stroke { samples }
}

#[test]
fn hover_makes_no_contacts_and_no_bristle_steps_once_the_brush_rests() {
    let b = brush("round-point", |_| {});
    let (short_sim, short) = run(&b, &touch_then_hover(1.0));
    let (long_sim, long) = run(&b, &touch_then_hover(3.0));
    println!("hover 1 s: {short:?}\nhover 3 s: {long:?}");
    assert!(short.contacts > 0);
    assert_eq!(short.bristle_steps, long.bristle_steps);
    assert_eq!(short.physics_steps, long.physics_steps);
    assert_eq!(short.contacts, long.contacts);
    assert!(long.resting_brush_steps_skipped > short.resting_brush_steps_skipped);
    assert!(long.stamps > short.stamps);
    let last_contact = long_sim
        .contacts
        .bristles
        .iter()
        .flat_map(|b| b.runs.iter().flatten())
        .map(|p| p.t_s)
        .fold(0.0, f64::max);
    assert!(last_contact <= 0.21, "contact at {last_contact} s while hovering");
    assert_eq!(short_sim.contacts.bristles.len(), 48);

    // Zero pressure throughout: nothing touches, and the brush in the air is not simulated
    // at all once asleep.
    let air = |secs: f64| {
        let n = (secs / 0.01) as usize;
        Stroke { samples: (0..=n).map(|i| sample(i as f64 * 0.01, i as f64, 5.0, 0.0)).collect() }
    };
    let (sim, one) = run(&b, &air(1.0));
    let (_, three) = run(&b, &air(3.0));
    assert_eq!(one.contacts, 0);
    assert!(sim.contacts.bristles.iter().all(|b| b.runs.is_empty()));
    assert_eq!(one.bristle_steps, three.bristle_steps);
    assert_eq!(one.contact_tests_skipped, one.stamps * 48);
}

#[test]
fn identical_on_one_and_many_threads_and_seeds_matter() {
    let b = brush("flat-angle", |p| p.bristles = 80);
    let stroke = drag(0.7, 15.0, 80.0);
    let pool = |n| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let (one, s1) = pool(1).install(|| run(&b, &stroke));
    let (many, s4) = pool(4).install(|| run(&b, &stroke));
    assert_eq!(one, many);
    assert_eq!(s1.bristle_steps, s4.bristle_steps);
    assert!(s1.contacts > 1000, "{}", s1.contacts);
    let again = run(&b, &stroke).0;
    assert_eq!(one, again);

    let other = brush("flat-angle", |p| {
        p.bristles = 80;
        p.seed = 2;
    });
    assert_ne!(b.bristles[5].root_mm, other.bristles[5].root_mm);
    assert_ne!(run(&other, &stroke).0, one);
}

#[test]
fn poses_are_continuous_within_runs() {
    let b = brush("round-curve", |p| p.stiffness = 0.3);
    let settings = DriverSettings { record_motion: true, ..Default::default() };
    let stroke = Stroke {
        samples: (0..=60)
            .map(|i| {
                let a = i as f64 / 60.0 * 3.0;
                let pressure = 0.3 + 0.4 * (a * 2.0).sin().abs();
                sample(i as f64 * 0.008, 20.0 + 12.0 * a.cos(), 40.0 + 12.0 * a.sin(), pressure)
            })
            .collect(),
    };
    let path = BrushPath::new(&stroke);
    let mut stats = Stats::default();
    let sim = simulate_stroke(&b, &path, &settings, &mut stats);
    let seg = b.params.length_mm / (settings.vertices_per_bristle - 2) as f64;
    let stamp_ds = settings.stamp_spacing;
    let (mut worst_excess, mut worst_axis, mut worst_move) = (f64::NEG_INFINITY, 0.0f64, 0.0f64);
    for bristle in &sim.contacts.bristles {
        let own = &sim.own_motion_mm[bristle.id as usize];
        for run in &bristle.runs {
            for w in run.windows(2) {
                // Consecutive stamps, with extra poses (touch-down, lift-off, refinement)
                // between them labelled with a neighbouring stamp.
                let step = w[1].stamp.checked_sub(w[0].stamp);
                assert!(matches!(step, Some(0 | 1)), "runs hold consecutive stamps");
                assert!(w[1].t_s >= w[0].t_s, "poses in time order");
                let moved = (w[1].center_mm[0] - w[0].center_mm[0])
                    .hypot(w[1].center_mm[1] - w[0].center_mm[1]);
                let (p0, p1) = (path.pose_at_time(w[0].t_s), path.pose_at_time(w[1].t_s));
                let brush_moved = (p1.position_mm[0] - p0.position_mm[0])
                    .hypot(p1.position_mm[1] - p0.position_mm[1]);
                // The centre is the mid-point of the contact's ends: they move with the brush
                // and the bristle, and an end sliding along a crossing segment (the contact
                // growing or shrinking smoothly) moves the centre by half the change of 2a.
                let growth = (w[1].radii_mm[0] - w[0].radii_mm[0]).abs();
                let excess = moved - brush_moved.max(stamp_ds) - own[w[1].stamp as usize] - growth;
                worst_excess = worst_excess.max(excess);
                worst_move = worst_move.max(moved);
                worst_axis = worst_axis.max((w[1].radii_mm[0] - w[0].radii_mm[0]).abs() * 2.0);
            }
            for p in run {
                assert!(p.radii_mm[0] >= p.radii_mm[1] && p.radii_mm[1] > 0.0);
                assert!((p.radii_mm[1] * 2.0 - bristle.diameter_mm).abs() < 1e-12);
            }
        }
    }
    println!(
        "{} contacts; worst centre step {worst_move:.3} mm, beyond stamp spacing + own motion \
         + growth {worst_excess:.4} mm; worst major-axis change {worst_axis:.3} mm (segment {seg:.2})",
        stats.contacts
    );
    assert!(stats.contacts > 1000);
    // At the 0.25 mm stamp spacing on this arc a
    // contact off the ferrule moves a few nanometres further than the bound (23 nm measured).
    assert!(worst_excess < 1e-4, "{worst_excess}");
    assert!(worst_axis < 0.5 * seg);
}

#[test]
fn stats_count_the_work() {
    let b = brush("round-blunt", |_| {});
    let (sim, stats) = run(&b, &drag(0.5, 10.0, 50.0));
    let contacts: usize = sim.contacts.bristles.iter().flat_map(|b| &b.runs).map(|r| r.len()).sum();
    assert_eq!(stats.contacts, contacts as u64);
    assert_eq!(stats.stamps, u64::from(sim.contacts.stamp_count));
    // 10 mm in 0.25 mm steps plus the pre-roll (the press depth in 0.05 mm steps: 96 in all),
    // every stamp at most the stamp spacing (0.25 mm) apart.
    assert!(stats.physics_steps >= 40 && stats.physics_steps < 120, "{}", stats.physics_steps);
    let spacing = DriverSettings::default().stamp_spacing;
    assert_eq!(spacing, 0.25);
    assert!(stats.stamps as f64 >= 10.0 / spacing);
    // Every bristle at most once per physics step, but for the steps split where their error
    // asked (each split is three settles instead of one: the step and its two halves).
    assert!(stats.bristle_steps <= stats.physics_steps * 48 + 2 * stats.refined_bristle_steps);
    assert!(stats.newton_iterations >= stats.bristle_steps);
}

#[test]
fn tip_probes_sit_at_fixed_arc_lengths() {
    let b = brush("round-point", |p| p.bristles = 10);
    let settings = DriverSettings { tip_probe_spacing_mm: 2.0, ..Default::default() };
    let mut stats = Stats::default();
    let path = BrushPath::new(&drag(0.4, 10.0, 50.0));
    let sim = simulate_stroke(&b, &path, &settings, &mut stats);
    let s: Vec<f64> = sim.tip_probes.iter().map(|p| p.s_mm).collect();
    assert_eq!(s, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
    for probe in &sim.tip_probes {
        assert_eq!(probe.tips_mm.len(), 10);
        let x = path.pose_at_length(probe.s_mm).position_mm[0];
        // Tips stay within a bristle length of the stylus and never below the canvas.
        for tip in &probe.tips_mm {
            assert!((tip[0] - x).abs() < b.params.length_mm && tip[2] > -1e-6);
        }
    }
}

/// Runs start and end at the interpolated touch-down and lift-off instants, not at the next
/// or previous stamp: the coarse default spacing and a spacing 8x finer (same physics) agree on
/// every bristle's first and last contact time to well under one default stamp interval
/// (5 ms here). Measured: 12 runs, worst 54 us apart (before: up to one stamp interval).
#[test]
fn runs_start_and_end_at_the_touch_down_and_lift_off_instants() {
    let b = brush("round-point", |p| p.bristles = 24);
    // 20 mm at 50 mm/s, pressed from nothing to 0.6 and lifted again.
    let samples = (0..=40)
        .map(|i| {
            let x = i as f64 * 0.5;
            let pressure = 0.6 * (std::f64::consts::PI * i as f64 / 40.0).sin();
            sample(x / 50.0, 10.0 + x, 50.0, pressure)
        })
        .collect();
    let path = BrushPath::new(&Stroke { samples });
    let simulate = |stamp_spacing: f64| {
        let settings = DriverSettings { stamp_spacing, ..Default::default() };
        simulate_stroke(&b, &path, &settings, &mut Stats::default())
    };
    let (coarse, fine) = (simulate(0.25), simulate(0.03125));
    let stamp_s = 0.25 / 50.0;
    let (mut worst, mut compared, mut late_starts) = (0.0f64, 0, 0);
    for (c, f) in coarse.contacts.bristles.iter().zip(&fine.contacts.bristles) {
        if c.runs.len() != f.runs.len() || c.runs.is_empty() {
            continue;
        }
        for (rc, rf) in c.runs.iter().zip(&f.runs) {
            let (c0, f0) = (rc[0].t_s, rf[0].t_s);
            let (c1, f1) = (rc[rc.len() - 1].t_s, rf[rf.len() - 1].t_s);
            worst = worst.max((c0 - f0).abs()).max((c1 - f1).abs());
            late_starts += usize::from(c0 > 0.0);
            compared += 1;
        }
    }
    println!("{compared} runs; first/last contact times agree within {worst:.6} s (stamp {stamp_s:.4} s)");
    assert!(compared >= 10 && late_starts >= 10, "{compared} runs, {late_starts} start mid-stroke");
    assert!(worst < 0.05 * stamp_s, "{worst} s apart, stamp interval {stamp_s} s");
}

#[test]
fn a_touch_between_two_stamps_that_touch_nowhere_gets_a_run() {
    let b = brush("round-point", |_| {});
    // A drag at 50 mm/s with the brush just off the canvas (pressure 0: tips 1.05 radii
    // up), and one sample pressed down half way between two stamps. Physics instants are
    // 0.25 mm apart with n stamps each; samples every half stamp (h), so the press sits
    // exactly at the half-way sample of the stamp interval from 5 mm to 5 mm + 2h, and the
    // pressure is 0 at every stamp.
    let n = (0.25 / DriverSettings::default().stamp_spacing).ceil() as usize;
    let h = 0.25 / (2 * n) as f64;
    let pressed = (5.0 / h).round() as usize + 1;
    let samples = (0..=(10.0 / h).round() as usize)
        .map(|i| {
            let x = i as f64 * h;
            sample(x / 50.0, 10.0 + x, 50.0, if i == pressed { 0.4 } else { 0.0 })
        })
        .collect();
    let (sim, stats) = run(&b, &Stroke { samples });
    let runs: Vec<&Vec<ContactPose>> = sim.contacts.bristles.iter().flat_map(|b| &b.runs).collect();
    println!("{n} stamps per step; {} runs; {stats:?}", runs.len());
    assert!(runs.len() >= 8, "{} bristles touch", runs.len());
    // Stamp k - 1 at 5 mm (20 physics steps in), stamp k at 5 mm + 2h.
    let k = 20 * n as u32 + 1;
    let (t0, t1, t_mid) = (5.0 / 50.0, (5.0 + 2.0 * h) / 50.0, (5.0 + h) / 50.0);
    for run in &runs {
        // The press lowers the brush steeply: each contact grows from nothing and back.
        assert_eq!(run.len(), 3, "{run:?}");
        assert!(run[0].t_s < t_mid && run[2].t_s > t_mid, "{run:?}");
        for pose in run.iter() {
            assert!(pose.t_s > t0 && pose.t_s < t1, "{pose:?} outside {t0}..{t1}");
        }
        // The touch-down (labelled k - 1), the half-way pose and the lift-off (k).
        assert!((run[1].t_s - t_mid).abs() < 1e-9, "{run:?}");
        let labels: Vec<u32> = run.iter().map(|p| p.stamp).collect();
        assert_eq!(labels, [k - 1, k, k]);
    }
    // No stamp touches; every bristle at every stamp after the first is tested half way
    // or skipped by its heights, and only that interval's drop can make it touch.
    assert_eq!(stats.contacts, runs.iter().map(|r| r.len() as u64).sum::<u64>());
    assert_eq!(
        stats.half_way_contact_tests + stats.half_way_contact_tests_skipped,
        (stats.stamps - 1) * 48
    );
    assert!(stats.half_way_contact_tests <= 48, "{}", stats.half_way_contact_tests);
}

/// The physics and the sweeps report progress within a stroke as its bristles finish it, in
/// increasing order, ending at the stroke's length; the results are those of the unobserved
/// runs.
#[test]
fn physics_and_sweep_progress_move_within_a_stroke() {
    use bristle::input::{InputFormat, Recording};
    use bristle::pipeline::{simulate_recording, simulate_recording_observed, Progress, Stage};
    use std::sync::Mutex;
    let b = brush("round-point", |_| {});
    let stroke = drag(0.6, 20.0, 40.0);
    let length: f64 = 20.0;
    let recording = Recording {
        format: InputFormat::Json,
        document_size_mm: None,
        strokes: vec![stroke],
        channels: Default::default(),
    };
    let seen: Mutex<Vec<Progress>> = Mutex::new(Vec::new());
    let record = |p: Progress| seen.lock().unwrap().push(p);
    let settings = DriverSettings::default();
    let observed =
        simulate_recording_observed(&recording, &b, &settings, &mut Stats::default(), &record);
    let plain = simulate_recording(&recording, &b, &settings, &mut Stats::default());
    assert_eq!(observed[0].contacts, plain[0].contacts);
    let seen = seen.into_inner().unwrap();
    assert!(seen.iter().all(|p| p.stage == Stage::Physics && (p.total_mm - length).abs() < 1e-9));
    let within = seen.iter().filter(|p| p.done_mm > 0.0 && p.done_mm < length - 1e-9).count();
    assert_eq!(within, b.bristles.len() - 1, "one report per bristle before the last");
    assert!(seen.windows(2).all(|w| w[0].done_mm <= w[1].done_mm));
    assert!((seen.last().unwrap().done_mm - length).abs() < 1e-9);
    // The sweeps likewise, with the sweeps of the unobserved call.
    use bristle::pipeline::{sweep_strokes, sweep_strokes_observed};
    use bristle::vector::Paint;
    let paint = Paint { color: [0, 0, 0], opacity: 0.5 };
    let strokes = [&observed[0].contacts];
    let swept: Mutex<Vec<Progress>> = Mutex::new(Vec::new());
    let record = |p: Progress| swept.lock().unwrap().push(p);
    let (tol, stats) = (0.01, &mut Stats::default());
    let sweeps = sweep_strokes_observed(&strokes, &[length], tol, paint, stats, &record);
    assert_eq!(sweeps, sweep_strokes(&strokes, tol, paint, &mut Stats::default()));
    let swept = swept.into_inner().unwrap();
    assert!(swept.iter().all(|p| p.stage == Stage::Sweep));
    let within = swept.iter().filter(|p| p.done_mm > 0.0 && p.done_mm < length - 1e-9).count();
    assert_eq!(within, b.bristles.len() - 1, "one report per bristle before the last");
    assert!(swept.windows(2).all(|w| w[0].done_mm <= w[1].done_mm));
}

/// A windowed simulation hands on the same poses as a whole one: each bristle's runs, over
/// the windows and what is left, joined where a window cut a run (the cut pose ends one piece
/// and starts the next), are the runs of `simulate_stroke`, pose for pose, and so are the
/// counters (40 mm of drag, 500-pose windows).
#[test]
fn windows_rejoin_into_the_whole_strokes_runs() {
    use bristle::stroke::{simulate_stroke_windowed, BristleContacts, StrokeContacts};
    let b = brush("round-point", |_| {});
    let stroke = drag(0.6, 40.0, 80.0);
    let path = BrushPath::new(&stroke);
    let settings = DriverSettings::default();
    let mut whole_stats = Stats::default();
    let whole = simulate_stroke(&b, &path, &settings, &mut whole_stats);
    let mut windows: Vec<StrokeContacts> = Vec::new();
    let mut stats = Stats::default();
    let fractions = std::sync::Mutex::new(Vec::new());
    let rest = simulate_stroke_windowed(
        &b,
        &path,
        &settings,
        &mut stats,
        500,
        &|f| fractions.lock().unwrap().push(f),
        &mut |w| windows.push(w),
    );
    let cut_runs: usize = windows
        .iter()
        .flat_map(|w| &w.bristles)
        .filter(|c| c.runs.last().is_some_and(|r| r.len() >= 2))
        .count();
    println!("{} windows, {cut_runs} runs ending at a window", windows.len());
    assert!(windows.len() >= 3, "{} windows", windows.len());
    let fractions = fractions.into_inner().unwrap();
    assert!(fractions.windows(2).all(|f| f[0] <= f[1]) && fractions.iter().all(|f| *f <= 1.0));
    // One report per chunk handed on, each short of the whole stroke.
    assert!(
        fractions.len() >= windows.len(),
        "{} reports, {} windows",
        fractions.len(),
        windows.len()
    );
    assert!(fractions.last().is_some_and(|f| *f < 1.0), "{fractions:?}");
    windows.push(rest.contacts);
    for (k, whole_bristle) in whole.contacts.bristles.iter().enumerate() {
        let mut joined: Vec<Vec<ContactPose>> = Vec::new();
        let mut open = false;
        for w in &windows {
            let part: &BristleContacts = &w.bristles[k];
            assert_eq!(part.id, whole_bristle.id);
            for run in &part.runs {
                match joined.last_mut() {
                    // A piece of a cut run begins with the pose the last piece ended on.
                    Some(last) if open && last.last() == run.first() => {
                        last.extend_from_slice(&run[1..])
                    }
                    _ => joined.push(run.clone()),
                }
            }
            open = part.runs.last().is_some_and(|r| r.len() >= 2);
        }
        assert_eq!(joined, whole_bristle.runs, "bristle {}", whole_bristle.id);
    }
    assert_eq!(stats.contacts, whole_stats.contacts);
    assert_eq!(stats.stamps, whole_stats.stamps);
    assert_eq!(stats.physics_steps, whole_stats.physics_steps);
    assert_eq!(stats.bristle_steps, whole_stats.bristle_steps);
}
