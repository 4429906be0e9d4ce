//! The line in rapier's world built from a [`LineSpec`]: a kinematic top (the hoisting
//! point B, or a bare line's top), a chain of capsule rope segments joined by 6-DOF
//! bushing joints (Eq 11–12), and the load.
//!
//! Every body has the rotation q₀ that maps its local +Y (the capsule axis) to
//! world +Z; world z is up. Joint frames have their x axis along local −Y (down
//! the rope), so the axial coordinate of a joint is its stretch.

use rapier3d_f64::prelude::*;

use super::body::q0;
use super::bushing::{GenAlphaSpec, LineSolver};
use super::bushing::{JointAxial, RopeJoint, axial_force, joint_axial, make_joint};
use crate::env::hydro::{LoadHydro, RopeDrag, Water, load_force, segment_force};
use crate::rope::RopeProps;
use crate::rope::plan::{SegmentPlan, segment_lengths};

/// One rope segment.
#[derive(Debug, Clone, Copy)]
pub struct Segment {
    /// rapier body.
    pub body: RigidBodyHandle,
    /// Unstretched length.
    pub length_m: f64,
}

/// A rapier world's integration parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldSpec {
    /// Gravity (m/s², downwards).
    pub gravity_m_s2: f64,
    /// Time step (s).
    pub dt_s: f64,
    /// rapier substeps per step.
    pub substeps: usize,
    /// PGS iterations per substep.
    pub pgs_iterations: usize,
    /// Stabilization iterations per substep.
    pub stabilization_iterations: usize,
}

/// The load at the line's end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadSpec {
    /// Box size x, y, z (m).
    pub size_m: [f64; 3],
    /// Height of the line's attachment above the box's centre (m).
    pub attachment_height_m: f64,
    /// Mass in air (kg).
    pub mass_kg: f64,
    /// Weight in water (N).
    pub submerged_weight_n: f64,
}

/// What the line is built from: plain parameters, lowered from a scene by
/// [`crate::model::lower`].
#[derive(Debug, Clone, PartialEq)]
pub struct LineSpec {
    /// The world's integration parameters (used when the line has a world of its
    /// own).
    pub world: WorldSpec,
    /// The rope's section and material.
    pub rope: RopeProps,
    /// How the rope is cut into segments.
    pub plan: SegmentPlan,
    /// Rope length from the top to the load (m).
    pub length_m: f64,
    /// Whether the line starts stretched to static equilibrium.
    pub prestretch: bool,
    /// The generalized-α solve's settings (used with
    /// [`LineSolver::GeneralizedAlpha`]).
    pub galpha: GenAlphaSpec,
    /// Whether a slack joint keeps its axial dashpot (MoorDyn's convention).
    pub slack_damping: bool,
    /// Who solves the bushings: rapier's joints, or the implicit solve (then they
    /// are force elements).
    pub solver: LineSolver,
    /// The water.
    pub water: Water,
    /// The rope's drag.
    pub rope_drag: RopeDrag,
    /// The load.
    pub load: LoadSpec,
    /// The load's hydrodynamics.
    pub load_hydro: LoadHydro,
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
    /// Whether the bushings are force elements of an implicit solve
    /// ([`crate::solver::implicit`]) rather than rapier joints.
    pub implicit: bool,
    /// Who solves the line.
    pub solver: LineSolver,
    /// The generalized-α solve's settings.
    pub galpha: GenAlphaSpec,
    /// The top's velocity at the end of the next step (m/s), when the driver
    /// knows it ([`Rig::set_top_motion`]); else the solve takes the mean over
    /// the step from the target pose.
    pub top_velocity: Option<Vector>,
}

impl Rig {
    /// Builds the world with the top at `top` (world position at rest) and the rope
    /// hanging straight down from it, pre-stretched to static equilibrium unless the
    /// spec says otherwise.
    pub fn build(spec: &LineSpec, top: Vector) -> Rig {
        let w = &spec.world;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -w.gravity_m_s2);
        world.integration_parameters.dt = w.dt_s;
        world.integration_parameters.num_solver_iterations = w.substeps;
        world.integration_parameters.num_internal_pgs_iterations = w.pgs_iterations;
        world
            .integration_parameters
            .num_internal_stabilization_iterations = w.stabilization_iterations;
        // The line has no colliders, so rapier's CCD has nothing to do; its per-body
        // checks cost 3 µs a step on 51 bodies, a third of an empty step
        // (`cargo bench --bench sim -- "rapier floor"`).
        world.integration_parameters.max_ccd_substeps = 0;
        let top_body = world.bodies.insert(
            RigidBodyBuilder::kinematic_position_based()
                .pose(Pose::from_parts(top, q0()))
                .build(),
        );
        Self::build_hanging(spec, world, top_body, top, spec.length_m, false)
    }

    /// Builds the line into `world` (whose integration parameters it keeps),
    /// hanging `length_m` of the spec's rope straight down from the dynamic body
    /// `top_body`, whose centre is at `top`: one chain with what holds that body
    /// (the rope over the sheave, [`crate::rig::sheave`]). `above_implicit`: that
    /// rope's joints are force elements of the implicit solve, which then spans
    /// them and the line.
    pub fn build_hanging(
        spec: &LineSpec,
        mut world: PhysicsWorld,
        top_body: RigidBodyHandle,
        top: Vector,
        length_m: f64,
        above_implicit: bool,
    ) -> Rig {
        let rope = spec.rope;
        let water = spec.water;
        let load = &spec.load;
        let load_hydro = spec.load_hydro;
        let lengths = segment_lengths(&spec.plan, length_m);
        let n = lengths.len();

        // Elastic length per joint: half of each neighbouring segment.
        let mut elastic = vec![0.0; n + 1];
        for (i, &l) in lengths.iter().enumerate() {
            elastic[i] += l / 2.0;
            elastic[i + 1] += l / 2.0;
        }
        // Static tension per joint: load plus the submerged rope below it, using
        // the unstretched geometry to decide what is under water.
        let load_wet = load.submerged_weight_n;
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
        let stiff: Vec<[f64; 6]> = elastic.iter().map(|&l| rope.bushing_stiffness(l)).collect();
        let stretch: Vec<f64> = (0..=n)
            .map(|j| {
                if spec.prestretch {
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
        let kinematic_top = !world.bodies[top_body].is_dynamic();
        let direct = (spec.solver == LineSolver::Direct && (above_implicit || kinematic_top))
            || (spec.solver == LineSolver::GeneralizedAlpha && (above_implicit || kinematic_top));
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
                rope.bushing_damping(elastic[i]),
            ));
            segments.push(Segment { body, length_m: l });
            upper = body;
            upper_anchor = -anchor;
        }
        // The load hangs from the last segment at its attachment (by default its
        // top face).
        let [sx, sy, sz] = load.size_m;
        let hang = load.attachment_height_m;
        z -= stretch[n];
        let load_static_z = z - hang;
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
            Vector::new(0.0, hang, 0.0),
            elastic[n],
            stiff[n],
            rope.bushing_damping(elastic[n]),
        ));
        if spec.slack_damping {
            for jt in &mut joints {
                jt.bushing.slack_damping_n_s_m = jt.bushing.damping[0];
            }
        }
        // rapier fills in mass properties at the first step; the direct solve
        // needs them before it.
        for h in segments.iter().map(|s| s.body).chain([load_body]) {
            world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
        }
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
            rope_drag: spec.rope_drag,
            implicit: direct && spec.solver == LineSolver::Direct,
            solver: if direct {
                spec.solver
            } else {
                LineSolver::Rapier
            },
            galpha: spec.galpha,
            top_velocity: None,
        }
    }

    /// Axial stretch, its rate and the tension of joint `j`.
    pub fn axial(&self, j: usize) -> JointAxial {
        let jt = &self.joints[j];
        let mut a = joint_axial(&self.world, jt);
        // rapier gives the kinematic top the mean velocity over the step; the
        // generalized-α solve holds the top's velocity at the step's end, and its
        // dashpot read with the mean would be first order in dt.
        let top = &self.world.bodies[self.top];
        if let (LineSolver::GeneralizedAlpha, Some(v), true) =
            (self.solver, self.top_velocity, jt.bushing.upper == self.top)
            && !top.is_dynamic()
        {
            let axis = top.rotation() * jt.bushing.axis_upper;
            a.rate_m_s += (top.linvel() - v).dot(axis);
            a.tension_n = axial_force(&jt.bushing, a.stretch_m, a.rate_m_s);
        }
        a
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

    /// Moves the kinematic top to `p`, at velocity `v`, by the end of the next
    /// step.
    pub fn set_top_motion(&mut self, p: Vector, v: Vector) {
        self.set_top_target(p);
        self.top_velocity = Some(v);
    }

    /// Moves the kinematic top to `p` by the end of the next step.
    pub fn set_top_target(&mut self, p: Vector) {
        self.world.bodies[self.top].set_next_kinematic_position(Pose::from_parts(p, q0()));
    }
}
