//! `replicate nx ny nz offset ox oy oz [shift sx sy sz]`: copies of the particles side by
//! side in a box `nx x ny x nz` times as large.
//!
//! As LIGGGHTS 3.8.0 (`src/replicate.cpp`, which differs from LAMMPS' command of the same
//! name), on the box `[lo, hi]` with lengths `L = hi - lo` and `N` particles:
//!
//! * the new box is `lo' = lo + s`, `hi' = lo' + n L` per dimension (`s` the shift);
//! * every particle first moves by the shift, `x += s`;
//! * copy `(i, j, k)`, for `i < nx`, `j < ny`, `k < nz` with `k` counting fastest, is
//!   block number `b = (i ny + j) nz + k`; block 0 is the particles themselves. Block
//!   `b > 0` appends a copy of every particle, in storage order, at
//!   `x + (i ox, j oy, k oz)` (`x` shifted), with the ID `tag + b N`; every other value
//!   is the original's: type, groups, radius, mass, density, velocity, angular velocity,
//!   image flags (not changed: a copy is not wrapped into the box) and every
//!   per-particle column of the fixes (`fix property/atom` values, the wall contact
//!   history of `fix wall/gran` primitive walls, temperatures).
//!
//! The offsets need not be the box lengths (LIGGGHTS does not look), nor need the copies
//! lie inside the new box: the next run's set-up wraps them into periodic dimensions and
//! loses them beyond fixed faces, as it does any particle.
//!
//! Pair contacts: LIGGGHTS copies each particle's contact history (kept per particle,
//! under its partners' IDs) with it, to copies whose partners have other IDs; granroast
//! keeps the history by pairs of IDs. The two agree when no pair has history yet, so
//! `replicate` refuses to run while pair contacts hold history (after a run with
//! `tangential history`): replicate before the run, or write the bed with `write_data`
//! and read it back after `clear`.

use crate::error::{InputError, Result};
use crate::script::Args;
use crate::simulation::Simulation;

/// `replicate nx ny nz offset ox oy oz [shift sx sy sz]`.
pub fn replicate(sim: &mut Simulation, args: &mut Args) -> Result<()> {
    super::require_box(sim, args, "replicate")?;
    let command = args.line().words[0].span.clone();
    let counts = [
        args.positive("replication count nx")?,
        args.positive("replication count ny")?,
        args.positive("replication count nz")?,
    ];
    let b = sim.world.domain.bounds.clone().expect("box checked");
    let lengths: [f64; 3] = std::array::from_fn(|d| b.hi[d] - b.lo[d]);
    let lengths_text = lengths.map(crate::simulation::fmt_g6).join(" ");
    let expected_offset = format!(
        "the keyword offset and the distances ox oy oz between copies (LIGGGHTS 3.8.0 requires them; the box lengths are {lengths_text})"
    );
    match args.peek() {
        Some(w) if w.text == "offset" => {
            args.word("offset")?;
        }
        Some(w) => {
            return Err(InputError::at(
                w.span.clone(),
                format!("expected {expected_offset}, found '{}'", w.text),
            ))
        }
        None => {
            return Err(args.error_next(format!("missing argument: expected {expected_offset}")))
        }
    }
    let offset = [
        args.f64("x offset ox")?,
        args.f64("y offset oy")?,
        args.f64("z offset oz")?,
    ];
    let mut shift = [0.0; 3];
    if !args.is_done() {
        args.choice("replicate keyword", &["shift"])?;
        shift = [
            args.f64("x shift sx")?,
            args.f64("y shift sy")?,
            args.f64("z shift sz")?,
        ];
    }
    args.finish()?;

    if let Some(msg) = history_problem(sim) {
        return Err(InputError::at(command, msg));
    }
    let p = &sim.world.particles;
    let n0 = p.nlocal;
    let blocks = counts
        .iter()
        .try_fold(1usize, |a, &c| a.checked_mul(c))
        .unwrap_or(usize::MAX);
    let total = n0.saturating_mul(blocks);
    if let Some(msg) = crate::particles::capacity_error(total) {
        return Err(InputError::at(command, msg));
    }
    if let Some(msg) = id_collision(&p.tag[..n0], blocks) {
        return Err(InputError::at(command, msg));
    }
    if (0..3).any(|d| counts[d] > 1 && !sim.world.domain.periodic(d)) {
        sim.log.warn("Replicating in a non-periodic dimension");
    }

    // the new box
    let old_line = crate::domain::box_line(&b);
    let mut nb = b.clone();
    for d in 0..3 {
        nb.lo[d] += shift[d];
        nb.hi[d] = nb.lo[d] + counts[d] as f64 * lengths[d];
    }
    let new_line = crate::domain::box_line(&nb);
    sim.world.domain.bounds = Some(nb.clone());
    sim.world.domain.initial = Some(nb);

    let w = &mut sim.world;
    let p = &mut w.particles;
    p.clear_ghosts();
    for x in &mut p.x[..n0] {
        for d in 0..3 {
            x[d] += shift[d];
        }
    }
    let mut block = 0i64;
    // without particles there is nothing to copy (and the loops could be very long)
    let counts = if n0 == 0 { [0; 3] } else { counts };
    for i in 0..counts[0] {
        for j in 0..counts[1] {
            for k in 0..counts[2] {
                if block > 0 {
                    append_copies(p, n0, [i, j, k], offset, block * n0 as i64);
                }
                block += 1;
            }
        }
    }
    w.neighbor.force_rebuild = true;
    w.swept = None;
    for f in sim.fixes.iter_mut() {
        f.particles_changed(&mut sim.world);
    }
    sim.log.line("Replicating atoms ...");
    sim.log.line(&format!("  old: {old_line}"));
    sim.log.line(&format!("  new: {new_line}"));
    sim.log
        .line(&format!("  {} atoms", sim.world.particles.nlocal));
    Ok(())
}

/// Append a copy of each of the first `n0` particles (owned, no ghosts), moved by
/// `(i ox, j oy, k oz)` for `cell = [i, j, k]`, with its ID raised by `id_offset`.
///
/// [`crate::particles::Particles::push_ghost`] copies every column of a particle (and
/// every fix column) and moves it, `x + shift` as LIGGGHTS' `x += i ox` does; the copies
/// are then made owned particles.
fn append_copies(
    p: &mut crate::particles::Particles,
    n0: usize,
    cell: [usize; 3],
    offset: [f64; 3],
    id_offset: i64,
) {
    debug_assert_eq!(p.nghost(), 0);
    let shift: [f64; 3] = std::array::from_fn(|d| cell[d] as f64 * offset[d]);
    let first = p.len();
    for l in 0..n0 {
        p.push_ghost(l, shift);
    }
    for t in &mut p.tag[first..] {
        *t += id_offset;
    }
    p.nlocal = p.len();
    p.ghost_owner.clear();
    p.ghost_shift.clear();
}

/// Why pair contact history stops `replicate`: some pair holds a value that is not zero
/// (see the module notes).
fn history_problem(sim: &Simulation) -> Option<String> {
    let list = &sim.world.neighbor.list;
    let touching = list
        .history
        .chunks(list.hist_len.max(1))
        .filter(|h| h.iter().any(|&v| v != 0.0))
        .count();
    (touching > 0).then(|| {
        format!(
            "replicate while {touching} pair contact(s) hold tangential history is not supported yet by granroast (LIGGGHTS copies each particle's history under its partners' old IDs): replicate before the first run, or write_data, clear and read_data the bed first"
        )
    })
}

/// The error when the IDs of the copies (`tag + b N` for block `b`, as LIGGGHTS gives
/// them) would repeat an ID, possible when the `N` IDs are not consecutive (after
/// `delete_atoms ... compress no`), or go beyond `i64`.
fn id_collision(tags: &[i64], blocks: usize) -> Option<String> {
    let n = tags.len() as i64;
    let max = tags.iter().copied().max()?;
    let min = tags.iter().copied().min()?;
    let last = (blocks as i64 - 1)
        .checked_mul(n)
        .and_then(|o| max.checked_add(o));
    if last.is_none() {
        return Some(format!(
            "replicate would give IDs beyond {}: the largest ID is {max}, and copy b of the {n} particles gets ID + b*{n}",
            i64::MAX
        ));
    }
    if blocks <= 1 || max - min < n {
        // the IDs of block b lie in [min + b N, max + b N], apart from the others
        return None;
    }
    let mut seen = std::collections::HashSet::with_capacity(tags.len() * blocks);
    for b in 0..blocks as i64 {
        for &t in tags {
            let id = t + b * n;
            if !seen.insert(id) {
                return Some(format!(
                    "replicate would give two particles the ID {id}: LIGGGHTS numbers copy b of the {n} particles tag + b*{n}, which repeats IDs unless they are {n} consecutive numbers (they run from {min} to {max}); renumber them first (delete_atoms ... compress yes)"
                ));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::id_collision;

    #[test]
    fn copies_of_dense_ids_never_collide_and_of_gapped_ones_may() {
        assert_eq!(id_collision(&[1, 2, 3], 4), None);
        assert_eq!(id_collision(&[5, 6, 7], 4), None);
        assert_eq!(id_collision(&[1, 5], 1), None);
        // {1, 5} + 2 = {3, 7}; + 4 = {5, 9}: 5 again
        let msg = id_collision(&[1, 5], 3).expect("a collision");
        assert!(msg.contains("the ID 5"), "{msg}");
        // {1, 4} + 2 = {3, 6}: no repeat with two blocks
        assert_eq!(id_collision(&[1, 4], 2), None);
    }
}
