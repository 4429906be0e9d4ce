//! The solve's step of rapier's world: the given bodies' motion read from their
//! kinematic targets, the chain advanced over dt, rapier stepped for everything
//! else, and the chain's state written back.

use nalgebra::Vector3;
use rapier3d_f64::prelude::*;

use super::drum::DrumTerm;
use super::element::State;
use super::{Breakdown, GenAlphaLine, Part, nq};
use crate::contact::ContactReport;
use crate::math::v3;
use crate::rig::{Rig, RopeJoint};
use crate::solver::{DrumCommand, DrumHold, RopeSolver};

impl GenAlphaLine {
    /// Steps `world` by its dt: the chain by this solve, the rest by rapier.
    /// `top_velocity`: the line's top's velocity at the step's end, when the
    /// rig states it (else from its kinematic target). The joints' slack flags
    /// are then [`GenAlphaLine::taut`].
    pub fn step_world(
        &mut self,
        world: &mut PhysicsWorld,
        top_velocity: Option<Vector3<f64>>,
    ) -> Result<(), Breakdown> {
        let h = world.integration_parameters.dt;
        self.h = h;
        if !self.started {
            self.start(world, top_velocity);
            // The chain's free bodies are this solve's: rapier's pipeline
            // leaves them (and their colliders and joints) out. rapier then
            // no longer counts their colliders' mass: the solve took each
            // body's mass and inertia when it was built.
            for &i in self.free().iter() {
                world.bodies[self.bodies[i].handle].set_enabled(false);
            }
        } else {
            // The world's state, which is this solve's own unless something
            // set it between steps (a test's kick).
            for &i in self.free().iter() {
                self.s0[i] = Self::read(world, self.bodies[i].handle);
            }
        }
        // Component by component (an iterator chain over the 13 numbers cost 3 %
        // of a slack line's run).
        let f3 = |v: &Vector3<f64>| v.x.is_finite() && v.y.is_finite() && v.z.is_finite();
        let finite = |s: &State| {
            let q = &s.q.coords;
            f3(&s.x) && f3(&s.v) && f3(&s.w) && f3(&q.xyz()) && q.w.is_finite()
        };
        if let Some(&i) = self.free().iter().find(|&&i| !finite(&self.s0[i])) {
            return Err(Breakdown::at(Part::Body(i), "its state is not a number"));
        }
        // The user forces set for this step (a test's pull), then cleared: the
        // solve holds them, rapier must not apply them again.
        for (i, b) in self.bodies.iter().enumerate() {
            if b.free {
                let body = &mut world.bodies[b.handle];
                let (f, t) = (v3(body.user_force()), v3(body.user_torque()));
                self.ext[i] = nalgebra::Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
                body.reset_forces(false);
            }
        }
        // The given bodies at t_{n+1}: their target poses and velocities (into
        // the buffer of the step before last: nothing allocated per step).
        let g0 = std::mem::take(&mut self.g_end);
        let mut g1 = std::mem::take(&mut self.g_next);
        for (j, g) in self.given.iter().enumerate() {
            let b = &world.bodies[g.handle];
            let (p0, p1) = (b.position(), b.next_position());
            let stated = top_velocity.filter(|_| self.top_given == Some(j));
            let (v, w) = match self.given_velocity[j].take() {
                Some(vw) => vw,
                None => (
                    stated.unwrap_or_else(|| v3(p1.translation - p0.translation) / h),
                    v3((p1.rotation * p0.rotation.inverse()).to_scaled_axis()) / h,
                ),
            };
            g1[j] = State {
                x: v3(p1.translation),
                q: nq(p1.rotation),
                v,
                w,
            };
        }
        // The mount's angular acceleration about an axle that turns with it,
        // d(ω·a)/dt over the step.
        let about = |slot: usize, axle: &dyn Fn(&State) -> Vector3<f64>| {
            let (m0, m1) = (g0[slot], g1[slot]);
            (m1.w.dot(&axle(&m1)) - m0.w.dot(&axle(&m0))) / h
        };
        for w in &mut self.wheels {
            w.mount_accel = about(w.mount_slot, &|m| w.frame(m).1);
        }
        if let Some(d) = &mut self.drum {
            d.mount_accel = about(d.mount_slot, &|m| d.axle(m));
        }
        let res = match self.tolerance_m {
            None => self.span(&g0, &g1, h, 0),
            Some(tol) => self.controlled(&g0, &g1, h, tol),
        };
        self.g_next = g0;
        self.g_end = g1;
        res?;
        self.h = h;
        self.counts.world_steps += 1;
        self.line_slack = self.taut[self.line_from..].iter().filter(|t| !**t).count();
        for w in &mut self.wheels {
            let m = self.g_end[w.mount_slot];
            w.finish(&self.s1, &m);
        }
        // rapier moves the given bodies and anything else in its world (the
        // wheel at its solved spin); the chain's bodies then take this
        // solve's state. A world of the chain alone (no other body, joint or
        // collider) has nothing for rapier's pipeline to do: the given bodies
        // are moved to their targets here (a fifth of the step's cost).
        let (bodies, joints) = self
            .drum
            .as_ref()
            .map_or((0, 0), DrumTerm::own_bodies_joints);
        let alone = world.bodies.len() == self.bodies.len() + bodies
            && world.colliders.is_empty()
            && world.impulse_joints.len() == joints;
        if alone {
            for g in &self.given {
                let b = &mut world.bodies[g.handle];
                let next = *b.next_position();
                b.set_position(next, false);
            }
        } else {
            for w in &self.wheels {
                w.set_wheel_velocity(world, &self.g_end[w.mount_slot]);
            }
            if let Some(d) = &self.drum {
                d.write(world, &self.s1[0], false);
            }
            world.step();
        }
        if let Some(d) = &self.drum {
            d.write(world, &self.s1[0], true);
        }
        self.write_back(world, &self.s1);
        Ok(())
    }

    /// Gives the world's chain bodies the free bodies' `states` (pose and
    /// velocities).
    pub(super) fn write_back(&self, world: &mut PhysicsWorld, states: &[State]) {
        for &i in self.free().iter() {
            states[i].put(world, self.bodies[i].handle, true);
        }
    }

    /// Each joint's axial spring is engaged (taut) after the last step, in the
    /// chain's order.
    pub fn taut(&self) -> &[bool] {
        &self.taut
    }

    /// The rope's contact on the sheave after the last step, when the chain runs
    /// over one.
    pub fn sheave_report(&self) -> Option<ContactReport> {
        self.wheels.first().map(|w| w.report)
    }

    /// The contacts on the sheave that pressed at the end of the last step: the
    /// body's index in the chain, normal and friction force (N).
    pub fn sheave_forces(&self) -> &[(usize, f64, f64)] {
        self.wheels.first().map_or(&[], |w| &w.pressing)
    }

    /// Brakes the sheave to its mount (`on`) or frees it (if it turns).
    pub fn brake_sheave(&mut self, on: bool) {
        if let Some(w) = self.wheels.first_mut() {
            w.brake(on);
            for t in &mut self.tangents {
                t.ok = false;
            }
        }
    }

    /// `e` with its body named as the rig's part: a line segment, the load,
    /// or a body of the rope over the sheave.
    fn named(&self, rig: &Rig, e: Breakdown) -> String {
        let Part::Body(k) = e.part else {
            return e.to_string();
        };
        let h = self.bodies[k].handle;
        let part = match rig.segments.iter().position(|s| s.body == h) {
            Some(s) => format!("rope segment {s}"),
            None if h == rig.load => "load".to_string(),
            None if k < self.line_from => format!("rope over the sheave, body {k}"),
            None => format!("body {k}"),
        };
        format!("{part}{}", e.detail)
    }

    /// The chain index of body `h`, if it is one of the chain's.
    pub fn index_of(&self, h: RigidBodyHandle) -> Option<usize> {
        self.bodies.iter().position(|b| b.handle == h)
    }
}

impl RopeSolver for GenAlphaLine {
    fn name(&self) -> &'static str {
        "the generalized-α line solve (line_solver = \"generalized-alpha\")"
    }

    fn remedy(&self, _rig: &Rig) -> String {
        let base = "reduce simulation.dt_s; check the load, the wire and the segment plan \
                    (rope.segments) for values far from a LARS";
        if self.wheels.is_empty() {
            base.into()
        } else {
            format!(
                "{base}; with [contact], line_solver = \"direct\" steps the same chain by \
                 backward Euler (first order, the rope over the sheave mass-scaled)"
            )
        }
    }

    fn likely_cause(&self) -> Option<String> {
        // Only the statics before t = 0 break down before the first step.
        if !self.started {
            return Some(
                "the rope over the sheave, the line and the load found no static equilibrium \
                 near where the rig laid them out at t = 0, or the relaxation's steps could \
                 not reach it (docs/contact.md, \"Start-up shocks\")"
                    .into(),
            );
        }
        self.stalled.then(|| {
            let contact = if self.wheels.is_empty() {
                ""
            } else {
                " (with [contact], most often the rope over the sheave re-tensioning after \
                 slack, or riding a groove's lip: docs/contact.md, \"Not done yet\")"
            };
            format!(
                "its Newton iterations stopped contracting at the shortest step it takes, on a \
                 contact or slack switch it cannot step through{contact}"
            )
        })
    }

    fn exact(&self) -> bool {
        true
    }

    fn before_forces(&mut self, _rig: &mut Rig) {}

    fn owns_hydro(&self) -> bool {
        true
    }

    fn step(&mut self, rig: &mut Rig, above: &mut [RopeJoint]) -> Result<(), String> {
        self.step_world(&mut rig.world, rig.top_velocity.map(v3))
            .map_err(|e| {
                self.stalled = e.stalled;
                self.named(rig, e)
            })?;
        let n_above = above.len();
        for (k, jt) in above.iter_mut().chain(rig.joints.iter_mut()).enumerate() {
            jt.taut = self.taut[k];
        }
        debug_assert_eq!(n_above + rig.joints.len(), self.taut.len());
        Ok(())
    }

    fn settle(&mut self, rig: &mut Rig) -> Result<bool, String> {
        if self.wheels.is_empty() {
            return Ok(false);
        }
        match self.settle_world(&mut rig.world) {
            Ok(()) => Ok(true),
            // With the drum, statics that do not settle leave the rope where
            // they got to, and the model's dynamic relaxation follows
            // (src/model/flexible/mod.rs).
            Err(_) if self.drum.is_some() => Ok(false),
            Err(e) => Err(self.named(rig, e)),
        }
    }

    fn slack_joints(&self, _rig: &Rig) -> usize {
        self.line_slack
    }

    fn holds_sheave(&self) -> bool {
        !self.wheels.is_empty()
    }

    fn set_drum_command(&mut self, command: DrumCommand) {
        if let Some(d) = &mut self.drum {
            d.set_command(command);
        }
    }

    fn hold_drum(&mut self, world: &mut PhysicsWorld, drum: &DrumHold) -> bool {
        self.hold_hoist(world, drum)
    }

    fn drum_torque_n_m(&self) -> Option<f64> {
        self.drum.as_ref().map(DrumTerm::motor_n_m)
    }

    fn contact_reports(&self) -> [Option<ContactReport>; 2] {
        [self.sheave_report(), self.wheels.get(1).map(|w| w.report)]
    }

    fn brake_wheel(&mut self, on: bool) {
        self.brake_sheave(on);
    }

    fn give_velocity(
        &mut self,
        body: RigidBodyHandle,
        v: nalgebra::Vector3<f64>,
        w: nalgebra::Vector3<f64>,
    ) {
        if let Some(j) = self.given.iter().position(|g| g.handle == body) {
            self.given_velocity[j] = Some((v, w));
        }
    }

    fn figures(&self) -> Vec<(&'static str, f64)> {
        let mut f = vec![
            ("line_solver_steps", self.counts.steps as f64),
            (
                "line_solver_newton_iterations",
                self.counts.newton_iterations as f64,
            ),
            (
                "line_solver_factorizations",
                self.counts.factorizations as f64,
            ),
            ("line_solver_steps_redone", self.counts.redone as f64),
        ];
        if self.shortest_s.is_finite() {
            f.push(("line_solver_shortest_step_s", self.shortest_s));
        }
        if self.tolerance_m.is_some() {
            f.push((
                "line_solver_steps_over_tolerance",
                self.over_tolerance as f64,
            ));
        }
        f
    }
}
