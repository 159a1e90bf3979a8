//! Typed errors: parameter validation and run failures, each carrying the numbers.

use tire::ContactError;

use crate::state::Dof;

/// A vehicle or run parameter outside its valid range: the one parameter error of every
/// tractive crate ([`terrain::ParamError`]), naming the field as it appears in the parameter
/// file, the value and the range, so that a caller reading a file can prefix the file name.
pub use terrain::ParamError;

/// Checks that `value` is finite and satisfies `ok`, reporting `range` otherwise.
pub(crate) use terrain::check_param as check;

/// Why the per-wheel vertical load solve of V-10.3 found no load.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadSolveError {
    /// The tire model failed at every load it was asked about down to the lower bracket end.
    #[error("tire model failed at load {load_n:.3} N (overlap {overlap_m:e} m): {source}")]
    Tire {
        /// Load of the failing call \[N\].
        load_n: f64,
        /// Overlap `Δ` of the wheel with its surface \[m\].
        overlap_m: f64,
        /// The tire model's error.
        source: ContactError,
    },
    /// Even the upper bracket end `F_hi` \[N\] leaves the wheel overlap unresolved
    /// (`F/k_t + z0(F) < Δ`): the wheel is pushed into the ground by more than it can carry.
    #[error(
        "no load up to {max_load_n:.1} N carries the overlap {overlap_m:e} m (residual {residual_m:e} m)"
    )]
    Overloaded {
        /// Upper bracket end `5 m_t g` \[N\].
        max_load_n: f64,
        /// Overlap `Δ` \[m\].
        overlap_m: f64,
        /// `g(F_hi)` \[m\] (negative).
        residual_m: f64,
    },
    /// The safeguarded iteration ran out of iterations.
    #[error("load solve did not converge in {iterations} iterations (bracket [{lo_n}, {hi_n}] N)")]
    NoConvergence {
        /// Iterations used.
        iterations: u32,
        /// Lower bracket end \[N\].
        lo_n: f64,
        /// Upper bracket end \[N\].
        hi_n: f64,
    },
}

/// Why a simulation stopped with an error (as opposed to a physical outcome such as
/// `failed_traction`, which is a [`crate::Status`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    /// A parameter is invalid.
    #[error("invalid parameter: {0}")]
    Param(#[from] ParamError),
    /// The state became NaN or infinite.
    #[error("state turned non-finite at t = {t_s} s in degree of freedom `{dof}` (value {value})")]
    NonFinite {
        /// Simulated time of the step that produced it \[s\].
        t_s: f64,
        /// The first non-finite entry of the state vector.
        dof: Dof,
        /// Its value.
        value: f64,
    },
    /// A state entry left its physical range ([`crate::state::DIVERGENCE_BOUNDS`]): the
    /// integration diverged (typically a step too large for the stiffest mode) before the
    /// state reached infinity.
    #[error(
        "state diverged at t = {t_s} s: degree of freedom `{dof}` = {value} is beyond its \
         physical bound ±{bound} (is the step size stable?)"
    )]
    Diverged {
        /// Simulated time of the stage or step that produced it \[s\].
        t_s: f64,
        /// The first entry beyond its bound.
        dof: Dof,
        /// Its value.
        value: f64,
        /// The bound.
        bound: f64,
    },
    /// The vertical load solve (tire model) failed for one wheel.
    #[error("contact of wheel {wheel} failed at t = {t_s} s: {source}")]
    Contact {
        /// Wheel name (`FL`, `FR`, `RL`, `RR` for two axles, `1L`, `1R`, `2L`, … for more).
        wheel: &'static str,
        /// Simulated time \[s\].
        t_s: f64,
        /// What failed.
        source: LoadSolveError,
    },
    /// The initial pose (V-12.2) could not be computed because a tire solve failed.
    #[error("initial pose: tire solve at load {load_n:.1} N failed: {source}")]
    InitialPose {
        /// Static wheel load \[N\].
        load_n: f64,
        /// The tire model's error.
        source: ContactError,
    },
}
