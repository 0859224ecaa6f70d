//! A rod step allocates nothing: all scratch lives in the rod.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use bristle::physics::{CanvasPlane, Environment, Material, Rod};
use glam::DVec3;

struct Counting;

thread_local! {
    // Per thread, so the test harness's own threads do not count.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_does_not_allocate() {
    let material = Material { youngs_modulus_pa: 3e9, density_kg_m3: 1150.0, radius_m: 1e-4 };
    let dir = DVec3::new(0.3, 0.0, -1.0).normalize();
    let mut rod = Rod::straight(DVec3::new(0.0, 0.0, 0.012), dir, 0.02, 4, material).unwrap();
    let moving = Environment {
        gravity_m_s2: DVec3::new(0.0, 0.0, -9.81),
        canvas: Some(CanvasPlane {
            point_m: DVec3::ZERO,
            normal: DVec3::Z,
            friction: 0.5,
            velocity_m_s: DVec3::new(-0.1, 0.0, 0.0),
        }),
        damping_per_s: 50.0,
        ..Default::default()
    };
    let still = Environment { canvas: None, ..moving };
    let before = ALLOCATIONS.with(Cell::get);
    let mut contacts = 0;
    for k in 0..300 {
        let env = if k < 150 { &moving } else { &still };
        let c = DVec3::new(1e-5 * k as f64, 0.0, 0.012);
        if k % 3 == 0 {
            rod.set_roots(c - dir * 0.005, c);
        }
        contacts += rod.step(env, 1e-3).vertices_in_contact;
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert!(contacts > 0);
    assert_eq!(after - before, 0, "allocations during 300 steps");
}
