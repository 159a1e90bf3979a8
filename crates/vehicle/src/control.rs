//! PI cruise control (V-9, eqs 27–28) and the fixed torque split of the driveline (V-6.4).

use serde::{Deserialize, Serialize};

use crate::error::{ParamError, check};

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

/// Central differential with a fixed front/rear split and open axle differentials (V-6.4).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
pub struct TorqueSplit {
    rear: f64,
}

impl TorqueSplit {
    /// A split delivering `rear_pct` [%] of the total torque to the rear axle (0 = FWD,
    /// 100 = RWD); errors outside [0, 100].
    pub fn from_rear_pct(rear_pct: f64) -> Result<Self, ParamError> {
        let pct = check("split_rear_pct", rear_pct, "[0, 100] %", |v| {
            (0.0..=100.0).contains(&v)
        })?;
        Ok(Self { rear: pct / 100.0 })
    }

    /// Rear-axle share `λ` [-].
    pub fn rear_fraction(&self) -> f64 {
        self.rear
    }

    /// Per-wheel drive torques `T_d,i` \[N m\] in FL, FR, RL, RR order for a total torque
    /// `total_nm` \[N m\]: `(1 − λ) T/2` per front wheel, `λ T/2` per rear wheel.
    pub fn wheel_torques(&self, total_nm: f64) -> [f64; 4] {
        let rear_axle = self.rear * total_nm;
        let front_axle = total_nm - rear_axle;
        [
            0.5 * front_axle,
            0.5 * front_axle,
            0.5 * rear_axle,
            0.5 * rear_axle,
        ]
    }

    /// Whether the front (`front = true`) or rear axle receives torque.
    pub fn drives(&self, front: bool) -> bool {
        if front {
            self.rear < 1.0
        } else {
            self.rear > 0.0
        }
    }
}
