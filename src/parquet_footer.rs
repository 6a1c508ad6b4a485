//! The column order every Parquet file of stabsweep declares for its float columns.
//!
//! A Parquet footer names, per column, the order its min and max statistics follow. The
//! parquet crate (60) declares the IEEE 754 total order for every float column, an order
//! added to the format in 2025 (PARQUET-2249). Readers that do not know it yet drop those
//! statistics, as the format tells them to: pyarrow 26 (Arrow C++) reads no min or max of any
//! float column, so a dataset filter on a CG position or a speed cannot skip a row group, and
//! parquet-java (Spark) does the same. Every reader knows the type-defined order.
//!
//! The statistics stabsweep writes follow the type-defined order's rules for floats as well:
//! NaN is never a min or max (it is counted in `nan_count`, which readers that do not know the
//! field skip), a zero min is written as −0 and a zero max as +0. The statistics the crate
//! writes itself (summaries, simulation histories) are valid bounds under both orders; the
//! only difference, NaN as min and max of a chunk that holds only NaN, is one the type-defined
//! order tells readers to ignore. So the footer's column orders are rewritten here, in place
//! and byte for byte: in the Thrift compact protocol the union `ColumnOrder` is one field
//! header, an empty struct and the union's stop byte, and the two orders differ only in the
//! field id of that header (`0x2C`, field 2, `IEEE_754_TOTAL_ORDER`, becomes `0x1C`, field 1,
//! `TYPE_ORDER`). No offset or length in the file changes.
//!
//! [`FooterSink`] sits under a Parquet writer and holds back the bytes written after a given
//! offset (the last row group's end) until they are released with the orders declared.

use std::io::{self, Write};

/// Thrift compact-protocol types (the low nibble of a field header).
mod ty {
    pub const BOOL_TRUE: u8 = 1;
    pub const BOOL_FALSE: u8 = 2;
    pub const BYTE: u8 = 3;
    pub const I16: u8 = 4;
    pub const I32: u8 = 5;
    pub const I64: u8 = 6;
    pub const DOUBLE: u8 = 7;
    pub const BINARY: u8 = 8;
    pub const LIST: u8 = 9;
    pub const SET: u8 = 10;
    pub const MAP: u8 = 11;
    pub const STRUCT: u8 = 12;
}

/// The `column_orders` field of `FileMetaData`.
const COLUMN_ORDERS: i16 = 7;
/// A `ColumnOrder` that is `IEEE_754_TOTAL_ORDER` (field 2, an empty struct) or `TYPE_ORDER`
/// (field 1), each followed by the empty struct's and the union's stop bytes.
const IEEE_754_TOTAL_ORDER: u8 = (2 << 4) | ty::STRUCT;
const TYPE_ORDER: u8 = (1 << 4) | ty::STRUCT;
/// Deepest nesting walked (a footer nests about eight deep, through row groups, column chunks
/// and their statistics; a corrupt one must not overflow the stack).
const MAX_DEPTH: usize = 32;

/// Declares the type-defined order for every column whose footer declares the IEEE 754 total
/// order. `tail` ends with the footer: its Thrift `FileMetaData`, the footer's length (4 bytes,
/// little-endian) and `PAR1`; anything before (the page indexes) is left alone. Returns the
/// number of columns changed; an error names what is not a Parquet footer.
pub fn declare_type_defined_order(tail: &mut [u8]) -> Result<usize, String> {
    let n = tail.len();
    if n < 8 || &tail[n - 4..] != b"PAR1" {
        return Err("no Parquet footer at the end of the file (no PAR1)".into());
    }
    let len = u32::from_le_bytes(tail[n - 8..n - 4].try_into().expect("4 bytes")) as usize;
    if len > n - 8 {
        return Err(format!(
            "the footer claims {len} bytes, but only {} precede its length",
            n - 8
        ));
    }
    let metadata = &mut tail[n - 8 - len..n - 8];
    let mut walk = Walk {
        bytes: metadata,
        at: 0,
    };
    let changed = walk.file_metadata()?;
    if walk.at != len {
        return Err(format!(
            "the footer's metadata ends at byte {} of {len}",
            walk.at
        ));
    }
    Ok(changed)
}

/// A cursor over Thrift compact-protocol bytes.
struct Walk<'a> {
    bytes: &'a mut [u8],
    at: usize,
}

impl Walk<'_> {
    fn byte(&mut self) -> Result<u8, String> {
        let b = *self.bytes.get(self.at).ok_or_else(|| self.short())?;
        self.at += 1;
        Ok(b)
    }

    fn short(&self) -> String {
        format!("the footer's metadata ends early, at byte {}", self.at)
    }

    fn varint(&mut self) -> Result<u64, String> {
        let mut value = 0u64;
        for shift in (0..64).step_by(7) {
            let b = self.byte()?;
            value |= u64::from(b & 0x7f) << shift;
            if b & 0x80 == 0 {
                return Ok(value);
            }
        }
        Err(format!("a varint longer than 10 bytes at byte {}", self.at))
    }

    fn advance(&mut self, n: u64) -> Result<(), String> {
        let end = usize::try_from(n)
            .ok()
            .and_then(|n| self.at.checked_add(n))
            .filter(|&end| end <= self.bytes.len())
            .ok_or_else(|| self.short())?;
        self.at = end;
        Ok(())
    }

    /// A field header: `None` at the struct's stop byte, else the field's id and type.
    fn field(&mut self, last_id: i16) -> Result<Option<(i16, u8)>, String> {
        let header = self.byte()?;
        if header == 0 {
            return Ok(None);
        }
        let (delta, kind) = (header >> 4, header & 0x0f);
        let id = if delta == 0 {
            // Zigzag-coded i16 of the full id.
            let z = self.varint()?;
            i16::try_from((z >> 1) as i64 ^ -((z & 1) as i64))
                .map_err(|_| format!("a field id out of range at byte {}", self.at))?
        } else {
            last_id.wrapping_add(i16::from(delta))
        };
        Ok(Some((id, kind)))
    }

    /// A list's or set's header: element count and element type.
    fn list_header(&mut self) -> Result<(u64, u8), String> {
        let header = self.byte()?;
        let size = match header >> 4 {
            15 => self.varint()?,
            small => u64::from(small),
        };
        Ok((size, header & 0x0f))
    }

    /// Skips one value of `kind`; `in_list` where booleans take a byte of their own.
    fn skip(&mut self, kind: u8, in_list: bool, depth: usize) -> Result<(), String> {
        if depth > MAX_DEPTH {
            return Err(format!("the footer nests deeper than {MAX_DEPTH}"));
        }
        match kind {
            ty::BOOL_TRUE | ty::BOOL_FALSE => {
                if in_list {
                    self.advance(1)?;
                }
            }
            ty::BYTE => self.advance(1)?,
            ty::I16 | ty::I32 | ty::I64 => {
                self.varint()?;
            }
            ty::DOUBLE => self.advance(8)?,
            ty::BINARY => {
                let len = self.varint()?;
                self.advance(len)?;
            }
            ty::LIST | ty::SET => {
                let (size, elem) = self.list_header()?;
                for _ in 0..size {
                    self.skip(elem, true, depth + 1)?;
                }
            }
            ty::MAP => {
                let size = self.varint()?;
                if size > 0 {
                    let kinds = self.byte()?;
                    for _ in 0..size {
                        self.skip(kinds >> 4, true, depth + 1)?;
                        self.skip(kinds & 0x0f, true, depth + 1)?;
                    }
                }
            }
            ty::STRUCT => {
                let mut last = 0;
                while let Some((id, kind)) = self.field(last)? {
                    self.skip(kind, false, depth + 1)?;
                    last = id;
                }
            }
            other => {
                return Err(format!(
                    "an unknown Thrift type {other} at byte {}",
                    self.at - 1
                ));
            }
        }
        Ok(())
    }

    /// Walks `FileMetaData`, rewriting the column orders; returns how many changed.
    fn file_metadata(&mut self) -> Result<usize, String> {
        let (mut last, mut changed) = (0, 0);
        while let Some((id, kind)) = self.field(last)? {
            if id == COLUMN_ORDERS && kind == ty::LIST {
                let (size, elem) = self.list_header()?;
                if elem != ty::STRUCT {
                    return Err(format!("column orders of Thrift type {elem}, not structs"));
                }
                for _ in 0..size {
                    let at = self.at;
                    if self.bytes.get(at..at + 3) == Some(&[IEEE_754_TOTAL_ORDER, 0, 0]) {
                        self.bytes[at] = TYPE_ORDER;
                        self.at += 3;
                        changed += 1;
                    } else {
                        self.skip(ty::STRUCT, true, 1)?;
                    }
                }
            } else {
                self.skip(kind, false, 1)?;
            }
            last = id;
        }
        Ok(changed)
    }
}

/// A sink under a Parquet writer that passes every byte through, except those written at or
/// after the offset given to [`FooterSink::hold_from`] (the page indexes and the footer),
/// which it holds until [`FooterSink::release`] declares the type-defined order in them.
pub struct FooterSink<W: Write> {
    inner: W,
    /// Bytes received so far, passed through or held.
    written: u64,
    hold_from: Option<u64>,
    held: Vec<u8>,
}

impl<W: Write> FooterSink<W> {
    pub fn new(inner: W) -> FooterSink<W> {
        FooterSink {
            inner,
            written: 0,
            hold_from: None,
            held: Vec::new(),
        }
    }

    /// Holds every byte from file offset `offset` on: the writer's byte count after its last
    /// row group (bytes still in the buffers above this sink are counted there already).
    pub fn hold_from(&mut self, offset: u64) {
        self.hold_from = Some(offset);
    }

    /// Declares the type-defined order in the held footer (see the module) and writes it.
    /// Returns the number of columns changed. On an error nothing held is written: the file
    /// ends without its footer (the callers then leave it under its temporary name).
    pub fn release(&mut self) -> io::Result<usize> {
        self.hold_from = None;
        let mut held = std::mem::take(&mut self.held);
        let changed = declare_type_defined_order(&mut held)
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
        self.inner.write_all(&held)?;
        self.inner.flush()?;
        Ok(changed)
    }

    pub fn get_ref(&self) -> &W {
        &self.inner
    }

    pub fn into_inner(self) -> W {
        self.inner
    }
}

impl<W: Write> Write for FooterSink<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let through = match self.hold_from {
            None => buf.len(),
            Some(offset) => usize::try_from(offset.saturating_sub(self.written))
                .map_or(buf.len(), |n| n.min(buf.len())),
        };
        let n = if through > 0 {
            self.inner.write(&buf[..through])?
        } else {
            self.held.extend_from_slice(buf);
            buf.len()
        };
        self.written += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

/// Closes an `ArrowWriter` written through a [`FooterSink`]: the last row group, then the
/// footer with the type-defined order declared. Returns the file's metadata as the crate
/// made it (its column orders are the crate's).
pub fn close_arrow_writer<W: Write + Send>(
    mut writer: parquet::arrow::ArrowWriter<FooterSink<W>>,
) -> parquet::errors::Result<parquet::file::metadata::ParquetMetaData> {
    writer.flush()?;
    let offset = writer.bytes_written() as u64;
    writer.inner_mut().hold_from(offset);
    let metadata = writer.finish()?;
    writer.inner_mut().release()?;
    // Dropped (its `into_inner` refuses a finished writer); neither it nor the crate's
    // writer under it writes on drop, and their buffers are empty after `finish`.
    drop(writer);
    Ok(metadata)
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::{ArrayRef, Float32Array, Float64Array, Int64Array, RecordBatch, StringArray};
    use bytes::Bytes;
    use parquet::arrow::ArrowWriter;
    use parquet::arrow::arrow_reader::{ArrowReaderOptions, ParquetRecordBatchReaderBuilder};
    use parquet::basic::{ColumnOrder, SortOrder};
    use parquet::file::metadata::{PageIndexPolicy, ParquetMetaDataReader};
    use parquet::file::statistics::Statistics;
    use std::sync::{Arc, Mutex};

    /// A `Write` whose bytes stay readable after the writer that owns it is dropped; it takes
    /// at most `step` bytes a call, so that every write is split.
    #[derive(Clone)]
    struct Shared {
        bytes: Arc<Mutex<Vec<u8>>>,
        step: usize,
    }

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            let n = buf.len().min(self.step);
            self.bytes.lock().unwrap().extend_from_slice(&buf[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    fn batch() -> RecordBatch {
        let x: Vec<f64> = (0..3000).map(|i| (i as f64 - 1500.0) / 7.0).collect();
        let mut with_nan = x.clone();
        with_nan[17] = f64::NAN;
        with_nan[1500] = -0.0;
        let columns: Vec<(&str, ArrayRef)> = vec![
            ("x", Arc::new(Float64Array::from(x.clone()))),
            ("id", Arc::new(Int64Array::from_iter_values(0..3000))),
            ("with_nan", Arc::new(Float64Array::from(with_nan))),
            (
                "name",
                Arc::new(StringArray::from_iter_values(
                    (0..3000).map(|i| format!("n{}", i % 7)),
                )),
            ),
            (
                "only_nan",
                Arc::new(Float64Array::from(vec![f64::NAN; 3000])),
            ),
            (
                "single",
                Arc::new(Float32Array::from_iter_values((0..3000).map(|i| i as f32))),
            ),
        ];
        RecordBatch::try_from_iter(columns).unwrap()
    }

    /// The file the crate writes, and the same written through a `FooterSink`.
    fn both(step: usize) -> (Vec<u8>, Vec<u8>) {
        let props = parquet::file::properties::WriterProperties::builder()
            .set_max_row_group_row_count(Some(1000))
            .build();
        let b = batch();
        let mut plain = ArrowWriter::try_new(Vec::new(), b.schema(), Some(props.clone())).unwrap();
        plain.write(&b).unwrap();
        let plain = plain.into_inner().unwrap();
        let shared = Shared {
            bytes: Arc::default(),
            step,
        };
        let mut ours =
            ArrowWriter::try_new(FooterSink::new(shared.clone()), b.schema(), Some(props)).unwrap();
        ours.write(&b).unwrap();
        close_arrow_writer(ours).unwrap();
        let ours = shared.bytes.lock().unwrap().clone();
        (plain, ours)
    }

    fn orders(file: &[u8]) -> Vec<ColumnOrder> {
        let meta = ParquetMetaDataReader::new()
            .parse_and_finish(&Bytes::copy_from_slice(file))
            .unwrap();
        let fm = meta.file_metadata();
        (0..fm.schema_descr().num_columns())
            .map(|i| fm.column_order(i))
            .collect()
    }

    #[test]
    fn float_columns_declare_the_type_defined_order_and_nothing_else_changes() {
        for step in [usize::MAX, 3] {
            let (plain, ours) = both(step);
            // The crate declares the IEEE 754 total order for its floats (if it stops, this
            // module can go).
            let ieee = ColumnOrder::IEEE_754_TOTAL_ORDER;
            let plain_orders = orders(&plain);
            assert_eq!(plain_orders.iter().filter(|o| **o == ieee).count(), 4);
            // The same bytes but one a float column, each the order's field id.
            assert_eq!(plain.len(), ours.len());
            let changed: Vec<(u8, u8)> = plain
                .iter()
                .zip(&ours)
                .filter(|(p, o)| p != o)
                .map(|(p, o)| (*p, *o))
                .collect();
            assert_eq!(changed, vec![(0x2C, 0x1C); 4], "step {step}");
            for (i, (p, o)) in plain_orders.iter().zip(orders(&ours)).enumerate() {
                if *p == ieee {
                    assert_eq!(o, ColumnOrder::TYPE_DEFINED_ORDER(SortOrder::SIGNED), "{i}");
                } else {
                    assert_eq!(*p, o, "{i}");
                }
            }
        }
    }

    #[test]
    fn the_file_reads_with_its_page_indexes_and_statistics() {
        let (_, ours) = both(usize::MAX);
        let options = ArrowReaderOptions::new().with_page_index_policy(PageIndexPolicy::Required);
        let reader =
            ParquetRecordBatchReaderBuilder::try_new_with_options(Bytes::from(ours), options)
                .unwrap();
        let meta = reader.metadata().clone();
        assert!(meta.page_index().is_some());
        assert_eq!(meta.num_row_groups(), 3);
        // Under the type-defined order the crate's reader gives the float statistics.
        let first = meta.row_group(0).column(0).statistics().unwrap();
        match first {
            Statistics::Double(s) => {
                assert_eq!(s.min_opt(), Some(&(-1500.0 / 7.0)));
                assert_eq!(s.max_opt(), Some(&(-501.0 / 7.0)));
            }
            other => panic!("{other:?}"),
        }
        let batches: Vec<RecordBatch> = reader.build().unwrap().map(Result::unwrap).collect();
        let read = arrow_select::concat::concat_batches(&batches[0].schema(), &batches).unwrap();
        let b = batch();
        for i in [0, 1, 3, 5] {
            assert_eq!(read.column(i), b.column(i), "column {i}");
        }
    }

    #[test]
    fn a_broken_footer_is_an_error_not_a_panic() {
        let (plain, _) = both(usize::MAX);
        let n = plain.len();
        let len = u32::from_le_bytes(plain[n - 8..n - 4].try_into().unwrap()) as usize;
        let metadata = &plain[n - 8 - len..n - 8];
        // Every shorter metadata, with a length that matches it: cut inside some value.
        for cut in 0..len {
            let mut tail = metadata[..cut].to_vec();
            tail.extend_from_slice(&(cut as u32).to_le_bytes());
            tail.extend_from_slice(b"PAR1");
            assert!(
                declare_type_defined_order(&mut tail).is_err(),
                "cut at {cut}"
            );
        }
        // Not a footer, and a length longer than the file.
        assert!(declare_type_defined_order(&mut b"PAR1".to_vec()).is_err());
        let mut wrong = plain.clone();
        wrong[n - 1] = b'E';
        assert!(declare_type_defined_order(&mut wrong).is_err());
        let mut long = plain[n - 8..].to_vec();
        long[..4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(declare_type_defined_order(&mut long).is_err());
        // The whole footer, as a check of the loop above: four columns changed.
        let mut whole = plain.clone();
        assert_eq!(declare_type_defined_order(&mut whole), Ok(4));
        assert_eq!(declare_type_defined_order(&mut whole), Ok(0));
    }
}
