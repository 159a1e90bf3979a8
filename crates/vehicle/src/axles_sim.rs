//! The time simulation of a vehicle with 2 to 5 axles: the two-axle model's equations
//! (V-5 to V-7, V-10) over `2N` wheels, with one rut map per side per axle.
//!
//! Degrees of freedom: 6 of the body, `2N` unsprung (one suspension travel per wheel) and
//! `2N` wheel spins, plus the PI integral. The state is a fixed-size vector for the largest
//! vehicle ([`AXLES_STATES`] entries): the body's 12 entries in the order of
//! [`crate::state`], then the suspension travels `σ`, their rates and the spins of wheels
//! `w = 2 (k − 1) + side` (axle `k` 1-based, side 0 left, 1 right), then the integral.
//! Entries of wheels a vehicle does not have stay 0.
//!
//! Each axle's share of the total drive torque is split equally between its wheels. The
//! wheel of axle `k` rolls in the rut the wheel of axle `k − 1` on its side left: its rut map
//! records, at the wheel centre's along-slope position `X`, the depth of the surface under it
//! plus its sinkage (ruts accumulate) and the hardest slip the soil there has seen
//! (`max(0, s)` and the slip it was given itself). The lookup by position makes the delay
//! the exact one of the axle spacing at any speed history. The soil of axle `k` has seen
//! `n_p = k − 1` passes.
//!
//! The two-axle [`crate::Simulation`] remains the model of two-axle scenarios; this one
//! shares its force and body equations (the same code), and for two axles computes the same
//! derivatives. [`crate::run_axles_to_outcome`] runs it to its outcome with the two-axle
//! model's detection.

use nalgebra::{SVector, Vector3};
use terrain::PassHistory;
use tire::{Contact, ContactQuery};

use crate::axles::{Distribution, DistributionError, MAX_AXLES, check_spacing};
use crate::control::PiSpeedController;
use crate::error::{ParamError, VehicleError};
use crate::integrate::{Dynamics, rk4_finish};
use crate::kinematics::dcm;
use crate::load::WheelHint;
use crate::model::{
    Body, BodySums, WheelCommon, WheelSpec, WheelState, body_rates, idle_wheel, unsprung_rates,
    wheel_forces,
};
use crate::params::{Chassis, RunConfig};
use crate::rut::{RutMap, RutSample};
use crate::sim::{RUT_MARGIN_M, RUT_SPACING_M};
use crate::state::{self as ix, DIVERGENCE_BOUNDS};

/// Most wheels.
pub const MAX_WHEELS: usize = 2 * MAX_AXLES;

/// Entries of the state of [`AxlesSimulation`]: 12 body, `3 × 10` wheel, 1 integral.
pub const AXLES_STATES: usize = 12 + 3 * MAX_WHEELS + 1;

/// The state of an [`AxlesSimulation`] (stack-allocated).
pub type AxlesState = SVector<f64, AXLES_STATES>;

/// Index of wheel `w`'s suspension travel `σ_w` \[m\].
pub const fn sigma(w: usize) -> usize {
    12 + w
}
/// Index of wheel `w`'s travel rate `σ̇_w` \[m/s\].
pub const fn sigma_dot(w: usize) -> usize {
    12 + MAX_WHEELS + w
}
/// Index of wheel `w`'s spin `ω_w` \[rad/s\].
pub const fn omega(w: usize) -> usize {
    12 + 2 * MAX_WHEELS + w
}
/// Index of the PI integral `I_ε` \[m\].
pub const INTEGRAL: usize = 12 + 3 * MAX_WHEELS;

/// Wheel names `1L`, `1R`, … by wheel index.
pub const AXLE_WHEEL_NAMES: [&str; MAX_WHEELS] =
    ["1L", "1R", "2L", "2R", "3L", "3R", "4L", "4R", "5L", "5R"];

/// What one evaluation computes besides the derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxlesEvaluation {
    wheels: [WheelState; MAX_WHEELS],
    n_wheels: usize,
    /// Total drive torque `T_tot` \[N m\].
    pub torque_total_nm: f64,
    /// Aerodynamic drag `D` \[N\].
    pub drag_n: f64,
}

impl AxlesEvaluation {
    /// The wheels, `1L, 1R, 2L, …`.
    pub fn wheels(&self) -> &[WheelState] {
        &self.wheels[..self.n_wheels]
    }

    /// Driveline power `Σ T_d ω` \[W\].
    pub fn drive_power_w(&self) -> f64 {
        self.wheels()
            .iter()
            .map(|w| w.drive_torque_nm * w.omega_rad_per_s)
            .sum()
    }

    /// Soil power `Σ T_s ω` \[W\].
    pub fn soil_power_w(&self) -> f64 {
        self.wheels()
            .iter()
            .map(|w| w.soil_torque_nm * w.omega_rad_per_s)
            .sum()
    }
}

/// A vehicle with 2 to 5 axles whose wheels all roll on one contact (the vehicle's tire on
/// the soil, wrapped in `terrain::MultiPass` so that the pass histories matter), with a
/// torque distribution.
#[derive(Debug, Clone)]
pub struct AxlesVehicle<'a> {
    chassis: Chassis,
    run: RunConfig,
    contact: &'a dyn Contact,
    distribution: Distribution,
    pi: PiSpeedController,
    target_speed: f64,
    kt: f64,
    r_u: f64,
    e: f64,
    n_wheels: usize,
    attach: [Vector3<f64>; MAX_WHEELS],
    preload: [f64; MAX_WHEELS],
    design_travel: [f64; MAX_WHEELS],
    spring: [(f64, f64); MAX_WHEELS],
    m_u: [f64; MAX_WHEELS],
    g_e: Vector3<f64>,
    f_hi: f64,
}

/// Why an [`AxlesVehicle`] cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AxlesVehicleError {
    /// A value out of range (the CG below the wheel centres).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The distribution does not fit the vehicle.
    #[error(transparent)]
    Distribution(#[from] DistributionError),
    /// The axles do not fit the tire.
    #[error(transparent)]
    Axles(#[from] crate::axles::AxleError),
}

impl<'a> AxlesVehicle<'a> {
    /// The vehicle `chassis` on `contact` with the torque `distribution`, for the run `run`
    /// (its `split_rear` is ignored).
    pub fn new(
        chassis: Chassis,
        run: RunConfig,
        distribution: Distribution,
        contact: &'a dyn Contact,
    ) -> Result<Self, AxlesVehicleError> {
        let n = chassis.axle_count();
        if distribution.len() != n {
            return Err(DistributionError::Length {
                entries: distribution.len(),
                axles: n,
            }
            .into());
        }
        let r_u = contact.radius_m();
        check_spacing(chassis.axles(), r_u)?;
        let e = chassis.cg_above(r_u)?;
        let hb = 0.5 * chassis.track;
        let mut attach = [Vector3::zeros(); MAX_WHEELS];
        let mut preload = [0.0; MAX_WHEELS];
        let mut design_travel = [0.0; MAX_WHEELS];
        let mut spring = [(0.0, 0.0); MAX_WHEELS];
        let mut m_u = [0.0; MAX_WHEELS];
        for (k, a) in chassis.axles().iter().enumerate() {
            for (side, y) in [-hb, hb].into_iter().enumerate() {
                let w = 2 * k + side;
                attach[w] = Vector3::new(a.position_m, y, e);
                preload[w] = a.preload_n;
                design_travel[w] = a.design_travel_m;
                spring[w] = (a.spring_n_per_m, a.damper_n_s_per_m);
                m_u[w] = a.unsprung_mass_kg;
            }
        }
        Ok(Self {
            kt: chassis.tire_stiffness_n_per_m(run.inflation_pa),
            r_u,
            e,
            n_wheels: 2 * n,
            attach,
            preload,
            design_travel,
            spring,
            m_u,
            g_e: chassis.gravity_on_slope(run.slope_rad),
            f_hi: 5.0 * chassis.m_t * chassis.g,
            pi: chassis.speed_controller(),
            target_speed: run.target_speed,
            distribution,
            chassis,
            run,
            contact,
        })
    }

    /// The chassis.
    pub fn chassis(&self) -> &Chassis {
        &self.chassis
    }

    /// The torque distribution.
    pub fn distribution(&self) -> &Distribution {
        &self.distribution
    }

    /// The run settings.
    pub fn run_config(&self) -> &RunConfig {
        &self.run
    }

    /// State derivative at `(t, y)` into `dy`, with the rut maps (index `2 (k − 1) + side`
    /// for the rut axle `k` leaves) and the wheels' warm starts. No heap.
    pub fn evaluate(
        &self,
        t: f64,
        y: &AxlesState,
        ruts: &[RutMap],
        hints: &[WheelHint; MAX_WHEELS],
        dy: &mut AxlesState,
    ) -> Result<AxlesEvaluation, VehicleError> {
        let ch = &self.chassis;
        let n = self.n_wheels;
        if ruts.len() < n - 2 {
            return Err(ParamError::OutOfRange {
                field: "ruts",
                value: ruts.len() as f64,
                range: "one rut map per side of every axle but the last",
            }
            .into());
        }
        let body = Body::of(y.as_slice(), self.g_e);
        let (t_tot, i_rate) = self.pi.command(self.target_speed - y[ix::U], y[INTEGRAL]);
        let shares = self.distribution.shares();
        let common = WheelCommon::of(ch, self.kt, self.f_hi, self.r_u);
        let mut wheels = [idle_wheel(self.r_u); MAX_WHEELS];
        let mut f_tire_b = [Vector3::<f64>::zeros(); MAX_WHEELS];
        let mut fs = [0.0; MAX_WHEELS];
        for w in 0..n {
            let axle = w / 2;
            let spec = WheelSpec {
                contact: self.contact,
                attach: self.attach[w],
                preload: self.preload[w],
                design_travel: self.design_travel[w],
                spring: self.spring[w],
                name: AXLE_WHEEL_NAMES[w],
            };
            let surface = |x: f64| {
                if axle == 0 {
                    (PassHistory::VIRGIN, 0.0)
                } else {
                    ruts[w - 2].behind(x, axle as u32)
                }
            };
            let dofs = (y[sigma(w)], y[sigma_dot(w)], y[omega(w)]);
            let t_d = 0.5 * shares[axle] * t_tot;
            (wheels[w], f_tire_b[w], fs[w]) =
                wheel_forces(&common, &body, &spec, dofs, t_d, &hints[w], surface, t)?;
        }
        let u = y[ix::U];
        let drag = ch.drag_factor * u * u.abs();
        let sums = BodySums::of(
            &body,
            self.e,
            &wheels[..n],
            &f_tire_b[..n],
            &fs[..n],
            &self.attach[..n],
            &self.m_u[..n],
        );
        let rates = body_rates(ch, &body, y.as_slice(), &sums, drag, dy.as_mut_slice());
        for w in 0..n {
            let (sigma_ddot, omega_dot) = unsprung_rates(
                &body,
                &rates,
                self.e,
                self.attach[w],
                fs[w],
                f_tire_b[w],
                self.m_u[w],
                &wheels[w],
                ch.i_w,
            );
            dy[sigma(w)] = y[sigma_dot(w)];
            dy[sigma_dot(w)] = sigma_ddot;
            dy[omega(w)] = omega_dot;
        }
        dy[INTEGRAL] = i_rate;
        Ok(AxlesEvaluation {
            wheels,
            n_wheels: n,
            torque_total_nm: t_tot,
            drag_n: drag,
        })
    }
}

/// The physical bound of state entry `i` (as [`DIVERGENCE_BOUNDS`] for the two-axle state).
fn bound(i: usize) -> f64 {
    match i {
        0..12 => DIVERGENCE_BOUNDS[i],
        i if i < sigma_dot(0) => DIVERGENCE_BOUNDS[ix::SIGMA],
        i if i < omega(0) => DIVERGENCE_BOUNDS[ix::SIGMA_DOT],
        i if i < INTEGRAL => DIVERGENCE_BOUNDS[ix::OMEGA],
        _ => DIVERGENCE_BOUNDS[ix::INTEGRAL],
    }
}

/// Name of state entry `i`, for error messages.
pub fn entry_name(i: usize) -> String {
    match i {
        0..12 => crate::state::Dof(i).name().to_owned(),
        i if i < sigma_dot(0) => format!("sigma_{} [m]", AXLE_WHEEL_NAMES[i - sigma(0)]),
        i if i < omega(0) => format!("sigma_dot_{} [m/s]", AXLE_WHEEL_NAMES[i - sigma_dot(0)]),
        i if i < INTEGRAL => format!("omega_{} [rad/s]", AXLE_WHEEL_NAMES[i - omega(0)]),
        _ => "I_eps [m]".to_owned(),
    }
}

fn check_state(t_s: f64, y: &AxlesState) -> Result<(), VehicleError> {
    for (i, &v) in y.iter().enumerate() {
        if !v.is_finite() || v.abs() > bound(i) {
            return Err(VehicleError::AxlesState {
                t_s,
                entry: entry_name(i),
                value: v,
                bound: bound(i),
            });
        }
    }
    Ok(())
}

struct Rhs<'s, 'a> {
    vehicle: &'s AxlesVehicle<'a>,
    ruts: &'s [RutMap],
    hints: &'s [WheelHint; MAX_WHEELS],
}

impl Dynamics<AXLES_STATES> for Rhs<'_, '_> {
    type Error = VehicleError;
    fn derivative(
        &mut self,
        t: f64,
        y: &AxlesState,
        dy: &mut AxlesState,
    ) -> Result<(), VehicleError> {
        check_state(t, y)?;
        self.vehicle
            .evaluate(t, y, self.ruts, self.hints, dy)
            .map(|_| ())
    }
}

/// A running simulation of an [`AxlesVehicle`]: fixed-step RK4 with rut maps and warm
/// starts, as [`crate::Simulation`].
#[derive(Debug, Clone)]
pub struct AxlesSimulation<'a> {
    vehicle: AxlesVehicle<'a>,
    t: f64,
    y: AxlesState,
    dy: AxlesState,
    current: AxlesEvaluation,
    /// Rut maps of the axles that have one behind them, index `2 (k − 1) + side`.
    ruts: Vec<RutMap>,
}

impl<'a> AxlesSimulation<'a> {
    /// Starts from a static pose on the slope: each wheel at its rigid-ground static load
    /// (preload plus unsprung weight) with the static sinkage of its soil history, the body
    /// on the least-squares line through the wheel centres and each suspension at the travel
    /// that puts its wheel there (an exact rest on flat rigid ground at the tire's reference
    /// pressure; on soil the run settles from it, as the two-axle one does); velocity `V_0`
    /// along the terrain, zero-slip spins; each rut map pre-filled with its axle's static
    /// rut.
    pub fn new(vehicle: AxlesVehicle<'a>) -> Result<Self, VehicleError> {
        let ch = vehicle.chassis.clone();
        let run = vehicle.run;
        let ca = run.slope_rad.cos();
        let n_axles = ch.axle_count();
        let g = ch.g;
        // Static loads, sinkages and ruts along the axles.
        let mut fz0 = [0.0; MAX_WHEELS];
        let mut zw = [0.0; MAX_AXLES];
        let mut rut_depth = [0.0; MAX_AXLES];
        let mut surface = 0.0;
        for (k, a) in ch.axles().iter().enumerate() {
            let load = a.preload_n + a.unsprung_mass_kg * g * ca;
            fz0[2 * k] = load;
            fz0[2 * k + 1] = load;
            let history = if k == 0 {
                PassHistory::VIRGIN
            } else {
                PassHistory::new(k as u32, 0.0)
            };
            let q = ContactQuery::new(load, 0.0).with_history(history);
            let sol =
                vehicle
                    .contact
                    .solve(&q, None)
                    .map_err(|source| VehicleError::InitialPose {
                        load_n: load,
                        source,
                    })?;
            zw[k] = surface + load / vehicle.kt + sol.sinkage_m - vehicle.r_u;
            surface += sol.sinkage_m;
            rut_depth[k] = surface;
        }
        // The line zw = c0 − x sin θ through the wheel centres (least squares).
        let xs: Vec<f64> = ch.axles().iter().map(|a| a.position_m).collect();
        let nf = n_axles as f64;
        let (sx, sz) = (xs.iter().sum::<f64>(), zw[..n_axles].iter().sum::<f64>());
        let sxx: f64 = xs.iter().map(|x| x * x).sum();
        let sxz: f64 = xs.iter().zip(&zw).map(|(x, z)| x * z).sum();
        let slope = (nf * sxz - sx * sz) / (nf * sxx - sx * sx);
        let c0 = (sz - slope * sx) / nf;
        let theta = (-slope).clamp(-1.0, 1.0).asin();
        let (st, cth) = theta.sin_cos();
        let mut y = AxlesState::zeros();
        y[ix::Z] = c0 - vehicle.e * cth;
        y[ix::THETA] = theta;
        y[ix::U] = run.initial_speed * cth;
        y[ix::W] = run.initial_speed * st;
        for (k, x) in xs.iter().enumerate() {
            let on_line = y[ix::Z] - x * st + vehicle.e * cth;
            for w in [2 * k, 2 * k + 1] {
                y[sigma(w)] = (zw[k] - on_line) / cth;
                y[omega(w)] = run.initial_speed / vehicle.contact.rolling_radius_m(fz0[w]);
            }
        }
        let c = dcm(0.0, theta, 0.0);
        let mut ruts = Vec::with_capacity(2 * (n_axles - 1));
        for k in 0..n_axles - 1 {
            let spacing = xs[k] - xs[k + 1];
            let cap = ((spacing + RUT_MARGIN_M) / RUT_SPACING_M).ceil() as usize + 16;
            for side in 0..2 {
                let mut rut = RutMap::new(cap, RUT_SPACING_M);
                let x0 = (c.transpose() * vehicle.attach[2 * k + side]).x + y[ix::X];
                for x in [x0 - spacing - 1.0, x0] {
                    rut.push(RutSample {
                        x_m: x,
                        slip: 0.0,
                        depth_m: rut_depth[k],
                    });
                }
                ruts.push(rut);
            }
        }
        let mut hints = [WheelHint::NONE; MAX_WHEELS];
        for (h, f) in hints.iter_mut().zip(fz0) {
            h.load_n = f;
        }
        let mut dy = AxlesState::zeros();
        let current = vehicle.evaluate(0.0, &y, &ruts, &hints, &mut dy)?;
        Ok(Self {
            vehicle,
            t: 0.0,
            y,
            dy,
            current,
            ruts,
        })
    }

    /// Simulated time \[s\].
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The state.
    pub fn state(&self) -> &AxlesState {
        &self.y
    }

    /// The state derivative at the current state.
    pub fn derivative(&self) -> &AxlesState {
        &self.dy
    }

    /// Forces, loads and slips at the current state.
    pub fn evaluation(&self) -> &AxlesEvaluation {
        &self.current
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &AxlesVehicle<'a> {
        &self.vehicle
    }

    /// Advances one RK4 step of the run's `dt`. Before the step every wheel with an axle
    /// behind it records where it is in its rut map. No heap. Errors when a load solve fails
    /// or the state leaves its physical range (then the simulation keeps the old state).
    pub fn step(&mut self) -> Result<(), VehicleError> {
        let dt = self.vehicle.run.dt;
        for (w, rut) in self.ruts.iter_mut().enumerate() {
            let wheel = &self.current.wheels[w];
            // The hardest slip this soil has seen: this wheel's, or what it was given.
            let given = if wheel.history.n_passes > 0 {
                wheel.history.previous_slip
            } else {
                0.0
            };
            rut.push(RutSample {
                x_m: wheel.x_m,
                slip: wheel.slip.max(0.0).max(given),
                depth_m: wheel.surface_depth_m + wheel.sinkage_m,
            });
        }
        let hints = self.current.wheels.map(|w| w.hint);
        let mut rhs = Rhs {
            vehicle: &self.vehicle,
            ruts: &self.ruts,
            hints: &hints,
        };
        let y_new = rk4_finish(&mut rhs, self.t, &self.y, dt, &self.dy)?;
        let t_new = self.t + dt;
        check_state(t_new, &y_new)?;
        let mut dy = AxlesState::zeros();
        let current = self
            .vehicle
            .evaluate(t_new, &y_new, &self.ruts, &hints, &mut dy)?;
        if let Some((i, &v)) = dy.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(VehicleError::AxlesState {
                t_s: t_new,
                entry: format!("d/dt {}", entry_name(i)),
                value: v,
                bound: f64::INFINITY,
            });
        }
        self.t = t_new;
        self.y = y_new;
        self.dy = dy;
        self.current = current;
        Ok(())
    }
}
