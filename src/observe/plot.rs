//! PNG plots (plotters) from run outputs: time histories of the load and the
//! tension like the paper's Figs 6 and 10–13, one or more runs overlaid (AHC on
//! and off, say); a sweep's tension extremes against its first axis (the
//! convergence study); and the escape probability per condition of an escape
//! study with its Wilson 95 % interval.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, InputErrors, Result};

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

const COLORS: [RGBColor; 6] = [BLUE, RED, GREEN, BLACK, MAGENTA, CYAN];

fn font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| ())
            .expect("the bundled font parses");
    });
}

fn plot_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Other(format!("{}: cannot draw the plot: {e}", path.display()))
}

/// A CSV file of the outputs: its header and records.
struct Table {
    path: PathBuf,
    headers: Vec<String>,
    rows: Vec<csv::StringRecord>,
}

impl Table {
    fn read(path: PathBuf) -> Result<Table> {
        let bad = |field: &str, e: &dyn std::fmt::Display| {
            InputErrors::single(&path, field, format!("cannot read: {e}"))
        };
        let mut rdr = csv::Reader::from_path(&path).map_err(|e| bad("(file)", &e))?;
        let headers = rdr
            .headers()
            .map_err(|e| bad("(header)", &e))?
            .iter()
            .map(str::to_string)
            .collect();
        let rows = rdr
            .records()
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad("(row)", &e))?;
        Ok(Table {
            path,
            headers,
            rows,
        })
    }

    fn col(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// The columns `names`, or an input error saying the file is not `what`.
    fn cols<const N: usize>(&self, names: [&str; N], what: &str) -> Result<[usize; N]> {
        let mut out = [0; N];
        for (o, n) in out.iter_mut().zip(names) {
            *o = self.col(n).ok_or_else(|| {
                InputErrors::single(&self.path, "(header)", format!("not {what}: no `{n}`"))
            })?;
        }
        Ok(out)
    }

    fn num(rec: &csv::StringRecord, i: usize) -> f64 {
        rec[i].parse().unwrap_or(f64::NAN)
    }
}

/// One panel of labelled line series on shared axes, the legend in the corner.
/// With `markers`, points are marked and the x range padded.
fn line_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    out: &Path,
    title: &str,
    x_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
    markers: bool,
) -> Result<()> {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in series.iter().flat_map(|s| s.1.iter()) {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 || (!markers && x0 == x1) {
        return Ok(()); // nothing to draw
    }
    let padx = if markers {
        ((x1 - x0) * 0.05).max(1e-6)
    } else {
        0.0
    };
    let pady = ((y1 - y0) * 0.05).max(1e-6 * y1.abs().max(1.0));
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .caption(title, ("sans-serif", 20))
        .build_cartesian_2d((x0 - padx)..(x1 + padx), (y0 - pady)..(y1 + pady))
        .map_err(|e| plot_err(out, e))?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| plot_err(out, e))?;
    for (i, (name, pts)) in series.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        chart
            .draw_series(LineSeries::new(
                pts.iter().copied(),
                c.stroke_width(if markers { 2 } else { 1 }),
            ))
            .map_err(|e| plot_err(out, e))?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        if markers {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
                .map_err(|e| plot_err(out, e))?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| plot_err(out, e))?;
    Ok(())
}

const PANELS: &[(&str, &str, f64)] = &[
    ("load_displacement_z_m", "load displacement (m)", 1.0),
    ("load_velocity_z_m_s", "load velocity (m/s)", 1.0),
    ("load_acceleration_z_m_s2", "load acceleration (m/s²)", 1.0),
    ("rope_tension_n", "tension at the top (kN)", 1e-3),
];

/// Time histories of the runs in `dirs`, overlaid, into `out` (PNG).
pub fn time_histories(dirs: &[PathBuf], out: &Path) -> Result<()> {
    font();
    let mut runs = vec![];
    for d in dirs {
        let label = std::fs::read_to_string(d.join("summary.json"))
            .ok()
            .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
            .and_then(|v| v["scene_name"].as_str().map(str::to_string))
            .unwrap_or_else(|| d.display().to_string());
        runs.push((label, Table::read(d.join("timeseries.csv"))?));
    }
    let root = BitMapBackend::new(out, (1200, 1400)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
    for (area, (col, title, scale)) in root.split_evenly((PANELS.len(), 1)).iter().zip(PANELS) {
        let series: Vec<(String, Vec<(f64, f64)>)> = runs
            .iter()
            .filter_map(|(label, t)| {
                let (it, iy) = (t.col("time_s")?, t.col(col)?);
                let pts = t
                    .rows
                    .iter()
                    .map(|r| (Table::num(r, it), Table::num(r, iy) * scale))
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .collect();
                Some((label.clone(), pts))
            })
            .collect();
        line_panel(area, out, title, "time (s)", &series, false)?;
    }
    root.present().map_err(|e| plot_err(out, e))?;
    Ok(())
}

/// Tension extremes of a sweep (`summary.csv` in `dir`) against its first axis, one
/// line per value of the other axes (a convergence study: segment length against
/// substeps, say), into `out` (PNG).
pub fn sweep_extremes(dir: &Path, out: &Path) -> Result<()> {
    font();
    let t = Table::read(dir.join("summary.csv"))?;
    let [seed, tmax, tmin] = t.cols(
        ["seed", "tension_max_kN", "tension_min_kN"],
        "a sweep summary",
    )?;
    // Columns 1..seed are the axes; the first is the abscissa.
    if seed < 2 {
        return Err(InputErrors::single(
            &t.path,
            "(header)",
            "the sweep has no axis to plot against",
        )
        .into());
    }
    let root = BitMapBackend::new(out, (1000, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
    let halves = root.split_evenly((2, 1));
    for (h, (col, title)) in halves.iter().zip([
        (tmax, "maximum top tension (kN)"),
        (tmin, "minimum top tension (kN)"),
    ]) {
        let mut series: Vec<(String, Vec<(f64, f64)>)> = vec![];
        for rec in &t.rows {
            let (x, y) = (Table::num(rec, 1), Table::num(rec, col));
            if !x.is_finite() || !y.is_finite() {
                continue; // incomplete runs have no extremes
            }
            let key: Vec<String> = (2..seed)
                .map(|i| format!("{} = {}", t.headers[i], &rec[i]))
                .collect();
            let key = key.join(", ");
            match series.iter_mut().find(|g| g.0 == key) {
                Some(g) => g.1.push((x, y)),
                None => series.push((key, vec![(x, y)])),
            }
        }
        for s in &mut series {
            s.1.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        line_panel(h, out, title, &t.headers[1], &series, true)?;
    }
    root.present().map_err(|e| plot_err(out, e))?;
    Ok(())
}

/// Escape probability per condition of an escape study (`escape_study.csv` in
/// `dir`), with Wilson 95 % intervals as error bars, into `out` (PNG).
pub fn escape_probability(dir: &Path, out: &Path) -> Result<()> {
    font();
    let t = Table::read(dir.join("escape_study.csv"))?;
    let [p, lo, hi, runs] = t.cols(
        ["probability", "wilson95_low", "wilson95_high", "runs"],
        "an escape study table",
    )?;
    // The axis columns come first, before `runs`. Label each condition by the axes
    // that vary, with the field's last name (`groove_depth_ratio = 0.3`).
    let varies: Vec<usize> = (0..runs)
        .filter(|&i| t.rows.iter().any(|r| r[i] != t.rows[0][i]))
        .collect();
    let labels: Vec<String> = t
        .rows
        .iter()
        .map(|rec| {
            varies
                .iter()
                .map(|&i| {
                    let name = t.headers[i].rsplit('.').next().unwrap_or(&t.headers[i]);
                    format!("{name} = {}", &rec[i])
                })
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect();
    let root = BitMapBackend::new(out, (1000, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
    let n = t.rows.len().max(1);
    let mut chart = ChartBuilder::on(&root)
        .margin(15)
        .x_label_area_size(60)
        .y_label_area_size(70)
        .caption(
            "sheave escape probability (Wilson 95 % interval)",
            ("sans-serif", 22),
        )
        .build_cartesian_2d(-0.5..(n as f64 - 0.5), 0.0..1.0)
        .map_err(|e| plot_err(out, e))?;
    chart
        .configure_mesh()
        .x_labels(n)
        .x_label_formatter(&|x| {
            let i = x.round() as usize;
            if (x - x.round()).abs() < 1e-6 && i < labels.len() {
                labels[i].clone()
            } else {
                String::new()
            }
        })
        .y_desc("probability of an escape in a run")
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| plot_err(out, e))?;
    let num = Table::num;
    chart
        .draw_series(t.rows.iter().enumerate().map(|(i, r)| {
            ErrorBar::new_vertical(
                i as f64,
                num(r, lo),
                num(r, p),
                num(r, hi),
                BLUE.filled(),
                12,
            )
        }))
        .map_err(|e| plot_err(out, e))?;
    chart
        .draw_series(t.rows.iter().enumerate().map(|(i, r)| {
            Text::new(
                format!("n = {}", &r[runs]),
                (i as f64 + 0.05, (num(r, hi) + 0.03).min(0.97)),
                ("sans-serif", 14),
            )
        }))
        .map_err(|e| plot_err(out, e))?;
    root.present().map_err(|e| plot_err(out, e))?;
    Ok(())
}
