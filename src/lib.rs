//! # ahcsim
//!
//! A multibody simulator of a marine winch launch-and-recovery system (LARS) with
//! active heave compensation (AHC), after Xie et al., "Dynamic Analysis of Active
//! Heave Compensation System for Marine Winch under the Impact of Irregular Waves",
//! J. Mar. Sci. Eng. 2023, 11, 240.
//!
//! Data flows one way (docs/architecture.md): a [`Scene`] (validated data,
//! [`input`]) is lowered to plain specs ([`model::lower`], the one place the
//! physics is built from the scene), the specs build the rapier world ([`rig`]),
//! a [`model::sim::Simulation`] steps it through a rope solver
//! ([`solver::RopeSolver`]), and observers ([`observe::Observer`]) take the
//! series, the events and the recording. Below [`input`], nothing reads a
//! [`Scene`]: [`env`](mod@env) (sea, ship), [`rope`], [`control`] (AHC), [`contact`] (groove,
//! contact law, escape), [`rig`] and [`solver`] take plain parameters.
//! Equations are named after the paper's numbers.

#![warn(missing_docs)]

pub mod app;
pub mod contact;
pub mod control;
pub mod env;
pub mod error;
pub mod input;
pub(crate) mod math;
pub mod model;
pub mod observe;
pub mod rig;
pub mod rope;
pub mod solver;
pub mod study;
pub(crate) mod text;

pub use error::{Error, InputError, InputErrors, Result};
pub use input::Scene;
