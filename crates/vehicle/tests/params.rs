//! Parameter files: the proposed vehicle file loads; bad values give typed errors that name
//! the field, the value and the range.
#![allow(clippy::unwrap_used)] // tests

mod common;

use vehicle::{Chassis, ChassisError, Distribution, ParamError, RunConfig, RunParams};

fn run_params() -> RunParams {
    RunParams {
        split_rear_pct: 50.0,
        target_speed_kmh: 25.0,
        initial_speed_kmh: 20.0,
        grade: 0.0,
        inflation_kpa: 240.0,
        dt_s: 1e-3,
        t_end_s: 40.0,
    }
}

#[test]
fn proposed_file_gives_table4_masses_and_preloads() {
    let c = common::chassis();
    assert!((c.total_mass_kg() - 2676.0).abs() < 1e-9);
    assert!((c.wheelbase_m() - 3.0).abs() < 1e-12);
    // V-6.3: preloads 6213.0 N front, 6049.5 N rear.
    assert!((c.preload_n(true) - 6213.0).abs() < 0.05);
    assert!((c.preload_n(false) - 6049.5).abs() < 0.05);
    // V-2.2: k_t at 168 kPa.
    assert!((c.tire_stiffness_n_per_m(168e3) - 189_276.5).abs() < 1e-6);
    // V-3: drag 33.9 N at 25 km/h.
    assert!((c.drag_n(25.0 / 3.6) - 33.9).abs() < 0.05);
}

#[test]
fn negative_mass_is_rejected_with_field_value_and_range() {
    let mut p = common::vehicle_params();
    p.sprung_mass_kg = -2500.0;
    let err = Chassis::try_from(p).unwrap_err();
    assert_eq!(
        err,
        ChassisError::Param(ParamError::OutOfRange {
            field: "sprung_mass_kg",
            value: -2500.0,
            range: "(0, 1e5] kg"
        })
    );
    let msg = err.to_string();
    assert!(msg.contains("sprung_mass_kg") && msg.contains("-2500") && msg.contains("(0, 1e5] kg"));
}

#[test]
fn nan_stiffness_is_rejected_as_non_finite() {
    let mut p = common::vehicle_params();
    p.spring_rear_n_per_m = Some(f64::NAN);
    let err = Chassis::try_from(p).unwrap_err();
    assert!(matches!(
        err,
        ChassisError::Param(ParamError::NonFinite {
            field: "spring_rear_n_per_m",
            ..
        })
    ));
}

#[test]
fn split_outside_0_100_pct_is_rejected() {
    for bad in [-5.0, 100.5, 120.0] {
        let mut p = run_params();
        p.split_rear_pct = bad;
        let err = RunConfig::try_from(p).unwrap_err();
        match &err {
            ParamError::OutOfRange { field, value, .. } => {
                assert_eq!(*field, "split_rear_pct");
                assert!((value - bad).abs() < 1e-12);
            }
            other => panic!("unexpected error {other:?}"),
        }
        assert!(err.to_string().contains("[0, 100] %"));
        assert!(Distribution::two_axle(bad / 100.0).is_err());
    }
    assert!(Distribution::two_axle(1.0).is_ok());
}

#[test]
fn non_positive_step_is_rejected() {
    for bad in [0.0, -1e-3] {
        let mut p = run_params();
        p.dt_s = bad;
        let err = RunConfig::try_from(p).unwrap_err();
        assert!(matches!(err, ParamError::OutOfRange { field: "dt_s", .. }));
        assert!(err.to_string().contains("dt_s"), "{err}");
    }
}

#[test]
fn unknown_key_is_rejected_by_the_parser() {
    let text = format!("{}\nwheel_base_m = 3.0\n", common::SUV_TABLE4);
    let err = toml::from_str::<vehicle::VehicleParams>(&text).unwrap_err();
    assert!(err.to_string().contains("wheel_base_m"), "{err}");
}

#[test]
fn pi_controller_clamps_and_stops_integrating_when_saturated() {
    let pi = vehicle::PiSpeedController {
        kp: 800.0,
        ki: 400.0,
        t_max: 10_000.0,
    };
    // Negative command with negative error: torque 0, integral frozen.
    let (t, rate) = pi.command(-1.0, -10.0);
    assert!(t.abs() <= 0.0 && rate.abs() <= 0.0);
    // Saturated high with positive error: torque T_max, integral frozen.
    let (t, rate) = pi.command(5.0, 100.0);
    assert!((t - 10_000.0).abs() <= 0.0 && rate.abs() <= 0.0);
    // Saturated but error pulls back: integrates.
    let (_, rate) = pi.command(-0.5, 100.0);
    assert!((rate + 0.5).abs() < 1e-15);
    // Unsaturated.
    let (t, rate) = pi.command(1.0, 1.0);
    assert!((t - 1200.0).abs() < 1e-9 && (rate - 1.0).abs() < 1e-15);
}
