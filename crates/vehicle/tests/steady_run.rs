//! V-15 T3 (slope steady state), T4 (symmetry), T6 (balances), T7 (dt convergence) on the
//! rigid test soil: `Fx = −f_r Fz + C_s s Fz`, `T = R_u C_s s Fz`, `f_r = 0.05`, `C_s = 5`.
#![allow(clippy::unwrap_used)] // tests

mod common;

use common::{NoSoil, TestTire};
use tire::DirectContact;
use vehicle::state as ix;
use vehicle::{
    RunConfig, RunOutcome, RunParams, Simulation, Status, SteadyCriteria, Vehicle, WindowMeans,
};

const SOIL: NoSoil = NoSoil;
const TIRE: TestTire = TestTire {
    radius_m: 0.4,
    f_r: 0.05,
    c_s: 5.0,
    nan_torque_above_load_n: None,
};
/// The test tire bound to the test soil, for runs that outlive their function.
static CONTACT: DirectContact<&TestTire, &NoSoil> = DirectContact::new(&TIRE, &SOIL);

fn run(grade: f64, split: f64, dt: f64) -> (RunOutcome, Simulation<'static>) {
    let cfg = RunConfig::try_from(RunParams {
        split_rear_pct: split,
        target_speed_kmh: 25.0,
        initial_speed_kmh: 20.0,
        grade,
        inflation_kpa: 240.0,
        dt_s: dt,
        t_end_s: 40.0,
    })
    .unwrap();
    let v = Vehicle::new(
        common::chassis(),
        cfg,
        vehicle::Distribution::two_axle(cfg.split_rear).unwrap(),
        &CONTACT,
    )
    .unwrap();
    let mut sim = Simulation::new(v).unwrap();
    let out = vehicle::run_to_outcome(&mut sim, &SteadyCriteria::default(), &mut ()).unwrap();
    (out, sim)
}

#[test]
fn t3_t4_t6_slope_steady_state_balances_and_symmetry() {
    let (out, sim) = run(0.10, 50.0, 1e-3);
    assert_eq!(out.status, Status::Steady, "{out:?}");
    let m = &out.means;
    let c = common::chassis();
    let (mt, g) = (c.total_mass_kg(), c.gravity());
    let alpha = 0.1f64.atan();
    let d = c.drag_n(25.0 / 3.6);
    // T3: closed form T_tot = R_u (D + m_t g sin α + f_r m_t g cos α) = 1580.8 N m.
    let closed = 0.4 * (d + mt * g * alpha.sin() + 0.05 * mt * g * alpha.cos());
    assert!((closed - 1580.8).abs() < 0.1);
    assert!(
        (m.torque_total_nm / closed - 1.0).abs() < 1e-3,
        "T_tot {}",
        m.torque_total_nm
    );
    let sum_fz: f64 = m.load_n.iter().sum();
    assert!(
        (sum_fz - mt * g * alpha.cos()).abs() < 5.0,
        "sum Fz {sum_fz}"
    );
    // T3: wheel loads vs V-11.1 with the run's own torque (within 0.5 %; ≈ 6209.5 / 6851.4 N).
    let (ms, mu, e, l) = (2500.0, 44.0, 0.30, 3.0);
    let (a, b) = (1.48, 1.52);
    let (sa, ca) = alpha.sin_cos();
    let t = m.torque_total_nm;
    let fz_f = (b * ms * g * ca - e * (ms * g * sa + d) - t) / (2.0 * l) + mu * g * ca;
    let fz_r = (a * ms * g * ca + e * (ms * g * sa + d) + t) / (2.0 * l) + mu * g * ca;
    let (got_f, got_r) = (
        WindowMeans::axle_mean(&m.load_n, 0),
        WindowMeans::axle_mean(&m.load_n, 1),
    );
    assert!((got_f / fz_f - 1.0).abs() < 5e-3, "front {got_f} vs {fz_f}");
    assert!((got_r / fz_r - 1.0).abs() < 5e-3, "rear {got_r} vs {fz_r}");
    assert!(got_r > got_f, "uphill load transfer to the rear");

    // T6: Σ Fx = D + m_t g sin α; Σ T_d ω = Σ T_s ω; T_rear = λ T_tot.
    // V-12.3's window (speed band 0.02 m/s) still admits a residual acceleration of the slow
    // PI mode (m_t u̇ ≈ 1 N at detection), so the ±0.5 N balance is checked after settling on.
    let mut sim = sim;
    while sim.time() < 40.0 {
        sim.step().unwrap();
    }
    let e_now = sim.evaluation();
    let sum_fx: f64 = e_now.wheels().iter().map(|w| w.drawbar_pull_n).sum();
    assert!((sum_fx - (d + mt * g * sa)).abs() < 0.5, "sum Fx {sum_fx}");
    assert!((e_now.torque_total_nm / closed - 1.0).abs() < 1e-3);
    assert!((m.drive_power_w / m.soil_power_w - 1.0).abs() < 1e-3);
    assert!((e_now.drive_power_w() / e_now.soil_power_w() - 1.0).abs() < 1e-4);
    let td: Vec<f64> = e_now.wheels().iter().map(|w| w.drive_torque_nm).collect();
    assert!(((td[2] + td[3]) - 0.5 * e_now.torque_total_nm).abs() <= 1e-12 * e_now.torque_total_nm);

    // T4: a straight run stays symmetric.
    let y = sim.state();
    for k in [ix::V, ix::P, ix::R, ix::PHI, ix::PSI, ix::Y] {
        assert!(y[k].abs() <= 1e-10, "state {k} = {:e}", y[k]);
    }
    let w = e_now.wheels();
    for (l, r) in [(0, 1), (2, 3)] {
        assert!((w[l].load_n - w[r].load_n).abs() <= 1e-9 * w[l].load_n);
        assert!((w[l].slip - w[r].slip).abs() <= 1e-12);
    }
}

#[test]
fn t7_steady_power_converges_in_dt() {
    let (a, _) = run(0.0, 50.0, 1e-3);
    let (b, _) = run(0.0, 50.0, 5e-4);
    assert_eq!(a.status, Status::Steady);
    assert_eq!(b.status, Status::Steady);
    let rel = (a.means.drive_power_w / b.means.drive_power_w - 1.0).abs();
    assert!(
        rel < 1e-3,
        "P(1 ms) {} vs P(0.5 ms) {}",
        a.means.drive_power_w,
        b.means.drive_power_w
    );
    // The flat-ground closed form with the same tire, T_tot = R_u (D + f_r m_t g), within the
    // residual acceleration that the V-12.3 window admits (< 1 %).
    let c = common::chassis();
    let closed = 0.4 * (c.drag_n(25.0 / 3.6) + 0.05 * c.total_mass_kg() * c.gravity());
    assert!((a.means.torque_total_nm / closed - 1.0).abs() < 1e-2);
}

#[test]
fn fwd_towed_rear_wheels_receive_no_torque_and_roll_at_zero_slip() {
    let (out, _) = run(0.0, 0.0, 1e-3);
    assert_eq!(out.status, Status::Steady);
    let m = &out.means;
    assert!(m.drive_torque_nm[2].abs() <= 0.0 && m.drive_torque_nm[3].abs() <= 0.0);
    // With T = R_u C_s s Fz a towed wheel rolls where T_s = 0: s = 0.
    assert!(m.slip[2].abs() < 1e-4, "towed slip {}", m.slip[2]);
    assert!(m.slip[0] > 0.01, "driven slip {}", m.slip[0]);
}
