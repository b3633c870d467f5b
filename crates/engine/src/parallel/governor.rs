//! Going on with one thread while other programs hold the cores.
//!
//! The workers spin while they wait (see the parent module): fast on free
//! cores, very slow on busy ones. When another program (or a second
//! granroast run) takes a core, the thread on it runs in the scheduler's time
//! slices of a few milliseconds, and the other thread waits for it at the end
//! of every call. On the 2-core machine the roasting example (512 spheres,
//! 7 200 steps) took 0.33 s on two free cores, 2.5 s on two threads beside
//! one busy program and 0.53 s on one thread; two runs started at once took
//! a hundred times as long as one.
//!
//! So between steps the run looks, every [`WINDOW`] of wall time, at the CPU
//! time each of its threads got over the window (the thread's own clock,
//! `CLOCK_THREAD_CPUTIME_ID`): the calling thread works or spins all the
//! time, and so does a worker that polls for calls, so on a free core each
//! gets all of it. When one got less than [`FREE_SHARE`] of the window in
//! [`SHARED_WINDOWS`] windows in a row, its core is shared: the run goes on
//! with one thread (the workers stop spinning
//! after [`super::KEEP_WARM`] and sleep, giving their cores back) and tries
//! all threads again after [`FIRST_BACKOFF`], doubling up to [`LAST_BACKOFF`]
//! while the cores stay busy. The workers' clocks are not judged over a window
//! in which one went idle (no call for [`super::KEEP_WARM`]: it slept, so its
//! clock says nothing about its core); the calling thread's always is.
//!
//! The results are the same to the bit for any number of threads, so a
//! switch changes no result; [`ThreadPolicy::Alternate`] switches every few
//! steps to show it (tests).

use super::Workers;
use std::time::{Duration, Instant};

/// How long a look at the threads' CPU time lasts.
pub const WINDOW: Duration = Duration::from_millis(100);

/// A thread that got less than this share of a window's wall time shares its core (beside
/// one busy program on two cores the threads of a run got 12-49 %; on the idle guest single
/// windows of 59-67 % came now and then, and three in a row below 80 % once in 120 runs).
pub const FREE_SHARE: f64 = 0.7;

/// A core is taken as shared after this many windows in a row below [`FREE_SHARE`]: the
/// host of a virtual machine takes a core away now and then for a window (a thread of a
/// two-thread bed10k run on an otherwise idle 2-vCPU guest got 59-67 % of one window in
/// some runs, and all of the next), while another program keeps it for seconds.
pub const SHARED_WINDOWS: u32 = 3;

/// How long the run stays on one thread after it found a core shared the first time.
pub const FIRST_BACKOFF: Duration = Duration::from_secs(1);

/// The longest stay on one thread (the backoff doubles while the cores stay busy).
pub const LAST_BACKOFF: Duration = Duration::from_secs(8);

/// How a run chooses the threads of each step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ThreadPolicy {
    /// All threads, one while a core is shared (the module's rule).
    #[default]
    Adaptive,
    /// All threads, always (tests that check what the threads did, and must not depend on
    /// how busy the machine is).
    All,
    /// One thread and all threads in turn, this many steps each, whatever the cores do
    /// (tests use it to check that a switch changes no result).
    Alternate(u64),
}

/// The CPU time the threads got, and when it was read.
#[derive(Clone, Debug)]
struct Sample {
    at: Instant,
    /// The calling thread's.
    caller: Option<Duration>,
    /// The pool threads'.
    pool: super::PerThread<Option<Duration>>,
    idle_exits: u64,
}

/// Where the run stands.
#[derive(Clone, Debug)]
enum State {
    /// On all threads, looking over a window that began with the sample (none before
    /// the run's first step on all threads).
    All(Option<Sample>),
    /// On one thread until then.
    One { until: Instant },
}

/// The thread choice of one run.
#[derive(Debug)]
pub struct Governor {
    policy: ThreadPolicy,
    state: State,
    backoff: Duration,
    steps: u64,
    /// Steps that ran on one thread because a core was shared.
    steps_on_one: u64,
    /// The least share of a core a thread got over a window that sent the run to one
    /// thread.
    least_share: f64,
    /// Windows in a row, up to the last, in which a thread got less than [`FREE_SHARE`],
    /// and the least share among them.
    low: (u32, f64),
}

impl Governor {
    /// The choice for a run on `workers` (which it sets back to all their threads).
    pub fn new(policy: ThreadPolicy, workers: &Workers) -> Self {
        workers.set_active(workers.configured_threads());
        Governor {
            policy,
            state: State::All(None),
            backoff: FIRST_BACKOFF,
            steps: 0,
            steps_on_one: 0,
            least_share: 1.0,
            low: (0, 1.0),
        }
    }

    /// Before a step: choose its threads.
    pub fn before_step(&mut self, workers: &Workers) {
        let all = workers.configured_threads();
        if all < 2 {
            return;
        }
        self.steps += 1;
        match self.policy {
            ThreadPolicy::Alternate(every) => {
                let one = (self.steps / every.max(1)) % 2 == 1;
                workers.set_active(if one { 1 } else { all });
            }
            ThreadPolicy::Adaptive => self.adapt(workers, all),
            ThreadPolicy::All => {}
        }
    }

    /// After the run: a warning for the log when steps ran on one thread because the cores
    /// were busy (said once, at the end, so that no thermo table is cut in two).
    pub fn report(&self, workers: &Workers) -> Option<String> {
        (self.steps_on_one > 0).then(|| {
            format!(
                "the cores were busy (other programs, or more threads than cores): {} of this run's {} steps ran on one thread instead of {} (a thread of the run got as little as {:.0} % of a core over {} windows of {} ms; spinning threads wait for each other, so one thread was faster). The results are the same.",
                self.steps_on_one,
                self.steps,
                workers.configured_threads(),
                100.0 * self.least_share,
                SHARED_WINDOWS,
                WINDOW.as_millis()
            )
        })
    }

    fn adapt(&mut self, workers: &Workers, all: usize) {
        let now = Instant::now();
        match &self.state {
            State::One { until } => {
                if now >= *until {
                    workers.set_active(all);
                    self.state = State::All(None);
                } else {
                    self.steps_on_one += 1;
                }
            }
            State::All(None) => self.state = State::All(Some(sample(workers, now))),
            State::All(Some(start)) => {
                if now.duration_since(start.at) < WINDOW {
                    return;
                }
                let end = sample(workers, now);
                let share = least_share(start, &end);
                self.state = State::All(Some(end));
                if let Some(least) = self.judge(share) {
                    self.go_to_one(workers, now, least);
                }
            }
        }
    }

    /// Count a window in which the least share of a core a thread got was `share` (none:
    /// not judged); the least share of the windows when the core is found shared.
    fn judge(&mut self, share: Option<f64>) -> Option<f64> {
        match share {
            Some(share) if share < FREE_SHARE => {
                self.low = (self.low.0 + 1, self.low.1.min(share));
                (self.low.0 >= SHARED_WINDOWS).then(|| std::mem::replace(&mut self.low, (0, 1.0)).1)
            }
            Some(_) => {
                self.low = (0, 1.0);
                self.backoff = FIRST_BACKOFF;
                None
            }
            None => None,
        }
    }

    /// Switch to one thread for the backoff (from this step on).
    fn go_to_one(&mut self, workers: &Workers, now: Instant, share: f64) {
        workers.set_active(1);
        self.steps_on_one += 1;
        self.least_share = self.least_share.min(share);
        self.state = State::One {
            until: now + self.backoff,
        };
        self.backoff = (self.backoff * 2).min(LAST_BACKOFF);
    }
}

fn sample(workers: &Workers, at: Instant) -> Sample {
    Sample {
        at,
        caller: caller_cpu_time(),
        pool: workers.pool_cpu_times(),
        idle_exits: workers.idle_exits(),
    }
}

/// The smallest share of the wall time between `a` and `b` that one of the threads was on
/// a core: the calling thread's, and the pool threads' unless one of them went idle in
/// between; none when no clock could be read.
fn least_share(a: &Sample, b: &Sample) -> Option<f64> {
    let wall = b.at.duration_since(a.at).as_secs_f64();
    if wall <= 0.0 {
        return None;
    }
    let share =
        |a: Option<Duration>, b: Option<Duration>| Some(b?.saturating_sub(a?).as_secs_f64() / wall);
    let pool = (a.idle_exits == b.idle_exits)
        .then(|| a.pool.iter().zip(&b.pool).map(|(a, b)| share(*a, *b)))
        .into_iter()
        .flatten();
    std::iter::once(share(a.caller, b.caller))
        .chain(pool)
        .flatten()
        .reduce(f64::min)
}

/// The CPU time the calling thread got so far.
#[cfg(unix)]
fn caller_cpu_time() -> Option<Duration> {
    cpu_time(libc::CLOCK_THREAD_CPUTIME_ID)
}

#[cfg(not(unix))]
fn caller_cpu_time() -> Option<Duration> {
    None
}

/// The CPU time the calling thread got so far, or of the thread whose clock is `clock`.
#[cfg(unix)]
pub(super) fn cpu_time(clock: libc::clockid_t) -> Option<Duration> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid timespec to write; a bad clock id only makes the call fail
    let ok = unsafe { libc::clock_gettime(clock, &mut ts) } == 0;
    (ok && ts.tv_sec >= 0 && ts.tv_nsec >= 0)
        .then(|| Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32))
}

/// The CPU clock of the calling thread.
#[cfg(unix)]
pub(super) fn own_clock() -> Option<libc::clockid_t> {
    let mut clock: libc::clockid_t = 0;
    // SAFETY: pthread_self is the calling thread, alive during the call
    let ok = unsafe { libc::pthread_getcpuclockid(libc::pthread_self(), &mut clock) } == 0;
    ok.then_some(clock)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample `ms` after `base`: the calling thread's CPU time and the pool threads'
    /// (milliseconds), and the idle count.
    fn at(base: Instant, ms: u64, caller: Option<u64>, pool: &[Option<u64>], exits: u64) -> Sample {
        let cpu = |c: Option<u64>| c.map(Duration::from_millis);
        Sample {
            at: base + Duration::from_millis(ms),
            caller: cpu(caller),
            pool: pool.iter().map(|&c| cpu(c)).collect(),
            idle_exits: exits,
        }
    }

    #[test]
    fn the_least_share_is_the_thread_that_got_least_of_the_window() {
        let t = Instant::now();
        let a = at(t, 0, Some(0), &[Some(10), Some(50)], 3);
        let b = at(t, 100, Some(95), &[Some(110), Some(90)], 3);
        let share = least_share(&a, &b).unwrap();
        assert!((share - 0.4).abs() < 1e-9, "{share}");
        // the calling thread counts too
        let b = at(t, 100, Some(30), &[Some(110), Some(150)], 3);
        assert!((least_share(&a, &b).unwrap() - 0.3).abs() < 1e-9);
    }

    #[test]
    fn the_workers_are_not_judged_over_a_window_in_which_one_went_idle() {
        let t = Instant::now();
        let a = at(t, 0, Some(0), &[Some(0)], 3);
        let share = least_share(&a, &at(t, 100, Some(90), &[Some(10)], 4)).unwrap();
        assert!((share - 0.9).abs() < 1e-9, "{share}");
        assert_eq!(least_share(&a, &at(t, 100, None, &[Some(10)], 4)), None);
        // a clock that could not be read says nothing; the others still count
        let share = least_share(&a, &at(t, 100, Some(90), &[None], 3)).unwrap();
        assert!((share - 0.9).abs() < 1e-9, "{share}");
    }

    #[cfg(unix)]
    #[test]
    fn a_spinning_thread_gets_about_all_of_its_wall_time() {
        let clock = own_clock().expect("the thread's clock");
        let (c0, t0) = (cpu_time(clock).unwrap(), Instant::now());
        while t0.elapsed() < Duration::from_millis(30) {
            std::hint::spin_loop();
        }
        let cpu = cpu_time(clock).unwrap() - c0;
        // a test machine may be busy: only that the clock moves and stays below the wall
        assert!(cpu > Duration::ZERO && cpu <= t0.elapsed() + Duration::from_millis(5));
    }

    #[test]
    fn switching_between_one_and_two_threads_between_steps_changes_no_result() {
        use crate::contact_pass::tests::{packing_file, setup, FOUR_WALLS};
        let (dir, data) = packing_file("governor", 14, 5);
        let script = FOUR_WALLS.join("\n")
            + "\nfix g all gravity 9.81 vector 0 0 -1\nfix nve all nve/sphere\nrun 40\n";
        let state = |threads: usize, policy: ThreadPolicy| {
            let mut sim = setup(&data, "model hertz tangential history", "", threads);
            sim.thread_policy = policy;
            sim.command(&script).unwrap_or_else(|e| panic!("{e}"));
            let p = &sim.world.particles;
            assert!(
                sim.world.neighbor.list.pairs.len() > 4096,
                "a two-thread pass"
            );
            let vectors = [&p.x, &p.v, &p.omega, &p.f, &p.torque];
            let mut bits: Vec<u64> = vectors
                .iter()
                .flat_map(|c| c.iter().flatten().map(|v| v.to_bits()))
                .collect();
            bits.extend(
                p.extra
                    .iter()
                    .flat_map(|c| c.data.iter().map(|v| v.to_bits())),
            );
            bits.extend(sim.world.neighbor.list.history.iter().map(|v| v.to_bits()));
            bits
        };
        let one = state(1, ThreadPolicy::Adaptive);
        for every in [1, 3] {
            assert!(
                one == state(2, ThreadPolicy::Alternate(every)),
                "every {every} steps"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_core_is_shared_after_three_short_windows_in_a_row() {
        let w = Workers::new(2);
        let mut g = Governor::new(ThreadPolicy::Adaptive, &w);
        // a short window now and then is the host's
        assert_eq!(g.judge(Some(0.5)), None);
        assert_eq!(g.judge(Some(0.65)), None);
        assert_eq!(g.judge(Some(0.95)), None);
        assert_eq!(g.judge(Some(0.6)), None);
        // a window not judged neither counts nor breaks the row
        assert_eq!(g.judge(None), None);
        assert_eq!(g.judge(Some(0.3)), None);
        assert_eq!(g.judge(Some(0.69)), Some(0.3));
        // and the count starts again
        assert_eq!(g.judge(Some(0.5)), None);
    }

    #[test]
    fn the_stay_on_one_thread_doubles_while_the_cores_stay_busy() {
        let w = Workers::new(2);
        let mut g = Governor::new(ThreadPolicy::Adaptive, &w);
        let t = Instant::now();
        let stays: Vec<Duration> = (0..5)
            .map(|_| {
                g.go_to_one(&w, t, 0.5);
                assert_eq!(w.threads(), 1);
                let State::One { until } = g.state else {
                    panic!("on one thread")
                };
                until - t
            })
            .collect();
        let s = Duration::from_secs;
        assert_eq!(stays, [s(1), s(2), s(4), s(8), s(8)]);
        // a free window: the next stay is the first again
        g.judge(Some(0.99));
        g.go_to_one(&w, t, 0.5);
        assert!(matches!(g.state, State::One { until } if until - t == s(1)));
        assert!(g.report(&w).is_some_and(|r| r.contains("50 %")));
    }

    #[test]
    fn alternate_switches_between_one_and_all_threads() {
        let w = Workers::new(2);
        let mut g = Governor::new(ThreadPolicy::Alternate(2), &w);
        let seen: Vec<usize> = (0..8)
            .map(|_| {
                g.before_step(&w);
                w.threads()
            })
            .collect();
        assert_eq!(seen, [2, 1, 1, 2, 2, 1, 1, 2]);
        // a new run starts on all threads
        Governor::new(ThreadPolicy::Adaptive, &w);
        assert_eq!(w.threads(), 2);
    }
}
