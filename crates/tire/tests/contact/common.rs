//! Soils and tires of the paper's Tables 1-3, built in code for the tire tests.

use terrain::{BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, MultiPassParams};
use tire::RigidWheel;

pub const HOLM: MultiPassParams = MultiPassParams {
    k1: 0.1178,
    k2: 0.1672,
    k3: 0.0348,
};

pub fn sand_params() -> BekkerReeceParams {
    BekkerReeceParams {
        name: "dry sand".into(),
        cohesive_modulus: 34.0,
        frictional_modulus: 49.68,
        sinkage_exponent: 0.70,
        cohesion_pa: 1150.0,
        friction_angle_deg: 31.1,
        shear_modulus_m: 0.015,
        unit_weight_n_per_m3: 15696.0,
        slip_sinkage_n0: 0.8,
        slip_sinkage_n1: 0.6,
        exponent_reading: ExponentReading::SlipSinkage,
    }
}

pub fn loam_params() -> BekkerReeceParams {
    BekkerReeceParams {
        name: "moist loam".into(),
        cohesive_modulus: 24.45,
        frictional_modulus: 96.34,
        sinkage_exponent: 0.97,
        cohesion_pa: 3300.0,
        friction_angle_deg: 33.7,
        shear_modulus_m: 0.0076,
        unit_weight_n_per_m3: 15196.0,
        slip_sinkage_n0: 0.8,
        slip_sinkage_n1: 0.6,
        exponent_reading: ExponentReading::SlipSinkage,
    }
}

pub fn sand() -> MultiPass<BekkerReece> {
    MultiPass::new(BekkerReece::try_from(sand_params()).unwrap(), HOLM).unwrap()
}

pub fn sand_kphi_g() -> MultiPass<BekkerReece> {
    let mut p = sand_params();
    p.frictional_modulus = 49.68 * 9.81;
    MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap()
}

pub fn loam() -> MultiPass<BekkerReece> {
    MultiPass::new(BekkerReece::try_from(loam_params()).unwrap(), HOLM).unwrap()
}

pub fn rigid() -> RigidWheel {
    RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0).unwrap()
}

/// Relative error with an absolute floor.
pub fn rel(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}

pub fn tire_params() -> tire::TireParams {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tires/p265_70r17.toml"
    );
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

pub fn flexible() -> tire::ChanSandu {
    tire::ChanSandu::from_params(&tire_params()).unwrap()
}

/// A soft Bekker–Reece layer over a stiff hardpan at 20 mm (the `examples/layered-soil` user
/// crate's model): a pressure law with a kink, where a quadrature rule can be off by more than
/// elsewhere. It states the soft layer's shear strength only when `states_strength` is set.
#[derive(Debug)]
pub struct Hardpan {
    pub soft: MultiPass<BekkerReece>,
    pub depth_m: f64,
    pub stiffness_pa: f64,
    pub states_strength: bool,
}

impl Hardpan {
    /// `soft` over a hardpan of 100 MPa per unit width at 20 mm.
    pub fn over(soft: MultiPass<BekkerReece>, states_strength: bool) -> Self {
        Self {
            soft,
            depth_m: 0.02,
            stiffness_pa: 100e6,
            states_strength,
        }
    }
}

impl terrain::SoilModel for Hardpan {
    fn normal_stress(&self, z: f64, at: &terrain::SoilLoading) -> f64 {
        if z <= self.depth_m {
            self.soft.normal_stress(z, at)
        } else {
            self.soft.normal_stress(self.depth_m, at)
                + self.stiffness_pa * (z - self.depth_m) / at.width_m
        }
    }
    fn shear_stress(&self, sigma: f64, j: f64, at: &terrain::SoilLoading) -> f64 {
        self.soft.shear_stress(sigma, j, at)
    }
    fn shear_strength_pa(&self, sigma: f64, at: &terrain::SoilLoading) -> Option<f64> {
        if self.states_strength {
            self.soft.shear_strength_pa(sigma, at)
        } else {
            None
        }
    }
    fn prepare(
        &self,
        l: terrain::SoilLoading,
    ) -> Result<terrain::SoilLoading, terrain::ParamError> {
        self.soft.prepare(l)
    }
}
