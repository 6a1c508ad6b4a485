//! Linearised equations of motion — lecture chapter 4.
//!
//! Longitudinal (Eq. 4.12): states ΔV [m/s], Δα [rad], q [rad/s], ΔΘ [rad]; inputs Δη [rad],
//! ΔδT [-]. Lateral (Eq. 4.50): states β [rad], p [rad/s], r [rad/s], Φ [rad] in stability
//! axes; inputs ξ [rad], ζ [rad]. Dimensional derivatives from the dimensionless ones by
//! Eq. (4.17) and below Eq. (4.48), in the lecture's normalisation (q·lµ/V, p·s/V, r·s/V).
//!
//! Beyond the lecture: Cmα̇, CLα̇ (α̇·lµ/V) and Ixz (primed lateral derivatives). With both
//! zero the lecture's matrices result exactly.

use crate::physics::atmosphere::G0;

pub type Mat4 = [[f64; 4]; 4];
pub type Mat42 = [[f64; 2]; 4];

/// A linear model ẋ = A x + B u of one motion, whose state and input names it gives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinearModel {
    pub a: Mat4,
    pub b: Mat42,
    /// The motion, for the names: held as their six string slices (96 bytes), the names were
    /// copied with each model into every case's record.
    pub motion: Motion,
}

/// The motion a [`LinearModel`] describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Motion {
    /// States ΔV, Δα, q, ΔΘ; inputs Δη, ΔδT (Eq. 4.12).
    #[default]
    Longitudinal,
    /// States β, p, r, Φ; inputs ξ, ζ (Eq. 4.50).
    Lateral,
}

impl LinearModel {
    /// The states' names, in the order of A's rows.
    pub fn states(&self) -> [&'static str; 4] {
        match self.motion {
            Motion::Longitudinal => ["dV", "dalpha", "q", "dTheta"],
            Motion::Lateral => ["beta", "p", "r", "Phi"],
        }
    }

    /// The inputs' names, in the order of B's columns.
    pub fn inputs(&self) -> [&'static str; 2] {
        match self.motion {
            Motion::Longitudinal => ["eta", "delta_t"],
            Motion::Lateral => ["xi", "zeta"],
        }
    }
}

/// An angle [rad] with its sine and cosine, taken once: the climb angle γ0, the same for every
/// case of most studies, and the trim angle αTr, from which the thrust line's, the inertia
/// axes' and the pitch attitude's angles follow by the addition theorems (three library calls
/// a case when each took its own: 0.4 % of a case's instructions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angle {
    pub rad: f64,
    pub sin: f64,
    pub cos: f64,
}

/// The climb angle γ0 with its sine and cosine.
pub type Climb = Angle;

impl Angle {
    pub fn new(rad: f64) -> Angle {
        let (sin, cos) = rad.sin_cos();
        Angle { rad, sin, cos }
    }

    /// The sum of two angles, its sine and cosine by the addition theorems: within an ulp or
    /// two of [`Angle::new`] of the sum, without a library call.
    pub fn plus(self, other: Angle) -> Angle {
        Angle {
            rad: self.rad + other.rad,
            sin: self.sin * other.cos + self.cos * other.sin,
            cos: self.cos * other.cos - self.sin * other.sin,
        }
    }
}

/// The trimmed flight condition and longitudinal derivatives (lecture normalisation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalInputs {
    pub rho: f64,
    pub v0: f64,
    pub mass: f64,
    /// Iy [kg m²].
    pub iy: f64,
    pub s: f64,
    pub l_mu: f64,
    /// Climb angle γ0; the thrust line's angle to the flight path, αTr + σ (trim angle of
    /// attack from the zero-lift line plus the thrust angle) [rad].
    pub climb: Climb,
    pub thrust_line: Angle,
    /// Thrust lever arm rT [m] (+ thrust line below the CG: nose-up moment).
    pub r_t: f64,
    /// Trim thrust F [N], maximum thrust Fmax at this condition [N], speed exponent nV.
    pub thrust: f64,
    pub thrust_max: f64,
    pub n_v: f64,
    pub cl: f64,
    pub cd: f64,
    pub cl_alpha: f64,
    pub cd_alpha: f64,
    pub cm_alpha: f64,
    pub cm_q: f64,
    pub cl_q: f64,
    pub cm_alpha_dot: f64,
    pub cl_alpha_dot: f64,
    pub cl_eta: f64,
    pub cm_eta: f64,
    pub cd_eta: f64,
    /// Speed derivatives ∂C/∂V [s/m]; Cm at trim is zero.
    pub cl_v: f64,
    pub cd_v: f64,
    pub cm_v: f64,
}

/// Dimensional longitudinal derivatives — Eq. (4.17), and Eqs. (4.13–4.16) for thrust.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LongitudinalDimensional {
    pub x_v: f64,
    pub x_alpha: f64,
    pub x_eta: f64,
    pub z_v: f64,
    pub z_alpha: f64,
    pub z_q: f64,
    pub z_eta: f64,
    pub z_alpha_dot: f64,
    pub m_v: f64,
    pub m_alpha: f64,
    pub m_q: f64,
    pub m_eta: f64,
    pub m_alpha_dot: f64,
    /// F_TV = (1/m) ∂F/∂V = nV F/(m V0) (Eq. 4.15), F_δT = Fmax/m (Eq. 4.16).
    pub f_tv: f64,
    pub f_dt: f64,
    /// M_FV = rT m F_TV/Iy, M_δT = rT Fmax/Iy: thrust moments.
    pub m_fv: f64,
    pub m_dt: f64,
}

impl LongitudinalInputs {
    /// Aerodynamic pitching moment of the trimmed flight, Cm,Tr = −rT F/(q̄ S lµ): in trim it
    /// balances the thrust moment, so the MV of Eq. (4.17), ρ S lµ V0 (2 Cm,Tr + V0 CmV)/(2 Iy),
    /// keeps its Cm,Tr term whenever the thrust line misses the CG (rT ≠ 0). (The static trim
    /// of Eq. 3.28 leaves the thrust moment out, as the lecture does.)
    pub fn cm_trim(&self) -> f64 {
        -self.r_t * self.thrust / (0.5 * self.rho * self.v0 * self.v0 * self.s * self.l_mu)
    }

    /// Eq. (4.17). Zq, Zη and Zα̇ carry the lecture's normalisation explicitly:
    /// Zq = −(ρ S lµ/2m) CLq (CLq per q·lµ/V), Zη = −(ρ S V0/2m) CLη.
    pub fn dimensional(&self) -> LongitudinalDimensional {
        let (rho, v, m, s, c, iy) = (self.rho, self.v0, self.mass, self.s, self.l_mu, self.iy);
        let k = rho * s / (2.0 * m);
        let km = rho * s * c / (2.0 * iy);
        let f_tv = self.n_v * self.thrust / (m * v);
        LongitudinalDimensional {
            x_v: -k * v * (2.0 * self.cd + v * self.cd_v),
            x_alpha: k * v * v * (self.cl - self.cd_alpha),
            x_eta: -k * v * v * self.cd_eta,
            z_v: -k * (2.0 * self.cl + v * self.cl_v),
            z_alpha: -k * v * (self.cd + self.cl_alpha),
            z_q: -k * c * self.cl_q,
            z_eta: -k * v * self.cl_eta,
            z_alpha_dot: -k * c * self.cl_alpha_dot,
            m_v: km * v * (2.0 * self.cm_trim() + v * self.cm_v),
            m_alpha: km * v * v * self.cm_alpha,
            m_q: km * c * v * self.cm_q,
            m_eta: km * v * v * self.cm_eta,
            m_alpha_dot: km * c * v * self.cm_alpha_dot,
            f_tv,
            f_dt: self.thrust_max / m,
            m_fv: self.r_t * m * f_tv / iy,
            m_dt: self.r_t * self.thrust_max / iy,
        }
    }

    /// State-space model — Eq. (4.12); the α̇ terms are eliminated from the α̇ and q̇ rows.
    // Inlined into each case's analysis: its result is built in place (docs/performance.md).
    #[inline(always)]
    pub fn model(&self) -> LinearModel {
        let d = self.dimensional();
        let (v, g0) = (self.v0, self.climb);
        let (ca, sa) = (self.thrust_line.cos, self.thrust_line.sin);
        let mut a = [
            [d.x_v + d.f_tv * ca, d.x_alpha, 0.0, -G0 * g0.cos],
            [
                d.z_v - d.f_tv / v * sa,
                d.z_alpha,
                1.0 + d.z_q,
                -G0 / v * g0.sin,
            ],
            [d.m_v + d.m_fv, d.m_alpha, d.m_q, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        let mut b = [
            [d.x_eta, d.f_dt * ca],
            [d.z_eta, -d.f_dt / v * sa],
            [d.m_eta, d.m_dt],
            [0.0, 0.0],
        ];
        // α̇ = row1·x + Zα̇ α̇  ⇒  row1 /= (1 − Zα̇);   q̇ = row2·x + Mα̇ α̇.
        let f = 1.0 / (1.0 - d.z_alpha_dot);
        a[1].iter_mut().for_each(|x| *x *= f);
        b[1].iter_mut().for_each(|x| *x *= f);
        let (a1, b1) = (a[1], b[1]);
        a[2].iter_mut()
            .zip(a1)
            .for_each(|(x, y)| *x += d.m_alpha_dot * y);
        b[2].iter_mut()
            .zip(b1)
            .for_each(|(x, y)| *x += d.m_alpha_dot * y);
        LinearModel {
            a,
            b,
            motion: Motion::Longitudinal,
        }
    }
}

/// Inertia of the lateral motion in stability axes [kg m²].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralInertia {
    pub ix: f64,
    pub iz: f64,
    pub ixz: f64,
}

impl LateralInertia {
    /// Rotates (Ix, Iz, Ixz) about y by `angle` (from the given axes to axes whose x lies
    /// `angle` lower, e.g. body → stability by αTr + ι, cf. Eq. 4.44):
    /// Ix' = Ix c² + Iz s² − Ixz sin2ε, Iz' = Ix s² + Iz c² + Ixz sin2ε,
    /// Ixz' = ½(Ix − Iz) sin2ε + Ixz cos2ε (Etkin & Reid, 3rd ed., §4.7). The double angle's
    /// sine and cosine from the single one's, sin2ε = 2 s c, cos2ε = (c − s)(c + s): one
    /// sine-and-cosine call fewer a case (0.7 % of its instructions), within an ulp or two.
    pub fn rotated(self, angle: Angle) -> Self {
        let (s, c) = (angle.sin, angle.cos);
        let (s2, c2) = (2.0 * s * c, (c - s) * (c + s));
        LateralInertia {
            ix: self.ix * c * c + self.iz * s * s - self.ixz * s2,
            iz: self.ix * s * s + self.iz * c * c + self.ixz * s2,
            ixz: 0.5 * (self.ix - self.iz) * s2 + self.ixz * c2,
        }
    }
}

/// Lateral derivatives in stability axes, lecture normalisation (half span).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralInputs {
    pub rho: f64,
    pub v0: f64,
    pub mass: f64,
    pub s: f64,
    pub half_span: f64,
    pub inertia: LateralInertia,
    /// Pitch attitude Θ0 = γ0 + αTr [rad] (Eq. 4.2).
    pub theta0: Angle,
    pub climb: Climb,
    pub d: crate::physics::lateral::LateralDerivatives,
}

/// Dimensional lateral derivatives (after Eq. 4.48), primed for Ixz.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LateralDimensional {
    pub y_beta: f64,
    pub y_p: f64,
    pub y_r: f64,
    pub y_xi: f64,
    pub y_zeta: f64,
    pub l_beta: f64,
    pub l_p: f64,
    pub l_r: f64,
    pub l_xi: f64,
    pub l_zeta: f64,
    pub n_beta: f64,
    pub n_p: f64,
    pub n_r: f64,
    pub n_xi: f64,
    pub n_zeta: f64,
}

impl LateralInputs {
    /// Yβ = ρV0S CYβ/(2m) (Eq. 4.46), Yp = ρSs CYp/(2m) (CYp per p·s/V, Eq. 4.47),
    /// Lβ = q̄Ss Clβ/Ix, Lp = q̄Ss Clp (s/V0)/Ix, … and with Ixz the primed forms
    /// L' = (L + (Ixz/Ix) N)/(1 − Ixz²/(Ix Iz)), N' = (N + (Ixz/Iz) L)/(1 − Ixz²/(Ix Iz)).
    pub fn dimensional(&self) -> LateralDimensional {
        let (rho, v, m, s, b2) = (self.rho, self.v0, self.mass, self.s, self.half_span);
        let q = 0.5 * rho * v * v;
        let ky = rho * v * s / (2.0 * m);
        let rate = b2 / v;
        let LateralInertia { ix, iz, ixz } = self.inertia;
        let (kl, kn) = (q * s * b2 / ix, q * s * b2 / iz);
        let det = 1.0 - ixz * ixz / (ix * iz);
        let prime = |cl: f64, cn: f64| {
            let (l, n) = (kl * cl, kn * cn);
            ((l + ixz / ix * n) / det, (n + ixz / iz * l) / det)
        };
        let d = &self.d;
        let (l_beta, n_beta) = prime(d.croll_beta, d.cn_beta);
        let (l_p, n_p) = prime(d.croll_p * rate, d.cn_p * rate);
        let (l_r, n_r) = prime(d.croll_r * rate, d.cn_r * rate);
        let (l_xi, n_xi) = prime(d.croll_xi, d.cn_xi);
        let (l_zeta, n_zeta) = prime(d.croll_zeta, d.cn_zeta);
        LateralDimensional {
            y_beta: ky * d.cy_beta,
            y_p: ky * d.cy_p * rate,
            y_r: ky * d.cy_r * rate,
            y_xi: ky * d.cy_xi,
            y_zeta: ky * d.cy_zeta,
            l_beta,
            l_p,
            l_r,
            l_xi,
            l_zeta,
            n_beta,
            n_p,
            n_r,
            n_xi,
            n_zeta,
        }
    }

    /// State-space model — Eq. (4.50).
    // Inlined into each case's analysis: its result is built in place (docs/performance.md).
    #[inline(always)]
    pub fn model(&self) -> LinearModel {
        let d = self.dimensional();
        let (ct, g0) = (self.theta0.cos, self.climb);
        LinearModel {
            a: [
                [d.y_beta, d.y_p, d.y_r - 1.0, G0 / self.v0 * ct],
                [d.l_beta, d.l_p, d.l_r, 0.0],
                [d.n_beta, d.n_p, d.n_r, 0.0],
                [0.0, g0.cos / ct, g0.sin / ct, 0.0],
            ],
            b: [
                [d.y_xi, d.y_zeta],
                [d.l_xi, d.l_zeta],
                [d.n_xi, d.n_zeta],
                [0.0, 0.0],
            ],
            motion: Motion::Lateral,
        }
    }
}

/// Rotates stability-axis ↔ body-axis lateral derivatives by `angle` (body x above the
/// stability x by `angle`): β and control derivatives as vectors, rate derivatives as
/// tensors (Etkin & Reid, 3rd ed., Table 4.5; `docs/conventions.md` §3.2).
/// `to_stability = true` converts body → stability.
pub fn rotate_lateral_derivatives(
    d: &crate::physics::lateral::LateralDerivatives,
    angle: f64,
    to_stability: bool,
) -> crate::physics::lateral::LateralDerivatives {
    let e = if to_stability { angle } else { -angle };
    let (c, s) = (e.cos(), e.sin());
    // Vector (roll, yaw) components: l' = l c + n s, n' = n c − l s.
    let vec = |l: f64, n: f64| (l * c + n * s, n * c - l * s);
    let (croll_beta, cn_beta) = vec(d.croll_beta, d.cn_beta);
    let (croll_xi, cn_xi) = vec(d.croll_xi, d.cn_xi);
    let (croll_zeta, cn_zeta) = vec(d.croll_zeta, d.cn_zeta);
    let (cy_p, cy_r) = vec(d.cy_p, d.cy_r);
    // Tensor: R·[[Clp, Clr], [Cnp, Cnr]]·Rᵀ with R = [[c, s], [−s, c]].
    let (lp, lr, np, nr) = (d.croll_p, d.croll_r, d.cn_p, d.cn_r);
    let croll_p = c * c * lp + c * s * (lr + np) + s * s * nr;
    let croll_r = c * c * lr - c * s * lp + c * s * nr - s * s * np;
    let cn_p = c * c * np - c * s * lp + c * s * nr - s * s * lr;
    let cn_r = c * c * nr - c * s * (lr + np) + s * s * lp;
    crate::physics::lateral::LateralDerivatives {
        cy_beta: d.cy_beta,
        croll_beta,
        cn_beta,
        cy_p,
        croll_p,
        cn_p,
        cy_r,
        croll_r,
        cn_r,
        cy_xi: d.cy_xi,
        croll_xi,
        cn_xi,
        cy_zeta: d.cy_zeta,
        croll_zeta,
        cn_zeta,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub fn long_example() -> LongitudinalInputs {
        LongitudinalInputs {
            rho: 0.909,
            v0: 150.0,
            mass: 130_000.0,
            iy: 1.07e7,
            s: 260.0,
            l_mu: 6.44,
            climb: Climb::new(0.0),
            thrust_line: Angle::new(0.09),
            r_t: 1.5,
            thrust: 82_000.0,
            thrust_max: 380_000.0,
            n_v: -0.3,
            cl: 0.48,
            cd: 0.032,
            cl_alpha: 5.6,
            cd_alpha: 0.28,
            cm_alpha: -1.57,
            cm_q: -13.0,
            cl_q: 3.35,
            cm_alpha_dot: -4.9,
            cl_alpha_dot: 1.27,
            cl_eta: 0.39,
            cm_eta: -1.5,
            cd_eta: 0.0,
            cl_v: 0.0,
            cd_v: 0.0,
            cm_v: 0.0,
        }
    }

    /// With σ, αTr, γ0 → 0, rT = 0, Zq = 0 (and no α̇ terms) Eq. (4.12) is Eq. (4.18).
    #[test]
    fn limit_simplified_form_4_18() {
        let inp = LongitudinalInputs {
            thrust_line: Angle::new(0.0),
            climb: Climb::new(0.0),
            r_t: 0.0,
            cl_q: 0.0,
            cm_alpha_dot: 0.0,
            cl_alpha_dot: 0.0,
            ..long_example()
        };
        let d = inp.dimensional();
        let m = inp.model();
        let expect_a = [
            [d.x_v + d.f_tv, d.x_alpha, 0.0, -G0],
            [d.z_v, d.z_alpha, 1.0, 0.0],
            [d.m_v, d.m_alpha, d.m_q, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        let expect_b = [
            [d.x_eta, d.f_dt],
            [d.z_eta, 0.0],
            [d.m_eta, 0.0],
            [0.0, 0.0],
        ];
        assert_eq!(m.a, expect_a);
        assert_eq!(m.b, expect_b);
    }

    #[test]
    fn limit_no_alpha_dot_terms_leave_lecture_rows() {
        let inp = LongitudinalInputs {
            cm_alpha_dot: 0.0,
            cl_alpha_dot: 0.0,
            ..long_example()
        };
        let d = inp.dimensional();
        let m = inp.model();
        assert_eq!(m.a[2], [d.m_v + d.m_fv, d.m_alpha, d.m_q, 0.0]);
        assert_eq!(m.a[1][2], 1.0 + d.z_q);
    }

    /// The addition theorems against the library's sine and cosine of the sum; adding zero
    /// changes no bit (the shipped aircraft's thrust and axes angles).
    #[test]
    fn angle_sums_are_the_library_values() {
        for k in -30..=30 {
            for j in [-0.3, -0.02, 0.0, 0.05, 0.4] {
                let (a, b) = (0.013 * f64::from(k), j);
                let (sum, want) = (Angle::new(a).plus(Angle::new(b)), Angle::new(a + b));
                assert_eq!(sum.rad, want.rad);
                assert!(
                    (sum.sin - want.sin).abs() <= 4.0 * f64::EPSILON,
                    "{a} + {b}"
                );
                assert!(
                    (sum.cos - want.cos).abs() <= 4.0 * f64::EPSILON,
                    "{a} + {b}"
                );
            }
            let a = Angle::new(0.013 * f64::from(k));
            assert_eq!(a.plus(Angle::new(0.0)), a);
        }
    }

    #[test]
    fn inertia_rotation_keeps_the_trace_and_round_trips() {
        let i = LateralInertia {
            ix: 5.9e6,
            iz: 1.6e7,
            ixz: 3.0e5,
        };
        let r = i.rotated(Angle::new(0.1));
        assert!((r.ix + r.iz - i.ix - i.iz).abs() < 1e-6);
        let back = r.rotated(Angle::new(-0.1));
        assert!(
            (back.ix - i.ix).abs() < 1e-6
                && (back.iz - i.iz).abs() < 1e-6
                && (back.ixz - i.ixz).abs() < 1e-6
        );
        // The double angle from the single one: as with the library's sin 2ε and cos 2ε, to a
        // few ulp of the moments, over body-axis angles of either sign.
        for k in -50..=50 {
            let e = 0.01 * f64::from(k);
            let (s2, c2) = ((2.0 * e).sin(), (2.0 * e).cos());
            let (c, s) = (e.cos(), e.sin());
            let want = LateralInertia {
                ix: i.ix * c * c + i.iz * s * s - i.ixz * s2,
                iz: i.ix * s * s + i.iz * c * c + i.ixz * s2,
                ixz: 0.5 * (i.ix - i.iz) * s2 + i.ixz * c2,
            };
            let got = i.rotated(Angle::new(e));
            for (g, w) in [(got.ix, want.ix), (got.iz, want.iz), (got.ixz, want.ixz)] {
                assert!((g - w).abs() <= 1e-15 * i.iz, "ε = {e}: {g} against {w}");
            }
        }
        // Into the principal axes, tan 2ε = 2 Ixz/(Ix − Iz): the product of inertia vanishes.
        let principal = i.rotated(Angle::new(0.5 * (-2.0 * i.ixz / (i.ix - i.iz)).atan()));
        assert!(principal.ixz.abs() < 1e-9 * i.iz, "{principal:?}");
    }

    fn derivative_example() -> crate::physics::lateral::LateralDerivatives {
        crate::physics::lateral::LateralDerivatives {
            cy_beta: -0.9,
            croll_beta: -0.2,
            cn_beta: 0.3,
            cy_p: -0.1,
            croll_p: -0.9,
            cn_p: -0.05,
            cy_r: 0.5,
            croll_r: 0.3,
            cn_r: -0.6,
            cy_xi: 0.0,
            croll_xi: -0.2,
            cn_xi: 0.01,
            cy_zeta: 0.3,
            croll_zeta: 0.04,
            cn_zeta: -0.25,
        }
    }

    #[test]
    fn derivative_rotation_round_trips() {
        let d = derivative_example();
        let b = rotate_lateral_derivatives(&d, 0.12, false);
        let s = rotate_lateral_derivatives(&b, 0.12, true);
        for (x, y) in [
            (s.croll_p, d.croll_p),
            (s.croll_r, d.croll_r),
            (s.cn_p, d.cn_p),
            (s.cn_r, d.cn_r),
            (s.croll_beta, d.croll_beta),
            (s.cn_beta, d.cn_beta),
        ] {
            assert!((x - y).abs() < 1e-14);
        }
    }

    /// With Ixz = 0 the lateral matrix is the lecture's (4.50) with Yβ = ρV0S CYβ/(2m),
    /// Lβ = q̄Ss Clβ/Ix, Lp = q̄Ss Clp (s/V0)/Ix, Nr = q̄Ss Cnr (s/V0)/Iz, …
    #[test]
    fn limit_lateral_matrix_without_ixz_is_the_lecture_form() {
        let d = derivative_example();
        let inp = LateralInputs {
            rho: 0.9,
            v0: 150.0,
            mass: 130_000.0,
            s: 260.0,
            half_span: 22.42,
            inertia: LateralInertia {
                ix: 5.9e6,
                iz: 1.6e7,
                ixz: 0.0,
            },
            theta0: Angle::new(0.05),
            climb: Climb::new(0.0),
            d,
        };
        let m = inp.model();
        let q = 0.5 * 0.9 * 150.0 * 150.0;
        let (kl, kn, ky) = (
            q * 260.0 * 22.42 / 5.9e6,
            q * 260.0 * 22.42 / 1.6e7,
            0.9 * 150.0 * 260.0 / (2.0 * 130_000.0),
        );
        let r = 22.42 / 150.0;
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1.0);
        assert!(close(m.a[0][0], ky * d.cy_beta) && close(m.a[0][2], ky * d.cy_r * r - 1.0));
        assert!(close(m.a[0][3], G0 / 150.0 * 0.05f64.cos()));
        assert!(
            close(m.a[1][0], kl * d.croll_beta)
                && close(m.a[1][1], kl * d.croll_p * r)
                && close(m.a[1][2], kl * d.croll_r * r)
        );
        assert!(
            close(m.a[2][0], kn * d.cn_beta)
                && close(m.a[2][1], kn * d.cn_p * r)
                && close(m.a[2][2], kn * d.cn_r * r)
        );
        assert!(close(m.b[1][0], kl * d.croll_xi) && close(m.b[2][1], kn * d.cn_zeta));
        assert!(close(m.a[3][1], 1.0 / 0.05f64.cos()));
    }
}
