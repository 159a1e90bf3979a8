//! Named regression cases: inputs at full precision that once returned an `Ok` whose vertical
//! balance missed the load by more than 1e-6 F_z, or another defect the fuzz command found.

use terrain::{BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, PassHistory};
use tire::{ChanSandu, ContactError, ContactQuery, TireModel};

use crate::common::{HOLM, tire_params};

fn flexible_on(radius_m: f64, width_m: f64, inflation_kpa: f64) -> ChanSandu {
    let mut tp = tire_params();
    tp.radius_m = radius_m;
    tp.width_m = width_m;
    tp.inflation_kpa = inflation_kpa;
    ChanSandu::from_params(&tp).unwrap()
}

/// The balance the solver promises, or a typed error that says why no root is representable.
fn assert_balanced(r: Result<tire::ContactSolution, ContactError>, load: f64) {
    match r {
        Ok(sol) => assert!(
            (sol.vertical_force_n - load).abs() <= 1e-6 * load,
            "residual {} N at sinkage {} m",
            sol.vertical_force_n - load,
            sol.sinkage_m
        ),
        Err(e) => panic!("valid input failed: {e:?}"),
    }
}

/// The minimal input of a flaky property-test failure: a tiny load on a wide, stiff soil; the
/// root lies about 1e-6 rad past the end of the flat section, where the sinkage was computed
/// as the difference of two nearly equal radii (residual 1.3e-3 N of 100 N).
#[test]
fn flexible_tiny_sinkage_stiff_wide_tire() {
    let p = BekkerReeceParams {
        name: "random".into(),
        cohesive_modulus: 187.67635031589447,
        frictional_modulus: 1797.6239973533275,
        sinkage_exponent: 0.30224093473269464,
        cohesion_pa: 3585.136071323994,
        friction_angle_deg: 5.0,
        shear_modulus_m: 0.002,
        unit_weight_n_per_m3: 20946.57870397325,
        slip_sinkage_n0: 0.3,
        slip_sinkage_n1: 0.10328897908401867,
        exponent_reading: ExponentReading::SlipSinkage,
    };
    let soil = MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap();
    let tire = flexible_on(0.2371145635594695, 0.9397963751850318, 60.0);
    let q = ContactQuery::new(100.0, 0.0).with_history(PassHistory::VIRGIN);
    assert_balanced(tire.solve(&soil, &q, None), 100.0);
}

#[allow(clippy::too_many_arguments)] // one soil parameter per argument, in table order
fn random_soil(
    kc: f64,
    kphi: f64,
    n: f64,
    c: f64,
    phi_deg: f64,
    kx: f64,
    gamma: f64,
    n0: f64,
    n1: f64,
    reading: ExponentReading,
) -> MultiPass<BekkerReece> {
    let p = BekkerReeceParams {
        name: "random".into(),
        cohesive_modulus: kc,
        frictional_modulus: kphi,
        sinkage_exponent: n,
        cohesion_pa: c,
        friction_angle_deg: phi_deg,
        shear_modulus_m: kx,
        unit_weight_n_per_m3: gamma,
        slip_sinkage_n0: n0,
        slip_sinkage_n1: n1,
        exponent_reading: reading,
    };
    MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap()
}

/// A large, wide tire at low pressure and a light load after one braked pass: sinkage
/// 1.7e-12 m, relative balance error 1.7e-5 before the fix. The geometry and query are the
/// ones a user's random check reported (given to four digits); the soil is the first of a
/// seeded search over the property-test soils that reproduced the miss with them.
#[test]
fn flexible_light_load_after_a_braked_pass() {
    let soil = random_soil(
        56.11031796608061,
        1675.7408241322205,
        0.7820148172006345,
        2068.6582974222574,
        16.482340139104064,
        0.02880154580171528,
        18915.509841972267,
        0.30377672204848866,
        0.3249818340453555,
        ExponentReading::SlipSinkage,
    );
    let tire = flexible_on(1.1178, 0.9744, 71.3);
    let q = ContactQuery::new(418.9, 0.0368).with_history(PassHistory::new(1, -0.224));
    assert_balanced(tire.solve(&soil, &q, None), 418.9);
}

/// The second reported geometry: two earlier driven passes, braking: sinkage 1.3e-11 m,
/// relative balance error 1.3e-6 before the fix (soil found as above).
#[test]
fn flexible_light_load_braking_after_two_passes() {
    let soil = random_soil(
        202.46468447112255,
        1876.864714624761,
        0.30923461134315605,
        13671.121194439933,
        41.9558784978054,
        0.043197696863802225,
        11238.73094886025,
        0.321265851959364,
        0.08274196866601832,
        ExponentReading::StaticExponent,
    );
    let tire = flexible_on(1.3884, 0.9023, 74.0);
    let q = ContactQuery::new(140.3, -0.2266).with_history(PassHistory::new(2, 0.612));
    assert_balanced(tire.solve(&soil, &q, None), 140.3);
}

/// Found by the fixed-seed fuzz set (200 000 flexible cases): a moderate load, but a stiff
/// second-pass soil under a large tire: residual −8.0e-3 N of 7930.5 N before the fix.
#[test]
fn flexible_stiff_second_pass_large_tire() {
    let soil = random_soil(
        279.3307022349216,
        1640.9872515378925,
        0.5197904047700226,
        1555.6436787628484,
        8.523163228612743,
        0.01257160029543459,
        17701.70429773844,
        0.30715258972420983,
        0.033053322020328464,
        ExponentReading::SlipSinkage,
    );
    let tire = flexible_on(1.3609504126661214, 0.9588239124600914, 143.73838790596656);
    let load = 7930.518637005854;
    let q = ContactQuery::new(load, -0.04804720566829053)
        .with_history(PassHistory::new(1, 0.5047768890683193));
    assert_balanced(tire.solve(&soil, &q, None), load);
}
