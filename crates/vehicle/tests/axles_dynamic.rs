//! The time simulation of 2 to 5 axles: the driveline splits the total torque as the
//! distribution says on every axle count; the 6×6's initial pose rests on rigid ground; for two
//! axles a front-driven run on a grade fails traction and a rear-biased one reaches a steady
//! window that agrees with the two-axle steady state; for the illustrative 6×6 its steady
//! window agrees with the joint steady state (as V-15 T9 for the SUV), and the pass histories
//! along the axles read back from it.
#![allow(clippy::unwrap_used)] // tests

mod common;

use tire::DirectContact;
use vehicle::{
    Chassis, Distribution, Simulation, Status, SteadyCriteria, Vehicle, VehicleParams, WindowMeans,
    run_to_outcome, steady_state,
};

const TRUCK_6X6: &str = include_str!("../../../data/vehicles/truck_6x6.toml");

/// V-6.4 at every sample of a run, for two and three axles: the axle torques sum to the total
/// `T_tot`, each axle behind the first gets exactly its share, both wheels of an axle the same
/// torque, an undriven axle none; and the driveline power is `Σ T_d ω` of the wheels.
#[test]
fn the_driveline_splits_the_total_torque_as_the_distribution_says() {
    let wheel = common::rigid_wheel();
    let sand = common::sand_kphi_g();
    let contact = DirectContact::new(&wheel, &sand);
    let truck = Chassis::try_from(toml::from_str::<VehicleParams>(TRUCK_6X6).unwrap()).unwrap();
    let cases = [
        (common::chassis(), vec![100.0, 0.0]),
        (common::chassis(), vec![35.0, 65.0]),
        (common::chassis(), vec![0.0, 100.0]),
        (truck, vec![0.0, 40.0, 60.0]),
    ];
    for (c, pct) in cases {
        let n = pct.len();
        let run = common::run(50.0, 25.0, 20.0, 0.05);
        let d = Distribution::from_pct(&pct, n).unwrap();
        let mut sim = Simulation::new(Vehicle::new(c, run, d, &contact).unwrap()).unwrap();
        for step in 0..=600 {
            if step % 50 == 0 {
                let e = sim.evaluation();
                let w = e.wheels();
                assert_eq!(w.len(), 2 * n);
                let t = e.torque_total_nm;
                let axle = |k: usize| w[2 * k].drive_torque_nm + w[2 * k + 1].drive_torque_nm;
                let sum: f64 = (0..n).map(axle).sum();
                assert!(
                    (sum - t).abs() <= 1e-12 * t.max(1.0),
                    "{pct:?}: {sum} vs {t}"
                );
                for k in 0..n {
                    assert!((w[2 * k].drive_torque_nm - w[2 * k + 1].drive_torque_nm).abs() <= 0.0);
                    let share = pct[k] / 100.0;
                    if share == 0.0 {
                        assert!(axle(k).abs() <= 0.0, "{pct:?}: undriven axle {k}");
                    } else if k > 0 {
                        assert!((axle(k) - share * t).abs() <= 1e-12 * t.max(1.0));
                    }
                    assert_eq!(sim.vehicle().driven(2 * k), share > 0.0);
                }
                let p: f64 = w
                    .iter()
                    .map(|w| w.drive_torque_nm * w.omega_rad_per_s)
                    .sum();
                assert!((e.drive_power_w() - p).abs() <= 1e-9 * p.abs().max(1.0));
            }
            sim.step().unwrap();
        }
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
    let sim = Simulation::new(Vehicle::new(c, run, d, &contact).unwrap()).unwrap();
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
        let a = dy[vehicle::state::sigma_dot(w)];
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
    let mut sim = Simulation::new(Vehicle::new(c, run, d, &contact).unwrap()).unwrap();
    let out = run_to_outcome(&mut sim, &SteadyCriteria::default(), &mut ()).unwrap();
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
            WindowMeans::axle_mean(&m.load_n, k),
            WindowMeans::axle_mean(&m.slip, k),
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

/// Both ends of the detection for two axles: a front-driven run on a 5 % grade of the sand
/// fails traction (a front wheel above `s_max`), and a 70 % rear run reaches its steady
/// window, whose means agree with the two-axle steady state (as V-15 T9). The peaks are per
/// axle (an undriven rear axle has none) and the slots beyond four wheels stay empty.
#[test]
fn two_axles_run_to_both_ends_of_the_detection() {
    let c = common::chassis();
    let wheel = common::rigid_wheel();
    let sand = common::sand_kphi_g();
    let contact = DirectContact::new(&wheel, &sand);
    let mut statuses = Vec::new();
    for split in [0.0, 70.0] {
        let run = common::run(split, 25.0, 20.0, 0.05);
        let d = Distribution::two_axle(run.split_rear).unwrap();
        let mut sim = Simulation::new(Vehicle::new(c.clone(), run, d, &contact).unwrap()).unwrap();
        let out = run_to_outcome(&mut sim, &SteadyCriteria::default(), &mut ()).unwrap();
        eprintln!("split {split}: {:?} at {} s", out.status, out.t_end_s);
        let m = &out.means;
        assert_eq!(m.axles, 2);
        assert!(
            m.load_n[4..].iter().all(|v| *v == 0.0),
            "no wheels beyond four"
        );
        assert!(out.peak_axle_torque_nm[2..].iter().all(|p| *p == 0.0));
        if split == 0.0 {
            assert!(
                out.peak_axle_torque_nm[1].abs() <= 0.0,
                "the undriven rear axle"
            );
            let front = sim.evaluation().wheels()[..2]
                .iter()
                .map(|w| w.slip)
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(front > c.failure_slip(), "front slip {front}");
        } else {
            let st = common::steady_at_split(&c, &run, &contact).unwrap();
            let (front, rear) = (st.axles()[0].wheel, st.axles()[1].wheel);
            eprintln!(
                "  P {:.1} / {:.1} W, s {:.4} {:.4} / {:.4} {:.4}",
                m.drive_power_w,
                st.power_w,
                WindowMeans::axle_mean(&m.slip, 0),
                WindowMeans::axle_mean(&m.slip, 1),
                front.slip,
                rear.slip
            );
            assert!((m.drive_power_w / st.power_w - 1.0).abs() <= 0.01, "power");
            assert!((WindowMeans::axle_mean(&m.slip, 0) - front.slip).abs() <= 0.005);
            assert!((WindowMeans::axle_mean(&m.slip, 1) - rear.slip).abs() <= 0.005);
            assert!((m.slip_difference() - st.slip_difference()).abs() <= 0.005);
            assert!(out.peak_axle_torque_nm[0] > 0.0 && out.peak_axle_torque_nm[1] > 0.0);
        }
        statuses.push(out.status);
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
