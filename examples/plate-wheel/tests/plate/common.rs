//! Fixtures: the example's tire file and the workspace's soils, loaded through the crate's
//! registry (as every command loads them), and a temp dir.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use experiments::params::{Soil, TireSpec};
use tire::TireModel;

/// The example's data folder (`tires/`, `scenarios/`).
pub fn example_data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

/// The workspace's data folder (vehicles, the paper's soils and tire).
pub fn workspace_data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data")
}

/// The example's tire file.
pub fn tire_path() -> PathBuf {
    example_data_dir().join("tires/plate_p265.toml")
}

/// The example's tire, loaded through the crate's registry.
pub fn tire() -> Arc<dyn TireModel> {
    let file = plate_wheel::registry()
        .load_tire(&tire_path())
        .expect("the shipped tire file loads");
    assert_eq!(file.kind, "plate_wheel");
    match file.model {
        TireSpec::Model(m) => m,
        TireSpec::Pair(_) => panic!("a plate_wheel file is a user tire"),
    }
}

/// The workspace soil `stem`.
pub fn soil(stem: &str) -> Soil {
    plate_wheel::registry()
        .load_soil(&workspace_data_dir().join(format!("soils/{stem}.toml")))
        .expect("soil file")
}

/// A fresh, empty directory under the system temp dir, removed on drop.
pub struct TempDir(PathBuf);

impl TempDir {
    /// A unique directory named after `label`.
    pub fn new(label: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("plate-wheel-{label}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create temp dir");
        Self(dir)
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
