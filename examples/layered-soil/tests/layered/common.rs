//! Fixtures: the example's soil file, the P265/70 R17 rigid wheel, a temp dir.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use layered_soil::run::{example_data_dir, workspace_data_dir};
use layered_soil::{LayeredSoilFile, LoadedSoil, load_soil, parse_soil};
use tire::{ContactSolution, RigidWheel};

/// The example's soil file.
pub fn soil_path() -> PathBuf {
    example_data_dir().join("sand_over_hardpan.toml")
}

/// The example's soil file, loaded.
pub fn soil() -> LoadedSoil {
    load_soil(&soil_path()).expect("the shipped soil file loads")
}

/// The example's soil file with its parameters changed by `edit`.
pub fn soil_with(edit: impl FnOnce(&mut LayeredSoilFile)) -> LoadedSoil {
    let mut file = soil().file;
    edit(&mut file);
    let text = toml::to_string(&file).expect("serialise");
    parse_soil(Path::new("edited.toml"), &text).expect("the edited file is valid")
}

/// The rigid wheel of `data/tires/p265_70r17.toml`, with the default (fast) entry-angle
/// search: the conformance test on this kinked soil is the regression test of the fast
/// search's fallback to the literal scan (it failed with `ContactError::Root` at 7 kN,
/// s = −0.4 before it).
pub fn wheel() -> RigidWheel {
    let tire = experiments::params::load_tire(&workspace_data_dir().join("tires/p265_70r17.toml"))
        .expect("tire file");
    RigidWheel::from_params(&tire.params).expect("rigid wheel")
}

/// Local sinkage `R (cos θ_m − cos θ_e)` \[m\] at the angle of maximum normal stress: the
/// deepest local sinkage at which the rigid wheel loads the soil (paper eqs 5, 6: the rear
/// region maps back onto the front, so no node sees a sinkage deeper than this).
pub fn peak_stress_sinkage_m(wheel: &RigidWheel, s: &ContactSolution) -> f64 {
    use tire::TireModel;
    wheel.radius_m() * (s.max_stress_angle_rad.cos() - s.entry_angle_rad.cos())
}

/// Relative difference `|a − b| / max(|a|, |b|, 1)`.
pub fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1.0)
}

/// A fresh, empty directory under the system temp dir, removed on drop.
pub struct TempDir(PathBuf);

impl TempDir {
    /// A unique directory named after `label`.
    pub fn new(label: &str) -> Self {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("layered-soil-{label}-{}-{n}", std::process::id()));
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
