//! The fixed transforms `F_i` of the canonical form, held densely and by their nonzero entries.
//!
//! Most entries of a D-H or URDF joint's fixed rotation are 0 or +-1 (cosines and sines of
//! multiples of pi/2), so a product with `F_i` is mostly copies and sign changes: applied by its
//! nonzero entries it costs no multiplication and, in interval arithmetic, no outward rounding.
//! Scalars whose products are plain floating-point operations ([`Scalar::COSTLY_PRODUCTS`] false:
//! `f64`, complex numbers) take the dense product instead, branch-free and vectorised, which is
//! faster for them (measured: the sparse form made the homotopy's point solve 7 % slower). Both
//! forms hold the same entries. Entries within
//! four units in the last place of 0 or +-1 are taken as exactly that: they are the rounded
//! cosines and sines of such angles (`cos(pi/2)` is `6.1e-17` in floating point), and the
//! difference is far below any tolerance of the kinematics.

use super::Aff;
use freeswing_polyroot::homotopy::{Interval, Scalar};

/// What multiplying by one entry takes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Factor {
    One,
    MinusOne,
    General(f64),
}

impl Factor {
    /// `None` for a zero.
    fn of(v: f64, snap: f64) -> Option<Factor> {
        if v.abs() <= snap {
            None
        } else if (v - 1.0).abs() <= snap {
            Some(Factor::One)
        } else if (v + 1.0).abs() <= snap {
            Some(Factor::MinusOne)
        } else {
            Some(Factor::General(v))
        }
    }

    #[inline(always)]
    fn times<T: Scalar>(self, x: T) -> T {
        match self {
            Factor::One => x,
            Factor::MinusOne => -x,
            Factor::General(v) => x.scale(v),
        }
    }
}

/// A sum `sum_k factor_k x_(index_k)` over at most four nonzero terms.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Terms {
    items: [(usize, Factor); 4],
    len: usize,
}

impl Terms {
    fn new(entries: impl IntoIterator<Item = (usize, Option<Factor>)>) -> Terms {
        let mut t = Terms {
            items: [(0, Factor::One); 4],
            len: 0,
        };
        for (i, f) in entries {
            if let Some(f) = f {
                t.items[t.len] = (i, f);
                t.len += 1;
            }
        }
        t
    }

    /// The sum over `x(index)`; the first term starts it (no addition of a zero).
    #[inline(always)]
    fn sum<T: Scalar>(&self, x: impl Fn(usize) -> T) -> T {
        let mut terms = self.items[..self.len].iter();
        let Some(&(i, f)) = terms.next() else {
            return T::zero();
        };
        terms.fold(f.times(x(i)), |acc, &(i, f)| match f {
            Factor::One => acc + x(i),
            Factor::MinusOne => acc - x(i),
            Factor::General(v) => acc + x(i).scale(v),
        })
    }
}

/// A fixed transform `(R, t)` by its nonzero entries: `R`'s rows with `t` (index 3), `R`'s
/// columns, and `t` alone.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct FixedPose {
    /// `R` (rows) and `t`, with the near-zero and near-unit entries made exact.
    r: [[f64; 3]; 3],
    /// `R^T`.
    rt: [[f64; 3]; 3],
    t: [f64; 3],
    rows: [Terms; 3],
    rotation_rows: [Terms; 3],
    columns: [Terms; 3],
    translation: Terms,
    /// A bound on `|R^-1 w - R^T w| / |w|_1` (`R` is orthogonal only to rounding).
    inverse_slack: f64,
}

impl FixedPose {
    /// From the rotation's rows and the translation; translation entries within four units in
    /// the last place of `length` count as zero.
    pub(super) fn new(r: [[f64; 3]; 3], t: [f64; 3], length: f64) -> FixedPose {
        let snap = 4.0 * f64::EPSILON;
        let snap_t = snap * length;
        let entry = |v: f64| Factor::of(v, snap);
        let shift = |v: f64| {
            if v.abs() <= snap_t {
                None
            } else if v == 1.0 {
                Some(Factor::One)
            } else if v == -1.0 {
                Some(Factor::MinusOne)
            } else {
                Some(Factor::General(v))
            }
        };
        let value = |f: Option<Factor>| match f {
            None => 0.0,
            Some(Factor::One) => 1.0,
            Some(Factor::MinusOne) => -1.0,
            Some(Factor::General(v)) => v,
        };
        let exact = r.map(|row| row.map(|v| value(entry(v))));
        // |R^-1 w - R^T w| = |R^-1 (I - R R^T) w| <= |R^-1| |I - R R^T| |w|: with every entry of
        // I - R R^T at most e, |I - R R^T| <= 3 e and |R^-1| <= 1 / (1 - 3 e) < 2 (e is of
        // the order of the rounding; a matrix far from orthogonal gets a wide slack).
        let e = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| {
                let d: f64 = (0..3).map(|k| exact[i][k] * exact[j][k]).sum();
                (d - if i == j { 1.0 } else { 0.0 }).abs()
            })
            .fold(0.0f64, f64::max);
        let inverse_slack = if 3.0 * e < 0.5 {
            6.0 * (e + 4.0 * f64::EPSILON)
        } else {
            f64::INFINITY
        };
        FixedPose {
            inverse_slack,
            r: exact,
            rt: [0, 1, 2].map(|j| [exact[0][j], exact[1][j], exact[2][j]]),
            t: t.map(|v| value(shift(v))),
            rows: [0, 1, 2].map(|i| {
                Terms::new(
                    (0..3)
                        .map(|j| (j, entry(r[i][j])))
                        .chain([(3, shift(t[i]))]),
                )
            }),
            rotation_rows: [0, 1, 2].map(|i| Terms::new((0..3).map(|j| (j, entry(r[i][j]))))),
            columns: [0, 1, 2].map(|j| Terms::new((0..3).map(|i| (i, entry(r[i][j]))))),
            translation: Terms::new((0..3).map(|k| (k, shift(t[k])))),
        }
    }

    /// Applied to the homogeneous point `(v, u)`: `(R v + t u, u)`.
    #[inline]
    pub(super) fn apply<T: Scalar>(&self, v: &[T; 3], u: T) -> ([T; 3], T) {
        let mut o = [T::zero(); 3];
        if !T::COSTLY_PRODUCTS {
            let (r, t) = (&self.r, &self.t);
            for i in 0..3 {
                o[i] =
                    v[0].scale(r[i][0]) + v[1].scale(r[i][1]) + v[2].scale(r[i][2]) + u.scale(t[i]);
            }
            return (o, u);
        }
        let x = [v[0], v[1], v[2], u];
        for (oi, row) in o.iter_mut().zip(&self.rows) {
            *oi = row.sum(|i| x[i]);
        }
        (o, u)
    }

    /// An enclosure of `R^-1 (v - t)` (the inverse transform applied to the point `v`): `R^T`
    /// in its place, widened by how far `R` is from orthogonal.
    #[inline]
    pub(super) fn unapply_enclosed(&self, v: &[Interval; 3]) -> [Interval; 3] {
        let w = [0, 1, 2].map(|i| v[i] - Interval::point(self.t[i]));
        let slack = self.inverse_slack * (w[0].mag() + w[1].mag() + w[2].mag());
        self.rotate_back(&w).map(|e| e.widened(slack))
    }

    /// `R v`.
    #[inline]
    pub(super) fn rotate<T: Scalar>(&self, v: &[T; 3]) -> [T; 3] {
        linear(&self.r, &self.rotation_rows, v)
    }

    /// `R^T v`.
    #[inline]
    pub(super) fn rotate_back<T: Scalar>(&self, v: &[T; 3]) -> [T; 3] {
        linear(&self.rt, &self.columns, v)
    }
}

/// `M v` for a 3 x 3 matrix held densely (`m`, rows) and by its rows' nonzero entries (`rows`).
#[inline]
fn linear<T: Scalar>(m: &[[f64; 3]; 3], rows: &[Terms; 3], v: &[T; 3]) -> [T; 3] {
    let mut o = [T::zero(); 3];
    if T::COSTLY_PRODUCTS {
        for (oi, row) in o.iter_mut().zip(rows) {
            *oi = row.sum(|i| v[i]);
        }
    } else {
        for (oi, mi) in o.iter_mut().zip(m) {
            *oi = v[0].scale(mi[0]) + v[1].scale(mi[1]) + v[2].scale(mi[2]);
        }
    }
    o
}

impl<T: Scalar> Aff<T> {
    /// `self` then the fixed transform `f` (the composition `self * F`).
    #[inline]
    pub(super) fn then_fixed(&self, f: &FixedPose) -> Aff<T> {
        let mut r = [[T::zero(); 3]; 3];
        let mut t = [T::zero(); 3];
        if !T::COSTLY_PRODUCTS {
            let (fr, ft) = (&f.r, &f.t);
            for i in 0..3 {
                for j in 0..3 {
                    r[i][j] = self.r[i][0].scale(fr[0][j])
                        + self.r[i][1].scale(fr[1][j])
                        + self.r[i][2].scale(fr[2][j]);
                }
                t[i] = self.r[i][0].scale(ft[0])
                    + self.r[i][1].scale(ft[1])
                    + self.r[i][2].scale(ft[2])
                    + self.t[i];
            }
            return Aff { r, t, w: self.w };
        }
        for i in 0..3 {
            let row = &self.r[i];
            for (rij, column) in r[i].iter_mut().zip(&f.columns) {
                *rij = column.sum(|k| row[k]);
            }
            t[i] = if f.translation.len == 0 {
                self.t[i]
            } else {
                f.translation.sum(|k| row[k]) + self.t[i]
            };
        }
        Aff { r, t, w: self.w }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense_apply(r: &[[f64; 3]; 3], t: &[f64; 3], v: &[f64; 3], u: f64) -> [f64; 3] {
        [0, 1, 2].map(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2] + t[i] * u)
    }

    #[test]
    fn sparse_products_equal_the_dense_ones() {
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let poses = [
            // cos(pi/2) as floating point gives it: snapped to an exact zero.
            (
                [
                    [std::f64::consts::FRAC_PI_2.cos(), 0.0, -1.0],
                    [0.0, 1.0, 0.0],
                    [1.0, 0.0, 6.1e-17],
                ],
                [1.0, 0.0, 0.0],
            ),
            (
                [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
                [0.2, -1.0, 0.7],
            ),
        ];
        let (v, u) = ([0.4, -1.3, 2.1], 0.9);
        for (r, t) in poses {
            let f = FixedPose::new(r, t, 1.0);
            let (got, w) = f.apply(&v, u);
            assert_eq!(w, u);
            let want = dense_apply(&r, &t, &v, u);
            for i in 0..3 {
                assert!((got[i] - want[i]).abs() < 1e-15, "{got:?} {want:?}");
            }
            let rot = f.rotate(&v);
            let want = dense_apply(&r, &[0.0; 3], &v, 0.0);
            let back = f.rotate_back(&v);
            let rt = [0, 1, 2].map(|i| [r[0][i], r[1][i], r[2][i]]);
            let want_back = dense_apply(&rt, &[0.0; 3], &v, 0.0);
            for i in 0..3 {
                assert!((rot[i] - want[i]).abs() < 1e-15);
                assert!((back[i] - want_back[i]).abs() < 1e-15);
            }
            // (A F) p = A (F p) for an affine A.
            let a = Aff {
                r: [[0.1, 0.7, -0.2], [0.5, -0.3, 0.9], [-0.8, 0.4, 0.6]],
                t: [0.3, -0.6, 1.1],
                w: 1.0,
            };
            let (fp, fu) = f.apply(&v, u);
            let (want, _) = a.apply(&fp, fu);
            let (got, _) = a.then_fixed(&f).apply(&v, u);
            for i in 0..3 {
                assert!((got[i] - want[i]).abs() < 1e-14);
            }
        }
        // The quarter-turn pose is signed copies: one term a row.
        let f = FixedPose::new(poses[0].0, poses[0].1, 1.0);
        assert_eq!(f.rows.map(|r| r.len), [2, 1, 1]);
        assert_eq!(f.columns.map(|c| c.len), [1, 1, 1]);
    }

    #[test]
    fn the_enclosed_inverse_holds_the_point_transformed() {
        // The exact inverse, solved in floats by Cramer's rule, must lie in the enclosure, for
        // a rotation to rounding and for matrices a little and far from orthogonal.
        let (c, s) = (0.7f64.cos(), 0.7f64.sin());
        let rotation = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]];
        let skewed = [[c, 0.0, s * (1.0 + 1e-9)], [0.0, 1.0, 0.0], [-s, 0.0, c]];
        let far = [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let t = [0.3, -1.2, 0.5];
        let p = [0.4, -1.3, 2.1];
        for r in [rotation, skewed, far] {
            let f = FixedPose::new(r, t, 1.0);
            let w = [p[0] - t[0], p[1] - t[1], p[2] - t[2]];
            let det = |m: [[f64; 3]; 3]| {
                m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                    - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                    + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
            };
            let d = det(r);
            let got = f.unapply_enclosed(&p.map(Interval::point));
            for (col, g) in got.iter().enumerate() {
                let mut m = r;
                for row in 0..3 {
                    m[row][col] = w[row];
                }
                let exact = det(m) / d;
                assert!(
                    g.lo() <= exact && exact <= g.hi(),
                    "{r:?}: {exact} not in {g:?}"
                );
            }
        }
        // An orthogonal matrix to rounding keeps a tight enclosure.
        let got = FixedPose::new(rotation, t, 1.0).unapply_enclosed(&p.map(Interval::point));
        assert!(got.iter().all(|g| g.width() < 1e-13));
    }
}
