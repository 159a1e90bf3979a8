//! # experiments: the paper's figures from the parameter files
//!
//! Turns the soil and tire files of `data/` into one long-format Parquet table, a PNG and an
//! SVG plot per figure of Senatore & Sandu (2011), and a `REPORT.md` that sets the paper's
//! stated ranges and trends beside the computed values.
//!
//! * [`params`]: soil and tire files into validated models, errors naming file, line, field.
//! * [`sweep`]: the tire model a soil's `tire_mode` calls for, and warm-started slip sweeps.
//! * [`figures`]: the figure registry, one module per figure.
//! * [`table`]: the table builder, the only module that knows polars and Parquet.
//! * [`plot`]: plotters panels with the embedded DejaVu Sans font.
//! * [`report`]: the generated `REPORT.md`.
//! * [`scenario`]: vehicle scenario and vehicle files (Figs 9–14), errors naming file and field.
//! * [`run`](mod@run): the whole pipeline, as called by the `experiments figures` binary.
//!
//! ## Output contract
//! `<out>/<id>.parquet` with the columns `soil` (file stem), `case`, `tire_mode`, `radius_m`,
//! `width_m`, `inflation_pa`, `load_n`, `slip`, `drawbar_pull_n`, `torque_nm`, `sinkage_m`,
//! `entry_angle_rad`, `exit_angle_rad`, `max_normal_stress_pa`, `tractive_efficiency`,
//! `status` (`ok` or the error kind; failed points are null, never NaN). SI units; each
//! column's unit is Arrow field metadata `unit` and is repeated in the file-level `units`
//! entry. Rows are sorted by soil, case, load and slip; outputs are byte-identical whatever
//! the number of threads.

pub mod cli;
pub mod figures;
pub mod params;
pub mod plot;
pub mod registry;
pub mod report;
pub mod run;
pub mod scenario;
pub mod sweep;
pub mod table;

pub use run::{RunConfig, RunError, RunSummary, run};
