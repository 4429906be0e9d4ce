//! What touches what: the sheave's groove geometry, the contact law (Eq 13–15),
//! the groove narrow phase, rapier's contact readout and the escape criterion.
//! A new contact law goes here (`law.rs` beside Eq 13's); the solver terms that
//! use a law are in [`crate::solver::chain`].

pub mod escape;
pub mod geometry;
pub mod groove;
pub mod law;
pub mod report;

pub use escape::{EscapeState, escaped, groove_coordinates};
pub use geometry::SheaveGeometry;
pub use groove::{GrooveProfile, Touch};
pub use law::{ImpactLaw, SHEAVE_STEEL, hertz_stiffness};
pub use report::{
    ContactReport, ROPE_COLLIDER, WRAP_LEG_OFFSET, arc_span, contact_report, deflection_wrap,
};
