//! # ahcsim
//!
//! A multibody simulator of a marine winch launch-and-recovery system (LARS) with
//! active heave compensation (AHC), after Xie et al., "Dynamic Analysis of Active
//! Heave Compensation System for Marine Winch under the Impact of Irregular Waves",
//! J. Mar. Sci. Eng. 2023, 11, 240.
//!
//! Data flows one way: a [`scene::Scene`] (plain, validated data) → the ship motion
//! ([`sea`] → [`vessel`]) → a dynamic model ([`analytic`] for the paper's rigid
//! rope; [`rig`] + [`flexible`] for the rapier multibody rope with [`rope`],
//! [`hydro`] and [`control`]) → observers ([`output`]). Equations are named after
//! the paper's numbers.

pub mod app;
pub mod contact;
pub mod control;
pub mod env;
pub mod error;
pub mod input;
pub mod math;
pub mod model;
pub mod observe;
pub mod rig;
pub mod rope;
pub mod solver;
pub mod study;
pub mod text;

pub use error::{Error, InputError, InputErrors, Result};
pub use input::Scene;
