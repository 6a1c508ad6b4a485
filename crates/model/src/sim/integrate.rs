//! Time integration of ẋ = f(x, u(t)): fixed-step classical Runge–Kutta (RK4) and adaptive
//! Dormand–Prince 5(4) with error control (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.4
//! and II.5); control inputs as steps, pulses, doublets and 3-2-1-1 sequences on any
//! control; initial perturbations of any state. Steps never straddle an input's switching
//! time (both integrators split there), so the inputs' discontinuities cost no accuracy.
//! Dormand–Prince outputs on the requested time grid by cubic Hermite interpolation between
//! its own steps (from the FSAL derivatives at both ends).

use super::model::{Controls, DELTA_T, ETA, Model, State, THETA, U, V, W, XI, ZETA};

/// One classical Runge–Kutta step of size `h`.
pub fn rk4_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    x: &[f64; N],
    h: f64,
) -> [f64; N] {
    let add = |x: &[f64; N], k: &[f64; N], c: f64| {
        let mut y = *x;
        y.iter_mut().zip(k).for_each(|(y, k)| *y += c * k);
        y
    };
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &add(x, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(x, &k2, 0.5 * h));
    let k4 = f(t + h, &add(x, &k3, h));
    let mut y = *x;
    for i in 0..N {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    y
}

// Dormand–Prince 5(4) tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights (= last row of A, FSAL) and the difference to the embedded 4th order.
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// One Dormand–Prince step from (t, x) with ẋ(t) = `k1`: the 5th-order solution, the error
/// estimate (5th − 4th order) and ẋ at the end (first stage of the next step, FSAL).
pub fn dp_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    x: &[f64; N],
    k1: &[f64; N],
    h: f64,
) -> ([f64; N], [f64; N], [f64; N]) {
    let mut k = [[0.0; N]; 7];
    k[0] = *k1;
    for s in 1..7 {
        let mut y = *x;
        for (j, kj) in k.iter().enumerate().take(s) {
            let a = A[s][j];
            if a != 0.0 {
                y.iter_mut().zip(kj).for_each(|(y, k)| *y += h * a * k);
            }
        }
        k[s] = f(t + C[s] * h, &y);
    }
    let mut y = *x;
    let mut err = [0.0; N];
    for i in 0..N {
        let (mut s5, mut se) = (0.0, 0.0);
        for s in 0..7 {
            s5 += B5[s] * k[s][i];
            se += E[s] * k[s][i];
        }
        y[i] += h * s5;
        err[i] = h * se;
    }
    // The FSAL stage k7 was evaluated at the 5th-order solution: it is ẋ at the end.
    (y, err, k[6])
}

/// Tolerances of the adaptive integrator: a step is accepted when
/// ‖err_i/(atol_i + rtol |x_i|)‖_rms ≤ 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance<const N: usize> {
    pub rtol: f64,
    pub atol: [f64; N],
    /// Largest step [s].
    pub h_max: f64,
}

/// Work done by an integration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    pub steps: usize,
    pub rejected: usize,
    pub evaluations: usize,
}

/// Integrates with fixed RK4 steps of at most `h` over the output times `times` (t0 first),
/// splitting steps at `breaks`. `observe(i, t, x)` gets every output point; returning false
/// stops the integration.
pub fn rk4<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    x0: &[f64; N],
    times: &[f64],
    h: f64,
    breaks: &[f64],
    observe: &mut impl FnMut(usize, f64, &[f64; N]) -> bool,
) -> Stats {
    let mut stats = Stats::default();
    let Some(&t0) = times.first() else {
        return stats;
    };
    let (mut t, mut x) = (t0, *x0);
    if !observe(0, t, &x) {
        return stats;
    }
    for (i, &t_out) in times.iter().enumerate().skip(1) {
        while t < t_out - 1e-12 * t_out.abs().max(1.0) {
            let mut t_next = (t + h).min(t_out);
            // End the step at a switching time inside it.
            if let Some(&b) = breaks
                .iter()
                .find(|&&b| b > t + 1e-12 && b < t_next - 1e-12)
            {
                t_next = b;
            }
            // Avoid a sliver step before the output time.
            if t_out - t_next < 1e-9 * h {
                t_next = t_out;
            }
            x = rk4_step(f, t, &x, t_next - t);
            stats.steps += 1;
            stats.evaluations += 4;
            t = t_next;
        }
        t = t_out;
        if !observe(i, t, &x) {
            break;
        }
    }
    stats
}

/// Adaptive Dormand–Prince 5(4) over the output times `times` (t0 first), steps ending at
/// `breaks`; output by cubic Hermite interpolation. `h0` is the first trial step.
pub fn dopri<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    x0: &[f64; N],
    times: &[f64],
    h0: f64,
    tol: &Tolerance<N>,
    breaks: &[f64],
    observe: &mut impl FnMut(usize, f64, &[f64; N]) -> bool,
) -> Stats {
    let mut stats = Stats::default();
    let (Some(&t0), Some(&t_end)) = (times.first(), times.last()) else {
        return stats;
    };
    let (mut t, mut x) = (t0, *x0);
    let mut k1 = f(t, &x);
    stats.evaluations += 1;
    let mut h = h0.min(tol.h_max);
    let mut next_out = 0;
    // Output points at the start.
    while next_out < times.len() && times[next_out] <= t {
        if !observe(next_out, times[next_out], &x) {
            return stats;
        }
        next_out += 1;
    }
    while t < t_end && next_out < times.len() {
        let mut t_stop = t_end;
        if let Some(&b) = breaks.iter().find(|&&b| b > t + 1e-12) {
            t_stop = t_stop.min(b);
        }
        let mut h_try = h.min(t_stop - t);
        if t_stop - (t + h_try) < 1e-9 * h_try {
            h_try = t_stop - t;
        }
        let (y, err, k_end) = dp_step(f, t, &x, &k1, h_try);
        stats.evaluations += 6;
        let mut e2 = 0.0;
        for i in 0..N {
            let sc = tol.atol[i] + tol.rtol * x[i].abs().max(y[i].abs());
            e2 += (err[i] / sc).powi(2);
        }
        let e = (e2 / N as f64).sqrt();
        if !e.is_finite() {
            break;
        }
        // Step-size control with the usual safety factor and bounds (order 5 → exponent 1/5).
        let factor = if e == 0.0 {
            5.0
        } else {
            (0.9 * e.powf(-0.2)).clamp(0.2, 5.0)
        };
        if e <= 1.0 {
            let t_new = if (t_stop - t - h_try).abs() < 1e-12 * t_stop.abs().max(1.0) {
                t_stop
            } else {
                t + h_try
            };
            // Outputs inside (t, t_new]: cubic Hermite between (x, k1) and (y, k_end).
            while next_out < times.len() && times[next_out] <= t_new + 1e-12 {
                let to = times[next_out];
                let s = ((to - t) / (t_new - t)).clamp(0.0, 1.0);
                let hh = t_new - t;
                let (h00, h10, h01, h11) = (
                    2.0 * s.powi(3) - 3.0 * s * s + 1.0,
                    s.powi(3) - 2.0 * s * s + s,
                    -2.0 * s.powi(3) + 3.0 * s * s,
                    s.powi(3) - s * s,
                );
                let mut xo = [0.0; N];
                for i in 0..N {
                    xo[i] = h00 * x[i] + h10 * hh * k1[i] + h01 * y[i] + h11 * hh * k_end[i];
                }
                if !observe(next_out, to, &xo) {
                    return stats;
                }
                next_out += 1;
            }
            t = t_new;
            x = y;
            stats.steps += 1;
            // After a switching time the derivative jumps: evaluate it anew.
            k1 = if t >= t_stop && t < t_end {
                stats.evaluations += 1;
                f(t, &x)
            } else {
                k_end
            };
            h = (h_try * factor).min(tol.h_max);
        } else {
            stats.rejected += 1;
            h = h_try * factor.min(1.0);
            if h < 1e-12 {
                break;
            }
        }
    }
    stats
}

/// Input shapes (unit duration τ, amplitude A).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// A from the start time on.
    Step,
    /// A for τ.
    Pulse,
    /// +A for τ, then −A for τ.
    Doublet,
    /// 3-2-1-1: +A for 3τ, −A for 2τ, +A for τ, −A for τ.
    Sequence3211,
}

/// One control input added to the trim controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// Control index: δT, η, ξ or ζ.
    pub control: usize,
    pub shape: Shape,
    /// Amplitude [rad, or - for δT].
    pub amplitude: f64,
    /// Unit duration τ [s] (ignored for a step).
    pub width: f64,
    /// Start time [s].
    pub start: f64,
}

/// The allowed forms of an input, for error messages.
pub const INPUT_FORMS: &str = "CONTROL:SHAPE:AMPLITUDE[:WIDTH]@START with CONTROL one of delta_t, eta, xi, zeta; SHAPE one of step, pulse, doublet, 3211; AMPLITUDE a number with unit deg or rad (controls) or a fraction or % (delta_t); WIDTH the unit duration in s (not for step); START in s — e.g. 'eta:doublet:2deg:1s@1s', 'delta_t:step:10%@5s', 'xi:3211:1deg:0.5s@2s'";

impl Input {
    /// Segments (start, end, sign) of the shape.
    fn segments(&self) -> Vec<(f64, f64, f64)> {
        let (t0, w) = (self.start, self.width);
        let seq: &[(f64, f64)] = match self.shape {
            Shape::Step => return vec![(t0, f64::INFINITY, 1.0)],
            Shape::Pulse => &[(1.0, 1.0)],
            Shape::Doublet => &[(1.0, 1.0), (1.0, -1.0)],
            Shape::Sequence3211 => &[(3.0, 1.0), (2.0, -1.0), (1.0, 1.0), (1.0, -1.0)],
        };
        let mut t = t0;
        seq.iter()
            .map(|&(n, sign)| {
                let seg = (t, t + n * w, sign);
                t += n * w;
                seg
            })
            .collect()
    }

    /// The input's value at time t (0 outside it). At a switching time the later segment holds.
    pub fn value(&self, t: f64) -> f64 {
        self.segments()
            .iter()
            .find(|(a, b, _)| t >= *a && t < *b)
            .map_or(0.0, |(_, _, s)| s * self.amplitude)
    }

    /// Its switching times.
    pub fn breaks(&self) -> Vec<f64> {
        let mut v: Vec<f64> = Vec::new();
        for (a, b, _) in self.segments() {
            v.push(a);
            if b.is_finite() {
                v.push(b);
            }
        }
        v
    }

    /// Parses `CONTROL:SHAPE:AMPLITUDE[:WIDTH]@START` ([`INPUT_FORMS`]). The error names the
    /// bad part.
    pub fn parse(text: &str) -> Result<Input, String> {
        let (body, start) = match text.rsplit_once('@') {
            Some((b, s)) => (b, Some(s)),
            None => (text, None),
        };
        let parts: Vec<&str> = body.split(':').map(str::trim).collect();
        if parts.len() < 3 || parts.len() > 4 {
            return Err(format!(
                "\"{text}\" has {} ':'-separated parts, expected 3 or 4",
                parts.len()
            ));
        }
        let control = match parts[0].to_ascii_lowercase().as_str() {
            "delta_t" | "throttle" | "dt" => DELTA_T,
            "eta" | "elevator" => ETA,
            "xi" | "aileron" => XI,
            "zeta" | "rudder" => ZETA,
            other => return Err(format!("unknown control \"{other}\"")),
        };
        let shape = match parts[1].to_ascii_lowercase().as_str() {
            "step" => Shape::Step,
            "pulse" => Shape::Pulse,
            "doublet" => Shape::Doublet,
            "3211" | "3-2-1-1" => Shape::Sequence3211,
            other => return Err(format!("unknown shape \"{other}\"")),
        };
        let amplitude = parse_amplitude(parts[2], control == DELTA_T)?;
        let width = match (parts.get(3), shape) {
            (Some(w), _) => parse_seconds(w, "width")?,
            (None, Shape::Step) => 0.0,
            (None, _) => {
                return Err(format!(
                    "shape \"{}\" needs a width, e.g. \"{}:{}:{}:1s@1s\"",
                    parts[1], parts[0], parts[1], parts[2]
                ));
            }
        };
        if shape != Shape::Step && width <= 0.0 {
            return Err(format!("width \"{}\" must be positive", parts[3]));
        }
        let start = match start {
            Some(s) => parse_seconds(s, "start")?,
            None => 0.0,
        };
        if start < 0.0 {
            return Err(format!("start time {start} s must not be negative"));
        }
        Ok(Input {
            control,
            shape,
            amplitude,
            width,
            start,
        })
    }
}

fn parse_number(s: &str, what: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{what} \"{s}\" is not a number"))
}

fn parse_seconds(s: &str, what: &str) -> Result<f64, String> {
    let t = s.trim();
    parse_number(t.strip_suffix('s').unwrap_or(t), what)
}

/// An amplitude: `2deg`, `0.03rad`, `10%` or a plain number (rad, or a fraction for δT).
fn parse_amplitude(s: &str, throttle: bool) -> Result<f64, String> {
    let t = s.trim();
    if let Some(n) = t.strip_suffix("deg").or_else(|| t.strip_suffix('°')) {
        if throttle {
            return Err(format!(
                "amplitude \"{s}\": delta_t takes a fraction or %, not degrees"
            ));
        }
        return Ok(parse_number(n, "amplitude")?.to_radians());
    }
    if let Some(n) = t.strip_suffix("rad") {
        return parse_number(n, "amplitude");
    }
    if let Some(n) = t.strip_suffix('%') {
        return Ok(parse_number(n, "amplitude")? / 100.0);
    }
    parse_number(t, "amplitude")
}

/// Controls at time t: trim plus every input.
pub fn controls_at(trim: &Controls, inputs: &[Input], t: f64) -> Controls {
    let mut u = *trim;
    for i in inputs {
        u[i.control] += i.value(t);
    }
    u
}

/// All switching times of the inputs, sorted.
pub fn breaks(inputs: &[Input]) -> Vec<f64> {
    let mut v: Vec<f64> = inputs.iter().flat_map(Input::breaks).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The allowed forms of a perturbation, for error messages.
pub const PERTURBATION_FORMS: &str = "STATE=VALUE with STATE one of u, v, w (m/s), p, q, r (rad/s or deg/s), phi, theta, psi (rad or deg), alpha, beta (rad or deg, V kept), airspeed (m/s, α and β kept), x_g, y_g, z_g (m) — e.g. 'beta=2deg', 'p=5deg/s', 'airspeed=-5'";

/// Adds an initial perturbation (`beta=2deg`, …; [`PERTURBATION_FORMS`]) to a state.
pub fn perturb(model: &Model, x: &State, text: &str) -> Result<State, String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("\"{text}\" is not STATE=VALUE"))?;
    let vt = value.trim();
    let num = if let Some(n) = vt.strip_suffix("deg/s").or_else(|| vt.strip_suffix("deg")) {
        parse_number(n, "value")?.to_radians()
    } else {
        let n = vt
            .strip_suffix("rad/s")
            .or_else(|| vt.strip_suffix("rad"))
            .or_else(|| vt.strip_suffix("m/s"))
            .or_else(|| vt.strip_suffix('m'))
            .unwrap_or(vt);
        parse_number(n, "value")?
    };
    let mut y = *x;
    let name = name.trim();
    let idx = super::model::STATE_INFO
        .iter()
        .position(|(n, _, _)| *n == name);
    if let Some(i) = idx {
        y[i] += num;
        return Ok(y);
    }
    let air = model.air_data(x);
    let (speed, mut ab, mut beta) = (air.speed, air.alpha_body, air.beta);
    let mut speed_new = speed;
    match name {
        "alpha" => ab += num,
        "beta" => beta += num,
        "airspeed" | "V" => speed_new += num,
        other => return Err(format!("unknown state \"{other}\"")),
    }
    y[U] = speed_new * ab.cos() * beta.cos();
    y[V] = speed_new * beta.sin();
    y[W] = speed_new * ab.sin() * beta.cos();
    Ok(y)
}

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical Runge–Kutta with the output step.
    Rk4,
    /// Dormand–Prince 5(4) with relative tolerance `rtol` (absolute tolerances scaled from it:
    /// rtol·V for speeds, rtol for angles and rates, rtol·100 m for positions).
    DormandPrince { rtol: f64 },
}

/// A time history.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    pub t: Vec<f64>,
    pub x: Vec<State>,
    pub u: Vec<Controls>,
    pub stats: Stats,
    /// Why the run ended early, if it did.
    pub stopped: Option<String>,
}

/// Simulates the nonlinear model from `x0` with the controls `u_trim` plus `inputs` for
/// `duration` seconds, output every `dt` seconds. Ends early (with a reason) when the
/// altitude leaves the atmosphere model, the airspeed falls below 1 m/s, |Θ| reaches 89°
/// (Euler-angle singularity) or the state is not finite.
pub fn simulate(
    model: &Model,
    x0: &State,
    u_trim: &Controls,
    inputs: &[Input],
    duration: f64,
    dt: f64,
    integrator: Integrator,
) -> History {
    let n = (duration / dt).round().max(0.0) as usize;
    let times: Vec<f64> = (0..=n).map(|i| i as f64 * dt).collect();
    let br = breaks(inputs);
    let mut f = |t: f64, x: &State| model.f(x, &controls_at(u_trim, inputs, t));
    let mut hist = History {
        t: Vec::with_capacity(n + 1),
        x: Vec::with_capacity(n + 1),
        u: Vec::with_capacity(n + 1),
        stats: Stats::default(),
        stopped: None,
    };
    let mut stopped = None;
    let mut observe = |_: usize, t: f64, x: &State| {
        let speed = (x[U] * x[U] + x[V] * x[V] + x[W] * x[W]).sqrt();
        let reason = if !x.iter().all(|v| v.is_finite()) {
            Some("state not finite".to_string())
        } else if !model.altitude_ok(x) {
            Some(format!(
                "altitude {:.0} m outside the atmosphere model",
                -x[super::model::ZG]
            ))
        } else if speed < 1.0 {
            Some(format!("airspeed {speed:.2} m/s below 1 m/s"))
        } else if x[THETA].abs() >= 89f64.to_radians() {
            Some("pitch attitude reached ±89° (Euler-angle singularity)".to_string())
        } else {
            None
        };
        if let Some(r) = reason {
            stopped = Some(format!("stopped at t = {t:.3} s: {r}"));
            return false;
        }
        hist.t.push(t);
        hist.x.push(*x);
        hist.u.push(controls_at(u_trim, inputs, t));
        true
    };
    let stats = match integrator {
        Integrator::Rk4 => rk4(&mut f, x0, &times, dt, &br, &mut observe),
        Integrator::DormandPrince { rtol } => {
            let speed = (x0[U] * x0[U] + x0[V] * x0[V] + x0[W] * x0[W])
                .sqrt()
                .max(1.0);
            let mut atol = [rtol; 12];
            for i in [U, V, W] {
                atol[i] = rtol * speed;
            }
            for a in atol.iter_mut().skip(9) {
                *a = rtol * 100.0;
            }
            let tol = Tolerance {
                rtol,
                atol,
                h_max: 1.0,
            };
            dopri(&mut f, x0, &times, dt.min(0.01), &tol, &br, &mut observe)
        }
    };
    hist.stats = stats;
    hist.stopped = stopped;
    hist
}

/// Response of a linear model ẋ = A x + B u (deviations) to deviation inputs `u(t)` by RK4
/// with step `dt`, sampled every `dt` over `duration` (for comparisons with [`simulate`]).
pub fn simulate_linear(
    a: &[[f64; 4]; 4],
    b: &[[f64; 2]; 4],
    x0: &[f64; 4],
    u: impl Fn(f64) -> [f64; 2],
    duration: f64,
    dt: f64,
    breaks: &[f64],
) -> Vec<(f64, [f64; 4])> {
    let n = (duration / dt).round() as usize;
    let times: Vec<f64> = (0..=n).map(|i| i as f64 * dt).collect();
    let mut f = |t: f64, x: &[f64; 4]| {
        let uu = u(t);
        let mut d = [0.0; 4];
        for i in 0..4 {
            d[i] = (0..4).map(|k| a[i][k] * x[k]).sum::<f64>() + b[i][0] * uu[0] + b[i][1] * uu[1];
        }
        d
    };
    let mut out = Vec::with_capacity(n + 1);
    rk4(&mut f, x0, &times, dt, breaks, &mut |_, t, x| {
        out.push((t, *x));
        true
    });
    out
}
