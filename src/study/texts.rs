//! A text column of a batch collected dictionary-coded: each row an index into the batch's
//! distinct texts, which are stored once, in the order they first came.
//!
//! Why: the level reasons change from one case to the next (a value to the thousandth in
//! the text) but a batch of 2,048 cases has only 50–160 distinct ones of each. Collected as
//! plain strings, each row's text was copied twice (from the reasons' memo into a scratch
//! string, then into the string array) and hashed and compared again by the part writer
//! (with every column, about a tenth of a run for the 13 text columns, perf). Here a row is
//! one index, found by the reason's key ([`ReasonKey`], eight words), by the address of one of
//! the program's own `'static` texts, or by the text's bytes; the part writer turns the batch's indices into its chunk's by one lookup per distinct text
//! ([`super::part_writer`]). The file is the same byte for byte: a chunk's dictionary still
//! holds its texts in the order they first came, and a text is the same bytes either way.

use crate::handling::{ReasonKey, reason_key_hash, same_reason_key};
use arrow_array::types::UInt32Type;
use arrow_array::{DictionaryArray, StringArray, UInt32Array};
use arrow_buffer::{BooleanBufferBuilder, NullBuffer, OffsetBuffer, ScalarBuffer};
use std::hash::BuildHasher;
use std::sync::Arc;

/// The Arrow type a text column is collected as: indices into the batch's distinct texts.
pub fn collected_type() -> arrow_schema::DataType {
    use arrow_schema::DataType;
    DataType::Dictionary(Box::new(DataType::UInt32), Box::new(DataType::Utf8))
}

/// One text column of the batch being collected.
pub struct TextColumn {
    /// Each row's index into the distinct texts (0 for a null row).
    indices: Vec<u32>,
    /// The null rows (few: the rows of failed cases), made a validity bitmap at the end.
    null_rows: Vec<u32>,
    /// The distinct texts' bytes, one after the other, and where each ends.
    bytes: Vec<u8>,
    ends: Vec<i32>,
    /// The distinct texts by the hash of their bytes.
    by_bytes: hashbrown::HashTable<u32>,
    hasher: hashbrown::DefaultHashBuilder,
    /// The distinct texts by the key of the reason they were made from.
    by_key: hashbrown::HashTable<(ReasonKey, u32)>,
    /// The index of the row before (a run of one text is not looked up again).
    last: Option<u32>,
    /// The key of the row before and its index.
    last_key: Option<(ReasonKey, u32)>,
    /// The program's own text of the row before (where it is and its length) and its index.
    last_static: Option<(usize, usize, u32)>,
    /// A row's text, written by its column's accessor before it is looked up.
    scratch: String,
}

/// The bytes of distinct text `k`: from the end of the one before to its own end.
fn text<'a>(bytes: &'a [u8], ends: &[i32], k: u32) -> &'a [u8] {
    let k = k as usize;
    let start = if k == 0 { 0 } else { ends[k - 1] as usize };
    &bytes[start..ends[k] as usize]
}

impl TextColumn {
    /// A column for batches of `rows` rows.
    pub fn new(rows: usize) -> TextColumn {
        TextColumn {
            indices: Vec::with_capacity(rows),
            null_rows: Vec::new(),
            bytes: Vec::new(),
            ends: Vec::new(),
            by_bytes: hashbrown::HashTable::new(),
            hasher: hashbrown::DefaultHashBuilder::default(),
            by_key: hashbrown::HashTable::new(),
            last: None,
            last_key: None,
            last_static: None,
            scratch: String::new(),
        }
    }

    /// Rows collected since the last [`TextColumn::finish`].
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// The index of `value`, entered if it is new.
    fn intern(&mut self, value: &[u8]) -> u32 {
        let (bytes, ends) = (&self.bytes, &self.ends);
        if let Some(k) = self.last
            && text(bytes, ends, k) == value
        {
            return k;
        }
        let hash = self.hasher.hash_one(value);
        let k = match self.by_bytes.find(hash, |&k| text(bytes, ends, k) == value) {
            Some(&k) => k,
            None => {
                let k = self.ends.len() as u32;
                self.bytes.extend_from_slice(value);
                self.ends.push(self.bytes.len() as i32);
                let (hasher, bytes, ends) = (&self.hasher, &self.bytes, &self.ends);
                self.by_bytes
                    .insert_unique(hash, k, |&k| hasher.hash_one(text(bytes, ends, k)));
                k
            }
        };
        self.last = Some(k);
        k
    }

    #[inline]
    fn push_index(&mut self, k: u32) {
        self.indices.push(k);
    }

    /// Appends a row of text `value`.
    pub fn push_str(&mut self, value: &str) {
        let k = self.intern(value.as_bytes());
        self.push_index(k);
    }

    /// Appends a row of one of the program's own texts: the one before, when it is at the
    /// same place (a `'static` text does not change), takes its index without a comparison.
    pub fn push_static(&mut self, value: &'static str) {
        let at = (value.as_ptr() as usize, value.len());
        let k = match self.last_static {
            Some((p, len, k)) if (p, len) == at => k,
            _ => {
                let k = self.intern(value.as_bytes());
                self.last_static = Some((at.0, at.1, k));
                k
            }
        };
        self.push_index(k);
    }

    /// The index of the text that `write` appends to an empty string.
    fn intern_written(&mut self, write: impl FnOnce(&mut String)) -> u32 {
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.clear();
        write(&mut scratch);
        let k = self.intern(scratch.as_bytes());
        self.scratch = scratch;
        k
    }

    /// Appends a row whose text `write` appends to an empty string.
    pub fn push_with(&mut self, write: impl FnOnce(&mut String)) {
        let k = self.intern_written(write);
        self.push_index(k);
    }

    /// Appends a row whose text is that of a reason with `key` (equal keys, equal texts),
    /// written by `write` only when the key is new to the batch.
    pub fn push_keyed(&mut self, key: ReasonKey, write: impl FnOnce(&mut String)) {
        if let Some((last, k)) = &self.last_key
            && same_reason_key(last, &key)
        {
            let k = *k;
            self.push_index(k);
            return;
        }
        let hash = reason_key_hash(&key);
        let k = match self.by_key.find(hash, |(k, _)| same_reason_key(k, &key)) {
            Some(&(_, k)) => k,
            None => {
                let k = self.intern_written(write);
                self.by_key
                    .insert_unique(hash, (key, k), |(key, _)| reason_key_hash(key));
                k
            }
        };
        self.last_key = Some((key, k));
        self.push_index(k);
    }

    /// Appends a null row.
    pub fn push_null(&mut self) {
        self.null_rows.push(self.indices.len() as u32);
        self.indices.push(0);
    }

    /// The batch's rows as a dictionary array (indices into the distinct texts); the column
    /// starts again, empty, for batches of `rows` rows.
    pub fn finish(
        &mut self,
        rows: usize,
    ) -> Result<DictionaryArray<UInt32Type>, arrow_schema::ArrowError> {
        let indices = std::mem::replace(&mut self.indices, Vec::with_capacity(rows));
        let nulls = (!self.null_rows.is_empty()).then(|| {
            let mut valid = BooleanBufferBuilder::new(indices.len());
            valid.append_n(indices.len(), true);
            for &row in &self.null_rows {
                valid.set_bit(row as usize, false);
            }
            NullBuffer::new(valid.finish())
        });
        self.null_rows.clear();
        let mut offsets = Vec::with_capacity(self.ends.len() + 1);
        offsets.push(0);
        offsets.extend_from_slice(&self.ends);
        // The texts were `&str`s and the offsets rise: both are checked again here.
        // The next batch's texts are about as long as this one's.
        let next = Vec::with_capacity(self.bytes.len());
        let bytes = std::mem::replace(&mut self.bytes, next);
        let values = StringArray::try_new(
            OffsetBuffer::new(ScalarBuffer::from(offsets)),
            bytes.into(),
            None,
        )?;
        self.ends.clear();
        self.by_bytes.clear();
        self.by_key.clear();
        self.last = None;
        self.last_key = None;
        self.last_static = None;
        let keys = UInt32Array::new(indices.into(), nulls);
        // Every index was given to a distinct text of this batch (a null row's 0 is masked).
        DictionaryArray::try_new(keys, Arc::new(values))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::Array;
    use arrow_array::cast::AsArray;

    /// The texts of a dictionary array, row by row.
    fn texts(a: &DictionaryArray<UInt32Type>) -> Vec<Option<String>> {
        let values = a.values().as_string::<i32>();
        a.keys()
            .iter()
            .map(|k| k.map(|k| values.value(k as usize).to_string()))
            .collect()
    }

    #[test]
    fn rows_read_back_as_they_were_pushed_in_first_come_order() {
        let mut c = TextColumn::new(4);
        let key = |w: u64| -> ReasonKey { [w, 1, 2, 3, 4, 5, 6, 7] };
        for round in 0..3 {
            c.push_str("ok");
            c.push_str("ok");
            c.push_null();
            c.push_with(|s| s.push_str("unstable"));
            c.push_keyed(key(9), |s| s.push_str("D = 0.512"));
            c.push_keyed(key(9), |_| panic!("a repeated key is not written again"));
            c.push_str("");
            c.push_keyed(key(8), |s| s.push_str("D = 0.1"));
            c.push_keyed(key(9), |_| {
                panic!("a key seen in the batch is not written again")
            });
            // A key new to the batch whose text is not: the same index.
            c.push_keyed(key(7), |s| s.push_str("ok"));
            c.push_str("D = 0.1");
            c.push_str("ωé");
            c.push_static("unstable");
            c.push_static("unstable");
            assert_eq!(c.len(), 14);
            let a = c.finish(4).unwrap();
            assert!(c.is_empty());
            let some = |s: &str| Some(s.to_string());
            assert_eq!(
                texts(&a),
                vec![
                    some("ok"),
                    some("ok"),
                    None,
                    some("unstable"),
                    some("D = 0.512"),
                    some("D = 0.512"),
                    some(""),
                    some("D = 0.1"),
                    some("D = 0.512"),
                    some("ok"),
                    some("D = 0.1"),
                    some("ωé"),
                    some("unstable"),
                    some("unstable"),
                ],
                "round {round}"
            );
            // Each distinct text once, in the order it first came.
            let values = a.values().as_string::<i32>();
            let distinct: Vec<&str> = values.iter().map(|v| v.unwrap()).collect();
            assert_eq!(
                distinct,
                ["ok", "unstable", "D = 0.512", "", "D = 0.1", "ωé"]
            );
            assert_eq!(a.null_count(), 1);
        }
    }

    #[test]
    fn a_batch_of_nulls_only_and_an_empty_batch() {
        let mut c = TextColumn::new(2);
        c.push_null();
        c.push_null();
        let a = c.finish(2).unwrap();
        assert_eq!(texts(&a), vec![None, None]);
        assert_eq!(a.values().len(), 0);
        let a = c.finish(2).unwrap();
        assert_eq!(a.len(), 0);
    }
}
