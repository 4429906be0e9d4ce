//! Puts the rope over the sheave into the generalized-α solve (its bodies and
//! joints ahead of the line's, and its contact with the wheel), or a winch drum
//! that lowers the line's top.

use rapier3d_f64::prelude::*;

use super::GenAlphaLine;
use super::build::line_bodies;
use super::drum::{DrumTerm, Placement};
use super::element::Hydro;
use super::wheel::WheelTerm;
use crate::contact::GrooveProfile;
use crate::math::v3;
use crate::rig::bushing::Bushing;
use crate::rig::sheave::SheaveRope;
use crate::rig::{GenAlphaSpec, Rig};
use crate::solver::DrumHold;

impl GenAlphaLine {
    /// The solve of the rope over the sheave `sheave` (end A, its segments, end
    /// B) and `rig`'s line hanging from end B, with the rope's contact on the
    /// wheel.
    pub fn with_sheave(rig: &Rig, sheave: &SheaveRope, spec: GenAlphaSpec) -> GenAlphaLine {
        let (line, hydro) = line_bodies(rig, false);
        let joints: Vec<&Bushing> = rig.joints.iter().map(|j| &j.bushing).collect();
        let mut s = Self::over(&rig.world, sheave, spec, &line, hydro, &joints);
        s.top_given = s.given.iter().position(|g| g.handle == rig.top);
        s
    }

    /// The solve of the rope over the sheave alone (in a world of its own).
    pub fn sheave_alone(
        world: &PhysicsWorld,
        sheave: &SheaveRope,
        spec: GenAlphaSpec,
    ) -> GenAlphaLine {
        Self::over(world, sheave, spec, &[], vec![], &[])
    }

    fn over(
        world: &PhysicsWorld,
        sheave: &SheaveRope,
        spec: GenAlphaSpec,
        below: &[RigidBodyHandle],
        below_hydro: Vec<Hydro>,
        below_joints: &[&Bushing],
    ) -> GenAlphaLine {
        let handles: Vec<RigidBodyHandle> = std::iter::once(sheave.ends[0])
            .chain(sheave.segments.iter().copied())
            .chain([sheave.ends[1]])
            .chain(below.iter().copied())
            .collect();
        let bushings: Vec<&Bushing> = sheave
            .joints
            .iter()
            .map(|j| &j.bushing)
            .chain(below_joints.iter().copied())
            .collect();
        let hydro: Vec<Hydro> = std::iter::repeat_n(Hydro::None, sheave.segments.len() + 2)
            .chain(below_hydro)
            .collect();
        let mut s =
            GenAlphaLine::chain(world, &handles, &bushings, hydro, spec, sheave.joints.len());
        let slot = s.follow(sheave.mount);
        let (m, w) = (
            world.bodies[sheave.mount].position(),
            world.bodies[sheave.wheel].position(),
        );
        let centre_local = v3(m.inverse_transform_point(w.translation));
        let axle_local = v3(m.rotation.inverse() * (w.rotation * Vector::Y));
        let candidates: Vec<(usize, f64)> = sheave
            .segments
            .iter()
            .zip(&sheave.half_core_m)
            .map(|(&h, &half)| (s.index_of(h).expect("the chain holds the rope"), half))
            .collect();
        let lightest = sheave
            .segments
            .iter()
            .map(|&h| world.bodies[h].mass())
            .fold(f64::INFINITY, f64::min);
        let turns = sheave.wheel_joint.is_some();
        s.wheels.push(WheelTerm::new(
            sheave.wheel,
            turns.then_some(0),
            slot,
            centre_local,
            axle_local,
            turns,
            sheave.geometry.inertia_kg_m2(),
            GrooveProfile::new(&sheave.geometry),
            sheave.geometry.rope_radius_m,
            sheave.law,
            candidates.clone(),
            sheave.segment_length_m,
            lightest,
        ));
        let mut scalars = usize::from(turns);
        if let Some(d) = &sheave.drum {
            // The barrel and flanges: frictionless (as with the other solves),
            // turning with the drum, so no spin of their own.
            let mut law = sheave.law;
            law.friction = 0.0;
            let profile = d.barrel_profile();
            let dp = world.bodies[d.body].position();
            s.wheels.push(
                WheelTerm::new(
                    d.body,
                    None,
                    slot,
                    v3(m.inverse_transform_point(dp.translation)),
                    v3(m.rotation.inverse() * (dp.rotation * Vector::Y)),
                    false,
                    d.spec.inertia_kg_m2,
                    profile,
                    sheave.geometry.rope_radius_m,
                    law,
                    candidates,
                    sheave.segment_length_m,
                    lightest,
                )
                .wound(),
            );
            // The drum is the chain's body 0: its state follows its angle.
            assert_eq!(handles[0], d.body, "the drum is the chain's first body");
            let mount = GenAlphaLine::read(world, sheave.mount);
            let drum = GenAlphaLine::read(world, d.body);
            s.drum = Some(DrumTerm::turning(
                d.body,
                scalars,
                slot,
                &mount,
                &drum,
                s.bodies[0].lever_m,
                [
                    d.spec.inertia_kg_m2,
                    d.spec.speed_gain_n_m_s,
                    d.spec.max_torque_n_m,
                ],
            ));
            scalars += 1;
            s.bodies[0].free = false;
            s.free_ids = (0..s.bodies.len()).filter(|&i| s.bodies[i].free).collect();
        }
        s.sres = vec![0.0; scalars];
        s
    }

    /// Takes the drum `d` in (see [`crate::solver::RopeSolver::hold_drum`]):
    /// the rope's drum-side end, the chain's body 0, moved from its given
    /// motion by the drum's payout; the drum's body out of rapier's pipeline.
    /// Only where no drum is in the solve yet, before the first step.
    pub(super) fn hold_hoist(&mut self, world: &mut PhysicsWorld, d: &DrumHold) -> bool {
        let slot = |h: RigidBodyHandle| self.given.iter().position(|g| g.handle == h);
        let (Some(end), frame) = (slot(d.end), d.frame.map(slot)) else {
            return false;
        };
        let ok = !self.started && self.drum.is_none() && self.bodies[0].handle == d.end;
        if !ok || frame == Some(None) {
            return false;
        }
        let placement = Placement::Hoisting {
            dir: nalgebra::Vector3::from(d.dir).normalize(),
            frame: frame.flatten(),
            drum: d.body,
            rot0: super::nq(*world.bodies[d.body].rotation()),
        };
        let motor = [d.inertia_kg_m2, d.speed_gain_n_m_s_rad, d.max_torque_n_m];
        let border = self.sres.len();
        self.drum = Some(DrumTerm::new(
            d.end, placement, border, end, d.radius_m, motor,
        ));
        self.sres.push(0.0);
        // The factored tangents have no row for the drum.
        self.tangents.clear();
        world.bodies[d.body].set_enabled(false);
        true
    }
}
