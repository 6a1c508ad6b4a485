//! Typed accessors of every result column: the collector's fast path from an [`Analysis`] to
//! Arrow arrays. Each written column gets one small function that reads its field, so a row
//! costs one call and one push per written column, whatever the record's size (the serde walk
//! over the flattened record cost ~30 ns per written column and visited every unwritten one).
//!
//! The serialized record (`analyze --json`) stays the definition of the keys and their values:
//! `tests/it/study.rs` reads every column both ways on real analyses and requires equality, and
//! [`getter`] answering `None` for a schema column is an error at study start, so the two
//! cannot drift apart.

use crate::analysis::{Analysis, ComponentColumns};
use crate::dynamic_analysis::{MODE_FIELDS, MODES, ModeColumns};
use std::fmt::Write;

/// Reads a nullable number column.
pub type Num = Box<dyn Fn(&Analysis) -> Option<f64> + Send + Sync>;
/// Reads a level (UInt8) column.
pub type Level = Box<dyn Fn(&Analysis) -> Option<u8> + Send + Sync>;
/// Reads a Boolean column.
pub type Flag = Box<dyn Fn(&Analysis) -> bool + Send + Sync>;
/// Appends a text column's value to the buffer (the record has no null texts).
pub type Text = Box<dyn Fn(&Analysis, &mut String) + Send + Sync>;

/// Reads one column's value of a record.
pub enum Getter {
    Num(Num),
    Level(Level),
    Bool(Flag),
    Text(Text),
}

/// `f64` and `Option<f64>` fields as a nullable number.
trait AsNum {
    fn num(&self) -> Option<f64>;
}

impl AsNum for f64 {
    #[inline]
    fn num(&self) -> Option<f64> {
        Some(*self)
    }
}

impl AsNum for Option<f64> {
    #[inline]
    fn num(&self) -> Option<f64> {
        *self
    }
}

/// The number fields of [`Analysis`] itself and of its flattened lateral derivatives.
macro_rules! number_getter {
    ($name:expr; $($f:ident),* ; lateral: $($l:ident),*) => {
        match $name {
            $( stringify!($f) => Some(Getter::Num(Box::new(|a: &Analysis| a.$f.num()))), )*
            $( stringify!($l) => Some(Getter::Num(Box::new(|a: &Analysis| Some(a.lateral.$l)))), )*
            _ => None,
        }
    };
}

fn number(name: &str) -> Option<Getter> {
    number_getter!(name;
    speed, altitude, density, mach, dynamic_pressure, mu, cl_trim, cd_trim, climb_angle_deg,
    thrust_trim, thrust_available, throttle_trim, aspect_ratio, sh_over_s, sv_over_s,
    tail_volume_h, tail_volume_v, v_h_star, v_v, downwash_gradient, k2, cl_alpha_wf,
    cl_alpha_h, cy_beta_v, x_lwf_mac, drag_divergence_mach, cd_wave, cl_alpha, cd_alpha,
    cm_alpha, cm_0, cl_eta, cm_eta, cm_q, cl_q, cm_alpha_dot, cl_alpha_dot, cl_v, cd_v, cm_v,
    x_cg_mac, x_np_mac, x_np_free_mac, x_mp_mac, x_mp_free_mac, x_np_m, static_margin,
    static_margin_free, delta_free, cl_alpha_free, alpha_trim_deg, eta_trim_deg,
    eta_trim_tail_aft_deg, stabilizer_trim_deg, elevator_per_g_deg, stick_force,
    stick_force_gradient, trim_speed, stick_force_per_g, trim_tab_deg,
    sh_over_s_stability_limit, sh_over_s_control_limit, sh_over_s_min, cg_forward_limit_mac,
    cg_aft_limit_mac, spiral_criterion, rudder_per_sideslip, sideslip_zeta_per_beta,
    sideslip_xi_per_beta, sideslip_phi_per_beta, engine_out_beta_deg, engine_out_zeta_deg,
    engine_out_xi_deg, engine_out_bank_phi_deg, engine_out_bank_zeta_deg,
    engine_out_bank_xi_deg, roll_rate_per_aileron, roll_rate_max_deg_s, aileron_reversal_speed,
    foot_force_per_sideslip, aileron_force_per_deflection, turn_load_factor, turn_bank_deg,
    turn_eta_deg, turn_xi_deg, turn_zeta_deg;
    lateral:
    cy_beta, croll_beta, cn_beta, cy_p, croll_p, cn_p, cy_r, croll_r, cn_r, cy_xi, croll_xi,
    cn_xi, cy_zeta, croll_zeta, cn_zeta)
}

/// The chapter-4 scalars that are not a mode's (`DynamicsColumns`).
fn dynamics_scalar(name: &str) -> Option<Getter> {
    let num = |f: fn(&Analysis) -> Option<f64>| Some(Getter::Num(Box::new(f)));
    let flag = |f: fn(&Analysis) -> bool| Some(Getter::Bool(Box::new(f)));
    let text = |f: fn(&Analysis) -> &str| {
        Some(Getter::Text(Box::new(move |a, s: &mut String| {
            s.push_str(f(a))
        })))
    };
    match name {
        "roll_time_constant_approx" => num(|a| Some(a.dynamics.roll_time_constant_approx)),
        "dr_phi_over_beta" => num(|a| a.dynamics.dr_phi_over_beta),
        "n_alpha" => num(|a| Some(a.dynamics.n_alpha)),
        "cap" => num(|a| a.dynamics.cap),
        "roll_spiral_coupled" => flag(|a| a.dynamics.roll_spiral_coupled),
        "sp_damping_cs25_ok" => flag(|a| a.dynamics.sp_damping_cs25_ok),
        "sp_damping_mil9490_ok" => flag(|a| a.dynamics.sp_damping_mil9490_ok),
        "level_overall" => Some(Getter::Level(Box::new(|a| Some(a.dynamics.level_overall)))),
        "flight_category" => text(|a| a.dynamics.flight_category.as_str()),
        "aircraft_class" => text(|a| a.dynamics.aircraft_class.as_str()),
        "eigen_method_long" => text(|a| a.dynamics.eigen_method_long),
        "eigen_method_lat" => text(|a| a.dynamics.eigen_method_lat),
        "given_derivatives" => Some(Getter::Text(Box::new(|a, s| join(&a.given_derivatives, s)))),
        "warnings" => Some(Getter::Text(Box::new(|a, s| join(&a.warnings, s)))),
        _ => None,
    }
}

/// A list of texts as one `; `-separated text.
fn join<T: AsRef<str>>(items: &[T], s: &mut String) {
    for (i, t) in items.iter().enumerate() {
        if i > 0 {
            s.push_str("; ");
        }
        s.push_str(t.as_ref());
    }
}

/// `<matrix>_<i>_<j>`: one element of A or B of either motion.
fn matrix(name: &str) -> Option<Getter> {
    let (key, rest) = ["a_long", "b_long", "a_lat", "b_lat"]
        .into_iter()
        .find_map(|k| Some((k, name.strip_prefix(k)?.strip_prefix('_')?)))?;
    let (i, j) = rest.split_once('_')?;
    let (i, j): (usize, usize) = (i.parse().ok()?, j.parse().ok()?);
    let cols = if key.starts_with('a') { 4 } else { 2 };
    if i >= 4 || j >= cols {
        return None;
    }
    let f: Num = match key {
        "a_long" => Box::new(move |a| Some(a.dynamics.long.a[i][j])),
        "b_long" => Box::new(move |a| Some(a.dynamics.long.b[i][j])),
        "a_lat" => Box::new(move |a| Some(a.dynamics.lat.a[i][j])),
        _ => Box::new(move |a| Some(a.dynamics.lat.b[i][j])),
    };
    Some(Getter::Num(f))
}

/// `<mode>_<field>` of the five modes (`MODES` × `MODE_FIELDS`).
fn mode(name: &str) -> Option<Getter> {
    let (m, field) = MODES.iter().enumerate().find_map(|(m, (p, _, _))| {
        let field = name.strip_prefix(p)?.strip_prefix('_')?;
        MODE_FIELDS
            .iter()
            .any(|f| f.0 == field)
            .then_some((m, field))
    })?;
    let num = |f: fn(&ModeColumns) -> Option<f64>| {
        Some(Getter::Num(Box::new(move |a: &Analysis| {
            f(&a.dynamics.modes[m])
        })))
    };
    match field {
        "eig_re" => num(|c| Some(c.exact.eig_re)),
        "eig_im" => num(|c| Some(c.exact.eig_im)),
        "omega0" => num(|c| c.exact.omega0),
        "damping" => num(|c| c.exact.damping),
        "period" => num(|c| c.exact.period()),
        "time_to_half" => num(|c| c.exact.time_to_half),
        "time_to_double" => num(|c| c.exact.time_to_double),
        "time_constant" => num(|c| c.exact.time_constant),
        "eig_re_approx" => num(|c| Some(c.approx.eig_re)),
        "eig_im_approx" => num(|c| Some(c.approx.eig_im)),
        "omega0_approx" => num(|c| c.approx.omega0),
        "damping_approx" => num(|c| c.approx.damping),
        "ambiguous" => Some(Getter::Bool(Box::new(move |a| {
            a.dynamics.modes[m].exact.ambiguous
        }))),
        "level" => Some(Getter::Level(Box::new(move |a| {
            a.dynamics.modes[m].rating.as_ref().map(|r| r.level)
        }))),
        "level_reason" => Some(Getter::Text(Box::new(move |a, s| {
            match &a.dynamics.modes[m].rating {
                Some(r) => {
                    let _ = write!(s, "{}", r.reason);
                }
                None => s.push_str("not rated: mode identity ambiguous"),
            }
        }))),
        _ => None,
    }
}

/// The accessor of a results column (an output column name, matrices by element); `None` for
/// a name that is not an output column.
pub fn getter(column: &str) -> Option<Getter> {
    if let Some(g) = number(column) {
        return Some(g);
    }
    if let Some(f) = ComponentColumns::getter(column) {
        return Some(Getter::Num(Box::new(move |a| Some(f(&a.parts)))));
    }
    dynamics_scalar(column)
        .or_else(|| matrix(column))
        .or_else(|| mode(column))
}
