//! Typed accessors of every result column: the collector's fast path from an [`Analysis`] to
//! Arrow arrays. Each written column gets its own reader: a stored number is read at its byte
//! offset in the record, anything else through one small function, so a row costs one read
//! and one push per written column, whatever the record's size (the serde walk over the
//! flattened record cost ~30 ns per written column and visited every unwritten one).
//!
//! The serialized record (`analyze --json`) stays the definition of the keys and their values:
//! `tests/it/study.rs` reads every column both ways on real analyses and requires equality, and
//! [`getter`] answering `None` for a schema column is an error at study start, so the two
//! cannot drift apart.

use crate::analysis::{Analysis, ComponentColumns};
use crate::dynamic_analysis::{MODE_FIELDS, MODES, ModeColumns};

/// Reads a nullable number column: a stored field is read at its place in the record, with no
/// call; a computed value (a period, a sum) through its function.
///
/// A row with every column reads some 200 stored numbers. Through one boxed closure each, the
/// calls took about a sixth of a run with every column (perf, one thread); the field's byte
/// offset and one load do the same.
pub struct Num(NumRepr);

enum NumRepr {
    /// A field of [`Analysis`].
    Stored(StoredNum),
    Computed(Compute),
}

/// A stored number column: the byte offset of its field in [`Analysis`] and whether the field
/// is an `Option<f64>` (else an `f64`). Made only by the constructors of [`Num`].
#[derive(Clone, Copy, Debug)]
pub struct StoredNum {
    offset: usize,
    optional: bool,
}

impl StoredNum {
    fn value(offset: usize) -> NumRepr {
        NumRepr::Stored(StoredNum {
            offset,
            optional: false,
        })
    }

    /// The field's value in `record`.
    #[inline]
    fn read(self, record: &Analysis) -> Option<f64> {
        // SAFETY: a `StoredNum` is made only by the constructors of `Num`, each called through
        // a macro (`stored!`, `element!`, `stored_mode!`) or `ComponentColumns::field` that
        // takes the offset (`offset_of!`) and the witness from one and the same field path, so
        // the witness makes the compiler check the field's type; an element of an array adds
        // its index, checked against the array's length, times the element's size. So the read
        // is in bounds, aligned and of an initialised value of the type read.
        unsafe {
            let at = (record as *const Analysis).cast::<u8>().add(self.offset);
            if self.optional {
                at.cast::<Option<f64>>().read()
            } else {
                Some(at.cast::<f64>().read())
            }
        }
    }
}

/// A computed number column's function.
type Compute = Box<dyn Fn(&Analysis) -> Option<f64> + Send + Sync>;

impl Num {
    /// A computed number.
    fn computed(f: impl Fn(&Analysis) -> Option<f64> + Send + Sync + 'static) -> Num {
        Num(NumRepr::Computed(Box::new(f)))
    }

    /// The field of type `T` at `offset`; `witness` reads the same field, so that the compiler
    /// checks that the field has that type (see [`stored!`]).
    fn stored<T: Stored>(offset: usize, witness: fn(&Analysis) -> &T) -> Num {
        let _ = witness;
        Num(T::at(offset))
    }

    /// Element (i, j) of the matrix field at `offset`, which `witness` reads.
    fn element<const C: usize>(
        offset: usize,
        witness: fn(&Analysis) -> &[[f64; C]; 4],
        (i, j): (usize, usize),
    ) -> Num {
        let _ = witness;
        assert!(i < 4 && j < C, "matrix element ({i}, {j}) outside 4 × {C}");
        Num(StoredNum::value(
            offset + i * std::mem::size_of::<[f64; C]>() + j * std::mem::size_of::<f64>(),
        ))
    }

    /// The field of type `T` at `offset` of mode `m`'s [`ModeColumns`], which `witness` reads.
    fn of_mode<T: Stored>(m: usize, offset: usize, witness: fn(&ModeColumns) -> &T) -> Num {
        let _ = witness;
        /// N of a field of type [T; N].
        fn length<T, const N: usize>(_: fn(&Analysis) -> &[T; N]) -> usize {
            N
        }
        let modes = std::mem::offset_of!(Analysis, dynamics.modes);
        let count = length(|a| &a.dynamics.modes);
        assert!(m < count, "mode {m} of {count}");
        Num(T::at(
            modes + m * std::mem::size_of::<ModeColumns>() + offset,
        ))
    }

    /// The `f64` at `offset` of the record's [`ComponentColumns`], which `witness` reads.
    fn of_part(offset: usize, witness: fn(&ComponentColumns) -> &f64) -> Num {
        let _ = witness;
        Num(StoredNum::value(
            std::mem::offset_of!(Analysis, parts) + offset,
        ))
    }

    /// The value of this column in `a`.
    #[inline]
    pub fn read(&self, a: &Analysis) -> Option<f64> {
        match &self.0 {
            NumRepr::Stored(field) => field.read(a),
            NumRepr::Computed(f) => f(a),
        }
    }

    /// The stored field this column reads, if it is one (not a computed number).
    pub fn stored_field(&self) -> Option<StoredNum> {
        match self.0 {
            NumRepr::Stored(field) => Some(field),
            NumRepr::Computed(_) => None,
        }
    }
}

/// The number types a stored field may have.
trait Stored {
    fn at(offset: usize) -> NumRepr;
}

impl Stored for f64 {
    fn at(offset: usize) -> NumRepr {
        StoredNum::value(offset)
    }
}

impl Stored for Option<f64> {
    fn at(offset: usize) -> NumRepr {
        NumRepr::Stored(StoredNum {
            offset,
            optional: true,
        })
    }
}

/// The [`Num`] of the field at `path` (e.g. `lateral.cy_beta`) of [`Analysis`]: its offset,
/// and a witness closure through the same path that fixes its type.
macro_rules! stored {
    ($($path:ident).+) => {
        Num::stored(std::mem::offset_of!(Analysis, $($path).+), |a: &Analysis| &a.$($path).+)
    };
}
/// Reads a level (UInt8) column.
pub type Level = Box<dyn Fn(&Analysis) -> Option<u8> + Send + Sync>;
/// Reads a Boolean column.
pub type Flag = Box<dyn Fn(&Analysis) -> bool + Send + Sync>;
/// Appends a text column's value to the buffer (the record has no null texts).
pub type Text = Box<dyn Fn(&Analysis, &mut String) + Send + Sync>;
/// Reads a text column whose texts are the program's own (a name, a method): one of a few.
pub type Word = fn(&Analysis) -> &'static str;
/// Reads the reason of a level-reason column: `None` for a mode left unrated, whose text is
/// [`crate::dynamic_analysis::NOT_RATED`]. Collected by the reason's key, not by its text
/// ([`super::texts`]).
pub type ReasonOf = Box<dyn Fn(&Analysis) -> Option<&crate::handling::Reason> + Send + Sync>;

/// Reads one column's value of a record.
pub enum Getter {
    Num(Num),
    Level(Level),
    Bool(Flag),
    Text(Text),
    Word(Word),
    Reason(ReasonOf),
}

/// The number fields of [`Analysis`] itself and of its flattened lateral derivatives.
macro_rules! number_getter {
    ($name:expr; $($f:ident),* ; lateral: $($l:ident),*) => {
        match $name {
            $( stringify!($f) => Some(Getter::Num(stored!($f))), )*
            $( stringify!($l) => Some(Getter::Num(stored!(lateral.$l))), )*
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
    let flag = |f: fn(&Analysis) -> bool| Some(Getter::Bool(Box::new(f)));
    let word = |f: Word| Some(Getter::Word(f));
    match name {
        "roll_time_constant_approx" => {
            Some(Getter::Num(stored!(dynamics.roll_time_constant_approx)))
        }
        "dr_phi_over_beta" => Some(Getter::Num(stored!(dynamics.dr_phi_over_beta))),
        "n_alpha" => Some(Getter::Num(stored!(dynamics.n_alpha))),
        "cap" => Some(Getter::Num(stored!(dynamics.cap))),
        "roll_spiral_coupled" => flag(|a| a.dynamics.roll_spiral_coupled),
        "sp_damping_cs25_ok" => flag(|a| a.dynamics.sp_damping_cs25_ok),
        "sp_damping_mil9490_ok" => flag(|a| a.dynamics.sp_damping_mil9490_ok),
        "level_overall" => Some(Getter::Level(Box::new(|a| Some(a.dynamics.level_overall)))),
        "flight_category" => word(|a| a.dynamics.flight_category.as_str()),
        "aircraft_class" => word(|a| a.dynamics.aircraft_class.as_str()),
        "eigen_method_long" => word(|a| a.dynamics.eigen_method_long),
        "eigen_method_lat" => word(|a| a.dynamics.eigen_method_lat),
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
    // The offset and the witness come from the same path.
    macro_rules! element {
        ($($path:ident).+) => {
            Num::element(
                std::mem::offset_of!(Analysis, $($path).+),
                |a: &Analysis| &a.$($path).+,
                (i, j),
            )
        };
    }
    let f = match key {
        "a_long" => element!(dynamics.long.a),
        "b_long" => element!(dynamics.long.b),
        "a_lat" => element!(dynamics.lat.a),
        _ => element!(dynamics.lat.b),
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
    macro_rules! stored_mode {
        ($($path:ident).+) => {
            Some(Getter::Num(Num::of_mode(
                m,
                std::mem::offset_of!(ModeColumns, $($path).+),
                |c: &ModeColumns| &c.$($path).+,
            )))
        };
    }
    match field {
        "eig_re" => stored_mode!(exact.eig_re),
        "eig_im" => stored_mode!(exact.eig_im),
        "omega0" => stored_mode!(exact.omega0),
        "damping" => stored_mode!(exact.damping),
        "period" => Some(Getter::Num(Num::computed(move |a| {
            a.dynamics.modes[m].exact.period()
        }))),
        "time_to_half" => stored_mode!(exact.time_to_half),
        "time_to_double" => stored_mode!(exact.time_to_double),
        "time_constant" => stored_mode!(exact.time_constant),
        "eig_re_approx" => stored_mode!(approx.eig_re),
        "eig_im_approx" => stored_mode!(approx.eig_im),
        "omega0_approx" => stored_mode!(approx.omega0),
        "damping_approx" => stored_mode!(approx.damping),
        "ambiguous" => Some(Getter::Bool(Box::new(move |a| {
            a.dynamics.modes[m].exact.ambiguous
        }))),
        "level" => Some(Getter::Level(Box::new(move |a| {
            a.dynamics.modes[m].rating.as_ref().map(|r| r.level)
        }))),
        "level_reason" => Some(Getter::Reason(Box::new(move |a| {
            a.dynamics.modes[m].rating.as_ref().map(|r| &r.reason)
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
    if let Some((offset, witness)) = ComponentColumns::field(column) {
        return Some(Getter::Num(Num::of_part(offset, witness)));
    }
    dynamics_scalar(column)
        .or_else(|| matrix(column))
        .or_else(|| mode(column))
}

const _: () = assert!(RecordTile::ROWS <= 64);

/// The records of a few consecutive rows, from which the stored number columns are then
/// gathered column by column.
///
/// A row with every column stores some 240 numbers into 240 builders, one store and one
/// length update each, scattered over 240 buffers: 15 % of such a run (perf), bound by those
/// instructions (prefetching the buffers changed nothing). Keeping the rows' records and then
/// filling each column with a short loop over them does the same with a fraction of the
/// instructions; the tile stays in L2.
///
/// The runner's analysis writes each case in place into the tile's next record
/// ([`RecordTile::next_record`]): copying each record (3,400 bytes) into the tile was 2.2 % of
/// a default-columns run's instructions.
pub struct RecordTile {
    /// `ROWS` records; the first `present.len()` are the tile's rows (those of absent rows,
    /// and the rest, are stale and not read).
    records: Vec<Analysis>,
    /// Per row: the row has a record (else its numbers are null).
    present: Vec<bool>,
    /// Rows without a record.
    absent: usize,
}

impl RecordTile {
    /// Rows per tile: 64 records of about 3.5 KB, within L2; at most 64, the bits of the
    /// validity word of [`RecordTile::gather`].
    pub const ROWS: usize = 64;

    pub fn new() -> Self {
        RecordTile {
            records: vec![Analysis::default(); Self::ROWS],
            present: Vec::with_capacity(Self::ROWS),
            absent: 0,
        }
    }

    /// The record of the next row, to be written over (it holds a stale record).
    pub fn next_record(&mut self) -> &mut Analysis {
        let row = self.present.len();
        assert!(row < Self::ROWS, "record tile full");
        &mut self.records[row]
    }

    /// Adds the next row: with the record written through [`RecordTile::next_record`] when
    /// `present`, else with null numbers. True when the tile is full.
    pub fn add(&mut self, present: bool) -> bool {
        assert!(self.present.len() < Self::ROWS, "record tile full");
        self.present.push(present);
        self.absent += usize::from(!present);
        self.present.len() == Self::ROWS
    }

    /// Adds a row whose results are copied from `a` (`None`: null numbers).
    pub fn push(&mut self, a: Option<&Analysis>) -> bool {
        if let Some(a) = a {
            self.next_record().clone_from(a);
        }
        self.add(a.is_some())
    }

    /// The record of the last row added, if it has one.
    pub fn last(&self) -> Option<&Analysis> {
        let row = self.present.len().checked_sub(1)?;
        self.present[row].then(|| &self.records[row])
    }

    /// Appends column `field` of the tile's rows to `values` and `nulls`.
    pub fn gather(
        &self,
        field: StoredNum,
        values: &mut Vec<f64>,
        nulls: &mut arrow_buffer::NullBufferBuilder,
    ) {
        let records = &self.records[..self.present.len()];
        if self.absent == 0 && !field.optional {
            values.extend(records.iter().map(|r| field.read(r).unwrap_or(0.0)));
            nulls.append_n_non_nulls(records.len());
            return;
        }
        // The tile's validity as one word (a bit a row): appended at once, as a run when all
        // are valid, where a bit a row cost a tenth of the gather's instructions. Absent rows
        // (stale records) are not read.
        let mut valid = 0u64;
        values.extend(
            records
                .iter()
                .zip(&self.present)
                .enumerate()
                .map(|(row, (r, &present))| {
                    let value = if present { field.read(r) } else { None };
                    valid |= u64::from(value.is_some()) << row;
                    value.unwrap_or(0.0)
                }),
        );
        nulls.append_word(valid, records.len());
    }

    /// Empties the tile.
    pub fn clear(&mut self) {
        self.present.clear();
        self.absent = 0;
    }
}

impl Default for RecordTile {
    fn default() -> Self {
        Self::new()
    }
}
