//! Puts the rope over the sheave into the implicit solve: its contacts with the
//! wheel and the drum, and the drum's drive, as terms of the chain.

use rapier3d_f64::prelude::*;

use super::{DirectChain, SpinDrive, Term, WheelContact};
use crate::contact::GrooveProfile;
use crate::rig::sheave::SheaveRope;

impl SheaveRope {
    /// The rope-on-wheel contact of the direct solve `chain` (which holds this
    /// rope), when the rig was built for it.
    fn direct_wheel(&self, chain: &DirectChain) -> Option<WheelContact> {
        if !self.implicit {
            return None;
        }
        let law = self.law;
        let candidates = self.candidates(chain);
        Some(WheelContact::new(
            self.wheel,
            self.mount,
            self.wheel_joint.is_some(),
            self.geometry.inertia_kg_m2(),
            GrooveProfile::new(&self.geometry),
            self.geometry.rope_radius_m,
            law,
            candidates,
            self.segment_length_m,
        ))
    }

    /// Puts the rope's contacts with the wheel and the drum, and the drum's drive,
    /// into the direct solve `chain` that holds the rope.
    pub fn attach_direct(&self, chain: &mut DirectChain) {
        if let Some(w) = self.direct_wheel(chain) {
            chain.add(Term::Sheave(w));
        }
        if let Some(w) = self.direct_barrel(chain) {
            chain.add(Term::Barrel(w));
        }
        if let Some(d) = self.direct_drive() {
            chain.add(Term::Drive(d));
        }
    }

    /// The rope's contact with the drum's barrel and flanges in the direct solve
    /// `chain` (frictionless, as with rapier's contacts), when both are modelled.
    fn direct_barrel(&self, chain: &DirectChain) -> Option<WheelContact> {
        if !self.implicit {
            return None;
        }
        let (law, d) = (self.law, self.drum.as_ref()?);
        let mut law = law;
        law.friction = 0.0;
        let profile = d.barrel_profile();
        Some(
            WheelContact::new(
                d.body,
                self.mount,
                false,
                d.spec.inertia_kg_m2,
                profile,
                self.geometry.rope_radius_m,
                law,
                self.candidates(chain),
                self.segment_length_m,
            )
            .wound(),
        )
    }

    /// The drum's drive in the direct solve, when both are modelled.
    fn direct_drive(&self) -> Option<SpinDrive> {
        if !self.implicit {
            return None;
        }
        let d = self.drum.as_ref()?;
        Some(SpinDrive::new(
            d.body,
            self.mount,
            d.spec.inertia_kg_m2,
            d.spec.speed_gain_n_m_s,
            d.spec.max_torque_n_m,
        ))
    }

    /// Every rope capsule as a contact candidate of `chain`: chain index, body,
    /// half length of its core.
    fn candidates(&self, chain: &DirectChain) -> Vec<(usize, RigidBodyHandle, f64)> {
        self.segments
            .iter()
            .zip(&self.half_core_m)
            .map(|(&h, &half)| {
                (
                    chain.index_of(h).expect("the chain holds the rope"),
                    h,
                    half,
                )
            })
            .collect()
    }
}
