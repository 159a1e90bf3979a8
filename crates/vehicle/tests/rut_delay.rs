//! V-15 T8: after a step of the front slip, the rear wheel's pass state `s0` steps when the
//! rear wheel centre reaches the position where the front wheel was at the step (delay L/u).
#![allow(clippy::unwrap_used)] // tests

mod common;

use common::{NoSoil, TestTire};
use tire::DirectContact;
use vehicle::{RutMap, RutSample, Simulation, Vehicle};

const SOIL: NoSoil = NoSoil;
const TIRE: TestTire = TestTire {
    radius_m: 0.4,
    f_r: 0.05,
    c_s: 5.0,
    nan_torque_above_load_n: None,
};

#[test]
fn t8_rear_s0_steps_where_the_front_slip_stepped() {
    let contact = DirectContact::new(&TIRE, &SOIL);
    let v = Vehicle::new(
        common::chassis(),
        common::run(0.0, 25.0, 25.0, 0.0),
        vehicle::Distribution::two_axle(common::run(0.0, 25.0, 25.0, 0.0).split_rear).unwrap(),
        &contact,
    )
    .unwrap();
    let mut sim = Simulation::new(v).unwrap();
    for _ in 0..3000 {
        sim.step().unwrap();
    }
    let s_before = sim.evaluation().wheels()[0].slip;
    // A speed-target step raises the PI torque by K_p · 1 m/s at once: a front-slip step.
    let v_set = sim.vehicle().target_speed();
    sim.vehicle_mut().set_target_speed(v_set + 1.0);
    let mut hist = Vec::new();
    for _ in 0..1000 {
        sim.step().unwrap();
        let w = &sim.evaluation().wheels();
        hist.push((
            sim.time(),
            w[0].x_m,
            w[0].slip,
            w[2].x_m,
            w[2].history.previous_slip,
            sim.state()[6],
        ));
    }
    let s_after = hist[100].2;
    assert!(
        s_after - s_before > 0.02,
        "slip step {s_before} -> {s_after}"
    );
    let mid = 0.5 * (s_before + s_after);
    let kf = hist.iter().position(|h| h.2 > mid).unwrap();
    let kr = hist.iter().position(|h| h.4 > mid).unwrap();
    let (tf, xf, ..) = hist[kf];
    let (tr, _, _, xr, ..) = hist[kr];
    let step_travel = hist[kr].5 * 1e-3;
    // Position match within two steps of travel (sampling of the crossing on both sides).
    assert!(
        (xr - xf).abs() <= 2.0 * step_travel + 1e-9,
        "rear at {xr}, front stepped at {xf}"
    );
    // Delay ≈ L/u (the car accelerates during it, so a few per cent shorter).
    let delay = tr - tf;
    let l_over_u = 3.0 / hist[kf].5;
    assert!(
        delay > 0.9 * l_over_u && delay < 1.01 * l_over_u,
        "delay {delay} vs L/u {l_over_u}"
    );
}

#[test]
fn rut_map_memory_is_bounded_and_interpolates() {
    let mut m = RutMap::new(100, 0.01);
    for k in 0..10_000 {
        let x = k as f64 * 0.02;
        m.push(RutSample {
            x_m: x,
            slip: x,
            depth_m: 2.0 * x,
        });
    }
    assert_eq!(m.len(), 100);
    let (lo, hi) = m.range_m().unwrap();
    assert!((hi - 199.98).abs() < 1e-9 && (hi - lo - 99.0 * 0.02).abs() < 1e-9);
    let (s, d) = m.lookup(199.5).unwrap();
    assert!((s - 199.5).abs() < 1e-9 && (d - 399.0).abs() < 1e-9);
    // Samples closer than the spacing overwrite the newest one.
    m.push(RutSample {
        x_m: 199.985,
        slip: -1.0,
        depth_m: 0.5,
    });
    assert_eq!(m.len(), 100);
    let (s, _) = m.lookup(250.0).unwrap();
    assert!((s + 1.0).abs() < 1e-12);
}
