//! Vehicle scenarios (`data/scenarios/*.toml`, V-13) and vehicle files
//! (`data/vehicles/*.toml`): loading and validation, every error naming the file, the field
//! and, where it can be found, the line.
//!
//! A scenario file names its soils, tire and vehicle by file stem and sets the run (speeds,
//! grade, inflation, step, end time), the torque splits, an optional CG override and the
//! outputs:
//!
//! ```toml
//! # Source: Senatore & Sandu (2011), Fig. 10; docs/model.md, "Vehicle: scenarios" (S10).
//! description = "flat dry sand, 25 km/h"
//! soils = ["dry_sand", "dry_sand_kphi_g"]
//! tire = "p265_70r17"
//! vehicle = "suv_table4"
//! target_speed_kmh = 25.0
//! initial_speed_kmh = 20.0
//! grade = 0.0
//! inflation_kpa = 240.0
//! dt_s = 0.002
//! t_end_s = 40.0
//!
//! [splits]
//! start_pct = 0.0
//! stop_pct = 100.0
//! step_pct = 5.0
//! quick_pct = [0.0, 50.0, 100.0]
//!
//! [outputs]
//! sweep = true
//! time_history = false
//! time_history_splits_pct = []
//! time_history_duration_s = 15.0
//! ```
//!
//! An optional `[cg]` table (`cg_to_front_axle_m`, `cg_to_rear_axle_m`) moves the sprung CG
//! (Fig. 12); the vehicle's spring preloads follow from it (V-6.3).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use vehicle::{Chassis, Distribution, DistributionError, RunConfig, RunParams, VehicleParams};

use crate::engine::axles::AxlesCase;
use crate::engine::models::{Soil, TireFile};
use crate::engine::vehicle::{ContactCache, EngineError, VehicleCase};
use crate::engine::{Grid, SplitGrid};
use crate::io::registry::Registry;
use crate::io::spans::{Doc, ParamsError, Step, line_suffix, read, stem};

/// Why a scenario or vehicle file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// Unreadable file, unknown or missing key, invalid value (file, line, key).
    #[error(transparent)]
    Params(#[from] ParamsError),
    /// A scenario value outside its valid range.
    #[error("{}{}: field `{field}`: value {value} is outside the valid range {range}", path.display(), line_suffix(*line))]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// 1-based line of the field, when found.
        line: Option<usize>,
        /// The field (`splits.step_pct`).
        field: String,
        /// The value.
        value: f64,
        /// The valid range.
        range: String,
    },
    /// A vehicle or run value rejected by the vehicle model's validation.
    #[error("{}{}: {source}", path.display(), line_suffix(*line))]
    Vehicle {
        /// The file holding the field (the vehicle file, or the scenario for run settings
        /// and the CG override).
        path: PathBuf,
        /// 1-based line of the field, when found.
        line: Option<usize>,
        /// The validation error (names the field, the value and the range).
        source: vehicle::ParamError,
    },
    /// A vehicle file whose values or axles do not make a vehicle.
    #[error("{}{}: {source}", path.display(), line_suffix(*line))]
    Chassis {
        /// The vehicle file (or the scenario, for its CG override).
        path: PathBuf,
        /// 1-based line of the field (or of the `[[axle]]` table), when found.
        line: Option<usize>,
        /// The validation error (names the field or the axle, the value and the range).
        source: vehicle::ChassisError,
    },
    /// A file the scenario names does not exist.
    #[error("{}{}: field `{field}`: no file {}", path.display(), line_suffix(*line), missing.display())]
    MissingFile {
        /// The scenario file.
        path: PathBuf,
        /// 1-based line of the field, when found.
        line: Option<usize>,
        /// The field (`soils`, `tire`, `vehicle`).
        field: &'static str,
        /// The file that is missing.
        missing: PathBuf,
    },
}

/// The torque splits of a scenario (`[splits]`), rear-axle share in percent.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SplitsParams {
    /// First split \[%\], in [0, 100].
    pub start_pct: f64,
    /// Last split \[%\], in [start, 100].
    pub stop_pct: f64,
    /// Step \[%\], in (0, 100], dividing `stop − start` into whole steps.
    pub step_pct: f64,
    /// The splits of `--quick` runs \[%\], each in [0, 100], at least one.
    pub quick_pct: Vec<f64>,
}

/// What a scenario writes (`[outputs]`; absent: the sweep, no time histories).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputsParams {
    /// Sweep rows (dynamic and steady state) for every split; for a vehicle with three or
    /// more axles, the two rows at `distribution_pct`.
    pub sweep: bool,
    /// 100 Hz time histories of the runs at `time_history_splits_pct` (for a vehicle with
    /// three or more axles, of the run at `distribution_pct`).
    pub time_history: bool,
    /// Splits \[%\] with a time history, each in [0, 100]: at least one when `time_history`
    /// is set for a two-axle vehicle; absent or empty for one with more axles.
    #[serde(default)]
    pub time_history_splits_pct: Vec<f64>,
    /// Recorded duration of a time history \[s\], in (0, t_end].
    pub time_history_duration_s: f64,
}

impl Default for OutputsParams {
    fn default() -> Self {
        Self {
            sweep: true,
            time_history: false,
            time_history_splits_pct: Vec::new(),
            time_history_duration_s: 15.0,
        }
    }
}

/// An optional CG override (`[cg]`, Fig. 12).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CgParams {
    /// CG → front axle `a` \[m\].
    pub cg_to_front_axle_m: f64,
    /// CG → rear axle `b` \[m\].
    pub cg_to_rear_axle_m: f64,
}

/// A scenario file as written (`data/scenarios/*.toml`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioParams {
    /// One line on what the scenario is.
    pub description: String,
    /// Soil file stems (`data/soils/<stem>.toml`); sand scenarios list both readings.
    pub soils: Vec<String>,
    /// Tire file stem (`data/tires/<stem>.toml`).
    pub tire: String,
    /// Vehicle file stem (`data/vehicles/<stem>.toml`).
    pub vehicle: String,
    /// Cruise-control set speed `V_set` \[km/h\].
    pub target_speed_kmh: f64,
    /// Initial speed `V_0` \[km/h\] (V-13: `V_set − 5`).
    pub initial_speed_kmh: f64,
    /// Grade `tan α` [-] (0.10 = 10 % incline).
    pub grade: f64,
    /// Inflation pressure `p_i` \[kPa\] (tire model and tire stiffness).
    pub inflation_kpa: f64,
    /// Integration step `dt` \[s\] (V-12.1: 0.002 for the shipped scenarios).
    pub dt_s: f64,
    /// End time `t_end` \[s\] (V-12.3: 40).
    pub t_end_s: f64,
    /// The torque splits of a two-axle vehicle (required for one; absent for a vehicle with
    /// three or more axles, which takes `distribution_pct`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub splits: Option<SplitsParams>,
    /// The torque distribution over the axles \[%\], front to back, each in [0, 100],
    /// summing to 100: required for a vehicle with three or more axles, absent for a
    /// two-axle one (which sweeps `[splits]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distribution_pct: Option<Vec<f64>>,
    /// The outputs of `run` (absent: the sweep only). For a vehicle with three or more axles
    /// `sweep` is the run to its outcome and the steady state at `distribution_pct`, and the
    /// time history runs at `distribution_pct` (`time_history_splits_pct` stays empty).
    #[serde(default)]
    pub outputs: OutputsParams,
    /// CG override; absent = the vehicle file's CG.
    #[serde(default)]
    pub cg: Option<CgParams>,
}

/// A loaded vehicle file.
#[derive(Debug, Clone)]
pub struct VehicleFile {
    /// The file stem (`suv_table4`).
    pub name: String,
    /// The file it was read from.
    pub path: PathBuf,
    /// The parameters as read.
    pub params: VehicleParams,
}

/// A loaded, validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file stem (`fig10`), the `scenario` column of the tables.
    pub name: String,
    /// The file it was read from.
    pub path: PathBuf,
    /// The parameters as read.
    pub params: ScenarioParams,
    /// The vehicle file.
    pub vehicle: VehicleFile,
    /// The validated chassis, with the scenario's CG override applied.
    pub chassis: Chassis,
    /// The tire file.
    pub tire: TireFile,
    /// The soil files named by the scenario.
    pub soil_paths: Vec<PathBuf>,
    /// The validated `[splits]` grid (a command line may replace it, `--split`); for a
    /// vehicle with three or more axles, which has no splits, the default 0–100 % by 5 %.
    pub split_grid: SplitGrid,
    /// The validated `distribution_pct` of a vehicle with three or more axles.
    pub distribution: Option<Distribution>,
}

impl Scenario {
    /// The splits \[%\] of the grid (`Full`: start..=stop by step; `Quick`: `quick_pct`), in
    /// increasing order without duplicates.
    pub fn splits(&self, grid: Grid) -> Vec<f64> {
        let mut v: Vec<f64> = match grid {
            Grid::Full => self.split_grid.splits(),
            Grid::Quick => self
                .params
                .splits
                .as_ref()
                .map_or_else(Vec::new, |s| s.quick_pct.clone()),
        };
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        v
    }

    /// The run settings as written (`split_rear_pct` 50 %; a case sets its own per split).
    pub fn run_params(&self) -> RunParams {
        let p = &self.params;
        RunParams {
            split_rear_pct: 50.0,
            target_speed_kmh: p.target_speed_kmh,
            initial_speed_kmh: p.initial_speed_kmh,
            grade: p.grade,
            inflation_kpa: p.inflation_kpa,
            dt_s: p.dt_s,
            t_end_s: p.t_end_s,
        }
    }

    /// The engine's case of this scenario on `soil` (named as the scenario names it): its
    /// chassis, run settings, the splits of `grid`, the time-history splits when
    /// `outputs.time_history` is set, and the tabulated contact of its tire on the soil from
    /// `cache` (built on first use).
    pub fn case(
        &self,
        soil: &Soil,
        cache: &ContactCache,
        grid: Grid,
    ) -> Result<VehicleCase, EngineError> {
        let o = &self.params.outputs;
        Ok(VehicleCase {
            scenario: self.name.clone(),
            soil: soil.name.clone(),
            chassis: self.chassis.clone(),
            run: self.run_params(),
            contact: cache.get(soil, &self.tire, self.inflation_pa())?,
            splits_pct: self.splits(grid),
            trace_splits_pct: if o.time_history {
                o.time_history_splits_pct.clone()
            } else {
                Vec::new()
            },
            trace_duration_s: o.time_history_duration_s,
        })
    }

    /// The engine's case of a vehicle with three or more axles on `soil`: the scenario's
    /// chassis, run settings and distribution, and the tabulated contact of its tire on the
    /// soil from `cache`. `None` for a two-axle vehicle (which runs [`Self::case`]).
    pub fn axles_case(
        &self,
        soil: &Soil,
        cache: &ContactCache,
    ) -> Result<Option<AxlesCase>, EngineError> {
        let Some(distribution) = self.distribution else {
            return Ok(None);
        };
        Ok(Some(AxlesCase {
            scenario: self.name.clone(),
            soil: soil.name.clone(),
            chassis: self.chassis.clone(),
            run: self.run_params(),
            distribution,
            contact: cache.get(soil, &self.tire, self.inflation_pa())?,
            trace_duration_s: self.params.outputs.time_history_duration_s,
        }))
    }

    /// The validated run settings at split `split_rear_pct` \[%\].
    pub fn run_config(&self, split_rear_pct: f64) -> Result<RunConfig, ScenarioError> {
        RunConfig::try_from(RunParams {
            split_rear_pct,
            ..self.run_params()
        })
        .map_err(|source| ScenarioError::Vehicle {
            path: self.path.clone(),
            line: None,
            source,
        })
    }

    /// Inflation pressure `p_i` \[Pa\].
    pub fn inflation_pa(&self) -> f64 {
        self.params.inflation_kpa * 1e3
    }
}

/// The line of a chassis error: its field (dotted for a table: `cruise_control.kp_…`), or
/// its key in the `axle`-th `[[axle]]` table (1-based) or that table, or for an error of the
/// axles as a whole (their count, their balance) the first `[[axle]]` table.
fn chassis_error_line(doc: &Doc<'_>, error: &vehicle::ChassisError) -> Option<usize> {
    if let Some(field) = error.field() {
        return doc.field_line(&[], field);
    }
    let vehicle::ChassisError::Axles(e) = error else {
        return None;
    };
    match e.axle_field() {
        Some((axle, key)) => doc.nearest_line(&[
            Step::Key("axle"),
            Step::Index(axle.checked_sub(1)?),
            Step::Key(key),
        ]),
        None => doc.line(&[Step::Key("axle")]),
    }
}

/// Loads and validates a vehicle file (`data/vehicles/*.toml`).
pub fn load_vehicle(path: &Path) -> Result<(VehicleFile, Chassis), ScenarioError> {
    let text = read(path)?;
    let name = stem(path)?;
    let doc = Doc::parse(path, &text)?;
    let params: VehicleParams = doc.deserialize()?;
    let chassis = Chassis::try_from(params.clone()).map_err(|source| ScenarioError::Chassis {
        path: path.to_owned(),
        line: chassis_error_line(&doc, &source),
        source,
    })?;
    Ok((
        VehicleFile {
            name,
            path: path.to_owned(),
            params,
        },
        chassis,
    ))
}

/// Where the files a scenario or a map names are found: beside the file first, in the
/// `soils/`, `tires/` and `vehicles/` folders next to the folder that holds it (`scenarios/`
/// or `maps/`), so that a user crate ships its own files with its scenarios and maps; then
/// in the data directory.
pub(crate) struct Resolver<'a> {
    own_root: Option<&'a Path>,
    data_dir: &'a Path,
}

impl<'a> Resolver<'a> {
    /// The resolver of the file `path`, which lives in a folder named `folder` for its own
    /// files to be found beside it, with `data_dir` behind.
    pub(crate) fn new(path: &'a Path, folder: &str, data_dir: &'a Path) -> Self {
        let own_root = path
            .parent()
            .filter(|p| p.file_name().is_some_and(|n| n == folder))
            .and_then(Path::parent);
        Self { own_root, data_dir }
    }

    /// The file `<kind>/<stem>.toml` (`kind`: `soils`, `tires`, `vehicles`): beside, else in
    /// the data directory; `Err` with the data directory's path when neither exists.
    pub(crate) fn find(&self, kind: &str, stem: &str) -> Result<PathBuf, PathBuf> {
        let file = format!("{stem}.toml");
        match self.own_root.map(|root| root.join(kind).join(&file)) {
            Some(own) if own.is_file() => Ok(own),
            _ => {
                let p = self.data_dir.join(kind).join(&file);
                if p.is_file() { Ok(p) } else { Err(p) }
            }
        }
    }
}

struct Checker<'a> {
    doc: &'a Doc<'a>,
}

impl Checker<'_> {
    /// `value` (of the field `key` of `table`, or of its element `index`) must be finite
    /// and `ok`.
    fn range(
        &self,
        table: Option<&str>,
        (key, index): (&str, Option<usize>),
        value: f64,
        range: &str,
        ok: bool,
    ) -> Result<(), ScenarioError> {
        if value.is_finite() && ok {
            return Ok(());
        }
        let mut steps: Vec<Step<'_>> = table.map(Step::Key).into_iter().collect();
        steps.push(Step::Key(key));
        steps.extend(index.map(Step::Index));
        Err(ScenarioError::OutOfRange {
            path: self.doc.path().to_owned(),
            line: self.doc.nearest_line(&steps),
            field: table.map_or_else(|| key.to_owned(), |t| format!("{t}.{key}")),
            value,
            range: range.to_owned(),
        })
    }

    /// The file the field `field` (its element `index`) names, found by `resolver`.
    fn file(
        &self,
        resolver: &Resolver<'_>,
        (field, index): (&'static str, Option<usize>),
        stem: &str,
    ) -> Result<PathBuf, ScenarioError> {
        let mut steps = vec![Step::Key(field)];
        steps.extend(index.map(Step::Index));
        resolver
            .find(field_folder(field), stem)
            .map_err(|missing| ScenarioError::MissingFile {
                path: self.doc.path().to_owned(),
                line: self.doc.nearest_line(&steps),
                field,
                missing,
            })
    }
}

/// The folder of the files a field names (`soils` → `soils/`, `tire` → `tires/`, ...).
fn field_folder(field: &str) -> &'static str {
    match field {
        "soils" => "soils",
        "tire" => "tires",
        _ => "vehicles",
    }
}

/// The path of scenario `name` in the data directory `data_dir`.
pub fn scenario_path(data_dir: &Path, name: &str) -> PathBuf {
    data_dir.join("scenarios").join(format!("{name}.toml"))
}

/// Loads and validates the scenario file `path` with the built-in kinds
/// ([`load_scenario_with`] and [`Registry::builtin`]).
pub fn load_scenario(path: &Path, data_dir: &Path) -> Result<Scenario, ScenarioError> {
    load_scenario_with(path, data_dir, &Registry::builtin())
}

/// Loads and validates the scenario file `path`, with the vehicle, tire and soil files it
/// names from the data directory `data_dir` (`soils/`, `tires/`, `vehicles/`); a file in the
/// `soils/`, `tires/` or `vehicles/` folder beside the scenario's `scenarios/` folder takes
/// precedence (a map resolves its files the same way). The tire file is loaded through
/// `registry` (the soils are loaded by the run that uses them, through the same registry).
pub fn load_scenario_with(
    path: &Path,
    data_dir: &Path,
    registry: &Registry,
) -> Result<Scenario, ScenarioError> {
    let text = read(path)?;
    let name = stem(path)?;
    let doc = Doc::parse(path, &text)?;
    let params: ScenarioParams = doc.deserialize()?;
    let c = Checker { doc: &doc };
    let pct = "[0, 100] %";
    // A vehicle with three or more axles has no splits: the default grid, checked below.
    let default_splits = SplitsParams {
        start_pct: 0.0,
        stop_pct: 100.0,
        step_pct: 5.0,
        quick_pct: vec![50.0],
    };
    let s = params.splits.as_ref().unwrap_or(&default_splits);
    let sp = Some("splits");
    let split_grid = SplitGrid::new(s.start_pct, s.stop_pct, s.step_pct).map_err(|e| {
        ScenarioError::OutOfRange {
            path: path.to_owned(),
            line: doc.nearest_line(&[Step::Key("splits"), Step::Key(e.field)]),
            field: format!("splits.{}", e.field),
            value: e.value,
            range: e.range.to_owned(),
        }
    })?;
    c.range(
        sp,
        ("quick_pct", None),
        s.quick_pct.len() as f64,
        "at least one split",
        !s.quick_pct.is_empty(),
    )?;
    for (i, &q) in s.quick_pct.iter().enumerate() {
        c.range(
            sp,
            ("quick_pct", Some(i)),
            q,
            pct,
            (0.0..=100.0).contains(&q),
        )?;
    }
    let o = &params.outputs;
    let op = Some("outputs");
    for (i, &q) in o.time_history_splits_pct.iter().enumerate() {
        c.range(
            op,
            ("time_history_splits_pct", Some(i)),
            q,
            pct,
            (0.0..=100.0).contains(&q),
        )?;
    }
    c.range(
        op,
        ("time_history_duration_s", None),
        o.time_history_duration_s,
        "(0, t_end_s] s",
        o.time_history_duration_s > 0.0 && o.time_history_duration_s <= params.t_end_s,
    )?;
    c.range(
        None,
        ("soils", None),
        params.soils.len() as f64,
        "at least one soil",
        !params.soils.is_empty(),
    )?;
    let files = Resolver::new(path, "scenarios", data_dir);
    let soil_paths = params
        .soils
        .iter()
        .enumerate()
        .map(|(i, s)| c.file(&files, ("soils", Some(i)), s))
        .collect::<Result<Vec<_>, _>>()?;
    let tire_path = c.file(&files, ("tire", None), &params.tire)?;
    let vehicle_path = c.file(&files, ("vehicle", None), &params.vehicle)?;
    // The run settings, validated by the vehicle model (the split is checked above).
    let run = RunParams {
        split_rear_pct: 50.0,
        target_speed_kmh: params.target_speed_kmh,
        initial_speed_kmh: params.initial_speed_kmh,
        grade: params.grade,
        inflation_kpa: params.inflation_kpa,
        dt_s: params.dt_s,
        t_end_s: params.t_end_s,
    };
    RunConfig::try_from(run).map_err(|source| ScenarioError::Vehicle {
        path: path.to_owned(),
        line: doc.line(&[Step::Key(source.field())]),
        source,
    })?;
    let tire = registry.load_tire(&tire_path)?;
    let (vehicle, nominal) = load_vehicle(&vehicle_path)?;
    let chassis = match &params.cg {
        None => nominal,
        Some(cg) => {
            let line = |field: Option<&str>| {
                field
                    .and_then(|f| doc.line(&[Step::Key("cg"), Step::Key(f)]))
                    .or_else(|| doc.line(&[Step::Key("cg"), Step::Key("cg_to_front_axle_m")]))
            };
            if !vehicle.params.axles.is_empty() {
                let source = vehicle::ChassisError::Axles(vehicle::AxleError::Layout(
                    "the scenario's [cg] table moves the CG of a two-axle vehicle file; a \
                     vehicle with [[axle]] tables gives its axle positions from the CG instead",
                ));
                return Err(ScenarioError::Chassis {
                    path: path.to_owned(),
                    line: line(None),
                    source,
                });
            }
            let mut p = vehicle.params.clone();
            p.cg_to_front_axle_m = Some(cg.cg_to_front_axle_m);
            p.cg_to_rear_axle_m = Some(cg.cg_to_rear_axle_m);
            Chassis::try_from(p).map_err(|source| ScenarioError::Chassis {
                path: path.to_owned(),
                line: line(source.field()),
                source,
            })?
        }
    };
    let distribution = axle_layout(&doc, &params, &chassis)?;
    Ok(Scenario {
        name,
        path: path.to_owned(),
        params,
        vehicle,
        chassis,
        tire,
        soil_paths,
        split_grid,
        distribution,
    })
}

/// `[splits]` for a two-axle vehicle, `distribution_pct` for more: the validated
/// distribution, or a named error with the file and line.
fn axle_layout(
    doc: &Doc<'_>,
    params: &ScenarioParams,
    chassis: &Chassis,
) -> Result<Option<Distribution>, ScenarioError> {
    let path = doc.path();
    let axles = chassis.axle_count();
    // The line of the key (a `[splits]` table: its header), or of an axle's entry.
    let err_at = |key: &str, entry: Option<usize>, value: f64, range: String| {
        let mut steps = vec![Step::Key(key)];
        steps.extend(entry.map(Step::Index));
        ScenarioError::OutOfRange {
            path: path.to_owned(),
            line: doc.nearest_line(&steps),
            field: key.to_owned(),
            value,
            range,
        }
    };
    let err = |key: &str, value: f64, range: String| err_at(key, None, value, range);
    match (&params.distribution_pct, axles) {
        (None, 2) if params.splits.is_none() => Err(err(
            "splits",
            2.0,
            "a [splits] table for a two-axle vehicle".into(),
        )),
        (None, 2) => {
            let o = &params.outputs;
            if o.time_history && o.time_history_splits_pct.is_empty() {
                return Err(ScenarioError::OutOfRange {
                    path: path.to_owned(),
                    line: doc.nearest_line(&[Step::Key("outputs"), Step::Key("time_history")]),
                    field: "outputs.time_history_splits_pct".into(),
                    value: 0.0,
                    range: "at least one split when time_history = true".into(),
                });
            }
            Ok(None)
        }
        (Some(pct), 2) => Err(err(
            "distribution_pct",
            pct.len() as f64,
            "absent for a two-axle vehicle, whose torque split is swept over [splits]".into(),
        )),
        (None, n) => Err(err(
            "distribution_pct",
            n as f64,
            format!(
                "one entry per axle, front to back, summing to 100 %, for this {n}-axle vehicle"
            ),
        )),
        (Some(pct), n) => {
            if params.splits.is_some() {
                return Err(err(
                    "splits",
                    n as f64,
                    format!(
                        "absent for this {n}-axle vehicle, whose drive torque is split by \
                         distribution_pct"
                    ),
                ));
            }
            let histories = &params.outputs.time_history_splits_pct;
            if !histories.is_empty() {
                return Err(ScenarioError::OutOfRange {
                    path: path.to_owned(),
                    line: doc.line(&[Step::Key("outputs"), Step::Key("time_history_splits_pct")]),
                    field: "outputs.time_history_splits_pct".into(),
                    value: histories.len() as f64,
                    range: format!(
                        "absent (or empty) for this {n}-axle vehicle, whose time history runs \
                         at distribution_pct"
                    ),
                });
            }
            Distribution::from_pct(pct, n)
                .map(Some)
                .map_err(|e| match e {
                    DistributionError::Sum { sum } => {
                        err("distribution_pct", sum, "entries summing to 100 %".into())
                    }
                    DistributionError::Entry { axle, value } => err_at(
                        "distribution_pct",
                        axle.checked_sub(1),
                        value,
                        format!("[0, 100] % for each axle (axle {axle})"),
                    ),
                    DistributionError::Length { entries, axles } => err(
                        "distribution_pct",
                        entries as f64,
                        format!("one entry per axle: {axles} entries"),
                    ),
                })
        }
    }
}
