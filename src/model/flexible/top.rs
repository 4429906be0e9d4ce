//! Where the top of the rope is driven from: the ship's point B, a bare line's
//! sinusoid or record, or nothing.

use std::sync::Arc;

use crate::env::sea::MotionRecord;
use crate::env::vessel::{MotionStepper, ShipMotion, ShipState};

/// Where the top of the rope is driven from.
pub(super) enum TopDrive {
    Ship {
        motion: Arc<ShipMotion>,
        b_local: nalgebra::Vector3<f64>,
        stepper: MotionStepper,
    },
    Sinusoid {
        amplitude: f64,
        /// Across the line (world x).
        lateral: f64,
        omega: f64,
        ramp: f64,
    },
    Record(MotionRecord),
    Still,
}

/// One state of the driven point: position, velocity (inertial frame), and the
/// ship's state (for a bare line: its top's heave as the ship's).
pub(super) struct TopState {
    pub(super) p: [f64; 3],
    pub(super) v: [f64; 3],
    pub(super) ship: ShipState,
}

/// A ship state that only heaves.
fn heaving(z: f64, zd: f64) -> ShipState {
    ShipState {
        heave: [z, zd, 0.0],
        ..ShipState::default()
    }
}

impl TopDrive {
    pub(super) fn at(&mut self, t: f64, top_z: f64) -> TopState {
        match self {
            TopDrive::Ship {
                motion,
                b_local,
                stepper,
            } => {
                let st = motion.state_stepped(stepper, t);
                let k = st.point(b_local);
                TopState {
                    p: [k.p.x, k.p.y, k.p.z],
                    v: [k.v.x, k.v.y, k.v.z],
                    ship: st,
                }
            }
            &mut TopDrive::Sinusoid {
                amplitude,
                lateral,
                omega,
                ramp,
            } => {
                // Amplitude ramp g(t) = 3u² − 2u³, u = t/ramp: z = A·g·sin ωt.
                let (g, gd) = if ramp > 0.0 && t < ramp {
                    let u = t / ramp;
                    (
                        3.0 * u * u - 2.0 * u * u * u,
                        (6.0 * u - 6.0 * u * u) / ramp,
                    )
                } else {
                    (1.0, 0.0)
                };
                let (s, c) = (omega * t).sin_cos();
                let z = amplitude * g * s;
                let zd = amplitude * (gd * s + g * omega * c);
                let (x, xd) = (lateral * g * s, lateral * (gd * s + g * omega * c));
                TopState {
                    p: [x, 0.0, top_z + z],
                    v: [xd, 0.0, zd],
                    ship: heaving(z, zd),
                }
            }
            TopDrive::Record(r) => {
                let [z, zd, _] = r.heave.eval(t);
                TopState {
                    p: [0.0, 0.0, top_z + z],
                    v: [0.0, 0.0, zd],
                    ship: heaving(z, zd),
                }
            }
            TopDrive::Still => TopState {
                p: [0.0, 0.0, top_z],
                v: [0.0; 3],
                ship: ShipState::default(),
            },
        }
    }

    /// Wave elevation for the outputs (a bare line's record: its heave).
    pub(super) fn wave(&self, t: f64) -> f64 {
        match self {
            TopDrive::Ship {
                motion, stepper, ..
            } => motion.wave_elevation_stepped(stepper, t),
            TopDrive::Record(r) => r.heave.eval(t)[0],
            TopDrive::Sinusoid { .. } | TopDrive::Still => 0.0,
        }
    }
}
