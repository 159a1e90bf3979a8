//! The entry-angle search shared by every tire model (S-5, S-9).
//!
//! docs/model.md ("The entry-angle search") defines the answer: scan `g(θ_e) = W(θ_e) − F_z` on 45 equally spaced entry
//! angles from the lower bound (+1e-6 rad) to 89°, take the first sign change from − to +,
//! refine with Brent to 1e-13 rad. [`RootSearch::Literal`] does exactly that with the fine
//! quadrature rule. [`RootSearch::Fast`] (the default) returns the same root for less work:
//! * it screens the scan with a coarse quadrature rule, deciding a grid point's sign with the
//!   fine rule whenever the coarse value lies within [`COARSE_MARGIN`] of the load;
//! * where the model guarantees that `W` increases with `θ_e` (driving slip, see
//!   [`ContactIntegrals::monotone`]) the first sign change is the only one, so it bisects the grid
//!   instead of scanning it, and accepts a warm start;
//! * it refines with a secant iteration on the fine rule started from the coarse root,
//!   safeguarded by the grid bracket, falling back to Brent there, and to the literal scan
//!   when the fine rule contradicts the screening (a pressure law with a kink can fool a
//!   coarse rule by more than the margin).
//!
//! ## The balance every solution closes
//! Whatever the path, a root is accepted only when the vertical balance closes,
//! `|W(θ_e) − F_z| ≤ BALANCE_TOL · F_z` (1e-6), checked on the fine rule at the returned
//! angle: the secant paths accept a step only below the abscissa tolerance **and** within
//! the balance, the Brent refinement continues past `|Δθ_e| ≤ 1e-13 rad` by bisection until
//! the balance closes, and [`solve_entry_angle`] checks the result once more before it
//! returns it. The one typed failure of this criterion is
//! [`ContactError::Unresolvable`]: the bracket of the root has shrunk to two adjacent
//! `f64` entry angles and neither closes the balance, i.e. no representable entry angle is
//! a root to the tolerance.
//!
//! Tests compare both strategies over the test grid.

use crate::model::ContactError;
use crate::roots::{RootError, brent_to_residual};

/// Number of scan points of the literal search (S-5).
pub const SCAN_POINTS: usize = 45;
/// Largest entry angle of the search, 89° \[rad\] (S-5).
pub const MAX_ENTRY_ANGLE_RAD: f64 = 89.0 * std::f64::consts::PI / 180.0;
/// Offset of the first scan point above the lower bound \[rad\] (S-5).
pub const LOWER_OFFSET_RAD: f64 = 1e-6;
/// Relative band around the load in which the coarse rule's sign is not trusted.
pub const COARSE_MARGIN: f64 = 0.05;
/// Abscissa tolerance of the refinement \[rad\] (S-5).
pub const ANGLE_TOL_RAD: f64 = 1e-13;
/// Relative vertical balance `|W − F_z| / F_z` that every returned solution closes [-].
pub const BALANCE_TOL: f64 = 1e-6;

/// How the entry angle is searched for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RootSearch {
    /// Coarse screening, bisection where monotone, secant refinement, warm starts.
    #[default]
    Fast,
    /// The literal 45-point scan of S-5 with the fine rule, then Brent. The reference.
    Literal,
}

/// The force integrals at one entry angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Integrals {
    /// Vertical reaction `W` \[N\], eq (13).
    pub w: f64,
    /// Drawbar pull `F_x` \[N\], eq (14).
    pub fx: f64,
    /// Torque `T` \[N·m\], eq (15).
    pub t: f64,
}

/// What a wheel geometry offers the entry-angle search: its contact integrals (13)–(15) as
/// functions of the entry angle, for one query on one soil. A new wheel geometry consists of
/// its integrals: implement this trait and call [`solve_entry_angle`], and the search (the
/// literal scan, the fast screening, warm starts, the balance check) is the built-in tires'.
///
/// Each method evaluates whole integrals at one `θ_e`, so an implementation is free to batch
/// the soil evaluations of all its quadrature nodes inside one call.
pub trait ContactIntegrals {
    /// Smallest admissible entry angle (exclusive) \[rad\]: the search starts 1e-6 rad above it.
    fn lower_bound(&self) -> f64;

    /// Whether `W(θ_e)` is guaranteed to increase with `θ_e` for this query (then the first
    /// sign change is the only one, and the search may bisect its grid and use warm starts).
    fn monotone(&self) -> bool;

    /// All integrals at `θ_e` \[rad\] by the accurate rule: the solution is balanced on these.
    fn integrals_at(&self, theta_e: f64) -> Integrals;

    /// `W(θ_e)` \[N\] by a cheaper rule, used only to screen the scan (a point whose coarse
    /// value is within 5 % of the load is decided by [`Self::integrals_at`]). Defaults to the
    /// accurate rule.
    fn coarse_w(&self, theta_e: f64) -> f64 {
        self.integrals_at(theta_e).w
    }

    /// `dW/dθ_e` \[N/rad\] at `θ_e`, when the geometry knows it; the refinement then takes
    /// Newton steps instead of secant steps. `None` (the default): secant steps.
    fn dw_dtheta_e(&self, theta_e: f64) -> Option<f64> {
        let _ = theta_e;
        None
    }

    /// Whether [`Self::w_envelope`] gives a bound (then at every `θ_e`). Default: no.
    fn has_w_envelope(&self) -> bool {
        false
    }

    /// A bound \[N\] on `W(θ)` for every admissible `θ ≤ θ_e`, so non-decreasing in `θ_e`,
    /// evaluated by the accurate rule (whose error must lie well within [`COARSE_MARGIN`]);
    /// `None` when the geometry or the soil gives none, for every `θ_e` alike, as
    /// [`Self::has_w_envelope`] says. Where `W` may not be monotone (braking), it lets a
    /// warm-started solve show that no grid point below its root carries the load without
    /// scanning them all. `None` (the default): such solves scan.
    fn w_envelope(&self, theta_e: f64) -> Option<f64> {
        let _ = theta_e;
        None
    }

    /// Name of the soil model, for errors.
    fn soil_name(&self) -> String;
}

/// A contact geometry that also has a converged reference quadrature of its integrals.
pub(crate) trait ReferenceIntegrals: ContactIntegrals {
    /// All integrals at `θ_e` \[rad\] by the converged reference rule.
    fn integrals_reference(&self, theta_e: f64) -> Integrals;
}

/// A contact seen through its reference integrals: the entry-angle search on it solves the
/// converged model.
pub(crate) struct Reference<'c, C>(pub(crate) &'c C);

impl<C: ReferenceIntegrals> ContactIntegrals for Reference<'_, C> {
    fn lower_bound(&self) -> f64 {
        self.0.lower_bound()
    }
    fn monotone(&self) -> bool {
        self.0.monotone()
    }
    fn integrals_at(&self, theta_e: f64) -> Integrals {
        self.0.integrals_reference(theta_e)
    }
    fn soil_name(&self) -> String {
        self.0.soil_name()
    }
}

/// A converged entry angle with the accurate integrals there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// Entry angle `θ_e` \[rad\], with `|W − F_z| ≤ 1e-6 F_z`.
    pub theta_e: f64,
    /// The integrals at `θ_e` (accurate rule).
    pub integrals: Integrals,
    /// `dW/dθ_e` there \[N/rad\] (the warm start of the next solve).
    pub slope: f64,
}

fn checked<C: ContactIntegrals + ?Sized>(c: &C, theta_e: f64) -> Result<Integrals, ContactError> {
    let i = c.integrals_at(theta_e);
    for (q, v) in [("W", i.w), ("Fx", i.fx), ("T", i.t)] {
        if !v.is_finite() {
            return Err(ContactError::NonFinite {
                model: c.soil_name(),
                quantity: q,
                entry_angle_rad: theta_e,
            });
        }
    }
    Ok(i)
}

fn grid<C: ContactIntegrals + ?Sized>(c: &C) -> (f64, f64) {
    let lo = c.lower_bound() + LOWER_OFFSET_RAD;
    let step = (MAX_ENTRY_ANGLE_RAD - lo) / (SCAN_POINTS - 1) as f64;
    (lo, step)
}

/// Solves `W(θ_e) = load` \[N\] for the first root from below with the strategy `search`,
/// optionally from a warm start (which changes only the cost, never the root). Every `Ok`
/// closes the balance to `1e-6 load` (module docs).
pub fn solve_entry_angle<C: ContactIntegrals + ?Sized>(
    c: &C,
    load: f64,
    search: RootSearch,
    warm: Option<crate::WarmStart>,
) -> Result<Root, ContactError> {
    let root = match search {
        RootSearch::Literal => literal(c, load),
        RootSearch::Fast => {
            let warm_root = match warm {
                Some(w) if c.monotone() => warm_secant(c, load, w)?,
                Some(w) => warm_first_root(c, load, w)?,
                None => None,
            };
            match warm_root {
                Some(root) => Ok(root),
                None => fast(c, load),
            }
        }
    }?;
    // Every path above closes the balance by construction; this is the contract's check.
    if balanced(root.integrals.w - load, load) {
        Ok(root)
    } else {
        Err(ContactError::Unresolvable {
            load_n: load,
            entry_angle_rad: root.theta_e,
            vertical_force_n: root.integrals.w,
            next_vertical_force_n: root.integrals.w,
        })
    }
}

/// Whether a residual `W − F_z` closes the balance for load `load`.
fn balanced(residual: f64, load: f64) -> bool {
    residual.abs() <= BALANCE_TOL * load
}

/// The literal S-5 algorithm with the fine rule.
fn literal<C: ContactIntegrals + ?Sized>(c: &C, load: f64) -> Result<Root, ContactError> {
    let (lo, step) = grid(c);
    let t = |k: usize| {
        if k == SCAN_POINTS - 1 {
            MAX_ENTRY_ANGLE_RAD
        } else {
            lo + step * k as f64
        }
    };
    let mut prev = checked(c, t(0))?.w - load;
    if prev > 0.0 {
        return Err(ContactError::LoadTooSmall {
            load_n: load,
            min_load_n: prev + load,
        });
    }
    let mut max_w = prev + load;
    for k in 1..SCAN_POINTS {
        let g = checked(c, t(k))?.w - load;
        max_w = max_w.max(g + load);
        if prev < 0.0 && g >= 0.0 {
            return refine_brent(c, load, t(k - 1), t(k), prev, g);
        }
        prev = g;
    }
    Err(ContactError::Buried {
        load_n: load,
        max_load_n: max_w,
    })
}

fn refine_brent<C: ContactIntegrals + ?Sized>(
    c: &C,
    load: f64,
    a: f64,
    b: f64,
    ga: f64,
    gb: f64,
) -> Result<Root, ContactError> {
    let theta_e = brent_to_residual(
        |x| c.integrals_at(x).w - load,
        (a, b),
        (ga, gb),
        ANGLE_TOL_RAD,
        BALANCE_TOL * load,
        200,
    )
    .map_err(|e| match e {
        RootError::Unrepresentable { a, fa, fb, .. } => ContactError::Unresolvable {
            load_n: load,
            entry_angle_rad: a,
            vertical_force_n: fa + load,
            next_vertical_force_n: fb + load,
        },
        e => ContactError::Root(e),
    })?
    .0;
    let integrals = checked(c, theta_e)?;
    Ok(Root {
        theta_e,
        integrals,
        slope: (gb - ga) / (b - a),
    })
}

/// Sign of `g` at a grid point: the coarse rule unless it is within the margin of the load.
fn decided_sign<C: ContactIntegrals + ?Sized>(
    c: &C,
    load: f64,
    theta: f64,
) -> Result<(f64, bool), ContactError> {
    let gc = c.coarse_w(theta) - load;
    if gc.abs() > COARSE_MARGIN * load.max((gc + load).abs()) {
        return Ok((gc, gc > 0.0));
    }
    let gf = checked(c, theta)?.w - load;
    Ok((gf, gf >= 0.0))
}

/// Grid point `k` of the scan that starts at `lo` with spacing `step`.
fn grid_point(lo: f64, step: f64, k: usize) -> f64 {
    if k == SCAN_POINTS - 1 {
        MAX_ENTRY_ANGLE_RAD
    } else {
        lo + step * k as f64
    }
}

/// Most grid points below a warm root that [`warm_first_root`] decides one by one before it
/// gives up and scans.
const MAX_WARM_WALK: usize = 8;

/// A warm start where `W` may not be monotone. The secant's root `θ*` lies in the bracket
/// the screened scan of [`fast`] refines, and is accepted, when the grid point `t_k` at or
/// above `θ*` decides positive and every grid point below decides negative. Those well
/// below are settled together by the envelope: [`ContactIntegrals::w_envelope`] below
/// `(1 − COARSE_MARGIN) F_z` at `t_j` puts the exact `W` below that at every `t_i ≤ t_j`,
/// so far below the load that both rules decide negative there. The few grid points near
/// `θ*` are decided one by one, as the scan decides them. `None` sends the caller to the
/// scan.
fn warm_first_root<C: ContactIntegrals + ?Sized>(
    c: &C,
    load: f64,
    warm: crate::WarmStart,
) -> Result<Option<Root>, ContactError> {
    if !c.has_w_envelope() {
        return Ok(None);
    }
    let (lo, step) = grid(c);
    let Some(root) = warm_secant(c, load, warm)? else {
        return Ok(None);
    };
    let t = |k: usize| grid_point(lo, step, k);
    let mut k = (((root.theta_e - lo) / step).ceil().max(1.0) as usize).min(SCAN_POINTS - 1);
    while k > 1 && t(k - 1) >= root.theta_e {
        k -= 1;
    }
    while k < SCAN_POINTS - 1 && t(k) < root.theta_e {
        k += 1;
    }
    if t(k) < root.theta_e || !decided_sign(c, load, t(k))?.1 {
        return Ok(None);
    }
    for j in (0..k).rev() {
        match c.w_envelope(t(j)) {
            Some(u) if u < (1.0 - COARSE_MARGIN) * load => return Ok(Some(root)),
            Some(_) => {}
            None => return Ok(None),
        }
        if k - j > MAX_WARM_WALK || decided_sign(c, load, t(j))?.1 {
            return Ok(None);
        }
    }
    Ok(Some(root))
}

fn fast<C: ContactIntegrals + ?Sized>(c: &C, load: f64) -> Result<Root, ContactError> {
    let (lo, step) = grid(c);
    let t = |k: usize| grid_point(lo, step, k);
    let (g0, pos0) = decided_sign(c, load, t(0))?;
    if pos0 && g0 > 0.0 {
        let w = checked(c, t(0))?.w;
        if w > load {
            return Err(ContactError::LoadTooSmall {
                load_n: load,
                min_load_n: w,
            });
        }
    }
    // Index of the first grid point with g >= 0, and g at it and at the point before.
    let (k, g_lo, g_hi) = if c.monotone() {
        let (g_top, pos_top) = decided_sign(c, load, t(SCAN_POINTS - 1))?;
        if !pos_top {
            let w = checked(c, t(SCAN_POINTS - 1))?.w;
            return Err(ContactError::Buried {
                load_n: load,
                max_load_n: w,
            });
        }
        // Invariant: sign(lo_k) negative, sign(hi_k) positive.
        let (mut lo_k, mut hi_k, mut g_lo, mut g_hi) = (0usize, SCAN_POINTS - 1, g0, g_top);
        while hi_k - lo_k > 1 {
            let mid = (lo_k + hi_k) / 2;
            let (g, pos) = decided_sign(c, load, t(mid))?;
            if pos {
                hi_k = mid;
                g_hi = g;
            } else {
                lo_k = mid;
                g_lo = g;
            }
        }
        (hi_k, g_lo, g_hi)
    } else {
        let mut prev = g0;
        let mut found = None;
        let mut max_w = f64::NEG_INFINITY;
        let mut arg_max = 0;
        for k in 1..SCAN_POINTS {
            let (g, pos) = decided_sign(c, load, t(k))?;
            if g + load > max_w {
                max_w = g + load;
                arg_max = k;
            }
            if pos {
                found = Some((k, prev, g));
                break;
            }
            prev = g;
        }
        match found {
            Some(f) => f,
            None => {
                let w = checked(c, t(arg_max))?.w;
                return Err(ContactError::Buried {
                    load_n: load,
                    max_load_n: w,
                });
            }
        }
    };
    let (a, b) = (t(k - 1), t(k));
    // Root of the coarse rule inside the bracket (Illinois false position), which lies within
    // the coarse rule's error of the fine root; then the fine secant from there.
    let (start, slope_coarse) = coarse_root(c, load, a, b);
    let slope_guess = if slope_coarse.is_finite() && slope_coarse > 0.0 {
        slope_coarse
    } else {
        (g_hi - g_lo) / (b - a)
    };
    if let Some(root) = secant(c, load, start, slope_guess, (a, b))? {
        return Ok(root);
    }
    let ga = checked(c, a)?.w - load;
    let gb = checked(c, b)?.w - load;
    if ga < 0.0 && gb >= 0.0 {
        return refine_brent(c, load, a, b, ga, gb);
    }
    // The coarse screening misjudged a sign (a pressure law with a kink, a near-tangent
    // root): the fine rule does not bracket here, so the answer is the literal scan's.
    literal(c, load)
}

/// Illinois false position on the coarse rule in `[a, b]`; returns the midpoint when the
/// coarse rule does not bracket a root there. Also returns the last secant slope.
fn coarse_root<C: ContactIntegrals + ?Sized>(c: &C, load: f64, a: f64, b: f64) -> (f64, f64) {
    let (mut a, mut b) = (a, b);
    let mut fa = c.coarse_w(a) - load;
    let mut fb = c.coarse_w(b) - load;
    if !(fa < 0.0 && fb > 0.0) {
        return (0.5 * (a + b), f64::NAN);
    }
    let mut side = 0i8;
    let mut x = a;
    for _ in 0..12 {
        x = (a * fb - b * fa) / (fb - fa);
        let fx = c.coarse_w(x) - load;
        if (b - a).abs() <= 1e-10 || fx == 0.0 {
            break;
        }
        if fx < 0.0 {
            a = x;
            fa = fx;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = x;
            fb = fx;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if (fx / ((fb - fa) / (b - a))).abs() <= 1e-10 {
            break;
        }
    }
    (x, (fb - fa) / (b - a))
}

fn warm_secant<C: ContactIntegrals + ?Sized>(
    c: &C,
    load: f64,
    warm: crate::WarmStart,
) -> Result<Option<Root>, ContactError> {
    let lo = c.lower_bound() + LOWER_OFFSET_RAD;
    let ok = warm.entry_angle_rad.is_finite()
        && warm.entry_angle_rad > lo
        && warm.entry_angle_rad < MAX_ENTRY_ANGLE_RAD
        && warm.slope_n_per_rad.is_finite()
        && warm.slope_n_per_rad > 0.0;
    if !ok {
        return Ok(None);
    }
    secant(
        c,
        load,
        warm.entry_angle_rad,
        warm.slope_n_per_rad,
        (lo, MAX_ENTRY_ANGLE_RAD),
    )
}

/// Secant iteration on the fine rule from `x0` with an initial slope, kept inside `bounds`.
/// `None` when it leaves the bounds or does not converge (the caller falls back).
fn secant<C: ContactIntegrals + ?Sized>(
    c: &C,
    load: f64,
    x0: f64,
    slope0: f64,
    bounds: (f64, f64),
) -> Result<Option<Root>, ContactError> {
    let mut x = x0;
    let mut i = checked(c, x)?;
    let mut g = i.w - load;
    let mut slope = slope0;
    for _ in 0..30 {
        if !(slope.is_finite() && slope > 0.0) {
            return Ok(None);
        }
        let step = g / slope;
        // Converged when the next Newton step would be below the abscissa tolerance (the
        // criterion of Brent's |Δθ_e| ≤ 1e-13 rad) and the balance closes, or the residual
        // is at rounding level. A step below the tolerance with an open balance means the
        // slope is wrong or `W` is noisy: the caller falls back to the bracketing search.
        if g.abs() <= 1e-14 * load || (step.abs() <= ANGLE_TOL_RAD && balanced(g, load)) {
            return Ok(Some(Root {
                theta_e: x,
                integrals: i,
                slope,
            }));
        }
        if step.abs() <= ANGLE_TOL_RAD {
            return Ok(None);
        }
        let x_new = x - step;
        if !(x_new > bounds.0 && x_new <= bounds.1) {
            return Ok(None);
        }
        let i_new = checked(c, x_new)?;
        let g_new = i_new.w - load;
        let dx = x_new - x;
        if let Some(d) = c.dw_dtheta_e(x_new) {
            slope = d;
        } else if (g_new - g).abs() > 0.0 {
            slope = (g_new - g) / dx;
        }
        x = x_new;
        i = i_new;
        g = g_new;
    }
    // Stalled at the noise floor of the quadrature sum: accept a residual of 1e-9 of the load
    // (inside the balance tolerance).
    Ok((g.abs() <= 1e-9 * load).then_some(Root {
        theta_e: x,
        integrals: i,
        slope,
    }))
}
