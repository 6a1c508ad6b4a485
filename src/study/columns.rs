//! The `results` table: its columns (name, Arrow type, unit, meaning, equation) and the row
//! collector that turns [`Analysis`] records into Arrow arrays without going through JSON.
//!
//! Names, types, units, meanings and the default set come from the outputs' one declaration
//! ([`crate::outputs`]); the collector reads each written column through the reader declared
//! with it.

use super::spec::{Axis, ColumnChoice, Study};
use crate::aircraft::setter::AxisValue;
use crate::analysis::Analysis;
use crate::outputs::{Output, OutputKind, Read, analysis_columns, outputs};
use arrow_array::builder::{
    ArrayBuilder, BooleanBuilder, Float64Builder, StringBuilder, UInt8Builder, UInt64Builder,
};
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use std::collections::HashMap;
use std::sync::Arc;

/// Version of the column layout (bump on any change of names, types or meaning).
pub const SCHEMA_VERSION: &str = "1";

/// One column of the results table.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub data_type: DataType,
    pub nullable: bool,
    pub unit: String,
    pub description: String,
    pub equation: String,
}

impl Column {
    fn field(&self) -> Field {
        let meta: HashMap<String, String> = [
            ("unit".to_string(), self.unit.clone()),
            ("description".to_string(), self.description.clone()),
            ("equation".to_string(), self.equation.clone()),
        ]
        .into_iter()
        .collect();
        Field::new(&self.name, self.data_type.clone(), self.nullable).with_metadata(meta)
    }
}

/// Which outputs a column choice selects (in record order).
pub fn selected_outputs(choice: &ColumnChoice) -> Result<Vec<String>, String> {
    selected_outputs_for(choice, &["static", "dynamics"])
}

/// As [`selected_outputs`], keeping only the result groups of `analyses` in the default and
/// all sets.
pub fn selected_outputs_for<S: AsRef<str>>(
    choice: &ColumnChoice,
    analyses: &[S],
) -> Result<Vec<String>, String> {
    let want = |g: &str| analyses.iter().any(|a| a.as_ref() == g);
    let table = outputs();
    let all: Vec<&Output> = table
        .iter()
        .filter(|o| {
            matches!(choice, ColumnChoice::List(_))
                || o.marks.always
                || if o.group.is_dynamics() {
                    want("dynamics")
                } else {
                    want("static")
                }
        })
        .collect();
    let keys = |outputs: Vec<&Output>| outputs.into_iter().map(|o| o.key.clone()).collect();
    Ok(match choice {
        ColumnChoice::All => keys(all),
        ColumnChoice::Default => keys(all.into_iter().filter(|o| o.in_default_set()).collect()),
        ColumnChoice::List(list) => {
            for k in list {
                if !all.iter().any(|o| &o.key == k) {
                    let near =
                        crate::aircraft::values::closest(k, all.iter().map(|o| o.key.as_str()))
                            .map(|n| format!("; did you mean `{n}`?"))
                            .unwrap_or_default();
                    return Err(format!(
                        "unknown output column `{k}`{near} (`stabsweep analyze --help` lists them)"
                    ));
                }
            }
            keys(all.into_iter().filter(|o| list.contains(&o.key)).collect())
        }
    })
}

/// The columns of a study's results table, in order.
pub fn columns(study: &Study) -> Result<Vec<Column>, String> {
    let mut cols = vec![
        col(
            "case_id",
            DataType::UInt64,
            false,
            "-",
            "case number: mixed-radix index of the axis values, last axis fastest",
            "",
        ),
        col(
            "status",
            DataType::Utf8,
            false,
            "",
            "ok, no_trim (elevator, thrust or lift limit), unstable (a divergent mode), out_of_range (condition outside the models: altitude, Mach ≥ 0.9), error",
            "",
        ),
        col(
            "status_reason",
            DataType::Utf8,
            true,
            "",
            "why the status is not ok",
            "",
        ),
    ];
    // A partition axis lives in the folder names (`<axis>=<value>/`), as Hive, Spark, pyarrow,
    // polars and DuckDB expect, not inside the files.
    for (i, a) in study.axes.iter().enumerate() {
        if study.partition_by != Some(i) {
            cols.push(axis_column(a));
        }
    }
    let table = outputs();
    for key in selected_outputs_for(&study.columns, &study.analyses)? {
        let o = table
            .iter()
            .find(|o| o.key == key)
            .ok_or_else(|| format!("no output `{key}`"))?;
        match o.kind {
            OutputKind::Matrix(r, c) => {
                for i in 0..r {
                    for j in 0..c {
                        cols.push(col(
                            &format!("{key}_{i}_{j}"),
                            DataType::Float64,
                            true,
                            "SI",
                            &format!("{} [{i}][{j}]", o.description),
                            o.equation,
                        ));
                    }
                }
            }
            kind => {
                let dt = match kind {
                    OutputKind::Number => DataType::Float64,
                    OutputKind::Level => DataType::UInt8,
                    OutputKind::Bool => DataType::Boolean,
                    _ => DataType::Utf8,
                };
                cols.push(col(&key, dt, true, o.unit, &o.description, o.equation));
            }
        }
    }
    Ok(cols)
}

fn axis_column(a: &Axis) -> Column {
    let sp = crate::aircraft::spec(&a.path);
    let (unit, doc) = sp.map_or(("-", ""), |s| (s.unit, s.doc));
    let dt = match a.values.first() {
        Some(AxisValue::Word(_)) => DataType::Utf8,
        _ => DataType::Float64,
    };
    col(
        &a.column(),
        dt,
        false,
        unit,
        &format!("input axis `{}`: {doc}", a.path),
        "",
    )
}

fn col(name: &str, dt: DataType, nullable: bool, unit: &str, desc: &str, eq: &str) -> Column {
    Column {
        name: name.into(),
        data_type: dt,
        nullable,
        unit: unit.into(),
        description: desc.into(),
        equation: eq.into(),
    }
}

/// The Arrow schema with field metadata and the study's key-value metadata.
pub fn arrow_schema(cols: &[Column], metadata: HashMap<String, String>) -> Arc<Schema> {
    Arc::new(Schema::new_with_metadata(
        cols.iter().map(Column::field).collect::<Vec<_>>(),
        metadata,
    ))
}

/// `schemas/results.json`: the columns of a study (all outputs, no axes) as the single source of
/// truth for names, types, units and meanings.
pub fn results_schema_json() -> String {
    let study = Study {
        name: "schema".into(),
        description: String::new(),
        aircraft: String::new(),
        fixed: Vec::new(),
        axes: Vec::new(),
        columns: ColumnChoice::All,
        analyses: vec!["static".into(), "dynamics".into()],
        partition_by: None,
        chunk_size: 1,
        dims: Vec::new(),
    };
    let cols = columns(&study).unwrap_or_default();
    let default: Vec<String> = selected_outputs(&ColumnChoice::Default).unwrap_or_default();
    let entries: Vec<serde_json::Value> = cols
        .iter()
        .map(|c| {
            let base = c.name.rsplitn(3, '_').nth(2).unwrap_or("");
            let in_default = default.contains(&c.name)
                || ["case_id", "status", "status_reason"].contains(&c.name.as_str())
                || (default.contains(&base.to_string()));
            serde_json::json!({
                "name": c.name,
                "arrow_type": format!("{:?}", c.data_type),
                "nullable": c.nullable,
                "unit": c.unit,
                "description": c.description,
                "equation": c.equation,
                "default_set": in_default,
            })
        })
        .collect();
    let doc = serde_json::json!({
        "schema_version": SCHEMA_VERSION,
        "table": "results",
        "lateral_convention": "half_span: Cl = L/(q S s), Cn = N/(q S s), s = b/2; rates p s/V, r s/V",
        "longitudinal_convention": "S, MAC; pitch rate q lµ/V",
        "axis_columns": "one Float64 (or Utf8 for choice inputs) column per study axis, named by its path with '.' replaced by '_'",
        "columns": entries,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"
}

// ------------------------------------------------------------------------------------------
// Row collection
// ------------------------------------------------------------------------------------------

/// A builder of one input-axis column.
enum AxisBuilder {
    F64(Float64Builder),
    Str(StringBuilder),
}

/// Where column `i` of the batch comes from.
#[derive(Clone, Copy)]
enum Slot {
    CaseId,
    Status,
    Reason,
    Axis(usize),
    Num(usize),
    Level(usize),
    Bool(usize),
    Text(usize),
}

/// A number column's tile gather (a matrix element is one).
type NumberOf = &'static Gather<Analysis>;

/// How a text output column is read: its text, or the reason its text is made from.
enum TextOf {
    Word(&'static (dyn Fn(&Analysis) -> &'static str + Send + Sync)),
    List(&'static (dyn Fn(&Analysis, &mut dyn FnMut(&str)) + Send + Sync)),
    Reason(
        &'static (
                     dyn for<'a> Fn(&'a Analysis) -> Option<&'a crate::handling::Reason>
                         + Send
                         + Sync
                 ),
    ),
}

/// Collects rows of a chunk into Arrow arrays: the fixed columns, the axis values, and every
/// output column through the reader declared with it ([`crate::outputs`]).
///
/// The numbers are gathered a tile of records at a time ([`RecordTile`]): a row with every
/// column stores some 240 numbers into 240 builders, scattered over 240 buffers; filling each
/// column with one call over the tile's records does the same with a fraction of the
/// instructions, and the tile stays in L2.
///
/// The text columns (status, reason and the text outputs) are collected dictionary-coded
/// ([`TextColumn`]), so the batches' schema has `Dictionary(UInt32, Utf8)` where the table's
/// has `Utf8`; the part writer takes either ([`super::part_writer::PartWriter::write`]).
pub struct Rows {
    /// The batches' schema: the table's, with the collected text columns' type.
    schema: Arc<Schema>,
    case_id: UInt64Builder,
    status: TextColumn,
    reason: TextColumn,
    /// (study axis index, builder) of every stored axis (the partition axis is not stored).
    axes: Vec<(usize, AxisBuilder)>,
    /// Number columns: gathered from `tile` every [`RecordTile::ROWS`] rows.
    nums: Vec<(NumberOf, Vec<f64>, NullBufferBuilder)>,
    tile: RecordTile,
    levels: Vec<(
        &'static (dyn Fn(&Analysis) -> Option<u8> + Send + Sync),
        UInt8Builder,
    )>,
    bools: Vec<(
        &'static (dyn Fn(&Analysis) -> bool + Send + Sync),
        BooleanBuilder,
    )>,
    texts: Vec<(TextOf, TextColumn)>,
    /// The level reasons' texts, remembered by what decides them.
    reason_texts: crate::memo::ReasonTexts,
    slots: Vec<Slot>,
    /// Rows per batch: the builders are made again at this capacity after each batch.
    capacity: usize,
}

use super::texts::TextColumn;
use super::tile::RecordTile;
use crate::outputs::Gather;
use arrow_buffer::NullBufferBuilder;

/// The reader of the output column `name` (matrices by element, `<key>_<i>_<j>`).
fn reader(name: &str) -> Option<Reader> {
    for c in analysis_columns() {
        let key = c.output.key.as_str();
        if let Read::Matrix { cols, gathers, .. } = &c.read {
            let Some(rest) = name.strip_prefix(key).and_then(|r| r.strip_prefix('_')) else {
                continue;
            };
            let (i, j) = rest.split_once('_')?;
            let (i, j): (usize, usize) = (i.parse().ok()?, j.parse().ok()?);
            if j < *cols {
                return gathers.get(i * cols + j).map(Reader::Number);
            }
            return None;
        }
        if key != name {
            continue;
        }
        return Some(match &c.read {
            Read::Number { gather, .. } => Reader::Number(gather),
            Read::Level(f) => Reader::Level(f.as_ref()),
            Read::Bool(f) => Reader::Bool(f.as_ref()),
            Read::Word(f) => Reader::Text(TextOf::Word(f.as_ref())),
            Read::List(f) => Reader::Text(TextOf::List(f.as_ref())),
            Read::Reason(f) => Reader::Text(TextOf::Reason(f.as_ref())),
            Read::Matrix { .. } => return None,
        });
    }
    None
}

/// A column's reader as the collector uses it.
enum Reader {
    Number(NumberOf),
    Level(&'static (dyn Fn(&Analysis) -> Option<u8> + Send + Sync)),
    Bool(&'static (dyn Fn(&Analysis) -> bool + Send + Sync)),
    Text(TextOf),
}

impl Rows {
    /// `cols` as made by [`columns`]: three leading columns, the stored axes (`n_axes` study
    /// axes of which `skip_axis`, the partition axis, is not stored), then output columns.
    /// Fails only for an output column without a reader (a layout bug).
    pub fn new(
        cols: &[Column],
        schema: Arc<Schema>,
        n_axes: usize,
        skip_axis: Option<usize>,
        capacity: usize,
    ) -> Result<Rows, String> {
        let mut rows = Rows {
            schema,
            case_id: UInt64Builder::with_capacity(capacity),
            status: TextColumn::new(capacity),
            reason: TextColumn::new(capacity),
            axes: Vec::new(),
            nums: Vec::new(),
            tile: RecordTile::new(),
            levels: Vec::new(),
            bools: Vec::new(),
            texts: Vec::new(),
            reason_texts: crate::memo::ReasonTexts::new(),
            slots: vec![Slot::CaseId, Slot::Status, Slot::Reason],
            capacity,
        };
        let stored_axes = (0..n_axes).filter(|i| Some(*i) != skip_axis);
        for (axis, c) in stored_axes.zip(cols.iter().skip(3)) {
            let b = match c.data_type {
                DataType::Utf8 => AxisBuilder::Str(StringBuilder::with_capacity(capacity, 0)),
                _ => AxisBuilder::F64(Float64Builder::with_capacity(capacity)),
            };
            rows.slots.push(Slot::Axis(rows.axes.len()));
            rows.axes.push((axis, b));
        }
        for c in cols.iter().skip(3 + rows.axes.len()) {
            let r = reader(&c.name)
                .ok_or_else(|| format!("no reader for output column `{}`", c.name))?;
            let slot = match (r, &c.data_type) {
                (Reader::Number(g), DataType::Float64) => {
                    rows.nums.push((
                        g,
                        Vec::with_capacity(capacity),
                        NullBufferBuilder::new(capacity),
                    ));
                    Slot::Num(rows.nums.len() - 1)
                }
                (Reader::Level(f), DataType::UInt8) => {
                    rows.levels.push((f, UInt8Builder::with_capacity(capacity)));
                    Slot::Level(rows.levels.len() - 1)
                }
                (Reader::Bool(f), DataType::Boolean) => {
                    rows.bools
                        .push((f, BooleanBuilder::with_capacity(capacity)));
                    Slot::Bool(rows.bools.len() - 1)
                }
                (Reader::Text(f), DataType::Utf8) => {
                    rows.texts.push((f, TextColumn::new(capacity)));
                    Slot::Text(rows.texts.len() - 1)
                }
                (_, dt) => {
                    return Err(format!(
                        "output column `{}`: its reader does not give {dt}",
                        c.name
                    ));
                }
            };
            rows.slots.push(slot);
        }
        // The batches' schema: the text columns as they are collected.
        let fields = rows.schema.fields().iter().zip(&rows.slots);
        let fields: Vec<Field> = fields
            .map(|(field, slot)| match slot {
                Slot::Status | Slot::Reason | Slot::Text(_) => field
                    .as_ref()
                    .clone()
                    .with_data_type(super::texts::collected_type()),
                _ => field.as_ref().clone(),
            })
            .collect();
        rows.schema = Arc::new(Schema::new_with_metadata(
            fields,
            rows.schema.metadata().clone(),
        ));
        Ok(rows)
    }

    /// Appends one case. `analysis` is `None` for a case whose analysis failed (outputs null).
    pub fn push(
        &mut self,
        case_id: u64,
        status: &'static str,
        reason: Option<&str>,
        axes: &[&AxisValue],
        analysis: Option<&Analysis>,
    ) {
        let full = self.tile.push(analysis);
        self.append(case_id, status, reason, axes, full);
    }

    /// The record of the next row, for the case's analysis to write into (it holds a stale
    /// record); the row is then added by [`Rows::push_record`].
    pub fn record(&mut self) -> &mut Analysis {
        self.tile.next_record()
    }

    /// As [`Rows::push`], the case's results those written through [`Rows::record`] when
    /// `ok` (else its outputs are null).
    pub fn push_record(
        &mut self,
        case_id: u64,
        status: &'static str,
        reason: Option<&str>,
        axes: &[&AxisValue],
        ok: bool,
    ) {
        let full = self.tile.add(ok);
        self.append(case_id, status, reason, axes, full);
    }

    /// The columns of the row just added to the tile other than the numbers; then, when the
    /// tile is `full`, the numbers of its rows.
    fn append(
        &mut self,
        case_id: u64,
        status: &'static str,
        reason: Option<&str>,
        axes: &[&AxisValue],
        full: bool,
    ) {
        self.case_id.append_value(case_id);
        self.status.push_static(status);
        match reason {
            Some(reason) => self.reason.push_str(reason),
            None => self.reason.push_null(),
        }
        for (axis, b) in &mut self.axes {
            match (b, axes.get(*axis)) {
                (AxisBuilder::F64(b), Some(AxisValue::Number(x))) => b.append_value(*x),
                (AxisBuilder::Str(b), Some(AxisValue::Word(w))) => b.append_value(w),
                (AxisBuilder::F64(b), _) => b.append_null(),
                (AxisBuilder::Str(b), _) => b.append_null(),
            }
        }
        match self.tile.last() {
            Some(a) => {
                for (f, b) in &mut self.levels {
                    b.append_option(f(a));
                }
                for (f, b) in &mut self.bools {
                    b.append_value(f(a));
                }
                let reason_texts = &mut self.reason_texts;
                for (f, b) in &mut self.texts {
                    match f {
                        TextOf::Word(f) => b.push_static(f(a)),
                        TextOf::List(f) => b.push_with(|s| {
                            let mut first = true;
                            f(a, &mut |item| {
                                if !first {
                                    s.push_str("; ");
                                }
                                first = false;
                                s.push_str(item);
                            })
                        }),
                        TextOf::Reason(f) => match f(a) {
                            Some(r) => match r.text_key() {
                                Some(key) => b.push_keyed(key, |s| reason_texts.keyed(r, key, s)),
                                None => b.push_with(|s| r.put(s)),
                            },
                            None => b.push_static(crate::dynamic_analysis::NOT_RATED),
                        },
                    }
                }
            }
            None => {
                for (_, b) in &mut self.levels {
                    b.append_null();
                }
                for (_, b) in &mut self.bools {
                    b.append_null();
                }
                for (_, b) in &mut self.texts {
                    b.push_null();
                }
            }
        }
        if full {
            self.gather();
        }
    }

    /// Moves the tile's numbers into their columns.
    fn gather(&mut self) {
        for (gather, values, nulls) in &mut self.nums {
            self.tile.gather(gather, values, nulls);
        }
        self.tile.clear();
    }

    pub fn len(&self) -> usize {
        self.case_id.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Finishes the collected rows into a record batch. Each builder is replaced by a new one
    /// of the batch's capacity: a finished arrow builder starts again from nothing and grew by
    /// doubling, copying every column about ten times a batch.
    pub fn finish(&mut self) -> Result<RecordBatch, arrow_schema::ArrowError> {
        self.gather();
        let n = self.capacity;
        fn renew<B>(b: &mut B, fresh: B) -> B {
            std::mem::replace(b, fresh)
        }
        let arrays = self
            .slots
            .iter()
            .map(|slot| -> Result<ArrayRef, arrow_schema::ArrowError> {
                Ok(match *slot {
                    Slot::CaseId => {
                        Arc::new(renew(&mut self.case_id, UInt64Builder::with_capacity(n)).finish())
                    }
                    Slot::Status => Arc::new(self.status.finish(n)?),
                    Slot::Reason => Arc::new(self.reason.finish(n)?),
                    Slot::Axis(k) => match &mut self.axes[k].1 {
                        AxisBuilder::F64(b) => {
                            Arc::new(renew(b, Float64Builder::with_capacity(n)).finish())
                        }
                        AxisBuilder::Str(b) => {
                            Arc::new(renew(b, StringBuilder::with_capacity(n, 0)).finish())
                        }
                    },
                    Slot::Num(k) => {
                        let (_, values, nulls) = &mut self.nums[k];
                        let values = std::mem::replace(values, Vec::with_capacity(n));
                        let nulls = std::mem::replace(nulls, NullBufferBuilder::new(n)).finish();
                        Arc::new(Float64Array::new(values.into(), nulls))
                    }
                    Slot::Level(k) => Arc::new(
                        renew(&mut self.levels[k].1, UInt8Builder::with_capacity(n)).finish(),
                    ),
                    Slot::Bool(k) => Arc::new(
                        renew(&mut self.bools[k].1, BooleanBuilder::with_capacity(n)).finish(),
                    ),
                    Slot::Text(k) => Arc::new(self.texts[k].1.finish(n)?),
                })
            })
            .collect::<Result<Vec<ArrayRef>, _>>()?;
        RecordBatch::try_new(self.schema.clone(), arrays)
    }
}
