//! The `figures` pipeline: load parameters, compute the selected figures on a thread pool,
//! write a Parquet table, a PNG and an SVG per figure and `REPORT.md`.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use sha2::{Digest, Sha256};

use crate::figures::{Context, Figure, FigureError, FigureOutput, FigurePaths, Grid, registry};
use crate::params::{ParamsError, load_soil_dir, load_tire};
use crate::report::{FigureReport, render};
use crate::table::{TableError, write_atomically};

/// The tire file every figure uses (`data/tires/<stem>.toml`).
pub const NOMINAL_TIRE: &str = "p265_70r17";

/// What to run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunConfig {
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
}

impl RunConfig {
    /// The defaults: the workspace's `data/`, `target/figures`, all figures, full grids.
    pub fn new(data_dir: PathBuf, out_dir: PathBuf) -> Self {
        Self {
            data_dir,
            out_dir,
            only: Vec::new(),
            quick: false,
            jobs: None,
            progress: false,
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
    /// Its files.
    pub paths: FigurePaths,
    /// Rows of its table.
    pub rows: usize,
    /// Report lines matching / total.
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

/// File-level metadata of one figure: crate version, figure, grid, parameter files and the
/// SHA-256 of the resolved parameters (canonical JSON of every file used).
fn file_metadata(
    ctx: &Context,
    cfg: &RunConfig,
    id: &str,
    out: &FigureOutput,
) -> Vec<(String, String)> {
    let soils: Vec<_> = ctx
        .soils
        .iter()
        .filter(|s| out.soils.contains(&s.name))
        .collect();
    let mut files: Vec<String> = soils
        .iter()
        .map(|s| display_path(&cfg.data_dir, &s.path))
        .collect();
    files.push(display_path(&cfg.data_dir, &ctx.tire.path));
    let resolved = serde_json::json!({
        "soils": soils.iter().map(|s| serde_json::json!({"name": s.name, "params": s.params}))
            .collect::<Vec<_>>(),
        "tire": {"name": ctx.tire.name, "params": ctx.tire.params},
    });
    let hash = Sha256::digest(resolved.to_string().as_bytes());
    let hex: String = hash.iter().map(|b| format!("{b:02x}")).collect();
    vec![
        ("tractive.crate".into(), env!("CARGO_PKG_NAME").into()),
        (
            "tractive.crate_version".into(),
            env!("CARGO_PKG_VERSION").into(),
        ),
        ("tractive.figure".into(), id.to_owned()),
        ("tractive.grid".into(), ctx.grid.as_str().into()),
        (
            "tractive.parameter_files".into(),
            serde_json::Value::from(files).to_string(),
        ),
        ("tractive.parameters_sha256".into(), hex),
        ("tractive.resolved_parameters".into(), resolved.to_string()),
    ]
}

/// Runs the pipeline. The outputs are byte-identical whatever `jobs` is.
pub fn run(cfg: &RunConfig) -> Result<RunSummary, RunError> {
    let figures = select(&cfg.only)?;
    let soils = load_soil_dir(&cfg.data_dir.join("soils"))?;
    let tire = load_tire(
        &cfg.data_dir
            .join("tires")
            .join(format!("{NOMINAL_TIRE}.toml")),
    )?;
    let grid = if cfg.quick { Grid::Quick } else { Grid::Full };
    let mut ctx = Context::new(soils, tire, grid);
    ctx.data_dir = cfg.data_dir.clone();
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
        let meta = file_metadata(&ctx, cfg, fig.id(), &out);
        out.table
            .write_parquet(&paths.parquet, &meta)
            .map_err(FigureError::from)?;
        crate::plot::render(&out.plot, &paths.png, &paths.svg).map_err(FigureError::from)?;
        let matched = out.checks.iter().filter(|c| c.matches).count();
        written.push(FigureFiles {
            id: fig.id().to_owned(),
            paths,
            rows: out.table.n_rows(),
            matched: (matched, out.checks.len()),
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
