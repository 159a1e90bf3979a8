//! Parameter files: the raw, deserialised forms ([`VehicleParams`], [`RunParams`]) and
//! their validated, SI counterparts ([`Chassis`], [`RunConfig`]), built with `TryFrom`.

use serde::{Deserialize, Serialize};

use crate::axles::{self, Axle, AxleError, AxleParams};
use crate::error::{ParamError, check};

/// Speed-controller gains and limit (`[cruise_control]` table, V-9, all **\[PROPOSED\]**).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CruiseControlParams {
    /// Proportional gain `K_p` [N m per m/s], in [0, 1e6] (proposed 800).
    pub kp_nm_per_m_per_s: f64,
    /// Integral gain `K_i` [N m per m], in [0, 1e6] (proposed 400).
    pub ki_nm_per_m: f64,
    /// Total drive-torque limit `T_max` \[N m\], in (0, 1e6] (proposed 10 000).
    pub max_torque_nm: f64,
}

/// Lateral stabiliser used when the tire model has no lateral force (`[lateral]` table,
/// V-5.3, V-6.5, **\[PROPOSED\]**).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LateralParams {
    /// Cornering stiffness per tire `C_α` [N/rad], in [0, 1e7] (proposed 30 000; 0 disables).
    pub cornering_stiffness_n_per_rad: f64,
    /// Low-speed regularisation `V_α` \[m/s\] of the slip angle, in (0, 100] (proposed 1).
    pub speed_floor_m_per_s: f64,
}

/// A vehicle parameter file (`data/vehicles/*.toml`): Table 4 of the paper plus the
/// proposed values of V-2.2. Units are in the key names; validated into a [`Chassis`].
///
/// A two-axle vehicle gives its geometry, suspension and unsprung mass with the front and
/// rear keys (`cg_to_front_axle_m` …, the `Option` fields); a vehicle with any number of
/// axles from 2 to 5 gives them in `[[axle]]` tables instead ([`AxleParams`]).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    /// Human-readable vehicle name.
    pub name: String,
    /// Sprung mass `m_s` \[kg\], in (0, 1e5] (Table 4: 2500).
    pub sprung_mass_kg: f64,
    /// Unsprung mass per corner `m_u` \[kg\], in (0, 1e4] (Table 4: 44).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unsprung_mass_kg: Option<f64>,
    /// Roll inertia of the sprung mass about its CG `J_x` [kg m²], in (0, 1e6] (Table 4: 1165).
    pub roll_inertia_kg_m2: f64,
    /// Pitch inertia `J_y` [kg m²], in (0, 1e6] (Table 4: 5348).
    pub pitch_inertia_kg_m2: f64,
    /// Yaw inertia `J_z` [kg m²], in (0, 1e6] (Table 4: 5721).
    pub yaw_inertia_kg_m2: f64,
    /// Longitudinal distance CG → front axle `a` \[m\], in (0, 10] (Table 4: 1.48).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_to_front_axle_m: Option<f64>,
    /// Longitudinal distance CG → rear axle `b` \[m\], in (0, 10] (Table 4: 1.52).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_to_rear_axle_m: Option<f64>,
    /// Track `B` \[m\] (front = rear), in (0, 5] (Table 4: 1.7).
    pub track_m: f64,
    /// Sprung CG height `h_cg` \[m\] above the plane of the lowest points of the undeformed
    /// wheels in the design position, in (R_u, 5] (**\[PROPOSED\]** 0.70, V-3).
    pub cg_height_m: f64,
    /// Suspension spring rate per front corner `k_f` \[N/m\], in (0, 1e7] (Table 4: 25 000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring_front_n_per_m: Option<f64>,
    /// Suspension spring rate per rear corner `k_r` \[N/m\], in (0, 1e7] (Table 4: 21 000).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spring_rear_n_per_m: Option<f64>,
    /// Damping per front corner `c_f` [N s/m], in [0, 1e6] (Table 4: 2700).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damper_front_n_s_per_m: Option<f64>,
    /// Damping per rear corner `c_r` [N s/m], in [0, 1e6] (Table 4: 3300).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damper_rear_n_s_per_m: Option<f64>,
    /// Air density `ρ` \[kg/m³\], in [0, 10] (Table 4: 1.28).
    pub air_density_kg_per_m3: f64,
    /// Frontal (reference) area `S` \[m²\], in [0, 20] (Table 4 "Sc": 2.44, V-16 (f)).
    pub frontal_area_m2: f64,
    /// Drag coefficient `C_d` [-], in [0, 5] (**\[PROPOSED\]** 0.45).
    pub drag_coefficient: f64,
    /// Tire vertical stiffness `k_t0` \[N/m\] at the reference pressure, in (0, 1e9]
    /// (Table 4: 270 395, printed "kN/m", read as N/m, V-3).
    pub tire_stiffness_n_per_m: f64,
    /// Reference pressure `p_0` of `k_t0` \[kPa\], in (0, 2000] (240).
    pub tire_reference_pressure_kpa: f64,
    /// Spin inertia of one wheel `I_w` [kg m²], in (0, 100] (**\[PROPOSED\]** 3.0, V-3).
    pub wheel_inertia_kg_m2: f64,
    /// Gravitational acceleration `g` \[m/s²\], in (0, 100] (9.81).
    pub gravity_m_per_s2: f64,
    /// Failure threshold of a driven wheel's slip `s_max` [-], in (0, 0.9]
    /// (**\[DECISION\]** 0.8, V-12.4).
    pub failure_slip: f64,
    /// PI speed controller (V-9).
    pub cruise_control: CruiseControlParams,
    /// Lateral stabiliser (V-6.5).
    pub lateral: LateralParams,
    /// Height above the ground of the hitch at which a drawbar load acts `h_h` \[m\], in
    /// (0, 5]; absent = the axle height `R_u` of the tire the vehicle runs on. Only the
    /// traction reserve uses it (docs/model.md, "Mobility maps"): a load pulling back at
    /// `h_h` moves `(h_h − R_u) F_h / L` of the load from the front axle to the rear one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hitch_height_m: Option<f64>,
    /// The axles, front to back (`[[axle]]` tables), for a vehicle with 2 to 5 axles. Empty
    /// for a two-axle file written with the front and rear keys above (then required); when
    /// given, those seven keys must be absent.
    #[serde(default, rename = "axle", skip_serializing_if = "Vec::is_empty")]
    pub axles: Vec<AxleParams>,
}

/// The validated vehicle, SI units throughout (see [`VehicleParams`] for the meaning of
/// each quantity). Built with `Chassis::try_from(params)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Chassis {
    params: VehicleParams,
    /// `m_s` \[kg\].
    pub(crate) m_s: f64,
    /// `m_u` \[kg\].
    pub(crate) m_u: f64,
    /// `m_t = m_s + 4 m_u` \[kg\].
    pub(crate) m_t: f64,
    /// `(J_x, J_y, J_z)` [kg m²].
    pub(crate) j: [f64; 3],
    /// `a` \[m\].
    pub(crate) a: f64,
    /// `b` \[m\].
    pub(crate) b: f64,
    /// `B` \[m\].
    pub(crate) track: f64,
    /// `h_cg` \[m\].
    pub(crate) h_cg: f64,
    /// `(k_f, k_r)` \[N/m\].
    pub(crate) k: [f64; 2],
    /// `(c_f, c_r)` [N s/m].
    pub(crate) c: [f64; 2],
    /// `½ ρ C_d S` \[kg/m\].
    pub(crate) drag_factor: f64,
    /// `k_t0` \[N/m\].
    pub(crate) kt0: f64,
    /// `p_0` \[Pa\].
    pub(crate) p0: f64,
    /// `I_w` [kg m²].
    pub(crate) i_w: f64,
    /// `g` \[m/s²\].
    pub(crate) g: f64,
    /// `s_max` [-].
    pub(crate) s_max: f64,
    /// `K_p` [N m s/m].
    pub(crate) kp: f64,
    /// `K_i` [N m/m].
    pub(crate) ki: f64,
    /// `T_max` \[N m\].
    pub(crate) t_max: f64,
    /// `C_α` [N/rad].
    pub(crate) c_alpha: f64,
    /// `V_α` \[m/s\].
    pub(crate) v_alpha: f64,
    /// `h_h` \[m\], `None` = the axle height.
    pub(crate) hitch_height: Option<f64>,
    /// The axles, front to back (two for a file with the front and rear keys).
    pub(crate) axles: Vec<Axle>,
}

impl Chassis {
    /// The parameters this chassis was built from.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// Total mass `m_t = m_s + 2 Σ m_u,k` \[kg\] (`m_s + 4 m_u` for two axles).
    pub fn total_mass_kg(&self) -> f64 {
        self.m_t
    }

    /// Wheelbase `L = a + b` \[m\] (first to last axle for more than two).
    pub fn wheelbase_m(&self) -> f64 {
        self.a + self.b
    }

    /// Gravitational acceleration `g` \[m/s²\].
    pub fn gravity(&self) -> f64 {
        self.g
    }

    /// Aerodynamic drag `½ ρ C_d S u²` \[N\] at speed `speed_m_per_s` \[m/s\] (V-6.2).
    pub fn drag_n(&self, speed_m_per_s: f64) -> f64 {
        self.drag_factor * speed_m_per_s * speed_m_per_s
    }

    /// Suspension preload `F0` \[N\] of a front (`front = true`) or rear corner: the static
    /// sprung corner load `m_s g b/(2L)` resp. `m_s g a/(2L)` (V-6.3).
    pub fn preload_n(&self, front: bool) -> f64 {
        let arm = if front { self.b } else { self.a };
        self.m_s * self.g * arm / (2.0 * self.wheelbase_m())
    }

    /// Tire vertical stiffness `k_t(p) = k_t0 p / p_0` \[N/m\] at inflation pressure
    /// `inflation_pa` \[Pa\] (V-2.2, S-7.2).
    pub fn tire_stiffness_n_per_m(&self, inflation_pa: f64) -> f64 {
        self.kt0 * inflation_pa / self.p0
    }

    /// Failure threshold of a driven wheel's slip `s_max` [-] (V-12.4).
    pub fn failure_slip(&self) -> f64 {
        self.s_max
    }

    /// Wheel spin inertia `I_w` [kg m²].
    pub fn wheel_inertia(&self) -> f64 {
        self.i_w
    }

    /// Hitch height `h_h` \[m\] above the ground, `None` when the file leaves it to the axle
    /// height of the tire.
    pub fn hitch_height_m(&self) -> Option<f64> {
        self.hitch_height
    }

    /// The speed controller of V-9 with this chassis's gains and limit.
    pub(crate) fn speed_controller(&self) -> crate::control::PiSpeedController {
        crate::control::PiSpeedController {
            kp: self.kp,
            ki: self.ki,
            t_max: self.t_max,
        }
    }

    /// Gravity in the earth frame on a slope of `slope_rad` \[rad\] (`X` uphill) \[m/s²\].
    pub(crate) fn gravity_on_slope(&self, slope_rad: f64) -> nalgebra::Vector3<f64> {
        let (sa, ca) = slope_rad.sin_cos();
        nalgebra::Vector3::new(-self.g * sa, 0.0, self.g * ca)
    }

    /// `e = h_cg − R_u` \[m\] for wheels of radius `r_u`, or the error when the sprung CG is not
    /// above the wheel centres.
    pub(crate) fn cg_above(&self, r_u: f64) -> Result<f64, ParamError> {
        if self.h_cg <= r_u {
            return Err(ParamError::OutOfRange {
                field: "cg_height_m",
                value: self.h_cg,
                range: "above the wheel radius R_u (e = h_cg - R_u > 0)",
            });
        }
        Ok(self.h_cg - r_u)
    }

    /// The axles, front to back (2 to 5).
    pub fn axles(&self) -> &[Axle] {
        &self.axles
    }

    /// Number of axles `N`.
    pub fn axle_count(&self) -> usize {
        self.axles.len()
    }

    /// Sprung mass `m_s` \[kg\].
    pub fn sprung_mass_kg(&self) -> f64 {
        self.m_s
    }

    /// Sprung CG height `h_cg` \[m\] above the wheels' lowest points.
    pub fn cg_height_m(&self) -> f64 {
        self.h_cg
    }

    /// The controller's drive-torque limit `T_max` \[N m\].
    pub fn max_torque_nm(&self) -> f64 {
        self.t_max
    }
}

/// Why a vehicle file is not a vehicle: a value out of range, or axles that do not make one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChassisError {
    /// A value is out of range (names the field, the value and the range).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The axles are not a vehicle (count, order, balance).
    #[error(transparent)]
    Axles(#[from] AxleError),
}

impl ChassisError {
    /// The top-level field the error is about, when there is one (a dotted `table.key` for a
    /// nested table); `None` for an error about the `[[axle]]` tables (see
    /// [`AxleError::axle_field`]).
    pub fn field(&self) -> Option<&'static str> {
        match self {
            Self::Param(e) => Some(e.field()),
            Self::Axles(_) => None,
        }
    }
}

/// The two-axle geometry of a chassis: `(m_u, a, b, [k_f, k_r], [c_f, c_r])`.
type TwoAxle = (f64, f64, f64, [f64; 2], [f64; 2]);

/// The two-axle keys validated (all present), or the `[[axle]]` tables (the keys absent).
fn layout(p: &VehicleParams, m_s: f64, g: f64) -> Result<(TwoAxle, Vec<Axle>), ChassisError> {
    let keys = [
        p.unsprung_mass_kg,
        p.cg_to_front_axle_m,
        p.cg_to_rear_axle_m,
        p.spring_front_n_per_m,
        p.spring_rear_n_per_m,
        p.damper_front_n_s_per_m,
        p.damper_rear_n_s_per_m,
    ];
    if !p.axles.is_empty() {
        if keys.iter().any(Option::is_some) {
            return Err(AxleError::Layout(
                "a vehicle file gives either [[axle]] tables or the two-axle keys \
                 (unsprung_mass_kg, cg_to_front_axle_m, cg_to_rear_axle_m, spring_*, damper_*), \
                 not both",
            )
            .into());
        }
        let mut axles = axles::validate(&p.axles, m_s, g)?;
        let (first, last) = (axles[0], axles[axles.len() - 1]);
        if axles.len() == 2 && first.unsprung_mass_kg.to_bits() != last.unsprung_mass_kg.to_bits() {
            return Err(AxleError::UnequalUnsprung {
                front_kg: first.unsprung_mass_kg,
                rear_kg: last.unsprung_mass_kg,
            }
            .into());
        }
        let two = (
            first.unsprung_mass_kg,
            first.position_m,
            -last.position_m,
            [first.spring_n_per_m, last.spring_n_per_m],
            [first.damper_n_s_per_m, last.damper_n_s_per_m],
        );
        if !(two.1 > 0.0 && two.2 > 0.0) {
            return Err(AxleError::Layout(
                "the sprung CG must lie between the first and the last axle (the first \
                 position_m > 0, the last < 0)",
            )
            .into());
        }
        if axles.len() == 2 {
            // Two axles: the preloads of V-6.3, as for the front/rear keys, so that every
            // model of the vehicle carries the same ones (the balance check makes them agree
            // with the file's static loads to within a newton).
            let l = two.1 + two.2;
            axles[0].preload_n = m_s * g * two.2 / (2.0 * l);
            axles[1].preload_n = m_s * g * two.1 / (2.0 * l);
        }
        let kt0 = p.tire_stiffness_n_per_m;
        axles::set_design_travel(&mut axles, kt0);
        return Ok((two, axles));
    }
    let [
        Some(m_u),
        Some(a),
        Some(b),
        Some(kf),
        Some(kr),
        Some(cf),
        Some(cr),
    ] = keys
    else {
        return Err(AxleError::Layout(
            "a two-axle vehicle file needs all of unsprung_mass_kg, cg_to_front_axle_m, \
             cg_to_rear_axle_m, spring_front_n_per_m, spring_rear_n_per_m, \
             damper_front_n_s_per_m and damper_rear_n_s_per_m (or [[axle]] tables)",
        )
        .into());
    };
    let pos = |field, v, range, max: f64| check(field, v, range, |x| x > 0.0 && x <= max);
    let nonneg = |field, v, range, max: f64| check(field, v, range, |x| (0.0..=max).contains(&x));
    let m_u = pos("unsprung_mass_kg", m_u, "(0, 1e4] kg", 1e4)?;
    let a = pos("cg_to_front_axle_m", a, "(0, 10] m", 10.0)?;
    let b = pos("cg_to_rear_axle_m", b, "(0, 10] m", 10.0)?;
    let kf = pos("spring_front_n_per_m", kf, "(0, 1e7] N/m", 1e7)?;
    let kr = pos("spring_rear_n_per_m", kr, "(0, 1e7] N/m", 1e7)?;
    let cf = nonneg("damper_front_n_s_per_m", cf, "[0, 1e6] N s/m", 1e6)?;
    let cr = nonneg("damper_rear_n_s_per_m", cr, "[0, 1e6] N s/m", 1e6)?;
    // V-6.3: the static sprung corner loads m_s g b/(2L), m_s g a/(2L).
    let l = a + b;
    let axle = |x: f64, arm: f64, k: f64, c: f64| {
        let preload = m_s * g * arm / (2.0 * l);
        Axle {
            position_m: x,
            spring_n_per_m: k,
            damper_n_s_per_m: c,
            unsprung_mass_kg: m_u,
            static_load_n: 2.0 * (preload + m_u * g),
            preload_n: preload,
            design_travel_m: 0.0,
        }
    };
    let axles = vec![axle(a, b, kf, cf), axle(-b, a, kr, cr)];
    Ok(((m_u, a, b, [kf, kr], [cf, cr]), axles))
}

impl TryFrom<VehicleParams> for Chassis {
    type Error = ChassisError;

    fn try_from(p: VehicleParams) -> Result<Self, ChassisError> {
        let pos = |field, v, range, max: f64| check(field, v, range, |x| x > 0.0 && x <= max);
        let nonneg =
            |field, v, range, max: f64| check(field, v, range, |x| (0.0..=max).contains(&x));
        let m_s = pos("sprung_mass_kg", p.sprung_mass_kg, "(0, 1e5] kg", 1e5)?;
        let jx = pos(
            "roll_inertia_kg_m2",
            p.roll_inertia_kg_m2,
            "(0, 1e6] kg m^2",
            1e6,
        )?;
        let jy = pos(
            "pitch_inertia_kg_m2",
            p.pitch_inertia_kg_m2,
            "(0, 1e6] kg m^2",
            1e6,
        )?;
        let jz = pos(
            "yaw_inertia_kg_m2",
            p.yaw_inertia_kg_m2,
            "(0, 1e6] kg m^2",
            1e6,
        )?;
        let track = pos("track_m", p.track_m, "(0, 5] m", 5.0)?;
        let h_cg = pos("cg_height_m", p.cg_height_m, "(0, 5] m", 5.0)?;
        let rho = nonneg(
            "air_density_kg_per_m3",
            p.air_density_kg_per_m3,
            "[0, 10] kg/m^3",
            10.0,
        )?;
        let area = nonneg("frontal_area_m2", p.frontal_area_m2, "[0, 20] m^2", 20.0)?;
        let cd = nonneg("drag_coefficient", p.drag_coefficient, "[0, 5]", 5.0)?;
        let kt0 = pos(
            "tire_stiffness_n_per_m",
            p.tire_stiffness_n_per_m,
            "(0, 1e9] N/m",
            1e9,
        )?;
        let p0 = pos(
            "tire_reference_pressure_kpa",
            p.tire_reference_pressure_kpa,
            "(0, 2000] kPa",
            2000.0,
        )?;
        let i_w = pos(
            "wheel_inertia_kg_m2",
            p.wheel_inertia_kg_m2,
            "(0, 100] kg m^2",
            100.0,
        )?;
        let g = pos(
            "gravity_m_per_s2",
            p.gravity_m_per_s2,
            "(0, 100] m/s^2",
            100.0,
        )?;
        let s_max = pos("failure_slip", p.failure_slip, "(0, 0.9]", tire::MAX_SLIP)?;
        let cc = &p.cruise_control;
        let kp = nonneg(
            "cruise_control.kp_nm_per_m_per_s",
            cc.kp_nm_per_m_per_s,
            "[0, 1e6] N m s/m",
            1e6,
        )?;
        let ki = nonneg(
            "cruise_control.ki_nm_per_m",
            cc.ki_nm_per_m,
            "[0, 1e6] N m/m",
            1e6,
        )?;
        let t_max = pos(
            "cruise_control.max_torque_nm",
            cc.max_torque_nm,
            "(0, 1e6] N m",
            1e6,
        )?;
        let lat = &p.lateral;
        let c_alpha = nonneg(
            "lateral.cornering_stiffness_n_per_rad",
            lat.cornering_stiffness_n_per_rad,
            "[0, 1e7] N/rad",
            1e7,
        )?;
        let v_alpha = pos(
            "lateral.speed_floor_m_per_s",
            lat.speed_floor_m_per_s,
            "(0, 100] m/s",
            100.0,
        )?;
        let ((m_u, a, b, k, c), axles) = layout(&p, m_s, g)?;
        let unsprung: f64 = axles.iter().map(|x| 2.0 * x.unsprung_mass_kg).sum();
        let hitch_height = p
            .hitch_height_m
            .map(|h| pos("hitch_height_m", h, "(0, 5] m", 5.0))
            .transpose()?;
        Ok(Self {
            m_s,
            m_u,
            // m_s + 4 m_u for two axles, summed in that form.
            m_t: if axles.len() == 2 {
                m_s + 4.0 * m_u
            } else {
                m_s + unsprung
            },
            j: [jx, jy, jz],
            a,
            b,
            track,
            h_cg,
            k,
            c,
            drag_factor: 0.5 * rho * cd * area,
            kt0,
            p0: p0 * 1e3,
            i_w,
            g,
            s_max,
            kp,
            ki,
            t_max,
            c_alpha,
            v_alpha,
            hitch_height,
            axles,
            params: p,
        })
    }
}

/// One run's settings (a scenario with one torque split): speeds, slope, pressure, step.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RunParams {
    /// Torque delivered to the rear axle, `100 λ` [%], in [0, 100] (0 = FWD, 100 = RWD).
    pub split_rear_pct: f64,
    /// Cruise-control set speed `V_set` \[km/h\], in [0, 200].
    pub target_speed_kmh: f64,
    /// Initial speed `V_0` \[km/h\], in [0, 200] (V-13: `V_set − 5`).
    pub initial_speed_kmh: f64,
    /// Terrain grade `tan α` [-], in [-1, 1] (0.10 = 10 % incline, uphill in +X).
    pub grade: f64,
    /// Tire inflation pressure `p_i` \[kPa\], in (0, 2000].
    pub inflation_kpa: f64,
    /// Integration step `dt` \[s\], in (0, 0.1] (V-12.1: 0.002 for the shipped scenarios).
    pub dt_s: f64,
    /// End time `t_end` \[s\], in (0, 1e5] (V-12.3: 40).
    pub t_end_s: f64,
}

/// The validated run settings in SI units. Built with `RunConfig::try_from(params)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunConfig {
    /// Rear-axle share of the total drive torque `λ` [-], in [0, 1].
    pub split_rear: f64,
    /// Set speed `V_set` \[m/s\].
    pub target_speed: f64,
    /// Initial speed `V_0` \[m/s\].
    pub initial_speed: f64,
    /// Slope angle `α = atan(grade)` \[rad\].
    pub slope_rad: f64,
    /// Inflation pressure `p_i` \[Pa\].
    pub inflation_pa: f64,
    /// Integration step `dt` \[s\].
    pub dt: f64,
    /// End time `t_end` \[s\].
    pub t_end: f64,
}

impl TryFrom<RunParams> for RunConfig {
    type Error = ParamError;

    fn try_from(p: RunParams) -> Result<Self, ParamError> {
        let split = check("split_rear_pct", p.split_rear_pct, "[0, 100] %", |v| {
            (0.0..=100.0).contains(&v)
        })?;
        let v_set = check(
            "target_speed_kmh",
            p.target_speed_kmh,
            "[0, 200] km/h",
            |v| (0.0..=200.0).contains(&v),
        )?;
        let v0 = check(
            "initial_speed_kmh",
            p.initial_speed_kmh,
            "[0, 200] km/h",
            |v| (0.0..=200.0).contains(&v),
        )?;
        let grade = check("grade", p.grade, "[-1, 1]", |v| (-1.0..=1.0).contains(&v))?;
        let pi = check("inflation_kpa", p.inflation_kpa, "(0, 2000] kPa", |v| {
            v > 0.0 && v <= 2000.0
        })?;
        let dt = check("dt_s", p.dt_s, "(0, 0.1] s", |v| v > 0.0 && v <= 0.1)?;
        let t_end = check("t_end_s", p.t_end_s, "(0, 1e5] s", |v| v > 0.0 && v <= 1e5)?;
        // A step longer than the run is a contradictory setting, not a one-step run.
        let dt = check(
            "dt_s",
            dt,
            "(0, t_end_s] s: a step no longer than the run",
            |v| v <= t_end,
        )?;
        Ok(Self {
            split_rear: split / 100.0,
            target_speed: v_set / 3.6,
            initial_speed: v0 / 3.6,
            slope_rad: grade.atan(),
            inflation_pa: pi * 1e3,
            dt,
            t_end,
        })
    }
}
