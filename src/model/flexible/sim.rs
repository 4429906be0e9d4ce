//! The flexible model as a [`Simulation`]: its steps, its events (a sheave
//! escape), its figures and its frames for the recorder.

use rapier3d_f64::math::Vector as V3;

use super::top::TopDrive;
use super::{COLUMNS, FlexibleSim};
use crate::control::AhcMode;
use crate::error::Error;
use crate::model::sim::{AhcInput, Simulation};
use crate::observe::along_line::SegmentState;
use crate::observe::recorder::Recorder;
use crate::observe::{Drawable, Event};

impl Simulation for FlexibleSim {
    fn columns(&self) -> &[(&'static str, &'static str)] {
        FlexibleSim::columns(self)
    }

    fn steps(&self) -> u64 {
        self.steps
    }

    fn time(&self) -> f64 {
        FlexibleSim::time(self)
    }

    fn check(&self) -> Result<(), Error> {
        FlexibleSim::check(self)
    }

    fn step(&mut self) -> Result<(), Error> {
        self.advance()
    }

    fn row(&self) -> Vec<f64> {
        FlexibleSim::row(self)
    }

    fn row_on_failure(&self) -> bool {
        true
    }

    fn ahc_input(&mut self) -> Option<AhcInput> {
        Some(FlexibleSim::ahc_input(self))
    }

    fn set_ahc_command(&mut self, payout_m: f64, speed_m_s: f64) -> bool {
        if self.controller.mode() != AhcMode::External {
            return false;
        }
        self.controller.set_command(payout_m, speed_m_s);
        true
    }

    fn step_events(&self) -> Vec<Event> {
        let Some(e) = self.new_escape else {
            return vec![];
        };
        vec![Event {
            time_s: crate::observe::output_time(e.time_s),
            level: "WARN",
            text: format!(
                "sheave escape at t = {:.3} s: segment {}, lateral offset {:.1} mm, tension before {:.1} kN, ship heave {:.2} m pitch {:.2}° roll {:.2}°{}",
                e.time_s,
                e.segment,
                e.lateral_m * 1e3,
                e.tension_before_n / 1e3,
                e.ship[0],
                e.ship[1].to_degrees(),
                e.ship[2].to_degrees(),
                if e.line_slack {
                    " (line slack within 2 s: not to be trusted yet)"
                } else {
                    ""
                }
            ),
        }]
    }

    fn stopped(&self) -> bool {
        self.contact.as_ref().is_some_and(|c| c.stop())
    }

    /// The rope solve's step record and the contact model's escape record.
    fn figures(&self) -> Vec<(&'static str, f64)> {
        let mut f = self.solver.figures();
        let Some(c) = &self.contact else {
            return f;
        };
        f.extend([
            ("escape_events", c.escapes.len() as f64),
            (
                "escape_events_near_slack",
                c.escapes.iter().filter(|e| e.line_slack).count() as f64,
            ),
        ]);
        if self.stopped() {
            f.push(("stopped_by_escape", 1.0));
        }
        if let Some(e) = c.escapes.first() {
            f.extend([
                ("first_escape_time_s", crate::observe::output_time(e.time_s)),
                ("first_escape_segment", e.segment as f64),
                ("first_escape_tension_before_n", e.tension_before_n),
                ("first_escape_lateral_offset_m", e.lateral_m),
                ("first_escape_ship_heave_m", e.ship[0]),
                ("first_escape_ship_pitch_rad", e.ship[1]),
                ("first_escape_ship_roll_rad", e.ship[2]),
            ]);
        }
        f
    }
}

impl Drawable for FlexibleSim {
    /// Logs the current frame: ship, rope, load and the scalar series.
    fn draw(&self, r: &mut Recorder, row: &[f64]) {
        let t = self.time();
        r.time(t);
        if let TopDrive::Ship { motion, .. } = &self.top {
            r.ship(&motion.state(t));
            r.winch(
                self.drum
                    .as_ref()
                    .map_or(self.controller.state.payout_m, |d| d.payout_m()),
                self.contact
                    .as_ref()
                    .map(|c| c.wheel_angle_rad(&self.rig.world)),
            );
            if let Some(c) = &self.contact {
                let (pts, out) = c.rope_points(&self.rig.world);
                r.sheave_rope(&pts, out);
            }
        }
        let bodies = &self.rig.world.bodies;
        let mut centres = Vec::with_capacity(self.rig.segments.len());
        let mut quats = Vec::with_capacity(self.rig.segments.len());
        let mut lengths = Vec::with_capacity(self.rig.segments.len());
        let mut points = vec![];
        let mut tensions = vec![];
        for (i, seg) in self.rig.segments.iter().enumerate() {
            let b = &bodies[seg.body];
            let p = b.translation();
            let q = b.rotation();
            centres.push([p.x, p.y, p.z]);
            quats.push([q.x, q.y, q.z, q.w]);
            lengths.push(seg.length_m);
            let top = b
                .position()
                .transform_point(V3::new(0.0, seg.length_m / 2.0, 0.0));
            points.push([top.x, top.y, top.z]);
            tensions.push(self.rig.axial(i).tension_n);
        }
        if let Some(last) = self.rig.segments.last() {
            let b = &bodies[last.body];
            let bot = b
                .position()
                .transform_point(V3::new(0.0, -last.length_m / 2.0, 0.0));
            points.push([bot.x, bot.y, bot.z]);
        }
        r.rope(&centres, &quats, &lengths, &points, &tensions);
        let lp = bodies[self.rig.load].translation();
        r.load([lp.x, lp.y, lp.z]);
        let col = |name: &str| {
            row[COLUMNS
                .iter()
                .position(|(n, _)| *n == name)
                .expect("known column")]
        };
        r.compensation(col("b_heave_m"), col("load_displacement_z_m"));
        r.scalars(&self.p.columns, row);
    }

    /// The line's segments, top first, with the tensions of the joints at
    /// their ends (the last one's bottom joint holds the load).
    fn segments(&self) -> Vec<SegmentState> {
        let bodies = &self.rig.world.bodies;
        let tension = |j: usize| {
            (j < self.rig.joints.len())
                .then(|| self.rig.axial(j).tension_n)
                .unwrap_or(0.0)
        };
        self.rig
            .segments
            .iter()
            .enumerate()
            .map(|(i, seg)| {
                let b = &bodies[seg.body];
                let p = b.translation();
                let a = b.rotation() * V3::Y;
                SegmentState {
                    centre: [p.x, p.y, p.z],
                    axis: [a.x, a.y, a.z],
                    length_m: seg.length_m,
                    tension_top_n: tension(i),
                    tension_bottom_n: tension(i + 1),
                }
            })
            .collect()
    }
}
