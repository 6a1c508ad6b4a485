//! Identities that must hold for any realistic aircraft (proptest).

use crate::common::*;
use proptest::prelude::*;
use stabsweep::conventions::{
    LateralReference as L, PitchRateReference as P, convert_lateral, convert_pitch_rate,
};
use stabsweep::physics::longitudinal::Longitudinal;
use stabsweep::physics::tail_sizing::Scissor;

/// Realistic random wing-fuselage + tail combinations (light aircraft to transports).
fn longitudinal() -> impl Strategy<Value = Longitudinal> {
    (
        (
            5.0..400.0f64,
            3.0..12.0f64,
            3.5..6.0f64,
            0.1..0.3f64,
            -0.15..0.0f64,
        ),
        (
            0.12..0.35f64,
            2.5..5.0f64,
            2.5..4.5f64,
            0.2..0.5f64,
            0.8..1.0f64,
        ),
        (-4.0..2.0f64, 0.3..0.7f64, -0.4..0.0f64, -0.9..-0.2f64),
    )
        .prop_map(
            |(
                (s, ar, a_wf, x_lwf, cm0),
                (sh_ratio, arm_over_mac, a_h, deps, q),
                (inc_deg, tau, ch_a, ch_e),
            )| {
                let b = (s * ar).sqrt();
                let l_mu = s / b;
                Longitudinal {
                    s,
                    l_mu,
                    cl_alpha_wf: a_wf,
                    x_lwf,
                    cm0_wf: cm0,
                    s_h: sh_ratio * s,
                    r_h_star: arm_over_mac * l_mu,
                    cl_alpha_h: a_h,
                    downwash_gradient: deps,
                    alpha_d0: 0.0,
                    q_ratio: q,
                    incidence: inc_deg.to_radians(),
                    tau_eta: tau,
                    ch_alpha: ch_a,
                    ch_eta: ch_e,
                }
            },
        )
}

fn scissor_of(l: &Longitudinal, sigma: f64, cm0_hl: f64, cl_max: f64, cl_h_min: f64) -> Scissor {
    Scissor {
        cl_alpha_wf: l.cl_alpha_wf,
        cl_alpha_h: l.cl_alpha_h,
        downwash_gradient: l.downwash_gradient,
        q_ratio: l.q_ratio,
        r_h_star: l.r_h_star,
        l_mu: l.l_mu,
        x_lwf: l.x_lwf,
        min_static_margin: sigma,
        cm0_wf_high_lift: cm0_hl,
        cl_wf_max: cl_max,
        cl_h_min,
    }
}

/// Bisection for a root of f on [lo, hi] (f changes sign there).
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn prop_neutral_point_does_not_move_with_cg(l in longitudinal(), x1 in -0.2..0.8f64, x2 in -0.2..0.8f64) {
        // Via Eq. (3.16): xnp = xcg − Cmα/CLα at any CG is the same point.
        let np1 = x1 - l.cm_alpha(x1) / l.cl_alpha();
        let np2 = x2 - l.cm_alpha(x2) / l.cl_alpha();
        prop_assert!((np1 - np2).abs() < 1e-12);
        prop_assert!((np1 - l.x_np()).abs() < 1e-12);
    }

    #[test]
    fn prop_cm_alpha_is_minus_cl_alpha_times_margin(l in longitudinal(), x in -0.2..0.8f64) {
        let sigma = l.x_np() - x;
        prop_assert!((l.cm_alpha(x) + l.cl_alpha() * sigma).abs() < 1e-12);
        prop_assert!(l.cm_alpha(l.x_np()).abs() < 1e-12, "Cmα = 0 at xcg = xnp");
    }

    #[test]
    fn prop_free_elevator_points_lie_ahead(l in longitudinal(), x in 0.0..0.5f64, mu in 20.0..400.0f64) {
        prop_assume!(l.delta_free() < 1.0);
        prop_assert!(l.x_np_free() < l.x_np());
        let cm_q = l.cm_q(x);
        let x_mp = stabsweep::physics::longitudinal::x_mp(l.x_np(), cm_q, mu);
        let x_mp_free = stabsweep::physics::longitudinal::x_mp(l.x_np_free(), l.delta_free() * cm_q, mu);
        prop_assert!(x_mp_free < x_mp);
        prop_assert!(x_mp > l.x_np(), "manoeuvre point aft of the neutral point (Cmq < 0)");
    }

    #[test]
    fn prop_stability_line_matches_root_search(l in longitudinal(), x in 0.0..0.6f64, sigma in 0.0..0.15f64) {
        // Closed form (3.24) vs bisection on the neutral point (3.17) of a resized tail.
        let sc = scissor_of(&l, sigma, -0.2, 2.0, -0.8);
        let Some(closed) = sc.sh_over_s_stability(x) else { return Ok(()); };
        prop_assume!(closed > 1e-3 && closed < 3.0);
        let np_minus_target = |sh: f64| Longitudinal { s_h: sh * l.s, ..l }.x_np() - (x + sigma);
        let root = bisect(np_minus_target, 0.0, 5.0);
        prop_assert!((root - closed).abs() < 1e-9 * closed.max(1.0), "{root} vs {closed}");
    }

    #[test]
    fn prop_control_line_matches_root_search(l in longitudinal(), x in -0.2..0.5f64, cm0 in -0.5..-0.05f64, clmax in 1.2..3.0f64, clh in -1.2..-0.4f64) {
        // Closed form (3.25) vs bisection on the moment balance of the same equation.
        let sc = scissor_of(&l, 0.05, cm0, clmax, clh);
        let Some(closed) = sc.sh_over_s_control(x) else { return Ok(()); };
        prop_assume!(closed > 1e-3 && closed < 3.0);
        let d = (x - l.x_lwf) * l.l_mu;
        let cm = |sh: f64| cm0 + clmax * d / l.l_mu - clh * l.q_ratio * sh * (l.r_h_star - d) / l.l_mu;
        let root = bisect(cm, 0.0, 5.0);
        prop_assert!((root - closed).abs() < 1e-9 * closed.max(1.0), "{root} vs {closed}");
        // And the inverse line gives back the CG.
        prop_assert!((sc.forward_cg_limit(closed) - x).abs() < 1e-9);
    }

    #[test]
    fn prop_span_half_span_round_trip(x in -10.0..10.0f64) {
        let h = convert_lateral(x, L::Span, L::HalfSpan);
        prop_assert!((h - 2.0 * x).abs() < 1e-15);
        prop_assert!((convert_lateral(h, L::HalfSpan, L::Span) - x).abs() < 1e-15);
        let q = convert_pitch_rate(x, P::HalfMac, P::Mac);
        prop_assert!((convert_pitch_rate(q, P::Mac, P::HalfMac) - x).abs() < 1e-15);
    }
}

/// A given derivative really replaces its estimate, in the JSON as in the physics.
#[test]
fn prop_given_derivative_replaces_estimate() {
    let base_text = aircraft_text("a300.toml");
    let base = analyze(&load(&base_text, &[]));
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(64));
    let names = [
        "cl_alpha",
        "cm_alpha",
        "cm_q",
        "cl_eta",
        "cm_eta",
        "cm_0",
        "cy_beta",
        "croll_beta",
        "cn_beta",
        "cy_p",
        "croll_p",
        "cn_p",
        "cy_r",
        "croll_r",
        "cn_r",
        "cy_xi",
        "croll_xi",
        "cn_xi",
        "cy_zeta",
        "croll_zeta",
        "cn_zeta",
        "cm_alpha_dot",
        "cl_alpha_dot",
    ];
    runner
        .run(&(0..names.len(), 0.05..2.0f64, prop::bool::ANY), |(i, v, us)| {
            let name = names[i];
            let value = if name.starts_with("cm") || name.starts_with("croll") || name.contains("beta") && !name.starts_with("cn") { -v } else { v };
            let lat = if us { "span" } else { "half_span" };
            let pitch = if us { "half_mac" } else { "mac" };
            let text = format!(
                "{base_text}\n[derivatives]\nlateral_reference = \"{lat}\"\npitch_rate_reference = \"{pitch}\"\n{name} = {value}\n"
            );
            let a = analyze(&load(&text, &[]));
            let json = serde_json::to_value(&a).unwrap();
            let factor = if stabsweep::conventions::LATERAL_MOMENT_DERIVATIVES.contains(&name) && us {
                2.0
            } else if stabsweep::conventions::PITCH_RATE_DERIVATIVES.contains(&name) && us {
                0.5
            } else {
                1.0
            };
            let got = json[name].as_f64().unwrap();
            prop_assert!((got - value * factor).abs() < 1e-12, "{name}: {got} vs {}", value * factor);
            prop_assert!(a.given_derivatives.contains(&name));
            if name == "cm_alpha" {
                // The static margin follows the given Cmα: σ = −Cmα/CLα (Eq. 3.18).
                prop_assert!((a.static_margin + value / a.cl_alpha).abs() < 1e-12);
            }
            Ok(())
        })
        .unwrap();
    assert!(base.given_derivatives.is_empty());
}
