//! The robot step allocates nothing once warm: a counting global allocator
//! watches 3,000 steps of the sphere pressed into the corner of floor and
//! two walls (three contacts, the reference circling 0.5 mm there, so the
//! contact set holds while friction sticks and slides) and of a slide along
//! the floor into a wall (contacts made and broken).

// A global allocator is an unsafe trait; this one only counts and hands on
// to the system's.
#![allow(unsafe_code)]

use nalgebra::Matrix3;
use phd_demo::Misalignment;
use phd_sim::{Compliance, CompliantRobot, Vec3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn compliance() -> Compliance {
    Compliance {
        stiffness_n_per_mm: [1.0; 3],
        frame: Matrix3::identity(),
    }
}

/// Allocations made by 3,000 steps after `warm` steps along `reference`,
/// and which numbers of contacts the steps had (a bit per count).
fn allocations(
    robot: &mut CompliantRobot,
    reference: impl Fn(u64) -> Vec3,
    warm: u64,
) -> (usize, u32) {
    let k = compliance();
    for i in 0..warm {
        robot.step(reference(i), &k);
    }
    let mut counts = 0u32;
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for i in warm..warm + 3000 {
        counts |= 1 << robot.step(reference(i), &k).contacts.len();
    }
    (ALLOCATIONS.load(Ordering::Relaxed) - before, counts)
}

#[test]
fn a_warm_step_allocates_nothing() {
    let world = phd_sim::worlds::builtin("corner").unwrap_or_else(|e| panic!("corner: {e}"));
    let m = Misalignment::default();
    let corner = Vec3::from(world.goal_world_mm(&m));
    let rotation = world.workpiece_pose(&m).rotation;
    let press = corner + rotation * Vec3::new(4.0, 4.0, -4.0);
    let mut robot = CompliantRobot::new(world.scene(&m), corner);
    let circling = |i: u64| {
        let phase = 2.0 * std::f64::consts::PI * (i % 1000) as f64 / 1000.0;
        press + Vec3::new(0.5 * phase.cos(), 0.5 * phase.sin(), 0.0)
    };
    let pressed = allocations(&mut robot, circling, 500);
    // From 30 mm out along the first wall, pressed into the floor and the
    // other wall, sliding into the corner and back: the first wall's
    // contact made and broken every cycle.
    let start = corner + rotation * Vec3::new(30.0, 2.0, 0.0);
    let mut robot = CompliantRobot::new(world.scene(&m), start);
    let sliding = |i: u64| {
        let x = 30.0 * (1.0 + (i as f64 * 0.005).cos()) / 2.0 - 3.0;
        corner + rotation * Vec3::new(x, 2.0, -3.0)
    };
    let slid = allocations(&mut robot, sliding, 500);
    assert_eq!(pressed.1, 1 << 3, "three contacts in the corner");
    assert!(
        slid.1.count_ones() >= 2,
        "contacts made and broken: {:b}",
        slid.1
    );
    assert_eq!(
        (pressed.0, slid.0),
        (0, 0),
        "allocations in 3,000 warm steps"
    );
    // The counter sees an allocation.
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    drop(std::hint::black_box(vec![0u8; 16]));
    assert!(ALLOCATIONS.load(Ordering::Relaxed) > before);
}
