//! How many particles a run can hold: a count that sizes memory (read_data's
//! `N atoms`, an insertion's target or batch) is checked against it before
//! anything is allocated, so that a request for billions is an input error
//! instead of an abort ("memory allocation of ... bytes failed").

/// The most particles (owned and ghosts) a run can hold: the pair list stores particle
/// indices as 32-bit numbers.
pub const MAX_PARTICLES: usize = u32::MAX as usize;

/// The least memory a particle takes in a run (its columns, its share of the pair list and
/// the list's history; about 600 B are measured on the benchmark bed, docs/performance.md).
const MIN_BYTES_PER_PARTICLE: usize = 400;

/// Why a system of `total` particles cannot be held, or None: more than
/// [`MAX_PARTICLES`], or more memory than the machine has (Linux: `MemTotal` of
/// `/proc/meminfo`; not checked where that cannot be read). Checked before particles are
/// made, so that a request for billions gives an error instead of an abort.
pub fn capacity_error(total: usize) -> Option<String> {
    if total > MAX_PARTICLES {
        return Some(format!(
            "{total} particles are more than granroast can hold ({MAX_PARTICLES})"
        ));
    }
    let need = total.saturating_mul(MIN_BYTES_PER_PARTICLE) as f64;
    let have = machine_memory()? as f64;
    (need > have).then(|| {
        format!(
            "{total} particles need at least {:.1} GB of memory, and this machine has {:.1} GB",
            need / 1e9,
            have / 1e9
        )
    })
}

/// The machine's memory in bytes (`MemTotal`), when the system tells it.
fn machine_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}
