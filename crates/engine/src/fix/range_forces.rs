//! The `post_force` fixes computed in the contact pass's own tasks.
//!
//! With T threads the contact pass cuts the particles into T index ranges, and
//! the thread of a range adds every pair's contribution to the range's
//! particles itself (see `contact_pass::partition`): when its task ends, the
//! range's pair forces, torques and heat flows are complete. Gravity
//! (`f += m g`) and the primitive walls (each particle's contacts with each
//! wall, `fix::wall_gran`) then need nothing but the range's own values, so
//! when they are all the step's `post_force` fixes, each thread goes on, in
//! the same task, to add its range's weights and wall contacts in the fixes'
//! definition order. Every particle receives the same additions in the same
//! order as from the separate calls, on any number of threads (the same bits):
//! one call on the workers a step instead of three (the gravity's, the walls'
//! and the pass's), no wait for the slower thread between them, each range's
//! forces still in its core's cache, and the walls' time counted in the pass's
//! balance of the threads.
//!
//! Used when nothing else comes between the pass and those fixes: no ghost
//! particles (their forces would first be added to their owners,
//! `Particles::reverse`) and no `store_contact_data` (each contact area is
//! divided by the contact count after the pass); the walls of a run's set-up
//! and every other case call the fixes one by one (`run::post_force`).

use super::wall_gran::{PerWall, WallCall, WallGran, WallRange};
use super::{Fix, Hooks};
use crate::contact_pass::RangeSums;
use crate::heat::Conduction;
use crate::parallel::PerThread;
use crate::particles::Particles;
use crate::world::World;
use smallvec::SmallVec;

/// The fixes in the order they add to the forces (a bed has gravity and one run of walls;
/// more spill to the heap). Kept small: a step's tasks are made on the stack and stay in
/// place, each thread is handed its own by reference.
type Steps<T> = SmallVec<[T; 2]>;

/// One fix, or a run of walls that follow each other, of the plan (the walls' variant
/// is the larger by far: a box would be an allocation every step).
#[allow(clippy::large_enum_variant)]
enum Step<'f> {
    /// Gravity: the group bit and the acceleration.
    Weight(u32, [f64; 3]),
    Walls(WallCall<'f>),
}

/// The step's `post_force` fixes, ready to run in the contact pass's tasks.
pub(crate) struct RangeForces<'f> {
    steps: Steps<Step<'f>>,
}

impl<'f> RangeForces<'f> {
    /// The plan for this step's `post_force` fixes, when every one of them is gravity or
    /// a primitive wall and the pass may be followed by them in its tasks (see the module
    /// notes); None otherwise. The walls' columns are taken out of the particle store
    /// until [`RangeForces::put_back`].
    pub fn plan(fixes: &'f mut [Box<dyn Fix>], w: &mut World) -> Option<Self> {
        let post_force = |f: &dyn Fix| f.hooks().has(Hooks::POST_FORCE);
        let fusable = fixes
            .iter_mut()
            .filter(|f| post_force(f.as_ref()))
            .all(|f| {
                let gravity = f.as_gravity().is_some();
                gravity || f.as_wall_gran().is_some()
            });
        let pair = w.pair.as_ref().is_some_and(|p| p.material.is_some());
        let contact_data = w
            .conduction
            .as_ref()
            .is_some_and(|c| c.contact_data.is_some());
        if !fusable || !pair || contact_data || w.particles.nghost() > 0 {
            return None;
        }
        let mut steps = Steps::new();
        let mut walls: PerWall<&'f mut WallGran> = PerWall::new();
        for fix in fixes.iter_mut().filter(|f| post_force(f.as_ref())) {
            let weight = fix.as_gravity().map(|g| g.group_and_acceleration());
            match weight {
                Some((group, acc)) => {
                    push_walls(&mut steps, &mut walls, w);
                    steps.push(Step::Weight(group, acc));
                }
                None => walls.extend(fix.as_wall_gran()),
            }
        }
        push_walls(&mut steps, &mut walls, w);
        Some(RangeForces { steps })
    }

    /// One task per particle range of `bounds` (from 0 to all particles, which are the
    /// owned ones), pushed to `tasks`, for the particles `p` (whose forces and torques the
    /// pass holds), time step `dt` and the run's conduction model.
    pub fn tasks<'s>(
        &'s mut self,
        p: &'s Particles,
        dt: f64,
        conduction: Option<&'s Conduction>,
        bounds: &[usize],
        tasks: &mut PerThread<RangeTask<'s>>,
    ) {
        tasks.clear();
        tasks.extend(bounds.windows(2).map(|r| RangeTask {
            steps: Steps::new(),
            mask: &p.mask[r[0]..r[1]],
            rmass: &p.rmass[r[0]..r[1]],
        }));
        for step in self.steps.iter_mut() {
            match step {
                Step::Weight(group, acc) => {
                    for t in tasks.iter_mut() {
                        t.steps.push(TaskStep::Weight(*group, *acc));
                    }
                }
                Step::Walls(call) => call.ranges(p, dt, conduction, bounds, |t, r| {
                    tasks[t].steps.push(TaskStep::Walls(r))
                }),
            }
        }
    }

    /// Give the walls and the particle store back what the walls took.
    pub fn put_back(self, w: &mut World) {
        for step in self.steps {
            if let Step::Walls(call) = step {
                call.put_back(w);
            }
        }
    }
}

/// End a run of walls: one call for them in the plan.
fn push_walls<'f>(
    steps: &mut Steps<Step<'f>>,
    walls: &mut PerWall<&'f mut WallGran>,
    w: &mut World,
) {
    if let Some(call) = WallCall::take(walls.drain(..), w, true) {
        steps.push(Step::Walls(call));
    }
}

/// One fix's share of one range (unboxed, as [`Step`]).
#[allow(clippy::large_enum_variant)]
enum TaskStep<'s> {
    Weight(u32, [f64; 3]),
    Walls(WallRange<'s>),
}

/// The fixes' work on one particle range, in their order.
pub(crate) struct RangeTask<'s> {
    steps: Steps<TaskStep<'s>>,
    /// The range's masks and masses.
    mask: &'s [u32],
    rmass: &'s [f64],
}

impl RangeTask<'_> {
    /// Add the fixes' forces, torques and heat to the range's sums `s`.
    pub fn run(&mut self, s: &mut RangeSums<'_>) {
        for step in self.steps.drain(..) {
            match step {
                TaskStep::Weight(group, acc) => {
                    super::gravity::add_weight(group, acc, s.f, self.mask, self.rmass)
                }
                TaskStep::Walls(mut r) => r.run(s),
            }
        }
    }
}
