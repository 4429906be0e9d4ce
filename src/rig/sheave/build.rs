//! Building the rope over the sheave: the world's integration parameters for it,
//! the wheel, the drum, and the rope laid along its path.

use rapier3d_f64::prelude::*;

use super::SheaveRope;
use super::path::{DrumPath, RopePath, rope_path};
use super::spec::{
    DRUM_FLANGE_HEIGHT_M, DRUM_FLANGE_THICKNESS_M, DrumParts, DrumSpec, End, SheaveRopeSpec,
};
use crate::contact::ROPE_COLLIDER;
use crate::rig::bushing::LineSolver;
use crate::rig::bushing::{make_joint, make_joint_from};

/// The wheel on its mount at the spec's origin: the mount (kinematic or fixed),
/// the wheel body with its inertia, its grooved collider, and the revolute joint
/// if it turns.
fn build_wheel(
    world: &mut PhysicsWorld,
    spec: &SheaveRopeSpec,
    wheel_groups: InteractionGroups,
) -> (
    RigidBodyHandle,
    RigidBodyHandle,
    ColliderHandle,
    Option<ImpulseJointHandle>,
) {
    let g = spec.geometry;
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
    let wheel_joint = spec.free_wheel.then(|| {
        world.impulse_joints.insert(
            mount,
            wheel,
            RevoluteJointBuilder::new(Vector::Y)
                .motor_model(MotorModel::ForceBased)
                .contacts_enabled(false)
                .build(),
            true,
        )
    });
    (mount, wheel, wheel_collider, wheel_joint)
}

/// The drum body (barrel and two flanges, rope colliding with them), on a
/// revolute joint to `mount` with a speed-controlled motor (none when the
/// direct solve drives it).
fn build_drum(
    world: &mut PhysicsWorld,
    d: &DrumSpec,
    dp: &DrumPath,
    mount: RigidBodyHandle,
    origin: Pose,
    groups: InteractionGroups,
    direct: bool,
) -> DrumParts {
    let local = Vector::new(d.centre[0], 0.0, d.centre[1]);
    let pose = Pose::from_parts(origin.transform_point(local), origin.rotation);
    let body = world
        .bodies
        .insert(crate::rig::drum::body_builder(pose, d.inertia_kg_m2).build());
    // Local Y is the axle: parry's cylinders are along Y.
    let rb = d.barrel_radius_m;
    let half = d.width_m / 2.0;
    let flange = DRUM_FLANGE_THICKNESS_M;
    let shape = SharedShape::compound(vec![
        (Pose::IDENTITY, SharedShape::cylinder(half, rb)),
        (
            Pose::from_translation(Vector::new(0.0, half + flange / 2.0, 0.0)),
            SharedShape::cylinder(flange / 2.0, rb + DRUM_FLANGE_HEIGHT_M),
        ),
        (
            Pose::from_translation(Vector::new(0.0, -half - flange / 2.0, 0.0)),
            SharedShape::cylinder(flange / 2.0, rb + DRUM_FLANGE_HEIGHT_M),
        ),
    ]);
    let collider = world.colliders.insert_with_parent(
        // Frictionless: the rope is laid on the barrel at the line's tension and
        // the anchor holds all of it. (Friction over the wraps would let the
        // iterative solver creep the rope round the barrel; a real drum keeps
        // dead wraps, which this single-layer model has no room for.)
        ColliderBuilder::new(shape)
            .density(0.0)
            .friction(0.0)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .collision_groups(groups)
            .build(),
        body,
        &mut world.bodies,
    );
    let mut revolute = RevoluteJointBuilder::new(Vector::Y)
        .local_anchor1(local)
        .local_anchor2(Vector::ZERO)
        .contacts_enabled(false);
    if !direct {
        revolute = revolute
            .motor_model(MotorModel::ForceBased)
            .motor_velocity(0.0, d.speed_gain_n_m_s)
            .motor_max_force(d.max_torque_n_m);
    }
    let joint = world
        .impulse_joints
        .insert(mount, body, revolute.build(), true);
    DrumParts {
        body,
        collider,
        joint,
        pitch_radius_m: dp.pitch_radius_m,
        initial_wrap_rad: dp.wrap_rad,
        span_start_joint: dp.span_start,
        spec: *d,
    }
}

impl SheaveRope {
    /// An empty world with the integration parameters this model needs: the
    /// spec's dt, substeps and PGS iterations, no stabilization pass, Coulomb
    /// friction, and the contact slop of Table 4.
    pub fn world(spec: &SheaveRopeSpec) -> PhysicsWorld {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -spec.gravity_m_s2);
        let ip = &mut world.integration_parameters;
        ip.dt = spec.dt_s;
        ip.num_solver_iterations = spec.substeps;
        ip.num_internal_pgs_iterations = spec.pgs_iterations;
        // No stabilization pass: it made fine stiff chains blow up; contacts are
        // corrected in the main pass (docs/contact.md).
        ip.num_internal_stabilization_iterations = 0;
        ip.friction_model = FrictionModel::Coulomb;
        // Table 4's penetration depth (0.1 mm) as the contact slop; rapier's default
        // (5 mm) would sink a 32 mm rope onto the groove flanks.
        ip.normalized_allowed_linear_error = 1e-4;
        ip.normalized_prediction_distance = 0.005;
        // Fresh manifolds every step: a turning wheel under a sliding rope is
        // exactly what recycled (world-frozen) contact points get wrong; no
        // clustering, which merges per-point friction (docs/contact.md).
        ip.contact_recycling = false;
        ip.contact_clustering = false;
        // Stiff, critically damped contact correction (Table 4: 0.1 mm). rapier's
        // default (30 Hz, ζ = 10) lets a mass-scaled segment sink millimetres under
        // the wrap's load, onto the groove's flanks and into a drum's barrel
        // (docs/contact.md).
        ip.contact_softness = SpringCoefficients::new(1000.0, 1.0);
        ip.static_contact_softness = SpringCoefficients::new(2000.0, 1.0);
        if spec.solver != LineSolver::Rapier {
            // rapier only moves the bodies and holds the wheel on its axle.
            ip.num_solver_iterations = 1;
            ip.num_internal_pgs_iterations = 1;
            ip.max_ccd_substeps = 0;
        }

        world
    }

    /// Builds the wheel into `world` and lays the rope from end A over the top to
    /// end B, each joint pre-stretched for the spec's initial tension.
    pub fn build(world: &mut PhysicsWorld, spec: &SheaveRopeSpec) -> SheaveRope {
        let g = spec.geometry;
        let pitch = spec.segment_length_m;
        let RopePath {
            verts,
            arc_start,
            arc_end,
            wrap_rad: wrap,
            drum: drum_path,
        } = rope_path(spec);
        // Axial strain of the initial tension: every segment is laid that much
        // shorter than its chord, so each joint starts stretched by T/K.
        let strain = spec.initial_tension_n.max(0.0) / (spec.axial_scale * spec.rope.ea());
        let n = verts.len() - 1;
        let vec3 = |p: [f64; 2]| Vector::new(p[0], 0.0, p[1]);
        let seg_ends: Vec<(Vector, Vector)> = (0..n)
            .map(|k| (vec3(verts[k]), vec3(verts[k + 1])))
            .collect();
        let end_pts = [vec3(verts[0]), vec3(verts[n])];

        // The direct and the generalized-α solves hold the rope themselves.
        let direct = spec.solver != LineSolver::Rapier;
        // With the direct solve the rope's colliders touch nothing in rapier: the
        // capsules give the mass properties and the drawing.
        let rope_groups = if direct {
            InteractionGroups::none()
        } else {
            InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And)
        };
        let wheel_groups =
            InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);

        let o = spec.origin;
        let (mount, wheel, wheel_collider, wheel_joint) = build_wheel(world, spec, wheel_groups);

        let radius = g.rope_radius_m;
        let chord: Vec<f64> = seg_ends.iter().map(|(a, b)| (*b - *a).length()).collect();
        // Eq 12 for the rope a joint carries: half of each neighbour (an end joint,
        // half of its one neighbour), so every joint starts at the tension T.
        let elastic = |j: usize| match j {
            0 => 0.5 * chord[0],
            j if j == n => 0.5 * chord[n - 1],
            j => 0.5 * (chord[j - 1] + chord[j]),
        };
        let stiff = |j: usize| {
            let mut k = spec.rope.bushing_stiffness(elastic(j));
            for k in &mut k[..3] {
                *k *= spec.axial_scale;
            }
            k[4] *= spec.bending_scale;
            k[5] *= spec.bending_scale;
            k
        };
        let damping = |j: usize| spec.rope.bushing_damping(elastic(j));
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
        let (end_a, drum) = match (&spec.drum, &drum_path) {
            (Some(d), Some(dp)) => {
                let parts = build_drum(world, d, dp, mount, o, wheel_groups, direct);
                (parts.body, Some(parts))
            }
            _ => (
                make_end(
                    world,
                    o.transform_point(end_pts[0]),
                    rot_of(0),
                    spec.end_a.1,
                ),
                None,
            ),
        };
        let mut segments = Vec::with_capacity(n);
        let mut half_core = Vec::with_capacity(n);
        let mut joints = Vec::with_capacity(n + 1);
        let mut upper = end_a;
        let mut upper_anchor = Vector::ZERO;
        for k in 0..n {
            // Centred on its chord, shorter by the strain: each joint starts
            // stretched by T/K.
            let ds = chord[k] * (1.0 - strain);
            let half = (ds / 2.0 - radius).max(ds / 4.0);
            // Every segment gets the inertia of a mass-scaled fine segment: equal
            // masses along the chain are what the iterative solver handles best.
            // The weight stays physical.
            let scale = (spec.mass_scale * pitch / chord[k]).max(1.0);
            let centre = o.transform_point((seg_ends[k].0 + seg_ends[k].1) * 0.5);
            let body = world.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(centre, rot_of(k)))
                    .gravity_scale(1.0 / scale)
                    .can_sleep(false)
                    // The direct solve leaves out the (negligible) gyroscopic terms.
                    .gyroscopic_forces_enabled(!direct)
                    .build(),
            );
            let capsule = ColliderBuilder::capsule_y(half, radius)
                .mass(spec.rope.mass_per_m * ds * scale)
                .friction(spec.friction)
                .collision_groups(rope_groups)
                .user_data(ROPE_COLLIDER)
                .build();
            if direct {
                // No collider: the direct solve finds the contacts itself, and
                // colliderless bodies skip rapier's broad phase.
                let mp = capsule.mass_properties();
                world.bodies[body].set_additional_mass_properties(mp, false);
            } else {
                world
                    .colliders
                    .insert_with_parent(capsule, body, &mut world.bodies);
            }
            half_core.push(half);
            let anchor = Vector::new(0.0, ds / 2.0, 0.0);
            let joint = match (k, &drum) {
                // The rope's end is fixed to the barrel: joint frames set so that
                // they coincide at rest.
                (0, Some(parts)) => {
                    let drum_pose = *world.bodies[parts.body].position();
                    make_joint_from(
                        (!direct).then_some(&mut *world),
                        upper,
                        body,
                        drum_pose.inverse_transform_point(o.transform_point(end_pts[0])),
                        anchor,
                        drum_pose.rotation.inverse() * rot_of(0),
                        elastic(0),
                        stiff(0),
                        damping(0),
                    )
                }
                _ => make_joint(
                    (!direct).then_some(&mut *world),
                    upper,
                    body,
                    upper_anchor,
                    anchor,
                    elastic(k),
                    stiff(k),
                    damping(k),
                ),
            };
            joints.push(joint);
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
            (!direct).then_some(&mut *world),
            upper,
            end_b,
            upper_anchor,
            Vector::ZERO,
            elastic(n),
            stiff(n),
            damping(n),
        ));
        if direct {
            // rapier fills in mass properties at the first step; the direct solve
            // needs them before it.
            for &h in segments.iter().chain([&end_a, &end_b]) {
                world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
            }
        }
        let tangent_joints = [arc_start, arc_end];
        SheaveRope {
            geometry: g,
            wheel,
            wheel_collider,
            ends: [end_a, end_b],
            segments,
            segment_length_m: pitch,
            joints,
            tangent_joints,
            initial_wrap_rad: wrap,
            mount,
            wheel_joint,
            friction: spec.friction,
            ends_local: end_pts,
            drum,
            implicit: direct,
            law: spec.law,
            solved_reports: [None, None],
            half_core_m: half_core,
        }
    }
}
