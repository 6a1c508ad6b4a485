//! Memos of pure functions whose inputs the cases of a study share: one altitude for every
//! speed, CG position and tail size of a grid; one speed for every CG position and tail size.
//! A hit returns the value the function returned for the same input bits, so the results are
//! the same bit for bit, whatever the order, the thread or the sharding of the cases; only the
//! time changes (the power functions were 3 % of a case, perf).
//!
//! The aerodynamics at a case's three Mach numbers are remembered by planform and Mach number:
//! one speed and altitude for every CG position and tail size of a grid; with them the minimal
//! tail of the scissor plot, which depends on neither.
//!
//! A [`Memo`] is owned by whoever analyses case after case (a study's worker) and passed to
//! [`crate::analysis::analyze_into`]; the one-off entry points make a fresh one. The level
//! reasons' texts are remembered the same way by the collector of a results table
//! ([`ReasonTexts`]). The physics modules stay free of state.

use crate::analysis::Aero;
use crate::handling::{Reason, ReasonKey};
use crate::physics::atmosphere::{self, Atmosphere};
use crate::physics::dynamics::Angle;
use crate::physics::tail_sizing::Scissor;

/// Entries of the `powf` memo (direct-mapped): a study's speeds, each paired with its two
/// exponents, fit without evicting each other for grids of up to a few hundred speeds.
const POW_SLOTS: usize = 512;

/// One `powf` memo entry: the bits of the base and the exponent, and the power.
#[derive(Clone, Copy)]
struct PowEntry {
    base: u64,
    exponent: u64,
    value: f64,
    valid: bool,
}

const EMPTY: PowEntry = PowEntry {
    base: 0,
    exponent: 0,
    value: 0.0,
    valid: false,
};

/// Entries the aerodynamics memo holds before it starts afresh: a study's speeds times its
/// altitudes for one planform. 896 fill 1,024 buckets of the table (at its load factor of 7/8)
/// of 450 bytes each: under half a megabyte a worker.
const AERO_ENTRIES: usize = 896;

/// One entry of the aerodynamics memo: the aerodynamics, and the minimal tail last taken with
/// them.
struct AeroEntry {
    aero: [Aero; 3],
    min_tail: MinTail,
}

/// The minimal tail last taken with an entry's aerodynamics ([`Memo::min_sh_over_s`]), by the
/// bits of its scissor inputs and CG range; handed out by [`Memo::aero_at`] with the
/// aerodynamics, so that a hit takes one lookup for both.
#[derive(Clone, Copy, Debug, Default)]
pub struct MinTail(Option<([u64; 12], Option<f64>)>);

/// Entries of the angle memo (direct-mapped): an aircraft's few constant angles.
const ANGLE_SLOTS: usize = 8;

/// The memos of one worker's analyses.
pub struct Memo {
    isa: Option<(u64, Atmosphere)>,
    /// [`POW_SLOTS`] entries, made at the first call.
    pow: Vec<PowEntry>,
    aero: hashbrown::HashMap<(u64, u64), AeroEntry>,
    angles: [Option<Angle>; ANGLE_SLOTS],
}

impl Default for Memo {
    fn default() -> Self {
        Self::new()
    }
}

impl Memo {
    /// Empty memos (nothing is allocated until a first call needs it).
    pub fn new() -> Memo {
        Memo {
            isa: None,
            pow: Vec::new(),
            aero: hashbrown::HashMap::new(),
            angles: [None; ANGLE_SLOTS],
        }
    }

    /// [`atmosphere::isa`] at geopotential altitude `h` [m], remembered for the last altitude
    /// (errors are not remembered: they end the case).
    pub fn isa(&mut self, h: f64) -> Result<Atmosphere, String> {
        let key = h.to_bits();
        if let Some((k, atm)) = self.isa
            && k == key
        {
            return Ok(atm);
        }
        let atm = atmosphere::isa(h)?;
        self.isa = Some((key, atm));
        Ok(atm)
    }

    /// `base.powf(exponent)`, remembered in a small direct-mapped table.
    pub fn powf(&mut self, base: f64, exponent: f64) -> f64 {
        let (b, e) = (base.to_bits(), exponent.to_bits());
        // Fibonacci hashing of both keys: neighbouring speeds fall into different slots.
        let slot = (b ^ e.rotate_left(29)).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> (64 - 9);
        if self.pow.is_empty() {
            self.pow = vec![EMPTY; POW_SLOTS];
        }
        let entry = &mut self.pow[slot as usize];
        if entry.valid && entry.base == b && entry.exponent == e {
            return entry.value;
        }
        let value = base.powf(exponent);
        *entry = PowEntry {
            base: b,
            exponent: e,
            value,
            valid: true,
        };
        value
    }

    /// `take()`, the aerodynamics at Mach `mach` and its two neighbours on the planform
    /// `planform` (its id: the planform holds every other input), remembered. The nine lift
    /// slopes (wing, tail and fin) and three Mach-table lookups of a case's three Mach numbers
    /// were 6 % of a default-columns run's instructions, and a grid repeats its Mach numbers
    /// for every CG position and tail size.
    pub fn aero_at(
        &mut self,
        planform: u64,
        mach: f64,
        take: impl FnOnce() -> [Aero; 3],
    ) -> ([Aero; 3], MinTail) {
        let key = (planform, mach.to_bits());
        if let Some(entry) = self.aero.get(&key) {
            return (entry.aero, entry.min_tail);
        }
        if self.aero.len() >= AERO_ENTRIES {
            self.aero.clear();
        }
        let aero = take();
        let min_tail = MinTail::default();
        self.aero.insert(key, AeroEntry { aero, min_tail });
        (aero, min_tail)
    }

    /// [`Scissor::min_sh_over_s`] of `sc` and `cg_range`, remembered with the aerodynamics of
    /// [`Memo::aero_at`]`(planform, mach)` that `sc` was made from (224 instructions a case,
    /// 1.7 %): `kept` is what that call handed out. Every input (with the tail arm and
    /// dynamic-pressure ratio, CLmax and Cm0 with flaps, the requirements) is compared bit for
    /// bit with those it was taken with, so a study that varies them takes it again.
    pub fn min_sh_over_s(
        &mut self,
        kept: MinTail,
        (planform, mach): (u64, f64),
        sc: &Scissor,
        cg_range: f64,
    ) -> Option<f64> {
        let inputs = [
            sc.cl_alpha_wf,
            sc.cl_alpha_h,
            sc.downwash_gradient,
            sc.q_ratio,
            sc.r_h_star,
            sc.l_mu,
            sc.x_lwf,
            sc.min_static_margin,
            sc.cm0_wf_high_lift,
            sc.cl_wf_max,
            sc.cl_h_min,
            cg_range,
        ]
        .map(f64::to_bits);
        // Word by word, without a call to `bcmp`.
        if let MinTail(Some((bits, value))) = kept
            && bits.iter().zip(&inputs).fold(0, |d, (a, b)| d | (a ^ b)) == 0
        {
            return value;
        }
        let value = sc.min_sh_over_s(cg_range);
        if let Some(entry) = self.aero.get_mut(&(planform, mach.to_bits())) {
            entry.min_tail = MinTail(Some((inputs, value)));
        }
        value
    }

    /// [`Angle::new`] of `rad`, remembered: the thrust angle σ and the inertia axes' angle ι
    /// of an aircraft, added to each case's trim angle (a sine and cosine a case each).
    pub fn angle(&mut self, rad: f64) -> Angle {
        let bits = rad.to_bits();
        let slot = (bits.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> (64 - ANGLE_SLOTS.trailing_zeros()))
            as usize;
        match self.angles[slot] {
            Some(a) if a.rad.to_bits() == bits => a,
            _ => {
                let a = Angle::new(rad);
                self.angles[slot] = Some(a);
                a
            }
        }
    }
}

/// Entries of the reason-text memo (direct-mapped): the distinct texts of a results file's
/// five level-reason columns within a few hundred neighbouring cases.
const REASON_SLOTS: usize = 1024;

/// The level reasons' texts, remembered by what decides them ([`Reason::text_key`]):
/// formatting the five level reasons of a row with every column was a tenth of such a run
/// (perf), and neighbouring cases mostly repeat them. Owned by a results table's collector.
#[derive(Default)]
pub struct ReasonTexts {
    table: Vec<Option<(ReasonKey, String)>>,
}

impl ReasonTexts {
    pub fn new() -> ReasonTexts {
        ReasonTexts::default()
    }

    /// Appends `reason`'s text (its `Display`) to `out`.
    pub fn text(&mut self, reason: &Reason, out: &mut String) {
        match reason.text_key() {
            Some(key) => self.keyed(reason, key, out),
            None => reason.put(out),
        }
    }

    /// [`ReasonTexts::text`] of a reason whose [`Reason::text_key`] is `key`, already taken.
    pub fn keyed(&mut self, reason: &Reason, key: ReasonKey, out: &mut String) {
        let hash = crate::handling::reason_key_hash(&key);
        let slot = (hash >> (64 - REASON_SLOTS.trailing_zeros())) as usize;
        if self.table.is_empty() {
            self.table.resize(REASON_SLOTS, None);
        }
        match &mut self.table[slot] {
            Some((k, text)) if crate::handling::same_reason_key(k, &key) => out.push_str(text),
            entry => {
                let start = out.len();
                reason.put(out);
                let text = &out[start..];
                match entry {
                    Some((k, kept)) => {
                        *k = key;
                        kept.clear();
                        kept.push_str(text);
                    }
                    None => *entry = Some((key, text.to_owned())),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memos_return_the_functions_values_bit_for_bit() {
        // Repeats, neighbours that share a slot's hash bits, zero, NaN and infinity.
        let bases = [
            0.0,
            -0.0,
            0.5,
            1.0,
            1.0 + f64::EPSILON,
            2.3,
            90.0 / 100.0,
            f64::NAN,
        ];
        let exponents = [0.0, -0.3, 0.75, 1.5, f64::INFINITY];
        let mut memo = Memo::new();
        let mut texts = ReasonTexts::new();
        for round in 0..3 {
            for &b in &bases {
                for &e in &exponents {
                    let (got, want) = (memo.powf(b, e), b.powf(e));
                    assert_eq!(got.to_bits(), want.to_bits(), "{b}^{e}, round {round}");
                }
            }
        }
        for round in 0..2 {
            for k in -40..40 {
                let rad = 0.0123 * f64::from(k);
                assert_eq!(memo.angle(rad), Angle::new(rad), "{rad}, round {round}");
            }
            assert_eq!(memo.angle(-0.0).rad.to_bits(), (-0.0f64).to_bits());
        }
        for h in [0.0, 11_000.0, 0.0, 5_000.5, 5_000.5, -300.0] {
            assert_eq!(memo.isa(h), atmosphere::isa(h));
        }
        assert!(memo.isa(1e9).is_err());
        // Reason texts: every relation, values that share thousandths, values the fast path
        // leaves to `core::fmt` (halves, NaN, 10⁶), and enough of them to evict entries.
        use crate::handling::Relation;
        let relations = [
            Relation::Within(0.3, 2.0),
            Relation::Within(0.3, 2.5),
            Relation::Within(0.35, 2.0),
            Relation::Outside(0.3, 2.0),
            Relation::AtLeast(0.04),
            Relation::AtLeast(0.05),
            Relation::Below(0.04),
            Relation::AtMost(1.4),
            Relation::Above(1.4),
            Relation::Text,
        ];
        let mut values: Vec<f64> = (0..4_000).map(|k| -1.0 + 0.000_37 * k as f64).collect();
        values.extend([0.0005, -0.0, 0.0, f64::NAN, f64::INFINITY, 1e6, 12.3455]);
        for round in 0..2 {
            // The parts innermost: a key that left one out would find its neighbour's text.
            for &value in &values {
                for &relation in &relations {
                    for quantity in ["D", "TR", "T2", "D·ω0"] {
                        for source in ["Table IV", "Table VI", ""] {
                            let reason = Reason {
                                quantity,
                                value,
                                relation,
                                source,
                            };
                            let mut got = String::from("previous text; ");
                            texts.text(&reason, &mut got);
                            let want = format!("previous text; {reason}");
                            assert_eq!(got, want, "round {round}");
                        }
                    }
                }
            }
        }
        // Every slot index is in range, and thousands of speeds evict without mixing up.
        for k in 0..5_000 {
            let v = 50.0 + 0.037 * k as f64;
            assert_eq!(
                memo.powf(v / 100.0, -0.3).to_bits(),
                (v / 100.0).powf(-0.3).to_bits()
            );
        }
    }
}
