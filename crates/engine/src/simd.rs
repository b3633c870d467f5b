//! Loops compiled for the widest SIMD instruction set the CPU has.
//!
//! The build targets baseline x86_64 (SSE2) so that one binary runs everywhere.
//! [`widest`] runs a closure through a copy compiled with AVX-512 or AVX2
//! enabled when the CPU supports it (checked at run time, cached by the
//! standard library), so straight-line loops inside it vectorise with the
//! wide registers. The closure is inlined into that copy; mark it
//! `#[inline(always)]` and keep what it calls `#[inline(always)]` too, or the
//! callee is compiled for the baseline.
//!
//! The instruction set changes how many lanes an operation works on, never
//! its result: IEEE addition, multiplication, division and square root round
//! the same in every register width, and Rust does not contract `a * b + c`
//! into a fused multiply-add on its own. The results are the same to the bit
//! on every CPU.

/// Run `f` compiled for the widest vector instructions this CPU has.
#[inline(always)]
pub fn widest<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F (checked just above)
            return unsafe { avx512(f) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked just above)
            return unsafe { avx2(f) };
        }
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
    #[test]
    fn widest_runs_the_closure_once_and_returns_its_value() {
        let mut calls = 0;
        let v: Vec<f64> = (1..=37).map(f64::from).collect();
        let s = super::widest(
            #[inline(always)]
            || {
                calls += 1;
                v.iter().map(|x| 1.0 / x).sum::<f64>()
            },
        );
        assert_eq!(calls, 1);
        assert_eq!(s, v.iter().map(|x| 1.0 / x).sum::<f64>());
    }
}
