//! Brent's root finder on a bracket, with a typed error when the bracket is not one.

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
}
