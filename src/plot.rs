//! PNG plots (plotters) from run outputs: time histories of the load and the
//! tension like the paper's Figs 6 and 10–13, one or more runs overlaid (AHC on
//! and off, say), and the escape probability per condition of an escape study
//! with its Wilson 95 % interval.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::{Error, Result};

static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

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

/// One run's series, read from its `timeseries.csv`.
struct Run {
    label: String,
    columns: Vec<String>,
    data: Vec<Vec<f64>>,
}

impl Run {
    fn read(dir: &Path) -> Result<Run> {
        let path = dir.join("timeseries.csv");
        let mut rdr = csv::Reader::from_path(&path).map_err(|e| {
            crate::error::InputErrors::single(&path, "(file)", format!("cannot read: {e}"))
        })?;
        let columns: Vec<String> = rdr
            .headers()
            .map_err(|e| crate::error::InputErrors::single(&path, "(header)", e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut data = vec![Vec::new(); columns.len()];
        for (i, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| {
                crate::error::InputErrors::single(&path, "(row)", format!("row {}: {e}", i + 2))
            })?;
            for (c, v) in rec.iter().enumerate() {
                data[c].push(v.parse().unwrap_or(f64::NAN));
            }
        }
        let label = std::fs::read_to_string(dir.join("summary.json"))
            .ok()
            .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
            .and_then(|v| v["scene_name"].as_str().map(str::to_string))
            .unwrap_or_else(|| dir.display().to_string());
        Ok(Run {
            label,
            columns,
            data,
        })
    }

    /// A column by name (the CSV header carries the unit: `name [unit]`).
    fn col(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c == name || c.split(' ').next() == Some(name))
            .map(|i| self.data[i].as_slice())
    }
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
    let runs: Vec<Run> = dirs.iter().map(|d| Run::read(d)).collect::<Result<_>>()?;
    let root = BitMapBackend::new(out, (1200, 1400)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
    let panels = root.split_evenly((PANELS.len(), 1));
    let colors = [BLUE, RED, GREEN, BLACK, MAGENTA, CYAN];
    for (area, (col, label, scale)) in panels.iter().zip(PANELS) {
        let series: Vec<(String, Vec<(f64, f64)>)> = runs
            .iter()
            .filter_map(|r| {
                let t = r.col("time_s")?;
                let y = r.col(col)?;
                Some((
                    r.label.clone(),
                    t.iter()
                        .zip(y)
                        .filter(|(a, b)| a.is_finite() && b.is_finite())
                        .map(|(&a, &b)| (a, b * scale))
                        .collect(),
                ))
            })
            .collect();
        let all = series.iter().flat_map(|s| s.1.iter());
        let (mut t0, mut t1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(t, y) in all {
            t0 = t0.min(t);
            t1 = t1.max(t);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if t0 >= t1 {
            continue;
        }
        let pad = ((y1 - y0) * 0.05).max(1e-9);
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .caption(*label, ("sans-serif", 20))
            .build_cartesian_2d(t0..t1, (y0 - pad)..(y1 + pad))
            .map_err(|e| plot_err(out, e))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| plot_err(out, e))?;
        for (i, (name, pts)) in series.into_iter().enumerate() {
            let c = colors[i % colors.len()];
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(1)))
                .map_err(|e| plot_err(out, e))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| plot_err(out, e))?;
    }
    root.present().map_err(|e| plot_err(out, e))?;
    Ok(())
}

/// Escape probability per condition of an escape study (`escape_study.csv` in
/// `dir`), with Wilson 95 % intervals as error bars, into `out` (PNG).
pub fn escape_probability(dir: &Path, out: &Path) -> Result<()> {
    font();
    let path = dir.join("escape_study.csv");
    let mut rdr = csv::Reader::from_path(&path).map_err(|e| {
        crate::error::InputErrors::single(&path, "(file)", format!("cannot read: {e}"))
    })?;
    let headers: Vec<String> = rdr
        .headers()
        .map_err(|e| Error::Other(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let idx = |n: &str| headers.iter().position(|h| h == n);
    let (Some(p), Some(lo), Some(hi), Some(runs)) = (
        idx("probability"),
        idx("wilson95_low"),
        idx("wilson95_high"),
        idx("runs"),
    ) else {
        return Err(crate::error::InputErrors::single(
            &path,
            "(header)",
            "not an escape study table",
        )
        .into());
    };
    let axes = runs; // the axis columns come first
    let mut rows = vec![];
    for rec in rdr.records() {
        let rec = rec.map_err(|e| Error::Other(e.to_string()))?;
        let label: Vec<String> = (0..axes)
            .map(|i| format!("{} = {}", headers[i], &rec[i]))
            .collect();
        let num = |i: usize| rec[i].parse::<f64>().unwrap_or(f64::NAN);
        rows.push((label.join(", "), num(p), num(lo), num(hi), num(runs)));
    }
    let root = BitMapBackend::new(out, (1000, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
    let n = rows.len().max(1);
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
    let labels: Vec<String> = rows.iter().map(|r| r.0.clone()).collect();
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
    chart
        .draw_series(
            rows.iter()
                .enumerate()
                .map(|(i, r)| ErrorBar::new_vertical(i as f64, r.2, r.1, r.3, BLUE.filled(), 12)),
        )
        .map_err(|e| plot_err(out, e))?;
    chart
        .draw_series(rows.iter().enumerate().map(|(i, r)| {
            Text::new(
                format!("n = {}", r.4),
                (i as f64 + 0.05, (r.3 + 0.03).min(0.97)),
                ("sans-serif", 14),
            )
        }))
        .map_err(|e| plot_err(out, e))?;
    root.present().map_err(|e| plot_err(out, e))?;
    Ok(())
}

/// Tension extremes of a sweep (`summary.csv` in `dir`) against its first axis, one
/// line per value of the other axes (a convergence study: segment length against
/// substeps, say), into `out` (PNG).
pub fn sweep_extremes(dir: &Path, out: &Path) -> Result<()> {
    font();
    let path = dir.join("summary.csv");
    let mut rdr = csv::Reader::from_path(&path).map_err(|e| {
        crate::error::InputErrors::single(&path, "(file)", format!("cannot read: {e}"))
    })?;
    let headers: Vec<String> = rdr
        .headers()
        .map_err(|e| Error::Other(e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    let idx = |n: &str| headers.iter().position(|h| h == n);
    let (Some(seed), Some(tmax), Some(tmin)) =
        (idx("seed"), idx("tension_max_kN"), idx("tension_min_kN"))
    else {
        return Err(
            crate::error::InputErrors::single(&path, "(header)", "not a sweep summary").into(),
        );
    };
    // Columns 1..seed are the axes; the first is the abscissa.
    if seed < 2 {
        return Err(crate::error::InputErrors::single(
            &path,
            "(header)",
            "the sweep has no axis to plot against",
        )
        .into());
    }
    let mut groups: Vec<(String, Vec<(f64, f64, f64)>)> = vec![];
    for rec in rdr.records() {
        let rec = rec.map_err(|e| Error::Other(e.to_string()))?;
        let (Ok(x), Ok(hi), Ok(lo)) = (
            rec[1].parse::<f64>(),
            rec[tmax].parse::<f64>(),
            rec[tmin].parse::<f64>(),
        ) else {
            continue; // incomplete runs have no extremes
        };
        let key: Vec<String> = (2..seed)
            .map(|i| format!("{} = {}", headers[i], &rec[i]))
            .collect();
        let key = key.join(", ");
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push((x, hi, lo)),
            None => groups.push((key, vec![(x, hi, lo)])),
        }
    }
    let root = BitMapBackend::new(out, (1000, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(out, e))?;
    let halves = root.split_evenly((2, 1));
    let colors = [BLUE, RED, GREEN, BLACK, MAGENTA, CYAN];
    for (h, (which, title)) in halves.iter().zip([
        (1usize, "maximum top tension (kN)"),
        (2, "minimum top tension (kN)"),
    ]) {
        let pick = |p: &(f64, f64, f64)| if which == 1 { p.1 } else { p.2 };
        let pts = groups.iter().flat_map(|g| g.1.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in pts {
            x0 = x0.min(p.0);
            x1 = x1.max(p.0);
            y0 = y0.min(pick(p));
            y1 = y1.max(pick(p));
        }
        if x0 > x1 {
            continue;
        }
        let padx = ((x1 - x0) * 0.05).max(1e-6);
        let pady = ((y1 - y0) * 0.1).max(0.5);
        let mut chart = ChartBuilder::on(h)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .caption(title, ("sans-serif", 20))
            .build_cartesian_2d((x0 - padx)..(x1 + padx), (y0 - pady)..(y1 + pady))
            .map_err(|e| plot_err(out, e))?;
        chart
            .configure_mesh()
            .x_desc(headers[1].as_str())
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| plot_err(out, e))?;
        for (i, (name, pts)) in groups.iter().enumerate() {
            let c = colors[i % colors.len()];
            let mut line: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, pick(p))).collect();
            line.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart
                .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))
                .map_err(|e| plot_err(out, e))?
                .label(if name.is_empty() {
                    "runs"
                } else {
                    name.as_str()
                })
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
            chart
                .draw_series(line.into_iter().map(|p| Circle::new(p, 4, c.filled())))
                .map_err(|e| plot_err(out, e))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| plot_err(out, e))?;
    }
    root.present().map_err(|e| plot_err(out, e))?;
    Ok(())
}
