//! The 25-entry continuous state of V-4 and the names of its entries.

use nalgebra::SVector;

/// Number of continuous states (V-4): 12 sprung, 8 unsprung, 4 wheel spins, 1 PI integral.
pub const N_STATES: usize = 25;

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
/// Index of the first suspension extension `σ_FL` \[m\] (then FR, RL, RR).
pub const SIGMA: usize = 12;
/// Index of the first suspension extension rate `σ̇_FL` \[m/s\].
pub const SIGMA_DOT: usize = 16;
/// Index of the first wheel spin rate `ω_FL` \[rad/s\].
pub const OMEGA: usize = 20;
/// Index of the PI integral of the speed error `I_ε` \[m\].
pub const INTEGRAL: usize = 24;

/// Wheel names in state order (V-1.3).
pub const WHEEL_NAMES: [&str; 4] = ["FL", "FR", "RL", "RR"];

/// A named entry of the state vector, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dof(pub usize);

impl Dof {
    /// The entry's symbol with its unit, e.g. `"omega_RL \[rad/s\]"`.
    pub fn name(self) -> &'static str {
        const NAMES: [&str; N_STATES] = [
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
            "sigma_FL [m]",
            "sigma_FR [m]",
            "sigma_RL [m]",
            "sigma_RR [m]",
            "sigma_dot_FL [m/s]",
            "sigma_dot_FR [m/s]",
            "sigma_dot_RL [m/s]",
            "sigma_dot_RR [m/s]",
            "omega_FL [rad/s]",
            "omega_FR [rad/s]",
            "omega_RL [rad/s]",
            "omega_RR [rad/s]",
            "I_eps [m]",
        ];
        NAMES.get(self.0).copied().unwrap_or("unknown")
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} (index {})", self.name(), self.0)
    }
}

/// The first non-finite entry of `y`, if any.
pub fn first_non_finite(y: &State) -> Option<(Dof, f64)> {
    y.iter()
        .position(|v| !v.is_finite())
        .map(|i| (Dof(i), y[i]))
}

/// Magnitudes beyond which a state entry can only mean that the integration diverged: the body
/// flipped past the Euler-angle singularity, a suspension travelled a metre, a wheel spun at
/// 800 m/s. Positions along the ground and the heading are unbounded.
pub const DIVERGENCE_BOUNDS: [f64; N_STATES] = [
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
    1.0,           // sigma_FL [m]
    1.0,           // sigma_FR [m]
    1.0,           // sigma_RL [m]
    1.0,           // sigma_RR [m]
    100.0,         // sigma_dot_FL [m/s]
    100.0,         // sigma_dot_FR [m/s]
    100.0,         // sigma_dot_RL [m/s]
    100.0,         // sigma_dot_RR [m/s]
    2000.0,        // omega_FL [rad/s]
    2000.0,        // omega_FR [rad/s]
    2000.0,        // omega_RL [rad/s]
    2000.0,        // omega_RR [rad/s]
    1e6,           // I_eps [m]
];

/// The first finite entry of `y` beyond its [`DIVERGENCE_BOUNDS`], with the bound.
pub fn first_out_of_bounds(y: &State) -> Option<(Dof, f64, f64)> {
    y.iter()
        .zip(DIVERGENCE_BOUNDS)
        .position(|(v, b)| v.abs() > b)
        .map(|i| (Dof(i), y[i], DIVERGENCE_BOUNDS[i]))
}
