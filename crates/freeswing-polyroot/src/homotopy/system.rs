//! Square polynomial systems with parameters, as the homotopy solver sees them.

use super::scalar::Scalar;

/// The most variables a system may have (the solver's buffers and start-system enumeration are
/// sized for small systems: a non-redundant arm of up to seven revolute joints has 14).
pub const MAX_VARIABLES: usize = 16;

/// A square polynomial system `F(x; a) = 0` in `n` variables with `p` parameters, evaluated in
/// any [`Scalar`] arithmetic (complex for tracking, complex intervals for certification).
///
/// The solver tracks paths in multi-projective space (so that paths going to infinity end at
/// finite points with a vanishing homogenising coordinate): a system evaluates its
/// homogenisation, with one homogenising variable `h_g` per group of its [`Structure`], in which
/// equation `e` is homogeneous of degree `d_eg` in group `g`'s variables and `h_g`. With every
/// `h_g = 1` it is the system itself ([`evaluate_affine`]).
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
    /// A bound on variable `v`'s absolute value at every real solution, if the system knows one
    /// (a cosine or sine: 1). An endpoint beyond it is not real even when no box certifies it.
    fn real_bound(&self, v: usize) -> Option<f64> {
        let _ = v;
        None
    }
}

/// `F(x; a)` and `dF/dx` (row-major `n x n`) of the system itself (every `h_g = 1`).
pub fn evaluate_affine<S: PolySystem, T: Scalar>(
    system: &S,
    x: &[T],
    a: &[T],
    f: &mut [T],
    jac: Option<&mut [T]>,
) {
    let n = system.size();
    let groups = system.structure().groups().len();
    let h = vec![T::one(); groups];
    match jac {
        None => system.evaluate(x, &h, a, f, None),
        Some(out) => {
            let w = n + groups;
            let mut full = vec![T::zero(); n * w];
            system.evaluate(x, &h, a, f, Some(&mut full));
            for r in 0..n {
                out[r * n..(r + 1) * n].copy_from_slice(&full[r * w..r * w + n]);
            }
        }
    }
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
#[error("bad system structure: {0}")]
pub struct StructureError(pub String);

impl Structure {
    /// Groups (variable indices) and degrees (`degrees[e][g]`: equation `e`'s degree in group
    /// `g`). The groups must partition `0..n`, with `n` equations, `1 <= n <=` [`MAX_VARIABLES`].
    pub fn new(
        groups: Vec<Vec<usize>>,
        degrees: Vec<Vec<u32>>,
    ) -> Result<Structure, StructureError> {
        let n: usize = groups.iter().map(Vec::len).sum();
        if n == 0 || n > MAX_VARIABLES {
            return Err(StructureError(format!(
                "{n} variables: give 1 to {MAX_VARIABLES}"
            )));
        }
        let mut seen = vec![false; n];
        for v in groups.iter().flatten() {
            if *v >= n || std::mem::replace(&mut seen[*v], true) {
                return Err(StructureError(format!(
                    "the groups do not partition the {n} variables (index {v})"
                )));
            }
        }
        if groups.iter().any(Vec::is_empty) {
            return Err(StructureError("an empty group".into()));
        }
        if degrees.len() != n || degrees.iter().any(|d| d.len() != groups.len()) {
            return Err(StructureError(format!(
                "{} degree rows for {n} equations in {} groups",
                degrees.len(),
                groups.len()
            )));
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
    /// The multi-homogeneous Bezout number: the number of start solutions (paths), counted by
    /// the same enumeration the start system uses.
    pub fn bezout(&self) -> u64 {
        let mut left: Vec<usize> = self.groups.iter().map(Vec::len).collect();
        fn count(s: &Structure, e: usize, left: &mut [usize]) -> u64 {
            if e == s.equations() {
                return 1;
            }
            let mut total = 0;
            for g in 0..left.len() {
                let d = s.degree(e, g) as u64;
                if d > 0 && left[g] > 0 {
                    left[g] -= 1;
                    total += d * count(s, e + 1, left);
                    left[g] += 1;
                }
            }
            total
        }
        count(self, 0, &mut left)
    }
}
