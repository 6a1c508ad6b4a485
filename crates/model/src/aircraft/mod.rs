//! Aircraft definition files (`studies/aircraft/*.toml`): the data model, the parameter
//! registry and the reader with its validation.

pub mod model;
pub mod setter;
pub mod spec;
pub mod values;

pub use model::*;
pub use values::{Values, load_aircraft};

/// The shipped A300 (`studies/aircraft/a300.toml`) with `overrides` (`--set` paths), for the
/// crate's tests.
#[cfg(test)]
pub(crate) fn a300_with(overrides: &[String]) -> Aircraft {
    load_aircraft(
        include_str!("../../../../studies/aircraft/a300.toml"),
        "a300.toml",
        overrides,
    )
    .unwrap()
}
