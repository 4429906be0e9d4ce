//! A local model of the rope on the sheave: a grooved wheel (fixed, or free on a
//! revolute joint with its inertia), and a rope of short capsule segments joined
//! by the Eq 11–12 bushings, laid over the top of the wheel between two ends.
//! Rope and wheel touch through rapier's contacts with Coulomb friction. The
//! joints are bilateral: per-step slack switching on this stiff short chain blew
//! it up (measured), so a slack local rope can carry compression (docs/contact.md).
//!
//! World frame: z up, the wheel's axle along world y through the origin, so the
//! rope runs in the x–z plane and a lateral offset is along y.
//!
//! [`SheaveRig`] is a set of bodies and joints in a world it does not own: the
//! flexible rig ([`crate::rig::Rig`]) hangs its line from end B in the same world.
//! [`SheaveModel`] is the sheave model alone, in a world of its own.

use rapier3d_f64::prelude::*;

use crate::rig::{
    JointAxial, RopeJoint, axle_speed_rad_s, joint_axial, joint_solver_tension, make_joint,
};
use crate::rope::RopeProps;
use crate::sheave::{
    ContactReport, ROPE_COLLIDER, SheaveGeometry, contact_report, escaped, groove_coordinates,
};

/// How one end of the rope is held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// Attached to a kinematic point that the caller moves.
    Kinematic,
    /// A hanging point mass.
    Mass {
        /// Mass of the end body.
        mass_kg: f64,
    },
    /// A weightless body of this mass that the caller pulls with a force
    /// ([`SheaveRig::set_end_force`]): the line's tension below the model.
    Force {
        /// Mass of the end body.
        mass_kg: f64,
    },
}

/// What to build.
#[derive(Debug, Clone, Copy)]
pub struct SheaveRigSpec {
    /// Wheel geometry.
    pub geometry: SheaveGeometry,
    /// Rope properties.
    pub rope: RopeProps,
    /// Multiplier on the Eq 12 bending stiffness (1 = solid section, as the paper).
    pub bending_scale: f64,
    /// Multiplier on the Eq 12 axial (and shear) stiffness (see docs/contact.md).
    pub axial_scale: f64,
    /// Multiplier on the segments' inertia (not their weight); see docs/contact.md.
    pub mass_scale: f64,
    /// Segment length.
    pub segment_length_m: f64,
    /// Rope end A (x–z plane, x < 0 side) and how it is held.
    pub end_a: ([f64; 2], End),
    /// Rope end B (x > 0 side) and how it is held.
    pub end_b: ([f64; 2], End),
    /// Whether the wheel turns (revolute joint) or is fixed.
    pub free_wheel: bool,
    /// Coulomb friction coefficient rope–wheel.
    pub friction: f64,
    /// Time step.
    pub dt_s: f64,
    /// rapier substeps.
    pub substeps: usize,
    /// PGS iterations per substep.
    pub pgs_iterations: usize,
    /// Gravity.
    pub gravity_m_s2: f64,
    /// Tension the rope is laid with (each joint pre-stretched by T/K), so a run
    /// starts near equilibrium instead of with a shock that buckles the rope.
    pub initial_tension_n: f64,
    /// World pose of the wheel centre at t = 0 (its local y is the axle).
    pub origin: Pose,
    /// Whether the wheel's mount is kinematic (moved with the ship by
    /// [`SheaveRig::set_mount_target`]) or fixed.
    pub mount_kinematic: bool,
}

/// The bodies and joints of the local model, in a world owned elsewhere.
#[derive(Debug, Clone)]
pub struct SheaveRig {
    /// Wheel geometry.
    pub geometry: SheaveGeometry,
    /// The wheel body.
    pub wheel: RigidBodyHandle,
    /// The wheel's collider.
    pub wheel_collider: ColliderHandle,
    /// End bodies A and B.
    pub ends: [RigidBodyHandle; 2],
    /// Rope segment bodies from A to B.
    pub segments: Vec<RigidBodyHandle>,
    /// Length of every segment.
    pub segment_length_m: f64,
    /// Joints from A to B (joint 0 joins end A to segment 0).
    pub joints: Vec<RopeJoint>,
    /// Joints at the two tangent points (where the rope meets and leaves the wheel).
    pub tangent_joints: [usize; 2],
    /// Wrap angle of the initial rope path.
    pub initial_wrap_rad: f64,
    /// The wheel's mount (fixed or kinematic).
    pub mount: RigidBodyHandle,
    /// Positions of the two ends at t = 0 in the wheel's frame.
    pub ends_local: [Vector; 2],
}

/// A rope point leaving the groove.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeState {
    /// Segment index.
    pub segment: usize,
    /// Lateral offset from the groove mid-plane.
    pub lateral_m: f64,
}

/// Tangent points of the rope path over the top of a circle of radius `r` at the
/// origin, from `a` (x < 0) to `b` (x > 0), travelling clockwise in the x–z plane:
/// (angle where the rope meets the circle, angle where it leaves). Angles from +x
/// towards +z.
pub fn tangent_angles(a: [f64; 2], b: [f64; 2], r: f64) -> (f64, f64) {
    // Clockwise unit tangent at angle φ: (sin φ, −cos φ).
    let pick = |p: [f64; 2], arriving: bool| {
        let d = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let alpha = p[1].atan2(p[0]);
        let beta = (r / d).clamp(-1.0, 1.0).acos();
        for phi in [alpha + beta, alpha - beta] {
            let t = [r * phi.cos(), r * phi.sin()];
            let dir = if arriving {
                [t[0] - p[0], t[1] - p[1]]
            } else {
                [p[0] - t[0], p[1] - t[1]]
            };
            if dir[0] * phi.sin() - dir[1] * phi.cos() > 0.0 {
                return phi;
            }
        }
        alpha
    };
    (pick(a, true), pick(b, false))
}

impl SheaveRig {
    /// An empty world with the integration parameters this model needs: the
    /// spec's dt, substeps and PGS iterations, no stabilization pass, Coulomb
    /// friction, and the contact slop of Table 4.
    pub fn world(spec: &SheaveRigSpec) -> PhysicsWorld {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -spec.gravity_m_s2);
        let ip = &mut world.integration_parameters;
        ip.dt = spec.dt_s;
        ip.num_solver_iterations = spec.substeps;
        ip.num_internal_pgs_iterations = spec.pgs_iterations;
        // The stabilization pass made fine stiff chains blow up (measured); contacts
        // are corrected in the main pass instead.
        ip.num_internal_stabilization_iterations = 0;
        ip.friction_model = FrictionModel::Coulomb;
        // Table 4's penetration depth (0.1 mm) as the contact slop; rapier's default
        // (5 mm) would sink a 32 mm rope onto the groove flanks.
        ip.normalized_allowed_linear_error = 1e-4;
        ip.normalized_prediction_distance = 0.005;
        // Fresh manifolds every step: a turning wheel under a sliding rope is
        // exactly what recycled (world-frozen) contact points get wrong.
        // (Clustering merges per-point friction: measured, it moved the capstan
        // ratio from 1.85 to 2.03.)
        ip.contact_recycling = false;
        ip.contact_clustering = false;
        // Stiff, critically damped contact correction (Table 4: 0.1 mm). rapier's
        // default (30 Hz, ζ = 10) lets a mass-scaled segment sink millimetres under
        // the wrap's load, onto the groove's flanks, where it wedges: measured, that
        // put 5.5 % of spurious friction into the capstan ratio.
        ip.contact_softness = SpringCoefficients::new(1000.0, 1.0);
        ip.static_contact_softness = SpringCoefficients::new(2000.0, 1.0);

        world
    }

    /// Builds the wheel into `world` and lays the rope from end A over the top to
    /// end B, each joint pre-stretched for the spec's initial tension.
    pub fn build(world: &mut PhysicsWorld, spec: &SheaveRigSpec) -> SheaveRig {
        let g = spec.geometry;
        let rp = g.pitch_radius_m;
        let (phi_a, phi_b) = tangent_angles(spec.end_a.0, spec.end_b.0, rp);
        let tau = std::f64::consts::TAU;
        let wrap = (phi_a - phi_b).rem_euclid(tau);
        let ta = [rp * phi_a.cos(), rp * phi_a.sin()];
        let tb = [rp * phi_b.cos(), rp * phi_b.sin()];
        let (a, b) = (spec.end_a.0, spec.end_b.0);
        let dist =
            |p: [f64; 2], q: [f64; 2]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        let (l1, l3) = (dist(a, ta), dist(tb, b));
        let k_axial = spec.axial_scale * spec.rope.ea() / spec.segment_length_m;
        let gap = spec.initial_tension_n.max(0.0) / k_axial;
        let pitch = spec.segment_length_m;
        let ds = pitch - gap;
        // Lay the joints (vertices) exactly one pitch apart: up leg 1, round the
        // wheel on the circle whose chords' midpoints lie on the pitch circle, down
        // leg 2. End B lands on the last vertex, within a pitch of where asked.
        let mut verts: Vec<[f64; 2]> = vec![a];
        let d1 = [(ta[0] - a[0]) / l1, (ta[1] - a[1]) / l1];
        let mut u = pitch;
        while u <= l1 {
            verts.push([a[0] + d1[0] * u, a[1] + d1[1] * u]);
            u += pitch;
        }
        let arc_start = verts.len() - 1;
        let dphi = 2.0 * (pitch / (2.0 * rp)).atan();
        let rv = rp / (dphi / 2.0).cos();
        let v = verts[arc_start];
        let nv = (v[0] * v[0] + v[1] * v[1]).sqrt();
        let c = ((rv * rv + nv * nv - pitch * pitch) / (2.0 * rv * nv)).clamp(-1.0, 1.0);
        let mut phi = v[1].atan2(v[0]);
        // Unwrap so that the travel (clockwise) decreases the angle from phi_a.
        while phi < phi_a - std::f64::consts::PI {
            phi += tau;
        }
        while phi > phi_a + std::f64::consts::PI {
            phi -= tau;
        }
        phi -= c.acos();
        let phi_end = phi_a - wrap;
        while phi >= phi_end {
            verts.push([rv * phi.cos(), rv * phi.sin()]);
            phi -= dphi;
        }
        let arc_end = verts.len() - 1;
        let d2 = [(b[0] - tb[0]) / l3, (b[1] - tb[1]) / l3];
        let v = verts[arc_end];
        let w = [tb[0] - v[0], tb[1] - v[1]];
        let pq = d2[0] * w[0] + d2[1] * w[1];
        let q = w[0] * w[0] + w[1] * w[1] - pitch * pitch;
        let mut u = -pq + (pq * pq - q).max(0.0).sqrt();
        while u <= l3 + 0.5 * pitch {
            verts.push([tb[0] + d2[0] * u, tb[1] + d2[1] * u]);
            u += pitch;
        }
        let n = verts.len() - 1;
        let vec3 = |p: [f64; 2]| Vector::new(p[0], 0.0, p[1]);
        let seg_ends: Vec<(Vector, Vector)> = (0..n)
            .map(|k| (vec3(verts[k]), vec3(verts[k + 1])))
            .collect();
        let end_pts = [vec3(verts[0]), vec3(verts[n])];

        let rope_groups =
            InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);
        let wheel_groups =
            InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);

        let o = spec.origin;
        let mount = world.bodies.insert(
            if spec.mount_kinematic {
                RigidBodyBuilder::kinematic_position_based()
            } else {
                RigidBodyBuilder::fixed()
            }
            .pose(o)
            .build(),
        );
        let wheel_builder = if spec.free_wheel {
            RigidBodyBuilder::dynamic()
        } else {
            RigidBodyBuilder::fixed()
        };
        let i_axle = g.inertia_kg_m2();
        let wheel = world.bodies.insert(
            wheel_builder
                .pose(o)
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    g.mass_kg,
                    Vector::new(0.5 * i_axle, i_axle, 0.5 * i_axle),
                ))
                .build(),
        );
        let wheel_collider = world.colliders.insert_with_parent(
            ColliderBuilder::new(g.shape())
                .density(0.0)
                .friction(spec.friction)
                .collision_groups(wheel_groups)
                .build(),
            wheel,
            &mut world.bodies,
        );
        if spec.free_wheel {
            world.impulse_joints.insert(
                mount,
                wheel,
                RevoluteJointBuilder::new(Vector::Y)
                    .contacts_enabled(false)
                    .build(),
                true,
            );
        }

        let radius = g.rope_radius_m;
        let mut stiff = spec.rope.bushing_stiffness(ds);
        for k in &mut stiff[..3] {
            *k *= spec.axial_scale;
        }
        stiff[4] *= spec.bending_scale;
        stiff[5] *= spec.bending_scale;
        let damping = spec.rope.bushing_damping();
        // Local +Y of every body points back along the path (towards A) and local
        // +Z along the axle (world +y), so neighbours differ by bending only: no
        // spurious twist preloads the stiff torsion springs.
        let rot_of = |k: usize| {
            let (a, b) = seg_ends[k];
            let d = b - a;
            o.rotation
                * Rotation::from_rotation_y(d.x.atan2(d.z))
                * Rotation::from_rotation_x(-std::f64::consts::FRAC_PI_2)
        };
        let make_end = |world: &mut PhysicsWorld, p: Vector, rot: Rotation, end: End| match end {
            End::Kinematic => world.bodies.insert(
                RigidBodyBuilder::kinematic_position_based()
                    .pose(Pose::from_parts(p, rot))
                    .build(),
            ),
            End::Mass { mass_kg } | End::Force { mass_kg } => {
                let weightless = matches!(end, End::Force { .. });
                let b = world.bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .pose(Pose::from_parts(p, rot))
                        .gravity_scale(if weightless { 0.0 } else { 1.0 })
                        .can_sleep(false)
                        .build(),
                );
                world.colliders.insert_with_parent(
                    ColliderBuilder::ball(0.05)
                        .mass(mass_kg)
                        .collision_groups(InteractionGroups::none())
                        .build(),
                    b,
                    &mut world.bodies,
                );
                b
            }
        };
        let end_a = make_end(
            world,
            o.transform_point(end_pts[0]),
            rot_of(0),
            spec.end_a.1,
        );
        let mut segments = Vec::with_capacity(n);
        let mut joints = Vec::with_capacity(n + 1);
        let mut upper = end_a;
        let mut upper_anchor = Vector::ZERO;
        let half = (ds / 2.0 - radius).max(ds / 4.0);
        for (k, &(a, b)) in seg_ends.iter().enumerate() {
            // Centred on its chord, one gap shorter: each joint starts stretched by
            // the gap (the end joints by half of it).
            let centre = o.transform_point((a + b) * 0.5);
            let body = world.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(centre, rot_of(k)))
                    // Scaled inertia, physical weight.
                    .gravity_scale(1.0 / spec.mass_scale)
                    .can_sleep(false)
                    .build(),
            );
            world.colliders.insert_with_parent(
                ColliderBuilder::capsule_y(half, radius)
                    .mass(spec.rope.mass_per_m * ds * spec.mass_scale)
                    .friction(spec.friction)
                    .collision_groups(rope_groups)
                    .user_data(ROPE_COLLIDER)
                    .build(),
                body,
                &mut world.bodies,
            );
            let anchor = Vector::new(0.0, ds / 2.0, 0.0);
            joints.push(make_joint(
                Some(&mut *world),
                upper,
                body,
                upper_anchor,
                anchor,
                ds,
                stiff,
                damping,
            ));
            segments.push(body);
            upper = body;
            upper_anchor = -anchor;
        }
        let end_b = make_end(
            world,
            o.transform_point(end_pts[1]),
            rot_of(n - 1),
            spec.end_b.1,
        );
        joints.push(make_joint(
            Some(&mut *world),
            upper,
            end_b,
            upper_anchor,
            Vector::ZERO,
            ds,
            stiff,
            damping,
        ));
        let tangent_joints = [arc_start, arc_end];
        SheaveRig {
            geometry: g,
            wheel,
            wheel_collider,
            ends: [end_a, end_b],
            segments,
            segment_length_m: ds,
            joints,
            tangent_joints,
            initial_wrap_rad: wrap,
            mount,
            ends_local: end_pts,
        }
    }

    /// Moves a kinematic end (0 = A, 1 = B) to `p` by the end of the next step.
    pub fn set_end_target(&self, world: &mut PhysicsWorld, end: usize, p: Vector) {
        let b = &mut world.bodies[self.ends[end]];
        let rot = *b.rotation();
        b.set_next_kinematic_position(Pose::from_parts(p, rot));
    }

    /// Moves the kinematic mount (and so the wheel's axle) to `pose` by the end of
    /// the next step.
    pub fn set_mount_target(&self, world: &mut PhysicsWorld, pose: Pose) {
        world.bodies[self.mount].set_next_kinematic_position(pose);
    }

    /// Sets the force on a [`End::Force`] end (0 = A, 1 = B) for the next step.
    pub fn set_end_force(&self, world: &mut PhysicsWorld, end: usize, f: Vector) {
        let b = &mut world.bodies[self.ends[end]];
        b.reset_forces(false);
        b.add_force(f, false);
    }

    /// Axial state of joint `j`.
    pub fn axial(&self, world: &PhysicsWorld, j: usize) -> JointAxial {
        joint_axial(world, &self.joints[j])
    }

    /// Tension in joint `j` from the solver's impulse (see [`joint_solver_tension`]).
    pub fn tension_n(&self, world: &PhysicsWorld, j: usize) -> f64 {
        joint_solver_tension(world, &self.joints[j])
    }

    /// Contact of the rope on the wheel over the last step.
    pub fn contact(&self, world: &PhysicsWorld) -> ContactReport {
        contact_report(
            world,
            self.wheel_collider,
            world.integration_parameters.dt,
            self.segment_length_m,
        )
    }

    /// Angular speed of the wheel about its axle, relative to its mount (rad/s).
    pub fn wheel_speed_rad_s(&self, world: &PhysicsWorld) -> f64 {
        axle_speed_rad_s(world, self.mount, self.wheel)
    }

    /// The segment farthest out of the groove, if any has left it.
    pub fn escape(&self, world: &PhysicsWorld) -> Option<EscapeState> {
        let pose = *world.bodies[self.wheel].position();
        let mut worst: Option<EscapeState> = None;
        for (k, &b) in self.segments.iter().enumerate() {
            let (lat, rad) = groove_coordinates(&pose, world.bodies[b].translation());
            if escaped(&self.geometry, lat, rad)
                && worst.is_none_or(|w| lat.abs() > w.lateral_m.abs())
            {
                worst = Some(EscapeState {
                    segment: k,
                    lateral_m: lat,
                });
            }
        }
        worst
    }

    /// Largest lateral offset of any rope centre on the wheel (m).
    pub fn max_lateral_on_wheel_m(&self, world: &PhysicsWorld) -> f64 {
        let pose = *world.bodies[self.wheel].position();
        self.segments
            .iter()
            .map(|&b| groove_coordinates(&pose, world.bodies[b].translation()))
            .filter(|&(_, rad)| self.geometry.near_wheel(rad))
            .map(|(lat, _)| lat.abs())
            .fold(0.0, f64::max)
    }
}

/// The local model alone, in a world of its own (the contact tests use it).
pub struct SheaveModel {
    /// rapier's world, holding only the model.
    pub world: PhysicsWorld,
    /// The model's bodies and joints.
    pub rig: SheaveRig,
}

impl SheaveModel {
    /// Builds the model of `spec` in a new world.
    pub fn build(spec: &SheaveRigSpec) -> SheaveModel {
        let mut world = SheaveRig::world(spec);
        let rig = SheaveRig::build(&mut world, spec);
        SheaveModel { world, rig }
    }

    /// One rapier step.
    pub fn step(&mut self) {
        self.world.step();
    }

    /// Moves a kinematic end to `p` by the end of the next step.
    pub fn set_end_target(&mut self, end: usize, p: Vector) {
        self.rig.set_end_target(&mut self.world, end, p);
    }

    /// World position of end `end`.
    pub fn end_position(&self, end: usize) -> Vector {
        self.world.bodies[self.rig.ends[end]].translation()
    }

    /// Tension in joint `j` from the solver's impulse.
    pub fn tension_n(&self, j: usize) -> f64 {
        self.rig.tension_n(&self.world, j)
    }

    /// Contact of the rope on the wheel over the last step.
    pub fn contact(&self) -> ContactReport {
        self.rig.contact(&self.world)
    }

    /// Angular speed of the wheel about its axle (rad/s).
    pub fn wheel_speed_rad_s(&self) -> f64 {
        self.rig.wheel_speed_rad_s(&self.world)
    }

    /// The segment farthest out of the groove, if any has left it.
    pub fn escape(&self) -> Option<EscapeState> {
        self.rig.escape(&self.world)
    }

    /// Largest lateral offset of any rope centre on the wheel (m).
    pub fn max_lateral_on_wheel_m(&self) -> f64 {
        self.rig.max_lateral_on_wheel_m(&self.world)
    }
}
