//! The time simulation (V-12): initial pose, fixed-step RK4, rut-map updates, observers,
//! steady-state detection and failure statuses.

use nalgebra::Vector3;
use terrain::PassHistory;
use tire::ContactQuery;

use crate::error::VehicleError;
use crate::integrate::{Dynamics, rk4_finish};
use crate::kinematics::dcm;
use crate::load::WheelHint;
use crate::model::{Evaluation, Vehicle};
use crate::rut::{RutMap, RutSample};
use crate::state::{self as ix, N_STATES, State, first_non_finite, first_out_of_bounds};

/// Minimum spacing of rut-map samples \[m\].
pub const RUT_SPACING_M: f64 = 1e-3;
/// Length of road kept behind the front wheel beyond the wheelbase \[m\].
pub const RUT_MARGIN_M: f64 = 2.0;

struct Rhs<'s, 'a> {
    vehicle: &'s Vehicle<'a>,
    ruts: &'s [RutMap; 2],
    hints: &'s [WheelHint; 4],
}

impl Dynamics<N_STATES> for Rhs<'_, '_> {
    type Error = VehicleError;
    fn derivative(&mut self, t: f64, y: &State, dy: &mut State) -> Result<(), VehicleError> {
        check_state(t, y)?;
        self.vehicle
            .evaluate(t, y, self.ruts, self.hints, dy)
            .map(|_| ())
    }
}

/// Non-finite entries, then entries beyond their physical bounds, as typed errors.
fn check_state(t_s: f64, y: &State) -> Result<(), VehicleError> {
    if let Some((dof, value)) = first_non_finite(y) {
        return Err(VehicleError::NonFinite { t_s, dof, value });
    }
    if let Some((dof, value, bound)) = first_out_of_bounds(y) {
        return Err(VehicleError::Diverged {
            t_s,
            dof,
            value,
            bound,
        });
    }
    Ok(())
}

/// A running simulation: time, state, rut maps and warm starts, with the evaluation
/// (forces, loads, slips) at the current state always available.
#[derive(Debug, Clone)]
pub struct Simulation<'a> {
    vehicle: Vehicle<'a>,
    t: f64,
    y: State,
    dy: State,
    current: Evaluation,
    ruts: [RutMap; 2],
}

impl<'a> Simulation<'a> {
    /// Starts a run from the initial conditions of V-12.2: the static vertical pose on the
    /// slope, velocity `V_0` parallel to the terrain, zero-slip wheel speeds, rut maps
    /// pre-filled with the front wheel's static rut (V-8).
    pub fn new(vehicle: Vehicle<'a>) -> Result<Self, VehicleError> {
        let ch = vehicle.chassis.clone();
        let run = vehicle.run;
        let ca = run.slope_rad.cos();
        let fz0 = [0, 1, 2, 3].map(|i| vehicle.preload[i] + ch.m_u * ch.g * ca);
        let solve = |i: usize, history: PassHistory| {
            let q = ContactQuery::new(fz0[i], 0.0).with_history(history);
            vehicle.contacts[i]
                .solve(&q, None)
                .map_err(|source| VehicleError::InitialPose {
                    load_n: fz0[i],
                    source,
                })
        };
        let front = solve(0, PassHistory::VIRGIN)?;
        let rear = solve(2, PassHistory::new(1, 0.0))?;
        let d = front.sinkage_m;
        let kt = vehicle.kt;
        let r_u = vehicle.r_u;
        let zwf = fz0[0] / kt + front.sinkage_m - r_u;
        let zwr = d + fz0[2] / kt + rear.sinkage_m - r_u;
        let l = ch.wheelbase_m();
        let theta = ((zwr - zwf) / l).clamp(-1.0, 1.0).asin();
        let (st, cth) = theta.sin_cos();
        let mut y = State::zeros();
        y[ix::Z] = zwf + ch.a * st - vehicle.e * cth;
        y[ix::THETA] = theta;
        y[ix::U] = run.initial_speed * cth;
        y[ix::W] = run.initial_speed * st;
        let rl = [0, 1, 2, 3].map(|i| vehicle.contacts[i].rolling_radius_m(fz0[i]));
        for i in 0..4 {
            y[ix::OMEGA + i] = run.initial_speed / rl[i];
        }
        let cap = ((l + RUT_MARGIN_M) / RUT_SPACING_M).ceil() as usize + 16;
        let mut ruts = [
            RutMap::new(cap, RUT_SPACING_M),
            RutMap::new(cap, RUT_SPACING_M),
        ];
        let c = dcm(0.0, theta, 0.0);
        for (side, rut) in ruts.iter_mut().enumerate() {
            let x0 = (c.transpose() * vehicle.attach[side]).x + y[ix::X];
            for x in [x0 - l - 1.0, x0] {
                rut.push(RutSample {
                    x_m: x,
                    slip: 0.0,
                    depth_m: d,
                });
            }
        }
        let mut hints = [WheelHint::NONE; 4];
        for (i, h) in hints.iter_mut().enumerate() {
            h.load_n = fz0[i];
        }
        let mut dy = State::zeros();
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

    /// Replaces the state (e.g. a kick from an equilibrium) and re-evaluates the forces.
    pub fn set_state(&mut self, y: State) -> Result<(), VehicleError> {
        let hints = self.hints();
        let mut dy = State::zeros();
        self.current = self
            .vehicle
            .evaluate(self.t, &y, &self.ruts, &hints, &mut dy)?;
        self.y = y;
        self.dy = dy;
        Ok(())
    }

    fn hints(&self) -> [WheelHint; 4] {
        self.current.wheels.map(|w| w.hint)
    }

    /// Simulated time `t` \[s\].
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The state `y` at the current time.
    pub fn state(&self) -> &State {
        &self.y
    }

    /// The state derivative `ẏ` at the current state.
    pub fn derivative(&self) -> &State {
        &self.dy
    }

    /// Forces, loads and slips at the current state.
    pub fn evaluation(&self) -> &Evaluation {
        &self.current
    }

    /// The rut maps (left, right).
    pub fn ruts(&self) -> &[RutMap; 2] {
        &self.ruts
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Vehicle<'a> {
        &self.vehicle
    }

    /// The vehicle, mutably (e.g. to change the set speed).
    pub fn vehicle_mut(&mut self) -> &mut Vehicle<'a> {
        &mut self.vehicle
    }

    /// Derivative of the state at `y` (at the current time, rut maps and warm starts), for
    /// Jacobians and equilibrium searches. Does not change the simulation.
    pub fn derivative_at(&self, y: &State) -> Result<State, VehicleError> {
        let hints = self.hints();
        let mut dy = State::zeros();
        self.vehicle
            .evaluate(self.t, y, &self.ruts, &hints, &mut dy)?;
        Ok(dy)
    }

    /// Advances one RK4 step of `dt` (V-12.1). Before the step the front wheels' current
    /// `(X_w, s, z0)` enter the rut maps (V-8). No heap. Errors when a load solve fails or
    /// the new state is non-finite (then the simulation keeps the old state).
    pub fn step(&mut self) -> Result<(), VehicleError> {
        let dt = self.vehicle.run.dt;
        for side in 0..2 {
            let w = &self.current.wheels[side];
            self.ruts[side].push(RutSample {
                x_m: w.x_m,
                slip: w.slip,
                depth_m: w.sinkage_m,
            });
        }
        let hints = self.hints();
        let mut rhs = Rhs {
            vehicle: &self.vehicle,
            ruts: &self.ruts,
            hints: &hints,
        };
        let y_new = rk4_finish(&mut rhs, self.t, &self.y, dt, &self.dy)?;
        let t_new = self.t + dt;
        check_state(t_new, &y_new)?;
        let mut dy = State::zeros();
        let current = self
            .vehicle
            .evaluate(t_new, &y_new, &self.ruts, &hints, &mut dy)?;
        if let Some((dof, value)) = first_non_finite(&dy) {
            return Err(VehicleError::NonFinite {
                t_s: t_new,
                dof,
                value,
            });
        }
        self.t = t_new;
        self.y = y_new;
        self.dy = dy;
        self.current = current;
        Ok(())
    }

    /// Body-frame angular velocity `(p, q, r)` \[rad/s\].
    pub fn body_rates(&self) -> Vector3<f64> {
        Vector3::new(self.y[ix::P], self.y[ix::Q], self.y[ix::R])
    }
}
