//! The code behind the numbers: which model kinds a run had registered, from which crate at
//! which version, and the SHA-256 of the executable that ran.
//!
//! Two records, for two uses:
//!
//! * **Every table's metadata** (`tractive.models`, [`crate::io::metadata::table_metadata`])
//!   lists the registered kinds with their model type and the crate and version that
//!   registered them ([`ModelOrigin`]). It says which code a table came from, and it stays
//!   the same across rebuilds of the same code, so that the figure tables stay
//!   byte-identical (their golden digests).
//! * **A map's manifest** adds the SHA-256 of the running executable ([`ModelsIdentity`]),
//!   and a shard resumes into a folder only when both are equal. The executable's hash is the
//!   only record that changes when a user edits a model's code without bumping the crate's
//!   version; it also changes with every rebuild, which is why it is in the resume key and in
//!   no table. A rebuilt binary therefore never resumes a map an earlier build began: the
//!   shards of one folder all come from one binary.
//!
//! The crate and version of a user model are those of the crate that registers it, captured
//! at the call site by [`register_soil!`](crate::register_soil) and
//! [`register_tire!`](crate::register_tire) (an `env!` inside this crate would name
//! `experiments`, whatever crate called it). A kind registered with
//! [`Registry::with_soil`](crate::io::registry::Registry::with_soil) or
//! [`Registry::with_tire`](crate::io::registry::Registry::with_tire) records its model type
//! only.

use std::path::PathBuf;
use std::sync::OnceLock;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// A Cargo package's name and version: the crate that registers a model kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CrateId {
    /// The package name (`CARGO_PKG_NAME`, e.g. `layered-soil`).
    pub name: &'static str,
    /// The package version (`CARGO_PKG_VERSION`, e.g. `0.1.0`).
    pub version: &'static str,
}

impl CrateId {
    /// This crate, `experiments`, which registers tractive's built-in kinds.
    pub const TRACTIVE: Self = Self {
        name: env!("CARGO_PKG_NAME"),
        version: env!("CARGO_PKG_VERSION"),
    };
}

/// Whether a registered kind is a soil or a tire kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// A soil kind (the table of a soil file).
    Soil,
    /// A tire kind (the `kind` of a tire file).
    Tire,
}

impl Role {
    /// `soil` or `tire`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Soil => "soil",
            Self::Tire => "tire",
        }
    }
}

/// Where one registered kind's code comes from.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ModelOrigin {
    /// Soil or tire kind.
    pub role: Role,
    /// The kind's name in the files (`bekker_reece`, `layered`, `plate_wheel`).
    pub kind: String,
    /// The model's Rust type, each path shortened to its crate and its last segment
    /// (`terrain::BekkerReece`, `layered_soil::LayeredSoil`): it survives moving a type
    /// between modules, and names the crate that defines it.
    pub model: String,
    /// The crate that registered the kind (`None` when it was registered without
    /// [`register_soil!`](crate::register_soil) / [`register_tire!`](crate::register_tire)).
    #[serde(rename = "crate")]
    pub crate_name: Option<String>,
    /// That crate's version (`None` as for `crate_name`).
    pub version: Option<String>,
}

impl ModelOrigin {
    /// The origin of the model type `M` registered as `kind` by `by` (if known).
    pub fn of<M: ?Sized>(role: Role, kind: &str, by: Option<CrateId>) -> Self {
        Self::named(role, kind, short_type_name(std::any::type_name::<M>()), by)
    }

    /// The origin of a model described by `model` (see [`ModelOrigin::model`]).
    pub fn named(role: Role, kind: &str, model: String, by: Option<CrateId>) -> Self {
        Self {
            role,
            kind: kind.to_owned(),
            model,
            crate_name: by.map(|c| c.name.to_owned()),
            version: by.map(|c| c.version.to_owned()),
        }
    }

    /// `soil kind `layered`: layered_soil::LayeredSoil of layered-soil 0.1.0`.
    fn describe(&self) -> String {
        let by = match (&self.crate_name, &self.version) {
            (Some(c), Some(v)) => format!(" of {c} {v}"),
            _ => " (registered without its crate's version)".to_owned(),
        };
        format!("{}{by}", self.model)
    }
}

/// `a::b::C<d::e::F>` → `a::C<d::F>`: every path kept to its first and last segment.
fn short_type_name(full: &str) -> String {
    let mut out = String::with_capacity(full.len());
    let mut path = String::new();
    let flush = |path: &mut String, out: &mut String| {
        match (path.split_once("::"), path.rsplit_once("::")) {
            (Some((first, _)), Some((_, last))) => {
                out.push_str(first);
                out.push_str("::");
                out.push_str(last);
            }
            _ => out.push_str(path),
        }
        path.clear();
    };
    for c in full.chars() {
        if c.is_alphanumeric() || c == '_' || c == ':' {
            path.push(c);
        } else {
            flush(&mut path, &mut out);
            out.push(c);
        }
    }
    flush(&mut path, &mut out);
    out
}

/// The code identity a map's manifest records: the registered kinds and the executable.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModelsIdentity {
    /// The registered kinds, sorted by role and kind
    /// ([`Registry::models`](crate::io::registry::Registry::models)).
    pub kinds: Vec<ModelOrigin>,
    /// SHA-256 of the running executable, hex.
    pub executable_sha256: String,
}

/// The running executable could not be read for its hash.
#[derive(Debug, Clone, thiserror::Error)]
#[error("cannot hash the running executable {}: {problem}", path.display())]
pub struct ExecutableHashError {
    /// The executable (empty when the system could not say which it is).
    pub path: PathBuf,
    /// What went wrong.
    pub problem: String,
}

/// SHA-256 of the running executable (`/proc/self/exe` where there is one, else the file
/// `std::env::current_exe` names), hex; read once per process.
pub fn executable_sha256() -> Result<String, ExecutableHashError> {
    static HASH: OnceLock<Result<String, ExecutableHashError>> = OnceLock::new();
    HASH.get_or_init(|| {
        let path = std::env::current_exe().map_err(|e| ExecutableHashError {
            path: PathBuf::new(),
            problem: e.to_string(),
        })?;
        let fail = |e: std::io::Error| ExecutableHashError {
            path: path.clone(),
            problem: e.to_string(),
        };
        // Where the system shows the running image itself (Linux), it is read rather than
        // the path: a rebuild that replaced the file while this process runs must not be
        // taken for the code that is running.
        let mut file = std::fs::File::open("/proc/self/exe")
            .or_else(|_| std::fs::File::open(&path))
            .map_err(fail)?;
        let mut hasher = Sha256::new();
        std::io::copy(&mut file, &mut hasher).map_err(fail)?;
        Ok(hex(&hasher.finalize()))
    })
    .clone()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl ModelsIdentity {
    /// The identity of this process: `kinds` (a registry's
    /// [`models`](crate::io::registry::Registry::models)) and the running executable's hash.
    pub fn of_running(kinds: Vec<ModelOrigin>) -> Result<Self, ExecutableHashError> {
        Ok(Self {
            kinds,
            executable_sha256: executable_sha256()?,
        })
    }

    /// What differs between `then` (a folder's record; `None` when it has none) and `now`,
    /// one phrase per difference; empty when they are equal.
    pub fn changes(then: Option<&Self>, now: &Self) -> Vec<String> {
        let Some(then) = then else {
            return vec![
                "the folder records no models (it was written before tractive recorded them)"
                    .to_owned(),
            ];
        };
        let mut out = Vec::new();
        if then.executable_sha256 != now.executable_sha256 {
            let short = |h: &str| h.chars().take(12).collect::<String>();
            out.push(format!(
                "the executable changed (SHA-256 {}… then, {}… now): a rebuilt binary, whose \
                 models' code may differ",
                short(&then.executable_sha256),
                short(&now.executable_sha256)
            ));
        }
        let key = |o: &ModelOrigin| (o.role, o.kind.clone());
        let old: std::collections::BTreeMap<_, _> =
            then.kinds.iter().map(|o| (key(o), o)).collect();
        let new: std::collections::BTreeMap<_, _> = now.kinds.iter().map(|o| (key(o), o)).collect();
        for (k, o) in &old {
            let what = format!("{} kind `{}`", k.0.as_str(), k.1);
            match new.get(k) {
                None => out.push(format!(
                    "{what} was registered then ({}), not now",
                    o.describe()
                )),
                Some(n) if n != o => out.push(format!(
                    "{what} was {} then, {} now",
                    o.describe(),
                    n.describe()
                )),
                Some(_) => {}
            }
        }
        for (k, n) in &new {
            if !old.contains_key(k) {
                out.push(format!(
                    "{} kind `{}` is registered now ({}), not then",
                    k.0.as_str(),
                    k.1,
                    n.describe()
                ));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_names_keep_crate_and_type() {
        assert_eq!(
            short_type_name("terrain::bekker_reece::BekkerReece"),
            "terrain::BekkerReece"
        );
        assert_eq!(
            short_type_name("terrain::multi::MultiPass<a::b::c::Inner>"),
            "terrain::MultiPass<a::Inner>"
        );
        assert_eq!(short_type_name("f64"), "f64");
    }

    fn origin(kind: &str, version: &'static str) -> ModelOrigin {
        ModelOrigin::named(
            Role::Soil,
            kind,
            "user::Soil".into(),
            Some(CrateId {
                name: "user",
                version,
            }),
        )
    }

    #[test]
    fn changes_name_what_changed() {
        let then = ModelsIdentity {
            kinds: vec![origin("layered", "0.1.0"), origin("old", "0.1.0")],
            executable_sha256: "a".repeat(64),
        };
        assert!(ModelsIdentity::changes(Some(&then), &then).is_empty());
        let now = ModelsIdentity {
            kinds: vec![origin("layered", "0.2.0"), origin("new", "0.1.0")],
            executable_sha256: "b".repeat(64),
        };
        let c = ModelsIdentity::changes(Some(&then), &now).join("; ");
        for part in [
            "the executable changed (SHA-256 aaaaaaaaaaaa… then, bbbbbbbbbbbb… now)",
            "soil kind `layered` was user::Soil of user 0.1.0 then, user::Soil of user 0.2.0 now",
            "soil kind `old` was registered then",
            "soil kind `new` is registered now",
        ] {
            assert!(c.contains(part), "{part} not in {c}");
        }
        assert!(ModelsIdentity::changes(None, &now)[0].contains("records no models"));
    }

    #[test]
    fn the_executable_hash_is_the_files() {
        let h = executable_sha256().unwrap_or_default();
        let bytes = std::fs::read(std::env::current_exe().unwrap_or_default()).unwrap_or_default();
        assert_eq!(h, hex(&Sha256::digest(&bytes)));
        assert_eq!(h.len(), 64);
    }
}
