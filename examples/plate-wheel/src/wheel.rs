//! The plate-pressure rigid wheel: its parameters, its contact integrals and its
//! [`TireModel`] implementation.
//!
//! A rigid wheel of radius `R` and width `b` meets the soil surface at the entry angle `θ_e`
//! (measured from the bottom, positive towards the front) and leaves it at the bottom
//! (`θ_b = 0`, no rebound). A rim point at angle `θ ∈ [0, θ_e]` is at the local sinkage
//! `z(θ) = R (cos θ − cos θ_e)` and carries
//! * the normal stress `σ(θ) = p(z(θ))`, the soil's plate pressure at that sinkage
//!   ([`SoilModel::normal_stress`]);
//! * the shear stress `τ(θ) = τ(j(θ), σ(θ))` ([`SoilModel::shear_stress`]) after the shear
//!   displacement `j(θ) = R [(θ_e − θ) − (1 − s)(sin θ_e − sin θ)]` (Janosi and Hanamoto's
//!   displacement along a rigid rim).
//!
//! The forces on the wheel are the integrals over the contact arc
//! * `W = b R ∫ (σ cos θ + τ sin θ) dθ` (vertical reaction, balanced against the load),
//! * `F_x = b R ∫ (τ cos θ − σ sin θ) dθ` (drawbar pull),
//! * `T = b R² ∫ τ dθ` (driving torque),
//!
//! by Gauss–Legendre quadrature on [`NODES`] nodes. With no shear, `F_x` is minus Bekker's
//! compaction resistance `b ∫₀^{z₀} p(z) dz` exactly, since `dz = −R sin θ dθ` along the
//! rim; and Wong and Reece's rigid wheel tends to this one as its peak-stress angle `θ_m`
//! tends to the bottom. The tests check both.

use serde::{Deserialize, Serialize};
use terrain::{ParamError, SoilLoading, SoilModel, check_param};
use tire::solve::{ContactIntegrals, Integrals, RootSearch, solve_entry_angle};
use tire::{
    ContactError, ContactQuery, ContactSolution, GaussLegendre, TireMode, TireModel, WarmStart,
};

/// Gauss–Legendre nodes of the contact integrals. The normal stress behaves like
/// `(θ_e − θ)ⁿ` at the entry angle, so the rule converges algebraically, not geometrically;
/// 64 nodes keep the compaction resistance within 1e-6 of its closed form on the test soils.
pub const NODES: usize = 64;

/// Nodes of the cheap rule that only screens the entry-angle scan
/// ([`ContactIntegrals::coarse_w`]; points near the load are decided by the full rule).
pub const COARSE_NODES: usize = 12;

/// The `[plate_wheel]` table of a tire file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlateWheelParams {
    /// Wheel radius `R` \[m\], in (0, 5].
    pub radius_m: f64,
    /// Wheel width `b` \[m\], in (0, 5].
    pub width_m: f64,
}

/// An illustrative rigid wheel whose rim stress is the plate pressure at each point's sinkage
/// (module docs). Built from [`PlateWheelParams`]; holds its quadrature rule, so that a solve
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct PlateWheel {
    radius_m: f64,
    width_m: f64,
    rule: GaussLegendre,
    coarse: GaussLegendre,
}

impl TryFrom<PlateWheelParams> for PlateWheel {
    type Error = ParamError;

    fn try_from(p: PlateWheelParams) -> Result<Self, ParamError> {
        let size = |x: f64| x > 0.0 && x <= 5.0;
        Ok(Self {
            radius_m: check_param("radius_m", p.radius_m, "(0, 5] m", size)?,
            width_m: check_param("width_m", p.width_m, "(0, 5] m", size)?,
            rule: GaussLegendre::new(NODES),
            coarse: GaussLegendre::new(COARSE_NODES),
        })
    }
}

impl experiments::registry::TireFromParams for PlateWheel {
    type Params = PlateWheelParams;

    fn from_params(params: PlateWheelParams) -> Result<Self, ParamError> {
        Self::try_from(params)
    }
}

/// The contact integrals of one query on one soil, as functions of `θ_e`.
struct Rim<'a> {
    wheel: &'a PlateWheel,
    soil: &'a dyn SoilModel,
    at: SoilLoading,
    slip: f64,
}

impl Rim<'_> {
    /// `(σ, τ)` \[Pa\] at rim angle `theta` for entry angle `theta_e`.
    fn stresses(&self, theta: f64, theta_e: f64) -> (f64, f64) {
        let r = self.wheel.radius_m;
        let z = (r * (theta.cos() - theta_e.cos())).max(0.0);
        let j = r * ((theta_e - theta) - (1.0 - self.slip) * (theta_e.sin() - theta.sin()));
        let sigma = self.soil.normal_stress(z, &self.at);
        (sigma, self.soil.shear_stress(sigma, j, &self.at))
    }
}

impl ContactIntegrals for Rim<'_> {
    fn lower_bound(&self) -> f64 {
        0.0
    }

    /// When driving (`s ≥ 0`) every rim point sinks deeper and shears further as `θ_e`
    /// grows (`∂j/∂θ_e = R (1 − (1 − s) cos θ_e) ≥ 0`), so `W` grows with `θ_e` for a soil
    /// whose pressure grows with sinkage and whose shear stress grows with σ and `j` (what
    /// `terrain::testing::check_soil_model` checks; `SoilModel` itself does not promise it).
    /// Braking can make `τ sin θ` negative, and the search then scans.
    fn monotone(&self) -> bool {
        self.slip >= 0.0
    }

    fn integrals_at(&self, theta_e: f64) -> Integrals {
        self.integrals_with(&self.wheel.rule, theta_e)
    }

    fn coarse_w(&self, theta_e: f64) -> f64 {
        self.integrals_with(&self.wheel.coarse, theta_e).w
    }

    fn soil_name(&self) -> String {
        self.soil.name()
    }
}

impl Rim<'_> {
    /// The three integrals at `theta_e` by the rule `rule` on `[0, θ_e]`.
    fn integrals_with(&self, rule: &GaussLegendre, theta_e: f64) -> Integrals {
        let (b, r) = (self.wheel.width_m, self.wheel.radius_m);
        let half = 0.5 * theta_e;
        let mut sum = Integrals::default();
        for (&x, &w) in rule.nodes().iter().zip(rule.weights()) {
            let theta = half * (x + 1.0);
            let (sigma, tau) = self.stresses(theta, theta_e);
            let (s, c) = theta.sin_cos();
            sum.w += w * (sigma * c + tau * s);
            sum.fx += w * (tau * c - sigma * s);
            sum.t += w * tau;
        }
        Integrals {
            w: b * r * half * sum.w,
            fx: b * r * half * sum.fx,
            t: b * r * r * half * sum.t,
        }
    }
}

impl TireModel for PlateWheel {
    fn solve(
        &self,
        soil: &dyn SoilModel,
        query: &ContactQuery,
        warm: Option<WarmStart>,
    ) -> Result<ContactSolution, ContactError> {
        query.validate()?;
        let at = soil.prepare(SoilLoading::new(self.width_m, query.slip, query.history))?;
        let rim = Rim {
            wheel: self,
            soil,
            at,
            slip: query.slip,
        };
        let root = solve_entry_angle(&rim, query.load_n, RootSearch::Fast, warm)?;
        let theta_e = root.theta_e;
        // 2 sin²(θ_e/2) = 1 − cos θ_e without cancellation at small angles.
        let sinkage_m = 2.0 * self.radius_m * (0.5 * theta_e).sin().powi(2);
        let mut sol = ContactSolution::new(TireMode::Model("plate_wheel"), *query, self.radius_m);
        sol.entry_angle_rad = theta_e;
        sol.exit_angle_rad = 0.0;
        // The plate pressure grows with sinkage, which is deepest at the bottom.
        sol.max_stress_angle_rad = 0.0;
        sol.sinkage_m = sinkage_m;
        sol.vertical_force_n = root.integrals.w;
        sol.drawbar_pull_n = root.integrals.fx;
        sol.torque_nm = root.integrals.t;
        sol.max_normal_stress_pa = soil.normal_stress(sinkage_m, &at);
        sol.deflection_m = 0.0;
        sol.slope_n_per_rad = root.slope;
        Ok(sol)
    }

    fn mode(&self) -> TireMode {
        TireMode::Model("plate_wheel")
    }

    fn radius_m(&self) -> f64 {
        self.radius_m
    }

    fn width_m(&self) -> f64 {
        self.width_m
    }

    fn name(&self) -> String {
        format!(
            "plate wheel R = {} m, b = {} m",
            self.radius_m, self.width_m
        )
    }
}
