//! Brent's root finder on a bracket, with a typed error when the bracket is not one, and the
//! golden-section minimiser of a unimodal function on an interval.

/// Why a bracketed root search failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RootError {
    /// `f(a)` and `f(b)` have the same sign (or one is not finite).
    #[error("interval [{a}, {b}] does not bracket a root: f(a) = {fa}, f(b) = {fb}")]
    NotBracketed {
        /// Left end.
        a: f64,
        /// Right end.
        b: f64,
        /// `f(a)`.
        fa: f64,
        /// `f(b)`.
        fb: f64,
    },
    /// The bracket shrank to two adjacent floating-point numbers and neither end meets the
    /// residual tolerance: no representable abscissa is a root to that tolerance.
    #[error(
        "no representable root: f({a}) = {fa} and f({b}) = {fb} at adjacent floats, \
         both above the residual tolerance {ftol}"
    )]
    Unrepresentable {
        /// Lower end of the final bracket.
        a: f64,
        /// Upper end (the next float above `a`).
        b: f64,
        /// `f(a)`.
        fa: f64,
        /// `f(b)`.
        fb: f64,
        /// The residual tolerance that neither end met.
        ftol: f64,
    },
    /// The iteration budget ran out before the tolerance was met.
    #[error("no convergence after {iterations} iterations (bracket width {width})")]
    NoConvergence {
        /// Iterations used.
        iterations: u32,
        /// Remaining bracket width.
        width: f64,
    },
}

/// Finds a root of `f` in `[a, b]` with Brent's method (inverse quadratic interpolation,
/// secant and bisection), to an absolute tolerance `tol` on the abscissa. `fa`, `fb` are
/// `f(a)`, `f(b)` if already known.
pub fn brent(
    f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
    max_iter: u32,
) -> Result<f64, RootError> {
    brent_to_residual(f, (a, b), (fa, fb), tol, f64::INFINITY, max_iter).map(|(x, _)| x)
}

/// Brent's method that stops only when **both** the abscissa is within `xtol` and
/// `|f| ≤ ftol`: once the bracket is narrower than `xtol` while the residual is still larger,
/// it bisects on to the float resolution. Returns the root and `f` there, or
/// [`RootError::Unrepresentable`] when the bracket ends are adjacent floats and neither meets
/// `ftol` (a root to that tolerance is not representable in `f64`). `bracket` is `(a, b)`,
/// `values` is `(f(a), f(b))`; with `ftol = ∞` this is [`brent`].
pub fn brent_to_residual(
    mut f: impl FnMut(f64) -> f64,
    bracket: (f64, f64),
    values: (f64, f64),
    xtol: f64,
    ftol: f64,
    max_iter: u32,
) -> Result<(f64, f64), RootError> {
    let ((mut a, mut b), (mut fa, mut fb)) = (bracket, values);
    let tol = xtol;
    if !(fa.is_finite() && fb.is_finite()) || fa * fb > 0.0 {
        return Err(RootError::NotBracketed { a, b, fa, fb });
    }
    if fa == 0.0 {
        return Ok((a, fa));
    }
    if fb == 0.0 {
        return Ok((b, fb));
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if fb * fc > 0.0 {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if fb == 0.0 || (xm.abs() <= tol1 && fb.abs() <= ftol) {
            return Ok((b, fb));
        }
        if xm.abs() <= tol1 {
            // The abscissa has converged but the residual has not: bisect to the float
            // resolution, keeping the best end.
            return bisect_to_residual(&mut f, (b, c), (fb, fc), ftol);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            // Exact equality: `c` was assigned from `a` (bisection step), not computed.
            #[allow(clippy::float_cmp)]
            let secant_only = a == c;
            if secant_only {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(RootError::NotBracketed { a, b, fa, fb });
        }
    }
    Err(RootError::NoConvergence {
        iterations: max_iter,
        width: (c - b).abs(),
    })
}

/// Bisection of the bracket `(x0, x1)` (either order, opposite signs) until `|f| ≤ ftol` at
/// an end or a midpoint, or the ends are adjacent floats.
fn bisect_to_residual(
    f: &mut impl FnMut(f64) -> f64,
    ends: (f64, f64),
    values: (f64, f64),
    ftol: f64,
) -> Result<(f64, f64), RootError> {
    let ((mut lo, mut hi), (mut flo, mut fhi)) = if ends.0 <= ends.1 {
        (ends, values)
    } else {
        ((ends.1, ends.0), (values.1, values.0))
    };
    // At most ~64 halvings reach adjacent floats from any finite bracket.
    for _ in 0..2100 {
        let best = if flo.abs() <= fhi.abs() {
            (lo, flo)
        } else {
            (hi, fhi)
        };
        if best.1.abs() <= ftol {
            return Ok(best);
        }
        let mid = lo + 0.5 * (hi - lo);
        if !(mid > lo && mid < hi) {
            return Err(RootError::Unrepresentable {
                a: lo,
                b: hi,
                fa: flo,
                fb: fhi,
                ftol,
            });
        }
        let fm = f(mid);
        if !fm.is_finite() {
            return Err(RootError::NotBracketed {
                a: lo,
                b: hi,
                fa: flo,
                fb: fhi,
            });
        }
        if (fm < 0.0) == (flo < 0.0) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
            fhi = fm;
        }
    }
    Err(RootError::NoConvergence {
        iterations: 2100,
        width: hi - lo,
    })
}

/// Golden-section search for a minimum of `f` on `[lo, hi]`, stopping when the bracket is no
/// wider than `tol` (same units as `x`). `f` may fail (the error is returned at once) and may
/// return `+∞` for an infeasible point, which the search treats as larger than any value.
/// Ties keep the left point (`f(x1) ≤ f(x2)` keeps `[lo, x2]`). Returns the smallest value
/// evaluated, its abscissa and the number of evaluations; the caller that wants more of an
/// evaluation than its value (a solved state) keeps it in `f`.
///
/// The search needs no derivatives and keeps a bracket: the optimum of a function that is
/// unimodal on `[lo, hi]` stays inside it, so the answer is within `tol` of it.
pub fn golden_section<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    lo: f64,
    hi: f64,
    tol: f64,
) -> Result<Minimum, E> {
    // `1/φ = (√5 − 1)/2`, the golden section's shrink factor per step.
    let inv_phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (lo, hi);
    let mut x1 = hi - inv_phi * (hi - lo);
    let mut x2 = lo + inv_phi * (hi - lo);
    let mut f1 = f(x1)?;
    let mut f2 = f(x2)?;
    let mut best = if f2 < f1 {
        Minimum {
            x: x2,
            value: f2,
            evaluations: 2,
        }
    } else {
        Minimum {
            x: x1,
            value: f1,
            evaluations: 2,
        }
    };
    while hi - lo > tol {
        let (x, fx) = if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - inv_phi * (hi - lo);
            f1 = f(x1)?;
            (x1, f1)
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + inv_phi * (hi - lo);
            f2 = f(x2)?;
            (x2, f2)
        };
        best.evaluations += 1;
        if fx < best.value {
            (best.x, best.value) = (x, fx);
        }
    }
    Ok(best)
}

/// The result of [`golden_section`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Minimum {
    /// Abscissa of the smallest value evaluated.
    pub x: f64,
    /// That value (`+∞` when every point evaluated was infeasible).
    pub value: f64,
    /// Evaluations of `f`.
    pub evaluations: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_roots_of_smooth_and_steep_functions() {
        type Case = (fn(f64) -> f64, f64, f64, f64);
        let cases: [Case; 3] = [
            (|x| x * x - 2.0, 0.0, 2.0, std::f64::consts::SQRT_2),
            (|x| x.cos() - x, 0.0, 1.0, 0.739_085_133_215_160_6),
            (|x| (x - 0.3).powi(3), 0.0, 1.0, 0.3),
        ];
        for (f, a, b, root) in cases {
            let x = brent(f, a, b, f(a), f(b), 1e-14, 200).expect("bracketed");
            assert!((x - root).abs() < 1e-9, "{x} vs {root}");
        }
    }

    #[test]
    fn residual_tolerance_is_met_past_the_abscissa_tolerance() {
        // A steep function: |Δx| ≤ 1e-6 leaves |f| up to 1e3, so the residual decides.
        let f = |x: f64| 1e9 * (x - 0.123_456_789);
        let (x, fx) = brent_to_residual(f, (0.0, 1.0), (f(0.0), f(1.0)), 1e-6, 1e-3, 200)
            .expect("representable");
        assert!(fx.abs() <= 1e-3, "f = {fx} at {x}");
    }

    #[test]
    fn unrepresentable_root_is_a_typed_error() {
        // A jump between two adjacent floats: no abscissa has |f| ≤ 0.5.
        let x0 = 0.3f64;
        let x1 = f64::from_bits(x0.to_bits() + 1);
        let f = move |x: f64| if x <= x0 { -1.0 } else { 1.0 };
        let err = brent_to_residual(f, (0.0, 1.0), (-1.0, 1.0), 1e-13, 0.5, 200).unwrap_err();
        match err {
            RootError::Unrepresentable { a, b, .. } => {
                assert_eq!((a.to_bits(), b.to_bits()), (x0.to_bits(), x1.to_bits()));
            }
            e => panic!("{e:?}"),
        }
    }

    #[test]
    fn rejects_a_non_bracket() {
        let err = brent(|x| x * x + 1.0, -1.0, 1.0, 2.0, 2.0, 1e-12, 50).unwrap_err();
        assert!(matches!(err, RootError::NotBracketed { .. }));
    }

    #[test]
    fn golden_section_brackets_the_minimum_of_a_unimodal_function() {
        // (x − 0.3)² + 1 on [0, 1]: the minimum is within the final bracket width.
        let m = golden_section(
            |x: f64| Ok::<_, ()>((x - 0.3).powi(2) + 1.0),
            0.0,
            1.0,
            1e-8,
        )
        .expect("infallible");
        assert!((m.x - 0.3).abs() < 1e-8, "{m:?}");
        assert!(m.value >= 1.0 && m.value - 1.0 < 1e-15);
        // Each step shrinks the bracket by 1/φ: ln(1e-8)/ln(0.618) ≈ 38.3 steps after two.
        assert_eq!(m.evaluations, 2 + 39);
    }

    #[test]
    fn golden_section_treats_infinity_as_infeasible_and_passes_errors_on() {
        // Feasible only right of 0.5, decreasing there: the minimum is at the right end.
        let f = |x: f64| Ok::<_, ()>(if x < 0.5 { f64::INFINITY } else { -x });
        let m = golden_section(f, 0.0, 1.0, 1e-6).expect("infallible");
        assert!(m.x > 1.0 - 1e-6 && m.value.is_finite());
        let err = golden_section(|_| Err::<f64, _>("no"), 0.0, 1.0, 1e-3).unwrap_err();
        assert_eq!(err, "no");
    }
}
