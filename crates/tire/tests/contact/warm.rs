//! A warm start changes the cost of a solve, never its root: warm-started solves return the
//! cold solve's entry angle, driving and braking, from nearby warm starts (where braking
//! solves take the envelope's shortcut) and from far ones (where they must fall back to the
//! scan), on the figure soils and on random valid soils.

use crate::common::*;
use terrain::{BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, PassHistory, SoilModel};
use tire::{ContactQuery, RigidWheel, TireModel};

/// Entry angles of a warm and a cold solve agree to this \[rad\]: both refine to 1e-13 rad
/// on the same rule, from different starting points.
const SAME_ROOT_RAD: f64 = 1e-10;

/// Warm-starts `query` from a solve at `(load, slip)` and checks the root against the cold
/// solve (or that both fail alike).
fn check(tire: &dyn TireModel, soil: &dyn SoilModel, query: &ContactQuery, from: (f64, f64)) {
    let cold = tire.solve(soil, query, None);
    let seed = ContactQuery::new(from.0, from.1).with_history(query.history);
    let Ok(seed) = tire.solve(soil, &seed, None) else {
        return;
    };
    let warm = tire.solve(soil, query, Some(seed.warm_start()));
    match (&cold, &warm) {
        (Ok(c), Ok(w)) => {
            let d = (c.entry_angle_rad - w.entry_angle_rad).abs();
            assert!(
                d <= SAME_ROOT_RAD,
                "{} on {}, {query:?} warm from {from:?}: θ_e {} cold vs {} warm",
                tire.name(),
                soil.name(),
                c.entry_angle_rad,
                w.entry_angle_rad
            );
            assert!(rel(w.drawbar_pull_n, c.drawbar_pull_n, query.load_n) <= 1e-8);
        }
        (Err(c), Err(w)) => assert_eq!(
            std::mem::discriminant(c),
            std::mem::discriminant(w),
            "{c} vs {w}"
        ),
        _ => panic!("{query:?} warm from {from:?}: cold {cold:?} vs warm {warm:?}"),
    }
}

fn wheels() -> [RigidWheel; 3] {
    [
        rigid(),
        RigidWheel::new(0.4, 0.265, 0.4, 0.2, -0.08).unwrap(),
        rigid().with_size(0.5, 0.35).unwrap(),
    ]
}

#[test]
fn warm_starts_keep_the_cold_root_on_the_figure_soils() {
    for soil in [sand(), sand_kphi_g(), loam()] {
        for wheel in wheels() {
            for load in [1500.0, 4000.0, 7000.0, 11000.0] {
                for k in -16..=18 {
                    let s = 0.05 * f64::from(k);
                    for (n, s0) in [(0, 0.0), (1, 0.3)] {
                        let q = ContactQuery::new(load, s).with_history(PassHistory::new(n, s0));
                        // Nearby (a vehicle's next stage), and far in load and in slip.
                        check(&wheel, &soil, &q, (load * 1.01, s + 0.002));
                        check(&wheel, &soil, &q, (load * 0.4, s));
                        check(&wheel, &soil, &q, (load, (s - 0.4).max(-0.8)));
                    }
                }
            }
        }
    }
}

#[test]
fn warm_starts_keep_the_cold_root_on_random_soils() {
    let mut x = 0x2026_1216_u64;
    let mut uniform = |lo: f64, hi: f64| {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * (x >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..40 {
        let p = BekkerReeceParams {
            name: "random".into(),
            cohesive_modulus: uniform(0.0, 100.0),
            frictional_modulus: uniform(20.0, 1500.0),
            sinkage_exponent: uniform(0.3, 1.3),
            cohesion_pa: uniform(0.0, 5000.0),
            friction_angle_deg: uniform(20.0, 40.0),
            shear_modulus_m: uniform(0.005, 0.05),
            unit_weight_n_per_m3: uniform(12000.0, 20000.0),
            slip_sinkage_n0: uniform(0.5, 1.0),
            slip_sinkage_n1: uniform(0.0, 0.8),
            exponent_reading: ExponentReading::SlipSinkage,
        };
        let soil = MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap();
        let wheel = RigidWheel::new(0.4, 0.265, 0.4, 0.2, uniform(-0.15, 0.0)).unwrap();
        for _ in 0..25 {
            let (load, s) = (uniform(1000.0, 11000.0), uniform(-0.8, 0.1));
            let q = ContactQuery::new(load, s).with_history(PassHistory::new(1, uniform(0.0, 1.0)));
            let from = (
                load * uniform(0.3, 1.7),
                (s + uniform(-0.3, 0.3)).clamp(-0.8, 0.9),
            );
            check(&wheel, &soil, &q, from);
            check(&wheel, &soil, &q, (load * 1.003, s - 0.001));
        }
    }
}

#[test]
fn warm_braking_solves_keep_the_literal_root_on_a_kinked_pressure_law() {
    // It states its shear strength, so braking warm starts take the envelope's shortcut on
    // it: they must still return the literal scan's root.
    let soil = Hardpan::over(sand_kphi_g(), true);
    let literal = rigid().with_search(tire::RootSearch::Literal);
    let fast = rigid();
    for load in [2000.0, 4500.0, 7000.0, 10000.0] {
        for k in -16..=2 {
            let s = 0.05 * f64::from(k);
            let q = ContactQuery::new(load, s);
            let lit = literal.solve(&soil, &q, None);
            for from in [(load * 1.01, s + 0.002), (load * 0.4, s), (load * 1.5, s)] {
                let seed = ContactQuery::new(from.0, from.1);
                let Ok(seed) = fast.solve(&soil, &seed, None) else {
                    continue;
                };
                let warm = fast.solve(&soil, &q, Some(seed.warm_start()));
                match (&lit, &warm) {
                    (Ok(a), Ok(b)) => assert!(
                        (a.entry_angle_rad - b.entry_angle_rad).abs() <= SAME_ROOT_RAD,
                        "Fz {load}, s {s}, warm from {from:?}: {} vs {}",
                        a.entry_angle_rad,
                        b.entry_angle_rad
                    ),
                    (Err(a), Err(b)) => assert_eq!(a.kind(), b.kind(), "Fz {load}, s {s}"),
                    (a, b) => panic!("Fz {load}, s {s}: literal {a:?} vs warm {b:?}"),
                }
            }
        }
    }
}
