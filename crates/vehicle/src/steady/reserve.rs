//! # Traction reserve and mobility of one split (docs/model.md, "Mobility maps")
//!
//! The force balance `R(T_tot)` of V-11 (drawbar pulls minus drag and grade resistance) is
//! not monotone: near the traction limit more torque can buy less pull (slip sinkage), so
//! `R` has a maximum and, close to the limit, two close roots. A root search that steps in
//! `T_tot` can step over both. Here the maximum is bracketed instead:
//!
//! 1. the feasible torques `[0, T_edge]`: `T_edge` is the torque cap (`T_max` or front
//!    lift) when the wheels still balance there, else the saturation edge (an axle needs a
//!    slip above `s_max`), found by bisection to [`COARSE_EDGE_REL`]` · T_cap`, and further
//!    to [`EDGE_TOL_NM`] when the maximum lies at it;
//! 2. `R` on [`SAMPLES`] equal steps of `[0, T_edge]`;
//! 3. the largest sample: at `T_edge` the maximum is there, bounded by that limit; inside,
//!    a golden-section search on its two neighbouring steps to a width of
//!    [`MAX_WIDTH_REL`]` · T_edge` (the maximum is flat: `R*` is then exact to about
//!    `½ |R''| (MAX_WIDTH_REL T_edge)²`, hundredths of a newton on the soils shipped).
//!
//! The split *goes* when `R* = max R ≥ 0`. Its steady state is then the first root of `R`:
//! between the first sample with `R ≥ 0` (or the maximum) and the sample before it, by the
//! same secant and Brent steps as [`super::steady_state`].
//!
//! The **traction reserve** is the largest extra drawbar load `F_h` \[N\] the split sustains
//! at that speed and grade: `F_h` pulls back at the hitch height `h_h` and joins the
//! resistance, and its moment `(h_h − R_u) F_h` about the axle line moves load from the
//! front wheels to the rear ones. It is the fixed point `F_h = max_T R(T; F_h) + F_h`,
//! reached by iterating `F ← F + max_T R(T; F)` until the correction is below
//! [`HITCH_TOL_N`] (the load transfer changes the pulls by a small fraction of `F_h`, so
//! the iteration contracts). With the hitch at the axle height the loads do not depend on
//! `F_h` and `F_h = R*` at once.

use super::{Axle, Eval, Point, Problem, SteadyError, SteadyState, TORQUE_TOL_NM, Warm};
use crate::params::{Chassis, RunConfig};
use tire::Contact;

/// Equal steps of `[0, T_edge]` on which `R` is sampled before its maximum is refined.
pub const SAMPLES: usize = 16;

/// Width of the golden-section bracket at which the maximum is accepted, relative to
/// `T_edge` [-].
pub const MAX_WIDTH_REL: f64 = 1e-3;

/// Accepted change of the hitch load between fixed-point iterations \[N\].
pub const HITCH_TOL_N: f64 = 1e-3;

/// Fixed-point iterations of the hitch load before giving up.
const MAX_HITCH_ITER: u32 = 50;

/// Width to which the edge of the feasible torques is bisected when the maximum lies at it
/// \[N m\].
pub const EDGE_TOL_NM: f64 = 10.0 * TORQUE_TOL_NM;

/// Width to which the edge is bisected first, relative to the torque cap [-].
pub const COARSE_EDGE_REL: f64 = 1e-2;

/// What bounds the traction of a split: where the maximum of `R(T_tot)` lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TractionLimit {
    /// The maximum is at the saturation edge: one more N m and this axle's wheels would need
    /// a slip above `s_max` (`slip_limit`).
    Slip(Axle),
    /// The maximum is at the driveline's torque limit `T_max` (`torque_cap`).
    TorqueCap,
    /// The maximum is where a front wheel load falls to 10 N under the drive-torque reaction
    /// (`wheel_lift`).
    WheelLift,
    /// The maximum is where the tire model finds no contact for this axle, for example a
    /// buried wheel (`tire_failure`).
    TireFailure(Axle),
    /// The maximum is inside the feasible torques: more torque gives less pull
    /// (`peak_pull`; a split whose peak is below zero has `no_equilibrium`).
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

    /// The status of a split that does not go because of this limit: the limit's name, but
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

/// The traction reserve of one split.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractionReserve {
    /// The largest extra drawbar load the split sustains `R*` \[N\]; negative when even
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
    /// Fixed-point iterations of the hitch load (1 with the hitch at the axle height).
    pub iterations: u32,
}

/// Whether a split goes, its steady state and its traction reserve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mobility {
    /// The steady state with no extra load; `Some` exactly when `R* ≥ 0`.
    pub steady: Option<SteadyState>,
    /// The maximum of `R` with no extra load `max_T R(T)` \[N\] (its sign decides `go`).
    pub max_residual_n: f64,
    /// The traction reserve.
    pub reserve: TractionReserve,
}

impl Mobility {
    /// Whether the split has a steady state within the slip limit and the torque cap.
    pub fn goes(&self) -> bool {
        self.steady.is_some()
    }
}

/// Whether the split of `run` goes at `run.target_speed` on slope `run.slope_rad`, its
/// steady state and its traction reserve (module docs), on `contact` as for
/// [`super::steady_state`].
///
/// Unlike [`super::steady_state`], a split whose `R(T)` peaks above zero between two close
/// roots is found to go. Errors: bad input, a numerical failure, and the outcomes that leave
/// no feasible torque at all (the wheels fail already at `T_tot = 0`:
/// [`SteadyError::FailedTraction`], [`SteadyError::WheelLift`], [`SteadyError::Contact`],
/// [`SteadyError::NoSlipRoot`]) or that need braking ([`SteadyError::NeedsBraking`]).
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
/// #         Ok(ContactSolution { mode: TireMode::Rigid, query: *q, entry_angle_rad: 0.0,
/// #             exit_angle_rad: 0.0, max_stress_angle_rad: 0.0, sinkage_m: 0.0,
/// #             vertical_force_n: f, drawbar_pull_n: (-0.05 + 0.5 * s) * f,
/// #             torque_nm: 0.4 * 0.5 * s * f, max_normal_stress_pa: 0.0,
/// #             rolling_radius_m: 0.4, deflection_m: 0.0, slope_n_per_rad: 1.0 })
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
/// let m = vehicle::mobility(&chassis, &run, &contact)?;
/// assert!(m.goes() && m.reserve.reserve_n > 0.0);
/// assert!(matches!(m.reserve.limit, TractionLimit::Slip(_) | TractionLimit::TorqueCap));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn mobility(
    chassis: &Chassis,
    run: &RunConfig,
    contact: &dyn Contact,
) -> Result<Mobility, SteadyError> {
    let mut problem = Problem::new(chassis, run, contact)?;
    let r_u = contact.radius_m();
    let hitch_height_m = chassis.hitch_height_m().unwrap_or(r_u);
    let arm = hitch_height_m - r_u;
    let mut warm = [Warm::default(); 2];

    let m0 = problem.maximum(&mut warm)?;
    let max_residual_n = m0.best.residual;
    let steady = if max_residual_n >= 0.0 {
        Some(problem.first_root(&m0, &mut warm)?)
    } else {
        None
    };

    // The reserve: the fixed point of the hitch load (module docs).
    let mut force = max_residual_n;
    let mut iterations = 1;
    let mut at = m0.best;
    let mut limit = m0.limit;
    // Exact comparison: an arm of exactly zero (the default) moves no load.
    #[allow(clippy::float_cmp)]
    let moves_load = arm != 0.0;
    if moves_load {
        loop {
            problem.set_hitch(force, arm);
            let m = problem.maximum(&mut warm)?;
            let correction = m.best.residual;
            force += correction;
            at = m.best;
            limit = m.limit;
            if correction.abs() <= HITCH_TOL_N {
                break;
            }
            iterations += 1;
            if iterations > MAX_HITCH_ITER {
                return Err(SteadyError::Root(tire::roots::RootError::NoConvergence {
                    iterations: MAX_HITCH_ITER,
                    width: correction.abs(),
                }));
            }
        }
    }
    // The operating point carries the load it was solved with; its residual is the balance
    // with the final load.
    let solved_with = problem.hitch_force;
    problem.set_hitch(force, arm);
    at.residual -= force - solved_with;
    let at_max = problem.state(&at);
    Ok(Mobility {
        steady,
        max_residual_n,
        reserve: TractionReserve {
            reserve_n: force,
            limit,
            hitch_height_m,
            at_max,
            iterations,
        },
    })
}

/// A probe of `R` at one torque: a feasible point, or the limit that makes it infeasible.
// Short-lived stack values; boxing would allocate on every probe.
#[allow(clippy::large_enum_variant)]
enum Probe {
    Feasible(Point),
    Bound(TractionLimit),
}

/// The maximum of `R` over the feasible torques and the samples that located it.
struct Maximum {
    /// The best point found.
    best: Point,
    /// What bounds it ([`TractionLimit::PeakPull`] inside the range).
    limit: TractionLimit,
    /// `R` at `0, T_edge/SAMPLES, …, T_edge` (the first `n`).
    samples: [Point; SAMPLES + 1],
    n: usize,
}

impl Problem<'_> {
    /// `R` at torque `t`, with the limits that end the feasible torques as values.
    fn probe(&self, t: f64, warm: &mut [Warm; 2]) -> Result<Probe, SteadyError> {
        match self.eval(t, warm) {
            Ok(Eval::Feasible(p)) => Ok(Probe::Feasible(p)),
            Ok(Eval::Saturated(s)) => Ok(Probe::Bound(TractionLimit::Slip(s.axle))),
            Err(SteadyError::WheelLift { .. }) => Ok(Probe::Bound(TractionLimit::WheelLift)),
            Err(SteadyError::Contact { axle, .. } | SteadyError::NoSlipRoot { axle, .. }) => {
                Ok(Probe::Bound(TractionLimit::TireFailure(axle)))
            }
            Err(e) => Err(e),
        }
    }

    /// The last feasible point below the infeasible torque `t_hi` (bounded by `limit`),
    /// from the feasible `lo`, by bisection to `tol` \[N m\]: the point, the smallest
    /// infeasible torque found and its limit.
    fn feasible_edge(
        &self,
        mut lo: Point,
        mut t_hi: f64,
        mut limit: TractionLimit,
        tol: f64,
        warm: &mut [Warm; 2],
    ) -> Result<(Point, f64, TractionLimit), SteadyError> {
        while t_hi - lo.t > tol {
            let mid = 0.5 * (lo.t + t_hi);
            match self.probe(mid, warm)? {
                Probe::Feasible(p) => lo = p,
                Probe::Bound(l) => {
                    t_hi = mid;
                    limit = l;
                }
            }
        }
        Ok((lo, t_hi, limit))
    }

    /// The maximum of `R` over the feasible torques (module docs, steps 1–3). The edge is
    /// first bisected to [`COARSE_EDGE_REL`]` · T_cap`, and to [`EDGE_TOL_NM`] only when the
    /// maximum lies at it.
    fn maximum(&self, warm: &mut [Warm; 2]) -> Result<Maximum, SteadyError> {
        let first = match self.eval(0.0, warm)? {
            Eval::Feasible(p) => p,
            Eval::Saturated(s) => return Err(self.failed_traction(0.0, f64::NAN, s)),
        };
        if first.residual > 0.0 {
            return Err(SteadyError::NeedsBraking {
                split_rear_pct: self.pct(),
                residual_n: first.residual,
            });
        }
        let cap_limit = if self.cap_is_t_max {
            TractionLimit::TorqueCap
        } else {
            TractionLimit::WheelLift
        };
        let coarse = COARSE_EDGE_REL * self.t_cap;
        // The edge, and the infeasible torque above it (none when the cap is feasible).
        let (mut edge, mut above, mut edge_limit) = match self.probe(self.t_cap, warm)? {
            Probe::Feasible(p) => (p, None, cap_limit),
            Probe::Bound(l) => {
                let (p, t, l) = self.feasible_edge(first, self.t_cap, l, coarse, warm)?;
                (p, Some(t), l)
            }
        };
        let mut samples = [first; SAMPLES + 1];
        let mut n = SAMPLES + 1;
        let t_edge = edge.t;
        for k in 1..SAMPLES {
            let t = t_edge * k as f64 / SAMPLES as f64;
            match self.probe(t, warm)? {
                Probe::Feasible(p) => samples[k] = p,
                Probe::Bound(l) => {
                    // Feasibility is not monotone here: the feasible torques end inside this
                    // step, at the edge between the last sample and this torque.
                    let (p, t, l) = self.feasible_edge(samples[k - 1], t, l, coarse, warm)?;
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
            if p.residual > samples[k].residual {
                k = i;
            }
        }
        if k == n - 1 {
            let Some(t_above) = above else {
                // At the torque cap.
                return Ok(Maximum {
                    best: edge,
                    limit: edge_limit,
                    samples,
                    n,
                });
            };
            // At the coarse edge: refine it. Rising to it, `R` may still peak before the
            // exact edge; then the peak is searched between the sample below and the edge.
            let (exact, _, limit) =
                self.feasible_edge(edge, t_above, edge_limit, EDGE_TOL_NM, warm)?;
            if exact.residual >= edge.residual {
                samples[n - 1] = exact;
                return Ok(Maximum {
                    best: exact,
                    limit,
                    samples,
                    n,
                });
            }
            let lo = if n >= 2 { samples[n - 2].t } else { 0.0 };
            let best = self.golden_max(lo, exact.t, edge, t_edge, warm)?;
            return Ok(Maximum {
                best,
                limit: TractionLimit::PeakPull,
                samples,
                n,
            });
        }
        let lo = if k == 0 { samples[0] } else { samples[k - 1] };
        let best = self.golden_max(lo.t, samples[k + 1].t, samples[k], t_edge, warm)?;
        Ok(Maximum {
            best,
            limit: TractionLimit::PeakPull,
            samples,
            n,
        })
    }

    /// Golden-section search for the maximum of `R` on `[a, b]`, which holds the sample
    /// `best` (the largest so far), down to a width of [`MAX_WIDTH_REL`]` · t_edge`. Returns
    /// the largest point evaluated; an infeasible probe counts as `−∞`.
    fn golden_max(
        &self,
        mut a: f64,
        mut b: f64,
        mut best: Point,
        t_edge: f64,
        warm: &mut [Warm; 2],
    ) -> Result<Point, SteadyError> {
        let inv_phi = 0.5 * (5f64.sqrt() - 1.0);
        let width = (MAX_WIDTH_REL * t_edge).max(TORQUE_TOL_NM);
        let mut value = |t: f64, best: &mut Point| -> Result<f64, SteadyError> {
            Ok(match self.probe(t, warm)? {
                Probe::Feasible(p) => {
                    if p.residual > best.residual {
                        *best = p;
                    }
                    p.residual
                }
                Probe::Bound(_) => f64::NEG_INFINITY,
            })
        };
        let mut x1 = b - inv_phi * (b - a);
        let mut x2 = a + inv_phi * (b - a);
        let mut f1 = value(x1, &mut best)?;
        let mut f2 = value(x2, &mut best)?;
        while b - a > width {
            if f1 >= f2 {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - inv_phi * (b - a);
                f1 = value(x1, &mut best)?;
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + inv_phi * (b - a);
                f2 = value(x2, &mut best)?;
            }
        }
        Ok(best)
    }

    /// The first root of `R` above `T_tot = 0` when the maximum `m.best` is `≥ 0`: bracketed
    /// by the first sample with `R ≥ 0` (or the maximum, when every sample is below zero) and
    /// the sample before it, then refined as in [`super::steady_state`].
    fn first_root(&self, m: &Maximum, warm: &mut [Warm; 2]) -> Result<SteadyState, SteadyError> {
        let samples = &m.samples[..m.n];
        if samples[0].residual >= 0.0 {
            return Ok(self.state(&samples[0]));
        }
        let (lo, hi) = match samples.iter().position(|p| p.residual >= 0.0) {
            Some(j) => (samples[j - 1], samples[j]),
            None => {
                let below = samples
                    .iter()
                    .rev()
                    .find(|p| p.t < m.best.t)
                    .copied()
                    .unwrap_or(samples[0]);
                (below, m.best)
            }
        };
        self.refine(lo, hi, warm)
    }
}
