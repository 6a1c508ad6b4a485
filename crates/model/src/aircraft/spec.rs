//! The parameter registry: every input of an aircraft file, with its dotted path, unit,
//! allowed range, default and meaning — declared once, used by the parser, the validator,
//! `--set`, the generated schema (`schemas/aircraft.md`) and, later, study grids.
//!
//! Values in files are SI; angles only in keys ending in `_deg`. [`ParamSpec::to_si`] is the
//! factor from the file unit to the SI value the physics sees (π/180 for `_deg` keys).

use std::fmt;

/// One end of an allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// value > x
    Gt(f64),
    /// value ≥ x
    Ge(f64),
    /// value < x
    Lt(f64),
    /// value ≤ x
    Le(f64),
}

impl Bound {
    pub fn admits(self, v: f64) -> bool {
        match self {
            Bound::Gt(x) => v > x,
            Bound::Ge(x) => v >= x,
            Bound::Lt(x) => v < x,
            Bound::Le(x) => v <= x,
        }
    }
}

/// What kind of value a key takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A finite number within `lo`/`hi`.
    Number,
    /// A whole number within `lo`/`hi`.
    Integer,
    /// A list of finite numbers, each within `lo`/`hi`.
    NumberList,
    /// One of the listed words.
    Choice(&'static [&'static str]),
    /// Free text.
    Text,
    /// A list of strings.
    TextList,
}

/// Whether a key must be present.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Presence {
    Required,
    /// Has a default (in file units).
    Default(f64),
    /// May be absent; the physics then estimates the value or leaves the result undefined.
    Optional,
}

/// Declaration of one input.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    /// Dotted path: `wing.area`.
    pub path: &'static str,
    pub kind: Kind,
    /// Unit of the value *in the file* (`m^2`, `deg`, `1/rad`, `-`).
    pub unit: &'static str,
    pub lo: Bound,
    pub hi: Bound,
    pub presence: Presence,
    /// File value × `to_si` = SI value.
    pub to_si: f64,
    /// Symbol and meaning, with the lecture equation where one applies.
    pub doc: &'static str,
    /// Derived design parameters (tail volume and area ratios) resize another input.
    pub derived: bool,
}

impl ParamSpec {
    pub fn admits(&self, v: f64) -> bool {
        self.lo.admits(v) && self.hi.admits(v)
    }

    /// The allowed range in words, e.g. `0 < value ≤ 2000 m^2`.
    pub fn range_text(&self) -> String {
        match self.kind {
            Kind::Choice(words) => format!("one of {}", quoted_list(words)),
            Kind::Text => "any text".into(),
            Kind::TextList => "a list of strings".into(),
            Kind::Number | Kind::Integer | Kind::NumberList => {
                let lo = match self.lo {
                    Bound::Gt(x) => format!("{} < ", num(x)),
                    Bound::Ge(x) => format!("{} ≤ ", num(x)),
                    _ => String::new(),
                };
                let hi = match self.hi {
                    Bound::Lt(x) => format!(" < {}", num(x)),
                    Bound::Le(x) => format!(" ≤ {}", num(x)),
                    _ => String::new(),
                };
                let what = match self.kind {
                    Kind::Integer => "whole number",
                    Kind::NumberList => "each value",
                    _ => "value",
                };
                let unit = if self.unit == "-" {
                    String::new()
                } else {
                    format!(" {}", self.unit)
                };
                format!("{lo}{what}{hi}{unit}")
            }
        }
    }
}

fn num(x: f64) -> String {
    if x.abs() >= 1e5 || (x != 0.0 && x.abs() < 1e-3) {
        format!("{x:e}")
    } else {
        let s = format!("{x:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// `"a", "b", "c"`: the allowed words of a key, as error messages list them.
pub fn quoted_list(words: &[&str]) -> String {
    words
        .iter()
        .map(|w| format!("\"{w}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

impl fmt::Display for ParamSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} [{}] — {}", self.path, self.unit, self.doc)
    }
}

pub const DEG: f64 = std::f64::consts::PI / 180.0;

// ---------------------------------------------------------------------------------------
// Declaration macro: one line per input generates the struct field, its registry entry and
// its setter, so the three can never disagree.
// ---------------------------------------------------------------------------------------

macro_rules! field_ty {
    (R) => { f64 };
    (D $v:expr) => { f64 };
    (O) => { Option<f64> };
}

macro_rules! presence {
    (R) => {
        Presence::Required
    };
    (D $v:expr) => {
        Presence::Default($v)
    };
    (O) => {
        Presence::Optional
    };
}

macro_rules! field_get {
    ($vals:expr, $path:expr, $scale:expr, R) => {
        $vals.number($path).map(|v| v * $scale).unwrap_or(f64::NAN)
    };
    ($vals:expr, $path:expr, $scale:expr, D $v:expr) => {
        $vals.number($path).unwrap_or($v) * $scale
    };
    ($vals:expr, $path:expr, $scale:expr, O) => {
        $vals.number($path).map(|v| v * $scale)
    };
}

macro_rules! field_set {
    ($slot:expr, $v:expr, O) => {
        $slot = Some($v)
    };
    ($slot:expr, $v:expr, $($mk:tt)+) => {
        $slot = $v
    };
}

macro_rules! kind {
    () => {
        Kind::Number
    };
    (int) => {
        Kind::Integer
    };
}

macro_rules! field_present {
    ($out:expr, $key:expr, $slot:expr, O) => {
        if $slot.is_some() {
            $out.push($key)
        }
    };
    ($out:expr, $key:expr, $slot:expr, $($mk:tt)+) => {};
}

macro_rules! bound {
    (gt $x:expr) => {
        Bound::Gt($x)
    };
    (ge $x:expr) => {
        Bound::Ge($x)
    };
    (lt $x:expr) => {
        Bound::Lt($x)
    };
    (le $x:expr) => {
        Bound::Le($x)
    };
}

macro_rules! section {
    (
        $(#[$meta:meta])*
        pub struct $name:ident = $sect:literal {
            $(
                $(#[$fmeta:meta])*
                $field:ident [$($mk:tt)+] $($int:ident)? $key:literal, $unit:literal, $scale:expr,
                $lop:ident $lo:expr, $hop:ident $hi:expr, $doc:literal;
            )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: field_ty!($($mk)+), )*
        }

        impl $name {
            pub const SECTION: &'static str = $sect;
            pub const SPECS: &'static [ParamSpec] = &[
                $( ParamSpec {
                    path: concat!($sect, ".", $key),
                    kind: kind!($($int)?),
                    unit: $unit,
                    lo: bound!($lop $lo),
                    hi: bound!($hop $hi),
                    presence: presence!($($mk)+),
                    to_si: $scale,
                    doc: $doc,
                    derived: false,
                }, )*
            ];

            /// Builds the section from validated values (SI conversion applied here).
            pub(crate) fn from_values(vals: &crate::aircraft::values::Values) -> Self {
                Self { $( $field: field_get!(vals, concat!($sect, ".", $key), $scale, $($mk)+), )* }
            }

            /// Keys of the optional inputs that are present.
            pub fn present_keys(&self) -> Vec<&'static str> {
                let mut out = Vec::new();
                self.present_keys_into(&mut out);
                out
            }

            /// [`Self::present_keys`] into `out` (emptied first), which keeps its allocation: the
            /// study runner's record takes them every case.
            #[allow(unused_variables)]
            pub fn present_keys_into(&self, out: &mut Vec<&'static str>) {
                out.clear();
                $( field_present!(out, $key, self.$field, $($mk)+); )*
            }

            /// Sets one input by its key within the section, `value` in file units.
            /// Returns false for an unknown key.
            pub fn set_by_key(&mut self, key: &str, value: f64) -> bool {
                match key {
                    $( $key => { field_set!(self.$field, value * $scale, $($mk)+); true } )*
                    _ => false,
                }
            }
        }
    };
}

pub(crate) use {bound, field_get, field_present, field_set, field_ty, kind, presence, section};
