//! The time simulation of vehicles with N axles: for two axles it runs as the two-axle
//! model does; for the illustrative 6×6 its steady window agrees with the joint steady state
//! (as V-15 T9 for the SUV), and the pass histories along the axles read back from it.
#![allow(clippy::unwrap_used)] // tests

mod common;

use tire::DirectContact;
use vehicle::{
    AxlesSimulation, AxlesVehicle, Chassis, Distribution, Simulation, Vehicle, VehicleParams,
    axles_steady_state,
};

const TRUCK_6X6: &str = include_str!("../../../data/vehicles/truck_6x6.toml");

#[test]
fn two_axles_run_as_the_two_axle_model() {
    let c = common::chassis();
    let wheel = common::rigid_wheel();
    let sand = common::sand_kphi_g();
    let contact = DirectContact::new(&wheel, &sand);
    let run = common::run(70.0, 25.0, 20.0, 0.0);
    let mut two = Simulation::new(Vehicle::new(c.clone(), run, [&contact; 4]).unwrap()).unwrap();
    let d = Distribution::two_axle(0.7).unwrap();
    let mut n = AxlesSimulation::new(AxlesVehicle::new(c, run, d, &contact).unwrap()).unwrap();
    for step in 0..=1500 {
        if step % 250 == 0 {
            let (a, b) = (two.evaluation(), n.evaluation());
            for (wa, wb) in a.wheels.iter().zip(b.wheels()) {
                let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(1.0);
                assert!(rel(wa.load_n, wb.load_n) < 1e-6, "step {step}: load");
                assert!((wa.slip - wb.slip).abs() < 1e-8, "step {step}: slip");
                assert!(
                    rel(wa.sinkage_m, wb.sinkage_m) < 1e-6,
                    "step {step}: sinkage"
                );
                assert_eq!(wa.history.n_passes, wb.history.n_passes);
            }
            let (ua, ub) = (two.state()[6], n.state()[6]);
            // The initial poses agree to rounding, which the run carries along.
            assert!((ua - ub).abs() < 1e-7, "step {step}: u {ua} vs {ub}");
        }
        two.step().unwrap();
        n.step().unwrap();
    }
}

#[test]
fn the_initial_pose_rests_on_rigid_ground() {
    // Unequal static loads (rest deflections off one line), rigid ground, no rolling
    // resistance, no air, the reference pressure, V_0 = V_set: nothing moves.
    let mut p = toml::from_str::<VehicleParams>(TRUCK_6X6).unwrap();
    for (a, s) in p.axles.iter_mut().zip([11835.0, 16998.1, 10544.2]) {
        a.static_load_n = s;
    }
    p.air_density_kg_per_m3 = 0.0;
    let c = Chassis::try_from(p).unwrap();
    let tire = common::TestTire::new(0.0, 5.0);
    let contact = DirectContact::new(&tire, &common::NoSoil);
    let run = common::run(50.0, 25.0, 25.0, 0.0);
    let d = Distribution::equal(3).unwrap();
    let sim = AxlesSimulation::new(AxlesVehicle::new(c, run, d, &contact).unwrap()).unwrap();
    let dy = sim.derivative();
    // Body heave and pitch accelerations, suspension accelerations, to the file's own
    // imbalance (its loads sum to 0.04 N under the weight: 1e-5 m/s² on 3750 kg). A spring
    // off its static load by the 150 N an off-line deflection gives would show as 3 m/s².
    assert!(
        dy[8].abs() < 1e-4 && dy[10].abs() < 1e-4,
        "w' {} q' {}",
        dy[8],
        dy[10]
    );
    for w in 0..6 {
        let a = dy[vehicle::axles_sim::sigma_dot(w)];
        assert!(a.abs() < 1e-3, "sigma'' of wheel {w}: {a}");
    }
}

/// Dynamic against steady for the 6×6: run to 30 s, average the last 5 s.
fn six_by_six_case(pct: [f64; 3], grade: f64) {
    let c = Chassis::try_from(toml::from_str::<VehicleParams>(TRUCK_6X6).unwrap()).unwrap();
    let wheel = common::rigid_wheel();
    let sand = common::sand_kphi_g();
    let contact = DirectContact::new(&wheel, &sand);
    let run = common::run(50.0, 25.0, 20.0, grade);
    let d = Distribution::from_pct(&pct, 3).unwrap();
    let st = axles_steady_state(&c, &run, &d, &contact).unwrap();
    let mut sim = AxlesSimulation::new(AxlesVehicle::new(c, run, d, &contact).unwrap()).unwrap();
    let (t_end, window) = (30.0, 5.0);
    let (mut n, mut power) = (0usize, 0.0);
    let mut load = [0.0; 6];
    let mut slip = [0.0; 6];
    while sim.time() < t_end - 1e-9 {
        sim.step().unwrap();
        if sim.time() > t_end - window {
            let e = sim.evaluation();
            n += 1;
            power += e.drive_power_w();
            for (w, wheel) in e.wheels().iter().enumerate() {
                load[w] += wheel.load_n;
                slip[w] += wheel.slip;
            }
        }
    }
    let nf = n as f64;
    let power = power / nf;
    let speed = sim.state()[6];
    eprintln!(
        "6x6 {pct:?} grade {grade}: P {:.1} / {:.1} W, u {speed:.4} m/s",
        power, st.power_w
    );
    assert!((speed - run.target_speed).abs() < 0.01 * run.target_speed);
    assert!((power / st.power_w - 1.0).abs() <= 0.01, "power");
    let e = sim.evaluation();
    let mut s0 = 0.0_f64;
    for (k, a) in st.axles().iter().enumerate() {
        let (fz, s) = (
            0.5 * (load[2 * k] + load[2 * k + 1]) / nf,
            0.5 * (slip[2 * k] + slip[2 * k + 1]) / nf,
        );
        eprintln!(
            "  axle {}: Fz {fz:.1} / {:.1} N, s {s:.4} / {:.4}",
            k + 1,
            a.wheel.load_n,
            a.wheel.slip
        );
        assert!(
            (fz / a.wheel.load_n - 1.0).abs() <= 0.015,
            "load of axle {}",
            k + 1
        );
        assert!((s - a.wheel.slip).abs() <= 0.005, "slip of axle {}", k + 1);
        // The pass histories along the axles, read back from the running vehicle.
        for w in [2 * k, 2 * k + 1] {
            let h = e.wheels()[w].history;
            assert_eq!(h.n_passes as usize, k, "n_p of wheel {w}");
            if k > 0 {
                assert!(
                    (h.previous_slip - s0).abs() < 0.01,
                    "s0 of wheel {w}: {} vs {s0}",
                    h.previous_slip
                );
            }
        }
        s0 = s0.max(s.max(0.0));
    }
}

#[test]
fn six_by_six_dynamic_agrees_with_steady_state_at_equal_shares() {
    let third = 100.0 / 3.0;
    six_by_six_case([third, third, 100.0 - 2.0 * third], 0.0);
}

#[test]
fn six_by_six_dynamic_agrees_with_steady_state_rear_biased_on_a_grade() {
    six_by_six_case([20.0, 30.0, 50.0], 0.1);
}
