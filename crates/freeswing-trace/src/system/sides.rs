//! Where a curve may bound the reach and where its held limits release: the left null vector
//! of the restricted Jacobian, the sides of a point the reach may lie on, and the release
//! measures the joining at limits reads along a curve.

use super::*;

impl System<'_> {
    /// A starting null vector `lambda` for the extended system at `q`: the left singular vector
    /// of the smallest singular value of the restricted Jacobian `A_F`.
    pub(crate) fn initial_lambda(&mut self, q: &[f64]) -> Result<DVector<f64>, TraceError> {
        Ok(self.left_null(q)?.0)
    }

    /// The left singular vector `lambda` of the smallest singular value of the restricted
    /// Jacobian `A_F` at `q` (`A` left in `self.a`), with the ratio of the second smallest
    /// squared singular value to the largest (near 0 where `lambda` is not defined by `A_F`: a
    /// double rank loss).
    fn left_null(&mut self, q: &[f64]) -> Result<(DVector<f64>, f64), TraceError> {
        self.move_to(q)?;
        self.ws.tau_gradient_into(&mut self.grad);
        if self.family.has_margin_row() {
            self.ws.tau_hessian_into(&mut self.hess);
        }
        if self.family.axis_rows() > 0 {
            self.axis_terms();
        }
        self.fill_a();
        let free: Vec<usize> = (0..self.dof())
            .filter(|&i| !self.family.is_held(i))
            .collect();
        let a_f = self.a.select_columns(&free);
        // Left singular vectors of A_F are the eigenvectors of A_F A_F^T.
        let eig = (&a_f * a_f.transpose()).symmetric_eigen();
        let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let next = order
            .get(1)
            .map_or(f64::INFINITY, |&i| eig.eigenvalues[i].max(0.0));
        let largest = order.last().map_or(0.0, |&i| eig.eigenvalues[i].max(0.0));
        let ratio = if largest > 0.0 { next / largest } else { 0.0 };
        Ok((eig.eigenvectors.column(order[0]).into_owned(), ratio))
    }

    /// Whether the point `q` of one of the family's curves can lie on the boundary of the set
    /// the tip reaches over the free rests in the slice (the second-order Karush-Kuhn-Tucker
    /// condition for an extreme of the tip along the curve's normal), leaving out the held
    /// limit `except` (a limit being released there). With `lambda = (lambda_p, lambda_tau)`
    /// the left null vector of `A_F = [J_F; grad_F tau_K]`, `L = lambda_p . f + lambda_tau
    /// tau_K` is stationary over the free joints, and on the rests it is the tip's extent along
    /// `lambda_p`. Over the directions that move the tip not at all to first order (the right
    /// null space of `A_F`) its Hessian is negative semi-definite where the rests reach no
    /// further along `+lambda_p` nearby (the family's reach lies on one side: a fold), positive
    /// where they reach no further along `-lambda_p`, and indefinite where they reach both ways
    /// (an inner fold: the point is inside). For a set curve (no such directions) both sides
    /// remain. The point is on the boundary only if, for the side found, every held joint's
    /// multiplier `lambda . a_i` pulls against its limit (moving that joint off its limit moves
    /// the tip inwards); else it is inside the reach (and, a stable rest, inside the stable
    /// reach). Families of folds and joint-limit curves of free rests only (`None` for the
    /// others, and where `lambda` is not defined).
    pub(crate) fn may_bound(
        &mut self,
        q: &[f64],
        except: Option<usize>,
    ) -> Result<Option<bool>, TraceError> {
        Ok(self.sides(q, except)?.map(|s| s.max || s.min))
    }

    /// Whether moving the held limit `i` (an index into `Family::limits`) off its limit at `q`
    /// moves the tip out of the reach, to first order, on a side where the point can bound
    /// otherwise ([`System::may_bound`] leaving `i` out): then the curve is not the boundary
    /// there, and the boundary lies beyond it, on rests with that joint released. `None` where
    /// `may_bound` reads nothing.
    pub(crate) fn release_moves_out(
        &mut self,
        q: &[f64],
        i: usize,
    ) -> Result<Option<bool>, TraceError> {
        let Some(sides) = self.sides(q, Some(i))? else {
            return Ok(None);
        };
        let Some(h) = self.family.limits.get(i) else {
            return Ok(None);
        };
        let Some(m) = self.multiplier(&sides.lambda, h) else {
            return Ok(Some(false));
        };
        let o = m * limit_side(self.ws.failure(), h);
        Ok(Some(
            (sides.max && o < -RELEASE_SIGN_TOLERANCE) || (sides.min && o > RELEASE_SIGN_TOLERANCE),
        ))
    }

    /// The multiplier of the held limit `h` along `lambda`: `lambda . a_i / |a_i|` with `a_i`
    /// its column of `A` (filled for the point last read); `None` for a zero column.
    fn multiplier(&self, lambda: &DVector<f64>, h: &Held) -> Option<f64> {
        let column = self.a.column(h.joint);
        let norm = column.norm();
        (norm > 0.0).then(|| lambda.dot(&column) / norm)
    }

    /// The sides of [`System::may_bound`], with the left null vector they are read along.
    fn sides(&mut self, q: &[f64], except: Option<usize>) -> Result<Option<Sides>, TraceError> {
        if !matches!(self.family.kind, CurveKind::Fold | CurveKind::JointLimit)
            || self.family.rest != RestKind::Free
            || self.family.level.is_none()
            || !self.has_null_vector()
        {
            return Ok(None);
        }
        let (lambda, ratio) = self.left_null(q)?;
        if ratio < RELEASE_AMBIGUOUS {
            return Ok(None);
        }
        let m = self.task().count();
        let n = self.dof();
        let free: Vec<usize> = (0..n).filter(|&i| !self.family.is_held(i)).collect();
        let rows = self.family.a_rows(m);
        // Which sides the reach may lie on: +lambda_p (max), -lambda_p (min).
        let (mut max, mut min) = (true, true);
        if free.len() >= rows {
            self.ws.tau_hessian_into(&mut self.hess);
            self.ws
                .gravity()
                .kinematics()
                .jacobian_derivatives_into(self.task(), &mut self.djac);
            let f = free.len();
            let mut h = DMatrix::zeros(f, f);
            for (a, &i) in free.iter().enumerate() {
                for (b, &j) in free.iter().enumerate() {
                    let mut v = lambda[m] * self.hess[(i, j)];
                    for r in 0..m {
                        v += lambda[r] * self.djac[j][(r, i)];
                    }
                    h[(a, b)] = v;
                }
            }
            let h = (&h + h.transpose()) * 0.5;
            let a_f = self.a.select_columns(&free);
            // The right null space of A_F (rank rows - 1 on the curve): the right singular
            // vectors of its f - rows + 1 smallest singular values.
            let eig = (a_f.transpose() * &a_f).symmetric_eigen();
            let mut order: Vec<usize> = (0..f).collect();
            order.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
            let z = DMatrix::from_fn(f, f + 1 - rows, |r, c| eig.eigenvectors[(r, order[c])]);
            let reduced = z.transpose() * &h * &z;
            // Where the arm can move through the boundary's rests without moving the tip (a
            // self-motion that stays on it: a redundant arm at its reach), that direction lies
            // among these too, with no curvature at all: zero but for the rounding of the basis
            // and of the point. Curvatures that small beside the largest count as zero (which
            // keeps the point as a possible boundary, the safe side).
            let curvatures = reduced.symmetric_eigen().eigenvalues;
            let largest = curvatures.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            let zero = CURVATURE_TOLERANCE * largest.max(h.norm());
            for v in curvatures.iter() {
                if *v > zero {
                    max = false;
                }
                if *v < -zero {
                    min = false;
                }
            }
        }
        let failure = self.ws.failure();
        for (k, hld) in self.family.limits.iter().enumerate() {
            if Some(k) == except {
                continue;
            }
            let Some(m) = self.multiplier(&lambda, hld) else {
                continue;
            };
            let o = m * limit_side(failure, hld);
            if o < -RELEASE_SIGN_TOLERANCE {
                max = false;
            }
            if o > RELEASE_SIGN_TOLERANCE {
                min = false;
            }
        }
        Ok(Some(Sides { max, min, lambda }))
    }

    /// Whether the family's condition gives its points a left null vector of `A_F` (the
    /// extended systems, and sets whose `A_F` has fewer columns than rows).
    pub(crate) fn has_null_vector(&self) -> bool {
        matches!(
            self.family.condition,
            Condition::Extended | Condition::StabilityExtended | Condition::Set
        )
    }

    /// Where the family's curve touches the boundary of the family with one limit released
    /// (the same curve kind with that joint free): at `q` on the curve, for each joint held at
    /// a limit (`Family::limits`, in order), `lambda . a_i / |a_i|`, with `lambda` the left null
    /// vector of `A_F` and `a_i` the joint's column of `A`. Where it vanishes, `lambda` is a left
    /// null vector of `A` over the free joints and that joint too: the released family's
    /// condition holds there with the joint at its limit, so its curve passes through this
    /// point (and ends there, at the limit). Along the curve the measure changes sign there;
    /// its sign is the sign of the joint's Lagrange multiplier (which side of the limit the
    /// boundary lies on), up to the sign of `lambda`, which the caller keeps continuous by
    /// passing the previous point's `lambda` as `prev`. `None` where `lambda` is not defined
    /// (two singular values near zero) or for families without a null vector (no extended
    /// system and no set condition).
    pub(crate) fn release_measures(
        &mut self,
        q: &[f64],
        prev: Option<&DVector<f64>>,
    ) -> Result<Option<ReleaseMeasures>, TraceError> {
        if !self.has_null_vector() || self.family.limits.is_empty() {
            return Ok(None);
        }
        let (mut lambda, ratio) = self.left_null(q)?;
        if ratio < RELEASE_AMBIGUOUS {
            return Ok(None);
        }
        if prev.is_some_and(|p| p.dot(&lambda) < 0.0) {
            lambda.neg_mut();
        }
        let measures = self
            .family
            .limits
            .iter()
            .map(|h| self.multiplier(&lambda, h).unwrap_or(0.0))
            .collect();
        Ok(Some(ReleaseMeasures { lambda, measures }))
    }
}

/// Which sides of a point the reach may lie on ([`System::may_bound`]).
struct Sides {
    /// Along `+lambda_p`: the point is a local maximum of the tip's extent along it.
    max: bool,
    /// Along `-lambda_p`.
    min: bool,
    /// The left null vector of `A_F` at the point.
    lambda: DVector<f64>,
}

/// The release measures at a point of a curve ([`System::release_measures`]).
pub(crate) struct ReleaseMeasures {
    /// The left null vector of `A_F`, its sign kept continuous along the curve.
    pub(crate) lambda: DVector<f64>,
    /// Per held limit (`Family::limits`, in order), `lambda . a_i / |a_i|`.
    pub(crate) measures: Vec<f64>,
}

/// `+1` for a joint held at its upper limit (it may only move down), `-1` at its lower limit,
/// `0` for a locked joint.
pub(super) fn limit_side(failure: &Failure<'_>, h: &Held) -> f64 {
    match failure.limits(JointIndex::new(h.joint)) {
        Some(l) if !l.is_locked() => {
            if (h.value - l.upper).abs() <= (h.value - l.lower).abs() {
                1.0
            } else {
                -1.0
            }
        }
        _ => 0.0,
    }
}

/// Multipliers (cosines of unit vectors' angles) below this are taken as zero by
/// [`System::may_bound`].
const RELEASE_SIGN_TOLERANCE: f64 = 1e-4;
/// Curvatures across the curve below this share of the largest, or of the Hessian's norm, are
/// taken as zero by [`System::may_bound`] (those of self-motions, zero but for rounding).
const CURVATURE_TOLERANCE: f64 = 1e-3;

/// The ratio of the second smallest squared singular value of `A_F` to the largest below which
/// its left null vector is taken as undefined (a double rank loss), and no release is read there.
const RELEASE_AMBIGUOUS: f64 = 1e-12;

#[cfg(test)]
mod tests {
    use super::*;

    /// The tip's moves across the curve at `q` (normal `normal` in the slice) when the rest is
    /// moved by `delta` and corrected back onto the rests in the slice over the joints `free`
    /// (minimum-norm Newton steps on `tau_K = 0` and the slice): forward kinematics and the
    /// torque only, no multiplier and no Hessian. `None` when the correction fails or leaves the
    /// limits.
    fn moved_across(
        ws: &mut FailureWorkspace<'_>,
        plane: &Plane,
        q: &[f64],
        delta: &[f64],
        free: &[usize],
        normal: &Vec3,
    ) -> Option<f64> {
        let chain = ws.failure().chain();
        ws.update(q).ok()?;
        let tip0 = *ws.gravity().kinematics().tip();
        let mut x: Vec<f64> = q.iter().zip(delta).map(|(a, b)| a + b).collect();
        let n = x.len();
        let mut grad = DVector::zeros(n);
        let mut jac = DMatrix::zeros(3, n);
        for _ in 0..30 {
            ws.update(&x).ok()?;
            let tau = ws.residual(Level::Free);
            ws.tau_gradient_into(&mut grad);
            let mut dplane = vec![0.0; n];
            let off =
                plane.equation_into(ws.gravity().kinematics(), &mut jac, |j, g| dplane[j] = g);
            if tau.abs() < 1e-13 && off.abs() < 1e-14 {
                break;
            }
            let df = DMatrix::from_fn(2, free.len(), |r, c| {
                if r == 0 {
                    grad[free[c]]
                } else {
                    dplane[free[c]]
                }
            });
            let f = DVector::from_vec(vec![tau, off]);
            let step = freeswing_rests::newton::min_norm_step(&f, &df, 0.1)?;
            for (c, &j) in free.iter().enumerate() {
                x[j] += step[c];
            }
        }
        ws.update(&x).ok()?;
        let converged = ws.residual(Level::Free).abs() < 1e-12;
        (converged && chain.within_limits(&x))
            .then(|| normal.dot(&(*ws.gravity().kinematics().tip() - tip0)))
    }

    #[test]
    fn points_called_inside_the_reach_are_inside_it() {
        // The Panda with joint 4 failed, slice z = 0.5: at points of the traced joint-limit
        // curves holding two or more limits, `may_bound` is checked by moving the rest and
        // correcting it back (independently of the multipliers and Hessians it uses): each held
        // joint off its limit alone (first order across the curve), and the free joints along
        // the directions that move the tip not at all to first order (second order). A point
        // called inside must see the tip move across the curve both ways; a point that may
        // bound, one way only (but for a few whose curvature across is too small to tell).
        let arm = fixture("franka_panda/panda.urdf", "panda_hand_tcp");
        let failure = Failure::from_number(&arm, 4).unwrap();
        let plane: Plane = "z=0.5".parse().unwrap();
        let t = crate::trace(&failure, Some(plane), &crate::TraceOptions::default()).unwrap();
        let mut ws = FailureWorkspace::new(&failure);
        let mut rng = freeswing_polyroot::rng::SplitMix64::new(5);
        let (mut inside, mut bounding, mut kept_inside) = (0, 0, 0);
        for c in t.curves.iter().filter(|c| {
            c.kind == CurveKind::JointLimit && c.rest == RestKind::Free && c.at_limits.len() >= 2
        }) {
            let limits: Vec<Held> = c
                .at_limits
                .iter()
                .map(|l| Held {
                    joint: l.joint.get(),
                    value: l.value,
                })
                .collect();
            let family =
                Family::new(&failure, c.kind, c.level, RestKind::Free, limits.clone()).unwrap();
            let free: Vec<usize> = (0..arm.dof()).filter(|&j| !family.is_held(j)).collect();
            let mut sys = System::new(&failure, family, Some(plane));
            for i in (1..c.points.len().saturating_sub(1)).step_by(37) {
                let q = &c.points[i].q;
                let Some(verdict) = sys.may_bound(q, None).unwrap() else {
                    continue;
                };
                let along = Vec3::from(c.points[i + 1].tip) - Vec3::from(c.points[i - 1].tip);
                let normal = plane.normal().cross(&along).normalize();
                let eps = 1e-3;
                // Each held joint off its limit: the first-order rate across the curve (two
                // steps, Richardson), which decides; too small a rate decides nothing.
                let mut moves = Vec::new();
                let mut unclear = false;
                for h in &limits {
                    let mut d = vec![0.0; arm.dof()];
                    d[h.joint] = -limit_side(&failure, h) * eps;
                    let whole = moved_across(&mut ws, &plane, q, &d, &free, &normal);
                    d[h.joint] *= 0.5;
                    let half = moved_across(&mut ws, &plane, q, &d, &free, &normal);
                    let (Some(whole), Some(half)) = (whole, half) else {
                        unclear = true;
                        continue;
                    };
                    let rate = (4.0 * half - whole) / eps;
                    unclear |= rate.abs() < 1e-2;
                    moves.push(rate * eps);
                }
                if unclear {
                    continue;
                }
                // The right null space of A_F at q.
                sys.left_null(q).unwrap();
                let a_f = sys.a.select_columns(&free);
                let svd = a_f.clone().svd(false, true);
                let v_t = svd.v_t.unwrap();
                let rank = svd.singular_values.iter().filter(|s| **s > 1e-9).count();
                // The free joints along the null space: second order across the curve; moves
                // too small to tell from rounding (a self-motion) decide nothing.
                for _ in 0..24 {
                    let mut d = vec![0.0; arm.dof()];
                    for r in rank..v_t.nrows().min(free.len()) {
                        let w = rng.uniform(-1.0, 1.0);
                        for (cix, &j) in free.iter().enumerate() {
                            d[j] += 30.0 * eps * w * v_t[(r, cix)];
                        }
                    }
                    moves.extend(
                        moved_across(&mut ws, &plane, q, &d, &free, &normal)
                            .filter(|w| w.abs() > 1e-8),
                    );
                }
                let seen = moves.len();
                if rank < free.len() && seen == limits.len() {
                    // No second-order move large enough to read.
                    continue;
                }
                let out = moves.iter().any(|w| *w > 0.0);
                let back = moves.iter().any(|w| *w < 0.0);
                if verdict {
                    // The safe side: a point kept that is inside (by curvatures too small for
                    // the test's tolerance) costs time, not a boundary.
                    bounding += 1;
                    if out && back {
                        kept_inside += 1;
                    }
                } else {
                    inside += 1;
                    assert!(
                        out && back,
                        "inside at {:?}, moves {moves:?}",
                        c.points[i].tip
                    );
                }
            }
        }
        eprintln!("{inside} inside, {bounding} bounding, {kept_inside} of them inside");
        assert!(
            inside >= 10 && bounding >= 10,
            "{inside} inside, {bounding} bounding"
        );
        assert!(
            kept_inside * 3 <= bounding,
            "{kept_inside} of {bounding} points kept as a possible boundary are inside"
        );
    }
}
