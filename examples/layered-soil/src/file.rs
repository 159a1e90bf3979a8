//! Layered-soil parameter files (`data/*.toml`): a top-level `name`, the `[soft]` layer
//! ([`terrain::BekkerReeceParams`]), the `[hardpan]` ([`crate::HardpanParams`]) and Holm's
//! `[multi_pass]` constants ([`terrain::MultiPassParams`]). Non-SI units only in keys with a
//! suffix (`friction_angle_deg`); every error names the file, the table, the field and, where
//! it can be found, the line.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use terrain::{BekkerReece, BekkerReeceParams, MultiPass, MultiPassParams, ParamError};

use crate::soil::{HardpanParams, LayeredSoil, LayeredSoilError, LayeredSoilParams};

/// A layered-soil file as written.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LayeredSoilFile {
    /// Human-readable name of the layered soil.
    pub name: String,
    /// The soft top layer.
    pub soft: BekkerReeceParams,
    /// The hardpan below it.
    pub hardpan: HardpanParams,
    /// Holm's multi-pass constants, applied to the soft layer.
    pub multi_pass: MultiPassParams,
}

impl LayeredSoilFile {
    /// The parameters of the layered soil itself (everything but `[multi_pass]`).
    pub fn layered_params(&self) -> LayeredSoilParams {
        LayeredSoilParams {
            name: self.name.clone(),
            soft: self.soft.clone(),
            hardpan: self.hardpan.clone(),
        }
    }
}

/// Why a layered-soil file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{}: cannot read the file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not valid TOML, an unknown or missing key, or a value of the wrong type. The parser's
    /// message names the key and shows the line.
    #[error("{}: {source}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The TOML error (with its line and column).
        source: toml::de::Error,
    },
    /// A value of the right type outside its physical range.
    #[error("{}{}: [{table}] {error}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// 1-based line of the field, when found.
        line: Option<usize>,
        /// The table of the field (`soft`, `hardpan`, `multi_pass`).
        table: &'static str,
        /// The validation error (names the field, the value and the range).
        error: ParamError,
    },
    /// The file name has no UTF-8 stem to name the soil by.
    #[error("{}: the file name has no UTF-8 stem to name the soil by", path.display())]
    BadName {
        /// The file.
        path: PathBuf,
    },
}

impl LoadError {
    /// The field a range error is about (`None` for the other kinds).
    pub fn field(&self) -> Option<&'static str> {
        match self {
            Self::OutOfRange { error, .. } => Some(field_of(error)),
            Self::Io { .. } | Self::Parse { .. } | Self::BadName { .. } => None,
        }
    }
}

fn field_of(e: &ParamError) -> &'static str {
    match e {
        ParamError::NonFinite { field, .. } | ParamError::OutOfRange { field, .. } => field,
    }
}

/// A loaded layered-soil file: the layered soil and, for comparison, its soft layer alone,
/// each wrapped in [`MultiPass`] with the file's Holm constants.
#[derive(Debug, Clone)]
pub struct LoadedSoil {
    /// The file stem, the soil's name in every table.
    pub name: String,
    /// The file it was read from.
    pub path: PathBuf,
    /// The parameters as written.
    pub file: LayeredSoilFile,
    /// The layered soil with its pass history.
    pub layered: MultiPass<LayeredSoil>,
    /// The soft layer as a homogeneous soil of unbounded depth, with the same history law.
    pub homogeneous: MultiPass<BekkerReece>,
}

/// 1-based line of `key = ...` inside `[table]` of `text`, when present.
fn line_of_key(text: &str, table: &str, key: &str) -> Option<usize> {
    let header = format!("[{table}]");
    let mut in_table = false;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if t.starts_with('[') {
            in_table = t.split('#').next().is_some_and(|h| h.trim() == header);
            continue;
        }
        let k = t.split('=').next().map(str::trim);
        if in_table && t.contains('=') && k == Some(key) {
            return Some(i + 1);
        }
    }
    None
}

/// Parses and validates the text of a layered-soil file; `path` names it in errors.
pub fn parse_soil(path: &Path, text: &str) -> Result<LoadedSoil, LoadError> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .ok_or_else(|| LoadError::BadName {
            path: path.to_owned(),
        })?
        .to_owned();
    let file: LayeredSoilFile = toml::from_str(text).map_err(|source| LoadError::Parse {
        path: path.to_owned(),
        source,
    })?;
    let out_of_range = |table: &'static str, error: ParamError| LoadError::OutOfRange {
        path: path.to_owned(),
        line: line_of_key(text, table, field_of(&error)),
        table,
        error,
    };
    let layered = LayeredSoil::try_from(file.layered_params()).map_err(|e| match e {
        LayeredSoilError::Soft(p) => out_of_range("soft", p),
        LayeredSoilError::Hardpan(p) => out_of_range("hardpan", p),
    })?;
    // The homogeneous comparison is the very soft layer validated inside the layered soil.
    let soft = layered.soft_layer().clone();
    let homogeneous =
        MultiPass::new(soft, file.multi_pass).map_err(|e| out_of_range("multi_pass", e))?;
    let layered =
        MultiPass::new(layered, file.multi_pass).map_err(|e| out_of_range("multi_pass", e))?;
    Ok(LoadedSoil {
        name,
        path: path.to_owned(),
        file,
        layered,
        homogeneous,
    })
}

/// Reads, parses and validates a layered-soil file.
pub fn load_soil(path: &Path) -> Result<LoadedSoil, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_soil(path, &text)
}
