//! The rapier world built from a scene: a kinematic top (the hoisting point B, or
//! a bare line's top), a chain of capsule rope segments joined by 6-DOF bushing
//! joints (Eq 11–12), and the load.
//!
//! Every body has the rotation q₀ that maps its local +Y (the capsule axis) to
//! world +Z; world z is up. Joint frames have their x axis along local −Y (down
//! the rope), so the axial coordinate of a joint is its stretch.

use rapier3d_f64::prelude::*;

use crate::bushing::DirectChain;
use crate::hydro::{LoadHydro, RopeDrag, Water, load_force, segment_force};
use crate::rope::RopeProps;
use crate::rope_plan::segment_lengths;
use crate::scene::{LineSolver, Scene};

const AXES: [JointAxis; 6] = [
    JointAxis::LinX,
    JointAxis::LinY,
    JointAxis::LinZ,
    JointAxis::AngX,
    JointAxis::AngY,
    JointAxis::AngZ,
];

/// Rotation mapping local +Y to world +Z.
pub fn q0() -> Rotation {
    Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2)
}

/// One rope segment.
#[derive(Debug, Clone, Copy)]
pub struct Segment {
    /// rapier body.
    pub body: RigidBodyHandle,
    /// Unstretched length.
    pub length_m: f64,
}

/// One bushing joint between two consecutive bodies of the chain.
#[derive(Debug, Clone, Copy)]
pub struct RopeJoint {
    /// rapier joint (none when the bushing is a force element of a
    /// [`DirectChain`]).
    pub handle: Option<ImpulseJointHandle>,
    /// Upper body.
    pub upper: RigidBodyHandle,
    /// Lower body.
    pub lower: RigidBodyHandle,
    /// Anchor on the upper body (local).
    pub anchor_upper: Vector,
    /// Anchor on the lower body (local).
    pub anchor_lower: Vector,
    /// The rope's direction at rest in the upper body's frame (local −Y, except
    /// where the rope leaves a drum).
    pub axis_upper: Vector,
    /// The lower body's rotation in the upper body's frame at rest (identity,
    /// except where the rope leaves a drum).
    pub rest_rotation: Rotation,
    /// Rope length whose elasticity this joint carries.
    pub elastic_length_m: f64,
    /// Eq 12 stiffness, rapier axis order.
    pub stiffness: [f64; 6],
    /// Damping, rapier axis order.
    pub damping: [f64; 6],
    /// Whether the axial spring is engaged (false while slack).
    pub taut: bool,
}

/// Axial state of a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointAxial {
    /// Stretch along the rope (m); negative is compression.
    pub stretch_m: f64,
    /// Its rate (m/s).
    pub rate_m_s: f64,
    /// Tension: K·s + C·ṡ when stretched, never negative (N).
    pub tension_n: f64,
}

/// The assembled world.
pub struct Rig {
    /// rapier's world.
    pub world: PhysicsWorld,
    /// Top body: kinematic (the hoisting point, moved by
    /// [`Rig::set_top_target`]), or the dynamic end of the rope over the sheave.
    pub top: RigidBodyHandle,
    /// Rope segments, top to bottom.
    pub segments: Vec<Segment>,
    /// Joints, top to bottom: joint 0 joins the top to segment 0, the last joins
    /// the last segment to the load.
    pub joints: Vec<RopeJoint>,
    /// The load.
    pub load: RigidBodyHandle,
    /// Height of the load's centre at static equilibrium.
    pub load_static_z: f64,
    /// Static tension at each joint.
    pub static_tension_n: Vec<f64>,
    /// Rope properties.
    pub rope: RopeProps,
    /// Load hydrodynamics.
    pub load_hydro: LoadHydro,
    /// Water.
    pub water: Water,
    /// Rope drag coefficients.
    pub rope_drag: RopeDrag,
    /// The implicit solve of the line's bushings (`line_solver = "direct"`).
    pub chain: Option<DirectChain>,
}

impl Rig {
    /// Builds the world with the top at `top` (world position at rest) and the rope
    /// hanging straight down from it, pre-stretched to static equilibrium unless the
    /// scene says otherwise.
    pub fn build(scene: &Scene, top: Vector) -> Rig {
        let sim = &scene.simulation;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -sim.gravity_m_s2);
        world.integration_parameters.dt = sim.dt_s;
        world.integration_parameters.num_solver_iterations = sim.substeps as usize;
        world.integration_parameters.num_internal_pgs_iterations = sim.pgs_iterations as usize;
        world
            .integration_parameters
            .num_internal_stabilization_iterations = sim.stabilization_iterations as usize;
        // The line has no colliders, so rapier's CCD has nothing to do; its per-body
        // checks cost 3 µs a step on 51 bodies, a third of an empty step
        // (`cargo bench --bench sim -- "rapier floor"`).
        world.integration_parameters.max_ccd_substeps = 0;
        let top_body = world.bodies.insert(
            RigidBodyBuilder::kinematic_position_based()
                .pose(Pose::from_parts(top, q0()))
                .build(),
        );
        Self::build_hanging(scene, world, top_body, top, scene.rope.length_m, None)
    }

    /// Builds the line into `world` (whose integration parameters it keeps),
    /// hanging `length_m` of the scene's rope straight down from the dynamic body
    /// `top_body`, whose centre is at `top`: one chain with what holds that body
    /// (the rope over the sheave, [`crate::sheave_rig`]). With the direct solver,
    /// `above` are that rope's joints (force elements, not in rapier): the direct
    /// solve then spans them and the line.
    pub fn build_hanging(
        scene: &Scene,
        mut world: PhysicsWorld,
        top_body: RigidBodyHandle,
        top: Vector,
        length_m: f64,
        above: Option<&[RopeJoint]>,
    ) -> Rig {
        let sim = &scene.simulation;
        let rope = RopeProps::from_scene(scene);
        let water = Water {
            rho: sim.water_density_kg_m3,
            g: sim.gravity_m_s2,
            surface_z: 0.0,
        };
        let load = &scene.load;
        let load_hydro = LoadHydro {
            volume_m3: load.volume_m3,
            drag_x: 0.5 * water.rho * load.drag_coefficient_x * load.drag_area_x_m2,
            drag_z: 0.5 * water.rho * load.drag_coefficient_z * load.drag_area_z_m2,
            added_mass_kg: scene.load_added_mass_kg(),
        };
        let mut plan = scene.rope.clone();
        plan.length_m = length_m;
        let lengths = segment_lengths(&plan);
        let n = lengths.len();

        // Elastic length per joint: half of each neighbouring segment.
        let mut elastic = vec![0.0; n + 1];
        for (i, &l) in lengths.iter().enumerate() {
            elastic[i] += l / 2.0;
            elastic[i + 1] += l / 2.0;
        }
        // Static tension per joint: load plus the submerged rope below it, using
        // the unstretched geometry to decide what is under water.
        let load_wet = scene.load_submerged_weight_n();
        let mut tension = vec![0.0; n + 1];
        tension[n] = load_wet;
        let mut z = top.z;
        let mut centres = vec![0.0; n];
        for (i, &l) in lengths.iter().enumerate() {
            centres[i] = z - l / 2.0;
            z -= l;
        }
        for i in (0..n).rev() {
            let w = if centres[i] < water.surface_z {
                rope.wet_weight_per_m(water.g)
            } else {
                rope.mass_per_m * water.g
            };
            tension[i] = tension[i + 1] + w * lengths[i];
        }
        let damping = rope.bushing_damping();
        let stiff: Vec<[f64; 6]> = elastic.iter().map(|&l| rope.bushing_stiffness(l)).collect();
        let stretch: Vec<f64> = (0..=n)
            .map(|j| {
                if scene.rope.prestretch {
                    tension[j] / stiff[j][0]
                } else {
                    0.0
                }
            })
            .collect();

        let q = q0();
        let mut segments = Vec::with_capacity(n);
        let mut joints = Vec::with_capacity(n + 1);
        let mut upper = top_body;
        let mut upper_anchor = Vector::ZERO;
        let mut z = top.z;
        let radius = rope.diameter_m / 2.0;
        // The direct solve needs a top whose motion is given (kinematic), or the
        // rope above it in the same solve. A line hung from a dynamic body in
        // rapier's solve (the contact model's rope with rapier's joints) keeps
        // rapier's joints.
        let direct = sim.line_solver == LineSolver::Direct
            && (above.is_some() || !world.bodies[top_body].is_dynamic());
        for (i, &l) in lengths.iter().enumerate() {
            z -= stretch[i];
            let centre = z - l / 2.0;
            z -= l;
            // No colliders: the line touches nothing, and colliderless bodies skip
            // the broad phase. The capsule only supplies the mass properties.
            let half = (l / 2.0 - radius).max(l / 4.0);
            let body = world.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(Vector::new(top.x, top.y, centre), q))
                    .can_sleep(false)
                    // The direct solve leaves out the (negligible) gyroscopic terms.
                    .gyroscopic_forces_enabled(!direct)
                    .additional_mass_properties(
                        ColliderBuilder::capsule_y(half, radius)
                            .mass(rope.mass_per_m * l)
                            .build()
                            .mass_properties(),
                    )
                    .build(),
            );
            let anchor = Vector::new(0.0, l / 2.0, 0.0);
            joints.push(make_joint(
                (!direct).then_some(&mut world),
                upper,
                body,
                upper_anchor,
                anchor,
                elastic[i],
                stiff[i],
                damping,
            ));
            segments.push(Segment { body, length_m: l });
            upper = body;
            upper_anchor = -anchor;
        }
        // The load hangs from the last segment by its top face.
        let [sx, sy, sz] = load.size_m;
        z -= stretch[n];
        let load_static_z = z - sz / 2.0;
        // The added mass scales the box's inertia with it.
        // Local Y is world z: half extents (x, z, y).
        let mut load_mass = ColliderBuilder::cuboid(sx / 2.0, sz / 2.0, sy / 2.0)
            .mass(load.mass_kg)
            .build()
            .mass_properties();
        load_mass.set_mass(load.mass_kg + load_hydro.added_mass_kg, true);
        let load_body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(
                    Vector::new(top.x, top.y, load_static_z),
                    q,
                ))
                .can_sleep(false)
                .gyroscopic_forces_enabled(!direct)
                .additional_mass_properties(load_mass)
                .build(),
        );
        joints.push(make_joint(
            (!direct).then_some(&mut world),
            upper,
            load_body,
            upper_anchor,
            Vector::new(0.0, sz / 2.0, 0.0),
            elastic[n],
            stiff[n],
            damping,
        ));
        // rapier fills in mass properties at the first step; the direct solve
        // needs them before it.
        for h in segments.iter().map(|s| s.body).chain([load_body]) {
            world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
        }
        let chain = direct.then(|| DirectChain::new(&world, above.unwrap_or(&[]), &joints));
        Rig {
            world,
            top: top_body,
            segments,
            joints,
            load: load_body,
            load_static_z,
            static_tension_n: tension,
            rope,
            load_hydro,
            water,
            rope_drag: RopeDrag {
                diameter_m: scene.rope.diameter_m,
                cn: scene.rope.normal_drag_coefficient,
                ct: scene.rope.tangential_drag_coefficient,
            },
            chain,
        }
    }

    /// Axial stretch, its rate and the tension of joint `j`.
    pub fn axial(&self, j: usize) -> JointAxial {
        joint_axial(&self.world, &self.joints[j])
    }

    /// Before a step, for rapier's joints: the wire cannot push, so the axial
    /// spring of every joint in compression is disengaged, and re-engaged when
    /// stretched again. The direct solve sets its joints' flags in its step.
    pub fn update_slack(&mut self) {
        if self.chain.is_none() {
            update_slack(&mut self.world, &mut self.joints);
        }
    }

    /// Slack joints of the line in the last step.
    pub fn slack_joints(&self) -> usize {
        match &self.chain {
            Some(chain) => chain.line_slack,
            None => self.joints.iter().filter(|j| !j.taut).count(),
        }
    }

    /// Resets and re-applies buoyancy and drag on every segment and the load.
    pub fn apply_hydro(&mut self) {
        for s in &self.segments {
            let b = &mut self.world.bodies[s.body];
            b.reset_forces(false);
            let axis = b.rotation() * Vector::Y;
            let f = segment_force(
                &self.water,
                &self.rope_drag,
                b.translation().z,
                axis,
                b.linvel(),
                s.length_m,
            );
            b.add_force(f, false);
        }
        let b = &mut self.world.bodies[self.load];
        b.reset_forces(false);
        let f = load_force(&self.water, &self.load_hydro, b.linvel());
        b.add_force(f, false);
    }

    /// Moves the kinematic top to `p` by the end of the next step.
    pub fn set_top_target(&mut self, p: Vector) {
        self.world.bodies[self.top].set_next_kinematic_position(Pose::from_parts(p, q0()));
    }

    /// Steps the world by one dt: the direct solve of the bushings, if any
    /// (`above`: the joints of the rope over the sheave when the solve spans it,
    /// else empty), then rapier. An error names the body at which the solve
    /// broke down.
    pub fn step(&mut self, above: &mut [RopeJoint]) -> Result<(), String> {
        if let Some(chain) = &mut self.chain {
            // Chain body k is the top (0), a body of the rope above, a line
            // segment, or the load.
            let n_above = above.len();
            chain
                .apply(&mut self.world, above, &mut self.joints)
                .map_err(|k| match k.checked_sub(1 + n_above) {
                    _ if k == 0 => "top of the line".to_string(),
                    None => format!("rope over the sheave, body {k}"),
                    Some(s) if s < self.segments.len() => format!("rope segment {s}"),
                    Some(_) => "load".to_string(),
                })?;
        }
        self.world.step();
        Ok(())
    }
}

/// Axial stretch, its rate and the tension of a rope joint.
pub fn joint_axial(world: &PhysicsWorld, jt: &RopeJoint) -> JointAxial {
    let b1 = &world.bodies[jt.upper];
    let b2 = &world.bodies[jt.lower];
    let p1 = b1.position().transform_point(jt.anchor_upper);
    let p2 = b2.position().transform_point(jt.anchor_lower);
    let axis = b1.rotation() * jt.axis_upper;
    let v1 = b1.velocity_at_point(p1);
    let v2 = b2.velocity_at_point(p2);
    let stretch = (p2 - p1).dot(axis);
    let rate = (v2 - v1).dot(axis);
    let tension = if stretch > 0.0 {
        (jt.stiffness[0] * stretch + jt.damping[0] * rate).max(0.0)
    } else {
        0.0
    };
    JointAxial {
        stretch_m: stretch,
        rate_m_s: rate,
        tension_n: tension,
    }
}

/// Length of one rapier substep (a motor's impulse is per substep).
pub fn substep_s(world: &PhysicsWorld) -> f64 {
    let ip = &world.integration_parameters;
    ip.dt / ip.num_solver_iterations.max(1) as f64
}

/// How a body moves over the next step: its origin now, that point's velocity,
/// and the angular velocity.
#[derive(Debug, Clone, Copy)]
pub struct BodyMotion {
    /// The body's origin at the start of the step.
    pub origin: nalgebra::Vector3<f64>,
    /// Velocity of the origin.
    pub v: nalgebra::Vector3<f64>,
    /// Angular velocity.
    pub w: nalgebra::Vector3<f64>,
}

impl BodyMotion {
    /// Velocity of the body's point `p` (world).
    pub fn at(&self, p: &nalgebra::Vector3<f64>) -> nalgebra::Vector3<f64> {
        self.v + self.w.cross(&(p - self.origin))
    }
}

/// The motion of `body` over the next step of length `h`: a kinematic body's
/// from its target pose (as rapier will move it), another's its velocity now.
pub fn body_motion(world: &PhysicsWorld, body: RigidBodyHandle, h: f64) -> BodyMotion {
    let v3 = crate::bushing::v3;
    let b = &world.bodies[body];
    let (p0, p1) = (b.position(), b.next_position());
    let (v, w) = if b.is_kinematic() {
        (
            v3(p1.translation - p0.translation) / h,
            v3((p1.rotation * p0.rotation.inverse()).to_scaled_axis()) / h,
        )
    } else {
        (v3(b.linvel()), v3(b.angvel()))
    };
    BodyMotion {
        origin: v3(p0.translation),
        v,
        w,
    }
}

/// Angle of `body` about its local Y axis (an axle) relative to `mount`, in
/// (−2π, 2π] (the half-angle of the relative quaternion, doubled).
pub fn axle_angle_rad(world: &PhysicsWorld, mount: RigidBodyHandle, body: RigidBodyHandle) -> f64 {
    let q = world.bodies[mount].rotation().inverse() * *world.bodies[body].rotation();
    2.0 * q.y.atan2(q.w)
}

/// Angular speed of `body` about its local Y axis relative to `mount` (rad/s).
pub fn axle_speed_rad_s(
    world: &PhysicsWorld,
    mount: RigidBodyHandle,
    body: RigidBodyHandle,
) -> f64 {
    let b = &world.bodies[body];
    (b.angvel() - world.bodies[mount].angvel()).dot(b.rotation() * Vector::Y)
}

/// Axial force the solver applied in a joint's spring-damper over the last substep
/// (its motor impulse ÷ the substep length; positive in tension). On short stiff
/// joints this is the reliable tension: their stretch is below the solver's
/// convergence error, so K·stretch is not.
/// A force element of a [`DirectChain`] (no rapier joint) gives K·s + C·ṡ: the
/// direct solve is exact, so its stretch is.
pub fn joint_solver_tension(world: &PhysicsWorld, jt: &RopeJoint) -> f64 {
    match jt.handle.and_then(|h| world.impulse_joints.get(h)) {
        Some(j) if jt.taut => j.data.motors[0].impulse / substep_s(world),
        Some(_) => 0.0,
        None if jt.taut => joint_axial(world, jt).tension_n,
        None => 0.0,
    }
}

/// The wire cannot push: disengages the axial spring of every joint in compression
/// and re-engages it when stretched again.
fn update_slack(world: &mut PhysicsWorld, joints: &mut [RopeJoint]) {
    let dt = world.integration_parameters.dt;
    for jt in joints.iter_mut() {
        // Engage on the stretch predicted at the end of the step: a joint that
        // re-tensions within the step must not overshoot unrestrained until the
        // next one (that instability appeared in snap loading at dt = 5 ms).
        let a = joint_axial(world, jt);
        // A joint laid exactly at its rest length counts as taut (not slack).
        let taut = a.stretch_m + a.rate_m_s * dt > -1e-12;
        if taut != jt.taut {
            jt.taut = taut;
            if let Some(joint) = jt
                .handle
                .and_then(|h| world.impulse_joints.get_mut(h, false))
            {
                if taut {
                    joint.data.set_motor_position(
                        JointAxis::LinX,
                        0.0,
                        jt.stiffness[0],
                        jt.damping[0],
                    );
                } else {
                    // Take the axis off the motor mask: a motor with zero stiffness
                    // and damping is a rigid velocity constraint in rapier (its
                    // coefficients become 0), which would freeze the joint and let
                    // it push.
                    joint.data.motor_axes.remove(JointAxesMask::LIN_X);
                }
            }
        }
    }
}

/// A 6-DOF bushing (Eq 11) between two bodies, inserted in `world` as a rapier
/// joint if given (else a force element for [`DirectChain`]); the joint's x
/// axis is local −Y of both, so its axial coordinate is the stretch.
#[allow(clippy::too_many_arguments)]
pub fn make_joint(
    world: Option<&mut PhysicsWorld>,
    upper: RigidBodyHandle,
    lower: RigidBodyHandle,
    anchor_upper: Vector,
    anchor_lower: Vector,
    elastic_length_m: f64,
    stiffness: [f64; 6],
    damping: [f64; 6],
) -> RopeJoint {
    let ends = (upper, lower, anchor_upper, anchor_lower);
    bushing(world, ends, None, elastic_length_m, stiffness, damping)
}

/// As [`make_joint`], for an upper body whose local −Y is not along the rope (a
/// drum): `lower_in_upper` is the lower body's rotation in the upper body's frame
/// at rest. The two joint frames coincide at rest, so nothing is preloaded.
#[allow(clippy::too_many_arguments)]
pub fn make_joint_from(
    world: Option<&mut PhysicsWorld>,
    upper: RigidBodyHandle,
    lower: RigidBodyHandle,
    anchor_upper: Vector,
    anchor_lower: Vector,
    lower_in_upper: Rotation,
    elastic_length_m: f64,
    stiffness: [f64; 6],
    damping: [f64; 6],
) -> RopeJoint {
    let ends = (upper, lower, anchor_upper, anchor_lower);
    let turn = Some(lower_in_upper);
    bushing(world, ends, turn, elastic_length_m, stiffness, damping)
}

/// The two above: `ends` are the bodies and their anchors; `lower_in_upper`, if
/// any, the lower body's rotation in the upper's frame at rest.
fn bushing(
    world: Option<&mut PhysicsWorld>,
    (upper, lower, anchor_upper, anchor_lower): (RigidBodyHandle, RigidBodyHandle, Vector, Vector),
    lower_in_upper: Option<Rotation>,
    elastic_length_m: f64,
    stiffness: [f64; 6],
    damping: [f64; 6],
) -> RopeJoint {
    let down = Vector::new(0.0, -1.0, 0.0);
    let rest_rotation = lower_in_upper.unwrap_or(Rotation::IDENTITY);
    let (b, axis_upper) = match lower_in_upper {
        None => (
            GenericJointBuilder::new(JointAxesMask::empty())
                .local_anchor1(anchor_upper)
                .local_anchor2(anchor_lower)
                .local_axis1(down)
                .local_axis2(down),
            down,
        ),
        Some(turn) => {
            // Joint x along the lower body's −Y.
            let frame = Rotation::from_rotation_arc(Vector::X, down);
            (
                GenericJointBuilder::new(JointAxesMask::empty())
                    .local_frame1(Pose::from_parts(anchor_upper, turn * frame))
                    .local_frame2(Pose::from_parts(anchor_lower, frame)),
                turn * down,
            )
        }
    };
    RopeJoint {
        handle: insert_bushing(world, upper, lower, b, stiffness, damping),
        upper,
        lower,
        anchor_upper,
        anchor_lower,
        axis_upper,
        rest_rotation,
        elastic_length_m,
        stiffness,
        damping,
        taut: true,
    }
}

fn insert_bushing(
    world: Option<&mut PhysicsWorld>,
    upper: RigidBodyHandle,
    lower: RigidBodyHandle,
    mut b: GenericJointBuilder,
    stiffness: [f64; 6],
    damping: [f64; 6],
) -> Option<ImpulseJointHandle> {
    b = b.contacts_enabled(false);
    // Eq 11: a force-based (physical N/m, N·s/m) spring-damper on each DOF.
    for (i, axis) in AXES.iter().enumerate() {
        b = b.motor_model(*axis, MotorModel::ForceBased).motor_position(
            *axis,
            0.0,
            stiffness[i],
            damping[i],
        );
    }
    world.map(|w| w.impulse_joints.insert(upper, lower, b.build(), true))
}
