//! A mobility map on disk: a hive-partitioned Parquet dataset, its manifest and the
//! completion markers of its shards.
//!
//! ```text
//! DIR/manifest.json                                    the map's hash, N, who owns what
//! DIR/points/soil=<id>/part-<I>-of-<N>.parquet         one row per point
//! DIR/gradeability/soil=<id>/part-<I>-of-<N>.parquet   one row per group
//! DIR/shards/<I>-of-<N>.json                           shard I is complete
//! ```
//!
//! `<id>` is the soil as the map names it, with `%` and `/` percent-encoded (as hive readers
//! decode it). The `soil` column is the partition key: it is in the folder names, not in the
//! files, so `pl.scan_parquet(DIR/points, hive_partitioning=True)` and
//! `pyarrow.dataset.dataset(DIR/points, partitioning="hive")` add it.
//!
//! Every file is written atomically, through a hidden staging name without the `.parquet`
//! suffix (hive readers take every `*.parquet` file, hidden ones too) that is unique to the
//! process and the moment. A shard computes first, then publishes the manifest (once, by
//! whichever shard comes first: a hard link of a finished staging file, which fails if one
//! exists, after which the one in place must be equal), then writes its parts and its marker
//! last, so a shard with a marker is complete and is skipped when it runs again (a
//! re-submitted job resumes), and a shard that fails leaves nothing. A folder whose manifest
//! has another hash or another N, or records other code (another executable or other
//! registered models, [`crate::io::provenance`]), is refused before anything is computed or
//! written.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use polars::prelude::*;
use serde::{Deserialize, Serialize};

use vehicle::{MAX_AXLES, WheelSteady};

use crate::engine::map::{GradeabilityRow, Group, GroupResult, MapSpec, PointRow};
use crate::io::files::{self, FileError};
use crate::io::mapfile::MapFile;
use crate::io::provenance::ModelsIdentity;
use crate::io::table::{Table, TableError};
use crate::io::tables::{LOAD_COLS, PULL_COLS, SINKAGE_COLS, SLIP_COLS, with_per_axle};

/// The manifest's format tag.
pub const MANIFEST_FORMAT: &str = "tractive-map-1";

/// `DIR/manifest.json`: what the map is and which shard owns which points.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`MANIFEST_FORMAT`].
    pub format: String,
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

/// A completion marker `DIR/shards/<I>-of-<N>.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardMarker {
    /// The shard `I`.
    pub shard: usize,
    /// `N`.
    pub shards: usize,
    /// The map's hash.
    pub parameters_sha256: String,
    /// Points written.
    pub points: usize,
    /// The files written, relative to `DIR`.
    pub files: Vec<String>,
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
    /// A manifest or marker that cannot be read.
    #[error("{}: {problem}", path.display())]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// Writing failed.
    #[error(transparent)]
    File(#[from] FileError),
    /// A table could not be written or read.
    #[error(transparent)]
    Table(#[from] TableError),
}

impl MapDirError {
    /// Whether the error is the user's input (a foreign or missing map folder, exit 2).
    pub fn is_invalid_input(&self) -> bool {
        matches!(
            self,
            Self::Foreign { .. } | Self::ModelsChanged { .. } | Self::NotAMap { .. }
        )
    }
}

/// The hive partition value of a soil id: `%` and `/` percent-encoded.
pub fn partition_value(soil: &str) -> String {
    soil.replace('%', "%25").replace('/', "%2F")
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> FileError + Copy + '_ {
    move |source| FileError {
        path: path.to_owned(),
        source,
    }
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, MapDirError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    serde_json::from_str(&text).map_err(|e| MapDirError::Unreadable {
        path: path.to_owned(),
        problem: e.to_string(),
    })
}

/// The manifest of `dir`, if it has one.
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>, MapDirError> {
    let path = dir.join("manifest.json");
    if !path.exists() {
        return Ok(None);
    }
    read_json(&path).map(Some)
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
    /// Nothing of this map yet, or other shards of it: compute.
    Open,
    /// This shard is complete (its marker and files exist): skip.
    Complete(ShardMarker),
}

/// Checks `dir` against `manifest` before shard `shard` computes: refuses a folder of
/// another map (another hash or N, or map files without a manifest) and finds a complete
/// shard. Writes nothing.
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
    let marker_path = marker_path(dir, shard, manifest.shards);
    if marker_path.exists() {
        let marker: ShardMarker = read_json(&marker_path)?;
        let complete = marker.parameters_sha256 == manifest.parameters_sha256
            && marker.shards == manifest.shards
            && marker.shard == shard
            && marker.files.iter().all(|f| dir.join(f).is_file());
        if complete {
            return Ok(FolderState::Complete(marker));
        }
    }
    Ok(FolderState::Open)
}

/// A staging name for `name` in `folder`: hidden, without a `.parquet` suffix, and unique
/// to this process and moment (two pods of one Kubernetes index both run as process 1).
fn stage(folder: &Path, name: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    folder.join(format!(
        ".partial-{}-{nanos}-{name}.tmp",
        std::process::id()
    ))
}

/// Writes `text` to `path` through a unique staging file (see [`stage`]).
fn write_text(path: &Path, text: &str) -> Result<(), FileError> {
    let folder = path.parent().unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let staged = stage(folder, &name);
    let written = files::write_atomically(
        &staged,
        |f| std::io::Write::write_all(f, text.as_bytes()).map_err(io_err(&staged)),
        io_err(&staged),
    )
    .and_then(|()| files::commit_temp(&staged, path).map_err(io_err(path)));
    if written.is_err() {
        let _ = std::fs::remove_file(&staged);
    }
    written
}

fn marker_path(dir: &Path, shard: usize, n: usize) -> PathBuf {
    dir.join("shards").join(format!("{shard}-of-{n}.json"))
}

fn create_dir(p: &Path) -> Result<(), FileError> {
    std::fs::create_dir_all(p).map_err(io_err(p))
}

/// Publishes `manifest` in `dir` unless it is there: a finished temporary file is linked into
/// place, which fails if another shard was first; then the one in place must be equal.
pub fn publish_manifest(dir: &Path, manifest: &Manifest, shard: usize) -> Result<(), MapDirError> {
    create_dir(dir)?;
    let path = dir.join("manifest.json");
    // The shard index keeps staging names apart across nodes whose clocks and process ids
    // coincide.
    let tmp = stage(dir, &format!("shard{shard}-manifest.json"));
    let text = serde_json::to_string_pretty(manifest).map_err(|e| MapDirError::Unreadable {
        path: path.clone(),
        problem: e.to_string(),
    })?;
    files::write_atomically(
        &tmp,
        |f| std::io::Write::write_all(f, text.as_bytes()),
        |e| e,
    )
    .map_err(io_err(&tmp))?;
    let linked = std::fs::hard_link(&tmp, &path);
    let _ = std::fs::remove_file(&tmp);
    match linked {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            let found: Manifest = read_json(&path)?;
            if found == *manifest {
                Ok(())
            } else {
                Err(refusal(dir, &found, manifest))
            }
        }
        Err(e) => Err(io_err(&path)(e).into()),
    }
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

/// One wheel of axle `k` (0-based) at a point's steady state: from the distribution's
/// steady state, or for two axles axle 1 the front and axle 2 the rear.
fn axle_wheel(r: &PointRow, k: usize) -> Option<WheelSteady> {
    let a = &r.assessment;
    match (&a.steady, &a.axles) {
        (Some((_, s)), _) => match k {
            0 => Some(s.front),
            1 => Some(s.rear),
            _ => None,
        },
        (None, Some(x)) => x.axles().get(k).map(|a| a.wheel),
        (None, None) => None,
    }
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
    let s = |r: &PointRow| r.assessment.steady.as_ref().map(|x| x.1);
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
        .f64(
            "split_rear_pct",
            "%",
            col(&|r| r.assessment.steady.as_ref().map(|x| x.0)),
        )
        .f64("power_w", "W", col(&|r| r.assessment.power_w()))
        .f64(
            "torque_total_nm",
            "N*m",
            col(&|r| r.assessment.torque_total_nm()),
        )
        .f64("slip_front", "-", col(&|r| s(r).map(|x| x.front.slip)))
        .f64("slip_rear", "-", col(&|r| s(r).map(|x| x.rear.slip)))
        .f64(
            "sinkage_front_m",
            "m",
            col(&|r| s(r).map(|x| x.front.sinkage_m)),
        )
        .f64(
            "sinkage_rear_m",
            "m",
            col(&|r| s(r).map(|x| x.rear.sinkage_m)),
        )
        .f64(
            "drawbar_pull_front_n",
            "N",
            col(&|r| s(r).map(|x| x.front.drawbar_pull_n)),
        )
        .f64(
            "drawbar_pull_rear_n",
            "N",
            col(&|r| s(r).map(|x| x.rear.drawbar_pull_n)),
        )
        .f64("load_front_n", "N", col(&|r| s(r).map(|x| x.front.load_n)))
        .f64("load_rear_n", "N", col(&|r| s(r).map(|x| x.rear.load_n)))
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
/// has rows of), then its marker. Returns the marker.
pub fn write_shard(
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
    let mut files = Vec::new();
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
            let path = dir.join(&rel);
            let folder = dir.join(table_dir).join(&key);
            create_dir(&folder)?;
            // Hive readers take every `*.parquet` file of the folder, hidden ones included
            // (polars' glob does): the table is written, atomically, under a hidden name
            // without that suffix and then renamed into place, so a crash leaves nothing a
            // reader would pick up.
            let staged = stage(&folder, &part);
            let written = table
                .write_parquet(&staged, &meta)
                .map_err(MapDirError::from)
                .and_then(|()| {
                    files::commit_temp(&staged, &path)
                        .map_err(|e| MapDirError::from(io_err(&path)(e)))
                });
            if written.is_err() {
                let _ = std::fs::remove_file(&staged);
            }
            written?;
            files.push(rel);
        }
    }
    let marker = ShardMarker {
        shard,
        shards: n,
        parameters_sha256: map.parameters_sha256.clone(),
        points: n_points,
        files,
    };
    let path = marker_path(dir, shard, n);
    create_dir(&dir.join("shards"))?;
    let text = serde_json::to_string_pretty(&marker).map_err(|e| MapDirError::Unreadable {
        path: path.clone(),
        problem: e.to_string(),
    })?;
    write_text(&path, &text)?;
    Ok(marker)
}

/// The part files under `dir/<table>/soil=*/`: `(soil value, shard, N, path)`, sorted.
pub fn part_files(
    dir: &Path,
    table: &str,
) -> Result<Vec<(String, usize, usize, PathBuf)>, MapDirError> {
    let root = dir.join(table);
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(&root) else {
        return Ok(out);
    };
    for entry in entries {
        let entry = entry.map_err(io_err(&root))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(soil) = name.strip_prefix("soil=") else {
            continue;
        };
        let sub = entry.path();
        for f in std::fs::read_dir(&sub).map_err(io_err(&sub))? {
            let f = f.map_err(io_err(&sub))?;
            let fname = f.file_name().to_string_lossy().into_owned();
            let parsed = fname
                .strip_prefix("part-")
                .and_then(|r| r.strip_suffix(".parquet"))
                .and_then(|r| r.split_once("-of-"))
                .and_then(|(i, n)| Some((i.parse().ok()?, n.parse().ok()?)));
            if let Some((i, n)) = parsed {
                out.push((soil.to_owned(), i, n, f.path()));
            }
        }
    }
    out.sort();
    Ok(out)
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
    /// Shards with a completion marker.
    pub complete_shards: usize,
    /// Shards of the manifest.
    pub shards: usize,
}

impl CheckReport {
    /// Whether every point is there exactly once and nothing else is.
    pub fn ok(&self) -> bool {
        self.missing_points.is_empty()
            && self.duplicate_points.is_empty()
            && self.unknown_points.is_empty()
            && self.bad_groups.is_empty()
            && self.foreign_files.is_empty()
    }
}

fn read_ids(path: &Path, column: &str) -> Result<Vec<u32>, MapDirError> {
    let file = File::open(path).map_err(io_err(path))?;
    let df = ParquetReader::new(file)
        .with_columns(Some(vec![column.to_owned()]))
        .finish()
        .map_err(TableError::from)?;
    let ids = df
        .column(column)
        .and_then(|c| c.u32().cloned())
        .map_err(TableError::from)?;
    Ok(ids.iter().flatten().collect())
}

/// Compares the rows of `dir` with its manifest: every point and group exactly once.
pub fn check_map(dir: &Path) -> Result<CheckReport, MapDirError> {
    let manifest = read_manifest(dir)?.ok_or_else(|| MapDirError::NotAMap {
        dir: dir.to_owned(),
    })?;
    let mut report = CheckReport {
        expected_points: manifest.points,
        shards: manifest.shards,
        ..CheckReport::default()
    };
    let mut seen: BTreeMap<u32, usize> = BTreeMap::new();
    for (_, _, n, path) in part_files(dir, "points")? {
        if n != manifest.shards {
            report.foreign_files.push(path);
            continue;
        }
        for id in read_ids(&path, "point_id")? {
            *seen.entry(id).or_default() += 1;
            report.found_points += 1;
        }
    }
    let mut groups: BTreeMap<u32, usize> = BTreeMap::new();
    for (_, _, n, path) in part_files(dir, "gradeability")? {
        if n != manifest.shards {
            report.foreign_files.push(path);
            continue;
        }
        for id in read_ids(&path, "group_id")? {
            *groups.entry(id).or_default() += 1;
        }
    }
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
    report.complete_shards = (0..manifest.shards)
        .filter(|&i| marker_path(dir, i, manifest.shards).is_file())
        .count();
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
        let file = File::open(&path).map_err(io_err(&path))?;
        let mut df = ParquetReader::new(file)
            .finish()
            .map_err(TableError::from)?;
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
