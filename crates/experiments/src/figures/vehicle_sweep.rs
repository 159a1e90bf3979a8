//! The vehicle figures' engine (Figs 9–14, V-12, V-13): the tabulated
//! tire per soil, torque-split sweeps (each split run dynamically to steady state and solved
//! directly, V-11), time histories at 100 Hz, the optimum split, their tables and plots.
//!
//! Determinism: every run is an independent unit (its own vehicle, rut maps and warm starts);
//! the tabulated tire of a soil is built once, deterministically, and shared read-only; units
//! are collected in input order and the rows sorted by scenario, soil, method and split. The
//! tables are therefore byte-identical whatever the number of threads.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use rayon::prelude::*;
use tire::{SharedContact, TableGrid, TabulatedContact, TireModel};
use vehicle::{
    Evaluation, Observer, OptimalSplit, RunOutcome, Simulation, SplitSearch, State, Status,
    SteadyCriteria, SteadyState, Vehicle, VehicleError, WindowMeans, optimal_split, run_to_outcome,
    steady_state,
};

use super::{Check, Context, FigureError, check, fmt_opt, info};
use crate::params::{ParamsError, Soil, TireFile, TireSpec};
use crate::plot::{Panel, PlotSpec, Series};
use crate::scenario::{Scenario, ScenarioError, load_scenario_with, scenario_path};
use crate::sweep::{Tire, TireSize};
use crate::table::Table;

/// The contact of a vehicle's wheels on one soil: the soil's `tire_mode` model bound to that
/// soil and tabulated (docs/model.md, "Tabulated contact").
#[derive(Debug)]
pub struct VehicleTire {
    /// The tabulated contact (pass it to the vehicle as `[&table; 4]`).
    pub table: TabulatedContact,
}

type TireKey = (String, String, u64);

/// Tabulated tires shared by the figures of one run, built once per (soil, tire file,
/// inflation pressure).
#[derive(Debug, Default)]
pub struct TireCache {
    entries: Mutex<BTreeMap<TireKey, Arc<OnceLock<Arc<VehicleTire>>>>>,
}

impl TireCache {
    /// The tabulated contact of `tire` on `soil`, built on first use: for the built-in pair,
    /// the model `soil.tire_mode()` asks for at inflation `inflation_pa` \[Pa\]; a user tire
    /// as its file describes it (the pressure then enters only the vehicle's tire stiffness).
    pub fn get(
        &self,
        soil: &Soil,
        tire: &TireFile,
        inflation_pa: f64,
    ) -> Result<Arc<VehicleTire>, ScenarioError> {
        let inner: Arc<dyn TireModel> = match &tire.model {
            TireSpec::Pair(params) => {
                let size = TireSize {
                    radius_m: params.radius_m,
                    width_m: params.width_m,
                    inflation_pa,
                };
                let built = Tire::build(soil.tire_mode(), params, size).map_err(|e| {
                    let crate::sweep::TireChoiceError::Params(source) = e;
                    ScenarioError::Params(ParamsError::OutOfRange {
                        path: tire.path.clone(),
                        line: None,
                        table: "tire".into(),
                        source,
                    })
                })?;
                match built {
                    Tire::Rigid(w) => Arc::new(w),
                    Tire::Flexible(t) => Arc::new(t),
                    Tire::Auto(a) => Arc::new(a),
                }
            }
            TireSpec::Model(model) => Arc::clone(model),
        };
        let key = (soil.name.clone(), tire.name.clone(), inflation_pa.to_bits());
        let cell = {
            // A panic elsewhere cannot leave the map half-updated: entries are inserted whole.
            let mut map = self.entries.lock().unwrap_or_else(PoisonError::into_inner);
            Arc::clone(map.entry(key).or_default())
        };
        let soil = Arc::clone(&soil.model);
        Ok(Arc::clone(cell.get_or_init(move || {
            let direct = Arc::new(SharedContact::new(inner, soil));
            let table = TabulatedContact::build(direct, TableGrid::vehicle_default());
            Arc::new(VehicleTire { table })
        })))
    }
}

/// How a sweep row was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Method {
    /// Time integration to the steady window of V-12.3 ([`run_to_outcome`]).
    Dynamic,
    /// The direct steady-state solution of V-11 ([`steady_state`]).
    SteadyState,
}

impl Method {
    /// `dynamic` or `steady_state`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Dynamic => "dynamic",
            Self::SteadyState => "steady_state",
        }
    }
}

/// The steady quantities of one split; per-wheel quantities are left/right means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitValues {
    /// Driveline power `Σ T_d ω` \[kW\].
    pub power_kw: f64,
    /// `|s_front − s_rear|` [-].
    pub slip_difference: f64,
    /// Front slip [-].
    pub slip_front: f64,
    /// Rear slip [-].
    pub slip_rear: f64,
    /// Total drive torque \[N m\].
    pub torque_total_nm: f64,
    /// Front-axle drive torque \[N m\].
    pub torque_front_axle_nm: f64,
    /// Rear-axle drive torque \[N m\].
    pub torque_rear_axle_nm: f64,
    /// Front wheel load \[N\].
    pub load_front_n: f64,
    /// Rear wheel load \[N\].
    pub load_rear_n: f64,
    /// Front wheel drawbar pull \[N\].
    pub drawbar_pull_front_n: f64,
    /// Rear wheel drawbar pull \[N\].
    pub drawbar_pull_rear_n: f64,
    /// Front sinkage \[m\].
    pub sinkage_front_m: f64,
    /// Rear sinkage below the rut \[m\].
    pub sinkage_rear_m: f64,
    /// Speed \[km/h\].
    pub speed_kmh: f64,
}

impl SplitValues {
    fn of_means(m: &WindowMeans) -> Self {
        let (sf, sr) = WindowMeans::axle_means(&m.slip);
        let (ff, fr) = WindowMeans::axle_means(&m.load_n);
        let (xf, xr) = WindowMeans::axle_means(&m.drawbar_pull_n);
        let (zf, zr) = WindowMeans::axle_means(&m.sinkage_m);
        let td = &m.drive_torque_nm;
        Self {
            power_kw: m.drive_power_w / 1e3,
            slip_difference: m.slip_difference(),
            slip_front: sf,
            slip_rear: sr,
            torque_total_nm: m.torque_total_nm,
            torque_front_axle_nm: td[0] + td[1],
            torque_rear_axle_nm: td[2] + td[3],
            load_front_n: ff,
            load_rear_n: fr,
            drawbar_pull_front_n: xf,
            drawbar_pull_rear_n: xr,
            sinkage_front_m: zf,
            sinkage_rear_m: zr,
            speed_kmh: m.speed_m_per_s * 3.6,
        }
    }

    fn of_steady(s: &SteadyState) -> Self {
        Self {
            power_kw: s.power_w / 1e3,
            slip_difference: s.slip_difference(),
            slip_front: s.front.slip,
            slip_rear: s.rear.slip,
            torque_total_nm: s.torque_total_nm,
            torque_front_axle_nm: s.torque_front_axle_nm,
            torque_rear_axle_nm: s.torque_rear_axle_nm,
            load_front_n: s.front.load_n,
            load_rear_n: s.rear.load_n,
            drawbar_pull_front_n: s.front.drawbar_pull_n,
            drawbar_pull_rear_n: s.rear.drawbar_pull_n,
            sinkage_front_m: s.front.sinkage_m,
            sinkage_rear_m: s.rear.sinkage_m,
            speed_kmh: s.speed_m_per_s * 3.6,
        }
    }
}

/// One row of a sweep table.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitRow {
    /// Scenario name.
    pub scenario: String,
    /// Soil file stem.
    pub soil: String,
    /// How it was obtained.
    pub method: Method,
    /// Rear-axle share \[%\].
    pub split_rear_pct: f64,
    /// `steady`, `not_steady` (means of the last 2 s), or the failure kind.
    pub status: String,
    /// The values; `None` for a failed split.
    pub values: Option<SplitValues>,
    /// Simulated time at which a dynamic run ended \[s\].
    pub run_end_s: Option<f64>,
    /// Peak driven-axle torque of a dynamic run \[N m\] (the larger axle peak).
    pub peak_driven_axle_torque_nm: Option<f64>,
}

impl SplitRow {
    /// Whether the row reached a steady operating point.
    pub fn ok(&self) -> bool {
        self.status == Status::Steady.as_str() && self.values.is_some()
    }
}

/// The optimum of one scenario and soil ([`optimal_split`], steady-state solver).
#[derive(Debug, Clone)]
pub struct Optimum {
    /// Scenario name.
    pub scenario: String,
    /// Soil file stem.
    pub soil: String,
    /// The optimum, or the reason there is none.
    pub result: Result<OptimalSplit, String>,
}

/// The result of [`run_sweeps`].
#[derive(Debug, Clone, Default)]
pub struct SweepResult {
    /// All rows, sorted by scenario, soil, method and split.
    pub rows: Vec<SplitRow>,
    /// The optimum per scenario and soil, in scenario then soil order.
    pub optima: Vec<Optimum>,
}

impl SweepResult {
    /// The rows of one scenario, soil and method, in split order.
    pub fn rows_of(&self, scenario: &str, soil: &str, method: Method) -> Vec<&SplitRow> {
        self.rows
            .iter()
            .filter(|r| r.scenario == scenario && r.soil == soil && r.method == method)
            .collect()
    }

    /// `(split, f(values))` of the ok rows of one scenario, soil and method.
    pub fn points(
        &self,
        scenario: &str,
        soil: &str,
        method: Method,
        f: impl Fn(&SplitValues) -> f64,
    ) -> Vec<(f64, f64)> {
        self.rows_of(scenario, soil, method)
            .into_iter()
            .filter(|r| r.ok())
            .filter_map(|r| r.values.as_ref().map(|v| (r.split_rear_pct, f(v))))
            .collect()
    }

    /// The row at `split` \[%\].
    pub fn row_at(
        &self,
        scenario: &str,
        soil: &str,
        method: Method,
        split: f64,
    ) -> Option<&SplitRow> {
        self.rows_of(scenario, soil, method)
            .into_iter()
            .find(|r| (r.split_rear_pct - split).abs() < 1e-9)
    }

    /// The optimum of one scenario and soil.
    pub fn optimum(&self, scenario: &str, soil: &str) -> Option<&OptimalSplit> {
        self.optima
            .iter()
            .find(|o| o.scenario == scenario && o.soil == soil)
            .and_then(|o| o.result.as_ref().ok())
    }
}

/// Loads the scenario files `names` of the context's data directory.
pub fn load_scenarios(ctx: &Context, names: &[&str]) -> Result<Vec<Scenario>, FigureError> {
    names
        .iter()
        .map(|n| {
            load_scenario_with(
                &scenario_path(&ctx.data_dir, n),
                &ctx.data_dir,
                &ctx.registry,
            )
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(FigureError::from)
}

/// A scenario, one of its soils (file stem) and the tabulated tire on that soil.
pub type ScenarioSoil<'s> = (&'s Scenario, String, Arc<VehicleTire>);

/// The tabulated tires of every (scenario, soil), in scenario then soil order.
pub fn tires<'s>(
    ctx: &Context,
    figure: &'static str,
    scenarios: &'s [Scenario],
) -> Result<Vec<ScenarioSoil<'s>>, FigureError> {
    let mut out = Vec::new();
    for s in scenarios {
        for name in &s.params.soils {
            let soil = ctx.soil(figure, name)?;
            let t = ctx.vehicle_tires.get(soil, &s.tire, s.inflation_pa())?;
            out.push((s, name.clone(), t));
        }
    }
    Ok(out)
}

fn run_error(s: &Scenario, soil: &str, split: f64, e: &dyn std::fmt::Display) -> ScenarioError {
    ScenarioError::Run {
        scenario: s.name.clone(),
        soil: soil.to_owned(),
        split_rear_pct: split,
        message: e.to_string(),
    }
}

/// Builds the simulation of one split; `Ok(None)` when the initial pose has no contact
/// solution (a physical outcome, status `tire_failure`).
fn simulation<'a>(
    s: &Scenario,
    soil: &str,
    vt: &'a VehicleTire,
    split: f64,
) -> Result<Option<Simulation<'a>>, ScenarioError> {
    let cfg = s.run_config(split)?;
    let v = Vehicle::new(s.chassis.clone(), cfg, [&vt.table; 4])
        .map_err(|e| run_error(s, soil, split, &e))?;
    match Simulation::new(v) {
        Ok(sim) => Ok(Some(sim)),
        Err(VehicleError::InitialPose { .. }) => Ok(None),
        Err(e) => Err(run_error(s, soil, split, &e)),
    }
}

fn dynamic_row(
    s: &Scenario,
    soil: &str,
    vt: &VehicleTire,
    split: f64,
) -> Result<(SplitRow, Option<RunOutcome>), ScenarioError> {
    let mut row = SplitRow {
        scenario: s.name.clone(),
        soil: soil.to_owned(),
        method: Method::Dynamic,
        split_rear_pct: split,
        status: Status::TireFailure.as_str().to_owned(),
        values: None,
        run_end_s: None,
        peak_driven_axle_torque_nm: None,
    };
    let Some(mut sim) = simulation(s, soil, vt, split)? else {
        return Ok((row, None));
    };
    let out = run_to_outcome(&mut sim, &SteadyCriteria::default(), &mut ())
        .map_err(|e| run_error(s, soil, split, &e))?;
    row.status = out.status.as_str().to_owned();
    // Steady: the window means; not steady: the means of the last 2 s (V-12.3); a failure
    // has no operating point.
    row.values = matches!(out.status, Status::Steady | Status::NotSteady)
        .then(|| SplitValues::of_means(&out.means));
    row.run_end_s = Some(out.t_end_s);
    row.peak_driven_axle_torque_nm = Some(out.peak_axle_torque_nm.0.max(out.peak_axle_torque_nm.1));
    Ok((row, Some(out)))
}

fn steady_row(
    s: &Scenario,
    soil: &str,
    vt: &VehicleTire,
    split: f64,
) -> Result<SplitRow, ScenarioError> {
    let cfg = s.run_config(split)?;
    let r = steady_state(&s.chassis, &cfg, &vt.table);
    Ok(SplitRow {
        scenario: s.name.clone(),
        soil: soil.to_owned(),
        method: Method::SteadyState,
        split_rear_pct: split,
        status: match &r {
            Ok(_) => Status::Steady.as_str().to_owned(),
            Err(e) => e.kind().to_owned(),
        },
        values: r.as_ref().ok().map(SplitValues::of_steady),
        run_end_s: None,
        peak_driven_axle_torque_nm: None,
    })
}

/// Sorts rows by scenario, soil, method, split.
pub fn sort_split_rows(rows: &mut [SplitRow]) {
    rows.sort_by(|a, b| {
        a.scenario
            .cmp(&b.scenario)
            .then_with(|| a.soil.cmp(&b.soil))
            .then_with(|| a.method.cmp(&b.method))
            .then_with(|| a.split_rear_pct.total_cmp(&b.split_rear_pct))
    });
}

/// Runs the torque-split sweeps of `scenarios` on every soil they name: each split of the
/// context's grid dynamically to steady state and with the direct solver, and the optimum
/// split (golden-section refined on the 5 % grid of the steady-state solver), in parallel on
/// the current rayon pool, one progress tick per split.
pub fn run_sweeps(
    ctx: &Context,
    figure: &'static str,
    scenarios: &[Scenario],
) -> Result<SweepResult, FigureError> {
    let pairs = tires(ctx, figure, scenarios)?;
    let units: Vec<(&Scenario, &str, &VehicleTire, f64)> = pairs
        .iter()
        .flat_map(|(s, soil, vt)| {
            s.splits(ctx.grid)
                .into_iter()
                .map(move |split| (*s, soil.as_str(), &**vt, split))
        })
        .collect();
    ctx.progress.inc_length((units.len() + pairs.len()) as u64);
    let rows: Vec<[SplitRow; 2]> = units
        .par_iter()
        .map(|&(s, soil, vt, split)| {
            let (dynamic, _) = dynamic_row(s, soil, vt, split)?;
            let steady = steady_row(s, soil, vt, split)?;
            ctx.progress.inc(1);
            Ok([dynamic, steady])
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let optima: Vec<Optimum> = pairs
        .par_iter()
        .map(|(s, soil, vt)| {
            let result = s.run_config(50.0).map(|cfg| {
                optimal_split(&s.chassis, &cfg, &vt.table, &SplitSearch::default())
                    .map_err(|e| format!("{}: {e}", e.kind()))
            });
            ctx.progress.inc(1);
            result.map(|result| Optimum {
                scenario: s.name.clone(),
                soil: soil.clone(),
                result,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let mut rows: Vec<SplitRow> = rows.into_iter().flatten().collect();
    sort_split_rows(&mut rows);
    Ok(SweepResult { rows, optima })
}

/// The sweep table (its output contract, V-12.5): `scenario`, `soil`, `method`,
/// `split_rear_pct`, `status`, `power_kw`, `slip_difference`, `slip_front`, `slip_rear`,
/// `torque_total_nm`, `torque_front_axle_nm`, `torque_rear_axle_nm`, `load_front_n`,
/// `load_rear_n`, `drawbar_pull_front_n`, `drawbar_pull_rear_n`, `sinkage_front_m`,
/// `sinkage_rear_m`, `speed_kmh`, then `run_end_s` and `peak_driven_axle_torque_nm`
/// (dynamic rows only). Failed splits are null.
pub fn sweep_table(rows: &[SplitRow]) -> Table {
    let col = |f: fn(&SplitValues) -> f64| -> Vec<Option<f64>> {
        rows.iter().map(|r| r.values.as_ref().map(f)).collect()
    };
    Table::new()
        .str(
            "scenario",
            rows.iter().map(|r| r.scenario.clone()).collect(),
        )
        .str("soil", rows.iter().map(|r| r.soil.clone()).collect())
        .str(
            "method",
            rows.iter().map(|r| r.method.as_str().to_owned()).collect(),
        )
        .f64_all(
            "split_rear_pct",
            "%",
            rows.iter().map(|r| r.split_rear_pct).collect(),
        )
        .str("status", rows.iter().map(|r| r.status.clone()).collect())
        .f64("power_kw", "kW", col(|v| v.power_kw))
        .f64("slip_difference", "-", col(|v| v.slip_difference))
        .f64("slip_front", "-", col(|v| v.slip_front))
        .f64("slip_rear", "-", col(|v| v.slip_rear))
        .f64("torque_total_nm", "N*m", col(|v| v.torque_total_nm))
        .f64(
            "torque_front_axle_nm",
            "N*m",
            col(|v| v.torque_front_axle_nm),
        )
        .f64("torque_rear_axle_nm", "N*m", col(|v| v.torque_rear_axle_nm))
        .f64("load_front_n", "N", col(|v| v.load_front_n))
        .f64("load_rear_n", "N", col(|v| v.load_rear_n))
        .f64("drawbar_pull_front_n", "N", col(|v| v.drawbar_pull_front_n))
        .f64("drawbar_pull_rear_n", "N", col(|v| v.drawbar_pull_rear_n))
        .f64("sinkage_front_m", "m", col(|v| v.sinkage_front_m))
        .f64("sinkage_rear_m", "m", col(|v| v.sinkage_rear_m))
        .f64("speed_kmh", "km/h", col(|v| v.speed_kmh))
        .f64("run_end_s", "s", rows.iter().map(|r| r.run_end_s).collect())
        .f64(
            "peak_driven_axle_torque_nm",
            "N*m",
            rows.iter().map(|r| r.peak_driven_axle_torque_nm).collect(),
        )
}

/// One 100 Hz sample of a time history (per-wheel quantities are left/right means).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceSample {
    /// Time \[s\].
    pub t_s: f64,
    /// Speed `u` \[km/h\].
    pub speed_kmh: f64,
    /// Front-axle drive torque \[N m\].
    pub torque_front_axle_nm: f64,
    /// Rear-axle drive torque \[N m\].
    pub torque_rear_axle_nm: f64,
    /// Front wheel load \[N\].
    pub load_front_n: f64,
    /// Rear wheel load \[N\].
    pub load_rear_n: f64,
    /// Front slip [-].
    pub slip_front: f64,
    /// Rear slip [-].
    pub slip_rear: f64,
    /// Front sinkage \[m\].
    pub sinkage_front_m: f64,
    /// Rear sinkage below the rut \[m\].
    pub sinkage_rear_m: f64,
}

struct Recorder {
    until_s: f64,
    samples: Vec<TraceSample>,
}

impl Observer for Recorder {
    fn sample(&mut self, t_s: f64, state: &State, e: &Evaluation) {
        if t_s > self.until_s + 1e-9 {
            return;
        }
        let w = &e.wheels;
        let mean = |f: fn(&vehicle::WheelState) -> f64| {
            WindowMeans::axle_means(&[f(&w[0]), f(&w[1]), f(&w[2]), f(&w[3])])
        };
        let (lf, lr) = mean(|w| w.load_n);
        let (sf, sr) = mean(|w| w.slip);
        let (zf, zr) = mean(|w| w.sinkage_m);
        self.samples.push(TraceSample {
            t_s,
            speed_kmh: state[vehicle::state::U] * 3.6,
            torque_front_axle_nm: w[0].drive_torque_nm + w[1].drive_torque_nm,
            torque_rear_axle_nm: w[2].drive_torque_nm + w[3].drive_torque_nm,
            load_front_n: lf,
            load_rear_n: lr,
            slip_front: sf,
            slip_rear: sr,
            sinkage_front_m: zf,
            sinkage_rear_m: zr,
        });
    }
}

/// The time history of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Scenario name.
    pub scenario: String,
    /// Soil file stem.
    pub soil: String,
    /// Rear-axle share \[%\].
    pub split_rear_pct: f64,
    /// Status of the whole run (it continues after the recorded window to its outcome).
    pub status: String,
    /// The samples, 0 … `time_history_duration_s` (fewer when the run failed earlier).
    pub samples: Vec<TraceSample>,
}

/// `FWD` (0 %), `RWD` (100 %) or `AWD`.
pub fn drive_name(split_rear_pct: f64) -> &'static str {
    if split_rear_pct <= 0.0 {
        "FWD"
    } else if split_rear_pct >= 100.0 {
        "RWD"
    } else {
        "AWD"
    }
}

/// Runs the time histories of `scenarios` (`outputs.time_history_splits_pct`, every soil),
/// in parallel, sorted by scenario, soil and split. A run is recorded for
/// `time_history_duration_s` at 100 Hz and continues to its outcome (V-12.3 with the steady
/// window ending no earlier than the recorded duration), which is its `status`.
pub fn run_traces(
    ctx: &Context,
    figure: &'static str,
    scenarios: &[Scenario],
) -> Result<Vec<Trace>, FigureError> {
    let pairs = tires(ctx, figure, scenarios)?;
    let units: Vec<(&Scenario, &str, &VehicleTire, f64)> = pairs
        .iter()
        .flat_map(|(s, soil, vt)| {
            let o = &s.params.outputs;
            let splits = if o.time_history {
                o.time_history_splits_pct.clone()
            } else {
                Vec::new()
            };
            splits
                .into_iter()
                .map(move |split| (*s, soil.as_str(), &**vt, split))
        })
        .collect();
    ctx.progress.inc_length(units.len() as u64);
    let mut traces = units
        .par_iter()
        .map(|&(s, soil, vt, split)| {
            let duration = s.params.outputs.time_history_duration_s;
            let mut rec = Recorder {
                until_s: duration,
                samples: Vec::new(),
            };
            let status = match simulation(s, soil, vt, split)? {
                None => Status::TireFailure,
                Some(mut sim) => {
                    let criteria = SteadyCriteria {
                        earliest_end_s: SteadyCriteria::default().earliest_end_s.max(duration),
                        ..SteadyCriteria::default()
                    };
                    run_to_outcome(&mut sim, &criteria, &mut rec)
                        .map_err(|e| run_error(s, soil, split, &e))?
                        .status
                }
            };
            ctx.progress.inc(1);
            Ok(Trace {
                scenario: s.name.clone(),
                soil: soil.to_owned(),
                split_rear_pct: split,
                status: status.as_str().to_owned(),
                samples: rec.samples,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    traces.sort_by(|a, b| {
        a.scenario
            .cmp(&b.scenario)
            .then_with(|| a.soil.cmp(&b.soil))
            .then_with(|| a.split_rear_pct.total_cmp(&b.split_rear_pct))
    });
    Ok(traces)
}

/// The time-history table: `scenario`, `soil`, `drive`, `split_rear_pct`, `t_s`,
/// `speed_kmh`, `torque_front_axle_nm`, `torque_rear_axle_nm`, `load_front_n`, `load_rear_n`,
/// `slip_front`, `slip_rear`, `sinkage_front_m`, `sinkage_rear_m`, `status`.
pub fn trace_table(traces: &[Trace]) -> Table {
    let rows: Vec<(&Trace, &TraceSample)> = traces
        .iter()
        .flat_map(|t| t.samples.iter().map(move |s| (t, s)))
        .collect();
    let col = |f: fn(&TraceSample) -> f64| -> Vec<f64> { rows.iter().map(|(_, s)| f(s)).collect() };
    Table::new()
        .str(
            "scenario",
            rows.iter().map(|(t, _)| t.scenario.clone()).collect(),
        )
        .str("soil", rows.iter().map(|(t, _)| t.soil.clone()).collect())
        .str(
            "drive",
            rows.iter()
                .map(|(t, _)| drive_name(t.split_rear_pct).to_owned())
                .collect(),
        )
        .f64_all(
            "split_rear_pct",
            "%",
            rows.iter().map(|(t, _)| t.split_rear_pct).collect(),
        )
        .f64_all("t_s", "s", col(|s| s.t_s))
        .f64_all("speed_kmh", "km/h", col(|s| s.speed_kmh))
        .f64_all(
            "torque_front_axle_nm",
            "N*m",
            col(|s| s.torque_front_axle_nm),
        )
        .f64_all("torque_rear_axle_nm", "N*m", col(|s| s.torque_rear_axle_nm))
        .f64_all("load_front_n", "N", col(|s| s.load_front_n))
        .f64_all("load_rear_n", "N", col(|s| s.load_rear_n))
        .f64_all("slip_front", "-", col(|s| s.slip_front))
        .f64_all("slip_rear", "-", col(|s| s.slip_rear))
        .f64_all("sinkage_front_m", "m", col(|s| s.sinkage_front_m))
        .f64_all("sinkage_rear_m", "m", col(|s| s.sinkage_rear_m))
        .str(
            "status",
            rows.iter().map(|(t, _)| t.status.clone()).collect(),
        )
}

/// Power (a) and slip difference (b) vs split, one row of panels per soil: the dynamic runs,
/// the steady-state solutions and the optimum of each scenario (marked).
pub fn sweep_plot(
    title: &str,
    sweep: &SweepResult,
    scenarios: &[&str],
    soils: &[String],
) -> PlotSpec {
    let mut panels = Vec::new();
    for soil in soils {
        let mut power = Vec::new();
        let mut slip = Vec::new();
        for &scn in scenarios {
            let tag = if scenarios.len() > 1 {
                format!("{scn} ")
            } else {
                String::new()
            };
            for m in [Method::Dynamic, Method::SteadyState] {
                power.push(Series {
                    label: format!("{tag}{}", m.as_str()),
                    points: sweep.points(scn, soil, m, |v| v.power_kw),
                    markers: m == Method::Dynamic,
                });
                slip.push(Series {
                    label: format!("{tag}{}", m.as_str()),
                    points: sweep.points(scn, soil, m, |v| v.slip_difference),
                    markers: m == Method::Dynamic,
                });
            }
            if let Some(o) = sweep.optimum(scn, soil) {
                power.push(Series {
                    label: format!("{tag}optimum {:.1} %", o.split_rear_pct),
                    points: vec![(o.split_rear_pct, o.optimum.power_w / 1e3)],
                    markers: true,
                });
                slip.push(Series {
                    label: format!("{tag}optimum {:.1} %", o.split_rear_pct),
                    points: vec![(o.split_rear_pct, o.optimum.slip_difference())],
                    markers: true,
                });
            }
        }
        panels.push(Panel {
            title: format!("(a) {soil}"),
            x_label: "torque to the rear axle [%]".into(),
            y_label: "power [kW]".into(),
            series: power,
        });
        panels.push(Panel {
            title: format!("(b) {soil}"),
            x_label: "torque to the rear axle [%]".into(),
            y_label: "slip difference [-]".into(),
            series: slip,
        });
    }
    PlotSpec {
        title: title.to_owned(),
        rows: soils.len().max(1),
        cols: 2,
        panels,
    }
}

/// `a … b` of a range.
fn span(v: &[f64], digits: usize) -> String {
    format!(
        "{} … {}",
        fmt_opt(super::fmin(v.iter().copied()), digits),
        fmt_opt(super::fmax(v.iter().copied()), digits)
    )
}

/// Whether every value lies in `[lo, hi]` (false when there are none).
fn within(v: &[f64], lo: f64, hi: f64) -> bool {
    !v.is_empty() && v.iter().all(|x| (lo..=hi).contains(x))
}

/// The lines every sweep figure reports per scenario and soil. Checks: the stated power and
/// slip-difference axes, the rear sinking less than the front, and the agreement of the
/// dynamic runs with the steady-state solver (and, when the solver finds none, the missing
/// optimum). Information: the statuses of the dynamic runs, the optimum and the power saved
/// against 50/50, and the peak torque of every failed split.
pub fn common_checks(
    sweep: &SweepResult,
    scenario: &str,
    soil: &str,
    power_axis_kw: (f64, f64),
    slip_axis: f64,
    figure: &str,
) -> Vec<Check> {
    let mut out = Vec::new();
    let dynamic = sweep.rows_of(scenario, soil, Method::Dynamic);
    let failed: Vec<String> = dynamic
        .iter()
        .filter(|r| !r.ok())
        .map(|r| format!("{:.0} % {}", r.split_rear_pct, r.status))
        .collect();
    out.push(info(
        soil,
        format!("{scenario}: dynamic runs"),
        "each split simulated to steady state (V-12.3) or a failure status (V-12.4)",
        format!(
            "{} of {} steady, {:.1} s simulated{}",
            dynamic.len() - failed.len(),
            dynamic.len(),
            dynamic.iter().filter_map(|r| r.run_end_s).sum::<f64>(),
            if failed.is_empty() {
                String::new()
            } else {
                format!("; others: {}", failed.join(", "))
            }
        ),
    ));
    let p: Vec<f64> = sweep
        .points(scenario, soil, Method::Dynamic, |v| v.power_kw)
        .iter()
        .map(|p| p.1)
        .collect();
    let ds: Vec<f64> = sweep
        .points(scenario, soil, Method::Dynamic, |v| v.slip_difference)
        .iter()
        .map(|p| p.1)
        .collect();
    out.push(check(
        soil,
        format!("{scenario}: power range (dynamic, ok splits)"),
        format!(
            "P axis {:.0}–{:.0} kW ({figure})",
            power_axis_kw.0, power_axis_kw.1
        ),
        format!("{} kW", span(&p, 2)),
        within(&p, power_axis_kw.0, power_axis_kw.1),
    ));
    out.push(check(
        soil,
        format!("{scenario}: slip difference range (dynamic, ok splits)"),
        format!("Δs axis 0–{slip_axis} ({figure})"),
        span(&ds, 3),
        within(&ds, 0.0, slip_axis),
    ));
    match sweep
        .optima
        .iter()
        .find(|o| o.scenario == scenario && o.soil == soil)
    {
        Some(Optimum { result: Ok(o), .. }) => out.push(info(
            soil,
            format!("{scenario}: optimum split (steady-state solver, golden section)"),
            "minimum-power split and the power saved against 50/50 (this project's addition)",
            format!(
                "{:.1} % rear, P = {:.2} kW; 50/50: {} kW, saved {} W; min Δs at {:.0} %",
                o.split_rear_pct,
                o.optimum.power_w / 1e3,
                fmt_opt(o.power_at_50_w.map(|p| p / 1e3), 2),
                fmt_opt(o.power_saved_vs_50_w, 0),
                o.min_slip_difference_split_pct
            ),
        )),
        // No feasible split: the paper's power curve has a minimum, this run has none.
        Some(Optimum { result: Err(e), .. }) => out.push(check(
            soil,
            format!("{scenario}: optimum split (steady-state solver)"),
            "a minimum-power split exists: the power curve has a minimum over the split \
             ({figure})",
            format!("none: {e}"),
            false,
        )),
        None => {}
    }
    // Multi-pass: the rear wheels, rolling in the front rut, sink less (V-14.1 general).
    let pairs: Vec<(f64, f64, f64)> = dynamic
        .iter()
        .filter(|r| r.ok())
        .filter_map(|r| {
            r.values
                .map(|v| (r.split_rear_pct, v.sinkage_front_m, v.sinkage_rear_m))
        })
        .collect();
    let holds = pairs.iter().filter(|p| p.2 < p.1).count();
    let diff: Vec<f64> = pairs.iter().map(|p| (p.1 - p.2) * 100.0).collect();
    out.push(check(
        soil,
        format!("{scenario}: rear sinks less than front (dynamic)"),
        "rear wheels always sink less than the front wheels, by 1–4 cm (Sec. 4)",
        format!(
            "rear < front at {holds} of {} ok splits; front − rear {} cm",
            pairs.len(),
            span(&diff, 2)
        ),
        !pairs.is_empty() && holds == pairs.len(),
    ));
    // V-15 T9: the dynamic model against its own steady-state solver.
    let mut worst: Option<(f64, f64)> = None;
    let mut status_diff = Vec::new();
    for r in &dynamic {
        let Some(st) = sweep.row_at(scenario, soil, Method::SteadyState, r.split_rear_pct) else {
            continue;
        };
        match (r.ok(), st.ok(), r.values, st.values) {
            (true, true, Some(a), Some(b)) => {
                let rel = (a.power_kw / b.power_kw - 1.0).abs();
                if worst.is_none_or(|w| rel > w.1) {
                    worst = Some((r.split_rear_pct, rel));
                }
            }
            _ if r.ok() != st.ok() => status_diff.push(format!(
                "{:.0} % ({} / {})",
                r.split_rear_pct, r.status, st.status
            )),
            _ => {}
        }
    }
    out.push(check(
        soil,
        format!("{scenario}: dynamic vs steady-state power"),
        "max |ΔP|/P ≤ 1 % over the splits where both are steady (V-15 T9)",
        format!(
            "max {} % (at {} %); status differs at {}",
            fmt_opt(worst.map(|w| w.1 * 100.0), 3),
            fmt_opt(worst.map(|w| w.0), 0),
            if status_diff.is_empty() {
                "no split".to_owned()
            } else {
                status_diff.join(", ")
            }
        ),
        worst.is_some_and(|w| w.1 <= 0.01),
    ));
    // V-12.4: for every failed split, the peak driven-axle torque against its steady value
    // (reported, not compared: the paper states no such ratio).
    for r in dynamic.iter().filter(|r| !r.ok()) {
        let st = sweep.row_at(scenario, soil, Method::SteadyState, r.split_rear_pct);
        let steady_axle = st
            .and_then(|s| s.values)
            .map(|v| v.torque_front_axle_nm.max(v.torque_rear_axle_nm));
        out.push(info(
            soil,
            format!("{scenario}: failed split {:.0} %", r.split_rear_pct),
            "peak driven-axle torque of the run / its steady (V-11) value (V-12.4)",
            format!(
                "{} at {} s; peak {} N m, steady {} N m ({}), ratio {}",
                r.status,
                fmt_opt(r.run_end_s, 2),
                fmt_opt(r.peak_driven_axle_torque_nm, 0),
                fmt_opt(steady_axle, 0),
                st.map_or("-", |s| s.status.as_str()),
                fmt_opt(
                    r.peak_driven_axle_torque_nm
                        .zip(steady_axle)
                        .map(|(a, b)| a / b),
                    2
                )
            ),
        ));
    }
    out
}

/// The optimum split \[%\] of a scenario and soil, if any.
pub fn optimum_pct(sweep: &SweepResult, scenario: &str, soil: &str) -> Option<f64> {
    sweep.optimum(scenario, soil).map(|o| o.split_rear_pct)
}

/// Whether both 2WD ends (0 % and 100 %) of the dynamic sweep failed, as text and flag.
pub fn ends_failed(sweep: &SweepResult, scenario: &str, soil: &str) -> (String, bool) {
    let at = |s: f64| sweep.row_at(scenario, soil, Method::Dynamic, s);
    let (f, r) = (at(0.0), at(100.0));
    let name = |x: Option<&SplitRow>| x.map_or("not run".to_owned(), |r| r.status.clone());
    let failed = |x: Option<&SplitRow>| x.is_some_and(|r| !r.ok());
    (
        format!("FWD {}, RWD {}", name(f), name(r)),
        failed(f) && failed(r),
    )
}

/// What one sweep figure states beyond [`common_checks`].
pub struct SweepFigure<'a> {
    /// Figure id.
    pub id: &'static str,
    /// Figure title.
    pub title: &'static str,
    /// Scenario names (the first is the figure's own; others are references).
    pub scenarios: &'a [&'a str],
    /// The paper's power axis \[kW\].
    pub power_axis_kw: (f64, f64),
    /// The paper's slip-difference axis top [-].
    pub slip_axis: f64,
    /// Where the axes are stated (`Fig. 10`).
    pub paper: &'a str,
}

/// Computes a sweep figure: loads its scenarios, runs the sweeps, builds the table, the
/// plot and the checks ([`common_checks`] for every scenario and soil, then `extra(sweep,
/// soil)` per soil of the first scenario).
pub fn sweep_figure(
    ctx: &Context,
    fig: &SweepFigure<'_>,
    extra: impl Fn(&SweepResult, &str) -> Vec<Check>,
) -> Result<super::FigureOutput, FigureError> {
    let scenarios = load_scenarios(ctx, fig.scenarios)?;
    let sweep = run_sweeps(ctx, fig.id, &scenarios)?;
    let mut soils: Vec<String> = Vec::new();
    for s in &scenarios {
        for soil in &s.params.soils {
            if !soils.contains(soil) {
                soils.push(soil.clone());
            }
        }
    }
    let mut checks = Vec::new();
    for soil in &soils {
        for s in &scenarios {
            if s.params.soils.contains(soil) {
                checks.extend(common_checks(
                    &sweep,
                    &s.name,
                    soil,
                    fig.power_axis_kw,
                    fig.slip_axis,
                    fig.paper,
                ));
            }
        }
        checks.extend(extra(&sweep, soil));
    }
    Ok(super::FigureOutput {
        table: sweep_table(&sweep.rows),
        plot: sweep_plot(fig.title, &sweep, fig.scenarios, &soils),
        checks,
        soils,
    })
}

/// The steady-state optimum of scenario `name` on `soil` (for comparisons across figures),
/// `Ok(None)` when no split is feasible.
pub fn reference_optimum(
    ctx: &Context,
    figure: &'static str,
    name: &str,
    soil: &str,
) -> Result<Option<OptimalSplit>, FigureError> {
    let s = load_scenario_with(
        &scenario_path(&ctx.data_dir, name),
        &ctx.data_dir,
        &ctx.registry,
    )?;
    let vt = ctx
        .vehicle_tires
        .get(ctx.soil(figure, soil)?, &s.tire, s.inflation_pa())?;
    let cfg = s.run_config(50.0)?;
    Ok(optimal_split(&s.chassis, &cfg, &vt.table, &SplitSearch::default()).ok())
}

/// `(max − min)/min` of the feasible grid powers of an optimum's sweep [-].
pub fn power_variation(o: &OptimalSplit) -> Option<f64> {
    let p: Vec<f64> = o.feasible().map(|(_, s)| s.power_w).collect();
    let lo = super::fmin(p.iter().copied())?;
    let hi = super::fmax(p.iter().copied())?;
    Some((hi - lo) / lo)
}
