//! Handing one task to a warm worker thread, for runs on two threads.
//!
//! A rayon scope costs about 4.4 us per call in this VM over the work itself
//! (`rayon::join` the same), while a cache line goes from one vCPU to the
//! other and back in 0.31 us; a two-thread step makes about 7 calls. So with
//! two threads the second task goes through a slot instead:
//!
//! * the caller writes the task into the slot and marks it `POSTED`, makes
//!   sure a server is polling the slot (a job on the rayon pool's one worker,
//!   started when none is), and runs the first task itself;
//! * the server takes a posted task with a compare-and-swap (`POSTED` to
//!   `TAKEN`), runs it and marks the slot `DONE`;
//! * the caller, after its own task, takes the task back (`POSTED` to
//!   `EMPTY`) if nobody took it and runs it itself, or waits for `DONE`.
//!
//! A posted task always has a server: one that stops polling (after
//! [`super::KEEP_WARM`] without work) first looks at the slot once more, in a
//! handshake with the caller's check of `serving`, so the two tasks of a call
//! always run at the same time (tasks that wait for each other at a
//! [`super::SpinBarrier`] need that). The caller always either gets the task back or waits for it
//! to finish, so the task never outlives the call that borrows the caller's
//! data. A panic in either task is caught and raised again in the caller once
//! the other task has finished (tasks that wait for each other use a
//! [`super::SpinBarrier`], which a panicking task breaks).

use std::cell::UnsafeCell;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicU8, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Tests: a pause of the exiting server between its last look at the slot and its
/// `serving` store (widens the window a post can fall into), in microseconds.
#[cfg(test)]
pub(super) static EXIT_PAUSE_US: std::sync::atomic::AtomicU64 =
    std::sync::atomic::AtomicU64::new(0);

/// Servers started so far, by all slots (see [`super::worker_starts`]).
pub(super) static SERVER_STARTS: std::sync::atomic::AtomicU64 =
    std::sync::atomic::AtomicU64::new(0);

const EMPTY: u8 = 0;
const POSTED: u8 = 1;
const TAKEN: u8 = 2;
const DONE: u8 = 3;

/// A posted task, type-erased: `run(data)` runs it.
#[derive(Clone, Copy)]
struct TaskRef {
    run: unsafe fn(*const ()),
    data: *const (),
}

/// The slot one caller and one server share.
///
/// On two cache lines of its own: the idle server reads `state` over and over, and a
/// line shared with data the caller writes would go back and forth between the cores.
#[repr(align(128))]
pub(super) struct Handoff {
    state: AtomicU8,
    /// Written by the caller while it owns the slot and before `POSTED`; read by the
    /// server only after it took the task (`TAKEN`).
    task: UnsafeCell<Option<TaskRef>>,
    /// A caller is using the slot (a second caller at the same time goes the other way).
    in_use: AtomicBool,
    /// A server is polling the slot.
    serving: AtomicBool,
    /// The server's task panicked.
    panicked: AtomicBool,
    /// How many times a pool thread of these workers stopped polling and went idle (the
    /// server here, and the keep-warm loops of calls on more threads; see
    /// [`super::governor`]).
    idle_exits: AtomicU64,
}

const _: () = assert!(std::mem::align_of::<Handoff>() >= 128);

// SAFETY: `task` is only touched by the thread that owns the current state of the slot:
// the caller writes it while it holds `in_use` and before it publishes `POSTED`
// (release), the server reads it after its acquire compare-and-swap to `TAKEN`.
unsafe impl Sync for Handoff {}
unsafe impl Send for Handoff {}

/// The caller's side of a posted task: the task value and the job to run it with.
struct Pending<'a, T, F> {
    task: UnsafeCell<Option<T>>,
    job: &'a F,
}

/// Run the pending task at `data` (a `Pending<T, F>`).
///
/// # Safety
///
/// `data` must point to a live `Pending<T, F>` whose task nobody else runs.
unsafe fn run_pending<T, F: Fn(T)>(data: *const ()) {
    let p = &*(data as *const Pending<'_, T, F>);
    if let Some(t) = (*p.task.get()).take() {
        (p.job)(t);
    }
}

impl Handoff {
    pub fn new() -> Self {
        Handoff {
            state: AtomicU8::new(EMPTY),
            task: UnsafeCell::new(None),
            in_use: AtomicBool::new(false),
            serving: AtomicBool::new(false),
            panicked: AtomicBool::new(false),
            idle_exits: AtomicU64::new(0),
        }
    }

    /// Run `job(first)` here and `job(second)` on the pool's worker (or here, when no
    /// worker takes it in time); return when both are done. Gives the tasks back when
    /// another call is using the slot.
    pub fn run_two<T: Send, F: Fn(T) + Sync>(
        self: &Arc<Self>,
        pool: &rayon::ThreadPool,
        first: T,
        second: T,
        job: &F,
    ) -> Result<(), (T, T)> {
        if self.in_use.swap(true, Ordering::Acquire) {
            return Err((first, second));
        }
        let pending = Pending {
            task: UnsafeCell::new(Some(second)),
            job,
        };
        let data = &pending as *const Pending<'_, T, F> as *const ();
        // SAFETY: this call owns the slot (`in_use`), and the state is EMPTY: nobody reads
        // `task` until it is published as POSTED below
        unsafe {
            *self.task.get() = Some(TaskRef {
                run: run_pending::<T, F>,
                data,
            });
        }
        // SeqCst with the server's exit below (a Dekker handshake): either this swap sees
        // the exiting server's `false` and starts a new server, or that server sees POSTED
        // and goes on serving. A posted task always has a server: tasks that wait for each
        // other (at a SpinBarrier) need both to run at once, so taking the task
        // back after the first one is not enough for them.
        self.state.store(POSTED, Ordering::SeqCst);
        if !self.serving.swap(true, Ordering::SeqCst) {
            let me = Arc::clone(self);
            SERVER_STARTS.fetch_add(1, Ordering::Relaxed);
            pool.spawn(move || me.serve());
        }
        let mine = catch_unwind(AssertUnwindSafe(|| job(first)));
        let theirs = if self
            .state
            .compare_exchange(POSTED, EMPTY, Ordering::AcqRel, Ordering::Acquire)
            .is_ok()
        {
            // nobody took it: run it here
            // SAFETY: the task was taken back, so this thread is the only one to run it,
            // and `pending` lives until the end of this call
            catch_unwind(AssertUnwindSafe(|| unsafe { run_pending::<T, F>(data) })).is_err()
        } else {
            let mut spins = 0u32;
            while self.state.load(Ordering::Acquire) != DONE {
                super::spin(&mut spins);
            }
            self.state.store(EMPTY, Ordering::Relaxed);
            self.panicked.swap(false, Ordering::Relaxed)
        };
        // SAFETY: the slot is EMPTY and still owned by this call
        unsafe {
            *self.task.get() = None;
        }
        self.in_use.store(false, Ordering::Release);
        if let Err(e) = mine {
            resume_unwind(e);
        }
        if theirs {
            panic!("a task on the worker thread panicked");
        }
        Ok(())
    }

    /// Count a pool thread's going idle.
    pub fn went_idle(&self) {
        self.idle_exits.fetch_add(1, Ordering::Relaxed);
    }

    /// How many times a pool thread went idle so far.
    pub fn idle_exits(&self) -> u64 {
        self.idle_exits.load(Ordering::Relaxed)
    }

    /// The server: take and run posted tasks until none came for [`super::KEEP_WARM`].
    fn serve(&self) {
        let mut idle = Instant::now();
        let mut spins = 0u32;
        loop {
            if self.state.load(Ordering::Relaxed) == POSTED
                && self
                    .state
                    .compare_exchange(POSTED, TAKEN, Ordering::Acquire, Ordering::Relaxed)
                    .is_ok()
            {
                // SAFETY: the caller wrote the task before publishing POSTED, and waits
                // (it cannot take the task back once it is TAKEN) until DONE below
                let task = unsafe { *self.task.get() };
                if let Some(t) = task {
                    // SAFETY: `t` points to the caller's `Pending`, alive until DONE
                    let r = catch_unwind(AssertUnwindSafe(|| unsafe { (t.run)(t.data) }));
                    if r.is_err() {
                        self.panicked.store(true, Ordering::Relaxed);
                    }
                }
                self.state.store(DONE, Ordering::Release);
                idle = Instant::now();
                continue;
            }
            std::hint::spin_loop();
            spins = spins.wrapping_add(1);
            if spins.is_multiple_of(1024) && idle.elapsed() > super::KEEP_WARM {
                #[cfg(test)]
                std::thread::sleep(std::time::Duration::from_micros(
                    EXIT_PAUSE_US.load(Ordering::Relaxed),
                ));
                self.serving.store(false, Ordering::SeqCst);
                // a task posted before the caller could see `false` is still served here
                // (unless that caller started a new server: then this one leaves it)
                if self.state.load(Ordering::SeqCst) == POSTED
                    && !self.serving.swap(true, Ordering::SeqCst)
                {
                    idle = Instant::now();
                    continue;
                }
                self.went_idle();
                return;
            }
        }
    }
}
