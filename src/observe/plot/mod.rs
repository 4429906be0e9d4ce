//! PNG plots (plotters) from run outputs: time histories of the load and the
//! tension like the paper's Figs 6 and 10–13, one or more runs overlaid (AHC on
//! and off, say); a sweep's tension extremes against its first axis, numeric or
//! not (the convergence study; a sweep of `ahc.mode`); and the escape
//! probability per condition of an escape study with its Wilson 95 % interval.
//! Each figure names its case (sea, AHC mode, run length) above the panels, with
//! the legend there, off the data. A figure with nothing to draw is an input
//! error (exit 2) and writes no file.

mod escape;
mod sweep;
mod table;

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::{InputErrors, Result};
use crate::observe::case::Case;

pub use escape::escape_probability;
pub use sweep::sweep_extremes;
pub use table::is_our_plot;
use table::{Area, COLORS, Table, case_text, font, header, header_height, plot_err, write_png};

/// What a folder holds, for `plot`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Folder {
    /// An escape study (`escape_study.csv`).
    EscapeStudy,
    /// A sweep (`summary.csv`).
    Sweep,
    /// One run (`timeseries.csv`, else `timeseries.parquet`, or anything else:
    /// reading it says what is wrong).
    Run,
}

impl Folder {
    /// The kind of `dir`.
    pub fn of(dir: &Path) -> Folder {
        if dir.join("escape_study.csv").is_file() {
            Folder::EscapeStudy
        } else if dir.join("summary.csv").is_file() {
            Folder::Sweep
        } else {
            Folder::Run
        }
    }

    /// The file name `plot` writes into the folder by default.
    pub fn default_name(self) -> &'static str {
        match self {
            Folder::EscapeStudy => "escape_probability.png",
            Folder::Sweep => "tension_extremes.png",
            Folder::Run => "time_histories.png",
        }
    }
}

/// The figure of `dirs` into `out`: an escape study's or a sweep's figure for one
/// such folder, else the time histories of run folders. A study or sweep folder
/// among several folders is an input error: the two figures differ, and one
/// `--out` cannot hold both (plot them one at a time).
pub fn figure(dirs: &[PathBuf], out: &Path) -> Result<()> {
    let first = Folder::of(&dirs[0]);
    if dirs.len() > 1 {
        if let Some(d) = dirs.iter().find(|d| Folder::of(d) != Folder::Run) {
            let kind = match Folder::of(d) {
                Folder::EscapeStudy => "an escape-study folder",
                _ => "a sweep folder",
            };
            return Err(InputErrors::single(
                d,
                "(folder)",
                format!(
                    "is {kind}, given with {} other folders: `plot` draws one study or sweep \
                     folder alone, or run folders together; plot them one at a time",
                    dirs.len() - 1
                ),
            )
            .into());
        }
    }
    match first {
        Folder::EscapeStudy => escape_probability(&dirs[0], out),
        Folder::Sweep => sweep_extremes(&dirs[0], out),
        Folder::Run => time_histories(dirs, out),
    }
}

/// One series: its points and colour.
type Series = (Vec<(f64, f64)>, RGBColor);

/// One panel: caption, axis descriptions, series; with `categories`, x is the
/// index of a category and the axis is labelled by them.
struct Panel<'a> {
    title: &'a str,
    x_desc: &'a str,
    y_desc: &'a str,
    series: Vec<Series>,
    markers: bool,
    categories: Option<&'a [String]>,
}

impl Panel<'_> {
    /// Whether some series has a point to draw.
    fn has_points(&self) -> bool {
        self.series.iter().any(|s| !s.0.is_empty())
    }

    /// Draws the panel (the caller has checked [`Panel::has_points`]).
    fn draw(&self, area: &Area, out: &Path) -> Result<()> {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, y) in self.series.iter().flat_map(|s| s.0.iter()) {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if let Some(c) = self.categories {
            (x0, x1) = (-0.5, c.len() as f64 - 0.5);
        } else if self.markers || x0 == x1 {
            let pad = ((x1 - x0) * 0.05).max(1e-6 * x1.abs().max(1.0));
            (x0, x1) = (x0 - pad, x1 + pad);
        }
        let pady = ((y1 - y0) * 0.05).max(1e-6 * y1.abs().max(1.0));
        let e = |e| plot_err(out, e);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .margin_right(30)
            .x_label_area_size(44)
            .y_label_area_size(80)
            .caption(self.title, ("sans-serif", 18))
            .build_cartesian_2d(x0..x1, (y0 - pady)..(y1 + pady))
            .map_err(e)?;
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(self.x_desc)
            .y_desc(self.y_desc)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15));
        let fmt = |x: &f64| {
            let i = x.round();
            match self.categories {
                Some(c) if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < c.len() => {
                    c[i as usize].clone()
                }
                Some(_) => String::new(),
                None => format!("{x}"),
            }
        };
        if let Some(c) = self.categories {
            mesh.x_labels(c.len()).x_label_formatter(&fmt);
            mesh.draw().map_err(e)?;
        } else {
            mesh.draw().map_err(e)?;
        }
        for (pts, c) in &self.series {
            if self.categories.is_none() {
                chart
                    .draw_series(LineSeries::new(
                        pts.iter().copied(),
                        c.stroke_width(if self.markers { 2 } else { 1 }),
                    ))
                    .map_err(e)?;
            }
            if self.markers {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 5, c.filled())))
                    .map_err(e)?;
            }
        }
        Ok(())
    }
}

/// The time-history panels: column, caption, y axis with its unit, scale.
const PANELS: &[(&str, &str, &str, f64)] = &[
    (
        "load_displacement_z_m",
        "load heave displacement",
        "displacement (m)",
        1.0,
    ),
    (
        "load_velocity_z_m_s",
        "load heave velocity",
        "velocity (m/s)",
        1.0,
    ),
    (
        "load_acceleration_z_m_s2",
        "load heave acceleration",
        "acceleration (m/s²)",
        1.0,
    ),
    ("rope_tension_n", "tension at the top", "tension (kN)", 1e-3),
];

/// A run folder's legend line: scene name, case and simulated time, from its
/// summary.json (the folder's name when there is none yet).
fn run_label(dir: &Path) -> String {
    let v = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok());
    let Some(v) = v else {
        return format!("{} (no summary.json)", dir.display());
    };
    let name = v["scene_name"].as_str().unwrap_or("?").to_string();
    let case: Option<Case> = serde_json::from_value(v["case"].clone()).ok();
    let simulated = v["simulated_s"]
        .as_f64()
        .map(|s| format!(" (simulated {s:.1} s)"))
        .unwrap_or_default();
    format!("{name}: {}{simulated}", case_text(case.as_ref()))
}

/// Time histories of the runs in `dirs`, overlaid, into `out` (PNG, 1200×1400):
/// every run must have each panel's column with at least two finite samples.
pub fn time_histories(dirs: &[PathBuf], out: &Path) -> Result<()> {
    font();
    let mut runs = vec![];
    for d in dirs {
        let t = Table::read_series(d)?;
        let it = t.cols(["time_s"], "a run's time series")?[0];
        runs.push((run_label(d), t, it));
    }
    let mut panels = vec![];
    for &(col, title, y_desc, scale) in PANELS {
        let mut series = vec![];
        for (i, (_, t, it)) in runs.iter().enumerate() {
            let iy = t.cols([col], "a run's time series")?[0];
            let pts: Vec<(f64, f64)> = t
                .rows
                .iter()
                .map(|r| (Table::num(r, *it), Table::num(r, iy) * scale))
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
            if pts.len() < 2 {
                return Err(InputErrors::single(
                    &t.path,
                    col,
                    format!(
                        "{} finite samples, at least 2 are needed to draw it",
                        pts.len()
                    ),
                )
                .into());
            }
            series.push((pts, COLORS[i % COLORS.len()]));
        }
        panels.push(Panel {
            title,
            x_desc: "time (s)",
            y_desc,
            series,
            markers: false,
            categories: None,
        });
    }
    let entries: Vec<(String, RGBColor)> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| (r.0.clone(), COLORS[i % COLORS.len()]))
        .collect();
    write_png(out, (1200, 1400), |root| {
        let (top, rest) = root.split_vertically(header_height(entries.len()));
        let sub = format!("{} run(s), overlaid", entries.len());
        let title = ("Load heave and top tension against time", sub.as_str());
        header(&top, out, title, &entries)?;
        for (area, p) in rest.split_evenly((panels.len(), 1)).iter().zip(&panels) {
            p.draw(area, out)?;
        }
        Ok(())
    })
}

/// The tension envelope along the line (min, mean, max per segment against arc
/// length, kN) into `out` (PNG, 1200×700); `case` names the run above the panel.
pub fn tension_envelope(
    env: &crate::observe::along_line::Envelope,
    case: &str,
    out: &Path,
) -> Result<()> {
    font();
    let line = |v: &[f64]| -> Vec<(f64, f64)> {
        env.arc_length_m
            .iter()
            .zip(v)
            .map(|(&s, &t)| (s, t * 1e-3))
            .collect()
    };
    let entries = vec![
        ("maximum".to_string(), COLORS[1]),
        ("mean".to_string(), COLORS[3]),
        ("minimum".to_string(), COLORS[0]),
    ];
    let panel = Panel {
        title: "axial tension along the line",
        x_desc: "arc length from the top (m)",
        y_desc: "tension (kN)",
        series: vec![
            (line(&env.tension_max_n), COLORS[1]),
            (line(&env.tension_mean_n), COLORS[3]),
            (line(&env.tension_min_n), COLORS[0]),
        ],
        markers: false,
        categories: None,
    };
    let sub = format!(
        "{case}; {} samples over t = {:.1} to {:.1} s",
        env.samples, env.start_s, env.end_s
    );
    write_png(out, (1200, 700), |root| {
        let (top, rest) = root.split_vertically(header_height(entries.len()));
        header(
            &top,
            out,
            ("Tension envelope along the line", sub.as_str()),
            &entries,
        )?;
        panel.draw(&rest, out)
    })
}
