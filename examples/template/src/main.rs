//! `my-tractive`: tractive's whole command line with one more soil kind, `my_soil`.
//!
//! A template to copy (see its `Cargo.toml` and `README.md`): [`MySoil`] is where your model
//! goes. As shipped it hands every call to tractive's Bekker–Reece soil, so that a `[my_soil]`
//! file with the dry sand's parameters gives the dry sand's numbers exactly (the check CI
//! runs); replace the bodies of its `SoilModel` methods with your own law. A tire works the
//! same way through `experiments::registry::TireFromParams` and `experiments::register_tire!`
//! (tractive's `examples/plate-wheel`).

use std::process::ExitCode;

use experiments::registry::{Registry, SoilFromParams};
use terrain::{BekkerReece, BekkerReeceParams, ParamError, SoilLoading, SoilModel};

/// The soil of a `[my_soil]` table. Conventions: SI units (m, N, Pa), sinkage positive down,
/// shear displacement signed as the slip (see `terrain::SoilModel`).
#[derive(Debug, Clone)]
pub struct MySoil {
    inner: BekkerReece,
}

impl SoilFromParams for MySoil {
    /// The table's keys: here those of a `[bekker_reece]` table. Your own serde type (with
    /// `#[serde(deny_unknown_fields)]`) works the same way.
    type Params = BekkerReeceParams;

    /// Validates the parameters; a `ParamError` names the field, value and range, and the
    /// registry adds the file and the line.
    fn from_params(params: BekkerReeceParams) -> Result<Self, ParamError> {
        Ok(Self {
            inner: BekkerReece::try_from(params)?,
        })
    }

    /// Only the density figure uses it.
    fn unit_weight_n_per_m3(params: &BekkerReeceParams) -> Option<f64> {
        Some(params.unit_weight_n_per_m3)
    }
}

impl SoilModel for MySoil {
    /// Pressure `σ(z)` \[Pa\] at local sinkage `z` \[m\]: zero at zero, non-decreasing.
    fn normal_stress(&self, sinkage_m: f64, at: &SoilLoading) -> f64 {
        self.inner.normal_stress(sinkage_m, at)
    }

    /// Shear `τ(σ, j)` \[Pa\]: odd in `j`, bounded by the strength.
    fn shear_stress(
        &self,
        normal_stress_pa: f64,
        shear_displacement_m: f64,
        at: &SoilLoading,
    ) -> f64 {
        self.inner
            .shear_stress(normal_stress_pa, shear_displacement_m, at)
    }

    /// Optional: a bound on `|τ|`, non-decreasing in `σ` (faster braking solves).
    fn shear_strength_pa(&self, normal_stress_pa: f64, at: &SoilLoading) -> Option<f64> {
        self.inner.shear_strength_pa(normal_stress_pa, at)
    }

    fn prepare(&self, loading: SoilLoading) -> Result<SoilLoading, ParamError> {
        self.inner.prepare(loading)
    }

    fn name(&self) -> String {
        self.inner.name()
    }
}

/// tractive's built-in kinds plus `my_soil`. The macro records this crate's name and version
/// with the kind, so every table and map manifest names the code that computed it.
fn registry() -> Registry {
    experiments::register_soil!(Registry::builtin(), MySoil, "my_soil")
}

fn main() -> ExitCode {
    experiments::cli::main_with(registry())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The model keeps the contract every soil must (`terrain::testing`), read from its file.
    #[test]
    fn my_soil_passes_the_soil_conformance_checks() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/soils/my_sand.toml");
        let soil = registry().load_soil(path.as_ref()).expect("my_sand.toml loads");
        terrain::testing::check_soil_model(soil.model.as_ref()).expect("conformance");
    }
}
