//! Numerical linearisation: A = ∂f/∂x, B = ∂f/∂u at a trim point by central differences —
//! Eq. (4.7) — and the reduction to the lecture's longitudinal (ΔV, Δα, q, ΔΘ; inputs Δη, ΔδT,
//! Eq. 4.12) and lateral (β, p, r, Φ in stability axes; inputs ξ, ζ, Eq. 4.50) states.
//!
//! Reduction at a symmetric trim (β = Φ = 0): with αb = α + ι,
//! ΔV = (u Δu + w Δw)/V, Δα = (u Δw − w Δu)/V², Δβ = Δv/V;
//! (p, r)stab = R(αb)(p, r)body (p_s = p cos αb + r sin αb, r_s = −p sin αb + r cos αb);
//! Φ of the frame aligned with the zero-lift line (the analytical model's Φ, Θ0 = γ0 + αTr)
//! is, to first order, Φ = Φb cos Θb / cos(Θb − ι). Each block is T A T⁻¹, T B. The altitude
//! column (density gradient) and Ψ, xg, yg are left out, as the analytical models do.

use super::model::{
    Controls, DELTA_T, ETA, Model, N_INPUTS, N_STATES, P, PHI, Q, R, State, THETA, U, V, W, XI,
    ZETA,
};
use crate::physics::dynamics::{Mat4, Mat42};

/// The Jacobians of the 12-state model.
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobians {
    pub a: [[f64; N_STATES]; N_STATES],
    pub b: [[f64; N_INPUTS]; N_STATES],
}

/// Step of the central difference for one state or input: relative to its size with a floor
/// of its natural scale (speed components against the airspeed, angles and rates absolute).
fn step(value: f64, scale: f64) -> f64 {
    1e-6 * value.abs().max(scale)
}

/// A = ∂f/∂x, B = ∂f/∂u by central differences — Eq. (4.7).
pub fn jacobians(model: &Model, x0: &State, u0: &Controls) -> Jacobians {
    let speed = (x0[U] * x0[U] + x0[V] * x0[V] + x0[W] * x0[W])
        .sqrt()
        .max(1.0);
    let scales = [
        speed, speed, speed, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 100.0, 100.0, 100.0,
    ];
    let mut a = [[0.0; N_STATES]; N_STATES];
    for j in 0..N_STATES {
        let h = step(x0[j], scales[j]);
        let (mut xp, mut xm) = (*x0, *x0);
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (model.f(&xp, u0), model.f(&xm, u0));
        for i in 0..N_STATES {
            a[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let mut b = [[0.0; N_INPUTS]; N_STATES];
    for j in 0..N_INPUTS {
        let h = step(u0[j], 0.1);
        let (mut up, mut um) = (*u0, *u0);
        up[j] += h;
        um[j] -= h;
        let (fp, fm) = (model.f(x0, &up), model.f(x0, &um));
        for i in 0..N_STATES {
            b[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    Jacobians { a, b }
}

/// The lecture's longitudinal and lateral blocks of a numerical linearisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduced {
    /// Rows/columns ΔV, Δα, q, ΔΘ; inputs Δη, ΔδT (Eq. 4.12).
    pub long_a: Mat4,
    pub long_b: Mat42,
    /// Rows/columns β, p, r, Φ (stability axes); inputs ξ, ζ (Eq. 4.50).
    pub lat_a: Mat4,
    pub lat_b: Mat42,
    /// Largest coupling entry between the longitudinal and lateral states (0 at a symmetric
    /// trim up to the differencing error).
    pub coupling: f64,
}

fn mul4(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut r = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            r[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

fn mul42(a: &Mat4, b: &Mat42) -> Mat42 {
    let mut r = [[0.0; 2]; 4];
    for i in 0..4 {
        for j in 0..2 {
            r[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// Block of A and B for the given state and input indices.
fn block(j: &Jacobians, s: [usize; 4], inp: [usize; 2]) -> (Mat4, Mat42) {
    let mut a = [[0.0; 4]; 4];
    let mut b = [[0.0; 2]; 4];
    for (r, &i) in s.iter().enumerate() {
        for (c, &k) in s.iter().enumerate() {
            a[r][c] = j.a[i][k];
        }
        for (c, &k) in inp.iter().enumerate() {
            b[r][c] = j.b[i][k];
        }
    }
    (a, b)
}

/// Reduces the Jacobians at the symmetric trim state `x0` to the lecture's blocks.
pub fn reduce(model: &Model, x0: &State, j: &Jacobians) -> Reduced {
    let (u, w) = (x0[U], x0[W]);
    let v2 = u * u + w * w;
    let speed = v2.sqrt();
    // Longitudinal: (u, w, q, Θ) → (V, α, q, Θ).
    let (al, bl) = block(j, [U, W, Q, THETA], [ETA, DELTA_T]);
    let t = [
        [u / speed, w / speed, 0.0, 0.0],
        [-w / v2, u / v2, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let t_inv = [
        [u / speed, -w, 0.0, 0.0],
        [w / speed, u, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let long_a = mul4(&mul4(&t, &al), &t_inv);
    let long_b = mul42(&t, &bl);
    // Lateral: (v, p, r, Φb) → (β, p_s, r_s, Φ).
    let (at, bt) = block(j, [V, P, R, PHI], [XI, ZETA]);
    let ab = w.atan2(u);
    let (c, s) = (ab.cos(), ab.sin());
    let k = x0[THETA].cos() / (x0[THETA] - model.iota).cos();
    let t = [
        [1.0 / speed, 0.0, 0.0, 0.0],
        [0.0, c, s, 0.0],
        [0.0, -s, c, 0.0],
        [0.0, 0.0, 0.0, k],
    ];
    let t_inv = [
        [speed, 0.0, 0.0, 0.0],
        [0.0, c, -s, 0.0],
        [0.0, s, c, 0.0],
        [0.0, 0.0, 0.0, 1.0 / k],
    ];
    let lat_a = mul4(&mul4(&t, &at), &t_inv);
    let lat_b = mul42(&t, &bt);
    // Coupling between the two sets, each row scaled by the largest entry of its own block.
    let (lon, lat) = ([U, W, Q, THETA], [V, P, R, PHI]);
    let mut coupling: f64 = 0.0;
    for (rows, cols) in [(lon, lat), (lat, lon)] {
        for &r in &rows {
            let own = rows.iter().map(|&k| j.a[r][k].abs()).fold(1e-12, f64::max);
            for &k in &cols {
                coupling = coupling.max(j.a[r][k].abs() / own);
            }
        }
    }
    Reduced {
        long_a,
        long_b,
        lat_a,
        lat_b,
        coupling,
    }
}
