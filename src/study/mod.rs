//! Studies: parameter grids over an aircraft, run in parallel into Parquet tables.

pub mod columns;
pub mod fields;
pub mod finalize;
pub mod folder;
pub mod part_writer;
pub mod runner;
pub mod spec;
pub mod texts;

pub use spec::Study;
