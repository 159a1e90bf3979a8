//! Vehicle benchmarks: one RK4 step (2 ms, the scenarios' step) of the full vehicle (four rigid wheels, default nodes per
//! piece) on dry sand at 25 km/h, AWD 50 %, with direct contact solves and with the tabulated
//! contact of V-10.4; one direct steady-state solve (V-11); and one mobility solve (go/no-go,
//! steady state and traction reserve); the joint steady state of the three-axle vehicle and its
//! optimal distribution.
#![allow(missing_docs, clippy::unwrap_used)] // benchmark harness; setup may unwrap

use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use terrain::{
    BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, MultiPassParams, SoilModel,
};
use tire::{DirectContact, RigidWheel, SharedContact, TableGrid, TabulatedContact};
use vehicle::{Chassis, Distribution, RunConfig, RunParams, Simulation, Vehicle, VehicleParams};

const SUV: &str = include_str!("../../../data/vehicles/suv_table4.toml");
const TRUCK_6X6: &str = include_str!("../../../data/vehicles/truck_6x6.toml");
const HOLM: MultiPassParams = MultiPassParams {
    k1: 0.1178,
    k2: 0.1672,
    k3: 0.0348,
};

/// Dry sand of Table 1, with k'φ multiplied by `kphi_factor` (1 = printed, 9.81 = k'φ × g).
fn sand(kphi_factor: f64) -> MultiPass<BekkerReece> {
    let p = BekkerReeceParams {
        name: "dry sand".into(),
        cohesive_modulus: 34.0,
        frictional_modulus: 49.68 * kphi_factor,
        sinkage_exponent: 0.70,
        cohesion_pa: 1150.0,
        friction_angle_deg: 31.1,
        shear_modulus_m: 0.015,
        unit_weight_n_per_m3: 15696.0,
        slip_sinkage_n0: 0.8,
        slip_sinkage_n1: 0.6,
        exponent_reading: ExponentReading::SlipSinkage,
    };
    MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap()
}

fn chassis() -> Chassis {
    Chassis::try_from(toml::from_str::<VehicleParams>(SUV).unwrap()).unwrap()
}

fn run_config(split_rear_pct: f64) -> RunConfig {
    RunConfig::try_from(RunParams {
        split_rear_pct,
        target_speed_kmh: 25.0,
        initial_speed_kmh: 25.0,
        grade: 0.0,
        inflation_kpa: 240.0,
        dt_s: 2e-3,
        t_end_s: 40.0,
    })
    .unwrap()
}

fn bench_step(c: &mut Criterion) {
    let tire = RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0).unwrap();
    let direct_soil = sand(1.0);
    let contact = DirectContact::new(&tire, &direct_soil);
    let run = run_config(50.0);
    let d = Distribution::two_axle(run.split_rear).unwrap();
    let v = Vehicle::new(chassis(), run, d, &contact).unwrap();
    let mut sim = Simulation::new(v).unwrap();
    // Past the start transient of the warm starts.
    for _ in 0..500 {
        sim.step().unwrap();
    }
    c.bench_function("rk4_step_dry_sand_25kmh_awd_direct", |b| {
        b.iter(|| sim.step().unwrap())
    });

    // The same step with the tabulated contact of V-10.4 (what the figures use).
    let soil: Arc<dyn SoilModel> = Arc::new(sand(1.0));
    let direct = SharedContact::new(Arc::new(tire), soil.clone());
    let table = TabulatedContact::build(Arc::new(direct), TableGrid::vehicle_default());
    let run = run_config(50.0);
    let d = Distribution::two_axle(run.split_rear).unwrap();
    let v = Vehicle::new(chassis(), run, d, &table).unwrap();
    let mut sim = Simulation::new(v).unwrap();
    for _ in 0..500 {
        sim.step().unwrap();
    }
    c.bench_function("rk4_step_dry_sand_25kmh_awd_tabulated", |b| {
        b.iter(|| sim.step().unwrap())
    });
}

/// One direct steady-state solve (V-11) of the Fig. 10 case at a 50 % split on the k'φ × g
/// sand with the rigid wheel (target: ≤ 0.3 ms).
fn bench_steady(c: &mut Criterion) {
    let soil = sand(9.81);
    let tire = RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0).unwrap();
    let (chassis, run) = (chassis(), run_config(50.0));
    c.bench_function("steady_state_fig10_sand_kphi_g_split50", |b| {
        let contact = DirectContact::new(&tire, &soil);
        let d = vehicle::Distribution::two_axle(0.5).unwrap();
        b.iter(|| vehicle::steady_state(&chassis, &run, &d, &contact).unwrap())
    });
}

/// One mobility solve (go/no-go, steady state and traction reserve) of the same case, on
/// the same direct contact: the unit of a fixed-split mobility map.
fn bench_mobility(c: &mut Criterion) {
    let soil = sand(9.81);
    let tire = RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0).unwrap();
    let (chassis, run) = (chassis(), run_config(50.0));
    c.bench_function("mobility_fig10_sand_kphi_g_split50", |b| {
        let contact = DirectContact::new(&tire, &soil);
        let d = vehicle::Distribution::two_axle(0.5).unwrap();
        b.iter(|| vehicle::mobility(&chassis, &run, &d, &contact).unwrap())
    });
}

/// The joint steady state of the illustrative 6×6 at equal shares on the same sand and
/// wheel, its mobility (the unit of a map's distribution group), and its optimal
/// distribution (Nelder–Mead from four starts).
fn bench_axles(c: &mut Criterion) {
    let soil = sand(9.81);
    let tire = RigidWheel::new(0.4, 0.265, 0.4, 0.2, 0.0).unwrap();
    let chassis = Chassis::try_from(toml::from_str::<VehicleParams>(TRUCK_6X6).unwrap()).unwrap();
    let run = run_config(50.0);
    let equal = vehicle::Distribution::equal(3).unwrap();
    let contact = DirectContact::new(&tire, &soil);
    c.bench_function("steady_state_6x6_sand_kphi_g_equal", |b| {
        b.iter(|| vehicle::steady_state(&chassis, &run, &equal, &contact).unwrap())
    });
    c.bench_function("mobility_6x6_sand_kphi_g_equal", |b| {
        b.iter(|| vehicle::mobility(&chassis, &run, &equal, &contact).unwrap())
    });
    let mut group = c.benchmark_group("optimum");
    group.sample_size(10);
    group.bench_function("optimal_distribution_6x6_sand_kphi_g", |b| {
        b.iter(|| {
            vehicle::optimal_distribution(&chassis, &run, &contact, &Default::default()).unwrap()
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    bench_step,
    bench_steady,
    bench_mobility,
    bench_axles
);
criterion_main!(benches);
