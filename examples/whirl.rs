//! Diagnostics: one pressed bristle, the canvas sliding under it, quasi-static steps; prints
//! the tip (mm) per step. Args: depth fraction, lean deg, slide per step mm, steps, tau, iters.
use bristle::physics::{CanvasPlane, Environment, Material, Relaxation, Rod};
use glam::DVec3;

fn main() {
    let a: Vec<f64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let (depth, lean_deg, slide_mm, steps, tau, iters) =
        (a[0], a[1], a[2], a[3] as usize, a[4], a[5] as u32);
    let r = 0.3e-3;
    let mat = Material { youngs_modulus_pa: 3e9, density_kg_m3: 1150.0, radius_m: r };
    let l = 0.014;
    let lean = lean_deg.to_radians();
    let dir = DVec3::new(lean.sin(), 0.0, -lean.cos());
    let mut rod = Rod::straight(DVec3::ZERO, dir, l, 4, mat).unwrap();
    let relax = Relaxation {
        pseudo_step_s: tau,
        max_iterations: iters,
        tolerance_m: 1e-7,
        carry_contacts: std::env::var("CARRY").is_ok(),
        solve_contacts: std::env::var("SOLVE").is_ok(),
    };
    let canvas = |z: f64| CanvasPlane {
        point_m: DVec3::new(0.0, 0.0, z),
        normal: DVec3::Z,
        friction: 0.4,
        velocity_m_s: DVec3::ZERO,
    };
    let env = |z: f64| Environment {
        gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
        canvas: Some(canvas(z)),
        ..Default::default()
    };
    // Lower in 0.05 mm steps.
    let target = -(1.0 - depth) * l + r;
    let mut z = -l - 1e-3;
    while z < target {
        z = (z + 5e-5).min(target);
        rod.settle(&env(z), DVec3::ZERO, &relax);
    }
    if std::env::var("WHIRL_DEBUG").is_ok() {
        for _ in 0..150 {
            rod.settle(&env(z), DVec3::new(0.0, slide_mm * 1e-3, 0.0), &relax);
        }
        let p0 = rod.positions().to_vec();
        let mut moving = env(z);
        moving.canvas.as_mut().unwrap().velocity_m_s = DVec3::new(0.0, slide_mm * 1e-3 / tau, 0.0);
        for i in 2..p0.len() {
            rod.set_velocity(i, DVec3::ZERO);
        }
        let rep = rod.step(&moving, tau);
        let p1 = rod.positions().to_vec();
        for i in 2..p0.len() {
            println!(
                "vertex {i}: {:?} -> moved {:?} mm, v {:?}",
                p0[i] * 1e3,
                (p1[i] - p0[i]) * 1e3,
                rod.velocities()[i]
            );
        }
        println!("{rep:?}");
        return;
    }
    for k in 0..steps {
        let on = if a.len() > 8 && k as f64 >= a[8] { 0.0 } else { 1.0 };
        let rep = rod.settle(
            &env(z),
            DVec3::new(a[6] * slide_mm * 1e-3, a[7] * slide_mm * 1e-3, 0.0) * on,
            &relax,
        );
        let x = rod.positions();
        let t = x[x.len() - 1] * 1e3;
        let shape: Vec<String> = x[2..]
            .iter()
            .map(|p| format!("({:.2},{:.2},{:.2})", p.x * 1e3, p.y * 1e3, p.z * 1e3))
            .collect();
        println!(
            "{k:3} it {:2} c {} tip ({:7.3},{:7.3},{:7.3}) {}",
            rep.iterations,
            rep.vertices_in_contact,
            t.x,
            t.y,
            t.z,
            shape.join(" ")
        );
    }
}
