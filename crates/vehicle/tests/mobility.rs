//! Traction reserve and go/no-go of one split (`vehicle::mobility`): closed forms on the
//! V-15 rigid test soil, whose pull is linear in the torque so that the reserve sits at the
//! saturation edge or the torque cap; a test tire whose pull peaks inside the slip range, so
//! that `R(T)` has an interior maximum between two close roots; the hitch load's transfer;
//! and agreement with the steady-state solver on the dry sand.
#![allow(clippy::unwrap_used)] // tests

mod common;

use common::{NoSoil, TestTire};
use terrain::SoilModel;
use tire::{
    ContactError, ContactQuery, ContactSolution, DirectContact, TireMode, TireModel, WarmStart,
};
use vehicle::{Axle, Chassis, RunConfig, RunParams, TractionLimit};

use common::{mobility_at_split as mobility, steady_at_split as steady_state};

const R_U: f64 = 0.4;

fn run(split_pct: f64, v_kmh: f64, grade: f64) -> RunConfig {
    RunConfig::try_from(RunParams {
        split_rear_pct: split_pct,
        target_speed_kmh: v_kmh,
        initial_speed_kmh: v_kmh - 5.0,
        grade,
        inflation_kpa: 240.0,
        dt_s: 2e-3,
        t_end_s: 40.0,
    })
    .unwrap()
}

fn chassis_with_hitch(hitch_height_m: Option<f64>) -> Chassis {
    let mut p = common::vehicle_params();
    p.hitch_height_m = hitch_height_m;
    Chassis::try_from(p).unwrap()
}

/// A test tire whose pull peaks in slip: `Fx = (−f_r + C_s s − C_2 s²) Fz`, with the torque
/// of the V-15 test soil `T = R_u C_s s Fz` (increasing in `s`), no sinkage.
#[derive(Debug, Clone, Copy)]
struct PeakTire {
    f_r: f64,
    c_s: f64,
    c_2: f64,
}

impl PeakTire {
    fn pull(&self, load: f64, slip: f64) -> f64 {
        (-self.f_r + self.c_s * slip - self.c_2 * slip * slip) * load
    }
}

impl TireModel for PeakTire {
    fn solve(
        &self,
        _soil: &dyn SoilModel,
        q: &ContactQuery,
        _warm: Option<WarmStart>,
    ) -> Result<ContactSolution, ContactError> {
        let (f, s) = (q.load_n, q.slip);
        Ok({
            let mut sol = ContactSolution::new(TireMode::Rigid, *q, R_U);
            sol.vertical_force_n = f;
            sol.drawbar_pull_n = self.pull(f, s);
            sol.torque_nm = R_U * self.c_s * s * f;
            sol.slope_n_per_rad = 1.0;
            sol
        })
    }
    fn mode(&self) -> TireMode {
        TireMode::Rigid
    }
    fn radius_m(&self) -> f64 {
        R_U
    }
    fn width_m(&self) -> f64 {
        0.265
    }
}

/// The V-11.1 loads written out, with a drawbar load `f_h` at hitch arm `arm` above the
/// axle line: `(A_f, A_r)` at zero torque, per wheel; the torque moves `T/(2L)` to the rear.
fn loads_at_zero(c: &Chassis, v_kmh: f64, grade: f64, f_h: f64, arm: f64) -> (f64, f64) {
    let p = c.params();
    let (ms, mu, a, b) = (
        p.sprung_mass_kg,
        p.unsprung_mass_kg.unwrap(),
        p.cg_to_front_axle_m.unwrap(),
        p.cg_to_rear_axle_m.unwrap(),
    );
    let (g, e, l) = (c.gravity(), p.cg_height_m - R_U, a + b);
    let (sa, ca) = grade.atan().sin_cos();
    let d = c.drag_n(v_kmh / 3.6);
    let hub = e * (ms * g * sa + d) + arm * f_h;
    (
        (b * ms * g * ca - hub) / (2.0 * l) + mu * g * ca,
        (a * ms * g * ca + hub) / (2.0 * l) + mu * g * ca,
    )
}

/// Drag plus grade resistance `D + m_t g sin α` [N].
fn resistance(c: &Chassis, v_kmh: f64, grade: f64) -> f64 {
    c.drag_n(v_kmh / 3.6) + c.total_mass_kg() * c.gravity() * grade.atan().sin()
}

/// The saturation edge of the linear test soil in closed form: the smallest torque at which
/// an axle's wheel torque reaches `T(Fz, s_max) = R_u C_s s_max Fz` (loads linear in `T`),
/// or the torque cap; with the axle (or `None` for the cap).
fn linear_edge(
    c: &Chassis,
    tire: &TestTire,
    split: f64,
    loads0: (f64, f64),
) -> (f64, Option<Axle>) {
    let l2 = 2.0 * c.wheelbase_m();
    let k = R_U * tire.c_s * c.failure_slip();
    // Front: (1 − λ) T / 2 = k (A_f − T/2L); rear: λ T / 2 = k (A_r + T/2L).
    let t_front = k * loads0.0 / ((1.0 - split) / 2.0 + k / l2);
    let rear_rate = split / 2.0 - k / l2;
    let t_rear = if rear_rate > 0.0 {
        k * loads0.1 / rear_rate
    } else {
        f64::INFINITY
    };
    let t_cap = c.params().cruise_control.max_torque_nm;
    let mut best = (t_cap, None);
    if t_front < best.0 {
        best = (t_front, Some(Axle::Front));
    }
    if t_rear < best.0 {
        best = (t_rear, Some(Axle::Rear));
    }
    best
}

/// On the linear test soil `R(T) = T/R_u − f_r m_t g cos α − D − m_t g sin α` whatever the
/// split, so the reserve is at the saturation edge (or the cap), in closed form.
#[test]
fn linear_soil_reserve_is_at_the_closed_form_edge() {
    let c = chassis_with_hitch(None);
    let tire = TestTire::new(0.05, 0.5);
    let contact = DirectContact::new(&tire, &NoSoil);
    let mut seen = [false; 3];
    for split_pct in [0.0, 30.0, 50.0, 80.0, 100.0] {
        for grade in [0.0, 0.1, 0.25] {
            let m = mobility(&c, &run(split_pct, 25.0, grade), &contact).unwrap();
            let (t_edge, axle) = linear_edge(
                &c,
                &tire,
                split_pct / 100.0,
                loads_at_zero(&c, 25.0, grade, 0.0, 0.0),
            );
            let ca = grade.atan().cos();
            let exact = t_edge / R_U
                - tire.f_r * c.total_mass_kg() * c.gravity() * ca
                - resistance(&c, 25.0, grade);
            let r = m.reserve;
            // The edge is bisected to 1e-3 N m: R to 1e-3 / R_u.
            assert!(
                (r.reserve_n - exact).abs() < 5e-3,
                "split {split_pct} grade {grade}: reserve {} vs closed form {exact}",
                r.reserve_n
            );
            match axle {
                Some(a) => {
                    assert_eq!(r.limit, TractionLimit::Slip(a));
                    seen[usize::from(a == Axle::Rear)] = true;
                    // At the edge the saturating axle runs at s_max.
                    let s = if a == Axle::Front {
                        r.at_max.axles()[0].wheel.slip
                    } else {
                        r.at_max.axles()[1].wheel.slip
                    };
                    assert!((s - c.failure_slip()).abs() < 1e-5, "slip {s}");
                }
                None => {
                    assert_eq!(r.limit, TractionLimit::TorqueCap);
                    seen[2] = true;
                }
            }
            assert_eq!(m.goes(), exact >= 0.0);
            assert!((r.hitch_height_m - R_U).abs() < 1e-15);
            assert_eq!(r.iterations, 1);
            // With the reserve on the hitch the balance closes.
            assert!(r.at_max.residual_n.abs() < 1e-6, "{}", r.at_max.residual_n);
            if let Some(s) = m.steady {
                assert!(s.residual_n.abs() < 1e-3 / R_U);
                assert!(s.torque_total_nm <= r.at_max.torque_total_nm + 1e-9);
            }
        }
    }
    assert!(
        seen[0] && seen[1],
        "both axles should saturate somewhere: {seen:?}"
    );
}

/// The torque cap binds when the soil is strong: reserve = T_max / R_u − resistance.
#[test]
fn strong_soil_reserve_is_at_the_torque_cap() {
    let mut p = common::vehicle_params();
    p.cruise_control.max_torque_nm = 3000.0;
    let c = Chassis::try_from(p).unwrap();
    let tire = TestTire::new(0.02, 5.0);
    let contact = DirectContact::new(&tire, &NoSoil);
    let m = mobility(&c, &run(50.0, 40.0, 0.05), &contact).unwrap();
    let ca = 0.05f64.atan().cos();
    let exact =
        3000.0 / R_U - 0.02 * c.total_mass_kg() * c.gravity() * ca - resistance(&c, 40.0, 0.05);
    assert_eq!(m.reserve.limit, TractionLimit::TorqueCap);
    assert!(
        (m.reserve.reserve_n - exact).abs() < 1e-6 * exact,
        "{} vs {exact}",
        m.reserve.reserve_n
    );
    assert!((m.reserve.at_max.torque_total_nm - 3000.0).abs() < 1e-9);
}

/// A hitch above the axle line moves `(h_h − R_u) F_h / (2L)` per wheel from the front to
/// the rear: a front-limited split loses reserve, a rear-limited one gains. On the linear
/// test soil the saturation edge is linear in the load, so the reserve
/// `F = T_edge(F)/R_u − f_r W cos α − resistance` is the root of a linear equation, solved
/// here exactly, for hitches up to 4 m (where a plain fixed-point iteration diverges).
#[test]
fn hitch_load_transfer_gives_the_closed_form_reserve() {
    let tire = TestTire::new(0.05, 0.5);
    let contact = DirectContact::new(&tire, &NoSoil);
    let low = chassis_with_hitch(None);
    let cases = [
        (0.0, Axle::Front, 1.0),
        (0.0, Axle::Front, 2.5),
        (0.0, Axle::Front, 4.0),
        (100.0, Axle::Rear, 1.0),
        (100.0, Axle::Rear, 2.5),
    ];
    for (split_pct, axle, h) in cases {
        let high = chassis_with_hitch(Some(h));
        let cfg = run(split_pct, 25.0, 0.05);
        let at_axle = mobility(&low, &cfg, &contact).unwrap().reserve;
        let m = mobility(&high, &cfg, &contact).unwrap();
        let ca = 0.05f64.atan().cos();
        let base =
            tire.f_r * high.total_mass_kg() * high.gravity() * ca + resistance(&high, 25.0, 0.05);
        let edge = |f: f64| {
            let loads0 = loads_at_zero(&high, 25.0, 0.05, f, h - R_U);
            linear_edge(&high, &tire, split_pct / 100.0, loads0)
        };
        let (t0, a0) = edge(0.0);
        let slope = edge(1.0).0 - t0; // dT_edge/dF, exact: the edge is linear in F
        let coefficient = 1.0 - slope / R_U;
        assert!(coefficient > 0.2, "h {h}: outside the bounded regime");
        let exact = (t0 / R_U - base) / coefficient;
        assert_eq!(a0, Some(axle));
        assert_eq!(
            edge(exact).1,
            Some(axle),
            "the same axle limits at the reserve"
        );
        let r = m.reserve;
        assert_eq!(r.limit, TractionLimit::Slip(axle));
        assert!(r.iterations > 1);
        assert!(
            (r.reserve_n - exact).abs() < 1e-2,
            "split {split_pct}, h {h}: {} vs {exact}",
            r.reserve_n
        );
        assert!(r.at_max.residual_n.abs() <= vehicle::HITCH_TOL_N);
        assert!((r.hitch_height_m - h).abs() < 1e-15);
        match axle {
            Axle::Front => assert!(r.reserve_n < at_axle.reserve_n - 10.0),
            Axle::Rear => assert!(r.reserve_n > at_axle.reserve_n + 10.0),
            Axle::Numbered(k) => panic!("a two-axle vehicle reported axle {k}"),
        }
        // Whether the split goes does not depend on the hitch.
        assert_eq!(m.goes(), mobility(&low, &cfg, &contact).unwrap().goes());
    }
}

/// On the dry sand, hitches up to the 5 m the vehicle file allows give a reserve that closes
/// the balance with its load on the hitch, and leave go/no-go and its limit unchanged.
#[test]
fn high_hitches_on_sand_converge_and_do_not_change_go() {
    let sand = common::sand_kphi_g();
    let wheel = common::rigid_wheel();
    let contact = DirectContact::new(&wheel, &sand);
    let low = chassis_with_hitch(None);
    for h in [0.2, 1.5, 2.5, 4.0, 5.0] {
        let high = chassis_with_hitch(Some(h));
        for (split_pct, grade) in [(50.0, 0.0), (0.0, 0.2), (100.0, 0.25)] {
            let cfg = run(split_pct, 25.0, grade);
            let base = mobility(&low, &cfg, &contact).unwrap();
            let m = mobility(&high, &cfg, &contact).unwrap();
            assert_eq!(
                m.goes(),
                base.goes(),
                "h {h}, split {split_pct}, grade {grade}"
            );
            assert_eq!(m.limit, base.limit);
            assert!(
                m.reserve.at_max.residual_n.abs() <= vehicle::HITCH_TOL_N,
                "h {h}: {}",
                m.reserve.at_max.residual_n
            );
            // A hitch below the axle moves load forward, one above it backward; the reserve
            // has the sign of the margin without a load.
            assert_eq!(m.reserve.reserve_n >= 0.0, base.reserve.reserve_n >= 0.0);
        }
    }
}

/// A saturation edge far below 1 % of the torque cap is still found, to 5 % of itself at
/// worst: a weak soil's reserve is the closed form, bounded by the slip limit.
#[test]
fn a_small_feasible_range_is_resolved() {
    let c = chassis_with_hitch(None);
    let tire = TestTire::new(0.01, 0.01);
    let contact = DirectContact::new(&tire, &NoSoil);
    let m = mobility(&c, &run(50.0, 25.0, 0.0), &contact).unwrap();
    let (t_edge, axle) = linear_edge(&c, &tire, 0.5, loads_at_zero(&c, 25.0, 0.0, 0.0, 0.0));
    assert!(
        t_edge < 0.01 * c.params().cruise_control.max_torque_nm,
        "{t_edge}"
    );
    let exact =
        t_edge / R_U - tire.f_r * c.total_mass_kg() * c.gravity() - resistance(&c, 25.0, 0.0);
    assert_eq!(m.reserve.limit, TractionLimit::Slip(axle.unwrap()));
    assert!(
        (m.reserve.reserve_n - exact).abs() < 5e-3,
        "{} vs {exact}",
        m.reserve.reserve_n
    );
    assert!(!m.goes());
    assert_eq!(m.limit.status(), "slip_limit");
}

/// `R(T)` of the peak tire, written out: loads from V-11.1, slips from `T_w = R_u C_s s Fz`,
/// pulls from the tire's formula; `None` where an axle would need a slip above `s_max`.
fn peak_residual(c: &Chassis, tire: &PeakTire, split: f64, grade: f64, t: f64) -> Option<f64> {
    let (a_f, a_r) = loads_at_zero(c, 25.0, grade, 0.0, 0.0);
    let l2 = 2.0 * c.wheelbase_m();
    let (fz_f, fz_r) = (a_f - t / l2, a_r + t / l2);
    let s_f = (1.0 - split) * t / 2.0 / (R_U * tire.c_s * fz_f);
    let s_r = split * t / 2.0 / (R_U * tire.c_s * fz_r);
    if s_f > c.failure_slip() || s_r > c.failure_slip() {
        return None;
    }
    Some(2.0 * tire.pull(fz_f, s_f) + 2.0 * tire.pull(fz_r, s_r) - resistance(c, 25.0, grade))
}

/// The maximum of [`peak_residual`] over the torques, on a fine grid plus the feasible edge
/// bisected to 1e-7 N m: `(T*, R*)`.
fn peak_max(c: &Chassis, tire: &PeakTire, split: f64, grade: f64) -> (f64, f64) {
    let mut best = (0.0, f64::NEG_INFINITY);
    let n = 20_000;
    let t_max = c.params().cruise_control.max_torque_nm;
    let mut last = 0.0;
    for k in 0..=n {
        let t = t_max * k as f64 / n as f64;
        match peak_residual(c, tire, split, grade, t) {
            Some(r) => {
                last = t;
                if r > best.1 {
                    best = (t, r);
                }
            }
            None => {
                let (mut lo, mut hi) = (last, t);
                while hi - lo > 1e-7 {
                    let mid = 0.5 * (lo + hi);
                    if peak_residual(c, tire, split, grade, mid).is_some() {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let r = peak_residual(c, tire, split, grade, lo).unwrap_or(f64::NEG_INFINITY);
                if r > best.1 {
                    best = (lo, r);
                }
                break;
            }
        }
    }
    best
}

/// The grade at which the peak of `R` is `target` [N], by bisection on the written-out `R`.
fn grade_with_peak(c: &Chassis, tire: &PeakTire, split: f64, target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if peak_max(c, tire, split, mid).1 > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Near the limit `R(T)` peaks between two close roots: 0.5 N above zero the split goes,
/// with its first root below the peak, and 0.5 N below zero it does not, with the peak named
/// (`no_equilibrium`). Both peaks agree with the written-out `R`.
#[test]
fn a_peak_just_above_zero_is_found_and_one_just_below_is_no_equilibrium() {
    let c = chassis_with_hitch(None);
    let tire = PeakTire {
        f_r: 0.05,
        c_s: 1.2,
        c_2: 1.5,
    };
    let contact = DirectContact::new(&tire, &NoSoil);
    let mut stepped_over = 0;
    for split_pct in [0.0, 50.0, 70.0] {
        let split = split_pct / 100.0;
        let g_go = grade_with_peak(&c, &tire, split, 0.5);
        let (t_peak, r_peak) = peak_max(&c, &tire, split, g_go);
        assert!((r_peak - 0.5).abs() < 1e-3);
        let m = mobility(&c, &run(split_pct, 25.0, g_go), &contact).unwrap();
        assert_eq!(
            m.reserve.limit,
            TractionLimit::PeakPull,
            "split {split_pct}"
        );
        assert!(
            (m.max_residual_n - r_peak).abs() < 2e-3,
            "split {split_pct}: peak {} vs written-out {r_peak}",
            m.max_residual_n
        );
        assert!((m.reserve.at_max.torque_total_nm - t_peak).abs() < 5.0);
        let s = m.steady.expect("a peak above zero goes");
        assert!(s.residual_n.abs() < 1e-3, "{}", s.residual_n);
        assert!(s.torque_total_nm < t_peak);
        // The root is the written-out R's first root.
        let r_at = peak_residual(&c, &tire, split, g_go, s.torque_total_nm).unwrap();
        assert!(r_at.abs() < 1e-3, "written-out R at the root: {r_at}");
        // The bracketing solver may step over both roots; when it finds one, it is this one.
        match steady_state(&c, &run(split_pct, 25.0, g_go), &contact) {
            Ok(b) => assert!((b.torque_total_nm - s.torque_total_nm).abs() < 1e-2),
            Err(_) => stepped_over += 1,
        }

        let g_no = grade_with_peak(&c, &tire, split, -0.5);
        let m = mobility(&c, &run(split_pct, 25.0, g_no), &contact).unwrap();
        assert!(!m.goes());
        assert_eq!(m.reserve.limit.status(), "no_equilibrium");
        assert!(
            (m.max_residual_n + 0.5).abs() < 2e-3,
            "{}",
            m.max_residual_n
        );
        assert!((m.reserve.reserve_n - m.max_residual_n).abs() < 1e-12);
    }
    // The cases are the ones the issue is about: a root search stepping in T misses some.
    assert!(
        stepped_over > 0,
        "no case where bracketing steps over the roots"
    );
}

/// On the dry sand the split that goes has the steady state of `steady_state`: the same root.
#[test]
fn sand_steady_state_is_the_solvers_root() {
    let c = chassis_with_hitch(None);
    let sand = common::sand_kphi_g();
    let wheel = common::rigid_wheel();
    let contact = DirectContact::new(&wheel, &sand);
    for (split_pct, grade) in [(50.0, 0.0), (0.0, 0.1), (100.0, 0.1), (60.0, 0.2)] {
        let cfg = run(split_pct, 25.0, grade);
        let m = mobility(&c, &cfg, &contact).unwrap();
        match steady_state(&c, &cfg, &contact) {
            Ok(s) => {
                let g = m.steady.expect("the solver found a root, so R* >= 0");
                assert!((g.torque_total_nm - s.torque_total_nm).abs() < 2e-4);
                assert!((g.power_w - s.power_w).abs() < 1e-6 * s.power_w);
                assert!(m.reserve.reserve_n >= 0.0);
                assert!(m.reserve.at_max.torque_total_nm >= g.torque_total_nm);
            }
            Err(e) => {
                assert!(e.is_infeasible(), "{e}");
                // The bracketing solver may miss a root that the maximum finds; then it is a
                // root.
                if let Some(g) = m.steady {
                    assert!(g.residual_n.abs() < 1e-3, "{e}: {}", g.residual_n);
                }
            }
        }
    }
}

/// A pull that peaks inside the last sampling step before the saturation edge: the peak is
/// found (not the edge), to the written-out `R`.
#[test]
fn a_peak_inside_the_last_step_is_found() {
    let c = chassis_with_hitch(None);
    // Peak slip C_s / (2 C_2) = 0.792, just below s_max = 0.8.
    let tire = PeakTire {
        f_r: 0.05,
        c_s: 1.2,
        c_2: 1.2 / (2.0 * 0.792),
    };
    let contact = DirectContact::new(&tire, &NoSoil);
    for split_pct in [0.0, 100.0] {
        let m = mobility(&c, &run(split_pct, 25.0, 0.0), &contact).unwrap();
        let (t_peak, r_peak) = peak_max(&c, &tire, split_pct / 100.0, 0.0);
        assert!(
            (m.max_residual_n - r_peak).abs() < 2e-2,
            "split {split_pct}: {} vs written-out {r_peak}",
            m.max_residual_n
        );
        assert!((m.reserve.at_max.torque_total_nm - t_peak).abs() < 10.0);
        // Driving the rear alone, the front's rolling resistance falls as load moves back,
        // and R still rises at the edge; driving the front, R peaks inside the last step.
        let edge = peak_edge(&c, &tire, split_pct / 100.0, 0.0);
        let interior = t_peak < edge - 1.0;
        assert_eq!(
            split_pct < 50.0,
            interior,
            "split {split_pct}: peak {t_peak}, edge {edge}"
        );
        let step = edge / 16.0;
        assert!(
            !interior || t_peak > edge - step,
            "not in the last step: peak {t_peak}, edge {edge}"
        );
        assert_eq!(
            m.reserve.limit == TractionLimit::PeakPull,
            interior,
            "split {split_pct}: {:?}",
            m.reserve.limit
        );
    }
}

/// The last feasible torque of the written-out `R` on the grid of [`peak_max`].
fn peak_edge(c: &Chassis, tire: &PeakTire, split: f64, grade: f64) -> f64 {
    let n = 20_000;
    let t_max = c.params().cruise_control.max_torque_nm;
    (0..=n)
        .map(|k| t_max * k as f64 / n as f64)
        .take_while(|&t| peak_residual(c, tire, split, grade, t).is_some())
        .last()
        .unwrap_or(0.0)
}
