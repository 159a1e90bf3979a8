//! # vehicle: the 14-DOF off-road vehicle of Senatore & Sandu (2011)
//!
//! A four-wheeled vehicle on deformable soil (paper Section 3; docs/model.md,
//! the "Vehicle: …" sections, whose clause tags `V-…` the comments cite):
//! a 6-DOF sprung body (Newton–Euler, eq 24), four unsprung vertical DOF (eq 25), four wheel
//! spins, yaw–pitch–roll Euler angles (eq 26), linear suspension, aerodynamic drag, gravity on
//! a slope, a central differential with a fixed torque split, a PI cruise controller
//! (eqs 27–28) and rut maps through which each rear wheel rolls in the rut of the front wheel
//! of its side (multi-pass, V-8). The same model, one right-hand side and one simulation,
//! serves vehicles with 2 to 5 axles ([`axles`]; each axle in the ruts of those ahead). Tire
//! forces come from one [`tire::Contact`] all wheels roll on: any [`tire::TireModel`] bound to
//! any [`terrain::SoilModel`], directly or tabulated (architecture invariant 3: no concrete
//! soil or tire here).
//!
//! ## Conventions
//! * Frames SAE J670e (V-1): body `x` forward, `y` right, `z` down; earth frame aligned with
//!   the terrain plane, `X` uphill, `Z` into the ground; contact frame `K_i` with `z_K` the
//!   terrain normal. Euler order yaw → pitch → roll; pitch positive nose up.
//! * Wheel order FL, FR, RL, RR (`1L, 1R, 2L, …` with more axles). Spin `ω > 0` rolling forward; slip `s = 1 − V_x/(ω R_l)`
//!   positive when driving. Drive and soil torques positive in the forward-driving sense.
//! * SI units inside (m, s, kg, N, rad); non-SI only in parameter-file keys with a suffix.
//!
//! ## Main types
//! [`VehicleParams`] → [`Chassis`] and [`RunParams`] → [`RunConfig`] (validated with
//! `TryFrom`), [`Vehicle`] (the right-hand side, with its torque [`Distribution`]),
//! [`Simulation`] (RK4 at fixed step with rut maps and warm starts), [`run_to_outcome`]
//! (steady-state detection and failure statuses), for 2 to 5 axles alike.
//! [`steady_state`] (the direct steady state of V-11, no integration) and
//! [`optimal_distribution`]; [`mobility`] (whether a torque distribution goes, and its
//! traction reserve, for mobility maps).
//!
//! This crate does no I/O (architecture invariant 4).

pub mod axles;
mod control;
mod error;
pub mod integrate;
pub mod kinematics;
mod load;
mod model;
mod outcome;
mod params;
mod rut;
mod sim;
pub mod state;
mod steady;

pub use axles::{
    Axle as AxleSpec, AxleError, AxleParams, Distribution, DistributionError, MAX_AXLES, MIN_AXLES,
};
pub use control::PiSpeedController;
pub use error::{LoadSolveError, ParamError, VehicleError};
pub use load::{LOAD_TOL_M, MIN_LOAD_N, WheelHint};
pub use model::{Evaluation, Vehicle, VehicleBuildError, WheelState};
pub use outcome::{Observer, RunOutcome, Status, SteadyCriteria, WindowMeans, run_to_outcome};
pub use params::{
    Chassis, ChassisError, CruiseControlParams, LateralParams, RunConfig, RunParams, VehicleParams,
};
pub use rut::{RutMap, RutSample};
pub use sim::{RUT_MARGIN_M, RUT_SPACING_M, Simulation};
pub use state::{Dof, MAX_WHEELS, N_STATES, State};
pub use steady::{
    Axle, AxleSteady, DistributionSearch, HITCH_TOL_N, LOAD_TOL_N, LoadModel, Mobility,
    OptimalDistribution, SLIP_MIN, SLIP_TOL, SplitPoint, SplitSearch, SplitSweep, SteadyError,
    SteadyState, TORQUE_TOL_NM, TractionLimit, TractionReserve, WheelSteady, mobility,
    optimal_distribution, steady_state,
};
