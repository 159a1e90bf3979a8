//! Fixtures: the example's soil file (loaded through the crate's registry), the P265/70 R17
//! rigid wheel, a temp dir.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use layered_soil::{LayeredSoil, LayeredSoilParams};
use terrain::{BekkerReece, MultiPass, MultiPassParams};
use tire::{ContactSolution, RigidWheel};

/// The example's data folder (`soils/`, `scenarios/`).
pub fn example_data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

/// The workspace's data folder (tires, vehicles, the paper's soils).
pub fn workspace_data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data")
}

/// The example's soil file.
pub fn soil_path() -> PathBuf {
    example_data_dir().join("soils/sand_over_hardpan.toml")
}

/// The layered soil of a file, and the same soft layer without the hardpan.
pub struct LoadedSoil {
    /// The `[layered]` parameters as read.
    pub params: LayeredSoilParams,
    /// Holm's constants of the file.
    pub multi_pass: MultiPassParams,
    /// The layered soil with its pass history.
    pub layered: MultiPass<LayeredSoil>,
    /// The soft layer alone, with the same pass history.
    pub homogeneous: MultiPass<BekkerReece>,
}

fn build(params: LayeredSoilParams, multi_pass: MultiPassParams) -> LoadedSoil {
    let layered =
        MultiPass::new(LayeredSoil::try_from(params.clone()).unwrap(), multi_pass).unwrap();
    let homogeneous = MultiPass::new(
        BekkerReece::try_from(params.soft.clone()).unwrap(),
        multi_pass,
    )
    .unwrap();
    LoadedSoil {
        params,
        multi_pass,
        layered,
        homogeneous,
    }
}

/// The example's soil file, loaded through the crate's registry (as every command loads
/// it), with its concrete models.
pub fn soil() -> LoadedSoil {
    let soil = layered_soil::registry()
        .load_soil(&soil_path())
        .expect("the shipped soil file loads");
    assert_eq!(soil.kind, "layered");
    let params: LayeredSoilParams = serde_json::from_value(soil.params["layered"].clone()).unwrap();
    build(params, soil.multi_pass().expect("[multi_pass]"))
}

/// The example's soil with its parameters changed by `edit`.
pub fn soil_with(edit: impl FnOnce(&mut LayeredSoilParams)) -> LoadedSoil {
    let s = soil();
    let mut params = s.params;
    edit(&mut params);
    build(params, s.multi_pass)
}

/// The rigid wheel of `data/tires/p265_70r17.toml`, with the default (fast) entry-angle
/// search: the conformance test on this kinked soil is the regression test of the fast
/// search's fallback to the literal scan (it failed with `ContactError::Root` at 7 kN,
/// s = −0.4 before it).
pub fn wheel() -> RigidWheel {
    let tire = experiments::params::load_tire(&workspace_data_dir().join("tires/p265_70r17.toml"))
        .expect("tire file");
    RigidWheel::from_params(tire.pair().expect("the built-in pair")).expect("rigid wheel")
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
