//! `MultiPass` wraps the layered soil unchanged: zero passes is the inner model exactly,
//! and a pass history compacts the soft layer (through `SoilLoading::condition`) but not the
//! hardpan, so a second pass sinks less.

use terrain::{PassHistory, SoilLoading, SoilModel};
use tire::{ContactQuery, TireModel};

use crate::common::{soil, wheel};

#[test]
fn multi_pass_with_zero_passes_equals_the_inner_model_exactly() {
    let s = soil();
    let (mp, inner) = (&s.layered, s.layered.inner());
    for slip in [-0.5, 0.0, 0.2, 0.8] {
        let virgin = SoilLoading::new(0.265, slip, PassHistory::VIRGIN);
        let at_mp = mp.prepare(virgin).unwrap();
        let at_inner = inner.prepare(virgin).unwrap();
        assert_eq!(at_mp, at_inner);
        for k in 0..=100 {
            let z = 0.001 * f64::from(k);
            assert_eq!(
                mp.normal_stress(z, &at_mp).to_bits(),
                inner.normal_stress(z, &at_inner).to_bits()
            );
            let j = 0.002 * f64::from(k);
            assert_eq!(
                mp.shear_stress(5e4, j, &at_mp).to_bits(),
                inner.shear_stress(5e4, j, &at_inner).to_bits()
            );
        }
    }
    // And the whole contact solve, through the tire.
    let w = wheel();
    for slip in [0.0, 0.2, 0.6] {
        let q = ContactQuery::new(7000.0, slip);
        assert_eq!(
            w.solve(mp, &q, None).unwrap(),
            w.solve(inner, &q, None).unwrap()
        );
    }
}

#[test]
fn pass_history_compacts_the_soft_layer_but_not_the_hardpan() {
    let s = soil();
    let mp = &s.layered;
    let d = mp.inner().hardpan_depth_m();
    let soft = mp.inner().soft_layer();
    let history = PassHistory::new(1, 0.3);
    let virgin = mp
        .prepare(SoilLoading::new(0.265, 0.2, PassHistory::VIRGIN))
        .unwrap();
    let passed = mp.prepare(SoilLoading::new(0.265, 0.2, history)).unwrap();
    assert!(passed.condition.unit_weight > 1.0 && passed.condition.cohesion > 1.0);
    // The whole increase below the interface is the soft layer's increase at the interface:
    // the hardpan term takes no condition factor.
    let soft_gain = soft.normal_stress(d, &passed) - soft.normal_stress(d, &virgin);
    assert!(soft_gain > 0.0);
    for excess in [0.001, 0.01, 0.05] {
        let z = d + excess;
        let gain = mp.normal_stress(z, &passed) - mp.normal_stress(z, &virgin);
        assert!(
            (gain - soft_gain).abs() <= 1e-9 * mp.normal_stress(z, &passed),
            "z = {z}: gain {gain} Pa vs soft layer's {soft_gain} Pa"
        );
    }
    // A second pass over the compacted sand sinks less (and never more than the first).
    let w = wheel();
    for slip in [0.1_f64, 0.3, 0.6] {
        let first = w.solve(mp, &ContactQuery::new(7000.0, slip), None).unwrap();
        let second = w
            .solve(
                mp,
                &ContactQuery::new(7000.0, slip).with_history(PassHistory::new(1, slip)),
                None,
            )
            .unwrap();
        assert!(
            second.sinkage_m < first.sinkage_m,
            "s = {slip}: second pass {} m vs first {} m",
            second.sinkage_m,
            first.sinkage_m
        );
    }
}
