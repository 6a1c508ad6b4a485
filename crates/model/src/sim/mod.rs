//! Nonlinear six-degree-of-freedom simulation (lecture chapter 2): the 12-state model
//! ẋ = f(x, u) of Eqs. (2.15)–(2.18) ([`model`]), its trim f(x0, u0) = 0 (Eq. 4.4, [`trim`]),
//! numerical linearisation A = ∂f/∂x, B = ∂f/∂u (Eq. 4.7, [`linearize`]) checked against the
//! analytical models (4.12), (4.50), and time integration with control inputs
//! ([`integrate`]); the decoupled longitudinal (2.33) and lateral (2.38) forms as checks of
//! the full model ([`decoupled`]). Pure physics; the Parquet output of `stabsweep simulate`
//! is in the application crate (`stabsweep::sim::output`).

pub mod decoupled;
pub mod integrate;
pub mod linearize;
pub mod model;
pub mod trim;
