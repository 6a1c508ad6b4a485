//! The time history of `stabsweep simulate` as one Parquet file: a Float64 column per time,
//! state, control and derived quantity, each with `unit` and `description` field metadata,
//! and the run's settings as key-value file metadata. The only I/O of [`crate::sim`].

use super::integrate::History;
use super::model::{DERIVED_INFO, INPUT_INFO, Model, STATE_INFO};
use crate::error::{Error, Result};
use crate::parquet_footer::{FooterSink, close_arrow_writer};
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// (name, unit, description) of every column, in file order.
pub fn columns() -> Vec<(&'static str, &'static str, &'static str)> {
    let mut c = vec![("time", "s", "time since the start of the run")];
    c.extend(STATE_INFO);
    c.extend(INPUT_INFO);
    c.extend(DERIVED_INFO);
    c
}

/// Writes `hist` to `path` (through a temporary file renamed when complete).
pub fn write_parquet(
    path: &Path,
    model: &Model,
    hist: &History,
    metadata: &[(String, String)],
) -> Result<()> {
    let io = |source: std::io::Error| Error::Io {
        path: path.display().to_string(),
        source,
    };
    let pq = |e: parquet::errors::ParquetError| Error::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    };
    let cols = columns();
    let fields: Vec<Field> = cols
        .iter()
        .map(|(name, unit, desc)| {
            let meta: HashMap<String, String> = [
                ("unit".to_string(), unit.to_string()),
                ("description".to_string(), desc.to_string()),
            ]
            .into_iter()
            .collect();
            Field::new(*name, DataType::Float64, false).with_metadata(meta)
        })
        .collect();
    let schema = Arc::new(Schema::new(fields));
    let n = hist.t.len();
    let mut data: Vec<Vec<f64>> = vec![Vec::with_capacity(n); cols.len()];
    for i in 0..n {
        let (x, u) = (&hist.x[i], &hist.u[i]);
        let d = model.derived(x, u).values();
        let row = std::iter::once(hist.t[i])
            .chain(x.iter().copied())
            .chain(u.iter().copied())
            .chain(d);
        for (c, v) in data.iter_mut().zip(row) {
            c.push(v);
        }
    }
    let arrays: Vec<ArrayRef> = data
        .into_iter()
        .map(|c| Arc::new(Float64Array::from(c)) as ArrayRef)
        .collect();
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|source| Error::Arrow {
        context: "simulation history".into(),
        source,
    })?;
    let kv = metadata
        .iter()
        .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
        .collect();
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::try_new(1).unwrap_or_default()))
        .set_key_value_metadata(Some(kv))
        .build();
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let tmp = path.with_extension("parquet.tmp");
    let file = std::fs::File::create(&tmp).map_err(io)?;
    let mut w = ArrowWriter::try_new(FooterSink::new(file), schema, Some(props)).map_err(pq)?;
    w.write(&batch).map_err(pq)?;
    close_arrow_writer(w).map_err(pq)?;
    std::fs::rename(&tmp, path).map_err(io)?;
    Ok(())
}

/// Pictures of the response: `longitudinal.<ext>` (V, α, Θ, γ, q, nz, η, δT) and
/// `lateral.<ext>` (β, Φ, p, r, ξ, ζ) over time, in `dir`. Returns the paths written.
pub fn pictures(
    dir: &Path,
    model: &Model,
    hist: &History,
    title: &str,
    format: crate::plot::Format,
) -> Result<Vec<std::path::PathBuf>> {
    use super::model::{DELTA_T, ETA, P, PHI, Q, R, THETA, XI, ZETA};
    use crate::plot::{Panel, Trace};
    let derived: Vec<[f64; 6]> = hist
        .x
        .iter()
        .zip(&hist.u)
        .map(|(x, u)| model.derived(x, u).values())
        .collect();
    let deg = 180.0 / std::f64::consts::PI;
    let trace = |label: &str, f: &dyn Fn(usize) -> f64| Trace {
        label: label.into(),
        points: (0..hist.t.len()).map(|i| (hist.t[i], f(i))).collect(),
    };
    let panel = |y_label: &str, traces: Vec<Trace>| Panel {
        y_label: y_label.into(),
        traces,
    };
    let longitudinal = vec![
        panel("airspeed V [m/s]", vec![trace("V", &|i| derived[i][0])]),
        panel(
            "angle [deg]",
            vec![
                trace("α", &|i| derived[i][1] * deg),
                trace("Θ", &|i| hist.x[i][THETA] * deg),
                trace("γ", &|i| derived[i][3] * deg),
            ],
        ),
        panel(
            "q [deg/s], nz [-]",
            vec![
                trace("q", &|i| hist.x[i][Q] * deg),
                trace("nz", &|i| derived[i][4]),
            ],
        ),
        panel(
            "η [deg], δT [%]",
            vec![
                trace("η", &|i| hist.u[i][ETA] * deg),
                trace("δT", &|i| hist.u[i][DELTA_T] * 100.0),
            ],
        ),
    ];
    let lateral = vec![
        panel(
            "angle [deg]",
            vec![
                trace("β", &|i| derived[i][2] * deg),
                trace("Φ", &|i| hist.x[i][PHI] * deg),
            ],
        ),
        panel(
            "rate [deg/s]",
            vec![
                trace("p", &|i| hist.x[i][P] * deg),
                trace("r", &|i| hist.x[i][R] * deg),
            ],
        ),
        panel(
            "control [deg]",
            vec![
                trace("ξ", &|i| hist.u[i][XI] * deg),
                trace("ζ", &|i| hist.u[i][ZETA] * deg),
            ],
        ),
    ];
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut written = Vec::new();
    for (name, what, panels) in [
        ("longitudinal", "Longitudinal response", longitudinal),
        ("lateral", "Lateral response", lateral),
    ] {
        let path = dir.join(format!("{name}.{}", format.ext()));
        crate::plot::time_histories(&path, format, &format!("{what} — {title}"), &panels).map_err(
            |message| Error::Picture {
                path: path.display().to_string(),
                message,
            },
        )?;
        written.push(path);
    }
    Ok(written)
}
