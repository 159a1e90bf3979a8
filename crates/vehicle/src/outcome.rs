//! Running to an outcome: steady-state detection (V-12.3) and failure statuses (V-12.4) of a
//! [`Simulation`] of any number of axles, over every wheel.

use crate::axles::MAX_AXLES;
use crate::error::VehicleError;
use crate::model::{Evaluation, WheelState};
use crate::sim::Simulation;
use crate::state::{self as ix, MAX_WHEELS, State};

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

/// Means over a window of samples. Per-wheel arrays are in wheel order `1L, 1R, 2L, …`
/// (wheel `2 (k − 1) + side` of axle `k`; FL, FR, RL, RR for two axles); the slots of wheels
/// a vehicle does not have are 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowMeans {
    /// Number of axles.
    pub axles: usize,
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
    pub drive_torque_nm: [f64; MAX_WHEELS],
    /// Soil torques `T_s` \[N m\].
    pub soil_torque_nm: [f64; MAX_WHEELS],
    /// Wheel spins `ω` \[rad/s\].
    pub omega_rad_per_s: [f64; MAX_WHEELS],
    /// Slips `s` [-].
    pub slip: [f64; MAX_WHEELS],
    /// Loads `F_z` \[N\].
    pub load_n: [f64; MAX_WHEELS],
    /// Drawbar pulls `F_x` \[N\].
    pub drawbar_pull_n: [f64; MAX_WHEELS],
    /// Sinkages `z0` \[m\] (below the surface the wheel rolls on).
    pub sinkage_m: [f64; MAX_WHEELS],
    /// Previous-pass slip `s0` given to each wheel's soil [-] (0 for the first axle).
    pub previous_slip: [f64; MAX_WHEELS],
}

impl Default for WindowMeans {
    fn default() -> Self {
        Self {
            axles: 2,
            window_s: (0.0, 0.0),
            speed_m_per_s: 0.0,
            torque_total_nm: 0.0,
            drive_power_w: 0.0,
            soil_power_w: 0.0,
            drag_n: 0.0,
            drive_torque_nm: [0.0; MAX_WHEELS],
            soil_torque_nm: [0.0; MAX_WHEELS],
            omega_rad_per_s: [0.0; MAX_WHEELS],
            slip: [0.0; MAX_WHEELS],
            load_n: [0.0; MAX_WHEELS],
            drawbar_pull_n: [0.0; MAX_WHEELS],
            sinkage_m: [0.0; MAX_WHEELS],
            previous_slip: [0.0; MAX_WHEELS],
        }
    }
}

impl WindowMeans {
    /// Left/right mean of a per-wheel quantity at axle `k` (0-based, front first).
    pub fn axle_mean(q: &[f64; MAX_WHEELS], k: usize) -> f64 {
        0.5 * (q[2 * k] + q[2 * k + 1])
    }

    /// The drive torque of axle `k` (0-based), both wheels \[N m\].
    pub fn axle_torque_nm(&self, k: usize) -> f64 {
        self.drive_torque_nm[2 * k] + self.drive_torque_nm[2 * k + 1]
    }

    /// The spread of the axles' slips `max_k s_k − min_k s_k` [-]: for two axles the slip
    /// difference `Δs = |s_front − s_rear|` of V-11.3.
    pub fn slip_difference(&self) -> f64 {
        let (lo, hi) = (0..self.axles)
            .map(|k| Self::axle_mean(&self.slip, k))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s), hi.max(s))
            });
        hi - lo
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
    /// Peak drive torque of each axle over the run \[N m\], front first (0 beyond the
    /// vehicle's axles).
    pub peak_axle_torque_nm: [f64; MAX_AXLES],
    /// The error behind a [`Status::TireFailure`].
    pub failure: Option<VehicleError>,
}

/// One sample of a run: the scalars and every wheel's quantities (the first `n` of
/// [`MAX_WHEELS`] entries used).
#[derive(Debug, Clone, Copy, Default)]
struct Sample {
    t: f64,
    u: f64,
    t_tot: f64,
    p_drive: f64,
    p_soil: f64,
    drag: f64,
    td: [f64; MAX_WHEELS],
    ts: [f64; MAX_WHEELS],
    omega: [f64; MAX_WHEELS],
    slip: [f64; MAX_WHEELS],
    fz: [f64; MAX_WHEELS],
    fx: [f64; MAX_WHEELS],
    z0: [f64; MAX_WHEELS],
    s0: [f64; MAX_WHEELS],
}

impl Sample {
    /// The scalars as given; the per-wheel entries from `wheels`.
    fn of(t: f64, u: f64, scalars: [f64; 4], wheels: &[WheelState]) -> Self {
        let [t_tot, p_drive, p_soil, drag] = scalars;
        let mut s = Self {
            t,
            u,
            t_tot,
            p_drive,
            p_soil,
            drag,
            ..Self::default()
        };
        for (i, w) in wheels.iter().enumerate() {
            s.td[i] = w.drive_torque_nm;
            s.ts[i] = w.soil_torque_nm;
            s.omega[i] = w.omega_rad_per_s;
            s.slip[i] = w.slip;
            s.fz[i] = w.load_n;
            s.fx[i] = w.drawbar_pull_n;
            s.z0[i] = w.sinkage_m;
            s.s0[i] = if w.history.n_passes > 0 {
                w.history.previous_slip
            } else {
                0.0
            };
        }
        s
    }
}

/// Fixed-capacity ring of the last window's samples of `wheels` wheels.
struct Window {
    buf: Vec<Sample>,
    head: usize,
    len: usize,
    wheels: usize,
}

impl Window {
    fn new(cap: usize, wheels: usize) -> Self {
        Self {
            buf: vec![Sample::default(); cap.max(1)],
            head: 0,
            len: 0,
            wheels,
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
        let nw = self.wheels;
        let mut t_min = f64::INFINITY;
        let mut t_max = f64::NEG_INFINITY;
        let mut t_sum = 0.0;
        let mut s_min = [f64::INFINITY; MAX_WHEELS];
        let mut s_max = [f64::NEG_INFINITY; MAX_WHEELS];
        for s in self.iter() {
            if (s.u - v_set).abs() > c.speed_tol_m_per_s {
                return false;
            }
            t_min = t_min.min(s.t_tot);
            t_max = t_max.max(s.t_tot);
            t_sum += s.t_tot;
            for i in 0..nw {
                s_min[i] = s_min[i].min(s.slip[i]);
                s_max[i] = s_max[i].max(s.slip[i]);
            }
        }
        t_max - t_min <= c.torque_rel_tol * (t_sum / n) + c.torque_abs_tol_nm
            && (0..nw).all(|i| s_max[i] - s_min[i] <= c.slip_band)
    }
    fn means(&self) -> WindowMeans {
        let mut m = WindowMeans {
            axles: self.wheels / 2,
            ..WindowMeans::default()
        };
        if self.len == 0 {
            return m;
        }
        let n = self.len as f64;
        let nw = self.wheels;
        let add = |acc: &mut [f64; MAX_WHEELS], v: &[f64; MAX_WHEELS]| {
            for i in 0..nw {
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
            add(&mut m.drive_torque_nm, &s.td);
            add(&mut m.soil_torque_nm, &s.ts);
            add(&mut m.omega_rad_per_s, &s.omega);
            add(&mut m.slip, &s.slip);
            add(&mut m.load_n, &s.fz);
            add(&mut m.drawbar_pull_n, &s.fx);
            add(&mut m.sinkage_m, &s.z0);
            add(&mut m.previous_slip, &s.s0);
        }
        m.window_s = (first, last);
        m
    }
}

/// Runs `sim` until a steady window is found, a failure occurs or `t_end` is reached
/// (V-12.3, V-12.4), sampling every `criteria.sample_interval_s` into `observer`. The
/// steady window holds the speed band, the total torque band and the slip band on every
/// wheel; a wheel of a driven axle above `s_max` for 1 s or above 0.9 fails traction, the
/// speed short at `t_end` fails speed, a failed load solve is a tire failure.
///
/// Physical outcomes (including a failed load solve, `tire_failure`) are returned as a
/// [`RunOutcome`]; a state that turns non-finite or leaves its physical range is an `Err`
/// ([`VehicleError::NonFinite`], [`VehicleError::Diverged`]).
pub fn run_to_outcome<O: Observer + ?Sized>(
    sim: &mut Simulation<'_>,
    criteria: &SteadyCriteria,
    observer: &mut O,
) -> Result<RunOutcome, VehicleError> {
    let run = *sim.vehicle().run_config();
    let (dt, t_end) = (run.dt, run.t_end);
    let v_set = sim.vehicle().target_speed();
    let s_max = sim.vehicle().chassis().failure_slip();
    let n_wheels = sim.evaluation().wheels().len();
    let driven: [bool; MAX_WHEELS] = std::array::from_fn(|w| sim.vehicle().driven(w));
    let every = ((criteria.sample_interval_s / dt).round() as u64).max(1);
    let sample_dt = every as f64 * dt;
    let window_len = (criteria.window_s / sample_dt).round() as usize + 1;
    let mut window = Window::new(window_len, n_wheels);
    let mut above_since: [Option<f64>; MAX_WHEELS] = [None; MAX_WHEELS];
    let mut peak = [0.0f64; MAX_AXLES];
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
        let wheels = sim.evaluation().wheels();
        for (k, p) in peak.iter_mut().enumerate().take(n_wheels / 2) {
            *p = p.max(wheels[2 * k].drive_torque_nm + wheels[2 * k + 1].drive_torque_nm);
        }
        if n_step.is_multiple_of(every) {
            let e = sim.evaluation();
            observer.sample(t, sim.state(), e);
            let scalars = [
                e.torque_total_nm,
                e.drive_power_w(),
                e.soil_power_w(),
                e.drag_n,
            ];
            window.push(Sample::of(t, sim.state()[ix::U], scalars, e.wheels()));
            if t >= criteria.earliest_end_s - 0.5 * dt && window.steady(criteria, v_set) {
                return Ok(finish(Status::Steady, sim, &window, peak, None));
            }
        }
        // V-12.4: traction failure of a driven wheel.
        for (i, since_slot) in above_since.iter_mut().enumerate().take(n_wheels) {
            if !driven[i] {
                continue;
            }
            let s = sim.evaluation().wheels()[i].slip;
            if s > criteria.slip_limit {
                return Ok(finish(Status::FailedTraction, sim, &window, peak, None));
            }
            if s > s_max {
                let since = *since_slot.get_or_insert(t);
                if t - since >= criteria.traction_time_s - 0.5 * dt {
                    return Ok(finish(Status::FailedTraction, sim, &window, peak, None));
                }
            } else {
                *since_slot = None;
            }
        }
        if t >= t_end - 0.5 * dt {
            let status = if sim.state()[ix::U] < v_set - criteria.speed_deficit_m_per_s {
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
