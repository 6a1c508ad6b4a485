//! The application's errors. Input problems are collected (all of them, not only the first)
//! and each names the file, the line, the key and what is allowed (exit code 2); every other
//! error keeps its source and says what it was doing (exit code 1). Physics failures of one
//! case are data (a status in a result), not errors.

pub use stabsweep_model::error::InputIssue;

/// The application's error.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// One or more problems in an input file, an option or an override; nothing was computed.
    #[error("{}", stabsweep_model::error::issues_text(.0))]
    Input(Vec<InputIssue>),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    /// The study cannot be run or summarised as asked (its columns, its size against the
    /// memory, a summary that needs an axis the study lacks).
    #[error("{0}")]
    Study(String),
    /// The output folder refuses what was asked of it, or does not hold what it should (a
    /// complete result without `--force`, another study's results, chunks missing).
    #[error("{0}")]
    Folder(String),
    /// A record of the output folder (`_study.json`, `_chunks/`, `manifest.json`) could not be
    /// read or written as JSON.
    #[error("{path}: {source}")]
    Record {
        path: String,
        source: serde_json::Error,
    },
    /// Writing or reading a Parquet file.
    #[error("{context}: {source}")]
    Parquet {
        context: String,
        source: parquet::errors::ParquetError,
    },
    /// Building an Arrow record batch.
    #[error("{context}: {source}")]
    Arrow {
        context: String,
        source: arrow_schema::ArrowError,
    },
    /// A summary's table computation.
    #[error("summaries: {0}")]
    Polars(#[from] polars::error::PolarsError),
    /// Drawing a picture.
    #[error("{path}: {message}")]
    Picture { path: String, message: String },
    /// One analysis that a command needs (not a case of a study) failed.
    #[error("{0}")]
    Analysis(#[from] stabsweep_model::analysis::Failure),
    /// The workers' thread pool could not be started.
    #[error("thread pool: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// The run was interrupted (Ctrl-C) before it finished.
    #[error("interrupted")]
    Interrupted,
}

impl From<stabsweep_model::Error> for Error {
    fn from(e: stabsweep_model::Error) -> Error {
        match e {
            stabsweep_model::Error::Input(issues) => Error::Input(issues),
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
