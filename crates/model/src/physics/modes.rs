//! Natural modes of the linear models — lecture sections 4.3.2–4.3.3 and 4.4.2–4.4.3.
//!
//! The exact poles (all four eigenvalues of each 4×4 matrix) are assigned to modes by
//! matching them against the lecture's approximations: short period (4.22–4.30) and phugoid
//! (4.31–4.39); Dutch roll (4.52), roll and spiral (4.56–4.57). The assignment that keeps
//! conjugate pairs together and is closest (relative distance) wins; it is flagged ambiguous
//! when another assignment is nearly as close or the best is far from its approximation. This
//! handles split short periods, unstable phugoids, coupled roll-spiral oscillations, divergent
//! spirals and unstable or aperiodic Dutch rolls without special cases.

use crate::physics::atmosphere::G0;
use crate::physics::dynamics::Mat4;
use crate::physics::eigen::{self, C64};

/// Characteristics of one mode (one real pole, two real poles or a conjugate pair).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Mode {
    /// Representative pole: the upper one of a pair, the less stable of two real poles.
    pub eig_re: f64,
    pub eig_im: f64,
    /// The other pole of a two-pole mode (conjugate or second real pole).
    pub other_re: Option<f64>,
    /// ω0 = |s| of a pair, √(s1 s2) of two real poles with s1 s2 > 0 [rad/s] (Eq. 4.28).
    pub omega0: Option<f64>,
    /// D = −σ/ω0 (Eq. 4.27); > 1 for two stable real poles.
    pub damping: Option<f64>,
    /// ln 2/|σ| of the least stable pole, when it decays / grows [s].
    pub time_to_half: Option<f64>,
    pub time_to_double: Option<f64>,
    /// −1/s of the (least stable) real pole, when aperiodic and stable [s].
    pub time_constant: Option<f64>,
    pub oscillatory: bool,
    pub ambiguous: bool,
}

impl Mode {
    /// Period 2π/ω of an oscillation [s] (`None` for an aperiodic mode). A method, not a
    /// field: it follows from ω, and without it a `Mode` is 120 bytes, which the compiler
    /// copies inline instead of calling `memcpy` (a tenth of a case's time went into copying
    /// modes into the result record).
    pub fn period(&self) -> Option<f64> {
        self.oscillatory
            .then(|| 2.0 * std::f64::consts::PI / self.eig_im)
    }

    /// From the mode's poles (one or two).
    pub fn from_poles(poles: &[C64]) -> Mode {
        let ln2 = std::f64::consts::LN_2;
        let times = |sigma: f64| {
            if sigma < 0.0 {
                (Some(ln2 / -sigma), None)
            } else if sigma > 0.0 {
                (None, Some(ln2 / sigma))
            } else {
                (None, None)
            }
        };
        match poles {
            [p] => {
                let (th, td) = times(p.re);
                Mode {
                    eig_re: p.re,
                    eig_im: 0.0,
                    time_to_half: th,
                    time_to_double: td,
                    time_constant: (p.re < 0.0).then(|| -1.0 / p.re),
                    ..Default::default()
                }
            }
            [a, b] if a.im != 0.0 || b.im != 0.0 => {
                let up = if a.im >= 0.0 { *a } else { *b };
                let w0 = abs(up);
                let (th, td) = times(up.re);
                Mode {
                    eig_re: up.re,
                    eig_im: up.im.abs(),
                    other_re: Some(up.re),
                    omega0: Some(w0),
                    damping: Some(-up.re / w0),
                    time_to_half: th,
                    time_to_double: td,
                    oscillatory: true,
                    ..Default::default()
                }
            }
            [a, b] => {
                let (hi, lo) = if a.re >= b.re {
                    (a.re, b.re)
                } else {
                    (b.re, a.re)
                };
                let prod = hi * lo;
                let w0 = (prod > 0.0).then(|| prod.sqrt());
                let (th, td) = times(hi);
                Mode {
                    eig_re: hi,
                    eig_im: 0.0,
                    other_re: Some(lo),
                    omega0: w0,
                    damping: w0.map(|w| -(hi + lo) / (2.0 * w)),
                    time_to_half: th,
                    time_to_double: td,
                    time_constant: (hi < 0.0).then(|| -1.0 / hi),
                    ..Default::default()
                }
            }
            _ => Mode::default(),
        }
    }
}

/// Roots of s² + b s + c.
fn quad(b: f64, c: f64) -> [C64; 2] {
    let disc = b * b / 4.0 - c;
    if disc >= 0.0 {
        let r = disc.sqrt();
        [C64::new(-b / 2.0 + r, 0.0), C64::new(-b / 2.0 - r, 0.0)]
    } else {
        [
            C64::new(-b / 2.0, (-disc).sqrt()),
            C64::new(-b / 2.0, -(-disc).sqrt()),
        ]
    }
}

/// |z| without the overflow-safe (and slow) hypot: poles are of moderate size.
fn abs(z: C64) -> f64 {
    (z.re * z.re + z.im * z.im).sqrt()
}

/// Relative distance |a − b| / max(|a|, |b|, floor) of every exact pole `p[i]` to every
/// approximate pole `a[k]` (a floor for poles near zero), each taken once: the assignments
/// below combine the same sixteen distances many times over (about a hundred square roots a
/// matrix when each was taken again). The eight moduli are taken once too, not once per pair.
struct Distances([[f64; 4]; 4]);

impl Distances {
    /// `p_abs[i]` = |p[i]|, as [`abs`] takes it.
    // Inlined into each case's analysis: its result is built in place (docs/performance.md).
    #[inline(always)]
    fn new(p: &[C64; 4], p_abs: &[f64; 4], a: &[C64; 4], floor: f64) -> Self {
        let a_abs = a.map(abs);
        // The larger of two moduli by one comparison (`maxsd`); `f64::max` added a NaN test
        // and a blend to each. The same value: an exact pole's modulus is never NaN (the
        // eigenvalues are finite), so a NaN approximation (e.g. Nβ = 0 in Eq. 4.57) gives way to
        // it as with `f64::max`, and `floor` > 0.
        let larger = |x: f64, y: f64| if x > y { x } else { y };
        let mut d = [[0.0; 4]; 4];
        for ((row, &pi), &pi_abs) in d.iter_mut().zip(p).zip(p_abs) {
            for ((dik, &ak), &ak_abs) in row.iter_mut().zip(a).zip(&a_abs) {
                *dik = abs(pi - ak) / larger(larger(ak_abs, pi_abs), floor);
            }
        }
        Distances(d)
    }

    /// Cost of matching poles `i`, `j` to the approximate pair `a[k]`, `a[k + 1]` (best of
    /// both orders).
    fn pair_cost(&self, [i, j]: [usize; 2], k: usize) -> f64 {
        let d = &self.0;
        let c1 = d[i][k] + d[j][k + 1];
        let c2 = d[i][k + 1] + d[j][k];
        c1.min(c2)
    }
}

/// For each pole, the index of its conjugate partner (itself when real). The distances are
/// compared squared: the same order without a square root each.
///
/// The quartic's roots come as the pairs (0, 1) and (2, 3) of its quadratic factors, each two
/// reals or an exact conjugate pair: then the nearest conjugate of a complex root, at distance
/// zero, is its pair's other root (the search below finds the same unless the two pairs are
/// equal, which it is left to), and the search is skipped (1 % of a case).
// Inlined into each case's analysis: its result is built in place (docs/performance.md).
#[inline(always)]
fn partners(p: &[C64; 4], method: eigen::Method) -> [usize; 4] {
    let pair = |k: usize| -> Option<[usize; 2]> {
        let (a, b) = (p[k], p[k + 1]);
        if a.im == 0.0 && b.im == 0.0 {
            Some([k, k + 1])
        } else if a.im != 0.0 && b == a.conj() {
            Some([k + 1, k])
        } else {
            None
        }
    };
    if method == eigen::Method::Quartic
        && let (Some([a, b]), Some([c, d])) = (pair(0), pair(2))
        && p[0] != p[2]
        && p[0] != p[3]
    {
        return [a, b, c, d];
    }
    let mut out = [0, 1, 2, 3];
    for i in 0..4 {
        if p[i].im != 0.0 {
            let mut best = (f64::INFINITY, i);
            let target = p[i].conj();
            for j in [[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]][i] {
                let d = (p[j] - target).norm_sqr();
                if d < best.0 {
                    best = (d, j);
                }
            }
            out[i] = best.1;
        }
    }
    out
}

/// Conjugate pairs must stay together: a group is admissible when no complex pole is
/// separated from its conjugate.
fn admissible(partner: &[usize; 4], group: [usize; 2]) -> bool {
    (0..4).all(|i| group.contains(&i) == group.contains(&partner[i]))
}

/// The candidate assignments (at most 12), as they come: the cheapest (the first of equal
/// costs; a NaN cost counts as infinite) and each first group's cheapest cost, for the
/// runner-up. Kept in a list, the twelve were initialised, stored and scanned twice a matrix
/// (0.4 % of a case's instructions); the costs compared are the same.
struct Options {
    best: Option<(f64, [usize; 2], [usize; 2])>,
    /// First groups in the order they came, with their cheapest cost (at most six: the
    /// assignments of one first group differ in their second).
    groups: [([usize; 2], f64); 6],
    len: usize,
}

impl Options {
    fn new() -> Self {
        Options {
            best: None,
            groups: [([0; 2], f64::INFINITY); 6],
            len: 0,
        }
    }
    fn push(&mut self, cost: f64, a: [usize; 2], b: [usize; 2]) {
        use std::cmp::Ordering::Less;
        let cost = if cost.is_nan() { f64::INFINITY } else { cost };
        if self.best.is_none_or(|(c, _, _)| cost.total_cmp(&c) == Less) {
            self.best = Some((cost, a, b));
        }
        let (len, capacity) = (self.len, self.groups.len());
        match self.groups[..len].iter_mut().find(|g| g.0 == a) {
            Some(g) if cost.total_cmp(&g.1) == Less => g.1 = cost,
            Some(_) => {}
            None if len < capacity => {
                self.groups[len] = (a, cost);
                self.len += 1;
            }
            None => {}
        }
    }
    fn best(&self) -> Option<(f64, [usize; 2], [usize; 2])> {
        self.best
    }
    /// Cheapest cost among assignments whose first group differs from `first`.
    fn runner_up(&self, first: [usize; 2]) -> Option<f64> {
        self.groups[..self.len]
            .iter()
            .filter(|g| g.0 != first)
            .map(|g| g.1)
            .min_by(f64::total_cmp)
    }
}

/// Exact and approximate longitudinal modes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LongitudinalModes {
    pub poles: [C64; 4],
    pub method: eigen::Method,
    pub short_period: Mode,
    pub phugoid: Mode,
    pub short_period_approx: Mode,
    pub phugoid_approx: Mode,
}

/// Short-period approximation — Eq. (4.22–4.23): the (α, q) block,
/// s² − (Zα + Mq) s + (Mq Zα − Mα) = 0 (with the α̇ terms as eliminated in A, and 1 + Zq).
pub fn short_period_approx(a: &Mat4) -> [C64; 2] {
    quad(-(a[1][1] + a[2][2]), a[1][1] * a[2][2] - a[1][2] * a[2][1])
}

/// Phugoid approximation — Eq. (4.31): s² − (XV + FTV) s − g ZV = 0, which gives
/// ω0 = √(−g ZV) = √2 g/V0 and D = CD/(√2 CL) for constant coefficients (Eqs. 4.33–4.39).
pub fn phugoid_approx(a: &Mat4) -> [C64; 2] {
    quad(-a[0][0], -G0 * a[1][0])
}

/// Where [`longitudinal_modes_into`] writes its modes: the caller's own fields.
pub struct LongitudinalSlots<'a> {
    pub short_period: &'a mut Mode,
    pub phugoid: &'a mut Mode,
    pub short_period_approx: &'a mut Mode,
    pub phugoid_approx: &'a mut Mode,
}

/// Modes of the longitudinal state matrix (states ΔV, Δα, q, ΔΘ).
pub fn longitudinal_modes(a: &Mat4) -> Option<LongitudinalModes> {
    let mut m = LongitudinalModes::default();
    let slots = LongitudinalSlots {
        short_period: &mut m.short_period,
        phugoid: &mut m.phugoid,
        short_period_approx: &mut m.short_period_approx,
        phugoid_approx: &mut m.phugoid_approx,
    };
    (m.poles, m.method) = longitudinal_modes_into(a, slots)?;
    Some(m)
}

/// [`longitudinal_modes`] written into `out` (the runner's record: built and then copied, the
/// modes of both matrices were 4 % of a case's instructions); returns the poles and the
/// eigenvalue method. `None`, with `out` as it was, when the eigenvalues fail.
pub fn longitudinal_modes_into(
    a: &Mat4,
    out: LongitudinalSlots,
) -> Option<([C64; 4], eigen::Method)> {
    longitudinal_modes_of(a, eigen::eigenvalues(a)?, out)
}

/// [`longitudinal_modes_into`] from the eigenvalues of `a` (of [`eigen::eigenvalues`] or
/// [`eigen::eigenvalues_pair`]).
// Inlined into each case's analysis: its result is built in place (docs/performance.md).
#[inline(always)]
pub fn longitudinal_modes_of(
    a: &Mat4,
    (p, method): ([C64; 4], eigen::Method),
    out: LongitudinalSlots,
) -> Option<([C64; 4], eigen::Method)> {
    let sp_a = short_period_approx(a);
    let ph_a = phugoid_approx(a);
    let p_abs = p.map(abs);
    let floor = 1e-3 * p_abs.iter().copied().fold(0.0, f64::max).max(1e-9);
    let distances = Distances::new(&p, &p_abs, &[sp_a[0], sp_a[1], ph_a[0], ph_a[1]], floor);
    let partner = partners(&p, method);
    let splits = [([0, 1], [2, 3]), ([0, 2], [1, 3]), ([0, 3], [1, 2])];
    let mut options = Options::new();
    for (g1, g2) in splits {
        if !admissible(&partner, g1) {
            continue;
        }
        for (sp, ph) in [(g1, g2), (g2, g1)] {
            let c = distances.pair_cost(sp, 0) + distances.pair_cost(ph, 2);
            options.push(c, sp, ph);
        }
    }
    // Every option has its own short-period group, so the runner-up is the second cheapest.
    let (best, sp, ph) = options.best()?;
    let ambiguous = best > 1.0 || options.runner_up(sp).is_some_and(|c| c < 1.5 * best + 0.05);
    *out.short_period = Mode::from_poles(&[p[sp[0]], p[sp[1]]]);
    *out.phugoid = Mode::from_poles(&[p[ph[0]], p[ph[1]]]);
    out.short_period.ambiguous = ambiguous;
    out.phugoid.ambiguous = ambiguous;
    *out.short_period_approx = Mode::from_poles(&sp_a);
    *out.phugoid_approx = Mode::from_poles(&ph_a);
    Some((p, method))
}

/// Exact and approximate lateral modes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LateralModes {
    pub poles: [C64; 4],
    pub method: eigen::Method,
    pub dutch_roll: Mode,
    pub roll: Mode,
    pub spiral: Mode,
    /// Roll and spiral poles form one oscillatory pair (then `roll` = `spiral` = that pair).
    pub roll_spiral_coupled: bool,
    pub dutch_roll_approx: Mode,
    pub roll_approx: Mode,
    pub spiral_approx: Mode,
    /// |Φ/β| of the Dutch-roll eigenvector (MIL-F-8785C 3.3.1.1).
    pub dutch_roll_phi_over_beta: Option<f64>,
}

/// Dutch-roll approximation — Eq. (4.52): s² − (Yβ + Nr) s + (Yβ Nr + Nβ) = 0 (Yr = 0).
pub fn dutch_roll_approx(a: &Mat4) -> [C64; 2] {
    let (y_beta, n_beta, n_r) = (a[0][0], a[2][0], a[2][2]);
    quad(-(y_beta + n_r), y_beta * n_r + n_beta)
}

/// Roll and spiral approximation — Eqs. (4.56–4.57), β = β̇ = 0 so that r = (g/V0)Φ:
/// s² − s (Lp − Np Lβ/Nβ + (g/V0) Lβ/Nβ) + (g/(V0 Nβ))(Nr Lβ − Nβ Lr) = 0.
/// Returns (roll, spiral): the larger and the smaller root in magnitude.
pub fn roll_spiral_approx(a: &Mat4, v0: f64) -> [C64; 2] {
    let (l_beta, l_p, l_r) = (a[1][0], a[1][1], a[1][2]);
    let (n_beta, n_p, n_r) = (a[2][0], a[2][1], a[2][2]);
    let g_v = G0 / v0;
    let b = -(l_p - n_p * l_beta / n_beta + g_v * l_beta / n_beta);
    let c = g_v / n_beta * (n_r * l_beta - n_beta * l_r);
    let [r1, r2] = quad(b, c);
    if abs(r1) >= abs(r2) {
        [r1, r2]
    } else {
        [r2, r1]
    }
}

/// Roll time constant of the one-degree-of-freedom roll — Eq. (4.60): TR = −1/Lp.
pub fn roll_time_constant_approx(l_p: f64) -> f64 {
    -1.0 / l_p
}

/// |Φ/β| of the eigenvector of eigenvalue `lambda` (β component set to 1; rows p, r, Φ).
fn phi_over_beta(a: &Mat4, lambda: C64) -> Option<f64> {
    if a[1][3] == 0.0 && a[2][3] == 0.0 && a[3][0] == 0.0 && a[3][3] == 0.0 {
        return phi_over_beta_lateral(a, lambda);
    }
    phi_over_beta_any(a, lambda)
}

/// [`phi_over_beta`] for a matrix of the form of Eq. (4.50), where L and N do not depend on Φ
/// and Φ̇ not on β or Φ (a13 = a23 = a30 = a33 = 0): Cramer's rule of
/// [`phi_over_beta_any`] without the products with those zeros, and with the real entries
/// multiplied as reals. Each product left out is ±0 (the matrix is finite: its eigenvalues
/// were found) and each real's imaginary part a zero, so every other operation has the same
/// operands: the same |Φ/β| bit for bit (at most a zero's sign differs on the way), in fewer
/// than half the operations (0.5 % of a case's instructions).
fn phi_over_beta_lateral(a: &Mat4, lambda: C64) -> Option<f64> {
    let (a10, a12, a20, a21, a31, a32) = (a[1][0], a[1][2], a[2][0], a[2][1], a[3][1], a[3][2]);
    // The complex diagonal of M = A − λI in rows 1..3.
    let x00 = C64::new(a[1][1] - lambda.re, -lambda.im);
    let x11 = C64::new(a[2][2] - lambda.re, -lambda.im);
    let x22 = -lambda;
    let d = x00 * (x11 * x22) - (x22 * a21) * a12;
    if abs(d) < 1e-300 {
        return None;
    }
    // The Φ column replaced by the right-hand side (−a10, −a20, 0).
    let minor = C64::new(a21 * a32 - x11.re * a31, -(x11.im * a31));
    let num = x00 * (a20 * a32) - C64::new(a12 * (a20 * a31), 0.0) + minor * -a10;
    let n = abs(num / d);
    n.is_finite().then_some(n)
}

/// [`phi_over_beta`] for any matrix, by Cramer's rule.
fn phi_over_beta_any(a: &Mat4, lambda: C64) -> Option<f64> {
    let m = |i: usize, j: usize| {
        C64::new(a[i][j], 0.0) - if i == j { lambda } else { C64::new(0.0, 0.0) }
    };
    // Unknowns (p, r, Φ) from rows 1..3: M[1..3][1..3]·x = −M[1..3][0].
    let mm = [
        [m(1, 1), m(1, 2), m(1, 3)],
        [m(2, 1), m(2, 2), m(2, 3)],
        [m(3, 1), m(3, 2), m(3, 3)],
    ];
    let rhs = [-m(1, 0), -m(2, 0), -m(3, 0)];
    let det3 = |x: [[C64; 3]; 3]| {
        x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1])
            - x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0])
            + x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0])
    };
    let d = det3(mm);
    if abs(d) < 1e-300 {
        return None;
    }
    let mut m3 = mm;
    for i in 0..3 {
        m3[i][2] = rhs[i];
    }
    let phi = det3(m3) / d;
    let n = abs(phi);
    n.is_finite().then_some(n)
}

/// Where [`lateral_modes_into`] writes its modes: the caller's own fields.
pub struct LateralSlots<'a> {
    pub dutch_roll: &'a mut Mode,
    pub roll: &'a mut Mode,
    pub spiral: &'a mut Mode,
    pub dutch_roll_approx: &'a mut Mode,
    pub roll_approx: &'a mut Mode,
    pub spiral_approx: &'a mut Mode,
}

/// What [`lateral_modes_into`] finds besides the modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralFacts {
    pub poles: [C64; 4],
    pub method: eigen::Method,
    /// Roll and spiral poles form one oscillatory pair (then roll = spiral = that pair).
    pub roll_spiral_coupled: bool,
    /// |Φ/β| of the Dutch-roll eigenvector (MIL-F-8785C 3.3.1.1).
    pub dutch_roll_phi_over_beta: Option<f64>,
}

/// Modes of the lateral state matrix (states β, p, r, Φ).
pub fn lateral_modes(a: &Mat4, v0: f64) -> Option<LateralModes> {
    let mut m = LateralModes::default();
    let slots = LateralSlots {
        dutch_roll: &mut m.dutch_roll,
        roll: &mut m.roll,
        spiral: &mut m.spiral,
        dutch_roll_approx: &mut m.dutch_roll_approx,
        roll_approx: &mut m.roll_approx,
        spiral_approx: &mut m.spiral_approx,
    };
    let facts = lateral_modes_into(a, v0, slots)?;
    m.poles = facts.poles;
    m.method = facts.method;
    m.roll_spiral_coupled = facts.roll_spiral_coupled;
    m.dutch_roll_phi_over_beta = facts.dutch_roll_phi_over_beta;
    Some(m)
}

/// [`lateral_modes`] written into `out` (see [`longitudinal_modes_into`]). `None`, with `out`
/// as it was, when the eigenvalues fail.
pub fn lateral_modes_into(a: &Mat4, v0: f64, out: LateralSlots) -> Option<LateralFacts> {
    lateral_modes_of(a, v0, eigen::eigenvalues(a)?, out)
}

/// [`lateral_modes_into`] from the eigenvalues of `a` (see [`longitudinal_modes_of`]).
// Inlined into each case's analysis: its result is built in place (docs/performance.md).
#[inline(always)]
pub fn lateral_modes_of(
    a: &Mat4,
    v0: f64,
    eigenvalues: ([C64; 4], eigen::Method),
    out: LateralSlots,
) -> Option<LateralFacts> {
    let id = identify_lateral(a, v0, eigenvalues)?;
    let (p, dr, [ri, si]) = (id.poles, id.dutch_roll, id.roll_spiral);
    let coupled = p[ri].im != 0.0;
    *out.dutch_roll = id.dutch_roll_mode();
    if coupled {
        *out.roll = Mode::from_poles(&[p[ri], p[si]]);
        *out.spiral = *out.roll;
    } else {
        *out.roll = Mode::from_poles(&[p[ri]]);
        *out.spiral = Mode::from_poles(&[p[si]]);
    }
    out.roll.ambiguous = id.ambiguous;
    out.spiral.ambiguous = id.ambiguous;
    let dr_up = if p[dr[0]].im >= 0.0 {
        p[dr[0]]
    } else {
        p[dr[1]]
    };
    let (dr_a, roll_a, spiral_a) = (id.dutch_roll_approx, id.roll_approx, id.spiral_approx);
    *out.dutch_roll_approx = Mode::from_poles(&dr_a);
    if roll_a.im != 0.0 {
        *out.roll_approx = Mode::from_poles(&[roll_a, spiral_a]);
        *out.spiral_approx = *out.roll_approx;
    } else {
        *out.roll_approx = Mode::from_poles(&[roll_a]);
        *out.spiral_approx = Mode::from_poles(&[spiral_a]);
    }
    Some(LateralFacts {
        poles: p,
        method: id.method,
        roll_spiral_coupled: coupled,
        dutch_roll_phi_over_beta: if out.dutch_roll.oscillatory {
            phi_over_beta(a, dr_up)
        } else {
            None
        },
    })
}

/// The exact Dutch-roll mode of [`lateral_modes`] alone — the same identification, without
/// the other modes, the approximations' modes and |Φ/β|: for root finding on the Dutch-roll
/// stability boundary, where only this mode is asked for.
pub fn dutch_roll_mode(a: &Mat4, v0: f64) -> Option<Mode> {
    Some(identify_lateral(a, v0, eigen::eigenvalues(a)?)?.dutch_roll_mode())
}

/// The lateral poles and which of them is which mode.
struct LateralIdentity {
    poles: [C64; 4],
    method: eigen::Method,
    /// Indices into `poles`: the Dutch-roll pair, then roll and spiral.
    dutch_roll: [usize; 2],
    roll_spiral: [usize; 2],
    ambiguous: bool,
    dutch_roll_approx: [C64; 2],
    roll_approx: C64,
    spiral_approx: C64,
}

impl LateralIdentity {
    fn dutch_roll_mode(&self) -> Mode {
        let [d0, d1] = self.dutch_roll;
        let mut m = Mode::from_poles(&[self.poles[d0], self.poles[d1]]);
        m.ambiguous = self.ambiguous;
        m
    }
}

/// Assigns the eigenvalues of the Eq. (4.50) matrix to the Dutch roll, roll and spiral: the
/// assignment closest to the approximations (Eqs. 4.52, 4.56–4.57), a pair for the Dutch roll.
// Inlined into each case's analysis: its result is built in place (docs/performance.md).
#[inline(always)]
fn identify_lateral(
    a: &Mat4,
    v0: f64,
    (p, method): ([C64; 4], eigen::Method),
) -> Option<LateralIdentity> {
    let dr_a = dutch_roll_approx(a);
    let [roll_a, spiral_a] = roll_spiral_approx(a, v0);
    let p_abs = p.map(abs);
    let floor = 1e-3 * p_abs.iter().copied().fold(0.0, f64::max).max(1e-9);
    let distances = Distances::new(&p, &p_abs, &[dr_a[0], dr_a[1], roll_a, spiral_a], floor);
    let partner = partners(&p, method);
    let mut options = Options::new();
    let splits = [
        ([0, 1], [2, 3]),
        ([0, 2], [1, 3]),
        ([0, 3], [1, 2]),
        ([1, 2], [0, 3]),
        ([1, 3], [0, 2]),
        ([2, 3], [0, 1]),
    ];
    for (dr, rest) in splits {
        if !admissible(&partner, dr) {
            continue;
        }
        let dr_cost = distances.pair_cost(dr, 0);
        for (ri, si) in [(rest[0], rest[1]), (rest[1], rest[0])] {
            let c = dr_cost + distances.0[ri][2] + distances.0[si][3];
            options.push(c, dr, [ri, si]);
        }
    }
    let (best, dr, roll_spiral) = options.best()?;
    let ambiguous = best > 1.5 || options.runner_up(dr).is_some_and(|c| c < 1.5 * best + 0.05);
    Some(LateralIdentity {
        poles: p,
        method,
        dutch_roll: dr,
        roll_spiral,
        ambiguous,
        dutch_roll_approx: dr_a,
        roll_approx: roll_a,
        spiral_approx: spiral_a,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::dynamics::tests::long_example;

    #[test]
    fn transport_modes_are_identified() {
        let m = long_example().model();
        let modes = longitudinal_modes(&m.a).unwrap();
        let sp = modes.short_period;
        let ph = modes.phugoid;
        assert!(sp.oscillatory && ph.oscillatory);
        assert!(sp.omega0.unwrap() > 5.0 * ph.omega0.unwrap());
        assert!(!sp.ambiguous);
        // Phugoid approximation ω0 ≈ √2 g/V (4.37) and exact phugoid close to it.
        let w_ph = 2f64.sqrt() * G0 / 150.0;
        assert!((modes.phugoid_approx.omega0.unwrap() - w_ph).abs() / w_ph < 0.01);
        assert!((ph.omega0.unwrap() - w_ph).abs() / w_ph < 0.15, "{:?}", ph);
    }

    /// Eq. (4.37–4.39) exactly for constant coefficients without thrust effects.
    #[test]
    fn xval_phugoid_approximation_formulas() {
        let inp = crate::physics::dynamics::LongitudinalInputs {
            n_v: 0.0,
            cl_alpha_dot: 0.0,
            cm_alpha_dot: 0.0,
            ..long_example()
        };
        let a = inp.model().a;
        let m = Mode::from_poles(&phugoid_approx(&a));
        let w = 2f64.sqrt() * G0 / inp.v0;
        // CL here is the lecture's CL_Tr; ω0 = √(g ρ S CL/m) equals √2 g/V0 when CL = 2mg/(ρV²S).
        let cl_level = 2.0 * inp.mass * G0 / (inp.rho * inp.v0 * inp.v0 * inp.s);
        let inp2 = crate::physics::dynamics::LongitudinalInputs {
            cl: cl_level,
            ..inp
        };
        let m2 = Mode::from_poles(&phugoid_approx(&inp2.model().a));
        assert!((m2.omega0.unwrap() - w).abs() < 1e-12 * w);
        assert!((m2.damping.unwrap() - inp2.cd / (2f64.sqrt() * inp2.cl)).abs() < 1e-12);
        // Period T = π√2 V0/g (4.40–4.43).
        let t = std::f64::consts::PI * 2f64.sqrt() * inp2.v0 / G0;
        let period_undamped = 2.0 * std::f64::consts::PI / m2.omega0.unwrap();
        assert!((period_undamped - t).abs() < 1e-9 * t);
        assert!(m.omega0.is_some());
    }

    #[test]
    fn split_short_period_and_negative_margin() {
        // Strongly unstable pitch stiffness: the short period splits, one pole divergent.
        let inp = crate::physics::dynamics::LongitudinalInputs {
            cm_alpha: 1.0,
            ..long_example()
        };
        let modes = longitudinal_modes(&inp.model().a).unwrap();
        let sp = modes.short_period;
        assert!(!sp.oscillatory);
        assert!(sp.time_to_double.is_some(), "{sp:?}");
        assert!(modes.short_period_approx.eig_re > 0.0);
    }

    #[test]
    fn mode_characteristics() {
        let pair = Mode::from_poles(&[C64::new(-0.5, 2.0), C64::new(-0.5, -2.0)]);
        assert!((pair.omega0.unwrap() - 4.25f64.sqrt()).abs() < 1e-12);
        assert!((pair.damping.unwrap() - 0.5 / 4.25f64.sqrt()).abs() < 1e-12);
        assert!((pair.time_to_half.unwrap() - std::f64::consts::LN_2 / 0.5).abs() < 1e-12);
        let real = Mode::from_poles(&[C64::new(0.02, 0.0)]);
        assert!((real.time_to_double.unwrap() - std::f64::consts::LN_2 / 0.02).abs() < 1e-12);
        assert!(real.time_constant.is_none());
        let two = Mode::from_poles(&[C64::new(-1.0, 0.0), C64::new(-4.0, 0.0)]);
        assert!(
            (two.omega0.unwrap() - 2.0).abs() < 1e-12
                && (two.damping.unwrap() - 1.25).abs() < 1e-12
        );
    }

    /// `Options` keeps what a full list of the assignments gives: the first of the cheapest
    /// (NaN as infinite) and the cheapest of another first group, with ties and NaNs.
    #[test]
    fn options_match_a_full_list() {
        let groups = [[0, 1], [2, 3], [0, 2], [1, 3], [0, 3], [1, 2]];
        let costs = [
            0.3,
            f64::NAN,
            0.3,
            0.1,
            0.7,
            0.1,
            0.1,
            2.0,
            f64::INFINITY,
            0.05,
            0.3,
            0.05,
        ];
        for shift in 0..costs.len() {
            let mut o = Options::new();
            let mut list = Vec::new();
            for i in 0..12 {
                let c = costs[(i + shift) % costs.len()];
                let (a, b) = (groups[i / 2], [i, i]);
                o.push(c, a, b);
                list.push((if c.is_nan() { f64::INFINITY } else { c }, a, b));
            }
            let best = list.iter().copied().min_by(|x, y| x.0.total_cmp(&y.0));
            assert_eq!(o.best(), best, "shift {shift}");
            let first = best.unwrap().1;
            let runner = list
                .iter()
                .filter(|x| x.1 != first)
                .map(|x| x.0)
                .min_by(f64::total_cmp);
            assert_eq!(o.runner_up(first), runner, "shift {shift}");
        }
        assert_eq!(Options::new().best(), None);
    }

    /// The quartic's pair structure gives the partners the search gives: for two complex
    /// pairs, one real and one complex, two real pairs, and equal pairs (left to the search).
    #[test]
    fn partners_from_the_quartic_pairs_match_the_search() {
        let c = |re: f64, im: f64| C64::new(re, im);
        let (a, b) = (c(-0.8, 1.9), c(-0.004, 0.07));
        let sets = [
            [a, a.conj(), b, b.conj()],
            [b, b.conj(), a, a.conj()],
            [c(-2.1, 0.0), c(-0.01, 0.0), a, a.conj()],
            [a, a.conj(), c(-2.1, 0.0), c(0.02, 0.0)],
            [c(-2.1, 0.0), c(-0.01, 0.0), c(-0.5, 0.0), c(0.02, 0.0)],
            [a, a.conj(), a, a.conj()],
            [a, a.conj(), a.conj(), a],
        ];
        for p in sets {
            let searched = partners(&p, eigen::Method::Schur);
            assert_eq!(partners(&p, eigen::Method::Quartic), searched, "{p:?}");
        }
        assert_eq!(partners(&sets[0], eigen::Method::Quartic), [1, 0, 3, 2]);
        assert_eq!(partners(&sets[2], eigen::Method::Quartic), [0, 1, 3, 2]);
    }

    /// The lateral form's |Φ/β| is the general one's bit for bit: for the shipped aircraft's
    /// Dutch rolls and for random matrices of that form and eigenvalues, zeros included.
    #[test]
    fn phi_over_beta_of_the_lateral_form_is_the_general_one() {
        use proptest::prelude::*;
        let check = |a: &Mat4, lambda: C64| {
            let (fast, any) = (phi_over_beta(a, lambda), phi_over_beta_any(a, lambda));
            assert_eq!(
                fast.map(f64::to_bits),
                any.map(f64::to_bits),
                "{a:?} {lambda}"
            );
        };
        for speed in [70.0, 150.0, 230.0] {
            let ac = crate::aircraft::a300_with(&[]);
            let cond = crate::analysis::Condition {
                speed,
                altitude: 3000.0,
            };
            let a = crate::analysis::analyze(&ac, cond).unwrap().dynamics.lat.a;
            let m = lateral_modes(&a, speed).unwrap();
            assert!(m.dutch_roll.oscillatory && m.dutch_roll_phi_over_beta.is_some());
            check(&a, C64::new(m.dutch_roll.eig_re, m.dutch_roll.eig_im));
            check(&a, C64::new(0.0, 0.0));
        }
        let entry = prop_oneof![Just(0.0), Just(-0.0), Just(1.0), -30.0..30.0_f64];
        let mut runner = proptest::test_runner::TestRunner::default();
        runner
            .run(
                &(
                    proptest::array::uniform8(entry.clone()),
                    entry.clone(),
                    entry,
                ),
                |(e, re, im)| {
                    let a = [
                        [-0.1, 0.0, -1.0, 0.1],
                        [e[0], e[1], e[2], 0.0],
                        [e[3], e[4], e[5], 0.0],
                        [0.0, e[6], e[7], 0.0],
                    ];
                    check(&a, C64::new(re, im));
                    Ok(())
                },
            )
            .unwrap();
    }

    /// A coupled roll-spiral oscillation (lateral phugoid): weak roll damping, strong dihedral
    /// effect and a stable spiral make the roll and spiral poles one pair, as (4.57) predicts.
    #[test]
    fn coupled_roll_spiral_is_recognised() {
        let a = [
            [-0.1, 0.0, -1.0, 0.2],
            [-20.0, -0.1, 0.5, 0.0],
            [4.0, 0.0, -0.5, 0.0],
            [0.0, 1.0, 0.0, 0.0],
        ];
        let m = lateral_modes(&a, 49.0).unwrap();
        assert!(m.roll_spiral_coupled, "{m:?}");
        assert!(m.roll.oscillatory && m.roll_approx.oscillatory);
        assert!(m.dutch_roll.oscillatory && m.dutch_roll.omega0.unwrap() > 1.5);
        assert!(!m.dutch_roll.ambiguous);
        assert!(m.roll.omega0.unwrap() < 1.0);
    }
}
