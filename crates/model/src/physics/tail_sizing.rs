//! Horizontal-tail sizing — lecture section 3.1.4, Fig. 3.7 (the "scissor plot").
//!
//! With a_wf = (CLα)WF, k = (CLα)H (1 − ∂αD/∂α)(qH/q), s_h = SH/S and d = xcg − xLWF [m]:
//! - stability limit (Eq. 3.24), the aft-CG line: xnp(s_h) = xcg + σmin lµ;
//! - controllability limit (Eq. 3.25), the forward-CG line, landing flaps and (CLH)min:
//!   (Cm0)WF + CLWF d/lµ − CLH (qH/q) s_h (r*H − d)/lµ = 0.
//!
//! Both lines are closed forms in either direction (s_h of a CG, CG of an s_h); the minimal
//! tail for a CG range is the s_h where the lines are that range apart.

/// Inputs of the two limit lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scissor {
    /// (CLα)WF [1/rad].
    pub cl_alpha_wf: f64,
    /// (CLα)H [1/rad].
    pub cl_alpha_h: f64,
    /// ∂αD/∂α.
    pub downwash_gradient: f64,
    /// qH/q.
    pub q_ratio: f64,
    /// r*H [m].
    pub r_h_star: f64,
    /// lµ [m].
    pub l_mu: f64,
    /// xLWF/lµ.
    pub x_lwf: f64,
    /// σmin.
    pub min_static_margin: f64,
    /// (Cm0)WF with flaps.
    pub cm0_wf_high_lift: f64,
    /// (CLWF)max with flaps.
    pub cl_wf_max: f64,
    /// (CLH)min (< 0).
    pub cl_h_min: f64,
}

impl Scissor {
    fn k(&self) -> f64 {
        self.cl_alpha_h * (1.0 - self.downwash_gradient) * self.q_ratio
    }

    /// Stability limit — Eq. (3.24) in closed form: the s_h that puts the neutral point
    /// σmin·lµ behind a CG at `x_cg` (MAC fraction): s_h = Δ a_wf / (k (r*H − Δ)),
    /// Δ = xcg + σmin lµ − xLWF [m]. Negative when the wing-fuselage alone is stable enough;
    /// `None` beyond the tail (Δ ≥ r*H).
    pub fn sh_over_s_stability(&self, x_cg: f64) -> Option<f64> {
        let delta = (x_cg + self.min_static_margin - self.x_lwf) * self.l_mu;
        (delta < self.r_h_star)
            .then(|| delta * self.cl_alpha_wf / (self.k() * (self.r_h_star - delta)))
    }

    /// Inverse of the stability line: the most aft CG (MAC fraction) with margin σmin for a
    /// tail s_h: xcg = xnp(s_h) − σmin, xnp − xLWF = k s_h r*H/(a_wf + k s_h) (Eq. 3.17).
    pub fn aft_cg_limit(&self, sh_over_s: f64) -> f64 {
        let k_s = self.k() * sh_over_s;
        self.x_lwf + k_s * self.r_h_star / ((self.cl_alpha_wf + k_s) * self.l_mu)
            - self.min_static_margin
    }

    /// Controllability limit — Eq. (3.25):
    /// s_h = [(Cm0)WF lµ + CLWF d] / [CLH (qH/q)(r*H − d)], d = xcg − xLWF [m].
    /// `None` when the CG lies at or behind the tail.
    pub fn sh_over_s_control(&self, x_cg: f64) -> Option<f64> {
        let d = (x_cg - self.x_lwf) * self.l_mu;
        (d < self.r_h_star).then(|| {
            (self.cm0_wf_high_lift * self.l_mu + self.cl_wf_max * d)
                / (self.cl_h_min * self.q_ratio * (self.r_h_star - d))
        })
    }

    /// Inverse of the control line: the most forward CG (MAC fraction) a tail s_h can trim in
    /// the high-lift case, d = (s_h c r*H − (Cm0)WF lµ)/(CLWF + s_h c), c = CLH qH/q.
    pub fn forward_cg_limit(&self, sh_over_s: f64) -> f64 {
        let c = self.cl_h_min * self.q_ratio;
        let d = (sh_over_s * c * self.r_h_star - self.cm0_wf_high_lift * self.l_mu)
            / (self.cl_wf_max + sh_over_s * c);
        self.x_lwf + d / self.l_mu
    }

    /// Admissible CG range (forward, aft) for a tail s_h, MAC fractions. Empty when
    /// forward > aft.
    pub fn cg_range(&self, sh_over_s: f64) -> (f64, f64) {
        (
            self.forward_cg_limit(sh_over_s),
            self.aft_cg_limit(sh_over_s),
        )
    }

    /// Minimal s_h for a required CG range Δxcg/lµ (Fig. 3.7): where the two lines are Δxcg
    /// apart, aft(s_h) − forward(s_h) = Δxcg. With c = (CLH)min qH/q, m = (Cm0)WF lµ, C = (CLWF)max,
    /// a = (CLα)WF, W = lµ (Δxcg + σmin), the s_h² terms of the two lines cancel and the condition
    /// is the quadratic W k c s² + (W a c + W k C − k r*H C + a c r*H − m k) s + (W a C − m a) = 0;
    /// its smallest root below the pole of the forward line. `None` when no tail up to
    /// SH/S = 2 gives the range.
    // Inlined into each case's analysis: its result is built in place (docs/performance.md).
    #[inline(always)]
    pub fn min_sh_over_s(&self, cg_range: f64) -> Option<f64> {
        let f = |s: f64| self.aft_cg_limit(s) - self.forward_cg_limit(s) - cg_range;
        let hi = self.search_limit();
        if f(0.0) >= 0.0 {
            return Some(0.0);
        }
        // Also catches NaN at the upper end.
        if f(hi).is_nan() || f(hi) < 0.0 {
            return None;
        }
        let (k, a, r) = (self.k(), self.cl_alpha_wf, self.r_h_star);
        let (c, m, cc) = (
            self.cl_h_min * self.q_ratio,
            self.cm0_wf_high_lift * self.l_mu,
            self.cl_wf_max,
        );
        let w = self.l_mu * (cg_range + self.min_static_margin);
        let (qa, qb, qc) = (
            w * k * c,
            w * a * c + w * k * cc - k * r * cc + a * c * r - m * k,
            w * a * cc - m * a,
        );
        let roots = if qa.abs() < 1e-14 * (qb.abs() + qc.abs()) {
            [-qc / qb, f64::NAN]
        } else {
            let disc = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
            let q = -0.5 * (qb + qb.signum() * disc);
            [q / qa, qc / q]
        };
        let root = roots
            .into_iter()
            .filter(|s| s.is_finite() && *s > 0.0 && *s < hi)
            .fold(f64::INFINITY, f64::min);
        if root.is_finite() && f(root).abs() < 1e-9 {
            Some(root)
        } else {
            self.min_sh_over_s_bisection(cg_range)
        }
    }

    /// Upper end of the tail search: SH/S = 2, or just below the pole where (CLWF)max + s_h c = 0.
    fn search_limit(&self) -> f64 {
        let pole = -self.cl_wf_max / (self.cl_h_min * self.q_ratio);
        if pole > 0.0 {
            2.0_f64.min(pole * (1.0 - 1e-9))
        } else {
            2.0
        }
    }

    /// The same minimal tail by bisection on the monotonic range width (the check of the
    /// closed form, and its fallback).
    pub fn min_sh_over_s_bisection(&self, cg_range: f64) -> Option<f64> {
        let f = |s: f64| self.aft_cg_limit(s) - self.forward_cg_limit(s) - cg_range;
        let (mut lo, mut hi) = (0.0_f64, self.search_limit());
        if f(lo) >= 0.0 {
            return Some(0.0);
        }
        if f(hi).is_nan() || f(hi) < 0.0 {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) >= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo < 1e-13 {
                break;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub fn example() -> Scissor {
        Scissor {
            cl_alpha_wf: 5.1,
            cl_alpha_h: 3.6,
            downwash_gradient: 0.38,
            q_ratio: 0.9,
            r_h_star: 25.6,
            l_mu: 6.44,
            x_lwf: 0.2,
            min_static_margin: 0.05,
            cm0_wf_high_lift: -0.35,
            cl_wf_max: 2.6,
            cl_h_min: -0.8,
        }
    }

    #[test]
    fn lines_and_inverses_agree() {
        let s = example();
        for x in [0.0, 0.1, 0.25, 0.4] {
            let sh = s.sh_over_s_stability(x).unwrap();
            assert!(
                (s.aft_cg_limit(sh) - x).abs() < 1e-12,
                "stability line at {x}"
            );
            let sc = s.sh_over_s_control(x).unwrap();
            assert!(
                (s.forward_cg_limit(sc) - x).abs() < 1e-12,
                "control line at {x}"
            );
        }
    }

    #[test]
    fn limit_neutral_stability_line_passes_through_wing_fuselage_point() {
        let s = Scissor {
            min_static_margin: 0.0,
            ..example()
        };
        assert_eq!(s.sh_over_s_stability(s.x_lwf), Some(0.0));
    }

    /// Lecture Fig. 3.7 numbers (near Eq. 3.25): (lµ/r*H)(Cm0)WF/(CLWF)max = −0.1, so the
    /// control line crosses s_h = 0 at (xcg − xLWF)/r*H = +0.1.
    #[test]
    fn xval_fig_3_7_control_line_intercept() {
        let base = example();
        let s = Scissor {
            cm0_wf_high_lift: -0.1 * base.cl_wf_max * base.r_h_star / base.l_mu,
            ..base
        };
        let x_at_zero = s.forward_cg_limit(0.0);
        let x_bar = (x_at_zero - s.x_lwf) * s.l_mu / s.r_h_star;
        assert!((x_bar - 0.1).abs() < 1e-12, "{x_bar}");
    }

    #[test]
    fn closed_form_minimal_tail_matches_bisection() {
        for (cm0, clmax, clh, range) in [
            (-0.35, 2.6, -0.8, 0.3),
            (-0.1, 1.8, -1.2, 0.15),
            (-0.5, 3.2, -0.5, 0.45),
            (-0.2, 2.0, -0.9, 0.05),
        ] {
            let s = Scissor {
                cm0_wf_high_lift: cm0,
                cl_wf_max: clmax,
                cl_h_min: clh,
                ..example()
            };
            let (a, b) = (s.min_sh_over_s(range), s.min_sh_over_s_bisection(range));
            match (a, b) {
                (Some(x), Some(y)) => assert!((x - y).abs() < 1e-9, "{x} vs {y}"),
                (x, y) => assert_eq!(x, y),
            }
        }
    }

    #[test]
    fn minimal_tail_gives_exactly_the_required_range() {
        let s = example();
        let sh = s.min_sh_over_s(0.3).unwrap();
        let (f, a) = s.cg_range(sh);
        assert!((a - f - 0.3).abs() < 1e-9, "{f} {a}");
        // A larger tail admits a larger range.
        let (f2, a2) = s.cg_range(sh * 1.2);
        assert!(a2 - f2 > 0.3);
    }
}
