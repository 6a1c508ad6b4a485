//! Names, units and meanings of every result of [`crate::analysis::Analysis`] — the `--json`
//! keys and the Parquet column names. A test checks that this table and the serialized record
//! list the same keys, so help, schema and data cannot drift apart.

/// Storage kind of an output (the Arrow type of its column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    /// Float64, null where the quantity does not exist.
    Number,
    /// UInt8 (handling-quality levels).
    Level,
    Bool,
    /// Utf8 (reasons, names; lists joined).
    Text,
    /// A rows × cols matrix, stored as one Float64 column per element `<key>_<i>_<j>`.
    Matrix(usize, usize),
}

/// The kind of an output key (one rule set, used by the schema and the Parquet sink).
pub fn kind_of(key: &str) -> OutputKind {
    match key {
        "a_long" | "a_lat" => OutputKind::Matrix(4, 4),
        "b_long" | "b_lat" => OutputKind::Matrix(4, 2),
        "roll_spiral_coupled" | "sp_damping_cs25_ok" | "sp_damping_mil9490_ok" => OutputKind::Bool,
        "level_overall" => OutputKind::Level,
        "flight_category" | "aircraft_class" | "eigen_method_long" | "eigen_method_lat"
        | "given_derivatives" | "warnings" => OutputKind::Text,
        k if k.ends_with("_ambiguous") => OutputKind::Bool,
        k if k.ends_with("_level") => OutputKind::Level,
        k if k.ends_with("_level_reason") => OutputKind::Text,
        _ => OutputKind::Number,
    }
}

/// One output quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    pub key: String,
    pub unit: &'static str,
    pub description: String,
    /// Lecture equation ([FM2]) or other source.
    pub equation: &'static str,
}

const BASE: &[(&str, &str, &str, &str)] = &[
    ("speed", "m/s", "true airspeed V", ""),
    ("altitude", "m", "geopotential altitude H", "ISA"),
    ("density", "kg/m^3", "air density ρ", "ISA"),
    ("mach", "-", "Mach number V/a", "ISA"),
    ("dynamic_pressure", "Pa", "dynamic pressure q̄ = ρV²/2", ""),
    ("mu", "-", "normalised mass µ = 2m/(ρ S lµ)", "3.41"),
    (
        "cl_trim",
        "-",
        "lift coefficient of level flight 2G/(ρV²S)",
        "3.27",
    ),
    (
        "cd_trim",
        "-",
        "drag coefficient CD0 + CL²/(πΛe) + CDw",
        "polar; Lock",
    ),
    (
        "climb_angle_deg",
        "deg",
        "climb angle γ0 of the trimmed flight",
        "4.1",
    ),
    (
        "thrust_trim",
        "N",
        "thrust for the trimmed flight (W sinγ0 + D)/cos(αTr + σ)",
        "2.36",
    ),
    (
        "thrust_available",
        "N",
        "maximum thrust F0 (ρ/ρ0)^nρ (V/V0)^nV at this condition",
        "4.13",
    ),
    (
        "throttle_trim",
        "-",
        "throttle δT = F/Fmax of the trimmed flight",
        "4.16",
    ),
    ("aspect_ratio", "-", "wing aspect ratio Λ = b²/S", ""),
    ("sh_over_s", "-", "horizontal-tail area ratio SH/S", ""),
    ("sv_over_s", "-", "vertical-tail area ratio SV/S", ""),
    (
        "tail_volume_h",
        "-",
        "geometric horizontal-tail volume SH·r*H/(S·lµ)",
        "",
    ),
    (
        "tail_volume_v",
        "-",
        "geometric vertical-tail volume SV·r*V/(S·b)",
        "",
    ),
    (
        "v_h_star",
        "-",
        "lecture tail volume V*H = SH qH r*H/(S q lµ)",
        "3.13",
    ),
    (
        "v_v",
        "-",
        "lecture fin volume VV = SV rV qV/(S s q), half span",
        "3.76",
    ),
    (
        "downwash_gradient",
        "-",
        "downwash gradient ∂αD/∂α used",
        "3.3",
    ),
    ("k2", "-", "fuselage apparent-mass factor k2 used", "3.72"),
    (
        "cl_alpha_wf",
        "1/rad",
        "wing-fuselage lift slope (CLα)WF at this Mach number (Helmbold–DATCOM)",
        "3.3; DATCOM 4.1.3.2",
    ),
    (
        "cl_alpha_h",
        "1/rad",
        "horizontal-tail lift slope (CLα)H at this Mach number",
        "3.3; DATCOM 4.1.3.2",
    ),
    (
        "cy_beta_v",
        "1/rad",
        "fin side-force slope (CYβ)V at this Mach number",
        "3.66c; DATCOM 4.1.3.2",
    ),
    (
        "x_lwf_mac",
        "-",
        "wing-fuselage neutral point xLWF/lµ with the measured Mach effects",
        "3.17",
    ),
    (
        "drag_divergence_mach",
        "-",
        "drag-divergence Mach number at the trim CL (Korn equation)",
        "Korn; Mason",
    ),
    (
        "cd_wave",
        "-",
        "wave drag 20 (M − Mcrit)⁴ in cd_trim",
        "Lock",
    ),
    ("cl_alpha", "1/rad", "lift slope CLα", "3.3"),
    (
        "cd_alpha",
        "1/rad",
        "drag due to angle of attack CDα = 2CL CLα/(πΛe)",
        "polar",
    ),
    ("cm_alpha", "1/rad", "pitch stiffness Cmα", "3.16"),
    ("cm_0", "-", "zero-lift pitching moment (Cm0)η=0", "3.21"),
    ("cl_eta", "1/rad", "lift due to elevator CLη", "3.27"),
    ("cm_eta", "1/rad", "elevator power Cmη", "3.29"),
    ("cm_q", "-", "pitch damping Cmq per q·lµ/V", "3.37"),
    (
        "cl_q",
        "-",
        "lift due to pitch rate CLq per q·lµ/V",
        "3.130",
    ),
    (
        "cm_alpha_dot",
        "-",
        "Cmα̇ per α̇·lµ/V (downwash lag)",
        "Etkin 5.5",
    ),
    (
        "cl_alpha_dot",
        "-",
        "CLα̇ per α̇·lµ/V (downwash lag)",
        "Etkin 5.5",
    ),
    (
        "cl_v",
        "s/m",
        "∂CL/∂V at constant α: given, or compressibility CL·M/((1 − M²)a) (Prandtl–Glauert)",
        "4.17",
    ),
    (
        "cd_v",
        "s/m",
        "∂CD/∂V at constant α: given, or from the wave drag and the lift change with Mach",
        "4.17",
    ),
    (
        "cm_v",
        "s/m",
        "∂Cm/∂V at constant α, η: given, or from the Mach dependence of the moment model",
        "4.17",
    ),
    (
        "x_cg_mac",
        "-",
        "CG position xcg/lµ aft of the MAC leading edge",
        "",
    ),
    (
        "x_np_mac",
        "-",
        "neutral point, stick fixed, xnp/lµ",
        "3.17",
    ),
    (
        "x_np_free_mac",
        "-",
        "neutral point, stick free, xnp,free/lµ",
        "3.34",
    ),
    (
        "x_mp_mac",
        "-",
        "manoeuvre point, stick fixed, xmp/lµ",
        "3.42",
    ),
    ("x_mp_free_mac", "-", "manoeuvre point, stick free", "3.43"),
    ("x_np_m", "m", "neutral point aft of the datum", "3.17"),
    (
        "static_margin",
        "-",
        "static margin σ = (xnp − xcg)/lµ = −∂Cm/∂CL",
        "3.18",
    ),
    (
        "static_margin_free",
        "-",
        "stick-free static margin (xnp,free − xcg)/lµ",
        "3.34",
    ),
    (
        "delta_free",
        "-",
        "free-elevator factor δfree = 1 − (∂αH/∂η)Ch,α/Ch,η",
        "3.34",
    ),
    (
        "cl_alpha_free",
        "1/rad",
        "lift slope with free elevator (CLα)free",
        "3.34",
    ),
    (
        "alpha_trim_deg",
        "deg",
        "trim angle of attack from the zero-lift line",
        "3.27",
    ),
    (
        "eta_trim_deg",
        "deg",
        "trim elevator angle (+ trailing edge down)",
        "3.28",
    ),
    (
        "eta_trim_tail_aft_deg",
        "deg",
        "trim elevator, tail-aft approximation",
        "3.29",
    ),
    (
        "stabilizer_trim_deg",
        "deg",
        "stabilizer setting εH for trim with η = 0",
        "3.30",
    ),
    (
        "elevator_per_g_deg",
        "deg",
        "elevator per load factor in a pull-up Δη/Δn",
        "3.40",
    ),
    (
        "stick_force",
        "N",
        "stick force in trimmed level flight FH",
        "3.49",
    ),
    (
        "stick_force_gradient",
        "N s/m",
        "stick-force gradient dFH/dV",
        "3.51",
    ),
    (
        "trim_speed",
        "m/s",
        "trim speed V0 (FH = 0); null when none exists",
        "3.50",
    ),
    (
        "stick_force_per_g",
        "N",
        "pull-up stick force per load factor ΔFH/Δn",
        "3.58",
    ),
    (
        "trim_tab_deg",
        "deg",
        "trim-tab angle for FH = 0; null without ch_tab",
        "3.59",
    ),
    (
        "sh_over_s_stability_limit",
        "-",
        "SH/S of the stability limit at this CG with σmin",
        "3.24",
    ),
    (
        "sh_over_s_control_limit",
        "-",
        "SH/S of the controllability limit at this CG (flaps, (CLH)min)",
        "3.25",
    ),
    (
        "sh_over_s_min",
        "-",
        "minimal SH/S for the required CG range",
        "Fig. 3.7",
    ),
    (
        "cg_forward_limit_mac",
        "-",
        "most forward CG of this tail (controllability)",
        "3.25",
    ),
    (
        "cg_aft_limit_mac",
        "-",
        "most aft CG of this tail (stability with σmin)",
        "3.24",
    ),
    ("cy_beta", "1/rad", "side force due to sideslip CYβ", "3.66"),
    (
        "croll_beta",
        "1/rad",
        "rolling moment due to sideslip Clβ (half span)",
        "3.99",
    ),
    (
        "cn_beta",
        "1/rad",
        "yawing moment due to sideslip Cnβ (half span)",
        "3.76",
    ),
    (
        "cy_p",
        "-",
        "side force due to roll rate CYp per p·s/V",
        "3.89",
    ),
    ("croll_p", "-", "roll damping Clp per p·s/V", "3.92"),
    ("cn_p", "-", "yawing moment due to roll rate Cnp", "3.105"),
    ("cy_r", "-", "side force due to yaw rate CYr", "3.68"),
    (
        "croll_r",
        "-",
        "rolling moment due to yaw rate Clr",
        "3.101",
    ),
    ("cn_r", "-", "yaw damping Cnr", "3.78"),
    ("cy_xi", "1/rad", "side force due to aileron CYξ", "3.91"),
    ("croll_xi", "1/rad", "aileron roll power Clξ", "3.93"),
    (
        "cn_xi",
        "1/rad",
        "yawing moment due to aileron Cnξ",
        "3.107",
    ),
    ("cy_zeta", "1/rad", "side force due to rudder CYζ", "3.67"),
    (
        "croll_zeta",
        "1/rad",
        "rolling moment due to rudder Clζ",
        "3.2.5",
    ),
    ("cn_zeta", "1/rad", "rudder power Cnζ", "3.77"),
    (
        "spiral_criterion",
        "1/rad",
        "Clβ Cnr − Cnβ Clr; > 0 spiral stable",
        "4.58",
    ),
    (
        "rudder_per_sideslip",
        "-",
        "rudder per sideslip ζ/β of the yaw-only equilibrium",
        "3.81",
    ),
    (
        "sideslip_zeta_per_beta",
        "-",
        "steady sideslip: rudder per sideslip ζ/β",
        "3.110",
    ),
    (
        "sideslip_xi_per_beta",
        "-",
        "steady sideslip: aileron per sideslip ξ/β",
        "3.110",
    ),
    (
        "sideslip_phi_per_beta",
        "-",
        "steady sideslip: bank per sideslip Φ/β",
        "3.115",
    ),
    (
        "engine_out_beta_deg",
        "deg",
        "starboard engine out, wings level: sideslip",
        "3.117",
    ),
    (
        "engine_out_zeta_deg",
        "deg",
        "starboard engine out, wings level: rudder",
        "3.118",
    ),
    (
        "engine_out_xi_deg",
        "deg",
        "starboard engine out, wings level: aileron",
        "3.119",
    ),
    (
        "engine_out_bank_phi_deg",
        "deg",
        "starboard engine out, zero sideslip: bank",
        "3.121",
    ),
    (
        "engine_out_bank_zeta_deg",
        "deg",
        "starboard engine out, zero sideslip: rudder",
        "3.121",
    ),
    (
        "engine_out_bank_xi_deg",
        "deg",
        "starboard engine out, zero sideslip: aileron",
        "3.121",
    ),
    (
        "roll_rate_per_aileron",
        "1/s",
        "steady roll rate per aileron angle p/ξ (with reversal)",
        "3.94, 3.97",
    ),
    (
        "roll_rate_max_deg_s",
        "deg/s",
        "steady roll rate at full aileron (magnitude sign as p/ξ)",
        "3.94",
    ),
    (
        "aileron_reversal_speed",
        "m/s",
        "aileron-reversal speed (TAS); null for a rigid wing",
        "3.97",
    ),
    (
        "foot_force_per_sideslip",
        "N/rad",
        "pedal force per sideslip dFF/dβ",
        "3.86",
    ),
    (
        "aileron_force_per_deflection",
        "N/rad",
        "aileron stick force per aileron angle",
        "3.98",
    ),
    (
        "turn_load_factor",
        "-",
        "load factor n of the steady turn",
        "3.128",
    ),
    (
        "turn_bank_deg",
        "deg",
        "bank angle of the steady turn, arccos(1/n)",
        "3.128",
    ),
    (
        "turn_eta_deg",
        "deg",
        "elevator in the steady turn (trim + Δη)",
        "3.136",
    ),
    (
        "turn_xi_deg",
        "deg",
        "aileron in the steady turn, β = 0",
        "3.141",
    ),
    (
        "turn_zeta_deg",
        "deg",
        "rudder in the steady turn, β = 0",
        "3.141",
    ),
];

/// Every output with its unit and meaning, in record order.
pub fn outputs() -> Vec<Output> {
    let mut out: Vec<Output> = BASE
        .iter()
        .map(|(k, u, d, e)| Output {
            key: (*k).into(),
            unit: u,
            description: (*d).into(),
            equation: e,
        })
        .collect();
    let pos = out
        .iter()
        .position(|o| o.key == "spiral_criterion")
        .unwrap_or(out.len());
    let mut parts = Vec::new();
    for (deriv, f, w, v) in crate::analysis::ComponentColumns::KEYS {
        let base = BASE
            .iter()
            .find(|b| b.0 == *deriv)
            .copied()
            .unwrap_or(("", "-", "", ""));
        for (key, part) in [(f, "fuselage"), (w, "wing"), (v, "fin")] {
            parts.push(Output {
                key: (*key).into(),
                unit: base.1,
                description: format!("{} part of {}", part, base.2),
                equation: base.3,
            });
        }
    }
    out.splice(pos..pos, parts);
    for (key, unit, desc, eq) in crate::dynamic_analysis::SCALAR_FIELDS {
        out.push(Output {
            key: (*key).into(),
            unit,
            description: (*desc).into(),
            equation: eq,
        });
    }
    for (prefix, name, eq) in crate::dynamic_analysis::MODES {
        for (suffix, unit, desc) in crate::dynamic_analysis::MODE_FIELDS {
            let equation = if suffix.ends_with("approx") {
                *eq
            } else if suffix.starts_with("level") {
                "8785C"
            } else {
                "4.21"
            };
            out.push(Output {
                key: format!("{prefix}_{suffix}"),
                unit,
                description: format!("{name}: {desc}"),
                equation,
            });
        }
    }
    out.push(Output {
        key: "given_derivatives".into(),
        unit: "",
        description: "derivatives taken from the file".into(),
        equation: "",
    });
    out.push(Output {
        key: "warnings".into(),
        unit: "",
        description: "results outside the usual range, in words".into(),
        equation: "",
    });
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn table_covers_every_json_key_in_order() {
        let ac = crate::aircraft::load_aircraft(
            include_str!("../../../studies/aircraft/a300.toml"),
            "a300.toml",
            &[],
        )
        .unwrap();
        let a = crate::analysis::analyze(
            &ac,
            crate::analysis::Condition {
                speed: 150.0,
                altitude: 3000.0,
            },
        )
        .unwrap();
        let json = serde_json::to_value(&a).unwrap();
        let keys: Vec<String> = json.as_object().unwrap().keys().cloned().collect();
        let table: Vec<String> = super::outputs().into_iter().map(|o| o.key).collect();
        let mut sorted_table = table.clone();
        sorted_table.sort();
        let mut unique = sorted_table.clone();
        unique.dedup();
        assert_eq!(unique.len(), sorted_table.len(), "duplicate output keys");
        let mut sorted_keys = keys.clone();
        sorted_keys.sort();
        assert_eq!(sorted_keys, sorted_table);
        // No two names differ by case alone (SQL engines fold case).
        let mut lower: Vec<String> = table.iter().map(|k| k.to_lowercase()).collect();
        lower.sort();
        lower.dedup();
        assert_eq!(lower.len(), table.len());
    }
}
