//! The time simulation of vehicles with N axles: for two axles it runs as the two-axle
//! model does; for the illustrative 6×6 its steady window agrees with the joint steady state
//! (as V-15 T9 for the SUV), and the pass histories along the axles read back from it.
#![allow(clippy::unwrap_used)] // tests

mod common;

use tire::DirectContact;
use vehicle::{
    AxlesSimulation, AxlesVehicle, AxlesWindowMeans, Chassis, Distribution, Simulation, Status,
    SteadyCriteria, Vehicle, VehicleParams, run_axles_to_outcome, run_to_outcome, steady_state,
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

/// Dynamic against steady for the 6×6: the run to its outcome (V-12.3's steady window over
/// all six wheels) against the joint steady state.
fn six_by_six_case(pct: [f64; 3], grade: f64) {
    let c = Chassis::try_from(toml::from_str::<VehicleParams>(TRUCK_6X6).unwrap()).unwrap();
    let wheel = common::rigid_wheel();
    let sand = common::sand_kphi_g();
    let contact = DirectContact::new(&wheel, &sand);
    let run = common::run(50.0, 25.0, 20.0, grade);
    let d = Distribution::from_pct(&pct, 3).unwrap();
    let st = steady_state(&c, &run, &d, &contact).unwrap();
    let mut sim = AxlesSimulation::new(AxlesVehicle::new(c, run, d, &contact).unwrap()).unwrap();
    let out = run_axles_to_outcome(&mut sim, &SteadyCriteria::default(), &mut ()).unwrap();
    assert_eq!(out.status, Status::Steady, "{out:?}");
    let m = &out.means;
    assert_eq!(m.axles, 3);
    eprintln!(
        "6x6 {pct:?} grade {grade}: steady at {:.2} s, P {:.1} / {:.1} W, u {:.4} m/s",
        out.t_end_s, m.drive_power_w, st.power_w, m.speed_m_per_s
    );
    assert!((m.speed_m_per_s - run.target_speed).abs() < 0.01 * run.target_speed);
    assert!((m.drive_power_w / st.power_w - 1.0).abs() <= 0.01, "power");
    assert!(
        (m.torque_total_nm / st.torque_total_nm - 1.0).abs() <= 0.01,
        "torque {} vs {}",
        m.torque_total_nm,
        st.torque_total_nm
    );
    let e = sim.evaluation();
    let mut s0 = 0.0_f64;
    for (k, a) in st.axles().iter().enumerate() {
        let (fz, s) = (
            AxlesWindowMeans::axle_mean(&m.load_n, k),
            AxlesWindowMeans::axle_mean(&m.slip, k),
        );
        eprintln!(
            "  axle {}: Fz {fz:.1} / {:.1} N, s {s:.4} / {:.4}, T {:.1} N m, peak {:.1} N m",
            k + 1,
            a.wheel.load_n,
            a.wheel.slip,
            m.axle_torque_nm(k),
            out.peak_axle_torque_nm[k]
        );
        assert!(
            (fz / a.wheel.load_n - 1.0).abs() <= 0.015,
            "load of axle {}",
            k + 1
        );
        assert!((s - a.wheel.slip).abs() <= 0.005, "slip of axle {}", k + 1);
        // The pass histories along the axles, read back from the running vehicle and from
        // the window's means.
        for w in [2 * k, 2 * k + 1] {
            let h = e.wheels()[w].history;
            assert_eq!(h.n_passes as usize, k, "n_p of wheel {w}");
            if k > 0 {
                assert!(
                    (h.previous_slip - s0).abs() < 0.01,
                    "s0 of wheel {w}: {} vs {s0}",
                    h.previous_slip
                );
                assert!(
                    (m.previous_slip[w] - s0).abs() < 0.01,
                    "mean s0 of wheel {w}"
                );
            } else {
                assert!(
                    m.previous_slip[w].abs() < 1e-15,
                    "the first axle is on virgin soil"
                );
            }
        }
        s0 = s0.max(s.max(0.0));
    }
    assert!(out.peak_axle_torque_nm[3..].iter().all(|p| *p == 0.0));
}

/// Two axles run to the same outcome in either model: the same status, at the same time, and
/// window means equal to the rounding the two initial poses differ by. The cases take both
/// ends of the detection: a front-driven run on a 5 % grade of the sand that fails traction,
/// and a 70 % rear run that reaches its steady window.
#[test]
fn two_axles_run_to_the_two_axle_outcome() {
    let c = common::chassis();
    let wheel = common::rigid_wheel();
    let sand = common::sand_kphi_g();
    let contact = DirectContact::new(&wheel, &sand);
    let mut statuses = Vec::new();
    for split in [0.0, 70.0] {
        let run = common::run(split, 25.0, 20.0, 0.05);
        let criteria = SteadyCriteria::default();
        let mut two =
            Simulation::new(Vehicle::new(c.clone(), run, [&contact; 4]).unwrap()).unwrap();
        let a = run_to_outcome(&mut two, &criteria, &mut ()).unwrap();
        let d = Distribution::two_axle(split / 100.0).unwrap();
        let mut n =
            AxlesSimulation::new(AxlesVehicle::new(c.clone(), run, d, &contact).unwrap()).unwrap();
        let b = run_axles_to_outcome(&mut n, &criteria, &mut ()).unwrap();
        eprintln!(
            "split {split}: {:?} at {} s / {:?} at {} s",
            a.status, a.t_end_s, b.status, b.t_end_s
        );
        assert_eq!(a.status, b.status);
        assert!((a.t_end_s - b.t_end_s).abs() < 1e-9);
        assert_eq!(b.means.axles, 2);
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-6 * x.abs().max(1.0);
        let (am, bm) = (&a.means, &b.means);
        assert!(close(am.drive_power_w, bm.drive_power_w));
        assert!(close(am.torque_total_nm, bm.torque_total_nm));
        for i in 0..4 {
            assert!(close(am.load_n[i], bm.load_n[i]), "load {i}");
            assert!((am.slip[i] - bm.slip[i]).abs() < 1e-7, "slip {i}");
            assert!(close(am.sinkage_m[i], bm.sinkage_m[i]), "sinkage {i}");
        }
        assert!(
            bm.load_n[4..].iter().all(|v| *v == 0.0),
            "no wheels beyond four"
        );
        assert!(close(a.peak_axle_torque_nm.0, b.peak_axle_torque_nm[0]));
        assert!(close(a.peak_axle_torque_nm.1, b.peak_axle_torque_nm[1]));
        // The peaks are per axle: an undriven rear axle has none.
        if split == 0.0 {
            assert!(b.peak_axle_torque_nm[1].abs() < 1e-12);
        }
        statuses.push(b.status);
    }
    assert_eq!(
        statuses,
        [Status::FailedTraction, Status::Steady],
        "both ends of the detection"
    );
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
