//! The load models of the steady state ([`LoadModel`]): the determinate two-axle loads
//! (V-11.1) and the joint loads of three or more axles, solved with the body heave `u` \[m\]
//! (positive down) and pitch `θ` \[rad\] (positive nose up):
//!
//! `F_k = (K_k/k_k)(F0_k + m_u,k g cos α) + K_k (u − x_k θ + σ̄_k − h_k)` per wheel,
//!
//! where `K_k = k_k k_t/(k_k + k_t)` is the suspension in series with the tire's vertical
//! stiffness, `F0_k` the suspension preload, `σ̄_k` the travel at which the spring carries it
//! ([`crate::AxleSpec::design_travel_m`]), `x_k` the axle's position (forward of the CG) and
//! `h_k = r_k + z0_k` the depth of the axle's ground below the virgin surface. The loads
//! satisfy `2 Σ F_k = m_t g cos α` and
//! `2 Σ x_k (F_k − m_u,k g cos α) = −(e (m_s g sin α + D) + (h_h − R_u) F_h + T_tot)`; for a
//! given `T_tot` the load map (the wheel pass at given loads, then the balances, linear in
//! `(u, θ)`) is driven to its fixed point by Newton's method (finite-difference Jacobian) to
//! [`LOAD_TOL_N`]. For two axles the same balances fix the loads without the springs, which
//! is the determinate branch: one wheel pass per evaluation.

use nalgebra::{SMatrix, SVector};

use super::solve::{Eval, Infeasible, Pass, Problem};
use super::{LoadModel, SteadyError};
use crate::axles::MAX_AXLES;
use crate::load::MIN_LOAD_N;
use crate::params::Chassis;

/// Convergence of the joint load iteration: the largest change of a wheel load \[N\]. Below
/// about 1e-4 N the change is the noise of the tire model's own sinkage tolerance
/// (`K_k δz0`), not progress.
pub const LOAD_TOL_N: f64 = 1e-3;

/// A load residual below this fraction of the mean wheel load that has stopped falling is
/// converged (see [`LOAD_TOL_N`]): near a saturating axle (slips above 0.7) the residual
/// settles at 0.1–0.7 N, in the direction the balances leave free, without falling further.
const LOAD_STALL_REL: f64 = 1e-4;

/// Iterations of the load iteration before it is reported as not converging. Near a
/// saturating axle under a hitch load the finite-difference Newton steps on the noisy map
/// converge only linearly, and take more than 50 iterations.
const MAX_LOAD_ITER: usize = 200;

/// Load step of the finite-difference Jacobian \[N\].
const JACOBIAN_STEP_N: f64 = 0.25;

/// Per-axle constants of the load equation.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct AxleConst {
    /// `x_k` \[m\].
    pub(super) x: f64,
    /// `K_k` \[N/m\].
    pub(super) k_series: f64,
    /// `(K_k/k_k)(F0_k + m_u,k g cos α) + K_k σ̄_k` \[N\].
    pub(super) base: f64,
    /// `m_u,k g cos α` \[N\].
    pub(super) unsprung: f64,
}

pub(super) fn axle_consts(chassis: &Chassis, kt: f64, ca: f64) -> [AxleConst; MAX_AXLES] {
    let g = chassis.gravity();
    let mut out = [AxleConst::default(); MAX_AXLES];
    for (c, a) in out.iter_mut().zip(chassis.axles()) {
        let k = a.spring_n_per_m;
        let k_series = k * kt / (k + kt);
        let unsprung = a.unsprung_mass_kg * g * ca;
        *c = AxleConst {
            x: a.position_m,
            k_series,
            // The spring carries F0 at its design travel σ̄ (0 for two axles).
            base: k_series / k * (a.preload_n + unsprung) + k_series * a.design_travel_m,
            unsprung,
        };
    }
    out
}

/// The constants of the determinate two-axle loads (V-11.1).
#[derive(Debug, Clone, Copy)]
pub(super) struct Determinate {
    /// `m_s`, `m_u` \[kg\].
    pub(super) m_s: f64,
    pub(super) m_u: f64,
    /// `a`, `b`, `L` \[m\].
    pub(super) a: f64,
    pub(super) b: f64,
    pub(super) l: f64,
    /// `g` \[m/s²\].
    pub(super) g: f64,
}

/// What the evaluations of `R` carry from one to the next: the wheels' warm starts and, for
/// the joint loads, the last loads and the Jacobian of the load map (the loads change little
/// from one torque to the next, so the last Jacobian is a good one).
#[derive(Debug, Clone, Copy)]
pub(super) struct Carry<const M: usize> {
    pub(super) warm: [super::solve::Warm; M],
    loads: [f64; MAX_AXLES],
    jacobian: Option<Jacobian>,
    started: bool,
}

/// The Jacobian of the load residual `G(F) = L(F) − F` (padded with `−I` beyond `N`).
type Jacobian = SMatrix<f64, MAX_AXLES, MAX_AXLES>;

impl<const M: usize> Default for Carry<M> {
    fn default() -> Self {
        Self {
            warm: [super::solve::Warm::default(); M],
            loads: [0.0; MAX_AXLES],
            jacobian: None,
            started: false,
        }
    }
}

impl<const M: usize> Problem<'_, M> {
    /// V-11.1: per-wheel loads `(Fz_f, Fz_r)` \[N\] at total torque `t` \[N m\].
    pub(super) fn determinate_loads(&self, d: &Determinate, t: f64) -> (f64, f64) {
        let (g, l2) = (d.g, 2.0 * d.l);
        let hub = self.hub;
        let unsprung = d.m_u * g * self.ca;
        let fs_f = (d.b * d.m_s * g * self.ca - hub - t) / l2;
        let fs_r = (d.a * d.m_s * g * self.ca + hub + t) / l2;
        (fs_f + unsprung, fs_r + unsprung)
    }

    /// The torque at which the determinate front load reaches [`MIN_LOAD_N`] \[N m\].
    pub(super) fn determinate_lift(&self, d: &Determinate) -> f64 {
        d.b * d.m_s * d.g * self.ca - self.hub + 2.0 * d.l * (d.m_u * d.g * self.ca - MIN_LOAD_N)
    }

    /// The loads of the balances at torque `t` with the ground depths `q` folded into
    /// `F_k = q_k + w_k (u − x_k θ)`: returns `(u, θ)`.
    fn pose(&self, t: f64, w: &[f64; MAX_AXLES], q: &[f64; MAX_AXLES]) -> (f64, f64) {
        let (mut sw, mut swx, mut swxx, mut sq, mut sxq, mut sxm) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 0..self.n {
            let x = self.consts[k].x;
            sw += w[k];
            swx += w[k] * x;
            swxx += w[k] * x * x;
            sq += q[k];
            sxq += x * q[k];
            sxm += x * self.consts[k].unsprung;
        }
        // sw u − swx θ = W/2 − Σq ;  swx u − swxx θ = −(hub + T)/2 + Σ x m g cos α − Σ x q.
        let b1 = self.half_weight - sq;
        let b2 = -0.5 * (self.hub + t) + sxm - sxq;
        let det = -sw * swxx + swx * swx;
        let u = (b1 * -swxx - -swx * b2) / det;
        let theta = (sw * b2 - swx * b1) / det;
        (u, theta)
    }

    /// The joint load map at torque `t`: the wheel pass at `loads`, then the loads the
    /// balances give for the ground depths that follow.
    fn map(
        &self,
        t: f64,
        loads: &[f64; MAX_AXLES],
        warm: &mut [super::solve::Warm; M],
    ) -> Result<Result<Mapped<M>, Infeasible>, SteadyError> {
        let mut targets = [0.0; MAX_AXLES];
        for (target, share) in targets.iter_mut().zip(self.dist.shares()) {
            *target = 0.5 * share * t;
        }
        let pass = match self.pass(loads, &targets, warm)? {
            Ok(p) => p,
            Err(why) => return Ok(Err(why)),
        };
        let w = self.consts.map(|c| c.k_series);
        let mut q = [0.0; MAX_AXLES];
        let ground = pass.surface.iter().zip(&pass.wheels);
        for ((q, con), (rut, wheel)) in q.iter_mut().zip(&self.consts).zip(ground).take(self.n) {
            // The axle's ground depth `h_k = r_k + z0_k`.
            *q = con.base - con.k_series * (rut + wheel.sol.sinkage_m);
        }
        let (u, theta) = self.pose(t, &w, &q);
        let mut next = [0.0; MAX_AXLES];
        for k in 0..self.n {
            next[k] = q[k] + w[k] * (u - self.consts[k].x * theta);
        }
        Ok(Ok(Mapped {
            pass,
            next,
            u,
            theta,
        }))
    }

    /// The loads the balances give at torque `t` on rigid ground (no sinkage, no rut): the
    /// load iteration's first start.
    fn rigid_ground_loads(&self, t: f64, carry: &mut Carry<M>) {
        let w = self.consts.map(|c| c.k_series);
        let q = self.consts.map(|c| c.base);
        let (u, theta) = self.pose(t, &w, &q);
        for k in 0..self.n {
            carry.loads[k] = q[k] + w[k] * (u - self.consts[k].x * theta);
        }
        carry.started = true;
    }

    /// `G(F) = L(F) − max(F, 10 N)` of a mapped point.
    fn load_residual(&self, loads: &[f64; MAX_AXLES], m: &Mapped<M>) -> [f64; MAX_AXLES] {
        let mut g = [0.0; MAX_AXLES];
        for k in 0..self.n {
            g[k] = m.next[k] - loads[k].max(MIN_LOAD_N);
        }
        g
    }

    /// `R(T_tot)` at `t` with the joint loads, solved to [`LOAD_TOL_N`] by Newton's method on
    /// `G(F) = 0` (finite-difference Jacobian, kept while it keeps halving the residual).
    pub(super) fn joint_eval(&self, t: f64, carry: &mut Carry<M>) -> Result<Eval<M>, SteadyError> {
        debug_assert_eq!(LoadModel::for_axles(self.n), LoadModel::Joint);
        let n = self.n;
        if !carry.started {
            self.rigid_ground_loads(t, carry);
        }
        let mut change = f64::INFINITY;
        let mut previous_norm = f64::INFINITY;
        let mut lifted_before: Option<usize> = None;
        // An axle saturating at loads that are not yet the solution (the last torque's, or a
        // Newton step too long) is not the outcome: the step is halved back towards the last
        // loads that mapped, or the iteration restarts from the rigid-ground loads.
        let mut last_good: Option<[f64; MAX_AXLES]> = None;
        let mut retries = 0;
        let mut restarted = false;
        let mut saturated = None;
        let mut no_contact = None;
        let mut best: Option<(f64, Mapped<M>, [f64; MAX_AXLES])> = None;
        let mut from: Option<([f64; MAX_AXLES], [f64; MAX_AXLES], f64, u32)> = None;
        for _ in 0..MAX_LOAD_ITER {
            let loads = carry.loads;
            // A tire model that finds no contact at an iterate's load (a wheel buried under a
            // load far from the solution) is treated as a saturating iterate: an outcome only
            // if it persists.
            let bad = match self.map(t, &loads, &mut carry.warm) {
                Ok(Ok(m)) => Ok(m),
                Ok(Err(why)) => Err(Ok(why)),
                Err(e @ (SteadyError::Contact { .. } | SteadyError::NoSlipRoot { .. })) => {
                    Err(Err(e))
                }
                Err(e) => return Err(e),
            };
            let m = match bad {
                Ok(m) => m,
                Err(why) => {
                    match last_good {
                        Some(good) if retries < 4 => {
                            retries += 1;
                            for k in 0..n {
                                carry.loads[k] = 0.5 * (loads[k] + good[k]);
                            }
                        }
                        // Once per evaluation, whether or not loads mapped before: the
                        // iterates may have come from another torque's loads, far from here.
                        _ if !restarted => {
                            // What the iterates before the restart met is forgotten: only
                            // a bad iterate after it can be the outcome.
                            restarted = true;
                            retries = 0;
                            last_good = None;
                            from = None;
                            saturated = None;
                            no_contact = None;
                            lifted_before = None;
                            carry.jacobian = None;
                            self.rigid_ground_loads(t, carry);
                            continue;
                        }
                        _ => {
                            return match why {
                                Ok(why) => Ok(Eval::Infeasible(why)),
                                Err(e) => Err(e),
                            };
                        }
                    }
                    match why {
                        Ok(why) => saturated = Some(why),
                        Err(e) => no_contact = Some(e),
                    }
                    continue;
                }
            };
            // The budget of halvings is per evaluation: a solution at the saturation edge
            // would otherwise bounce between the two for ever.
            last_good = Some(loads);
            let g = self.load_residual(&loads, &m);
            change = g[..n].iter().fold(0.0, |a, v| f64::max(a, v.abs()));
            let lifted = (0..n).find(|&k| m.next[k] < MIN_LOAD_N && loads[k] <= MIN_LOAD_N);
            if let Some(k) = lifted
                && lifted_before == Some(k)
            {
                return Ok(Eval::Infeasible(Infeasible::Lifted {
                    axle: k,
                    load: m.next[k],
                }));
            }
            lifted_before = lifted;
            if change <= LOAD_TOL_N {
                return Ok(self.finish(t, &m, &mut carry.loads, &loads));
            }
            if best
                .as_ref()
                .is_none_or(|b: &(f64, Mapped<M>, [f64; MAX_AXLES])| change < b.0)
            {
                best = Some((change, m, loads));
            }
            // Backtracking: a Newton step that made the residual larger is halved (up to four
            // times) from where it started.
            if let Some((base, dx, base_change, halvings)) = from {
                if change > base_change && halvings < 4 {
                    let f = 0.5_f64.powi(halvings as i32 + 1);
                    for k in 0..n {
                        carry.loads[k] = (base[k] + f * dx[k]).min(self.half_weight);
                    }
                    from = Some((base, dx, base_change, halvings + 1));
                    continue;
                }
                from = None;
            }
            if carry.jacobian.is_none() || change > 0.5 * previous_norm {
                carry.jacobian = Some(self.jacobian(t, &loads, &g, carry)?);
            }
            previous_norm = change;
            let step = carry
                .jacobian
                .and_then(|j| j.lu().solve(&SVector::<f64, MAX_AXLES>::from(g)))
                .map(|x| -x);
            let mut base = loads;
            for v in &mut base[..n] {
                *v = v.max(MIN_LOAD_N);
            }
            match step {
                Some(dx) if dx.iter().all(|v| v.is_finite()) => {
                    let mut d = [0.0; MAX_AXLES];
                    d[..n].copy_from_slice(&dx.as_slice()[..n]);
                    // No wheel of a solution carries more than the loads of its side together.
                    for k in 0..n {
                        carry.loads[k] = (base[k] + d[k]).min(self.half_weight);
                    }
                    from = Some((base, d, change, 0u32));
                }
                // A singular Jacobian: a plain fixed-point step.
                _ => carry.loads[..n].copy_from_slice(&m.next[..n]),
            }
        }
        // Near a saturating axle the slip, and with it the sinkage, is so sensitive to the
        // load that the map is noisy and strongly curved: the best iterate is converged when
        // its residual is below 1e-4 of the mean wheel load.
        if let Some((residual, m, loads)) = best
            && residual <= LOAD_STALL_REL * self.half_weight / n as f64
        {
            return Ok(self.finish(t, &m, &mut carry.loads, &loads));
        }
        // Iterates on both sides of a saturation that never settle: the solution is at the
        // edge, and the axle saturates there.
        if let Some(why) = saturated {
            return Ok(Eval::Infeasible(why));
        }
        if let Some(e) = no_contact {
            return Err(e);
        }
        Err(SteadyError::LoadsNoConvergence {
            distribution: self.dist,
            torque_total_nm: t,
            iterations: MAX_LOAD_ITER,
            change_n: change,
        })
    }

    /// The result of a converged load iteration: the wheels mapped at `loads`, or the lifted
    /// axle; the loads are kept for the next evaluation.
    fn finish(
        &self,
        t: f64,
        m: &Mapped<M>,
        carry_loads: &mut [f64; MAX_AXLES],
        loads: &[f64; MAX_AXLES],
    ) -> Eval<M> {
        *carry_loads = *loads;
        if let Some(k) = (0..self.n).find(|&k| m.next[k] < MIN_LOAD_N) {
            return Eval::Infeasible(Infeasible::Lifted {
                axle: k,
                load: m.next[k],
            });
        }
        Eval::Feasible(self.point(t, &m.pass, m.u, m.theta))
    }

    /// The finite-difference Jacobian of `G` at `loads` (residual `g`), each column from a
    /// copy of the warm starts so that the probes do not move the iteration's own.
    fn jacobian(
        &self,
        t: f64,
        loads: &[f64; MAX_AXLES],
        g: &[f64; MAX_AXLES],
        carry: &Carry<M>,
    ) -> Result<Jacobian, SteadyError> {
        let mut jac = -Jacobian::identity();
        for j in 0..self.n {
            // A step up, or down where the step up saturates an axle; where both do, −I
            // stays in this column (a fixed-point direction).
            for step in [JACOBIAN_STEP_N, -JACOBIAN_STEP_N] {
                let mut probe = *loads;
                probe[j] = loads[j].max(MIN_LOAD_N) + step;
                let mut warm = carry.warm;
                // A probe that saturates an axle or finds no contact leaves the column to
                // the other step, as the iteration treats such iterates.
                let m = match self.map(t, &probe, &mut warm) {
                    Ok(Ok(m)) => m,
                    Ok(Err(_))
                    | Err(SteadyError::Contact { .. } | SteadyError::NoSlipRoot { .. }) => {
                        continue;
                    }
                    Err(e) => return Err(e),
                };
                let gp = self.load_residual(&probe, &m);
                for i in 0..self.n {
                    jac[(i, j)] = (gp[i] - g[i]) / step;
                }
                break;
            }
        }
        Ok(jac)
    }
}

/// One application of the joint load map: the wheel pass at the given loads and the loads
/// the balances then give.
#[derive(Debug, Clone, Copy)]
struct Mapped<const M: usize> {
    pass: Pass<M>,
    next: [f64; MAX_AXLES],
    u: f64,
    theta: f64,
}
