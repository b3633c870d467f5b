//! LIGGGHTS' random number generator, `RanPark`: the Park-Miller "minimal standard"
//! multiplicative congruential generator `s <- 16807 s mod (2^31 - 1)` (Schrage's
//! factorisation, so 32-bit integers never overflow), its uniform number `s / (2^31 - 1)`
//! in (0, 1), and the polar Box-Muller pair for normal numbers, the second of each pair
//! kept for the next call.
//!
//! Source: S. K. Park and K. W. Miller, "Random number generators: good ones are hard to
//! find", Commun. ACM 31 (1988) 1192; LAMMPS' and LIGGGHTS 3.8.0's `random_park`. The
//! insertion fixes, the regions they draw points in and `fix ave/euler` use it with the
//! seeds LIGGGHTS gives them, so a script draws the numbers it draws in LIGGGHTS.

/// One generator: its state and the saved second normal number.
#[derive(Clone, Debug, PartialEq)]
pub struct RanPark {
    seed: i32,
    second: Option<f64>,
}

const IA: i32 = 16807;
const IM: i32 = 2147483647;
const IQ: i32 = 127773;
const IR: i32 = 2836;

impl RanPark {
    /// A generator seeded with `seed`, which must be positive (0 would stay 0).
    pub fn new(seed: i32) -> Self {
        debug_assert!(seed > 0, "Park-Miller seed must be positive");
        RanPark { seed, second: None }
    }

    /// Start again from `seed` (LIGGGHTS' `reset`), forgetting a saved normal number.
    pub fn reset(&mut self, seed: i32) {
        *self = RanPark::new(seed);
    }

    /// The state (LIGGGHTS writes it into restart files).
    pub fn state(&self) -> i32 {
        self.seed
    }

    /// The next uniform number, in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        let k = self.seed / IQ;
        self.seed = IA * (self.seed - k * IQ) - IR * k;
        if self.seed < 0 {
            self.seed += IM;
        }
        (1.0 / IM as f64) * self.seed as f64
    }

    /// The next standard normal number: pairs `(v1, v2)` uniform in the unit disc (not
    /// its centre) give `v2 f` now and `v1 f` on the next call, `f = sqrt(-2 ln(r²)/r²)`.
    pub fn gaussian(&mut self) -> f64 {
        if let Some(s) = self.second.take() {
            return s;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.second = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_minimal_standard_sequence() {
        // Park & Miller's check: from seed 1 the 10000th state is 1043618065
        let mut r = RanPark::new(1);
        for _ in 0..10000 {
            r.uniform();
        }
        assert_eq!(r.state(), 1043618065);
    }

    #[test]
    fn normal_numbers_come_in_pairs() {
        let mut a = RanPark::new(15485863);
        let g1 = a.gaussian();
        let after_pair = a.state();
        let g2 = a.gaussian();
        assert_eq!(
            a.state(),
            after_pair,
            "the second of the pair draws nothing"
        );
        assert_ne!(g1, g2);
        a.reset(15485863);
        assert_eq!(a.gaussian(), g1);
    }
}
