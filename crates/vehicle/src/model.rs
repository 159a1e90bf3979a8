//! The 14-DOF vehicle: forces, moments and the state derivative (V-5 to V-7, V-10).

use nalgebra::{Matrix3, Vector3};
use terrain::PassHistory;
use tire::Contact;

use crate::control::{PiSpeedController, TorqueSplit};
use crate::error::{ParamError, VehicleError};
use crate::kinematics::{dcm, euler_rates};
use crate::load::{LoadProblem, MIN_LOAD_N, WheelHint, kinematic_slip};
use crate::params::{Chassis, RunConfig};
use crate::rut::RutMap;
use crate::state::{self as ix, State, WHEEL_NAMES};

/// What one wheel does at one right-hand-side evaluation (forces on the wheel, V-6.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelState {
    /// Whether the wheel carries at least 10 N (V-6.5).
    pub in_contact: bool,
    /// Terrain-normal load `F_z` \[N\].
    pub load_n: f64,
    /// Drawbar pull `F_x` \[N\] along the contact frame's `x_K`, positive forward.
    pub drawbar_pull_n: f64,
    /// Lateral force `F_y` \[N\] along `y_K` (stabiliser of V-6.5).
    pub lateral_force_n: f64,
    /// Soil torque `T_s` \[N m\], positive resisting forward rotation.
    pub soil_torque_nm: f64,
    /// Drive torque `T_d` \[N m\] from the driveline.
    pub drive_torque_nm: f64,
    /// Sinkage `z0` \[m\] below the surface the wheel rolls on.
    pub sinkage_m: f64,
    /// Rolling radius `R_l` \[m\].
    pub rolling_radius_m: f64,
    /// Kinematic slip `s` [-] (eq 4, unclamped).
    pub slip: f64,
    /// Whether the slip passed to the tire model was clamped to [−0.8, 0.9].
    pub slip_clamped: bool,
    /// Slip angle `α` \[rad\] (regularised, V-5.3).
    pub slip_angle_rad: f64,
    /// Contact-frame longitudinal speed of the wheel centre `V_x` \[m/s\].
    pub vx_m_per_s: f64,
    /// Along-slope position of the wheel centre `X_w` \[m\].
    pub x_m: f64,
    /// Terrain-normal position of the wheel centre `Z_w` \[m\] (positive deeper).
    pub z_m: f64,
    /// Depth of the surface the wheel rolls on `Z_surf` \[m\] (0 = virgin, rut depth for rear).
    pub surface_depth_m: f64,
    /// Overlap `Δ` \[m\] of the undeformed wheel with that surface (V-5.4).
    pub overlap_m: f64,
    /// Soil history the wheel was given (virgin for front wheels, V-8).
    pub history: PassHistory,
    /// Wheel spin `ω` \[rad/s\].
    pub omega_rad_per_s: f64,
    /// Warm start for the next solve.
    pub hint: WheelHint,
}

/// Everything one right-hand-side evaluation computes besides the derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Per-wheel quantities, FL, FR, RL, RR.
    pub wheels: [WheelState; 4],
    /// Total drive torque `T_tot` \[N m\] (V-9).
    pub torque_total_nm: f64,
    /// Aerodynamic drag `D` \[N\] (positive resisting forward motion).
    pub drag_n: f64,
}

impl Evaluation {
    /// Driveline power `Σ T_d,i ω_i` \[W\] (V-12.5).
    pub fn drive_power_w(&self) -> f64 {
        self.wheels
            .iter()
            .map(|w| w.drive_torque_nm * w.omega_rad_per_s)
            .sum()
    }

    /// Soil power `Σ T_s,i ω_i` \[W\] (V-12.5).
    pub fn soil_power_w(&self) -> f64 {
        self.wheels
            .iter()
            .map(|w| w.soil_torque_nm * w.omega_rad_per_s)
            .sum()
    }
}

/// The 14-DOF vehicle on one [`Contact`] per wheel (a tire bound to the soil under it; the
/// same tire radius on all four). It sees tires and soils only through that trait.
///
/// Wheel order FL, FR, RL, RR; body frame SAE (x forward, y right, z down); the earth frame
/// is aligned with the terrain plane, `X` uphill, `Z` into the ground (V-1.1).
#[derive(Debug, Clone)]
pub struct Vehicle<'a> {
    pub(crate) chassis: Chassis,
    pub(crate) run: RunConfig,
    pub(crate) contacts: [&'a dyn Contact; 4],
    pub(crate) split: TorqueSplit,
    pub(crate) pi: PiSpeedController,
    pub(crate) target_speed: f64,
    /// Tire stiffness `k_t(p)` \[N/m\].
    pub(crate) kt: f64,
    /// `R_u` \[m\].
    pub(crate) r_u: f64,
    /// `e = h_cg − R_u` \[m\].
    pub(crate) e: f64,
    /// Design positions `A_i` \[m\], body frame.
    pub(crate) attach: [Vector3<f64>; 4],
    /// Preloads `F0_i` \[N\].
    pub(crate) preload: [f64; 4],
    /// `(k_i, c_i)` per wheel.
    pub(crate) spring: [(f64, f64); 4],
    /// Gravity in E \[m/s²\].
    pub(crate) g_e: Vector3<f64>,
    /// Upper end of the load bracket `5 m_t g` \[N\].
    pub(crate) f_hi: f64,
}

impl<'a> Vehicle<'a> {
    /// A vehicle with `chassis` whose wheels (FL, FR, RL, RR) roll on `contacts`: one tire
    /// bound to the soil under each wheel, usually the same contact four times, on a soil
    /// wrapped in `terrain::MultiPass` so that the rear wheels' history matters. A tabulated
    /// contact serves as well as a direct one. For the run `run`.
    ///
    /// Errors when the four tires differ in radius (the chassis geometry has one `R_u`) or
    /// the sprung CG is not above the wheel centres (`h_cg ≤ R_u`).
    pub fn new(
        chassis: Chassis,
        run: RunConfig,
        contacts: [&'a dyn Contact; 4],
    ) -> Result<Self, ParamError> {
        if chassis.axle_count() != 2 {
            return Err(ParamError::OutOfRange {
                field: "axle",
                value: chassis.axle_count() as f64,
                range: "2 axles: the time simulation models two-axle vehicles (the steady \
                        state takes any number)",
            });
        }
        let r_u = contacts[0].radius_m();
        if let Some(other) = contacts
            .iter()
            .map(|c| c.radius_m())
            .find(|&r| r.to_bits() != r_u.to_bits())
        {
            return Err(ParamError::OutOfRange {
                field: "tire radius_m",
                value: other,
                range: "the same undeformed radius on all four wheels",
            });
        }
        let e = chassis.cg_above(r_u)?;
        let split = TorqueSplit::from_rear_pct(run.split_rear * 100.0)?;
        let (a, b, hb) = (chassis.a, chassis.b, 0.5 * chassis.track);
        let attach = [
            Vector3::new(a, -hb, e),
            Vector3::new(a, hb, e),
            Vector3::new(-b, -hb, e),
            Vector3::new(-b, hb, e),
        ];
        let (pf, pr) = (chassis.preload_n(true), chassis.preload_n(false));
        let sf = (chassis.k[0], chassis.c[0]);
        let sr = (chassis.k[1], chassis.c[1]);
        Ok(Self {
            kt: chassis.tire_stiffness_n_per_m(run.inflation_pa),
            r_u,
            e,
            attach,
            preload: [pf, pf, pr, pr],
            spring: [sf, sf, sr, sr],
            g_e: chassis.gravity_on_slope(run.slope_rad),
            f_hi: 5.0 * chassis.m_t * chassis.g,
            pi: chassis.speed_controller(),
            target_speed: run.target_speed,
            split,
            chassis,
            run,
            contacts,
        })
    }

    /// The chassis.
    pub fn chassis(&self) -> &Chassis {
        &self.chassis
    }

    /// The run settings.
    pub fn run_config(&self) -> &RunConfig {
        &self.run
    }

    /// The torque split.
    pub fn split(&self) -> TorqueSplit {
        self.split
    }

    /// Tire vertical stiffness `k_t(p)` \[N/m\] at the run's inflation pressure.
    pub fn tire_stiffness_n_per_m(&self) -> f64 {
        self.kt
    }

    /// Distance from the sprung CG down to the wheel centres `e = h_cg − R_u` \[m\].
    pub fn cg_above_wheel_centres_m(&self) -> f64 {
        self.e
    }

    /// Current set speed `V_set` \[m/s\].
    pub fn target_speed(&self) -> f64 {
        self.target_speed
    }

    /// Changes the set speed `V_set` \[m/s\] (e.g. a speed step for a test).
    pub fn set_target_speed(&mut self, v_m_per_s: f64) {
        self.target_speed = v_m_per_s;
    }

    /// State derivative `ẏ` at `(t, y)` into `dy`, with the rut maps `ruts` (left, right)
    /// and the per-wheel warm starts `hints`. Returns the per-wheel forces. No heap.
    ///
    /// Errors when a wheel's load solve fails ([`VehicleError::Contact`]).
    pub fn evaluate(
        &self,
        t: f64,
        y: &State,
        ruts: &[RutMap; 2],
        hints: &[WheelHint; 4],
        dy: &mut State,
    ) -> Result<Evaluation, VehicleError> {
        let ch = &self.chassis;
        let body = Body::of(y.as_slice(), self.g_e);

        // V-9: PI controller, V-6.4: driveline.
        let err = self.target_speed - y[ix::U];
        let (t_tot, i_rate) = self.pi.command(err, y[ix::INTEGRAL]);
        let t_d = self.split.wheel_torques(t_tot);

        let mut wheels = [idle_wheel(self.r_u); 4];
        let mut f_tire_b = [Vector3::<f64>::zeros(); 4];
        let mut fs = [0.0; 4];
        let common = WheelCommon::of(ch, self.kt, self.f_hi, self.r_u);
        for i in 0..4 {
            let spec = WheelSpec {
                contact: self.contacts[i],
                attach: self.attach[i],
                preload: self.preload[i],
                design_travel: 0.0,
                spring: self.spring[i],
                name: WHEEL_NAMES[i],
            };
            let dofs = (y[ix::SIGMA + i], y[ix::SIGMA_DOT + i], y[ix::OMEGA + i]);
            // V-8: front wheels on virgin soil, rear wheels in the rut of the same side.
            let surface = |x: f64| {
                if i < 2 {
                    (PassHistory::VIRGIN, 0.0)
                } else {
                    ruts[i - 2].behind(x, 1)
                }
            };
            (wheels[i], f_tire_b[i], fs[i]) =
                wheel_forces(&common, &body, &spec, dofs, t_d[i], &hints[i], surface, t)?;
        }

        // V-6.2: drag at the CG.
        let u = y[ix::U];
        let drag = ch.drag_factor * u * u.abs();
        let m_u = [ch.m_u; 4];
        let sums = BodySums::of(&body, self.e, &wheels, &f_tire_b, &fs, &self.attach, &m_u);
        let rates = body_rates(ch, &body, y.as_slice(), &sums, drag, dy.as_mut_slice());

        // V-7.2: unsprung masses relative to the body; V-7.3: wheel spin.
        for i in 0..4 {
            let (sigma_dot, omega_dot) = unsprung_rates(
                &body,
                &rates,
                self.e,
                self.attach[i],
                fs[i],
                f_tire_b[i],
                m_u[i],
                &wheels[i],
                ch.i_w,
            );
            dy[ix::SIGMA + i] = y[ix::SIGMA_DOT + i];
            dy[ix::SIGMA_DOT + i] = sigma_dot;
            dy[ix::OMEGA + i] = omega_dot;
        }
        // V-7.4: PI integrator with anti-windup.
        dy[ix::INTEGRAL] = i_rate;
        Ok(Evaluation {
            wheels,
            torque_total_nm: t_tot,
            drag_n: drag,
        })
    }
}

/// A wheel with no contact, as every evaluation starts it.
pub(crate) fn idle_wheel(r_u: f64) -> WheelState {
    WheelState {
        in_contact: false,
        load_n: 0.0,
        drawbar_pull_n: 0.0,
        lateral_force_n: 0.0,
        soil_torque_nm: 0.0,
        drive_torque_nm: 0.0,
        sinkage_m: 0.0,
        rolling_radius_m: r_u,
        slip: 0.0,
        slip_clamped: false,
        slip_angle_rad: 0.0,
        vx_m_per_s: 0.0,
        x_m: 0.0,
        z_m: 0.0,
        surface_depth_m: 0.0,
        overlap_m: 0.0,
        history: PassHistory::VIRGIN,
        omega_rad_per_s: 0.0,
        hint: WheelHint::NONE,
    }
}

/// The body's pose and motion at one evaluation: the rotation from E to B, its transpose,
/// position, body-frame velocity and rates, gravity in B and the contact frame (V-1.1).
pub(crate) struct Body {
    pub(crate) c: Matrix3<f64>,
    pub(crate) ct: Matrix3<f64>,
    pub(crate) pos: Vector3<f64>,
    pub(crate) vel: Vector3<f64>,
    pub(crate) om: Vector3<f64>,
    pub(crate) g_b: Vector3<f64>,
    pub(crate) x_k: Vector3<f64>,
    pub(crate) y_k: Vector3<f64>,
    pub(crate) z_k: Vector3<f64>,
}

impl Body {
    /// From the first 12 entries of a state (the body's, in the order of [`crate::state`])
    /// and gravity in E `g_e` \[m/s²\].
    pub(crate) fn of(y: &[f64], g_e: Vector3<f64>) -> Self {
        let c = dcm(y[ix::PSI], y[ix::THETA], y[ix::PHI]);
        // V-1.1: contact frame, heading projected onto the terrain plane (δ = 0).
        let (sps, cps) = y[ix::PSI].sin_cos();
        Self {
            c,
            ct: c.transpose(),
            pos: Vector3::new(y[ix::X], y[ix::Y], y[ix::Z]),
            vel: Vector3::new(y[ix::U], y[ix::V], y[ix::W]),
            om: Vector3::new(y[ix::P], y[ix::Q], y[ix::R]),
            g_b: c * g_e,
            x_k: Vector3::new(cps, sps, 0.0),
            y_k: Vector3::new(-sps, cps, 0.0),
            z_k: Vector3::new(0.0, 0.0, 1.0),
        }
    }
}

/// What every wheel's force evaluation shares: `k_t` \[N/m\], the load bracket's upper end
/// \[N\], `R_u` \[m\], the stabiliser's `C_α` [N/rad] and `V_α` \[m/s\].
pub(crate) struct WheelCommon {
    pub(crate) kt: f64,
    pub(crate) f_hi: f64,
    pub(crate) r_u: f64,
    pub(crate) c_alpha: f64,
    pub(crate) v_alpha: f64,
}

impl WheelCommon {
    /// For `chassis` with tire stiffness `kt`, load bracket end `f_hi` and radius `r_u`.
    pub(crate) fn of(chassis: &Chassis, kt: f64, f_hi: f64, r_u: f64) -> Self {
        Self {
            kt,
            f_hi,
            r_u,
            c_alpha: chassis.c_alpha,
            v_alpha: chassis.v_alpha,
        }
    }
}

/// One wheel: its contact, design position `A_i` in B \[m\], preload \[N\], the travel at
/// which the spring carries it \[m\] (0 but for vehicles of three or more axles), `(k, c)`
/// and name.
pub(crate) struct WheelSpec<'c> {
    pub(crate) contact: &'c dyn Contact,
    pub(crate) attach: Vector3<f64>,
    pub(crate) preload: f64,
    pub(crate) design_travel: f64,
    pub(crate) spring: (f64, f64),
    pub(crate) name: &'static str,
}

/// One wheel's forces (V-5.2 to V-6.5) at suspension extension, rate and spin `dofs`, drive
/// torque `t_d` \[N m\] and warm start `hint`; `surface(X_w)` gives the soil history and the
/// depth of the surface under the wheel centre at `X_w`. Returns the wheel, the tire force in
/// B and the suspension force on the unsprung mass along `+z_B`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn wheel_forces(
    common: &WheelCommon,
    body: &Body,
    spec: &WheelSpec<'_>,
    (sigma, sigma_dot, omega): (f64, f64, f64),
    t_d: f64,
    hint: &WheelHint,
    surface: impl FnOnce(f64) -> (PassHistory, f64),
    t: f64,
) -> Result<(WheelState, Vector3<f64>, f64), VehicleError> {
    let a_i = spec.attach;
    // V-5.2: wheel-centre position and velocity.
    let r_w = Vector3::new(a_i.x, a_i.y, a_i.z + sigma);
    let p_w = body.pos + body.ct * r_w;
    let v_wb = body.vel + body.om.cross(&r_w) + Vector3::new(0.0, 0.0, sigma_dot);
    let v_we = body.ct * v_wb;
    let vx = v_we.dot(&body.x_k);
    let vy = v_we.dot(&body.y_k);
    let (history, z_surf) = surface(p_w.x);
    // V-5.4: overlap of the undeformed wheel with its surface.
    let overlap = p_w.z + common.r_u - z_surf;
    // V-5.3: regularised slip angle.
    let alpha = vy.atan2(vx.abs().max(common.v_alpha));
    let mut w = idle_wheel(common.r_u);
    w.vx_m_per_s = vx;
    w.x_m = p_w.x;
    w.z_m = p_w.z;
    w.surface_depth_m = z_surf;
    w.overlap_m = overlap;
    w.history = history;
    w.omega_rad_per_s = omega;
    w.drive_torque_nm = t_d;
    w.slip_angle_rad = alpha;
    w.hint = *hint;
    w.slip = kinematic_slip(vx, omega, spec.contact.rolling_radius_m(0.0));
    if overlap > 0.0 {
        let problem = LoadProblem {
            contact: spec.contact,
            history,
            overlap_m: overlap,
            vx,
            omega,
            kt: common.kt,
            f_hi: common.f_hi,
        };
        let sol = problem
            .solve(hint)
            .map_err(|source| VehicleError::Contact {
                wheel: spec.name,
                t_s: t,
                source,
            })?;
        if let Some(s) = sol.filter(|s| s.load_n >= MIN_LOAD_N) {
            w.in_contact = true;
            w.load_n = s.load_n;
            w.drawbar_pull_n = s.contact.drawbar_pull_n;
            w.soil_torque_nm = s.contact.torque_nm;
            w.sinkage_m = s.contact.sinkage_m;
            w.rolling_radius_m = s.contact.rolling_radius_m;
            w.slip = s.slip_raw;
            w.slip_clamped = s.clamped;
            // V-6.5: stabiliser in place of a lateral tire model.
            w.lateral_force_n = -common.c_alpha * alpha;
            w.hint = WheelHint {
                load_n: s.load_n,
                slope_m_per_n: s.slope_m_per_n,
                tire: Some(s.contact.warm_start()),
            };
        }
    }
    // V-6.5: tire force in the contact frame, to B.
    let f_e = body.x_k * w.drawbar_pull_n + body.y_k * w.lateral_force_n - body.z_k * w.load_n;
    let f_tire_b = body.c * f_e;
    // V-6.3: suspension force on the unsprung mass along +z_B.
    let (k, damp) = spec.spring;
    // `σ − 0` is `σ` exactly, so a two-axle wheel computes what it always has.
    let fs = spec.preload - k * (sigma - spec.design_travel) - damp * sigma_dot;
    Ok((w, f_tire_b, fs))
}

/// The sums over the wheels of the body's equations (V-7.1): tire forces in B, moments
/// about the CG, suspension forces.
pub(crate) struct BodySums {
    pub(crate) sum_f: Vector3<f64>,
    pub(crate) m: Vector3<f64>,
    pub(crate) sum_fs: f64,
}

impl BodySums {
    /// Over the wheels in order (`e = h_cg − R_u` \[m\], unsprung mass per wheel `m_u`).
    pub(crate) fn of(
        body: &Body,
        e: f64,
        wheels: &[WheelState],
        f_tire_b: &[Vector3<f64>],
        fs: &[f64],
        attach: &[Vector3<f64>],
        m_u: &[f64],
    ) -> Self {
        let g_b = body.g_b;
        let mut sum_f = Vector3::<f64>::zeros();
        let mut m = Vector3::<f64>::zeros();
        for i in 0..wheels.len() {
            sum_f += f_tire_b[i];
            let a_i = attach[i];
            let hx = f_tire_b[i].x + m_u[i] * g_b.x;
            let hy = f_tire_b[i].y + m_u[i] * g_b.y;
            let w = &wheels[i];
            m.x += -e * hy - w.rolling_radius_m * w.lateral_force_n - a_i.y * fs[i];
            m.y += e * hx + a_i.x * fs[i] + w.drive_torque_nm;
            m.z += a_i.x * hy - a_i.y * hx;
        }
        Self {
            sum_f,
            m,
            sum_fs: fs.iter().sum(),
        }
    }
}

/// The body's angular accelerations and the CG's vertical acceleration, for the unsprung
/// masses' equations.
pub(crate) struct BodyRates {
    pub(crate) a_cg_z: f64,
    pub(crate) p_dot: f64,
    pub(crate) q_dot: f64,
}

/// V-7.1 and V-5.1: the body's 12 derivatives into `dy[..12]` from the sums and drag `D`
/// \[N\].
pub(crate) fn body_rates(
    ch: &Chassis,
    body: &Body,
    y: &[f64],
    sums: &BodySums,
    drag: f64,
    dy: &mut [f64],
) -> BodyRates {
    let (m_s, m_t) = (ch.m_s, ch.m_t);
    let (sum_f, m, g_b, om) = (sums.sum_f, sums.m, body.g_b, body.om);
    let (uu, vv, ww) = (y[ix::U], y[ix::V], y[ix::W]);
    let (p, q, r) = (om.x, om.y, om.z);
    let u_dot = (sum_f.x + m_t * g_b.x - drag) / m_t - ww * q + vv * r;
    let v_dot = (sum_f.y + m_t * g_b.y) / m_t - uu * r + ww * p;
    let a_cg_z = (-sums.sum_fs + m_s * g_b.z) / m_s; // = ẇ + v p − u q
    let w_dot = a_cg_z - vv * p + uu * q;
    let [jx, jy, jz] = ch.j;
    let p_dot = (m.x - (jz - jy) * q * r) / jx;
    let q_dot = (m.y - (jx - jz) * r * p) / jy;
    let r_dot = (m.z - (jy - jx) * p * q) / jz;

    // V-5.1: kinematics.
    let pos_dot = body.ct * body.vel;
    let (psi_dot, theta_dot, phi_dot) = euler_rates(y[ix::THETA], y[ix::PHI], &om);
    dy[ix::X] = pos_dot.x;
    dy[ix::Y] = pos_dot.y;
    dy[ix::Z] = pos_dot.z;
    dy[ix::PSI] = psi_dot;
    dy[ix::THETA] = theta_dot;
    dy[ix::PHI] = phi_dot;
    dy[ix::U] = u_dot;
    dy[ix::V] = v_dot;
    dy[ix::W] = w_dot;
    dy[ix::P] = p_dot;
    dy[ix::Q] = q_dot;
    dy[ix::R] = r_dot;
    BodyRates {
        a_cg_z,
        p_dot,
        q_dot,
    }
}

/// V-7.2 and V-7.3: one wheel's suspension acceleration `σ̈` \[m/s²\] and spin acceleration
/// `ω̇` \[rad/s²\] (wheel inertia `i_w` [kg m²]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn unsprung_rates(
    body: &Body,
    rates: &BodyRates,
    e: f64,
    a_i: Vector3<f64>,
    fs: f64,
    f_tire_b: Vector3<f64>,
    m_u: f64,
    w: &WheelState,
    i_w: f64,
) -> (f64, f64) {
    let (p, q, r) = (body.om.x, body.om.y, body.om.z);
    let om2 = body.om.norm_squared();
    let a_az = rates.a_cg_z
        + (rates.p_dot * a_i.y - rates.q_dot * a_i.x)
        + r * (p * a_i.x + q * a_i.y + r * e)
        - e * om2;
    (
        (fs + f_tire_b.z + m_u * body.g_b.z) / m_u - a_az,
        (w.drive_torque_nm - w.soil_torque_nm) / i_w,
    )
}
