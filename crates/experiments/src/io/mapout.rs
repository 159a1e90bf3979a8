//! A mobility map on disk: a hive-partitioned Parquet dataset, its manifest and the
//! completion markers of its shards.
//!
//! ```text
//! DIR/manifest.json                                    the map's hash, N, who owns what
//! DIR/points/soil=<id>/part-<I>-of-<N>.parquet         one row per point
//! DIR/gradeability/soil=<id>/part-<I>-of-<N>.parquet   one row per group
//! DIR/shards/<I>-of-<N>.json                           shard I is complete: its parts'
//!                                                      rows, sizes and SHA-256
//! DIR/.staging/<I>-of-<N>/<pid>-<nanos>@<host>/        a running shard's files, unfinished
//! ```
//!
//! `<id>` is the soil as the map names it, with `%` and `/` percent-encoded (as hive readers
//! decode it). The `soil` column is the partition key: it is in the folder names, not in the
//! files, so `pl.scan_parquet(DIR/points, hive_partitioning=True)` and
//! `pyarrow.dataset.dataset(DIR/points, partitioning="hive")` add it.
//!
//! **Writing.** A shard first checks the folder ([`check_folder`]: a folder of another map is
//! refused, a complete shard skipped) and whether it can write there ([`preflight`]: a
//! folder, writable, with room for an estimate of the output), then computes, then writes
//! every file it will publish (its parts, its marker and, if there is none yet, the
//! manifest) into its own staging folder under `DIR/.staging/`: outside `points/` and
//! `gradeability/`, so no reader of the dataset ever lists it, and on the same filesystem, so
//! the renames into place are atomic. Only when every byte is written and synced does it
//! publish: the manifest (a hard link, which fails if another shard was first, after which
//! the one in place must be equal), then the parts, then the marker. A shard that fails
//! removes its staging folder and whatever part it had already renamed: it leaves nothing
//! under a final name but the manifest (which every shard of the map shares). A shard killed
//! between two renames leaves parts without a marker; it is incomplete and computes again
//! when it is run again. A folder whose manifest has another hash or another N, or records
//! other code (another executable or other registered models, [`crate::io::provenance`]),
//! is refused before anything is computed or written.
//!
//! **Resuming.** A shard is complete, and skipped, only when its marker verifies: every part
//! it lists has the recorded size and SHA-256, a Parquet footer with the recorded row count,
//! and the rows add up to the shard's points and groups in the manifest. Anything else (a
//! truncated or changed part, a missing one, an unreadable marker) computes the shard again.
//!
//! **Stale staging.** A run removes its staging folder whatever its outcome; a killed run's
//! is removed by the next run of the same shard (a shard runs once at a time), by any run
//! on the same host once that process is gone, and by `tractive map-check --repair`.
//!
//! **Fault hooks.** The writer's I/O goes through a [`Disk`], which in this module's tests
//! fails with ENOSPC after a given number of bytes, so every stage's failure is tested
//! without a mount. The environment variable [`ABORT_AT_ENV`] (test-only) aborts the
//! process at a named stage of the writer, as a kill would.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use polars::prelude::*;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use vehicle::{MAX_AXLES, WheelSteady};

use crate::engine::map::{GradeabilityRow, Group, GroupResult, MapSpec, PointRow};
use crate::io::files::KeepError;
use crate::io::mapfile::MapFile;
use crate::io::provenance::ModelsIdentity;
use crate::io::table::{Table, TableError};
use crate::io::tables::{LOAD_COLS, PULL_COLS, SINKAGE_COLS, SLIP_COLS, with_per_axle};

/// The manifest's format tag.
pub const MANIFEST_FORMAT: &str = "tractive-map";

/// The version of the folder's layout, its manifest and its markers. Version 2 stages outside
/// the tables and records each part's rows, size and SHA-256 in the marker; a folder of
/// another version is refused, never mixed.
pub const FORMAT_VERSION: u32 = 2;

/// The staging folder of a map output, `DIR/.staging`.
pub const STAGING: &str = ".staging";

/// Test-only: when this environment variable names a stage of the map writer
/// (`before-staging`, `between-renames`, `before-marker`), the writer aborts the process
/// there, as a kill would, so that the fault tests can resume from each stage. Nothing else
/// reads it; never set it for a real run.
pub const ABORT_AT_ENV: &str = "TRACTIVE_TEST_ABORT_AT";

/// Free space asked for beyond the estimate of a shard's output: the estimate times this.
pub const SPACE_MARGIN: u64 = 2;

/// `DIR/manifest.json`: what the map is and which shard owns which points.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_FORMAT`].
    pub format: String,
    /// [`FORMAT_VERSION`].
    pub format_version: u32,
    /// The map's name (its file stem).
    pub map: String,
    /// The crate version that computed it.
    pub tractive_version: String,
    /// SHA-256 of the resolved parameters ([`MapFile::parameters_sha256`]).
    pub parameters_sha256: String,
    /// Number of shards `N`.
    pub shards: usize,
    /// Number of points.
    pub points: usize,
    /// Number of groups (gradeability rows).
    pub groups: usize,
    /// The soils' partition values, in map order.
    pub soils: Vec<String>,
    /// The point ids of each shard.
    pub shard_points: Vec<Vec<u32>>,
    /// The group ids of each shard.
    pub shard_groups: Vec<Vec<u32>>,
    /// The code that computes it: the registered models and the executable's SHA-256
    /// ([`crate::io::provenance`]); a shard resumes only under the same. `None` in a manifest
    /// written before it was recorded (such a folder is refused).
    #[serde(default)]
    pub models: Option<ModelsIdentity>,
}

impl Manifest {
    /// The manifest of `map` split into `n` shards, computed by the code `models`.
    pub fn new(map: &MapFile, n: usize, models: ModelsIdentity) -> Self {
        let spec = &map.spec;
        let n_groups = spec.groups().len();
        let shard_groups = spec.shards(n);
        let shard_points = shard_groups
            .iter()
            .map(|gs| {
                gs.iter()
                    .flat_map(|&g| (0..spec.grades_pct.len()).map(move |k| spec.point_id(g, k)))
                    .collect()
            })
            .collect();
        Self {
            format: MANIFEST_FORMAT.into(),
            format_version: FORMAT_VERSION,
            map: spec.name.clone(),
            tractive_version: env!("CARGO_PKG_VERSION").into(),
            parameters_sha256: map.parameters_sha256.clone(),
            shards: n,
            points: spec.n_points(),
            groups: n_groups,
            soils: spec
                .soils
                .iter()
                .map(|s| partition_value(&s.name))
                .collect(),
            shard_points,
            shard_groups,
            models: Some(models),
        }
    }
}

/// One published file of a shard, as its marker records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartRecord {
    /// The file, relative to `DIR`.
    pub path: String,
    /// Its rows.
    pub rows: usize,
    /// Its size in bytes.
    pub bytes: u64,
    /// SHA-256 of its bytes (hex).
    pub sha256: String,
}

/// A completion marker `DIR/shards/<I>-of-<N>.json`, written last.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardMarker {
    /// [`FORMAT_VERSION`].
    pub format_version: u32,
    /// The shard `I`.
    pub shard: usize,
    /// `N`.
    pub shards: usize,
    /// The map's hash.
    pub parameters_sha256: String,
    /// Points written.
    pub points: usize,
    /// The files written.
    pub files: Vec<PartRecord>,
}

/// Why a map folder cannot be written or checked.
#[derive(Debug, thiserror::Error)]
pub enum MapDirError {
    /// The folder holds another map's shards (another hash or another N): never mixed.
    #[error(
        "{}: the folder holds another map's output ({found}); this run is {expected}: use \
         another --out folder, or remove this one",
        dir.display()
    )]
    Foreign {
        /// The folder.
        dir: PathBuf,
        /// What is there.
        found: String,
        /// What this run would write.
        expected: String,
    },
    /// A manifest of another format version.
    #[error(
        "{}: a map output of format {found}; this tractive reads and writes \
         {MANIFEST_FORMAT} version {FORMAT_VERSION}: use another --out folder",
        path.display()
    )]
    Format {
        /// The manifest.
        path: PathBuf,
        /// Its format and version.
        found: String,
    },
    /// The folder holds this map computed by other code (another executable or other
    /// registered models): never resumed, since its rows might differ.
    #[error(
        "{}: the folder holds this map computed by other code: {}; a map is resumed only by \
         the binary and models that began it: use another --out folder, or remove this one",
        dir.display(),
        changes.join("; ")
    )]
    ModelsChanged {
        /// The folder.
        dir: PathBuf,
        /// What changed, one phrase each.
        changes: Vec<String>,
    },
    /// The folder is not a map output (no manifest).
    #[error("{}: not a map output folder (no manifest.json)", dir.display())]
    NotAMap {
        /// The folder.
        dir: PathBuf,
    },
    /// `--out` names a file, or a path below one.
    #[error("{}: not a folder ({}), so the map cannot be written there", dir.display(), file.display())]
    NotAFolder {
        /// The output folder.
        dir: PathBuf,
        /// The file in the way.
        file: PathBuf,
    },
    /// Not enough free space for the estimate of the output.
    #[error(
        "{}: {available} bytes free, but this shard's output is estimated at {estimate} bytes \
         and {SPACE_MARGIN} times that is asked for: free some space or use another --out",
        dir.display()
    )]
    NoSpace {
        /// The output folder.
        dir: PathBuf,
        /// Free bytes for this user.
        available: u64,
        /// The estimate of the output, bytes.
        estimate: u64,
    },
    /// A manifest or marker that cannot be read, or a part file whose contents are wrong.
    #[error("{}: {problem}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// An I/O operation failed.
    #[error("{op} {}: {source}", path.display())]
    Io {
        /// What was being done (`writing`, `renaming ... to`).
        op: String,
        /// The path it was done to.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A table could not be built.
    #[error(transparent)]
    Table(#[from] TableError),
}

impl MapDirError {
    /// Whether the error is the user's input (a foreign, missing or misnamed map folder,
    /// exit 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(
            self,
            Self::Foreign { .. }
                | Self::ModelsChanged { .. }
                | Self::NotAMap { .. }
                | Self::Format { .. }
                | Self::NotAFolder { .. }
        )
    }
}

/// The hive partition value of a soil id: `%` and `/` percent-encoded.
pub fn partition_value(soil: &str) -> String {
    soil.replace('%', "%25").replace('/', "%2F")
}

/// An I/O error of `op` on `path`.
fn io_err<'a>(op: &'a str, path: &'a Path) -> impl Fn(std::io::Error) -> MapDirError + 'a {
    move |source| MapDirError::Io {
        op: op.to_owned(),
        path: path.to_owned(),
        source,
    }
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, MapDirError> {
    let text = std::fs::read_to_string(path).map_err(io_err("reading", path))?;
    serde_json::from_str(&text).map_err(|e| MapDirError::Unreadable {
        path: path.to_owned(),
        problem: e.to_string(),
    })
}

/// The manifest of `dir`, if it has one. A manifest of another format or version is a
/// [`MapDirError::Format`].
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>, MapDirError> {
    let path = dir.join("manifest.json");
    if !path.exists() {
        return Ok(None);
    }
    let value: serde_json::Value = read_json(&path)?;
    let format = value.get("format").and_then(|v| v.as_str()).unwrap_or("?");
    let version = value
        .get("format_version")
        .and_then(serde_json::Value::as_u64);
    if format != MANIFEST_FORMAT || version != Some(u64::from(FORMAT_VERSION)) {
        return Err(MapDirError::Format {
            found: match version {
                Some(v) => format!("{format} version {v}"),
                None => format!("{format} (no format_version)"),
            },
            path,
        });
    }
    serde_json::from_value(value)
        .map(Some)
        .map_err(|e| MapDirError::Unreadable {
            path,
            problem: e.to_string(),
        })
}

fn describe(m: &Manifest) -> String {
    format!(
        "map `{}`, parameters {}, {} shards",
        m.map,
        &m.parameters_sha256[..m.parameters_sha256.len().min(12)],
        m.shards
    )
}

/// Why `found` (in `dir`) is not `expected`: another map (hash, N, points), or the same map
/// computed by other code, naming what changed.
fn refusal(dir: &Path, found: &Manifest, expected: &Manifest) -> MapDirError {
    let same_map = Manifest {
        models: expected.models.clone(),
        ..found.clone()
    } == *expected;
    match &expected.models {
        Some(now) if same_map => MapDirError::ModelsChanged {
            dir: dir.to_owned(),
            changes: ModelsIdentity::changes(found.models.as_ref(), now),
        },
        _ => MapDirError::Foreign {
            dir: dir.to_owned(),
            found: describe(found),
            expected: describe(expected),
        },
    }
}

/// What a shard finds in its output folder before it computes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FolderState {
    /// Nothing of this shard yet: compute.
    Open,
    /// This shard has a marker that does not verify (the problem, naming the file): compute
    /// again.
    Invalid(String),
    /// This shard is complete (its marker verifies): skip.
    Complete(ShardMarker),
}

/// Checks `dir` against `manifest` before shard `shard` computes: refuses a folder of
/// another map (another format, hash or N, or map files without a manifest) and finds a
/// complete shard, whose marker must verify ([`verify_marker`]). Writes nothing.
pub fn check_folder(
    dir: &Path,
    manifest: &Manifest,
    shard: usize,
) -> Result<FolderState, MapDirError> {
    match read_manifest(dir)? {
        Some(found) if found != *manifest => return Err(refusal(dir, &found, manifest)),
        Some(_) => {}
        None => {
            for sub in ["points", "gradeability", "shards"] {
                let p = dir.join(sub);
                let has_files = std::fs::read_dir(&p)
                    .map(|mut d| d.next().is_some())
                    .unwrap_or(false);
                if has_files {
                    return Err(MapDirError::Foreign {
                        dir: dir.to_owned(),
                        found: format!("map files in {sub}/ without a manifest"),
                        expected: describe(manifest),
                    });
                }
            }
            return Ok(FolderState::Open);
        }
    }
    let path = marker_path(dir, shard, manifest.shards);
    if !path.exists() {
        return Ok(FolderState::Open);
    }
    Ok(match verify_marker(dir, manifest, shard) {
        Ok(marker) => FolderState::Complete(marker),
        Err(problem) => FolderState::Invalid(problem),
    })
}

fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// Size and SHA-256 of a file.
fn file_digest(path: &Path) -> std::io::Result<(u64, String)> {
    let mut hasher = Sha256::new();
    let mut file = File::open(path)?;
    let bytes = std::io::copy(&mut file, &mut hasher)?;
    Ok((bytes, hex(&hasher.finalize())))
}

/// The row count in a Parquet file's footer.
fn footer_rows(path: &Path) -> Result<usize, String> {
    let file = File::open(path).map_err(|e| format!("opening: {e}"))?;
    ParquetReader::new(file)
        .num_rows()
        .map_err(|e| format!("reading its Parquet footer: {e}"))
}

/// Checks shard `shard`'s marker in `dir` against the files and the manifest: the marker
/// reads and names this map, shard and N; every file it lists is there with its recorded
/// size, SHA-256 and footer row count; the points' and the groups' rows are the shard's in
/// the manifest. Returns the marker, or the first problem, naming the file.
pub fn verify_marker(dir: &Path, manifest: &Manifest, shard: usize) -> Result<ShardMarker, String> {
    let path = marker_path(dir, shard, manifest.shards);
    let marker: ShardMarker = read_json(&path).map_err(|e| e.to_string())?;
    let at = path.display();
    if marker.format_version != FORMAT_VERSION
        || marker.shard != shard
        || marker.shards != manifest.shards
        || marker.parameters_sha256 != manifest.parameters_sha256
    {
        return Err(format!("{at}: a marker of another shard, N, map or format"));
    }
    let mut rows: BTreeMap<&str, usize> = BTreeMap::new();
    for f in &marker.files {
        let p = dir.join(&f.path);
        let pd = p.display();
        let (bytes, sha) = match file_digest(&p) {
            Ok(d) => d,
            Err(e) => return Err(format!("{pd}: listed in {at}, but cannot be read: {e}")),
        };
        if bytes != f.bytes {
            return Err(format!("{pd}: {bytes} bytes, {at} records {}", f.bytes));
        }
        if sha != f.sha256 {
            return Err(format!(
                "{pd}: its SHA-256 differs from the one {at} records"
            ));
        }
        let n = footer_rows(&p).map_err(|e| format!("{pd}: {e}"))?;
        if n != f.rows {
            return Err(format!("{pd}: {n} rows, {at} records {}", f.rows));
        }
        let table = f.path.split('/').next().unwrap_or_default();
        *rows.entry(table).or_default() += n;
    }
    let want = [
        (
            "points",
            manifest.shard_points.get(shard).map_or(0, Vec::len),
        ),
        (
            "gradeability",
            manifest.shard_groups.get(shard).map_or(0, Vec::len),
        ),
    ];
    for (table, n) in want {
        let got = rows.get(table).copied().unwrap_or(0);
        if got != n {
            return Err(format!(
                "{at}: its {table} parts hold {got} rows, the manifest gives the shard {n}"
            ));
        }
    }
    Ok(marker)
}

fn marker_path(dir: &Path, shard: usize, n: usize) -> PathBuf {
    dir.join("shards").join(format!("{shard}-of-{n}.json"))
}

fn create_dir(p: &Path) -> Result<(), MapDirError> {
    std::fs::create_dir_all(p).map_err(io_err("creating the folder", p))
}

/// Persists a rename in `dir`; directories cannot be opened for syncing on every platform,
/// so a failure to open one is not an error.
fn sync_dir(dir: &Path) -> Result<(), MapDirError> {
    if let Ok(d) = File::open(dir) {
        d.sync_all().map_err(io_err("syncing the folder", dir))?;
    }
    Ok(())
}

/// Where a map's bytes go: the files themselves, or, in this module's tests, files that
/// fail with ENOSPC once a number of bytes has been written in all (the fault hook).
#[derive(Debug, Clone, Default)]
pub struct Disk {
    /// Bytes left before the writes fail; `None` for the real disk.
    budget: Option<std::sync::Arc<std::sync::atomic::AtomicU64>>,
}

impl Disk {
    /// A disk that is full after `bytes` more bytes.
    #[cfg(test)]
    fn full_after(bytes: u64) -> Self {
        Self {
            budget: Some(std::sync::Arc::new(std::sync::atomic::AtomicU64::new(
                bytes,
            ))),
        }
    }
}

/// A staged file being written: counts and hashes its bytes, and spends the disk's budget.
struct StagedWriter<'a> {
    file: std::io::BufWriter<File>,
    hasher: Sha256,
    bytes: u64,
    disk: &'a Disk,
}

impl std::io::Write for StagedWriter<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut n = buf.len();
        if let Some(budget) = &self.disk.budget {
            use std::sync::atomic::Ordering;
            let left = budget.load(Ordering::SeqCst);
            if left == 0 && n > 0 {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::StorageFull,
                    "No space left on device (the test's full disk)",
                ));
            }
            n = n.min(usize::try_from(left).unwrap_or(usize::MAX));
            budget.fetch_sub(n as u64, Ordering::SeqCst);
        }
        let n = self.file.write(&buf[..n])?;
        self.hasher.update(&buf[..n]);
        self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// A file written into the staging folder, ready to be renamed into place.
#[derive(Debug)]
struct Staged {
    staged: PathBuf,
    rel: String,
    bytes: u64,
    sha256: String,
}

/// The host name, for staging folders: several hosts write into one folder, and a process
/// id is only meaningful on its own.
fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|h| h.trim().to_owned())
        .filter(|h| !h.is_empty() && !h.contains(['/', '@']))
        .unwrap_or_else(|| "localhost".into())
}

/// This run's staging folder `DIR/.staging/<I>-of-<N>/<pid>-<nanos>@<host>`.
struct Staging<'a> {
    dir: PathBuf,
    disk: &'a Disk,
}

impl<'a> Staging<'a> {
    fn new(out: &Path, shard: usize, n: usize, disk: &'a Disk) -> Result<Self, MapDirError> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let dir = out
            .join(STAGING)
            .join(format!("{shard}-of-{n}"))
            .join(format!("{}-{nanos}@{}", std::process::id(), host_name()));
        create_dir(&dir)?;
        Ok(Self { dir, disk })
    }

    /// Writes the file that will be `DIR/<rel>` with `write`, flushed and synced.
    fn stage(
        &self,
        rel: &str,
        write: impl FnOnce(&mut dyn std::io::Write) -> Result<(), MapDirError>,
    ) -> Result<Staged, MapDirError> {
        let staged = self.dir.join(format!("{}.tmp", rel.replace('/', "+")));
        let file = File::create(&staged).map_err(io_err("creating", &staged))?;
        let mut w = KeepError::new(StagedWriter {
            file: std::io::BufWriter::new(file),
            hasher: Sha256::new(),
            bytes: 0,
            disk: self.disk,
        });
        let written = write(&mut w).and_then(|()| w.flush().map_err(io_err("writing", &staged)));
        if let Err(e) = written {
            return Err(match w.take_error() {
                Some(source) => io_err("writing", &staged)(source),
                None => e,
            });
        }
        let StagedWriter {
            file,
            hasher,
            bytes,
            ..
        } = w.into_inner();
        let file = file
            .into_inner()
            .map_err(|e| io_err("writing", &staged)(e.into_error()))?;
        file.sync_all().map_err(io_err("syncing", &staged))?;
        Ok(Staged {
            rel: rel.to_owned(),
            bytes,
            sha256: hex(&hasher.finalize()),
            staged,
        })
    }

    fn remove(&self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// Aborts the process at `stage` when [`ABORT_AT_ENV`] names it (test-only).
fn abort_at(stage: &str) {
    if std::env::var_os(ABORT_AT_ENV).is_some_and(|v| v == stage) {
        eprintln!("tractive: aborting at `{stage}` ({ABORT_AT_ENV}, a test hook)");
        std::process::abort();
    }
}

/// Whether a process of this host is alive: `/proc/<pid>` exists. Only answers where
/// `/proc/self` does (Linux); elsewhere every process counts as alive.
fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.join("self").exists() || pid == std::process::id() || proc.join(pid.to_string()).exists()
}

/// Removes stale staging folders of `dir` before shard `shard` of `n` runs: every one of
/// this shard (a shard runs once at a time, so they are a killed run's), and those of other
/// shards, and the write probes of [`preflight`] (`probe-<pid>@<host>`), left by a process of
/// this host that is gone. Returns the removed paths.
pub fn remove_stale_staging(
    dir: &Path,
    shard: usize,
    n: usize,
) -> Result<Vec<PathBuf>, MapDirError> {
    let host = host_name();
    remove_staging_where(dir, |name, run| {
        if name == format!("{shard}-of-{n}") {
            return true;
        }
        let Some((pid_time, run_host)) = run.split_once('@') else {
            return false;
        };
        let pid_time = pid_time.strip_prefix("probe-").unwrap_or(pid_time);
        let pid = pid_time.split('-').next().and_then(|p| p.parse().ok());
        run_host == host && pid.is_some_and(|p| !alive(p))
    })
}

/// Removes every staging folder of `dir` (`tractive map-check --repair`: while no shard of
/// the map runs). Returns the removed folders.
pub fn remove_all_staging(dir: &Path) -> Result<Vec<PathBuf>, MapDirError> {
    remove_staging_where(dir, |_, _| true)
}

/// Removes the run folders `DIR/.staging/<shard>/<run>` for which `stale(shard, run)`, and
/// the files `DIR/.staging/<file>` for which `stale("", file)`.
fn remove_staging_where(
    dir: &Path,
    stale: impl Fn(&str, &str) -> bool,
) -> Result<Vec<PathBuf>, MapDirError> {
    let root = dir.join(STAGING);
    let mut removed = Vec::new();
    let Ok(shards) = std::fs::read_dir(&root) else {
        return Ok(removed);
    };
    for s in shards {
        let s = s.map_err(io_err("listing", &root))?;
        let shard_dir = s.path();
        if !shard_dir.is_dir() {
            if stale("", &s.file_name().to_string_lossy()) {
                remove_path(&shard_dir, &mut removed)?;
            }
            continue;
        }
        let shard_name = s.file_name().to_string_lossy().into_owned();
        let runs = std::fs::read_dir(&shard_dir).map_err(io_err("listing", &shard_dir))?;
        for r in runs {
            let r = r.map_err(io_err("listing", &shard_dir))?;
            if stale(&shard_name, &r.file_name().to_string_lossy()) {
                remove_path(&r.path(), &mut removed)?;
            }
        }
    }
    removed.sort();
    Ok(removed)
}

fn remove_path(p: &Path, removed: &mut Vec<PathBuf>) -> Result<(), MapDirError> {
    let r = if p.is_dir() {
        std::fs::remove_dir_all(p)
    } else {
        std::fs::remove_file(p)
    };
    match r {
        Ok(()) => removed.push(p.to_owned()),
        // Another run removed it first.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(io_err("removing", p)(e)),
    }
    Ok(())
}

/// Files under `DIR/.staging` (of running or killed shards).
pub fn staging_files(dir: &Path) -> usize {
    fn count(p: &Path) -> usize {
        std::fs::read_dir(p).map_or(0, |d| {
            d.flatten()
                .map(|e| {
                    let p = e.path();
                    if p.is_dir() { count(&p) } else { 1 }
                })
                .sum()
        })
    }
    count(&dir.join(STAGING))
}

/// The bytes shard `shard` of `manifest` will write, over-estimated: 16 bytes a cell of
/// every table's columns, 64 KiB a file for the footer and metadata, and the manifest's and
/// the marker's text.
pub fn estimate_bytes(spec: &MapSpec, manifest: &Manifest, shard: usize) -> u64 {
    let cols = |t: Table| t.columns().len() as u64;
    let point_cols = cols(points_table(spec, &[]));
    let group_cols = cols(gradeability_table(spec, &[]));
    let points = manifest.shard_points.get(shard).map_or(0, Vec::len) as u64;
    let groups = manifest.shard_groups.get(shard).map_or(0, Vec::len) as u64;
    let files = 2 * spec.soils.len() as u64;
    let ids = (manifest.points + manifest.groups) as u64;
    16 * (points * point_cols + groups * group_cols) + files * 65_536 + 12 * ids + 65_536
}

/// What [`preflight`] found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Preflight {
    /// Free bytes of the output's filesystem for this user.
    pub available: u64,
    /// [`estimate_bytes`].
    pub estimate: u64,
}

/// Checks, before shard `shard` computes, that it can write into `dir`: `dir` is a folder
/// or can be created as one (no file in the way), its filesystem has [`SPACE_MARGIN`] times
/// the [`estimate_bytes`] free, and a file can be written and synced in its staging folder.
/// Creates `dir` and `dir/.staging` if they are missing.
pub fn preflight(
    dir: &Path,
    spec: &MapSpec,
    manifest: &Manifest,
    shard: usize,
) -> Result<Preflight, MapDirError> {
    // The nearest existing ancestor must be a folder.
    let mut existing = dir.to_owned();
    while !existing.exists() {
        match existing.parent() {
            Some(p) if !p.as_os_str().is_empty() => existing = p.to_owned(),
            _ => {
                existing = PathBuf::from(".");
                break;
            }
        }
    }
    if !existing.is_dir() {
        return Err(MapDirError::NotAFolder {
            dir: dir.to_owned(),
            file: existing,
        });
    }
    let estimate = estimate_bytes(spec, manifest, shard);
    let available = available_space(&existing)?;
    if available < SPACE_MARGIN.saturating_mul(estimate) {
        return Err(MapDirError::NoSpace {
            dir: dir.to_owned(),
            available,
            estimate,
        });
    }
    create_dir(&dir.join(STAGING))?;
    let probe = dir
        .join(STAGING)
        .join(format!("probe-{}@{}", std::process::id(), host_name()));
    let written = File::create(&probe)
        .and_then(|mut f| {
            f.write_all(b"tractive")?;
            f.sync_all()
        })
        .map_err(io_err("writing a test file", &probe));
    let _ = std::fs::remove_file(&probe);
    written?;
    Ok(Preflight {
        available,
        estimate,
    })
}

/// Free bytes for this user on the filesystem of `path` (statvfs).
#[cfg(unix)]
fn available_space(path: &Path) -> Result<u64, MapDirError> {
    let st = rustix::fs::statvfs(path)
        .map_err(|e| io_err("reading the free space of", path)(e.into()))?;
    Ok(st.f_bavail.saturating_mul(st.f_frsize))
}

/// Free bytes: not known here (no statvfs), so not checked.
#[cfg(not(unix))]
fn available_space(_path: &Path) -> Result<u64, MapDirError> {
    Ok(u64::MAX)
}

fn opt(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite())
}

/// The columns naming a row's vehicle and tire.
fn with_names(table: Table, spec: &MapSpec, groups: &[&Group]) -> Table {
    table
        .str(
            "vehicle",
            groups
                .iter()
                .map(|g| spec.vehicles[g.vehicle].name.clone())
                .collect(),
        )
        .str(
            "tire",
            groups.iter().map(|_| spec.tire.name.clone()).collect(),
        )
}

/// Per-axle column names of the map, axle `k` (1-based) at index `k − 1`.
const DISTRIBUTION_COLS: [&str; MAX_AXLES] = [
    "fixed_distribution_1_pct",
    "fixed_distribution_2_pct",
    "fixed_distribution_3_pct",
    "fixed_distribution_4_pct",
    "fixed_distribution_5_pct",
];

/// One wheel of axle `k` (0-based) at a point's steady state.
fn axle_wheel(r: &PointRow, k: usize) -> Option<WheelSteady> {
    let s = r.assessment.steady.as_ref()?;
    s.axles().get(k).map(|a| a.wheel)
}

/// The columns of a row's group settings: speed, inflation and split policy; in a map with
/// a vehicle of three or more axles also the axle count and the fixed distribution.
fn with_settings(table: Table, spec: &MapSpec, groups: &[&Group]) -> Table {
    let table = table
        .f64_all(
            "speed_kmh",
            "km/h",
            groups.iter().map(|g| spec.speeds_kmh[g.speed]).collect(),
        )
        .f64_all(
            "inflation_kpa",
            "kPa",
            groups
                .iter()
                .map(|g| spec.inflations_kpa[g.inflation])
                .collect(),
        )
        .str(
            "policy",
            groups
                .iter()
                .map(|g| g.policy.as_str().to_owned())
                .collect(),
        )
        .f64(
            "fixed_split_pct",
            "%",
            groups
                .iter()
                .map(|g| opt(g.policy.fixed_split_pct()))
                .collect(),
        );
    let max_axles = spec.max_axles();
    if max_axles <= 2 {
        return table;
    }
    let mut table = table.u32(
        "axles",
        "-",
        groups
            .iter()
            .map(|g| spec.vehicles[g.vehicle].chassis.axle_count() as u32)
            .collect(),
    );
    for (k, name) in DISTRIBUTION_COLS.iter().enumerate().take(max_axles) {
        table = table.f64(
            name,
            "%",
            groups
                .iter()
                .map(|g| {
                    g.policy
                        .distribution()
                        .and_then(|d| d.shares().get(k).map(|s| 100.0 * s))
                })
                .collect(),
        );
    }
    table
}

/// The per-axle steady-state columns of a map with a vehicle of three or more axles.
fn with_axle_columns(table: Table, spec: &MapSpec, rows: &[&PointRow]) -> Table {
    let max_axles = spec.max_axles();
    if max_axles <= 2 {
        return table;
    }
    type Of = fn(&WheelSteady) -> f64;
    let fields: [(&[&'static str; MAX_AXLES], &'static str, Of); 4] = [
        (&SLIP_COLS, "-", |w| w.slip),
        (&SINKAGE_COLS, "m", |w| w.sinkage_m),
        (&PULL_COLS, "N", |w| w.drawbar_pull_n),
        (&LOAD_COLS, "N", |w| w.load_n),
    ];
    with_per_axle(table, max_axles, &fields, rows, |r, k, of| {
        opt(axle_wheel(r, k).map(|w| of(&w)))
    })
}

/// The points table (without the `soil` partition key).
pub fn points_table(spec: &MapSpec, rows: &[&PointRow]) -> Table {
    let col = |f: &dyn Fn(&PointRow) -> Option<f64>| rows.iter().map(|r| opt(f(r))).collect();
    // The front and rear columns: a two-axle point's (one with a split).
    let wheel = |r: &PointRow, k: usize| r.assessment.split_rear_pct.and_then(|_| axle_wheel(r, k));
    let res = |r: &PointRow| r.assessment.reserve;
    let groups: Vec<&Group> = rows.iter().map(|r| &r.group).collect();
    let ids = Table::new()
        .u32("point_id", "-", rows.iter().map(|r| r.point_id).collect())
        .u32("group_id", "-", rows.iter().map(|r| r.group.id).collect());
    let named = with_names(ids, spec, &groups).f64_all(
        "grade_pct",
        "%",
        rows.iter().map(|r| r.grade_pct).collect(),
    );
    let table = with_settings(named, spec, &groups)
        .str(
            "status",
            rows.iter()
                .map(|r| r.assessment.status.to_owned())
                .collect(),
        )
        .f64("split_rear_pct", "%", col(&|r| r.assessment.split_rear_pct))
        .f64("power_w", "W", col(&|r| r.assessment.power_w()))
        .f64(
            "torque_total_nm",
            "N*m",
            col(&|r| r.assessment.torque_total_nm()),
        )
        .f64("slip_front", "-", col(&|r| wheel(r, 0).map(|w| w.slip)))
        .f64("slip_rear", "-", col(&|r| wheel(r, 1).map(|w| w.slip)))
        .f64(
            "sinkage_front_m",
            "m",
            col(&|r| wheel(r, 0).map(|w| w.sinkage_m)),
        )
        .f64(
            "sinkage_rear_m",
            "m",
            col(&|r| wheel(r, 1).map(|w| w.sinkage_m)),
        )
        .f64(
            "drawbar_pull_front_n",
            "N",
            col(&|r| wheel(r, 0).map(|w| w.drawbar_pull_n)),
        )
        .f64(
            "drawbar_pull_rear_n",
            "N",
            col(&|r| wheel(r, 1).map(|w| w.drawbar_pull_n)),
        )
        .f64("load_front_n", "N", col(&|r| wheel(r, 0).map(|w| w.load_n)))
        .f64("load_rear_n", "N", col(&|r| wheel(r, 1).map(|w| w.load_n)))
        .f64("reserve_n", "N", col(&|r| res(r).map(|x| x.reserve_n)))
        .f64(
            "reserve_split_rear_pct",
            "%",
            col(&|r| res(r).and_then(|x| x.split_rear_pct)),
        )
        .f64(
            "reserve_torque_nm",
            "N*m",
            col(&|r| res(r).map(|x| x.torque_total_nm)),
        )
        .str(
            "reserve_limit",
            rows.iter()
                .map(|r| res(r).map_or("none", |x| x.limit).to_owned())
                .collect(),
        );
    with_axle_columns(table, spec, rows)
}

/// The gradeability table (without the `soil` partition key).
pub fn gradeability_table(spec: &MapSpec, rows: &[&GradeabilityRow]) -> Table {
    let col =
        |f: &dyn Fn(&GradeabilityRow) -> Option<f64>| rows.iter().map(|r| opt(f(r))).collect();
    let groups: Vec<&Group> = rows.iter().map(|r| &r.group).collect();
    let ids = Table::new().u32("group_id", "-", rows.iter().map(|r| r.group.id).collect());
    with_settings(with_names(ids, spec, &groups), spec, &groups)
        .str("status", rows.iter().map(|r| r.status.to_owned()).collect())
        .f64("gradeability_pct", "%", col(&|r| r.gradeability_pct))
        .f64("bracket_low_pct", "%", col(&|r| r.bracket_pct.0))
        .f64("bracket_high_pct", "%", col(&|r| r.bracket_pct.1))
        .str(
            "limit",
            rows.iter()
                .map(|r| r.limit.unwrap_or("none").to_owned())
                .collect(),
        )
        .f64(
            "split_rear_pct",
            "%",
            col(&|r| r.reserve_at.and_then(|x| x.split_rear_pct)),
        )
        .f64(
            "reserve_n",
            "N",
            col(&|r| r.reserve_at.map(|x| x.reserve_n)),
        )
}

/// Writes shard `shard`'s results: a points part and a gradeability part per soil (those it
/// has rows of), the manifest if the folder has none, and its marker last (see the module
/// docs for the order and what a failure leaves). Returns the marker.
pub fn write_shard(
    dir: &Path,
    map: &MapFile,
    manifest: &Manifest,
    shard: usize,
    results: &[GroupResult],
) -> Result<ShardMarker, MapDirError> {
    write_shard_on(&Disk::default(), dir, map, manifest, shard, results)
}

/// [`write_shard`] on `disk`.
fn write_shard_on(
    disk: &Disk,
    dir: &Path,
    map: &MapFile,
    manifest: &Manifest,
    shard: usize,
    results: &[GroupResult],
) -> Result<ShardMarker, MapDirError> {
    abort_at("before-staging");
    let staging = Staging::new(dir, shard, manifest.shards, disk)?;
    let mut renamed = Vec::new();
    let result = stage_and_publish(&staging, &mut renamed, dir, map, manifest, shard, results);
    if result.is_err() {
        // Nothing of a failed shard stays under a final name (but a manifest, which every
        // shard of the map shares).
        for p in &renamed {
            let _ = std::fs::remove_file(p);
        }
    }
    staging.remove();
    result
}

/// The staged file of the manifest, if `dir` has none yet.
fn stage_manifest(
    staging: &Staging<'_>,
    dir: &Path,
    manifest: &Manifest,
) -> Result<Option<Staged>, MapDirError> {
    // A folder whose manifest is there and equal needs no new copy (a resume on a nearly
    // full disk must not fail on it).
    match read_manifest(dir)? {
        Some(found) if found == *manifest => return Ok(None),
        Some(found) => return Err(refusal(dir, &found, manifest)),
        None => {}
    }
    let text = serde_json::to_string_pretty(manifest).map_err(|e| MapDirError::Unreadable {
        path: dir.join("manifest.json"),
        problem: e.to_string(),
    })?;
    staging
        .stage("manifest.json", |w| {
            w.write_all(text.as_bytes())
                .map_err(io_err("writing", &staging.dir))
        })
        .map(Some)
}

/// Publishes a staged manifest: a hard link, which fails if another shard was first; then
/// the one in place must be equal.
fn publish_manifest(dir: &Path, staged: &Staged, manifest: &Manifest) -> Result<(), MapDirError> {
    let path = dir.join("manifest.json");
    match std::fs::hard_link(&staged.staged, &path) {
        Ok(()) => sync_dir(dir),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => match read_manifest(dir)? {
            Some(found) if found == *manifest => Ok(()),
            Some(found) => Err(refusal(dir, &found, manifest)),
            None => Err(MapDirError::NotAMap {
                dir: dir.to_owned(),
            }),
        },
        Err(e) => Err(MapDirError::Io {
            op: format!("linking {} to", staged.staged.display()),
            path,
            source: e,
        }),
    }
}

/// Renames a staged file to `DIR/<rel>`, creating its folder.
fn rename_into_place(dir: &Path, s: &Staged) -> Result<PathBuf, MapDirError> {
    let path = dir.join(&s.rel);
    let folder = path.parent().unwrap_or(dir);
    create_dir(folder)?;
    std::fs::rename(&s.staged, &path).map_err(|e| MapDirError::Io {
        op: format!("renaming {} to", s.staged.display()),
        path: path.clone(),
        source: e,
    })?;
    sync_dir(folder)?;
    Ok(path)
}

#[allow(clippy::too_many_arguments)]
fn stage_and_publish(
    staging: &Staging<'_>,
    renamed: &mut Vec<PathBuf>,
    dir: &Path,
    map: &MapFile,
    manifest: &Manifest,
    shard: usize,
    results: &[GroupResult],
) -> Result<ShardMarker, MapDirError> {
    let spec = &map.spec;
    let n = manifest.shards;
    let meta = vec![
        (
            "tractive.crate_version".to_owned(),
            env!("CARGO_PKG_VERSION").to_owned(),
        ),
        ("tractive.map".to_owned(), spec.name.clone()),
        (
            "tractive.parameters_sha256".to_owned(),
            map.parameters_sha256.clone(),
        ),
        ("tractive.shard".to_owned(), format!("{shard}/{n}")),
        (
            "tractive.models".to_owned(),
            serde_json::to_string(&manifest.models).unwrap_or_default(),
        ),
    ];
    let mut parts = Vec::new();
    let mut records = Vec::new();
    let mut n_points = 0;
    for (soil_index, soil) in spec.soils.iter().enumerate() {
        let key = format!("soil={}", partition_value(&soil.name));
        let part = format!("part-{shard}-of-{n}.parquet");
        let points: Vec<&PointRow> = results
            .iter()
            .filter(|g| g.gradeability.group.soil == soil_index)
            .flat_map(|g| &g.points)
            .collect();
        if points.is_empty() {
            continue;
        }
        n_points += points.len();
        let grades: Vec<&GradeabilityRow> = results
            .iter()
            .filter(|g| g.gradeability.group.soil == soil_index)
            .map(|g| &g.gradeability)
            .collect();
        for (table_dir, table) in [
            ("points", points_table(spec, &points)),
            ("gradeability", gradeability_table(spec, &grades)),
        ] {
            let rel = format!("{table_dir}/{key}/{part}");
            let staged = staging.stage(&rel, |w| {
                table.write_parquet_to(w, &meta).map_err(MapDirError::from)
            })?;
            records.push(PartRecord {
                path: rel,
                rows: table.n_rows(),
                bytes: staged.bytes,
                sha256: staged.sha256.clone(),
            });
            parts.push(staged);
        }
    }
    let marker = ShardMarker {
        format_version: FORMAT_VERSION,
        shard,
        shards: n,
        parameters_sha256: map.parameters_sha256.clone(),
        points: n_points,
        files: records,
    };
    let marker_rel = format!("shards/{shard}-of-{n}.json");
    let text = serde_json::to_string_pretty(&marker).map_err(|e| MapDirError::Unreadable {
        path: dir.join(&marker_rel),
        problem: e.to_string(),
    })?;
    let staged_marker = staging.stage(&marker_rel, |w| {
        w.write_all(text.as_bytes())
            .map_err(io_err("writing", &staging.dir))
    })?;
    let staged_manifest = stage_manifest(staging, dir, manifest)?;

    // Every byte is written and synced: publish.
    if let Some(m) = &staged_manifest {
        publish_manifest(dir, m, manifest)?;
    }
    // A marker of this shard that is there did not verify: it goes before its parts are
    // replaced.
    let old_marker = dir.join(&marker_rel);
    match std::fs::remove_file(&old_marker) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(io_err("removing", &old_marker)(e)),
    }
    for (k, s) in parts.iter().enumerate() {
        renamed.push(rename_into_place(dir, s)?);
        if k == 0 {
            abort_at("between-renames");
        }
    }
    abort_at("before-marker");
    rename_into_place(dir, &staged_marker)?;
    Ok(marker)
}

/// The part files under `dir/<table>/soil=*/`: `(soil value, shard, N, path)`, sorted.
pub fn part_files(
    dir: &Path,
    table: &str,
) -> Result<Vec<(String, usize, usize, PathBuf)>, MapDirError> {
    Ok(table_entries(dir, table)?.0)
}

/// Parses `part-<I>-of-<N>.parquet`.
fn parse_part(name: &str) -> Option<(usize, usize)> {
    let (i, n) = name
        .strip_prefix("part-")?
        .strip_suffix(".parquet")?
        .split_once("-of-")?;
    Some((i.parse().ok()?, n.parse().ok()?))
}

/// The part files under `dir/<table>/soil=*/` (as [`part_files`]) and every other entry of
/// the table's folders (which a hive reader would take or trip over), sorted.
#[allow(clippy::type_complexity)]
fn table_entries(
    dir: &Path,
    table: &str,
) -> Result<(Vec<(String, usize, usize, PathBuf)>, Vec<PathBuf>), MapDirError> {
    let root = dir.join(table);
    let mut parts = Vec::new();
    let mut stray = Vec::new();
    let Ok(entries) = std::fs::read_dir(&root) else {
        return Ok((parts, stray));
    };
    for entry in entries {
        let entry = entry.map_err(io_err("listing", &root))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let sub = entry.path();
        let Some(soil) = name.strip_prefix("soil=").filter(|_| sub.is_dir()) else {
            stray.push(sub);
            continue;
        };
        for f in std::fs::read_dir(&sub).map_err(io_err("listing", &sub))? {
            let f = f.map_err(io_err("listing", &sub))?;
            let fname = f.file_name().to_string_lossy().into_owned();
            match parse_part(&fname) {
                Some((i, n)) if f.path().is_file() => {
                    parts.push((soil.to_owned(), i, n, f.path()));
                }
                _ => stray.push(f.path()),
            }
        }
    }
    parts.sort();
    stray.sort();
    Ok((parts, stray))
}

/// The result of [`check_map`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CheckReport {
    /// Points of the manifest.
    pub expected_points: usize,
    /// Point rows found.
    pub found_points: usize,
    /// Manifest points with no row.
    pub missing_points: Vec<u32>,
    /// Points with more than one row.
    pub duplicate_points: Vec<u32>,
    /// Rows of points the manifest does not have.
    pub unknown_points: Vec<u32>,
    /// Groups with no gradeability row, or more than one.
    pub bad_groups: Vec<u32>,
    /// Part files of another N.
    pub foreign_files: Vec<PathBuf>,
    /// Part files that cannot be read, with the reason.
    pub unreadable_files: Vec<(PathBuf, String)>,
    /// Files in the tables' folders that are not part files (a hive reader would take them,
    /// or fail on them).
    pub stray_files: Vec<PathBuf>,
    /// Markers that do not verify against their files ([`verify_marker`]), the problem
    /// naming the file.
    pub bad_markers: Vec<String>,
    /// Shards with a marker that verifies.
    pub complete_shards: usize,
    /// Shards of the manifest.
    pub shards: usize,
    /// Files in `DIR/.staging` (of a running shard, or of a killed one: not read by
    /// anyone; `map-check --repair` removes them).
    pub staging_files: usize,
}

impl CheckReport {
    /// Whether every point is there exactly once, every marker verifies and nothing else is
    /// in the tables' folders.
    pub fn ok(&self) -> bool {
        self.missing_points.is_empty()
            && self.duplicate_points.is_empty()
            && self.unknown_points.is_empty()
            && self.bad_groups.is_empty()
            && self.foreign_files.is_empty()
            && self.unreadable_files.is_empty()
            && self.stray_files.is_empty()
            && self.bad_markers.is_empty()
    }
}

/// The whole of a part file, or its `columns`; errors name the file.
fn read_part(path: &Path, columns: Option<Vec<String>>) -> Result<DataFrame, MapDirError> {
    let file = File::open(path).map_err(io_err("opening", path))?;
    ParquetReader::new(file)
        .with_columns(columns)
        .finish()
        .map_err(|e| MapDirError::Unreadable {
            path: path.to_owned(),
            problem: format!("not a readable Parquet file: {e}"),
        })
}

fn read_ids(path: &Path, column: &str) -> Result<Vec<u32>, MapDirError> {
    let df = read_part(path, Some(vec![column.to_owned()]))?;
    let ids = df
        .column(column)
        .and_then(|c| c.u32().cloned())
        .map_err(|e| MapDirError::Unreadable {
            path: path.to_owned(),
            problem: format!("column `{column}`: {e}"),
        })?;
    Ok(ids.iter().flatten().collect())
}

/// Compares the rows of `dir` with its manifest: every point and group exactly once, every
/// part readable, every marker verified, no other file in the tables' folders.
pub fn check_map(dir: &Path) -> Result<CheckReport, MapDirError> {
    let manifest = read_manifest(dir)?.ok_or_else(|| MapDirError::NotAMap {
        dir: dir.to_owned(),
    })?;
    let mut report = CheckReport {
        expected_points: manifest.points,
        shards: manifest.shards,
        staging_files: staging_files(dir),
        ..CheckReport::default()
    };
    let mut counts: [BTreeMap<u32, usize>; 2] = Default::default();
    for (k, (table, column)) in [("points", "point_id"), ("gradeability", "group_id")]
        .into_iter()
        .enumerate()
    {
        let (parts, stray) = table_entries(dir, table)?;
        report.stray_files.extend(stray);
        for (_, _, n, path) in parts {
            if n != manifest.shards {
                report.foreign_files.push(path);
                continue;
            }
            match read_ids(&path, column) {
                Ok(ids) => {
                    for id in ids {
                        *counts[k].entry(id).or_default() += 1;
                        if k == 0 {
                            report.found_points += 1;
                        }
                    }
                }
                Err(MapDirError::Unreadable { path, problem }) => {
                    report.unreadable_files.push((path, problem));
                }
                Err(e) => return Err(e),
            }
        }
    }
    let [mut seen, mut groups] = counts;
    for ids in &manifest.shard_points {
        for id in ids {
            match seen.remove(id) {
                None => report.missing_points.push(*id),
                Some(1) => {}
                Some(_) => report.duplicate_points.push(*id),
            }
        }
    }
    report.unknown_points = seen.into_keys().collect();
    for ids in &manifest.shard_groups {
        for id in ids {
            if groups.remove(id) != Some(1) {
                report.bad_groups.push(*id);
            }
        }
    }
    report.bad_groups.extend(groups.into_keys());
    report.missing_points.sort_unstable();
    report.duplicate_points.sort_unstable();
    report.bad_groups.sort_unstable();
    for i in 0..manifest.shards {
        if !marker_path(dir, i, manifest.shards).exists() {
            continue;
        }
        match verify_marker(dir, &manifest, i) {
            Ok(_) => report.complete_shards += 1,
            Err(problem) => report.bad_markers.push(problem),
        }
    }
    Ok(report)
}

/// Every row of `dir/<table>/soil=*/part-*-of-<N>.parquet` (the manifest's N), with the
/// partition key as a `soil` column (percent-decoded), in file order.
pub fn read_union(dir: &Path, table: &str) -> Result<DataFrame, MapDirError> {
    let manifest = read_manifest(dir)?.ok_or_else(|| MapDirError::NotAMap {
        dir: dir.to_owned(),
    })?;
    let mut all: Option<DataFrame> = None;
    for (soil, _, n, path) in part_files(dir, table)? {
        if n != manifest.shards {
            continue;
        }
        let mut df = read_part(&path, None)?;
        let name = soil.replace("%2F", "/").replace("%25", "%");
        let h = df.height();
        df.with_column(Column::new("soil".into(), vec![name; h]))
            .map_err(TableError::from)?;
        match &mut all {
            None => all = Some(df),
            Some(a) => {
                a.vstack_mut(&df).map_err(TableError::from)?;
            }
        }
    }
    all.ok_or_else(|| MapDirError::Unreadable {
        path: dir.join(table),
        problem: "no part files".into(),
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // test code

    use super::*;
    use crate::engine::map::run_groups;
    use crate::engine::vehicle::ContactCache;
    use crate::io::mapfile::load_map;
    use crate::io::registry::Registry;

    /// Two soils, two speeds, three grades at a fixed split: four parts, a marker and a
    /// manifest, in well under a second.
    const TINY: &str = r#"# Source: test map of io/mapout.rs.
description = "tiny: SUV on sand and loam"
vehicles = ["suv_table4"]
tire = "p265_70r17"
soils = ["dry_sand_kphi_g", "moist_loam"]
grade_pct = [0.0, 10.0, 20.0]
speed_kmh = [10.0, 30.0]
inflation_kpa = [240.0]

[splits]
policy = "fixed"
fixed_pct = [50.0]
"#;

    fn temp(label: &str) -> PathBuf {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let dir = std::env::temp_dir().join(format!(
            "tractive-mapout-{label}-{}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn tiny(dir: &Path) -> (MapFile, Manifest, Vec<GroupResult>) {
        let path = dir.join("tiny.toml");
        std::fs::write(&path, TINY).unwrap();
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
        let map = load_map(&path, &data, &Registry::builtin()).unwrap();
        let models = ModelsIdentity::of_running(Registry::builtin().models()).unwrap();
        let manifest = Manifest::new(&map, 1, models);
        let groups = manifest.shard_groups[0].clone();
        let results = run_groups(&map.spec, &groups, &ContactCache::default()).unwrap();
        (map, manifest, results)
    }

    /// Every file under `dir`, relative, with its bytes.
    fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
        let mut out = BTreeMap::new();
        let mut stack = vec![dir.to_owned()];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    stack.push(p);
                } else {
                    let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                    out.insert(rel, std::fs::read(&p).unwrap());
                }
            }
        }
        out
    }

    /// A full disk at every stage (inside each part, the marker and the manifest, and at
    /// the first byte of each): an ENOSPC error naming the staged file and the operation,
    /// and nothing left in the folder, neither under a final name nor in the staging folder.
    /// Before, the error was the Parquet encoder's "Invalid thrift: transport error" without
    /// a path, and the parts written before the failure stayed readable under their final
    /// names.
    #[test]
    fn a_full_disk_at_every_stage_fails_by_name_and_leaves_nothing() {
        let root = temp("full");
        let (map, manifest, results) = tiny(&root);
        let clean = root.join("clean");
        let marker = write_shard(&clean, &map, &manifest, 0, &results).unwrap();
        assert_eq!(marker.files.len(), 4);
        let written = files(&clean);
        // The stages in the order they are written: the parts, the marker, the manifest.
        let mut sizes: Vec<u64> = marker.files.iter().map(|f| f.bytes).collect();
        sizes.push(written["shards/0-of-1.json"].len() as u64);
        sizes.push(written["manifest.json"].len() as u64);
        assert_eq!(written.len(), sizes.len(), "{:?}", written.keys());
        let total: u64 = sizes.iter().sum();
        let mut budgets = Vec::new();
        let mut start = 0;
        for s in &sizes {
            budgets.extend([start, start + s / 2, start + s - 1]);
            start += s;
        }
        for budget in budgets {
            let dir = root.join(format!("full-{budget}"));
            let disk = Disk::full_after(budget);
            let err = write_shard_on(&disk, &dir, &map, &manifest, 0, &results).unwrap_err();
            let MapDirError::Io { op, path, source } = &err else {
                panic!("budget {budget}: {err}");
            };
            assert_eq!(op, "writing", "budget {budget}: {err}");
            assert_eq!(source.kind(), std::io::ErrorKind::StorageFull, "{err}");
            assert!(path.starts_with(dir.join(STAGING)), "{err}");
            let message = err.to_string();
            assert!(
                message.contains(&path.display().to_string())
                    && message.contains("No space left on device"),
                "{message}"
            );
            assert!(
                files(&dir).is_empty(),
                "budget {budget} of {total}: left {:?}",
                files(&dir).keys()
            );
        }
        // With one byte more than the clean run wrote, the same disk succeeds, bit for bit.
        let dir = root.join("enough");
        write_shard_on(&Disk::full_after(total), &dir, &map, &manifest, 0, &results).unwrap();
        assert_eq!(files(&dir), written);
        let _ = std::fs::remove_dir_all(&root);
    }

    /// A resume into a folder whose manifest is there and equal writes no new copy of it:
    /// on a disk with room for the parts and the marker only, it succeeds. Before, every
    /// shard staged the manifest again, and failed.
    #[test]
    fn a_resume_on_a_nearly_full_disk_does_not_restage_the_manifest() {
        let root = temp("resume");
        let (map, manifest, results) = tiny(&root);
        let dir = root.join("out");
        let marker = write_shard(&dir, &map, &manifest, 0, &results).unwrap();
        let before = files(&dir);
        std::fs::remove_file(dir.join("shards/0-of-1.json")).unwrap();
        let room: u64 = marker.files.iter().map(|f| f.bytes).sum::<u64>()
            + before["shards/0-of-1.json"].len() as u64;
        write_shard_on(&Disk::full_after(room), &dir, &map, &manifest, 0, &results).unwrap();
        assert_eq!(files(&dir), before);
        assert!(matches!(
            check_folder(&dir, &manifest, 0).unwrap(),
            FolderState::Complete(_)
        ));
        let _ = std::fs::remove_dir_all(&root);
    }

    /// The estimate of a shard's output covers what it writes.
    #[test]
    fn the_space_estimate_covers_the_output() {
        let root = temp("estimate");
        let (map, manifest, results) = tiny(&root);
        let dir = root.join("out");
        write_shard(&dir, &map, &manifest, 0, &results).unwrap();
        let written: u64 = files(&dir).values().map(|b| b.len() as u64).sum();
        let estimate = estimate_bytes(&map.spec, &manifest, 0);
        assert!(estimate >= written, "{estimate} < {written}");
        let _ = std::fs::remove_dir_all(&root);
    }

    /// A marker verifies only against the files it was written with: a part cut short, or
    /// changed at the same size, makes its shard incomplete, and the problem names the file.
    #[test]
    fn a_changed_part_fails_its_marker_by_name() {
        let root = temp("verify");
        let (map, manifest, results) = tiny(&root);
        let dir = root.join("out");
        let marker = write_shard(&dir, &map, &manifest, 0, &results).unwrap();
        assert!(verify_marker(&dir, &manifest, 0).is_ok());
        let part = dir.join(&marker.files[1].path);
        let bytes = std::fs::read(&part).unwrap();
        std::fs::write(&part, &bytes[..bytes.len() / 2]).unwrap();
        let problem = verify_marker(&dir, &manifest, 0).unwrap_err();
        assert!(problem.contains(&part.display().to_string()), "{problem}");
        let mut flipped = bytes.clone();
        flipped[8] ^= 1;
        std::fs::write(&part, &flipped).unwrap();
        let problem = verify_marker(&dir, &manifest, 0).unwrap_err();
        assert!(
            problem.contains(&part.display().to_string()) && problem.contains("SHA-256"),
            "{problem}"
        );
        assert!(matches!(
            check_folder(&dir, &manifest, 0).unwrap(),
            FolderState::Invalid(_)
        ));
        let _ = std::fs::remove_dir_all(&root);
    }

    /// Stale staging: a run of shard 0 of 2 removes every staging folder of shard 0, and of
    /// other shards only those of a process of this host that is gone; a live process's and
    /// another host's stay.
    #[test]
    fn a_run_removes_only_stale_staging() {
        let dir = temp("stale");
        let host = host_name();
        let me = std::process::id();
        let run = |shard: &str, run: &str| {
            let p = dir.join(STAGING).join(shard).join(run);
            std::fs::create_dir_all(&p).unwrap();
            std::fs::write(p.join("part.tmp"), "x").unwrap();
            p
        };
        let own_shard = run("0-of-2", &format!("{me}-1@{host}"));
        let dead = run("1-of-2", &format!("{}-1@{host}", u32::MAX));
        let live = run("1-of-2", &format!("{me}-2@{host}"));
        let elsewhere = run("1-of-2", &format!("{}-3@another-host", u32::MAX));
        // The write probe of a preflight killed before it removed it.
        let probe = dir.join(STAGING).join(format!("probe-{}@{host}", u32::MAX));
        std::fs::write(&probe, "x").unwrap();
        let removed = remove_stale_staging(&dir, 0, 2).unwrap();
        let mut want = vec![own_shard, dead, probe];
        if !Path::new("/proc/self").exists() {
            // Without /proc no process counts as gone.
            want.truncate(1);
        }
        want.sort();
        assert_eq!(removed, want);
        assert!(live.exists() && elsewhere.exists());
        assert_eq!(staging_files(&dir), 2);
        let all = remove_all_staging(&dir).unwrap();
        let mut kept = vec![live, elsewhere];
        kept.sort();
        assert_eq!(all, kept);
        assert_eq!(staging_files(&dir), 0);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
