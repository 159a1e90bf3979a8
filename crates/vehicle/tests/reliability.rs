//! Long runs and unstable steps: a 600 s straight run stays bounded — speed, force
//! balance, rut memory — and its steady power equals a 20 s run's; a deliberately unstable
//! step stops with the non-finite error carrying the time and the degree of freedom.
#![allow(clippy::unwrap_used)] // tests

mod common;

use std::sync::Arc;

use common::{NoSoil, TestTire};
use terrain::SoilModel;
use tire::{DirectContact, SharedContact, TableGrid, TabulatedContact};
use vehicle::state as ix;
use vehicle::{Simulation, Vehicle, VehicleError};

/// Peak resident memory of this process [kB] (Linux), for the report.
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Mean driveline power [W] and mean speed [m/s] over `n` steps.
fn window(sim: &mut Simulation<'_>, n: usize) -> (f64, f64) {
    let (mut p, mut u) = (0.0, 0.0);
    for _ in 0..n {
        sim.step().unwrap();
        p += sim.evaluation().drive_power_w();
        u += sim.state()[ix::U];
    }
    (p / n as f64, u / n as f64)
}

#[test]
fn a_600_s_run_stays_bounded_and_matches_a_20_s_run() {
    // The k'φ × g sand: on the printed sand the AWD vehicle does not hold 25 km/h (V-14.2).
    let soil: Arc<dyn SoilModel> = Arc::new(common::sand_kphi_g());
    let direct = SharedContact::new(Arc::new(common::rigid_wheel()), soil.clone());
    let table = TabulatedContact::build(Arc::new(direct), TableGrid::vehicle_default());
    let mut cfg = common::run(50.0, 25.0, 25.0, 0.0);
    cfg.t_end = 600.0;
    let v = Vehicle::new(
        common::chassis(),
        cfg,
        vehicle::Distribution::two_axle(cfg.split_rear).unwrap(),
        &table,
    )
    .unwrap();
    let mut sim = Simulation::new(v).unwrap();
    let capacity = [sim.ruts()[0].capacity(), sim.ruts()[1].capacity()];
    let target = 25.0 / 3.6;
    let mass = common::chassis().total_mass_kg();
    // Settle for 18 s, then average 2 s: the "20 s run".
    for _ in 0..18_000 {
        sim.step().unwrap();
    }
    let (p20, u20) = window(&mut sim, 2000);
    let rss_20 = peak_rss_kb();
    let mut worst_speed: f64 = 0.0;
    let mut worst_balance: f64 = 0.0;
    while sim.time() < 598.0 - 1e-9 {
        for _ in 0..1000 {
            sim.step().unwrap();
        }
        let (y, e) = (sim.state(), sim.evaluation());
        assert!(y.iter().all(|v| v.is_finite()), "t = {}", sim.time());
        worst_speed = worst_speed.max((y[ix::U] - target).abs());
        // Longitudinal balance on flat ground: Σ F_x − D = m u̇ (small once steady).
        let fx: f64 = e.wheels().iter().map(|w| w.drawbar_pull_n).sum();
        worst_balance = worst_balance.max((fx - e.drag_n - mass * sim.derivative()[ix::U]).abs());
        for (rut, &cap) in sim.ruts().iter().zip(&capacity) {
            assert!(rut.len() <= cap && rut.capacity() == cap);
        }
    }
    let (p600, u600) = window(&mut sim, 2000);
    let rss_600 = peak_rss_kb();
    eprintln!(
        "600 s run: power {p20:.1} W at 20 s, {p600:.1} W at 600 s; max |u - 25 km/h| after 20 s \
         {:.4} km/h; max |ΣFx - D - m du/dt| {worst_balance:.2} N; peak RSS {rss_20:?} kB at 20 s, \
         {rss_600:?} kB at 600 s; rut samples {} of capacity {}",
        worst_speed * 3.6,
        sim.ruts()[0].len(),
        capacity[0]
    );
    // The 20 s window still carries the last ~0.1 % of the slow PI mode (decay 0.33 /s).
    assert!(
        (p600 / p20 - 1.0).abs() < 5e-3,
        "steady power drifted: {p20} -> {p600}"
    );
    assert!((u600 - u20).abs() < 5e-3 && worst_speed * 3.6 < 0.1);
    // The longitudinal residual includes the small pitch/heave coupling of the body; it must
    // stay a small fraction of the total drawbar pull scale (≈ 2 kN per axle here).
    assert!(
        worst_balance < 50.0,
        "force balance residual {worst_balance} N"
    );
    // Memory does not grow with the distance driven (the rut maps are fixed-capacity rings).
    if let (Some(a), Some(b)) = (rss_20, rss_600) {
        assert!(b <= a + 4096, "peak RSS grew from {a} kB to {b} kB");
    }
}

#[test]
fn an_unstable_step_stops_with_a_typed_divergence_error() {
    // RK4 is stable for |λ| dt < 2.78; the wheel-hop mode has |λ| ≈ 82 rad/s (V-12.1), so a
    // 0.1 s step diverges within a few steps.
    let soil = NoSoil;
    let tire = TestTire::new(0.05, 5.0);
    let mut cfg = common::run(50.0, 25.0, 25.0, 0.0);
    cfg.dt = 0.1;
    let contact2 = DirectContact::new(&tire, &soil);
    let v = Vehicle::new(
        common::chassis(),
        cfg,
        vehicle::Distribution::two_axle(cfg.split_rear).unwrap(),
        &contact2,
    )
    .unwrap();
    let mut sim = Simulation::new(v).unwrap();
    let err = (0..10_000)
        .find_map(|_| sim.step().err())
        .expect("the run must stop with an error");
    // The state leaves its physical range (and would make the contact solve fail) long
    // before it reaches infinity: the guard names the time and the degree of freedom.
    let (t_s, dof) = match &err {
        VehicleError::Diverged {
            t_s,
            dof,
            value,
            bound,
        } => {
            assert!(value.abs() > *bound);
            (*t_s, *dof)
        }
        VehicleError::NonFinite { t_s, dof, value } => {
            assert!(!value.is_finite());
            (*t_s, *dof)
        }
        other => panic!("expected a divergence error, got {other:?}"),
    };
    assert!(t_s > 0.0 && t_s < 10.0, "t = {t_s}");
    let msg = err.to_string();
    assert!(
        msg.contains(&dof.to_string()) && msg.contains("t = "),
        "{msg}"
    );
    eprintln!("unstable step: {msg}");
}

#[test]
fn a_step_longer_than_the_run_is_rejected() {
    let mut p = vehicle::RunParams {
        split_rear_pct: 50.0,
        target_speed_kmh: 25.0,
        initial_speed_kmh: 20.0,
        grade: 0.0,
        inflation_kpa: 240.0,
        dt_s: 0.05,
        t_end_s: 0.01,
    };
    let err = vehicle::RunConfig::try_from(p.clone())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("dt_s") && err.contains("no longer than the run"),
        "{err}"
    );
    p.t_end_s = 1.0;
    assert!(vehicle::RunConfig::try_from(p).is_ok());
}
