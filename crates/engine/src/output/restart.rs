//! Restart files: `write_restart FILE` and `read_restart FILE`.
//!
//! A restart file holds what a continued run needs and a script does not
//! say again: the box and its boundaries, the step and time, the groups, every
//! particle with all its columns (including those registered by fixes:
//! `Temp`, `heatSource`, `roastDegree`, wall contact histories), the contact
//! history of the particle pairs (keyed by atom IDs), and the state fixes keep
//! between steps (e.g. the energy bookkeeping of `fix heat/gran/roasting`).
//! As in LIGGGHTS, the script that reads it defines the materials, pair
//! style, fixes, computes and outputs again; a fix with the same ID and style
//! picks up its saved state and its columns.
//!
//! The format is little-endian binary: the magic line
//! `granroast restart 2\n`, then length-prefixed records, then the CRC-32
//! (IEEE, `crc32fast`) of everything before it, so a file changed or cut after
//! it was written is refused before anything is read from it. Version 1 files
//! (the same records, no checksum) are still read. It is specific to granroast
//! (LIGGGHTS restart files cannot be read).

use crate::domain::{BoxBounds, Face};
use crate::particles::{Column, PropSpec};
use crate::simulation::Simulation;
use std::collections::HashMap;

/// The magic line of the files written now (version 2: with the checksum).
const MAGIC: &[u8] = b"granroast restart 2\n";
/// The magic line of version 1 (no checksum), still read.
const MAGIC_V1: &[u8] = b"granroast restart 1\n";
/// Bytes of the trailing checksum.
const CHECKSUM_LEN: usize = 4;

/// Saved fix states by (fix ID, style), waiting for the fix to be defined again.
pub type FixStates = HashMap<(String, String), Vec<f64>>;

struct Writer(Vec<u8>);

impl Writer {
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i64(&mut self, v: i64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.0.extend_from_slice(s.as_bytes());
    }
    fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        for x in v {
            self.f64(*x);
        }
    }
}

struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

type R<T> = std::result::Result<T, String>;

impl Reader<'_> {
    fn take(&mut self, n: usize) -> R<&[u8]> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.data.len())
            .ok_or("the file is truncated")?;
        let s = &self.data[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn u64(&mut self) -> R<u64> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn len(&mut self, what: &str) -> R<usize> {
        let n = self.u64()?;
        if n > (self.data.len() - self.pos) as u64 {
            return Err(format!("the file is damaged: impossible {what} count {n}"));
        }
        Ok(n as usize)
    }
    fn i64(&mut self) -> R<i64> {
        Ok(i64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> R<f64> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn str(&mut self) -> R<String> {
        let n = self.len("string")?;
        String::from_utf8(self.take(n)?.to_vec())
            .map_err(|_| "the file is damaged: bad text".to_string())
    }
    fn f64s(&mut self) -> R<Vec<f64>> {
        let n = self.len("value")?;
        (0..n).map(|_| self.f64()).collect()
    }
}

fn face_code(f: Face) -> u64 {
    match f {
        Face::Periodic => 0,
        Face::Fixed => 1,
        Face::Shrink => 2,
        Face::ShrinkMin => 3,
    }
}

fn face_of(c: u64) -> R<Face> {
    Ok(match c {
        0 => Face::Periodic,
        1 => Face::Fixed,
        2 => Face::Shrink,
        3 => Face::ShrinkMin,
        _ => return Err("the file is damaged: bad boundary code".into()),
    })
}

/// The bytes of a restart file for the current state (ghosts are not written).
pub fn write(sim: &Simulation) -> R<Vec<u8>> {
    let w = &sim.world;
    let b = w
        .domain
        .bounds
        .as_ref()
        .ok_or("write_restart before the simulation box exists")?;
    let init = w.domain.initial.as_ref().unwrap_or(b);
    let mut o = Writer(MAGIC.to_vec());
    o.u64(matches!(w.units, crate::world::Units::Cgs) as u64);
    for bb in [b, init] {
        for d in 0..3 {
            o.f64(bb.lo[d]);
            o.f64(bb.hi[d]);
        }
    }
    for d in 0..3 {
        for s in 0..2 {
            o.u64(face_code(w.domain.faces[d][s]));
        }
    }
    o.u64(w.domain.ntypes as u64);
    o.i64(w.step);
    o.f64(w.time());
    o.f64(w.dt);
    let names = w.groups.by_bit();
    o.u64(names.len() as u64);
    for n in names {
        o.str(n.as_deref().unwrap_or(""));
    }
    let p = &w.particles;
    let n = p.nlocal;
    o.u64(n as u64);
    for i in 0..n {
        o.i64(p.tag[i]);
        o.u64(p.kind[i] as u64);
        o.u64(p.mask[i] as u64);
        for v in [p.x[i], p.v[i], p.omega[i]] {
            for x in v {
                o.f64(x);
            }
        }
        o.f64(p.radius[i]);
        o.f64(p.rmass[i]);
        o.f64(p.density[i]);
        for d in 0..3 {
            o.i64(p.image[i][d] as i64);
        }
    }
    o.u64(p.extra.len() as u64);
    for c in &p.extra {
        o.str(&c.spec.name);
        o.u64(c.spec.width as u64);
        o.f64(c.spec.default);
        o.u64(c.spec.forward as u64);
        o.u64(c.spec.reverse as u64);
        o.f64s(&c.data[..n * c.spec.width]);
    }
    let list = &w.neighbor.list;
    o.u64(list.hist_len as u64);
    o.u64(list.ids.len() as u64);
    for (k, ids) in list.ids.iter().enumerate() {
        o.i64(ids[0]);
        o.i64(ids[1]);
        o.f64s(&list.history[k * list.hist_len..(k + 1) * list.hist_len]);
    }
    let states: Vec<_> = sim
        .fixes
        .iter()
        .filter_map(|f| {
            f.restart_state(&sim.world)
                .map(|s| (f.header().id.clone(), f.header().style.clone(), s))
        })
        .collect();
    o.u64(states.len() as u64);
    for (id, style, s) in states {
        o.str(&id);
        o.str(&style);
        o.f64s(&s);
    }
    let crc = crc32fast::hash(&o.0);
    o.0.extend_from_slice(&crc.to_le_bytes());
    Ok(o.0)
}

/// The records of a restart file: after the magic line of version 2, the bytes
/// before the checksum, if it matches; of version 1, all of them.
fn records(data: &[u8]) -> R<&[u8]> {
    if data.starts_with(MAGIC_V1) {
        return Ok(&data[MAGIC_V1.len()..]);
    }
    if !data.starts_with(MAGIC) {
        // a later format says which it is
        let head = &data[..data.len().min(64)];
        if let Some(rest) = head.strip_prefix(&MAGIC[..MAGIC.len() - 2]) {
            let version: String = String::from_utf8_lossy(rest)
                .chars()
                .take_while(|c| !c.is_whitespace())
                .collect();
            return Err(format!(
                "restart format version {version} is not one this granroast reads (it reads versions 1 and 2)"
            ));
        }
        return Err("not a granroast restart file (LIGGGHTS restart files cannot be read)".into());
    }
    let Some(body_len) = data
        .len()
        .checked_sub(CHECKSUM_LEN)
        .filter(|&n| n >= MAGIC.len())
    else {
        return Err("the file is truncated".into());
    };
    let (body, sum) = data.split_at(body_len);
    let stored = u32::from_le_bytes(sum.try_into().expect("4 bytes"));
    let crc = crc32fast::hash(body);
    if crc != stored {
        return Err(format!(
            "the file is damaged: its checksum is {crc:08x}, the file says {stored:08x} \
             (it was changed, cut or lengthened after it was written)"
        ));
    }
    Ok(&body[MAGIC.len()..])
}

/// Restore the state of a restart file into a simulation that has no box yet.
pub fn read(sim: &mut Simulation, data: &[u8]) -> R<usize> {
    let data = records(data)?;
    let mut r = Reader { data, pos: 0 };
    let cgs = r.u64()? == 1;
    let mut boxes = Vec::new();
    for _ in 0..2 {
        let mut b = BoxBounds {
            lo: [0.0; 3],
            hi: [0.0; 3],
        };
        for d in 0..3 {
            b.lo[d] = r.f64()?;
            b.hi[d] = r.f64()?;
            if !(b.lo[d].is_finite() && b.hi[d].is_finite() && b.lo[d] < b.hi[d]) {
                return Err(format!(
                    "the file is damaged: box bounds {:?} to {:?} along {}",
                    b.lo[d],
                    b.hi[d],
                    ["x", "y", "z"][d]
                ));
            }
        }
        boxes.push(b);
    }
    let mut faces = [[Face::Periodic; 2]; 3];
    for f in faces.iter_mut() {
        for s in f.iter_mut() {
            *s = face_of(r.u64()?)?;
        }
    }
    let ntypes = r.u64()?;
    if ntypes == 0 || ntypes > crate::commands::MAX_TYPES as u64 {
        return Err(format!(
            "the file is damaged: impossible number of atom types {ntypes}"
        ));
    }
    let ntypes = ntypes as usize;
    let step = r.i64()?;
    let time = r.f64()?;
    let dt = r.f64()?;
    if step < 0 || !time.is_finite() || !(dt.is_finite() && dt > 0.0) {
        return Err(format!(
            "the file is damaged: step {step}, time {time}, time step {dt}"
        ));
    }
    let ngroups = r.len("group")?;
    let mut names = Vec::new();
    for _ in 0..ngroups {
        let s = r.str()?;
        names.push((!s.is_empty()).then_some(s));
    }
    let n = r.len("particle")?;
    let w = &mut sim.world;
    w.units = if cgs {
        crate::world::Units::Cgs
    } else {
        crate::world::Units::Si
    };
    w.domain.initial = Some(boxes.pop().expect("two boxes"));
    w.domain.bounds = Some(boxes.pop().expect("two boxes"));
    w.domain.faces = faces;
    w.domain.ntypes = ntypes;
    w.step = step;
    w.time_origin = crate::world::TimeOrigin { time, step };
    w.dt = dt;
    w.groups.set_by_bit(names);
    let p = &mut w.particles;
    *p = Default::default();
    for _ in 0..n {
        let tag = r.i64()?;
        let kind = r.u64()? as usize;
        // every particle is in group `all` (bit 0), whatever the file says
        let mask = r.u64()? as u32 | crate::particles::groups::ALL_BIT;
        let mut v3 = [[0.0; 3]; 3];
        for v in v3.iter_mut() {
            for x in v.iter_mut() {
                *x = r.f64()?;
            }
        }
        let (radius, rmass, density) = (r.f64()?, r.f64()?, r.f64()?);
        let image = [r.i64()? as i32, r.i64()? as i32, r.i64()? as i32];
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let state_finite = v3.iter().flatten().all(|x| x.is_finite());
        if kind == 0
            || kind > ntypes
            || !positive(radius)
            || !positive(rmass)
            || !positive(density)
            || !state_finite
        {
            return Err(format!(
                "the file is damaged: particle {tag} has type {kind}, radius {radius}, mass {rmass}, density {density}, position {:?}",
                v3[0]
            ));
        }
        p.push_local(
            crate::particles::NewParticle {
                tag,
                kind,
                radius,
                density,
                x: v3[0],
                v: v3[1],
                omega: v3[2],
            },
            mask,
        );
        let i = p.nlocal - 1;
        p.rmass[i] = rmass;
        p.image[i] = image;
    }
    let ncols = r.len("column")?;
    for _ in 0..ncols {
        let name = r.str()?;
        let width = r.u64()? as usize;
        let default = r.f64()?;
        let forward = r.u64()? == 1;
        let reverse = r.u64()? == 1;
        let data = r.f64s()?;
        if n.checked_mul(width) != Some(data.len()) {
            return Err(format!(
                "the file is damaged: column {name} has the wrong size"
            ));
        }
        p.extra.push(Column {
            spec: PropSpec {
                name,
                width,
                default,
                forward,
                reverse,
            },
            data,
        });
    }
    let hl = r.u64()?;
    if hl > 16 {
        return Err(format!(
            "the file is damaged: impossible contact history length {hl}"
        ));
    }
    let hl = hl as usize;
    let npairs = r.len("pair")?;
    let list = &mut w.neighbor.list;
    list.hist_len = hl;
    list.pairs.clear();
    list.ids.clear();
    list.history.clear();
    for _ in 0..npairs {
        list.ids.push([r.i64()?, r.i64()?]);
        let h = r.f64s()?;
        if h.len() != hl {
            return Err("the file is damaged: contact history of the wrong size".into());
        }
        list.history.extend(h);
    }
    w.neighbor.force_rebuild = true;
    let nstates = r.len("fix state")?;
    for _ in 0..nstates {
        let id = r.str()?;
        let style = r.str()?;
        let s = r.f64s()?;
        w.restart_states.insert((id, style), s);
    }
    if r.pos != data.len() {
        return Err(format!(
            "the file is damaged: {} bytes after its end",
            data.len() - r.pos
        ));
    }
    Ok(n)
}
