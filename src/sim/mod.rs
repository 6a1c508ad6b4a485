//! Simulation: the nonlinear model, its trim and integrators are in the model crate
//! ([`stabsweep_model::sim`], re-exported here); this crate adds the Parquet and picture
//! output of `stabsweep simulate` ([`output`]).

pub use stabsweep_model::sim::*;

pub mod output;
