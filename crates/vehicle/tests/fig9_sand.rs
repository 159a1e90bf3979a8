//! V-15 T10 (Fig. 9 behaviour, AWD 50 %, flat dry sand k'φ×g, 20 → 25 km/h) with the real
//! rigid-wheel tire model, and a non-finite state stopping with a typed error.
#![allow(clippy::unwrap_used)] // tests

mod common;

use common::{NoSoil, TestTire};
use tire::DirectContact;
use vehicle::state::{self as ix, State};
use vehicle::{Evaluation, Observer, Simulation, Vehicle, VehicleError};

#[derive(Default)]
struct Trace(Vec<(f64, f64, f64)>);

impl Observer for Trace {
    fn sample(&mut self, t: f64, y: &State, e: &Evaluation) {
        self.0.push((t, y[ix::U] * 3.6, e.torque_total_nm));
    }
}

#[test]
fn t10_awd_reaches_25_kmh_like_fig9() {
    let soil = common::sand_kphi_g();
    let tire = common::rigid_wheel();
    let mut cfg = common::run(50.0, 25.0, 20.0, 0.0);
    cfg.t_end = 15.0;
    let contact = DirectContact::new(&tire, &soil);
    let v = Vehicle::new(
        common::chassis(),
        cfg,
        vehicle::Distribution::two_axle(cfg.split_rear).unwrap(),
        &contact,
    )
    .unwrap();
    let mut sim = Simulation::new(v).unwrap();
    let mut trace = Trace::default();
    let criteria = vehicle::SteadyCriteria {
        earliest_end_s: 1e9, // run the full 15 s
        ..Default::default()
    };
    let out = vehicle::run_to_outcome(&mut sim, &criteria, &mut trace).unwrap();
    assert_eq!(out.status, vehicle::Status::NotSteady, "{out:?}");
    let tr = &trace.0;
    let t_reach = tr.iter().find(|s| s.1 >= 24.75).map(|s| s.0).unwrap();
    assert!(
        (3.0..=7.0).contains(&t_reach),
        "24.75 km/h reached at {t_reach} s"
    );
    let u_max = tr.iter().map(|s| s.1).fold(f64::MIN, f64::max);
    assert!(u_max <= 26.0, "max speed {u_max} km/h");
    for s in tr.iter().filter(|s| s.0 >= 12.0) {
        assert!((s.1 - 25.0).abs() <= 0.25, "u = {} km/h at {} s", s.1, s.0);
    }
    assert!(tr.iter().all(|s| s.2 >= 0.0));
    // Multi-pass: the rear wheels, rolling in the front rut, sink less than the front wheels.
    let w = &sim.evaluation().wheels();
    assert!(
        w[2].sinkage_m < w[0].sinkage_m,
        "z0 front {} rear {}",
        w[0].sinkage_m,
        w[2].sinkage_m
    );
    assert!(w[2].history.n_passes == 1 && w[0].history.n_passes == 0);
    // AWD: both axles driven, equal axle torques (Fig. 9b: about half the single-axle torque).
    assert!((w[0].drive_torque_nm - w[2].drive_torque_nm).abs() < 1e-9);
}

#[test]
fn non_finite_state_stops_with_time_and_dof() {
    let soil = NoSoil;
    let tire = TestTire {
        nan_torque_above_load_n: Some(1e9), // never at the start
        ..TestTire::new(0.05, 5.0)
    };
    let bad = TestTire {
        nan_torque_above_load_n: Some(0.0),
        ..tire
    };
    let contact2 = DirectContact::new(&tire, &soil);
    let v = Vehicle::new(
        common::chassis(),
        common::run(50.0, 25.0, 20.0, 0.0),
        vehicle::Distribution::two_axle(common::run(50.0, 25.0, 20.0, 0.0).split_rear).unwrap(),
        &contact2,
    )
    .unwrap();
    let mut sim = Simulation::new(v).unwrap();
    for _ in 0..10 {
        sim.step().unwrap();
    }
    // Swap in a tire that returns a NaN torque: the wheel spin turns non-finite.
    let contact3 = DirectContact::new(&bad, &soil);
    let v = Vehicle::new(
        common::chassis(),
        common::run(50.0, 25.0, 20.0, 0.0),
        vehicle::Distribution::two_axle(common::run(50.0, 25.0, 20.0, 0.0).split_rear).unwrap(),
        &contact3,
    )
    .unwrap();
    let y = *sim.state();
    let mut sim = Simulation::new(v).unwrap();
    let err = sim.set_state(y).and_then(|()| sim.step()).unwrap_err();
    match err {
        VehicleError::NonFinite { t_s, dof, value } => {
            assert!(t_s > 0.0 && t_s < 0.01);
            assert!((ix::OMEGA..ix::OMEGA + 4).contains(&dof.index), "dof {dof}");
            assert!(value.is_nan());
            let msg = err.to_string();
            assert!(msg.contains("omega_FL") && msg.contains("t = "), "{msg}");
        }
        other => panic!("unexpected {other:?}"),
    }
}
