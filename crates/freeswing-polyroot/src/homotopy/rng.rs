//! The solver's own small deterministic generator (splitmix64): the random start system, gamma
//! and generic parameters are reproducible from a seed.

use super::scalar::C64;

#[derive(Clone, Debug)]
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x9e37_79b9_7f4a_7c15)
    }
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub(crate) fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A complex number of modulus one with a uniform angle.
    pub(crate) fn unit_complex(&mut self) -> C64 {
        let th = std::f64::consts::TAU * self.uniform();
        C64::new(th.cos(), th.sin())
    }
    /// A complex number with real and imaginary parts uniform in `[-1, 1)`.
    pub(crate) fn complex(&mut self) -> C64 {
        C64::new(2.0 * self.uniform() - 1.0, 2.0 * self.uniform() - 1.0)
    }
}
