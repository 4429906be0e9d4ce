//! The sheave-escape criterion: where a rope point is relative to the groove, and
//! when it has left it.

use rapier3d_f64::prelude::*;

use super::geometry::SheaveGeometry;

/// A rope point leaving the groove.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeState {
    /// Segment index.
    pub segment: usize,
    /// Lateral offset from the groove mid-plane.
    pub lateral_m: f64,
}

/// Position of a rope point relative to a sheave: lateral offset from the groove
/// mid-plane (along the axle, m) and radial distance from the axle (m).
pub fn groove_coordinates(sheave_pose: &Pose, p: Vector) -> (f64, f64) {
    let local = sheave_pose.inverse_transform_point(p);
    let radial = (local.x * local.x + local.z * local.z).sqrt();
    (local.y, radial)
}

/// The sheave-escape criterion: a rope centre within the flange radius plus one
/// rope diameter of the axle (on the wheel, or just off it) lies farther from the
/// groove mid-plane than the flange lip.
pub fn escaped(g: &SheaveGeometry, lateral_m: f64, radial_m: f64) -> bool {
    g.near_wheel(radial_m) && lateral_m.abs() > g.lip_offset_m()
}
