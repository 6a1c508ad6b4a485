//! Reference conventions of dimensionless derivatives and their conversion (see
//! `docs/conventions.md`).
//!
//! stabsweep uses the lecture's normalisation throughout:
//! - longitudinal coefficients on S and lµ, rates q·lµ/V and α̇·lµ/V (Eq. 3.37);
//! - lateral coefficients on S and the half span s = b/2 (Cl = L/(q̄Ss), Cn = N/(q̄Ss)),
//!   rates p·s/V, r·s/V (= p·b/2V).
//!
//! US texts reference Cl and Cn to the span b and pitch rates to q·c/2V. Hence
//! `croll_*`, `cn_*` (lecture) = 2 × US, and `cm_q`, `cl_q`, `cm_alpha_dot`, `cl_alpha_dot`
//! (lecture) = ½ × US; `cy_*` and the rate normalisation p·b/2V are the same in both.

/// Reference length of rolling- and yawing-moment coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LateralReference {
    /// The lecture's: Cl = L/(q̄ S s), s = b/2.
    HalfSpan,
    /// US texts: Cl = L/(q̄ S b).
    Span,
}

/// Normalisation of pitch-rate and α̇ derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PitchRateReference {
    /// The lecture's: q·lµ/V.
    Mac,
    /// US texts: q·c/(2V).
    HalfMac,
}

impl LateralReference {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "half_span" => Some(Self::HalfSpan),
            "span" => Some(Self::Span),
            _ => None,
        }
    }
    /// Factor that turns a moment derivative referenced to `self` into one referenced to the
    /// half span: Cl·q̄Sb = Cl'·q̄S(b/2) ⇒ Cl' = 2·Cl.
    pub fn factor_to_half_span(self) -> f64 {
        match self {
            Self::HalfSpan => 1.0,
            Self::Span => 2.0,
        }
    }
}

impl PitchRateReference {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "mac" => Some(Self::Mac),
            "half_mac" => Some(Self::HalfMac),
            _ => None,
        }
    }
    /// Factor that turns a rate derivative normalised by `self` into the lecture's q·lµ/V:
    /// Cmq'·(q c/2V) = Cmq·(q c/V) ⇒ Cmq = Cmq'/2.
    pub fn factor_to_mac(self) -> f64 {
        match self {
            Self::Mac => 1.0,
            Self::HalfMac => 0.5,
        }
    }
}

/// Derivative names whose value depends on the lateral reference length.
pub const LATERAL_MOMENT_DERIVATIVES: &[&str] = &[
    "croll_beta",
    "croll_p",
    "croll_r",
    "croll_xi",
    "croll_zeta",
    "cn_beta",
    "cn_p",
    "cn_r",
    "cn_xi",
    "cn_zeta",
];

/// Derivative names whose value depends on the pitch-rate normalisation.
pub const PITCH_RATE_DERIVATIVES: &[&str] = &["cm_q", "cl_q", "cm_alpha_dot", "cl_alpha_dot"];

/// Converts a rolling/yawing-moment derivative between lateral references.
pub fn convert_lateral(value: f64, from: LateralReference, to: LateralReference) -> f64 {
    value * from.factor_to_half_span() / to.factor_to_half_span()
}

/// Converts a pitch-rate derivative between normalisations.
pub fn convert_pitch_rate(value: f64, from: PitchRateReference, to: PitchRateReference) -> f64 {
    value * from.factor_to_mac() / to.factor_to_mac()
}
