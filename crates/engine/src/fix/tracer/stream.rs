//! `fix ID group property/atom/tracer/stream mark_step S n_tracer N insert_stream INS every
//! E|once`: marks, as they are inserted, `N` particles of `fix insert/stream INS` per
//! packet, as LIGGGHTS 3.8.0's `FixPropertyAtomTracerStream` does.
//!
//! * **Packets.** A packet is a mark step and a number of particles still to mark. The
//!   first is (`S`, `N`). With `every once` it is the only one, dropped when complete.
//!   With `every E`, at each insertion (step `t`, insertion period `P` of the stream),
//!   first the packets whose step lies before `t - P` or that are complete are dropped
//!   (an incomplete one with the warning "not all requested tracers could be marked"),
//!   then a packet (`s`, `N`) is added for each `s = S + kE` (`k` ≥ 1) with
//!   `t < s < t + P`.
//! * **Marking.** Right after each insertion, the particles just inserted (those of the
//!   fix group) whose release step (the step they reach the insertion face) is at least
//!   the first packet's step are sorted by release step (ties in insertion order, as
//!   LIGGGHTS's sort leaves a batch of up to 16 particles). Going through them, a particle
//!   whose release step is at least the current packet's step is marked and counts
//!   against that packet; once the packet is complete the next one is current (also
//!   when the particle was not marked).
//! * The scalar `f_ID` counts the marked particles, as for the region tracer.
//!
//! The insertion period `P` is the one the insertion fix planned at the set-up of the
//! run (`insertion::Registry::stream_period`).

use crate::error::{InputError, Result, Span};
use crate::fix::insert_stream::{RELEASE, RELEASE_WIDTH};
use crate::fix::FixHeader;
use crate::particles::PropId;
use crate::script::{Args, Word};
use crate::world::World;
use std::collections::VecDeque;

/// LIGGGHTS's `FIX_INSERT_STREAM_TINY`, added before the insertion step is rounded down.
const TINY: f64 = 1e-14;

/// The keywords of the stream style, as they are read.
#[derive(Default)]
pub struct Keywords {
    n_tracer: Option<i64>,
    insert_stream: Option<(String, Span)>,
    every: Option<i64>,
}

impl Keywords {
    /// Read keyword `k` (already taken) and its value if it is one of the stream style's;
    /// false for another keyword.
    pub fn parse(&mut self, w: &World, k: &Word, args: &mut Args) -> Result<bool> {
        match k.text.as_str() {
            "n_tracer" => {
                let n = args.i64("number of tracers after n_tracer")?;
                if n < 0 {
                    return Err(
                        args.error_last(format!("n_tracer must not be negative, found {n}"))
                    );
                }
                self.n_tracer = Some(n);
            }
            "insert_stream" => {
                let id = args.word("fix ID of an insert/stream after insert_stream")?;
                if !w.insertion.stream_fixes.contains(&id.text) {
                    return Err(InputError::at(
                        id.span.clone(),
                        format!(
                            "'{}' after insert_stream is not the ID of a fix insert/stream",
                            id.text
                        ),
                    ));
                }
                self.insert_stream = Some((id.text.clone(), id.span.clone()));
            }
            "every" => {
                let v = args.word("'once' or a number of steps after every")?;
                let e = if v.text == "once" {
                    0
                } else {
                    crate::script::cursor::parse_i64(v, "every")?
                };
                if e < 0 {
                    return Err(InputError::at(
                        v.span.clone(),
                        format!("every must be 'once' or a positive number of steps, found {e}"),
                    ));
                }
                self.every = Some(e);
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The stream marking, once the line is read (`end`: the end of the line, for
    /// missing keywords).
    pub fn finish(self, header: &FixHeader, mark_step: i64, end: Span) -> Result<Stream> {
        let missing = |kw: &str, what: &str| {
            InputError::at(
                end.clone(),
                format!("fix {} needs keyword '{kw}' ({what})", header.style),
            )
        };
        let (ins_id, ins_span) = self.insert_stream.ok_or_else(|| {
            missing(
                "insert_stream INS",
                "the fix insert/stream whose particles it marks",
            )
        })?;
        let n_per = self
            .n_tracer
            .ok_or_else(|| missing("n_tracer N", "how many particles to mark per packet"))?;
        let every = self
            .every
            .ok_or_else(|| missing("every E|once", "how often a new packet starts"))?;
        Ok(Stream {
            ins_id,
            ins_span,
            n_per,
            every,
            mark_step,
            packets: VecDeque::from([Packet {
                step: mark_step,
                left: n_per,
            }]),
            ins_every: None,
            release: None,
            batch: Vec::new(),
        })
    }
}

/// Particles still to mark from a step on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Packet {
    step: i64,
    left: i64,
}

/// The state of a stream tracer.
pub struct Stream {
    ins_id: String,
    ins_span: Span,
    n_per: i64,
    /// Steps between packets; 0 for `once`.
    every: i64,
    mark_step: i64,
    packets: VecDeque<Packet>,
    /// The insertion period of the stream, once known.
    ins_every: Option<i64>,
    release: Option<PropId>,
    /// The particles just inserted: release step, ID, index (kept to reuse its memory).
    batch: Vec<(i64, i64, usize)>,
}

impl Stream {
    /// Before a run: the insertion fix must still be there (and be the only one).
    pub fn init(&mut self, w: &mut World) -> Result<()> {
        let fixes = &w.insertion.stream_fixes;
        if !fixes.contains(&self.ins_id) {
            return Err(InputError::at(
                self.ins_span.clone(),
                format!(
                    "fix insert/stream {} no longer exists (it was unfixed)",
                    self.ins_id
                ),
            ));
        }
        if fixes.len() > 1 {
            return Err(InputError::at(
                self.ins_span.clone(),
                format!(
                    "fix property/atom/tracer/stream with more than one fix insert/stream ({}) is not supported yet by granroast: it could not tell whose particles were inserted",
                    fixes.join(", ")
                ),
            ));
        }
        self.release = w.particles.find(RELEASE);
        Ok(())
    }

    /// After the insertion fix's `pre_exchange`: mark the particles it just inserted
    /// (those of `group`) in column `col`; the number marked.
    pub fn mark_new(&mut self, w: &mut World, col: PropId, group: u32, id: &str) -> i64 {
        if let Some(p) = w.insertion.stream_period(&self.ins_id) {
            self.ins_every = Some(p);
        }
        let Some(release) = self.release else {
            return 0;
        };
        let step = w.step;
        let p = &w.particles;
        let rows = p.values(release);
        self.batch.clear();
        for i in 0..p.nlocal {
            let row = &rows[i * RELEASE_WIDTH..(i + 1) * RELEASE_WIDTH];
            if p.mask[i] & group == 0 || row[3].abs() < 1e-13 {
                continue;
            }
            if (row[3] + TINY) as i64 == step {
                self.batch.push((row[4] as i64, p.tag[i], i));
            }
        }
        if self.batch.is_empty() {
            return 0;
        }
        let ins_every = self.ins_every.unwrap_or(1);
        self.update_packets(step, ins_every, &mut w.warnings, id);
        let Some(first) = self.packets.front().map(|p| p.step) else {
            return 0;
        };
        self.batch.retain(|b| b.0 >= first);
        self.batch.sort_unstable_by_key(|b| (b.0, b.1));
        let marker = w.particles.values_mut(col);
        let mut marked = 0;
        let mut current = 0;
        for &(release_step, _, i) in &self.batch {
            let packet = &mut self.packets[current];
            if release_step >= packet.step {
                marked += 1;
                packet.left -= 1;
                marker[i] = 1.0;
            }
            if packet.left == 0 {
                current += 1;
            }
            if current == self.packets.len() {
                break;
            }
        }
        marked
    }

    /// Drop finished or stale packets and add the new ones (LIGGGHTS's
    /// `add_remove_packets`), at insertion step `ts` of a stream inserting every
    /// `ins_every` steps.
    fn update_packets(&mut self, ts: i64, ins_every: i64, warnings: &mut Vec<String>, id: &str) {
        if self.every == 0 {
            if self.packets.front().is_some_and(|p| p.left == 0) {
                self.packets.pop_front();
            }
            return;
        }
        while let Some(p) = self.packets.front().copied() {
            if p.step >= ts - ins_every && p.left != 0 {
                break;
            }
            if p.left > 0 {
                warnings.push(format!(
                    "fix {id} (property/atom/tracer/stream): not all requested tracers could be marked ({} of the packet from step {} left at step {ts})",
                    p.left, p.step
                ));
            }
            self.packets.pop_front();
        }
        // the packet steps mark_step + k every (k >= 1) in (ts, ts + ins_every), from the
        // first past ts on (in 128 bits: no step the script can give overflows)
        let (first, every) = (i128::from(self.mark_step), i128::from(self.every));
        let (ts, end) = (i128::from(ts), i128::from(ts) + i128::from(ins_every));
        let k = if ts >= first {
            (ts - first) / every + 1
        } else {
            1
        };
        let mut s = first + k * every;
        while s < end {
            let Ok(step) = i64::try_from(s) else { break };
            self.packets.push_back(Packet {
                step,
                left: self.n_per,
            });
            s += every;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stream(every: i64) -> Stream {
        Stream {
            ins_id: "ins".into(),
            ins_span: Span {
                file: "t".into(),
                line: 1,
                col: 1,
                len: 1,
                text: "x".into(),
            },
            n_per: 7,
            every,
            mark_step: 200,
            packets: VecDeque::from([Packet { step: 200, left: 7 }]),
            ins_every: None,
            release: None,
            batch: Vec::new(),
        }
    }

    #[test]
    fn packets_start_inside_the_next_insertion_period() {
        let mut s = stream(400);
        let mut warn = Vec::new();
        s.update_packets(286, 285, &mut warn, "t");
        assert_eq!(s.packets.len(), 1);
        s.update_packets(571, 285, &mut warn, "t");
        // 200 < 571 - 285: dropped with a warning (7 left); 600 lies in (571, 856)
        assert_eq!(warn.len(), 1);
        assert_eq!(s.packets.iter().map(|p| p.step).collect::<Vec<_>>(), [600]);
        s.update_packets(856, 285, &mut warn, "t");
        assert_eq!(warn.len(), 1);
        assert_eq!(
            s.packets.iter().map(|p| p.step).collect::<Vec<_>>(),
            [600, 1000]
        );
    }

    #[test]
    fn once_drops_its_packet_when_complete() {
        let mut s = stream(0);
        s.packets[0].left = 0;
        s.update_packets(10, 5, &mut Vec::new(), "t");
        assert!(s.packets.is_empty());
    }
}
