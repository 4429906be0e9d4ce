//! The environment: the sea's spectra and irregular waves, motion records, the
//! ship's response (RAOs) and motion, and the water's forces on the line. A new
//! spectrum goes in `sea.rs`, a new source of ship motion in `vessel.rs`.

pub mod hydro;
pub mod rao;
pub mod rao_import;
pub mod sea;
pub mod vessel;
