//! The continuous state of V-4 for a vehicle with 2 to 5 axles, and the names of its entries.
//!
//! The state is a fixed-size vector for the largest vehicle ([`N_STATES`] entries, on the
//! stack): the body's 12 entries, then the suspension travels `σ`, their rates `σ̇` and the
//! spins `ω` of the wheels `w = 2 (k − 1) + side` (axle `k` 1-based, side 0 left, 1 right),
//! each block [`MAX_WHEELS`] long, then the PI integral. The entries of wheels a vehicle does
//! not have stay 0. For two axles the wheels 0–3 are FL, FR, RL, RR.

use nalgebra::SVector;

use crate::axles::MAX_AXLES;

/// Most wheels of a vehicle (two per axle).
pub const MAX_WHEELS: usize = 2 * MAX_AXLES;

/// Number of continuous states (V-4): 12 body, `3 × MAX_WHEELS` wheel (travel, rate, spin),
/// 1 PI integral.
pub const N_STATES: usize = 12 + 3 * MAX_WHEELS + 1;

/// The continuous state vector `y` of V-4 (stack-allocated).
pub type State = SVector<f64, N_STATES>;

/// Index of `X` \[m\] (along-slope position of the CG, earth frame).
pub const X: usize = 0;
/// Index of `Y` \[m\].
pub const Y: usize = 1;
/// Index of `Z` \[m\] (terrain normal, positive into the ground).
pub const Z: usize = 2;
/// Index of the yaw angle `ψ` \[rad\].
pub const PSI: usize = 3;
/// Index of the pitch angle `θ` \[rad\] (positive nose up).
pub const THETA: usize = 4;
/// Index of the roll angle `φ` \[rad\] (positive right side down).
pub const PHI: usize = 5;
/// Index of the body-x CG velocity `u` \[m/s\].
pub const U: usize = 6;
/// Index of the body-y CG velocity `v` \[m/s\].
pub const V: usize = 7;
/// Index of the body-z CG velocity `w` \[m/s\].
pub const W: usize = 8;
/// Index of the roll rate `p` \[rad/s\].
pub const P: usize = 9;
/// Index of the pitch rate `q` \[rad/s\].
pub const Q: usize = 10;
/// Index of the yaw rate `r` \[rad/s\].
pub const R: usize = 11;
/// Index of the first wheel's suspension extension `σ_0` \[m\] (wheel `w` at `SIGMA + w`).
pub const SIGMA: usize = 12;
/// Index of the first wheel's extension rate `σ̇_0` \[m/s\] (wheel `w` at `SIGMA_DOT + w`).
pub const SIGMA_DOT: usize = SIGMA + MAX_WHEELS;
/// Index of the first wheel's spin rate `ω_0` \[rad/s\] (wheel `w` at `OMEGA + w`).
pub const OMEGA: usize = SIGMA_DOT + MAX_WHEELS;
/// Index of the PI integral of the speed error `I_ε` \[m\].
pub const INTEGRAL: usize = OMEGA + MAX_WHEELS;

/// Index of wheel `w`'s suspension extension `σ_w` \[m\].
pub const fn sigma(w: usize) -> usize {
    SIGMA + w
}
/// Index of wheel `w`'s extension rate `σ̇_w` \[m/s\].
pub const fn sigma_dot(w: usize) -> usize {
    SIGMA_DOT + w
}
/// Index of wheel `w`'s spin `ω_w` \[rad/s\].
pub const fn omega(w: usize) -> usize {
    OMEGA + w
}

/// Wheel names of a two-axle vehicle in state order (V-1.3).
pub const TWO_AXLE_WHEEL_NAMES: [&str; 4] = ["FL", "FR", "RL", "RR"];

/// Wheel names `1L`, `1R`, … of a vehicle with three or more axles, by wheel index.
pub const AXLE_WHEEL_NAMES: [&str; MAX_WHEELS] =
    ["1L", "1R", "2L", "2R", "3L", "3R", "4L", "4R", "5L", "5R"];

/// The name of wheel `w` of a vehicle with `axles` axles: FL, FR, RL, RR for two axles (the
/// names of the two-axle tables), `1L`, `1R`, `2L`, … otherwise; `"?"` beyond the vehicle.
pub fn wheel_name(w: usize, axles: usize) -> &'static str {
    if axles == 2 {
        TWO_AXLE_WHEEL_NAMES.get(w).copied().unwrap_or("?")
    } else {
        AXLE_WHEEL_NAMES.get(w).copied().unwrap_or("?")
    }
}

/// A named entry of the state vector of a vehicle with `axles` axles, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dof {
    /// Index into the state.
    pub index: usize,
    /// Axles of the vehicle (for the wheel names).
    pub axles: usize,
}

impl std::fmt::Display for Dof {
    /// The entry's symbol with its unit and index, e.g. `omega_RL [rad/s] (index 34)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const BODY: [&str; 12] = [
            "X [m]",
            "Y [m]",
            "Z [m]",
            "psi [rad]",
            "theta [rad]",
            "phi [rad]",
            "u [m/s]",
            "v [m/s]",
            "w [m/s]",
            "p [rad/s]",
            "q [rad/s]",
            "r [rad/s]",
        ];
        let i = self.index;
        let name = |w: usize| wheel_name(w, self.axles);
        match i {
            0..SIGMA => write!(f, "{}", BODY[i])?,
            SIGMA..SIGMA_DOT => write!(f, "sigma_{} [m]", name(i - SIGMA))?,
            SIGMA_DOT..OMEGA => write!(f, "sigma_dot_{} [m/s]", name(i - SIGMA_DOT))?,
            OMEGA..INTEGRAL => write!(f, "omega_{} [rad/s]", name(i - OMEGA))?,
            INTEGRAL => write!(f, "I_eps [m]")?,
            _ => write!(f, "unknown")?,
        }
        write!(f, " (index {i})")
    }
}

/// The first non-finite entry of `y`, if any, as its index and value.
pub fn first_non_finite(y: &State) -> Option<(usize, f64)> {
    y.iter().position(|v| !v.is_finite()).map(|i| (i, y[i]))
}

/// Magnitudes beyond which a state entry can only mean that the integration diverged: the body
/// flipped past the Euler-angle singularity, a suspension travelled a metre, a wheel spun at
/// 800 m/s. Positions along the ground and the heading are unbounded.
pub const DIVERGENCE_BOUNDS: [f64; N_STATES] = {
    let body = [
        f64::INFINITY, // X
        f64::INFINITY, // Y
        100.0,         // Z [m]
        f64::INFINITY, // psi
        1.5,           // theta [rad]
        1.5,           // phi [rad]
        300.0,         // u [m/s]
        300.0,         // v [m/s]
        300.0,         // w [m/s]
        100.0,         // p [rad/s]
        100.0,         // q [rad/s]
        100.0,         // r [rad/s]
    ];
    let mut b = [0.0; N_STATES];
    let mut i = 0;
    while i < N_STATES {
        b[i] = match i {
            0..SIGMA => body[i],
            SIGMA..SIGMA_DOT => 1.0,   // sigma [m]
            SIGMA_DOT..OMEGA => 100.0, // sigma_dot [m/s]
            OMEGA..INTEGRAL => 2000.0, // omega [rad/s]
            _ => 1e6,                  // I_eps [m]
        };
        i += 1;
    }
    b
};

/// The first finite entry of `y` beyond its [`DIVERGENCE_BOUNDS`], as its index, value and
/// bound.
pub fn first_out_of_bounds(y: &State) -> Option<(usize, f64, f64)> {
    y.iter()
        .zip(DIVERGENCE_BOUNDS)
        .position(|(v, b)| v.abs() > b)
        .map(|i| (i, y[i], DIVERGENCE_BOUNDS[i]))
}
