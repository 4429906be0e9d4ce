//! Along-line results (OrcaFlex's range graphs): the state of every segment of the
//! line at a chosen interval, written as rows (time, segment, arc length, position,
//! tension, curvature), and the tension envelope along the line over the analysis
//! window for the summary and its plot. docs/output-formats.md.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::parquet::{Column, ParquetSink};
use super::{Drawable, Event, Observer};
use crate::error::{Error, Result};

/// One segment of the line as an observer sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentState {
    /// Centre, world frame (m).
    pub centre: [f64; 3],
    /// Unit axis, world frame (either sense: curvature takes the angle between axes).
    pub axis: [f64; 3],
    /// Unstretched length (m).
    pub length_m: f64,
    /// Axial tension of the joint at its top end (N).
    pub tension_top_n: f64,
    /// Axial tension of the joint at its bottom end (N).
    pub tension_bottom_n: f64,
}

/// The columns of `along_line.csv` / `.parquet` (name, unit).
pub const COLUMNS: &[(&str, &str)] = &[
    ("time_s", "s"),
    ("segment", "1"),
    ("arc_length_m", "m"),
    ("x_m", "m"),
    ("y_m", "m"),
    ("z_m", "m"),
    ("tension_n", "N"),
    ("curvature_1_m", "1/m"),
];

/// Per segment, over the analysis window: the tension's min, max and mean, and
/// the largest curvature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Envelope {
    /// The window the envelope is taken over (s).
    pub start_s: f64,
    /// End of the window (s).
    pub end_s: f64,
    /// Samples in the window.
    pub samples: usize,
    /// Unstretched arc length of each segment's centre from the top (m).
    pub arc_length_m: Vec<f64>,
    /// Lowest tension (N).
    pub tension_min_n: Vec<f64>,
    /// Highest tension (N).
    pub tension_max_n: Vec<f64>,
    /// Mean tension (N).
    pub tension_mean_n: Vec<f64>,
    /// Largest curvature (1/m).
    pub curvature_max_1_m: Vec<f64>,
}

/// The angle between two axes, either sense (rad).
fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let dot = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).abs();
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt().atan2(dot)
}

/// Each segment's curvature (1/m): at each joint between two segments, the angle
/// between their axes over their mean length; a segment takes the mean of its
/// end joints' values (one joint for the first and last segment).
pub fn curvatures(segs: &[SegmentState]) -> Vec<f64> {
    let joint: Vec<f64> = segs
        .windows(2)
        .map(|w| angle(w[0].axis, w[1].axis) / (0.5 * (w[0].length_m + w[1].length_m)))
        .collect();
    (0..segs.len())
        .map(|i| {
            let ends: Vec<f64> = [i.checked_sub(1), (i < joint.len()).then_some(i)]
                .into_iter()
                .flatten()
                .map(|j| joint[j])
                .collect();
            if ends.is_empty() {
                0.0
            } else {
                ends.iter().sum::<f64>() / ends.len() as f64
            }
        })
        .collect()
}

/// Writes the along-line rows every `every` steps and gathers the envelope.
#[derive(Debug)]
pub struct AlongLine {
    every: u64,
    time: usize,
    window: (f64, f64),
    csv: (PathBuf, std::io::BufWriter<std::fs::File>),
    parquet: Option<ParquetSink>,
    env: Option<Envelope>,
    last_t: Option<f64>,
}

impl AlongLine {
    /// Rows every `every` steps into `csv` (and `parquet` if given, with `meta`);
    /// the time is column `time` of the run's rows; the envelope is taken over
    /// [`start_s`, `end_s`].
    pub fn create(
        every: u64,
        time: usize,
        window: (f64, f64),
        csv: &Path,
        parquet: Option<(&Path, &[(&str, String)])>,
    ) -> Result<Self> {
        let f = std::fs::File::create(csv).map_err(|e| Error::io(csv, e))?;
        let mut w = std::io::BufWriter::new(f);
        let names: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
        writeln!(w, "{}", names.join(",")).map_err(|e| Error::io(csv, e))?;
        let parquet = match parquet {
            Some((p, meta)) => {
                let cols: Vec<Column> = COLUMNS
                    .iter()
                    .map(|&(n, u)| Column {
                        int: n == "segment",
                        ..Column::float(n, u)
                    })
                    .collect();
                Some(ParquetSink::create(p, &cols, meta)?)
            }
            None => None,
        };
        Ok(AlongLine {
            every: every.max(1),
            time,
            window,
            csv: (csv.to_path_buf(), w),
            parquet,
            env: None,
            last_t: None,
        })
    }

    /// Closes the files (the Parquet file with `meta` added) and returns the
    /// envelope (None when no sample fell in the window).
    pub fn finish(mut self, meta: &[(&str, String)]) -> Result<Option<Envelope>> {
        let (p, w) = &mut self.csv;
        w.flush()
            .and_then(|_| w.get_ref().sync_all())
            .map_err(|e| Error::io(p, e))?;
        if let Some(pq) = self.parquet.take() {
            pq.finish(meta)?;
        }
        Ok(self.env.filter(|e| e.samples > 0).map(|mut e| {
            let n = e.samples as f64;
            e.tension_mean_n.iter_mut().for_each(|m| *m /= n);
            e
        }))
    }

    /// The envelope, begun empty at the window's first step seen.
    fn envelope(&mut self, segs: &[SegmentState]) -> &mut Envelope {
        let n = segs.len();
        let (start_s, end_s) = self.window;
        self.env.get_or_insert_with(|| {
            let mut s = 0.0;
            let arc_length_m = segs
                .iter()
                .map(|g| {
                    let a = s + 0.5 * g.length_m;
                    s += g.length_m;
                    a
                })
                .collect();
            Envelope {
                start_s,
                end_s,
                samples: 0,
                arc_length_m,
                tension_min_n: vec![f64::INFINITY; n],
                tension_max_n: vec![f64::NEG_INFINITY; n],
                tension_mean_n: vec![0.0; n],
                curvature_max_1_m: vec![0.0; n],
            }
        })
    }

    /// A step between the rows (`every`): in the window its tensions and
    /// curvatures count in the envelope's extremes, not in its mean.
    fn between(&mut self, t: f64, segs: &[SegmentState]) {
        if !super::in_window(t, self.window) {
            return;
        }
        let kappa = curvatures(segs);
        let e = self.envelope(segs);
        for (i, g) in segs.iter().enumerate().take(e.arc_length_m.len()) {
            let tension = 0.5 * (g.tension_top_n + g.tension_bottom_n);
            e.tension_min_n[i] = e.tension_min_n[i].min(tension);
            e.tension_max_n[i] = e.tension_max_n[i].max(tension);
            e.curvature_max_1_m[i] = e.curvature_max_1_m[i].max(kappa[i]);
        }
    }

    fn record(&mut self, t: f64, segs: &[SegmentState]) {
        let kappa = curvatures(segs);
        let mut s = 0.0;
        let mut arc = Vec::with_capacity(segs.len());
        for (i, g) in segs.iter().enumerate() {
            arc.push(s + 0.5 * g.length_m);
            s += g.length_m;
            let tension = 0.5 * (g.tension_top_n + g.tension_bottom_n);
            let c = g.centre;
            let row = [t, i as f64, arc[i], c[0], c[1], c[2], tension, kappa[i]];
            let w = &mut self.csv.1;
            // A write error surfaces at finish (the flush).
            let _ = writeln!(
                w,
                "{t},{i},{},{},{},{},{tension},{}",
                arc[i], c[0], c[1], c[2], kappa[i]
            );
            if let Some(p) = &mut self.parquet {
                p.push(&row);
            }
        }
        if !super::in_window(t, self.window) || self.last_t == Some(t) {
            return;
        }
        self.last_t = Some(t);
        let e = self.envelope(segs);
        e.samples += 1;
        for (i, g) in segs.iter().enumerate().take(e.arc_length_m.len()) {
            let tension = 0.5 * (g.tension_top_n + g.tension_bottom_n);
            e.tension_min_n[i] = e.tension_min_n[i].min(tension);
            e.tension_max_n[i] = e.tension_max_n[i].max(tension);
            e.tension_mean_n[i] += tension;
            e.curvature_max_1_m[i] = e.curvature_max_1_m[i].max(kappa[i]);
        }
    }
}

/// Rows every `every` steps; the envelope's minima and maxima over every step
/// in the window (its mean over the rows), as the run's summary takes its
/// extremes (docs/statistics.md).
impl Observer for AlongLine {
    fn wants(&self, _step: u64) -> bool {
        true
    }

    fn sample(&mut self, step: u64, row: &[f64], state: &dyn Drawable) -> Vec<Event> {
        let segs = state.segments();
        if step % self.every == 0 {
            self.record(row[self.time], &segs);
        } else {
            self.between(row[self.time], &segs);
        }
        vec![]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(axis: [f64; 3], length_m: f64) -> SegmentState {
        SegmentState {
            centre: [0.0; 3],
            axis,
            length_m,
            tension_top_n: 0.0,
            tension_bottom_n: 0.0,
        }
    }

    /// A straight line has no curvature; a polygon inscribed in a circle of radius
    /// R with segments of length L turns by 2 asin(L / 2R) per joint, so its
    /// curvature is 2 asin(L / 2R) / L, within 0.1 % of 1/R for L = R/10.
    #[test]
    fn curvature_of_a_straight_line_and_of_a_circle() {
        let straight: Vec<_> = (0..5).map(|_| seg([0.0, 0.0, -1.0], 2.0)).collect();
        assert!(curvatures(&straight).iter().all(|&k| k == 0.0));
        let r: f64 = 3.0;
        let l = r / 10.0;
        let step = 2.0 * (l / (2.0 * r)).asin();
        let circle: Vec<_> = (0..8)
            .map(|i| {
                let a = i as f64 * step;
                // Either sense of an axis gives the same angle.
                let s = if i % 2 == 0 { 1.0 } else { -1.0 };
                seg([s * a.cos(), s * a.sin(), 0.0], l)
            })
            .collect();
        for k in curvatures(&circle) {
            assert!((k - step / l).abs() < 1e-12, "{k}");
            assert!((k * r - 1.0).abs() < 1e-3, "{k}");
        }
    }
}
