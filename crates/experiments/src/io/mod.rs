//! Files in and out: parameter and scenario files into the engine's models, and the
//! engine's results into tables, metadata and plots, every file written atomically.
//!
//! Inputs (always built):
//! * [`params`]: soil and tire files, errors naming file, line, field and range;
//! * [`registry`]: which soil and tire kinds a file may name (built-in or a user crate's);
//! * [`scenario`]: vehicle scenario and vehicle files into [`crate::engine::vehicle::VehicleCase`]s;
//! * [`mapfile`]: mobility-map files into a [`crate::engine::map::MapSpec`];
//! * [`calibfile`]: soil-calibration files (measured tests) into a [`calibration::Problem`];
//! * [`files`]: atomic writes and the removal of temporary files a killed run left;
//! * [`provenance`]: the registered models' identity (kind, model type, crate and version)
//!   and the running executable's hash, which tables and map manifests record.
//!
//! Outputs (the default feature `outputs`, which brings polars and plotters):
//! * [`table`]: the table builder, the only module that knows polars and Parquet;
//! * [`tables`]: the engine's results as tables (the output contract of every table);
//! * [`calibout`]: a soil calibration's soil file, tables, report, plot and sampling state;
//! * [`mapout`]: a mobility map's hive-partitioned dataset, manifest and shard markers;
//! * [`metadata`]: the file-level metadata of a table (inputs and their parameter hash);
//! * [`plot`]: plotters panels with the embedded DejaVu Sans font.

use std::path::{Path, PathBuf};

pub mod calibfile;
pub mod files;
pub mod mapfile;
pub mod params;
pub mod provenance;
pub mod registry;
pub mod scenario;

#[cfg(feature = "outputs")]
pub mod calibout;
#[cfg(feature = "outputs")]
pub mod mapout;
#[cfg(feature = "outputs")]
pub mod metadata;
#[cfg(feature = "outputs")]
pub mod plot;
#[cfg(feature = "outputs")]
pub mod table;
#[cfg(feature = "outputs")]
pub mod tables;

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

/// The workspace's `target/` folder (default outputs of calibrations).
pub fn workspace_target() -> PathBuf {
    workspace_root().join("target")
}

/// The default output folder of the figures (`target/figures`).
pub fn default_out_dir() -> PathBuf {
    workspace_root().join("target").join("figures")
}
