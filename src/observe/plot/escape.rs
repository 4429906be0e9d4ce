//! An escape study's probability per condition.

use std::path::Path;

use plotters::prelude::*;

use super::table::{
    Table, case_text, font, header, header_height, plot_err, study_case, write_png,
};
use crate::error::{InputErrors, Result};

/// Escape probability per condition of an escape study (`escape_study.csv` in
/// `dir`), with Wilson 95 % intervals as error bars and the runs per condition,
/// under a caption with the sea and run length, into `out` (PNG, 1000×640). A
/// study with no condition that has runs is an input error and writes nothing.
pub fn escape_probability(dir: &Path, out: &Path) -> Result<()> {
    font();
    let t = Table::read(dir.join("escape_study.csv"))?;
    let [p, lo, hi, runs] = t.cols(
        ["probability", "wilson95_low", "wilson95_high", "runs"],
        "an escape study table",
    )?;
    let num = Table::num;
    if !t.rows.iter().any(|r| num(r, p).is_finite()) {
        return Err(InputErrors::single(
            &t.path,
            "probability",
            format!(
                "none of the {} conditions has a probability: nothing to plot",
                t.rows.len()
            ),
        )
        .into());
    }
    // The axis columns come first, before `runs`. Label each condition by the axes
    // that vary, with the field's last name (`groove_depth_ratio = 0.3`).
    let varies: Vec<usize> = (0..runs)
        .filter(|&i| t.rows.iter().any(|r| r[i] != t.rows[0][i]))
        .collect();
    let fixed: Vec<String> = (0..runs)
        .filter(|i| !varies.contains(i))
        .map(|i| format!("{} = {}", t.headers[i], &t.rows[0][i]))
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
    let mut sub = case_text(study_case(dir).as_ref());
    if !fixed.is_empty() {
        sub += &format!("; {}", fixed.join(", "));
    }
    let n = t.rows.len();
    write_png(out, (1000, 640), |root| {
        let e = |e| plot_err(out, e);
        let (top, rest) = root.split_vertically(header_height(0));
        let title = "Sheave escape probability per run, with its Wilson 95 % interval";
        header(&top, out, (title, &sub), &[])?;
        let mut chart = ChartBuilder::on(&rest)
            .margin(15)
            .x_label_area_size(60)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), 0.0..1.0)
            .map_err(e)?;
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
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(e)?;
        let shown = || {
            t.rows
                .iter()
                .enumerate()
                .filter(|(_, r)| num(r, p).is_finite())
        };
        chart
            .draw_series(shown().map(|(i, r)| {
                ErrorBar::new_vertical(
                    i as f64,
                    num(r, lo),
                    num(r, p),
                    num(r, hi),
                    BLUE.filled(),
                    12,
                )
            }))
            .map_err(e)?;
        chart
            .draw_series(shown().map(|(i, r)| {
                Text::new(
                    format!(
                        "{}/{} escaped",
                        &r[t.col("escaped").unwrap_or(runs)],
                        &r[runs]
                    ),
                    (i as f64 + 0.05, (num(r, hi) + 0.03).min(0.97)),
                    ("sans-serif", 14),
                )
            }))
            .map_err(e)?;
        Ok(())
    })
}
