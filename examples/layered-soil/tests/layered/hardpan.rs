//! The hardpan's effect on the rigid wheel (P265/70 R17, loads 5–9 kN, slips 0–0.8):
//! * where the homogeneous soft layer loads the soil deeper than the hardpan, the layered
//!   soil holds the deepest loaded point near the hardpan, and the wheel sinks less;
//! * the shallower rut means less compaction resistance: more drawbar pull when driving;
//! * a hardpan the wheel never reaches changes nothing.
//!
//! "Deepest loaded point" is the local sinkage at the angle of maximum normal stress,
//! `R (cos θ_m − cos θ_e)`: by the rear-region mapping of paper eq (6) no node under the
//! wheel asks the soil about a deeper sinkage, so that is what the hardpan can bound. The
//! wheel's lowest point `z_0 = R (1 − cos θ_e)` lies deeper by the geometry of eq (7).

use tire::{ContactQuery, ContactSolution, TireModel};

use crate::common::{peak_stress_sinkage_m, rel_diff, soil, soil_with, wheel};

const LOADS_N: [f64; 3] = [5000.0, 7000.0, 9000.0];

fn slips() -> Vec<f64> {
    (0..=8).map(|i| f64::from(i) / 10.0).collect()
}

/// (load, slip, homogeneous, layered) solutions over the test grid.
fn pairs() -> (f64, Vec<(f64, f64, ContactSolution, ContactSolution)>) {
    let s = soil();
    let w = wheel();
    let d = s.layered.inner().hardpan_depth_m();
    let mut out = Vec::new();
    for load in LOADS_N {
        for slip in slips() {
            let q = ContactQuery::new(load, slip);
            let homo = w.solve(&s.homogeneous, &q, None).unwrap();
            let layered = w.solve(&s.layered, &q, None).unwrap();
            out.push((load, slip, homo, layered));
        }
    }
    (d, out)
}

#[test]
fn hardpan_bounds_the_depth_of_the_loaded_soil_and_the_sinkage() {
    let w = wheel();
    let (d, pairs) = pairs();
    // Allowed overshoot of the deepest loaded point into the hardpan [m]: a fifth of d.
    // (The homogeneous soft layer goes up to 24 mm past d on this grid.)
    let overshoot_m = 0.2 * d;
    let mut deeper = 0;
    for (load, slip, homo, layered) in &pairs {
        let zm_homo = peak_stress_sinkage_m(&w, homo);
        let zm_layered = peak_stress_sinkage_m(&w, layered);
        if zm_homo <= d + 0.002 {
            continue;
        }
        deeper += 1;
        assert!(
            zm_layered <= d + overshoot_m,
            "{load} N, s = {slip}: loaded to {zm_layered} m with the hardpan at {d} m \
             (homogeneous: {zm_homo} m)"
        );
        assert!(
            layered.sinkage_m < homo.sinkage_m,
            "{load} N, s = {slip}: sinkage {} m not below the homogeneous {} m",
            layered.sinkage_m,
            homo.sinkage_m
        );
        assert!((layered.vertical_force_n - load).abs() <= 1e-6 * load);
    }
    // The test means something only if most of the grid reaches the hardpan.
    assert!(
        deeper >= pairs.len() * 2 / 3,
        "{deeper} of {} points",
        pairs.len()
    );
    // And the bound bites: at 9 kN, s = 0.8 the soft layer alone is loaded far deeper.
    let (_, _, homo, layered) = pairs.last().unwrap();
    assert!(peak_stress_sinkage_m(&w, homo) > d + 0.02);
    assert!(homo.sinkage_m - layered.sinkage_m > 0.02);
}

#[test]
fn hardpan_gives_more_drawbar_pull_when_the_soft_layer_sinks_past_it() {
    let w = wheel();
    let (d, pairs) = pairs();
    let mut compared = 0;
    for (load, slip, homo, layered) in &pairs {
        // Driving, with the soft layer loaded clearly past the hardpan. (At s = 0 and 0.1 the
        // two are within 1 %, and at 9 kN, s = 0 the layered soil pulls 36 N less: the
        // pressure plateau at σ_soft(d) moves load forward on the rim, which costs as much
        // rolling resistance as the shallower rut saves.)
        if *slip < 0.2 || peak_stress_sinkage_m(&w, homo) <= d + 0.005 {
            continue;
        }
        compared += 1;
        assert!(
            layered.drawbar_pull_n > homo.drawbar_pull_n,
            "{load} N, s = {slip}: Fx {} N layered vs {} N homogeneous",
            layered.drawbar_pull_n,
            homo.drawbar_pull_n
        );
    }
    assert!(compared >= 12, "only {compared} points compared");
}

#[test]
fn stiffer_hardpan_holds_the_wheel_closer_to_it() {
    // Ten times the hardpan's frictional modulus: the overshoot past d shrinks everywhere,
    // and the sinkage with it, towards the limit of a rigid floor at d.
    let stiff = soil_with(|p| p.hardpan.frictional_modulus *= 10.0);
    let (s, w) = (soil(), wheel());
    let d = s.layered.inner().hardpan_depth_m();
    let mut reached = 0;
    for load in LOADS_N {
        for slip in slips() {
            let q = ContactQuery::new(load, slip);
            let base = w.solve(&s.layered, &q, None).unwrap();
            let stiffer = w.solve(&stiff.layered, &q, None).unwrap();
            let (over_base, over_stiff) = (
                peak_stress_sinkage_m(&w, &base) - d,
                peak_stress_sinkage_m(&w, &stiffer) - d,
            );
            if over_base < 0.0 {
                // This point never loads the hardpan (5 kN rolling): its stiffness is moot.
                assert!(rel_diff(stiffer.sinkage_m, base.sinkage_m) <= 1e-9);
                continue;
            }
            reached += 1;
            assert!(
                over_stiff < 0.6 * over_base,
                "{load} N, s = {slip}: overshoot {over_stiff} m vs {over_base} m"
            );
            assert!(stiffer.sinkage_m < base.sinkage_m);
        }
    }
    assert!(reached >= 24, "{reached} points reach the hardpan");
}

#[test]
fn unreached_hardpan_gives_the_homogeneous_results() {
    // The same soil with the hardpan at 0.3 m, deeper than any sinkage on the grid.
    let deep = soil_with(|p| p.hardpan.depth_m = 0.3);
    let w = wheel();
    let mut warm = None;
    for load in LOADS_N {
        for slip in slips() {
            let q = ContactQuery::new(load, slip);
            let homo = w.solve(&deep.homogeneous, &q, None).unwrap();
            assert!(homo.sinkage_m < 0.3, "precondition: {} m", homo.sinkage_m);
            let layered = w.solve(&deep.layered, &q, warm).unwrap();
            warm = Some(layered.warm_start());
            for (a, b, what) in [
                (layered.sinkage_m, homo.sinkage_m, "sinkage"),
                (layered.drawbar_pull_n, homo.drawbar_pull_n, "Fx"),
                (layered.torque_nm, homo.torque_nm, "T"),
                (layered.entry_angle_rad, homo.entry_angle_rad, "theta_e"),
            ] {
                assert!(
                    rel_diff(a, b) <= 1e-9,
                    "{load} N, s = {slip}: {what} {a} vs {b}"
                );
            }
        }
    }
}
