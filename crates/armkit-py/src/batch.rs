//! Batches: rows computed on `threads` scoped worker threads, each with its own workspace,
//! with the GIL released by the caller.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::errors::{Failure, Fallible};

/// Checks a `threads=` argument.
pub fn check_threads(threads: usize) -> Fallible<usize> {
    if threads == 0 {
        return Err(Failure::input("threads must be at least 1"));
    }
    Ok(threads)
}

/// Fills `out` (`rows` rows of `width` values) by `f(row, workspace, out_row)` on up to
/// `threads` threads (`width` > 0); every thread makes its workspace with `make`. Contiguous blocks of rows
/// go to each thread. The first failing row (by index within its block) is returned, prefixed
/// with its row number.
pub fn fill_rows<W, M, F>(
    rows: usize,
    width: usize,
    threads: usize,
    out: &mut [f64],
    make: M,
    f: F,
) -> Fallible<()>
where
    M: Fn() -> W + Sync,
    F: Fn(usize, &mut W, &mut [f64]) -> Fallible<()> + Sync,
{
    debug_assert_eq!(out.len(), rows * width);
    let run = |first: usize, block: &mut [f64]| -> Fallible<()> {
        let mut w = make();
        for (k, row) in block.chunks_exact_mut(width).enumerate() {
            f(first + k, &mut w, row).map_err(|e| e.in_row(first + k))?;
        }
        Ok(())
    };
    let threads = threads.min(rows).max(1);
    if threads == 1 {
        return run(0, out);
    }
    let per = rows.div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = out
            .chunks_mut(per * width)
            .enumerate()
            .map(|(t, block)| {
                let run = &run;
                s.spawn(move || run(t * per, block))
            })
            .collect();
        let mut first_error = None;
        for h in handles {
            let r = h.join().expect("worker thread panicked");
            if let (Err(e), None) = (r, &first_error) {
                first_error = Some(e);
            }
        }
        first_error.map_or(Ok(()), Err)
    })
}

/// Runs `f(item, workspace)` for items `0..count` on up to `threads` threads, handing items
/// out one at a time (for work of uneven cost, such as planning); results in item order.
pub fn map_items<W, T, M, F>(count: usize, threads: usize, make: M, f: F) -> Vec<T>
where
    T: Send,
    M: Fn() -> W + Sync,
    F: Fn(usize, &mut W) -> T + Sync,
{
    let threads = threads.min(count).max(1);
    if threads == 1 {
        let mut w = make();
        return (0..count).map(|i| f(i, &mut w)).collect();
    }
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<T>>> = Mutex::new((0..count).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                let mut w = make();
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= count {
                        break;
                    }
                    let r = f(i, &mut w);
                    results.lock().expect("no worker panicked")[i] = Some(r);
                }
            });
        }
    });
    results
        .into_inner()
        .expect("no worker panicked")
        .into_iter()
        .map(|r| r.expect("every item ran"))
        .collect()
}
