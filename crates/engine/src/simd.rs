//! Loops compiled for a vector instruction set chosen at run time.
//!
//! The build targets baseline x86_64 (SSE2) so that one binary runs everywhere.
//! [`vectorised`] runs a closure through a copy compiled with AVX2 or AVX-512
//! enabled, as [`chosen`] says, so that straight-line loops inside it vectorise
//! with the wide registers. The closure is inlined into that copy; mark it
//! `#[inline(always)]` and keep what it calls `#[inline(always)]` too, or the
//! callee is compiled for the baseline.
//!
//! **Which set.** Unless [`choose`] is called (the command line's `-simd`), AVX2
//! where the CPU has it, else the baseline. AVX2, not AVX-512, even where the CPU
//! has both: on an Intel Xeon (Ice Lake SP, 2.6 GHz) the AVX-512 copies made the
//! 10k benchmark bed's step 9-11 % slower than the AVX2 ones, on one thread and on
//! two (paired rounds, 2026-12-21; docs/performance.md). The contact pass is bound
//! by its divisions and square roots and by the loads of the second particle,
//! which do not go faster per element in 512-bit registers, while the core runs
//! at a lower clock while it executes them. `-simd avx512` is there for CPUs where
//! that is not so.
//!
//! The instruction set changes how many lanes an operation works on, never
//! its result: IEEE addition, multiplication, division and square root round
//! the same in every register width, and Rust does not contract `a * b + c`
//! into a fused multiply-add on its own. The results are the same to the bit
//! with every set and on every CPU (checked by the script-level test
//! `every_instruction_set_gives_the_same_dumps`).

use std::sync::atomic::{AtomicU8, Ordering};

/// A vector instruction set the loops can be compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// SSE2, which every x86_64 CPU has (and the plain build elsewhere).
    Baseline,
    /// AVX2 (256-bit registers).
    Avx2,
    /// AVX-512F (512-bit registers).
    Avx512,
}

impl Isa {
    /// Every set, narrowest first.
    pub const ALL: [Isa; 3] = [Isa::Baseline, Isa::Avx2, Isa::Avx512];

    /// The name the command line uses.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "sse2",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    /// The set named `name` (as [`Isa::name`] spells it).
    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|i| i.name() == name)
    }

    /// Whether this CPU can run the set.
    pub fn supported(self) -> bool {
        match self {
            Isa::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    fn code(self) -> u8 {
        match self {
            Isa::Baseline => 1,
            Isa::Avx2 => 2,
            Isa::Avx512 => 3,
        }
    }
}

/// The set chosen for the process (0: none chosen yet).
static CHOSEN: AtomicU8 = AtomicU8::new(0);

/// Use `isa` for every loop from now on, for the whole process. Fails, choosing
/// nothing, when the CPU cannot run it.
pub fn choose(isa: Isa) -> Result<(), String> {
    if !isa.supported() {
        let has: Vec<&str> = Isa::ALL
            .into_iter()
            .rev()
            .filter(|i| i.supported())
            .map(Isa::name)
            .collect();
        return Err(format!(
            "this CPU cannot run {} (it can run: {})",
            isa.name(),
            has.join(", ")
        ));
    }
    CHOSEN.store(isa.code(), Ordering::Relaxed);
    Ok(())
}

/// The set the loops run with: the one chosen, else AVX2 where the CPU has it,
/// else the baseline.
pub fn chosen() -> Isa {
    match CHOSEN.load(Ordering::Relaxed) {
        1 => Isa::Baseline,
        2 => Isa::Avx2,
        3 => Isa::Avx512,
        _ if Isa::Avx2.supported() => Isa::Avx2,
        _ => Isa::Baseline,
    }
}

/// Run `f` compiled for the [`chosen`] vector instructions.
#[inline(always)]
pub fn vectorised<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    match chosen() {
        // SAFETY: `chosen` gives a set only where the CPU supports it (checked by
        // `choose`, or just detected)
        Isa::Avx2 => return unsafe { avx2(f) },
        // SAFETY: as above
        Isa::Avx512 => return unsafe { avx512(f) },
        Isa::Baseline => {}
    }
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn avx512<R>(f: impl FnOnce() -> R) -> R {
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectorised_runs_the_closure_once_and_returns_its_value() {
        let mut calls = 0;
        let v: Vec<f64> = (1..=37).map(f64::from).collect();
        let s = vectorised(
            #[inline(always)]
            || {
                calls += 1;
                v.iter().map(|x| 1.0 / x).sum::<f64>()
            },
        );
        assert_eq!(calls, 1);
        assert_eq!(s, v.iter().map(|x| 1.0 / x).sum::<f64>());
    }

    #[test]
    fn names_round_trip_and_the_default_is_supported() {
        for isa in Isa::ALL {
            assert_eq!(Isa::from_name(isa.name()), Some(isa));
        }
        assert_eq!(Isa::from_name("avx"), None);
        assert!(Isa::Baseline.supported());
        // nothing in the unit tests chooses a set, so this is the default
        let d = chosen();
        assert!(d.supported());
        assert_ne!(d, Isa::Avx512, "the default is never AVX-512");
        assert_eq!(d == Isa::Avx2, Isa::Avx2.supported());
    }
}
