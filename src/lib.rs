//! # stabsweep — aircraft stability and control for preliminary design
//!
//! Pipeline: an aircraft file ([`aircraft`]) is read and validated against one parameter
//! registry; [`analysis::analyze`] evaluates one flight condition with the pure [`physics`]
//! modules; the CLI ([`cli`]) prints the report or JSON.
//!
//! Module map:
//! - [`physics::atmosphere`] — ISA 1976.
//! - [`physics::longitudinal`] — lecture 3.1: lift, Cmα, neutral and manoeuvre points, trim,
//!   free elevator, stick forces, trim tab and stabilizer.
//! - [`physics::tail_sizing`] — lecture 3.1.4: stability and controllability limits.
//! - [`physics::lateral`] — lecture 3.2: lateral derivatives by component and equilibria.
//! - [`conventions`] — half-span / span and q·lµ/V / q·c/2V conversions.
//! - [`outputs`] — names, units and meanings of every result.
//!
//! References: **[FM2]** U. Klingauf, *Flight Mechanics II – Flight Dynamics*, TU Darmstadt,
//! English edition 2022 (equation numbers as cited). **[HQ]** MIL-F-8785C, *Flying Qualities
//! of Piloted Airplanes*, 1980.

// Units are written in brackets, as engineers write them ([m], [N s/m]); they are not links.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

pub mod aircraft;
pub mod analysis;
pub mod cli;
pub mod conventions;
pub mod dynamic_analysis;
pub mod error;
pub mod handling;
pub mod memo;
pub mod outputs;
pub mod parquet_footer;
pub mod physics;
pub mod plot;
pub mod report;
pub mod sim;
pub mod study;
pub mod summary;

pub use error::{Error, Result};
