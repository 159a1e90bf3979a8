//! The example's two studies, as the binary runs them and the tests call them:
//! * a single-wheel slip sweep of the rigid P265/70 R17 wheel at one load on the layered
//!   soil and, for comparison, on its soft layer alone (first pass on virgin soil and a
//!   second pass over the rut of a first pass at the same slip);
//! * a torque-split sweep of the SUV of Table 4 with the direct steady-state solver
//!   ([`vehicle::steady_state`]) and the minimum-power split ([`vehicle::optimal_split`]).
//!
//! Both are written with [`experiments::table::Table`] (atomic Parquet, unit metadata).

use std::path::{Path, PathBuf};

use experiments::table::{Table, TableError};
use terrain::{PassHistory, SoilModel};
use tire::{ContactError, ContactQuery, ContactSolution, DirectContact, RigidWheel, TireModel};
use vehicle::{
    Chassis, OptimalSplit, RunConfig, RunParams, SplitSearch, SteadyError, SteadyState,
    VehicleParams, optimal_split, steady_state,
};

use crate::file::{LoadError, LoadedSoil, load_soil};

/// File name of the wheel slip-sweep table in the output directory.
pub const WHEEL_TABLE: &str = "layered_wheel.parquet";
/// File name of the torque-split table in the output directory.
pub const SPLIT_TABLE: &str = "layered_split.parquet";

/// `case` of first-pass rows (virgin soil).
pub const FIRST_PASS: &str = "first_pass";
/// `case` of second-pass rows (one earlier pass at the same slip).
pub const SECOND_PASS: &str = "second_pass";

/// Suffix of the `soil` name of the homogeneous comparison (the soft layer alone).
pub const SOFT_ONLY_SUFFIX: &str = "/soft_layer_only";

/// The workspace's shared `data/` directory (tires, vehicles, soils).
pub fn workspace_data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data")
}

/// This example's `data/` directory (the layered-soil files).
pub fn example_data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

/// What to run and where to write it.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Layered-soil file.
    pub soil_file: PathBuf,
    /// Tire file (its `[rigid]` table builds the rigid wheel).
    pub tire_file: PathBuf,
    /// Vehicle file ([`vehicle::VehicleParams`]).
    pub vehicle_file: PathBuf,
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Vertical wheel load of the slip sweep `F_z` \[N\].
    pub load_n: f64,
    /// Slips of the wheel sweep \[-\], solved in this order.
    pub slips: Vec<f64>,
    /// Vehicle set speed \[km/h\] (flat ground).
    pub speed_kmh: f64,
    /// Step of the split sweep over 0..=100 % rear \[%\].
    pub split_step_pct: f64,
}

impl RunOptions {
    /// The example's study: `data/sand_over_hardpan.toml`, the P265/70 R17 rigid wheel at
    /// 7 kN over slips 0, 0.05, …, 0.8, the SUV of Table 4 at 25 km/h on flat ground with
    /// splits 0, 10, …, 100 % rear, written to `out_dir`.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            soil_file: example_data_dir().join("sand_over_hardpan.toml"),
            tire_file: workspace_data_dir().join("tires/p265_70r17.toml"),
            vehicle_file: workspace_data_dir().join("vehicles/suv_table4.toml"),
            out_dir: out_dir.into(),
            load_n: 7000.0,
            slips: (0..=16).map(|i| f64::from(i) * 5.0 / 100.0).collect(),
            speed_kmh: 25.0,
            split_step_pct: 10.0,
        }
    }
}

/// Why the example could not run. Per-point failures (a buried wheel, an infeasible split)
/// are not errors: they are rows with a `status`.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The layered-soil file.
    #[error(transparent)]
    Soil(#[from] LoadError),
    /// The tire file.
    #[error(transparent)]
    Tire(#[from] experiments::params::ParamsError),
    /// The tire file's rigid-wheel parameters.
    #[error("tire: {0}")]
    Wheel(terrain::ParamError),
    /// The vehicle file could not be read or parsed.
    #[error("{}: {message}", path.display())]
    VehicleFile {
        /// The file.
        path: PathBuf,
        /// What went wrong (I/O or TOML error, naming the key and line).
        message: String,
    },
    /// A vehicle or run parameter out of range.
    #[error("vehicle: {0}")]
    Vehicle(#[from] vehicle::ParamError),
    /// Writing a table failed.
    #[error(transparent)]
    Table(#[from] TableError),
    /// The output directory could not be created.
    #[error("{}: cannot create the output directory: {source}", path.display())]
    OutDir {
        /// The directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// One point of the wheel sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelRow {
    /// Soil name (the file stem; with [`SOFT_ONLY_SUFFIX`] for the homogeneous soft layer).
    pub soil: String,
    /// [`FIRST_PASS`] or [`SECOND_PASS`].
    pub case: &'static str,
    /// Hardpan depth \[m\] (`None` for the homogeneous soft layer).
    pub hardpan_depth_m: Option<f64>,
    /// Vertical load \[N\].
    pub load_n: f64,
    /// Slip \[-\].
    pub slip: f64,
    /// The contact solution, or why there is none.
    pub result: Result<ContactSolution, ContactError>,
}

/// One row of the split table: a grid split, or the refined optimum of a soil.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitRow {
    /// Soil name, as in [`WheelRow::soil`].
    pub soil: String,
    /// `grid` for the sweep, `optimum` for the golden-section minimum of
    /// [`vehicle::optimal_split`].
    pub case: &'static str,
    /// Rear-axle share of the drive torque \[%\].
    pub split_rear_pct: f64,
    /// The steady state, or why there is none.
    pub result: Result<SteadyState, SteadyError>,
}

/// What a run wrote and computed.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// The wheel slip-sweep table.
    pub wheel_table: PathBuf,
    /// The torque-split table.
    pub split_table: PathBuf,
    /// The wheel sweep rows, in table order.
    pub wheel_rows: Vec<WheelRow>,
    /// The split rows, in table order.
    pub split_rows: Vec<SplitRow>,
    /// Per soil, the optimal split or why there is none.
    pub optima: Vec<(String, Result<OptimalSplit, SteadyError>)>,
}

/// Solves `load_n` at each of `slips` in order, each point warm-started from the previous
/// solution (the warm start changes only the cost, never the root), over the soil history
/// `history(slip)`.
pub fn wheel_sweep(
    tire: &dyn TireModel,
    soil: &dyn SoilModel,
    load_n: f64,
    slips: &[f64],
    history: impl Fn(f64) -> PassHistory,
) -> Vec<Result<ContactSolution, ContactError>> {
    let mut warm = None;
    slips
        .iter()
        .map(|&slip| {
            let q = ContactQuery::new(load_n, slip).with_history(history(slip));
            let solved = tire.solve(soil, &q, warm);
            warm = solved.as_ref().ok().map(ContactSolution::warm_start);
            solved
        })
        .collect()
}

/// The steady state of every split `0, step, 2 step, …, 100 %` rear of `run` (its own split
/// is ignored), by [`vehicle::steady_state`].
pub fn split_sweep(
    chassis: &Chassis,
    run: &RunConfig,
    tire: &dyn TireModel,
    soil: &dyn SoilModel,
    step_pct: f64,
) -> Vec<(f64, Result<SteadyState, SteadyError>)> {
    split_grid(step_pct)
        .into_iter()
        .map(|pct| {
            let cfg = RunConfig {
                split_rear: pct / 100.0,
                ..*run
            };
            (
                pct,
                steady_state(chassis, &cfg, &DirectContact::new(tire, soil)),
            )
        })
        .collect()
}

/// `0, step, …, 100` \[%\], each computed from its index (no drift), 100 always included.
/// Empty for a step outside (0, 100].
pub fn split_grid(step_pct: f64) -> Vec<f64> {
    if !(step_pct.is_finite() && step_pct > 0.0 && step_pct <= 100.0) {
        return Vec::new();
    }
    // Truncation is intended: the number of whole steps that fit in 100 %.
    let n = (100.0 / step_pct + 1e-9).floor() as u32;
    let mut grid: Vec<f64> = (0..=n).map(|k| f64::from(k) * step_pct).collect();
    if grid.last().is_some_and(|&p| p < 100.0 - 1e-9) {
        grid.push(100.0);
    }
    grid
}

/// Loads a vehicle file into a validated [`Chassis`].
pub fn load_chassis(path: &Path) -> Result<Chassis, RunError> {
    let bad = |message: String| RunError::VehicleFile {
        path: path.to_owned(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
    let params: VehicleParams = toml::from_str(&text).map_err(|e| bad(e.to_string()))?;
    Ok(Chassis::try_from(params)?)
}

/// Runs both studies and writes their tables to `opts.out_dir`.
pub fn run(opts: &RunOptions) -> Result<RunSummary, RunError> {
    let soil = load_soil(&opts.soil_file)?;
    let tire_file = experiments::params::load_tire(&opts.tire_file)?;
    let wheel = RigidWheel::from_params(&tire_file.params).map_err(RunError::Wheel)?;
    let chassis = load_chassis(&opts.vehicle_file)?;
    let run_cfg = RunConfig::try_from(RunParams {
        split_rear_pct: 50.0,
        target_speed_kmh: opts.speed_kmh,
        // Not used by the steady state; V-13's V_set - 5 keeps the parameters valid.
        initial_speed_kmh: (opts.speed_kmh - 5.0).max(0.0),
        grade: 0.0,
        inflation_kpa: tire_file.params.inflation_kpa,
        dt_s: 1e-3,
        t_end_s: 40.0,
    })?;
    std::fs::create_dir_all(&opts.out_dir).map_err(|source| RunError::OutDir {
        path: opts.out_dir.clone(),
        source,
    })?;

    let soils = soil_pair(&soil);
    let wheel_rows = wheel_rows(&wheel, &soils, opts);
    let (split_rows, optima) = split_rows(&chassis, &run_cfg, &wheel, &soils, opts);

    let metadata = metadata(&soil, &tire_file.path, opts);
    let wheel_table = opts.out_dir.join(WHEEL_TABLE);
    wheel_to_table(&wheel_rows).write_parquet(&wheel_table, &metadata)?;
    let split_table = opts.out_dir.join(SPLIT_TABLE);
    split_to_table(&split_rows).write_parquet(&split_table, &metadata)?;
    Ok(RunSummary {
        wheel_table,
        split_table,
        wheel_rows,
        split_rows,
        optima,
    })
}

/// One soil of the comparison.
struct SoilCase<'a> {
    name: String,
    hardpan_depth_m: Option<f64>,
    model: &'a dyn SoilModel,
}

/// The layered soil and its soft layer alone.
fn soil_pair(soil: &LoadedSoil) -> [SoilCase<'_>; 2] {
    [
        SoilCase {
            name: soil.name.clone(),
            hardpan_depth_m: Some(soil.layered.inner().hardpan_depth_m()),
            model: &soil.layered,
        },
        SoilCase {
            name: format!("{}{SOFT_ONLY_SUFFIX}", soil.name),
            hardpan_depth_m: None,
            model: &soil.homogeneous,
        },
    ]
}

/// The pass history of a point at a given slip.
type HistoryAt = fn(f64) -> PassHistory;

fn wheel_rows(wheel: &RigidWheel, soils: &[SoilCase<'_>], opts: &RunOptions) -> Vec<WheelRow> {
    let mut rows = Vec::new();
    for soil in soils {
        let cases: [(&'static str, HistoryAt); 2] = [
            (FIRST_PASS, |_| PassHistory::VIRGIN),
            (SECOND_PASS, |s| PassHistory::new(1, s)),
        ];
        for (case, history) in cases {
            let solved = wheel_sweep(wheel, soil.model, opts.load_n, &opts.slips, history);
            rows.extend(
                opts.slips
                    .iter()
                    .zip(solved)
                    .map(|(&slip, result)| WheelRow {
                        soil: soil.name.clone(),
                        case,
                        hardpan_depth_m: soil.hardpan_depth_m,
                        load_n: opts.load_n,
                        slip,
                        result,
                    }),
            );
        }
    }
    rows
}

type Optima = Vec<(String, Result<OptimalSplit, SteadyError>)>;

fn split_rows(
    chassis: &Chassis,
    run: &RunConfig,
    wheel: &RigidWheel,
    soils: &[SoilCase<'_>],
    opts: &RunOptions,
) -> (Vec<SplitRow>, Optima) {
    let mut rows = Vec::new();
    let mut optima = Vec::new();
    let search = SplitSearch {
        step_pct: opts.split_step_pct,
        ..SplitSearch::default()
    };
    for soil in soils {
        for (pct, result) in split_sweep(chassis, run, wheel, soil.model, opts.split_step_pct) {
            rows.push(SplitRow {
                soil: soil.name.clone(),
                case: "grid",
                split_rear_pct: pct,
                result,
            });
        }
        let best = optimal_split(
            chassis,
            run,
            &DirectContact::new(wheel, soil.model),
            &search,
        );
        rows.push(SplitRow {
            soil: soil.name.clone(),
            case: "optimum",
            split_rear_pct: best.as_ref().map_or(f64::NAN, |b| b.split_rear_pct),
            result: best.as_ref().map(|b| b.optimum).map_err(Clone::clone),
        });
        optima.push((soil.name.clone(), best));
    }
    (rows, optima)
}

fn metadata(soil: &LoadedSoil, tire_file: &Path, opts: &RunOptions) -> Vec<(String, String)> {
    vec![
        (
            "crate".to_owned(),
            format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
        ),
        ("soil_file".to_owned(), soil.path.display().to_string()),
        ("tire_file".to_owned(), tire_file.display().to_string()),
        (
            "vehicle_file".to_owned(),
            opts.vehicle_file.display().to_string(),
        ),
        ("soil_params".to_owned(), format!("{:?}", soil.file)),
        ("speed_kmh".to_owned(), opts.speed_kmh.to_string()),
    ]
}

/// The wheel sweep as a table: `soil`, `case`, `hardpan_depth_m`, `load_n`, `slip`,
/// `drawbar_pull_n`, `torque_nm`, `sinkage_m`, `tractive_efficiency`, `status` (failed
/// points are null with the error kind as status).
pub fn wheel_to_table(rows: &[WheelRow]) -> Table {
    let ok = |f: fn(&ContactSolution) -> Option<f64>| -> Vec<Option<f64>> {
        rows.iter()
            .map(|r| r.result.as_ref().ok().and_then(f))
            .collect()
    };
    Table::new()
        .str("soil", rows.iter().map(|r| r.soil.clone()).collect())
        .str("case", rows.iter().map(|r| r.case.to_owned()).collect())
        .f64(
            "hardpan_depth_m",
            "m",
            rows.iter().map(|r| r.hardpan_depth_m).collect(),
        )
        .f64_all("load_n", "N", rows.iter().map(|r| r.load_n).collect())
        .f64_all("slip", "-", rows.iter().map(|r| r.slip).collect())
        .f64("drawbar_pull_n", "N", ok(|s| Some(s.drawbar_pull_n)))
        .f64("torque_nm", "N*m", ok(|s| Some(s.torque_nm)))
        .f64("sinkage_m", "m", ok(|s| Some(s.sinkage_m)))
        .f64(
            "tractive_efficiency",
            "-",
            ok(|s| s.tractive_efficiency().filter(|e| e.is_finite())),
        )
        .str(
            "status",
            rows.iter()
                .map(|r| match &r.result {
                    Ok(_) => "ok".to_owned(),
                    Err(e) => e.kind().to_owned(),
                })
                .collect(),
        )
}

/// The split sweep as a table: `soil`, `case`, `split_rear_pct`, `power_kw`, `slip_front`,
/// `slip_rear`, `sinkage_front_m`, `sinkage_rear_m`, `torque_total_nm`, `status` (an
/// infeasible split is null with the outcome kind as status).
pub fn split_to_table(rows: &[SplitRow]) -> Table {
    let ok = |f: fn(&SteadyState) -> f64| -> Vec<Option<f64>> {
        rows.iter().map(|r| r.result.as_ref().ok().map(f)).collect()
    };
    Table::new()
        .str("soil", rows.iter().map(|r| r.soil.clone()).collect())
        .str("case", rows.iter().map(|r| r.case.to_owned()).collect())
        .f64(
            "split_rear_pct",
            "%",
            rows.iter()
                .map(|r| Some(r.split_rear_pct).filter(|p| p.is_finite()))
                .collect(),
        )
        .f64("power_kw", "kW", ok(|s| s.power_w / 1e3))
        .f64("slip_front", "-", ok(|s| s.front.slip))
        .f64("slip_rear", "-", ok(|s| s.rear.slip))
        .f64("sinkage_front_m", "m", ok(|s| s.front.sinkage_m))
        .f64("sinkage_rear_m", "m", ok(|s| s.rear.sinkage_m))
        .f64("torque_total_nm", "N*m", ok(|s| s.torque_total_nm))
        .str(
            "status",
            rows.iter()
                .map(|r| match &r.result {
                    Ok(_) => "ok".to_owned(),
                    Err(e) => e.kind().to_owned(),
                })
                .collect(),
        )
}
