//! Timing statistics shared by `armkit bench` and the simulator's control benchmark.

use std::time::Instant;

/// Calls per timed batch of `armkit bench`.
pub const BATCH: usize = 1000;
/// Timed batches of `armkit bench`.
pub const BATCHES: usize = 101;

/// Median over `batches` timed batches of the nanoseconds per call of `f(i)`, `i` running over
/// `0..batch` in each batch, after one untimed warm-up batch. `batch` and `batches` must be
/// positive.
pub fn median_ns(batch: usize, batches: usize, mut f: impl FnMut(usize)) -> f64 {
    for i in 0..batch {
        f(i);
    }
    let mut samples: Vec<f64> = (0..batches)
        .map(|_| {
            let start = Instant::now();
            for i in 0..batch {
                f(i);
            }
            start.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[batches / 2]
}
