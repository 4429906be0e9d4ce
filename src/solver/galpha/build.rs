//! Building the solve from the world: the chain's bodies (free or given), its
//! bushings and what the water does to each body.

use std::sync::Arc;

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};
use rapier3d_f64::prelude::*;

use super::element::{BushingLaw, Hydro, State};
use super::scheme::Scheme;
use super::{Body, Counts, GenAlphaLine, Given, nq};
use crate::math::v3;
use crate::rig::bushing::Bushing;
use crate::rig::{GenAlphaSpec, Rig};

impl GenAlphaLine {
    /// The solve of `rig`'s line (a kinematic top, the segments, the load) with
    /// the settings `spec`.
    pub fn new(rig: &Rig, spec: GenAlphaSpec) -> GenAlphaLine {
        let bushings: Vec<&Bushing> = rig.joints.iter().map(|j| &j.bushing).collect();
        let (handles, hydro) = line_bodies(rig, true);
        let mut s = GenAlphaLine::chain(&rig.world, &handles, &bushings, hydro, spec, 0);
        s.top_given = s.given.iter().position(|g| g.handle == rig.top);
        s
    }

    /// The solve of the chain `handles` (top to bottom; joint k, `bushings[k]`,
    /// joins bodies k and k + 1) with `hydro` on each body; the joints from
    /// `line_from` on are the line's. Dynamic bodies are free, the others given
    /// their motion.
    pub(super) fn chain(
        world: &PhysicsWorld,
        handles: &[RigidBodyHandle],
        bushings: &[&Bushing],
        hydro: Vec<Hydro>,
        spec: GenAlphaSpec,
        line_from: usize,
    ) -> GenAlphaLine {
        assert_eq!(
            handles.len(),
            bushings.len() + 1,
            "one joint between bodies"
        );
        for (k, b) in bushings.iter().enumerate() {
            assert!(
                b.upper == handles[k] && b.lower == handles[k + 1],
                "joint {k} joins bodies {k} and {}",
                k + 1
            );
        }
        let bodies: Vec<Body> = handles
            .iter()
            .zip(hydro)
            .enumerate()
            .map(|(k, (&h, hydro))| {
                let b = &world.bodies[h];
                let mp = &b.mass_properties().local_mprops;
                let free = b.is_dynamic();
                if free {
                    assert!(
                        mp.local_com.length() < 1e-12,
                        "centre of mass at the origin"
                    );
                }
                let p = mp.principal_inertia();
                let f = Matrix3::from(nq(mp.principal_inertia_local_frame).to_rotation_matrix());
                // The joint above hangs from its lower anchor, the one below from
                // its upper.
                let lever_m = [
                    k.checked_sub(1).map(|j| bushings[j].anchor_lower),
                    bushings.get(k).map(|j| j.anchor_upper),
                ]
                .into_iter()
                .flatten()
                .map(|a| a.length())
                .fold(0.0, f64::max);
                let inertia_local =
                    f * Matrix3::from_diagonal(&Vector3::new(p.x, p.y, p.z)) * f.transpose();
                let diagonal = inertia_local == Matrix3::from_diagonal(&inertia_local.diagonal());
                Body {
                    handle: h,
                    free,
                    mass_kg: b.mass(),
                    weight_kg: b.mass() * b.gravity_scale(),
                    lever_m,
                    inertia_local,
                    inertia_diag: diagonal.then(|| inertia_local.diagonal()),
                    hydro,
                }
            })
            .collect();
        let n = bodies.len();
        // 2/ω of the stiffest axial mode, a joint on its lighter free body.
        let omega_max = bushings
            .iter()
            .enumerate()
            .filter_map(|(k, j)| {
                let m = [&bodies[k], &bodies[k + 1]]
                    .iter()
                    .filter(|b| b.free)
                    .map(|b| b.mass_kg)
                    .reduce(f64::min)?;
                Some(2.0 * (j.stiffness[0] / m).sqrt())
            })
            .fold(0.0, f64::max);
        let given: Vec<Given> = bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| !b.free)
            .map(|(i, b)| Given {
                handle: b.handle,
                body: Some(i),
            })
            .collect();
        let free_ids: Arc<[usize]> = (0..n).filter(|&i| bodies[i].free).collect();
        let zero = State {
            x: Vector3::zeros(),
            q: UnitQuaternion::identity(),
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        };
        GenAlphaLine {
            scheme: Scheme::new(spec.rho_infinity),
            laws: bushings.iter().map(|j| BushingLaw::new(j)).collect(),
            gravity: v3(world.gravity),
            g_end: vec![zero; given.len()],
            g_now: vec![zero; given.len()],
            g_next: vec![zero; given.len()],
            g_step: Vec::new(),
            given_velocity: vec![None; given.len()],
            given,
            ext: vec![Vector6::zeros(); n],
            wheels: vec![],
            drum: None,
            line_from,
            top_given: None,
            free_ids,
            s0: vec![zero; n],
            vd0: vec![Vector6::zeros(); n],
            vd_prev: vec![Vector6::zeros(); n],
            a0: vec![Vector6::zeros(); n],
            vd1: vec![Vector6::zeros(); n],
            s1: vec![zero; n],
            theta: vec![Vector3::zeros(); n],
            taut: vec![true; n - 1],
            arms: vec![Default::default(); n - 1],
            tangents: Vec::new(),
            current: 0,
            work: vec![Vector6::zeros(); n],
            dir: vec![Vector6::zeros(); n],
            h: 0.0,
            started: false,
            line_slack: 0,
            sres: vec![],
            counts: Counts::default(),
            newton_tol: super::TOLERANCE,
            lte_m: 0.0,
            rate: 0.0,
            tmaps: vec![Matrix3::identity(); n],
            iw: vec![Matrix3::zeros(); n],
            stalled: false,
            event_step_s: if omega_max > 0.0 {
                2.0 / omega_max
            } else {
                f64::INFINITY
            },
            saved: Vec::new(),
            tolerance_m: spec.step_tolerance_m,
            level: 0,
            shortest_s: f64::INFINITY,
            over_tolerance: 0,
            h_last: 0.0,
            bodies,
        }
    }

    /// Adds a body the solve's terms follow (not one of the chain's); its slot
    /// among the given bodies.
    pub(super) fn follow(&mut self, handle: RigidBodyHandle) -> usize {
        let zero = State {
            x: Vector3::zeros(),
            q: UnitQuaternion::identity(),
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        };
        self.given.push(Given { handle, body: None });
        self.g_end.push(zero);
        self.g_now.push(zero);
        self.g_next.push(zero);
        self.given_velocity.push(None);
        self.given.len() - 1
    }
}

/// The line's bodies (its top when `with_top`, the segments, the load) and
/// what the water does to each.
pub(super) fn line_bodies(rig: &Rig, with_top: bool) -> (Vec<RigidBodyHandle>, Vec<Hydro>) {
    let top = with_top.then_some((rig.top, Hydro::None));
    let segments = rig
        .segments
        .iter()
        .map(|s| (s.body, Hydro::segment(rig.water, rig.rope_drag, s.length_m)));
    let load = (
        rig.load,
        Hydro::Load {
            water: rig.water,
            hydro: rig.load_hydro,
        },
    );
    top.into_iter().chain(segments).chain([load]).unzip()
}
