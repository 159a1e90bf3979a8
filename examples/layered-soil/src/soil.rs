//! # Layered soil: a soft Bekker–Reece layer over a stiff hardpan
//!
//! A soil of two layers: a soft Bekker–Reece layer (the paper's soil, eqs 1, 2 and 8) of
//! thickness `d` over a stiff hardpan (a plough pan, a frozen or rocky subsoil). While the
//! local sinkage stays in the soft layer the soil is exactly the soft layer; once it reaches
//! the hardpan the pressure grows steeply with a second, much stiffer Reece term in the
//! excess sinkage `z − d`, so that a wheel cannot sink much deeper than `d`.
//!
//! ## Equations
//! With `K_s` and `n(s)` the soft layer's pressure coefficient and slip-sinkage exponent
//! (paper eqs 1 and 8) and `K_h = c_h k'_c,h + γ_h b k'_φ,h` the hardpan's:
//! ```text
//! σ(z) = K_s (z/b)^n(s)                                 0 ≤ z ≤ d   (paper eq 1)
//! σ(z) = K_s (d/b)^n(s) + K_h ((z − d)/b)^n_h           z > d
//! τ(σ, j) = (c + σ tan φ) sign(j) (1 − exp(−|j|/k_x))   soft layer's c, φ, k_x (paper eq 2)
//! ```
//! The pressure is continuous at the interface (the hardpan term vanishes at `z = d`) and
//! non-decreasing in `z` (both terms are). With `n_h ≤ 1` its slope jumps at the interface,
//! from the soft layer's to `K_h/b` (`n_h = 1`) or to infinity (`n_h < 1`).
//!
//! ## Parameters
//! [`LayeredSoilParams`]: the soft layer as [`terrain::BekkerReeceParams`] (ranges of
//! [`terrain::BekkerReece`]) and the hardpan as [`HardpanParams`] (depth and Reece moduli,
//! ranges in its field docs).
//!
//! ## Assumptions and limits
//! * Shear always follows the soft layer's Mohr–Coulomb / Janosi–Hanamoto law: the
//!   [`SoilModel`] shear call does not receive the sinkage, and a wheel that reaches the
//!   hardpan still shears the soft soil packed on and under its tread. A stronger hardpan
//!   shear would add traction only at the deepest nodes; it is left out on purpose.
//! * Pass history acts on the soft layer only: [`terrain::MultiPass`] folds Holm's factors
//!   into `SoilLoading::condition`, which this model hands to the soft layer; the hardpan is
//!   already compacted and its term takes no condition factor.
//! * The hardpan depth is measured from the surface the wheel rolls on. A later pass in a
//!   rut therefore sees the hardpan at the same depth below the rut, not `d` minus the rut
//!   depth: the `SoilModel` interface does not tell the soil how deep the current surface
//!   lies below the virgin one.
//! * On a rigid wheel the hardpan bounds the deepest local sinkage the wheel asks the soil
//!   about, `R (cos θ_m − cos θ_e)` at the stress peak; the rear region of paper eq (6)
//!   maps back onto the front, so the rim's lowest point `z_0 = R (1 − cos θ_e)` lies
//!   deeper than `d` (33.6 mm at 7 kN, s = 0.8 with `d` = 20 mm, against 65.2 mm without
//!   the hardpan).
//! * The pressure law has a kink at `z = d`. A coarse quadrature rule can misjudge the
//!   vertical balance there; the tire crate's fast entry-angle search then falls back to the
//!   literal scan (docs/model.md, "The entry-angle search"), so the roots are the literal ones.
//!
//! ## References
//! * Reece, A. R. (1965), Principles of soil-vehicle mechanics, Proc. IMechE 180(2A).
//! * Senatore, C., Sandu, C. (2011), Torque distribution influence on tractive efficiency
//!   and mobility of off-road wheeled vehicles, J. Terramechanics, eqs (1), (2), (8).
//!
//! ## Example
//! ```
//! use layered_soil::{HardpanParams, LayeredSoil, LayeredSoilParams};
//! use terrain::{BekkerReeceParams, ExponentReading, PassHistory, SoilLoading, SoilModel};
//! let soil = LayeredSoil::try_from(LayeredSoilParams {
//!     name: "dry sand over hardpan".into(),
//!     soft: BekkerReeceParams {
//!         name: "dry sand (k'phi x g)".into(),
//!         cohesive_modulus: 34.0,
//!         frictional_modulus: 487.3608,
//!         sinkage_exponent: 0.70,
//!         cohesion_pa: 1150.0,
//!         friction_angle_deg: 31.1,
//!         shear_modulus_m: 0.015,
//!         unit_weight_n_per_m3: 15696.0,
//!         slip_sinkage_n0: 0.8,
//!         slip_sinkage_n1: 0.6,
//!         exponent_reading: ExponentReading::SlipSinkage,
//!     },
//!     hardpan: HardpanParams {
//!         depth_m: 0.03,
//!         cohesive_modulus: 200.0,
//!         frictional_modulus: 20_000.0,
//!         sinkage_exponent: 1.0,
//!         cohesion_pa: 20_000.0,
//!         unit_weight_n_per_m3: 20_000.0,
//!     },
//! })?;
//! let at = soil.prepare(SoilLoading::new(0.265, 0.2, PassHistory::VIRGIN))?;
//! let soft = soil.soft_layer();
//! // Above the hardpan the soil is the soft layer, exactly.
//! assert_eq!(soil.normal_stress(0.02, &at).to_bits(), soft.normal_stress(0.02, &at).to_bits());
//! // One centimetre into the hardpan the pressure is many times the soft layer's.
//! assert!(soil.normal_stress(0.04, &at) > 5.0 * soft.normal_stress(0.04, &at));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use serde::{Deserialize, Serialize};
use terrain::{
    BekkerReece, BekkerReeceParams, ParamError, SoilLoading, SoilModel, check_param as check,
};

/// The hardpan under the soft layer (`[hardpan]` table of a layered-soil file): its depth and
/// the Reece moduli of its pressure term. Illustrative values live in
/// `data/soils/sand_over_hardpan.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HardpanParams {
    /// Depth of the hardpan's top below the surface the wheel rolls on, `d` \[m\], in
    /// (0, 2].
    pub depth_m: f64,
    /// Reece cohesive modulus of the hardpan `k'_c,h` [-], in [0, 1e5].
    pub cohesive_modulus: f64,
    /// Reece frictional modulus of the hardpan `k'_φ,h` [-], in [0, 1e6] (with
    /// `k'_c,h c_h`, not both zero).
    pub frictional_modulus: f64,
    /// Sinkage exponent of the hardpan term `n_h` [-], in (0, 2]; `≤ 1` makes the pressure
    /// rise at least linearly from the interface.
    pub sinkage_exponent: f64,
    /// Cohesion of the hardpan `c_h` \[Pa\], in [0, 1e7].
    pub cohesion_pa: f64,
    /// Bulk unit weight of the hardpan `γ_h` \[N/m³\], in (0, 1e5].
    pub unit_weight_n_per_m3: f64,
}

/// Raw parameters of a [`LayeredSoil`]; validated by `LayeredSoil::try_from`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LayeredSoilParams {
    /// Human-readable name, e.g. `"dry sand over hardpan"`.
    pub name: String,
    /// The soft top layer (Bekker–Reece, paper Table 1 form).
    pub soft: BekkerReeceParams,
    /// The hardpan below it.
    pub hardpan: HardpanParams,
}

/// The validated layered soil (see the module docs for the equations).
#[derive(Debug, Clone, PartialEq)]
pub struct LayeredSoil {
    params: LayeredSoilParams,
    soft: BekkerReece,
    /// Hardpan depth `d` \[m\].
    depth_m: f64,
    /// `k'_c,h` [-].
    kc_h: f64,
    /// `k'_φ,h` [-].
    kphi_h: f64,
    /// `n_h` [-].
    n_h: f64,
    /// `c_h` \[Pa\].
    cohesion_h_pa: f64,
    /// `γ_h` \[N/m³\].
    gamma_h: f64,
}

impl LayeredSoil {
    /// The parameters this model was built from.
    pub fn params(&self) -> &LayeredSoilParams {
        &self.params
    }

    /// The soft layer on its own, as a homogeneous Bekker–Reece soil of unbounded depth.
    pub fn soft_layer(&self) -> &BekkerReece {
        &self.soft
    }

    /// Hardpan depth `d` \[m\] below the surface the wheel rolls on.
    pub fn hardpan_depth_m(&self) -> f64 {
        self.depth_m
    }

    /// The hardpan's pressure coefficient `K_h = c_h k'_c,h + γ_h b k'_φ,h` \[Pa\] for a
    /// loading of width `at.width_m` (no condition factors: see the module docs).
    pub fn hardpan_pressure_coefficient(&self, at: &SoilLoading) -> f64 {
        self.cohesion_h_pa * self.kc_h + self.gamma_h * at.width_m * self.kphi_h
    }
}

/// The soft layer's field `field` as the dotted name of its sub-table (`soft.cohesion_pa`),
/// so that the registry points an error at the line in `[layered.soft]`.
fn soft_field(field: &'static str) -> &'static str {
    match field {
        "cohesive_modulus" => "soft.cohesive_modulus",
        "frictional_modulus" => "soft.frictional_modulus",
        "sinkage_exponent" => "soft.sinkage_exponent",
        "cohesion_pa" => "soft.cohesion_pa",
        "friction_angle_deg" => "soft.friction_angle_deg",
        "shear_modulus_m" => "soft.shear_modulus_m",
        "unit_weight_n_per_m3" => "soft.unit_weight_n_per_m3",
        "slip_sinkage_n0" => "soft.slip_sinkage_n0",
        "slip_sinkage_n1" => "soft.slip_sinkage_n1",
        other => other,
    }
}

/// A soft-layer error with its field in the `soft.` sub-table.
fn in_soft(e: ParamError) -> ParamError {
    match e {
        ParamError::NonFinite { field, value } => ParamError::NonFinite {
            field: soft_field(field),
            value,
        },
        ParamError::OutOfRange {
            field,
            value,
            range,
        } => ParamError::OutOfRange {
            field: soft_field(field),
            value,
            range,
        },
    }
}

impl TryFrom<LayeredSoilParams> for LayeredSoil {
    type Error = ParamError;

    /// Validates both layers; an error names its field with the layer's sub-table
    /// (`soft.friction_angle_deg`, `hardpan.depth_m`).
    fn try_from(p: LayeredSoilParams) -> Result<Self, ParamError> {
        let soft = BekkerReece::try_from(p.soft.clone()).map_err(in_soft)?;
        let h = &p.hardpan;
        let hardpan = || -> Result<[f64; 6], ParamError> {
            let depth = check("hardpan.depth_m", h.depth_m, "(0, 2] m", |v| {
                v > 0.0 && v <= 2.0
            })?;
            let kc = check(
                "hardpan.cohesive_modulus",
                h.cohesive_modulus,
                "[0, 1e5]",
                |v| (0.0..=1e5).contains(&v),
            )?;
            let kphi = check(
                "hardpan.frictional_modulus",
                h.frictional_modulus,
                "[0, 1e6]",
                |v| (0.0..=1e6).contains(&v),
            )?;
            let n = check(
                "hardpan.sinkage_exponent",
                h.sinkage_exponent,
                "(0, 2]",
                |v| v > 0.0 && v <= 2.0,
            )?;
            let c = check("hardpan.cohesion_pa", h.cohesion_pa, "[0, 1e7] Pa", |v| {
                (0.0..=1e7).contains(&v)
            })?;
            let gamma = check(
                "hardpan.unit_weight_n_per_m3",
                h.unit_weight_n_per_m3,
                "(0, 1e5] N/m^3",
                |v| v > 0.0 && v <= 1e5,
            )?;
            if kphi == 0.0 && kc * c == 0.0 {
                // A hardpan that carries no pressure is no hardpan: the wheel would sink
                // through it as if the soft layer's pressure stopped growing.
                return Err(ParamError::OutOfRange {
                    field: "hardpan.frictional_modulus",
                    value: kphi,
                    range: "> 0 unless cohesion_pa * cohesive_modulus > 0 (the hardpan must carry pressure)",
                });
            }
            Ok([depth, kc, kphi, n, c, gamma])
        };
        let [depth_m, kc_h, kphi_h, n_h, cohesion_h_pa, gamma_h] = hardpan()?;
        Ok(Self {
            params: p,
            soft,
            depth_m,
            kc_h,
            kphi_h,
            n_h,
            cohesion_h_pa,
            gamma_h,
        })
    }
}

impl SoilModel for LayeredSoil {
    fn normal_stress(&self, sinkage_m: f64, at: &SoilLoading) -> f64 {
        if sinkage_m <= self.depth_m {
            // Inside the soft layer: paper eq (1) with the exponent of eq (8), exactly.
            return self.soft.normal_stress(sinkage_m, at);
        }
        // Below the interface: the soft layer's pressure at the hardpan plus the hardpan's
        // Reece term in the excess sinkage (module docs), continuous at z = d.
        let excess = (sinkage_m - self.depth_m) / at.width_m;
        self.soft.normal_stress(self.depth_m, at)
            + self.hardpan_pressure_coefficient(at) * excess.powf(self.n_h)
    }

    fn shear_stress(
        &self,
        normal_stress_pa: f64,
        shear_displacement_m: f64,
        at: &SoilLoading,
    ) -> f64 {
        // Paper eq (2) with the soft layer's c, φ and k_x (module docs, assumptions).
        self.soft
            .shear_stress(normal_stress_pa, shear_displacement_m, at)
    }

    fn shear_strength_pa(&self, normal_stress_pa: f64, at: &SoilLoading) -> Option<f64> {
        // The soft layer's Mohr–Coulomb strength bounds the shear above: braking solves
        // may then start from their warm starts.
        self.soft.shear_strength_pa(normal_stress_pa, at)
    }

    fn prepare(&self, loading: SoilLoading) -> Result<SoilLoading, ParamError> {
        self.soft.prepare(loading)
    }

    fn name(&self) -> String {
        self.params.name.clone()
    }
}

impl experiments::registry::SoilFromParams for LayeredSoil {
    type Params = LayeredSoilParams;

    fn from_params(params: LayeredSoilParams) -> Result<Self, ParamError> {
        Self::try_from(params)
    }

    fn unit_weight_n_per_m3(params: &LayeredSoilParams) -> Option<f64> {
        Some(params.soft.unit_weight_n_per_m3)
    }
}
