//! Studies of many runs: parameter sweeps and escape-probability studies.

pub mod escape;
pub mod sweep;
