//! Studies of many runs: parameter sweeps and escape-probability studies.

pub mod escape;
#[path = "../sweep.rs"]
pub mod sweep;
