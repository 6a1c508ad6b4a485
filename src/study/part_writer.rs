//! The writer of the results' part files: the parquet crate's Arrow writer for every column
//! except the floats written with byte-stream split, the small unsigned integers (the levels)
//! written delta-coded and the dictionary-coded texts, whose pages are encoded here.
//!
//! Why: the crate's byte-stream-split encoder copies the values into a buffer that grows by
//! doubling, splits that buffer into its eight byte streams one byte at a time, and takes
//! min and max in a pass of its own: 10 % of a run with the default columns, 14 % with every
//! column (perf, 2026-12-18). Here a column keeps slices of the batches' own value buffers
//! until its page is encoded (no copy), takes min, max and the NaN count in eight lanes as the
//! values arrive, splits the streams eight values at a time with an 8×8 byte transpose, and
//! one zstd context serves every column (about 6 % of an all-columns run, 2026-12-18).
//!
//! The file is the Parquet the crate writes, in what readers rely on: the same schema and
//! Arrow metadata (the writer is made by `ArrowWriter` and taken apart), version-1 data pages
//! of at most the properties' page size, byte-stream split with RLE definition levels, zstd
//! at the properties' level, and chunk statistics (min and max without NaN, null and NaN
//! counts). A test compares the values and the statistics with the crate's own writer. What
//! differs: no offset index for these columns and no level histograms; pages are bounded by
//! bytes, not by the crate's 20,000-row page limit (one page per chunk with the runner's
//! settings); a zero min or max is written −0 or +0 and marked inexact; a chunk of NaN alone
//! has no min and max (the crate writes NaN for both, which the format advises against).
//! Row groups by bytes or content-defined chunking leave every column to the crate.
//!
//! The level columns (`UInt8`, DELTA_BINARY_PACKED) follow the same pattern: the crate's delta
//! encoder took about 60 instructions a value; here the values stay in the batches' buffers
//! until their page is bit-packed, and the chunk statistics are min, max and null count as the
//! crate writes them (the same test compares them).
//!
//! The text columns (`Utf8`) too: a PLAIN dictionary page, then RLE_DICTIONARY pages of the
//! indices and, once the dictionary reaches the properties' limit, PLAIN pages; statistics
//! cut to the properties' length as the crate cuts them. The crate's encoder hashed every
//! value and compared it with the running min and max (10 % of an all-columns run); here a
//! value equal to the one before is not hashed, and the extremes are taken over the distinct
//! values at the close. Its pages are also bounded by bytes only, not by 20,000 rows.

use crate::parquet_footer::FooterSink;
use arrow_array::cast::AsArray;
use arrow_array::types::UInt32Type;
use arrow_array::{
    Array, ArrayRef, DictionaryArray, Float64Array, RecordBatch, StringArray, UInt8Array,
};
use arrow_buffer::ScalarBuffer;
use arrow_schema::{DataType, SchemaRef};
use bytes::Bytes;
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_writer::{ArrowColumnWriter, ArrowRowGroupWriterFactory, compute_leaves};
use parquet::basic::{Compression, Encoding, EncodingMask, PageType};
use parquet::column::page::{CompressedPage, Page, PageWriter};
use parquet::column::writer::ColumnCloseResult;
use parquet::data_type::ByteArray;
use parquet::errors::{ParquetError, Result};
use parquet::file::metadata::{ColumnChunkMetaData, PageEncodingStats, ParquetMetaData};
use parquet::file::properties::{WriterProperties, WriterVersion};
use parquet::file::reader::{ChunkReader, Length};
use parquet::file::statistics::{Statistics, ValueStatistics};
use parquet::file::writer::{SerializedFileWriter, SerializedPageWriter, TrackedWrite};
use parquet::schema::types::{ColumnDescPtr, ColumnPath};
use std::hash::BuildHasher;
use std::io::{BufWriter, Write};

/// A float column chunk's bytes for `append_column`, read through `io::Cursor`. The crate
/// copies a chunk with `io::copy` through an uninitialised 8 KiB buffer: the cursor's
/// `read_buf` copies into it as it is, where the reader of `Bytes` (`read` alone) had it
/// zeroed first for every chunk (1 % of an all-columns run's instructions).
struct ChunkBytes(Bytes);

impl Length for ChunkBytes {
    fn len(&self) -> u64 {
        self.0.len() as u64
    }
}

impl ChunkReader for ChunkBytes {
    type T = std::io::Cursor<Bytes>;

    fn get_read(&self, start: u64) -> Result<Self::T> {
        let mut cursor = std::io::Cursor::new(self.0.clone());
        cursor.set_position(start);
        Ok(cursor)
    }

    fn get_bytes(&self, start: u64, length: usize) -> Result<Bytes> {
        let start = usize::try_from(start).map_err(|e| ParquetError::External(Box::new(e)))?;
        match start.checked_add(length) {
            Some(end) if end <= self.0.len() => Ok(self.0.slice(start..end)),
            _ => Err(ParquetError::EOF(format!(
                "bytes {start}..+{length} beyond a chunk of {}",
                self.0.len()
            ))),
        }
    }
}

/// Bytes buffered in front of the sink.
const SINK_BUFFER: usize = 1 << 20;

/// Most rows (values and nulls) in one float page: a mostly-null column's page is bounded by
/// its rows too, well inside the header's `i32` counts.
const MAX_PAGE_ROWS: usize = 1 << 24;

/// A Parquet file of Arrow record batches, written as `ArrowWriter` writes it (see the module
/// documentation for what is encoded here).
pub struct PartWriter<W: Write + Send> {
    /// Behind a 1 MiB buffer: the crate's `append_column` copies a chunk with `io::copy`, 8 KiB
    /// at a time (16,000 `write` calls for bench_1m into a file; 149 with the buffer).
    /// The footer is held back at the bottom to declare its float columns' order
    /// ([`crate::parquet_footer`]).
    file: SerializedFileWriter<BufWriter<FooterSink<W>>>,
    factory: ArrowRowGroupWriterFactory,
    schema: SchemaRef,
    /// Per Arrow field: its leaf is written here (with its descriptor and kind), or `None`.
    fast: Vec<Option<(ColumnDescPtr, Kind)>>,
    props: WriterProperties,
    zstd_level: i32,
    page_values: usize,
    max_group_rows: usize,
    group: Option<Group>,
    groups_written: usize,
    compressor: zstd::bulk::Compressor<'static>,
    /// Scratch of the page being encoded and of its definition levels, kept from page to page.
    body: Vec<u8>,
    levels: Vec<u8>,
}

/// The row group being written.
struct Group {
    rows: usize,
    columns: Vec<Slot>,
}

enum Slot {
    Arrow(Box<ArrowColumnWriter>),
    Float(FloatChunk),
    Small(SmallIntChunk),
    Text(TextChunk),
}

/// The columns encoded here: floats (byte-stream split), small unsigned integers (the
/// levels, delta-coded) and texts (dictionary-coded).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Float,
    Small,
    Text,
}

impl<W: Write + Send> PartWriter<W> {
    /// As `ArrowWriter::try_new`.
    pub fn try_new(sink: W, schema: SchemaRef, props: WriterProperties) -> Result<Self> {
        let zstd_level = match props.compression(&ColumnPath::from("")) {
            Compression::ZSTD(level) => Some(level.compression_level()),
            _ => None,
        };
        let page_values = (props.data_page_size_limit() / 8).max(1);
        let max_group_rows = props.max_row_group_row_count().unwrap_or(usize::MAX).max(1);
        // A column is encoded here when it is a flat Float64 column written with byte-stream
        // split or a flat UInt8 column written delta-coded, both without a dictionary, or a
        // flat Utf8 column dictionary-coded as the crate codes it (PLAIN after the dictionary:
        // writer version 1); with zstd and chunk statistics.
        let mut fast = Vec::with_capacity(schema.fields().len());
        let version_1 = props.writer_version() == WriterVersion::PARQUET_1_0;
        let sink = BufWriter::with_capacity(SINK_BUFFER, FooterSink::new(sink));
        let writer = ArrowWriter::try_new(sink, schema.clone(), Some(props.clone()))?;
        let (file, factory) = writer.into_serialized_writer()?;
        let descr = file.schema_descr();
        let flat = descr.num_columns() == schema.fields().len();
        for (i, field) in schema.fields().iter().enumerate() {
            let kind = match field.data_type() {
                DataType::Float64 => Some((Kind::Float, Some(Encoding::BYTE_STREAM_SPLIT), false)),
                DataType::UInt8 => Some((Kind::Small, Some(Encoding::DELTA_BINARY_PACKED), false)),
                DataType::Utf8 if version_1 => Some((Kind::Text, None, true)),
                _ => None,
            };
            let here =
                flat.then(|| descr.column(i))
                    .zip(kind)
                    .filter(|(c, (_, encoding, dictionary))| {
                        let path = c.path();
                        c.max_rep_level() == 0
                    && props.encoding(path) == *encoding
                    && props.dictionary_enabled(path) == *dictionary
                    && !props.write_page_header_statistics(path)
                    && props.compression(path) == props.compression(&ColumnPath::from(""))
                    && props.statistics_enabled(path)
                        == parquet::file::properties::EnabledStatistics::Chunk
                    && props.bloom_filter_properties(path).is_none()
                    && zstd_level.is_some()
                    // Row groups by bytes and content-defined chunking are the crate's own.
                    && props.max_row_group_bytes().is_none()
                    && props.content_defined_chunking().is_none()
                    });
            fast.push(here.map(|(c, (kind, ..))| (c, kind)));
        }
        let compressor = zstd::bulk::Compressor::new(zstd_level.unwrap_or(1))
            .map_err(|e| ParquetError::External(Box::new(e)))?;
        Ok(PartWriter {
            file,
            factory,
            schema,
            fast,
            props,
            zstd_level: zstd_level.unwrap_or(1),
            page_values,
            max_group_rows,
            group: None,
            groups_written: 0,
            compressor,
            body: Vec::new(),
            levels: Vec::new(),
        })
    }

    /// Compresses the pages encoded here (floats, levels, texts) at zstd level `level`
    /// (negative: zstd's fast levels) instead of the properties' level. The file is the same
    /// to a reader: a page names its codec, not the level. At the fast levels zstd stores
    /// literals without Huffman coding, which buys nothing on the noise of the mantissa bytes
    /// in byte-stream-split pages (measured at `runner::PAGE_ZSTD_LEVEL`).
    pub fn with_page_zstd_level(mut self, level: i32) -> Result<Self> {
        self.compressor
            .set_compression_level(level)
            .map_err(|e| ParquetError::External(Box::new(e)))?;
        Ok(self)
    }

    /// Appends a batch; a row group is closed whenever it holds the properties' maximum row
    /// count (a batch is split across groups as `ArrowWriter` splits it).
    pub fn write(&mut self, batch: &RecordBatch) -> Result<()> {
        let mut offset = 0;
        while offset < batch.num_rows() {
            if self.group.is_none() {
                self.group = Some(self.new_group()?);
            }
            let group = self.group.as_mut().expect("just made");
            let n = (self.max_group_rows - group.rows).min(batch.num_rows() - offset);
            let part = batch.slice(offset, n);
            let mut slots = group.columns.iter_mut();
            let fields = self.schema.fields().iter().zip(part.columns());
            for ((field, array), fast) in fields.zip(&self.fast) {
                if fast.is_some() {
                    let any = array.as_any();
                    let slot = slots.next();
                    match (
                        slot,
                        any.downcast_ref(),
                        any.downcast_ref(),
                        any.downcast_ref(),
                        any.downcast_ref(),
                    ) {
                        (Some(Slot::Float(f)), Some(values), _, _, _) => f.push(values),
                        (Some(Slot::Small(f)), _, Some(values), _, _) => f.push(values),
                        (Some(Slot::Text(f)), _, _, Some(values), _) => f.push(values),
                        (Some(Slot::Text(f)), _, _, _, Some(values)) => {
                            f.push_dictionary(values)?
                        }
                        _ => {
                            return Err(ParquetError::General(format!(
                                "column {} is not of the type it was declared",
                                field.name()
                            )));
                        }
                    }
                    continue;
                }
                // A text column collected dictionary-coded, for the crate's writer: as text.
                let plain = match (field.data_type(), array.as_any().downcast_ref()) {
                    (DataType::Utf8, Some(dictionary)) => Some(plain_text(dictionary)?),
                    _ => None,
                };
                for leaf in compute_leaves(field, plain.as_ref().unwrap_or(array))? {
                    let Some(Slot::Arrow(w)) = slots.next() else {
                        return Err(ParquetError::General(format!(
                            "column {} has more leaves than the schema",
                            field.name()
                        )));
                    };
                    w.write(&leaf)?;
                }
            }
            group.rows += n;
            offset += n;
            let (zstd, body, levels) = (&mut self.compressor, &mut self.body, &mut self.levels);
            let page_values = self.page_values;
            for slot in &mut group.columns {
                match slot {
                    Slot::Arrow(_) => {}
                    Slot::Float(f) => f.flush_full_page(page_values, zstd, body, levels)?,
                    Slot::Small(f) => f.flush_full_page(page_values, zstd, body, levels)?,
                    Slot::Text(f) => f.flush_full_page(page_values, zstd, body, levels)?,
                }
            }
            if group.rows >= self.max_group_rows {
                self.flush()?;
            }
        }
        Ok(())
    }

    fn new_group(&self) -> Result<Group> {
        let arrow = self.factory.create_column_writers(self.groups_written)?;
        let mut columns = Vec::with_capacity(arrow.len());
        let mut arrow = arrow.into_iter();
        for fast in &self.fast {
            let w = arrow
                .next()
                .ok_or_else(|| ParquetError::General("fewer leaves than fields".into()))?;
            columns.push(match fast {
                Some((descr, Kind::Float)) => {
                    Slot::Float(FloatChunk::new(descr.clone(), self.zstd_level))
                }
                Some((descr, Kind::Small)) => {
                    Slot::Small(SmallIntChunk::new(descr.clone(), self.zstd_level))
                }
                Some((descr, Kind::Text)) => {
                    Slot::Text(TextChunk::new(descr.clone(), self.zstd_level, &self.props))
                }
                None => Slot::Arrow(Box::new(w)),
            });
        }
        // Nested fields (not in the results' schema) have several leaves: all the crate's.
        columns.extend(arrow.map(|w| Slot::Arrow(Box::new(w))));
        Ok(Group { rows: 0, columns })
    }

    /// Closes the open row group, if any.
    pub fn flush(&mut self) -> Result<()> {
        let Some(group) = self.group.take() else {
            return Ok(());
        };
        let mut rg = self.file.next_row_group()?;
        let (zstd, body, levels) = (&mut self.compressor, &mut self.body, &mut self.levels);
        for slot in group.columns {
            let (bytes, close) = match slot {
                Slot::Arrow(w) => {
                    (*w).close()?.append_to_row_group(&mut rg)?;
                    continue;
                }
                Slot::Float(f) => f.finish(zstd, body, levels)?,
                Slot::Small(f) => f.finish(zstd, body, levels)?,
                Slot::Text(f) => f.finish(zstd, body, levels)?,
            };
            rg.append_column(&ChunkBytes(bytes), close)?;
        }
        rg.close()?;
        self.groups_written += 1;
        Ok(())
    }

    /// Writes the last row group and the footer into the sink; returns the file's metadata.
    /// The metadata returned is the crate's (its column orders are the crate's).
    pub fn finish(&mut self) -> Result<ParquetMetaData> {
        self.flush()?;
        self.hold_footer();
        let metadata = self.file.finish()?;
        self.file.inner_mut().flush()?;
        self.file.inner_mut().get_mut().release()?;
        Ok(metadata)
    }

    /// As [`PartWriter::finish`], giving back the sink (an error of its last write, e.g. a
    /// full disk, is returned here).
    pub fn into_inner(mut self) -> Result<W> {
        self.flush()?;
        self.hold_footer();
        let mut sink = self
            .file
            .into_inner()?
            .into_inner()
            .map_err(|e| ParquetError::External(Box::new(e.into_error())))?;
        sink.release()?;
        Ok(sink.into_inner())
    }

    /// From here on (after the last row group) the sink holds the page indexes and the
    /// footer back, for [`FooterSink::release`].
    fn hold_footer(&mut self) {
        let offset = self.file.bytes_written() as u64;
        self.file.inner_mut().get_mut().hold_from(offset);
    }

    /// The sink: all of the file after [`PartWriter::finish`].
    pub fn inner(&self) -> &W {
        self.file.inner().get_ref().get_ref()
    }
}

/// What a column chunk encoded here keeps besides its values: the definition-level runs of
/// the page being filled, its pages so far and its counts.
struct Pages {
    descr: ColumnDescPtr,
    zstd_level: i32,
    nullable: bool,
    /// Definition-level runs of that page: (length, defined).
    runs: Vec<(u32, bool)>,
    page_rows: usize,
    pages: TrackedWrite<Vec<u8>>,
    /// Data pages written, by encoding.
    page_counts: Vec<(Encoding, i32)>,
    rows: u64,
    nulls: u64,
    compressed: u64,
    uncompressed: u64,
}

impl Pages {
    fn new(descr: ColumnDescPtr, zstd_level: i32) -> Pages {
        Pages {
            nullable: descr.max_def_level() > 0,
            descr,
            zstd_level,
            runs: Vec::new(),
            page_rows: 0,
            pages: TrackedWrite::new(Vec::new()),
            page_counts: Vec::new(),
            rows: 0,
            nulls: 0,
            compressed: 0,
            uncompressed: 0,
        }
    }

    fn run(&mut self, len: usize, defined: bool) {
        if len == 0 {
            return;
        }
        match self.runs.last_mut() {
            Some((n, d)) if *d == defined && (*n as usize + len) < (1 << 30) => *n += len as u32,
            _ => self.runs.push((len as u32, defined)),
        }
    }

    /// Counts `rows` rows of an array with validity `nulls`; `stage(start, len)` takes each
    /// run of non-null values.
    fn push_rows(
        &mut self,
        rows: usize,
        nulls: Option<&arrow_buffer::NullBuffer>,
        mut stage: impl FnMut(usize, usize),
    ) {
        match nulls.filter(|n| n.null_count() > 0) {
            None => {
                stage(0, rows);
                self.run(rows, true);
            }
            Some(nulls) => {
                let mut at = 0;
                for (start, end) in nulls.inner().set_slices() {
                    self.run(start - at, false);
                    stage(start, end - start);
                    self.run(end - start, true);
                    at = end;
                }
                self.run(rows - at, false);
                self.nulls += nulls.null_count() as u64;
            }
        }
        self.page_rows += rows;
        self.rows += rows as u64;
    }

    /// The page's definition levels (version-1 page: a 4-byte length, then RLE runs) into
    /// `levels`; nothing for a required column.
    fn levels(&self, levels: &mut Vec<u8>) {
        levels.clear();
        if !self.nullable {
            return;
        }
        levels.extend_from_slice(&[0; 4]);
        for &(len, defined) in &self.runs {
            // RLE run of the hybrid encoding, bit width 1: ULEB128(len << 1), one byte.
            uleb128(levels, (len as u64) << 1);
            levels.push(u8::from(defined));
        }
        let len = (levels.len() - 4) as u32;
        levels[..4].copy_from_slice(&len.to_le_bytes());
    }

    /// Compresses `body` (levels and values) into a data page (version 1) of `encoding` and
    /// starts the next page.
    fn write_page(
        &mut self,
        zstd: &mut zstd::bulk::Compressor,
        body: &[u8],
        encoding: Encoding,
    ) -> Result<()> {
        let page = Page::DataPage {
            buf: compress(zstd, body)?,
            num_values: self.page_rows as u32,
            encoding,
            def_level_encoding: Encoding::RLE,
            rep_level_encoding: Encoding::RLE,
            statistics: None,
        };
        let spec = SerializedPageWriter::new(&mut self.pages)
            .write_page(CompressedPage::new(page, body.len()))?;
        self.compressed += spec.compressed_size as u64;
        self.uncompressed += spec.uncompressed_size as u64;
        match self.page_counts.iter_mut().find(|(e, _)| *e == encoding) {
            Some((_, count)) => *count += 1,
            None => self.page_counts.push((encoding, 1)),
        }
        self.runs.clear();
        self.page_rows = 0;
        Ok(())
    }

    /// The chunk's bytes and the metadata `append_column` needs: its data pages (`encoding`
    /// and any other encodings of its pages), its `statistics`, and the chunk's `extra`: a
    /// dictionary page (compressed here and put first) and the values' unencoded bytes.
    fn close(
        self,
        zstd: &mut zstd::bulk::Compressor,
        encoding: Encoding,
        statistics: Statistics,
        extra: ChunkExtra,
    ) -> Result<(Bytes, ColumnCloseResult)> {
        let mut encodings = vec![encoding];
        encodings.extend(self.page_counts.iter().map(|(e, _)| *e));
        if self.nullable {
            encodings.push(Encoding::RLE);
        }
        let mut page_stats: Vec<PageEncodingStats> = Vec::new();
        let (mut compressed, mut uncompressed) = (self.compressed, self.uncompressed);
        let data = self.pages.into_inner()?;
        let (bytes, dictionary_offset, data_offset) = match extra.dictionary {
            None => (data, None, 0),
            Some((values, count)) => {
                let page = Page::DictionaryPage {
                    buf: compress(zstd, &values)?,
                    num_values: count,
                    encoding: Encoding::PLAIN,
                    is_sorted: false,
                };
                let mut head = TrackedWrite::new(Vec::with_capacity(data.len() + 64));
                let spec = SerializedPageWriter::new(&mut head)
                    .write_page(CompressedPage::new(page, values.len()))?;
                compressed += spec.compressed_size as u64;
                uncompressed += spec.uncompressed_size as u64;
                encodings.push(Encoding::PLAIN);
                page_stats.push(PageEncodingStats {
                    page_type: PageType::DICTIONARY_PAGE,
                    encoding: Encoding::PLAIN,
                    count: 1,
                });
                let mut head = head.into_inner()?;
                let data_offset = head.len() as i64;
                head.extend_from_slice(&data);
                (head, Some(0), data_offset)
            }
        };
        let bytes = Bytes::from(bytes);
        page_stats.extend(
            self.page_counts
                .iter()
                .map(|&(encoding, count)| PageEncodingStats {
                    page_type: PageType::DATA_PAGE,
                    encoding,
                    count,
                }),
        );
        let mut builder = ColumnChunkMetaData::builder(self.descr.clone())
            .set_compression(Compression::ZSTD(parquet::basic::ZstdLevel::try_new(
                self.zstd_level,
            )?))
            .set_encodings_mask(EncodingMask::new_from_encodings(encodings.iter()))
            .set_total_compressed_size(compressed as i64)
            .set_total_uncompressed_size(uncompressed as i64)
            .set_num_values(self.rows as i64)
            .set_dictionary_page_offset(dictionary_offset)
            .set_data_page_offset(data_offset)
            .set_unencoded_byte_array_data_bytes(extra.unencoded_bytes)
            .set_statistics(statistics);
        if !page_stats.is_empty() {
            builder = builder.set_page_encoding_stats(page_stats);
        }
        let metadata = builder.build()?;
        Ok((
            bytes.clone(),
            ColumnCloseResult {
                bytes_written: bytes.len() as u64,
                rows_written: self.rows,
                metadata,
                bloom_filter: None,
                column_index: None,
                offset_index: None,
            },
        ))
    }
}

/// What a chunk has besides its data pages and statistics: a dictionary page's values (PLAIN)
/// and their count, and the chunk's unencoded byte-array bytes (of text columns).
#[derive(Default)]
struct ChunkExtra {
    dictionary: Option<(Vec<u8>, u32)>,
    unencoded_bytes: Option<i64>,
}

/// `body` compressed by `zstd`, as a page's buffer.
fn compress(zstd: &mut zstd::bulk::Compressor, body: &[u8]) -> Result<Bytes> {
    let mut out = Vec::with_capacity(zstd::zstd_safe::compress_bound(body.len()));
    zstd.compress_to_buffer(body, &mut out)
        .map_err(|e| ParquetError::External(Box::new(e)))?;
    Ok(Bytes::from(out))
}

/// ULEB128 of `x` appended to `out`.
fn uleb128(out: &mut Vec<u8>, mut x: u64) {
    loop {
        let byte = (x & 0x7f) as u8;
        x >>= 7;
        if x == 0 {
            out.push(byte);
            return;
        }
        out.push(byte | 0x80);
    }
}

/// The values of a column chunk encoded here: staged for its next page, encoded into it, and
/// summed up in the chunk's statistics.
trait PageValues {
    /// The encoding of the values in the chunk's (first) data pages.
    const ENCODING: Encoding;
    /// Whether the staged values fill a page of `page_values` values of 8 bytes.
    fn full(&self, page_values: usize) -> bool;
    /// Sets `body` to the page's definition levels `levels` and the staged values, encoded;
    /// empties the stage. Returns the page's encoding.
    fn encode(&mut self, levels: &[u8], body: &mut Vec<u8>) -> Encoding;
    /// The chunk's statistics (its counts in `pages`).
    fn statistics(&self, pages: &Pages) -> Statistics;
    /// What the chunk has besides data pages, taken when it is closed: nothing by default.
    fn extra(&mut self) -> ChunkExtra {
        ChunkExtra::default()
    }
}

/// One column chunk encoded here: its pages so far and its values.
struct Chunk<V> {
    pages: Pages,
    values: V,
}

impl<V: PageValues> Chunk<V> {
    /// Encodes the staged values as one data page (version 1): RLE definition levels, the
    /// values, zstd.
    fn flush_page(
        &mut self,
        zstd: &mut zstd::bulk::Compressor,
        body: &mut Vec<u8>,
        levels: &mut Vec<u8>,
    ) -> Result<()> {
        if self.pages.page_rows == 0 {
            return Ok(());
        }
        self.pages.levels(levels);
        let encoding = self.values.encode(levels, body);
        self.pages.write_page(zstd, body, encoding)
    }

    /// [`Chunk::flush_page`] when `page_values` values or [`MAX_PAGE_ROWS`] rows are staged.
    fn flush_full_page(
        &mut self,
        page_values: usize,
        zstd: &mut zstd::bulk::Compressor,
        body: &mut Vec<u8>,
        levels: &mut Vec<u8>,
    ) -> Result<()> {
        if self.values.full(page_values) || self.pages.page_rows >= MAX_PAGE_ROWS {
            self.flush_page(zstd, body, levels)?;
        }
        Ok(())
    }

    /// The chunk's bytes and the metadata `append_column` needs.
    fn close(mut self, zstd: &mut zstd::bulk::Compressor) -> Result<(Bytes, ColumnCloseResult)> {
        let statistics = self.values.statistics(&self.pages);
        let extra = self.values.extra();
        self.pages.close(zstd, V::ENCODING, statistics, extra)
    }

    /// The last page flushed, then [`Chunk::close`].
    fn finish(
        mut self,
        zstd: &mut zstd::bulk::Compressor,
        body: &mut Vec<u8>,
        levels: &mut Vec<u8>,
    ) -> Result<(Bytes, ColumnCloseResult)> {
        self.flush_page(zstd, body, levels)?;
        self.close(zstd)
    }
}

/// One float column chunk: byte-stream split pages, zstd, chunk statistics.
type FloatChunk = Chunk<FloatValues>;

/// A float chunk's values staged for its next page, and its statistics.
struct FloatValues {
    /// Non-null values of the page being filled: slices of the batches' own buffers (no copy).
    staged: Vec<ScalarBuffer<f64>>,
    staged_values: usize,
    nans: u64,
    /// Smallest and largest value besides NaN (±∞ before the first).
    min: f64,
    max: f64,
}

impl FloatValues {
    /// Stages a slice of non-null values and takes their statistics.
    fn stage(&mut self, values: ScalarBuffer<f64>) {
        // Eight lanes of minimum, maximum and NaN count: vectorised. A comparison with NaN is
        // false, so NaN passes over the extremes as with `f64::min`/`max`, which cost a NaN
        // test and a blend each on SSE2 (one `minpd`/`maxpd` here; their choice between −0 and
        // +0 differs, which `close` makes no matter).
        // Whether a lane saw NaN, not how many: the count is taken in a second pass over the
        // few slices that have NaN at all (counting in every lane cost a third of this loop).
        let lower = |lo: f64, v: f64| if v < lo { v } else { lo };
        let higher = |hi: f64, v: f64| if v > hi { v } else { hi };
        let mut lo = [f64::INFINITY; 8];
        let mut hi = [f64::NEG_INFINITY; 8];
        let mut nan = [false; 8];
        let blocks = values.chunks_exact(8);
        let rest = blocks.remainder();
        for block in blocks {
            let block: &[f64; 8] = block.try_into().expect("chunks of 8");
            for i in 0..8 {
                let v = block[i];
                lo[i] = lower(lo[i], v);
                hi[i] = higher(hi[i], v);
                nan[i] |= v.is_nan();
            }
        }
        for (i, &v) in rest.iter().enumerate() {
            lo[i] = lower(lo[i], v);
            hi[i] = higher(hi[i], v);
            nan[i] |= v.is_nan();
        }
        self.min = lo.into_iter().fold(self.min, f64::min);
        self.max = hi.into_iter().fold(self.max, f64::max);
        if nan.iter().any(|&n| n) {
            self.nans += values.iter().filter(|v| v.is_nan()).count() as u64;
        }
        self.staged_values += values.len();
        self.staged.push(values);
    }
}

impl FloatChunk {
    fn new(descr: ColumnDescPtr, zstd_level: i32) -> FloatChunk {
        FloatChunk {
            pages: Pages::new(descr, zstd_level),
            values: FloatValues {
                staged: Vec::new(),
                staged_values: 0,
                nans: 0,
                min: f64::INFINITY,
                max: f64::NEG_INFINITY,
            },
        }
    }

    fn push(&mut self, array: &Float64Array) {
        let (values, staged) = (array.values(), &mut self.values);
        self.pages
            .push_rows(values.len(), array.nulls(), |start, len| {
                staged.stage(values.slice(start, len))
            });
    }
}

impl PageValues for FloatValues {
    const ENCODING: Encoding = Encoding::BYTE_STREAM_SPLIT;

    fn full(&self, page_values: usize) -> bool {
        self.staged_values >= page_values
    }

    /// The values' eight byte streams after the levels.
    fn encode(&mut self, levels: &[u8], body: &mut Vec<u8>) -> Encoding {
        // The definition levels are copied to the front of `body`, whose length is kept from
        // page to page: the streams write over its old bytes, so it is zeroed only where it
        // grows (cleared and resized, it had every page's half megabyte set to zero first:
        // 1.6 % of a default-columns run's instructions).
        let (n, start) = (self.staged_values, levels.len());
        let need = start + 8 * n;
        if body.len() < need {
            body.resize(need, 0);
        } else {
            body.truncate(need);
        }
        body[..start].copy_from_slice(levels);
        let mut at = 0;
        for values in &self.staged {
            split_streams(values, &mut body[start..], n, at);
            at += values.len();
        }
        self.staged.clear();
        self.staged_values = 0;
        Self::ENCODING
    }

    fn statistics(&self, p: &Pages) -> Statistics {
        let values = p.rows - p.nulls;
        // Min and max of the values besides NaN. `f64::min`/`max` do not order −0 and +0, so
        // a zero extreme is written as −0 (min) or +0 (max) and marked inexact: a valid bound
        // under the IEEE 754 total order the crate declares for floats, not a claimed value.
        let zero_min = self.min == 0.0;
        let zero_max = self.max == 0.0;
        let (min, max) = if values > self.nans {
            let zero_signed = |x: f64, zero: f64| if x == 0.0 { zero } else { x };
            (
                Some(zero_signed(self.min, -0.0)),
                Some(zero_signed(self.max, 0.0)),
            )
        } else {
            (None, None)
        };
        ValueStatistics::<f64>::new(min, max, None, Some(p.nulls), false)
            .with_nan_count((values > 0).then_some(self.nans))
            .with_backwards_compatible_min_max(p.descr.sort_order().is_signed())
            .with_min_is_exact(!zero_min)
            .with_max_is_exact(!zero_max)
            .into()
    }
}

/// One column chunk of small unsigned integers (the handling-quality levels, 1–4): pages of
/// DELTA_BINARY_PACKED values, zstd, chunk statistics.
///
/// The crate's delta encoder took about 60 instructions a value (2.6 % of a default-columns
/// run for the six level columns and `case_id`). Here the values are bit-packed from the
/// batches' own buffers when the page is encoded; the deltas of levels are a few bits wide.
type SmallIntChunk = Chunk<SmallValues>;

/// A small-integer chunk's values staged for its next page, and its statistics.
struct SmallValues {
    /// Non-null values of the page being filled: slices of the batches' own buffers.
    staged: Vec<ScalarBuffer<u8>>,
    staged_values: usize,
    /// Smallest and largest value (`u8::MAX` and 0 before the first).
    min: u8,
    max: u8,
}

impl SmallIntChunk {
    fn new(descr: ColumnDescPtr, zstd_level: i32) -> SmallIntChunk {
        SmallIntChunk {
            pages: Pages::new(descr, zstd_level),
            values: SmallValues {
                staged: Vec::new(),
                staged_values: 0,
                min: u8::MAX,
                max: 0,
            },
        }
    }

    fn push(&mut self, array: &UInt8Array) {
        let (values, v) = (array.values(), &mut self.values);
        self.pages
            .push_rows(values.len(), array.nulls(), |start, len| {
                let slice = values.slice(start, len);
                for &x in slice.iter() {
                    v.min = v.min.min(x);
                    v.max = v.max.max(x);
                }
                v.staged_values += len;
                v.staged.push(slice);
            });
    }
}

impl PageValues for SmallValues {
    const ENCODING: Encoding = Encoding::DELTA_BINARY_PACKED;

    fn full(&self, page_values: usize) -> bool {
        self.staged_values >= page_values
    }

    /// The values delta-coded after the levels.
    fn encode(&mut self, levels: &[u8], body: &mut Vec<u8>) -> Encoding {
        body.clear();
        body.extend_from_slice(levels);
        let values = self.staged.iter().flat_map(|s| s.iter().copied());
        delta_binary_packed(values, self.staged_values, body);
        self.staged.clear();
        self.staged_values = 0;
        Self::ENCODING
    }

    fn statistics(&self, p: &Pages) -> Statistics {
        let (min, max) = if p.rows > p.nulls {
            (Some(i32::from(self.min)), Some(i32::from(self.max)))
        } else {
            (None, None)
        };
        ValueStatistics::<i32>::new(min, max, None, Some(p.nulls), false)
            .with_backwards_compatible_min_max(p.descr.sort_order().is_signed())
            .into()
    }
}

/// One text (Utf8) column chunk, coded as the crate codes it: a PLAIN dictionary page of the
/// distinct values in the order they came, data pages of their indices (RLE_DICTIONARY), PLAIN
/// data pages once the dictionary reaches the properties' dictionary page limit; zstd, chunk
/// statistics truncated as the crate truncates them.
///
/// The crate's encoder hashed every value and compared it with the page's minimum and
/// maximum (10 % of an all-columns run's instructions for its 13 text columns, 1.9 % of a
/// default-columns run for `status` and `status_reason`). Here a value equal to the one before
/// takes the previous index without a hash, and the extremes are taken over the dictionary's
/// distinct values when the chunk closes.
type TextChunk = Chunk<TextValues>;

/// A text chunk's dictionary, its values staged for the next page, and its statistics.
struct TextValues {
    /// The dictionary page's values: each distinct value once, PLAIN (4-byte length, bytes).
    dictionary: Vec<u8>,
    /// Where each distinct value's bytes are in `dictionary` (start, length), and its hash.
    entries: Vec<(usize, usize, u64)>,
    /// The distinct values' indices by hash.
    table: hashbrown::HashTable<u32>,
    hasher: hashbrown::DefaultHashBuilder,
    /// The index of the value before: a run of one text is not hashed again.
    last: Option<u32>,
    /// The page being filled: its values' indices (dictionary-coded) …
    indices: Vec<u32>,
    /// … or, once the dictionary reached `dictionary_limit` bytes, its values PLAIN.
    plain: Option<Vec<u8>>,
    dictionary_limit: usize,
    /// Smallest and largest value written PLAIN (the dictionary's are taken at the close).
    plain_min: Option<Vec<u8>>,
    plain_max: Option<Vec<u8>>,
    /// Bytes of every value (the chunk's unencoded byte-array size).
    value_bytes: i64,
    /// A dictionary-coded batch's distinct texts' indices in `dictionary`, once known.
    translation: Vec<Option<u32>>,
    /// Most bytes of a min or max in the statistics (the properties' truncation).
    truncate: Option<usize>,
}

impl TextChunk {
    fn new(descr: ColumnDescPtr, zstd_level: i32, props: &WriterProperties) -> TextChunk {
        let dictionary_limit = props.column_dictionary_page_size_limit(descr.path());
        TextChunk {
            pages: Pages::new(descr, zstd_level),
            values: TextValues {
                dictionary: Vec::new(),
                entries: Vec::new(),
                table: hashbrown::HashTable::new(),
                hasher: hashbrown::DefaultHashBuilder::default(),
                last: None,
                indices: Vec::new(),
                plain: None,
                dictionary_limit,
                plain_min: None,
                plain_max: None,
                value_bytes: 0,
                translation: Vec::new(),
                truncate: props.statistics_truncate_length(),
            },
        }
    }

    fn push(&mut self, array: &StringArray) {
        let (offsets, data, v) = (array.value_offsets(), array.value_data(), &mut self.values);
        self.pages
            .push_rows(array.len(), array.nulls(), |start, len| {
                for w in offsets[start..=start + len].windows(2) {
                    v.push(&data[w[0] as usize..w[1] as usize]);
                }
            });
    }

    /// As [`TextChunk::push`] for texts collected dictionary-coded (the runner's batches,
    /// [`crate::study::texts`]): each of the batch's distinct texts is looked up in the
    /// chunk's dictionary once, when it first comes, so the dictionary has the same texts in
    /// the same order as from the same rows as plain strings.
    fn push_dictionary(&mut self, array: &DictionaryArray<UInt32Type>) -> Result<()> {
        let texts = dictionary_texts(array)?;
        let (keys, v) = (array.keys().values(), &mut self.values);
        // Each distinct text's chunk index, once known (the buffer kept from batch to batch).
        let mut chunk_index = std::mem::take(&mut v.translation);
        chunk_index.clear();
        chunk_index.resize(texts.len(), None);
        let offsets = texts.value_offsets();
        self.pages
            .push_rows(array.len(), array.keys().nulls(), |start, len| {
                // A valid row's key is a distinct text's (checked by `DictionaryArray`).
                let rows = &keys[start..start + len];
                if v.plain.is_some() {
                    for &k in rows {
                        v.push(texts.value(k as usize).as_bytes());
                    }
                    return;
                }
                v.indices.reserve(len);
                for &k in rows {
                    let k = k as usize;
                    v.value_bytes += i64::from(offsets[k + 1] - offsets[k]);
                    let index = match chunk_index[k] {
                        Some(index) => index,
                        None => *chunk_index[k].insert(v.intern(texts.value(k).as_bytes())),
                    };
                    v.indices.push(index);
                }
            });
        v.translation = chunk_index;
        Ok(())
    }
}

/// The distinct texts of a text column collected dictionary-coded.
fn dictionary_texts(array: &DictionaryArray<UInt32Type>) -> Result<&StringArray> {
    array
        .values()
        .as_string_opt::<i32>()
        .ok_or_else(|| ParquetError::General("a text column's dictionary is not of texts".into()))
}

/// The rows of a text column collected dictionary-coded, as plain text.
fn plain_text(array: &DictionaryArray<UInt32Type>) -> Result<ArrayRef> {
    let texts = dictionary_texts(array)?;
    let rows = array
        .keys()
        .iter()
        .map(|k| k.map(|k| texts.value(k as usize)));
    Ok(std::sync::Arc::new(rows.collect::<StringArray>()))
}

impl TextValues {
    /// Stages one value: its dictionary index, or the value itself after the fallback.
    fn push(&mut self, value: &[u8]) {
        self.value_bytes += value.len() as i64;
        if let Some(plain) = &mut self.plain {
            plain.extend_from_slice(&(value.len() as u32).to_le_bytes());
            plain.extend_from_slice(value);
            if self.plain_min.as_deref().is_none_or(|m| value < m) {
                self.plain_min = Some(value.to_vec());
            }
            if self.plain_max.as_deref().is_none_or(|m| value > m) {
                self.plain_max = Some(value.to_vec());
            }
            return;
        }
        let index = self.intern(value);
        self.indices.push(index);
    }

    /// The dictionary index of `value`, entered if it is new.
    fn intern(&mut self, value: &[u8]) -> u32 {
        let (dictionary, entries) = (&mut self.dictionary, &mut self.entries);
        let bytes = |dictionary: &[u8], &(start, len, _): &(usize, usize, u64)| {
            &dictionary[start..start + len] == value
        };
        if let Some(k) = self.last
            && bytes(dictionary, &entries[k as usize])
        {
            return k;
        }
        let hash = self.hasher.hash_one(value);
        let found = self.table.find(hash, |&k| {
            let e = &entries[k as usize];
            e.2 == hash && bytes(dictionary, e)
        });
        let k = match found {
            Some(&k) => k,
            None => {
                let k = entries.len() as u32;
                dictionary.extend_from_slice(&(value.len() as u32).to_le_bytes());
                entries.push((dictionary.len(), value.len(), hash));
                dictionary.extend_from_slice(value);
                self.table
                    .insert_unique(hash, k, |&k| entries[k as usize].2);
                k
            }
        };
        self.last = Some(k);
        k
    }

    /// The distinct values of the dictionary.
    fn distinct(&self) -> impl Iterator<Item = &[u8]> {
        self.entries
            .iter()
            .map(|&(start, len, _)| &self.dictionary[start..start + len])
    }
}

impl PageValues for TextValues {
    const ENCODING: Encoding = Encoding::RLE_DICTIONARY;

    /// Full at `page_values` indices (8 bytes of PLAIN text count as one value), and when the
    /// dictionary has reached its limit: its page is then written before the fallback.
    fn full(&self, page_values: usize) -> bool {
        match &self.plain {
            Some(plain) => plain.len() / 8 >= page_values,
            None => {
                self.indices.len() >= page_values || self.dictionary.len() >= self.dictionary_limit
            }
        }
    }

    /// The indices after the levels: their bit width (that of the largest index so far, as
    /// the crate takes it), then the RLE/bit-packed hybrid; or the PLAIN values.
    fn encode(&mut self, levels: &[u8], body: &mut Vec<u8>) -> Encoding {
        body.clear();
        body.extend_from_slice(levels);
        if let Some(plain) = &mut self.plain {
            body.extend_from_slice(plain);
            plain.clear();
            return Encoding::PLAIN;
        }
        let largest = self.entries.len().saturating_sub(1) as u64;
        let width = (64 - largest.leading_zeros()) as u8;
        body.push(width);
        rle_hybrid(&self.indices, width, body);
        self.indices.clear();
        if self.dictionary.len() >= self.dictionary_limit {
            self.plain = Some(Vec::new());
        }
        Encoding::RLE_DICTIONARY
    }

    fn statistics(&self, p: &Pages) -> Statistics {
        let (mut min, mut max) = (self.plain_min.as_deref(), self.plain_max.as_deref());
        for value in self.distinct() {
            if min.is_none_or(|m| value < m) {
                min = Some(value);
            }
            if max.is_none_or(|m| value > m) {
                max = Some(value);
            }
        }
        let (min, min_cut) = match min {
            Some(m) => truncated_min(m, self.truncate),
            None => (None, false),
        };
        let (max, max_cut) = match max {
            Some(m) => truncated_max(m, self.truncate),
            None => (None, false),
        };
        ValueStatistics::<ByteArray>::new(
            min.map(ByteArray::from),
            max.map(ByteArray::from),
            None,
            Some(p.nulls),
            false,
        )
        .with_backwards_compatible_min_max(p.descr.sort_order().is_signed())
        .with_min_is_exact(!min_cut)
        .with_max_is_exact(!max_cut)
        .into()
    }

    fn extra(&mut self) -> ChunkExtra {
        ChunkExtra {
            dictionary: Some((
                std::mem::take(&mut self.dictionary),
                self.entries.len() as u32,
            )),
            unencoded_bytes: Some(self.value_bytes),
        }
    }
}

/// A text statistic's minimum cut to at most `limit` bytes at a character boundary (a
/// prefix is never larger), and whether it was cut. Not cut when it is short enough or no
/// non-empty prefix fits: the crate's rule.
fn truncated_min(value: &[u8], limit: Option<usize>) -> (Option<Vec<u8>>, bool) {
    let Some(limit) = limit.filter(|&l| value.len() > l) else {
        return (Some(value.to_vec()), false);
    };
    let text = std::str::from_utf8(value).ok();
    let cut = match text {
        Some(text) => (1..=limit).rev().find(|&i| text.is_char_boundary(i)),
        None => Some(limit),
    };
    match cut {
        Some(cut) => (Some(value[..cut].to_vec()), true),
        None => (Some(value.to_vec()), false),
    }
}

/// A text statistic's maximum cut to at most `limit` bytes and made larger than every text
/// with that prefix by incrementing its last character that can be incremented without
/// changing its UTF-8 length (the bytes after it dropped), and whether it was cut. Not cut
/// when it is short enough or nothing can be incremented: the crate's rule.
fn truncated_max(value: &[u8], limit: Option<usize>) -> (Option<Vec<u8>>, bool) {
    let Some(limit) = limit.filter(|&l| value.len() > l) else {
        return (Some(value.to_vec()), false);
    };
    let bumped = match std::str::from_utf8(value) {
        Ok(text) => (limit.saturating_sub(3)..=limit)
            .rev()
            .find(|&i| text.is_char_boundary(i))
            .and_then(|cut| {
                let prefix = &text[..cut];
                prefix.char_indices().rev().find_map(|(at, c)| {
                    let next = char::from_u32(c as u32 + 1)?;
                    (next.len_utf8() == c.len_utf8()).then(|| {
                        let mut out = prefix.as_bytes()[..at].to_vec();
                        out.extend_from_slice(next.encode_utf8(&mut [0; 4]).as_bytes());
                        out
                    })
                })
            }),
        Err(_) => {
            // Not UTF-8 (never so for Utf8 arrays): the prefix plus one, as a number in
            // base 256 (255 becomes 0 and carries left; none when every byte is 255).
            let mut out = value[..limit].to_vec();
            let mut carried = true;
            for b in out.iter_mut().rev() {
                let (x, overflow) = b.overflowing_add(1);
                *b = x;
                if !overflow {
                    carried = false;
                    break;
                }
            }
            (!carried).then_some(out)
        }
    };
    match bumped {
        Some(out) => (Some(out), true),
        None => (Some(value.to_vec()), false),
    }
}

/// `values` in the RLE/bit-packed hybrid encoding at `width` bits, appended to `out`: a run
/// of eight or more equal values as an RLE run (ULEB128 of count·2, the value in
/// ⌈width/8⌉ bytes), the values between them bit-packed in groups of eight (ULEB128 of
/// groups·2 + 1, then each group LSB first); the last group is padded with zeros. A run
/// starts only where the values before it fill whole groups: the first values of a run may
/// be packed to fill the group before it.
fn rle_hybrid(values: &[u32], width: u8, out: &mut Vec<u8>) {
    let rle_run = |out: &mut Vec<u8>, value: u32, count: usize| {
        uleb128(out, (count as u64) << 1);
        let bytes = value.to_le_bytes();
        out.extend_from_slice(&bytes[..usize::from(width).div_ceil(8)]);
    };
    if width == 0 {
        // Every value is 0 (a dictionary of one value, or none).
        if !values.is_empty() {
            rle_run(out, 0, values.len());
        }
        return;
    }
    let packed = |out: &mut Vec<u8>, values: &[u32]| {
        if values.is_empty() {
            return;
        }
        let groups = values.len().div_ceil(8);
        uleb128(out, ((groups as u64) << 1) | 1);
        let (mut acc, mut bits) = (0u64, 0u32);
        let padding = std::iter::repeat_n(0, groups * 8 - values.len());
        for v in values.iter().copied().chain(padding) {
            acc |= u64::from(v) << bits;
            bits += u32::from(width);
            while bits >= 8 {
                out.push(acc as u8);
                acc >>= 8;
                bits -= 8;
            }
        }
    };
    // `from`: the first value not yet written.
    let (mut from, mut i) = (0, 0);
    while i < values.len() {
        let v = values[i];
        let mut end = i + 1;
        while end < values.len() && values[end] == v {
            end += 1;
        }
        // Values of the run that fill the last group before it.
        let fill = (8 - (i - from) % 8) % 8;
        if end - i >= fill + 8 {
            packed(out, &values[from..i + fill]);
            rle_run(out, v, end - i - fill);
            from = end;
        }
        i = end;
    }
    packed(out, &values[from..]);
}

/// Values per block and miniblocks per block of [`delta_binary_packed`], as the crate writes.
const DELTA_BLOCK: usize = 128;
const DELTA_MINIBLOCKS: usize = 4;

/// The `n` values of `values` in Parquet's DELTA_BINARY_PACKED encoding, appended to `out`:
/// a header (block size, miniblocks per block, count, first value), then per block of 128
/// deltas its smallest delta and four miniblocks of 32 deltas, each bit-packed (LSB first) at
/// the width of its largest delta above that smallest one. Miniblocks past the last delta
/// have width 0 and no bytes; the last miniblock with deltas is padded to 32.
///
/// Of bytes: a delta above the smallest is at most 510, 9 bits, so the bits are gathered in a
/// `u64` (a `u128`, wide enough for any width, took twice the instructions).
fn delta_binary_packed(values: impl Iterator<Item = u8>, n: usize, out: &mut Vec<u8>) {
    let mut values = values.map(i64::from);
    let zigzag = |x: i64| ((x << 1) ^ (x >> 63)) as u64;
    uleb128(out, DELTA_BLOCK as u64);
    uleb128(out, DELTA_MINIBLOCKS as u64);
    uleb128(out, n as u64);
    let Some(first) = values.next() else {
        uleb128(out, 0);
        return;
    };
    uleb128(out, zigzag(first));
    let mut previous = first;
    let mut block = [0i64; DELTA_BLOCK];
    let mut left = n - 1;
    while left > 0 {
        let len = left.min(DELTA_BLOCK);
        let mut min = i64::MAX;
        for d in &mut block[..len] {
            let x = values.next().expect("n values");
            *d = x - previous;
            previous = x;
            min = min.min(*d);
        }
        left -= len;
        uleb128(out, zigzag(min));
        const MINI: usize = DELTA_BLOCK / DELTA_MINIBLOCKS;
        let mut widths = [0u8; DELTA_MINIBLOCKS];
        for (m, w) in widths.iter_mut().enumerate() {
            let part = &block[(m * MINI).min(len)..((m + 1) * MINI).min(len)];
            let top = part.iter().fold(0u64, |acc, d| acc | (d - min) as u64);
            *w = (64 - top.leading_zeros()) as u8;
        }
        out.extend_from_slice(&widths);
        for (m, &w) in widths.iter().enumerate() {
            let from = m * MINI;
            if from >= len {
                break;
            }
            // 32 deltas of `w` ≤ 9 bits: 4·w bytes, the padding deltas zero. Fewer than 8
            // bits wait in `acc` before each delta.
            let (mut acc, mut bits) = (0u64, 0u32);
            let mut put = |d: u64| {
                acc |= d << bits;
                bits += u32::from(w);
                while bits >= 8 {
                    out.push(acc as u8);
                    acc >>= 8;
                    bits -= 8;
                }
            };
            let end = (from + MINI).min(len);
            for &d in &block[from..end] {
                put((d - min) as u64);
            }
            for _ in end..from + MINI {
                put(0);
            }
        }
    }
}

/// The 8×8 byte matrix of eight values transposed: row j holds value j's bytes (byte k at bits
/// 8k); the result's row k holds byte k of every value. The off-diagonal blocks of 4×4, then
/// of 2×2, then of 1×1 bytes are swapped with masked exchanges (written out: as a loop, the
/// compiler kept the rows in memory).
#[inline(always)]
fn transpose_bytes(mut r: [u64; 8]) -> [u64; 8] {
    // One step: rows j and j + step exchange their blocks of `shift` bits under `mask`, for
    // each listed j (a macro, so that the steps are written out as straight-line code).
    macro_rules! step {
        ($step:expr, $shift:expr, $mask:expr; $($j:expr),+) => {$(
            let t = ((r[$j] >> $shift) ^ r[$j + $step]) & $mask;
            r[$j] ^= t << $shift;
            r[$j + $step] ^= t;
        )+};
    }
    step!(4, 32, 0x0000_0000_ffff_ffff_u64; 0, 1, 2, 3);
    step!(2, 16, 0x0000_ffff_0000_ffff_u64; 0, 1, 4, 5);
    step!(1, 8, 0x00ff_00ff_00ff_00ff_u64; 0, 2, 4, 6);
    r
}

/// Byte-stream split (Parquet's BYTE_STREAM_SPLIT for 8-byte values) of `values` into
/// `streams`, the eight streams of `n` bytes each, at value position `at`: byte k of every
/// value, in order, then byte k + 1, …. Eight values at a time ([`transpose_bytes`]), each
/// stream getting 8 bytes in one store.
fn split_streams(values: &[f64], streams: &mut [u8], n: usize, at: usize) {
    debug_assert!(streams.len() == 8 * n && at + values.len() <= n);
    let blocks = values.chunks_exact(8);
    let (rest, whole) = (blocks.remainder(), values.len() / 8);
    for (b, block) in blocks.enumerate() {
        let block: &[f64; 8] = block.try_into().expect("chunks of 8");
        let r = transpose_bytes(block.map(f64::to_bits));
        let i = at + 8 * b;
        for (k, row) in r.iter().enumerate() {
            streams[k * n + i..k * n + i + 8].copy_from_slice(&row.to_le_bytes());
        }
    }
    let i0 = at + 8 * whole;
    for (i, v) in rest.iter().enumerate() {
        for (k, byte) in v.to_bits().to_le_bytes().into_iter().enumerate() {
            streams[k * n + i0 + i] = byte;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_split_byte_by_byte() {
        // Whole blocks of eight, a remainder, and two slices at their positions.
        let values: Vec<f64> = (0..21)
            .map(|i| match i % 5 {
                0 => -0.0,
                1 => f64::NAN,
                2 => 1.0 / (i as f64 + 0.3),
                3 => -3.25e-300 * i as f64,
                _ => f64::INFINITY,
            })
            .collect();
        let n = values.len();
        let mut out = vec![0u8; 8 * n];
        split_streams(&values[..13], &mut out, n, 0);
        split_streams(&values[13..], &mut out, n, 13);
        for (i, v) in values.iter().enumerate() {
            for k in 0..8 {
                assert_eq!(
                    out[k * n + i],
                    v.to_bits().to_le_bytes()[k],
                    "value {i}, byte {k}"
                );
            }
        }
        split_streams(&[], &mut [], 0, 0);
    }

    use arrow_array::{ArrayRef, StringArray, UInt8Array};
    use arrow_schema::{Field, Schema};
    use bytes::Bytes;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    use parquet::basic::{ColumnOrder, SortOrder, ZstdLevel};
    use parquet::file::properties::EnabledStatistics;
    use std::sync::Arc;

    /// Columns of every kind the runner writes: floats with and without nulls, NaN, ±0 and
    /// ±∞, a float column of nulls only, one of NaN only, strings and small integers.
    fn batch(seed: u64, rows: usize) -> RecordBatch {
        let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let special = [
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e-310,
        ];
        let mut float = |nulls: u64, specials: u64| -> Float64Array {
            (0..rows)
                .map(|_| {
                    let r = next();
                    if r % 100 < nulls {
                        None
                    } else if (r >> 8) % 100 < specials {
                        Some(special[((r >> 16) % 6) as usize])
                    } else {
                        Some(((r >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e3)
                    }
                })
                .collect()
        };
        let columns: Vec<ArrayRef> = vec![
            Arc::new(float(0, 0)),
            Arc::new(float(30, 20)),
            Arc::new(float(100, 0)),
            Arc::new(Float64Array::from(vec![f64::NAN; rows])),
            Arc::new(float(0, 50)),
            // Zeros of both signs at the low and the high end.
            Arc::new(Float64Array::from_iter_values((0..rows).map(|i| {
                match i % 4 {
                    0 => 0.0,
                    1 => -0.0,
                    _ => i as f64,
                }
            }))),
            Arc::new(Float64Array::from_iter_values((0..rows).map(|i| {
                match i % 3 {
                    0 => -0.0,
                    _ => -(i as f64),
                }
            }))),
            Arc::new(StringArray::from_iter(
                (0..rows).map(|i| (i % 3 == 0).then(|| format!("r{}", i % 7))),
            )),
            // Runs of one text (one of them empty), with single values between.
            Arc::new(StringArray::from_iter_values((0..rows).map(|i| {
                match (i / 29) % 5 {
                    0 => "ok",
                    1 => "",
                    2 if i % 2 == 0 => "no trim",
                    _ => "unstable",
                }
            }))),
            // Hundreds of distinct texts and some nulls: a dictionary that outgrows its limit
            // (set small for this column), pages of up to 9 index bits.
            Arc::new(StringArray::from_iter((0..rows).map(|_| {
                let r = next();
                (r % 10 != 0).then(|| format!("D = {:.3} within 0.3–2", (r % 400) as f64 / 7.0))
            }))),
            // Texts longer than the statistics' 64 bytes, multi-byte characters about the cut:
            // a minimum cut inside 'ω', a maximum whose 'é' is incremented, and (in one batch)
            // a maximum of U+10FFFF that cannot be incremented and stays whole.
            Arc::new(StringArray::from_iter_values((0..rows).map(|_| {
                let r = next();
                match r % 50 {
                    0 if seed == 2 => format!("{}{}", "\u{10FFFF}".repeat(16), r % 7),
                    0..=20 => format!("ÿ{}{}", "é".repeat(40), r % 3),
                    _ => format!("{}ω{}", "x".repeat(63), r % 300),
                }
            }))),
            Arc::new(StringArray::from_iter((0..rows).map(|_| None::<&str>))),
            Arc::new(UInt8Array::from_iter_values(
                (0..rows).map(|i| (i % 4) as u8),
            )),
            // Runs of levels 1–4 with nulls between, and a few wide jumps (0 to 255).
            Arc::new(UInt8Array::from_iter((0..rows).map(|i| {
                let r = next();
                match r % 50 {
                    0..=4 => None,
                    5 => Some(255),
                    6 => Some(0),
                    _ => Some(1 + ((i / 37) % 4) as u8),
                }
            }))),
            Arc::new(UInt8Array::from_iter(vec![None; rows])),
        ];
        RecordBatch::try_new(schema(), columns).unwrap()
    }

    fn schema() -> SchemaRef {
        let f = |name: &str, t: DataType, nullable: bool| Field::new(name, t, nullable);
        Arc::new(Schema::new(vec![
            f("dense", DataType::Float64, false),
            f("sparse", DataType::Float64, true),
            f("nothing", DataType::Float64, true),
            f("nan", DataType::Float64, true),
            f("special", DataType::Float64, true),
            f("zero_min", DataType::Float64, false),
            f("zero_max", DataType::Float64, false),
            f("text", DataType::Utf8, true),
            f("text_runs", DataType::Utf8, false),
            f("text_many", DataType::Utf8, true),
            f("text_long", DataType::Utf8, false),
            f("text_none", DataType::Utf8, true),
            f("level", DataType::UInt8, false),
            f("level_runs", DataType::UInt8, true),
            f("level_none", DataType::UInt8, true),
        ]))
    }

    fn props(page_bytes: usize, group_rows: usize) -> WriterProperties {
        let mut b = WriterProperties::builder()
            .set_compression(Compression::ZSTD(ZstdLevel::try_new(1).unwrap()))
            .set_statistics_enabled(EnabledStatistics::Chunk)
            .set_data_page_size_limit(page_bytes)
            .set_max_row_group_row_count(Some(group_rows))
            .set_column_dictionary_page_size_limit(ColumnPath::from("text_many"), 4_000);
        for name in [
            "dense", "sparse", "nothing", "nan", "special", "zero_min", "zero_max",
        ] {
            let p = ColumnPath::from(name);
            b = b
                .set_column_encoding(p.clone(), Encoding::BYTE_STREAM_SPLIT)
                .set_column_dictionary_enabled(p, false);
        }
        for name in ["level", "level_runs", "level_none"] {
            let p = ColumnPath::from(name);
            b = b
                .set_column_encoding(p.clone(), Encoding::DELTA_BINARY_PACKED)
                .set_column_dictionary_enabled(p, false);
        }
        b.build()
    }

    fn read(bytes: Vec<u8>) -> (Vec<RecordBatch>, ParquetMetaData) {
        let builder = ParquetRecordBatchReaderBuilder::try_new(Bytes::from(bytes)).unwrap();
        let meta = builder.metadata().as_ref().clone();
        let batches = builder.build().unwrap().map(|b| b.unwrap()).collect();
        (batches, meta)
    }

    /// The same batches through the crate's ArrowWriter and through [`PartWriter`]: the same
    /// values, schema, row groups and chunk statistics, read back by the crate's reader —
    /// with several pages per chunk and batches split across row groups.
    #[test]
    fn part_files_read_back_as_the_crates_own() {
        // The float pages at the properties' level, and at a fast one (negative).
        for (page_bytes, group_rows, float_level) in [
            (1 << 20, 5_000, None),
            (4_096, 1_700, None),
            (64, 100_000, None),
            (4_096, 1_700, Some(-1)),
        ] {
            let batches: Vec<RecordBatch> =
                (0..4).map(|k| batch(k, 1_000 + 337 * k as usize)).collect();
            let props = props(page_bytes, group_rows);
            let mut theirs =
                ArrowWriter::try_new(Vec::new(), schema(), Some(props.clone())).unwrap();
            let mut ours = PartWriter::try_new(Vec::new(), schema(), props).unwrap();
            if let Some(level) = float_level {
                ours = ours.with_page_zstd_level(level).unwrap();
            }
            assert_eq!(ours.fast.iter().filter(|f| f.is_some()).count(), 15);
            let mut fell_back = false;
            for b in &batches {
                theirs.write(b).unwrap();
                ours.write(b).unwrap();
            }
            let (theirs, ours) = (theirs.into_inner().unwrap(), ours.into_inner().unwrap());
            let ((tb, tm), (ob, om)) = (read(theirs), read(ours));
            // The same column orders, but the floats' (`crate::parquet_footer`).
            let order = |m: &ParquetMetaData, i| m.file_metadata().column_order(i);
            for i in 0..om.file_metadata().schema_descr().num_columns() {
                let (t, o) = (order(&tm, i), order(&om, i));
                if t == ColumnOrder::IEEE_754_TOTAL_ORDER {
                    assert_eq!(o, ColumnOrder::TYPE_DEFINED_ORDER(SortOrder::SIGNED), "{i}");
                } else {
                    assert_eq!(t, o, "{i}");
                }
            }
            assert_eq!(
                tb, ob,
                "values, pages of {page_bytes} B, groups of {group_rows}"
            );
            assert_eq!(
                tm.file_metadata().schema_descr().columns().len(),
                om.file_metadata().schema_descr().columns().len()
            );
            assert_eq!(tm.num_row_groups(), om.num_row_groups());
            for (tg, og) in tm.row_groups().iter().zip(om.row_groups()) {
                assert_eq!(tg.num_rows(), og.num_rows());
                for (tc, oc) in tg.columns().iter().zip(og.columns()) {
                    let name = tc.column_path().string();
                    assert_eq!(tc.num_values(), oc.num_values(), "{name}");
                    assert_eq!(tc.compression(), oc.compression(), "{name}");
                    let (ts, os) = (tc.statistics().unwrap(), oc.statistics().unwrap());
                    assert_eq!(ts.null_count_opt(), os.null_count_opt(), "{name}");
                    match (ts, os) {
                        (Statistics::Double(t), Statistics::Double(o)) => {
                            assert_eq!(t.nan_count_opt(), o.nan_count_opt(), "{name}");
                            if t.min_opt().is_some_and(|m| m.is_nan()) {
                                // Only NaN: the crate writes NaN as min and max, this none.
                                assert!(o.min_opt().is_none() && o.max_opt().is_none(), "{name}");
                            } else {
                                // Equal as numbers (a zero's sign follows the format's rule).
                                assert_eq!(t.min_opt(), o.min_opt(), "{name}");
                                assert_eq!(t.max_opt(), o.max_opt(), "{name}");
                            }
                            if let Some(m) = o.min_opt().filter(|m| **m == 0.0) {
                                assert!(m.is_sign_negative(), "{name}: a zero min is -0");
                            }
                            if let Some(m) = o.max_opt().filter(|m| **m == 0.0) {
                                assert!(m.is_sign_positive(), "{name}: a zero max is +0");
                            }
                            if name.starts_with("zero_") {
                                assert!(o.min_opt() == Some(&0.0) || o.max_opt() == Some(&0.0));
                            }
                        }
                        (t, o) => {
                            assert_eq!(t, o, "{name}");
                            if let ("text_long", Statistics::ByteArray(o)) = (name.as_str(), o) {
                                // Cut at 63 bytes, inside the 'ω' at 63–64.
                                assert!(!o.min_is_exact(), "{name}");
                                assert_eq!(o.min_bytes_opt().map(<[u8]>::len), Some(63));
                            }
                        }
                    }
                    assert_eq!(
                        tc.unencoded_byte_array_data_bytes(),
                        oc.unencoded_byte_array_data_bytes(),
                        "{name}"
                    );
                    let encoding = match name.as_str() {
                        n if n.starts_with("text") => {
                            let dictionary = oc.dictionary_page_offset();
                            assert!(dictionary.is_some_and(|d| d < oc.data_page_offset()));
                            // The data pages' encodings (as the crate reads them back).
                            let data = oc.page_encoding_stats_mask().expect("page stats");
                            if name == "text_many" {
                                fell_back |= data.is_set(Encoding::PLAIN);
                            } else {
                                assert!(data.is_only(Encoding::RLE_DICTIONARY), "{name}");
                            }
                            Encoding::RLE_DICTIONARY
                        }
                        n if n.starts_with("level") => Encoding::DELTA_BINARY_PACKED,
                        _ => Encoding::BYTE_STREAM_SPLIT,
                    };
                    assert!(oc.encodings().any(|e| e == encoding), "{name}");
                }
            }
            assert!(
                fell_back,
                "a text chunk goes on PLAIN after its dictionary's limit"
            );
        }
    }

    /// `batch`'s text columns collected dictionary-coded, as the runner collects them.
    fn dictionary_coded(batch: &RecordBatch) -> RecordBatch {
        let mut fields = Vec::new();
        let mut columns: Vec<ArrayRef> = Vec::new();
        for (field, column) in batch.schema().fields().iter().zip(batch.columns()) {
            match column.as_string_opt::<i32>() {
                Some(texts) => {
                    let mut c = crate::study::texts::TextColumn::new(texts.len());
                    for t in texts {
                        match t {
                            Some(t) => c.push_str(t),
                            None => c.push_null(),
                        }
                    }
                    let collected = crate::study::texts::collected_type();
                    fields.push(field.as_ref().clone().with_data_type(collected));
                    columns.push(Arc::new(c.finish(texts.len()).unwrap()));
                }
                None => {
                    fields.push(field.as_ref().clone());
                    columns.push(column.clone());
                }
            }
        }
        RecordBatch::try_new(Arc::new(Schema::new(fields)), columns).unwrap()
    }

    /// Texts collected dictionary-coded give the same file, byte for byte, as the same texts
    /// as plain strings: encoded here (with batches split across row groups and a dictionary
    /// that outgrows its limit) and by the crate (writer version 2: no text column is encoded
    /// here, they are handed to it as plain text).
    #[test]
    fn dictionary_coded_texts_write_the_same_file() {
        let version_2 = WriterProperties::builder()
            .set_writer_version(WriterVersion::PARQUET_2_0)
            .set_max_row_group_row_count(Some(1_700))
            .build();
        for (props, here) in [
            (props(1 << 20, 5_000), 15),
            (props(4_096, 1_700), 15),
            (props(64, 100_000), 15),
            (version_2, 0),
        ] {
            let batches: Vec<RecordBatch> =
                (0..4).map(|k| batch(k, 1_000 + 337 * k as usize)).collect();
            let mut plain = PartWriter::try_new(Vec::new(), schema(), props.clone()).unwrap();
            let mut coded = PartWriter::try_new(Vec::new(), schema(), props).unwrap();
            assert_eq!(coded.fast.iter().filter(|f| f.is_some()).count(), here);
            for b in &batches {
                plain.write(b).unwrap();
                coded.write(&dictionary_coded(b)).unwrap();
            }
            let (plain, coded) = (plain.into_inner().unwrap(), coded.into_inner().unwrap());
            assert!(plain == coded, "{here} columns encoded here");
            let (pb, _) = read(coded);
            assert_eq!(
                pb.iter().map(|b| b.num_rows()).sum::<usize>(),
                4 * 1_000 + 337 * 6
            );
        }
    }

    /// A zero extreme is written −0 (min) or +0 (max) and marked inexact (the crate's reader
    /// does not return the flag for floats, so the chunk's own metadata is checked).
    #[test]
    fn zero_extremes_are_marked_inexact() {
        let w = PartWriter::try_new(Vec::new(), schema(), props(1 << 20, 1 << 20)).unwrap();
        let (descr, _) = w.fast[6].clone().expect("zero_max is encoded here");
        let chunk = |values: Vec<f64>| {
            let mut f = FloatChunk::new(descr.clone(), 1);
            f.push(&Float64Array::from(values));
            let mut zstd = zstd::bulk::Compressor::new(1).unwrap();
            f.flush_page(&mut zstd, &mut Vec::new(), &mut Vec::new())
                .unwrap();
            match f.close(&mut zstd).unwrap().1.metadata.statistics().unwrap() {
                Statistics::Double(s) => s.clone(),
                other => panic!("{other:?}"),
            }
        };
        let s = chunk(vec![0.0, 2.0, -0.0]);
        assert_eq!(s.min_opt().map(|m| m.to_bits()), Some((-0.0f64).to_bits()));
        assert!(!s.min_is_exact() && s.max_is_exact());
        let s = chunk(vec![-3.0, 0.0]);
        assert_eq!(s.max_opt().map(|m| m.to_bits()), Some(0.0f64.to_bits()));
        assert!(s.min_is_exact() && !s.max_is_exact());
        let s = chunk(vec![-3.0, 4.0, f64::NAN]);
        assert!(s.min_is_exact() && s.max_is_exact());
        assert_eq!(
            (s.min_opt(), s.max_opt(), s.nan_count_opt()),
            (Some(&-3.0), Some(&4.0), Some(1))
        );
    }
}
