//! Outputs survive faults: a figures run killed with SIGKILL in the middle leaves
//! only complete, readable tables (the old or the new one, never a partial file), and a rerun
//! completes; a write failure gives an error that names the path.
#![allow(missing_docs, clippy::unwrap_used)] // test code

mod common;

use common::{EXE, data_dir};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use polars::prelude::*;

const SINGLE_WHEEL: [&str; 7] = [
    "fig01", "fig02", "fig03", "fig04", "fig05", "fig06", "fig07",
];

fn figures(out: &Path, quick: bool) -> Command {
    let mut c = Command::new(EXE);
    c.arg("figures")
        .arg("--out")
        .arg(out)
        .arg("--data")
        .arg(data_dir())
        .arg("--jobs")
        .arg("2");
    // The single-wheel figures: a full run takes well under a second, long enough to be
    // killed between two tables and short enough to rerun.
    c.arg("--only").args(SINGLE_WHEEL);
    if quick {
        c.arg("--quick");
    }
    c.stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

/// Every visible file of the output folder, with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            (!name.starts_with('.')).then(|| (name, std::fs::read(e.path()).unwrap()))
        })
        .collect()
}

/// The table at `path` is a complete Parquet file with at least one row and a status column.
fn readable(path: &Path) -> bool {
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    match ParquetReader::new(file).finish() {
        Ok(df) => df.height() > 0 && df.column("status").is_ok(),
        Err(_) => false,
    }
}

#[test]
fn a_killed_run_leaves_only_complete_tables_and_a_rerun_completes() {
    let dir = temp_dir("kill");
    // A complete run first: the "old" tables.
    assert!(figures(&dir, true).status().unwrap().success());
    let old = snapshot(&dir);
    assert!(old.keys().any(|k| k.ends_with(".parquet")));

    // A full run, killed as soon as it has replaced a first output file (or after 20 s).
    let mut child = figures(&dir, false).spawn().unwrap();
    let start = Instant::now();
    loop {
        let now = snapshot(&dir);
        if now.iter().any(|(k, v)| old.get(k) != Some(v))
            || start.elapsed() > Duration::from_secs(20)
        {
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let _ = child.kill(); // SIGKILL on Unix
    let status = child.wait().unwrap();
    eprintln!(
        "killed after {:.3} s (exit status {status:?})",
        start.elapsed().as_secs_f64()
    );

    let after = snapshot(&dir);
    for (name, bytes) in &after {
        if name.ends_with(".parquet") {
            // Old or new, but complete.
            assert!(
                readable(&dir.join(name)),
                "{name} is not a complete table after SIGKILL"
            );
            if old.get(name) != Some(bytes) {
                eprintln!("{name}: replaced by the killed run (complete)");
            }
        }
    }
    // Nothing the old run wrote has gone missing.
    for name in old.keys() {
        assert!(after.contains_key(name), "{name} disappeared");
    }

    // A rerun completes and leaves every table readable.
    let out = figures(&dir, false).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let done = snapshot(&dir);
    let tables: Vec<&String> = done.keys().filter(|k| k.ends_with(".parquet")).collect();
    assert_eq!(
        tables.len(),
        old.keys().filter(|k| k.ends_with(".parquet")).count()
    );
    for name in tables {
        assert!(readable(&dir.join(name)), "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn write_failures_name_the_path() {
    // An output folder below a regular file cannot be created.
    let dir = temp_dir("write");
    let file = dir.join("not_a_dir");
    std::fs::write(&file, b"x").unwrap();
    let out_dir = file.join("figures");
    let out = figures(&out_dir, true).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&*out_dir.to_string_lossy()),
        "stderr does not name the path: {err}"
    );

    // A folder on a filesystem that refuses new files (procfs refuses even root).
    let ro = Path::new("/proc/tractive-figures-out");
    if Path::new("/proc/self").exists() {
        let out = figures(ro, true).output().unwrap();
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("/proc/tractive-figures-out"),
            "stderr does not name the path: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn temp_dir(label: &str) -> PathBuf {
    common::temp_dir("faults", label)
}
