//! # stabsweep-model — the physics of stabsweep
//!
//! Pure computation: an aircraft file's text is read and validated against one parameter
//! registry ([`aircraft`]); [`analysis::analyze`] evaluates one flight condition with the
//! [`physics`] modules; [`dynamic_analysis`] adds the poles of the linearised motion and
//! [`handling`] their MIL-F-8785C levels; [`sim`] is the nonlinear six-degree-of-freedom
//! model with its trim and integrators. Nothing here writes a file or knows a table format:
//! the study runner, the Parquet sink, the summaries, the pictures and the command line are
//! the application crate `stabsweep`, which depends on this one.
//!
//! Module map:
//! - [`physics::atmosphere`] — ISA 1976.
//! - [`physics::longitudinal`] — lecture 3.1: lift, Cmα, neutral and manoeuvre points, trim,
//!   free elevator, stick forces, trim tab and stabilizer.
//! - [`physics::tail_sizing`] — lecture 3.1.4: stability and controllability limits.
//! - [`physics::lateral`] — lecture 3.2: lateral derivatives by component and equilibria.
//! - [`physics::swept_wing`] — sweep, compressibility and drag-rise terms of the planform.
//! - [`physics::dynamics`], [`physics::eigen`], [`physics::modes`] — lecture chapter 4: the
//!   linear state matrices, their eigenvalues and the named modes.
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
pub mod conventions;
pub mod dynamic_analysis;
pub mod error;
pub mod handling;
pub mod memo;
pub mod outputs;
pub mod physics;
pub mod sim;

pub use error::{Error, Result};
