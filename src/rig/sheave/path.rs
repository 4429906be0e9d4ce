//! The rope's path laid at t = 0: over the top of the wheel, and from a drum's
//! anchor round its barrel to the sheave.

use super::spec::{DrumSpec, SheaveRopeSpec};

/// The rope path from a drum's anchor to the sheave: the vertices of the rope
/// wound on the barrel and of the graded free span, and where the span meets the
/// sheave's pitch circle.
#[derive(Debug, Clone)]
pub(super) struct DrumPath {
    /// Vertices from the anchor on the barrel to the last one of the span before
    /// the sheave.
    pub(super) verts: Vec<[f64; 2]>,
    /// Angle on the sheave where the span meets it.
    pub(super) phi_sheave: f64,
    /// Rope wrap on the barrel (rad).
    pub(super) wrap_rad: f64,
    /// Radius of the rope's centre on the barrel.
    pub(super) pitch_radius_m: f64,
    /// Index of the vertex where the span leaves the barrel.
    pub(super) span_start: usize,
}

/// Where a straight run from `start` along the unit `dir` must begin so that its
/// first vertex lies one `pitch` from the last vertex `v` of an arc: the distance u
/// along the run with |start + u·dir − v| = pitch (the larger root).
pub(super) fn pitch_along(v: [f64; 2], start: [f64; 2], dir: [f64; 2], pitch: f64) -> f64 {
    let w = [start[0] - v[0], start[1] - v[1]];
    let pq = dir[0] * w[0] + dir[1] * w[1];
    let q = w[0] * w[0] + w[1] * w[1] - pitch * pitch;
    -pq + (pq * pq - q).max(0.0).sqrt()
}

/// Lays the rope from a drum's anchor round the barrel (clockwise, its top
/// moving towards the sheave) and along the upper common tangent of the two
/// pitch circles towards the sheave (centre at the origin, pitch radius `rp`),
/// with `pitch` segments on the barrel and at both ends of the span.
pub(super) fn drum_path(d: &DrumSpec, rp: f64, pitch: f64, rope_radius_m: f64) -> DrumPath {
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

/// The rope's vertices (joint positions, wheel frame x–z) as laid at t = 0.
pub(super) struct RopePath {
    /// From end A (or the drum's anchor) over the wheel to end B.
    pub(super) verts: Vec<[f64; 2]>,
    /// Vertices where the arc on the wheel starts and ends.
    pub(super) arc_start: usize,
    pub(super) arc_end: usize,
    /// Wrap angle of the path on the wheel (rad).
    pub(super) wrap_rad: f64,
    /// The drum's part of it, when the drum is modelled.
    pub(super) drum: Option<DrumPath>,
}

/// Lays the joints (vertices) one pitch apart: up leg 1 (or round the drum and
/// along its free span), round the wheel on the circle whose chords' midpoints
/// lie on the pitch circle, down leg 2. End B lands on the last vertex, within a
/// pitch of where asked.
pub(super) fn rope_path(spec: &SheaveRopeSpec) -> RopePath {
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
    let dist = |p: [f64; 2], q: [f64; 2]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
    let (l1, l3) = (dist(a, ta), dist(tb, b));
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
    RopePath {
        verts,
        arc_start,
        arc_end,
        wrap_rad: wrap,
        drum: drum_path,
    }
}
