//! `core_round_trip`: how long a cache line takes to go from one CPU to another and back.
//!
//! Two threads hand a counter to each other through two cache lines, 200 000 times; the
//! mean time of one hand-over and back is printed in nanoseconds. On the benchmark VM
//! (2026-12-17/18, two vCPUs) it read 80-200 ns at some times and 350-680 ns at others, as
//! the host placed the two vCPUs near each other or far apart, and granroast's two-thread
//! bed10k ran 0.62-0.64 s in the first case and 0.74-0.76 s in the second while one thread
//! stayed the same: `bench/run.py` prints this figure with each scaling round so that the two
//! modes can be told apart (docs/performance.md, Noise).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// A counter on a cache line of its own (two lines: the adjacent-line prefetcher).
#[repr(align(128))]
struct Line(AtomicU64);

fn main() {
    let rounds: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200_000);
    let lines = Arc::new([Line(AtomicU64::new(0)), Line(AtomicU64::new(0))]);
    let other = Arc::clone(&lines);
    let echo = std::thread::spawn(move || {
        for i in 0..rounds {
            while other[0].0.load(Ordering::Acquire) != 2 * i + 1 {
                std::hint::spin_loop();
            }
            other[1].0.store(2 * i + 2, Ordering::Release);
        }
    });
    let start = Instant::now();
    for i in 0..rounds {
        lines[0].0.store(2 * i + 1, Ordering::Release);
        while lines[1].0.load(Ordering::Acquire) != 2 * i + 2 {
            std::hint::spin_loop();
        }
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / rounds.max(1) as f64;
    echo.join().expect("the echo thread");
    println!("{ns:.1}");
}
