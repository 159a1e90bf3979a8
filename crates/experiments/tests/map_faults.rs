//! Map outputs under faults, through the real binary: a shard killed at each stage of its
//! writer (the test-only abort hook) resumes to the rows of a clean run and leaves nothing a
//! hive reader would take; a part truncated after its marker is found by the resume and by
//! `map-check`, by name; an `--out` that is a file is refused before anything is computed;
//! `map-check --repair` removes what killed runs staged.
#![allow(missing_docs, clippy::unwrap_used)] // test code

mod common;

use common::{EXE, code, data_dir, exe, s, text};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use experiments::io::mapout::{ABORT_AT_ENV, STAGING};

/// Two soils (two parts per table and shard), two speeds, four grades, a fixed split.
const SMALL: &str = r#"# Source: test map of crates/experiments/tests/map_faults.rs.
description = "faults: SUV on sand and loam"
vehicles = ["suv_table4"]
tire = "p265_70r17"
soils = ["dry_sand_kphi_g", "moist_loam"]
grade_pct = [0.0, 8.0, 16.0, 24.0]
speed_kmh = [10.0, 20.0, 30.0, 40.0]
inflation_kpa = [240.0]

[splits]
policy = "fixed"
fixed_pct = [50.0]
"#;

const STAGES: [&str; 3] = ["before-staging", "between-renames", "before-marker"];

fn temp_dir(label: &str) -> PathBuf {
    common::temp_dir("map-faults", label)
}

fn map_file(dir: &Path) -> PathBuf {
    let p = dir.join("faults.toml");
    std::fs::write(&p, SMALL).unwrap();
    p
}

/// `tractive map MAP --out OUT --shard I/N`, with the abort hook at `abort` if given.
fn run_map(map: &Path, out: &Path, shard: &str, abort: Option<&str>) -> Output {
    let mut c = Command::new(EXE);
    c.args(["map", s(map), "--data", s(&data_dir()), "--out", s(out)])
        .args(["--shard", shard, "--jobs", "1"]);
    match abort {
        Some(stage) => c.env(ABORT_AT_ENV, stage),
        None => c.env_remove(ABORT_AT_ENV),
    };
    c.output().unwrap()
}

/// Every file under `dir`, relative, with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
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

/// The files of the tables' folders, which hive readers list: each must be a part file.
fn table_files(dir: &Path) -> Vec<String> {
    files(dir)
        .into_keys()
        .filter(|k| k.starts_with("points/") || k.starts_with("gradeability/"))
        .collect()
}

fn is_part(rel: &str) -> bool {
    let name = rel.rsplit('/').next().unwrap();
    let soil = rel.split('/').nth(1).unwrap_or_default();
    rel.split('/').count() == 3
        && soil.starts_with("soil=")
        && name.starts_with("part-")
        && name.ends_with(".parquet")
}

/// The published files (all but the staging folder and the plots).
fn published(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    files(dir)
        .into_iter()
        .filter(|(k, _)| !k.starts_with(STAGING))
        .collect()
}

/// A shard killed at each stage of its writer leaves only part files in the tables' folders
/// (before, a kill between two renames left a `.partial-…parquet.tmp` beside the parts, on
/// which `pl.scan_parquet(DIR/points, hive_partitioning=True)` fails), staging that the next
/// run of the shard removes, and an incomplete shard that `map-check` reports; run again, the
/// folder is byte for byte a clean run's and `map-check` passes.
#[test]
fn a_shard_killed_at_each_stage_resumes_to_a_clean_run() {
    let dir = temp_dir("kill");
    let map = map_file(&dir);
    let clean = dir.join("clean");
    for shard in ["0/2", "1/2"] {
        let o = run_map(&map, &clean, shard, None);
        assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    }
    let want = published(&clean);
    assert!(want.keys().any(|k| k.ends_with(".parquet")));

    for stage in STAGES {
        let out = dir.join(stage);
        let o = run_map(&map, &out, "0/2", Some(stage));
        assert!(
            !o.status.success(),
            "{stage}: the hook did not abort: {}",
            text(&o.stdout)
        );
        assert!(text(&o.stderr).contains(stage), "{}", text(&o.stderr));
        let listed = table_files(&out);
        assert!(
            listed.iter().all(|f| is_part(f)),
            "{stage}: not part files in the tables' folders: {listed:?}"
        );
        match stage {
            "before-staging" => assert!(published(&out).is_empty(), "{stage}"),
            // The first part is in place, the marker is not.
            "between-renames" => assert_eq!(listed.len(), 1, "{stage}: {listed:?}"),
            _ => assert_eq!(listed.len(), 4, "{stage}: {listed:?}"),
        }
        assert!(!out.join("shards/0-of-2.json").exists(), "{stage}");
        if stage != "before-staging" {
            assert!(
                files(&out).keys().any(|k| k.starts_with(STAGING)),
                "{stage}: the kill left no staging to clean up"
            );
            let o = exe(&["map-check", s(&out)]);
            assert_eq!(code(&o), 1, "{stage}: {}", text(&o.stdout));
            assert!(
                text(&o.stdout).contains("missing points"),
                "{}",
                text(&o.stdout)
            );
            assert!(text(&o.stdout).contains("--repair"), "{}", text(&o.stdout));
        }
        // The other shard runs on (on this host, where the killed process is gone, it
        // removes the staging too), then the killed one again.
        for shard in ["1/2", "0/2"] {
            let o = run_map(&map, &out, shard, None);
            assert_eq!(code(&o), 0, "{stage} {shard}: {}", text(&o.stderr));
            assert!(!text(&o.stdout).contains("skipped"), "{}", text(&o.stdout));
        }
        assert!(
            !files(&out).keys().any(|k| k.starts_with(STAGING)),
            "{stage}: staging left: {:?}",
            files(&out).keys()
        );
        assert_eq!(published(&out), want, "{stage}: the resumed folder differs");
        let o = exe(&["map-check", s(&out)]);
        assert_eq!(code(&o), 0, "{stage}: {}", text(&o.stdout));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `map-check --repair` removes what a killed run staged, and only that.
#[test]
fn map_check_repair_removes_the_staging_of_a_killed_run() {
    let dir = temp_dir("repair");
    let map = map_file(&dir);
    let out = dir.join("out");
    let o = run_map(&map, &out, "1/2", None);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let o = run_map(&map, &out, "0/2", Some("between-renames"));
    assert!(!o.status.success());
    let before = published(&out);
    assert!(files(&out).len() > before.len(), "nothing staged");
    let o = exe(&["map-check", "--repair", s(&out)]);
    assert_eq!(code(&o), 1, "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("removed"), "{}", text(&o.stdout));
    assert_eq!(files(&out), before, "repair touched a published file");
    let o = run_map(&map, &out, "0/2", None);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let o = exe(&["map-check", s(&out)]);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A part truncated after its shard's marker was written: `map-check` names the file (before,
/// it said "File out of specification: The file must end with PAR1" and no file), the resume
/// computes the shard again instead of skipping it (before, "complete, skipped" forever),
/// and the folder is whole again.
#[test]
fn a_truncated_part_is_recomputed_and_named_by_map_check() {
    let dir = temp_dir("truncated");
    let map = map_file(&dir);
    let out = dir.join("out");
    let o = run_map(&map, &out, "0/1", None);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let want = published(&out);
    let part = out.join("points/soil=moist_loam/part-0-of-1.parquet");
    let bytes = std::fs::read(&part).unwrap();
    std::fs::write(&part, &bytes[..bytes.len() / 2]).unwrap();

    let o = exe(&["map-check", s(&out)]);
    assert_eq!(code(&o), 1, "{}", text(&o.stdout));
    let report = text(&o.stdout);
    assert!(
        report.contains(&part.display().to_string()) && report.contains("unreadable part"),
        "{report}"
    );
    assert!(report.contains("does not verify"), "{report}");

    let o = run_map(&map, &out, "0/1", None);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let said = text(&o.stdout);
    assert!(!said.contains("skipped"), "{said}");
    assert!(
        said.contains(&part.display().to_string()) && said.contains("computing it again"),
        "{said}"
    );
    assert_eq!(published(&out), want);
    let o = exe(&["map-check", s(&out)]);
    assert_eq!(code(&o), 0, "{}", text(&o.stdout));

    // A marker cut short is no marker: the shard is computed again.
    let marker = out.join("shards/0-of-1.json");
    std::fs::write(&marker, "{\"format_version\": 2, ").unwrap();
    let o = run_map(&map, &out, "0/1", None);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    assert!(!text(&o.stdout).contains("skipped"), "{}", text(&o.stdout));
    assert_eq!(published(&out), want);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--out` naming a file, or a path below one, is refused before anything is computed: exit
/// 2, the file named. Before, the whole map was computed first and the run then failed
/// (exit 1) creating the folder.
#[test]
fn an_out_that_is_a_file_is_refused_before_computing() {
    let dir = temp_dir("out-file");
    let map = map_file(&dir);
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    for out in [file.clone(), file.join("below")] {
        let o = run_map(&map, &out, "0/1", None);
        assert_eq!(code(&o), 2, "{}", text(&o.stderr));
        let err = text(&o.stderr);
        assert!(
            err.contains(&file.display().to_string()) && err.contains("not a folder"),
            "{err}"
        );
        assert!(
            !text(&o.stdout).contains("points"),
            "it computed first: {}",
            text(&o.stdout)
        );
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A file beside the parts that is not one (left by another tool, or an older tractive's
/// staging) is named by `map-check`: hive readers would take it or fail on it.
#[test]
fn map_check_names_a_stray_file_in_the_tables() {
    let dir = temp_dir("stray");
    let map = map_file(&dir);
    let out = dir.join("out");
    let o = run_map(&map, &out, "0/1", None);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let stray = out.join("points/soil=moist_loam/.partial-1-2-part-0-of-1.parquet.tmp");
    std::fs::write(&stray, "x").unwrap();
    let o = exe(&["map-check", s(&out)]);
    assert_eq!(code(&o), 1, "{}", text(&o.stdout));
    assert!(
        text(&o.stdout).contains(&stray.display().to_string()),
        "{}",
        text(&o.stdout)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A folder of the previous format (no `format_version` in its manifest) is refused by name.
#[test]
fn a_folder_of_another_format_is_refused_by_name() {
    let dir = temp_dir("format");
    let map = map_file(&dir);
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let manifest = out.join("manifest.json");
    std::fs::write(&manifest, "{\"format\": \"tractive-map-1\", \"shards\": 1}").unwrap();
    let o = run_map(&map, &out, "0/1", None);
    assert_eq!(code(&o), 2, "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(
        err.contains(&manifest.display().to_string()) && err.contains("tractive-map-1"),
        "{err}"
    );
    let o = exe(&["map-check", s(&out)]);
    assert_eq!(code(&o), 2, "{}", text(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}
