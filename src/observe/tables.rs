//! The Markdown tables of a run and of a sweep.

use std::path::Path;

use super::series::{Stats, Summary};
use super::stats::LiftAnalysis;
use crate::error::{Error, Result};

/// A range "a to b" with a sign on each end, as the paper's tables print them.
pub fn range_text(s: &Stats, scale: f64, decimals: usize) -> String {
    format!(
        "{:+.*} to {:+.*}",
        decimals,
        s.min * scale,
        decimals,
        s.max * scale
    )
}

/// The Markdown summary of a run: titled by its scene, the lift-analysis
/// statistics over the analysis window, then the ranges over the whole run in
/// the layout of the paper's Table 2 and the whole-run metrics.
pub fn summary_markdown(summary: &Summary) -> String {
    let mut s = format!("# {}", summary.scene_name);
    if !summary.scene_description.is_empty() {
        s.push_str(&format!(": {}", summary.scene_description));
    }
    s.push_str(&format!(
        "\n\nModel: {}, status: {}, simulated {} s, {} samples, seed {}. Statistics: {}.\n",
        summary.model,
        summary.status,
        summary.simulated_s,
        summary.samples,
        summary.seed,
        summary.statistics_from
    ));
    if let Some(e) = &summary.error {
        s.push_str(&format!("\n**Run incomplete:** {e}\n"));
    }
    for n in &summary.notes {
        s.push_str(&format!("\n**Note:** {n}\n"));
    }
    match &summary.analysis {
        Some(a) => s.push_str(&lift_markdown(a)),
        None => {
            s.push_str("\nNo lift-analysis statistics: the run ended before its window began.\n")
        }
    }
    s.push_str(&table2_markdown(summary));
    s
}

/// The lift-analysis section of a run's Markdown summary.
fn lift_markdown(a: &LiftAnalysis) -> String {
    let opt = |x: Option<f64>, scale: f64, dec: usize| {
        x.map_or("undefined".to_string(), |v| fixed(v * scale, dec))
    };
    let mut s = format!(
        "\n## Lift analysis over {} to {} s (start {}; end {}; {} samples)\n\n\
         Most probable maxima (MPM) over a reference duration of {} s. Peaks are the maxima \
         between up-crossings of the mean. Tensions in kN.\n\n\
         | Quantity | Mean | Std | Min | Max | P99 | Tz (s) | Peaks | MPM Rayleigh | MPM Gumbel | \
         MPM Weibull-3p |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
        a.start_s, a.end_s, a.start_from, a.end_from, a.samples, a.reference_duration_s
    );
    for (name, q) in &a.quantities {
        let (scale, dec, unit) = if q.unit == "N" {
            (1e-3, 2, "kN")
        } else {
            (1.0, 3, q.unit.as_str())
        };
        let f = |v: f64| fixed(v * scale, dec);
        s.push_str(&format!(
            "| {name} ({unit}) | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            f(q.mean),
            f(q.std),
            f(q.min),
            f(q.max),
            f(q.percentiles["p99"]),
            opt(q.tz_s, 1.0, 2),
            q.peaks,
            opt(q.mpm_rayleigh.mpm, scale, dec),
            opt(q.mpm_gumbel.mpm, scale, dec),
            opt(q.mpm_weibull_3p.mpm, scale, dec),
        ));
    }
    s.push_str("\n| Lift figure (over the window) | Value |\n|---|---|\n");
    for (k, v) in &a.figures {
        s.push_str(&format!("| {k} | {} |\n", v.cell()));
    }
    for (k, why) in &a.undefined {
        s.push_str(&format!("\n`{k}` is undefined: {why}.\n"));
    }
    s
}

/// `v` to `dec` decimals, without the sign of a value that rounds to zero.
fn fixed(v: f64, dec: usize) -> String {
    let s = format!("{v:.dec$}");
    match s.strip_prefix('-') {
        Some(r) if r.chars().all(|c| c == '0' || c == '.') => r.to_string(),
        _ => s,
    }
}

/// The whole-run section of a run's Markdown summary: displacement, velocity
/// and acceleration ranges of ship (heave at O), hoisting point B and load
/// (about its static position) and the rope tension range, in the layout of
/// the paper's Table 2, then the whole-run metrics.
pub fn table2_markdown(summary: &Summary) -> String {
    let q = &summary.quantities;
    let cell = |name: &str, scale: f64, dec: usize| {
        q.get(name)
            .map_or_else(|| "/".to_string(), |s| range_text(s, scale, dec))
    };
    let mut s = format!(
        "\n## Ranges over the {}, in the layout of Table 2 (Xie et al. 2023)\n\n\
         | Object | Displacement (m) | Velocity (m/s) | Acceleration (m/s²) | Tension (kN) |\n\
         |---|---|---|---|---|\n",
        summary.metrics_span
    );
    // A bare line has no ship: its driven top is B.
    let rows: &[(&str, &str)] = if summary.case.is_bare_line() {
        &[("Driven top B (bare line)", "b_heave"), ("Load", "load")]
    } else {
        &[
            ("Ship (heave at O)", "ship_heave"),
            ("Hoisting point B", "b_heave"),
            ("Load", "load"),
        ]
    };
    for &(label, prefix) in rows {
        let disp = if prefix == "load" {
            "load_displacement_z_m".to_string()
        } else {
            format!("{prefix}_m")
        };
        let (vel, acc) = if prefix == "load" {
            (
                "load_velocity_z".to_string(),
                "load_acceleration_z".to_string(),
            )
        } else {
            (
                format!("{prefix}_velocity"),
                format!("{prefix}_acceleration"),
            )
        };
        s.push_str(&format!(
            "| {label} | {} | {} | {} | / |\n",
            cell(&disp, 1.0, 2),
            cell(&format!("{vel}_m_s"), 1.0, 2),
            cell(&format!("{acc}_m_s2"), 1.0, 1)
        ));
    }
    s.push_str(&format!(
        "| Rope | / | / | / | {} |\n",
        cell("rope_tension_n", 1e-3, 1)
    ));
    if !summary.metrics.is_empty() {
        s.push_str("\n| Metric (over the whole run) | Value |\n|---|---|\n");
        for (k, v) in &summary.metrics {
            s.push_str(&format!("| {k} | {} |\n", v.cell()));
        }
    }
    for (k, why) in &summary.metrics_undefined {
        s.push_str(&format!("\n`{k}` is undefined: {why}.\n"));
    }
    s
}

/// Writes a table as `dir/<stem>.csv` and as `dir/<stem>.md`: a Markdown table
/// after `preamble` (a title and any text, ending in a blank line).
pub fn write_table(
    dir: &Path,
    stem: &str,
    preamble: &str,
    header: &[String],
    rows: &[Vec<String>],
) -> Result<()> {
    let mut csv = csv::Writer::from_writer(vec![]);
    let mut md = format!(
        "{preamble}| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    csv.write_record(header)
        .map_err(|e| Error::Other(e.to_string()))?;
    // A Markdown cell holds one line and no bare `|`.
    let cell = |c: &String| c.replace('|', "\\|").replace('\n', "<br>");
    for row in rows {
        let cells: Vec<String> = row.iter().map(cell).collect();
        md.push_str(&format!("| {} |\n", cells.join(" | ")));
        csv.write_record(row)
            .map_err(|e| Error::Other(e.to_string()))?;
    }
    let bytes = csv.into_inner().map_err(|e| Error::Other(e.to_string()))?;
    std::fs::write(dir.join(format!("{stem}.csv")), bytes).map_err(|e| Error::io(dir, e))?;
    std::fs::write(dir.join(format!("{stem}.md")), md).map_err(|e| Error::io(dir, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_negative_zero() {
        assert_eq!(super::fixed(-0.0001, 3), "0.000");
        assert_eq!(super::fixed(-0.0006, 3), "-0.001");
        assert_eq!(super::fixed(2.5, 1), "2.5");
    }
}
