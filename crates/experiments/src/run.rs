//! The `figures` pipeline: load parameters, compute the selected figures on a thread pool,
//! write a Parquet table (and/or an Arrow IPC file), a PNG and an SVG per figure and
//! `REPORT.md`.
//!
//! Also shared with the other commands of the `experiments` binary: the file metadata of a
//! table ([`table_metadata`], whose parameter hash covers every soil, tire, vehicle and
//! scenario file the table was computed from) and the removal of temporary files left by a
//! killed run ([`remove_stale_temps`]).

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use sha2::{Digest, Sha256};

use crate::figures::{Context, Figure, FigureError, FigureOutput, FigurePaths, Grid, registry};
use crate::params::{ParamsError, Soil, TireFile};
use crate::registry::Registry;
use crate::report::{FigureReport, render};
use crate::scenario::{Scenario, load_scenario, scenario_path};
use crate::table::{ColumnData, TableError, TableFormat, write_atomically};

/// The tire file every figure uses (`data/tires/<stem>.toml`).
pub const NOMINAL_TIRE: &str = "p265_70r17";

/// What to run.
#[derive(Debug, Clone)]
pub struct RunConfig {
    /// The soil kinds the soil files may name.
    pub registry: Registry,
    /// The data directory (holds `soils/` and `tires/`).
    pub data_dir: PathBuf,
    /// Where the outputs go (created if missing).
    pub out_dir: PathBuf,
    /// Figure ids to run; empty = all.
    pub only: Vec<String>,
    /// Coarse grids.
    pub quick: bool,
    /// Worker threads; `None` = rayon's default (the number of cores).
    pub jobs: Option<usize>,
    /// Show a progress bar on stderr (hidden anyway when stderr is not a terminal).
    pub progress: bool,
    /// Table file format(s).
    pub format: TableFormat,
}

impl RunConfig {
    /// The defaults: the workspace's `data/`, `target/figures`, all figures, full grids.
    pub fn new(data_dir: PathBuf, out_dir: PathBuf) -> Self {
        Self {
            registry: Registry::builtin(),
            data_dir,
            out_dir,
            only: Vec::new(),
            quick: false,
            jobs: None,
            progress: false,
            format: TableFormat::Parquet,
        }
    }
}

/// The workspace root (this crate lives in `crates/experiments`, known at compile time).
fn workspace_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .ancestors()
        .nth(2)
        .map_or_else(|| manifest.join("../.."), Path::to_path_buf)
}

/// The workspace's data directory.
pub fn default_data_dir() -> PathBuf {
    workspace_root().join("data")
}

/// The workspace's default output directory, `target/figures`.
pub fn default_out_dir() -> PathBuf {
    workspace_root().join("target").join("figures")
}

/// Why the pipeline failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// `--only` named a figure that does not exist.
    #[error("unknown figure `{id}`; available: {available}")]
    UnknownFigure {
        /// The requested id.
        id: String,
        /// The registry's ids.
        available: String,
    },
    /// A parameter file is invalid.
    #[error(transparent)]
    Params(#[from] ParamsError),
    /// A figure failed.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// The thread pool could not be built.
    #[error("cannot build a thread pool of {jobs} threads: {message}")]
    Pool {
        /// Requested threads.
        jobs: usize,
        /// rayon's message.
        message: String,
    },
    /// The output directory could not be created or a file not written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The report could not be written.
    #[error(transparent)]
    Table(#[from] TableError),
}

/// Files written by one figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureFiles {
    /// Figure id.
    pub id: String,
    /// Its files (`paths.parquet` exists only when the format includes Parquet).
    pub paths: FigurePaths,
    /// The table files written (`.parquet` and/or `.arrow`).
    pub tables: Vec<PathBuf>,
    /// Rows of its table.
    pub rows: usize,
    /// Report checks matching the paper / checks (information lines are not counted).
    pub matched: (usize, usize),
}

/// What a run wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunSummary {
    /// Per figure, in registry order.
    pub figures: Vec<FigureFiles>,
    /// `REPORT.md`.
    pub report: PathBuf,
}

/// The figures selected by `only` (all when empty), in registry order.
pub fn select(only: &[String]) -> Result<Vec<&'static dyn Figure>, RunError> {
    let all = registry();
    for id in only {
        if !all.iter().any(|f| f.id() == id) {
            return Err(RunError::UnknownFigure {
                id: id.clone(),
                available: all.iter().map(|f| f.id()).collect::<Vec<_>>().join(", "),
            });
        }
    }
    Ok(all
        .into_iter()
        .filter(|f| only.is_empty() || only.iter().any(|id| id == f.id()))
        .collect())
}

/// A path relative to the data directory's parent (`data/soils/dry_sand.toml`), so that the
/// metadata do not depend on where the checkout lives.
fn display_path(data_dir: &Path, p: &Path) -> String {
    let base = data_dir.parent().unwrap_or(data_dir);
    let data_name = data_dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    p.strip_prefix(data_dir)
        .map(|rel| format!("{data_name}/{}", rel.display()))
        .or_else(|_| p.strip_prefix(base).map(|rel| rel.display().to_string()))
        .unwrap_or_else(|_| p.display().to_string())
}

/// The parameter files a table was computed from: soils, tires and, for vehicle tables,
/// the scenarios with their vehicle files.
#[derive(Debug, Clone, Copy)]
pub struct TableInputs<'a> {
    /// The soils used.
    pub soils: &'a [&'a Soil],
    /// The tire files used.
    pub tires: &'a [&'a TireFile],
    /// The scenarios used (each with its vehicle file and CG override).
    pub scenarios: &'a [&'a Scenario],
}

/// File-level metadata of one table: crate version, `label` (e.g. `tractive.figure` = the
/// figure id), grid, every parameter file used and the SHA-256 of the resolved parameters
/// (canonical JSON of every soil, tire, scenario and vehicle used: changing any input that
/// determines the table changes the hash).
pub fn table_metadata(
    data_dir: &Path,
    label: (&str, &str),
    grid: Grid,
    inputs: &TableInputs<'_>,
) -> Vec<(String, String)> {
    let mut files: Vec<String> = Vec::new();
    let mut add = |p: &Path| {
        let p = display_path(data_dir, p);
        if !files.contains(&p) {
            files.push(p);
        }
    };
    inputs.soils.iter().for_each(|s| add(&s.path));
    inputs.tires.iter().for_each(|t| add(&t.path));
    for s in inputs.scenarios {
        add(&s.vehicle.path);
        add(&s.path);
    }
    let mut resolved = serde_json::json!({
        "soils": inputs.soils.iter()
            .map(|s| serde_json::json!({"name": s.name, "params": s.params}))
            .collect::<Vec<_>>(),
    });
    // One tire keeps the shape of the single-wheel tables' metadata (`tire`); the vehicle
    // tables list theirs (`tires`) next to the scenarios and vehicles.
    let tires: Vec<serde_json::Value> = inputs
        .tires
        .iter()
        .map(|t| serde_json::json!({"name": t.name, "params": t.params}))
        .collect();
    match tires.as_slice() {
        [one] => resolved["tire"] = one.clone(),
        _ => resolved["tires"] = serde_json::Value::from(tires),
    }
    if !inputs.scenarios.is_empty() {
        resolved["scenarios"] = inputs
            .scenarios
            .iter()
            .map(|s| {
                serde_json::json!({
                    "name": s.name,
                    "params": s.params,
                    "vehicle": {"name": s.vehicle.name, "params": s.vehicle.params},
                })
            })
            .collect();
    }
    let hash = Sha256::digest(resolved.to_string().as_bytes());
    let hex: String = hash.iter().map(|b| format!("{b:02x}")).collect();
    vec![
        ("tractive.crate".into(), env!("CARGO_PKG_NAME").into()),
        (
            "tractive.crate_version".into(),
            env!("CARGO_PKG_VERSION").into(),
        ),
        (label.0.to_owned(), label.1.to_owned()),
        ("tractive.grid".into(), grid.as_str().into()),
        (
            "tractive.parameter_files".into(),
            serde_json::Value::from(files).to_string(),
        ),
        ("tractive.parameters_sha256".into(), hex),
        ("tractive.resolved_parameters".into(), resolved.to_string()),
    ]
}

/// The scenario names of a vehicle table (its `scenario` column, sorted, without
/// duplicates); empty for the single-wheel tables.
fn table_scenarios(out: &FigureOutput) -> Vec<String> {
    let mut names = match out.table.column("scenario") {
        Some(ColumnData::Str(v)) => v.clone(),
        _ => Vec::new(),
    };
    names.sort();
    names.dedup();
    names
}

/// File-level metadata of one figure. The inputs are the soils the figure used and, for the
/// vehicle figures, every scenario of its table (reloaded: they loaded when the figure was
/// computed) with their vehicle and tire files; the single-wheel figures use the nominal
/// tire. (Scenarios a figure reads only for a `REPORT.md` comparison, such as fig14a's look
/// at fig11, do not enter its table and so not its hash.)
fn file_metadata(
    ctx: &Context,
    cfg: &RunConfig,
    id: &str,
    out: &FigureOutput,
) -> Result<Vec<(String, String)>, RunError> {
    let soils: Vec<&Soil> = ctx
        .soils
        .iter()
        .filter(|s| out.soils.contains(&s.name))
        .collect();
    let scenarios = table_scenarios(out)
        .iter()
        .map(|n| load_scenario(&scenario_path(&cfg.data_dir, n), &cfg.data_dir))
        .collect::<Result<Vec<_>, _>>()
        .map_err(FigureError::from)?;
    let scenario_refs: Vec<&Scenario> = scenarios.iter().collect();
    let mut tires: Vec<&TireFile> = Vec::new();
    if scenarios.is_empty() {
        tires.push(&ctx.tire);
    }
    for s in &scenarios {
        if !tires.iter().any(|t| t.path == s.tire.path) {
            tires.push(&s.tire);
        }
    }
    let inputs = TableInputs {
        soils: &soils,
        tires: &tires,
        scenarios: &scenario_refs,
    };
    Ok(table_metadata(
        &cfg.data_dir,
        ("tractive.figure", id),
        ctx.grid,
        &inputs,
    ))
}

/// The process id of a temporary file written by [`crate::table::temp_path`]
/// (`.tmp-<pid>-<name>`), if `name` is one.
pub fn temp_file_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix(".tmp-")?;
    let (pid, file) = rest.split_once('-')?;
    if file.is_empty() {
        return None;
    }
    pid.parse().ok()
}

/// Removes the temporary files (`.tmp-<pid>-*`) that a killed run left in `dir`: those whose
/// process no longer exists. Liveness is read from `/proc/<pid>`, so this only acts where
/// `/proc/self` exists (Linux); elsewhere, and for files of live processes (a concurrent run),
/// nothing is removed. Returns the removed paths, sorted. A missing `dir` has none.
pub fn remove_stale_temps(dir: &Path) -> Result<Vec<PathBuf>, RunError> {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() || !dir.is_dir() {
        return Ok(Vec::new());
    }
    let io = |source| RunError::Io {
        path: dir.to_owned(),
        source,
    };
    let mut removed = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let entry = entry.map_err(io)?;
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(temp_file_pid) else {
            continue;
        };
        if pid == std::process::id() || proc.join(pid.to_string()).exists() {
            continue;
        }
        let path = entry.path();
        match std::fs::remove_file(&path) {
            Ok(()) => removed.push(path),
            // Another run cleaned it up first.
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => return Err(RunError::Io { path, source }),
        }
    }
    removed.sort();
    Ok(removed)
}

/// Runs the pipeline. The outputs are byte-identical whatever `jobs` is.
pub fn run(cfg: &RunConfig) -> Result<RunSummary, RunError> {
    let figures = select(&cfg.only)?;
    remove_stale_temps(&cfg.out_dir)?;
    let soils = cfg.registry.load_soil_dir(&cfg.data_dir.join("soils"))?;
    let tire = cfg.registry.load_tire(
        &cfg.data_dir
            .join("tires")
            .join(format!("{NOMINAL_TIRE}.toml")),
    )?;
    let grid = if cfg.quick { Grid::Quick } else { Grid::Full };
    let mut ctx = Context::new(soils, tire, grid);
    ctx.data_dir = cfg.data_dir.clone();
    ctx.registry = cfg.registry.clone();
    if cfg.progress {
        let bar = ProgressBar::new(0);
        if let Ok(style) = ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} curves",
        ) {
            bar.set_style(style);
        }
        ctx.progress = bar;
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(j) = cfg.jobs {
        builder = builder.num_threads(j.max(1));
    }
    let pool = builder.build().map_err(|e| RunError::Pool {
        jobs: cfg.jobs.unwrap_or(0),
        message: e.to_string(),
    })?;
    let outputs: Vec<Result<FigureOutput, FigureError>> =
        pool.install(|| figures.par_iter().map(|f| f.compute(&ctx)).collect());
    ctx.progress.finish_and_clear();

    std::fs::create_dir_all(&cfg.out_dir).map_err(|source| RunError::Io {
        path: cfg.out_dir.clone(),
        source,
    })?;
    let mut written = Vec::new();
    let mut reports = Vec::new();
    for (fig, out) in figures.iter().zip(outputs) {
        let out = out?;
        let paths = FigurePaths::new(&cfg.out_dir, fig.id());
        let meta = file_metadata(&ctx, cfg, fig.id(), &out)?;
        let tables = out
            .table
            .write_as(&cfg.out_dir, fig.id(), cfg.format, &meta)
            .map_err(FigureError::from)?;
        crate::plot::render(&out.plot, &paths.png, &paths.svg).map_err(FigureError::from)?;
        let tally = crate::report::Tally::of(&out.checks);
        written.push(FigureFiles {
            id: fig.id().to_owned(),
            paths,
            tables,
            rows: out.table.n_rows(),
            matched: (tally.matched, tally.checks),
        });
        reports.push(FigureReport {
            id: fig.id().to_owned(),
            title: fig.title().to_owned(),
            checks: out.checks,
        });
    }
    let report = cfg.out_dir.join("REPORT.md");
    let header = vec![
        (
            "crate".to_owned(),
            format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
        ),
        ("grid".to_owned(), grid.as_str().to_owned()),
        (
            "tire".to_owned(),
            display_path(&cfg.data_dir, &ctx.tire.path),
        ),
    ];
    let text = render(&reports, &header);
    write_atomically(&report, |f| {
        use std::io::Write;
        f.write_all(text.as_bytes())
            .map_err(|source| TableError::Io {
                path: report.clone(),
                source,
            })
    })?;
    Ok(RunSummary {
        figures: written,
        report,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::load_soil;

    fn sha(meta: &[(String, String)]) -> String {
        meta.iter()
            .find(|(k, _)| k == "tractive.parameters_sha256")
            .map(|(_, v)| v.clone())
            .unwrap_or_default()
    }

    /// The parameter hash of a vehicle table changes with the scenario and the
    /// vehicle file, not only with the soils and the tire.
    #[test]
    fn hash_covers_scenario_and_vehicle() {
        let data = default_data_dir();
        let s = load_scenario(&scenario_path(&data, "fig10"), &data).expect("fig10");
        let soils: Vec<Soil> = s
            .soil_paths
            .iter()
            .map(|p| load_soil(p).expect("soil"))
            .collect();
        let soil_refs: Vec<&Soil> = soils.iter().collect();
        let meta = |s: &Scenario| {
            table_metadata(
                &data,
                ("tractive.figure", "fig10"),
                Grid::Quick,
                &TableInputs {
                    soils: &soil_refs,
                    tires: &[&s.tire],
                    scenarios: &[s],
                },
            )
        };
        let base = meta(&s);
        assert_eq!(sha(&base).len(), 64);
        assert_eq!(sha(&base), sha(&meta(&s.clone())));
        let mut grade = s.clone();
        grade.params.grade = 0.05;
        assert_ne!(sha(&base), sha(&meta(&grade)));
        let mut mass = s.clone();
        mass.vehicle.params.sprung_mass_kg += 1.0;
        assert_ne!(sha(&base), sha(&meta(&mass)));
        let files = base
            .iter()
            .find(|(k, _)| k == "tractive.parameter_files")
            .map(|(_, v)| v.clone())
            .unwrap_or_default();
        for f in [
            "data/scenarios/fig10.toml",
            "data/vehicles/suv_table4.toml",
            "data/tires/p265_70r17.toml",
            "data/soils/dry_sand.toml",
        ] {
            assert!(files.contains(f), "{f} not in {files}");
        }
    }

    #[test]
    fn temp_file_names_parse() {
        assert_eq!(temp_file_pid(".tmp-123-fig04.parquet"), Some(123));
        assert_eq!(temp_file_pid(".tmp-123-"), None);
        assert_eq!(temp_file_pid(".tmp-x-fig04.parquet"), None);
        assert_eq!(temp_file_pid("fig04.parquet"), None);
        let name = crate::table::temp_path(Path::new("/a/b.png"));
        let name = name
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        assert_eq!(temp_file_pid(name), Some(std::process::id()));
    }
}
