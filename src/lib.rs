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

pub mod analytic;
pub mod app;
pub mod bushing;
pub mod contact;
pub mod control;
pub mod drum;
pub mod error;
pub mod flexible;
pub mod hydro;
pub mod impact;
pub mod output;
pub mod plot;
pub mod preflight;
pub mod record;
pub mod rig;
pub mod rope;
pub mod rope_plan;
pub mod scene;
pub mod sea;
pub mod sheave;
pub mod sheave_rig;
pub mod source;
pub mod study;
pub mod summary;
pub mod sweep;
pub mod vessel;

pub use error::{Error, InputError, InputErrors, Result};
pub use scene::Scene;
