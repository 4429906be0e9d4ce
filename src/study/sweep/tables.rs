//! The summary tables (`summary.csv`, `summary.md`) of a sweep's results.

use std::path::Path;

use crate::error::Result;

use super::{RunResult, Sweep};

/// The quantities tabulated per run: (column, quantity, statistic, scale).
const TABLE: &[(&str, &str, &str, f64)] = &[
    ("load_disp_min_m", "load_displacement_z_m", "min", 1.0),
    ("load_disp_max_m", "load_displacement_z_m", "max", 1.0),
    ("load_vel_max_m_s", "load_velocity_z_m_s", "max", 1.0),
    ("tension_min_kN", "rope_tension_n", "min", 1e-3),
    ("tension_max_kN", "rope_tension_n", "max", 1e-3),
];

/// The lift-analysis figures tabulated per run, over its analysis window:
/// (column, JSON pointer into the run's `analysis`, scale).
const LIFT: &[(&str, &str, f64)] = &[
    (
        "tension_mpm_rayleigh_kN",
        "/quantities/rope_tension_n/mpm_rayleigh/mpm",
        1e-3,
    ),
    ("daf_mpm_rayleigh", "/figures/daf_mpm_rayleigh", 1.0),
    (
        "tension_mpm_weibull_3p_kN",
        "/quantities/rope_tension_n/mpm_weibull_3p/mpm",
        1e-3,
    ),
    ("slack_margin_load", "/figures/slack_margin_load", 1.0),
];

/// Writes `summary.csv` and `summary.md` for `results`.
pub fn write_tables(sweep: &Sweep, dir: &Path, results: &[RunResult]) -> Result<()> {
    let fields: Vec<&str> = sweep.spec.axes.iter().map(|a| a.field.as_str()).collect();
    let mut header: Vec<String> = vec!["run".into()];
    header.extend(fields.iter().map(|f| f.to_string()));
    header.extend(["seed".into(), "status".into()]);
    header.extend(TABLE.iter().map(|t| t.0.to_string()));
    header.extend([
        "compensation_efficiency_std".into(),
        "slack_fraction".into(),
    ]);
    header.extend(LIFT.iter().map(|l| l.0.to_string()));
    header.push("error".into());
    let mut rows = Vec::with_capacity(results.len());
    for r in results {
        let mut row: Vec<String> = vec![r.run.to_string()];
        row.extend(
            fields
                .iter()
                .map(|f| r.params.get(*f).cloned().unwrap_or_default()),
        );
        row.extend([r.seed.to_string(), r.status.clone()]);
        for (_, q, stat, scale) in TABLE {
            row.push(r.quantities.get(*q).map_or(String::new(), |s| {
                let v = match *stat {
                    "min" => s.min,
                    _ => s.max,
                };
                format!("{:.4}", v * scale)
            }));
        }
        for m in ["compensation_efficiency_std", "slack_fraction"] {
            row.push(
                r.metrics
                    .get(m)
                    .and_then(|v| v.number())
                    .map_or(String::new(), |v| format!("{v:.4}")),
            );
        }
        for (_, pointer, scale) in LIFT {
            row.push(
                r.analysis
                    .as_ref()
                    .and_then(|a| a.pointer(pointer))
                    .and_then(serde_json::Value::as_f64)
                    .map_or(String::new(), |v| format!("{:.4}", v * scale)),
            );
        }
        // Why a run did not complete: what its summary.json says.
        row.push(r.error.clone().unwrap_or_default());
        rows.push(row);
    }
    crate::observe::write_table(
        dir,
        "summary",
        &format!(
            "# Sweep {}\n\nWhole-run ranges; the MPM (3 h unless the scene says), DAF and \
             slack margin columns over each run's analysis window (docs/statistics.md); \
             `error` says why a run did not complete.\n\n",
            sweep.spec.name
        ),
        &header,
        &rows,
    )
}
