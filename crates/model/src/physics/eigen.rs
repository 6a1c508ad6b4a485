//! Eigenvalues of 4×4 real state matrices.
//!
//! Fast path: the characteristic polynomial (principal minors, without the products of the
//! state matrices' known zeros and one), its roots in closed form (Ferrari, with the
//! *largest* real root of the resolvent cubic, which keeps the two quadratic factors real and
//! well conditioned), up to two Newton steps on each root. The roots of
//! the two real quadratic factors are exactly real or exactly conjugate. Safe path: when a
//! root fails the residual check (taken for the roots whose Newton steps did not converge: a
//! converged root passes it by construction), the roots' sum is not the trace, or anything is
//! not finite, the Schur decomposition of nalgebra is used instead. A case's two matrices are
//! solved side by side ([`eigenvalues_pair`]).
//!
//! Why not nalgebra alone: for one realistic 4×4 state matrix (release, one thread, measured
//! before this module was written, 7604c0e, 2026-12-13) the quartic with its Newton steps
//! took 0.71 µs at a backward error of 2.2·10⁻¹⁶, nalgebra's `Schur::try_new` 2.0 µs and
//! `Matrix4::complex_eigenvalues` 1.7–2.0 µs (which has no iteration limit and unwraps: a
//! pathological matrix can hang or panic), faer's `evd_real` 5.1 µs. Ferrari's resolvent
//! cubic must take its largest real root: the first Cardano root gave O(1) errors on about
//! 2 % of matrices. The benchmarks are `eigen_*` in `benches/case.rs`; current figures in
//! `docs/performance.md`.

use nalgebra::{Complex, Matrix4};

pub type C64 = Complex<f64>;

/// Which method produced the eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    #[default]
    Quartic,
    Schur,
}

/// Coefficients (c3, c2, c1, c0) of det(sI − A) = s⁴ + c3 s³ + c2 s² + c1 s + c0, from the
/// sums of A's principal minors: c3 = −tr A, c2 = Σ 2×2 minors, c1 = −Σ 3×3 minors,
/// c0 = det A (about a third of the operations of the Faddeev–LeVerrier recursion's three
/// matrix products; the 2×2 minors of rows 2–3 serve both the 3×3 minors and det A).
pub fn char_poly(a: &[[f64; 4]; 4]) -> [f64; 4] {
    char_poly_of(a, &[[Cell::Any; 4]; 4])
}

/// What a structured matrix holds in one place.
#[derive(Clone, Copy, PartialEq)]
enum Cell {
    Zero,
    One,
    Any,
}

/// The zeros and the one of the longitudinal matrix (Eq. 4.12, states ΔV, Δα, q, ΔΘ): X does
/// not depend on q, and ΔΘ̇ = q.
const LONGITUDINAL: [[Cell; 4]; 4] = {
    use Cell::{Any, One, Zero};
    [
        [Any, Any, Zero, Any],
        [Any, Any, Any, Any],
        [Any, Any, Any, Any],
        [Zero, Zero, One, Zero],
    ]
};

/// The zeros of the lateral matrix (Eq. 4.50, states β, p, r, Φ): L and N do not depend on
/// Φ, Φ̇ not on β or Φ.
const LATERAL: [[Cell; 4]; 4] = {
    use Cell::{Any, Zero};
    [
        [Any, Any, Any, Any],
        [Any, Any, Any, Zero],
        [Any, Any, Any, Zero],
        [Zero, Any, Any, Zero],
    ]
};

/// `a` has the zeros and ones of `pattern`.
#[inline(always)]
fn fits(a: &[[f64; 4]; 4], pattern: &[[Cell; 4]; 4]) -> bool {
    // Plain loops over the indices, which the compiler unrolls to the pattern's few tests (an
    // iterator chain of `flatten` and `zip` cost a tenth of the eigenvalues).
    let mut fits = true;
    for i in 0..4 {
        for j in 0..4 {
            fits &= match pattern[i][j] {
                Cell::Zero => a[i][j] == 0.0,
                Cell::One => a[i][j] == 1.0,
                Cell::Any => true,
            };
        }
    }
    fits
}

/// A matrix entry in the characteristic polynomial of a structured matrix: the products with
/// a known zero or one are left out (the compiler folds the matches of a constant pattern).
/// With finite entries each product left out is ±0 or exact, and adding ±0 changes nothing
/// but a zero's sign, so every other operation has the same operands as in the general form:
/// the same coefficients bit for bit, but for the sign of a zero (tested). With the two state
/// matrices' patterns, 1.4 % fewer instructions a case.
#[derive(Clone, Copy)]
enum Entry {
    Zero,
    One,
    Value(f64),
}

impl Entry {
    #[inline(always)]
    fn value(self) -> f64 {
        match self {
            Entry::Zero => 0.0,
            Entry::One => 1.0,
            Entry::Value(x) => x,
        }
    }
}

impl std::ops::Mul for Entry {
    type Output = Entry;
    #[inline(always)]
    fn mul(self, other: Entry) -> Entry {
        match (self, other) {
            (Entry::Zero, _) | (_, Entry::Zero) => Entry::Zero,
            (Entry::One, x) | (x, Entry::One) => x,
            (x, y) => Entry::Value(x.value() * y.value()),
        }
    }
}

impl std::ops::Add for Entry {
    type Output = Entry;
    #[inline(always)]
    fn add(self, other: Entry) -> Entry {
        match (self, other) {
            (Entry::Zero, x) | (x, Entry::Zero) => x,
            (x, y) => Entry::Value(x.value() + y.value()),
        }
    }
}

impl std::ops::Sub for Entry {
    type Output = Entry;
    #[inline(always)]
    fn sub(self, other: Entry) -> Entry {
        match (self, other) {
            (x, Entry::Zero) => x,
            (Entry::Zero, y) => -y,
            (x, y) => Entry::Value(x.value() - y.value()),
        }
    }
}

impl std::ops::Neg for Entry {
    type Output = Entry;
    #[inline(always)]
    fn neg(self) -> Entry {
        match self {
            Entry::Zero => Entry::Zero,
            x => Entry::Value(-x.value()),
        }
    }
}

/// [`char_poly`] of a matrix with the zeros and ones of `pattern` (which it must have).
#[inline(always)]
fn char_poly_of(a: &[[f64; 4]; 4], pattern: &[[Cell; 4]; 4]) -> [f64; 4] {
    // Functions that are always inlined, called through macros: the pattern's matches fold
    // only where every call is inlined, and with closures 12 % more instructions a case were
    // run (cachegrind).
    #[inline(always)]
    fn e(a: &[[f64; 4]; 4], pattern: &[[Cell; 4]; 4], i: usize, j: usize) -> Entry {
        match pattern[i][j] {
            Cell::Zero => Entry::Zero,
            Cell::One => Entry::One,
            Cell::Any => Entry::Value(a[i][j]),
        }
    }
    // The 2×2 minor of rows (i, j) and columns (k, l).
    #[inline(always)]
    fn minor(a: &[[f64; 4]; 4], p: &[[Cell; 4]; 4], [i, j, k, l]: [usize; 4]) -> Entry {
        e(a, p, i, k) * e(a, p, j, l) - e(a, p, i, l) * e(a, p, j, k)
    }
    // The 3×3 principal minor of rows and columns (i, j, k), expanded along row i.
    #[inline(always)]
    fn minor3(a: &[[f64; 4]; 4], p: &[[Cell; 4]; 4], [i, j, k]: [usize; 3]) -> Entry {
        e(a, p, i, i) * minor(a, p, [j, k, j, k]) - e(a, p, i, j) * minor(a, p, [j, k, i, k])
            + e(a, p, i, k) * minor(a, p, [j, k, i, j])
    }
    macro_rules! e {
        ($i:expr, $j:expr) => {
            e(a, pattern, $i, $j)
        };
    }
    macro_rules! m {
        ($i:expr, $j:expr, $k:expr, $l:expr) => {
            minor(a, pattern, [$i, $j, $k, $l])
        };
    }
    macro_rules! p3 {
        ($i:expr, $j:expr, $k:expr) => {
            minor3(a, pattern, [$i, $j, $k])
        };
    }
    let c3 = -(e!(0, 0) + e!(1, 1) + e!(2, 2) + e!(3, 3));
    let c2 = m!(0, 1, 0, 1)
        + m!(0, 2, 0, 2)
        + m!(0, 3, 0, 3)
        + m!(1, 2, 1, 2)
        + m!(1, 3, 1, 3)
        + m!(2, 3, 2, 3);
    let c1 = -(p3!(0, 1, 2) + p3!(0, 1, 3) + p3!(0, 2, 3) + p3!(1, 2, 3));
    // det A by Laplace along rows 0–1 and 2–3 (six complementary 2×2 minors).
    let c0 = m!(0, 1, 0, 1) * m!(2, 3, 2, 3) - m!(0, 1, 0, 2) * m!(2, 3, 1, 3)
        + m!(0, 1, 0, 3) * m!(2, 3, 1, 2)
        + m!(0, 1, 1, 2) * m!(2, 3, 0, 3)
        - m!(0, 1, 1, 3) * m!(2, 3, 0, 2)
        + m!(0, 1, 2, 3) * m!(2, 3, 0, 1);
    [c3, c2, c1, c0].map(Entry::value)
}

/// p(s) and p'(s) of the monic quartic with coefficients `c` (Horner).
fn eval(c: &[f64; 4], s: C64) -> (C64, C64) {
    let mut p = C64::new(1.0, 0.0);
    let mut dp = C64::new(0.0, 0.0);
    for &ck in c {
        dp = dp * s + p;
        p = p * s + ck;
    }
    (p, dp)
}

/// ∛x to a few ulp: an exponent-thirds first guess (within 4 %) and three steps of Halley's
/// iteration y ← y (y³ + 2x)/(2y³ + x), which converges cubically (4 % → 10⁻⁴ → 10⁻¹³ → ulp). The
/// root it serves is polished by Newton afterwards; `f64::cbrt` links to a slow software
/// version here (3 % of a case's time in perf).
fn cube_root(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let a = x.abs();
    // Dividing the biased exponent (and mantissa bits) by three: the classic first guess.
    let guess = f64::from_bits(a.to_bits() / 3 + 0x2a9f_7893_782d_a1ce);
    let halley = |y: f64| {
        let y3 = y * y * y;
        // The ratio first: y·(y³ + 2x) would underflow for tiny x.
        y * ((y3 + 2.0 * a) / (2.0 * y3 + a))
    };
    halley(halley(halley(guess))).copysign(x)
}

/// The largest real root of t³ + a t² + b t + c in closed form (Cardano, or the trigonometric
/// form for three real roots), before [`cubic_newton`].
#[inline(always)]
fn cubic_guess(a: f64, b: f64, c: f64) -> f64 {
    let p = b - a * a / 3.0;
    let q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
    let shift = -a / 3.0;
    let disc = q * q / 4.0 + p * p * p / 27.0;
    if disc < 0.0 {
        // Three real roots: trigonometric form, k = 0 is the largest.
        let r = (-p / 3.0).sqrt();
        let arg = (-q / (2.0 * r * r * r)).clamp(-1.0, 1.0);
        2.0 * r * (arg.acos() / 3.0).cos() + shift
    } else {
        let sd = disc.sqrt();
        cube_root(-q / 2.0 + sd) + cube_root(-q / 2.0 - sd) + shift
    }
}

/// Up to three Newton steps on t³ + a t² + b t + c from `t`.
#[inline(always)]
fn cubic_newton(a: f64, b: f64, c: f64, mut t: f64) -> f64 {
    for _ in 0..3 {
        let f = ((t + a) * t + b) * t + c;
        let df = (3.0 * t + 2.0 * a) * t + b;
        if df.abs() < 1e-300 {
            break;
        }
        let step = f / df;
        t -= step;
        if step.abs() <= 1e-16 * t.abs() {
            break;
        }
    }
    t
}

/// Roots of s² + b s + c (real coefficients): two reals or a conjugate pair.
fn quadratic(b: f64, c: f64) -> [C64; 2] {
    let disc = b * b / 4.0 - c;
    if disc >= 0.0 {
        // Stable form: avoid cancellation.
        let q = -(b / 2.0 + b.signum() * disc.sqrt());
        let q = if b == 0.0 { disc.sqrt() } else { q };
        let r1 = q;
        let r2 = if q != 0.0 { c / q } else { -q };
        [C64::new(r1, 0.0), C64::new(r2, 0.0)]
    } else {
        let im = (-disc).sqrt();
        [C64::new(-b / 2.0, im), C64::new(-b / 2.0, -im)]
    }
}

/// Roots of the monic quartic s⁴ + c3 s³ + c2 s² + c1 s + c0 (Ferrari), unpolished.
pub fn quartic_roots(c: &[f64; 4]) -> [C64; 4] {
    let d = Depressed::of(c);
    let m = (!d.biquadratic).then(|| {
        let [a, b, c] = d.resolvent();
        cubic_newton(a, b, c, cubic_guess(a, b, c))
    });
    d.roots(m)
}

/// The depressed quartic y⁴ + p y² + q y + r of a monic quartic, s = y − c3/4 — the stages of
/// [`quartic_roots`], which [`eigenvalues_pair`] takes for two quartics side by side.
#[derive(Clone, Copy)]
struct Depressed {
    sh: f64,
    p: f64,
    q: f64,
    r: f64,
    /// Biquadratic (q negligible): no resolvent cubic.
    biquadratic: bool,
}

impl Depressed {
    #[inline(always)]
    fn of(c: &[f64; 4]) -> Depressed {
        let [c3, c2, c1, c0] = *c;
        let sh = c3 / 4.0;
        let p = c2 - 3.0 * c3 * c3 / 8.0;
        let q = c1 - c3 * c2 / 2.0 + c3 * c3 * c3 / 8.0;
        let r = c0 - c3 * c1 / 4.0 + c3 * c3 * c2 / 16.0 - 3.0 * c3.powi(4) / 256.0;
        // Biquadratic when |q| ≤ 10⁻¹⁴ s^(3/2), s = max(|p|, √|r|, |q|^(2/3)): squared, and as
        // the |q| term can only hold for q = 0, q² ≤ 10⁻²⁸ max(|p|³, |r|^(3/2)) (no powf, no
        // cbrt).
        let cube = (p.abs().powi(3)).max(r.abs() * r.abs().sqrt());
        let biquadratic = q == 0.0 || q * q <= 1e-28 * cube;
        Depressed {
            sh,
            p,
            q,
            r,
            biquadratic,
        }
    }

    /// Coefficients of the resolvent cubic m³ + p m² + (p²/4 − r) m − q²/8 = 0; its largest
    /// root is > 0.
    #[inline(always)]
    fn resolvent(&self) -> [f64; 3] {
        let (p, q, r) = (self.p, self.q, self.r);
        [p, p * p / 4.0 - r, -q * q / 8.0]
    }

    /// The four roots, from the resolvent's largest root `m` (`None` when biquadratic).
    #[inline(always)]
    fn roots(&self, m: Option<f64>) -> [C64; 4] {
        let (p, q, r, sh) = (self.p, self.q, self.r, self.sh);
        let shift = |ys: [C64; 4]| ys.map(|y| y - sh);
        let Some(m) = m else {
            // Biquadratic: y² = z, z² + p z + r = 0.
            let zs = quadratic(p, r);
            let mut out = [C64::new(0.0, 0.0); 4];
            for (i, z) in zs.iter().enumerate() {
                let w = z.sqrt();
                out[2 * i] = w;
                out[2 * i + 1] = -w;
            }
            return shift(out);
        };
        let m = m.max(1e-300);
        let s2m = (2.0 * m).sqrt();
        // (y² + p/2 + m)² = 2m (y − q/(4m))²  ⇒  y² ∓ √(2m) y + (p/2 + m ± q/(2√(2m))) = 0.
        let [y1, y2] = quadratic(-s2m, p / 2.0 + m + q / (2.0 * s2m));
        let [y3, y4] = quadratic(s2m, p / 2.0 + m - q / (2.0 * s2m));
        shift([y1, y2, y3, y4])
    }
}

/// Newton steps on p(s). The roots come as the two quadratic factors' pairs (0, 1) and (2, 3);
/// of a conjugate pair only the first root is iterated and the other set to its conjugate
/// (p has real coefficients, so its iterates would be exactly the conjugates anyway). Returns
/// which roots [`newton`] left converged (a conjugate partner as its partner).
#[inline(always)]
fn polish(c: &[f64; 4], roots: &mut [C64; 4]) -> [bool; 4] {
    let mut converged = [false; 4];
    for k in [0, 2] {
        let conjugate = roots[k].im != 0.0 && roots[k + 1] == roots[k].conj();
        converged[k] = newton(c, &mut roots[k]);
        if conjugate {
            roots[k + 1] = roots[k].conj();
            converged[k + 1] = converged[k];
        } else {
            converged[k + 1] = newton(c, &mut roots[k + 1]);
        }
    }
    converged
}

/// Up to two Newton steps on one root; a real root stays real. Newton converges
/// quadratically at a simple root, so after a step smaller than 10⁻⁸|z| the error left is of
/// the order of 10⁻¹⁶|z| and a second step would not change the root (a multiple root, where
/// convergence is slower, is left to the residual check of [`eigenvalues`]).
///
/// The magnitudes are compared squared (no square roots): |p'| against 10⁻³⁰⁰ as |p'|²
/// against 10⁻³⁰⁰·10⁻³⁰⁰ would underflow, so a vanishing p' is caught by the step that is not
/// finite instead (the root is left as it is, as before).
///
/// Returns whether the last step taken was smaller than 10⁻⁸|z| (*converged*). Such a root
/// passes the residual check of [`eigenvalues`] without it being taken: with the step
/// h = −p(z₀)/p'(z₀) the first-order terms of p(z₀ + h) cancel, and the rest,
/// Σⱼ≥₂ p⁽ʲ⁾(z₀) hʲ/j!, is at most Σₖ |cₖ||z|ᵏ · Σⱼ≥₂ C(4, j) |h/z|ʲ ≈ 6·10⁻¹⁶ of the
/// residual's scale (its rounding about 10⁻¹⁶ of it), far below the check's 10⁻¹¹; the roots are
/// the same, and the check's two evaluations of p a matrix are saved (tested).
fn newton(c: &[f64; 4], z: &mut C64) -> bool {
    if z.im == 0.0 {
        let (stepped, converged) = newton_real(c, &mut z.re);
        if stepped {
            z.im = 0.0;
        }
        return converged;
    }
    for _ in 0..2 {
        let (p, dp) = eval(c, *z);
        let step = p / dp;
        if !step.re.is_finite() || !step.im.is_finite() {
            return false;
        }
        *z -= step;
        if step.norm_sqr() <= 1e-16 * z.norm_sqr() {
            return true;
        }
    }
    false
}

/// p(x) and p'(x) at a real x: the real parts of [`eval`] there, bit for bit (the imaginary
/// parts are zero and the products with them add nothing).
fn eval_real(c: &[f64; 4], x: f64) -> (f64, f64) {
    let (mut p, mut dp) = (1.0, 0.0);
    for &ck in c {
        dp = dp * x + p;
        p = p * x + ck;
    }
    (p, dp)
}

/// [`newton`] on a real root in real arithmetic, the same steps bit for bit: the step is
/// (p·p')/(p'·p'), as the complex quotient forms it, not p/p'. Roll and spiral are two of the
/// five roots polished per case (a conjugate pair is polished once); in complex arithmetic
/// each of their steps took four times the multiplications. Whether a step was taken, and
/// whether the last one converged (as in [`newton`]).
fn newton_real(c: &[f64; 4], x: &mut f64) -> (bool, bool) {
    let mut stepped = false;
    for _ in 0..2 {
        let (p, dp) = eval_real(c, *x);
        let step = (p * dp) / (dp * dp);
        if !step.is_finite() {
            return (stepped, false);
        }
        *x -= step;
        stepped = true;
        if step * step <= 1e-16 * (*x * *x) {
            return (true, true);
        }
    }
    (stepped, false)
}

/// |z| without the overflow-safe (and slow) hypot: eigenvalues of state matrices are moderate.
fn abs(z: C64) -> f64 {
    (z.re * z.re + z.im * z.im).sqrt()
}

/// Relative residual |p(λ)| / Σ|ck||λ|^k of a root; of a real root in real arithmetic, with
/// the same values as the complex one (|x| as √(x·x), as [`abs`] takes it).
fn residual(c: &[f64; 4], z: C64) -> f64 {
    let (p_abs, n) = if z.im == 0.0 {
        let (p, _) = eval_real(c, z.re);
        ((p * p).sqrt(), (z.re * z.re).sqrt())
    } else {
        let (p, _) = eval(c, z);
        (abs(p), abs(z))
    };
    let scale =
        n.powi(4) + c[0].abs() * n.powi(3) + c[1].abs() * n * n + c[2].abs() * n + c[3].abs();
    p_abs / scale.max(1e-300)
}

/// Eigenvalues by the Schur decomposition (robust path).
pub fn schur_eigenvalues(a: &[[f64; 4]; 4]) -> Option<[C64; 4]> {
    let m = Matrix4::from_fn(|i, j| a[i][j]);
    let schur = nalgebra::Schur::try_new(m, f64::EPSILON, 500)?;
    let ev = schur.complex_eigenvalues();
    Some([ev[0], ev[1], ev[2], ev[3]])
}

/// All four eigenvalues of a real 4×4 matrix and the method used. `None` only when both
/// methods fail (non-finite input).
pub fn eigenvalues(a: &[[f64; 4]; 4]) -> Option<([C64; 4], Method)> {
    let (c, scale) = coefficients(a)?;
    let mut roots = quartic_roots(&c);
    let converged = polish(&c, &mut roots);
    accept(a, &c, scale, roots, converged)
}

/// [`eigenvalues`] of two matrices, bit for bit, taken stage by stage side by side: each
/// stage of one quartic is a chain of dependent operations (square roots, divisions, the
/// arc cosine and cosine of the resolvent cubic, its Newton steps), whose latency the
/// processor hides by running the other quartic's stage beside it, which it cannot do when
/// one matrix's thousand instructions come after the other's.
pub fn eigenvalues_pair(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [Option<([C64; 4], Method)>; 2] {
    let (ca, cb) = (coefficients(a), coefficients(b));
    let (Some((ca, scale_a)), Some((cb, scale_b))) = (ca, cb) else {
        return [eigenvalues(a), eigenvalues(b)];
    };
    let (da, db) = (Depressed::of(&ca), Depressed::of(&cb));
    let (ra, rb) = (da.resolvent(), db.resolvent());
    let guess_a = (!da.biquadratic).then(|| cubic_guess(ra[0], ra[1], ra[2]));
    let guess_b = (!db.biquadratic).then(|| cubic_guess(rb[0], rb[1], rb[2]));
    let ma = guess_a.map(|t| cubic_newton(ra[0], ra[1], ra[2], t));
    let mb = guess_b.map(|t| cubic_newton(rb[0], rb[1], rb[2], t));
    let (mut roots_a, mut roots_b) = (da.roots(ma), db.roots(mb));
    let (conv_a, conv_b) = (polish(&ca, &mut roots_a), polish(&cb, &mut roots_b));
    [
        accept(a, &ca, scale_a, roots_a, conv_a),
        accept(b, &cb, scale_b, roots_b, conv_b),
    ]
}

/// The characteristic polynomial of `a` and its largest |aij|; `None` when an entry is not
/// finite.
#[inline(always)]
fn coefficients(a: &[[f64; 4]; 4]) -> Option<([f64; 4], f64)> {
    // The largest |aij| and whether all are finite, in one pass of plain comparisons (false
    // for NaN): `f64::max` and `is_finite` took a NaN test and a blend per entry, a third of
    // this function's own instructions (cachegrind). With every entry finite, the maximum is
    // the one `f64::max` gives. One lane per column, so that the rows are compared four
    // entries at a time (one chain through all sixteen entries took 140 instructions).
    let (mut lanes, mut finite) = ([0.0_f64; 4], [true; 4]);
    for row in a {
        for j in 0..4 {
            let ax = row[j].abs();
            finite[j] &= ax < f64::INFINITY;
            lanes[j] = if ax > lanes[j] { ax } else { lanes[j] };
        }
    }
    if !finite.iter().all(|&f| f) {
        return None;
    }
    let highest = |x: f64, y: f64| if x > y { x } else { y };
    let scale = highest(highest(lanes[0], lanes[1]), highest(lanes[2], lanes[3]));
    // The state matrices' zeros and one left out where they hold.
    let c = if fits(a, &LONGITUDINAL) {
        char_poly_of(a, &LONGITUDINAL)
    } else if fits(a, &LATERAL) {
        char_poly_of(a, &LATERAL)
    } else {
        char_poly(a)
    };
    Some((c, scale))
}

/// The polished roots of `a`'s characteristic polynomial `c` if they pass the checks, else the
/// Schur decomposition's eigenvalues.
#[inline(always)]
fn accept(
    a: &[[f64; 4]; 4],
    c: &[f64; 4],
    scale: f64,
    roots: [C64; 4],
    converged: [bool; 4],
) -> Option<([C64; 4], Method)> {
    let c = *c;
    // A conjugate partner (set by `polish`) has its partner's residual: checked once; a root
    // Newton left converged needs no check (see `newton`).
    let ok = roots.iter().enumerate().all(|(k, z)| {
        let partner_checked = k % 2 == 1 && z.im != 0.0 && *z == roots[k - 1].conj();
        z.re.is_finite()
            && z.im.is_finite()
            && (converged[k] || partner_checked || residual(&c, *z) < 1e-11)
    });
    // Vieta check: the roots' sum must be the trace.
    let sum: f64 = roots.iter().map(|z| z.re).sum();
    let trace = -c[0];
    let scale = scale.max(1e-300);
    if ok && (sum - trace).abs() <= 1e-9 * scale {
        Some((roots, Method::Quartic))
    } else {
        schur_eigenvalues(a).map(|r| (r, Method::Schur))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut v: Vec<C64>) -> Vec<C64> {
        v.sort_by(|a, b| {
            a.re.partial_cmp(&b.re)
                .unwrap()
                .then(a.im.partial_cmp(&b.im).unwrap())
        });
        v
    }

    fn matched_error(a: &[C64], b: &[C64]) -> f64 {
        // Greedy match (each exact root to the nearest unused one).
        let mut used = [false; 4];
        let mut worst: f64 = 0.0;
        for x in a {
            let (j, d) = b
                .iter()
                .enumerate()
                .filter(|(j, _)| !used[*j])
                .map(|(j, y)| (j, (x - y).norm() / x.norm().max(1e-3)))
                .min_by(|p, q| p.1.partial_cmp(&q.1).unwrap())
                .unwrap();
            used[j] = true;
            worst = worst.max(d);
        }
        worst
    }

    /// A NaN or an infinity anywhere in the matrix gives no eigenvalues (each entry is checked,
    /// in whichever lane of the scan it falls).
    #[test]
    fn non_finite_entries_give_none() {
        let base = [
            [-0.02, 0.1, 0.0, -9.81],
            [-0.3, -1.2, 60.0, 0.0],
            [0.001, -0.05, -1.5, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        assert!(eigenvalues(&base).is_some());
        for i in 0..4 {
            for j in 0..4 {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut a = base;
                    a[i][j] = bad;
                    assert!(eigenvalues(&a).is_none(), "a[{i}][{j}] = {bad}");
                }
            }
        }
    }

    #[test]
    fn diagonal_and_companion_cases() {
        let d = [
            [-1.0, 0.0, 0.0, 0.0],
            [0.0, -2.0, 0.0, 0.0],
            [0.0, 0.0, 3.0, 0.0],
            [0.0, 0.0, 0.0, -4.0],
        ];
        let (ev, _) = eigenvalues(&d).unwrap();
        let got: Vec<f64> = sorted(ev.to_vec()).iter().map(|z| z.re).collect();
        for (g, e) in got.iter().zip([-4.0, -2.0, -1.0, 3.0]) {
            assert!((g - e).abs() < 1e-12, "{got:?}");
        }
        // Two conjugate pairs: rotation blocks.
        let r = [
            [-0.5, 2.0, 0.0, 0.0],
            [-2.0, -0.5, 0.0, 0.0],
            [0.0, 0.0, -0.01, 0.1],
            [0.0, 0.0, -0.1, -0.01],
        ];
        let (ev, m) = eigenvalues(&r).unwrap();
        assert_eq!(m, Method::Quartic);
        let exact = [
            C64::new(-0.5, 2.0),
            C64::new(-0.5, -2.0),
            C64::new(-0.01, 0.1),
            C64::new(-0.01, -0.1),
        ];
        assert!(matched_error(&exact, &ev) < 1e-10);
    }

    /// Stiff (widely separated) and near-repeated cases against the Schur decomposition.
    #[test]
    fn stiff_and_near_repeated_against_schur() {
        let cases: Vec<[[f64; 4]; 4]> = vec![
            // Transport longitudinal: phugoid 1e-2, short period ~1 (stiff by 100).
            [
                [-0.012, 4.0, 0.0, -9.81],
                [-0.0014, -0.72, 1.0, 0.0],
                [0.0002, -1.9, -0.9, 0.0],
                [0.0, 0.0, 1.0, 0.0],
            ],
            // Lateral with a very slow spiral and a fast roll (stiff by 1e4).
            [
                [-0.1, 0.0, -1.0, 0.065],
                [-5.0, -3.5, 0.6, 0.0],
                [1.5, -0.05, -0.2, 0.0],
                [0.0, 1.0, 0.0, 0.0],
            ],
            // Near-repeated real roots.
            [
                [-1.0, 1e-4, 0.0, 0.0],
                [0.0, -1.0 - 1e-6, 1e-3, 0.0],
                [0.0, 0.0, -2.0, 1.0],
                [0.0, 0.0, 0.0, -2.0 + 1e-7],
            ],
            // Near-repeated complex pairs.
            [
                [-0.3, 1.0, 0.01, 0.0],
                [-1.0, -0.3, 0.0, 0.01],
                [0.0, 0.0, -0.3001, 1.0001],
                [0.0, 0.0, -1.0001, -0.3001],
            ],
            // One zero eigenvalue (neutral heading-like state).
            [
                [-0.5, 1.0, 0.0, 0.0],
                [-2.0, -0.4, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, -1.0],
            ],
        ];
        for (k, a) in cases.iter().enumerate() {
            let (ev, _) = eigenvalues(a).unwrap();
            let schur = schur_eigenvalues(a).unwrap();
            let err = matched_error(&schur, &ev);
            // Near-repeated roots are ill-conditioned for any method: √ε-level agreement there.
            let tol = if k == 2 || k == 3 { 1e-6 } else { 1e-9 };
            assert!(err < tol, "case {k}: {err:e}\n{ev:?}\n{schur:?}");
        }
    }

    /// Deterministic pseudo-random numbers in [−1, 1) (a linear congruential generator).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    #[test]
    fn random_matrices_match_schur() {
        // Deterministic pseudo-random matrices of flight-dynamics scale.
        let mut rnd = uniform(12345);
        let mut quartic = 0;
        for _ in 0..2000 {
            let mut a = [[0.0; 4]; 4];
            for row in a.iter_mut() {
                for x in row.iter_mut() {
                    *x = rnd() * 10f64.powf(2.0 * rnd());
                }
            }
            let (ev, m) = eigenvalues(&a).unwrap();
            quartic += usize::from(m == Method::Quartic);
            let schur = schur_eigenvalues(&a).unwrap();
            let err = matched_error(&schur, &ev);
            assert!(err < 1e-6, "{err:e} {a:?}");
            let tr: f64 = ev.iter().map(|z| z.re).sum();
            assert!((tr - (a[0][0] + a[1][1] + a[2][2] + a[3][3])).abs() < 1e-8 * 100.0);
        }
        assert!(
            quartic > 1500,
            "the fast path should serve most matrices: {quartic}/2000"
        );
    }

    /// A root that Newton left converged passes the residual check by a wide margin, so that
    /// [`eigenvalues`] may skip the check for it; and a multiple root, where Newton converges
    /// slowly, is not taken for converged (it is left to the check).
    #[test]
    fn converged_roots_pass_the_residual_check() {
        let mut rnd = uniform(4711);
        let (mut converged_roots, mut worst) = (0, 0.0_f64);
        for _ in 0..4000 {
            let mut a = [[0.0; 4]; 4];
            for row in a.iter_mut() {
                for x in row.iter_mut() {
                    *x = rnd() * 10f64.powf(2.0 * rnd());
                }
            }
            let c = char_poly(&a);
            let mut roots = quartic_roots(&c);
            let converged = polish(&c, &mut roots);
            for (z, done) in roots.iter().zip(converged) {
                if done {
                    converged_roots += 1;
                    worst = worst.max(residual(&c, *z));
                }
            }
        }
        assert!(
            converged_roots > 14_000,
            "{converged_roots} of 16,000 roots converged"
        );
        assert!(
            worst < 1e-13,
            "worst residual of a converged root {worst:e}"
        );
        // (s + 1)⁴: a fourfold root, which Newton approaches linearly.
        let c = [4.0, 6.0, 4.0, 1.0];
        let mut roots = [
            C64::new(-1.001, 0.0),
            C64::new(-0.999, 0.0),
            C64::new(-1.0, 1e-3),
            C64::new(-1.0, -1e-3),
        ];
        assert_eq!(polish(&c, &mut roots), [false; 4], "{roots:?}");
    }

    /// Two matrices side by side give each one's eigenvalues and method bit for bit: random
    /// matrices of both patterns, with zeros (biquadratic and repeated roots among them), and
    /// a non-finite one beside a finite one.
    #[test]
    fn pairs_are_the_single_eigenvalues() {
        let mut rnd = uniform(2024);
        let mut matrix = |pattern: &[[Cell; 4]; 4]| {
            let mut a = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    a[i][j] = match pattern[i][j] {
                        Cell::Zero => 0.0,
                        Cell::One => 1.0,
                        // A fifth of the free entries zero.
                        Cell::Any if rnd() < -0.6 => 0.0,
                        Cell::Any => rnd() * 10f64.powf(2.0 * rnd()),
                    };
                }
            }
            a
        };
        let bits = |r: Option<([C64; 4], Method)>| {
            r.map(|(z, m)| (z.map(|z| (z.re.to_bits(), z.im.to_bits())), m))
        };
        let mut methods = [0; 2];
        for k in 0..3000 {
            let a = matrix(&LONGITUDINAL);
            let b = if k % 2 == 0 {
                matrix(&LATERAL)
            } else {
                matrix(&[[Cell::Any; 4]; 4])
            };
            let [pa, pb] = eigenvalues_pair(&a, &b);
            assert_eq!(bits(pa), bits(eigenvalues(&a)), "{a:?}");
            assert_eq!(bits(pb), bits(eigenvalues(&b)), "{b:?}");
            for r in [pa, pb] {
                methods[usize::from(r.unwrap().1 == Method::Schur)] += 1;
            }
        }
        assert!(
            methods[0] > 5000 && methods[1] > 0,
            "quartic, Schur: {methods:?}"
        );
        let mut bad = matrix(&LATERAL);
        bad[2][1] = f64::NAN;
        let good = matrix(&LONGITUDINAL);
        let [pg, pbad] = eigenvalues_pair(&good, &bad);
        assert!(pbad.is_none());
        assert_eq!(bits(pg), bits(eigenvalues(&good)));
        // The biquadratic branch: a matrix whose quartic has no odd part.
        let biq = [
            [0.0, 1.0, 0.0, 0.0],
            [-4.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, -9.0, 0.0],
        ];
        assert!(Depressed::of(&char_poly(&biq)).biquadratic);
        let [p1, p2] = eigenvalues_pair(&biq, &good);
        assert_eq!(bits(p1), bits(eigenvalues(&biq)));
        assert_eq!(bits(p2), bits(eigenvalues(&good)));
    }

    #[test]
    fn cube_root_to_a_few_ulp() {
        for k in -300..300 {
            for m in [1.0, 1.7, 2.9, 5.3, 7.99] {
                let x = m * 10f64.powi(k);
                for v in [x, -x] {
                    let (got, want) = (cube_root(v), v.cbrt());
                    assert!(
                        (got - want).abs() <= 4.0 * f64::EPSILON * want.abs(),
                        "{v:e}: {got:e} vs {want:e}"
                    );
                }
            }
        }
        assert_eq!(cube_root(0.0), 0.0);
        assert_eq!(cube_root(27.0), 3.0);
    }

    /// The structured coefficients are the general ones, bit for bit but for a zero's sign,
    /// on random matrices of each pattern (entries zero, one or any); and the models the
    /// analysis builds have their pattern, so that the structured form serves them.
    #[test]
    fn structured_char_poly_is_the_general_one() {
        use proptest::prelude::*;
        let entry = prop_oneof![Just(0.0), Just(-0.0), Just(1.0), -50.0..50.0_f64];
        let mut runner = proptest::test_runner::TestRunner::default();
        for pattern in [LONGITUDINAL, LATERAL] {
            runner
                .run(&proptest::array::uniform16(entry.clone()), |e| {
                    let mut a = [[0.0; 4]; 4];
                    for (k, x) in e.into_iter().enumerate() {
                        let (i, j) = (k / 4, k % 4);
                        a[i][j] = match pattern[i][j] {
                            Cell::Zero => 0.0,
                            Cell::One => 1.0,
                            Cell::Any => x,
                        };
                    }
                    assert!(fits(&a, &pattern));
                    let (got, want) = (char_poly_of(&a, &pattern), char_poly(&a));
                    for (g, w) in got.iter().zip(want) {
                        assert!(*g == w && (w == 0.0 || g.to_bits() == w.to_bits()));
                        assert_eq!(*g == 0.0, w == 0.0, "{a:?}");
                    }
                    Ok(())
                })
                .unwrap();
        }
        let long = crate::physics::dynamics::tests::long_example().model().a;
        assert!(fits(&long, &LONGITUDINAL));
        let mut off = long;
        off[3][2] = 1.0 + f64::EPSILON;
        assert!(!fits(&off, &LONGITUDINAL));
        let ac = crate::aircraft::a300_with(&["flight.climb_angle_deg=3".to_string()]);
        let cond = crate::analysis::Condition {
            speed: 120.0,
            altitude: 2000.0,
        };
        let lat = crate::analysis::analyze(&ac, cond).unwrap().dynamics.lat.a;
        assert!(fits(&lat, &LATERAL));
    }

    /// The principal-minor coefficients against the Faddeev–LeVerrier recursion
    /// (cₖ from traces of A·(A^(k−1) + …)), on random matrices of flight-dynamics scale.
    #[test]
    fn char_poly_equals_faddeev_leverrier() {
        let leverrier = |a: &[[f64; 4]; 4]| {
            let mul = |x: &[[f64; 4]; 4], y: &[[f64; 4]; 4]| {
                let mut r = [[0.0; 4]; 4];
                for i in 0..4 {
                    for j in 0..4 {
                        r[i][j] = (0..4).map(|k| x[i][k] * y[k][j]).sum();
                    }
                }
                r
            };
            let trace = |x: &[[f64; 4]; 4]| (0..4).map(|i| x[i][i]).sum::<f64>();
            let mut m = *a;
            let mut c = [0.0; 4];
            for k in 1..=4 {
                let ak = if k == 1 { *a } else { mul(a, &m) };
                c[k - 1] = -trace(&ak) / k as f64;
                m = ak;
                for (i, row) in m.iter_mut().enumerate() {
                    row[i] += c[k - 1];
                }
            }
            c
        };
        let mut rnd = uniform(987);
        for _ in 0..500 {
            let mut a = [[0.0; 4]; 4];
            for row in a.iter_mut() {
                for x in row.iter_mut() {
                    *x = rnd() * 10f64.powf(rnd());
                }
            }
            let (got, want) = (char_poly(&a), leverrier(&a));
            let scale: f64 = a.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
            for (k, (g, w)) in got.iter().zip(want).enumerate() {
                // cₖ is a sum of products of k + 1 entries.
                let tol = 1e-12 * scale.powi(k as i32 + 1) * 24.0;
                assert!((g - w).abs() <= tol, "c{} {g} vs {w} for {a:?}", 3 - k);
            }
        }
    }
}
