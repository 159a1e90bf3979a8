//! Helpers shared by the test binaries of `experiments`: the `tractive` binary, the
//! workspace's data folder and fresh temporary folders.
#![allow(dead_code, clippy::unwrap_used)] // shared by several test binaries; setup may unwrap

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::SystemTime;

/// The `tractive` binary of this package.
pub const EXE: &str = env!("CARGO_BIN_EXE_tractive");

/// The workspace's `data/`.
pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data")
}

/// A new folder `tractive-<area>-<label>-<pid>-<nanos>` in the system's temporary folder.
pub fn temp_dir(area: &str, label: &str) -> PathBuf {
    let nanos = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let dir = std::env::temp_dir().join(format!(
        "tractive-{area}-{label}-{}-{nanos}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `tractive` with `args` and waits for it.
pub fn exe(args: &[&str]) -> Output {
    Command::new(EXE).args(args).output().unwrap()
}

/// Bytes of an output as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The exit code.
pub fn code(o: &Output) -> i32 {
    o.status.code().unwrap()
}

/// A path as `&str`.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
