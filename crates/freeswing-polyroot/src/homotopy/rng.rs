//! The solver's draws from the toolkit's one generator ([`crate::rng::SplitMix64`]): the random
//! start system, gamma and generic parameters are reproducible from a seed.

use super::scalar::C64;
use crate::rng::SplitMix64;

#[derive(Clone, Debug)]
pub(crate) struct Rng(SplitMix64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Rng {
        Rng(SplitMix64::new(seed))
    }
    /// A complex number of modulus one with a uniform angle.
    pub(crate) fn unit_complex(&mut self) -> C64 {
        let th = std::f64::consts::TAU * self.0.unit();
        C64::new(th.cos(), th.sin())
    }
    /// A complex number with real and imaginary parts uniform in `[-1, 1)`.
    pub(crate) fn complex(&mut self) -> C64 {
        C64::new(2.0 * self.0.unit() - 1.0, 2.0 * self.0.unit() - 1.0)
    }
}
