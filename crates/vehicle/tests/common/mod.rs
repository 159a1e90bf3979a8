//! Shared test fixtures: the proposed vehicle file, the rigid test soil of V-15, real soils.
#![allow(dead_code, clippy::unwrap_used)] // shared by several test binaries; test setup may unwrap

use terrain::{
    BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, MultiPassParams, ParamError,
    SoilLoading, SoilModel,
};
use tire::{
    ContactError, ContactQuery, ContactSolution, RigidWheel, TireMode, TireModel, WarmStart,
};
use vehicle::{
    Chassis, Distribution, Mobility, RunConfig, RunParams, SteadyError, SteadyState, VehicleParams,
};

/// The shipped vehicle file `data/vehicles/suv_table4.toml`.
pub const SUV_TABLE4: &str = include_str!("../../../../data/vehicles/suv_table4.toml");

/// [`vehicle::steady_state`] of a two-axle vehicle at the split of `run` (its rear share as
/// the distribution).
pub fn steady_at_split(
    c: &Chassis,
    run: &RunConfig,
    contact: &dyn tire::Contact,
) -> Result<SteadyState, SteadyError> {
    let d = Distribution::two_axle(run.split_rear)?;
    vehicle::steady_state(c, run, &d, contact)
}

/// [`vehicle::mobility`] of a two-axle vehicle at the split of `run`.
pub fn mobility_at_split(
    c: &Chassis,
    run: &RunConfig,
    contact: &dyn tire::Contact,
) -> Result<Mobility, SteadyError> {
    let d = Distribution::two_axle(run.split_rear)?;
    vehicle::mobility(c, run, &d, contact)
}

pub fn vehicle_params() -> VehicleParams {
    toml::from_str(SUV_TABLE4).unwrap()
}

pub fn chassis() -> Chassis {
    Chassis::try_from(vehicle_params()).unwrap()
}

pub fn run(split_pct: f64, v_set_kmh: f64, v0_kmh: f64, grade: f64) -> RunConfig {
    RunConfig::try_from(RunParams {
        split_rear_pct: split_pct,
        target_speed_kmh: v_set_kmh,
        initial_speed_kmh: v0_kmh,
        grade,
        inflation_kpa: 240.0,
        dt_s: 1e-3,
        t_end_s: 40.0,
    })
    .unwrap()
}

/// A soil that is never asked anything (the test tire ignores it).
#[derive(Debug)]
pub struct NoSoil;

impl SoilModel for NoSoil {
    fn normal_stress(&self, _: f64, _: &SoilLoading) -> f64 {
        0.0
    }
    fn shear_stress(&self, _: f64, _: f64, _: &SoilLoading) -> f64 {
        0.0
    }
    fn prepare(&self, l: SoilLoading) -> Result<SoilLoading, ParamError> {
        Ok(l)
    }
}

/// The rigid test soil of V-15 as a tire model: `z0 ≡ 0`, `Fx = (−f_r + C_s s) Fz`,
/// `T = R_u C_s s Fz`, `R_l = R_u`. `nan_torque_after_slip` makes it return a NaN torque
/// above a slip (for the non-finite test).
#[derive(Debug, Clone, Copy)]
pub struct TestTire {
    pub radius_m: f64,
    pub f_r: f64,
    pub c_s: f64,
    pub nan_torque_above_load_n: Option<f64>,
}

impl TestTire {
    pub fn new(f_r: f64, c_s: f64) -> Self {
        Self {
            radius_m: 0.4,
            f_r,
            c_s,
            nan_torque_above_load_n: None,
        }
    }
}

impl TireModel for TestTire {
    fn solve(
        &self,
        _soil: &dyn SoilModel,
        q: &ContactQuery,
        _warm: Option<WarmStart>,
    ) -> Result<ContactSolution, ContactError> {
        let (f, s) = (q.load_n, q.slip);
        let mut t = self.radius_m * self.c_s * s * f;
        if self.nan_torque_above_load_n.is_some_and(|l| f > l) {
            t = f64::NAN;
        }
        Ok({
            let mut sol = ContactSolution::new(TireMode::Rigid, *q, self.radius_m);
            sol.vertical_force_n = f;
            sol.drawbar_pull_n = (-self.f_r + self.c_s * s) * f;
            sol.torque_nm = t;
            sol.slope_n_per_rad = 1.0;
            sol
        })
    }
    fn mode(&self) -> TireMode {
        TireMode::Rigid
    }
    fn radius_m(&self) -> f64 {
        self.radius_m
    }
    fn width_m(&self) -> f64 {
        0.265
    }
}

pub const HOLM: MultiPassParams = MultiPassParams {
    k1: 0.1178,
    k2: 0.1672,
    k3: 0.0348,
};

/// Dry sand of Table 1 in the k'φ × g reading (docs/model.md, "The two dry-sand readings").
pub fn sand_kphi_g() -> MultiPass<BekkerReece> {
    MultiPass::new(BekkerReece::try_from(sand_kphi_g_params()).unwrap(), HOLM).unwrap()
}

/// The parameters of [`sand_kphi_g`].
pub fn sand_kphi_g_params() -> BekkerReeceParams {
    BekkerReeceParams {
        name: "dry sand (k'phi x g)".into(),
        cohesive_modulus: 34.0,
        frictional_modulus: 49.68 * 9.81,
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

/// The rigid wheel of Table 2/3 with 16 nodes per piece (finer than the default 12; the
/// vehicle tests were written with this rule and keep it).
pub fn rigid_wheel() -> RigidWheel {
    RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0)
        .unwrap()
        .with_nodes(16)
}
