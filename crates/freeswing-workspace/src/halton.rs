//! A Halton sequence with a random shift (Cranley-Patterson rotation): low-discrepancy points
//! in the unit cube, the same for a given seed and dimension.

use freeswing_polyroot::rng::SplitMix64;

/// Points `u in [0, 1)^d`: coordinate `a` of point `i` is the radical inverse of `i` in the
/// `a`-th prime base, shifted by a seed-drawn offset modulo 1.
#[derive(Clone, Debug)]
pub(crate) struct Halton {
    bases: Vec<u64>,
    shift: Vec<f64>,
}

impl Halton {
    /// The sequence in `d` dimensions for `seed`.
    pub(crate) fn new(d: usize, seed: u64) -> Halton {
        let mut bases = Vec::with_capacity(d);
        let mut candidate = 2u64;
        while bases.len() < d {
            if bases.iter().all(|p| !candidate.is_multiple_of(*p)) {
                bases.push(candidate);
            }
            candidate += 1;
        }
        let mut rng = SplitMix64::new(seed);
        let shift = (0..d).map(|_| rng.unit()).collect();
        Halton { bases, shift }
    }

    /// Points `a..b` in order, each passed to `each` (digits counted up like an odometer:
    /// no division per point).
    pub(crate) fn for_range(&self, a: u64, b: u64, mut each: impl FnMut(&[f64])) {
        if a >= b {
            return;
        }
        let d = self.bases.len();
        // The digits of n = i + 1 in each base, least significant first, and the powers 1/b^j.
        let mut digits: Vec<Vec<u64>> = Vec::with_capacity(d);
        let mut weights: Vec<Vec<f64>> = Vec::with_capacity(d);
        for &base in &self.bases {
            let mut n = a + 1;
            let mut ds = Vec::new();
            while n > 0 {
                ds.push(n % base);
                n /= base;
            }
            let mut ws = Vec::with_capacity(64);
            let mut w = 1.0;
            for _ in 0..64 {
                w /= base as f64;
                ws.push(w);
            }
            digits.push(ds);
            weights.push(ws);
        }
        let mut u = vec![0.0; d];
        for _ in a..b {
            for (k, o) in u.iter_mut().enumerate() {
                let r: f64 = digits[k]
                    .iter()
                    .zip(&weights[k])
                    .map(|(&x, &w)| x as f64 * w)
                    .sum();
                let v = r + self.shift[k];
                *o = if v >= 1.0 { v - 1.0 } else { v };
            }
            each(&u);
            for (k, ds) in digits.iter_mut().enumerate() {
                let base = self.bases[k];
                let mut j = 0;
                loop {
                    if j == ds.len() {
                        ds.push(1);
                        break;
                    }
                    ds[j] += 1;
                    if ds[j] < base {
                        break;
                    }
                    ds[j] = 0;
                    j += 1;
                }
            }
        }
    }

    /// Point `i` into `out` (of length `d`), by the radical inverse (the check of
    /// [`Halton::for_range`]).
    #[cfg(test)]
    pub(crate) fn point(&self, i: u64, out: &mut [f64]) {
        for ((o, &b), s) in out.iter_mut().zip(&self.bases).zip(&self.shift) {
            let mut f = 1.0;
            let mut r = 0.0;
            let mut n = i + 1;
            let inv = 1.0 / b as f64;
            while n > 0 {
                f *= inv;
                r += f * (n % b) as f64;
                n /= b;
            }
            let v = r + s;
            *o = if v >= 1.0 { v - 1.0 } else { v };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_fill_the_cube_evenly() {
        // Star-discrepancy-like check: the share of points in [0, 1/2)^3 is close to 1/8.
        let h = Halton::new(3, 5);
        let mut p = [0.0; 3];
        let n = 4096;
        let mut inside = 0;
        for i in 0..n {
            h.point(i, &mut p);
            assert!(p.iter().all(|&v| (0.0..1.0).contains(&v)));
            if p.iter().all(|&v| v < 0.5) {
                inside += 1;
            }
        }
        let share = f64::from(inside) / n as f64;
        assert!((share - 0.125).abs() < 0.01, "{share}");
        // The odometer gives the same points as the radical inverse (to rounding).
        let mut i = 1000;
        let mut q = [0.0; 3];
        h.for_range(1000, 1400, |u| {
            h.point(i, &mut q);
            for (a, b) in u.iter().zip(&q) {
                assert!((a - b).abs() < 1e-12, "{i}: {a} {b}");
            }
            i += 1;
        });
        assert_eq!(i, 1400);
        // Deterministic for a seed, different for another.
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        Halton::new(3, 5).point(17, &mut a);
        Halton::new(3, 5).point(17, &mut b);
        assert_eq!(a, b);
        Halton::new(3, 6).point(17, &mut b);
        assert_ne!(a, b);
    }
}
