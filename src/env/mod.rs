//! The environment: the sea's spectra and irregular waves, motion records, the
//! ship's response (RAOs) and motion, and the water's forces on the line. A new
//! spectrum goes in `sea.rs`, a new source of ship motion in `vessel.rs`.

pub mod hydro;
pub mod rao;
pub mod rao_import;
pub mod sea;
pub mod vessel;

/// The first of the `read` columns that a CSV header names twice (which one
/// would be read is then a guess); columns not read are not looked at.
pub(crate) fn twice_named<'a>(headers: &'a csv::StringRecord, read: &[&str]) -> Option<&'a str> {
    headers
        .iter()
        .enumerate()
        .find(|&(k, h)| read.contains(&h) && headers.iter().take(k).any(|g| g == h))
        .map(|(_, h)| h)
}
