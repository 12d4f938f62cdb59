//! Dense strictly convex QP of the tension distribution: the minimum-norm point of a polytope,
//!
//! ```text
//!     min ½ |y|²   s.t.   A y = b,   n_jᵀ y ≥ d_j  (j = 1..p),
//! ```
//!
//! solved by the dual active-set method of Goldfarb & Idnani (1983), which needs no feasible
//! start and terminates finitely. The problems here are tiny (a robot's cables), so each step
//! re-solves the active normal equations from scratch instead of updating factorisations.

use nalgebra::{DMatrix, DVector};

/// Why a QP has no solution.
#[derive(Clone, Debug, PartialEq)]
pub enum QpError {
    /// The equality constraints are rank deficient or contradictory.
    Equalities,
    /// The constraints admit no point; `violated` is the inequality that could not be met
    /// and `active` the inequalities active when that was found.
    Infeasible {
        /// Index of the inequality that cannot be satisfied.
        violated: usize,
        /// Indices of the inequalities active at that moment.
        active: Vec<usize>,
    },
    /// The iteration limit was reached (cycling through round-off), or round-off left the
    /// final point off an active constraint or the equalities (nearly dependent normals).
    IterationLimit,
}

/// Solution of [`min_norm`].
#[derive(Clone, Debug, PartialEq)]
pub struct QpSolution {
    /// The minimiser.
    pub y: DVector<f64>,
    /// Indices of the active inequalities at the solution.
    pub active: Vec<usize>,
    /// Multipliers of the active inequalities (same order), ≥ 0.
    pub multipliers: Vec<f64>,
}

/// Projection of `v` onto the orthogonal complement of the columns of `n`: returns
/// `(z, r)` with `v = n r + z`, `nᵀ z = 0`; `None` if the active normals are dependent.
///
/// By a thin QR factorisation of `n` (Householder): its error grows with the condition number
/// of `n`, not with its square as the normal equations' does, which matters on the workspace
/// boundary, where active normals are nearly dependent.
fn split(n: &DMatrix<f64>, v: &DVector<f64>) -> Option<(DVector<f64>, DVector<f64>)> {
    if n.ncols() == 0 {
        return Some((v.clone(), DVector::zeros(0)));
    }
    if n.ncols() > n.nrows() {
        return None;
    }
    let qr = n.clone().qr();
    let (q, r) = (qr.q(), qr.r());
    let d = r.diagonal();
    let big = d.amax();
    if big.is_nan() || big <= 0.0 || d.iter().any(|x| x.abs() <= 1e-13 * big) {
        return None;
    }
    let qtv = q.transpose() * v;
    let coef = r.solve_upper_triangular(&qtv)?;
    let z = v - &q * &qtv;
    Some((z, coef))
}

/// True when the rows of `a` are independent with margin: the Cholesky factor of `A Aᵀ` has
/// no pivot below 1e-6 of the largest (condition number of `A` below ~1e6), so the SVD
/// reduction can be skipped.
fn well_conditioned_rows(a: &DMatrix<f64>) -> bool {
    match (a * a.transpose()).cholesky() {
        Some(ch) => {
            let d = ch.l_dirty().diagonal();
            let (lo, hi) = (d.min(), d.max());
            lo > 1e-6 * hi
        }
        None => false,
    }
}

/// Minimum-norm point of `{y : a y = b, c y ≥ d}` (rows of `c` are the normals `n_j`).
///
/// # Errors
/// [`QpError`] when the equalities are rank deficient, the set is empty, or round-off makes
/// the method cycle.
pub fn min_norm(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &DMatrix<f64>,
    d: &DVector<f64>,
) -> Result<QpSolution, QpError> {
    let n = a.ncols().max(c.ncols());
    // Reduce the equalities to an independent set (a robot may have fewer cables than wrench
    // rows, or dependent rows): A' = U_rᵀ A, b' = U_rᵀ b over the numerically non-zero singular
    // values; the discarded part of b must vanish, else the wrench is out of range.
    let (a, b) = if a.nrows() > 0 && well_conditioned_rows(a) {
        (a.clone(), b.clone())
    } else if a.nrows() > 0 {
        let svd = a.clone().svd(true, false);
        let u = svd.u.as_ref().ok_or(QpError::Equalities)?;
        let smax = svd.singular_values.max();
        let keep: Vec<usize> = (0..svd.singular_values.len())
            .filter(|&k| svd.singular_values[k] > 1e-12 * smax)
            .collect();
        if keep.is_empty() {
            return Err(QpError::Equalities);
        }
        let ur = u.select_columns(keep.iter());
        let br = ur.transpose() * b;
        let lost = (b - &ur * &br).norm();
        if lost.is_nan() || lost > 1e-9 * b.norm().max(f64::MIN_POSITIVE) {
            return Err(QpError::Equalities);
        }
        (ur.transpose() * a, br)
    } else {
        (a.clone(), b.clone())
    };
    let (a, b) = (&a, &b);
    // Equality-constrained minimiser: y = Aᵀ (A Aᵀ)⁻¹ b.
    let y = if a.nrows() > 0 {
        let gram = a * a.transpose();
        let chol = gram.cholesky().ok_or(QpError::Equalities)?;
        a.transpose() * chol.solve(b)
    } else {
        DVector::zeros(n)
    };
    let mut y = y;
    // Active set: the equalities (always, multipliers free) then inequalities.
    let mut active: Vec<usize> = Vec::new();
    let mut u: Vec<f64> = Vec::new();
    let row = |j: usize| -> DVector<f64> { c.row(j).transpose() };
    let normals = |active: &[usize]| -> DMatrix<f64> {
        let mut m = DMatrix::zeros(n, a.nrows() + active.len());
        for k in 0..a.nrows() {
            m.set_column(k, &a.row(k).transpose());
        }
        for (k, &j) in active.iter().enumerate() {
            m.set_column(a.nrows() + k, &row(j));
        }
        m
    };
    let scale = |j: usize, y: &DVector<f64>| {
        let nj = c.row(j).norm();
        (d[j].abs() + nj * y.amax()).max(f64::MIN_POSITIVE) * 1e-12
    };
    let max_iter = 20 * (n + c.nrows() + 1);
    let mut iter = 0;
    loop {
        // Step 1: the most violated inequality (relative to its normal).
        let mut pick: Option<(usize, f64)> = None;
        for j in 0..c.nrows() {
            if active.contains(&j) {
                continue;
            }
            let s = (c.row(j) * &y)[0] - d[j];
            if s < -scale(j, &y) {
                let v = s / c.row(j).norm().max(f64::MIN_POSITIVE);
                if pick.is_none_or(|(_, best)| v < best) {
                    pick = Some((j, v));
                }
            }
        }
        let Some((p, _)) = pick else {
            // The active constraints are held by projections onto the complement of their
            // normals; when those are nearly dependent (a pose on the workspace boundary) the
            // projection loses accuracy and an active bound can drift far from equality. Such
            // a point is not a solution: reported as the method failing, never returned.
            let drifted = active
                .iter()
                .any(|&j| (c.row(j) * &y)[0] - d[j] < -1e6 * scale(j, &y));
            let residual = (a * &y - b).amax();
            let size = b.amax() + a.amax() * y.amax();
            if drifted || residual.is_nan() || residual > 1e-6 * size.max(f64::MIN_POSITIVE) {
                return Err(QpError::IterationLimit);
            }
            return Ok(QpSolution {
                y,
                active,
                multipliers: u,
            });
        };
        let np = row(p);
        let mut up = 0.0;
        // Step 2: move towards satisfying p, dropping inequalities whose multiplier vanishes.
        loop {
            iter += 1;
            if iter > max_iter {
                return Err(QpError::IterationLimit);
            }
            let nmat = normals(&active);
            let (z, r) = split(&nmat, &np).ok_or(QpError::IterationLimit)?;
            let ne = a.nrows();
            let mut t1 = f64::INFINITY;
            let mut drop = None;
            for (k, &uk) in u.iter().enumerate() {
                let rk = r[ne + k];
                if rk > 1e-14 {
                    let t = uk / rk;
                    if t < t1 {
                        t1 = t;
                        drop = Some(k);
                    }
                }
            }
            let zn = z.dot(&np);
            let t2 = if zn > 1e-14 * np.norm_squared() {
                -((np.dot(&y)) - d[p]) / zn
            } else {
                f64::INFINITY
            };
            if t1.is_infinite() && t2.is_infinite() {
                return Err(QpError::Infeasible {
                    violated: p,
                    active: active.clone(),
                });
            }
            let t = t1.min(t2);
            if t2.is_finite() {
                y += &z * t;
            }
            for (k, uk) in u.iter_mut().enumerate() {
                *uk -= t * r[ne + k];
            }
            up += t;
            if t2 <= t1 {
                active.push(p);
                u.push(up);
                break;
            }
            // t1 < t2 makes t1 finite, which only a constraint to drop does; an error rather
            // than a panic should that invariant ever break.
            let Some(k) = drop else {
                return Err(QpError::IterationLimit);
            };
            active.remove(k);
            u.remove(k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_constrained_min_norm_matches_hand_solution() {
        // min y1² + y2² s.t. y1 + y2 = 2, y1 ≤ 0.5 → y = (0.5, 1.5).
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let b = DVector::from_vec(vec![2.0]);
        let c = DMatrix::from_row_slice(1, 2, &[-1.0, 0.0]);
        let d = DVector::from_vec(vec![-0.5]);
        let s = min_norm(&a, &b, &c, &d).unwrap();
        assert!((s.y[0] - 0.5).abs() < 1e-14 && (s.y[1] - 1.5).abs() < 1e-14);
        assert_eq!(s.active, vec![0]);
        assert!(s.multipliers[0] > 0.0);
    }

    #[test]
    fn inactive_bounds_give_the_pseudo_inverse() {
        let a = DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 0.0, 0.0, 1.0, 1.0]);
        let b = DVector::from_vec(vec![1.0, 2.0]);
        let c = DMatrix::<f64>::identity(3, 3);
        let d = DVector::from_vec(vec![-10.0; 3]);
        let s = min_norm(&a, &b, &c, &d).unwrap();
        let pinv = a.clone().pseudo_inverse(1e-14).unwrap() * &b;
        assert!((s.y - pinv).amax() < 1e-13);
        assert!(s.active.is_empty());
    }

    #[test]
    fn infeasible_box_is_reported() {
        // y1 + y2 = 3 with 0 ≤ y ≤ 1 is empty.
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let b = DVector::from_vec(vec![3.0]);
        let c = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, -1.0]);
        let d = DVector::from_vec(vec![0.0, 0.0, -1.0, -1.0]);
        assert!(matches!(
            min_norm(&a, &b, &c, &d),
            Err(QpError::Infeasible { .. })
        ));
    }

    #[test]
    fn lower_bounds_activate_and_release() {
        // min |y|² s.t. y1 − y2 = 1, y ≥ (0, 0.2): unconstrained (0.5, −0.5) violates y2 ≥ 0.2
        // → y = (1.2, 0.2); y1 ≥ 0 must not stay active.
        let a = DMatrix::from_row_slice(1, 2, &[1.0, -1.0]);
        let b = DVector::from_vec(vec![1.0]);
        let c = DMatrix::<f64>::identity(2, 2);
        let d = DVector::from_vec(vec![0.0, 0.2]);
        let s = min_norm(&a, &b, &c, &d).unwrap();
        assert!((s.y[0] - 1.2).abs() < 1e-14 && (s.y[1] - 0.2).abs() < 1e-14);
        assert_eq!(s.active, vec![1]);
    }
}
