//! Property tests over wide, valid parameter ranges (issue 6): loads 100 N – 50 kN, slip
//! −0.9 … 0.9, radius 0.1 – 1.5 m, width 0.05 – 1 m, soil parameters across published
//! ranges. Every solve must return either a finite solution whose vertical balance closes,
//! or one of the documented physical outcomes — never a panic, a NaN or a solver failure.

use proptest::prelude::*;
use terrain::{BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, PassHistory};
use tire::{ChanSandu, ContactError, ContactQuery, ContactSolution, RigidWheel, TireModel};

use crate::common::{HOLM, tire_params};

/// Reece-form soils spanning dry sands to clays (Reece 1965; Wong, Theory of Ground
/// Vehicles, 4th ed., Table 2.3 converted to Reece's form).
fn soil() -> impl Strategy<Value = BekkerReeceParams> {
    (
        0.0..300.0f64,   // k'c
        5.0..2000.0f64,  // k'phi
        0.3..1.3f64,     // n
        0.0..20e3f64,    // c [Pa]
        5.0..45.0f64,    // phi [deg]
        0.002..0.06f64,  // kx [m]
        10e3..21e3f64,   // gamma [N/m^3]
        0.3..1.2f64,     // n0
        0.0..0.8f64,     // n1
        prop::bool::ANY, // exponent reading
    )
        .prop_map(
            |(kc, kphi, n, c, phi, kx, gamma, n0, n1, stat)| BekkerReeceParams {
                name: "random".into(),
                cohesive_modulus: kc,
                frictional_modulus: kphi,
                sinkage_exponent: n,
                cohesion_pa: c,
                friction_angle_deg: phi,
                shear_modulus_m: kx,
                unit_weight_n_per_m3: gamma,
                slip_sinkage_n0: n0,
                slip_sinkage_n1: n1,
                exponent_reading: if stat {
                    ExponentReading::StaticExponent
                } else {
                    ExponentReading::SlipSinkage
                },
            },
        )
}

fn history() -> impl Strategy<Value = PassHistory> {
    (0u32..4, -0.9..0.9f64).prop_map(|(n, s0)| PassHistory::new(n, s0))
}

fn check_outcome(r: Result<ContactSolution, ContactError>, load: f64) -> Result<(), TestCaseError> {
    match r {
        Ok(sol) => {
            let v = [
                sol.entry_angle_rad,
                sol.sinkage_m,
                sol.drawbar_pull_n,
                sol.torque_nm,
                sol.max_normal_stress_pa,
                sol.vertical_force_n,
            ];
            prop_assert!(
                v.iter().all(|x| x.is_finite()),
                "non-finite solution {:?}",
                sol
            );
            prop_assert!(
                (sol.vertical_force_n - load).abs() <= 1e-6 * load,
                "residual {}",
                sol.vertical_force_n - load
            );
            prop_assert!(sol.sinkage_m >= 0.0 && sol.entry_angle_rad > sol.exit_angle_rad);
            if let Some(eta) = sol.tractive_efficiency() {
                prop_assert!(eta.is_finite());
            }
        }
        Err(ContactError::Buried { load_n, max_load_n }) => {
            prop_assert!(max_load_n.is_finite() && max_load_n < load_n);
        }
        Err(ContactError::LoadTooSmall { .. } | ContactError::InvalidShape { .. }) => {}
        Err(e) => prop_assert!(false, "undocumented outcome for a valid input: {e:?}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn rigid_wheel_never_fails_badly(
        p in soil(),
        radius in 0.1..1.5f64,
        width in 0.05..1.0f64,
        load in 100.0..50e3f64,
        slip in -0.9..0.9f64,
        h in history(),
    ) {
        let soil = MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap();
        let wheel = RigidWheel::new(radius, width, 0.4, 0.2, 0.0).unwrap();
        let q = ContactQuery::new(load, slip).with_history(h);
        let r = wheel.solve(&soil, &q, None);
        if let Ok(sol) = &r {
            // The warm start from the solution itself returns the same root.
            let w = wheel.solve(&soil, &q, Some(sol.warm_start())).unwrap();
            prop_assert!((w.entry_angle_rad - sol.entry_angle_rad).abs() <= 1e-9);
        }
        check_outcome(r, load)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn flexible_tire_never_fails_badly(
        p in soil(),
        radius in 0.1..1.5f64,
        width in 0.05..1.0f64,
        inflation_kpa in 60.0..400.0f64,
        load in 100.0..50e3f64,
        slip in -0.9..0.9f64,
        h in history(),
    ) {
        let soil = MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap();
        let mut tp = tire_params();
        tp.radius_m = radius;
        tp.width_m = width;
        tp.inflation_kpa = inflation_kpa;
        let tire = ChanSandu::from_params(&tp).unwrap();
        check_outcome(tire.solve(&soil, &ContactQuery::new(load, slip).with_history(h), None), load)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 50_000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Any valid parameter set passes the soil-model contract at random points.
    #[test]
    fn soil_stresses_are_finite_and_ordered(
        p in soil(),
        width in 0.05..1.0f64,
        slip in -0.9..0.9f64,
        h in history(),
        z in 0.0..2.0f64,
        j in -1.0..1.0f64,
    ) {
        let soil = MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap();
        let at = terrain::SoilModel::prepare(&soil, terrain::SoilLoading::new(width, slip, h)).unwrap();
        let sigma = terrain::SoilModel::normal_stress(&soil, z, &at);
        let sigma2 = terrain::SoilModel::normal_stress(&soil, z * 1.1 + 1e-3, &at);
        let tau = terrain::SoilModel::shear_stress(&soil, sigma, j, &at);
        prop_assert!(sigma.is_finite() && sigma >= 0.0 && sigma2 >= sigma);
        prop_assert!(tau.is_finite() && tau * j >= 0.0);
    }
}
