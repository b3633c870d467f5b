//! The worker threads of the step, and running one task per thread on them.
//!
//! A step is short (about a millisecond for 10 000 particles), so waking a
//! parked thread (50-100 us in a VM) would cost more than the work. The
//! workers therefore spin: [`Workers::run`] waits for its tasks by spinning,
//! and afterwards every worker spins for [`KEEP_WARM`] waiting for the next
//! call, so that the next loop of the step (or the next step) finds it awake.
//!
//! Which task runs on which thread: the first on the calling thread, the
//! others on the pool's workers. With two threads the assignment is fixed, so
//! the particles of range 1 stay in the cache of the same core from one loop
//! to the next, and the second task goes through a slot that the warm worker
//! polls ([`handoff`]: well under a microsecond, against 4.4 us for a rayon
//! scope); with more threads through a rayon scope.
//!
//! Spinning needs free cores: while other programs use them, a run goes on
//! with one thread ([`governor`]).

pub mod block_sums;
pub mod governor;
mod handoff;

use smallvec::SmallVec;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Up to this many threads, the per-thread lists a step makes (tasks, range bounds,
/// columns cut at them) stay on the stack: the step allocates nothing.
pub const STACK_THREADS: usize = 8;

/// One value per thread or range: a task, a range's slice of a column.
pub type PerThread<T> = SmallVec<[T; STACK_THREADS]>;

/// Range bounds, one more than the ranges.
pub type Bounds = SmallVec<[usize; STACK_THREADS + 1]>;

/// The threads of a run: the calling thread and `threads - 1` pool workers.
#[derive(Clone)]
pub struct Workers {
    /// The threads it was made with.
    threads: usize,
    /// The threads the calls use now: all, or one while the cores are shared (see
    /// [`governor`]; changed only between steps).
    active: Arc<AtomicUsize>,
    /// Each pool thread's CPU clock, once it started (see [`governor`]).
    #[cfg(unix)]
    clocks: Arc<Vec<std::sync::OnceLock<libc::clockid_t>>>,
    /// The helper threads (none with one thread).
    pool: Option<Arc<rayon::ThreadPool>>,
    /// The slot of the second task, with two threads.
    handoff: Arc<handoff::Handoff>,
    /// Nanoseconds the per-particle loops on the contact pass's ranges took on each range
    /// since the pass's balance last looked ([`Workers::run_ranges`]).
    range_busy: Arc<Vec<RangeBusy>>,
}

/// One range's account of [`Workers::range_busy`], on two cache lines of its own (each
/// thread adds to its range's after every loop).
#[repr(align(128))]
#[derive(Default)]
struct RangeBusy(AtomicU64);

impl std::fmt::Debug for Workers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Workers({})", self.threads)
    }
}

impl Workers {
    /// `threads` threads (at least one).
    pub fn new(threads: usize) -> Self {
        let threads = threads.max(1);
        #[cfg(unix)]
        let clocks: Arc<Vec<std::sync::OnceLock<libc::clockid_t>>> =
            Arc::new((1..threads).map(|_| std::sync::OnceLock::new()).collect());
        let pool = (threads > 1).then(|| {
            let builder = rayon::ThreadPoolBuilder::new().num_threads(threads - 1);
            #[cfg(unix)]
            let builder = {
                let clocks = Arc::clone(&clocks);
                builder.start_handler(move |i| {
                    if let (Some(slot), Some(clock)) = (clocks.get(i), governor::own_clock()) {
                        let _ = slot.set(clock);
                    }
                })
            };
            Arc::new(builder.build().expect("thread pool"))
        });
        Workers {
            threads,
            active: Arc::new(AtomicUsize::new(threads)),
            #[cfg(unix)]
            clocks,
            pool,
            handoff: Arc::new(handoff::Handoff::new()),
            range_busy: Arc::new((0..threads).map(|_| RangeBusy::default()).collect()),
        }
    }

    /// [`Workers::run`] for a per-particle loop on the contact pass's ranges, task `t` on
    /// range `t`. Each task's time is added to its range's account, which the pass's
    /// balance reads ([`Workers::take_range_busy`]): the pass's cut then evens out the
    /// threads' whole step, not only their pass (the particles of one range may cost more
    /// per pair, and these loops cost per particle).
    pub fn run_ranges<I>(&self, tasks: I, job: impl Fn(I::Item) + Sync)
    where
        I: IntoIterator,
        I::IntoIter: ExactSizeIterator,
        I::Item: Send,
    {
        let tasks = tasks.into_iter();
        if tasks.len() < 2 || tasks.len() > self.range_busy.len() {
            return self.run(tasks, job);
        }
        let busy = &self.range_busy;
        self.run(tasks.enumerate(), |(t, task)| {
            let start = Instant::now();
            job(task);
            let ns = u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX);
            busy[t].0.fetch_add(ns, Ordering::Relaxed);
        });
    }

    /// The time [`Workers::run_ranges`] spent on each of the first `n` ranges since the
    /// last call, in nanoseconds (and zero from now on).
    pub fn take_range_busy(&self, n: usize) -> PerThread<u64> {
        (0..n)
            .map(|t| {
                self.range_busy
                    .get(t)
                    .map_or(0, |b| b.0.swap(0, Ordering::Relaxed))
            })
            .collect()
    }

    /// Number of threads the calls use now, the calling one included: all of
    /// [`Workers::configured_threads`], or one while other programs use the cores
    /// ([`governor`]).
    pub fn threads(&self) -> usize {
        self.active.load(Ordering::Relaxed)
    }

    /// Number of threads the workers were made with, the calling one included.
    pub fn configured_threads(&self) -> usize {
        self.threads
    }

    /// Use `n` threads (at least one, at most all) from the next call on. Only between
    /// steps: the calls of one step must agree on the threads (the contact pass's tasks
    /// wait for each other).
    pub(crate) fn set_active(&self, n: usize) {
        self.active
            .store(n.clamp(1, self.threads), Ordering::Relaxed);
    }

    /// How many times so far a pool thread stopped polling and went idle.
    fn idle_exits(&self) -> u64 {
        self.handoff.idle_exits()
    }

    /// The CPU time each pool thread got so far (none for a thread whose clock is unknown).
    fn pool_cpu_times(&self) -> PerThread<Option<Duration>> {
        #[cfg(unix)]
        {
            self.clocks
                .iter()
                .map(|c| c.get().and_then(|&c| governor::cpu_time(c)))
                .collect()
        }
        #[cfg(not(unix))]
        {
            PerThread::new()
        }
    }

    /// Run `job` on every task, at most [`Workers::threads`] of them: the first on this
    /// thread, the others on the workers; return when all are done.
    ///
    /// The tasks come as any iterator that knows its length (a [`PerThread`] list, or
    /// lists zipped together): nothing is collected on the way.
    pub fn run<I>(&self, tasks: I, job: impl Fn(I::Item) + Sync)
    where
        I: IntoIterator,
        I::IntoIter: ExactSizeIterator,
        I::Item: Send,
    {
        let mut tasks = tasks.into_iter();
        debug_assert!(tasks.len() <= self.threads);
        let active = self.threads();
        match &self.pool {
            Some(pool) if active == 2 && tasks.len() == 2 && self.threads == 2 => {
                let (Some(first), Some(second)) = (tasks.next(), tasks.next()) else {
                    unreachable!("the guard checked for two tasks");
                };
                // another call using the slot at the same time (a task calling `run`):
                // that one goes through a scope
                if let Err((first, second)) = self.handoff.run_two(pool, first, second, &job) {
                    in_parallel(pool, [first, second].into_iter(), job, &self.handoff);
                }
            }
            Some(pool) if active > 1 && tasks.len() > 1 => {
                in_parallel(pool, tasks, job, &self.handoff)
            }
            _ => tasks.for_each(job),
        }
    }
}

impl Workers {
    /// Run `first` on this thread and `second` on a worker, normally at the same time (both
    /// here, one after the other, with one thread, or when the worker has not taken
    /// `second` by the time `first` is done); return when both are done. For two different
    /// pieces of work with nothing in common (the task of [`Workers::run`] for each).
    pub fn join<A, B>(&self, first: A, second: B)
    where
        A: FnOnce() + Send,
        B: FnOnce() + Send,
    {
        if self.threads() < 2 {
            first();
            second();
            return;
        }
        let tasks: [Either<A, B>; 2] = [Either::First(first), Either::Second(second)];
        self.run(tasks, |task| match task {
            Either::First(f) => f(),
            Either::Second(f) => f(),
        });
    }
}

/// One of [`Workers::join`]'s two tasks.
enum Either<A, B> {
    First(A),
    Second(B),
}

/// How many times, so far in this process, a two-thread run's worker was started: on
/// the first call, and again after it went idle (no call for [`KEEP_WARM`]). Each start
/// hands rayon a job (an allocation, and now and then one more for its queue); otherwise
/// runs on one or two threads allocate nothing in a step that neither rebuilds the
/// neighbor list nor writes output (more threads go through a rayon scope, which
/// allocates its jobs).
pub fn worker_starts() -> u64 {
    handoff::SERVER_STARTS.load(Ordering::Relaxed)
}

/// Cut `0..n` at `bounds` (increasing, from 0; the last bound is taken as `n`), into the
/// ranges' lengths: `bounds` clamped to `n`, or one range when `bounds` does not fit.
pub fn range_bounds(bounds: &[usize], n: usize) -> Bounds {
    let fits = bounds.len() >= 2 && bounds[0] == 0 && bounds.windows(2).all(|w| w[0] <= w[1]);
    if !fits {
        return smallvec::smallvec![0, n];
    }
    let mut b: Bounds = bounds.iter().map(|&x| x.min(n)).collect();
    if let Some(last) = b.last_mut() {
        *last = n;
    }
    b
}

/// Cut `s` (`width` values per particle) at the particle `bounds`.
pub fn split_at_bounds<'a, T>(
    mut s: &'a mut [T],
    width: usize,
    bounds: &[usize],
) -> PerThread<&'a mut [T]> {
    let mut parts = PerThread::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (a, b) = std::mem::take(&mut s).split_at_mut((w[1] - w[0]) * width);
        parts.push(a);
        s = b;
    }
    parts
}

/// One task per range for a per-particle loop over `s` (one value per particle): the
/// range's values and its particle indices.
pub fn range_tasks<'a, T>(
    s: &'a mut [T],
    bounds: &[usize],
) -> PerThread<(&'a mut [T], Range<usize>)> {
    split_at_bounds(s, 1, bounds)
        .into_iter()
        .zip(bounds.windows(2))
        .map(|(part, r)| (part, r[0]..r[1]))
        .collect()
}

/// A barrier for the `n` tasks of one [`Workers::run`] call, waited at by spinning (a
/// sleeping thread can take longer to wake than the whole wait).
///
/// A task that panics while it holds a [`SpinBarrier::guard`] breaks the barrier: the
/// tasks waiting there (or arriving later) panic too instead of waiting for good, so
/// the call ends and the panic reaches the caller.
///
/// On two cache lines of its own (the waiting tasks read `arrived` over and over).
#[repr(align(128))]
pub struct SpinBarrier {
    arrived: AtomicUsize,
    n: usize,
    broken: AtomicBool,
}

const _: () = assert!(std::mem::align_of::<SpinBarrier>() >= 128);

/// Breaks its barrier when dropped during a panic (see [`SpinBarrier::guard`]).
pub struct BarrierGuard<'a>(&'a SpinBarrier);

impl Drop for BarrierGuard<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.broken.store(true, Ordering::Release);
        }
    }
}

impl SpinBarrier {
    /// A barrier for `n` tasks.
    pub fn new(n: usize) -> Self {
        SpinBarrier {
            arrived: AtomicUsize::new(0),
            n,
            broken: AtomicBool::new(false),
        }
    }

    /// Hold this through a task: a panic in the task then releases the others.
    pub fn guard(&self) -> BarrierGuard<'_> {
        BarrierGuard(self)
    }

    /// Wait until all `n` tasks have arrived here.
    ///
    /// # Panics
    ///
    /// When another task panicked while holding its guard.
    pub fn wait(&self) {
        self.arrive();
        self.wait_all();
    }

    /// Count this task as arrived, without waiting for the others (what it did before is
    /// seen by every task that returns from [`SpinBarrier::wait_all`]).
    pub fn arrive(&self) {
        self.arrived.fetch_add(1, Ordering::AcqRel);
    }

    /// Wait until all `n` tasks have arrived ([`SpinBarrier::arrive`] or
    /// [`SpinBarrier::wait`]).
    ///
    /// # Panics
    ///
    /// When another task panicked while holding its guard.
    pub fn wait_all(&self) {
        let mut spins = 0u32;
        while self.arrived.load(Ordering::Acquire) < self.n {
            if self.broken.load(Ordering::Acquire) {
                panic!("a task of this call panicked before the barrier");
            }
            spin(&mut spins);
        }
    }
}

/// One round of a spin wait; yields the CPU after a while (more threads than cores).
#[inline]
fn spin(spins: &mut u32) {
    *spins = spins.wrapping_add(1);
    if *spins < 1 << 14 {
        std::hint::spin_loop();
    } else {
        std::thread::yield_now();
    }
}

/// How long a pool worker keeps spinning for the next call before it may sleep.
pub const KEEP_WARM: Duration = Duration::from_millis(3);

/// Counts the calls; a worker kept warm stops spinning when it changes.
static CALLS: AtomicU64 = AtomicU64::new(0);

/// Adds one to its counter when dropped (when a task ends, whether it returns or panics).
struct CountOnDrop<'a>(&'a AtomicUsize);

impl Drop for CountOnDrop<'_> {
    fn drop(&mut self) {
        self.0.fetch_add(1, Ordering::Release);
    }
}

/// [`Workers::run`] with a pool.
fn in_parallel<T: Send>(
    pool: &rayon::ThreadPool,
    mut tasks: impl Iterator<Item = T>,
    job: impl Fn(T) + Sync,
    handoff: &Arc<handoff::Handoff>,
) {
    let call = CALLS.fetch_add(1, Ordering::SeqCst) + 1;
    // called from one of the pool's own threads (a task calling `run`), the scope's own wait
    // must run the spawned tasks: spinning here would keep them from that thread
    let on_pool = pool.current_thread_index().is_some();
    let first = tasks.next();
    let done = AtomicUsize::new(0);
    let mut spawned = 0;
    pool.in_place_scope(|scope| {
        for t in tasks {
            let (job, done) = (&job, &done);
            spawned += 1;
            scope.spawn(move |_| {
                // counted when the task ends, also by a panic (the scope then raises it)
                let _done = CountOnDrop(done);
                job(t);
            });
        }
        if let Some(t) = first {
            job(t);
        }
        let mut spins = 0u32;
        while !on_pool && done.load(Ordering::Acquire) < spawned {
            spin(&mut spins);
        }
    });
    if on_pool {
        return;
    }
    for _ in 0..pool.current_num_threads() {
        let handoff = Arc::clone(handoff);
        pool.spawn(move || {
            let start = Instant::now();
            let mut spins = 0u32;
            while CALLS.load(Ordering::Relaxed) == call {
                std::hint::spin_loop();
                spins += 1;
                if spins.is_multiple_of(1024) && start.elapsed() > KEEP_WARM {
                    handoff.went_idle();
                    break;
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loops_on_the_pass_ranges_are_counted_per_range_until_taken() {
        let workers = Workers::new(2);
        let spin = |us: u64| {
            let start = Instant::now();
            while start.elapsed() < Duration::from_micros(us) {
                std::hint::spin_loop();
            }
        };
        // a plain call: nothing counted
        workers.run(vec![200u64, 200], spin);
        assert_eq!(workers.take_range_busy(2).to_vec(), [0, 0]);
        // task t on range t: at least the time each task spun
        workers.run_ranges(vec![300u64, 1000], spin);
        workers.run_ranges(vec![300u64, 1000], spin);
        let busy = workers.take_range_busy(2).to_vec();
        assert!(busy[0] >= 600_000 && busy[1] >= 2_000_000, "{busy:?}");
        assert_eq!(
            workers.take_range_busy(2).to_vec(),
            [0, 0],
            "taking starts over"
        );
        // one task (one thread's worth of work): nothing to balance, nothing counted
        workers.run_ranges(vec![100u64], spin);
        assert_eq!(workers.take_range_busy(3).to_vec(), [0, 0, 0]);
    }

    #[test]
    fn every_task_runs_once_on_any_thread_count() {
        for threads in 1..=4 {
            let w = Workers::new(threads);
            let hits: Vec<AtomicUsize> = (0..threads).map(|_| AtomicUsize::new(0)).collect();
            for _ in 0..50 {
                w.run(0..threads, |t| {
                    hits[t].fetch_add(1, Ordering::Relaxed);
                });
            }
            assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 50));
        }
    }

    #[test]
    fn a_panic_in_either_task_reaches_the_caller_and_the_workers_go_on() {
        let w = Workers::new(2);
        for bad in [0usize, 1] {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                w.run(vec![0usize, 1], |t| {
                    if t == bad {
                        panic!("task {t} fails");
                    }
                });
            }));
            assert!(r.is_err(), "the panic of task {bad} was lost");
            let hits = AtomicUsize::new(0);
            w.run(vec![1usize, 2], |t| {
                hits.fetch_add(t, Ordering::Relaxed);
            });
            assert_eq!(hits.load(Ordering::Relaxed), 3);
        }
    }

    #[test]
    fn two_threads_run_both_tasks_after_the_worker_went_idle() {
        let w = Workers::new(2);
        let hits = AtomicUsize::new(0);
        for round in 0..3 {
            w.run(vec![1usize, 10], |t| {
                hits.fetch_add(t, Ordering::Relaxed);
            });
            assert_eq!(hits.load(Ordering::Relaxed), 11 * (round + 1));
            // longer than KEEP_WARM: the worker stops polling, the next call starts it again
            std::thread::sleep(KEEP_WARM * 2);
        }
    }

    /// Run `f` on another thread and fail if it has not finished within `secs` seconds
    /// (a hang fails the test instead of stopping the suite).
    fn within(secs: u64, f: impl FnOnce() + Send + 'static) {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            f();
            let _ = tx.send(());
        });
        rx.recv_timeout(Duration::from_secs(secs))
            .expect("the calls did not finish: a task was left waiting");
    }

    #[test]
    fn tasks_that_wait_for_each_other_run_together_across_idle_gaps() {
        // tasks that meet at a barrier must both run at once, also when
        // the call comes just as the warm worker is giving up (gaps around KEEP_WARM, and
        // the exiting worker pausing where a post could slip past it; the other tests
        // merely see their workers leave a little later)
        handoff::EXIT_PAUSE_US.store(300, Ordering::Relaxed);
        within(60, || {
            let w = Workers::new(2);
            for call in 0..150u32 {
                let barrier = SpinBarrier::new(2);
                w.run(vec![0usize, 1], |_| barrier.wait());
                let jitter = Duration::from_micros(u64::from(call % 9) * 50);
                std::thread::sleep(KEEP_WARM + jitter);
            }
        });
    }

    #[test]
    fn a_panic_before_the_barrier_releases_the_other_task() {
        within(60, || {
            let w = Workers::new(2);
            for bad in [0usize, 1] {
                let barrier = SpinBarrier::new(2);
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    w.run(vec![0usize, 1], |t| {
                        let _guard = barrier.guard();
                        if t == bad {
                            panic!("task {t} fails before the barrier");
                        }
                        barrier.wait();
                    });
                }));
                assert!(r.is_err(), "the panic of task {bad} was lost");
            }
        });
    }

    #[test]
    fn a_panic_reaches_the_caller_on_more_threads_too() {
        within(60, || {
            let w = Workers::new(3);
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                w.run(vec![0usize, 1, 2], |t| {
                    if t == 2 {
                        panic!("task {t} fails");
                    }
                });
            }));
            assert!(r.is_err(), "the panic was lost");
        });
    }

    #[test]
    fn a_task_may_call_run_again() {
        within(60, || {
            let w = Workers::new(2);
            let hits = AtomicUsize::new(0);
            for _ in 0..20 {
                w.run(vec![1usize, 100], |t| {
                    w.run(vec![t, 10 * t], |u| {
                        hits.fetch_add(u, Ordering::Relaxed);
                    });
                });
            }
            assert_eq!(hits.load(Ordering::Relaxed), 20 * 1111);
        });
    }

    #[test]
    fn join_runs_both_pieces_at_once_on_two_threads_and_in_turn_on_one() {
        within(60, || {
            for threads in 1..=3 {
                let w = Workers::new(threads);
                let (mut a, mut b) = (0, 0);
                // on two threads or more the pieces meet at a barrier: run one after the
                // other, they would wait for good
                let barrier = SpinBarrier::new(2);
                let meet = threads > 1;
                w.join(
                    || {
                        if meet {
                            barrier.wait();
                        }
                        a = 1;
                    },
                    || {
                        if meet {
                            barrier.wait();
                        }
                        b = 2;
                    },
                );
                assert_eq!((a, b), (1, 2), "{threads} threads");
            }
        });
    }

    #[test]
    fn range_bounds_clamp_or_fall_back_to_one_range() {
        assert_eq!(range_bounds(&[0, 5, 10], 8).to_vec(), vec![0, 5, 8]);
        assert_eq!(range_bounds(&[0, 5, 10], 12).to_vec(), vec![0, 5, 12]);
        assert_eq!(range_bounds(&[], 7).to_vec(), vec![0, 7]);
        assert_eq!(range_bounds(&[2, 5], 7).to_vec(), vec![0, 7]);
        let mut v: Vec<u32> = (0..12).collect();
        let parts = split_at_bounds(&mut v, 2, &[0, 1, 6]);
        assert_eq!(
            parts.iter().map(|p| p.len()).collect::<Vec<_>>(),
            vec![2, 10]
        );
    }
}
