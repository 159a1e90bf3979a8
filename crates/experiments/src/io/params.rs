//! Parameter files: soil files (`data/soils/*.toml`) into validated soil models, tire files
//! (`data/tires/*.toml`) into the built-in tire pair's validated [`tire::TireParams`] or a
//! user tire model.
//!
//! A soil file has a top-level `tire_mode = "rigid" | "flexible" | "auto"` (how the built-in
//! tire pair behaves on this soil: docs/model.md, "The automatic rigid/flexible rule"), one
//! model table whose name is a kind of the [`crate::io::registry::Registry`] (`\[bekker_reece\]`,
//! `\[bekker\]`, or a user's), and optionally a `\[multi_pass\]` table
//! ([`terrain::MultiPassParams`]). The free functions here use [`Registry::builtin`]. Every
//! error names the file, the field and the reason, with the line where it can be found.

use std::path::{Path, PathBuf};

use terrain::ParamError;
use tire::{ChanSandu, RigidWheel, TireParams};

pub use crate::engine::models::{PAIR_KIND, Soil, TireFile, TireSpec};
use crate::io::registry::Registry;

/// Why a parameter file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    /// The file could not be read (missing, unreadable).
    #[error("{}: cannot read the file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A key that the format does not know (misspelt or misplaced).
    #[error("{}{}: unknown key `{key}`: {message}", path.display(), line_suffix(*line))]
    UnknownKey {
        /// The file.
        path: PathBuf,
        /// 1-based line of the key, when known.
        line: Option<usize>,
        /// The unknown key.
        key: String,
        /// The parser's message (lists the expected keys).
        message: String,
    },
    /// A required key is absent.
    #[error("{}{}: missing key `{key}`: {message}", path.display(), line_suffix(*line))]
    MissingKey {
        /// The file.
        path: PathBuf,
        /// 1-based line of the table that lacks the key, when known.
        line: Option<usize>,
        /// The missing key.
        key: String,
        /// The parser's message.
        message: String,
    },
    /// Not valid TOML, or a value of the wrong type (a string for a number, an unknown
    /// `tire_mode`, ...).
    #[error(
        "{}{}: invalid value or syntax{}: {message}",
        path.display(),
        line_suffix(*line),
        key.as_ref().map(|k| format!(" at key `{k}`")).unwrap_or_default()
    )]
    Invalid {
        /// The file.
        path: PathBuf,
        /// 1-based line, when known.
        line: Option<usize>,
        /// The key on that line, when the line holds one.
        key: Option<String>,
        /// The parser's message.
        message: String,
    },
    /// A value of the right type outside its physical range.
    #[error("{}{}: [{table}] {source}", path.display(), line_suffix(*line))]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// 1-based line of the field, when found.
        line: Option<usize>,
        /// The table holding the field (`bekker_reece`, `multi_pass`, `tire`, ...).
        table: String,
        /// The validation error (names the field, the value and the range).
        source: ParamError,
    },
    /// A soil file's table names no registered model kind.
    #[error(
        "{}{}: unknown soil model `[{kind}]`: the known kinds are {}",
        path.display(),
        line_suffix(*line),
        list(known)
    )]
    UnknownKind {
        /// The file.
        path: PathBuf,
        /// 1-based line of the table header, when found.
        line: Option<usize>,
        /// The table name.
        kind: String,
        /// The registered kinds.
        known: Vec<String>,
    },
    /// A tire file's `kind` names no registered tire kind.
    #[error(
        "{}{}: unknown tire kind `{kind}`: the known kinds are {}",
        path.display(),
        line_suffix(*line),
        known.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
    )]
    UnknownTireKind {
        /// The file.
        path: PathBuf,
        /// 1-based line of the `kind` key, when found.
        line: Option<usize>,
        /// The kind as written.
        kind: String,
        /// The registered kinds.
        known: Vec<String>,
    },
    /// A soil file without a model table.
    #[error(
        "{}: no soil model table: add one of {}",
        path.display(),
        list(known)
    )]
    NoModel {
        /// The file.
        path: PathBuf,
        /// The registered kinds.
        known: Vec<String>,
    },
    /// A soil file with two model tables.
    #[error(
        "{}{}: two soil model tables, `[{first}]` and `[{second}]`: a soil file has one",
        path.display(),
        line_suffix(*line)
    )]
    SeveralModels {
        /// The file.
        path: PathBuf,
        /// 1-based line of the second table's header, when found.
        line: Option<usize>,
        /// The first model table.
        first: String,
        /// The second.
        second: String,
    },
    /// A soil or tire file name without a usable stem.
    #[error("{}: the file name has no UTF-8 stem to name the soil or tire by", path.display())]
    BadName {
        /// The file.
        path: PathBuf,
    },
}

impl ParamsError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. }
            | Self::UnknownKey { path, .. }
            | Self::MissingKey { path, .. }
            | Self::Invalid { path, .. }
            | Self::OutOfRange { path, .. }
            | Self::UnknownKind { path, .. }
            | Self::UnknownTireKind { path, .. }
            | Self::NoModel { path, .. }
            | Self::SeveralModels { path, .. }
            | Self::BadName { path } => path,
        }
    }

    /// 1-based line number, when known.
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::UnknownKey { line, .. }
            | Self::MissingKey { line, .. }
            | Self::Invalid { line, .. }
            | Self::OutOfRange { line, .. }
            | Self::UnknownKind { line, .. }
            | Self::UnknownTireKind { line, .. }
            | Self::SeveralModels { line, .. } => *line,
            Self::Io { .. } | Self::BadName { .. } | Self::NoModel { .. } => None,
        }
    }
}

fn line_suffix(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
}

/// `[a]`, `[b]` for an error message.
fn list(kinds: &[String]) -> String {
    kinds
        .iter()
        .map(|k| format!("`[{k}]`"))
        .collect::<Vec<_>>()
        .join(", ")
}

pub(crate) fn read(path: &Path) -> Result<String, ParamsError> {
    std::fs::read_to_string(path).map_err(|source| ParamsError::Io {
        path: path.to_owned(),
        source,
    })
}

pub(crate) fn stem(path: &Path) -> Result<String, ParamsError> {
    path.file_stem()
        .and_then(|s| s.to_str())
        .map(str::to_owned)
        .ok_or_else(|| ParamsError::BadName {
            path: path.to_owned(),
        })
}

/// 1-based line of byte offset `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The first back-quoted word of a serde message (`unknown field `foo`, expected ...`).
fn quoted(message: &str) -> Option<String> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(message[start..start + len].to_owned())
}

pub(crate) fn parse<T: serde::de::DeserializeOwned>(
    path: &Path,
    text: &str,
) -> Result<T, ParamsError> {
    toml::from_str(text).map_err(|e: toml::de::Error| {
        let line = e.span().map(|s| line_of(text, s.start));
        let message = e.message().trim().to_owned();
        let path = path.to_owned();
        if message.starts_with("unknown field") {
            ParamsError::UnknownKey {
                path,
                line,
                key: quoted(&message).unwrap_or_default(),
                message,
            }
        } else if message.starts_with("missing field") {
            ParamsError::MissingKey {
                path,
                line,
                key: quoted(&message).unwrap_or_default(),
                message,
            }
        } else {
            ParamsError::Invalid {
                path,
                line,
                key: line.and_then(|l| key_on_line(text, l)),
                message,
            }
        }
    })
}

/// The key of a `key = value` line (1-based), if the line is one.
fn key_on_line(text: &str, line: usize) -> Option<String> {
    let l = text.lines().nth(line.checked_sub(1)?)?;
    let (key, _) = l.split_once('=')?;
    let key = key.trim();
    let plain = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    plain.then(|| key.to_owned())
}

/// Line of `key = ...` inside `\[table\]` (or at the top level for `table = None`).
pub(crate) fn key_line(text: &str, table: Option<&str>, key: &str) -> Option<usize> {
    let mut current: Option<String> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if let Some(rest) = line.strip_prefix('[') {
            current = rest.split(']').next().map(|t| t.trim().to_owned());
            continue;
        }
        let in_table = match table {
            Some(t) => current.as_deref() == Some(t),
            None => current.is_none(),
        };
        if in_table && line.split('=').next().map(str::trim) == Some(key) && line.contains('=') {
            return Some(i + 1);
        }
    }
    None
}

fn out_of_range(
    path: &Path,
    text: &str,
    table: &'static str,
    key_table: Option<&str>,
    source: ParamError,
) -> ParamsError {
    ParamsError::OutOfRange {
        path: path.to_owned(),
        line: key_line(text, key_table, source.field()),
        table: table.to_owned(),
        source,
    }
}

/// Loads and validates a soil file of a built-in kind ([`Registry::builtin`]). The soil is
/// named after the file stem.
pub fn load_soil(path: &Path) -> Result<Soil, ParamsError> {
    Registry::builtin().load_soil(path)
}

/// Parses and validates the text of a soil file of a built-in kind; `path` names the soil
/// (its stem) and the file in errors. Never panics, whatever the text.
pub fn parse_soil(path: &Path, text: &str) -> Result<Soil, ParamsError> {
    Registry::builtin().parse_soil(path, text)
}

/// Loads a tire file of a built-in kind ([`Registry::builtin`]).
pub fn load_tire(path: &Path) -> Result<TireFile, ParamsError> {
    Registry::builtin().load_tire(path)
}

/// Parses the text of a tire file of a built-in kind; `path` names the tire and the file in
/// errors. Never panics, whatever the text.
pub fn parse_tire(path: &Path, text: &str) -> Result<TireFile, ParamsError> {
    Registry::builtin().parse_tire(path, text)
}

/// Parses and validates the built-in pair's file (`kind` masked out): its shared fields and
/// its `\[rigid\]` and `\[flexible\]` tables, through [`RigidWheel::from_params`] and
/// [`ChanSandu::from_params`].
pub(crate) fn parse_pair(path: &Path, text: &str) -> Result<TireParams, ParamsError> {
    let params: TireParams = parse(path, text)?;
    if let Err(e) = ChanSandu::from_params(&params) {
        // Shared fields live at the top level; the flexible ones are named `flexible.<key>`.
        let field = e.field();
        if let Some(key) = field.strip_prefix("flexible.") {
            let line = key_line(text, Some("flexible"), key);
            return Err(ParamsError::OutOfRange {
                path: path.to_owned(),
                line,
                table: "flexible".into(),
                source: e,
            });
        }
        if key_line(text, None, field).is_some() {
            return Err(out_of_range(path, text, "tire", None, e));
        }
    }
    if let Err(e) = RigidWheel::from_params(&params) {
        // The shared fields live at the top level, the θ_m law and exit angle in [rigid].
        let table = if key_line(text, None, e.field()).is_some() {
            None
        } else {
            Some("rigid")
        };
        return Err(out_of_range(path, text, "tire", table, e));
    }
    Ok(params)
}

/// Loads every `*.toml` soil file of a directory (built-in kinds), sorted by name.
pub fn load_soil_dir(dir: &Path) -> Result<Vec<Soil>, ParamsError> {
    Registry::builtin().load_soil_dir(dir)
}

/// Reads a parameter file ([`ParamsError::Io`] naming the file when it cannot).
pub fn read_params_file(path: &Path) -> Result<String, ParamsError> {
    read(path)
}

/// Parses the TOML `text` of `path` into `T`, with the errors of every parameter file
/// (unknown and missing keys, invalid values, each naming the file, line and key).
pub fn parse_params<T: serde::de::DeserializeOwned>(
    path: &Path,
    text: &str,
) -> Result<T, ParamsError> {
    parse(path, text)
}

/// 1-based line of `key = ...` inside `\[table\]` (`None`: the top level) of `text`.
pub fn line_of_key(text: &str, table: Option<&str>, key: &str) -> Option<usize> {
    key_line(text, table, key)
}

/// The file stem of `path` (the name of a soil, tire, vehicle or scenario).
pub fn file_stem(path: &Path) -> Result<String, ParamsError> {
    stem(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_of_counts_newlines() {
        assert_eq!(line_of("a\nb\nc", 0), 1);
        assert_eq!(line_of("a\nb\nc", 2), 2);
        assert_eq!(line_of("a\nb\nc", 4), 3);
    }

    #[test]
    fn key_line_finds_keys_in_tables() {
        let text = "x = 1\n[a]\ny = 2 # c\n[b]\ny = 3\n";
        assert_eq!(key_line(text, None, "x"), Some(1));
        assert_eq!(key_line(text, Some("a"), "y"), Some(3));
        assert_eq!(key_line(text, Some("b"), "y"), Some(5));
        assert_eq!(key_line(text, Some("b"), "x"), None);
    }
}
