//! Running to an outcome: steady-state detection (V-12.3) and failure statuses (V-12.4).

use crate::error::VehicleError;
use crate::model::Evaluation;
use crate::sim::Simulation;
use crate::state::{self as ix, State};

/// How a run ended (V-12.3, V-12.4, V-10.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// A steady window was found.
    Steady,
    /// No steady window by `t_end`, speed held.
    NotSteady,
    /// A driven wheel's slip stayed above `s_max` for 1 s, or exceeded 0.9.
    FailedTraction,
    /// `u < V_set − 1 km/h` at `t_end`.
    FailedSpeed,
    /// A wheel's load solve failed (the tire model found no equilibrium).
    TireFailure,
}

impl Status {
    /// The name used in tables (`steady`, `not_steady`, `failed_traction`, `failed_speed`,
    /// `tire_failure`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Steady => "steady",
            Self::NotSteady => "not_steady",
            Self::FailedTraction => "failed_traction",
            Self::FailedSpeed => "failed_speed",
            Self::TireFailure => "tire_failure",
        }
    }
}

/// Steady-state detection settings (V-12.3). `Default` gives the values of V-12.3 and V-12.4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyCriteria {
    /// Sampling interval \[s\] (0.01).
    pub sample_interval_s: f64,
    /// Window length \[s\] (2.0).
    pub window_s: f64,
    /// Earliest time at which a window may end \[s\] (10).
    pub earliest_end_s: f64,
    /// Speed band `|u − V_set|` \[m/s\] (0.02).
    pub speed_tol_m_per_s: f64,
    /// Relative torque band (0.005 of the mean).
    pub torque_rel_tol: f64,
    /// Absolute torque band \[N m\] (1).
    pub torque_abs_tol_nm: f64,
    /// Slip band per wheel `max s − min s` [-] (0.002).
    pub slip_band: f64,
    /// Time a driven wheel may stay above `s_max` before `failed_traction` \[s\] (1.0).
    pub traction_time_s: f64,
    /// Slip that fails at once (0.9, the end of the tire model's validity).
    pub slip_limit: f64,
    /// Speed deficit at `t_end` that fails \[m/s\] (1 km/h).
    pub speed_deficit_m_per_s: f64,
}

impl Default for SteadyCriteria {
    fn default() -> Self {
        Self {
            sample_interval_s: 0.01,
            window_s: 2.0,
            earliest_end_s: 10.0,
            speed_tol_m_per_s: 0.02,
            torque_rel_tol: 0.005,
            torque_abs_tol_nm: 1.0,
            slip_band: 0.002,
            traction_time_s: 1.0,
            slip_limit: tire::MAX_SLIP,
            speed_deficit_m_per_s: 1.0 / 3.6,
        }
    }
}

/// Receives the 100 Hz samples of a run (V-12.5). The unit type `()` ignores them.
pub trait Observer {
    /// Called at every sample time `t_s` \[s\] with the state and the forces there.
    fn sample(&mut self, t_s: f64, state: &State, evaluation: &Evaluation) {
        let _ = (t_s, state, evaluation);
    }
}

impl Observer for () {}

/// Means over a window of samples. Per-wheel arrays are in FL, FR, RL, RR order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindowMeans {
    /// Window start and end times \[s\].
    pub window_s: (f64, f64),
    /// Body-x speed `u` \[m/s\].
    pub speed_m_per_s: f64,
    /// Total drive torque `T_tot` \[N m\].
    pub torque_total_nm: f64,
    /// Driveline power `Σ T_d ω` \[W\].
    pub drive_power_w: f64,
    /// Soil power `Σ T_s ω` \[W\].
    pub soil_power_w: f64,
    /// Aerodynamic drag \[N\].
    pub drag_n: f64,
    /// Drive torques `T_d` \[N m\].
    pub drive_torque_nm: [f64; 4],
    /// Soil torques `T_s` \[N m\].
    pub soil_torque_nm: [f64; 4],
    /// Wheel spins `ω` \[rad/s\].
    pub omega_rad_per_s: [f64; 4],
    /// Slips `s` [-].
    pub slip: [f64; 4],
    /// Loads `F_z` \[N\].
    pub load_n: [f64; 4],
    /// Drawbar pulls `F_x` \[N\].
    pub drawbar_pull_n: [f64; 4],
    /// Sinkages `z0` \[m\].
    pub sinkage_m: [f64; 4],
    /// Previous-pass slip `s0` given to each wheel's soil [-] (0 for the front wheels).
    pub previous_slip: [f64; 4],
}

impl WindowMeans {
    /// Left/right mean of a per-wheel quantity: `(front, rear)`.
    pub fn axle_means(q: &[f64; 4]) -> (f64, f64) {
        (0.5 * (q[0] + q[1]), 0.5 * (q[2] + q[3]))
    }

    /// Slip difference between the axles `Δs = |s_front − s_rear|` [-] (V-11.3).
    pub fn slip_difference(&self) -> f64 {
        let (f, r) = Self::axle_means(&self.slip);
        (f - r).abs()
    }
}

/// The result of [`run_to_outcome`].
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// How the run ended.
    pub status: Status,
    /// Time at which it ended \[s\].
    pub t_end_s: f64,
    /// Means over the steady window (or the last window before the end).
    pub means: WindowMeans,
    /// Peak front / rear axle drive torque over the run \[N m\].
    pub peak_axle_torque_nm: (f64, f64),
    /// The error behind a [`Status::TireFailure`].
    pub failure: Option<VehicleError>,
}

#[derive(Debug, Clone, Copy, Default)]
struct Sample {
    t: f64,
    u: f64,
    t_tot: f64,
    p_drive: f64,
    p_soil: f64,
    drag: f64,
    td: [f64; 4],
    ts: [f64; 4],
    omega: [f64; 4],
    slip: [f64; 4],
    fz: [f64; 4],
    fx: [f64; 4],
    z0: [f64; 4],
    s0: [f64; 4],
}

impl Sample {
    fn of(t: f64, y: &State, e: &Evaluation) -> Self {
        let w = &e.wheels;
        Self {
            t,
            u: y[ix::U],
            t_tot: e.torque_total_nm,
            p_drive: e.drive_power_w(),
            p_soil: e.soil_power_w(),
            drag: e.drag_n,
            td: w.map(|w| w.drive_torque_nm),
            ts: w.map(|w| w.soil_torque_nm),
            omega: w.map(|w| w.omega_rad_per_s),
            slip: w.map(|w| w.slip),
            fz: w.map(|w| w.load_n),
            fx: w.map(|w| w.drawbar_pull_n),
            z0: w.map(|w| w.sinkage_m),
            s0: w.map(|w| {
                if w.history.n_passes > 0 {
                    w.history.previous_slip
                } else {
                    0.0
                }
            }),
        }
    }
}

/// Fixed-capacity ring of the last window's samples.
struct Window {
    buf: Vec<Sample>,
    head: usize,
    len: usize,
}

impl Window {
    fn new(cap: usize) -> Self {
        Self {
            buf: vec![Sample::default(); cap.max(1)],
            head: 0,
            len: 0,
        }
    }
    fn push(&mut self, s: Sample) {
        let cap = self.buf.len();
        if self.len == cap {
            self.buf[self.head] = s;
            self.head = (self.head + 1) % cap;
        } else {
            self.buf[(self.head + self.len) % cap] = s;
            self.len += 1;
        }
    }
    fn full(&self) -> bool {
        self.len == self.buf.len()
    }
    fn iter(&self) -> impl Iterator<Item = &Sample> {
        let cap = self.buf.len();
        (0..self.len).map(move |k| &self.buf[(self.head + k) % cap])
    }
    fn steady(&self, c: &SteadyCriteria, v_set: f64) -> bool {
        if !self.full() {
            return false;
        }
        let n = self.len as f64;
        let mut t_min = f64::INFINITY;
        let mut t_max = f64::NEG_INFINITY;
        let mut t_sum = 0.0;
        let mut s_min = [f64::INFINITY; 4];
        let mut s_max = [f64::NEG_INFINITY; 4];
        for s in self.iter() {
            if (s.u - v_set).abs() > c.speed_tol_m_per_s {
                return false;
            }
            t_min = t_min.min(s.t_tot);
            t_max = t_max.max(s.t_tot);
            t_sum += s.t_tot;
            for i in 0..4 {
                s_min[i] = s_min[i].min(s.slip[i]);
                s_max[i] = s_max[i].max(s.slip[i]);
            }
        }
        t_max - t_min <= c.torque_rel_tol * (t_sum / n) + c.torque_abs_tol_nm
            && (0..4).all(|i| s_max[i] - s_min[i] <= c.slip_band)
    }
    fn means(&self) -> WindowMeans {
        let mut m = WindowMeans::default();
        if self.len == 0 {
            return m;
        }
        let n = self.len as f64;
        let add4 = |acc: &mut [f64; 4], v: &[f64; 4]| {
            for i in 0..4 {
                acc[i] += v[i] / n;
            }
        };
        let mut first = f64::NAN;
        let mut last = f64::NAN;
        for (k, s) in self.iter().enumerate() {
            if k == 0 {
                first = s.t;
            }
            last = s.t;
            m.speed_m_per_s += s.u / n;
            m.torque_total_nm += s.t_tot / n;
            m.drive_power_w += s.p_drive / n;
            m.soil_power_w += s.p_soil / n;
            m.drag_n += s.drag / n;
            add4(&mut m.drive_torque_nm, &s.td);
            add4(&mut m.soil_torque_nm, &s.ts);
            add4(&mut m.omega_rad_per_s, &s.omega);
            add4(&mut m.slip, &s.slip);
            add4(&mut m.load_n, &s.fz);
            add4(&mut m.drawbar_pull_n, &s.fx);
            add4(&mut m.sinkage_m, &s.z0);
            add4(&mut m.previous_slip, &s.s0);
        }
        m.window_s = (first, last);
        m
    }
}

/// Runs `sim` until a steady window is found, a failure occurs or `t_end` is reached
/// (V-12.3, V-12.4), sampling every `criteria.sample_interval_s` into `observer`.
///
/// Physical outcomes (including a failed load solve, `tire_failure`) are returned as a
/// [`RunOutcome`]; a non-finite state is an `Err` ([`VehicleError::NonFinite`]).
pub fn run_to_outcome<O: Observer + ?Sized>(
    sim: &mut Simulation<'_>,
    criteria: &SteadyCriteria,
    observer: &mut O,
) -> Result<RunOutcome, VehicleError> {
    let dt = sim.vehicle().run_config().dt;
    let t_end = sim.vehicle().run_config().t_end;
    let split = sim.vehicle().split();
    let s_max = sim.vehicle().chassis().failure_slip();
    let driven = [
        split.drives(true),
        split.drives(true),
        split.drives(false),
        split.drives(false),
    ];
    let every = ((criteria.sample_interval_s / dt).round() as u64).max(1);
    let sample_dt = every as f64 * dt;
    let window_len = (criteria.window_s / sample_dt).round() as usize + 1;
    let mut window = Window::new(window_len);
    let mut above_since: [Option<f64>; 4] = [None; 4];
    let mut peak = (0.0f64, 0.0f64);
    let mut n_step: u64 = 0;
    let finish = |status, sim: &Simulation<'_>, window: &Window, peak, failure| RunOutcome {
        status,
        t_end_s: sim.time(),
        means: window.means(),
        peak_axle_torque_nm: peak,
        failure,
    };
    loop {
        let t = sim.time();
        let e = sim.evaluation();
        let td = e.wheels.map(|w| w.drive_torque_nm);
        peak.0 = peak.0.max(td[0] + td[1]);
        peak.1 = peak.1.max(td[2] + td[3]);
        if n_step.is_multiple_of(every) {
            observer.sample(t, sim.state(), e);
            window.push(Sample::of(t, sim.state(), e));
            let v_set = sim.vehicle().target_speed();
            if t >= criteria.earliest_end_s - 0.5 * dt && window.steady(criteria, v_set) {
                return Ok(finish(Status::Steady, sim, &window, peak, None));
            }
        }
        // V-12.4: traction failure of a driven wheel.
        for i in 0..4 {
            let s = e.wheels[i].slip;
            if !driven[i] {
                continue;
            }
            if s > criteria.slip_limit {
                return Ok(finish(Status::FailedTraction, sim, &window, peak, None));
            }
            if s > s_max {
                let since = *above_since[i].get_or_insert(t);
                if t - since >= criteria.traction_time_s - 0.5 * dt {
                    return Ok(finish(Status::FailedTraction, sim, &window, peak, None));
                }
            } else {
                above_since[i] = None;
            }
        }
        if t >= t_end - 0.5 * dt {
            let u = sim.state()[ix::U];
            let status = if u < sim.vehicle().target_speed() - criteria.speed_deficit_m_per_s {
                Status::FailedSpeed
            } else {
                Status::NotSteady
            };
            return Ok(finish(status, sim, &window, peak, None));
        }
        match sim.step() {
            Ok(()) => {}
            Err(e @ VehicleError::Contact { .. }) => {
                return Ok(finish(Status::TireFailure, sim, &window, peak, Some(e)));
            }
            Err(e) => return Err(e),
        }
        n_step += 1;
    }
}
