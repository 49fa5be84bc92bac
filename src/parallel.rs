//! Work shared between threads: the parts of a batch are handed out one at a time, so a
//! thread whose core runs faster (or is not shared with another process) takes more of
//! them. With fixed equal shares the first thread to finish waits for the last, and on a
//! machine whose cores do not run at the same speed that wait is the slower core's whole
//! lag (`benches/README.md`, "Every core").

use std::sync::{Mutex, PoisonError};

/// Rows in one part handed to a thread: a multiple of the SIMD lanes, small enough that
/// the last parts even out the threads' finishing times, large enough that taking a part
/// (one lock) is a negligible share of its work.
pub const PART_ROWS: usize = 4096;

/// Calls `work` on every item of `parts` on `threads` threads, the calling thread among
/// them (`threads` ≤ 1: all on the calling thread), each taking the next item when it
/// has finished one; returns when every item is done. Each thread takes the items in
/// the iterator's order. A panic in `work` is passed on once every thread has stopped.
pub fn share_out<I, F>(parts: I, threads: usize, work: F)
where
    I: Iterator + Send,
    I::Item: Send,
    F: Fn(I::Item) + Sync,
{
    let parts = Mutex::new(parts);
    // The lock is held only while the next item is taken, never while working on it.
    let next = || parts.lock().unwrap_or_else(PoisonError::into_inner).next();
    let worker = || {
        while let Some(part) = next() {
            work(part);
        }
    };
    std::thread::scope(|scope| {
        for _ in 1..threads {
            scope.spawn(worker);
        }
        worker();
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn every_part_is_worked_on_once_on_any_number_of_threads() {
        for threads in [0, 1, 2, 3, 8] {
            let done: Vec<AtomicUsize> = (0..1000).map(|_| AtomicUsize::new(0)).collect();
            share_out(0..done.len(), threads, |i| {
                done[i].fetch_add(1, Ordering::Relaxed);
            });
            assert!(
                done.iter().all(|d| d.load(Ordering::Relaxed) == 1),
                "{threads} threads"
            );
        }
    }

    #[test]
    fn the_parts_go_to_several_threads_each_in_order() {
        // Parts 0 and 1 wait for each other, so two threads must have taken one each.
        let both = std::sync::Barrier::new(2);
        let taken = Mutex::new(Vec::new());
        share_out(0..64, 2, |i| {
            if i < 2 {
                both.wait();
            }
            taken.lock().unwrap().push((std::thread::current().id(), i));
        });
        let taken = taken.into_inner().unwrap();
        assert_eq!(taken.len(), 64);
        let first = taken.iter().find(|(_, i)| *i == 0).unwrap().0;
        let second = taken.iter().find(|(_, i)| *i == 1).unwrap().0;
        assert_ne!(first, second);
        for t in [first, second] {
            let mine: Vec<usize> = taken
                .iter()
                .filter(|(u, _)| *u == t)
                .map(|(_, i)| *i)
                .collect();
            assert!(mine.windows(2).all(|w| w[0] < w[1]), "in order: {mine:?}");
        }
    }

    #[test]
    fn a_panic_in_the_work_reaches_the_caller() {
        let caught = std::panic::catch_unwind(|| {
            share_out(0..100, 2, |i| assert!(i != 57, "part 57"));
        });
        assert!(caught.is_err());
    }
}
