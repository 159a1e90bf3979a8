//! Scenario runs of vehicles with three or more axles (docs/model.md, "Vehicles with more
//! than two axles"): at the scenario's torque distribution, on each soil, the run to its
//! outcome with the time simulation and the joint steady state side by side, and time
//! histories at 100 Hz.
//!
//! An [`AxlesCase`] is one vehicle on one soil at one distribution. [`run_distributions`] and
//! [`run_axles_traces`] run many cases in parallel on the current rayon pool; each run is an
//! independent unit (its own vehicle, rut maps and warm starts) sharing only the read-only
//! tabulated contact, and the results come back in input order, so they are identical
//! whatever the number of threads.

use std::sync::Arc;

use rayon::prelude::*;
use vehicle::{
    Chassis, Distribution, Evaluation, MAX_AXLES, Observer, RunConfig, RunParams, Simulation,
    State, Status, SteadyCriteria, SteadyError, SteadyState, Vehicle, VehicleError, WindowMeans,
    run_to_outcome, steady_state,
};

use super::Progress;
use super::vehicle::{EngineError, Method, VehicleTire};

/// One vehicle with N axles on one soil at one torque distribution.
#[derive(Debug, Clone)]
pub struct AxlesCase {
    /// Scenario name (the `scenario` column).
    pub scenario: String,
    /// Soil name (the `soil` column).
    pub soil: String,
    /// The validated chassis.
    pub chassis: Chassis,
    /// The run settings (their `split_rear_pct` is not used).
    pub run: RunParams,
    /// The torque distribution over the chassis's axles.
    pub distribution: Distribution,
    /// The wheels' contact on this soil.
    pub contact: Arc<VehicleTire>,
    /// Recorded duration of a time history \[s\] ([`run_axles_traces`]).
    pub trace_duration_s: f64,
}

impl AxlesCase {
    /// The validated run settings.
    pub fn run_config(&self) -> Result<RunConfig, EngineError> {
        RunConfig::try_from(self.run.clone()).map_err(|e| self.error(&e))
    }

    fn error(&self, e: &dyn std::fmt::Display) -> EngineError {
        EngineError::RunDistribution {
            scenario: self.scenario.clone(),
            soil: self.soil.clone(),
            distribution: self.distribution,
            message: e.to_string(),
        }
    }

    /// The simulation at the case's distribution; `Ok(None)` when the initial pose has no
    /// contact solution (a physical outcome, status `tire_failure`).
    fn simulation(&self) -> Result<Option<Simulation<'_>>, EngineError> {
        let v = Vehicle::new(
            self.chassis.clone(),
            self.run_config()?,
            self.distribution,
            &self.contact.table,
        )
        .map_err(|e| self.error(&e))?;
        match Simulation::new(v) {
            Ok(sim) => Ok(Some(sim)),
            Err(VehicleError::InitialPose { .. }) => Ok(None),
            Err(e) => Err(self.error(&e)),
        }
    }
}

/// The steady quantities of one axle: per-wheel quantities are left/right means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleValues {
    /// Slip [-].
    pub slip: f64,
    /// Wheel load \[N\].
    pub load_n: f64,
    /// Wheel drawbar pull \[N\].
    pub drawbar_pull_n: f64,
    /// Sinkage below the surface the wheel rolls on \[m\].
    pub sinkage_m: f64,
    /// Axle drive torque (both wheels) \[N m\].
    pub torque_nm: f64,
}

/// The steady quantities of one run or solve at a distribution.
#[derive(Debug, Clone, PartialEq)]
pub struct DistributionValues {
    /// Driveline power `Σ T_d ω` \[kW\].
    pub power_kw: f64,
    /// Total drive torque \[N m\].
    pub torque_total_nm: f64,
    /// Speed \[km/h\].
    pub speed_kmh: f64,
    /// The axles, front to back.
    pub axles: Vec<AxleValues>,
}

impl DistributionValues {
    /// The values of a dynamic run's window.
    pub fn of_means(m: &WindowMeans) -> Self {
        let mean = WindowMeans::axle_mean;
        Self {
            power_kw: m.drive_power_w / 1e3,
            torque_total_nm: m.torque_total_nm,
            speed_kmh: m.speed_m_per_s * 3.6,
            axles: (0..m.axles)
                .map(|k| AxleValues {
                    slip: mean(&m.slip, k),
                    load_n: mean(&m.load_n, k),
                    drawbar_pull_n: mean(&m.drawbar_pull_n, k),
                    sinkage_m: mean(&m.sinkage_m, k),
                    torque_nm: m.axle_torque_nm(k),
                })
                .collect(),
        }
    }

    /// The values of a joint steady state.
    pub fn of_steady(s: &SteadyState) -> Self {
        Self {
            power_kw: s.power_w / 1e3,
            torque_total_nm: s.torque_total_nm,
            speed_kmh: s.speed_m_per_s * 3.6,
            axles: s
                .axles()
                .iter()
                .map(|a| AxleValues {
                    slip: a.wheel.slip,
                    load_n: a.wheel.load_n,
                    drawbar_pull_n: a.wheel.drawbar_pull_n,
                    sinkage_m: a.wheel.sinkage_m,
                    torque_nm: 2.0 * a.wheel.drive_torque_nm,
                })
                .collect(),
        }
    }
}

/// One row of a distribution table: a run to its outcome or a steady solve.
#[derive(Debug, Clone, PartialEq)]
pub struct DistributionRow {
    /// Scenario name.
    pub scenario: String,
    /// Soil name.
    pub soil: String,
    /// How it was obtained.
    pub method: Method,
    /// The torque distribution.
    pub distribution: Distribution,
    /// `steady`, `not_steady` (means of the last 2 s), a run's failure, or the steady
    /// solver's outcome (`failed_traction`, `torque_limit`, `axle_lifted`, ...).
    pub status: &'static str,
    /// The values; `None` when there is no operating point.
    pub values: Option<DistributionValues>,
    /// Simulated time at which a dynamic run ended \[s\].
    pub run_end_s: Option<f64>,
    /// Peak drive torque of each axle over a dynamic run \[N m\], front to back.
    pub peak_axle_torque_nm: Option<Vec<f64>>,
}

impl DistributionRow {
    /// Whether the row reached a steady operating point.
    pub fn ok(&self) -> bool {
        self.status == Status::Steady.as_str() && self.values.is_some()
    }
}

/// Runs a case to its outcome (docs/model.md, "Vehicle: steady-state detection and failure
/// statuses", over every wheel).
pub fn dynamic_distribution_row(c: &AxlesCase) -> Result<DistributionRow, EngineError> {
    let mut row = DistributionRow {
        scenario: c.scenario.clone(),
        soil: c.soil.clone(),
        method: Method::Dynamic,
        distribution: c.distribution,
        status: Status::TireFailure.as_str(),
        values: None,
        run_end_s: None,
        peak_axle_torque_nm: None,
    };
    let Some(mut sim) = c.simulation()? else {
        return Ok(row);
    };
    let out =
        run_to_outcome(&mut sim, &SteadyCriteria::default(), &mut ()).map_err(|e| c.error(&e))?;
    row.status = out.status.as_str();
    // Steady: the window means; not steady: the means of the last 2 s; a failure has no
    // operating point.
    row.values = matches!(out.status, Status::Steady | Status::NotSteady)
        .then(|| DistributionValues::of_means(&out.means));
    row.run_end_s = Some(out.t_end_s);
    row.peak_axle_torque_nm = Some(out.peak_axle_torque_nm[..c.distribution.len()].to_vec());
    Ok(row)
}

/// Solves a case with the joint steady-state solver.
pub fn steady_distribution_row(c: &AxlesCase) -> Result<DistributionRow, EngineError> {
    let cfg = c.run_config()?;
    let r = steady_state(&c.chassis, &cfg, &c.distribution, &c.contact.table);
    let status = match &r {
        Ok(_) => Status::Steady.as_str(),
        // Bad input is an error (as in the maps; the scenario loader has checked it, so it is
        // a defect here); every other answer, a physical outcome or a solve that did not
        // converge (`no_convergence`), is the row's status.
        Err(
            e @ (SteadyError::InvalidInput { .. }
            | SteadyError::Distribution(_)
            | SteadyError::Axles(_)),
        ) => return Err(c.error(e)),
        Err(e) => e.kind(),
    };
    Ok(DistributionRow {
        scenario: c.scenario.clone(),
        soil: c.soil.clone(),
        method: Method::SteadyState,
        distribution: c.distribution,
        status,
        values: r.as_ref().ok().map(DistributionValues::of_steady),
        run_end_s: None,
        peak_axle_torque_nm: None,
    })
}

/// Each case run to its outcome and solved for its steady state, in parallel on the current
/// rayon pool: rows in case order, the dynamic row before the steady one. `progress` learns
/// of one unit per case.
pub fn run_distributions(
    cases: &[AxlesCase],
    progress: &dyn Progress,
) -> Result<Vec<DistributionRow>, EngineError> {
    progress.planned(cases.len() as u64);
    let rows = cases
        .par_iter()
        .map(|c| {
            let pair = [dynamic_distribution_row(c)?, steady_distribution_row(c)?];
            progress.done(1);
            Ok(pair)
        })
        .collect::<Result<Vec<_>, EngineError>>()?;
    Ok(rows.into_iter().flatten().collect())
}

/// One axle at one 100 Hz sample: left/right means, the torque of both wheels.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxleSample {
    /// Axle drive torque \[N m\].
    pub torque_nm: f64,
    /// Wheel load \[N\].
    pub load_n: f64,
    /// Slip [-].
    pub slip: f64,
    /// Sinkage below the surface the wheel rolls on \[m\].
    pub sinkage_m: f64,
}

/// One 100 Hz sample of a time history of a vehicle with N axles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxlesTraceSample {
    /// Time \[s\].
    pub t_s: f64,
    /// Speed `u` \[km/h\].
    pub speed_kmh: f64,
    /// The axles, front to back (entries beyond the vehicle's axles are zero).
    pub axles: [AxleSample; MAX_AXLES],
}

/// The time history of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct AxlesTrace {
    /// Scenario name.
    pub scenario: String,
    /// Soil name.
    pub soil: String,
    /// The torque distribution.
    pub distribution: Distribution,
    /// Status of the whole run (it continues after the recorded window to its outcome).
    pub status: Status,
    /// The samples, 0 … the recorded duration (fewer when the run failed earlier).
    pub samples: Vec<AxlesTraceSample>,
}

struct Recorder {
    until_s: f64,
    samples: Vec<AxlesTraceSample>,
}

impl Observer for Recorder {
    fn sample(&mut self, t_s: f64, state: &State, e: &Evaluation) {
        if t_s > self.until_s + 1e-9 {
            return;
        }
        let mut axles = [AxleSample::default(); MAX_AXLES];
        for (a, w) in axles.iter_mut().zip(e.wheels().chunks_exact(2)) {
            *a = AxleSample {
                torque_nm: w[0].drive_torque_nm + w[1].drive_torque_nm,
                load_n: 0.5 * (w[0].load_n + w[1].load_n),
                slip: 0.5 * (w[0].slip + w[1].slip),
                sinkage_m: 0.5 * (w[0].sinkage_m + w[1].sinkage_m),
            };
        }
        self.samples.push(AxlesTraceSample {
            t_s,
            speed_kmh: state[vehicle::state::U] * 3.6,
            axles,
        });
    }
}

/// The time histories of `cases`, in parallel, in case order. A run is recorded for the
/// case's `trace_duration_s` at 100 Hz and continues to its outcome (the steady window
/// ending no earlier than the recorded duration), which is its `status`. `progress` learns
/// of one unit per run.
pub fn run_axles_traces(
    cases: &[AxlesCase],
    progress: &dyn Progress,
) -> Result<Vec<AxlesTrace>, EngineError> {
    progress.planned(cases.len() as u64);
    cases
        .par_iter()
        .map(|c| {
            let duration = c.trace_duration_s;
            let mut rec = Recorder {
                until_s: duration,
                samples: Vec::new(),
            };
            let status = match c.simulation()? {
                None => Status::TireFailure,
                Some(mut sim) => {
                    let criteria = SteadyCriteria {
                        earliest_end_s: SteadyCriteria::default().earliest_end_s.max(duration),
                        ..SteadyCriteria::default()
                    };
                    run_to_outcome(&mut sim, &criteria, &mut rec)
                        .map_err(|e| c.error(&e))?
                        .status
                }
            };
            progress.done(1);
            Ok(AxlesTrace {
                scenario: c.scenario.clone(),
                soil: c.soil.clone(),
                distribution: c.distribution,
                status,
                samples: rec.samples,
            })
        })
        .collect()
}
