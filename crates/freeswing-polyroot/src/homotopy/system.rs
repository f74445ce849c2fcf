//! Square polynomial systems with parameters, as the homotopy solver sees them.

use super::interval::Interval;
use super::scalar::Scalar;

/// The most variables a system may have (the solver's buffers and start-system enumeration are
/// sized for small systems: a non-redundant arm of up to seven revolute joints has 14).
pub const MAX_VARIABLES: usize = 16;

/// The largest total degree of one equation a [`Structure`] may give (the start system holds
/// one linear factor per degree, on the stack).
pub const MAX_EQUATION_DEGREE: usize = 32;

/// A square polynomial system `F(x; a) = 0` in `n` variables with `p` parameters, evaluated in
/// any [`Scalar`] arithmetic (complex for tracking, complex intervals for certification).
///
/// The solver tracks paths in multi-projective space (so that paths going to infinity end at
/// finite points with a vanishing homogenising coordinate): a system evaluates its
/// homogenisation, with one homogenising variable `h_g` per group of its [`Structure`], in which
/// equation `e` is homogeneous of degree `d_eg` in group `g`'s variables and `h_g`. With every
/// `h_g = 1` it is the system itself ([`evaluate_affine`]).
///
/// A system of one's own, solved by both methods: the unit circle `c^2 + s^2 = 1` met by the
/// line `c = a`, one group `{c, s}` homogenised by `h`.
///
/// ```
/// use freeswing_polyroot::homotopy::{
///     Circle, GenericSolutions, PolySystem, Scalar, Structure, TrackOptions, solve_at,
/// };
/// use freeswing_polyroot::interval_search::{SearchOptions, SearchOutcome, search_real};
///
/// struct Chord(Structure);
///
/// impl PolySystem for Chord {
///     type BoxMemo = (); // no box test of its own
///     fn size(&self) -> usize {
///         2
///     }
///     fn parameter_count(&self) -> usize {
///         1
///     }
///     fn structure(&self) -> &Structure {
///         &self.0
///     }
///     fn evaluate<T: Scalar>(&self, x: &[T], h: &[T], a: &[T], f: &mut [T], jac: Option<&mut [T]>) {
///         f[0] = x[0] * x[0] + x[1] * x[1] - h[0] * h[0];
///         f[1] = x[0] - a[0] * h[0];
///         if let Some(j) = jac {
///             // Row-major 2 x 3: by c, s, then h.
///             let (o, z) = (T::one(), T::zero());
///             let rows = [x[0].scale(2.0), x[1].scale(2.0), -h[0].scale(2.0), o, z, -a[0]];
///             j[..6].copy_from_slice(&rows);
///         }
///     }
///     fn parameter_derivative<T: Scalar>(&self, _: &[T], h: &[T], _: &[T], da: &[T], out: &mut [T]) {
///         out[0] = T::zero();
///         out[1] = -(da[0] * h[0]);
///     }
///     // For the interval search: the pair is an angle's cosine and sine.
///     fn circles(&self) -> Vec<Circle> {
///         vec![Circle { cos: 0, sin: 1, equation: 0 }]
///     }
/// }
///
/// let chord = Chord(Structure::new(vec![vec![0, 1]], vec![vec![2], vec![1]])?);
/// let opts = TrackOptions::default();
/// let generic = GenericSolutions::new(&chord, 1, &opts)?;
/// let by_paths = solve_at(&chord, &generic, &[0.6], &opts)?;
/// assert!(by_paths.complete);
/// assert_eq!(by_paths.real().count(), 2); // (0.6, 0.8) and (0.6, -0.8)
/// let by_boxes = search_real(&chord, &[0.6], &SearchOptions::default())?;
/// let SearchOutcome::Complete(roots) = by_boxes.outcome else {
///     return Err("the search did not decide".into());
/// };
/// assert_eq!(roots.len(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait PolySystem: Sync {
    /// Number of variables, equal to the number of equations (at most [`MAX_VARIABLES`]).
    fn size(&self) -> usize;
    /// Number of parameters.
    fn parameter_count(&self) -> usize;
    /// The variable groups and each equation's degree in each group (for the start system).
    fn structure(&self) -> &Structure;
    /// The homogenised `F(x, h; a)` into `f` and, when given, its derivatives into `jac`
    /// (row-major `n x (n + groups)`: by the variables, then by each `h_g`).
    fn evaluate<T: Scalar>(&self, x: &[T], h: &[T], a: &[T], f: &mut [T], jac: Option<&mut [T]>);
    /// `dF/da . da` (the derivative along a parameter direction) of the homogenised system
    /// into `out`.
    fn parameter_derivative<T: Scalar>(&self, x: &[T], h: &[T], a: &[T], da: &[T], out: &mut [T]);
    /// What tells this system from another of the same structure (equal for the same
    /// equations), if the system knows: generic solutions remember it and [`crate::homotopy::solve_at`]
    /// refuses those of another system. `None` by default (only the structure and the parameter
    /// count are compared).
    fn identity(&self) -> Option<u64> {
        None
    }
    /// A bound on variable `v`'s absolute value at every real solution, if the system knows one
    /// (a cosine or sine: 1). An endpoint beyond it is not real even when no box certifies it.
    fn real_bound(&self, v: usize) -> Option<f64> {
        let _ = v;
        None
    }
    /// Pairs of variables that are the cosine and sine of one angle, each with its circle
    /// equation `c^2 + s^2 = 1` (`h_g^2` homogenised): the interval search
    /// ([`crate::interval_search`]) bisects the angle instead of the pair (asked once per
    /// search). None by default.
    fn circles(&self) -> Vec<Circle> {
        Vec::new()
    }
    /// What [`PolySystem::test_box`] keeps of a box for the box's halves (`()` for a system
    /// without a test of its own).
    type BoxMemo: Clone + Send + Default;
    /// A system's own first test of a box in the interval search ([`crate::interval_search`]),
    /// `x` the system's variables over it in intervals and `a` the parameters: by necessary
    /// conditions of the equations (every `h_g = 1`) that enclose tighter than the equations'
    /// own ranges. `memo` is what the test kept of the box's parent, which differed from this
    /// box in the variables `changed` alone (`None`: nothing kept, the memo is the default or
    /// another box's), and is left holding what it keeps of this box. The default has no test
    /// ([`BoxTest::Untested`]).
    fn test_box(
        &self,
        x: &[Interval],
        a: &[Interval],
        memo: &mut Self::BoxMemo,
        changed: Option<&[usize]>,
    ) -> BoxTest {
        let _ = (x, a, memo, changed);
        BoxTest::Untested
    }
    /// How many leading equations [`PolySystem::evaluate_rows_affine`] evaluates apart from the
    /// rest (a first, cheaper test of a box in the interval search). All of them by default.
    fn leading_rows(&self) -> usize {
        self.size()
    }
    /// `F(x; a)` (every `h_g = 1`) at least for the equations in `rows` (`0..leading_rows()` or
    /// `leading_rows()..size()`); other entries of `f` may be left as they were. The default
    /// evaluates every equation.
    fn evaluate_rows_affine<T: Scalar>(
        &self,
        x: &[T],
        a: &[T],
        f: &mut [T],
        rows: std::ops::Range<usize>,
    ) {
        let _ = rows;
        self.evaluate_affine(x, a, f, None);
    }
    /// `F(x; a)` and `dF/dx` (row-major `n x n`) of the system itself (every `h_g = 1`). The
    /// default evaluates the homogenisation and drops the `h` columns; a system may skip them.
    fn evaluate_affine<T: Scalar>(&self, x: &[T], a: &[T], f: &mut [T], jac: Option<&mut [T]>) {
        let n = self.size();
        let groups = self.structure().groups().len();
        let ones = [T::one(); MAX_VARIABLES];
        let h = &ones[..groups];
        match jac {
            None => self.evaluate(x, h, a, f, None),
            Some(out) => {
                let w = n + groups;
                let mut full = [T::zero(); MAX_VARIABLES * 2 * MAX_VARIABLES];
                self.evaluate(x, h, a, f, Some(&mut full[..n * w]));
                for r in 0..n {
                    out[r * n..(r + 1) * n].copy_from_slice(&full[r * w..r * w + n]);
                }
            }
        }
    }
}

/// What a system's own test of a box found ([`PolySystem::test_box`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoxTest {
    /// The box holds no solution.
    Excluded,
    /// It may hold one; the ranges of the leading rows ([`PolySystem::leading_rows`]) over it
    /// were among the tests and hold zero (the search does not evaluate them again).
    LeadingRowsHold,
    /// It may hold one; every equation's range over it (circle equations aside, which hold in
    /// the search's coordinates) was among the tests and holds zero.
    AllRowsHold,
    /// The system has no test of its own.
    Untested,
}

/// A pair of variables `(x[cos], x[sin]) = (cos theta, sin theta)` of one angle `theta`, and the
/// index of its equation `x[cos]^2 + x[sin]^2 - 1 = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Circle {
    /// The cosine's variable.
    pub cos: usize,
    /// The sine's variable.
    pub sin: usize,
    /// The circle equation's row.
    pub equation: usize,
}

/// `F(x; a)` and `dF/dx` (row-major `n x n`) of the system itself (every `h_g = 1`): the
/// same as [`PolySystem::evaluate_affine`].
pub fn evaluate_affine<S: PolySystem, T: Scalar>(
    system: &S,
    x: &[T],
    a: &[T],
    f: &mut [T],
    jac: Option<&mut [T]>,
) {
    system.evaluate_affine(x, a, f, jac);
}

/// The multi-homogeneous structure of a system: disjoint groups of variables covering all of
/// them, and for each equation an upper bound on its degree in each group's variables.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Structure {
    groups: Vec<Vec<usize>>,
    degrees: Vec<Vec<u32>>,
}

/// A structure that does not describe a square system.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum StructureError {
    /// No variables, or more than [`MAX_VARIABLES`].
    #[error("bad system structure: {variables} variables: give 1 to {MAX_VARIABLES}")]
    Variables {
        /// How many the groups hold.
        variables: usize,
    },
    /// Groups that do not partition the variables (an index out of range or in two groups).
    #[error(
        "bad system structure: the groups do not partition the {variables} variables (index {index})"
    )]
    NotAPartition {
        /// How many variables.
        variables: usize,
        /// The index out of range or repeated.
        index: usize,
    },
    /// A group without variables.
    #[error("bad system structure: an empty group")]
    EmptyGroup,
    /// Degree rows that do not match the equations and groups.
    #[error(
        "bad system structure: {rows} degree rows for {equations} equations in {groups} groups"
    )]
    Degrees {
        /// The rows given.
        rows: usize,
        /// The equations (variables).
        equations: usize,
        /// The groups.
        groups: usize,
    },
    /// An equation of too high a total degree.
    #[error(
        "bad system structure: equation {equation} has total degree {degree}: at most {MAX_EQUATION_DEGREE}"
    )]
    Degree {
        /// The equation.
        equation: usize,
        /// Its total degree.
        degree: usize,
    },
}

impl Structure {
    /// Groups (variable indices) and degrees (`degrees[e][g]`: equation `e`'s degree in group
    /// `g`). The groups must partition `0..n`, with `n` equations, `1 <= n <=` [`MAX_VARIABLES`].
    pub fn new(
        groups: Vec<Vec<usize>>,
        degrees: Vec<Vec<u32>>,
    ) -> Result<Structure, StructureError> {
        let n: usize = groups.iter().map(Vec::len).sum();
        if n == 0 || n > MAX_VARIABLES {
            return Err(StructureError::Variables { variables: n });
        }
        let mut seen = vec![false; n];
        for v in groups.iter().flatten() {
            if *v >= n || std::mem::replace(&mut seen[*v], true) {
                return Err(StructureError::NotAPartition {
                    variables: n,
                    index: *v,
                });
            }
        }
        if groups.iter().any(Vec::is_empty) {
            return Err(StructureError::EmptyGroup);
        }
        if degrees.len() != n || degrees.iter().any(|d| d.len() != groups.len()) {
            return Err(StructureError::Degrees {
                rows: degrees.len(),
                equations: n,
                groups: groups.len(),
            });
        }
        if let Some((e, d)) = degrees
            .iter()
            .map(|d| d.iter().map(|&v| v as usize).sum::<usize>())
            .enumerate()
            .find(|&(_, d)| d > MAX_EQUATION_DEGREE)
        {
            return Err(StructureError::Degree {
                equation: e,
                degree: d,
            });
        }
        Ok(Structure { groups, degrees })
    }
    /// The variable groups.
    pub fn groups(&self) -> &[Vec<usize>] {
        &self.groups
    }
    /// Equation `e`'s degree in group `g`.
    pub fn degree(&self, e: usize, g: usize) -> u32 {
        self.degrees[e][g]
    }
    /// Number of equations.
    pub fn equations(&self) -> usize {
        self.degrees.len()
    }
    /// The multi-homogeneous Bezout number: the number of start solutions (paths), the sum over
    /// the ways of giving each group as many equations as it has variables of the product of the
    /// chosen degrees; saturating at `u64::MAX`. Counted by dynamic programming over the groups'
    /// remaining capacities (at most `2^16` states for sixteen variables), not by enumeration.
    pub fn bezout(&self) -> u64 {
        let sizes: Vec<usize> = self.groups.iter().map(Vec::len).collect();
        // State: the equations each group has taken so far, in mixed radix (size + 1).
        let states: usize = sizes.iter().map(|s| s + 1).product();
        let mut ways = vec![0u64; states];
        ways[0] = 1;
        for e in 0..self.equations() {
            let mut next = vec![0u64; states];
            for (state, &w) in ways.iter().enumerate() {
                if w == 0 {
                    continue;
                }
                let (mut rest, mut stride) = (state, 1);
                for (g, &size) in sizes.iter().enumerate() {
                    let taken = rest % (size + 1);
                    rest /= size + 1;
                    let d = u64::from(self.degree(e, g));
                    if d > 0 && taken < size {
                        let to = state + stride;
                        next[to] = next[to].saturating_add(w.saturating_mul(d));
                    }
                    stride *= size + 1;
                }
            }
            ways = next;
        }
        ways[states - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structures_are_checked_and_bezout_numbers_saturate() {
        // Two circles and two bilinear equations: 2 * 2 * 2! = 8 paths.
        let s = Structure::new(
            vec![vec![0, 1], vec![2, 3]],
            vec![vec![2, 0], vec![0, 2], vec![1, 1], vec![1, 1]],
        )
        .unwrap();
        assert_eq!(s.bezout(), 8);
        assert!(Structure::new(vec![vec![0], vec![0]], vec![vec![1, 1], vec![1, 1]]).is_err());
        assert!(Structure::new(vec![vec![0, 1]], vec![vec![1]]).is_err());
        assert!(Structure::new(vec![vec![0]], vec![vec![33]]).is_err());
        // Sixteen groups of one, every degree 2: 16! 2^16 paths, counted at once (an
        // enumeration would take 16! steps).
        let dense =
            Structure::new((0..16).map(|v| vec![v]).collect(), vec![vec![2; 16]; 16]).unwrap();
        let expected = (1..=16u64).product::<u64>().saturating_mul(1 << 16);
        assert_eq!(dense.bezout(), expected);
        // One group of sixteen, degree 32 each: 32^16 = 2^80 paths, saturated.
        let huge = Structure::new(vec![(0..16).collect()], vec![vec![32]; 16]).unwrap();
        assert_eq!(huge.bezout(), u64::MAX);
        // The paper's spatial arm: four circles and four multilinear equations, 2^4 4! = 384.
        let mut degrees = Vec::new();
        for g in 0..4 {
            let mut d = vec![0; 4];
            d[g] = 2;
            degrees.push(d);
        }
        degrees.extend(std::iter::repeat_n(vec![1; 4], 4));
        let spatial = Structure::new((0..4).map(|g| vec![2 * g, 2 * g + 1]).collect(), degrees);
        assert_eq!(spatial.unwrap().bezout(), 384);
    }
}
