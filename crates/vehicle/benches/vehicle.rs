//! One RK4 step of the full vehicle (four rigid wheels, 48 nodes per piece) on dry sand
//! (Table 1 as printed, multi-pass) at 25 km/h, AWD 50 %: direct contact solves, and the
//! tabulated contact of spec V-10.4.
#![allow(missing_docs, clippy::unwrap_used)] // benchmark harness; setup may unwrap

use criterion::{Criterion, criterion_group, criterion_main};
use std::sync::Arc;
use terrain::SoilModel;
use terrain::{BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, MultiPassParams};
use tire::{RigidWheel, TableGrid, TabulatedTire};
use vehicle::{Chassis, RunConfig, RunParams, Simulation, Vehicle, VehicleParams};

const SUV: &str = include_str!("../../../data/vehicles/suv_table4.toml");

fn bench_step(c: &mut Criterion) {
    let sand = MultiPass::new(
        BekkerReece::try_from(BekkerReeceParams {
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
        })
        .unwrap(),
        MultiPassParams {
            k1: 0.1178,
            k2: 0.1672,
            k3: 0.0348,
        },
    )
    .unwrap();
    let tire = RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0).unwrap();
    let chassis = Chassis::try_from(toml::from_str::<VehicleParams>(SUV).unwrap()).unwrap();
    let run = RunConfig::try_from(RunParams {
        split_rear_pct: 50.0,
        target_speed_kmh: 25.0,
        initial_speed_kmh: 25.0,
        grade: 0.0,
        inflation_kpa: 240.0,
        dt_s: 1e-3,
        t_end_s: 40.0,
    })
    .unwrap();
    let v = Vehicle::new(chassis.clone(), run, &tire, [&sand; 4]).unwrap();
    let mut sim = Simulation::new(v).unwrap();
    // Past the start transient of the warm starts.
    for _ in 0..500 {
        sim.step().unwrap();
    }
    c.bench_function("rk4_step_dry_sand_25kmh_awd_direct", |b| {
        b.iter(|| sim.step().unwrap())
    });

    // The same step with the tabulated contact of V-10.4 (what the figures use).
    let soil: Arc<dyn SoilModel> = Arc::new(sand);
    let table = TabulatedTire::build(Arc::new(tire), soil.clone(), TableGrid::vehicle_default());
    let v = Vehicle::new(chassis, run, &table, [&*soil; 4]).unwrap();
    let mut sim = Simulation::new(v).unwrap();
    for _ in 0..500 {
        sim.step().unwrap();
    }
    c.bench_function("rk4_step_dry_sand_25kmh_awd_tabulated", |b| {
        b.iter(|| sim.step().unwrap())
    });
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
