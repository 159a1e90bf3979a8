//! Parameter files as TOML documents with their spans: every soil, tire, vehicle, scenario,
//! map and calibration file is parsed once by the toml crate (`toml::de::DeTable`) into a
//! document that keeps the byte span of every key, table and array element as written. An
//! error is located from those spans, never by reading the text again: a serde error through
//! its own span ([`toml::de::Error::span`]), a validation error after deserialising (a value
//! out of range) through the path of its field in the document. Inline tables (`bekker_reece = { … }`),
//! dotted keys, arrays of tables (`[[axle]]`) and arrays over several lines are located like
//! `[table]`s and one-line values.
//!
//! [`ParamsError`] is the error of every parameter file: the file, the line, the field and
//! the reason.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::de::{DeserializeOwned, IntoDeserializer};
use terrain::ParamError;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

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
        /// 1-based line of the table that lacks the key (its header, or its opening brace
        /// for an inline table; line 1 for the top level), when known.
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
        /// The key whose value holds the error (dotted below the top level:
        /// `bekker_reece.cohesion_pa`), when there is one.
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
        /// 1-based line of the table's key (its header), when found.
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
        /// 1-based line of the second table's key (its header), when found.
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

/// `:line` for an error message, or nothing.
pub(crate) fn line_suffix(line: Option<usize>) -> String {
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

/// Reads a parameter file ([`ParamsError::Io`] naming the file when it cannot).
pub(crate) fn read(path: &Path) -> Result<String, ParamsError> {
    std::fs::read_to_string(path).map_err(|source| ParamsError::Io {
        path: path.to_owned(),
        source,
    })
}

/// The file stem of `path` (the name of a soil, tire, vehicle or scenario).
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

/// One step of a path into a document: a key of a table, or an element (0-based) of an
/// array (`[[axle]]` tables included).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Step<'k> {
    /// The value of a key.
    Key(&'k str),
    /// An element of an array.
    Index(usize),
}

/// The steps of a field name as validation errors write it: dotted below a table
/// (`flexible.beta`, `hardpan.depth_m`), each part a key.
pub(crate) fn field_steps(field: &str) -> impl Iterator<Item = Step<'_>> {
    field.split('.').map(Step::Key)
}

/// A TOML document parsed with its spans (see the module docs), and the file it came from.
#[derive(Debug)]
pub(crate) struct Doc<'t> {
    path: &'t Path,
    text: &'t str,
    root: Spanned<DeTable<'t>>,
}

impl<'t> Doc<'t> {
    /// Parses `text`, the content of `path`. A syntax error is [`ParamsError::Invalid`] at
    /// its line, with the key it belongs to when the parser got that far.
    pub(crate) fn parse(path: &'t Path, text: &'t str) -> Result<Self, ParamsError> {
        let (root, errors) = DeTable::parse_recoverable(text);
        let doc = Self { path, text, root };
        match errors.into_iter().next() {
            None => Ok(doc),
            Some(e) => Err(doc.error(e)),
        }
    }

    /// The file.
    pub(crate) fn path(&self) -> &'t Path {
        self.path
    }

    /// The top-level table.
    pub(crate) fn root(&self) -> &DeTable<'t> {
        self.root.get_ref()
    }

    /// 1-based line of byte offset `offset`.
    pub(crate) fn line_at(&self, offset: usize) -> usize {
        line_of(self.text, offset)
    }

    /// The text of a span as written (trimmed), for a message.
    pub(crate) fn source(&self, span: Range<usize>) -> &'t str {
        self.text.get(span).unwrap_or("").trim()
    }

    /// The value at `steps` and the span that locates it: the key as written for a key (in
    /// a `[table]` header, an inline table or a dotted key), the element for an element.
    pub(crate) fn get(&self, steps: &[Step<'_>]) -> Option<(Range<usize>, &Spanned<DeValue<'t>>)> {
        let mut at: Option<(Range<usize>, &Spanned<DeValue<'t>>)> = None;
        for step in steps {
            let next = match (step, at.as_ref().map(|(_, v)| v.get_ref())) {
                (Step::Key(k), None) => self.root().get_key_value(*k).map(|(k, v)| (k.span(), v)),
                (Step::Key(k), Some(DeValue::Table(t))) => {
                    t.get_key_value(*k).map(|(k, v)| (k.span(), v))
                }
                (Step::Index(i), Some(DeValue::Array(a))) => a.get(*i).map(|v| (v.span(), v)),
                _ => None,
            };
            at = Some(next?);
        }
        at
    }

    /// 1-based line of the key or element at `steps`, when it is in the file.
    pub(crate) fn line(&self, steps: &[Step<'_>]) -> Option<usize> {
        self.get(steps).map(|(span, _)| self.line_at(span.start))
    }

    /// 1-based line of the key or element at `steps`, or else of the deepest of its
    /// ancestors that is in the file (a defaulted key is reported at its table).
    pub(crate) fn nearest_line(&self, steps: &[Step<'_>]) -> Option<usize> {
        (1..=steps.len()).rev().find_map(|n| self.line(&steps[..n]))
    }

    /// 1-based line of `field` (dotted below `table`: see [`field_steps`]) in `table`, or of
    /// its nearest ancestor in the file.
    pub(crate) fn field_line(&self, table: &[Step<'_>], field: &str) -> Option<usize> {
        let steps: Vec<Step<'_>> = table.iter().copied().chain(field_steps(field)).collect();
        self.nearest_line(&steps)
    }

    /// The whole document deserialised into `T`.
    pub(crate) fn deserialize<T: DeserializeOwned>(&self) -> Result<T, ParamsError> {
        T::deserialize(self.root.clone().into_deserializer()).map_err(|e| self.error(e))
    }

    /// The top level without the keys `skip`, deserialised into `T` (for a file whose other
    /// keys are read on their own).
    pub(crate) fn deserialize_without<T: DeserializeOwned>(
        &self,
        skip: &[&str],
    ) -> Result<T, ParamsError> {
        let mut table = self.root().clone();
        for key in skip {
            table.remove(*key);
        }
        T::deserialize(Spanned::new(self.root.span(), table).into_deserializer())
            .map_err(|e| self.error(e))
    }

    /// The value at `steps` deserialised into `T`; a value that is not in the file is
    /// [`ParamsError::MissingKey`].
    pub(crate) fn deserialize_at<T: DeserializeOwned>(
        &self,
        steps: &[Step<'_>],
    ) -> Result<T, ParamsError> {
        let Some((_, value)) = self.get(steps) else {
            let key = match steps.last() {
                Some(Step::Key(k)) => (*k).to_owned(),
                Some(Step::Index(i)) => format!("element {}", i + 1),
                None => String::new(),
            };
            return Err(ParamsError::MissingKey {
                path: self.path.to_owned(),
                line: self.nearest_line(steps),
                message: format!("no `{key}` in the file"),
                key,
            });
        };
        T::deserialize(value.clone().into_deserializer()).map_err(|e| self.error(e))
    }

    /// A toml error as a [`ParamsError`] at the line of its span.
    pub(crate) fn error(&self, e: toml::de::Error) -> ParamsError {
        let span = e.span();
        let line = span.as_ref().map(|s| self.line_at(s.start));
        let message = e.message().trim().to_owned();
        let path = self.path.to_owned();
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
                key: span.and_then(|s| self.key_at(s.start)),
                message,
            }
        }
    }

    /// The dotted path of the innermost key whose key or value holds byte `offset`.
    fn key_at(&self, offset: usize) -> Option<String> {
        fn find(value: &DeValue<'_>, offset: usize, path: &mut Vec<String>) -> Option<String> {
            match value {
                DeValue::Table(t) => {
                    for (k, v) in t.iter() {
                        path.push(k.get_ref().to_string());
                        let found = find(v.get_ref(), offset, path).or_else(|| {
                            (k.span().contains(&offset) || v.span().contains(&offset))
                                .then(|| path.join("."))
                        });
                        path.pop();
                        if found.is_some() {
                            return found;
                        }
                    }
                    None
                }
                DeValue::Array(a) => a.iter().find_map(|v| find(v.get_ref(), offset, path)),
                _ => None,
            }
        }
        let root = DeValue::Table(self.root().clone());
        find(&root, offset, &mut Vec::new())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(text: &str) -> Doc<'_> {
        Doc::parse(Path::new("t.toml"), text).expect("valid TOML")
    }

    #[test]
    fn line_of_counts_newlines() {
        assert_eq!(line_of("a\nb\nc", 0), 1);
        assert_eq!(line_of("a\nb\nc", 2), 2);
        assert_eq!(line_of("a\nb\nc", 4), 3);
    }

    #[test]
    fn keys_are_located_in_tables_inline_tables_dotted_keys_and_arrays() {
        let text = "x = 1\n[a]\ny = 2 # [b]\n[b]\ny = 3\nz = { w = 4,\n  v = 5 }\n\
                    c.d = 6\nl = [\n  [1, 2],\n  [3],\n]\n[[axle]]\np = 1\n[[axle]]\n\np = 2\n";
        let d = doc(text);
        let k = Step::Key;
        assert_eq!(d.line(&[k("x")]), Some(1));
        assert_eq!(d.line(&[k("a"), k("y")]), Some(3));
        assert_eq!(d.line(&[k("b"), k("y")]), Some(5));
        assert_eq!(d.line(&[k("b"), k("x")]), None);
        assert_eq!(d.line(&[k("b"), k("z"), k("v")]), Some(7));
        assert_eq!(d.line(&[k("b"), k("c"), k("d")]), Some(8));
        assert_eq!(d.line(&[k("b"), k("l"), Step::Index(1)]), Some(11));
        assert_eq!(d.line(&[k("axle"), Step::Index(1)]), Some(15));
        assert_eq!(d.line(&[k("axle"), Step::Index(1), k("p")]), Some(17));
        assert_eq!(
            d.nearest_line(&[k("axle"), Step::Index(1), k("q")]),
            Some(15)
        );
        assert_eq!(d.field_line(&[k("b")], "z.v"), Some(7));
    }

    #[test]
    fn serde_errors_keep_their_line_and_key() {
        #[derive(Debug, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct T {
            a: f64,
            b: Vec<f64>,
        }
        let e = doc("a = 1.0\nb = [\n  1.0,\n  \"x\",\n]\n")
            .deserialize::<T>()
            .expect_err("a string in b");
        assert!(
            matches!(&e, ParamsError::Invalid { line: Some(4), key: Some(k), .. } if k == "b"),
            "{e:?}"
        );
        let e = doc("a = 1.0\nb = []\nc = 2\n")
            .deserialize::<T>()
            .expect_err("unknown c");
        assert!(
            matches!(&e, ParamsError::UnknownKey { line: Some(3), key, .. } if key == "c"),
            "{e:?}"
        );
        let e = Doc::parse(Path::new("t.toml"), "a = 1\nb = = 2\n").expect_err("syntax");
        assert_eq!(e.line(), Some(2), "{e:?}");
    }
}
