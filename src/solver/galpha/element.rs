//! The forces of the rope's elements at a state of the step, each from its
//! bodies' states alone: the bushing (Eq 11–12) between two bodies, and the
//! water's buoyancy and drag (Eq 8, Morison) on one. The integrator takes their
//! tangents by differentiating these functions.

use nalgebra::{UnitQuaternion, Vector3, Vector6};
use rapier3d_f64::math::{Pose, Rotation};
use rapier3d_f64::prelude::{PhysicsWorld, RigidBodyHandle};

use super::ForcePair;
use crate::env::hydro::{LoadHydro, RopeDrag, Water};
use crate::rig::bushing::Bushing;

mod jacobian;

/// A body's state: centre of mass and rotation, linear and angular velocity
/// (world axes; m, m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct State {
    pub(crate) x: Vector3<f64>,
    pub(crate) q: UnitQuaternion<f64>,
    pub(crate) v: Vector3<f64>,
    pub(crate) w: Vector3<f64>,
}

impl State {
    /// Gives body `h` of `world` these velocities, and this pose when `pose`.
    pub(crate) fn put(&self, world: &mut PhysicsWorld, h: RigidBodyHandle, pose: bool) {
        let to = crate::math::to_vector;
        let body = &mut world.bodies[h];
        if pose {
            let q = Rotation::from_xyzw(self.q.i, self.q.j, self.q.k, self.q.w);
            body.set_position(Pose::from_parts(to(&self.x), q), false);
        }
        body.set_linvel(to(&self.v), false);
        body.set_angvel(to(&self.w), false);
    }
}

/// A bushing's parameters in nalgebra's types.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BushingLaw {
    anchor_a: Vector3<f64>,
    anchor_b: Vector3<f64>,
    axis_a: Vector3<f64>,
    /// The inverse of the rest rotation, where it is not the identity.
    rest_inv: Option<UnitQuaternion<f64>>,
    /// Stiffness and damping, axial, shear, torsion, bending.
    k: [f64; 4],
    c: [f64; 4],
    slack_c: f64,
}

fn nq(q: rapier3d_f64::math::Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}

impl BushingLaw {
    pub(crate) fn new(b: &Bushing) -> BushingLaw {
        let v = crate::math::v3;
        let [kx, ks, _, kt, kb, _] = b.stiffness;
        let [cx, cs, _, ct, cb, _] = b.damping;
        BushingLaw {
            anchor_a: v(b.anchor_upper),
            anchor_b: v(b.anchor_lower),
            axis_a: v(b.axis_upper),
            rest_inv: Some(nq(b.rest_rotation).inverse())
                .filter(|r| r.coords != UnitQuaternion::<f64>::identity().coords),
            k: [kx, ks, kt, kb],
            c: [cx, cs, ct, cb],
            slack_c: b.slack_damping_n_s_m,
        }
    }

    /// The anchors' arms, the axis and the gap of bodies `a` (upper) and `b`.
    #[inline(always)]
    pub(crate) fn arms(&self, a: &State, b: &State) -> Arms {
        let (ra, rb) = (a.q * self.anchor_a, b.q * self.anchor_b);
        Arms {
            ra,
            rb,
            n: a.q * self.axis_a,
            delta: (b.x + rb) - (a.x + ra),
        }
    }

    /// The relative rotation of `b` from `a` away from rest, as a world
    /// rotation vector (the shorter way round; rad).
    #[inline(always)]
    fn bend(&self, a: &State, b: &State) -> Vector3<f64> {
        let rel = a.q.inverse() * b.q;
        let rel = self.rest_inv.map_or(rel, |r| rel * r);
        let rel = if rel.w < 0.0 {
            UnitQuaternion::new_unchecked(-rel.into_inner())
        } else {
            rel
        };
        a.q * super::scheme::log_so3(&rel)
    }

    /// The pair's geometry and rates at (`a`, `b`), shared by the forces and
    /// their Jacobian.
    #[inline(always)]
    fn geometry(&self, a: &State, b: &State, taut: bool) -> PairGeometry {
        self.geometry_at(&self.arms(a, b), a, b, taut)
    }

    /// [`Self::geometry`] from the pair's [`Arms`] at (`a`, `b`).
    #[inline(always)]
    fn geometry_at(&self, arms: &Arms, a: &State, b: &State, taut: bool) -> PairGeometry {
        let Arms { ra, rb, n, delta } = *arms;
        let p = ra + delta;
        // The velocity of b's anchor relative to the point of `a` there: what
        // the dashpot resists (zero in a rigid motion of the pair, and its force's
        // power never positive).
        let dd = (b.v + b.w.cross(&rb)) - (a.v + a.w.cross(&p));
        let [kx, ks, kt, kb] = self.k;
        let [cx, cs, ct, cb] = self.c;
        let (kx, cx) = if taut { (kx, cx) } else { (0.0, self.slack_c) };
        PairGeometry {
            ra,
            rb,
            n,
            delta,
            p,
            dd,
            k: [kx, ks, kt, kb],
            c: [cx, cs, ct, cb],
        }
    }

    /// The generalized forces (force, moment about the centre of mass) on `a`
    /// and on `b`. `taut`: the axial spring is engaged (else only the slack
    /// dashpot acts along the rope).
    pub(crate) fn forces(&self, a: &State, b: &State, taut: bool) -> (Vector6<f64>, Vector6<f64>) {
        self.forces_at(&self.arms(a, b), a, b, taut)
    }

    /// [`Self::forces`] from the pair's [`Arms`] at (`a`, `b`).
    #[inline(always)]
    pub(crate) fn forces_at(&self, arms: &Arms, a: &State, b: &State, taut: bool) -> ForcePair {
        let g = self.geometry_at(arms, a, b, taut);
        let (x, [kx, ks, kt, kb], [cx, cs, ct, cb]) = (g.n, g.k, g.c);
        // K·I + (k_axis − K)·x·xᵀ applied to u.
        let split = |u: &Vector3<f64>, along: f64, across: f64| {
            let ux = x * x.dot(u);
            ux * along + (u - ux) * across
        };
        let f = -(split(&g.delta, kx, ks) + split(&g.dd, cx, cs));
        let theta = self.bend(a, b);
        let t = -(split(&theta, kt, kb) + split(&(b.w - a.w), ct, cb));
        // The force acts on `a` where it acts on `b` (at b's anchor): with the
        // axial/shear split turning with `a`, that is the gradient of the
        // potential ½·δᵀ·K(x)·δ and keeps the pair's moment balanced.
        let mb = g.rb.cross(&f) + t;
        let ma = -(g.p.cross(&f) + t);
        (
            Vector6::new(-f.x, -f.y, -f.z, ma.x, ma.y, ma.z),
            Vector6::new(f.x, f.y, f.z, mb.x, mb.y, mb.z),
        )
    }
}

/// A bushing's anchor arms `ra`, `rb` from its bodies' centres (world, m), its
/// axis `n` (the upper body's) and the gap `delta` between the anchors.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Arms {
    ra: Vector3<f64>,
    rb: Vector3<f64>,
    n: Vector3<f64>,
    delta: Vector3<f64>,
}

impl Arms {
    /// The stretch along the rope (m).
    pub(crate) fn stretch(&self) -> f64 {
        self.delta.dot(&self.n)
    }
}

/// A bushing's two bodies at a state: the anchors' arms `ra`, `rb` (world, m),
/// the axis `n` (the upper body's), the gap `delta` between the anchors, the
/// lever `p` = ra + delta from a's centre to b's anchor, the anchors' relative
/// velocity `dd`, and the gains in use (axial, shear, torsion, bending; the
/// axial ones the slack dashpot's where the joint is slack).
struct PairGeometry {
    ra: Vector3<f64>,
    rb: Vector3<f64>,
    n: Vector3<f64>,
    delta: Vector3<f64>,
    p: Vector3<f64>,
    dd: Vector3<f64>,
    k: [f64; 4],
    c: [f64; 4],
}

/// What the water does to a body.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Hydro {
    /// Nothing (a body above the water is a segment with its centre dry).
    None,
    /// A rope segment of `length_m` along its local Y: buoyancy at its centre,
    /// Morison drag at the two Gauss points of its length; its buoyancy (N)
    /// and [`drag_gains`] kept ([`Hydro::segment`]).
    Segment {
        water: Water,
        length_m: f64,
        buoy_n: f64,
        gains: (f64, f64),
    },
    /// The load: buoyancy, its added mass's weight given back, and drag per
    /// world axis on its velocity ([`crate::env::hydro::load_force`]).
    Load { water: Water, hydro: LoadHydro },
}

/// Gauss–Legendre points of two-point quadrature on [−½, ½].
const GAUSS: f64 = 0.288_675_134_594_812_9; // 1 / (2√3)

/// The Morison drag on half a segment of `length_m` at its Gauss point `sign`
/// (±1), the segment at `s` with its axis `axis` and the drag's normal and
/// tangential gains `(kn, kt)` (N·s²/m²): the point's arm from the centre, its
/// velocity, that velocity's normal and tangential parts, and the force (N).
#[inline(always)]
fn gauss_drag(
    s: &State,
    axis: &Vector3<f64>,
    length_m: f64,
    (kn, kt): (f64, f64),
    sign: f64,
) -> [Vector3<f64>; 5] {
    let r = axis * (sign * GAUSS * length_m);
    let v = s.v + s.w.cross(&r);
    let vt = axis * v.dot(axis);
    let vn = v - vt;
    let f = -vn * (kn * vn.norm()) - vt * (kt * vt.norm());
    [r, v, vn, vt, f]
}

/// The gains (kn, kt) of [`gauss_drag`] for half a segment of `length_m`:
/// ½ρ·C_n·d·l/2 and ½ρ·C_t·πd·l/2.
fn drag_gains(water: &Water, drag: &RopeDrag, length_m: f64) -> (f64, f64) {
    let (d, pi, half) = (drag.diameter_m, std::f64::consts::PI, length_m / 2.0);
    (
        0.5 * water.rho * drag.cn * d * half,
        0.5 * water.rho * drag.ct * pi * d * half,
    )
}

impl Hydro {
    /// A rope segment of `length_m` in `water` with `drag`.
    pub(crate) fn segment(water: Water, drag: RopeDrag, length_m: f64) -> Hydro {
        let (d, pi) = (drag.diameter_m, std::f64::consts::PI);
        Hydro::Segment {
            water,
            length_m,
            buoy_n: water.rho * water.g * pi * d * d / 4.0 * length_m,
            gains: drag_gains(&water, &drag, length_m),
        }
    }

    /// The generalized force on a body at `s`.
    pub(crate) fn force(&self, s: &State) -> Vector6<f64> {
        match *self {
            Hydro::None => Vector6::zeros(),
            Hydro::Segment {
                water,
                length_m,
                buoy_n,
                gains,
                ..
            } => {
                if s.x.z > water.surface_z {
                    return Vector6::zeros();
                }
                let axis = s.q * Vector3::y();
                let mut out = Vector6::new(0.0, 0.0, buoy_n, 0.0, 0.0, 0.0);
                for sign in [-1.0, 1.0] {
                    let [r, _, _, _, f] = gauss_drag(s, &axis, length_m, gains, sign);
                    let m = r.cross(&f);
                    out += Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
                }
                out
            }
            Hydro::Load { water, hydro } => {
                let v = crate::math::to_vector(&s.v);
                let f = crate::math::v3(crate::env::hydro::load_force(&water, &hydro, v));
                Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    fn law() -> BushingLaw {
        BushingLaw {
            anchor_a: Vector3::new(0.0, -10.0, 0.0),
            anchor_b: Vector3::new(0.0, 10.0, 0.0),
            axis_a: -Vector3::y(),
            rest_inv: None,
            k: [5.6e6, 1.6e6, 0.0, 0.0],
            c: [1.0e3, 1.0e3, 0.0, 0.0],
            slack_c: 1.0e3,
        }
    }

    /// Two segments bent, twisted and pulled apart (or pushed together: `gap`
    /// along the upper axis, m), moving.
    fn pair(gap: f64) -> (State, State) {
        let qa = UnitQuaternion::from_scaled_axis(Vector3::new(0.05, -0.02, 0.1));
        let qb = UnitQuaternion::from_scaled_axis(Vector3::new(-0.08, 0.03, 0.2));
        let a = State {
            x: Vector3::new(1.0, 2.0, -3.0),
            q: qa,
            v: Vector3::new(0.3, -0.1, 0.2),
            w: Vector3::new(0.01, 0.02, -0.03),
        };
        let pa = a.x + qa * Vector3::new(0.0, -10.0, 0.0);
        let pb = pa + qa * Vector3::new(0.004, -gap, -0.003);
        let b = State {
            x: pb - qb * Vector3::new(0.0, 10.0, 0.0),
            q: qb,
            v: Vector3::new(-0.2, 0.4, 0.1),
            w: Vector3::new(-0.02, 0.01, 0.04),
        };
        (a, b)
    }

    /// The pair's forces have no net moment (about any point): the bushing is
    /// internal to the rope. Applying the force on the upper body at its own
    /// anchor, 0.2–0.5 m from the lower's, left a couple of gap × force.
    #[test]
    fn bushing_forces_balance_moments() {
        for (gap, taut) in [(0.02, true), (-0.5, false), (-0.2, true)] {
            let (a, b) = pair(gap);
            let (fa, fb) = law().forces(&a, &b, taut);
            let f = |g: &Vector6<f64>| Vector3::new(g[0], g[1], g[2]);
            let m = |g: &Vector6<f64>| Vector3::new(g[3], g[4], g[5]);
            let net_force = f(&fa) + f(&fb);
            let net_moment = a.x.cross(&f(&fa)) + m(&fa) + b.x.cross(&f(&fb)) + m(&fb);
            let scale = f(&fb).norm() * 20.0;
            assert!(net_force.norm() < 1e-9 * scale, "{net_force}");
            assert!(
                net_moment.norm() < 1e-9 * scale,
                "gap {gap}: {net_moment} of {scale}"
            );
        }
    }

    /// With no damping the spring's moment on the upper body is minus the
    /// derivative of its energy ½·δᵀ·K(x)·δ under a rotation of that body (the
    /// axial direction turning with it), by central differences; 1e-6 relative.
    #[test]
    fn bushing_spring_is_the_gradient_of_its_energy() {
        let mut l = law();
        l.c = [0.0; 4];
        l.slack_c = 0.0;
        for (gap, taut) in [(0.02, true), (-0.5, false)] {
            let (a, b) = pair(gap);
            let energy = |qa: UnitQuaternion<f64>| {
                let d = (b.x + b.q * l.anchor_b) - (a.x + qa * l.anchor_a);
                let x = qa * l.axis_a;
                let (kx, ks) = (if taut { l.k[0] } else { 0.0 }, l.k[1]);
                let dx = x.dot(&d);
                0.5 * (ks * (d.norm_squared() - dx * dx) + kx * dx * dx)
            };
            let (fa, _) = l.forces(&a, &b, taut);
            let h = 1e-6;
            for axis in 0..3 {
                let mut e = Vector3::zeros();
                e[axis] = h;
                let up = energy(UnitQuaternion::from_scaled_axis(e) * a.q);
                let down = energy(UnitQuaternion::from_scaled_axis(-e) * a.q);
                let dv = -(up - down) / (2.0 * h);
                let moment = fa[3 + axis];
                let scale = fa.fixed_rows::<3>(3).norm().max(1.0);
                assert!(
                    (moment - dv).abs() < 1e-6 * scale,
                    "gap {gap}, axis {axis}: {moment} vs {dv}"
                );
            }
        }
    }

    /// `s` moved by `h` along variable `col` of (position, rotation exp(φ)·q,
    /// velocity, angular velocity), three each.
    fn nudged(s: &State, col: usize, h: f64) -> State {
        let (j, dx, dv) = if col < 6 {
            (col, h, 0.0)
        } else {
            (col - 6, 0.0, h)
        };
        super::super::tangent::perturbed(s, j, dx, dv, &Matrix3::identity())
    }

    /// The closed-form Jacobian is the forces' own derivative: central
    /// differences of [`BushingLaw::forces`] along each position, rotation
    /// (exp(φ)·q), velocity and angular velocity, bent, twisted, taut and
    /// slack, moving, with and without a rest rotation. The forces are linear
    /// in the stiffnesses and dashpots, so each is tested alone (and all
    /// together): no term hides under a larger one. Within 1e-6 of each 3×3
    /// sub-block's largest entry, plus the differences' round-off (1e-13 of
    /// the largest force over the step).
    #[test]
    fn bushing_jacobian_is_the_forces_derivative() {
        let mut all = law();
        all.k = [5.6e6, 1.6e6, 3.0e3, 7.0e3];
        all.c = [2.0e3, 1.0e3, 50.0, 20.0];
        all.slack_c = 3.0e3;
        let mut laws = vec![all];
        for i in 0..9 {
            let mut one = all;
            one.k = [0.0; 4];
            one.c = [0.0; 4];
            one.slack_c = 0.0;
            match i {
                0..4 => one.k[i] = all.k[i],
                4..8 => one.c[i - 4] = all.c[i - 4],
                _ => one.slack_c = all.slack_c,
            }
            laws.push(one);
        }
        let turned = UnitQuaternion::from_scaled_axis(Vector3::new(0.1, -0.05, 0.2)).inverse();
        let rested: Vec<BushingLaw> = laws
            .iter()
            .map(|l| BushingLaw {
                rest_inv: Some(turned),
                ..*l
            })
            .collect();
        for law in laws.into_iter().chain(rested) {
            for (gap, taut) in [(0.02, true), (-0.5, false), (-0.2, true)] {
                let (a, b) = pair(gap);
                let j = law.jacobian(&a, &b, taut);
                let (fa, fb) = law.forces(&a, &b, taut);
                let h = 1e-6;
                let floor = 1e-13 * fa.amax().max(fb.amax()) / h;
                for q in 0..2 {
                    for col in 0..12 {
                        let moved = |sign: f64| {
                            let mut s = [a, b];
                            s[q] = nudged(&s[q], col, sign * h);
                            law.forces(&s[0], &s[1], taut)
                        };
                        let (up, down) = (moved(1.0), moved(-1.0));
                        for p in 0..2 {
                            let want =
                                if p == 0 { up.0 - down.0 } else { up.1 - down.1 } / (2.0 * h);
                            let m = if col < 6 { &j.k[p][q] } else { &j.c[p][q] };
                            let c0 = 3 * ((col % 6) / 3);
                            for r0 in [0, 3] {
                                let block = m.fixed_view::<3, 3>(r0, c0).amax();
                                let got = m.fixed_view::<3, 1>(r0, col % 6);
                                let err = (got - want.fixed_rows::<3>(r0)).amax();
                                assert!(
                                    err <= 1e-6 * block + floor,
                                    "gap {gap}: rows {r0}.. of the force on {p} by body {q}'s \
                                     variable {col}: {got} vs {}",
                                    want.fixed_rows::<3>(r0)
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    /// The segment's water Jacobian is its force's derivative (central
    /// differences along rotation, velocity and angular velocity; position
    /// moves nothing under water), spinning and sliding; 1e-6 of each block.
    #[test]
    fn water_jacobian_is_the_forces_derivative() {
        let water = Water {
            rho: 1025.0,
            g: 9.81,
            surface_z: 0.0,
        };
        let drag = RopeDrag {
            diameter_m: 0.032,
            cn: 1.2,
            ct: 0.008,
        };
        let hydro = Hydro::segment(water, drag, 20.0);
        let (a, _) = pair(0.02);
        let (k, c) = hydro.jacobian(&a).expect("under water");
        let h = 1e-6;
        for col in 0..12 {
            let moved = |sign: f64| hydro.force(&nudged(&a, col, sign * h));
            let want = (moved(1.0) - moved(-1.0)) / (2.0 * h);
            let m = if col < 6 { &k } else { &c };
            let got = m.column(col % 6).into_owned();
            let scale = m.amax().max(1.0);
            assert!(
                (got - want).amax() < 1e-6 * scale,
                "variable {col}: {got} vs {want}"
            );
        }
    }

    /// The dashpots never give the pair power (Σ F·v + M·ω ≤ 0) and resist no
    /// rigid motion of it (zero power, zero force).
    #[test]
    fn bushing_dashpots_dissipate() {
        let mut l = law();
        l.k = [0.0; 4];
        l.c = [1.0e3, 1.0e3, 50.0, 20.0];
        let power = |a: &State, b: &State, taut: bool| {
            let (fa, fb) = l.forces(a, b, taut);
            let p = |g: &Vector6<f64>, s: &State| {
                Vector3::new(g[0], g[1], g[2]).dot(&s.v) + Vector3::new(g[3], g[4], g[5]).dot(&s.w)
            };
            (p(&fa, a) + p(&fb, b), fb.norm())
        };
        for (gap, taut) in [(0.02, true), (-0.5, false), (-0.2, true)] {
            let (a, b) = pair(gap);
            let (p, _) = power(&a, &b, taut);
            assert!(p <= 0.0, "gap {gap}: power {p} W");
            // The pair turning and moving as one rigid body.
            let (w, v0) = (Vector3::new(0.2, -0.1, 0.3), Vector3::new(1.0, 0.5, -0.2));
            let rigid = |s: State| State {
                v: v0 + w.cross(&s.x),
                w,
                ..s
            };
            let (p, f) = power(&rigid(a), &rigid(b), taut);
            assert!(
                p.abs() < 1e-9 && f < 1e-9,
                "gap {gap}: rigid motion, power {p} W, force {f}"
            );
        }
    }
}
