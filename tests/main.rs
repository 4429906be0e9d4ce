//! All integration tests, as one binary (each file in tests/ would link rapier and
//! rerun on its own). Each module checks one physical concept against an
//! independent reference: analytic solutions or published formulas.

mod analytic;
mod architecture;
mod cli;
mod common;
mod contact;
mod control;
mod external_ahc;
mod flexible;
mod galpha;
mod line_cases;
mod memory;
mod output_formats;
mod paper_trends;
mod plots;
mod properties;
mod reference;
mod reliability;
mod rough_edges;
mod safety;
mod scene_errors;
mod sea;
mod statistics;
mod sweep;
mod vessel;
mod vessel_data;
