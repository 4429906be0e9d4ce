//! A sweep's tension extremes against its first axis.

use std::path::Path;

use plotters::prelude::*;

use super::table::{COLORS, Table, case_text, font, header, header_height, study_case, write_png};
use super::{Panel, Series};
use crate::error::{InputErrors, Result};

/// Tension extremes of a sweep (`summary.csv` in `dir`) against its first axis, one
/// series per value of the other axes (a convergence study: segment length against
/// time step, say), into `out` (PNG, 1000×900). A numeric first axis gives lines
/// through the points; any other (`ahc.mode`, `sea.record`) gives points at the
/// category positions, labelled, in the sweep's order. No complete run is an
/// input error and writes nothing.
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
    let numeric = t.rows.iter().all(|r| Table::num(r, 1).is_finite());
    let mut categories: Vec<String> = vec![];
    for r in &t.rows {
        if !categories.iter().any(|c| c == &r[1]) {
            categories.push(r[1].to_string());
        }
    }
    let key = |rec: &csv::StringRecord| {
        (2..seed)
            .map(|i| format!("{} = {}", t.headers[i], &rec[i]))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut keys: Vec<String> = vec![];
    for r in &t.rows {
        if !keys.contains(&key(r)) {
            keys.push(key(r));
        }
    }
    let mut panels = vec![];
    for (col, title, y_desc) in [
        (tmax, "maximum tension at the top", "tension (kN)"),
        (tmin, "minimum tension at the top", "tension (kN)"),
    ] {
        let mut series: Vec<Series> = keys
            .iter()
            .enumerate()
            .map(|(k, _)| (vec![], COLORS[k % COLORS.len()]))
            .collect();
        for rec in &t.rows {
            let y = Table::num(rec, col);
            let k = keys.iter().position(|g| *g == key(rec)).expect("listed");
            let x = if numeric {
                Table::num(rec, 1)
            } else {
                // Side by side around the category, so series do not hide each other.
                let c = categories
                    .iter()
                    .position(|c| c == &rec[1])
                    .expect("listed");
                c as f64 + 0.08 * (k as f64 - (keys.len() as f64 - 1.0) / 2.0)
            };
            if y.is_finite() {
                series[k].0.push((x, y)); // incomplete runs have no extremes
            }
        }
        for s in &mut series {
            s.0.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        panels.push((col, title, y_desc, series));
    }
    let panels: Vec<Panel> = panels
        .into_iter()
        .map(|(_, title, y_desc, series)| Panel {
            title,
            x_desc: &t.headers[1],
            y_desc,
            series,
            markers: true,
            categories: (!numeric).then_some(categories.as_slice()),
        })
        .collect();
    if let Some(p) = panels.iter().find(|p| !p.has_points()) {
        return Err(InputErrors::single(
            &t.path,
            if p.title.starts_with("max") {
                "tension_max_kN"
            } else {
                "tension_min_kN"
            },
            format!(
                "none of the sweep's {} runs has a value (incomplete runs have none): \
                 nothing to plot",
                t.rows.len()
            ),
        )
        .into());
    }
    let entries: Vec<(String, RGBColor)> = keys
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let text = if g.is_empty() { "all runs" } else { g };
            (text.to_string(), COLORS[k % COLORS.len()])
        })
        .collect();
    let title = format!("Tension extremes against {}", t.headers[1]);
    let sub = case_text(study_case(dir).as_ref());
    write_png(out, (1000, 900), |root| {
        let (top, rest) = root.split_vertically(header_height(entries.len()));
        header(&top, out, (&title, &sub), &entries)?;
        for (area, p) in rest.split_evenly((2, 1)).iter().zip(&panels) {
            p.draw(area, out)?;
        }
        Ok(())
    })
}
