//! The step loop of a flexible run and what it hands the observers: the time
//! series, the events, the escape figures and the recorder's frames.

use rapier3d_f64::math::Vector as V3;

use super::drive::Drive;
use super::events::Events;
use super::{COLUMNS, FlexibleSim, columns_for};
use crate::error::Error;
use crate::input::Scene;
use crate::observe::TimeSeries;
use crate::observe::recorder::Recorder;
use crate::env::vessel::ShipMotion;

/// Runs a validated flexible scene. Returns the series written so far and, if the
/// run stopped early, the error that stopped it.
pub fn run(scene: &Scene, motion: &ShipMotion) -> (TimeSeries, Option<Error>) {
    run_with(scene, motion, None)
}

/// As [`run`], logging frames and events to a rerun recorder.
pub fn run_with(
    scene: &Scene,
    motion: &ShipMotion,
    rec: Option<&mut Recorder>,
) -> (TimeSeries, Option<Error>) {
    simulate(scene, motion, rec, TimeSeries::new(&columns_for(scene)))
}

/// As [`run_with`], streaming the series to a CSV file instead of keeping it.
pub fn run_streamed(
    scene: &Scene,
    motion: &ShipMotion,
    rec: Option<&mut Recorder>,
    csv: &std::path::Path,
) -> (TimeSeries, Option<Error>) {
    let cols = columns_for(scene);
    match TimeSeries::streaming(&cols, csv) {
        Ok(series) => simulate(scene, motion, rec, series),
        Err(e) => (TimeSeries::new(&cols), Some(e)),
    }
}

fn simulate(
    scene: &Scene,
    motion: &ShipMotion,
    mut rec: Option<&mut Recorder>,
    mut series: TimeSeries,
) -> (TimeSeries, Option<Error>) {
    let mut sim = match FlexibleSim::new(scene, motion) {
        Ok(s) => s,
        Err(e) => return (series, Some(e)),
    };
    let s = &scene.simulation;
    let steps = (s.duration_s / s.dt_s).round() as u64;
    let every = (s.output_interval_s / s.dt_s).round().max(1.0) as u64;
    let mut events = Events::new(scene.load_submerged_weight_n());
    series.push(&sim.row());
    if let Some(r) = rec.as_deref_mut() {
        sim.record_row(r, motion, scene, &sim.row());
    }
    while sim.steps < steps {
        let result = if crate::error::stop_requested() {
            Err(Error::Interrupted { time_s: sim.time() })
        } else {
            sim.step()
        };
        if let Err(e) = result {
            series.push(&sim.row());
            if let Some(r) = rec.as_deref_mut() {
                r.time(sim.time());
                r.event("ERROR", &e.to_string());
            }
            escape_metrics(&sim, &mut series);
            return (series, Some(e));
        }
        if let (Some(e), Some(r)) = (sim.new_escape, rec.as_deref_mut()) {
            r.time(e.time_s);
            r.event(
                "WARN",
                &format!(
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
            );
        }
        if sim.contact.as_ref().is_some_and(|c| c.stop()) {
            series.push(&sim.row());
            series.events.insert("stopped_by_escape".into(), 1.0);
            escape_metrics(&sim, &mut series);
            return (series, None);
        }
        // The row is built only on steps that output or record.
        let output_now = sim.steps % every == 0;
        if rec.is_none() && !output_now {
            continue;
        }
        let row = sim.row();
        if let Some(r) = rec.as_deref_mut() {
            for (level, text) in events.update(&row) {
                r.time(sim.time());
                r.event(level, &text);
            }
            if sim.steps % r.every == 0 {
                sim.record_row(r, motion, scene, &row);
            }
        }
        if output_now {
            series.push(&row);
        }
    }
    escape_metrics(&sim, &mut series);
    (series, None)
}

/// Puts the contact model's escape record into the series' event figures.
fn escape_metrics(sim: &FlexibleSim, series: &mut TimeSeries) {
    let Some(c) = &sim.contact else {
        return;
    };
    let ev = &mut series.events;
    ev.insert("escape_events".into(), c.escapes.len() as f64);
    ev.insert(
        "escape_events_near_slack".into(),
        c.escapes.iter().filter(|e| e.line_slack).count() as f64,
    );
    if let Some(e) = c.escapes.first() {
        ev.insert("first_escape_time_s".into(), e.time_s);
        ev.insert("first_escape_segment".into(), e.segment as f64);
        ev.insert("first_escape_tension_before_n".into(), e.tension_before_n);
        ev.insert("first_escape_lateral_offset_m".into(), e.lateral_m);
        ev.insert("first_escape_ship_heave_m".into(), e.ship[0]);
        ev.insert("first_escape_ship_pitch_rad".into(), e.ship[1]);
        ev.insert("first_escape_ship_roll_rad".into(), e.ship[2]);
    }
}

impl FlexibleSim<'_> {
    /// Logs the current frame: ship, rope, load and the scalar series.
    fn record_row(&self, r: &mut Recorder, motion: &ShipMotion, scene: &Scene, row: &[f64]) {
        let t = self.time();
        r.time(t);
        if let Drive::Ship { .. } = self.drive {
            r.ship(&motion.state(t));
            r.winch(
                scene,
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
        r.scalars(&self.columns, row);
    }
}
