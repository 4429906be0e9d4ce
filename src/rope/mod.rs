//! The wire rope: its properties (Eq 12's stiffness, weight in water) and the plan
//! of its segments.

pub mod plan;
pub mod props;

pub use props::{AxialDamping, RopeProps};
