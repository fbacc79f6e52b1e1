//! Keeping rayon's worker threads awake through a run.
//!
//! A step of a small case (a Taylor bar of 1 400 particles) is a few dozen parallel loops
//! of tens of microseconds each. Between two loops an idle rayon worker goes to sleep, and
//! on a virtual machine waking a sleeping core takes longer than half such a loop: the
//! thread that started the loop then runs both halves itself. Measured on the 2D peer bar on
//! 2 threads, a loop split in two exact halves ran at the speed of 1 thread.
//!
//! `KeepAwake` does what OpenMP's active wait policy does: while it lives, each other worker
//! of the pool runs a job that polls for work (`rayon::yield_now`, which steals and runs a
//! waiting job) and otherwise yields its core to any other thread that wants it, so a loop's
//! second half starts at once. A worker that has found no work for 1 ms (output, a long
//! serial part) polls every 100 us instead, so an idle run does not keep a core busy.
//! Dropping the guard ends the polling.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The fewest particles a piece of a loop of the lightest per-particle work (a difference
/// and a maximum: the displacement test of the neighbour lists, the keys of the cell grid)
/// is split into: below it the split costs more than the second thread saves. Split in
/// halves, the displacement test of the 2D peer bar (1 400 particles) on 2 threads took 20%
/// longer than on 1.
pub const LIGHT: usize = 2048;

/// The shortest piece of a loop of light per-particle work (a kick, the time-step bound,
/// a check of the state: a few dozen operations each) over n particles: `LIGHT`, or less
/// where that leaves a thread without a piece, down to as many equal pieces as the pool has
/// threads (rounded up to a power of two, as rayon splits in halves). With the workers
/// polling (`KeepAwake`) a second thread starts such a piece at once. On the 2D peer bar
/// (1 400 particles, whole below `LIGHT`) on 2 threads the integration stage took 27% less
/// time than whole on one thread (0.098 s against 0.135 s over 2000 steps, the medians of
/// 12 runs).
pub fn light(n: usize) -> usize {
    let pieces = rayon::current_num_threads().next_power_of_two();
    (n / pieces).clamp(1, LIGHT)
}

/// See the module documentation. Start it on a worker of the pool (inside
/// `ThreadPool::install`); it does nothing on 1 thread.
pub struct KeepAwake {
    stop: Arc<AtomicBool>,
}

impl KeepAwake {
    pub fn start() -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let owner = rayon::current_thread_index();
        if owner.is_some() && rayon::current_num_threads() > 1 {
            // One job on every worker of the pool (a spawned job could be taken by the
            // owner's own queue and lost); the owner's returns at once.
            let stop = stop.clone();
            rayon::spawn_broadcast(move |_| poll(&stop, owner));
        }
        KeepAwake { stop }
    }
}

impl Drop for KeepAwake {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
    }
}

fn poll(stop: &AtomicBool, owner: Option<usize>) {
    // The thread that started the guard runs its copy while it waits for a loop to finish:
    // it must not poll there (it would never get back to its own work).
    if rayon::current_thread_index() == owner {
        return;
    }
    const BUSY: Duration = Duration::from_millis(1);
    const NAP: Duration = Duration::from_micros(100);
    let mut last_work = Instant::now();
    while !stop.load(Ordering::Acquire) {
        match rayon::yield_now() {
            Some(rayon::Yield::Executed) => last_work = Instant::now(),
            Some(rayon::Yield::Idle) => {
                if last_work.elapsed() > BUSY {
                    std::thread::sleep(NAP);
                } else {
                    // Not a spin: another thread that wants this core gets it (a machine
                    // running more than the pool is not slowed), and with none the call
                    // returns at once, without the core going idle.
                    std::thread::yield_now();
                }
            }
            None => return,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    /// Loops run, and give the same sums, while the workers poll; the guard's drop ends the
    /// polling (the pool can be dropped, which waits for its jobs).
    #[test]
    fn loops_run_while_the_workers_poll() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        let v: Vec<u64> = (0..100_000).collect();
        let sums: Vec<u64> = pool.install(|| {
            let _awake = KeepAwake::start();
            (0..50).map(|k| v.par_iter().map(|x| x * k).sum()).collect()
        });
        drop(pool);
        let expect: Vec<u64> = (0..50).map(|k| v.iter().map(|x| x * k).sum()).collect();
        assert_eq!(sums, expect);
    }
}
