//! # Traction reserve and mobility of one torque distribution (docs/model.md, "Mobility maps")
//!
//! The force balance `R(T_tot)` of V-11 (drawbar pulls minus drag and grade resistance) is
//! not monotone: near the traction limit more torque can buy less pull (slip sinkage), so
//! `R` has a maximum and, close to the limit, two close roots. A root search that steps in
//! `T_tot` can step over both. Here the maximum is bracketed instead:
//!
//! 1. the feasible torques `[0, T_edge]`: `T_edge` is the torque cap (`T_max`, or with two
//!    axles the front lift) when the wheels still balance there, else the saturation edge (an axle needs a
//!    slip above `s_max`), found by bisection to [`COARSE_EDGE_REL`]` · T_cap`, and further
//!    to [`EDGE_TOL_NM`] when the maximum lies at it;
//! 2. `R` on [`SAMPLES`] equal steps of `[0, T_edge]`;
//! 3. the largest sample: at `T_edge` the maximum is there, bounded by that limit; inside,
//!    the golden-section minimiser of [`tire::roots`] on `−R` over its two neighbouring
//!    steps, to a width of
//!    [`MAX_WIDTH_REL`]` · T_edge` (the maximum is flat: `R*` is then exact to about
//!    `½ |R''| (MAX_WIDTH_REL T_edge)²`, hundredths of a newton on the soils shipped).
//!
//! The distribution *goes* when `R* = max R ≥ 0`. Its steady state is then the first root of `R`:
//! between the first sample with `R ≥ 0` (or the maximum) and the sample before it, by the
//! same secant and Brent steps as [`super::steady_state`].
//!
//! The **traction reserve** is the largest extra drawbar load `F_h` \[N\] the distribution
//! sustains at that speed and grade: `F_h` pulls back at the hitch height `h_h` and joins the
//! resistance, and its moment `(h_h − R_u) F_h` about the axle line enters the pitch balance
//! of the loads (determinate or joint), moving load from the front axles to the rear ones. It is the root `F* > 0` of `g(F) = max_T R(T; F)`: secant
//! steps from `F = 0` and `F = R*` until `g ≤ 0` (a load under which the wheels have no
//! feasible torque counts as `g = −∞`), then regula falsi (Illinois) on the bracket, to
//! [`HITCH_TOL_N`]. The load transfer changes the pull by up to a third of `F_h` per metre
//! of arm, so a plain fixed-point iteration `F ← F + g(F)` would diverge for high hitches.
//! With the hitch at the axle height the loads do not depend on `F_h` and `F* = R*` at once.
//! A distribution that does not go has the reserve `R* < 0`, the deficit of the unloaded vehicle
//! (a deficit is not a load on the hitch).

use super::loads::Carry;
use super::solve::{Point, Probe, Problem};
use super::{Axle, SteadyError, SteadyState, TORQUE_TOL_NM};
use crate::axles::{Distribution, MAX_AXLES};
use crate::params::{Chassis, RunConfig};
use tire::Contact;
use tire::roots::golden_section;

/// Equal steps of `[0, T_edge]` on which `R` is sampled before its maximum is refined.
pub const SAMPLES: usize = 16;

/// Width of the golden-section bracket at which the maximum is accepted, relative to
/// `T_edge` [-].
pub const MAX_WIDTH_REL: f64 = 1e-3;

/// Accepted balance `|max_T R(T; F_h)|` at the reserve \[N\].
pub const HITCH_TOL_N: f64 = 1e-3;

/// Evaluations of `max_T R(T; F_h)` in the search for the reserve before giving up.
const MAX_HITCH_ITER: u32 = 60;

/// Width to which the edge of the feasible torques is bisected when the maximum lies at it
/// \[N m\].
pub const EDGE_TOL_NM: f64 = 10.0 * TORQUE_TOL_NM;

/// Width to which the edge is bisected first, relative to the torque cap [-].
pub const COARSE_EDGE_REL: f64 = 1e-2;

/// What bounds the traction of a distribution: where the maximum of `R(T_tot)` lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TractionLimit {
    /// The maximum is at the saturation edge: one more N m and this axle's wheels would need
    /// a slip above `s_max` (`slip_limit`).
    Slip(Axle),
    /// The maximum is at the driveline's torque limit `T_max` (`torque_cap`).
    TorqueCap,
    /// The maximum is where a wheel load falls to 10 N (`wheel_lift`): with two axles the
    /// front under the drive-torque reaction, with more any axle the joint loads lift.
    WheelLift,
    /// The maximum is where the tire model finds no contact for this axle, for example a
    /// buried wheel (`tire_failure`).
    TireFailure(Axle),
    /// The maximum is inside the feasible torques: more torque gives less pull
    /// (`peak_pull`; a distribution whose peak is below zero has `no_equilibrium`).
    PeakPull,
}

impl TractionLimit {
    /// The limit's name: `slip_limit`, `torque_cap`, `wheel_lift`, `tire_failure` or
    /// `peak_pull`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Slip(_) => "slip_limit",
            Self::TorqueCap => "torque_cap",
            Self::WheelLift => "wheel_lift",
            Self::TireFailure(_) => "tire_failure",
            Self::PeakPull => "peak_pull",
        }
    }

    /// The status of a distribution that does not go because of this limit: the limit's name, but
    /// `no_equilibrium` for an interior peak.
    pub fn status(self) -> &'static str {
        match self {
            Self::PeakPull => "no_equilibrium",
            other => other.as_str(),
        }
    }

    /// The axle the limit concerns, if it concerns one.
    pub fn axle(self) -> Option<Axle> {
        match self {
            Self::Slip(a) | Self::TireFailure(a) => Some(a),
            _ => None,
        }
    }
}

impl std::fmt::Display for TractionLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The traction reserve of one torque distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractionReserve {
    /// The largest extra drawbar load the distribution sustains `R*` \[N\]; negative when even
    /// without one the wheels cannot balance drag and grade (the deficit).
    pub reserve_n: f64,
    /// What bounds it.
    pub limit: TractionLimit,
    /// The hitch height used `h_h` \[m\] (the vehicle file's, else the axle height `R_u`).
    pub hitch_height_m: f64,
    /// The operating point at the maximum with the load `reserve_n` on the hitch: its
    /// `useful_power_w` includes the drawbar power and its `residual_n` is the balance with
    /// that load (zero to [`HITCH_TOL_N`]).
    pub at_max: SteadyState,
    /// Evaluations of `max_T R(T; F_h)` (1 with the hitch at the axle height, or when the
    /// distribution does not go).
    pub iterations: u32,
}

/// Whether a distribution goes, its steady state and its traction reserve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mobility {
    /// The steady state with no extra load; `Some` exactly when `R* ≥ 0`.
    pub steady: Option<SteadyState>,
    /// The maximum of `R` with no extra load `max_T R(T)` \[N\] (its sign decides `go`).
    pub max_residual_n: f64,
    /// What bounds that maximum (for a distribution that does not go, its binding limit).
    pub limit: TractionLimit,
    /// The traction reserve.
    pub reserve: TractionReserve,
}

impl Mobility {
    /// Whether the distribution has a steady state within the slip limit and the torque cap.
    pub fn goes(&self) -> bool {
        self.steady.is_some()
    }
}

/// Whether `distribution` goes at `run.target_speed` on slope `run.slope_rad`, its steady
/// state and its traction reserve (module docs), for 2 to 5 axles, on `contact` as for
/// [`super::steady_state`]. The hitch is at the vehicle file's height, else at the axle
/// height `R_u`.
///
/// Unlike [`super::steady_state`], a distribution whose `R(T)` peaks above zero between two close
/// roots is found to go. Errors: bad input, a numerical failure, and the outcomes that leave
/// no feasible torque at all (the wheels fail already at `T_tot = 0`:
/// [`SteadyError::FailedTraction`], [`SteadyError::WheelLift`], [`SteadyError::AxleLifted`],
/// [`SteadyError::Contact`], [`SteadyError::NoSlipRoot`]) or that need braking
/// ([`SteadyError::NeedsBraking`]).
///
/// # Example
/// The V-15 test tire's pull is linear in the torque, so the reserve sits at a limit:
/// ```
/// # use tire::{ContactError, ContactQuery, ContactSolution, TireMode, TireModel, WarmStart};
/// # use terrain::SoilModel;
/// # #[derive(Debug)] struct Linear;
/// # impl TireModel for Linear {
/// #     fn solve(&self, _: &dyn SoilModel, q: &ContactQuery, _: Option<WarmStart>)
/// #         -> Result<ContactSolution, ContactError> {
/// #         let (f, s) = (q.load_n, q.slip);
/// #         let mut sol = ContactSolution::new(TireMode::Rigid, *q, 0.4);
/// #         sol.vertical_force_n = f;
/// #         sol.drawbar_pull_n = (-0.05 + 0.5 * s) * f;
/// #         sol.torque_nm = 0.4 * 0.5 * s * f;
/// #         sol.slope_n_per_rad = 1.0;
/// #         Ok(sol)
/// #     }
/// #     fn mode(&self) -> TireMode { TireMode::Rigid }
/// #     fn radius_m(&self) -> f64 { 0.4 }
/// #     fn width_m(&self) -> f64 { 0.265 }
/// # }
/// # #[derive(Debug)] struct NoSoil;
/// # impl SoilModel for NoSoil {
/// #     fn normal_stress(&self, _: f64, _: &terrain::SoilLoading) -> f64 { 0.0 }
/// #     fn shear_stress(&self, _: f64, _: f64, _: &terrain::SoilLoading) -> f64 { 0.0 }
/// #     fn prepare(&self, l: terrain::SoilLoading)
/// #         -> Result<terrain::SoilLoading, terrain::ParamError> { Ok(l) }
/// # }
/// use vehicle::{Chassis, RunConfig, RunParams, TractionLimit, VehicleParams};
/// let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/vehicles/suv_table4.toml"))?;
/// let chassis = Chassis::try_from(toml::from_str::<VehicleParams>(&text)?)?;
/// let run = RunConfig::try_from(RunParams { split_rear_pct: 50.0, target_speed_kmh: 25.0,
///     initial_speed_kmh: 20.0, grade: 0.10, inflation_kpa: 240.0, dt_s: 2e-3, t_end_s: 40.0 })?;
/// let contact = tire::DirectContact::new(&Linear, &NoSoil);
/// let m = vehicle::mobility(&chassis, &run, &vehicle::Distribution::two_axle(0.5)?, &contact)?;
/// assert!(m.goes() && m.reserve.reserve_n > 0.0);
/// assert!(matches!(m.reserve.limit, TractionLimit::Slip(_) | TractionLimit::TorqueCap));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn mobility(
    chassis: &Chassis,
    run: &RunConfig,
    distribution: &Distribution,
    contact: &dyn Contact,
) -> Result<Mobility, SteadyError> {
    // The determinate loads take exactly two axles, the joint ones up to `MAX_AXLES`.
    if chassis.axle_count() == 2 {
        mobility_with::<2>(chassis, run, distribution, contact)
    } else {
        mobility_with::<MAX_AXLES>(chassis, run, distribution, contact)
    }
}

/// [`mobility`] on a problem of capacity `M` axles.
fn mobility_with<const M: usize>(
    chassis: &Chassis,
    run: &RunConfig,
    distribution: &Distribution,
    contact: &dyn Contact,
) -> Result<Mobility, SteadyError> {
    let mut problem = Problem::<M>::new(chassis, run, distribution, contact)?;
    let hitch_height_m = chassis.hitch_height_m().unwrap_or(contact.radius_m());
    mobility_of(
        &mut problem,
        hitch_height_m,
        contact.radius_m(),
        &mut Carry::default(),
    )
}

/// Whether the problem `b` goes, its steady state and its traction reserve with the hitch at
/// `hitch_height_m` \[m\] and the axle line at `r_u` \[m\] (module docs).
fn mobility_of<const M: usize>(
    b: &mut Problem<'_, M>,
    hitch_height_m: f64,
    r_u: f64,
    carry: &mut Carry<M>,
) -> Result<Mobility, SteadyError> {
    let arm = hitch_height_m - r_u;
    let m0 = maximum(b, carry)?;
    let max_residual_n = m0.best.residual();
    let steady = if max_residual_n >= 0.0 {
        Some(first_root(b, &m0, carry)?)
    } else {
        None
    };

    // The reserve: the root of g(F) = max_T R(T; F) (module docs).
    // Exact comparison: an arm of exactly zero (the default) moves no load.
    #[allow(clippy::float_cmp)]
    let (force, at, limit, iterations) = if arm == 0.0 || max_residual_n <= 0.0 {
        // No load moves, or the distribution does not go: its reserve is the deficit max R < 0 of
        // the unloaded vehicle (a deficit is not a load on the hitch).
        (max_residual_n, m0.best, m0.limit, 1)
    } else {
        hitch_root(b, arm, &m0, carry)?
    };
    // The operating point carries the load it was solved with; its residual is the balance
    // with the final load.
    let solved_with = b.hitch_force();
    b.set_hitch(force, arm);
    let mut at = at;
    at.shift_residual(-(force - solved_with));
    let at_max = b.state(&at);
    Ok(Mobility {
        steady,
        max_residual_n,
        limit: m0.limit,
        reserve: TractionReserve {
            reserve_n: force,
            limit,
            hitch_height_m,
            at_max,
            iterations,
        },
    })
}

/// One evaluation of `g(F) = max_T R(T; F)`: the load, `g` (`−∞` when the wheels have no
/// feasible torque under that load), and the maximum's point and limit.
#[derive(Clone, Copy)]
struct HitchPoint<P> {
    force: f64,
    g: f64,
    at: Option<(P, TractionLimit)>,
}

fn hitch_point<const M: usize>(
    b: &mut Problem<'_, M>,
    force: f64,
    arm: f64,
    carry: &mut Carry<M>,
) -> Result<HitchPoint<Point<M>>, SteadyError> {
    b.set_hitch(force, arm);
    match maximum(b, carry) {
        Ok(m) => Ok(HitchPoint {
            force,
            g: m.best.residual(),
            at: Some((m.best, m.limit)),
        }),
        Err(e) if e.is_infeasible() => Ok(HitchPoint {
            force,
            g: f64::NEG_INFINITY,
            at: None,
        }),
        Err(e) => Err(e),
    }
}

/// The traction reserve of a problem that goes (`g(0) = R* > 0`, `m0`) with the hitch `arm`
/// \[m\] above the axle line: the root `F* > 0` of `g(F) = max_T R(T; F)` (the load itself,
/// less or more pull from the load it moves to the rear). From `F = 0` and `F = R*` (the
/// answer without transfer), secant steps forward until `g ≤ 0` (a load the wheels cannot
/// take at all counts as `g = −∞`), then regula falsi (Illinois) on the bracket, to
/// [`HITCH_TOL_N`]. Returns the load, the point at the maximum it was solved with, what
/// bounds that maximum, and the evaluations of `g`.
fn hitch_root<const M: usize>(
    b: &mut Problem<'_, M>,
    arm: f64,
    m0: &Maximum<M>,
    carry: &mut Carry<M>,
) -> Result<(f64, Point<M>, TractionLimit, u32), SteadyError> {
    debug_assert!(m0.best.residual() > 0.0);
    let done =
        |p: HitchPoint<Point<M>>, n: u32| p.at.map(|(point, limit)| (p.force, point, limit, n));
    let mut lower = HitchPoint {
        force: 0.0,
        g: m0.best.residual(),
        at: Some((m0.best, m0.limit)),
    };
    let mut upper = hitch_point(b, m0.best.residual(), arm, carry)?;
    let mut n = 2;
    let fail = |width: f64| -> SteadyError {
        tire::roots::RootError::NoConvergence {
            iterations: MAX_HITCH_ITER,
            width,
        }
        .into()
    };
    // Secant steps (at most four times the last step, at least doubling the load when the
    // secant does not point forward) until g falls to zero or below.
    while upper.g > 0.0 {
        if upper.g <= HITCH_TOL_N {
            return done(upper, n).ok_or_else(|| fail(upper.g));
        }
        let last = upper.force - lower.force;
        let secant = -upper.g * last / (upper.g - lower.g);
        let step = if secant.is_finite() && secant > 0.0 {
            secant.min(4.0 * last.abs() + 1.0)
        } else {
            upper.force.abs().max(1.0)
        };
        let c = hitch_point(b, upper.force + step, arm, carry)?;
        n += 1;
        if n > MAX_HITCH_ITER {
            return Err(fail(c.g.abs()));
        }
        (lower, upper) = (upper, c);
    }
    // Illinois on the bracket: g(lo) > 0 ≥ g(hi); an end kept twice has its value halved.
    let (mut lo, mut hi) = (lower, upper);
    let (mut g_lo, mut g_hi) = (lo.g, hi.g);
    let mut kept_hi_last = None;
    loop {
        if lo.g.abs() <= HITCH_TOL_N {
            return done(lo, n).ok_or_else(|| fail(lo.g));
        }
        if hi.g.abs() <= HITCH_TOL_N
            && let Some(r) = done(hi, n)
        {
            return Ok(r);
        }
        let width = (hi.force - lo.force).abs();
        if width <= 1e-9 * (1.0 + lo.force.abs()) {
            // The root is pinned to rounding: the end that goes.
            return done(lo, n).ok_or_else(|| fail(width));
        }
        let x = if g_hi.is_finite() {
            lo.force + (hi.force - lo.force) * g_lo / (g_lo - g_hi)
        } else {
            0.5 * (lo.force + hi.force)
        };
        let c = hitch_point(b, x, arm, carry)?;
        n += 1;
        if n > MAX_HITCH_ITER {
            return Err(fail(width));
        }
        if c.g > 0.0 {
            lo = c;
            g_lo = c.g;
            if kept_hi_last == Some(true) {
                g_hi *= 0.5;
            }
            kept_hi_last = Some(true);
        } else {
            hi = c;
            g_hi = c.g;
            if kept_hi_last == Some(false) {
                g_lo *= 0.5;
            }
            kept_hi_last = Some(false);
        }
    }
}

/// The maximum of `R` over the feasible torques and the samples that located it.
struct Maximum<const M: usize> {
    /// The best point found.
    best: Point<M>,
    /// What bounds it ([`TractionLimit::PeakPull`] inside the range).
    limit: TractionLimit,
    /// `R` at `0, T_edge/SAMPLES, …, T_edge` (the first `n`).
    samples: [Point<M>; SAMPLES + 1],
    n: usize,
}

/// The last feasible point below the infeasible torque `t_hi` (bounded by `limit`), from the
/// feasible `lo`, by bisection to `tol` \[N m\] (or to 5 % of the edge's torque when that is
/// finer, but never below [`EDGE_TOL_NM`]): the point, the smallest infeasible torque found
/// and its limit.
fn feasible_edge<const M: usize>(
    b: &Problem<'_, M>,
    mut lo: Point<M>,
    mut t_hi: f64,
    mut limit: TractionLimit,
    tol: f64,
    carry: &mut Carry<M>,
) -> Result<(Point<M>, f64, TractionLimit), SteadyError> {
    // A small feasible range is resolved to 5 % of itself, whatever `tol` asks.
    while t_hi - lo.torque() > EDGE_TOL_NM.max(tol.min(0.05 * lo.torque())) {
        let mid = 0.5 * (lo.torque() + t_hi);
        match b.probe(mid, carry)? {
            Probe::Feasible(p) => lo = p,
            Probe::Bound(l) => {
                t_hi = mid;
                limit = l;
            }
        }
    }
    Ok((lo, t_hi, limit))
}

/// The maximum of `R` over the feasible torques (module docs, steps 1–3). The edge is first
/// bisected to [`COARSE_EDGE_REL`]` · T_cap`, and to [`EDGE_TOL_NM`] only when the maximum
/// lies at it.
fn maximum<const M: usize>(
    b: &Problem<'_, M>,
    carry: &mut Carry<M>,
) -> Result<Maximum<M>, SteadyError> {
    let first = b.start(carry)?;
    // With a pushing hitch load (a deficit), `R(0) > 0` is only a value of `g`.
    // Exact comparison: no load is exactly zero.
    #[allow(clippy::float_cmp)]
    let unloaded = b.hitch_force() == 0.0;
    if first.residual() > 0.0 && unloaded {
        return Err(b.needs_braking(first.residual()));
    }
    let (t_cap, cap_limit) = b.cap();
    let coarse = COARSE_EDGE_REL * t_cap;
    // The edge, and the infeasible torque above it (none when the cap is feasible).
    let (mut edge, mut above, mut edge_limit) = match b.probe(t_cap, carry)? {
        Probe::Feasible(p) => (p, None, cap_limit),
        Probe::Bound(l) => {
            let (p, t, l) = feasible_edge(b, first, t_cap, l, coarse, carry)?;
            (p, Some(t), l)
        }
    };
    let mut samples = [first; SAMPLES + 1];
    let mut n = SAMPLES + 1;
    let t_edge = edge.torque();
    for k in 1..SAMPLES {
        let t = t_edge * k as f64 / SAMPLES as f64;
        match b.probe(t, carry)? {
            Probe::Feasible(p) => samples[k] = p,
            Probe::Bound(l) => {
                // Feasibility is not monotone here: the feasible torques end inside this
                // step, at the edge between the last sample and this torque.
                let (p, t, l) = feasible_edge(b, samples[k - 1], t, l, coarse, carry)?;
                (edge, above, edge_limit) = (p, Some(t), l);
                n = k + 1;
                break;
            }
        }
    }
    samples[n - 1] = edge;
    // The first of equal largest samples.
    let mut k = 0;
    for (i, p) in samples.iter().enumerate().take(n) {
        if p.residual() > samples[k].residual() {
            k = i;
        }
    }
    if k == n - 1 {
        // The largest sample is the edge. Refine the edge (unless it is the cap), then look
        // for a peak inside the last step: `R` may rise from the sample below, peak and fall
        // to the edge.
        let (exact, limit) = match above {
            Some(t_above) => {
                let (p, _, l) = feasible_edge(b, edge, t_above, edge_limit, EDGE_TOL_NM, carry)?;
                (p, l)
            }
            None => (edge, edge_limit),
        };
        let start = if exact.residual() >= edge.residual() {
            exact
        } else {
            edge
        };
        samples[n - 1] = exact;
        let below = if n >= 2 { samples[n - 2].torque() } else { 0.0 };
        let best = if exact.torque() > below {
            golden_max(b, below, exact.torque(), start, t_edge, carry)?
        } else {
            start
        };
        // Exact comparison: the golden search returns `start` when nothing beat it.
        #[allow(clippy::float_cmp)]
        let at_edge = best.torque() == exact.torque();
        return Ok(Maximum {
            best,
            limit: if at_edge {
                limit
            } else {
                TractionLimit::PeakPull
            },
            samples,
            n,
        });
    }
    let lo = if k == 0 { samples[0] } else { samples[k - 1] };
    let best = golden_max(
        b,
        lo.torque(),
        samples[k + 1].torque(),
        samples[k],
        t_edge,
        carry,
    )?;
    Ok(Maximum {
        best,
        limit: TractionLimit::PeakPull,
        samples,
        n,
    })
}

/// The maximum of `R` on `[a, b]`, which holds the sample `best` (the largest so far): the
/// golden-section minimiser of [`tire::roots`] on `−R`, down to a width of
/// [`MAX_WIDTH_REL`]` · t_edge`. Returns the largest point evaluated; an infeasible probe
/// counts as `R = −∞`.
fn golden_max<const M: usize>(
    problem: &Problem<'_, M>,
    a: f64,
    b: f64,
    mut best: Point<M>,
    t_edge: f64,
    carry: &mut Carry<M>,
) -> Result<Point<M>, SteadyError> {
    let width = (MAX_WIDTH_REL * t_edge).max(TORQUE_TOL_NM);
    golden_section(
        |t| {
            Ok::<_, SteadyError>(match problem.probe(t, carry)? {
                Probe::Feasible(p) => {
                    if p.residual() > best.residual() {
                        best = p;
                    }
                    -p.residual()
                }
                Probe::Bound(_) => f64::INFINITY,
            })
        },
        a,
        b,
        width,
    )?;
    Ok(best)
}

/// The first root of `R` above `T_tot = 0` when the maximum `m.best` is `≥ 0`: bracketed by
/// the first sample with `R ≥ 0` (or the maximum, when every sample is below zero) and the
/// sample before it, then refined as in [`super::steady_state`].
fn first_root<const M: usize>(
    b: &Problem<'_, M>,
    m: &Maximum<M>,
    carry: &mut Carry<M>,
) -> Result<SteadyState, SteadyError> {
    let samples = &m.samples[..m.n];
    if samples[0].residual() >= 0.0 {
        return Ok(b.state(&samples[0]));
    }
    let (lo, hi) = match samples.iter().position(|p| p.residual() >= 0.0) {
        Some(j) => (samples[j - 1], samples[j]),
        None => {
            let below = samples
                .iter()
                .rev()
                .find(|p| p.torque() < m.best.torque())
                .copied()
                .unwrap_or(samples[0]);
            (below, m.best)
        }
    };
    b.refine(lo, hi, carry)
}
