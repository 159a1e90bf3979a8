//! The soil-model contract of `terrain::testing` and the tire contract of `tire::testing`
//! hold for the layered soil, bare and inside `MultiPass`; the pressure law is continuous at
//! the interface and steep below it.

use terrain::testing::check_soil_model;
use terrain::{PassHistory, SoilLoading, SoilModel};

use crate::common::{soil, wheel};

#[test]
fn layered_soil_passes_the_soil_conformance_kit() {
    let s = soil();
    check_soil_model(s.layered.inner()).unwrap();
    check_soil_model(&s.layered).unwrap();
    // As a trait object, the way a tire or vehicle sees it.
    let boxed: Box<dyn SoilModel> = Box::new(s.layered.clone());
    check_soil_model(&boxed).unwrap();
}

#[test]
fn layered_soil_passes_the_tire_conformance_kit_with_the_rigid_wheel() {
    let s = soil();
    for load_n in [5000.0, 7000.0, 9000.0] {
        tire::testing::check_tire_model(&wheel(), &s.layered, load_n).unwrap();
    }
}

#[test]
fn layered_pressure_is_continuous_at_the_hardpan_and_steep_below_it() {
    let s = soil();
    let layered = s.layered.inner();
    let d = layered.hardpan_depth_m();
    for slip in [0.0, 0.3, 0.9] {
        let at = layered
            .prepare(SoilLoading::new(0.265, slip, PassHistory::VIRGIN))
            .unwrap();
        let soft = layered.soft_layer();
        let at_d = layered.normal_stress(d, &at);
        let eps = 1e-9;
        // Continuity: the hardpan term vanishes at the interface (n_h = 1: linear in excess).
        let jump = layered.normal_stress(d + eps, &at) - at_d;
        let k_h = layered.hardpan_pressure_coefficient(&at);
        assert!(
            jump >= 0.0 && jump <= 1.01 * k_h * eps / 0.265,
            "jump {jump} Pa"
        );
        // Steep: 5 mm into the hardpan the slope is far above the soft layer's there.
        let dz = 1e-4;
        let slope_layered = (layered.normal_stress(d + 0.005 + dz, &at)
            - layered.normal_stress(d + 0.005, &at))
            / dz;
        let slope_soft =
            (soft.normal_stress(d + 0.005 + dz, &at) - soft.normal_stress(d + 0.005, &at)) / dz;
        assert!(
            slope_layered > 20.0 * slope_soft,
            "s = {slip}: slope {slope_layered:e} vs soft {slope_soft:e} Pa/m"
        );
        // Above the interface it is the soft layer, bit for bit.
        for k in 0..=20 {
            let z = d * f64::from(k) / 20.0;
            assert_eq!(
                layered.normal_stress(z, &at).to_bits(),
                soft.normal_stress(z, &at).to_bits(),
                "z = {z}"
            );
        }
    }
}
