//! The Markdown tables of a run and of a sweep.

use std::path::Path;

use super::series::{Stats, Summary};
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

/// A Markdown table in the form of the paper's Table 2: displacement, velocity and
/// acceleration ranges of ship (heave at O), hoisting point B and load (about its
/// static position), and the rope tension range.
pub fn table2_markdown(summary: &Summary) -> String {
    let q = &summary.quantities;
    let cell = |name: &str, scale: f64, dec: usize| {
        q.get(name)
            .map_or_else(|| "/".to_string(), |s| range_text(s, scale, dec))
    };
    let mut s = format!(
        "# {} — ranges in the form of Table 2 (Xie et al. 2023)\n\n\
         Model: {}, status: {}, simulated {:.1} s, {} samples, seed {}.\n\n\
         | Object | Displacement (m) | Velocity (m/s) | Acceleration (m/s²) | Tension (kN) |\n\
         |---|---|---|---|---|\n",
        summary.scene_name,
        summary.model,
        summary.status,
        summary.simulated_s,
        summary.samples,
        summary.seed
    );
    for (label, prefix) in [
        ("Ship (heave at O)", "ship_heave"),
        ("Hoisting point B", "b_heave"),
        ("Load", "load"),
    ] {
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
        s.push_str("\n| Metric | Value |\n|---|---|\n");
        for (k, v) in &summary.metrics {
            // No "-0.0000" for a value that rounds to zero.
            let v = if v.abs() < 5e-5 { 0.0 } else { *v };
            s.push_str(&format!("| {k} | {v:.4} |\n"));
        }
    }
    if let Some(e) = &summary.error {
        s.push_str(&format!("\n**Run incomplete:** {e}\n"));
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
    for row in rows {
        md.push_str(&format!("| {} |\n", row.join(" | ")));
        csv.write_record(row)
            .map_err(|e| Error::Other(e.to_string()))?;
    }
    let bytes = csv.into_inner().map_err(|e| Error::Other(e.to_string()))?;
    std::fs::write(dir.join(format!("{stem}.csv")), bytes).map_err(|e| Error::io(dir, e))?;
    std::fs::write(dir.join(format!("{stem}.md")), md).map_err(|e| Error::io(dir, e))?;
    Ok(())
}
