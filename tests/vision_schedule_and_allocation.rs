//! The second cue's schedule (seed 002 §3.4: every 4 cycles), holding the last agreed
//! position while it disagrees, and no heap allocation per step after construction.

#[path = "common_vision/mod.rs"]
mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use cds_reach::vision::{ImageView, ObjectStatus, PositionEstimate};

/// Counts allocations per thread (tests run in parallel threads).
struct Counting;
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}
fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}
fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn cue_runs_every_fourth_cycle_and_disagreement_holds_the_agreed_position() {
    let (intr, pairs) = common::load_pairs();
    let pair = pairs.iter().find(|p| p.name == "p15").expect("p15");
    let mut p = common::pipeline();
    let mut checked = vec![];
    for cycle in 1..=9u64 {
        let r = p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intr);
        assert_eq!(r.cycle, cycle);
        assert!(r.classes.iter().all(|c| c.status.is_ok()));
        if r.classes[0].cue.is_some() {
            checked.push(cycle);
        }
    }
    assert_eq!(checked, vec![1, 5, 9]);
    let agreed = p.result().classes[0].position.fresh().expect("fresh");
    // a scene where the target is a red wall: refused, the agreed position is held, every cycle
    let red: Vec<u8> = (0..320 * 240).flat_map(|_| [200u8, 20, 20]).collect();
    let v = ImageView::packed(320, 240, &red).expect("view");
    for age in 1..=3u64 {
        let r = p.step(v, v, &pair.left_pose, &pair.right_pose, &intr);
        let t = &r.classes[0];
        assert!(matches!(t.status, ObjectStatus::CueDisagreement { .. }), "{}", t.status);
        assert_eq!(t.position, PositionEstimate::Held { position: agreed, age_cycles: age });
    }
    // the real scene again: checked at once, agreed, fresh
    let r = p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intr);
    assert!(r.classes[0].status.is_ok() && r.classes[0].cue.is_some());
}

#[test]
fn a_step_allocates_nothing_after_construction() {
    let (intr, pairs) = common::load_pairs();
    let mut p = common::pipeline();
    let black = vec![0u8; 320 * 240 * 3];
    // warm-up over every pair (first labelling of each size grows nothing, but be fair)
    for pair in &pairs {
        p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intr);
    }
    // the counter counts (so this test can fail)
    let probe = allocations();
    std::hint::black_box(Vec::<u8>::with_capacity(16));
    assert_eq!(allocations(), probe + 1);
    let before = allocations();
    for round in 0..3 {
        for pair in &pairs {
            let r = p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intr);
            std::hint::black_box(r);
        }
        let b = ImageView::packed(320, 240, &black).expect("view");
        std::hint::black_box(p.step(b, b, &pairs[0].left_pose, &pairs[0].right_pose, &intr));
        let bad = ImageView::rgb8("bgr8", 320, 240, 960, &black);
        std::hint::black_box(p.step_frames(bad, Ok(b), &pairs[0].left_pose, &pairs[0].right_pose, &intr));
        let _ = round;
    }
    let after = allocations();
    assert_eq!(after - before, 0, "allocations during {} steps", 3 * (pairs.len() + 2));
}
