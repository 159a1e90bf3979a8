//! The fast contact quadrature against the converged reference (adaptive Gauss–Kronrod on
//! every piece, to 1e-12): `θ_e`, `z_0`, `F_x` and `T` to 1e-6 relative, with floors
//! `1e-6 F_z` and `1e-6 R_u F_z`, over the figure grids and over random valid soils.

use crate::common::*;
use terrain::{BekkerReece, BekkerReeceParams, ExponentReading, MultiPass, PassHistory, SoilModel};
use tire::testing::{REFERENCE_TOLERANCE, ReferenceGap, check_against_reference, reference_gap};
use tire::{ContactQuery, TireModel};

const LOADS: [f64; 4] = [2000.0, 4500.0, 7000.0, 10000.0];
const HISTORIES: [(u32, f64); 3] = [(0, 0.0), (1, 0.2), (2, 0.6)];

fn slips() -> impl Iterator<Item = f64> {
    (-8..=8)
        .map(|k| f64::from(k) * 0.1)
        .chain([0.01, -0.01, 0.05, 0.9, -0.9])
}

/// A fixed pseudo-random sequence (SplitMix64), for reproducible random soils.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The worst gap of `tire` on `soil` over the loads, slips and histories.
fn worst(tire: &dyn TireModel, soil: &dyn SoilModel) -> ReferenceGap {
    let mut worst = ReferenceGap::default();
    for load in LOADS {
        for s in slips() {
            for (n, s0) in HISTORIES {
                let q = ContactQuery::new(load, s).with_history(PassHistory::new(n, s0));
                let gap = reference_gap(tire, soil, &q, f64::INFINITY)
                    .unwrap_or_else(|e| panic!("{e}"))
                    .expect("built-in tires have a reference");
                if gap.max() > worst.max() {
                    worst = gap;
                    if std::env::var_os("TRACTIVE_REFERENCE_VERBOSE").is_some() {
                        eprintln!("  new worst {:.2e} at {q:?}", gap.max());
                    }
                }
            }
        }
    }
    worst
}

#[test]
fn rigid_wheel_matches_the_reference_on_the_figure_soils() {
    let big = rigid().with_size(0.5, 0.35).unwrap();
    for (wheel, soil) in [
        (rigid(), sand()),
        (rigid(), sand_kphi_g()),
        (rigid(), loam()),
        (big, sand()),
    ] {
        let gap = worst(&wheel, &soil);
        eprintln!("{} on {}: worst gap {gap:?}", wheel.name(), soil.name());
        assert!(gap.max() <= REFERENCE_TOLERANCE, "{gap:?}");
    }
}

#[test]
fn flexible_tire_matches_the_reference_on_the_figure_soils() {
    for soil in [loam(), sand_kphi_g()] {
        let gap = worst(&flexible(), &soil);
        eprintln!("flexible on {}: worst gap {gap:?}", soil.name());
        assert!(gap.max() <= REFERENCE_TOLERANCE, "{gap:?}");
    }
}

/// Random valid soils over the ranges the parameter files accept, on a fixed sequence.
#[test]
fn both_tires_match_the_reference_on_random_soils() {
    let mut rng = Rng(20_261_216);
    for _ in 0..12 {
        let p = BekkerReeceParams {
            name: "random".into(),
            cohesive_modulus: rng.uniform(0.0, 100.0),
            frictional_modulus: rng.uniform(20.0, 1500.0),
            sinkage_exponent: rng.uniform(0.3, 1.3),
            cohesion_pa: rng.uniform(0.0, 5000.0),
            friction_angle_deg: rng.uniform(20.0, 40.0),
            shear_modulus_m: rng.uniform(0.005, 0.05),
            unit_weight_n_per_m3: rng.uniform(12000.0, 20000.0),
            slip_sinkage_n0: rng.uniform(0.5, 1.0),
            slip_sinkage_n1: rng.uniform(0.0, 0.8),
            exponent_reading: ExponentReading::SlipSinkage,
        };
        let soil = MultiPass::new(BekkerReece::try_from(p).unwrap(), HOLM).unwrap();
        for tire in [&rigid() as &dyn TireModel, &flexible()] {
            for _ in 0..20 {
                let q = ContactQuery::new(rng.uniform(1000.0, 10000.0), rng.uniform(-0.9, 0.9))
                    .with_history(PassHistory::new(
                        (rng.next() % 3) as u32,
                        rng.uniform(-0.5, 0.9),
                    ));
                if let Err(e) = check_against_reference(tire, &soil, &q) {
                    panic!("{e}");
                }
            }
        }
    }
}

/// How the worst gap falls with the nodes per piece (a study, not a check: `--ignored`).
#[test]
#[ignore = "a convergence study; prints a table"]
fn convergence_study() {
    for n in [4usize, 6, 8, 10, 12, 16, 24] {
        let r = worst(&rigid().with_nodes(n), &sand());
        let l = worst(&rigid().with_nodes(n), &loam());
        let f = worst(&flexible().with_nodes(n), &loam());
        eprintln!(
            "n = {n:2}: rigid sand {:.2e}, rigid loam {:.2e}, flexible loam {:.2e}",
            r.max(),
            l.max(),
            f.max()
        );
    }
}
