//! # Steady state of a vehicle with N axles, and the optimal torque distribution
//!
//! Straight running at `V = V_set`, left = right, as in the two-axle steady state; each axle
//! gets the share `d_k` of the total drive torque `T_tot`, split equally between its wheels.
//! Axle `k` (1-based, front to back) rolls in the rut of the axles ahead: its soil has seen
//! `n_p = k − 1` passes, the hardest of them at `s0 = max over j < k of max(0, s_j)` (a towed
//! axle behind a driven one does not undo the driven one's compaction), and its surface lies
//! at the rut depth `r_k = Σ_{j<k} z0_j`.
//!
//! ## Loads
//! With two axles the loads follow from the force and moment balances alone, and
//! [`axles_steady_state`] takes the two-axle solver ([`super::steady_state`]) unchanged. With
//! three or more they depend on how the body sits on its springs, so they are solved jointly
//! with the body heave `u` \[m\] (positive down) and pitch `θ` \[rad\] (positive nose up):
//!
//! `F_k = (K_k/k_k)(F0_k + m_u,k g cos α) + K_k (u − x_k θ + σ̄_k − h_k)` per wheel,
//!
//! where `K_k = k_k k_t/(k_k + k_t)` is the suspension in series with the tire's vertical
//! stiffness, `F0_k` the suspension preload, `σ̄_k` the travel at which the spring carries it
//! ([`crate::AxleSpec::design_travel_m`]), `x_k` the axle's position (forward of the CG) and
//! `h_k = r_k + z0_k` the depth of the axle's ground below the virgin surface (rut plus its
//! own sinkage). The loads must satisfy
//!
//! * `2 Σ F_k = m_t g cos α` (vertical balance),
//! * `2 Σ x_k (F_k − m_u,k g cos α) = −(e (m_s g sin α + D) + T_tot)` (pitch about the sprung
//!   CG: grade, drag and the drive-torque reactions, as in the two-axle loads),
//!
//! and the force balance `R(T_tot) = 2 Σ Fx_k − (D + m_t g sin α) = 0` closes the problem.
//! For a given `T_tot` the load map runs: every axle's slip by torque inversion at its load
//! and history, the sinkages and ruts that follow, the balances (linear in `(u, θ)`) and the
//! loads they give. Newton's method on `map(F) − F` (finite-difference Jacobian) solves it to
//! [`LOAD_TOL_N`]. `R(T_tot)` is bracketed and solved as in the two-axle solver.
//!
//! A load below 10 N is an outcome, [`AxlesSteadyError::AxleLifted`], not an error.
//!
//! ## Optimal distribution
//! [`optimal_distribution`] finds the minimum-power point of the simplex. For two axles it is
//! the two-axle optimum ([`super::optimal_split`]). For three or more it is a Nelder–Mead
//! search on the simplex (the shares projected onto it, with a penalty outside), started
//! from equal shares and from each axle alone; the best of the starts is returned.

use nalgebra::{SMatrix, SVector};
use terrain::PassHistory;
use tire::Contact;
use tire::roots::{RootError, brent};

use super::reserve::{Balance, Probe, impl_sample, mobility_of};
use super::{
    Axle, Inversion, Inverter, MAX_BRACKET_STEPS, MAX_BRENT_ITER, Mobility, OptimalSplit,
    SplitSearch, SteadyError, SteadyState, TORQUE_TOL_NM, TractionLimit, TractionReserve, Warm,
    Wheel, WheelSteady, mobility, optimal_split, steady_state,
};
use crate::axles::{AxleError, Distribution, DistributionError, MAX_AXLES, check_spacing};
use crate::load::MIN_LOAD_N;
use crate::outcome::Status;
use crate::params::{Chassis, RunConfig};

/// Convergence of the load iteration: the largest change of a wheel load \[N\]. Below
/// about 1e-4 N the change is the noise of the tire model's own sinkage tolerance
/// (`K_k δz0`), not progress.
pub const LOAD_TOL_N: f64 = 1e-3;

/// A load residual below this fraction of the mean wheel load that has stopped falling is
/// converged (see [`LOAD_TOL_N`]): near a saturating axle (slips above 0.7) the residual
/// settles at 0.1–0.7 N, in the direction the balances leave free, without falling further.
const LOAD_STALL_REL: f64 = 1e-4;

/// Iterations of the load iteration before it is reported as not converging. Near a
/// saturating axle under a hitch load the finite-difference Newton steps on the noisy map
/// converge only linearly, and take more than 50 iterations.
const MAX_LOAD_ITER: usize = 200;

/// Which solver produced a steady state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The two-axle solver: loads from the balances alone.
    Determinate,
    /// The joint solve of loads, heave, pitch and slips (three or more axles).
    Joint,
}

/// One axle's steady state: one of its (equal) wheels and where it rolls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleSteady {
    /// One wheel of the axle.
    pub wheel: WheelSteady,
    /// The axle's share of the total drive torque `d_k` [-].
    pub share: f64,
    /// Depth of the surface the axle rolls on below the virgin surface `r_k` \[m\]: the
    /// sinkages of all the axles ahead (0 for the first).
    pub surface_depth_m: f64,
}

impl AxleSteady {
    /// Depth of the axle's ground below the virgin surface `h_k = r_k + z0_k` \[m\].
    pub fn ground_depth_m(&self) -> f64 {
        self.surface_depth_m + self.wheel.sinkage_m
    }
}

/// The steady operating point of one distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxlesSteady {
    /// The torque distribution.
    pub distribution: Distribution,
    /// Which solver found it.
    pub method: Method,
    /// Speed `V = V_set` \[m/s\].
    pub speed_m_per_s: f64,
    /// Slope angle `α` \[rad\].
    pub slope_rad: f64,
    /// Aerodynamic drag `D` \[N\].
    pub drag_n: f64,
    /// Total drive torque `T_tot` \[N m\].
    pub torque_total_nm: f64,
    axles: [AxleSteady; MAX_AXLES],
    len: usize,
    /// Body heave `u` \[m\] (positive down): the depth of the body's axle line at the CG
    /// below its design position, undeformed tires on the virgin surface with every spring at
    /// its design travel (at rest on rigid ground it is about the tire deflection).
    pub heave_m: f64,
    /// Body pitch `θ` \[rad\] (positive nose up).
    pub pitch_rad: f64,
    /// Driveline power `P = 2 Σ T_k ω_k` \[W\].
    pub power_w: f64,
    /// Soil power `2 Σ T_s,k ω_k` \[W\].
    pub soil_power_w: f64,
    /// Useful power `(D + m_t g sin α) V` \[W\]; at a traction reserve
    /// ([`axles_mobility`]) it includes the drawbar power `F_h V`.
    pub useful_power_w: f64,
    /// Force-balance residual `R(T_tot)` \[N\].
    pub residual_n: f64,
}

impl AxlesSteady {
    /// The axles, front to back.
    pub fn axles(&self) -> &[AxleSteady] {
        &self.axles[..self.len]
    }

    /// Vertical balance residual `2 Σ F_k − m_t g cos α` \[N\] for `chassis` (diagnostic).
    pub fn vertical_residual_n(&self, chassis: &Chassis) -> f64 {
        let ca = self.slope_rad.cos();
        2.0 * self.axles().iter().map(|a| a.wheel.load_n).sum::<f64>()
            - chassis.total_mass_kg() * chassis.gravity() * ca
    }

    /// Vehicle efficiency `η = P_useful / P` [-] (`None` when `P ≤ 0`).
    pub fn efficiency(&self) -> Option<f64> {
        (self.power_w > 0.0).then(|| self.useful_power_w / self.power_w)
    }
}

/// Why a distribution has no steady state, or why the solve could not be done. Every variant
/// carries the numbers; [`Self::is_infeasible`] separates outcomes from bad input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AxlesSteadyError {
    /// An input is non-finite or out of range.
    #[error("steady state: `{field}` = {value} is outside {range}")]
    InvalidInput {
        /// The input.
        field: &'static str,
        /// Its value (SI).
        value: f64,
        /// The valid range.
        range: &'static str,
    },
    /// The distribution does not fit the vehicle.
    #[error(transparent)]
    Distribution(#[from] DistributionError),
    /// The axles do not fit the tire (their wheels overlap).
    #[error(transparent)]
    Axles(#[from] AxleError),
    /// The two-axle solver's outcome or error, or one wheel's torque inversion failing.
    #[error(transparent)]
    Solve(#[from] SteadyError),
    /// A driven axle saturates before the force balance closes.
    #[error(
        "failed_traction at {distribution}: axle {axle} reaches slip {slip_max} at T_tot = \
         {torque_total_nm:.1} N m (wheel torque {wheel_torque_nm:.1} N m vs at most \
         {max_wheel_torque_nm:.1} N m) with the force balance R = {residual_n:.1} N still \
         negative"
    )]
    FailedTraction {
        /// The distribution.
        distribution: Distribution,
        /// The axle that saturates, 1-based.
        axle: usize,
        /// Largest feasible total torque found \[N m\].
        torque_total_nm: f64,
        /// Force-balance residual there \[N\].
        residual_n: f64,
        /// Per-wheel torque target just above the edge \[N m\].
        wheel_torque_nm: f64,
        /// Per-wheel torque at `s_max` there \[N m\].
        max_wheel_torque_nm: f64,
        /// `s_max` [-].
        slip_max: f64,
    },
    /// The force balance would need more than the controller's `T_max`.
    #[error(
        "torque_limit at {distribution}: at T_max = {torque_limit_nm:.1} N m the force balance \
         R = {residual_n:.1} N is still negative"
    )]
    TorqueLimit {
        /// The distribution.
        distribution: Distribution,
        /// The limit \[N m\].
        torque_limit_nm: f64,
        /// Force-balance residual there \[N\].
        residual_n: f64,
    },
    /// An axle's load falls below 10 N before the force balance closes.
    #[error(
        "axle_lifted at {distribution}: the load of axle {axle} falls to {load_n:.1} N per wheel \
         (below 10 N) at T_tot = {torque_total_nm:.1} N m"
    )]
    AxleLifted {
        /// The distribution.
        distribution: Distribution,
        /// The axle, 1-based.
        axle: usize,
        /// The load the balances give it \[N\] per wheel.
        load_n: f64,
        /// Total torque \[N m\].
        torque_total_nm: f64,
    },
    /// With no drive torque the vehicle is pushed: it cannot hold `V_set` without braking.
    #[error(
        "needs_braking at {distribution}: with zero torque the net force is {residual_n:.1} N \
         forward"
    )]
    NeedsBraking {
        /// The distribution.
        distribution: Distribution,
        /// `R(0)` \[N\] (> 0).
        residual_n: f64,
    },
    /// The load iteration did not converge.
    #[error(
        "the loads of {distribution} at T_tot = {torque_total_nm:.1} N m did not converge in \
         {iterations} iterations (last change {change_n:e} N)"
    )]
    LoadsNoConvergence {
        /// The distribution.
        distribution: Distribution,
        /// Total torque \[N m\].
        torque_total_nm: f64,
        /// Iterations used.
        iterations: usize,
        /// Last largest change of a load \[N\].
        change_n: f64,
    },
    /// A bracketed root search of the force balance failed.
    #[error("steady-state root search failed: {0}")]
    Root(#[from] RootError),
    /// [`optimal_distribution`]: no distribution tried has a steady state.
    #[error("no feasible distribution among {evaluated} tried")]
    NoFeasibleDistribution {
        /// Distributions solved.
        evaluated: usize,
    },
}

impl AxlesSteadyError {
    /// Whether this is a physical outcome (no steady operating point for this distribution)
    /// rather than bad input or a numerical failure.
    pub fn is_infeasible(&self) -> bool {
        match self {
            Self::Solve(e) => e.is_infeasible(),
            Self::FailedTraction { .. }
            | Self::TorqueLimit { .. }
            | Self::AxleLifted { .. }
            | Self::NeedsBraking { .. } => true,
            _ => false,
        }
    }

    /// A short machine-readable name for a `status` column (the two-axle names, plus
    /// `axle_lifted`, `invalid_distribution`, `invalid_axles`, `no_feasible_distribution`).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::InvalidInput { .. } => "invalid_input",
            Self::Distribution(_) => "invalid_distribution",
            Self::Axles(_) => "invalid_axles",
            Self::Solve(e) => e.kind(),
            Self::FailedTraction { .. } => "failed_traction",
            Self::TorqueLimit { .. } => "torque_limit",
            Self::AxleLifted { .. } => "axle_lifted",
            Self::NeedsBraking { .. } => "needs_braking",
            Self::LoadsNoConvergence { .. } | Self::Root(_) => "no_convergence",
            Self::NoFeasibleDistribution { .. } => "no_feasible_distribution",
        }
    }

    /// The dynamic run status this outcome corresponds to (as [`SteadyError::status`]; a
    /// lifted axle fails traction like a lifted wheel).
    pub fn status(&self) -> Option<Status> {
        match self {
            Self::Solve(e) => e.status(),
            Self::FailedTraction { .. } | Self::AxleLifted { .. } => Some(Status::FailedTraction),
            Self::TorqueLimit { .. } => Some(Status::FailedSpeed),
            Self::NeedsBraking { .. } => Some(Status::NotSteady),
            _ => None,
        }
    }
}

/// The steady state of `chassis` with the torque `distribution` at `run.target_speed` on
/// slope `run.slope_rad` (its `split_rear` is ignored), every wheel on `contact` (wrap the
/// soil in `terrain::MultiPass` so that the pass histories matter). Two axles take the
/// two-axle solver unchanged ([`Method::Determinate`]); more take the joint solve
/// ([`axles_steady_state_joint`]).
pub fn axles_steady_state(
    chassis: &Chassis,
    run: &RunConfig,
    distribution: &Distribution,
    contact: &dyn Contact,
) -> Result<AxlesSteady, AxlesSteadyError> {
    check_fit(chassis, distribution, contact)?;
    if chassis.axle_count() == 2 {
        let s = steady_state(chassis, &two_axle(run, distribution), contact)?;
        return Ok(from_two_axle(chassis, run, distribution, contact, &s));
    }
    axles_steady_state_joint(chassis, run, distribution, contact)
}

/// The joint solve of loads, heave, pitch and slips (module docs) for any number of axles.
/// [`axles_steady_state`] uses it for three or more; for two it reproduces the two-axle
/// solver's loads, which the balances alone determine (a test checks it).
pub fn axles_steady_state_joint(
    chassis: &Chassis,
    run: &RunConfig,
    distribution: &Distribution,
    contact: &dyn Contact,
) -> Result<AxlesSteady, AxlesSteadyError> {
    check_fit(chassis, distribution, contact)?;
    Joint::new(chassis, run, distribution, contact)?.solve()
}

/// Whether `distribution` goes, its steady state and its traction reserve (as
/// [`super::mobility`] for a split): the maximum of `R(T_tot)` over the feasible torques and
/// the largest extra drawbar load the vehicle sustains, pulling back at the hitch height
/// (the vehicle file's, else the axle height `R_u`). The hitch load joins the resistance and
/// its moment `(h_h − R_u) F_h` enters the pitch balance of the joint loads, so it moves load
/// towards the rear axles. Two axles take the two-axle search unchanged; more take the joint
/// loads ([`axles_mobility_joint`]). Errors as for [`super::mobility`]: bad input, a
/// numerical failure, and the outcomes that leave no feasible torque at all.
pub fn axles_mobility(
    chassis: &Chassis,
    run: &RunConfig,
    distribution: &Distribution,
    contact: &dyn Contact,
) -> Result<Mobility<AxlesSteady>, AxlesSteadyError> {
    check_fit(chassis, distribution, contact)?;
    if chassis.axle_count() == 2 {
        let m = mobility(chassis, &two_axle(run, distribution), contact)?;
        let convert = |s: &SteadyState| from_two_axle(chassis, run, distribution, contact, s);
        return Ok(Mobility {
            steady: m.steady.as_ref().map(convert),
            max_residual_n: m.max_residual_n,
            limit: m.limit,
            reserve: TractionReserve {
                reserve_n: m.reserve.reserve_n,
                limit: m.reserve.limit,
                hitch_height_m: m.reserve.hitch_height_m,
                at_max: convert(&m.reserve.at_max),
                iterations: m.reserve.iterations,
            },
        });
    }
    axles_mobility_joint(chassis, run, distribution, contact)
}

/// [`axles_mobility`] on the joint loads for any number of axles; for two it reproduces the
/// two-axle search (a test checks it).
pub fn axles_mobility_joint(
    chassis: &Chassis,
    run: &RunConfig,
    distribution: &Distribution,
    contact: &dyn Contact,
) -> Result<Mobility<AxlesSteady>, AxlesSteadyError> {
    check_fit(chassis, distribution, contact)?;
    let mut joint = Joint::new(chassis, run, distribution, contact)?;
    let r_u = contact.radius_m();
    let hitch_height_m = chassis.hitch_height_m().unwrap_or(r_u);
    mobility_of(&mut joint, hitch_height_m, r_u, &mut Carry::default())
}

/// The two-axle run of a two-axle distribution: its rear share as the split.
fn two_axle(run: &RunConfig, distribution: &Distribution) -> RunConfig {
    RunConfig {
        split_rear: distribution.shares()[1],
        ..*run
    }
}

fn check_fit(
    chassis: &Chassis,
    distribution: &Distribution,
    contact: &dyn Contact,
) -> Result<(), AxlesSteadyError> {
    if distribution.len() != chassis.axle_count() {
        return Err(DistributionError::Length {
            entries: distribution.len(),
            axles: chassis.axle_count(),
        }
        .into());
    }
    check_spacing(chassis.axles(), contact.radius_m())?;
    Ok(())
}

/// Per-axle constants of the load equation.
#[derive(Debug, Clone, Copy, Default)]
struct AxleConst {
    /// `x_k` \[m\].
    x: f64,
    /// `K_k` \[N/m\].
    k_series: f64,
    /// `(K_k/k_k)(F0_k + m_u,k g cos α)` \[N\].
    base: f64,
    /// `m_u,k g cos α` \[N\].
    unsprung: f64,
}

fn axle_consts(chassis: &Chassis, kt: f64, ca: f64) -> [AxleConst; MAX_AXLES] {
    let g = chassis.gravity();
    let mut out = [AxleConst::default(); MAX_AXLES];
    for (c, a) in out.iter_mut().zip(chassis.axles()) {
        let k = a.spring_n_per_m;
        let k_series = k * kt / (k + kt);
        let unsprung = a.unsprung_mass_kg * g * ca;
        *c = AxleConst {
            x: a.position_m,
            k_series,
            // The spring carries F0 at its design travel σ̄ (0 for two axles).
            base: k_series / k * (a.preload_n + unsprung) + k_series * a.design_travel_m,
            unsprung,
        };
    }
    out
}

/// Heave and pitch `(u, θ)` that the two-axle loads and ground depths imply.
fn pose_of(consts: &[AxleConst], loads: &[f64], depths: &[f64]) -> (f64, f64) {
    // u − x_k θ = (F_k − base_k)/K_k + h_k for the first and the last axle.
    let y = |k: usize| (loads[k] - consts[k].base) / consts[k].k_series + depths[k];
    let (a, b) = (0, consts.len() - 1);
    let theta = (y(b) - y(a)) / (consts[a].x - consts[b].x);
    (y(a) + consts[a].x * theta, theta)
}

fn from_two_axle(
    chassis: &Chassis,
    run: &RunConfig,
    distribution: &Distribution,
    contact: &dyn Contact,
    s: &SteadyState,
) -> AxlesSteady {
    let kt = chassis.tire_stiffness_n_per_m(run.inflation_pa);
    let consts = axle_consts(chassis, kt, s.slope_rad.cos());
    let shares = distribution.shares();
    let front = AxleSteady {
        wheel: s.front,
        share: shares[0],
        surface_depth_m: 0.0,
    };
    let rear = AxleSteady {
        wheel: s.rear,
        share: shares[1],
        surface_depth_m: s.front.sinkage_m,
    };
    let (u, theta) = pose_of(
        &consts[..2],
        &[s.front.load_n, s.rear.load_n],
        &[front.ground_depth_m(), rear.ground_depth_m()],
    );
    let _ = contact;
    let mut axles = [front; MAX_AXLES];
    axles[1] = rear;
    AxlesSteady {
        distribution: *distribution,
        method: Method::Determinate,
        speed_m_per_s: s.speed_m_per_s,
        slope_rad: s.slope_rad,
        drag_n: s.drag_n,
        torque_total_nm: s.torque_total_nm,
        axles,
        len: 2,
        heave_m: u,
        pitch_rad: theta,
        power_w: s.power_w,
        soil_power_w: s.soil_power_w,
        useful_power_w: s.useful_power_w,
        residual_n: s.residual_n,
    }
}

/// The joint problem of one distribution.
struct Joint<'a> {
    inv: Inverter<'a>,
    dist: Distribution,
    n: usize,
    consts: [AxleConst; MAX_AXLES],
    v: f64,
    sa: f64,
    ca: f64,
    drag: f64,
    /// `m_t g cos α / 2` \[N\]: what the loads of one side carry.
    half_weight: f64,
    /// `e (m_s g sin α + D) + (h_h − R_u) F_h` \[N m\]: the pitch moment about the axle line
    /// of grade, drag and the hitch load.
    hub: f64,
    /// `D + m_t g sin α + F_h` \[N\].
    resistance: f64,
    /// `hub` and `resistance` without a hitch load.
    hub_free: f64,
    resistance_free: f64,
    /// Extra drawbar load `F_h` \[N\] (0 but for the traction reserve).
    hitch_force: f64,
    t_max: f64,
}

/// What the load iteration carries from one evaluation of `R` to the next: the wheels'
/// warm starts, the last loads and the Jacobian of the load map (the loads change little
/// from one torque to the next, so the last Jacobian is a good one).
#[derive(Debug, Clone, Copy)]
struct Carry {
    warm: [Warm; MAX_AXLES],
    loads: [f64; MAX_AXLES],
    jacobian: Option<Jacobian>,
    started: bool,
}

/// The Jacobian of the load residual `G(F) = L(F) − F` (padded with `−I` beyond `N`).
type Jacobian = SMatrix<f64, MAX_AXLES, MAX_AXLES>;

impl Default for Carry {
    fn default() -> Self {
        Self {
            warm: [Warm::default(); MAX_AXLES],
            loads: [0.0; MAX_AXLES],
            jacobian: None,
            started: false,
        }
    }
}

/// One application of the load map `L`: the wheels solved at the given loads and the loads
/// the balances then give.
#[derive(Debug, Clone, Copy)]
struct Mapped {
    /// The wheels (entries beyond `N` repeat the first).
    wheels: [Wheel; MAX_AXLES],
    surface: [f64; MAX_AXLES],
    next: [f64; MAX_AXLES],
    u: f64,
    theta: f64,
}

/// Load step of the finite-difference Jacobian \[N\].
const JACOBIAN_STEP_N: f64 = 0.25;

#[derive(Debug, Clone, Copy)]
struct JPoint {
    t: f64,
    residual: f64,
    wheels: [Wheel; MAX_AXLES],
    surface: [f64; MAX_AXLES],
    u: f64,
    theta: f64,
}

#[derive(Debug, Clone, Copy)]
enum Infeasible {
    Saturated {
        axle: usize,
        wheel_torque: f64,
        max_wheel_torque: f64,
    },
    Lifted {
        axle: usize,
        load: f64,
    },
}

// Short-lived stack values.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
enum JEval {
    Feasible(JPoint),
    Infeasible(Infeasible),
}

impl<'a> Joint<'a> {
    fn new(
        chassis: &Chassis,
        run: &RunConfig,
        distribution: &Distribution,
        contact: &'a dyn Contact,
    ) -> Result<Self, AxlesSteadyError> {
        let bad = |field, value, range| {
            Err(AxlesSteadyError::InvalidInput {
                field,
                value,
                range,
            })
        };
        let v = run.target_speed;
        if !(v.is_finite() && v > 0.0) {
            return bad("target_speed", v, "(0, inf) m/s");
        }
        let alpha = run.slope_rad;
        if !(alpha.is_finite() && alpha.abs() < std::f64::consts::FRAC_PI_2) {
            return bad("slope_rad", alpha, "(-pi/2, pi/2) rad");
        }
        let e = chassis.cg_height_m() - contact.radius_m();
        if !(e.is_finite() && e > 0.0) {
            return bad(
                "cg_height_m",
                chassis.cg_height_m(),
                "above the wheel radius R_u (e = h_cg - R_u > 0)",
            );
        }
        let (sa, ca) = alpha.sin_cos();
        let g = chassis.gravity();
        let drag = chassis.drag_n(v);
        let kt = chassis.tire_stiffness_n_per_m(run.inflation_pa);
        let m_t = chassis.total_mass_kg();
        Ok(Self {
            inv: Inverter {
                contact,
                s_max: chassis.failure_slip(),
            },
            dist: *distribution,
            n: chassis.axle_count(),
            consts: axle_consts(chassis, kt, ca),
            v,
            sa,
            ca,
            drag,
            half_weight: 0.5 * m_t * g * ca,
            hub: e * (chassis.sprung_mass_kg() * g * sa + drag),
            resistance: drag + m_t * g * sa,
            hub_free: e * (chassis.sprung_mass_kg() * g * sa + drag),
            resistance_free: drag + m_t * g * sa,
            hitch_force: 0.0,
            t_max: chassis.max_torque_nm(),
        })
    }

    /// The loads of the balances at torque `t` with the ground depths `q` folded into
    /// `F_k = q_k + w_k (u − x_k θ)`: returns `(u, θ)`.
    fn pose(&self, t: f64, w: &[f64; MAX_AXLES], q: &[f64; MAX_AXLES]) -> (f64, f64) {
        let (mut sw, mut swx, mut swxx, mut sq, mut sxq, mut sxm) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 0..self.n {
            let x = self.consts[k].x;
            sw += w[k];
            swx += w[k] * x;
            swxx += w[k] * x * x;
            sq += q[k];
            sxq += x * q[k];
            sxm += x * self.consts[k].unsprung;
        }
        // sw u − swx θ = W/2 − Σq ;  swx u − swxx θ = −(hub + T)/2 + Σ x m g cos α − Σ x q.
        let b1 = self.half_weight - sq;
        let b2 = -0.5 * (self.hub + t) + sxm - sxq;
        let det = -sw * swxx + swx * swx;
        let u = (b1 * -swxx - -swx * b2) / det;
        let theta = (sw * b2 - swx * b1) / det;
        (u, theta)
    }

    /// The load map at torque `t`: every wheel's slip by torque inversion at `loads`
    /// (clamped to at least [`MIN_LOAD_N`]) and its history, the ground depths that follow,
    /// and the loads the balances then give. `Err(Infeasible)` when an axle saturates.
    fn map(
        &self,
        t: f64,
        loads: &[f64; MAX_AXLES],
        warm: &mut [Warm; MAX_AXLES],
    ) -> Result<Result<Mapped, Infeasible>, AxlesSteadyError> {
        let shares = self.dist.shares();
        let mut wheels: Option<[Wheel; MAX_AXLES]> = None;
        let mut surface = [0.0; MAX_AXLES];
        let (mut rut, mut s0) = (0.0, 0.0_f64);
        let w = self.consts.map(|c| c.k_series);
        let mut q = [0.0; MAX_AXLES];
        for k in 0..self.n {
            let load = loads[k].max(MIN_LOAD_N);
            let history = if k == 0 {
                PassHistory::VIRGIN
            } else {
                // Capped at 1, the range of Holm's fit, as for two axles.
                PassHistory::new(k as u32, s0.min(1.0))
            };
            let target = 0.5 * shares[k] * t;
            let axle = Axle::Numbered(k as u8 + 1);
            let wheel = match self.inv.invert(axle, load, history, target, &mut warm[k])? {
                Inversion::Root(wh) => wh,
                Inversion::Saturated { max_torque } => {
                    return Ok(Err(Infeasible::Saturated {
                        axle: k + 1,
                        wheel_torque: target,
                        max_wheel_torque: max_torque,
                    }));
                }
            };
            let z0 = wheel.sol.sinkage_m;
            surface[k] = rut;
            let con = self.consts[k];
            q[k] = con.base - con.k_series * (rut + z0);
            rut += z0;
            s0 = s0.max(wheel.sol.query.slip.max(0.0));
            match wheels.as_mut() {
                Some(w) => w[k] = wheel,
                None => wheels = Some([wheel; MAX_AXLES]),
            }
        }
        let Some(wheels) = wheels else {
            return Err(AxlesSteadyError::InvalidInput {
                field: "axles",
                value: self.n as f64,
                range: "2 to 5",
            });
        };
        let (u, theta) = self.pose(t, &w, &q);
        let mut next = [0.0; MAX_AXLES];
        for k in 0..self.n {
            next[k] = q[k] + w[k] * (u - self.consts[k].x * theta);
        }
        Ok(Ok(Mapped {
            wheels,
            surface,
            next,
            u,
            theta,
        }))
    }

    /// The loads the balances give at torque `t` on rigid ground (no sinkage, no rut): the
    /// load iteration's first start.
    fn rigid_ground_loads(&self, t: f64, carry: &mut Carry) {
        let w = self.consts.map(|c| c.k_series);
        let q = self.consts.map(|c| c.base);
        let (u, theta) = self.pose(t, &w, &q);
        for k in 0..self.n {
            carry.loads[k] = q[k] + w[k] * (u - self.consts[k].x * theta);
        }
        carry.started = true;
    }

    /// `G(F) = L(F) − max(F, 10 N)` of a mapped point.
    fn load_residual(&self, loads: &[f64; MAX_AXLES], m: &Mapped) -> [f64; MAX_AXLES] {
        let mut g = [0.0; MAX_AXLES];
        for k in 0..self.n {
            g[k] = m.next[k] - loads[k].max(MIN_LOAD_N);
        }
        g
    }

    /// `R(T_tot)` at `t`, with the loads solved to [`LOAD_TOL_N`] by Newton's method on
    /// `G(F) = 0` (finite-difference Jacobian, kept while it keeps halving the residual).
    fn eval(&self, t: f64, carry: &mut Carry) -> Result<JEval, AxlesSteadyError> {
        let n = self.n;
        if !carry.started {
            self.rigid_ground_loads(t, carry);
        }
        let mut change = f64::INFINITY;
        let mut previous_norm = f64::INFINITY;
        let mut lifted_before: Option<usize> = None;
        // An axle saturating at loads that are not yet the solution (the last torque's, or a
        // Newton step too long) is not the outcome: the step is halved back towards the last
        // loads that mapped, or the iteration restarts from the rigid-ground loads.
        let mut last_good: Option<[f64; MAX_AXLES]> = None;
        let mut retries = 0;
        let mut restarted = false;
        let mut saturated = None;
        let mut no_contact = None;
        let mut best: Option<(f64, Mapped, [f64; MAX_AXLES])> = None;
        let mut from: Option<([f64; MAX_AXLES], [f64; MAX_AXLES], f64, u32)> = None;
        for _ in 0..MAX_LOAD_ITER {
            let loads = carry.loads;
            // A tire model that finds no contact at an iterate's load (a wheel buried under a
            // load far from the solution) is treated as a saturating iterate: an outcome only
            // if it persists.
            let bad = match self.map(t, &loads, &mut carry.warm) {
                Ok(Ok(m)) => Ok(m),
                Ok(Err(why)) => Err(Ok(why)),
                Err(
                    e @ AxlesSteadyError::Solve(
                        SteadyError::Contact { .. } | SteadyError::NoSlipRoot { .. },
                    ),
                ) => Err(Err(e)),
                Err(e) => return Err(e),
            };
            let m = match bad {
                Ok(m) => m,
                Err(why) => {
                    match last_good {
                        Some(good) if retries < 4 => {
                            retries += 1;
                            for k in 0..n {
                                carry.loads[k] = 0.5 * (loads[k] + good[k]);
                            }
                        }
                        // Once per evaluation, whether or not loads mapped before: the
                        // iterates may have come from another torque's loads, far from here.
                        _ if !restarted => {
                            // What the iterates before the restart met is forgotten: only
                            // a bad iterate after it can be the outcome.
                            restarted = true;
                            retries = 0;
                            last_good = None;
                            from = None;
                            saturated = None;
                            no_contact = None;
                            lifted_before = None;
                            carry.jacobian = None;
                            self.rigid_ground_loads(t, carry);
                            continue;
                        }
                        _ => {
                            return match why {
                                Ok(why) => Ok(JEval::Infeasible(why)),
                                Err(e) => Err(e),
                            };
                        }
                    }
                    match why {
                        Ok(why) => saturated = Some(why),
                        Err(e) => no_contact = Some(e),
                    }
                    continue;
                }
            };
            // The budget of halvings is per evaluation: a solution at the saturation edge
            // would otherwise bounce between the two for ever.
            last_good = Some(loads);
            let g = self.load_residual(&loads, &m);
            change = g[..n].iter().fold(0.0, |a, v| f64::max(a, v.abs()));
            let lifted = (0..n).find(|&k| m.next[k] < MIN_LOAD_N && loads[k] <= MIN_LOAD_N);
            if let Some(k) = lifted
                && lifted_before == Some(k)
            {
                return Ok(JEval::Infeasible(Infeasible::Lifted {
                    axle: k + 1,
                    load: m.next[k],
                }));
            }
            lifted_before = lifted;
            if change <= LOAD_TOL_N {
                return Ok(self.finish(t, &m, &mut carry.loads, &loads));
            }
            if best
                .as_ref()
                .is_none_or(|b: &(f64, Mapped, [f64; MAX_AXLES])| change < b.0)
            {
                best = Some((change, m, loads));
            }
            // Backtracking: a Newton step that made the residual larger is halved (up to four
            // times) from where it started.
            if let Some((base, dx, base_change, halvings)) = from {
                if change > base_change && halvings < 4 {
                    let f = 0.5_f64.powi(halvings as i32 + 1);
                    for k in 0..n {
                        carry.loads[k] = (base[k] + f * dx[k]).min(self.half_weight);
                    }
                    from = Some((base, dx, base_change, halvings + 1));
                    continue;
                }
                from = None;
            }
            if carry.jacobian.is_none() || change > 0.5 * previous_norm {
                carry.jacobian = Some(self.jacobian(t, &loads, &g, carry)?);
            }
            previous_norm = change;
            let step = carry
                .jacobian
                .and_then(|j| j.lu().solve(&SVector::<f64, MAX_AXLES>::from(g)))
                .map(|x| -x);
            let mut base = loads;
            for v in &mut base[..n] {
                *v = v.max(MIN_LOAD_N);
            }
            match step {
                Some(dx) if dx.iter().all(|v| v.is_finite()) => {
                    let mut d = [0.0; MAX_AXLES];
                    d[..n].copy_from_slice(&dx.as_slice()[..n]);
                    // No wheel of a solution carries more than the loads of its side together.
                    for k in 0..n {
                        carry.loads[k] = (base[k] + d[k]).min(self.half_weight);
                    }
                    from = Some((base, d, change, 0u32));
                }
                // A singular Jacobian: a plain fixed-point step.
                _ => carry.loads[..n].copy_from_slice(&m.next[..n]),
            }
        }
        // Near a saturating axle the slip, and with it the sinkage, is so sensitive to the
        // load that the map is noisy and strongly curved: the best iterate is converged when
        // its residual is below 1e-4 of the mean wheel load.
        if let Some((residual, m, loads)) = best
            && residual <= LOAD_STALL_REL * self.half_weight / n as f64
        {
            return Ok(self.finish(t, &m, &mut carry.loads, &loads));
        }
        // Iterates on both sides of a saturation that never settle: the solution is at the
        // edge, and the axle saturates there.
        if let Some(why) = saturated {
            return Ok(JEval::Infeasible(why));
        }
        if let Some(e) = no_contact {
            return Err(e);
        }
        Err(AxlesSteadyError::LoadsNoConvergence {
            distribution: self.dist,
            torque_total_nm: t,
            iterations: MAX_LOAD_ITER,
            change_n: change,
        })
    }

    /// The result of a converged load iteration: the wheels mapped at `loads`, or the lifted
    /// axle; the loads are kept for the next evaluation.
    fn finish(
        &self,
        t: f64,
        m: &Mapped,
        carry_loads: &mut [f64; MAX_AXLES],
        loads: &[f64; MAX_AXLES],
    ) -> JEval {
        let n = self.n;
        *carry_loads = *loads;
        if let Some(k) = (0..n).find(|&k| m.next[k] < MIN_LOAD_N) {
            return JEval::Infeasible(Infeasible::Lifted {
                axle: k + 1,
                load: m.next[k],
            });
        }
        let wheels = m.wheels;
        let pull: f64 = wheels[..n].iter().map(|wh| wh.sol.drawbar_pull_n).sum();
        JEval::Feasible(JPoint {
            t,
            residual: 2.0 * pull - self.resistance,
            wheels,
            surface: m.surface,
            u: m.u,
            theta: m.theta,
        })
    }

    /// The finite-difference Jacobian of `G` at `loads` (residual `g`), each column from a
    /// copy of the warm starts so that the probes do not move the iteration's own.
    fn jacobian(
        &self,
        t: f64,
        loads: &[f64; MAX_AXLES],
        g: &[f64; MAX_AXLES],
        carry: &Carry,
    ) -> Result<Jacobian, AxlesSteadyError> {
        let mut jac = -Jacobian::identity();
        for j in 0..self.n {
            // A step up, or down where the step up saturates an axle; where both do, −I
            // stays in this column (a fixed-point direction).
            for step in [JACOBIAN_STEP_N, -JACOBIAN_STEP_N] {
                let mut probe = *loads;
                probe[j] = loads[j].max(MIN_LOAD_N) + step;
                let mut warm = carry.warm;
                // A probe that saturates an axle or finds no contact leaves the column to
                // the other step, as the iteration treats such iterates.
                let m = match self.map(t, &probe, &mut warm) {
                    Ok(Ok(m)) => m,
                    Ok(Err(_))
                    | Err(AxlesSteadyError::Solve(
                        SteadyError::Contact { .. } | SteadyError::NoSlipRoot { .. },
                    )) => continue,
                    Err(e) => return Err(e),
                };
                let gp = self.load_residual(&probe, &m);
                for i in 0..self.n {
                    jac[(i, j)] = (gp[i] - g[i]) / step;
                }
                break;
            }
        }
        Ok(jac)
    }

    /// The outcome of `why`, with the last feasible torque `t` and its residual.
    fn infeasible(&self, t: f64, residual: f64, why: Infeasible) -> AxlesSteadyError {
        match why {
            Infeasible::Saturated {
                axle,
                wheel_torque,
                max_wheel_torque,
            } => AxlesSteadyError::FailedTraction {
                distribution: self.dist,
                axle,
                torque_total_nm: t,
                residual_n: residual,
                wheel_torque_nm: wheel_torque,
                max_wheel_torque_nm: max_wheel_torque,
                slip_max: self.inv.s_max,
            },
            Infeasible::Lifted { axle, load } => AxlesSteadyError::AxleLifted {
                distribution: self.dist,
                axle,
                load_n: load,
                torque_total_nm: t,
            },
        }
    }

    /// The first root of `R` above `T_tot = 0`, or the outcome that prevents it.
    fn solve(&self) -> Result<AxlesSteady, AxlesSteadyError> {
        let mut carry = Carry::default();
        let mut lo = match self.eval(0.0, &mut carry)? {
            JEval::Feasible(p) => p,
            JEval::Infeasible(why) => return Err(self.infeasible(0.0, f64::NAN, why)),
        };
        if lo.residual > 0.0 {
            return Err(AxlesSteadyError::NeedsBraking {
                distribution: self.dist,
                residual_n: lo.residual,
            });
        }
        if lo.residual == 0.0 {
            return Ok(self.state(&lo));
        }
        // First step as for two axles: about 1/R_u N of pull per N m of torque.
        let r_u = self.inv.contact.radius_m();
        let mut t = (-r_u * lo.residual).min(self.t_max);
        for _ in 0..MAX_BRACKET_STEPS {
            match self.eval(t, &mut carry)? {
                JEval::Feasible(p) if p.residual >= 0.0 => {
                    return self.refine(lo, p, &mut carry);
                }
                JEval::Feasible(p) => {
                    if t >= self.t_max {
                        return Err(AxlesSteadyError::TorqueLimit {
                            distribution: self.dist,
                            torque_limit_nm: self.t_max,
                            residual_n: p.residual,
                        });
                    }
                    let slope = (p.residual - lo.residual) / (p.t - lo.t);
                    let step = if slope > 0.0 {
                        1.1 * (-p.residual) / slope
                    } else {
                        p.t
                    };
                    lo = p;
                    t = (t + step.max(0.05 * t + 1.0)).min(self.t_max);
                }
                JEval::Infeasible(why) => return self.edge(lo, t, why, &mut carry),
            }
        }
        Err(RootError::NoConvergence {
            iterations: MAX_BRACKET_STEPS as u32,
            width: self.t_max - lo.t,
        }
        .into())
    }

    /// `lo` is feasible with `R < 0` and `t_hi` infeasible: bisect towards the edge; a
    /// feasible point with `R ≥ 0` on the way brackets the root, otherwise the distribution
    /// fails with what made `t_hi` infeasible.
    fn edge(
        &self,
        mut lo: JPoint,
        t_hi: f64,
        why: Infeasible,
        carry: &mut Carry,
    ) -> Result<AxlesSteady, AxlesSteadyError> {
        let (mut hi, mut why) = (t_hi, why);
        while hi - lo.t > 10.0 * TORQUE_TOL_NM {
            let mid = 0.5 * (lo.t + hi);
            match self.eval(mid, carry)? {
                JEval::Infeasible(w) => {
                    hi = mid;
                    why = w;
                }
                JEval::Feasible(p) if p.residual >= 0.0 => return self.refine(lo, p, carry),
                JEval::Feasible(p) => lo = p,
            }
        }
        Err(self.infeasible(lo.t, lo.residual, why))
    }

    /// The root of `R` in `[lo.t, hi.t]` to [`TORQUE_TOL_NM`] by Brent's method.
    fn refine(
        &self,
        lo: JPoint,
        hi: JPoint,
        carry: &mut Carry,
    ) -> Result<AxlesSteady, AxlesSteadyError> {
        if hi.residual == 0.0 {
            return Ok(self.state(&hi));
        }
        let mut failure = None;
        let mut last: Option<JPoint> = None;
        let root = brent(
            |t| match self.eval(t, carry) {
                Ok(JEval::Feasible(p)) => {
                    last = Some(p);
                    p.residual
                }
                Ok(JEval::Infeasible(why)) => {
                    failure = Some(self.infeasible(lo.t, lo.residual, why));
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
            _ => match self.eval(t, carry)? {
                JEval::Feasible(p) => p,
                JEval::Infeasible(why) => return Err(self.infeasible(lo.t, lo.residual, why)),
            },
        };
        Ok(self.state(&p))
    }

    fn state(&self, p: &JPoint) -> AxlesSteady {
        let contact = self.inv.contact;
        let shares = self.dist.shares();
        let axle = |k: usize| {
            let w = &p.wheels[k];
            let r_l = contact.rolling_radius_m(w.load);
            let s = w.sol.query.slip;
            AxleSteady {
                wheel: WheelSteady {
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
                },
                share: shares[k],
                surface_depth_m: p.surface[k],
            }
        };
        let mut axles = [axle(0); MAX_AXLES];
        for (k, a) in axles.iter_mut().enumerate().take(self.n).skip(1) {
            *a = axle(k);
        }
        let on = &axles[..self.n];
        let power = on
            .iter()
            .map(|a| 2.0 * a.wheel.drive_torque_nm * a.wheel.omega_rad_per_s)
            .sum();
        let soil_power = on
            .iter()
            .map(|a| 2.0 * a.wheel.soil_torque_nm * a.wheel.omega_rad_per_s)
            .sum();
        AxlesSteady {
            distribution: self.dist,
            method: Method::Joint,
            speed_m_per_s: self.v,
            slope_rad: self.sa.atan2(self.ca),
            drag_n: self.drag,
            torque_total_nm: p.t,
            axles,
            len: self.n,
            heave_m: p.u,
            pitch_rad: p.theta,
            power_w: power,
            soil_power_w: soil_power,
            useful_power_w: self.resistance * self.v,
            residual_n: p.residual,
        }
    }
}

impl_sample!(JPoint);

impl Balance for Joint<'_> {
    type Point = JPoint;
    type Carry = Carry;
    type State = AxlesSteady;
    type Error = AxlesSteadyError;

    fn start(&self, carry: &mut Carry) -> Result<JPoint, AxlesSteadyError> {
        match self.eval(0.0, carry)? {
            JEval::Feasible(p) => Ok(p),
            JEval::Infeasible(why) => Err(self.infeasible(0.0, f64::NAN, why)),
        }
    }

    fn probe(&self, t: f64, carry: &mut Carry) -> Result<Probe<JPoint>, AxlesSteadyError> {
        match self.eval(t, carry) {
            Ok(JEval::Feasible(p)) => Ok(Probe::Feasible(p)),
            Ok(JEval::Infeasible(Infeasible::Saturated { axle, .. })) => Ok(Probe::Bound(
                TractionLimit::Slip(Axle::Numbered(axle as u8)),
            )),
            Ok(JEval::Infeasible(Infeasible::Lifted { .. })) => {
                Ok(Probe::Bound(TractionLimit::WheelLift))
            }
            Err(AxlesSteadyError::Solve(
                SteadyError::Contact { axle, .. } | SteadyError::NoSlipRoot { axle, .. },
            )) => Ok(Probe::Bound(TractionLimit::TireFailure(axle))),
            Err(e) => Err(e),
        }
    }

    fn cap(&self) -> (f64, TractionLimit) {
        // A lifting axle is found by the load solve itself, as a bound of the probes.
        (self.t_max, TractionLimit::TorqueCap)
    }

    fn hitch_force(&self) -> f64 {
        self.hitch_force
    }

    fn set_hitch(&mut self, force: f64, arm: f64) {
        self.hitch_force = force;
        self.hub = self.hub_free + arm * force;
        self.resistance = self.resistance_free + force;
    }

    fn needs_braking(&self, residual_n: f64) -> AxlesSteadyError {
        AxlesSteadyError::NeedsBraking {
            distribution: self.dist,
            residual_n,
        }
    }

    fn is_infeasible(e: &AxlesSteadyError) -> bool {
        e.is_infeasible()
    }

    fn refine(
        &self,
        lo: JPoint,
        hi: JPoint,
        carry: &mut Carry,
    ) -> Result<AxlesSteady, AxlesSteadyError> {
        Joint::refine(self, lo, hi, carry)
    }

    fn state(&self, p: &JPoint) -> AxlesSteady {
        Joint::state(self, p)
    }
}

/// Settings of [`optimal_distribution`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistributionSearch {
    /// Two axles: the split sweep and its refinement.
    pub two_axle: SplitSearch,
    /// Edge of each start's first simplex, as a fraction of the way to the other vertices
    /// [-] (0.25).
    pub initial_step: f64,
    /// A start stops when its simplex is this small in the shares [-] (1e-4).
    pub tol: f64,
    /// Most steady solves per start (400).
    pub max_evaluations: usize,
}

impl Default for DistributionSearch {
    fn default() -> Self {
        Self {
            two_axle: SplitSearch::default(),
            initial_step: 0.25,
            tol: 1e-4,
            max_evaluations: 400,
        }
    }
}

/// The minimum-power distribution of [`optimal_distribution`].
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalDistribution {
    /// The steady state at the optimum (its `distribution` is the optimum).
    pub optimum: AxlesSteady,
    /// The steady state at equal shares, or why it has none.
    pub at_equal: Result<AxlesSteady, AxlesSteadyError>,
    /// Power saved at the optimum against equal shares \[W\] (`None` when equal shares are
    /// infeasible).
    pub power_saved_vs_equal_w: Option<f64>,
    /// Steady solves of the search (two axles: the points of the split sweep, without the
    /// golden-section refinement's).
    pub evaluations: usize,
    /// Solves of the search that failed numerically (not as an outcome); each counted as
    /// infinitely expensive.
    pub failed_solves: usize,
    /// Two axles: the split sweep it came from.
    pub two_axle: Option<OptimalSplit>,
}

/// The distribution of minimum steady power for `chassis` in the scenario `run` (its
/// `split_rear` is ignored), every wheel on `contact`. See the module docs for the search;
/// infeasible distributions count as infinitely expensive. Errors on bad input, on a
/// numerical failure of a solve, or when nothing tried is feasible.
pub fn optimal_distribution(
    chassis: &Chassis,
    run: &RunConfig,
    contact: &dyn Contact,
    search: &DistributionSearch,
) -> Result<OptimalDistribution, AxlesSteadyError> {
    let n = chassis.axle_count();
    let equal = Distribution::equal(n)?;
    if n == 2 {
        let opt = optimal_split(chassis, run, contact, &search.two_axle)?;
        let d = Distribution::two_axle(opt.split_rear_pct / 100.0)?;
        let optimum = from_two_axle(chassis, run, &d, contact, &opt.optimum);
        let at_equal = axles_steady_state(chassis, run, &equal, contact);
        let saved = at_equal.as_ref().ok().map(|s| s.power_w - optimum.power_w);
        return Ok(OptimalDistribution {
            optimum,
            at_equal,
            power_saved_vs_equal_w: saved,
            evaluations: opt.grid.len(),
            failed_solves: 0,
            two_axle: Some(opt),
        });
    }
    for (field, value, ok) in [
        (
            "initial_step",
            search.initial_step,
            search.initial_step > 0.0 && search.initial_step <= 1.0,
        ),
        ("tol", search.tol, search.tol > 0.0 && search.tol < 0.1),
    ] {
        if !(value.is_finite() && ok) {
            return Err(AxlesSteadyError::InvalidInput {
                field,
                value,
                range: "initial_step in (0, 1], tol in (0, 0.1)",
            });
        }
    }
    let mut evaluations = 0;
    let mut failed_solves = 0;
    let mut best: Option<AxlesSteady> = None;
    let mut cost = |shares: &[f64]| -> Result<f64, AxlesSteadyError> {
        let d = Distribution::from_shares(shares)?;
        evaluations += 1;
        match axles_steady_state(chassis, run, &d, contact) {
            Ok(s) => {
                if best.is_none_or(|b| s.power_w < b.power_w) {
                    best = Some(s);
                }
                Ok(s.power_w)
            }
            Err(e) if e.is_infeasible() => Ok(f64::INFINITY),
            // A numerical failure at one point of the search costs that point, not the search.
            Err(e) if e.kind() == "no_convergence" => {
                failed_solves += 1;
                Ok(f64::INFINITY)
            }
            Err(e) => Err(e),
        }
    };
    let mut starts = [[0.0; MAX_AXLES]; MAX_AXLES + 1];
    starts[0][..n].fill(1.0 / n as f64);
    for k in 0..n {
        starts[k + 1][k] = 1.0;
    }
    for start in &starts[..=n] {
        nelder_mead(n, &start[..n], search, &mut cost)?;
    }
    let Some(optimum) = best else {
        return Err(AxlesSteadyError::NoFeasibleDistribution {
            evaluated: evaluations,
        });
    };
    let at_equal = axles_steady_state(chassis, run, &equal, contact);
    let saved = at_equal.as_ref().ok().map(|s| s.power_w - optimum.power_w);
    Ok(OptimalDistribution {
        optimum,
        at_equal,
        power_saved_vs_equal_w: saved,
        evaluations: evaluations + 1,
        failed_solves,
        two_axle: None,
    })
}

/// The Euclidean projection of `y` onto the simplex `{d ≥ 0, Σ d = 1}` (sort-based; `n` ≤
/// [`MAX_AXLES`]), and the distance moved.
fn project(y: &[f64]) -> ([f64; MAX_AXLES], f64) {
    let n = y.len();
    let mut sorted = [0.0; MAX_AXLES];
    sorted[..n].copy_from_slice(y);
    sorted[..n].sort_by(|a, b| b.total_cmp(a));
    let (mut cum, mut tau) = (0.0, 0.0);
    for (i, &v) in sorted[..n].iter().enumerate() {
        cum += v;
        let t = (cum - 1.0) / (i + 1) as f64;
        if v - t > 0.0 {
            tau = t;
        }
    }
    let mut d = [0.0; MAX_AXLES];
    let mut dist2 = 0.0;
    for i in 0..n {
        d[i] = (y[i] - tau).clamp(0.0, 1.0);
        dist2 += (d[i] - y[i]) * (d[i] - y[i]);
    }
    (d, dist2.sqrt())
}

/// Nelder–Mead over the first `n − 1` shares (the last is `1 − Σ`), from the simplex at
/// `start` with edges `initial_step` of the way towards the other vertices of the simplex of
/// distributions. Points off the simplex cost the power at their projection times
/// `1 + 10 · distance`.
fn nelder_mead(
    n: usize,
    start: &[f64],
    search: &DistributionSearch,
    cost: &mut impl FnMut(&[f64]) -> Result<f64, AxlesSteadyError>,
) -> Result<(), AxlesSteadyError> {
    let m = n - 1;
    let mut f_at = |y: &[f64; MAX_AXLES]| -> Result<f64, AxlesSteadyError> {
        let mut full = [0.0; MAX_AXLES];
        full[..m].copy_from_slice(&y[..m]);
        full[m] = 1.0 - y[..m].iter().sum::<f64>();
        let (d, dist) = project(&full[..n]);
        Ok(cost(&d[..n])? * (1.0 + 10.0 * dist))
    };
    // Vertices: the start and, for each other vertex e_j of the simplex of distributions but
    // one, the point `initial_step` of the way towards it.
    let mut simplex = [[0.0; MAX_AXLES]; MAX_AXLES];
    let mut values = [f64::INFINITY; MAX_AXLES];
    simplex[0][..m].copy_from_slice(&start[..m]);
    let others = (0..n).filter(|&j| start[j] < 1.0 - 1e-12).take(m);
    for (v, j) in others.enumerate() {
        let vertex = &mut simplex[v + 1];
        for i in 0..m {
            let target = if i == j { 1.0 } else { 0.0 };
            vertex[i] = start[i] + search.initial_step * (target - start[i]);
        }
    }
    let mut used = 0;
    for v in 0..=m {
        values[v] = f_at(&simplex[v])?;
        used += 1;
    }
    if values[..=m].iter().all(|v| v.is_infinite()) {
        return Ok(());
    }
    while used < search.max_evaluations {
        // Order the vertices by value (stable, so ties keep their order).
        let mut order = [0usize, 1, 2, 3, 4];
        order[..=m].sort_by(|&a, &b| values[a].total_cmp(&values[b]));
        let (best, worst, second) = (order[0], order[m], order[m.saturating_sub(1)]);
        let size = (0..=m)
            .map(|v| {
                (0..m)
                    .map(|i| (simplex[v][i] - simplex[best][i]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        if size < search.tol {
            break;
        }
        let mut centroid = [0.0; MAX_AXLES];
        for &v in &order[..m] {
            for i in 0..m {
                centroid[i] += simplex[v][i] / m as f64;
            }
        }
        let along = |coef: f64| {
            let mut p = [0.0; MAX_AXLES];
            for i in 0..m {
                p[i] = centroid[i] + coef * (simplex[worst][i] - centroid[i]);
            }
            p
        };
        let reflected = along(-1.0);
        let f_r = f_at(&reflected)?;
        used += 1;
        if f_r < values[best] {
            let expanded = along(-2.0);
            let f_e = f_at(&expanded)?;
            used += 1;
            (simplex[worst], values[worst]) = if f_e < f_r {
                (expanded, f_e)
            } else {
                (reflected, f_r)
            };
            continue;
        }
        if f_r < values[second] {
            (simplex[worst], values[worst]) = (reflected, f_r);
            continue;
        }
        let (contracted, f_c) = if f_r < values[worst] {
            let c = along(-0.5);
            let f = f_at(&c)?;
            (c, f)
        } else {
            let c = along(0.5);
            let f = f_at(&c)?;
            (c, f)
        };
        used += 1;
        if f_c < values[worst].min(f_r) {
            (simplex[worst], values[worst]) = (contracted, f_c);
            continue;
        }
        // Shrink towards the best vertex.
        let anchor = simplex[best];
        for &v in &order[1..=m] {
            for (x, b) in simplex[v][..m].iter_mut().zip(&anchor) {
                *x = b + 0.5 * (*x - b);
            }
            values[v] = f_at(&simplex[v])?;
            used += 1;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::project;

    #[test]
    fn projection_keeps_points_on_the_simplex_and_moves_others_onto_it() {
        let (d, dist) = project(&[0.2, 0.3, 0.5]);
        assert!(dist < 1e-15 && (d[0] - 0.2).abs() < 1e-15 && (d[2] - 0.5).abs() < 1e-15);
        let (d, dist) = project(&[1.2, -0.1, -0.1]);
        assert!((d[0] - 1.0).abs() < 1e-12 && d[1] == 0.0 && d[2] == 0.0);
        assert!((dist - (0.04f64 + 0.01 + 0.01).sqrt()).abs() < 1e-12);
        let (d, _) = project(&[0.6, 0.6, -0.2]);
        assert!((d[0] - 0.5).abs() < 1e-12 && (d[1] - 0.5).abs() < 1e-12 && d[2] == 0.0);
    }
}
