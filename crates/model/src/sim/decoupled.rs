//! The decoupled longitudinal (Eq. 2.33) and lateral (Eq. 2.38) equations of motion, as checks
//! of the full model ẋ = f(x, u) of Eqs. (2.15)–(2.18) ([`crate::sim::model`]).
//!
//! Frames. The lecture's design axes are the frame of the zero-lift line here (its α is counted
//! from it, Eq. 3.5, and the thrust angle σ too); its principal axes, rotated by ι, are the
//! model's body axes (in which p, q, r and the inertia are given). So, as the lecture notes
//! after Eqs. (2.33) and (2.38), V, α, β are aerodynamic, p, q, r body (principal) and Φ, Θ are
//! Euler angles of the design frame: Θ = Θb − ι at Φ = 0, and in general from the direction
//! cosines of the body frame turned back by ι ([`design_attitude`]).
//!
//! Both forms use the coefficient model of [`Model::coefficients`] and the thrust law of
//! [`Model::thrust_max`]; only the equations of motion are written out here.
//!
//! Longitudinal, Eq. (2.33) (= Eq. 4.10), for β = Φ = p = r = 0, x_long = (V, α, q, Θ) (2.31):
//! - V̇ = −g sin(Θ − α) + F/m cos(α + σ) − ρV²S/(2m) CDe,
//! - α̇ = q + g/V cos(Θ − α) − F/(mV) sin(α + σ) − ρVS/(2m) CLe,
//! - q̇ = F rT/Iy + ρV²S lµ/(2 Iy) Cme,
//! - Θ̇ = q.
//!
//! CLe and Cme contain CLα̇, Cmα̇ (Eq. 3.37 normalisation α̇ lµ/V), so the α̇ equation is
//! implicit; it is affine in α̇ and solved exactly, as [`Model::f`] does. For symmetric states
//! these are the full model's force and moment equations (2.15)–(2.16) rotated into the
//! aerodynamic axes (Eq. 2.29): they agree with it to round-off at any (V, α, q, Θ).
//!
//! Lateral, Eq. (2.38). The equation block (2.38) itself is lost in the text extraction; its
//! rows are printed as Eq. (4.44) (f5–f8), and the β̇ row as Eq. (2.37). About a steady
//! symmetric reference state (α = αTr, Θ = Θ0, V = V0, F = F0, q = 0), x_lat = (β, p, r, Φ)
//! (2.32), with αb = αTr + ι:
//! - β̇ = p sin αb − r cos αb + g/V0 Φ cos β cos Θ0 + ρV0S/(2m) CYe cos β,
//! - ṗ = q̄Ss/Ix (Cle cos αb − Cne sin αb),
//! - ṙ = q̄Ss/Iz (Cle sin αb + Cne cos αb),
//! - Φ̇ = p cos ι + r sin ι + tan Θ0 (−p sin ι + r cos ι).
//!
//! The β̇ row drops, from the side-force row of Eq. (2.28), the terms sin β (mg sin γ0 −
//! F0 cos(αTr + σ) + q̄S CDe), which vanish by the steady x force balance (2.36) — the step
//! between (2.36) and (2.37) that the scrambled text only hints at. Against the full model the
//! lateral form is therefore exact to first order in (β, p, r, Φ, ξ, ζ) about a trim point and
//! differs at second order (sin Φ → Φ, cos Φ → 1, products of β with Φ, p, r, ...).
//!
//! Inertia: the lecture's principal axes have Ixz = 0. The model admits Ixz in body axes, as
//! published data sets give it (`docs/conventions.md`, 3.3); the rows ṗ, ṙ here solve
//! Ix ṗ − Ixz ṙ = L, Iz ṙ − Ixz ṗ = N, which is the lecture's form exactly when Ixz = 0 (the
//! ω × Iω terms all carry q = 0).

use super::model::{
    Controls, DELTA_T, Model, N_STATES, P, PHI, PSI, Q, R, State, THETA, U, V, W, ZG,
};
use crate::physics::atmosphere::G0;

/// Longitudinal state (V, α, q, Θ) — Eq. (2.31): airspeed [m/s], α from the zero-lift line
/// [rad], body pitch rate [rad/s], pitch attitude of the zero-lift-line frame [rad].
pub type LongState = [f64; 4];
/// Lateral state (β, p, r, Φ) — Eq. (2.32): sideslip [rad], body roll and yaw rates [rad/s],
/// bank angle of the zero-lift-line frame [rad].
pub type LatState = [f64; 4];

/// Frame rotation about y by `a` (earth-to-frame direction cosines, DIN 9300).
fn rot_y(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]
}

fn rot_x(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]
}

fn rot_z(a: f64) -> [[f64; 3]; 3] {
    let (s, c) = a.sin_cos();
    [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]
}

fn mul3(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// Euler angles (Φ, Θ, Ψ) of the direction cosines C = Rx(Φ) Ry(Θ) Rz(Ψ).
fn euler(c: &[[f64; 3]; 3]) -> (f64, f64, f64) {
    (
        c[1][2].atan2(c[2][2]),
        -c[0][2].clamp(-1.0, 1.0).asin(),
        c[0][1].atan2(c[0][0]),
    )
}

/// Direction cosines of the body axes from the Euler angles of a state (Eq. 2.17's angles).
fn body_dcm(x: &State) -> [[f64; 3]; 3] {
    mul3(&rot_x(x[PHI]), &mul3(&rot_y(x[THETA]), &rot_z(x[PSI])))
}

/// Euler angles (Φ, Θ, Ψ) of the design (zero-lift-line) frame: the body frame turned back
/// by ι about y. At Φ = 0 this is (0, Θb − ι, Ψ).
pub fn design_attitude(model: &Model, x: &State) -> (f64, f64, f64) {
    euler(&mul3(&rot_y(-model.iota), &body_dcm(x)))
}

/// Body rates (p, r) in the design frame — the ι rotation of Eq. (2.17).
fn design_rates(model: &Model, p: f64, r: f64) -> (f64, f64) {
    let (si, ci) = model.iota.sin_cos();
    (p * ci + r * si, -p * si + r * ci)
}

/// (V, α, q, Θ) of a full state (Θ of the design frame).
pub fn longitudinal_of(model: &Model, x: &State) -> LongState {
    let air = model.air_data(x);
    [air.speed, air.alpha, x[Q], design_attitude(model, x).1]
}

/// (β, p, r, Φ) of a full state (Φ of the design frame).
pub fn lateral_of(model: &Model, x: &State) -> LatState {
    let air = model.air_data(x);
    [air.beta, x[P], x[R], design_attitude(model, x).0]
}

/// The full model's rates (2.15)–(2.17) in the longitudinal variables: (V̇, α̇, q̇, Θ̇) with
/// V̇ = (u u̇ + v v̇ + w ẇ)/V, α̇ = (u ẇ − w u̇)/(u² + w²) and Θ̇ of the design frame from the
/// exact Euler kinematics, Θ̇ = q cos Φ − r′ sin Φ (r′ the yaw rate in the design frame).
pub fn longitudinal_rates_of(model: &Model, x: &State, u: &Controls) -> [f64; 4] {
    let d = model.f(x, u);
    let speed = model.air_data(x).speed;
    let (phi, _, _) = design_attitude(model, x);
    let (_, r_d) = design_rates(model, x[P], x[R]);
    [
        (x[U] * d[U] + x[V] * d[V] + x[W] * d[W]) / speed,
        (x[U] * d[W] - x[W] * d[U]) / (x[U] * x[U] + x[W] * x[W]),
        d[Q],
        x[Q] * phi.cos() - r_d * phi.sin(),
    ]
}

/// The full model's rates in the lateral variables: (β̇, ṗ, ṙ, Φ̇) with
/// β̇ = (v̇ V − v V̇)/(V² cos β) and Φ̇ of the design frame from the exact Euler kinematics,
/// Φ̇ = p′ + tan Θ (q sin Φ + r′ cos Φ) (p′, r′ the rates in the design frame).
pub fn lateral_rates_of(model: &Model, x: &State, u: &Controls) -> [f64; 4] {
    let d = model.f(x, u);
    let air = model.air_data(x);
    let vdot = (x[U] * d[U] + x[V] * d[V] + x[W] * d[W]) / air.speed;
    let (phi, theta, _) = design_attitude(model, x);
    let (p_d, r_d) = design_rates(model, x[P], x[R]);
    [
        (d[V] * air.speed - x[V] * vdot) / (air.speed * air.speed * air.beta.cos()),
        d[P],
        d[R],
        p_d + theta.tan() * (x[Q] * phi.sin() + r_d * phi.cos()),
    ]
}

/// The decoupled longitudinal equations, Eq. (2.33): (V̇, α̇, q̇, Θ̇) at (V, α, q, Θ), with the
/// density of `altitude` and the controls `u` (δT, η; ξ, ζ do not enter the longitudinal
/// coefficients).
pub fn longitudinal(model: &Model, x: &LongState, altitude: f64, u: &Controls) -> [f64; 4] {
    let [speed, alpha, q, theta] = *x;
    let gamma = theta - alpha;
    // The symmetric full state only carries (V, α, q) to the coefficient model.
    let mut xf = model.symmetric_state(speed, alpha, gamma, altitude);
    xf[Q] = q;
    let air = model.air_data(&xf);
    // Coefficients are affine in α̇: value at α̇ = 0 and slope per α̇.
    let c0 = model.coefficients(&xf, u, &air, 0.0);
    let c1 = model.coefficients(&xf, u, &air, 1.0);
    let thrust = u[DELTA_T] * model.thrust_max(air.rho, speed);
    let (m, iy) = (model.mass, model.iyy);
    let qs = air.q_bar * model.s;
    let ts = alpha + model.sigma;
    // α̇ = a0 − (q̄S/(mV)) (CL0 + CLα̇' α̇)  ⇒  α̇ = (a0 − k CL0)/(1 + k CLα̇').
    let a0 = q + G0 / speed * gamma.cos() - thrust / (m * speed) * ts.sin();
    let k = qs / (m * speed);
    let alpha_dot = (a0 - k * c0.cl) / (1.0 + k * (c1.cl - c0.cl));
    let cd = c0.cd + (c1.cd - c0.cd) * alpha_dot;
    let cm = c0.cm + (c1.cm - c0.cm) * alpha_dot;
    [
        -G0 * gamma.sin() + thrust / m * ts.cos() - qs / m * cd,
        alpha_dot,
        thrust * model.r_t / iy + qs * model.l_mu / iy * cm,
        q,
    ]
}

/// The steady symmetric reference state of the lateral equations (Eq. 2.38): V0, αTr, Θ0
/// (design frame), the altitude and the longitudinal controls (δT, η) of the trim.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralReference {
    pub speed: f64,
    pub alpha: f64,
    pub theta: f64,
    pub altitude: f64,
    pub delta_t: f64,
    pub eta: f64,
}

impl LateralReference {
    /// The reference of a (wings-level, symmetric) trim state and its controls.
    pub fn at(model: &Model, x0: &State, u0: &Controls) -> LateralReference {
        let air = model.air_data(x0);
        LateralReference {
            speed: air.speed,
            alpha: air.alpha,
            theta: design_attitude(model, x0).1,
            altitude: -x0[ZG],
            delta_t: u0[DELTA_T],
            eta: u0[super::model::ETA],
        }
    }

    /// The full state of lateral variables about this reference: V = V0, α = αTr, q = 0,
    /// the design frame at (Φ, Θ0, Ψ = 0), body rates p, r.
    pub fn full_state(&self, model: &Model, lat: &LatState) -> State {
        let [beta, p, r, phi] = *lat;
        let ab = self.alpha + model.iota;
        let mut x = [0.0; N_STATES];
        x[U] = self.speed * ab.cos() * beta.cos();
        x[V] = self.speed * beta.sin();
        x[W] = self.speed * ab.sin() * beta.cos();
        x[P] = p;
        x[R] = r;
        let design = mul3(&rot_x(phi), &rot_y(self.theta));
        let (phib, thetab, psib) = euler(&mul3(&rot_y(model.iota), &design));
        x[PHI] = phib;
        x[THETA] = thetab;
        x[PSI] = psib;
        x[ZG] = -self.altitude;
        x
    }

    /// The controls (δT, η of the reference; ξ, ζ given).
    pub fn controls(&self, xi: f64, zeta: f64) -> Controls {
        [self.delta_t, self.eta, xi, zeta]
    }
}

/// The decoupled lateral equations, Eq. (2.38) (rows as Eqs. 2.37 and 4.44): (β̇, ṗ, ṙ, Φ̇)
/// at (β, p, r, Φ) about the reference, with aileron ξ and rudder ζ [rad].
pub fn lateral(
    model: &Model,
    reference: &LateralReference,
    x: &LatState,
    xi: f64,
    zeta: f64,
) -> [f64; 4] {
    let [beta, p, r, phi] = *x;
    let v0 = reference.speed;
    // The full state at V0, αTr, β, p, r carries the lateral variables to the coefficients.
    let xf = reference.full_state(model, &[beta, p, r, 0.0]);
    let u = reference.controls(xi, zeta);
    let air = model.air_data(&xf);
    let c = model.coefficients(&xf, &u, &air, 0.0);
    let ab = reference.alpha + model.iota;
    let (sa, ca) = ab.sin_cos();
    let (si, ci) = model.iota.sin_cos();
    let qs = air.q_bar * model.s;
    let qss = qs * model.half_span;
    // Rolling and yawing moments in the principal (body) axes, Eq. (2.16).
    let l = qss * (c.croll * ca - c.cn * sa);
    let n = qss * (c.croll * sa + c.cn * ca);
    // Ix ṗ − Ixz ṙ = L, Iz ṙ − Ixz ṗ = N (Ixz = 0: ṗ = L/Ix, ṙ = N/Iz as in Eq. 4.44).
    let (ix, iz, ixz) = (model.ixx, model.izz, model.ixz);
    let det = ix * iz - ixz * ixz;
    [
        p * sa - r * ca
            + G0 / v0 * phi * beta.cos() * reference.theta.cos()
            + qs / (model.mass * v0) * c.cy * beta.cos(),
        (iz * l + ixz * n) / det,
        (ixz * l + ix * n) / det,
        p * ci + r * si + reference.theta.tan() * (-p * si + r * ci),
    ]
}
