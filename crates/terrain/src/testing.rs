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
/// Soil histories the checks run on: virgin soil and earlier passes, towed and driven. A
/// model that cannot represent a non-virgin history says so from `prepare` (it is skipped).
const HISTORIES: [(u32, f64); 5] = [(0, 0.0), (1, 0.0), (1, 0.3), (2, 0.5), (4, 1.0)];
/// Shear displacements of the `τ(σ)` check \[m\]: from far below any shear modulus `K`
/// (`j ≪ K`, where a shear modulus that grows with `σ` can make `τ` fall with `σ`) to far
/// above it.
const SHEAR_DISPLACEMENTS_M: [f64; 8] = [1e-7, 1e-5, 1e-4, 1e-3, 0.01, 0.05, 0.2, 1.0];
const NORMAL_STRESSES_PA: [f64; 7] = [0.0, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7];

/// Checks the contract of [`SoilModel`] on a grid of widths, slips, soil histories (virgin
/// soil and one to four earlier passes, towed and driven), sinkages, normal stresses and
/// shear displacements:
/// * `prepare` accepts virgin soil (a non-virgin history it rejects is skipped: the model
///   says it cannot represent it);
/// * `σ(0) = 0`; `σ` finite, non-negative and non-decreasing in sinkage up to 2 m;
/// * `τ(σ, 0) = 0`; `τ` finite, odd in `j`, non-decreasing in `j`;
/// * for every `j > 0` of a grid from `1e-7 m` (far below any shear modulus) to 1 m, `τ` is
///   non-decreasing in `σ` (Mohr–Coulomb: more normal stress never shears more easily);
/// * where the model states a shear strength ([`SoilModel::shear_strength_pa`]), it is
///   finite, non-decreasing in `σ` and at least `|τ(σ, j)|` for every `j` checked;
/// * in-plane shear ([`SoilModel::shear_stress_xy`]): with no lateral displacement it is
///   `(τ(σ, j_x), 0)` bit for bit; both components finite, each of the sign of its own
///   displacement, `τ_x` even and `τ_y` odd in `j_y` (a laterally symmetric soil); within the
///   stated strength, as a resultant `|(τ_x, τ_y)|` for
///   [`crate::ShearCoupling::Resultant`], per component for [`crate::ShearCoupling::PerAxis`];
/// * every call is deterministic (bit-identical on repetition).
pub fn check_soil_model(model: &dyn SoilModel) -> Result<(), ConformanceError> {
    let fail = |check: &'static str, detail: String| ConformanceError {
        model: model.name(),
        check,
        detail,
    };
    for &(n_passes, s0) in &HISTORIES {
        let history = PassHistory::new(n_passes, s0);
        for &b in &WIDTHS_M {
            for &s in &SLIPS {
                let at = match model.prepare(SoilLoading::new(b, s, history)) {
                    Ok(at) => at,
                    Err(_) if n_passes > 0 => continue,
                    Err(e) => return Err(fail("prepare accepts virgin soil", e.to_string())),
                };
                let case = format!("b = {b}, s = {s}, {n_passes} passes at s0 = {s0}");
                check_normal_stress(model, &at, &case).map_err(|(c, d)| fail(c, d))?;
                check_shear_stress(model, &at, &case).map_err(|(c, d)| fail(c, d))?;
            }
        }
    }
    Ok(())
}

type Violation = (&'static str, String);

fn check_normal_stress(
    model: &dyn SoilModel,
    at: &SoilLoading,
    case: &str,
) -> Result<(), Violation> {
    let sigma0 = model.normal_stress(0.0, at);
    if sigma0 != 0.0 {
        return Err(("sigma(0) = 0", format!("{case}: sigma(0) = {sigma0}")));
    }
    let mut prev = 0.0;
    for i in 1..=200 {
        let z = 0.01 * f64::from(i);
        let sigma = model.normal_stress(z, at);
        if !sigma.is_finite() || sigma < 0.0 {
            return Err(("sigma finite and >= 0", format!("{case}, z = {z}: {sigma}")));
        }
        if sigma < prev {
            return Err((
                "sigma non-decreasing in z",
                format!("{case}, z = {z}: {sigma} < {prev}"),
            ));
        }
        if sigma.to_bits() != model.normal_stress(z, at).to_bits() {
            return Err((
                "deterministic",
                format!("{case}: sigma at z = {z} changed on repetition"),
            ));
        }
        prev = sigma;
    }
    Ok(())
}

fn check_shear_stress(
    model: &dyn SoilModel,
    at: &SoilLoading,
    case: &str,
) -> Result<(), Violation> {
    for &sigma in &[0.0, 1e3, 1e5, 1e6] {
        let t0 = model.shear_stress(sigma, 0.0, at);
        if t0 != 0.0 {
            return Err(("tau(j = 0) = 0", format!("{case}, sigma = {sigma}: {t0}")));
        }
        let mut prev_tau = 0.0;
        for k in 1..=100 {
            let j = 0.002 * f64::from(k) * f64::from(k);
            let tau = model.shear_stress(sigma, j, at);
            let tau_neg = model.shear_stress(sigma, -j, at);
            if !tau.is_finite() || !tau_neg.is_finite() {
                return Err((
                    "tau finite",
                    format!("{case}, sigma = {sigma}, j = {j}: {tau}, {tau_neg}"),
                ));
            }
            if (tau + tau_neg).abs() > 1e-12 * tau.abs().max(1.0) {
                return Err((
                    "tau odd in j",
                    format!("{case}, sigma = {sigma}, j = {j}: {tau} vs {tau_neg}"),
                ));
            }
            if tau < prev_tau {
                return Err((
                    "tau non-decreasing in j",
                    format!("{case}, sigma = {sigma}, j = {j}: {tau} < {prev_tau}"),
                ));
            }
            if tau.to_bits() != model.shear_stress(sigma, j, at).to_bits() {
                return Err((
                    "deterministic",
                    format!("{case}: tau at sigma = {sigma}, j = {j} changed on repetition"),
                ));
            }
            prev_tau = tau;
        }
    }
    check_shear_strength(model, at, case)?;
    check_in_plane_shear(model, at, case)?;
    for &j in &SHEAR_DISPLACEMENTS_M {
        let mut prev_tau = f64::NEG_INFINITY;
        for &sigma in &NORMAL_STRESSES_PA {
            let tau = model.shear_stress(sigma, j, at);
            if tau < prev_tau {
                return Err((
                    "tau non-decreasing in sigma",
                    format!("{case}, j = {j} m, sigma = {sigma} Pa: {tau} < {prev_tau}"),
                ));
            }
            prev_tau = tau;
        }
    }
    Ok(())
}

fn check_shear_strength(
    model: &dyn SoilModel,
    at: &SoilLoading,
    case: &str,
) -> Result<(), Violation> {
    let mut prev = f64::NEG_INFINITY;
    for &sigma in &NORMAL_STRESSES_PA {
        let Some(strength) = model.shear_strength_pa(sigma, at) else {
            return Ok(());
        };
        if !strength.is_finite() || strength < prev {
            return Err((
                "shear strength finite and non-decreasing in sigma",
                format!("{case}, sigma = {sigma} Pa: {strength} after {prev}"),
            ));
        }
        let displacements = SHEAR_DISPLACEMENTS_M.iter().chain(&[10.0, 1e3]);
        for &j in displacements {
            let tau = model.shear_stress(sigma, j, at).abs();
            if tau > strength {
                return Err((
                    "shear strength bounds |tau|",
                    format!("{case}, sigma = {sigma} Pa, j = {j} m: |tau| = {tau} > {strength}"),
                ));
            }
        }
        prev = strength;
    }
    Ok(())
}

fn check_in_plane_shear(
    model: &dyn SoilModel,
    at: &SoilLoading,
    case: &str,
) -> Result<(), Violation> {
    let js = [-1.0, -0.05, -1e-3, -1e-6, 0.0, 1e-6, 1e-3, 0.05, 1.0];
    let resultant = model.shear_coupling() == crate::ShearCoupling::Resultant;
    for &sigma in &[0.0, 1e3, 1e5, 1e6] {
        let strength = model.shear_strength_pa(sigma, at);
        for &jx in &js {
            let (tx0, ty0) = model.shear_stress_xy(sigma, jx, 0.0, at);
            let planar = model.shear_stress(sigma, jx, at);
            if tx0.to_bits() != planar.to_bits() || ty0 != 0.0 {
                return Err((
                    "in-plane shear at j_y = 0 is the planar law",
                    format!("{case}, sigma = {sigma}, j_x = {jx}: ({tx0}, {ty0}) vs {planar}"),
                ));
            }
            for &jy in &js {
                let (tx, ty) = model.shear_stress_xy(sigma, jx, jy, at);
                let (mx, my) = model.shear_stress_xy(sigma, jx, -jy, at);
                let here = || format!("{case}, sigma = {sigma}, j = ({jx}, {jy})");
                if !(tx.is_finite() && ty.is_finite()) {
                    return Err(("in-plane shear finite", format!("{}: ({tx}, {ty})", here())));
                }
                if tx * jx < 0.0 || ty * jy < 0.0 {
                    return Err((
                        "in-plane shear along its displacement",
                        format!("{}: ({tx}, {ty})", here()),
                    ));
                }
                let scale = 1e-12 * tx.abs().max(ty.abs()).max(1.0);
                if (tx - mx).abs() > scale || (ty + my).abs() > scale {
                    return Err((
                        "in-plane shear symmetric in j_y",
                        format!("{}: ({tx}, {ty}) vs ({mx}, {my}) at -j_y", here()),
                    ));
                }
                if let Some(strength) = strength {
                    let over = if resultant {
                        tx.hypot(ty) > strength * (1.0 + 1e-12)
                    } else {
                        tx.abs().max(ty.abs()) > strength * (1.0 + 1e-12)
                    };
                    if over {
                        return Err((
                            "shear strength bounds the in-plane shear",
                            format!("{}: ({tx}, {ty}) against {strength}", here()),
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}
