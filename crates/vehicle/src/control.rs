//! PI cruise control (V-9, eqs 27–28).

/// The PI speed controller of eqs (27)–(28) with torque clamp and conditional-integration
/// anti-windup (V-9). Pure: the integral `I_ε` is part of the state vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiSpeedController {
    /// Proportional gain `K_p` [N m per m/s].
    pub kp: f64,
    /// Integral gain `K_i` [N m per m].
    pub ki: f64,
    /// Total torque limit `T_max` \[N m\].
    pub t_max: f64,
}

impl PiSpeedController {
    /// Total drive torque `T_tot = clamp(K_p ε + K_i I_ε, 0, T_max)` \[N m\] and the integral
    /// rate `İ_ε` \[m/s\] for speed error `error_m_per_s = V_set − u` \[m/s\] and integral
    /// `integral_m` \[m\]. `İ_ε = 0` while the command is saturated and the error would push it
    /// further out (anti-windup, V-9).
    pub fn command(&self, error_m_per_s: f64, integral_m: f64) -> (f64, f64) {
        let t_cmd = self.kp * error_m_per_s + self.ki * integral_m;
        let windup =
            (t_cmd >= self.t_max && error_m_per_s > 0.0) || (t_cmd <= 0.0 && error_m_per_s < 0.0);
        let rate = if windup { 0.0 } else { error_m_per_s };
        (t_cmd.clamp(0.0, self.t_max), rate)
    }
}
