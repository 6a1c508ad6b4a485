//! Trim of the nonlinear model, f(x0, u0) = 0 — Eq. (4.4).
//!
//! Straight flight (level, climb or descent at γ): unknowns α, δT, η; equations u̇ = ẇ = q̇ = 0
//! with Θ = γ + α + ι. Steady turn at a bank angle Φ (coordinated: β = 0): unknowns α, δT, η,
//! ξ, ζ and the turn rate Ω; the body rates are Ω·(−sin Θ, sin Φ cos Θ, cos Φ cos Θ) and Θ
//! keeps the flight path at γ; equations u̇ = v̇ = ẇ = ṗ = q̇ = ṙ = 0. Steady sideslip at β:
//! unknowns α, δT, η, ξ, ζ, Φ with no rotation. Steady coordinated turn at a load factor n
//! ([`Manoeuvre::LoadFactorTurn`]): the turn's unknowns plus the bank angle Φ, with the
//! added equation nz = n (nz of [`Model::derived`], aerodynamic and thrust forces along −z
//! body), so that the trimmed state has exactly the requested load factor; the lecture's
//! level-turn relation n = 1/cos Φ is the initial guess (it holds exactly only for α + ι → 0
//! and no side force, see [`Manoeuvre::LoadFactorTurn`]). Solved by Newton's method with a
//! backtracking line search on the residual norm (Levenberg–Marquardt damping when the
//! Jacobian is singular); residuals are scaled to accelerations in g and angular
//! accelerations in rad/s² per (V/lµ)².

use super::model::{
    Controls, DELTA_T, ETA, Model, N_STATES, P, PHI, Q, R, State, THETA, U, V, W, XI, ZETA,
};
use crate::physics::atmosphere::G0;

/// The steady flight to trim for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Manoeuvre {
    /// Wings level at the flight-path angle γ [rad] (0: level flight).
    Straight { gamma: f64 },
    /// Coordinated (β = 0) steady turn at bank angle Φ [rad] and flight-path angle γ.
    Turn { bank: f64, gamma: f64 },
    /// Steady straight sideslip at β [rad] and flight-path angle γ.
    Sideslip { beta: f64, gamma: f64 },
    /// Coordinated (β = 0) steady right turn at the load factor n = nz (of [`Model::derived`])
    /// and flight-path angle γ; the bank angle Φ > 0 is solved for. The guess is the
    /// lecture's level turn, n = 1/cos Φ, i.e. Φ = arccos(cos γ/n); in the model the bank
    /// comes out a little larger, as nz is measured along the body z axis (αb = α + ι from
    /// the velocity) and the trim's small side force (CYp, CYr, CYξ, CYζ) tilts the resultant.
    LoadFactorTurn { n: f64, gamma: f64 },
}

/// A trim request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimRequest {
    pub speed: f64,
    pub altitude: f64,
    pub manoeuvre: Manoeuvre,
}

/// Control and lift limits checked after convergence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// (CLWF)max (`high_lift.cl_max_wf`).
    pub cl_max: f64,
    /// Elevator limits [rad].
    pub eta_min: f64,
    pub eta_max: f64,
    /// Aileron and rudder limits (±) [rad].
    pub xi_max: f64,
    pub zeta_max: f64,
}

impl Limits {
    pub fn of(ac: &crate::aircraft::Aircraft) -> Limits {
        Limits {
            cl_max: ac.high_lift.cl_max_wf,
            eta_min: ac.horizontal_tail.elevator_min,
            eta_max: ac.horizontal_tail.elevator_max,
            xi_max: ac.wing.aileron_limit,
            zeta_max: ac.vertical_tail.rudder_limit,
        }
    }
}

/// A trim point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim {
    pub x: State,
    pub u: Controls,
    /// α from the zero-lift line, β [rad]; CL; turn rate Ω [rad/s].
    pub alpha: f64,
    pub beta: f64,
    pub cl: f64,
    pub turn_rate: f64,
    pub iterations: usize,
    /// Largest scaled residual left.
    pub residual: f64,
}

/// Why there is no trim.
#[derive(Debug, Clone, PartialEq)]
pub enum TrimError {
    /// CL above (CLWF)max: below stall speed.
    Stall {
        cl: f64,
        cl_max: f64,
    },
    /// Elevator outside its limits [rad].
    Elevator {
        eta: f64,
        min: f64,
        max: f64,
    },
    /// More than the available thrust.
    Throttle {
        delta_t: f64,
    },
    /// Negative thrust needed (descent too steep without drag devices).
    NegativeThrust {
        delta_t: f64,
    },
    Aileron {
        xi: f64,
        max: f64,
    },
    Rudder {
        zeta: f64,
        max: f64,
    },
    /// Newton's method did not converge.
    NoConvergence {
        iterations: usize,
        residual: f64,
    },
    /// Speed or altitude outside the model.
    OutOfRange(String),
}

impl std::fmt::Display for TrimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let d = |x: f64| x.to_degrees();
        match self {
            TrimError::Stall { cl, cl_max } => write!(
                f,
                "no trim: CL {cl:.3} exceeds (CLWF)max {cl_max:.3} (below stall speed)"
            ),
            TrimError::Elevator { eta, min, max } => write!(
                f,
                "no trim: elevator {:.2}° outside its limits {:.1}°…{:.1}°",
                d(*eta),
                d(*min),
                d(*max)
            ),
            TrimError::Throttle { delta_t } => write!(
                f,
                "no trim: needs {:.0} % of the available thrust",
                100.0 * delta_t
            ),
            TrimError::NegativeThrust { delta_t } => write!(
                f,
                "no trim: needs negative thrust (δT = {delta_t:.3}); too steep a descent without drag devices"
            ),
            TrimError::Aileron { xi, max } => write!(
                f,
                "no trim: aileron {:.2}° beyond its limit ±{:.1}°",
                d(*xi),
                d(*max)
            ),
            TrimError::Rudder { zeta, max } => write!(
                f,
                "no trim: rudder {:.2}° beyond its limit ±{:.1}°",
                d(*zeta),
                d(*max)
            ),
            TrimError::NoConvergence {
                iterations,
                residual,
            } => write!(
                f,
                "no trim: Newton's method did not converge in {iterations} iterations (scaled residual {residual:.2e})"
            ),
            TrimError::OutOfRange(m) => write!(f, "no trim: {m}"),
        }
    }
}

impl std::error::Error for TrimError {}

/// Initial guess: α, δT, η of a reference analysis (or zeros).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Guess {
    pub alpha: f64,
    pub delta_t: f64,
    pub eta: f64,
}

/// State and controls for the unknowns `z` of a manoeuvre.
fn build(model: &Model, req: &TrimRequest, z: &[f64]) -> (State, Controls, f64) {
    let (alpha, delta_t, eta) = (z[0], z[1], z[2]);
    let (xi, zeta) = if z.len() > 3 {
        (z[3], z[4])
    } else {
        (0.0, 0.0)
    };
    let (beta, phi, omega, gamma) = match req.manoeuvre {
        Manoeuvre::Straight { gamma } => (0.0, 0.0, 0.0, gamma),
        Manoeuvre::Turn { bank, gamma } => (0.0, bank, z[5], gamma),
        Manoeuvre::Sideslip { beta, gamma } => (beta, z[5], 0.0, gamma),
        Manoeuvre::LoadFactorTurn { gamma, .. } => (0.0, z[6], z[5], gamma),
    };
    let ab = alpha + model.iota;
    let vel = req.speed;
    let mut x = [0.0; N_STATES];
    x[U] = vel * ab.cos() * beta.cos();
    x[V] = vel * beta.sin();
    x[W] = vel * ab.sin() * beta.cos();
    x[PHI] = phi;
    // Θ from the flight path: −żg = V sin γ with żg = −sinΘ u + cosΘ (sinΦ v + cosΦ w).
    let (a, b) = (x[U], phi.sin() * x[V] + phi.cos() * x[W]);
    let rr = a.hypot(b);
    let theta = (-vel * gamma.sin() / rr).clamp(-1.0, 1.0).acos() - a.atan2(b);
    x[THETA] = theta;
    x[P] = -omega * theta.sin();
    x[Q] = omega * phi.sin() * theta.cos();
    x[R] = omega * phi.cos() * theta.cos();
    x[super::model::ZG] = -req.altitude;
    (x, [delta_t, eta, xi, zeta], omega)
}

/// Scaled residuals of the unknowns `z`.
fn residual(model: &Model, req: &TrimRequest, z: &[f64]) -> Vec<f64> {
    let (x, u, _) = build(model, req, z);
    let d = model.f(&x, &u);
    let ang = (model.l_mu / req.speed).powi(2);
    if z.len() == 3 {
        return vec![d[U] / G0, d[W] / G0, d[Q] * ang];
    }
    let mut r = vec![
        d[U] / G0,
        d[V] / G0,
        d[W] / G0,
        d[P] * ang,
        d[Q] * ang,
        d[R] * ang,
    ];
    if let Manoeuvre::LoadFactorTurn { n, .. } = req.manoeuvre {
        r.push(model.derived(&x, &u).n_z - n);
    }
    r
}

/// The lift coefficient n m g/(q̄ S) a load factor n needs (thrust's share left out): the
/// reason given when a load-factor turn cannot be solved or needs too steep a bank.
fn lift_needed(model: &Model, req: &TrimRequest, n: f64) -> f64 {
    let rho = model.rho(req.altitude);
    n * model.mass * G0 / (0.5 * rho * req.speed * req.speed * model.s)
}

/// Solves a small dense system by Gaussian elimination with partial pivoting.
pub(crate) fn solve_dense(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let piv = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[piv][k].abs() < 1e-300 || !a[piv][k].is_finite() {
            return None;
        }
        a.swap(k, piv);
        b.swap(k, piv);
        let (top, rest) = a.split_at_mut(k + 1);
        let pivot_row = &top[k];
        for (i, row) in rest.iter_mut().enumerate() {
            let f = row[k] / pivot_row[k];
            row.iter_mut()
                .zip(pivot_row)
                .skip(k)
                .for_each(|(x, p)| *x -= f * p);
            b[k + 1 + i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

fn norm(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Trims the model (Eq. 4.4). Checks the result against `limits`.
pub fn trim(
    model: &Model,
    req: &TrimRequest,
    guess: Guess,
    limits: &Limits,
) -> Result<Trim, TrimError> {
    if !(req.speed.is_finite() && req.speed > 0.0) {
        return Err(TrimError::OutOfRange(format!(
            "speed {} m/s must be positive",
            req.speed
        )));
    }
    if model.density.is_none() {
        crate::physics::atmosphere::isa(req.altitude).map_err(TrimError::OutOfRange)?;
    }
    let mut z = vec![guess.alpha, guess.delta_t, guess.eta];
    match req.manoeuvre {
        Manoeuvre::Straight { .. } => {}
        Manoeuvre::Turn { bank, .. } => {
            if bank.abs() >= 80f64.to_radians() {
                return Err(TrimError::OutOfRange(format!(
                    "bank angle {:.1}° must be below 80°",
                    bank.to_degrees()
                )));
            }
            let n = 1.0 / bank.cos();
            z[0] *= n;
            z.extend([0.0, 0.0, G0 * bank.tan() / req.speed]);
        }
        Manoeuvre::Sideslip { .. } => z.extend([0.0, 0.0, 0.0]),
        Manoeuvre::LoadFactorTurn { n, gamma } => {
            if !(n.is_finite() && n >= gamma.cos()) {
                return Err(TrimError::OutOfRange(format!(
                    "load factor {n} must be at least cos γ = {:.4} for a steady turn",
                    gamma.cos()
                )));
            }
            // Lecture's level turn n = 1/cos Φ (with the climb: n = cos γ/cos Φ).
            let bank = (gamma.cos() / n).clamp(-1.0, 1.0).acos();
            // nz is stationary in Φ at Φ = 0 (singular Jacobian), and straight flight has
            // nz = cos Θ·… < 1: start banked.
            let bank_guess = bank.max(10f64.to_radians());
            if bank >= 80f64.to_radians() {
                let cl = lift_needed(model, req, n);
                if cl > limits.cl_max {
                    return Err(TrimError::Stall {
                        cl,
                        cl_max: limits.cl_max,
                    });
                }
                return Err(TrimError::OutOfRange(format!(
                    "load factor {n} needs a bank angle of {:.1}°, above 80°",
                    bank.to_degrees()
                )));
            }
            z[0] *= n;
            z.extend([0.0, 0.0, G0 * bank_guess.tan() / req.speed, bank_guess]);
        }
    }
    let load_factor = match req.manoeuvre {
        Manoeuvre::LoadFactorTurn { n, .. } => Some(n),
        _ => None,
    };
    // A load factor that Newton cannot reach: stall when the lift it needs is beyond CLmax;
    // below straight flight's nz (no bank can lower it) when that trims with a larger nz.
    let stall_or = |e: TrimError| match (load_factor, req.manoeuvre) {
        (Some(nf), _) if lift_needed(model, req, nf) > limits.cl_max => TrimError::Stall {
            cl: lift_needed(model, req, nf),
            cl_max: limits.cl_max,
        },
        (Some(nf), Manoeuvre::LoadFactorTurn { gamma, .. }) => {
            let straight = TrimRequest {
                manoeuvre: Manoeuvre::Straight { gamma },
                ..*req
            };
            match trim(model, &straight, guess, limits) {
                Ok(t) if model.derived(&t.x, &t.u).n_z >= nf => TrimError::OutOfRange(format!(
                    "load factor {nf} is below that of straight flight at this γ (nz = {:.5})",
                    model.derived(&t.x, &t.u).n_z
                )),
                _ => e,
            }
        }
        _ => e,
    };
    let n = z.len();
    let mut r = residual(model, req, &z);
    let mut iterations = 0;
    let tol = 1e-12;
    let mut lambda = 0.0;
    while norm(&r) > tol {
        if iterations >= 60 && norm(&r) < 1e-8 {
            break; // converged to round-off level
        }
        if iterations >= 60 || !norm(&r).is_finite() {
            return Err(stall_or(TrimError::NoConvergence {
                iterations,
                residual: r.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
            }));
        }
        iterations += 1;
        // Jacobian by central differences.
        let mut jac = vec![vec![0.0; n]; n];
        for j in 0..n {
            let h = 1e-6 * z[j].abs().max(1e-2);
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[j] += h;
            zm[j] -= h;
            let (rp, rm) = (residual(model, req, &zp), residual(model, req, &zm));
            for i in 0..n {
                jac[i][j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        // Newton step; Levenberg–Marquardt (JᵀJ + λ diag) when singular.
        let step = solve_dense(jac.clone(), r.iter().map(|x| -x).collect()).or_else(|| {
            lambda = if lambda == 0.0 { 1e-6 } else { lambda * 10.0 };
            let mut jtj = vec![vec![0.0; n]; n];
            let mut jtr = vec![0.0; n];
            for i in 0..n {
                for k in 0..n {
                    jtr[i] -= jac[k][i] * r[k];
                    for j in 0..n {
                        jtj[i][j] += jac[k][i] * jac[k][j];
                    }
                }
                jtj[i][i] *= 1.0 + lambda;
                jtj[i][i] += lambda;
            }
            solve_dense(jtj, jtr)
        });
        let Some(step) = step else {
            return Err(stall_or(TrimError::NoConvergence {
                iterations,
                residual: norm(&r),
            }));
        };
        // Backtracking line search on ‖r‖; steps in α limited to 0.1 rad.
        let scale = (0.1 / step[0].abs().max(1e-300)).min(1.0);
        let mut t = scale;
        let r0 = norm(&r);
        loop {
            let zt: Vec<f64> = z.iter().zip(&step).map(|(a, b)| a + t * b).collect();
            let rt = residual(model, req, &zt);
            if norm(&rt) < r0 || t < 1e-4 {
                z = zt;
                r = rt;
                break;
            }
            t *= 0.5;
        }
        if iterations > 3 && (norm(&r) - r0).abs() <= 1e-15 * r0.max(1.0) && norm(&r) < 1e-9 {
            break; // at round-off level
        }
    }
    let (x, u, omega) = build(model, req, &z);
    let air = model.air_data(&x);
    let cl = model.coefficients(&x, &u, &air, 0.0).cl;
    if cl > limits.cl_max {
        return Err(TrimError::Stall {
            cl,
            cl_max: limits.cl_max,
        });
    }
    if load_factor.is_some() && x[PHI].abs() >= 80f64.to_radians() {
        return Err(TrimError::OutOfRange(format!(
            "the load factor needs a bank angle of {:.1}°, above 80°",
            x[PHI].to_degrees()
        )));
    }
    if u[ETA] < limits.eta_min || u[ETA] > limits.eta_max {
        return Err(TrimError::Elevator {
            eta: u[ETA],
            min: limits.eta_min,
            max: limits.eta_max,
        });
    }
    if u[DELTA_T] > 1.0 {
        return Err(TrimError::Throttle {
            delta_t: u[DELTA_T],
        });
    }
    if u[DELTA_T] < -1e-9 {
        return Err(TrimError::NegativeThrust {
            delta_t: u[DELTA_T],
        });
    }
    if u[XI].abs() > limits.xi_max {
        return Err(TrimError::Aileron {
            xi: u[XI],
            max: limits.xi_max,
        });
    }
    if u[ZETA].abs() > limits.zeta_max {
        return Err(TrimError::Rudder {
            zeta: u[ZETA],
            max: limits.zeta_max,
        });
    }
    Ok(Trim {
        x,
        u,
        alpha: air.alpha,
        beta: air.beta,
        cl,
        turn_rate: omega,
        iterations,
        residual: r.iter().fold(0.0, |m: f64, x| m.max(x.abs())),
    })
}

/// Trims the model of an analysis at its own condition and climb angle: the guess is the
/// analysis's trim, the limits are the aircraft's.
pub fn trim_reference(
    ac: &crate::aircraft::Aircraft,
    a: &crate::analysis::Analysis,
    model: &Model,
    manoeuvre: Manoeuvre,
) -> Result<Trim, TrimError> {
    trim(
        model,
        &TrimRequest {
            speed: a.speed,
            altitude: a.altitude,
            manoeuvre,
        },
        Guess {
            alpha: a.alpha_trim_deg.to_radians(),
            delta_t: a.throttle_trim.clamp(0.0, 1.0),
            eta: a.eta_trim_deg.to_radians(),
        },
        &Limits::of(ac),
    )
}
