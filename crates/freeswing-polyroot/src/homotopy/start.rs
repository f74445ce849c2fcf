//! The linear-product start system of a multi-homogeneous structure: equation `e` becomes a
//! product of `d_eg` random affine forms in each group `g`'s variables, so that its solutions
//! are found by choosing one factor per equation and solving small linear systems.

use super::linear::Lu;
use super::scalar::C64;
use super::system::{MAX_EQUATION_DEGREE, Structure};
use crate::homotopy::rng::Rng;

/// A random affine chart of multi-projective space: per group `g` the equation
/// `sum_v r_v x_v + r_0 h_g = 1`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Chart {
    pub(crate) rows: Vec<(Vec<C64>, C64)>,
}

impl Chart {
    pub(crate) fn new(structure: &Structure, rng: &mut Rng) -> Chart {
        Chart {
            rows: structure
                .groups()
                .iter()
                .map(|g| {
                    (
                        g.iter().map(|_| rng.unit_complex()).collect(),
                        rng.unit_complex(),
                    )
                })
                .collect(),
        }
    }
    /// The point of the chart over the affine point `x`: per group `g`, `(lambda x_g, lambda)`
    /// with `lambda` chosen to satisfy the chart equation; `None` when `x` lies (nearly) on the
    /// chart's hyperplane at infinity.
    pub(crate) fn lift(&self, groups: &[Vec<usize>], x: &[C64], n: usize) -> Option<Vec<C64>> {
        let mut y = vec![C64::new(0.0, 0.0); n + groups.len()];
        for (g, ((r, r0), vars)) in self.rows.iter().zip(groups).enumerate() {
            let d = vars.iter().zip(r).fold(*r0, |s, (&v, c)| s + c * x[v]);
            if d.norm().is_nan() || d.norm() <= 1e-12 {
                return None;
            }
            let lambda = d.inv();
            for &v in vars {
                y[v] = x[v] * lambda;
            }
            y[n + g] = lambda;
        }
        Some(y)
    }
    /// The chart equations' values into `h[n..]` and their derivatives into rows `n..` of the
    /// row-major square `jac`, at `y`.
    pub(crate) fn evaluate(
        &self,
        groups: &[Vec<usize>],
        y: &[C64],
        n: usize,
        h: &mut [C64],
        jac: &mut [C64],
    ) {
        let w = y.len();
        for (g, ((r, r0), vars)) in self.rows.iter().zip(groups).enumerate() {
            let row = n + g;
            jac[row * w..(row + 1) * w].fill(C64::new(0.0, 0.0));
            let mut v = *r0 * y[n + g] - C64::new(1.0, 0.0);
            for (c, &i) in r.iter().zip(vars) {
                v += c * y[i];
                jac[row * w + i] = *c;
            }
            jac[row * w + n + g] = *r0;
            h[row] = v;
        }
    }
}

/// One random linear form `sum_v c_v x_v + c_0 h_g` in a group's variables and its
/// homogenising variable.
#[derive(Clone, Debug)]
struct Form {
    group: usize,
    coefficients: Vec<C64>,
    constant: C64,
}

/// The start system `G(x) = 0`.
#[derive(Clone, Debug)]
pub(crate) struct StartSystem {
    groups: Vec<Vec<usize>>,
    /// Per equation, its factors.
    factors: Vec<Vec<Form>>,
}

impl StartSystem {
    pub(crate) fn new(structure: &Structure, rng: &mut Rng) -> StartSystem {
        let groups = structure.groups().to_vec();
        let factors = (0..structure.equations())
            .map(|e| {
                let mut f = Vec::new();
                for (g, vars) in groups.iter().enumerate() {
                    for _ in 0..structure.degree(e, g) {
                        f.push(Form {
                            group: g,
                            coefficients: vars.iter().map(|_| rng.unit_complex()).collect(),
                            constant: rng.unit_complex(),
                        });
                    }
                }
                f
            })
            .collect();
        StartSystem { groups, factors }
    }

    fn form_value(&self, f: &Form, y: &[C64], n: usize) -> C64 {
        self.groups[f.group]
            .iter()
            .zip(&f.coefficients)
            .fold(f.constant * y[n + f.group], |s, (&v, c)| s + c * y[v])
    }

    /// `G(x, h)` into `g` (`n` rows) and its derivatives (row-major `n x (n + groups)`) into
    /// `jac`, at `y = (x, h)`.
    pub(crate) fn evaluate(&self, y: &[C64], n: usize, g: &mut [C64], jac: &mut [C64]) {
        let w = y.len();
        jac[..n * w].fill(C64::new(0.0, 0.0));
        for (e, forms) in self.factors.iter().enumerate() {
            // One factor per degree, at most MAX_EQUATION_DEGREE (Structure::new): on the stack.
            let mut values = [C64::new(0.0, 0.0); MAX_EQUATION_DEGREE];
            let values = &mut values[..forms.len()];
            for (v, f) in values.iter_mut().zip(forms) {
                *v = self.form_value(f, y, n);
            }
            g[e] = values.iter().fold(C64::new(1.0, 0.0), |p, v| p * v);
            for (i, f) in forms.iter().enumerate() {
                let others = values
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .fold(C64::new(1.0, 0.0), |p, (_, v)| p * v);
                for (&v, c) in self.groups[f.group].iter().zip(&f.coefficients) {
                    jac[e * w + v] += others * c;
                }
                jac[e * w + n + f.group] += others * f.constant;
            }
        }
    }

    /// Every start solution `y = (x, h)` on the chart: one per choice of a factor in each
    /// equation that gives each group as many equations as it has variables (their number is
    /// [`Structure::bezout`]).
    pub(crate) fn solutions(&self, n: usize, chart: &Chart) -> Vec<Vec<C64>> {
        let mut out = Vec::new();
        let mut left: Vec<usize> = self.groups.iter().map(Vec::len).collect();
        let mut choice = vec![0usize; self.factors.len()];
        self.choose(0, &mut left, &mut choice, n, chart, &mut out);
        out
    }

    fn choose(
        &self,
        e: usize,
        left: &mut [usize],
        choice: &mut [usize],
        n: usize,
        chart: &Chart,
        out: &mut Vec<Vec<C64>>,
    ) {
        if e == self.factors.len() {
            if let Some(x) = self.solve_choice(choice, n, chart) {
                out.push(x);
            }
            return;
        }
        for (i, f) in self.factors[e].iter().enumerate() {
            if left[f.group] > 0 {
                left[f.group] -= 1;
                choice[e] = i;
                self.choose(e + 1, left, choice, n, chart, out);
                left[f.group] += 1;
            }
        }
    }

    fn solve_choice(&self, choice: &[usize], n: usize, chart: &Chart) -> Option<Vec<C64>> {
        let mut x = vec![C64::new(0.0, 0.0); n + self.groups.len()];
        for (g, vars) in self.groups.iter().enumerate() {
            let k = vars.len() + 1;
            let rows: Vec<&Form> = choice
                .iter()
                .enumerate()
                .map(|(e, &i)| &self.factors[e][i])
                .filter(|f| f.group == g)
                .collect();
            let mut m = Vec::with_capacity(k * k);
            let mut b = Vec::with_capacity(k);
            for f in &rows {
                m.extend_from_slice(&f.coefficients);
                m.push(f.constant);
                b.push(C64::new(0.0, 0.0));
            }
            let (coefficients, constant) = &chart.rows[g];
            m.extend_from_slice(coefficients);
            m.push(*constant);
            b.push(C64::new(1.0, 0.0));
            let mut lu = Lu::new(k);
            if !lu.factor(&m) {
                return None;
            }
            let mut scratch = vec![C64::new(0.0, 0.0); k];
            lu.solve(&mut b, &mut scratch);
            for (&v, val) in vars.iter().zip(&b) {
                x[v] = *val;
            }
            x[n + g] = b[k - 1];
        }
        Some(x)
    }
}
