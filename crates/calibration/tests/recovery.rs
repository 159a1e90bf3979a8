//! Synthetic recovery: data generated from known parameters with noise, fitted back. Over 200
//! fixed seeds the reported 95 % intervals must cover the true values in 90–99 % of cases.
//! The seeds are fixed, so the run is the same every time; `cargo xtask fuzz` draws fresh ones.
#![allow(missing_docs, clippy::unwrap_used)] // test code

use calibration::stats::Rng;
use calibration::{
    BranchTolerance, Calibration, LmOptions, NaturalSoil, PlateLaw, PlateTest, ShearTest,
    SoilParam, calibrate,
};

mod common;

const SEEDS: u64 = 200;

fn truth(law: PlateLaw) -> NaturalSoil {
    match law {
        PlateLaw::Bekker => common::bekker_sand(),
        PlateLaw::Reece => NaturalSoil {
            law,
            n: 0.9,
            kc: 40.0,
            kphi: 400.0,
            c: 1500.0,
            phi: 30f64.to_radians(),
            k: 0.012,
            gamma: 15e3,
            n1: 0.0,
        },
    }
}

fn lab_tol() -> BranchTolerance {
    BranchTolerance {
        relative: 1.0,
        absolute_pa: 1e12,
    }
}

/// Plates of the given widths, 40 rows each to 60 mm, 2 % noise.
fn plates(s: &NaturalSoil, widths: &[f64], rng: &mut Rng) -> Vec<PlateTest> {
    widths
        .iter()
        .enumerate()
        .map(|(k, &b)| {
            let z: Vec<f64> = (1..=40).map(|i| 0.0015 * f64::from(i)).collect();
            let p: Vec<f64> = z
                .iter()
                .map(|&z| s.plate_pressure(z, b) * (1.0 + 0.02 * rng.normal()))
                .collect();
            PlateTest::new(&format!("plate{k}"), b, 0.0, &z, &p, lab_tol()).unwrap()
        })
        .collect()
}

/// Shear curves at the given normal stresses, 40 rows each to 60 mm, 2 % of peak noise.
fn shears(s: &NaturalSoil, sigmas: &[f64], rng: &mut Rng) -> Vec<ShearTest> {
    sigmas
        .iter()
        .enumerate()
        .map(|(k, &sig)| {
            let j: Vec<f64> = (1..=40).map(|i| 0.0015 * f64::from(i)).collect();
            let peak = s.strength(sig);
            let t: Vec<f64> = j
                .iter()
                .map(|&j| s.shear_stress(sig, j) + 0.02 * peak * rng.normal())
                .collect();
            ShearTest::new(&format!("shear{k}"), sig, &j, &t).unwrap()
        })
        .collect()
}

fn covered(cal: &Calibration, name: &str, truth: f64) -> bool {
    let e = cal
        .estimate(name)
        .unwrap_or_else(|| panic!("no estimate {name}"));
    let (lo, hi) = e.interval.unwrap();
    lo <= truth && truth <= hi
}

fn coverage(law: PlateLaw, widths: &[f64], sigmas: &[f64], params: &[SoilParam]) {
    let s = truth(law);
    let mut hits = vec![0u32; params.len()];
    for seed in 0..SEEDS {
        let mut rng =
            Rng::new(common::first_seed(&format!("{law:?}{params:?}"), 1000).wrapping_add(seed));
        let p = common::lab_problem(
            law,
            plates(&s, widths, &mut rng),
            shears(&s, sigmas, &mut rng),
        );
        let cal = calibrate(&p, &LmOptions::default()).unwrap();
        assert!(cal.converged, "seed {seed}");
        assert!(cal.held.is_empty(), "seed {seed}: {:?}", cal.held);
        for (h, q) in hits.iter_mut().zip(params) {
            if covered(&cal, q.name(), s.get(*q)) {
                *h += 1;
            }
        }
    }
    for (h, q) in hits.iter().zip(params) {
        let rate = f64::from(*h) / SEEDS as f64;
        eprintln!("{law:?} {}: coverage {rate:.3}", q.name());
        assert!(
            (0.90..=0.99).contains(&rate),
            "{}: coverage {rate}",
            q.name()
        );
    }
}

#[test]
fn coverage_of_bekker_plates_of_two_widths() {
    coverage(
        PlateLaw::Bekker,
        &[0.05, 0.1],
        &[],
        &[
            SoilParam::SinkageExponent,
            SoilParam::CohesiveModulus,
            SoilParam::FrictionalModulus,
        ],
    );
}

#[test]
fn coverage_of_shear_at_three_stresses() {
    coverage(
        PlateLaw::Bekker,
        &[],
        &[10e3, 30e3, 60e3],
        &[
            SoilParam::Cohesion,
            SoilParam::FrictionAngle,
            SoilParam::ShearModulus,
        ],
    );
}

#[test]
fn coverage_of_reece_plates_and_shear_jointly() {
    coverage(
        PlateLaw::Reece,
        &[0.05, 0.1],
        &[10e3, 30e3, 60e3],
        &[
            SoilParam::SinkageExponent,
            SoilParam::CohesiveModulus,
            SoilParam::FrictionalModulus,
            SoilParam::Cohesion,
            SoilParam::FrictionAngle,
            SoilParam::ShearModulus,
        ],
    );
}
