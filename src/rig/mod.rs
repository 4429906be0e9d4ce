//! The rapier world and what is built in it: the line (segments, bushings, load),
//! the rope over the sheave with its wheel and drum, and the winch drum as a body.
//! A second sheave or a multi-layer drum is built here (`sheave/`, `drum.rs`);
//! how the bodies are stepped is [`crate::solver`]'s.

pub mod body;
pub mod bushing;
pub mod drum;
pub mod line;
pub mod sheave;

pub use body::{BodyMotion, axle_angle_rad, axle_speed_rad_s, body_motion, q0, substep_s};
pub use bushing::{
    GenAlphaSpec, JointAxial, LineSolver, RopeJoint, joint_axial, joint_solver_tension, make_joint,
    make_joint_from,
};
pub use drum::WinchDrum;
pub use line::{Rig, Segment};
pub use sheave::{SheaveRope, SheaveRopeSpec};
