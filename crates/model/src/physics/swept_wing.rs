//! Swept wings and Mach number: the handbook estimates the lecture leaves out.
//!
//! The lecture's derivative estimates (sections 3.1 and 3.2) are for unswept wings in
//! incompressible flow; section 3.1.8 (Fig. 3.9) says that at higher speeds "the dependence of
//! the aerodynamic derivatives and the neutral point position on the Mach number must be
//! considered". This module holds those corrections, each a closed form from a standard
//! method, written so that **zero sweep and M → 0 give back the lecture's formula exactly**:
//!
//! - lift slopes by Helmbold–Diederich in the DATCOM form (USAF DATCOM 4.1.3.2, Method 1)
//!   with β = √(1 − M²) and the half-chord sweep, and the antisymmetric (roll-type) slope of
//!   `lateral::a_anti` generalised the same way;
//! - slopes *given* in a file are low-speed values and are scaled by the same method's ratio
//!   CLα(M)/CLα(0) (DATCOM applies the ratio the same way to the downwash, 4.4.1);
//! - the sweep terms of the lateral derivatives (DATCOM 5.1.2.1, 7.1.2.2, 7.1.2.3);
//! - a drag polar with wave drag above the critical Mach number (Korn equation with Lock's
//!   fourth-power law, as used by Mason and by Gur, Mason & Schetz 2010).
//!
//! The subsonic methods are valid below [`MACH_LIMIT`]; the analysis refuses to extrapolate.

use std::f64::consts::PI;

/// Highest Mach number the subsonic methods are used at (exclusive).
pub const MACH_LIMIT: f64 = 0.9;

/// Prandtl–Glauert factor β = √(1 − M²) (M < 1).
pub fn beta(mach: f64) -> f64 {
    (1.0 - mach * mach).max(0.0).sqrt()
}

/// Sweep of the n-chord line from that of the m-chord line of a straight-tapered wing
/// (DATCOM 2.2.2): tan Λn = tan Λm − (4/A)·(n − m)·(1 − λ)/(1 + λ). Fractions of the chord
/// (0.25 = quarter chord). Returns Λn [rad].
pub fn sweep_at(sweep_m: f64, m: f64, n: f64, aspect_ratio: f64, taper: f64) -> f64 {
    (sweep_m.tan() - 4.0 / aspect_ratio * (n - m) * (1.0 - taper) / (1.0 + taper)).atan()
}

/// A sweep angle with its trigonometric functions, taken once: the sweep terms below read
/// them for every case, and taking them again in every formula (tan and atan alone) was 3 %
/// of a study run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sweep {
    /// Λ [rad].
    pub angle: f64,
    pub sin: f64,
    pub cos: f64,
    pub tan: f64,
}

impl Sweep {
    /// No sweep.
    pub const ZERO: Sweep = Sweep {
        angle: 0.0,
        sin: 0.0,
        cos: 1.0,
        tan: 0.0,
    };

    pub fn new(angle: f64) -> Sweep {
        Sweep {
            angle,
            sin: angle.sin(),
            cos: angle.cos(),
            tan: angle.tan(),
        }
    }
}

/// A lifting surface as the sweep and Mach corrections see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Aspect ratio A (effective, for a fin with end-plate effect) [-].
    pub aspect_ratio: f64,
    /// Half-chord sweep Λc/2.
    pub sweep_half_chord: Sweep,
    /// Section lift slope clα at low speed [1/rad].
    pub section_slope: f64,
}

impl Surface {
    /// Lift slope — Helmbold–Diederich, DATCOM 4.1.3.2 Eq. (a):
    /// CLα = 2πA / (2 + √(4 + (Aβ/κ)²·(1 + tan²Λc/2/β²))), κ = clα/(2π) (the section slope
    /// at Mach, clα/β, over the thin-aerofoil value 2π/β). Unswept at M = 0 this is
    /// Helmbold's a = πΛ/(1 + √(1 + (πΛ/CLα∞)²)), the estimate used for (CLα)WF.
    pub fn lift_slope(&self, mach: f64) -> f64 {
        let [slope] = self.lift_slopes([mach]);
        slope
    }

    /// [`Surface::lift_slope`] at several Mach numbers (the sweep's tangent taken once).
    pub fn lift_slopes<const N: usize>(&self, machs: [f64; N]) -> [f64; N] {
        let a = self.aspect_ratio;
        let kappa = self.section_slope / (2.0 * PI);
        let t = self.sweep_half_chord.tan;
        let k = (a / kappa).powi(2);
        machs.map(|mach| {
            let b2 = 1.0 - mach * mach;
            2.0 * PI * a / (2.0 + (4.0 + k * (b2 + t * t)).sqrt())
        })
    }

    /// Compressibility factor CLα(M)/CLα(0) of [`Surface::lift_slope`]: how a lift slope
    /// given at low speed grows with Mach number (≥ 1, exactly 1 at M = 0).
    pub fn mach_factor(&self, mach: f64) -> f64 {
        self.lift_slope(mach) / self.lift_slope(0.0)
    }

    /// Lift slope of the antisymmetric (roll-type) loading: the form of `lateral::a_anti`
    /// a_anti = πΛ/(2 + √(4 + (πΛ/CLα∞)²)) is Helmbold's slope of a wing of half the aspect
    /// ratio (each half wing carries one sign of the loading); with sweep and Mach it becomes
    /// a_anti = πΛ/(2 + √(4 + (πΛ/CLα∞)²·(β² + tan²Λc/2))), as in DATCOM 4.1.3.2.
    pub fn antisymmetric_slope(&self, mach: f64) -> f64 {
        let pl = PI * self.aspect_ratio;
        let t = self.sweep_half_chord.tan;
        let b2 = 1.0 - mach * mach;
        pl / (2.0 + (4.0 + (pl / self.section_slope).powi(2) * (b2 + t * t)).sqrt())
    }
}

/// Spanwise centre of lift of a half wing as a fraction of the half span, ȳ/s, by Schrenk's
/// approximation (loading = mean of the elliptic and the planform distribution):
/// ȳ/s = ½·[4/(3π) + (1 + 2λ)/(3(1 + λ))].
pub fn lift_centroid(taper: f64) -> f64 {
    0.5 * (4.0 / (3.0 * PI) + (1.0 + 2.0 * taper) / (3.0 * (1.0 + taper)))
}

/// Dihedral effect of sweep (half-span convention) — the CL·tan Λ term of DATCOM 5.1.2.1:
/// Clβ,Λ = −CL·tan Λc/4·(ȳ/s)·K_MΛ.
///
/// Derivation (simple sweep theory on strips): sideslip β makes the windward half wing's
/// sweep Λ − β and the leeward one's Λ + β; a swept strip's lift at a given angle of attack is
/// ∝ cos Λ (normal dynamic pressure cos²Λ times normal angle of attack α/cos Λ), so each half
/// wing's lift changes by ±(L/2)·tan Λ·β, acting at the lift centroid ȳ: L = −L·tan Λ·β·ȳ.
/// Against the sweep chart of DATCOM 5.1.2.1 (A 4–8, λ 0–1, Λc/2 27–34°) this is within ±13 %
/// (test `clbeta_sweep_against_datcom_chart`). The compressibility factor K_MΛ (the chart
/// of DATCOM 5.1.2.1) is taken as the wing's lift-slope factor CLα(M)/CLα(0), which reproduces
/// the chart at A/cos Λ = 8 within 2 % (test `k_m_lambda_against_datcom_chart`).
pub fn croll_beta_sweep(cl: f64, sweep_quarter_chord: Sweep, taper: f64, k_m_lambda: f64) -> f64 {
    -cl * sweep_quarter_chord.tan * lift_centroid(taper) * k_m_lambda
}

/// Toll & Queijo's sweep factor of the roll damping (NACA TN 1581):
/// (Clp)Λ/(Clp)Λ=0 = (A + 4)·cos Λ/(A + 4 cos Λ), Λ = Λc/4.
pub fn roll_damping_sweep_factor(aspect_ratio: f64, sweep_quarter_chord: Sweep) -> f64 {
    let c = sweep_quarter_chord.cos;
    (aspect_ratio + 4.0) * c / (aspect_ratio + 4.0 * c)
}

/// Sweep and Mach factor of the wing's roll damping: Clp = (Clp)Eq. 3.92 × this factor.
/// The roll-damping loading is the antisymmetric (roll-type) one, so compressibility and the
/// loss of lift slope with sweep enter through the antisymmetric slope's ratio
/// a_anti(M, Λc/2)/a_anti(0, 0) ([`Surface::antisymmetric_slope`], the DATCOM form), and the
/// remaining sweep effect of the damping through Toll & Queijo's factor at Λc/4
/// ([`roll_damping_sweep_factor`]). Exactly 1 unswept at M = 0.
///
/// (DATCOM 7.1.2.2 maps Clp by Prandtl–Glauert, Clp = (κ/β)·f(βA/κ, Λβ); applied to the
/// lecture's lifting-line form it overstates the growth with Mach at low βA, where lifting-line
/// theory itself overstates the damping — by 2 at βA → 0, against slender-wing theory.)
pub fn roll_damping_factor(wing: &Surface, sweep_quarter_chord: Sweep, mach: f64) -> f64 {
    let unswept = Surface {
        sweep_half_chord: Sweep::ZERO,
        ..*wing
    };
    wing.antisymmetric_slope(mach) / unswept.antisymmetric_slope(0.0)
        * roll_damping_sweep_factor(wing.aspect_ratio, sweep_quarter_chord)
}

/// DATCOM 7.1.2.3 compressibility correction of the wing's Clr/CL, with
/// B = √(1 − M² cos²Λ), Λ = Λc/4:
/// [1 + A(1 − B²)/(2B(AB + 2cos Λ)) + (AB + 2cos Λ)/(AB + 4cos Λ)·tan²Λ/8]
/// / [1 + (A + 2cos Λ)/(A + 4cos Λ)·tan²Λ/8]. Exactly 1 at M = 0.
pub fn croll_r_mach_factor(aspect_ratio: f64, sweep_quarter_chord: Sweep, mach: f64) -> f64 {
    let (a, c, t2) = (
        aspect_ratio,
        sweep_quarter_chord.cos,
        sweep_quarter_chord.tan.powi(2),
    );
    let bb = (1.0 - (mach * c).powi(2)).sqrt();
    let num = 1.0
        + a * (1.0 - bb * bb) / (2.0 * bb * (a * bb + 2.0 * c))
        + (a * bb + 2.0 * c) / (a * bb + 4.0 * c) * t2 / 8.0;
    let den = 1.0 + (a + 2.0 * c) / (a + 4.0 * c) * t2 / 8.0;
    num / den
}

/// Rolling moment due to yaw rate from dihedral with sweep, DATCOM 7.1.2.3:
/// ΔClr/Γ = (1/12)·πA sin Λ/(A + 4 cos Λ) per radian of dihedral (span convention);
/// returned in the half-span convention (× 2). Zero for an unswept wing.
pub fn croll_r_dihedral_sweep(aspect_ratio: f64, sweep_quarter_chord: Sweep, dihedral: f64) -> f64 {
    let (s, c) = (sweep_quarter_chord.sin, sweep_quarter_chord.cos);
    2.0 * PI * aspect_ratio * s / (12.0 * (aspect_ratio + 4.0 * c)) * dihedral
}

/// DATCOM 7.1.2.2 for the wing's Cnp/CL at M = 0,
/// −(1/6)·[A + 6(A + cos Λ)(x̄/c̄·tan Λ/A + tan²Λ/12)]/(A + 4 cos Λ), and its Mach correction
/// [(A + 4cos Λ)/(AB + 4cos Λ)]·[(AB + ½(AB + cos Λ)tan²Λ)/(A + ½(A + cos Λ)tan²Λ)],
/// B = √(1 − M² cos²Λ), Λ = Λc/4, x̄/c̄ the wing's aerodynamic centre behind the CG.
/// Returned as the ratio to the method's unswept, incompressible value −A/(6(A + 4)), the
/// factor that carries the lecture's Eq. (3.105) to sweep and Mach (1 in that limit).
pub fn cn_p_factor(aspect_ratio: f64, sweep_quarter_chord: Sweep, mach: f64, x_bar: f64) -> f64 {
    let (a, c, t) = (
        aspect_ratio,
        sweep_quarter_chord.cos,
        sweep_quarter_chord.tan,
    );
    let bb = (1.0 - (mach * c).powi(2)).sqrt();
    let low_speed = (a + 6.0 * (a + c) * (x_bar * t / a + t * t / 12.0)) / (a + 4.0 * c);
    let mach_correction = (a + 4.0 * c) / (a * bb + 4.0 * c)
        * (a * bb + 0.5 * (a * bb + c) * t * t)
        / (a + 0.5 * (a + c) * t * t);
    low_speed * mach_correction / (a / (a + 4.0))
}

/// MDD − Mcrit of Lock's law, (0.1/80)^(1/3): a constant (a `cbrt` per polar evaluation was
/// 2 % of a case's time; the test `lock_offset_is_the_cube_root` checks the digits).
const LOCK_MDD_OFFSET: f64 = 0.107_721_734_501_594_2;

/// Drag polar with compressibility: CD = CD0 + CL²/(πΛe) + CDw(M, CL).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragPolar {
    pub cd0: f64,
    /// 1/(πΛe).
    pub k_induced: f64,
    /// Quarter-chord sweep Λc/4.
    pub sweep_quarter_chord: Sweep,
    /// Section thickness ratio t/c [-].
    pub thickness_ratio: f64,
    /// Aerofoil technology factor κA of the Korn equation (0.87 conventional, 0.95
    /// supercritical).
    pub korn_factor: f64,
}

impl DragPolar {
    /// Drag-divergence Mach number — Korn equation with Mason's sweep extension:
    /// MDD = κA/cosΛ − (t/c)/cos²Λ − CL/(10 cos³Λ).
    pub fn drag_divergence_mach(&self, cl: f64) -> f64 {
        let c = self.sweep_quarter_chord.cos;
        self.korn_factor / c - self.thickness_ratio / (c * c) - cl / (10.0 * c * c * c)
    }

    /// Critical Mach number of Lock's law: Mcrit = MDD − (0.1/80)^(1/3), where the wave
    /// drag's slope ∂CDw/∂M reaches 0.1 (the Boeing definition of MDD).
    pub fn critical_mach(&self, cl: f64) -> f64 {
        self.drag_divergence_mach(cl) - LOCK_MDD_OFFSET
    }

    /// Wave drag — Lock's fourth-power law: CDw = 20 (M − Mcrit)⁴ above Mcrit, 0 below.
    pub fn wave_drag(&self, cl: f64, mach: f64) -> f64 {
        20.0 * (mach - self.critical_mach(cl)).max(0.0).powi(4)
    }

    /// CD at (CL, M).
    pub fn cd(&self, cl: f64, mach: f64) -> f64 {
        self.cd0 + self.k_induced * cl * cl + self.wave_drag(cl, mach)
    }

    /// ∂CD/∂M at constant CL: 80 (M − Mcrit)³ above Mcrit.
    pub fn cd_per_mach(&self, cl: f64, mach: f64) -> f64 {
        80.0 * (mach - self.critical_mach(cl)).max(0.0).powi(3)
    }

    /// ∂CD/∂CL at constant M: 2 k CL + 80 (M − Mcrit)³·∂(−Mcrit)/∂CL with
    /// ∂Mcrit/∂CL = −1/(10 cos³Λ).
    pub fn cd_per_cl(&self, cl: f64, mach: f64) -> f64 {
        let c = self.sweep_quarter_chord.cos;
        2.0 * self.k_induced * cl + self.cd_per_mach(cl, mach) / (10.0 * c * c * c)
    }
}

/// Lift change with speed at constant angle of attack from compressibility (Prandtl–Glauert,
/// CL ∝ 1/β): ∂CL/∂M = CL·M/(1 − M²), the standard estimate of CLu = M·∂CL/∂M
/// (e.g. Nelson, Flight Stability and Automatic Control, 2nd ed., Eq. 3.67). Per Mach.
pub fn cl_per_mach(cl: f64, mach: f64) -> f64 {
    cl * mach / (1.0 - mach * mach)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn unswept_incompressible_slope_is_helmbold() {
        for lam in [2.0, 6.0, 10.0] {
            let s = Surface {
                aspect_ratio: lam,
                sweep_half_chord: Sweep::new(0.0),
                section_slope: 6.0,
            };
            let pl = PI * lam;
            let helmbold = pl / (1.0 + (1.0 + (pl / 6.0_f64).powi(2)).sqrt());
            assert!(close(s.lift_slope(0.0), helmbold, 1e-12));
            let anti = pl / (2.0 + (4.0 + (pl / 6.0_f64).powi(2)).sqrt());
            assert!(close(s.antisymmetric_slope(0.0), anti, 1e-12));
            assert_eq!(s.mach_factor(0.0), 1.0);
        }
    }

    #[test]
    fn sweep_conversion_round_trips_and_is_identity_for_rectangles() {
        let l = sweep_at(0.5, 0.25, 0.5, 8.0, 0.3);
        assert!(close(sweep_at(l, 0.5, 0.25, 8.0, 0.3), 0.5, 1e-12));
        assert!(close(sweep_at(0.4, 0.25, 0.5, 8.0, 1.0), 0.4, 1e-15));
        // a tapered wing's half-chord line is swept less than its quarter-chord line
        assert!(l < 0.5);
    }

    /// DATCOM 5.1.2.1's chart of the compressibility correction K_MΛ of the sweep term
    /// (reproduced in Roskam, Airplane Design Part VI), curve A/cos Λc/2 = 8, values read
    /// second-hand from a published digitisation: K_MΛ = 1.07, 1.19, 1.40 at
    /// M cos Λc/2 = 0.41, 0.61, 0.80. The lift-slope factor
    /// depends on A and Λ only through A/cos Λ and M cos Λ at κ = 1, so any sweep gives the
    /// same curve. Tolerance 3 %.
    #[test]
    fn k_m_lambda_against_datcom_chart() {
        for sweep_deg in [10.0_f64, 30.0, 45.0] {
            let c = sweep_deg.to_radians().cos();
            let wing = Surface {
                aspect_ratio: 8.0 * c,
                sweep_half_chord: Sweep::new(sweep_deg.to_radians()),
                section_slope: 2.0 * PI,
            };
            for (m_cos, chart) in [(0.41, 1.07), (0.61, 1.19), (0.80, 1.40)] {
                let k = wing.mach_factor(m_cos / c);
                assert!(
                    (k / chart - 1.0).abs() < 0.03,
                    "Λ {sweep_deg}°, M cosΛ {m_cos}: {k} vs chart {chart}"
                );
            }
        }
    }

    /// DATCOM 5.1.2.1's chart of (Clβ/CL) due to sweep per degree (span convention), as
    /// reproduced in Roskam Part VI and read second-hand from a published digitisation:
    /// (λ, A, Λc/2, value). The strip estimate,
    /// converted (× 2 for the half span, × 57.3 per radian), is within 15 %.
    #[test]
    fn clbeta_sweep_against_datcom_chart() {
        for (taper, a, sweep_half_deg, chart_per_deg) in [
            (0.5, 8.0, 29.2_f64, -0.00262),
            (0.5, 4.0, 27.4, -0.00214),
            (1.0, 4.0, 30.8, -0.00258),
            (0.0, 8.0, 33.5, -0.00274),
        ] {
            let sweep_c4 = sweep_at(sweep_half_deg.to_radians(), 0.5, 0.25, a, taper);
            let ours_span_per_rad = 0.5 * croll_beta_sweep(1.0, Sweep::new(sweep_c4), taper, 1.0);
            let chart_per_rad = chart_per_deg * 180.0 / PI;
            assert!(
                (ours_span_per_rad / chart_per_rad - 1.0).abs() < 0.15,
                "λ {taper}, A {a}, Λc/2 {sweep_half_deg}°: {ours_span_per_rad} vs {chart_per_rad}"
            );
        }
    }

    /// The vortex-lattice reference figure for an A300-class wing alone (the reference since
    /// the swept-wing methods came in, 672d170, 2026-12-14; A 7.73, Λc/4 28°, λ 0.3, ν 5°,
    /// CL 0.36, low speed): Clβ ≈ −0.23 (half span), the lecture's dihedral term alone
    /// ≈ −0.14. Dihedral (3.99) with the swept antisymmetric slope plus the sweep term: 10 %.
    #[test]
    fn a300_class_wing_clbeta_against_vortex_lattice() {
        let (a, taper, sweep) = (7.73, 0.3, 28f64.to_radians());
        let wing = Surface {
            aspect_ratio: a,
            sweep_half_chord: Sweep::new(sweep_at(sweep, 0.25, 0.5, a, taper)),
            section_slope: 2.0 * PI,
        };
        let dihedral = crate::physics::lateral::croll_beta_dihedral_with(
            wing.antisymmetric_slope(0.0),
            5f64.to_radians(),
        );
        let unswept = crate::physics::lateral::croll_beta_dihedral(a, 2.0 * PI, 5f64.to_radians());
        assert!(
            (unswept + 0.14).abs() < 0.01,
            "lecture's dihedral term {unswept}"
        );
        let total = dihedral + croll_beta_sweep(0.36, Sweep::new(sweep), taper, 1.0);
        assert!((total / -0.23 - 1.0).abs() < 0.10, "wing Clβ {total}");
    }

    /// Roskam, Airplane Flight Dynamics Part I, App. B, Airplane J (Boeing 747-200), as
    /// transcribed: CLα 4.4 at M 0.65 and 5.5 at M 0.90, a rise of 25 %; the Helmbold–DATCOM factor of the 747 wing (A 6.96, Λc/4 37.5°,
    /// λ 0.25) gives the same rise within 8 %. And it grows with Mach at every sweep.
    #[test]
    fn lift_slope_rise_with_mach_against_747_data() {
        let (a, taper) = (6.96, 0.25);
        let wing = Surface {
            aspect_ratio: a,
            sweep_half_chord: Sweep::new(sweep_at(37.5f64.to_radians(), 0.25, 0.5, a, taper)),
            section_slope: 0.95 * 2.0 * PI,
        };
        let rise = wing.lift_slope(0.90) / wing.lift_slope(0.65);
        assert!((rise / 1.25 - 1.0).abs() < 0.08, "rise {rise}");
        for sweep_deg in [0.0_f64, 20.0, 40.0, 60.0] {
            let w = Surface {
                sweep_half_chord: Sweep::new(sweep_deg.to_radians()),
                ..wing
            };
            let slopes: Vec<f64> = (0..18).map(|i| w.lift_slope(0.05 * i as f64)).collect();
            assert!(slopes.windows(2).all(|p| p[1] > p[0]), "Λ {sweep_deg}°");
        }
    }

    #[test]
    fn handbook_factors_are_one_unswept_at_low_speed() {
        for a in [3.0, 7.0, 12.0] {
            let wing = Surface {
                aspect_ratio: a,
                sweep_half_chord: Sweep::new(0.0),
                section_slope: 6.0,
            };
            assert!((roll_damping_factor(&wing, Sweep::new(0.0), 0.0) - 1.0).abs() < 1e-15);
            assert!((croll_r_mach_factor(a, Sweep::new(0.0), 0.0) - 1.0).abs() < 1e-15);
            assert!((cn_p_factor(a, Sweep::new(0.0), 0.0, 0.3) - 1.0).abs() < 1e-14);
            assert_eq!(croll_r_dihedral_sweep(a, Sweep::new(0.0), 0.1), 0.0);
            assert_eq!(croll_beta_sweep(0.5, Sweep::new(0.0), 0.5, 1.0), 0.0);
            // sweep lowers the roll damping (Toll & Queijo), Mach raises it
            let swept = Surface {
                sweep_half_chord: Sweep::new(0.5),
                ..wing
            };
            assert!(roll_damping_factor(&swept, Sweep::new(0.55), 0.0) < 1.0);
            assert!(roll_damping_factor(&wing, Sweep::new(0.0), 0.7) > 1.0);
        }
        // Lifting-line limit Λ → ∞ of the roll-damping sweep factor: cos Λ (strip theory).
        assert!((roll_damping_sweep_factor(1e9, Sweep::new(0.6)) - 0.6f64.cos()).abs() < 1e-6);
        // Schrenk centroid between the elliptic 4/(3π) and the rectangle's 1/2
        assert!(lift_centroid(1.0) > 4.0 / (3.0 * PI) && lift_centroid(1.0) < 0.5);
    }

    #[test]
    fn lock_offset_is_the_cube_root() {
        assert!((LOCK_MDD_OFFSET - (0.1_f64 / 80.0).cbrt()).abs() <= f64::EPSILON * 0.11);
        assert!((LOCK_MDD_OFFSET.powi(3) - 0.1 / 80.0).abs() < 1e-18);
    }

    #[test]
    fn lock_law_slope_is_one_tenth_at_drag_divergence() {
        let p = DragPolar {
            cd0: 0.02,
            k_induced: 0.05,
            sweep_quarter_chord: Sweep::new(28f64.to_radians()),
            thickness_ratio: 0.105,
            korn_factor: 0.95,
        };
        let mdd = p.drag_divergence_mach(0.5);
        assert!(close(p.cd_per_mach(0.5, mdd), 0.1, 1e-12));
        // wave drag ≈ 0.0027 at MDD, none well below it
        assert!(close(
            p.wave_drag(0.5, mdd),
            20.0 * (0.1_f64 / 80.0).powf(4.0 / 3.0),
            1e-15
        ));
        assert_eq!(p.wave_drag(0.5, 0.5), 0.0);
        // derivative checks by central differences
        let (m, cl, h) = (mdd + 0.02, 0.5, 1e-6);
        let dm = (p.cd(cl, m + h) - p.cd(cl, m - h)) / (2.0 * h);
        let dcl = (p.cd(cl + h, m) - p.cd(cl - h, m)) / (2.0 * h);
        assert!(close(dm, p.cd_per_mach(cl, m), 1e-7));
        assert!(close(dcl, p.cd_per_cl(cl, m), 1e-7));
    }
}
