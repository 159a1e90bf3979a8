//! The Chan–Sandu flexible tire (S-7): shape continuity, the closed-form shear
//! displacement, the rigid limit, and the trends of Fig. 7.

use crate::common::*;
use terrain::{PassHistory, SoilModel};
use tire::{
    ChanSandu, ContactQuery, DeflectionMode, GaussLegendre, RigidWheel, TireModel, TireShape,
};

fn eta(t: &dyn TireModel, soil: &dyn SoilModel, load: f64, s: f64, h: PassHistory) -> f64 {
    t.solve(soil, &ContactQuery::new(load, s).with_history(h), None)
        .unwrap()
        .tractive_efficiency()
        .unwrap()
}

fn peak_eta(t: &dyn TireModel, soil: &dyn SoilModel, load: f64, second_pass: bool) -> (f64, f64) {
    (1..=45)
        .map(|i| {
            let s = f64::from(i) * 0.02;
            let h = if second_pass {
                PassHistory::new(1, s)
            } else {
                PassHistory::VIRGIN
            };
            (s, eta(t, soil, load, s, h))
        })
        .fold(
            (0.0, f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        )
}

/// R_eff and dR_eff/dθ are continuous at θ_f and θ_r: the spirals leave the flat section
/// tangentially (S-7.3), for several deflections.
#[test]
fn shape_is_c1_continuous_at_the_flat_ends() {
    for delta in [0.005, 0.0230, 0.037, 0.1] {
        let sh = TireShape::new(0.4, delta, 0.0845, 6.3579).unwrap();
        assert!(sh.theta_f_rad > 0.0 && sh.theta_r_rad < 0.0);
        for t in [sh.theta_f_rad, sh.theta_r_rad] {
            // One-sided values extrapolated to the joint from each side.
            let eps = 1e-7;
            let da = sh.effective_radius_slope(t - eps);
            let db = sh.effective_radius_slope(t + eps);
            let left = sh.effective_radius(t - eps) + da * eps;
            let right = sh.effective_radius(t + eps) - db * eps;
            assert!(
                (left - right).abs() < 1e-12,
                "delta {delta}: R_eff jumps by {} at {t}",
                left - right
            );
            assert!(
                (da - db).abs() < 1e-5 * da.abs().max(1e-3),
                "delta {delta}: slope {da} vs {db} at {t}"
            );
        }
        // Max deflection δ at θ = 0, and the carcass returns to R_u far from the contact.
        assert!((sh.effective_radius(0.0) - (0.4 - delta)).abs() < 1e-15);
        assert!(
            (sh.effective_radius(3.0) - 0.4).abs() < 1e-6
                && (sh.effective_radius(-3.0) - 0.4).abs() < 1e-5
        );
    }
    // Nominal shape (S-7.3): θ_f ≈ 13.1°, θ_r ≈ −12.2° (stated to about 0.1°; the S-11
    // rows pin θ_f, θ_r to 1e-6 at other deflections).
    let sh = TireShape::new(0.4, 0.0230, 0.0845, 6.3579).unwrap();
    assert!(
        (sh.theta_f_rad.to_degrees() - 13.1).abs() < 0.1
            && (sh.theta_r_rad.to_degrees() + 12.2).abs() < 0.1
    );
}

/// The closed-form shear displacement equals a brute-force quadrature of eq (3) to 1e-10 m.
#[test]
fn closed_form_shear_displacement_matches_quadrature() {
    let rule = GaussLegendre::new(32);
    for delta in [0.0185, 0.0259, 0.037] {
        let sh = TireShape::new(0.4, delta, 0.0845, 6.3579).unwrap();
        for s in [-0.6, -0.1, 0.0, 0.2, 0.9] {
            let te = 0.7;
            for k in 0..=20 {
                let theta = sh.theta_r_rad + (te - sh.theta_r_rad) * f64::from(k) / 20.0;
                let integrand = |t: f64| sh.effective_radius(t) * (1.0 - (1.0 - s) * t.cos());
                // Composite rule on 200 pieces, split at the kink θ_f.
                let mut brute = 0.0;
                let cuts: Vec<f64> = if theta < sh.theta_f_rad {
                    vec![theta, sh.theta_f_rad, te]
                } else {
                    vec![theta, te]
                };
                for w in cuts.windows(2) {
                    for p in 0..200 {
                        let a = w[0] + (w[1] - w[0]) * f64::from(p) / 200.0;
                        let b = w[0] + (w[1] - w[0]) * f64::from(p + 1) / 200.0;
                        brute += rule.integrate(a, b, integrand);
                    }
                }
                let closed = sh.shear_displacement(theta, te, s);
                assert!(
                    (closed - brute).abs() < 1e-10,
                    "delta {delta} s {s} theta {theta}: {closed} vs {brute}"
                );
            }
        }
    }
}

/// As δ → 0 the flat section and the spirals vanish and the flexible tire tends to the rigid
/// wheel with the same θ_m law. The difference is of the order of the flat-section angle
/// θ_f ≈ λ_f δ / R_u, so it must shrink about tenfold per decade of δ and be below 1e-3
/// (relative) at δ = 1 µm.
#[test]
fn flexible_tends_to_rigid_as_deflection_vanishes() {
    let mut p = tire_params();
    p.flexible.theta_m_c0 = p.rigid.theta_m_c0;
    p.flexible.theta_m_c1 = p.rigid.theta_m_c1;
    p.flexible.deflection_mode = DeflectionMode::Constant;
    let wheel = RigidWheel::from_params(&p).unwrap();
    let soil = loam();
    for s in [0.1, 0.4] {
        let q = ContactQuery::new(7000.0, s);
        let r = wheel.solve(&soil, &q, None).unwrap();
        let mut prev_err = f64::INFINITY;
        for delta in [1e-4, 1e-5, 1e-6] {
            p.flexible.deflection_nominal_m = delta;
            let f = ChanSandu::from_params(&p)
                .unwrap()
                .solve(&soil, &q, None)
                .unwrap();
            let err = [
                rel(f.drawbar_pull_n, r.drawbar_pull_n, 1.0),
                rel(f.torque_nm, r.torque_nm, 1.0),
                rel(f.sinkage_m + delta, r.sinkage_m, 1e-3),
            ]
            .into_iter()
            .fold(0.0, f64::max);
            assert!(
                err < 0.5 * prev_err,
                "s {s} delta {delta}: error {err} did not shrink from {prev_err}"
            );
            prev_err = err;
        }
        assert!(
            prev_err < 1e-3,
            "s {s}: flexible vs rigid differ by {prev_err} at delta = 1e-6 m"
        );
    }
}

/// Fig. 7 (S-7.5, S-10a): lower inflation, a larger tire and a second pass sink less
/// and are more efficient on loam; the conformance kit passes.
#[test]
fn loam_trends_of_fig7() {
    let soil = loam();
    let nominal = flexible();
    let low = flexible().with_inflation_pa(168e3).unwrap();
    let large = flexible().with_size(0.45, 0.265).unwrap();
    let z = |t: &ChanSandu, h| {
        t.solve(&soil, &ContactQuery::new(7000.0, 0.2).with_history(h), None)
            .unwrap()
            .sinkage_m
    };
    let z_nom = z(&nominal, PassHistory::VIRGIN);
    assert!(
        z(&low, PassHistory::VIRGIN) < z_nom
            && z(&large, PassHistory::VIRGIN) < z_nom
            && z(&nominal, PassHistory::new(1, 0.2)) < z_nom
    );
    let e_nom = peak_eta(&nominal, &soil, 7000.0, false).1;
    assert!(peak_eta(&low, &soil, 7000.0, false).1 > e_nom);
    assert!(peak_eta(&large, &soil, 7000.0, false).1 > e_nom);
    assert!(peak_eta(&nominal, &soil, 7000.0, true).1 > e_nom);
    // Higher load, lower efficiency.
    let e = |load| eta(&nominal, &soil, load, 0.1, PassHistory::VIRGIN);
    assert!(e(5000.0) > e(7000.0) && e(7000.0) > e(9000.0));
    tire::testing::check_tire_model(&nominal, &soil, 7000.0).unwrap();
    tire::testing::check_tire_model(&low, &soil, 5000.0).unwrap();
}

/// On loam the efficiency peaks at low slip: the shear modulus k_x = 7.6 mm mobilises the
/// shear strength within a few millimetres of shear displacement, so the thrust saturates
/// early while the slip loss 1 − s keeps growing (S-10 (v)).
#[test]
fn loam_efficiency_peaks_at_low_slip_because_kx_is_small() {
    let soil = loam();
    let (s_pk, _) = peak_eta(&flexible(), &soil, 7000.0, false);
    assert!(s_pk <= 0.06, "peak at s = {s_pk}");
    // With a five times larger k_x the peak moves to a higher slip.
    let mut p = loam_params();
    p.shear_modulus_m *= 5.0;
    let soft = terrain::MultiPass::new(terrain::BekkerReece::try_from(p).unwrap(), HOLM).unwrap();
    let (s_soft, _) = peak_eta(&flexible(), &soft, 7000.0, false);
    assert!(s_soft > s_pk, "{s_soft} vs {s_pk}");
}

/// The paper: "On loamy soil, the increase in vertical load has a stronger impact than that
/// showed by dry sand." Read at s = 0.1, as S-10a does, the loam's efficiency drop from
/// 5 to 9 kN is larger than the k'φ × g sand's and smaller than the printed sand's (about
/// four times). Read at the efficiency peaks instead, both sands drop more than the loam
/// (the loam's peak sits at the first slip point). All four facts are asserted so that a
/// model change that flips one is noticed and the report's statement is revisited.
#[test]
fn load_effect_loam_versus_sand() {
    let drop_at = |t: &dyn TireModel, soil: &dyn SoilModel, s: f64| {
        eta(t, soil, 5000.0, s, PassHistory::VIRGIN) - eta(t, soil, 9000.0, s, PassHistory::VIRGIN)
    };
    let peak_drop = |soil: &dyn SoilModel| {
        peak_eta(&rigid(), soil, 5000.0, false).1 - peak_eta(&rigid(), soil, 9000.0, false).1
    };
    let loam = drop_at(&flexible(), &loam(), 0.1);
    let (printed, variant) = (
        drop_at(&rigid(), &sand(), 0.1),
        drop_at(&rigid(), &sand_kphi_g(), 0.1),
    );
    eprintln!(
        "eta drop 5 -> 9 kN at s = 0.1: loam {loam:.4}, printed sand {printed:.4}, k'phi x g sand {variant:.4}"
    );
    assert!(loam > 0.0 && printed > 0.0 && variant > 0.0);
    assert!(variant < loam && loam < printed);
    let loam_peak = peak_eta(&flexible(), &self::loam(), 5000.0, false).1
        - peak_eta(&flexible(), &self::loam(), 9000.0, false).1;
    assert!(peak_drop(&sand()) > loam_peak && peak_drop(&sand_kphi_g()) > loam_peak);
}

/// The optional pressure rule of S-7.1: rigid while the rigid wheel's peak pressure stays at
/// or below the inflation pressure (p_c = 0), flexible above it. With the S-11 peak stresses
/// (sand 115 kPa, loam 144 kPa, k'φ × g sand 258 kPa at 7 kN, s = 0.2) and 240 kPa inflation,
/// the printed sand and the loam stay rigid and the k'φ × g sand deforms — which is why the
/// rule is not the default (the paper has loam flexible).
#[test]
fn auto_mode_applies_the_pressure_rule() {
    let auto = tire::AutoTire::from_params(&tire_params()).unwrap();
    let q = ContactQuery::new(7000.0, 0.2);
    let mode = |soil: &dyn SoilModel| auto.solve(soil, &q, None).unwrap().mode;
    assert_eq!(mode(&sand()), tire::TireMode::Rigid);
    assert_eq!(mode(&loam()), tire::TireMode::Rigid);
    assert_eq!(mode(&sand_kphi_g()), tire::TireMode::Flexible);
    // One radius for both modes, the loaded radius R_l = R_u − δ (δ = Fz / k_t): where the
    // tire deforms the solution is the flexible tire's own, bit for bit.
    let (r_u, k_t) = (0.4, 270_395.0);
    let r_l = r_u - 7000.0 / k_t;
    let f = flexible().solve(&sand_kphi_g(), &q, None).unwrap();
    assert_eq!(auto.solve(&sand_kphi_g(), &q, None).unwrap(), f);
    assert!((f.rolling_radius_m - r_l).abs() < 1e-15);
    // Where it stays rigid, the contact is the rigid wheel's at the same wheel kinematics:
    // its own slip, referred to R_u, is s_r = 1 − (1 − s) R_l / R_u.
    let slip_r = 1.0 - (1.0 - 0.2) * r_l / r_u;
    assert!((auto.rigid_slip(7000.0, 0.2) - slip_r).abs() < 1e-15);
    let a = auto.solve(&sand(), &q, None).unwrap();
    let r = rigid()
        .solve(&sand(), &ContactQuery::new(7000.0, slip_r), None)
        .unwrap();
    assert_eq!(a.query, q);
    assert_eq!(
        a.rolling_radius_m.to_bits(),
        auto.rolling_radius_m(7000.0).to_bits()
    );
    let same_contact = [
        (a.entry_angle_rad, r.entry_angle_rad),
        (a.sinkage_m, r.sinkage_m),
        (a.drawbar_pull_n, r.drawbar_pull_n),
        (a.torque_nm, r.torque_nm),
    ];
    assert!(same_contact.iter().all(|(x, y)| x.to_bits() == y.to_bits()));
    // The same physical efficiency F_x V / (T ω) either way.
    let (eta_a, eta_r) = (
        a.tractive_efficiency().unwrap(),
        r.tractive_efficiency().unwrap(),
    );
    assert!((eta_a - eta_r).abs() < 1e-12 * eta_r, "{eta_a} vs {eta_r}");
    // Lower inflation pressure lowers the threshold: the loam rigid peak (144 kPa) exceeds
    // 120 kPa, so the loam switches.
    let mut p = tire_params();
    p.inflation_kpa = 120.0;
    let soft = tire::AutoTire::from_params(&p).unwrap();
    assert_eq!(
        soft.solve(&loam(), &q, None).unwrap().mode,
        tire::TireMode::Flexible
    );
    tire::testing::check_tire_model(&auto, &loam(), 7000.0).unwrap();
}
