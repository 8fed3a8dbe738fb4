//! The extend/connect loops do not allocate: on a problem without solution, the number of heap
//! allocations of a planner call does not grow with the number of iterations (while the trees
//! stay within their preallocated capacity).

use armkit::alloc_count::{allocations, CountingAllocator};
use armkit_planning::*;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn enclosed(q: &[f64]) -> bool {
    // Free everywhere except a closed ring around the goal (0.75, 0.75).
    let ring = |x: f64, y: f64| {
        (0.6..=0.9).contains(&x)
            && (0.6..=0.9).contains(&y)
            && !((0.65..=0.85).contains(&x) && (0.65..=0.85).contains(&y))
    };
    !ring(q[0], q[1])
}

#[test]
fn planner_loops_do_not_allocate() {
    let space = JointSpace::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap();
    let goal = Goal::configuration(vec![0.75, 0.75]);
    for kind in PlannerKind::ALL {
        let mut counts = Vec::new();
        let mut lengths = Vec::new();
        for iterations in [200u64, 2000] {
            let mut mv = DiscreteMotionValidator::new(space.clone(), enclosed);
            let before = allocations();
            let s = kind
                .solve(
                    0,
                    &mut mv,
                    &[0.1, 0.1],
                    &goal,
                    &Termination::iterations(iterations),
                )
                .unwrap();
            counts.push(allocations() - before);
            lengths.push(s.path.len());
            assert_ne!(s.status, Status::Exact);
        }
        // Only the returned (approximate) path may differ: one allocation per waypoint and a
        // few for the growth of the outer vector.
        let allowed = counts[0] + lengths[1].saturating_sub(lengths[0]) + 4;
        assert!(
            counts[1] <= allowed,
            "{}: {} allocations for 200 iterations, {} for 2000",
            kind.name(),
            counts[0],
            counts[1]
        );
        println!("{}: allocations {counts:?}", kind.name());
    }
}
