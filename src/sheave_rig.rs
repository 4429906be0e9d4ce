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

use crate::bushing::DirectChain;
use crate::drum::SpinDrive;
use crate::impact::{GrooveProfile, ImpactLaw, WheelContact};
use crate::rig::{
    JointAxial, RopeJoint, axle_speed_rad_s, joint_axial, joint_solver_tension, make_joint,
    make_joint_from,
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

/// The winch drum at the drum-side end: a barrel with flanges on a revolute
/// joint to the sheave's mount (both are fixed to the ship), turned by a motor,
/// with rope wound on it. Paying out turns it so that its top moves towards the
/// sheave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrumSpec {
    /// Axle position in the wheel's x–z plane (wheel centre at the origin).
    pub centre: [f64; 2],
    /// Barrel radius (the rope's centre runs one rope radius outside it).
    pub barrel_radius_m: f64,
    /// Width between flanges.
    pub width_m: f64,
    /// Rotational inertia of drum and drive about the axle.
    pub inertia_kg_m2: f64,
    /// Rope wound on the barrel at t = 0 (m); the anchor is at its end.
    pub wound_m: f64,
    /// Longest segment of the free span between drum and sheave: the span is
    /// graded from the fine segment length at both ends up to this.
    pub span_segment_m: f64,
    /// The motor's torque limit (N·m).
    pub max_torque_n_m: f64,
    /// Speed-loop gain of the motor: torque per unit speed error (N·m·s/rad).
    pub speed_gain_n_m_s: f64,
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
    /// A winch drum in place of end A (whose point is then ignored), if any.
    pub drum: Option<DrumSpec>,
    /// The direct solve with this contact law (`line_solver = "direct"`): the
    /// joints are force elements of a [`DirectChain`] and the rope–wheel force is
    /// Eq 13's ([`crate::impact`]), instead of rapier's joints and contacts. Not
    /// with a drum.
    pub direct: Option<ImpactLaw>,
}

/// The modelled drum's parts.
#[derive(Debug, Clone, Copy)]
pub struct DrumParts {
    /// The drum body.
    pub body: RigidBodyHandle,
    /// Its collider (barrel and flanges).
    pub collider: ColliderHandle,
    /// The revolute joint (with the motor) to the mount.
    pub joint: ImpulseJointHandle,
    /// Radius of the rope's centre on the barrel.
    pub pitch_radius_m: f64,
    /// Rope wrap on the barrel at t = 0 (rad).
    pub initial_wrap_rad: f64,
    /// Index of the first joint of the free span (where the rope leaves the barrel).
    pub span_start_joint: usize,
    /// What it was built from.
    pub spec: DrumSpec,
}

/// How far the drum's flanges stand above the barrel.
pub(crate) const DRUM_FLANGE_HEIGHT_M: f64 = 0.3;
/// How thick the drum's flanges are.
const DRUM_FLANGE_THICKNESS_M: f64 = 0.03;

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
    /// The wheel's revolute joint, if it turns.
    pub wheel_joint: Option<ImpulseJointHandle>,
    /// Rope–wheel friction coefficient.
    pub friction: f64,
    /// Positions of the two ends at t = 0 in the wheel's frame.
    pub ends_local: [Vector; 2],
    /// The drum, when modelled (then `ends[0]` is its body).
    pub drum: Option<DrumParts>,
    /// The contact law of the direct solve, if it is used.
    pub direct: Option<ImpactLaw>,
    /// The direct solve's contact state after the last step, on the wheel and
    /// on the drum.
    pub direct_report: Option<ContactReport>,
    /// The direct solve's contact state on the drum after the last step.
    pub direct_drum_report: Option<ContactReport>,
    /// Half length of each segment's capsule core.
    pub half_core_m: Vec<f64>,
}

/// A rope point leaving the groove.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EscapeState {
    /// Segment index.
    pub segment: usize,
    /// Lateral offset from the groove mid-plane.
    pub lateral_m: f64,
}

/// The rope path from a drum's anchor to the sheave: the vertices of the rope
/// wound on the barrel and of the graded free span, and where the span meets the
/// sheave's pitch circle.
#[derive(Debug, Clone)]
struct DrumPath {
    /// Vertices from the anchor on the barrel to the last one of the span before
    /// the sheave.
    verts: Vec<[f64; 2]>,
    /// Angle on the sheave where the span meets it.
    phi_sheave: f64,
    /// Rope wrap on the barrel (rad).
    wrap_rad: f64,
    /// Radius of the rope's centre on the barrel.
    pitch_radius_m: f64,
    /// Index of the vertex where the span leaves the barrel.
    span_start: usize,
}

/// Where a straight run from `start` along the unit `dir` must begin so that its
/// first vertex lies one `pitch` from the last vertex `v` of an arc: the distance u
/// along the run with |start + u·dir − v| = pitch (the larger root).
fn pitch_along(v: [f64; 2], start: [f64; 2], dir: [f64; 2], pitch: f64) -> f64 {
    let w = [start[0] - v[0], start[1] - v[1]];
    let pq = dir[0] * w[0] + dir[1] * w[1];
    let q = w[0] * w[0] + w[1] * w[1] - pitch * pitch;
    -pq + (pq * pq - q).max(0.0).sqrt()
}

/// Lays the rope from a drum's anchor round the barrel (clockwise, its top
/// moving towards the sheave) and along the upper common tangent of the two
/// pitch circles towards the sheave (centre at the origin, pitch radius `rp`),
/// with `pitch` segments on the barrel and at both ends of the span.
fn drum_path(d: &DrumSpec, rp: f64, pitch: f64, rope_radius_m: f64) -> DrumPath {
    let c = d.centre;
    let rd = d.barrel_radius_m + rope_radius_m;
    // Vertices on the circle whose chords' midpoints lie on the pitch circle.
    let dphi = 2.0 * (pitch / (2.0 * rd)).atan();
    let rv = rd / (dphi / 2.0).cos();
    let rvs = rp / ((2.0 * (pitch / (2.0 * rp)).atan()) / 2.0).cos();
    // Upper common tangent of circle (c, rv) and circle (0, rvs): unit normal n
    // with n·(0 − c) = rv − rvs, on the upper side.
    let (dx, dz) = (-c[0], -c[1]);
    let l = (dx * dx + dz * dz).sqrt();
    let nu = dz.atan2(dx) + ((rv - rvs) / l).clamp(-1.0, 1.0).acos();
    let (nx, nz) = (nu.cos(), nu.sin());
    let t1 = [c[0] + rv * nx, c[1] + rv * nz];
    let t2 = [rvs * nx, rvs * nz];
    let wrap = d.wound_m / rd;
    let mut verts = vec![];
    let mut phi = nu + wrap;
    while phi >= nu {
        verts.push([c[0] + rv * phi.cos(), c[1] + rv * phi.sin()]);
        phi -= dphi;
    }
    let span_start = verts.len() - 1;
    // The span: from the tangent point t1 towards t2, the first vertex one pitch
    // from the last one on the barrel, then graded pitches.
    let span = ((t2[0] - t1[0]).powi(2) + (t2[1] - t1[1]).powi(2)).sqrt();
    let dir = [(t2[0] - t1[0]) / span, (t2[1] - t1[1]) / span];
    let mut u = pitch_along(verts[span_start], t1, dir, pitch);
    // Fine within 1 m of either end, growing by 30 % of the distance beyond.
    let grade = |u: f64| {
        let e = u.min(span - u);
        (pitch + 0.3 * (e - 1.0)).clamp(pitch, d.span_segment_m.max(pitch))
    };
    while u <= span {
        verts.push([t1[0] + dir[0] * u, t1[1] + dir[1] * u]);
        u += grade(u);
    }
    DrumPath {
        verts,
        phi_sheave: nu,
        wrap_rad: wrap,
        pitch_radius_m: rd,
        span_start,
    }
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
        .insert(crate::drum::body_builder(pose, d.inertia_kg_m2).build());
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
        // the wrap's load: onto the groove's flanks, where it wedges (measured,
        // 5.5 % of spurious friction in the capstan ratio), and into a drum's
        // barrel, where the wound rope lost two thirds of its tension.
        ip.contact_softness = SpringCoefficients::new(1000.0, 1.0);
        ip.static_contact_softness = SpringCoefficients::new(2000.0, 1.0);
        if spec.direct.is_some() {
            // rapier only moves the bodies and holds the wheel on its axle.
            ip.num_solver_iterations = 1;
            ip.num_internal_pgs_iterations = 1;
            ip.max_ccd_substeps = 0;
        }

        world
    }

    /// Builds the wheel into `world` and lays the rope from end A over the top to
    /// end B, each joint pre-stretched for the spec's initial tension.
    pub fn build(world: &mut PhysicsWorld, spec: &SheaveRigSpec) -> SheaveRig {
        let g = spec.geometry;
        let rp = g.pitch_radius_m;
        let pitch = spec.segment_length_m;
        // With a drum, leg 1 is the rope wound on it and the free span, which
        // leaves the drum and meets the sheave on their common upper tangent.
        let drum_path = spec.drum.map(|d| drum_path(&d, rp, pitch, g.rope_radius_m));
        let (mut phi_a, phi_b) = tangent_angles(spec.end_a.0, spec.end_b.0, rp);
        if let Some(dp) = &drum_path {
            phi_a = dp.phi_sheave;
        }
        let tau = std::f64::consts::TAU;
        let wrap = (phi_a - phi_b).rem_euclid(tau);
        let ta = [rp * phi_a.cos(), rp * phi_a.sin()];
        let tb = [rp * phi_b.cos(), rp * phi_b.sin()];
        let a = drum_path.as_ref().map_or(spec.end_a.0, |dp| dp.verts[0]);
        let b = spec.end_b.0;
        let dist =
            |p: [f64; 2], q: [f64; 2]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        let (l1, l3) = (dist(a, ta), dist(tb, b));
        // Axial strain of the initial tension: every segment is laid that much
        // shorter than its chord, so each joint starts stretched by T/K.
        let strain = spec.initial_tension_n.max(0.0) / (spec.axial_scale * spec.rope.ea());
        // Lay the joints (vertices) one pitch apart: up leg 1, round the wheel on
        // the circle whose chords' midpoints lie on the pitch circle, down leg 2.
        // End B lands on the last vertex, within a pitch of where asked.
        let mut verts: Vec<[f64; 2]> = match &drum_path {
            Some(dp) => dp.verts.clone(),
            None => {
                let mut v = vec![a];
                let d1 = [(ta[0] - a[0]) / l1, (ta[1] - a[1]) / l1];
                let mut u = pitch;
                while u <= l1 {
                    v.push([a[0] + d1[0] * u, a[1] + d1[1] * u]);
                    u += pitch;
                }
                v
            }
        };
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
        let mut u = pitch_along(verts[arc_end], tb, d2, pitch);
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

        let direct = spec.direct.is_some();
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
                        damping,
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
                    damping,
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
            damping,
        ));
        if direct {
            // rapier fills in mass properties at the first step; the direct solve
            // needs them before it.
            for &h in segments.iter().chain([&end_a, &end_b]) {
                world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
            }
        }
        let tangent_joints = [arc_start, arc_end];
        SheaveRig {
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
            direct: spec.direct,
            direct_report: None,
            direct_drum_report: None,
            half_core_m: half_core,
        }
    }

    /// The rope-on-wheel contact of the direct solve `chain` (which holds this
    /// rope), when the rig was built for it.
    fn direct_wheel(&self, chain: &DirectChain) -> Option<WheelContact> {
        let law = self.direct?;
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
        chain.wheel = self.direct_wheel(chain);
        chain.barrel = self.direct_barrel(chain);
        if let Some(d) = self.direct_drive() {
            chain.set_drive(d);
        }
    }

    /// The rope's contact with the drum's barrel and flanges in the direct solve
    /// `chain` (frictionless, as with rapier's contacts), when both are modelled.
    fn direct_barrel(&self, chain: &DirectChain) -> Option<WheelContact> {
        let (law, d) = (self.direct?, self.drum.as_ref()?);
        let mut law = law;
        law.friction = 0.0;
        let rb = d.spec.barrel_radius_m;
        let profile = GrooveProfile::drum(
            rb,
            d.spec.width_m / 2.0,
            rb + DRUM_FLANGE_HEIGHT_M,
            DRUM_FLANGE_THICKNESS_M,
        );
        Some(WheelContact::new(
            d.body,
            self.mount,
            false,
            d.spec.inertia_kg_m2,
            profile,
            self.geometry.rope_radius_m,
            law,
            self.candidates(chain),
            self.segment_length_m,
        ))
    }

    /// The drum's drive in the direct solve, when both are modelled.
    fn direct_drive(&self) -> Option<SpinDrive> {
        self.direct?;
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

    /// After a step of the direct solve `chain`: its contact reports.
    pub fn read_direct(&mut self, chain: &DirectChain) {
        self.direct_report = chain.wheel.as_ref().map(|w| w.report);
        self.direct_drum_report = chain.barrel.as_ref().map(|w| w.report);
    }

    /// Clears the forces on the rope's bodies before a step of the direct solve
    /// (which adds its own each step).
    pub fn clear_forces(&self, world: &mut PhysicsWorld) {
        for &h in self.segments.iter().chain(&self.ends) {
            if let Some(b) = world.bodies.get_mut(h) {
                b.reset_forces(false);
            }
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

    /// Holds the wheel and the rope on it (a braking motor on the wheel's joint,
    /// friction raised to 5 on the wheel), or frees both again.
    pub fn brake_wheel(&self, world: &mut PhysicsWorld, on: bool) {
        if let Some(h) = self.wheel_joint
            && let Some(j) = world.impulse_joints.get_mut(h, true)
            && let Some(r) = j.data.as_revolute_mut()
        {
            if on {
                r.set_motor_velocity(0.0, 1.0e7);
            } else {
                // Off the motor mask: a motor with a zero factor is a rigid velocity
                // constraint in rapier, which would keep the wheel braked.
                j.data.motor_axes.remove(JointAxesMask::ANG_X);
            }
        }
        if let Some(c) = world.colliders.get_mut(self.wheel_collider) {
            c.set_friction(if on { 5.0 } else { self.friction });
        }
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
        if let Some(r) = self.direct_report {
            return r;
        }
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
    /// The direct solve, when the spec asks for it.
    pub chain: Option<DirectChain>,
}

impl SheaveModel {
    /// Builds the model of `spec` in a new world.
    pub fn build(spec: &SheaveRigSpec) -> SheaveModel {
        let mut world = SheaveRig::world(spec);
        let rig = SheaveRig::build(&mut world, spec);
        let chain = spec.direct.map(|_| {
            let mut chain = DirectChain::new(&world, &[], &rig.joints);
            rig.attach_direct(&mut chain);
            chain
        });
        SheaveModel { world, rig, chain }
    }

    /// One step: the direct solve, if used, then rapier. Panics if the direct
    /// solve breaks down.
    pub fn step(&mut self) {
        if let Some(chain) = &mut self.chain {
            self.rig.clear_forces(&mut self.world);
            chain
                .apply(&mut self.world, &mut [], &mut self.rig.joints)
                .expect("the direct solve of the sheave model");
            self.rig.read_direct(chain);
        }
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
