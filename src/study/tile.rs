//! The records of a few consecutive rows, from which the number columns are gathered
//! column by column ([`RecordTile`]).

use crate::analysis::Analysis;
use crate::outputs::Gather;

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
    /// Bit i: row i has a record.
    present_bits: u64,
}

impl RecordTile {
    /// Rows per tile: 64 records of about 3.5 KB, within L2; at most 64, the bits of the
    /// validity word of [`RecordTile::gather`].
    pub const ROWS: usize = 64;

    pub fn new() -> Self {
        RecordTile {
            records: vec![Analysis::default(); Self::ROWS],
            present: Vec::with_capacity(Self::ROWS),
            present_bits: 0,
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
        self.present_bits |= u64::from(present) << self.present.len();
        self.present.push(present);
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

    /// Appends a number column of the tile's rows to `values` and `nulls`, read by the
    /// column's `gather` ([`crate::outputs::Read::Number`]). An absent row's stale record is
    /// read like the others and its value masked as null.
    pub fn gather(
        &self,
        gather: &Gather<Analysis>,
        values: &mut Vec<f64>,
        nulls: &mut arrow_buffer::NullBufferBuilder,
    ) {
        let n = self.present.len();
        let valid = gather(&self.records[..n], values) & self.present_bits;
        // The validity as one word (a bit a row), appended at once, as a run when all are
        // valid: a bit a row cost a tenth of the gather's instructions.
        if valid == Self::all(n) {
            nulls.append_n_non_nulls(n);
        } else {
            nulls.append_word(valid, n);
        }
    }

    /// The bits of the first `n` rows.
    fn all(n: usize) -> u64 {
        if n == 64 { u64::MAX } else { (1u64 << n) - 1 }
    }

    /// Empties the tile.
    pub fn clear(&mut self) {
        self.present.clear();
        self.present_bits = 0;
    }
}

impl Default for RecordTile {
    fn default() -> Self {
        Self::new()
    }
}
