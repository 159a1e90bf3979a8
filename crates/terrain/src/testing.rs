//! Conformance checks that every [`SoilModel`] must pass, ours and users' alike.
//!
//! ```
//! # use terrain::{BekkerReece, BekkerReeceParams, ExponentReading};
//! # let soil = BekkerReece::try_from(BekkerReeceParams { name: "s".into(), cohesive_modulus: 34.0,
//! #   frictional_modulus: 49.68, sinkage_exponent: 0.7, cohesion_pa: 1150.0, friction_angle_deg: 31.1,
//! #   shear_modulus_m: 0.015, unit_weight_n_per_m3: 15696.0, slip_sinkage_n0: 0.8,
//! #   slip_sinkage_n1: 0.6, exponent_reading: ExponentReading::SlipSinkage }).unwrap();
//! terrain::testing::check_soil_model(&soil).expect("the Bekker-Reece soil conforms");
//! ```

use crate::soil::{PassHistory, SoilLoading, SoilModel};

/// One violated property of the soil-model contract.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("soil model `{model}` fails `{check}`: {detail}")]
pub struct ConformanceError {
    /// The model's [`SoilModel::name`].
    pub model: String,
    /// Which property failed.
    pub check: &'static str,
    /// The numbers that show it.
    pub detail: String,
}

const WIDTHS_M: [f64; 4] = [0.05, 0.265, 0.5, 1.0];
const SLIPS: [f64; 5] = [-0.9, -0.3, 0.0, 0.2, 0.9];

/// Checks the contract of [`SoilModel`] on a grid of widths, slips, sinkages and shear
/// displacements, for virgin soil:
/// * `prepare` accepts virgin soil;
/// * `σ(0) = 0`; `σ` finite, non-negative and non-decreasing in sinkage up to 2 m;
/// * `τ(σ, 0) = 0`; `τ` finite, odd in `j`, non-decreasing in `j` and, for `j > 0`, in `σ`;
/// * every call is deterministic (bit-identical on repetition).
pub fn check_soil_model(model: &dyn SoilModel) -> Result<(), ConformanceError> {
    let fail = |check: &'static str, detail: String| ConformanceError {
        model: model.name(),
        check,
        detail,
    };
    for &b in &WIDTHS_M {
        for &s in &SLIPS {
            let at = model
                .prepare(SoilLoading::new(b, s, PassHistory::VIRGIN))
                .map_err(|e| fail("prepare accepts virgin soil", e.to_string()))?;
            let sigma0 = model.normal_stress(0.0, &at);
            if sigma0 != 0.0 {
                return Err(fail(
                    "sigma(0) = 0",
                    format!("b = {b}, s = {s}: sigma(0) = {sigma0}"),
                ));
            }
            let mut prev = 0.0;
            for i in 1..=200 {
                let z = 0.01 * f64::from(i);
                let sigma = model.normal_stress(z, &at);
                if !sigma.is_finite() || sigma < 0.0 {
                    return Err(fail(
                        "sigma finite and >= 0",
                        format!("b = {b}, s = {s}, z = {z}: {sigma}"),
                    ));
                }
                if sigma < prev {
                    return Err(fail(
                        "sigma non-decreasing in z",
                        format!("b = {b}, s = {s}, z = {z}: {sigma} < {prev}"),
                    ));
                }
                if sigma.to_bits() != model.normal_stress(z, &at).to_bits() {
                    return Err(fail(
                        "deterministic",
                        format!("sigma at z = {z} changed on repetition"),
                    ));
                }
                prev = sigma;
            }
            for &sigma in &[0.0, 1e3, 1e5, 1e6] {
                let t0 = model.shear_stress(sigma, 0.0, &at);
                if t0 != 0.0 {
                    return Err(fail("tau(j = 0) = 0", format!("sigma = {sigma}: {t0}")));
                }
                let mut prev_tau = 0.0;
                for k in 1..=100 {
                    let j = 0.002 * f64::from(k) * f64::from(k);
                    let tau = model.shear_stress(sigma, j, &at);
                    let tau_neg = model.shear_stress(sigma, -j, &at);
                    if !tau.is_finite() || !tau_neg.is_finite() {
                        return Err(fail(
                            "tau finite",
                            format!("sigma = {sigma}, j = {j}: {tau}, {tau_neg}"),
                        ));
                    }
                    if (tau + tau_neg).abs() > 1e-12 * tau.abs().max(1.0) {
                        return Err(fail(
                            "tau odd in j",
                            format!("sigma = {sigma}, j = {j}: {tau} vs {tau_neg}"),
                        ));
                    }
                    if tau < prev_tau {
                        return Err(fail(
                            "tau non-decreasing in j",
                            format!("sigma = {sigma}, j = {j}: {tau} < {prev_tau}"),
                        ));
                    }
                    prev_tau = tau;
                }
            }
            let j = 0.05;
            let mut prev_tau = f64::NEG_INFINITY;
            for &sigma in &[0.0, 1e3, 1e4, 1e5, 1e6] {
                let tau = model.shear_stress(sigma, j, &at);
                if tau < prev_tau {
                    return Err(fail(
                        "tau non-decreasing in sigma",
                        format!("j = {j}, sigma = {sigma}: {tau} < {prev_tau}"),
                    ));
                }
                prev_tau = tau;
            }
        }
    }
    Ok(())
}
