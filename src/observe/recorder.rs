//! The rerun recorder: every run can be written to an `.rrd` file on the
//! `sim_time` timeline, to replay in the rerun viewer (`rerun-sdk==0.36.3`).
//!
//! Entity paths: `world/ship` (pose per frame; `hull`, `a_frame`, `sheave`,
//! `drum`, `deck` and `lead` below it, static), `world/sea` (static), `world/rope/segments` (capsules
//! logged once, one batched `InstancePoses3D` per frame), `world/rope/centerline`
//! (coloured by tension) with its first and last metres again as `world/rope/top`
//! and `world/rope/bottom` (for the close-ups, [`super::layout`]), `world/load`,
//! `plots/...` (scalars) and `events` (text log). The recorder only reads the simulation: results are the same with or
//! without it.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use nalgebra::Vector3;

use crate::env::vessel::ShipState;

/// What the recording draws, lowered from a scene
/// ([`crate::model::lower::stage`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Rope diameter (m).
    pub rope_diameter_m: f64,
    /// The load box's size x, y, z (m).
    pub load_size_m: [f64; 3],
    /// The ship and its winch (none for a bare line).
    pub ship: Option<ShipStage>,
    /// Whether the sheave contact model runs (its `plots/sheave/...` series exist).
    pub sheave_contact: bool,
    /// Whether AHC runs (`ahc.mode` not off): only then is the compensation
    /// efficiency plotted.
    pub ahc: bool,
}

/// The ship, A-frame, sheave and drum as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipStage {
    /// Hull length, beam and draft (m).
    pub length_m: f64,
    /// Beam (m).
    pub beam_m: f64,
    /// Draft (m).
    pub draft_m: f64,
    /// A-frame pivot A in the ship frame (m).
    pub a: Vector3<f64>,
    /// The sheave's groove: depth and radius as ratios of the rope diameter, and
    /// the throat angle (degrees).
    pub sheave: SheaveStage,
    /// Drum width between flanges (m).
    pub drum_width_m: f64,
    /// What moves with the payout.
    pub winch: WinchStage,
}

/// The sheave's groove as drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SheaveStage {
    /// Groove depth / rope diameter.
    pub groove_depth_ratio: f64,
    /// Groove radius / rope diameter.
    pub groove_radius_ratio: f64,
    /// Angle between the flanks (degrees).
    pub throat_angle_deg: f64,
}

/// The parts that turn with the payout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinchStage {
    /// A-frame tip B in the ship frame (m).
    pub b: Vector3<f64>,
    /// Sheave pitch radius (m).
    pub sheave_radius_m: f64,
    /// Drum axle in the ship frame (m).
    pub drum_position_m: [f64; 3],
    /// Drum barrel radius (m).
    pub drum_radius_m: f64,
}

/// Timeline name.
pub const TIMELINE: &str = "sim_time";

/// A recording in progress, written to a temporary name and renamed on `finish`.
pub struct Recorder {
    rec: rerun::RecordingStream,
    tmp: PathBuf,
    path: PathBuf,
    /// Steps between frames.
    pub every: u64,
    static_tension_n: f64,
    /// The winch's geometry, for its frames (none for a bare line).
    winch: Option<WinchStage>,
    /// Running sums for the compensation efficiency (Welford): n, mean and M2 of
    /// B's heave, mean and M2 of the load's displacement.
    comp: (f64, f64, f64, f64, f64),
    /// Whether AHC runs (else no efficiency is logged).
    ahc: bool,
}

fn err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Other(format!("{}: rerun recording: {e}", path.display()))
}

fn v3(p: [f64; 3]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, p[2] as f32]
}

/// Quaternion (x, y, z, w) of the ship attitude R_z(yaw)·R_y(pitch)·R_x(roll).
fn ship_quat(s: &ShipState) -> [f32; 4] {
    let (sp, cp) = (s.pitch[0] / 2.0).sin_cos();
    let (sr, cr) = (s.roll[0] / 2.0).sin_cos();
    // q = q_y(pitch) ⊗ q_x(roll)
    let [x, y, z, w] = [cp * sr, sp * cr, -sp * sr, cp * cr];
    // q_z(yaw) ⊗ q, (sy·k + cy)(x·i + y·j + z·k + w), when the ship yaws.
    let [x, y, z, w] = if s.yaw[0] == 0.0 {
        [x, y, z, w]
    } else {
        let (sy, cy) = (s.yaw[0] / 2.0).sin_cos();
        [
            cy * x - sy * y,
            cy * y + sy * x,
            cy * z + sy * w,
            cy * w - sy * z,
        ]
    };
    [x as f32, y as f32, z as f32, w as f32]
}

impl Recorder {
    /// Opens a recording at `path` and logs the static geometry and the layout.
    /// `segment_lengths` are the rope capsules (empty for the rigid rope).
    pub fn create(
        path: &Path,
        stage: &Stage,
        segment_lengths: &[f64],
        static_tension_n: f64,
        dt: f64,
        fps: f64,
    ) -> Result<Self> {
        let tmp = path.with_extension("rrd.partial");
        let blueprint =
            super::layout::blueprint(stage.ship.is_some(), stage.sheave_contact, stage.ahc);
        // Chunks cut by size and row count alone, not by the wall clock (rerun's
        // default flushes every 200 ms): the same run gives the same chunks, so
        // `rerun rrd compare` finds two recordings of it the same.
        let batching = rerun::log::ChunkBatcherConfig {
            flush_tick: std::time::Duration::MAX,
            flush_num_rows: 1024,
            ..rerun::log::ChunkBatcherConfig::DEFAULT
        };
        let rec = rerun::RecordingStreamBuilder::new("ahcsim")
            .batcher_config(batching)
            .with_blueprint(blueprint)
            .save(&tmp)
            .map_err(|e| err(path, e))?;
        let r = Recorder {
            rec,
            tmp,
            path: path.to_path_buf(),
            every: ((1.0 / fps) / dt).round().max(1.0) as u64,
            static_tension_n,
            winch: stage.ship.as_ref().map(|s| s.winch),
            comp: (0.0, 0.0, 0.0, 0.0, 0.0),
            ahc: stage.ahc,
        };
        r.log_static(stage, segment_lengths)
            .map_err(|e| err(path, e))?;
        Ok(r)
    }

    fn log_static(
        &self,
        stage: &Stage,
        segment_lengths: &[f64],
    ) -> rerun::RecordingStreamResult<()> {
        let rec = &self.rec;
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        rec.log_static(
            "world/axes",
            &rerun::Arrows3D::from_vectors([
                [10.0f32, 0.0, 0.0],
                [0.0, 10.0, 0.0],
                [0.0, 0.0, 10.0],
            ])
            .with_colors([
                rerun::Color::from_rgb(220, 60, 60),
                rerun::Color::from_rgb(60, 200, 60),
                rerun::Color::from_rgb(60, 90, 230),
            ]),
        )?;
        let sea_half = if stage.ship.is_none() { 30.0 } else { 80.0 };
        rec.log_static(
            "world/sea",
            &rerun::Boxes3D::from_centers_and_half_sizes(
                [[0.0f32, 0.0, -0.05]],
                [[sea_half, sea_half, 0.05]],
            )
            .with_colors([rerun::Color::from_unmultiplied_rgba(40, 110, 190, 90)])
            .with_fill_mode(rerun::FillMode::Solid),
        )?;
        let radius = (stage.rope_diameter_m / 2.0) as f32;
        if !segment_lengths.is_empty() {
            // Capsule length excludes the two hemispherical caps.
            let lengths: Vec<f32> = segment_lengths
                .iter()
                .map(|&l| (l as f32 - 2.0 * radius).max(0.0))
                .collect();
            let radii = vec![radius.max(0.05); lengths.len()];
            rec.log_static(
                "world/rope/segments",
                &rerun::Capsules3D::from_lengths_and_radii(lengths, radii)
                    .with_colors([rerun::Color::from_rgb(90, 90, 90)]),
            )?;
        }
        let [sx, sy, sz] = stage.load_size_m;
        rec.log_static(
            "world/load",
            &rerun::Boxes3D::from_half_sizes([[sx as f32 / 2.0, sy as f32 / 2.0, sz as f32 / 2.0]])
                .with_colors([rerun::Color::from_rgb(230, 160, 40)])
                .with_fill_mode(rerun::FillMode::Solid),
        )?;
        if let Some(v) = &stage.ship {
            let (pa, pb) = (v.a, v.winch.b);
            let rig = super::layout::Rig {
                a: v.a,
                b: v.winch.b,
                sheave_radius_m: v.winch.sheave_radius_m,
                drum_position_m: v.winch.drum_position_m,
                drum_radius_m: v.winch.drum_radius_m,
                length_m: v.length_m,
                beam_m: v.beam_m,
            };
            let (centre, half) = super::layout::deck_slab(&rig);
            rec.log_static(
                "world/ship/deck",
                &rerun::Boxes3D::from_centers_and_half_sizes([centre], [half])
                    .with_colors([rerun::Color::from_rgb(150, 140, 120)])
                    .with_fill_mode(rerun::FillMode::Solid),
            )?;
            rec.log_static(
                "world/ship/lead",
                &rerun::LineStrips3D::new([super::layout::lead(&rig)])
                    .with_radii([(stage.rope_diameter_m / 2.0).max(0.04) as f32])
                    .with_colors([rerun::Color::from_rgb(40, 40, 40)]),
            )?;
            // Hull box: from the bow (x = −L/2) to the stern, keel at −draft, 3 m freeboard.
            rec.log_static(
                "world/ship/hull",
                &rerun::Boxes3D::from_centers_and_half_sizes(
                    [[0.0f32, 0.0, (1.5 - v.draft_m / 2.0) as f32]],
                    [[
                        (v.length_m / 2.0) as f32,
                        (v.beam_m / 2.0) as f32,
                        ((3.0 + v.draft_m) / 2.0) as f32,
                    ]],
                )
                .with_colors([rerun::Color::from_unmultiplied_rgba(200, 200, 210, 120)]),
            )?;
            rec.log_static(
                "world/ship/a_frame",
                &rerun::LineStrips3D::new([
                    [v3([pa.x, -2.0, pa.z]), v3([pb.x, -2.0, pb.z])],
                    [v3([pa.x, 2.0, pa.z]), v3([pb.x, 2.0, pb.z])],
                    [v3([pb.x, -2.0, pb.z]), v3([pb.x, 2.0, pb.z])],
                ])
                .with_radii([0.15f32])
                .with_colors([rerun::Color::from_rgb(230, 120, 30)]),
            )?;
            // Cylinders run along local z: turn them onto the ship's y axis. Sheave
            // and drum are drawn about their own centres (`wheel` below an entity
            // that carries the position and the spin), with a spoke to show rotation.
            let axis_y = rerun::Quaternion::from_xyzw([-(0.5f32.sqrt()), 0.0, 0.0, 0.5f32.sqrt()]);
            let d_rope = stage.rope_diameter_m;
            let sh = &v.sheave;
            let r_pitch = v.winch.sheave_radius_m;
            let depth = sh.groove_depth_ratio * d_rope;
            let groove_r = sh.groove_radius_ratio * d_rope;
            // Groove: bottom cylinder at the pitch radius less the rope radius; the
            // flanks open at the throat angle up to the flange tips.
            let throat = (sh.throat_angle_deg.to_radians() / 2.0).tan();
            let half_w_top = groove_r + depth * throat;
            let flange_t = 0.04f64.max(0.5 * d_rope);
            rec.log_static(
                "world/ship/sheave/wheel",
                &rerun::Cylinders3D::from_lengths_and_radii(
                    [2.0 * groove_r as f32, flange_t as f32, flange_t as f32],
                    [
                        (r_pitch - d_rope / 2.0) as f32,
                        (r_pitch - d_rope / 2.0 + depth) as f32,
                        (r_pitch - d_rope / 2.0 + depth) as f32,
                    ],
                )
                .with_centers([
                    [0.0f32, 0.0, 0.0],
                    [0.0, (half_w_top + flange_t / 2.0) as f32, 0.0],
                    [0.0, -(half_w_top + flange_t / 2.0) as f32, 0.0],
                ])
                .with_quaternions([axis_y, axis_y, axis_y])
                .with_colors([
                    rerun::Color::from_rgb(60, 60, 170),
                    rerun::Color::from_rgb(90, 90, 220),
                    rerun::Color::from_rgb(90, 90, 220),
                ]),
            )?;
            rec.log_static(
                "world/ship/sheave/spoke",
                &rerun::LineStrips3D::new([[[0.0f32, 0.0, 0.0], [r_pitch as f32, 0.0, 0.0]]])
                    .with_radii([0.03f32])
                    .with_colors([rerun::Color::from_rgb(250, 250, 250)]),
            )?;
            let r_drum = v.winch.drum_radius_m;
            rec.log_static(
                "world/ship/drum/wheel",
                &rerun::Cylinders3D::from_lengths_and_radii(
                    [v.drum_width_m as f32, 0.05, 0.05],
                    [r_drum as f32, (1.6 * r_drum) as f32, (1.6 * r_drum) as f32],
                )
                .with_centers([
                    [0.0f32, 0.0, 0.0],
                    [0.0, (v.drum_width_m / 2.0) as f32, 0.0],
                    [0.0, -(v.drum_width_m / 2.0) as f32, 0.0],
                ])
                .with_quaternions([axis_y, axis_y, axis_y])
                .with_colors([
                    rerun::Color::from_rgb(120, 120, 140),
                    rerun::Color::from_rgb(160, 160, 180),
                    rerun::Color::from_rgb(160, 160, 180),
                ]),
            )?;
            rec.log_static(
                "world/ship/drum/spoke",
                &rerun::LineStrips3D::new([[
                    [0.0f32, 0.0, 0.0],
                    [(1.5 * r_drum) as f32, 0.0, 0.0],
                ]])
                .with_radii([0.03f32])
                .with_colors([rerun::Color::from_rgb(250, 250, 250)]),
            )?;
        }
        Ok(())
    }

    /// Sheave and drum poses for a payout: the drum turns as the wire passes
    /// without slip (angle = payout / barrel radius); so does the sheave (payout /
    /// pitch radius) unless the contact model gives its angle `sheave_angle`.
    pub fn winch(&self, payout_m: f64, sheave_angle: Option<f64>) {
        let Some(w) = &self.winch else {
            return;
        };
        let pb = w.b;
        let spin = |angle: f64| {
            let (s, c) = (angle / 2.0).sin_cos();
            rerun::Quaternion::from_xyzw([0.0, s as f32, 0.0, c as f32])
        };
        // The line hangs from B, on the wheel's aft rim: its axle is one pitch
        // radius forward (as in the contact model), the drum's lead comes over the top.
        let r_s = w.sheave_radius_m;
        let _ = self.rec.log(
            "world/ship/sheave",
            &rerun::Transform3D::from_translation_rotation(
                v3([pb.x - r_s, 0.0, pb.z]),
                spin(sheave_angle.unwrap_or(payout_m / r_s)),
            ),
        );
        let _ = self.rec.log(
            "world/ship/drum",
            &rerun::Transform3D::from_translation_rotation(
                v3(w.drum_position_m),
                spin(-payout_m / w.drum_radius_m),
            ),
        );
    }

    /// Adds one sample of B's heave and the load's displacement to the running
    /// compensation efficiency 1 − σ(load)/σ(B) and logs it (nothing with AHC
    /// off: there is no compensation to rate).
    pub fn compensation(&mut self, b_heave: f64, load_z: f64) {
        if !self.ahc {
            return;
        }
        let n = self.comp.0 + 1.0;
        let (mut mb, mut sb, mut ml, mut sl) = (self.comp.1, self.comp.2, self.comp.3, self.comp.4);
        let db = b_heave - mb;
        mb += db / n;
        sb += db * (b_heave - mb);
        let dl = load_z - ml;
        ml += dl / n;
        sl += dl * (load_z - ml);
        self.comp = (n, mb, sb, ml, sl);
        if n > 10.0 && sb > 0.0 {
            let _ = self.rec.log(
                "plots/ahc/efficiency",
                &rerun::Scalars::new([1.0 - (sl / sb).sqrt()]),
            );
        }
    }

    /// Sets the time of what follows (s; written as [`super::output_time`]).
    pub fn time(&self, t: f64) {
        self.rec.set_duration_secs(TIMELINE, super::output_time(t));
    }

    /// Ship pose.
    pub fn ship(&self, s: &ShipState) {
        let _ = self.rec.log(
            "world/ship",
            &rerun::Transform3D::from_translation_rotation(
                [s.surge[0] as f32, s.sway[0] as f32, s.heave[0] as f32],
                rerun::Quaternion::from_xyzw(ship_quat(s)),
            ),
        );
    }

    /// Rope segments (centres and body rotations mapping local +Y onto the rope
    /// axis, quaternions x, y, z, w) in one batch; the centreline through
    /// `points` coloured by each piece's tension.
    pub fn rope(
        &self,
        centres: &[[f64; 3]],
        quats: &[[f64; 4]],
        lengths: &[f64],
        points: &[[f64; 3]],
        tensions: &[f64],
    ) {
        if !centres.is_empty() {
            // rerun capsules start at their translation and run along +Z; a body's
            // local +Y is the rope axis, so rotate by R_x(−90°) (Z → Y) first.
            let h = 0.5f64.sqrt();
            let mut trans = Vec::with_capacity(centres.len());
            let mut rots = Vec::with_capacity(centres.len());
            for ((c, q), &l) in centres.iter().zip(quats).zip(lengths) {
                let [x, y, z, w] = *q;
                // q ⊗ (−h, 0, 0, h)
                let (bx, bw) = (-h, h);
                let r = [
                    w * bx + x * bw,
                    y * bw + z * bx,
                    z * bw - y * bx,
                    w * bw - x * bx,
                ];
                // Axis = q applied to +Y.
                let axis = [
                    2.0 * (x * y - w * z),
                    1.0 - 2.0 * (x * x + z * z),
                    2.0 * (y * z + w * x),
                ];
                let half = l / 2.0 - 0.016;
                trans.push(v3([
                    c[0] - axis[0] * half,
                    c[1] - axis[1] * half,
                    c[2] - axis[2] * half,
                ]));
                rots.push(rerun::Quaternion::from_xyzw([
                    r[0] as f32,
                    r[1] as f32,
                    r[2] as f32,
                    r[3] as f32,
                ]));
            }
            let _ = self.rec.log(
                "world/rope/segments",
                &rerun::InstancePoses3D::new()
                    .with_translations(trans)
                    .with_quaternions(rots),
            );
        }
        let strips: Vec<[[f32; 3]; 2]> = points.windows(2).map(|w| [v3(w[0]), v3(w[1])]).collect();
        let colors: Vec<rerun::Color> = tensions
            .iter()
            .map(|&t| tension_color(t, self.static_tension_n))
            .collect();
        let _ = self.rec.log(
            "world/rope/centerline",
            &rerun::LineStrips3D::new(strips)
                .with_colors(colors)
                .with_radii([0.12f32]),
        );
        let top = super::layout::head(points, super::layout::DECK_ROPE_M);
        let rev: Vec<[f64; 3]> = points.iter().rev().copied().collect();
        let bottom = super::layout::head(&rev, super::layout::LOAD_ROPE_M);
        for (path, piece) in [("world/rope/top", top), ("world/rope/bottom", bottom)] {
            let strip: Vec<[f32; 3]> = piece.into_iter().map(v3).collect();
            let _ = self.rec.log(
                path,
                &rerun::LineStrips3D::new([strip])
                    .with_colors([rerun::Color::from_rgb(40, 40, 40)])
                    .with_radii([0.04f32]),
            );
        }
    }

    /// The contact model's rope over the sheave (world frame), red while it is out
    /// of the groove.
    pub fn sheave_rope(&self, points: &[[f64; 3]], escaped: bool) {
        let strip: Vec<[f32; 3]> = points.iter().map(|&p| v3(p)).collect();
        let color = if escaped {
            rerun::Color::from_rgb(230, 40, 40)
        } else {
            rerun::Color::from_rgb(60, 60, 60)
        };
        let _ = self.rec.log(
            "world/sheave_contact/rope",
            &rerun::LineStrips3D::new([strip])
                .with_colors([color])
                .with_radii([0.016f32]),
        );
    }

    /// Load pose (centre, quaternion x, y, z, w of the body; the box is drawn in
    /// world axes when `quat` is the rig's q₀).
    pub fn load(&self, centre: [f64; 3]) {
        let _ = self.rec.log(
            "world/load",
            &rerun::Transform3D::from_translation(v3(centre)),
        );
    }

    /// Logs the scalar series of a model's output row: every entry of
    /// [`SCALARS`] whose column the model has.
    pub fn scalars(&self, columns: &[(&str, &str)], row: &[f64]) {
        for (path, col, scale) in SCALARS {
            if let Some(i) = columns.iter().position(|(n, _)| n == col) {
                self.scalar(path, row[i] * scale);
            }
        }
    }

    /// One scalar series value.
    pub fn scalar(&self, path: &str, value: f64) {
        let _ = self.rec.log(path, &rerun::Scalars::new([value]));
    }

    /// An event in the text log.
    pub fn event(&self, level: &str, text: &str) {
        let _ = self
            .rec
            .log("events", &rerun::TextLog::new(text).with_level(level));
    }

    /// Flushes and moves the file into place.
    pub fn finish(self) -> Result<PathBuf> {
        self.rec.flush_blocking().map_err(|e| err(&self.path, e))?;
        drop(self.rec);
        std::fs::rename(&self.tmp, &self.path).map_err(|e| Error::io(&self.path, e))?;
        Ok(self.path)
    }
}

/// Scalar series in recordings: (entity path, output column, scale).
pub const SCALARS: &[(&str, &str, f64)] = &[
    ("plots/tension/top_kN", "rope_tension_n", 1e-3),
    ("plots/tension/load_kN", "load_tension_n", 1e-3),
    ("plots/load/displacement_m", "load_displacement_z_m", 1.0),
    ("plots/load/velocity_m_s", "load_velocity_z_m_s", 1.0),
    (
        "plots/load/acceleration_m_s2",
        "load_acceleration_z_m_s2",
        1.0,
    ),
    ("plots/ship/heave_m", "ship_heave_m", 1.0),
    ("plots/ship/pitch_deg", "ship_pitch_rad", 57.29577951308232),
    ("plots/ship/roll_deg", "ship_roll_rad", 57.29577951308232),
    ("plots/b/heave_m", "b_heave_m", 1.0),
    ("plots/winch/payout_m", "payout_m", 1.0),
    ("plots/winch/speed_m_s", "payout_speed_m_s", 1.0),
    (
        "plots/sheave/wrap_deg",
        "sheave_wrap_rad",
        57.29577951308232,
    ),
    (
        "plots/sheave/contact_force_kN",
        "sheave_contact_force_n",
        1e-3,
    ),
    ("plots/sheave/slip_m_s", "sheave_slip_m_s", 1.0),
    (
        "plots/sheave/lateral_offset_mm",
        "rope_lateral_offset_m",
        1e3,
    ),
];

/// Blue (slack) → green (static) → red (twice static and above).
fn tension_color(t: f64, statics: f64) -> rerun::Color {
    if t <= 0.0 {
        return rerun::Color::from_rgb(120, 120, 255);
    }
    let u = (t / (2.0 * statics)).clamp(0.0, 1.0);
    let (r, g) = if u < 0.5 {
        (2.0 * u, 1.0)
    } else {
        (1.0, 2.0 - 2.0 * u)
    };
    rerun::Color::from_rgb((255.0 * r) as u8, (200.0 * g) as u8, 40)
}
