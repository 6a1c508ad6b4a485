//! The nonlinear 12-state model ẋ = f(x, u) — Eqs. (2.15)–(2.20).
//!
//! States (Eq. 2.21), body axes: x = (u v w p q r Φ Θ Ψ xg yg zg) [m/s, rad/s, rad, m];
//! inputs (Eq. 2.19): u = (δT η ξ ζ) [-, rad]. The body x axis lies ι
//! (`mass.axes_angle_deg`) above the zero-lift line; the aircraft's angle of attack is counted
//! from the zero-lift line (Eq. 3.5), α = atan(w/u) − ι, so the body axes are those in which
//! the inertia is given and the analytical models' αTr is the same angle.
//!
//! Aerodynamics: coefficient models built from the derivatives of one
//! [`crate::analysis::Analysis`] (the reference condition), in the experimental (stability)
//! axes at the current α and rotated into body axes with α + ι as in Eqs. (2.15)–(2.16):
//! - CL = CLα α + CLη η + CLq q lµ/V + CLα̇ α̇ lµ/V + CLV (V − V0),
//! - CD = CD(CLα α + CLη ηTr) of the drag polar with wave drag at the reference Mach number,
//!   + CDV (V − V0) (+ a linear term when CDα is given instead of estimated),
//! - Cm = Cm0 + Cmα α + Cmη η + Cmq q lµ/V + Cmα̇ α̇ lµ/V + CmV (V − V0),
//! - CY, Cl, Cn linear in β, p s/V, r s/V, ξ, ζ with the rates in stability axes
//!   (lecture normalisation: half span s, Cl = L/(q̄ S s)).
//!
//! The α̇ terms make f implicit in α̇; as the forces are linear in α̇ the equations are solved
//! for it exactly (two evaluations, no iteration). Lift is linear (no stall); the trim solver
//! reports CL beyond (CLWF)max instead. Thrust F = δT Fmax(ρ, V) (Eqs. 4.13–4.16) at the angle σ
//! above the zero-lift line with the lever arm rT (Eqs. 2.11–2.12). Density from the ISA at the
//! altitude −zg (clamped to the supported range; [`Model::altitude_ok`] tells when it was left),
//! or the file's fixed `flight.density`. Flat, non-rotating earth, g = g0.
//!
//! With these choices the Jacobian at a symmetric trim point is the analytical model of
//! Eqs. (4.12)/(4.17) and (4.50) (see [`crate::sim::linearize`]), up to what the lecture's
//! linearisation itself neglects (the thrust's lift component in CLTr = 2mg cos γ0/(ρV²S),
//! Eq. 4.1).

use crate::aircraft::{Aircraft, InertiaAxes, InertiaForm};
use crate::analysis::Analysis;
use crate::physics::atmosphere::{self, ALTITUDE_RANGE, G0};
use crate::physics::dynamics::LateralInertia;
use crate::physics::lateral::LateralDerivatives;
use crate::physics::swept_wing::DragPolar;

/// Number of states and inputs.
pub const N_STATES: usize = 12;
pub const N_INPUTS: usize = 4;

/// x = (u v w p q r Φ Θ Ψ xg yg zg) — Eq. (2.21).
pub type State = [f64; N_STATES];
/// u = (δT η ξ ζ) — Eq. (2.19).
pub type Controls = [f64; N_INPUTS];

/// State indices.
pub const U: usize = 0;
pub const V: usize = 1;
pub const W: usize = 2;
pub const P: usize = 3;
pub const Q: usize = 4;
pub const R: usize = 5;
pub const PHI: usize = 6;
pub const THETA: usize = 7;
pub const PSI: usize = 8;
pub const XG: usize = 9;
pub const YG: usize = 10;
pub const ZG: usize = 11;
/// Input indices.
pub const DELTA_T: usize = 0;
pub const ETA: usize = 1;
pub const XI: usize = 2;
pub const ZETA: usize = 3;

/// State names, units and meanings (column names of the simulation output).
pub const STATE_INFO: [(&str, &str, &str); N_STATES] = [
    ("u", "m/s", "body-axis velocity u (x forward)"),
    ("v", "m/s", "body-axis velocity v (y starboard)"),
    ("w", "m/s", "body-axis velocity w (z down)"),
    ("p", "rad/s", "body-axis roll rate p"),
    ("q", "rad/s", "body-axis pitch rate q"),
    ("r", "rad/s", "body-axis yaw rate r"),
    (
        "phi",
        "rad",
        "bank angle Φ of the body axes (Euler, DIN 9300)",
    ),
    ("theta", "rad", "pitch attitude Θ of the body axes (Euler)"),
    ("psi", "rad", "heading Ψ (Euler)"),
    ("x_g", "m", "position north xg (geodetic, Eq. 2.18)"),
    ("y_g", "m", "position east yg (geodetic, Eq. 2.18)"),
    ("z_g", "m", "position down zg; altitude H = −zg"),
];
/// Input names, units and meanings.
pub const INPUT_INFO: [(&str, &str, &str); N_INPUTS] = [
    ("delta_t", "-", "throttle δT = F/Fmax (Eq. 4.16)"),
    ("eta", "rad", "elevator η, + trailing edge down"),
    ("xi", "rad", "aileron ξ = (ξr − ξl)/2, + gives L < 0"),
    ("zeta", "rad", "rudder ζ, + gives N < 0"),
];

/// Linear aerodynamic coefficient models of one reference condition (lecture normalisation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aero {
    /// Reference speed V0 [m/s] and Mach number of the derivatives.
    pub v0: f64,
    pub mach0: f64,
    /// Trim elevator of the reference analysis (the polar's lift argument) [rad].
    pub eta_ref: f64,
    /// Trim angle of attack of the reference analysis (from the zero-lift line) [rad].
    pub alpha_ref: f64,
    pub cl_alpha: f64,
    pub cl_eta: f64,
    pub cl_q: f64,
    pub cl_alpha_dot: f64,
    pub cl_v: f64,
    pub polar: DragPolar,
    /// CDα beyond the polar's slope (non-zero only when CDα is given) [1/rad].
    pub cd_alpha_extra: f64,
    pub cd_v: f64,
    pub cm_0: f64,
    pub cm_alpha: f64,
    pub cm_eta: f64,
    pub cm_q: f64,
    pub cm_alpha_dot: f64,
    pub cm_v: f64,
    /// Lateral derivatives in stability axes.
    pub lat: LateralDerivatives,
}

/// Coefficients at one state (stability/experimental axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    pub cl: f64,
    pub cd: f64,
    pub cm: f64,
    pub cy: f64,
    pub croll: f64,
    pub cn: f64,
}

/// The aircraft as the nonlinear model sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub mass: f64,
    /// Body-axis inertia Ixx, Iyy, Izz, Ixz [kg m²].
    pub ixx: f64,
    pub iyy: f64,
    pub izz: f64,
    pub ixz: f64,
    /// Wing area S, mean aerodynamic chord lµ, half span s [m², m, m].
    pub s: f64,
    pub l_mu: f64,
    pub half_span: f64,
    /// ι: body x above the zero-lift line [rad].
    pub iota: f64,
    /// σ: thrust line above the zero-lift line [rad]; rT: lever arm, + below the CG [m].
    pub sigma: f64,
    pub r_t: f64,
    /// Thrust law F0 (ρ/ρ0)^nρ (V/Vref)^nV (Eqs. 4.13–4.16).
    pub thrust_f0: f64,
    pub n_rho: f64,
    pub n_v: f64,
    pub thrust_v_ref: f64,
    /// Fixed density replacing the ISA (`flight.density`) [kg/m³].
    pub density: Option<f64>,
    pub aero: Aero,
}

/// Airspeed, angles and dynamic pressure of a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirData {
    /// Airspeed V [m/s].
    pub speed: f64,
    /// α from the zero-lift line [rad]; αb = α + ι is the body-axis angle of attack.
    pub alpha: f64,
    pub alpha_body: f64,
    pub beta: f64,
    pub rho: f64,
    pub q_bar: f64,
}

impl Model {
    /// The model of an aircraft with the derivatives of `a` (an analysis at the reference
    /// condition). Inertia in body axes: as given for `body`/`principal` axes; rotated back by
    /// −(αTr + ι) when given in stability axes. With `dynamics.inertia_form = "small_angle"`
    /// the analytical model takes Ix, Iz as stability-axis values with Ixz = 0 (Eq. 4.45): this
    /// model does the same, so that both agree.
    pub fn new(ac: &Aircraft, a: &Analysis) -> Model {
        let alpha_tr = a.alpha_trim_deg.to_radians();
        let iota = ac.mass.axes_angle;
        let given = LateralInertia {
            ix: ac.mass.ixx,
            iz: ac.mass.izz,
            ixz: ac.mass.ixz,
        };
        let to_body = crate::physics::dynamics::Angle::new(-(alpha_tr + iota));
        let body = match (ac.inertia_form, ac.inertia_axes) {
            (InertiaForm::SmallAngle, _) => LateralInertia { ixz: 0.0, ..given }.rotated(to_body),
            (InertiaForm::Stability, InertiaAxes::Stability) => given.rotated(to_body),
            (InertiaForm::Stability, _) => given,
        };
        let polar = crate::analysis::drag_polar(ac);
        let eta_ref = a.eta_trim_deg.to_radians();
        let p = &ac.propulsion;
        Model {
            mass: ac.mass.mass,
            ixx: body.ix,
            iyy: ac.mass.iyy,
            izz: body.iz,
            ixz: body.ixz,
            s: ac.wing.area,
            l_mu: ac.wing.mac,
            half_span: ac.half_span(),
            iota,
            sigma: p.thrust_angle,
            r_t: p.z_thrust,
            thrust_f0: p.thrust_max,
            n_rho: p.n_rho,
            n_v: p.n_v,
            thrust_v_ref: p.reference_speed,
            density: ac.flight.density,
            aero: Aero {
                v0: a.speed,
                mach0: a.mach,
                eta_ref,
                alpha_ref: alpha_tr,
                cl_alpha: a.cl_alpha,
                cl_eta: a.cl_eta,
                cl_q: a.cl_q,
                cl_alpha_dot: a.cl_alpha_dot,
                cl_v: a.cl_v,
                polar,
                cd_alpha_extra: a.cd_alpha - polar.cd_per_cl(a.cl_trim, a.mach) * a.cl_alpha,
                cd_v: a.cd_v,
                cm_0: a.cm_0,
                cm_alpha: a.cm_alpha,
                cm_eta: a.cm_eta,
                cm_q: a.cm_q,
                cm_alpha_dot: a.cm_alpha_dot,
                cm_v: a.cm_v,
                lat: a.lateral,
            },
        }
    }

    /// Density at altitude `h` [kg/m³]: the fixed value, or the ISA clamped to its range.
    pub fn rho(&self, h: f64) -> f64 {
        self.density.unwrap_or_else(|| {
            let h = h.clamp(ALTITUDE_RANGE.0, ALTITUDE_RANGE.1);
            atmosphere::isa(h).map_or(atmosphere::RHO0, |a| a.density)
        })
    }

    /// Whether the altitude of `x` lies inside the atmosphere model.
    pub fn altitude_ok(&self, x: &State) -> bool {
        let h = -x[ZG];
        self.density.is_some() || (ALTITUDE_RANGE.0..=ALTITUDE_RANGE.1).contains(&h)
    }

    /// Maximum thrust Fmax(ρ, V) — Eqs. (4.13)–(4.15) [N].
    pub fn thrust_max(&self, rho: f64, v: f64) -> f64 {
        self.thrust_f0
            * (rho / atmosphere::RHO0).powf(self.n_rho)
            * (v / self.thrust_v_ref).powf(self.n_v)
    }

    /// V, α, β, ρ, q̄ of a state.
    pub fn air_data(&self, x: &State) -> AirData {
        let (u, v, w) = (x[U], x[V], x[W]);
        let speed = (u * u + v * v + w * w).sqrt();
        let alpha_body = w.atan2(u);
        let beta = if speed > 0.0 {
            (v / speed).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        };
        let rho = self.rho(-x[ZG]);
        AirData {
            speed,
            alpha: alpha_body - self.iota,
            alpha_body,
            beta,
            rho,
            q_bar: 0.5 * rho * speed * speed,
        }
    }

    /// Aerodynamic coefficients at a state, controls and α̇ (stability axes at the current α).
    pub fn coefficients(
        &self,
        x: &State,
        u: &Controls,
        air: &AirData,
        alpha_dot: f64,
    ) -> Coefficients {
        let a = &self.aero;
        let vel = air.speed.max(1e-3);
        let (ca, sa) = (air.alpha_body.cos(), air.alpha_body.sin());
        // Rates in stability axes: p_s = p cos αb + r sin αb, r_s = −p sin αb + r cos αb.
        let p_s = x[P] * ca + x[R] * sa;
        let r_s = -x[P] * sa + x[R] * ca;
        let q_hat = x[Q] * self.l_mu / vel;
        let ad_hat = alpha_dot * self.l_mu / vel;
        let (p_hat, r_hat) = (p_s * self.half_span / vel, r_s * self.half_span / vel);
        let dv = air.speed - a.v0;
        let (alpha, beta) = (air.alpha, air.beta);
        let (eta, xi, zeta) = (u[ETA], u[XI], u[ZETA]);
        let cl = a.cl_alpha * alpha
            + a.cl_eta * eta
            + a.cl_q * q_hat
            + a.cl_alpha_dot * ad_hat
            + a.cl_v * dv;
        let cl_polar = a.cl_alpha * alpha + a.cl_eta * a.eta_ref;
        let cd =
            a.polar.cd(cl_polar, a.mach0) + a.cd_alpha_extra * (alpha - a.alpha_ref) + a.cd_v * dv;
        let cm = a.cm_0
            + a.cm_alpha * alpha
            + a.cm_eta * eta
            + a.cm_q * q_hat
            + a.cm_alpha_dot * ad_hat
            + a.cm_v * dv;
        let l = &a.lat;
        let lin = |cb: f64, cp: f64, cr: f64, cx: f64, cz: f64| {
            cb * beta + cp * p_hat + cr * r_hat + cx * xi + cz * zeta
        };
        Coefficients {
            cl,
            cd,
            cm,
            cy: lin(l.cy_beta, l.cy_p, l.cy_r, l.cy_xi, l.cy_zeta),
            croll: lin(l.croll_beta, l.croll_p, l.croll_r, l.croll_xi, l.croll_zeta),
            cn: lin(l.cn_beta, l.cn_p, l.cn_r, l.cn_xi, l.cn_zeta),
        }
    }

    /// Aerodynamic and thrust forces [N] and moments [N m] in body axes — Eqs. (2.11)–(2.14).
    pub fn forces(
        &self,
        x: &State,
        u: &Controls,
        air: &AirData,
        alpha_dot: f64,
    ) -> ([f64; 3], [f64; 3]) {
        let c = self.coefficients(x, u, air, alpha_dot);
        let (ca, sa) = (air.alpha_body.cos(), air.alpha_body.sin());
        let qs = air.q_bar * self.s;
        let thrust = u[DELTA_T] * self.thrust_max(air.rho, air.speed);
        // Thrust at σ − ι against the body x axis (Eq. 2.11), moment rT·F (Eq. 2.12).
        let (ct, st) = (
            (self.sigma - self.iota).cos(),
            (self.sigma - self.iota).sin(),
        );
        let force = [
            qs * (-c.cd * ca + c.cl * sa) + thrust * ct,
            qs * c.cy,
            qs * (-c.cd * sa - c.cl * ca) - thrust * st,
        ];
        let qss = qs * self.half_span;
        let moment = [
            qss * (c.croll * ca - c.cn * sa),
            qs * self.l_mu * c.cm + self.r_t * thrust,
            qss * (c.croll * sa + c.cn * ca),
        ];
        (force, moment)
    }

    /// ẋ = f(x, u) without the α̇ terms (α̇ = `alpha_dot` given).
    fn rates(&self, x: &State, u: &Controls, alpha_dot: f64) -> State {
        let air = self.air_data(x);
        let (force, moment) = self.forces(x, u, &air, alpha_dot);
        let m = self.mass;
        let (uu, vv, ww, p, q, r) = (x[U], x[V], x[W], x[P], x[Q], x[R]);
        let (sphi, cphi) = x[PHI].sin_cos();
        let (sth, cth) = x[THETA].sin_cos();
        let (spsi, cpsi) = x[PSI].sin_cos();
        let mut d = [0.0; N_STATES];
        // Force equations in body axes — Eq. (2.15).
        d[U] = r * vv - q * ww - G0 * sth + force[0] / m;
        d[V] = p * ww - r * uu + G0 * cth * sphi + force[1] / m;
        d[W] = q * uu - p * vv + G0 * cth * cphi + force[2] / m;
        // Moment equations with the full inertia tensor — Eq. (2.16) with Ixz:
        // I ω̇ = M − ω × (I ω).
        let (ixx, iyy, izz, ixz) = (self.ixx, self.iyy, self.izz, self.ixz);
        let hx = ixx * p - ixz * r;
        let hy = iyy * q;
        let hz = izz * r - ixz * p;
        let ml = moment[0] - (q * hz - r * hy);
        let mm = moment[1] - (r * hx - p * hz);
        let mn = moment[2] - (p * hy - q * hx);
        let det = ixx * izz - ixz * ixz;
        d[P] = (izz * ml + ixz * mn) / det;
        d[Q] = mm / iyy;
        d[R] = (ixz * ml + ixx * mn) / det;
        // Attitude kinematics — Eq. (2.17) (Euler angles of the body axes).
        let qr = q * sphi + r * cphi;
        d[PHI] = p + qr * sth / cth;
        d[THETA] = q * cphi - r * sphi;
        d[PSI] = qr / cth;
        // Navigation — Eq. (2.18): earth-axis velocity = Tᵀ (u, v, w).
        d[XG] = cth * cpsi * uu
            + (sphi * sth * cpsi - cphi * spsi) * vv
            + (cphi * sth * cpsi + sphi * spsi) * ww;
        d[YG] = cth * spsi * uu
            + (sphi * sth * spsi + cphi * cpsi) * vv
            + (cphi * sth * spsi - sphi * cpsi) * ww;
        d[ZG] = -sth * uu + sphi * cth * vv + cphi * cth * ww;
        d
    }

    /// ẋ = f(x, u) — Eq. (2.20). The α̇ terms (CLα̇, Cmα̇) are solved for exactly: the
    /// rates are affine in α̇, and α̇ = (u ẇ − w u̇)/(u² + w²).
    pub fn f(&self, x: &State, u: &Controls) -> State {
        let mut d = self.rates(x, u, 0.0);
        let a = &self.aero;
        if a.cl_alpha_dot == 0.0 && a.cm_alpha_dot == 0.0 {
            return d;
        }
        let air = self.air_data(x);
        let vel = air.speed.max(1e-3);
        let (ca, sa) = (air.alpha_body.cos(), air.alpha_body.sin());
        // ∂(u̇, ẇ, q̇)/∂α̇ from ΔCL = CLα̇ α̇ lµ/V (lift ⟂ V) and ΔCm = Cmα̇ α̇ lµ/V.
        let kl = air.q_bar * self.s * a.cl_alpha_dot * self.l_mu / (vel * self.mass);
        let (kx, kz) = (kl * sa, -kl * ca);
        let kq = air.q_bar * self.s * self.l_mu * a.cm_alpha_dot * self.l_mu / (vel * self.iyy);
        let uw2 = (x[U] * x[U] + x[W] * x[W]).max(1e-9);
        let h = |du: f64, dw: f64| (x[U] * dw - x[W] * du) / uw2;
        let alpha_dot = h(d[U], d[W]) / (1.0 - h(kx, kz));
        d[U] += kx * alpha_dot;
        d[W] += kz * alpha_dot;
        d[Q] += kq * alpha_dot;
        d
    }

    /// α̇ at a state (the value [`Model::f`] uses).
    pub fn alpha_dot(&self, x: &State, u: &Controls) -> f64 {
        let d = self.f(x, u);
        (x[U] * d[W] - x[W] * d[U]) / (x[U] * x[U] + x[W] * x[W]).max(1e-9)
    }

    /// Derived quantities of a state: V, α, β, γ [m/s, rad] and the load factor
    /// nz = −Z/(m g) of aerodynamic and thrust forces along −z body.
    pub fn derived(&self, x: &State, u: &Controls) -> Derived {
        let air = self.air_data(x);
        let alpha_dot = self.alpha_dot(x, u);
        let (force, _) = self.forces(x, u, &air, alpha_dot);
        let d = self.rates(x, u, alpha_dot);
        let gamma = if air.speed > 0.0 {
            (-d[ZG] / air.speed).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        };
        Derived {
            speed: air.speed,
            alpha: air.alpha,
            beta: air.beta,
            gamma,
            n_z: -force[2] / (self.mass * G0),
            altitude: -x[ZG],
        }
    }

    /// Kinetic plus potential energy m V²/2 + m g H [J] (translational; Eqs. 4.40–4.43).
    pub fn energy(&self, x: &State) -> f64 {
        let v2 = x[U] * x[U] + x[V] * x[V] + x[W] * x[W];
        self.mass * (0.5 * v2 - G0 * x[ZG])
    }

    /// The state of wings-level flight at V, α (from the zero-lift line), γ, altitude H.
    pub fn symmetric_state(&self, speed: f64, alpha: f64, gamma: f64, altitude: f64) -> State {
        let ab = alpha + self.iota;
        let mut x = [0.0; N_STATES];
        x[U] = speed * ab.cos();
        x[W] = speed * ab.sin();
        x[THETA] = gamma + ab;
        x[ZG] = -altitude;
        x
    }
}

/// Derived quantities of one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derived {
    pub speed: f64,
    pub alpha: f64,
    pub beta: f64,
    pub gamma: f64,
    pub n_z: f64,
    pub altitude: f64,
}

/// Names, units and meanings of [`Derived`].
pub const DERIVED_INFO: [(&str, &str, &str); 6] = [
    ("airspeed", "m/s", "airspeed V = |(u, v, w)|"),
    (
        "alpha",
        "rad",
        "angle of attack α from the zero-lift line (Eq. 3.5), α = atan(w/u) − ι",
    ),
    ("beta", "rad", "sideslip angle β = asin(v/V)"),
    ("gamma", "rad", "flight-path angle γ = asin(−żg/V)"),
    (
        "n_z",
        "-",
        "load factor nz = −Z/(m g) of aerodynamic and thrust forces (body z)",
    ),
    ("altitude", "m", "altitude H = −zg"),
];

impl Derived {
    /// In the order of [`DERIVED_INFO`].
    pub fn values(&self) -> [f64; 6] {
        [
            self.speed,
            self.alpha,
            self.beta,
            self.gamma,
            self.n_z,
            self.altitude,
        ]
    }
}
