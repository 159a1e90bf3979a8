//! # Direct steady-state solution (V-11) and the optimal torque split
//!
//! Straight running at constant speed `V = V_set` without time integration: all rates vanish,
//! left = right, and the body is parallel to the terrain (the small steady pitch angle is
//! neglected, V-11). The only unknown is the total drive torque `T_tot`.
//!
//! ## Equations
//! * Loads per wheel (V-11.1), explicit in `T_tot` (`e = h_cg − R_u`, `D = ½ρC_dSV²`):
//!   `Fz_f = [b m_s g cos α − e (m_s g sin α + D) − T_tot]/(2L) + m_u g cos α`,
//!   `Fz_r = [a m_s g cos α + e (m_s g sin α + D) + T_tot]/(2L) + m_u g cos α`.
//! * Per-wheel torques from the split (V-6.4): `T_f = (1 − λ) T_tot/2`, `T_r = λ T_tot/2`.
//! * Slips by inverting `T(Fz, s) = T_wheel` (V-11.2, `T` increasing in `s`) with Brent's
//!   method on `[−0.8, s_max]`: the front wheels on virgin soil, the rear wheels on soil that
//!   one pass at slip `s0 = max(0, s_f)` has compacted (`PassHistory::new(1, s0)`, V-8).
//! * Force balance `R(T_tot) = 2 Fx_f + 2 Fx_r − (D + m_t g sin α) = 0`, solved for its first
//!   root above `T_tot = 0` by bracketing (secant steps from `T_1 = −R_u R(0)`) and Brent to
//!   [`TORQUE_TOL_NM`].
//! * Outputs (V-11.3): `ω = V/(R_l (1 − s))` with `R_l = tire.rolling_radius_m(Fz)`,
//!   `P = 2 T_f ω_f + 2 T_r ω_r`, `Δs = |s_f − s_r|`.
//!
//! ## Infeasibility (V-11.4)
//! A split has no steady state when a driven wheel would need a slip above `s_max` before the
//! force balance closes ([`SteadyError::FailedTraction`]), when the balance would need more
//! than the controller's `T_max` ([`SteadyError::TorqueLimit`]), when the slope pushes the
//! vehicle faster than `V_set` with no torque at all ([`SteadyError::NeedsBraking`]: the PI
//! controller never brakes, V-9), or when the tire model finds no contact
//! ([`SteadyError::Contact`]). These are outcomes, returned as `Err` with the numbers;
//! [`SteadyError::is_infeasible`] separates them from bad input.
//!
//! ## Assumptions and limits
//! Inflation pressure enters only through the tire model passed in (its deflection and
//! rolling radius); the tire spring `k_t` does not enter the steady state. `T_tot` is
//! searched up to the controller limit `T_max` and below the torque at which the front wheels
//! would lift off.

use terrain::PassHistory;
use tire::roots::{RootError, brent};
use tire::{Contact, ContactError, ContactQuery, ContactSolution, WarmStart};

use crate::load::MIN_LOAD_N;
use crate::outcome::Status;
use crate::params::{Chassis, RunConfig};

mod multi;
mod reserve;

pub use multi::{
    AxleSteady, AxlesSteady, AxlesSteadyError, DistributionSearch, LOAD_TOL_N, Method,
    OptimalDistribution, axles_mobility, axles_mobility_joint, axles_steady_state,
    axles_steady_state_joint, optimal_distribution,
};
pub use reserve::{HITCH_TOL_N, Mobility, TractionLimit, TractionReserve, mobility};

/// Lower end of the slip bracket `[−0.8, s_max]` of the torque inversion [-] (V-11.2).
pub const SLIP_MIN: f64 = crate::load::SLIP_RANGE.0;

/// Absolute tolerance on `T_tot` of the force-balance root \[N m\] (V-11.2).
pub const TORQUE_TOL_NM: f64 = 1e-4;

/// Absolute tolerance on the slip of the torque inversion [-].
pub const SLIP_TOL: f64 = 1e-10;

/// Brent iteration budget (slip inversion and force balance).
pub(crate) const MAX_BRENT_ITER: u32 = 200;

/// Bracketing steps of the force balance before giving up.
pub(crate) const MAX_BRACKET_STEPS: usize = 400;

/// An axle (both wheels of an axle are equal in straight running).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axle {
    /// Front wheels (FL, FR) of a two-axle vehicle, on virgin soil.
    Front,
    /// Rear wheels (RL, RR) of a two-axle vehicle, in the front wheels' rut.
    Rear,
    /// Axle `k` (1-based, front to back, at most [`crate::MAX_AXLES`]) of a vehicle with any
    /// number of axles.
    Numbered(u8),
}

impl Axle {
    /// `front`, `rear`, or `axle k`.
    pub fn as_str(self) -> &'static str {
        const NUMBERED: [&str; crate::MAX_AXLES] =
            ["axle 1", "axle 2", "axle 3", "axle 4", "axle 5"];
        match self {
            Self::Front => "front",
            Self::Rear => "rear",
            Self::Numbered(k) => NUMBERED
                .get(usize::from(k).wrapping_sub(1))
                .copied()
                .unwrap_or("axle"),
        }
    }
}

impl std::fmt::Display for Axle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The steady state of one wheel of an axle (left = right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSteady {
    /// Terrain-normal load `Fz` \[N\] (V-11.1).
    pub load_n: f64,
    /// Drive torque `T_d` \[N m\] from the split.
    pub drive_torque_nm: f64,
    /// Soil torque `T_s` \[N m\] of the tire model at the solved slip (= `T_d` to the slip
    /// tolerance).
    pub soil_torque_nm: f64,
    /// Longitudinal slip `s` [-] (eq 4).
    pub slip: f64,
    /// Drawbar pull `Fx` \[N\], positive forward, net of compaction resistance.
    pub drawbar_pull_n: f64,
    /// Sinkage `z0` \[m\] below the surface the wheel rolls on (the rut for the rear wheels).
    pub sinkage_m: f64,
    /// Rolling radius `R_l` \[m\] (`tire.rolling_radius_m(Fz)`).
    pub rolling_radius_m: f64,
    /// Spin rate `ω = V/(R_l (1 − s))` \[rad/s\].
    pub omega_rad_per_s: f64,
    /// The soil history the wheel saw (virgin in front; one pass at `max(0, s_f)` behind).
    pub history: PassHistory,
    /// The tire model's full contact solution.
    pub contact: ContactSolution,
}

/// The steady operating point of one split (V-11.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Rear-axle share of the drive torque `λ` [-].
    pub split_rear: f64,
    /// Speed `V = V_set` \[m/s\].
    pub speed_m_per_s: f64,
    /// Slope angle `α` \[rad\].
    pub slope_rad: f64,
    /// Aerodynamic drag `D` \[N\].
    pub drag_n: f64,
    /// Total drive torque `T_tot` \[N m\].
    pub torque_total_nm: f64,
    /// Front-axle torque `(1 − λ) T_tot` \[N m\].
    pub torque_front_axle_nm: f64,
    /// Rear-axle torque `λ T_tot` \[N m\].
    pub torque_rear_axle_nm: f64,
    /// One front wheel.
    pub front: WheelSteady,
    /// One rear wheel.
    pub rear: WheelSteady,
    /// Driveline power `P = Σ T_d ω` \[W\] (the "Power" of Figs 10–14).
    pub power_w: f64,
    /// Soil power `Σ T_s ω` \[W\] (equal to `power_w` to the slip tolerance).
    pub soil_power_w: f64,
    /// Useful power `(D + m_t g sin α) V` \[W\] (diagnostic).
    pub useful_power_w: f64,
    /// Force-balance residual `R(T_tot)` at the solution \[N\].
    pub residual_n: f64,
}

impl SteadyState {
    /// Slip difference between the axles `Δs = |s_f − s_r|` [-].
    pub fn slip_difference(&self) -> f64 {
        (self.front.slip - self.rear.slip).abs()
    }

    /// Vehicle efficiency `η = P_useful / P` [-] (diagnostic; `None` when `P ≤ 0`).
    pub fn efficiency(&self) -> Option<f64> {
        (self.power_w > 0.0).then(|| self.useful_power_w / self.power_w)
    }
}

/// Why a split has no steady state, or why the solve could not be done. Every variant carries
/// the numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteadyError {
    /// An input is non-finite or out of range.
    #[error("steady state: `{field}` = {value} is outside {range}")]
    InvalidInput {
        /// The input (`split_rear`, `target_speed`, `slope_rad`, `cg_height_m`).
        field: &'static str,
        /// Its value (SI).
        value: f64,
        /// The valid range.
        range: &'static str,
    },
    /// V-11.4: a driven axle saturates (its torque target exceeds `T(s_max)`) before the
    /// force balance closes.
    #[error(
        "failed_traction at split {split_rear_pct}% rear: the {axle} wheels reach slip \
         {slip_max} at T_tot = {torque_total_nm:.1} N m (wheel torque {wheel_torque_nm:.1} N m \
         vs at most {max_wheel_torque_nm:.1} N m) with the force balance R = {residual_n:.1} N \
         still negative"
    )]
    FailedTraction {
        /// Rear-axle share `100 λ` [%].
        split_rear_pct: f64,
        /// The axle that saturates.
        axle: Axle,
        /// Largest feasible total torque found (the saturation edge) \[N m\].
        torque_total_nm: f64,
        /// Force-balance residual there `R` \[N\] (< 0).
        residual_n: f64,
        /// Per-wheel torque target just above the edge \[N m\].
        wheel_torque_nm: f64,
        /// Per-wheel torque `T(Fz, s_max)` there \[N m\].
        max_wheel_torque_nm: f64,
        /// `s_max` [-].
        slip_max: f64,
    },
    /// The force balance would need more than the controller's limit `T_max` (the dynamic
    /// counterpart is `failed_speed`).
    #[error(
        "torque_limit at split {split_rear_pct}% rear: at T_max = {torque_limit_nm:.1} N m the \
         force balance R = {residual_n:.1} N is still negative"
    )]
    TorqueLimit {
        /// Rear-axle share `100 λ` [%].
        split_rear_pct: f64,
        /// The limit \[N m\].
        torque_limit_nm: f64,
        /// Force-balance residual there \[N\] (< 0).
        residual_n: f64,
    },
    /// A wheel load would fall below 10 N (V-6.5) before the force balance closes: the front
    /// wheels lifting under the drive-torque reaction, or a rear load at a steep downhill.
    #[error(
        "wheel_lift at split {split_rear_pct}% rear: a wheel load falls below 10 N at T_tot = \
         {torque_total_nm:.1} N m (force balance R = {residual_n:.1} N)"
    )]
    WheelLift {
        /// Rear-axle share `100 λ` [%].
        split_rear_pct: f64,
        /// Torque at which a load reaches 10 N (or the torque asked for) \[N m\].
        torque_total_nm: f64,
        /// Force-balance residual there \[N\].
        residual_n: f64,
    },
    /// With no drive torque the vehicle is pushed (`R(0) > 0`, e.g. downhill): it cannot hold
    /// `V_set` without braking, which the PI controller does not do (V-9).
    #[error(
        "needs_braking at split {split_rear_pct}% rear: with zero torque the net force is \
         {residual_n:.1} N forward"
    )]
    NeedsBraking {
        /// Rear-axle share `100 λ` [%].
        split_rear_pct: f64,
        /// `R(0)` \[N\] (> 0).
        residual_n: f64,
    },
    /// The tire model has no contact solution for a wheel (e.g. the wheel is buried).
    #[error("tire_failure on the {axle} wheels at load {load_n:.1} N, slip {slip}: {source}")]
    Contact {
        /// The axle.
        axle: Axle,
        /// Load asked for \[N\].
        load_n: f64,
        /// Slip asked for [-].
        slip: f64,
        /// The tire model's error.
        source: ContactError,
    },
    /// Even at slip −0.8 the wheel's soil torque exceeds its drive torque: no slip in the
    /// bracket balances the wheel.
    #[error(
        "no slip in [-0.8, {slip_max}] balances the {axle} wheels: target {wheel_torque_nm:.3} \
         N m, soil torque at slip -0.8 already {min_wheel_torque_nm:.3} N m (load {load_n:.1} N)"
    )]
    NoSlipRoot {
        /// The axle.
        axle: Axle,
        /// Load \[N\].
        load_n: f64,
        /// Per-wheel torque target \[N m\].
        wheel_torque_nm: f64,
        /// `T(Fz, −0.8)` \[N m\].
        min_wheel_torque_nm: f64,
        /// `s_max` [-].
        slip_max: f64,
    },
    /// A bracketed root search failed (force balance or slip inversion).
    #[error("steady-state root search failed: {0}")]
    Root(#[from] RootError),
    /// [`optimal_split`]: no split of the sweep has a steady state.
    #[error("no feasible split among {n_splits} splits")]
    NoFeasibleSplit {
        /// Number of splits tried.
        n_splits: usize,
    },
}

impl SteadyError {
    /// Whether this is a physical outcome (no steady operating point for this split) rather
    /// than bad input or a numerical failure.
    pub fn is_infeasible(&self) -> bool {
        matches!(
            self,
            Self::FailedTraction { .. }
                | Self::TorqueLimit { .. }
                | Self::WheelLift { .. }
                | Self::NeedsBraking { .. }
                | Self::Contact { .. }
                | Self::NoSlipRoot { .. }
        )
    }

    /// A short machine-readable name for the `status` column (`failed_traction`,
    /// `torque_limit`, `wheel_lift`, `needs_braking`, `tire_failure`, `no_slip_root`,
    /// `no_convergence`, `invalid_input`, `no_feasible_split`).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::InvalidInput { .. } => "invalid_input",
            Self::FailedTraction { .. } => "failed_traction",
            Self::TorqueLimit { .. } => "torque_limit",
            Self::WheelLift { .. } => "wheel_lift",
            Self::NeedsBraking { .. } => "needs_braking",
            Self::Contact { .. } => "tire_failure",
            Self::NoSlipRoot { .. } => "no_slip_root",
            Self::Root(_) => "no_convergence",
            Self::NoFeasibleSplit { .. } => "no_feasible_split",
        }
    }

    /// The dynamic run status that corresponds to this outcome (V-12.4, V-15 T9): a saturated
    /// axle or lifted wheels fail traction, the torque limit fails speed, a pushed vehicle is
    /// not steady, a tire-model failure is a tire failure. `None` for bad input and numerical
    /// failures.
    pub fn status(&self) -> Option<Status> {
        match self {
            Self::FailedTraction { .. } | Self::WheelLift { .. } => Some(Status::FailedTraction),
            Self::TorqueLimit { .. } => Some(Status::FailedSpeed),
            Self::NeedsBraking { .. } => Some(Status::NotSteady),
            Self::Contact { .. } | Self::NoSlipRoot { .. } => Some(Status::TireFailure),
            Self::InvalidInput { .. } | Self::Root(_) | Self::NoFeasibleSplit { .. } => None,
        }
    }
}

/// The direct steady state of V-11 for the split `run.split_rear` at `run.target_speed` on
/// slope `run.slope_rad`, every wheel on `contact` (the tire on the scenario's soil; the rear
/// wheels see the soil after one pass of the front wheels, so it should be wrapped in
/// `terrain::MultiPass`). A tabulated contact serves as well as a direct one.
///
/// `run.initial_speed`, `run.dt`, `run.t_end` and `run.inflation_pa` are not used (the
/// inflation pressure acts through the tire model passed in). Infeasible splits (V-11.4) are
/// returned as `Err` with [`SteadyError::is_infeasible`] true.
///
/// # Example
/// The Fig. 10 case at a 50 % split on the k'φ × g dry sand (V-13, S-10 (vii)):
/// ```
/// use terrain::{BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, MultiPassParams};
/// use vehicle::{Chassis, RunConfig, RunParams, VehicleParams};
/// let sand = MultiPass::new(
///     BekkerReece::try_from(BekkerReeceParams { name: "dry sand (k'phi x g)".into(),
///         cohesive_modulus: 34.0, frictional_modulus: 49.68 * 9.81, sinkage_exponent: 0.70,
///         cohesion_pa: 1150.0, friction_angle_deg: 31.1, shear_modulus_m: 0.015,
///         unit_weight_n_per_m3: 15696.0, slip_sinkage_n0: 0.8, slip_sinkage_n1: 0.6,
///         exponent_reading: ExponentReading::SlipSinkage })?,
///     MultiPassParams { k1: 0.1178, k2: 0.1672, k3: 0.0348 })?;
/// let wheel = tire::RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0)?;
/// let contact = tire::DirectContact::new(&wheel, &sand);
/// let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/vehicles/suv_table4.toml"))?;
/// let chassis = Chassis::try_from(toml::from_str::<VehicleParams>(&text)?)?;
/// let run = RunConfig::try_from(RunParams { split_rear_pct: 50.0, target_speed_kmh: 25.0,
///     initial_speed_kmh: 20.0, grade: 0.0, inflation_kpa: 240.0, dt_s: 1e-3, t_end_s: 40.0 })?;
/// let s = vehicle::steady_state(&chassis, &run, &contact)?;
/// // Both axles pull what drag and the towed-free running need; the rear runs in the rut.
/// assert!(s.power_w > 0.0 && s.rear.sinkage_m < s.front.sinkage_m);
/// assert!((s.torque_rear_axle_nm - 0.5 * s.torque_total_nm).abs() < 1e-9 * s.torque_total_nm);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn steady_state(
    chassis: &Chassis,
    run: &RunConfig,
    contact: &dyn Contact,
) -> Result<SteadyState, SteadyError> {
    Problem::new(chassis, run, contact)?.solve()
}

/// Settings of [`optimal_split`]. `Default`: the 5 % sweep of V-13 and a 0.1 % tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitSearch {
    /// Grid step of the sweep over `0..=100 %` rear [%] (5).
    pub step_pct: f64,
    /// Width of the golden-section bracket at which the refinement stops [%] (0.1).
    pub tol_pct: f64,
}

impl Default for SplitSearch {
    fn default() -> Self {
        Self {
            step_pct: 5.0,
            tol_pct: 0.1,
        }
    }
}

/// One split of the sweep and its steady state (or the reason it has none).
#[derive(Debug, Clone, PartialEq)]
pub struct SplitPoint {
    /// Rear-axle share `100 λ` [%].
    pub split_rear_pct: f64,
    /// The steady state, or the infeasibility outcome.
    pub result: Result<SteadyState, SteadyError>,
}

/// The minimum-power split of [`optimal_split`].
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalSplit {
    /// The grid sweep, in increasing split order.
    pub grid: Vec<SplitPoint>,
    /// The optimum split `100 λ*` [%] (golden-section refined).
    pub split_rear_pct: f64,
    /// The steady state at the optimum.
    pub optimum: SteadyState,
    /// Power at 50/50 \[W\] (`None` when 50/50 is infeasible).
    pub power_at_50_w: Option<f64>,
    /// Power saved at the optimum against 50/50, `P(50) − P(λ*)` \[W\] (`None` when 50/50 is
    /// infeasible).
    pub power_saved_vs_50_w: Option<f64>,
    /// Grid split with the smallest slip difference `Δs` [%].
    pub min_slip_difference_split_pct: f64,
}

impl OptimalSplit {
    /// The feasible grid points: `(split [%], steady state)`.
    pub fn feasible(&self) -> impl Iterator<Item = (f64, &SteadyState)> {
        self.grid
            .iter()
            .filter_map(|p| p.result.as_ref().ok().map(|s| (p.split_rear_pct, s)))
    }
}

/// The split of minimum steady power (V-11.3) for the scenario `run` (its `split_rear` is
/// ignored): a sweep over `0..=100 %` rear in `search.step_pct` steps, then a golden-section
/// search between the neighbours of the best feasible grid point down to `search.tol_pct`
/// (infeasible splits count as infinitely expensive). Reports the power saved against 50/50.
///
/// Errors on bad input, on a numerical failure of any solve, or when no split is feasible.
pub fn optimal_split(
    chassis: &Chassis,
    run: &RunConfig,
    contact: &dyn Contact,
    search: &SplitSearch,
) -> Result<OptimalSplit, SteadyError> {
    if !(search.step_pct.is_finite() && search.step_pct > 0.0 && search.step_pct <= 100.0) {
        return Err(SteadyError::InvalidInput {
            field: "step_pct",
            value: search.step_pct,
            range: "(0, 100] %",
        });
    }
    if !(search.tol_pct.is_finite() && search.tol_pct > 0.0) {
        return Err(SteadyError::InvalidInput {
            field: "tol_pct",
            value: search.tol_pct,
            range: "(0, inf) %",
        });
    }
    let solve = |pct: f64| -> Result<Result<SteadyState, SteadyError>, SteadyError> {
        let cfg = RunConfig {
            split_rear: pct / 100.0,
            ..*run
        };
        match steady_state(chassis, &cfg, contact) {
            Ok(s) => Ok(Ok(s)),
            Err(e) if e.is_infeasible() => Ok(Err(e)),
            Err(e) => Err(e),
        }
    };
    let n = (100.0 / search.step_pct).floor() as usize;
    let mut pcts: Vec<f64> = (0..=n).map(|k| k as f64 * search.step_pct).collect();
    if pcts.last().is_some_and(|&p| p < 100.0 - 1e-9) {
        pcts.push(100.0);
    }
    let mut grid = Vec::with_capacity(pcts.len());
    for &pct in &pcts {
        grid.push(SplitPoint {
            split_rear_pct: pct,
            result: solve(pct)?,
        });
    }
    let best = grid
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.result.as_ref().ok().map(|s| (k, s.power_w)))
        .min_by(|x, y| x.1.total_cmp(&y.1));
    let Some((k_best, _)) = best else {
        return Err(SteadyError::NoFeasibleSplit {
            n_splits: grid.len(),
        });
    };
    let min_ds = grid
        .iter()
        .filter_map(|p| {
            p.result
                .as_ref()
                .ok()
                .map(|s| (p.split_rear_pct, s.slip_difference()))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map_or(f64::NAN, |x| x.0);

    // Golden-section search on [left neighbour, right neighbour] of the best grid point.
    let mut best_pct = grid[k_best].split_rear_pct;
    let mut best_state = match &grid[k_best].result {
        Ok(s) => *s,
        // The index came from a feasible point.
        Err(e) => return Err(e.clone()),
    };
    let mut lo = grid[k_best.saturating_sub(1)].split_rear_pct;
    let mut hi = grid[(k_best + 1).min(grid.len() - 1)].split_rear_pct;
    let inv_phi = 0.5 * (5f64.sqrt() - 1.0);
    let mut cost = |pct: f64| -> Result<f64, SteadyError> {
        Ok(match solve(pct)? {
            Ok(s) => {
                if s.power_w < best_state.power_w {
                    best_state = s;
                    best_pct = pct;
                }
                s.power_w
            }
            Err(_) => f64::INFINITY,
        })
    };
    let mut x1 = hi - inv_phi * (hi - lo);
    let mut x2 = lo + inv_phi * (hi - lo);
    let mut f1 = cost(x1)?;
    let mut f2 = cost(x2)?;
    while hi - lo > search.tol_pct {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - inv_phi * (hi - lo);
            f1 = cost(x1)?;
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + inv_phi * (hi - lo);
            f2 = cost(x2)?;
        }
    }
    let at_50 = match grid.iter().find(|p| (p.split_rear_pct - 50.0).abs() < 1e-9) {
        Some(p) => p.result.clone(),
        None => solve(50.0)?,
    };
    let power_at_50_w = at_50.ok().map(|s| s.power_w);
    Ok(OptimalSplit {
        grid,
        split_rear_pct: best_pct,
        optimum: best_state,
        power_at_50_w,
        power_saved_vs_50_w: power_at_50_w.map(|p| p - best_state.power_w),
        min_slip_difference_split_pct: min_ds,
    })
}

/// The scenario, with everything V-11 needs in SI units.
struct Problem<'a> {
    contact: &'a dyn Contact,
    /// `λ` [-].
    lambda: f64,
    /// `V` \[m/s\].
    v: f64,
    /// `(sin α, cos α)`.
    sa: f64,
    ca: f64,
    /// `m_s`, `m_u`, `m_t` \[kg\].
    m_s: f64,
    m_u: f64,
    m_t: f64,
    /// `a`, `b`, `L` \[m\].
    a: f64,
    b: f64,
    l: f64,
    /// `e = h_cg − R_u` \[m\].
    e: f64,
    /// `g` \[m/s²\].
    g: f64,
    /// `D` \[N\].
    drag: f64,
    /// `s_max` [-].
    s_max: f64,
    /// Upper end of the `T_tot` search \[N m\] and whether it is `T_max` (else front lift).
    t_cap: f64,
    cap_is_t_max: bool,
    /// The controller's limit `T_max` \[N m\].
    t_max: f64,
    /// Extra drawbar load `F_h` \[N\] pulling back at the hitch (0 but for the traction
    /// reserve) and its arm above the axle line `h_h − R_u` \[m\].
    hitch_force: f64,
    hitch_arm: f64,
}

/// One wheel after its torque inversion.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Wheel {
    pub(crate) load: f64,
    pub(crate) target: f64,
    pub(crate) history: PassHistory,
    pub(crate) sol: ContactSolution,
}

/// `R(T_tot)` and the wheels, or the axle that saturated.
// Short-lived stack values; boxing would allocate on every evaluation of `R`.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
enum Eval {
    Feasible(Point),
    Saturated(Saturation),
}

#[derive(Debug, Clone, Copy)]
struct Point {
    t: f64,
    residual: f64,
    front: Wheel,
    rear: Wheel,
}

#[derive(Debug, Clone, Copy)]
struct Saturation {
    axle: Axle,
    wheel_torque: f64,
    max_wheel_torque: f64,
}

/// Per-wheel warm starts carried from one evaluation of `R` to the next (data, not state of
/// the models): the tire model's entry angle, the last two roots as (torque target, slip)
/// pairs (NaN before there are any), and the last secant slope `dT/ds` (0 before the first).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Warm {
    tire: Option<WarmStart>,
    slip: f64,
    target: f64,
    previous: (f64, f64),
    slope: f64,
}

impl Default for Warm {
    fn default() -> Self {
        Self {
            tire: None,
            slip: 0.0,
            target: f64::NAN,
            previous: (f64::NAN, f64::NAN),
            slope: 0.0,
        }
    }
}

impl Warm {
    /// The first slip to try for torque target `target`, within `[lo, hi]`.
    ///
    /// The loads and the wheel torques are both linear in `T_tot`, so along the force-balance
    /// search the root slip is a smooth function of the target alone: the secant through
    /// the last two roots predicts it, load change included. With one root the last slope
    /// moves it by the change of target; with none it is the last slip.
    fn start(&self, target: f64, lo: f64, hi: f64) -> f64 {
        let (t0, s0) = self.previous;
        let through_roots =
            self.slip + (self.slip - s0) / (self.target - t0) * (target - self.target);
        let along_slope = self.slip + (target - self.target) / self.slope;
        let predicted = if through_roots.is_finite() {
            through_roots
        } else if self.slope > 0.0 && along_slope.is_finite() {
            along_slope
        } else {
            self.slip
        };
        predicted.clamp(lo, hi)
    }

    /// Records the root `slip` of torque target `target`.
    fn accept(&mut self, slip: f64, target: f64) {
        self.previous = (self.target, self.slip);
        self.slip = slip;
        self.target = target;
    }
}

/// Secant steps of a torque inversion or of the force balance before the fallback to
/// bracketing and Brent.
const MAX_SECANT_STEPS: usize = 8;

/// First bracketing step of a torque inversion with no slope known yet [-].
const FIRST_SLIP_STEP: f64 = 0.02;

/// Overshoot of a slope-predicted bracketing step: the step is this multiple of the Newton
/// step plus [`SLIP_TOL`], so that a good prediction brackets the root at once.
const PREDICTED_OVERSHOOT: f64 = 1.1;

// Short-lived stack values; boxing would allocate on every slip inversion.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Inversion {
    Root(Wheel),
    Saturated { max_torque: f64 },
}

/// The torque inversion of one wheel (V-11.2): the contact every wheel rolls on and the
/// slip limit. Shared by the two-axle and the N-axle steady states.
#[derive(Clone, Copy)]
pub(crate) struct Inverter<'a> {
    pub(crate) contact: &'a dyn Contact,
    /// `s_max` [-].
    pub(crate) s_max: f64,
}

impl Inverter<'_> {
    fn contact(
        &self,
        axle: Axle,
        load: f64,
        slip: f64,
        history: PassHistory,
        warm: &mut Warm,
    ) -> Result<ContactSolution, SteadyError> {
        let q = ContactQuery::new(load, slip).with_history(history);
        let sol = self
            .contact
            .solve(&q, warm.tire)
            .map_err(|source| SteadyError::Contact {
                axle,
                load_n: load,
                slip,
                source,
            })?;
        warm.tire = Some(sol.warm_start());
        Ok(sol)
    }

    /// Inverts `T(load, s; history) = target` for `s` in `[SLIP_MIN, s_max]` (V-11.2):
    /// secant steps from the wheel's last slip and slope; failing those, brackets from the
    /// last iterate with doubling steps, then Brent.
    pub(crate) fn invert(
        &self,
        axle: Axle,
        load: f64,
        history: PassHistory,
        target: f64,
        warm: &mut Warm,
    ) -> Result<Inversion, SteadyError> {
        let (s_lo, s_hi) = (SLIP_MIN, self.s_max);
        let mut s0 = warm.start(target, s_lo, s_hi);
        let mut sol0 = self.contact(axle, load, s0, history, warm)?;
        let mut f0 = sol0.torque_nm - target;
        let wheel = |sol: ContactSolution| Wheel {
            load,
            target,
            history,
            sol,
        };
        if f0 == 0.0 {
            warm.accept(s0, target);
            return Ok(Inversion::Root(wheel(sol0)));
        }
        // Secant steps from the last inversion's slope (the first inversion takes one step of
        // the cold size to get a slope). `T` increases with `s`, so the root is unique and a
        // converging secant finds it; a slip is accepted as converged when the next correction
        // `|f/slope|` is below half the tolerance. A step that would leave the slip range, a
        // slope that is not positive, or no convergence within `MAX_SECANT_STEPS` hands over
        // to the bracketing below, from the last iterate.
        let mut slope = warm.slope;
        for step_index in 0..MAX_SECANT_STEPS {
            let step = if slope > 0.0 && slope.is_finite() {
                let correction = f0 / slope;
                if correction.abs() <= 0.5 * SLIP_TOL {
                    warm.accept(s0, target);
                    return Ok(Inversion::Root(wheel(sol0)));
                }
                -correction
            } else if step_index == 0 {
                -FIRST_SLIP_STEP.copysign(f0)
            } else {
                break;
            };
            let s1 = s0 + step;
            if !(s_lo..=s_hi).contains(&s1) {
                break;
            }
            let sol1 = self.contact(axle, load, s1, history, warm)?;
            let f1 = sol1.torque_nm - target;
            slope = (f1 - f0) / (s1 - s0);
            (s0, f0, sol0) = (s1, f1, sol1);
            if f0 == 0.0 {
                warm.accept(s0, target);
                return Ok(Inversion::Root(wheel(sol0)));
            }
            if slope > 0.0 && slope.is_finite() {
                warm.slope = slope;
            }
        }
        // T increases with s: step up when T(s0) < target, down otherwise. The first step is
        // the last inversion's Newton step with a small overshoot (at most the cold step).
        let dir = if f0 < 0.0 { 1.0 } else { -1.0 };
        let mut h = if warm.slope > 0.0 {
            (PREDICTED_OVERSHOOT * f0.abs() / warm.slope + SLIP_TOL).min(FIRST_SLIP_STEP)
        } else {
            FIRST_SLIP_STEP
        };
        let (a, b, fa, fb, sol_a, sol_b) = loop {
            let s1 = (s0 + dir * h).clamp(s_lo, s_hi);
            let sol1 = self.contact(axle, load, s1, history, warm)?;
            let f1 = sol1.torque_nm - target;
            if f1 == 0.0 {
                warm.accept(s1, target);
                return Ok(Inversion::Root(wheel(sol1)));
            }
            if (f1 > 0.0) != (f0 > 0.0) {
                break if dir > 0.0 {
                    (s0, s1, f0, f1, sol0, sol1)
                } else {
                    (s1, s0, f1, f0, sol1, sol0)
                };
            }
            // Exact comparison: `s1` was clamped to this very bound.
            #[allow(clippy::float_cmp)]
            let at_end = s1 == if dir > 0.0 { s_hi } else { s_lo };
            if at_end {
                if dir > 0.0 {
                    return Ok(Inversion::Saturated {
                        max_torque: sol1.torque_nm,
                    });
                }
                return Err(SteadyError::NoSlipRoot {
                    axle,
                    load_n: load,
                    wheel_torque_nm: target,
                    min_wheel_torque_nm: sol1.torque_nm,
                    slip_max: self.s_max,
                });
            }
            s0 = s1;
            f0 = f1;
            sol0 = sol1;
            h *= 2.0;
        };
        if b > a {
            warm.slope = (fb - fa) / (b - a);
        }
        // Brent returns one of the abscissae it evaluated (or a bracket end): the solves at
        // the ends and at the last three iterates are kept, so the root is not solved again.
        let mut failure = None;
        let mut recent = [Some(sol_a), Some(sol_b), None, None, None];
        let mut next = 2;
        let root = brent(
            |s| match self.contact(axle, load, s, history, warm) {
                Ok(sol) => {
                    recent[next] = Some(sol);
                    next = if next == 4 { 2 } else { next + 1 };
                    sol.torque_nm - target
                }
                Err(e) => {
                    failure = Some(e);
                    f64::NAN
                }
            },
            a,
            b,
            fa,
            fb,
            SLIP_TOL,
            MAX_BRENT_ITER,
        );
        if let Some(e) = failure {
            return Err(e);
        }
        let s = root?;
        // Exact comparison: reuse a solve only if it was at the returned slip.
        #[allow(clippy::float_cmp)]
        let sol = match recent.into_iter().flatten().find(|sol| sol.query.slip == s) {
            Some(sol) => sol,
            None => self.contact(axle, load, s, history, warm)?,
        };
        warm.accept(s, target);
        Ok(Inversion::Root(wheel(sol)))
    }
}

impl<'a> Problem<'a> {
    fn new(
        chassis: &Chassis,
        run: &RunConfig,
        contact: &'a dyn Contact,
    ) -> Result<Self, SteadyError> {
        let bad = |field, value, range| {
            Err(SteadyError::InvalidInput {
                field,
                value,
                range,
            })
        };
        let lambda = run.split_rear;
        if !(lambda.is_finite() && (0.0..=1.0).contains(&lambda)) {
            return bad("split_rear", lambda, "[0, 1]");
        }
        let v = run.target_speed;
        if !(v.is_finite() && v > 0.0) {
            return bad("target_speed", v, "(0, inf) m/s");
        }
        let alpha = run.slope_rad;
        if !(alpha.is_finite() && alpha.abs() < std::f64::consts::FRAC_PI_2) {
            return bad("slope_rad", alpha, "(-pi/2, pi/2) rad");
        }
        if chassis.axle_count() != 2 {
            return bad(
                "axles",
                chassis.axle_count() as f64,
                "2 (a vehicle with more axles takes axles_steady_state)",
            );
        }
        let p = chassis.params();
        let r_u = contact.radius_m();
        let e = p.cg_height_m - r_u;
        if !(e.is_finite() && e > 0.0) {
            return bad(
                "cg_height_m",
                p.cg_height_m,
                "above the wheel radius R_u (e = h_cg - R_u > 0)",
            );
        }
        let (sa, ca) = alpha.sin_cos();
        let (m_s, m_u, a, b) = (p.sprung_mass_kg, chassis.m_u, chassis.a, chassis.b);
        let g = chassis.gravity();
        let l = chassis.wheelbase_m();
        let drag = chassis.drag_n(v);
        let t_max = p.cruise_control.max_torque_nm;
        let mut problem = Self {
            contact,
            lambda,
            v,
            sa,
            ca,
            m_s,
            m_u,
            m_t: chassis.total_mass_kg(),
            a,
            b,
            l,
            e,
            g,
            drag,
            s_max: chassis.failure_slip(),
            t_cap: t_max,
            cap_is_t_max: true,
            t_max,
            hitch_force: 0.0,
            hitch_arm: 0.0,
        };
        problem.set_cap();
        Ok(problem)
    }

    /// Sets the upper end of the `T_tot` search: `T_max`, or the torque at which the V-11.1
    /// front load reaches [`MIN_LOAD_N`] (beyond it the front lifts off), whichever is lower.
    fn set_cap(&mut self) {
        let t_lift = self.b * self.m_s * self.g * self.ca - self.hub_moment()
            + 2.0 * self.l * (self.m_u * self.g * self.ca - MIN_LOAD_N);
        (self.t_cap, self.cap_is_t_max) = if self.t_max <= t_lift {
            (self.t_max, true)
        } else {
            (t_lift, false)
        };
    }

    /// Applies the drawbar load `force` \[N\] at `arm` \[m\] above the axle line.
    fn set_hitch(&mut self, force: f64, arm: f64) {
        self.hitch_force = force;
        self.hitch_arm = arm;
        self.set_cap();
    }

    /// Pitch moment about the axle line of the forces on the sprung body that are not loads
    /// or drive-torque reactions: grade, drag and the hitch load
    /// `e (m_s g sin α + D) + (h_h − R_u) F_h` \[N m\].
    fn hub_moment(&self) -> f64 {
        self.e * (self.m_s * self.g * self.sa + self.drag) + self.hitch_arm * self.hitch_force
    }

    fn pct(&self) -> f64 {
        self.lambda * 100.0
    }

    /// Resistance to overcome `D + m_t g sin α + F_h` \[N\].
    fn resistance(&self) -> f64 {
        self.drag + self.m_t * self.g * self.sa + self.hitch_force
    }

    /// V-11.1: per-wheel loads `(Fz_f, Fz_r)` \[N\] at total torque `t` \[N m\].
    fn loads(&self, t: f64) -> (f64, f64) {
        let (g, l2) = (self.g, 2.0 * self.l);
        let hub = self.hub_moment();
        let unsprung = self.m_u * g * self.ca;
        let fs_f = (self.b * self.m_s * g * self.ca - hub - t) / l2;
        let fs_r = (self.a * self.m_s * g * self.ca + hub + t) / l2;
        (fs_f + unsprung, fs_r + unsprung)
    }

    /// Per-wheel drive torques `(T_f, T_r)` \[N m\] (V-6.4).
    fn wheel_torques(&self, t: f64) -> (f64, f64) {
        let rear_axle = self.lambda * t;
        (0.5 * (t - rear_axle), 0.5 * rear_axle)
    }

    fn inverter(&self) -> Inverter<'a> {
        Inverter {
            contact: self.contact,
            s_max: self.s_max,
        }
    }

    /// `R(T_tot)` at total torque `t` \[N m\] (V-11.2).
    fn eval(&self, t: f64, warm: &mut [Warm; 2]) -> Result<Eval, SteadyError> {
        let (fz_f, fz_r) = self.loads(t);
        if fz_f < MIN_LOAD_N || fz_r < MIN_LOAD_N {
            return Err(SteadyError::WheelLift {
                split_rear_pct: self.pct(),
                torque_total_nm: t,
                residual_n: f64::NAN,
            });
        }
        let (t_f, t_r) = self.wheel_torques(t);
        let front = match self.inverter().invert(
            Axle::Front,
            fz_f,
            PassHistory::VIRGIN,
            t_f,
            &mut warm[0],
        )? {
            Inversion::Root(w) => w,
            Inversion::Saturated { max_torque } => {
                return Ok(Eval::Saturated(Saturation {
                    axle: Axle::Front,
                    wheel_torque: t_f,
                    max_wheel_torque: max_torque,
                }));
            }
        };
        // V-8 steady: the rear wheel rolls on soil one pass at s0 = max(0, s_f) compacted
        // (capped at 1, the range of Holm's fit, as in the dynamic model).
        let s0 = front.sol.query.slip.clamp(0.0, 1.0);
        let history = PassHistory::new(1, s0);
        let rear = match self
            .inverter()
            .invert(Axle::Rear, fz_r, history, t_r, &mut warm[1])?
        {
            Inversion::Root(w) => w,
            Inversion::Saturated { max_torque } => {
                return Ok(Eval::Saturated(Saturation {
                    axle: Axle::Rear,
                    wheel_torque: t_r,
                    max_wheel_torque: max_torque,
                }));
            }
        };
        let residual =
            2.0 * front.sol.drawbar_pull_n + 2.0 * rear.sol.drawbar_pull_n - self.resistance();
        Ok(Eval::Feasible(Point {
            t,
            residual,
            front,
            rear,
        }))
    }

    /// Finds the first root of `R` above `T_tot = 0` (V-11.2) or the infeasibility (V-11.4).
    fn solve(&self) -> Result<SteadyState, SteadyError> {
        let mut warm = [Warm::default(); 2];
        let mut lo = match self.eval(0.0, &mut warm)? {
            Eval::Feasible(p) => p,
            Eval::Saturated(s) => return Err(self.failed_traction(0.0, f64::NAN, s)),
        };
        if lo.residual > 0.0 {
            return Err(SteadyError::NeedsBraking {
                split_rear_pct: self.pct(),
                residual_n: lo.residual,
            });
        }
        if lo.residual == 0.0 {
            return Ok(self.state(&lo));
        }
        // First step: each N m of wheel torque gives about 1/R_u N of pull (exact for the
        // V-15 test tire), so T_1 = −R_u R(0).
        let r_u = self.contact.radius_m();
        let mut t = (-r_u * lo.residual).min(self.t_cap);
        for _ in 0..MAX_BRACKET_STEPS {
            match self.eval(t, &mut warm)? {
                Eval::Feasible(p) if p.residual >= 0.0 => return self.refine(lo, p, &mut warm),
                Eval::Feasible(p) => {
                    if t >= self.t_cap {
                        return Err(self.cap_error(&p));
                    }
                    // Secant step towards the root with 10 % overshoot to bracket it, growing
                    // at least 5 % per step.
                    let slope = (p.residual - lo.residual) / (p.t - lo.t);
                    let step = if slope > 0.0 {
                        1.1 * (-p.residual) / slope
                    } else {
                        p.t
                    };
                    lo = p;
                    t = (t + step.max(0.05 * t + 1.0)).min(self.t_cap);
                }
                Eval::Saturated(s) => return self.saturation_edge(lo, t, s, &mut warm),
            }
        }
        Err(SteadyError::Root(RootError::NoConvergence {
            iterations: MAX_BRACKET_STEPS as u32,
            width: self.t_cap - lo.t,
        }))
    }

    fn cap_error(&self, p: &Point) -> SteadyError {
        if self.cap_is_t_max {
            SteadyError::TorqueLimit {
                split_rear_pct: self.pct(),
                torque_limit_nm: self.t_cap,
                residual_n: p.residual,
            }
        } else {
            SteadyError::WheelLift {
                split_rear_pct: self.pct(),
                torque_total_nm: self.t_cap,
                residual_n: p.residual,
            }
        }
    }

    fn failed_traction(&self, t: f64, residual: f64, s: Saturation) -> SteadyError {
        SteadyError::FailedTraction {
            split_rear_pct: self.pct(),
            axle: s.axle,
            torque_total_nm: t,
            residual_n: residual,
            wheel_torque_nm: s.wheel_torque,
            max_wheel_torque_nm: s.max_wheel_torque,
            slip_max: self.s_max,
        }
    }

    /// `lo` is feasible with `R < 0`, `t_hi` saturates an axle: bisect towards the
    /// saturation edge; a feasible point with `R ≥ 0` on the way brackets the root, otherwise
    /// the split fails (V-11.4).
    fn saturation_edge(
        &self,
        mut lo: Point,
        t_hi: f64,
        sat: Saturation,
        warm: &mut [Warm; 2],
    ) -> Result<SteadyState, SteadyError> {
        let (mut hi, mut sat) = (t_hi, sat);
        while hi - lo.t > 10.0 * TORQUE_TOL_NM {
            let mid = 0.5 * (lo.t + hi);
            match self.eval(mid, warm)? {
                Eval::Saturated(s) => {
                    hi = mid;
                    sat = s;
                }
                Eval::Feasible(p) if p.residual >= 0.0 => return self.refine(lo, p, warm),
                Eval::Feasible(p) => lo = p,
            }
        }
        Err(self.failed_traction(lo.t, lo.residual, sat))
    }

    /// The root of `R` in `[lo.t, hi.t]` (`R(lo) < 0 ≤ R(hi)`) to [`TORQUE_TOL_NM`]: secant
    /// steps inside the bracket, then Brent on what is left of it.
    fn refine(
        &self,
        lo: Point,
        hi: Point,
        warm: &mut [Warm; 2],
    ) -> Result<SteadyState, SteadyError> {
        if hi.residual == 0.0 {
            return Ok(self.state(&hi));
        }
        // Secant steps from the two latest points, kept strictly inside the bracket; a point
        // is accepted as converged when the next correction `|R/slope|` is below half the
        // tolerance. Otherwise Brent finishes on the bracket left.
        let (mut lo, mut hi) = (lo, hi);
        let (mut prev, mut cur) = (lo, hi);
        for _ in 0..MAX_SECANT_STEPS {
            let slope = (cur.residual - prev.residual) / (cur.t - prev.t);
            if !(slope > 0.0 && slope.is_finite()) {
                break;
            }
            let t = cur.t - cur.residual / slope;
            if !(t > lo.t && t < hi.t) {
                break;
            }
            let p = match self.eval(t, warm)? {
                Eval::Feasible(p) => p,
                Eval::Saturated(s) => return Err(self.failed_traction(t, f64::NAN, s)),
            };
            if p.residual == 0.0 {
                return Ok(self.state(&p));
            }
            let slope = (p.residual - cur.residual) / (p.t - cur.t);
            (prev, cur) = (cur, p);
            if p.residual < 0.0 {
                lo = p;
            } else {
                hi = p;
            }
            if slope > 0.0 && (p.residual / slope).abs() <= 0.5 * TORQUE_TOL_NM {
                return Ok(self.state(&p));
            }
        }
        let mut failure = None;
        let mut last: Option<Point> = None;
        let root = brent(
            |t| match self.eval(t, warm) {
                Ok(Eval::Feasible(p)) => {
                    last = Some(p);
                    p.residual
                }
                Ok(Eval::Saturated(s)) => {
                    failure = Some(self.failed_traction(t, f64::NAN, s));
                    f64::NAN
                }
                Err(e) => {
                    failure = Some(e);
                    f64::NAN
                }
            },
            lo.t,
            hi.t,
            lo.residual,
            hi.residual,
            TORQUE_TOL_NM,
            MAX_BRENT_ITER,
        );
        if let Some(e) = failure {
            return Err(e);
        }
        let t = root?;
        // Exact comparisons: reuse an evaluated point only if it is the returned abscissa.
        #[allow(clippy::float_cmp)]
        let p = match last {
            Some(p) if p.t == t => p,
            _ if hi.t == t => hi,
            _ if lo.t == t => lo,
            _ => match self.eval(t, warm)? {
                Eval::Feasible(p) => p,
                Eval::Saturated(s) => return Err(self.failed_traction(t, f64::NAN, s)),
            },
        };
        Ok(self.state(&p))
    }

    /// V-11.3 outputs at a solved point.
    fn state(&self, p: &Point) -> SteadyState {
        let wheel = |w: &Wheel| {
            let r_l = self.contact.rolling_radius_m(w.load);
            let s = w.sol.query.slip;
            WheelSteady {
                load_n: w.load,
                drive_torque_nm: w.target,
                soil_torque_nm: w.sol.torque_nm,
                slip: s,
                drawbar_pull_n: w.sol.drawbar_pull_n,
                sinkage_m: w.sol.sinkage_m,
                rolling_radius_m: r_l,
                omega_rad_per_s: self.v / (r_l * (1.0 - s)),
                history: w.history,
                contact: w.sol,
            }
        };
        let (front, rear) = (wheel(&p.front), wheel(&p.rear));
        let rear_axle = self.lambda * p.t;
        SteadyState {
            split_rear: self.lambda,
            speed_m_per_s: self.v,
            slope_rad: self.sa.atan2(self.ca),
            drag_n: self.drag,
            torque_total_nm: p.t,
            torque_front_axle_nm: p.t - rear_axle,
            torque_rear_axle_nm: rear_axle,
            front,
            rear,
            power_w: 2.0 * front.drive_torque_nm * front.omega_rad_per_s
                + 2.0 * rear.drive_torque_nm * rear.omega_rad_per_s,
            soil_power_w: 2.0 * front.soil_torque_nm * front.omega_rad_per_s
                + 2.0 * rear.soil_torque_nm * rear.omega_rad_per_s,
            useful_power_w: self.resistance() * self.v,
            residual_n: p.residual,
        }
    }
}
