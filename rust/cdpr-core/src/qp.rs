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

/// The equalities `a y = b` reduced to an independent set (a robot may have fewer cables than
/// wrench rows, or dependent rows: a pose with no moment about some axis): `A' = U_rᵀ A`,
/// `b' = U_rᵀ b` over the numerically non-zero singular values, unchanged when the rows are
/// independent with margin ([`well_conditioned_rows`]).
///
/// # Errors
/// [`QpError::Equalities`] when no row is left or the discarded part of `b` does not vanish
/// (the wrench lies outside the cables' range).
fn reduce_equalities(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
) -> Result<(DMatrix<f64>, DVector<f64>), QpError> {
    if a.nrows() == 0 || well_conditioned_rows(a) {
        return Ok((a.clone(), b.clone()));
    }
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
    Ok((ur.transpose() * a, br))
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
    let (a, b) = reduce_equalities(a, b)?;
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

/// One inequality of [`min_norm_bounds`]: `coef · y[var] ≥ d`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// Index of the bounded variable.
    pub var: usize,
    /// Non-zero coefficient (its sign makes a lower or an upper bound).
    pub coef: f64,
    /// Right-hand side.
    pub d: f64,
}

/// The dense constraint rows `(c, d)` of [`min_norm`] for `bounds` on `n` variables.
#[must_use]
pub fn dense_bounds(bounds: &[Bound], n: usize) -> (DMatrix<f64>, DVector<f64>) {
    let c = DMatrix::from_fn(bounds.len(), n, |j, i| {
        if bounds[j].var == i {
            bounds[j].coef
        } else {
            0.0
        }
    });
    (c, DVector::from_fn(bounds.len(), |j, _| bounds[j].d))
}

/// Largest number of equalities [`min_norm_bounds`] handles (a rigid platform's wrench rows).
pub const MAX_EQUALITIES: usize = 6;

/// The smallest ratio of the Cholesky factor's diagonal entries (the singular values of the
/// free columns, roughly) that [`min_norm_bounds`] accepts: its projections go through the
/// normal equations, whose error grows with the square of that ratio's inverse, so below 1e-5
/// (relative errors up to about 1e10 ε) the QR-based [`min_norm`] takes over.
const GRAM_PIVOT: f64 = 1e-5;

type Mat6 = nalgebra::Matrix6<f64>;
type Vec6 = nalgebra::Vector6<f64>;

/// `Σ_i a_i a_iᵀ` over the columns `i` of `a` with `free[i]`, padded to 6×6 with the identity
/// below the `r = a.nrows()` used rows, and its Cholesky factor if the factor's diagonal stays
/// above [`GRAM_PIVOT`] of its largest entry.
fn free_gram(a: &DMatrix<f64>, free: &[bool]) -> Option<nalgebra::Cholesky<f64, nalgebra::U6>> {
    let r = a.nrows();
    let mut g = Mat6::identity();
    for i in 0..r {
        for k in 0..=i {
            let v: f64 = (0..a.ncols())
                .filter(|&c| free[c])
                .map(|c| a[(i, c)] * a[(k, c)])
                .sum();
            g[(i, k)] = v;
            g[(k, i)] = v;
        }
    }
    let ch = g.cholesky()?;
    let d = ch.l_dirty().diagonal();
    let big = d.rows(0, r).max();
    // NaN fails both comparisons: declined.
    let accepted = big > 0.0 && d.rows(0, r).iter().all(|&x| x > GRAM_PIVOT * big);
    if !accepted {
        return None;
    }
    Some(ch)
}

/// [`min_norm`] for inequalities that each bound one variable, `coef_j y[var_j] ≥ d_j` (the
/// tension bounds), with at most [`MAX_EQUALITIES`] well-conditioned equality rows: the same
/// dual active-set iterations (Goldfarb & Idnani 1983), with the same choice of constraint at
/// every step, but each projection computed in closed form from the 6×6 Gram matrix of the
/// free columns instead of a QR factorisation of the active normals, and no dense constraint
/// matrix. With `W` the bounded variables and `F` the free ones, the projection of `e_p` on
/// `{z : A z = 0, z_W = 0}` is `z_F = e_p − A_Fᵀ μ`, `μ = (A_F A_Fᵀ)⁻¹ a_p`, and the active
/// bound on variable `w` gets the coefficient `−a_w·μ` (scaled by the coefficients).
///
/// Returns `None` where this form does not apply or loses accuracy (more equalities, nearly
/// dependent rows or active normals, two active bounds on one variable, a final point off its
/// constraints): the caller then solves the same problem with [`min_norm`].
#[must_use]
pub fn min_norm_bounds(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    bounds: &[Bound],
) -> Option<Result<QpSolution, QpError>> {
    if a.nrows() == 0
        || a.nrows() > MAX_EQUALITIES
        || b.len() != a.nrows()
        || bounds.iter().any(|c| c.var >= a.ncols())
    {
        return None;
    }
    // Dependent wrench rows reduced first, as the general solver does.
    let (a, b) = match reduce_equalities(a, b) {
        Ok(ab) => ab,
        Err(e) => return Some(Err(e)),
    };
    let (a, b) = (&a, &b);
    let (r, n) = (a.nrows(), a.ncols());
    let mut free = vec![true; n];
    let full = free_gram(a, &free)?;
    let pad = |v: &DVector<f64>| Vec6::from_fn(|i, _| if i < r { v[i] } else { 0.0 });
    let col = |c: usize| Vec6::from_fn(|i, _| if i < r { a[(i, c)] } else { 0.0 });
    // y = Aᵀ (A Aᵀ)⁻¹ b.
    let w = full.solve(&pad(b));
    let mut y = DVector::from_fn(n, |c, _| col(c).dot(&w));
    let mut active: Vec<usize> = Vec::new();
    let mut u: Vec<f64> = Vec::new();
    let scale = |j: usize, y: &DVector<f64>| {
        let c = &bounds[j];
        (c.d.abs() + c.coef.abs() * y.amax()).max(f64::MIN_POSITIVE) * 1e-12
    };
    let slack = |j: usize, y: &DVector<f64>| bounds[j].coef * y[bounds[j].var] - bounds[j].d;
    let max_iter = 20 * (n + bounds.len() + 1);
    let mut iter = 0;
    loop {
        let mut pick: Option<(usize, f64)> = None;
        for (j, c) in bounds.iter().enumerate() {
            if active.contains(&j) {
                continue;
            }
            let s = slack(j, &y);
            if s < -scale(j, &y) {
                let v = s / c.coef.abs().max(f64::MIN_POSITIVE);
                if pick.is_none_or(|(_, best)| v < best) {
                    pick = Some((j, v));
                }
            }
        }
        let Some((p, _)) = pick else {
            let drifted = active.iter().any(|&j| slack(j, &y) < -1e6 * scale(j, &y));
            let residual = (a * &y - b).amax();
            let size = b.amax() + a.amax() * y.amax();
            if drifted || residual.is_nan() || residual > 1e-6 * size.max(f64::MIN_POSITIVE) {
                return None;
            }
            return Some(Ok(QpSolution {
                y,
                active,
                multipliers: u,
            }));
        };
        let (vp, cp) = (bounds[p].var, bounds[p].coef);
        if !free[vp] {
            return None; // two bounds of one variable active: dependent normals
        }
        let mut up = 0.0;
        loop {
            iter += 1;
            if iter > max_iter {
                return Some(Err(QpError::IterationLimit));
            }
            // Projection of n_p = c_p e_p on the complement of the equalities and active
            // bounds, z = c_p (e_p − A_Fᵀ μ), μ = G_F⁻¹ a_p. Its p-th entry c_p (1 − a_pᵀ μ)
            // cancels in floating point when a_p nearly lies in the span, so it comes from
            // the Gram matrix G' of the other free columns (Sherman–Morrison): with
            // ν = G'⁻¹ a_p and q = a_pᵀ ν, μ = ν/(1 + q) and 1 − a_pᵀ μ = 1/(1 + q). Fewer
            // other free columns than rows make G' singular and that entry exactly 0.
            free[vp] = false;
            let others = free.iter().filter(|&&f| f).count();
            let reduced = if others >= r {
                Some(free_gram(a, &free)?)
            } else {
                None
            };
            free[vp] = true;
            let (mu, zp) = match reduced {
                Some(ch) => {
                    let nu = ch.solve(&col(vp));
                    let q = col(vp).dot(&nu);
                    (nu / (1.0 + q), cp / (1.0 + q))
                }
                None => (free_gram(a, &free)?.solve(&col(vp)), 0.0),
            };
            let rk: Vec<f64> = active
                .iter()
                .map(|&j| -cp * col(bounds[j].var).dot(&mu) / bounds[j].coef)
                .collect();
            let mut t1 = f64::INFINITY;
            let mut drop = None;
            for (k, &uk) in u.iter().enumerate() {
                if rk[k] > 1e-14 {
                    let t = uk / rk[k];
                    if t < t1 {
                        t1 = t;
                        drop = Some(k);
                    }
                }
            }
            let zn = cp * zp;
            let t2 = if zn > 1e-14 * cp * cp {
                -slack(p, &y) / zn
            } else {
                f64::INFINITY
            };
            if t1.is_infinite() && t2.is_infinite() {
                return Some(Err(QpError::Infeasible {
                    violated: p,
                    active: active.clone(),
                }));
            }
            let t = t1.min(t2);
            if t2.is_finite() {
                for c in 0..n {
                    if free[c] {
                        y[c] += if c == vp {
                            t * zp
                        } else {
                            -t * cp * col(c).dot(&mu)
                        };
                    }
                }
            }
            for (k, uk) in u.iter_mut().enumerate() {
                *uk -= t * rk[k];
            }
            up += t;
            if t2 <= t1 {
                active.push(p);
                u.push(up);
                free[vp] = false;
                break;
            }
            let k = drop?;
            free[bounds[active[k]].var] = true;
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

    /// `min_norm_bounds` against the QR-based `min_norm` on the same problems: random wrench
    /// matrices (3 or 6 rows, 4 to 12 columns) with lower and upper bounds of random scale,
    /// feasible and not. Where the bound form accepts a problem it must take the same steps:
    /// the same active set and violated constraint, the minimiser and multipliers to 1e-12
    /// relative (measured 1.3e-13 over these 400 problems, 145 solved and 255 infeasible or
    /// with rank-deficient equalities, none declined; the two differ only in the rounding of
    /// the projections).
    #[test]
    fn bound_form_takes_the_general_solvers_steps() {
        let mut state = 12_345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut solved, mut infeasible, mut declined) = (0, 0, 0);
        let mut worst: f64 = 0.0;
        for k in 0..400 {
            let r = if k % 2 == 0 { 6 } else { 3 };
            let n = 4 + (k % 9);
            let a = DMatrix::from_fn(r, n, |_, _| 2.0 * next() - 1.0);
            let b = DVector::from_fn(r, |_, _| 4.0 * next() - 2.0);
            let mut bounds = Vec::new();
            for i in 0..n {
                let lo = -next();
                bounds.push(Bound {
                    var: i,
                    coef: 0.5 + next(),
                    d: lo,
                });
                if next() < 0.7 {
                    bounds.push(Bound {
                        var: i,
                        coef: -(0.5 + next()),
                        d: -(0.2 + next()),
                    });
                }
            }
            let (c, d) = dense_bounds(&bounds, n);
            let general = min_norm(&a, &b, &c, &d);
            // Fewer columns than rows (rank-deficient equalities) are reduced by both solvers.
            let Some(fast) = min_norm_bounds(&a, &b, &bounds) else {
                declined += 1;
                continue;
            };
            match (general, fast) {
                (Ok(g), Ok(f)) => {
                    solved += 1;
                    assert_eq!(g.active, f.active, "problem {k}");
                    worst = worst.max((&g.y - &f.y).amax() / g.y.amax().max(1.0));
                    for (x, y) in g.multipliers.iter().zip(&f.multipliers) {
                        worst = worst.max((x - y).abs() / x.abs().max(1.0));
                    }
                }
                (Err(g), Err(f)) => {
                    infeasible += 1;
                    assert_eq!(g, f, "problem {k}");
                }
                (g, f) => panic!("problem {k}: general {g:?}, bound form {f:?}"),
            }
        }
        assert!(worst < 1e-12, "worst relative difference {worst}");
        // Both kinds of problem occur, and the bound form declines few.
        assert!(
            solved > 100 && infeasible > 100 && declined == 0,
            "{solved} {infeasible} {declined}"
        );
    }
}
