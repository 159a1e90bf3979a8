//! Physical properties of the rigid wheel and the flexible tire that follow from the
//! equations or that the paper states (S-4 to S-6, S-10a).

use crate::common::*;
use terrain::{PassHistory, SoilModel};
use tire::{ContactQuery, ContactSolution, RigidWheel, RootSearch, TireModel};

const LOADS: [f64; 3] = [5000.0, 7000.0, 9000.0];

fn slips() -> impl Iterator<Item = f64> {
    (-16..=18).map(|i| f64::from(i) * 0.05)
}

fn solve(
    t: &dyn TireModel,
    soil: &dyn SoilModel,
    load: f64,
    slip: f64,
    h: PassHistory,
) -> ContactSolution {
    t.solve(soil, &ContactQuery::new(load, slip).with_history(h), None)
        .unwrap()
}

/// The vertical balance (eq 13) closes over the whole test grid, both tires, every soil.
#[test]
fn vertical_balance_residual_is_tiny_everywhere() {
    let flex = flexible();
    let rigid = rigid();
    let cases: [(&dyn TireModel, &dyn SoilModel); 4] = [
        (&rigid, &sand()),
        (&rigid, &sand_kphi_g()),
        (&rigid, &loam()),
        (&flex, &loam()),
    ];
    for (t, soil) in cases {
        for load in LOADS {
            for s in slips() {
                for h in [PassHistory::VIRGIN, PassHistory::new(1, s.max(0.0))] {
                    let sol = solve(t, soil, load, s, h);
                    let r = (sol.vertical_force_n - load).abs();
                    assert!(
                        r <= 1e-6 * load,
                        "{}: Fz {load}, s {s}: residual {r} N",
                        t.name()
                    );
                }
            }
        }
    }
}

/// The fast search returns the first root of the literal 45-point scan (S-5, S-9),
/// cold and warm-started from the previous slip, over the test grid.
#[test]
fn fast_search_finds_the_literal_scan_root() {
    let flex = flexible();
    let flex_lit = flexible().with_search(RootSearch::Literal);
    let rigid_fast = rigid();
    let rigid_lit = rigid().with_search(RootSearch::Literal);
    let pairs: [(&dyn TireModel, &dyn TireModel, &dyn SoilModel); 4] = [
        (&rigid_fast, &rigid_lit, &sand()),
        (&rigid_fast, &rigid_lit, &sand_kphi_g()),
        (&rigid_fast, &rigid_lit, &loam()),
        (&flex, &flex_lit, &loam()),
    ];
    for (fast, lit, soil) in pairs {
        for load in LOADS {
            let mut warm = None;
            for s in slips() {
                let q = ContactQuery::new(load, s);
                let a = lit.solve(soil, &q, None).unwrap();
                let b = fast.solve(soil, &q, None).unwrap();
                let c = fast.solve(soil, &q, warm).unwrap();
                for (label, x) in [("cold", &b), ("warm", &c)] {
                    let d = (x.entry_angle_rad - a.entry_angle_rad).abs();
                    assert!(
                        d <= 1e-11,
                        "{} {label}: Fz {load}, s {s}: theta_e differs by {d:e}",
                        fast.name()
                    );
                    assert!(rel(x.drawbar_pull_n, a.drawbar_pull_n, 1.0) <= 1e-9);
                }
                warm = Some(c.warm_start());
            }
        }
    }
}

/// σ is continuous at θ_m and vanishes at θ_e and θ_b (eqs 5, 6).
#[test]
fn rigid_normal_stress_is_continuous_and_vanishes_at_the_ends() {
    let wheel = rigid();
    let soil = sand();
    for s in [-0.5, 0.0, 0.2, 0.8] {
        let sol = solve(&wheel, &soil, 7000.0, s, PassHistory::VIRGIN);
        let tm = sol.max_stress_angle_rad;
        let sig = |t: f64| wheel.stresses_at(&soil, &sol, t).unwrap().normal_stress_pa;
        let peak = sig(tm);
        assert!(rel(peak, sol.max_normal_stress_pa, 1.0) < 1e-12);
        for eps in [1e-6, 1e-9] {
            let jump = (sig(tm - eps) - sig(tm + eps)).abs();
            assert!(jump < 1e-3 * peak, "s {s}: jump {jump} Pa at theta_m");
        }
        assert!(sig(sol.entry_angle_rad) == 0.0, "sigma(theta_e) must be 0");
        assert!(
            sig(sol.exit_angle_rad).abs() < 1e-9 * peak,
            "sigma(theta_b) must be 0"
        );
        // The peak is the maximum along the contact.
        let profile = wheel.stress_profile(&soil, &sol, 401).unwrap();
        assert!(
            profile
                .iter()
                .all(|p| p.normal_stress_pa <= peak * (1.0 + 1e-12))
        );
    }
}

/// Doubling the nodes per piece changes the results by less than 1e-5 (relative, with an
/// absolute floor where contributions cancel: S-11).
#[test]
fn quadrature_48_and_96_nodes_agree() {
    let flex = flexible();
    let flex96 = flexible().with_nodes(96);
    let r48 = rigid();
    let r96 = rigid().with_nodes(96);
    let pairs: [(&dyn TireModel, &dyn TireModel, &dyn SoilModel); 3] = [
        (&r48, &r96, &sand()),
        (&r48, &r96, &sand_kphi_g()),
        (&flex, &flex96, &loam()),
    ];
    for (a, b, soil) in pairs {
        for load in LOADS {
            for s in slips() {
                let x = solve(a, soil, load, s, PassHistory::VIRGIN);
                let y = solve(b, soil, load, s, PassHistory::VIRGIN);
                assert!(
                    rel(x.sinkage_m, y.sinkage_m, 1e-3) < 1e-5,
                    "{} z0 at {load}, {s}",
                    a.name()
                );
                // Floors Fz/4 and R Fz/4: where Fx or T is small because its positive and negative
                // contributions cancel (strong braking, S-11), the error is measured against
                // a quarter of the natural force and moment scales instead.
                let fx_floor = 0.25 * load;
                let t_floor = 0.25 * a.radius_m() * load;
                assert!(
                    rel(x.drawbar_pull_n, y.drawbar_pull_n, fx_floor) < 1e-5,
                    "{} Fx at {load}, {s}",
                    a.name()
                );
                assert!(
                    rel(x.torque_nm, y.torque_nm, t_floor) < 1e-5,
                    "{} T at {load}, {s}: {} vs {}",
                    a.name(),
                    x.torque_nm,
                    y.torque_nm
                );
            }
        }
    }
}

/// Fig. 5: a second pass gives more drawbar pull and less (relative) sinkage, and a driven
/// first pass compacts more than a towed one.
#[test]
fn second_pass_pulls_more_and_sinks_less() {
    let wheel = rigid();
    for soil in [sand(), sand_kphi_g()] {
        for load in LOADS {
            for i in 1..=16 {
                let s = f64::from(i) * 0.05;
                let first = solve(&wheel, &soil, load, s, PassHistory::VIRGIN);
                let towed = solve(&wheel, &soil, load, s, PassHistory::new(1, 0.0));
                let driven = solve(&wheel, &soil, load, s, PassHistory::new(1, s));
                assert!(
                    towed.drawbar_pull_n > first.drawbar_pull_n
                        && driven.drawbar_pull_n > towed.drawbar_pull_n,
                    "Fz {load} s {s}"
                );
                assert!(
                    towed.sinkage_m < first.sinkage_m && driven.sinkage_m < towed.sinkage_m,
                    "Fz {load} s {s}"
                );
            }
        }
    }
}

/// Fig. 4: compaction resistance always opposes travel, so |Fx| braking at s = −0.5 is much
/// larger than driving at s = +0.5. The conformance kit passes.
#[test]
fn braking_force_dominates_and_pull_grows_with_slip() {
    let wheel = rigid();
    for soil in [sand(), sand_kphi_g()] {
        for load in LOADS {
            let brake = solve(&wheel, &soil, load, -0.5, PassHistory::VIRGIN).drawbar_pull_n;
            let drive = solve(&wheel, &soil, load, 0.5, PassHistory::VIRGIN).drawbar_pull_n;
            assert!(
                brake < 0.0 && brake.abs() > 2.0 * drive.abs(),
                "{}: Fz {load}: {brake} vs {drive}",
                soil.name()
            );
        }
    }
    tire::testing::check_tire_model(&wheel, &sand(), 7000.0).unwrap();
    tire::testing::check_tire_model(&wheel, &sand_kphi_g(), 9000.0).unwrap();
}

fn efficiency_curve(
    t: &dyn TireModel,
    soil: &dyn SoilModel,
    load: f64,
    history: impl Fn(f64) -> PassHistory,
) -> Vec<(f64, f64)> {
    (1..=45)
        .map(|i| {
            let s = f64::from(i) * 0.02;
            let sol = solve(t, soil, load, s, history(s));
            (s, sol.tractive_efficiency().unwrap())
        })
        .collect()
}

fn peak(curve: &[(f64, f64)]) -> (f64, f64) {
    curve.iter().copied().fold(
        (0.0, f64::NEG_INFINITY),
        |a, b| if b.1 > a.1 { b } else { a },
    )
}

/// Fig. 6: the tractive efficiency of a driven rigid wheel peaks strictly inside (0, 0.9)
/// and is bounded by the slip efficiency 1 − s; a larger, a wider tire and a second pass are
/// more efficient (S-10a).
#[test]
fn rigid_efficiency_peaks_inside_and_improves_with_size_and_passes() {
    for soil in [sand(), sand_kphi_g()] {
        let nominal = efficiency_curve(&rigid(), &soil, 7000.0, |_| PassHistory::VIRGIN);
        let (s_pk, eta_pk) = peak(&nominal);
        assert!(
            s_pk > 0.02 - 1e-12 && s_pk < 0.9 && eta_pk > 0.0,
            "{}: peak at {s_pk}",
            soil.name()
        );
        assert!(nominal.last().unwrap().1 < eta_pk);
        assert!(nominal.iter().all(|&(s, e)| e < 1.0 - s), "eta_t <= eta_s");
        let larger = efficiency_curve(
            &RigidWheel::new(0.45, 0.265, 0.4, 0.2, 0.0).unwrap(),
            &soil,
            7000.0,
            |_| PassHistory::VIRGIN,
        );
        let wider = efficiency_curve(
            &RigidWheel::new(0.45, 0.325, 0.4, 0.2, 0.0).unwrap(),
            &soil,
            7000.0,
            |_| PassHistory::VIRGIN,
        );
        let second = efficiency_curve(&rigid(), &soil, 7000.0, |s| PassHistory::new(1, s));
        assert!(
            peak(&larger).1 > eta_pk
                && peak(&wider).1 > peak(&larger).1
                && peak(&second).1 > eta_pk,
            "{}",
            soil.name()
        );
        // Higher load is less efficient (the paper: "marginally").
        let e5 = peak(&efficiency_curve(&rigid(), &soil, 5000.0, |_| {
            PassHistory::VIRGIN
        }))
        .1;
        let e9 = peak(&efficiency_curve(&rigid(), &soil, 9000.0, |_| {
            PassHistory::VIRGIN
        }))
        .1;
        assert!(
            e5 > eta_pk && eta_pk > e9,
            "{}: {e5} {eta_pk} {e9}",
            soil.name()
        );
    }
}

/// Buried wheel: a load the soil cannot carry before θ_e reaches 89° is a typed error that
/// says how much the soil can carry.
#[test]
fn a_load_too_large_reports_the_largest_load_carried() {
    let err = rigid()
        .solve(&sand(), &ContactQuery::new(5e5, 0.2), None)
        .unwrap_err();
    match &err {
        tire::ContactError::Buried { load_n, max_load_n } => {
            assert!((*load_n - 5e5).abs() < 1e-9 && *max_load_n > 9000.0 && *max_load_n < 5e5);
            // The reported maximum is carried.
            let ok = rigid()
                .solve(&sand(), &ContactQuery::new(0.99 * max_load_n, 0.2), None)
                .unwrap();
            assert!(ok.entry_angle_rad < tire::MAX_ENTRY_ANGLE_RAD);
        }
        other => panic!("expected Buried, got {other:?}"),
    }
    assert!(
        err.to_string()
            .contains("cannot be carried before the wheel is buried")
    );
    assert_eq!(err.kind(), "buried");
}

/// On a pressure law with a kink the coarse screening can misjudge a grid sign by more than
/// its margin; the fast search must still return the literal scan's root (it falls back to
/// the scan when the fine rule contradicts the screening). The regression that found this is
/// `examples/layered-soil`'s conformance test, whose soil failed with `ContactError::Root`
/// at 7 kN, s = −0.4 before the fallback.
#[test]
fn fast_search_equals_literal_on_a_kinked_pressure_law() {
    let soil = Hardpan::over(sand_kphi_g(), false);
    let (fast, lit) = (rigid(), rigid().with_search(RootSearch::Literal));
    for load in LOADS {
        for s in slips() {
            let q = ContactQuery::new(load, s);
            let (a, b) = (lit.solve(&soil, &q, None), fast.solve(&soil, &q, None));
            match (a, b) {
                (Ok(a), Ok(b)) => assert!(
                    (a.entry_angle_rad - b.entry_angle_rad).abs() <= 1e-11,
                    "Fz {load}, s {s}"
                ),
                (Err(a), Err(b)) => assert_eq!(a.kind(), b.kind(), "Fz {load}, s {s}"),
                (a, b) => panic!("Fz {load}, s {s}: literal {a:?} vs fast {b:?}"),
            }
        }
    }
}

/// A wheel geometry of its own through the public entry-angle search: `W(θ_e) = k θ_e³`,
/// `F_x = W/10`, `T = W/20`. The search finds the first root, closes the balance, and gives
/// the same root with secant steps (no derivative) and with Newton steps (the derivative).
#[test]
fn a_user_geometry_is_solved_by_the_public_entry_angle_search() {
    use tire::{ContactIntegrals, Integrals, RootSearch, solve_entry_angle};
    struct Cubic {
        k: f64,
        derivative: bool,
    }
    impl ContactIntegrals for Cubic {
        fn lower_bound(&self) -> f64 {
            0.0
        }
        fn monotone(&self) -> bool {
            true
        }
        fn integrals_at(&self, theta_e: f64) -> Integrals {
            let w = self.k * theta_e.powi(3);
            Integrals {
                w,
                fx: 0.1 * w,
                t: 0.05 * w,
            }
        }
        fn dw_dtheta_e(&self, theta_e: f64) -> Option<f64> {
            self.derivative.then_some(3.0 * self.k * theta_e * theta_e)
        }
        fn soil_name(&self) -> String {
            "cubic".into()
        }
    }
    let (k, load) = (2.0e5_f64, 7000.0_f64);
    let exact = (load / k).cbrt();
    for search in [RootSearch::Fast, RootSearch::Literal] {
        for derivative in [false, true] {
            let root = solve_entry_angle(&Cubic { k, derivative }, load, search, None).unwrap();
            assert!(
                (root.theta_e - exact).abs() < 1e-12,
                "{search:?} {derivative}: {root:?}"
            );
            assert!((root.integrals.w - load).abs() <= 1e-6 * load);
            // A warm start from the root itself returns it.
            let warm = tire::WarmStart {
                entry_angle_rad: root.theta_e,
                slope_n_per_rad: root.slope,
            };
            let again =
                solve_entry_angle(&Cubic { k, derivative }, load, search, Some(warm)).unwrap();
            assert!((again.theta_e - exact).abs() < 1e-12);
        }
    }
    // Past 89 degrees the wheel is buried, with the largest load carried.
    let err = solve_entry_angle(
        &Cubic {
            k: 1.0,
            derivative: false,
        },
        load,
        RootSearch::Fast,
        None,
    )
    .unwrap_err();
    assert_eq!(err.kind(), "buried");
}
