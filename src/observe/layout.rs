//! The viewer layout a recording carries (rerun blueprint) and the deck geometry
//! drawn for its close-up.
//!
//! Left, 58 % of the width: the deck close-up on top (62 % of the height; origin
//! `world/ship`, so it moves with the ship; it holds the aft deck, A-frame,
//! sheave, drum, the lead from drum to sheave and the top of the rope, not the
//! whole line, so the viewer frames the rig), below it the load view (origin
//! `world/load`: the load and the rope's last metres) beside the whole-line view
//! (`world`). Right: time series of the tension, the load's motion, the sheave
//! contact (only when the scene has `[contact]`, the only runs that record it),
//! the ship and winch, the compensation efficiency, and the event log. The side
//! panels start collapsed so the views get the window.

use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel, Spatial3DView,
    TextLogView, TimePanel, TimeSeriesView, Vertical,
};

use nalgebra::Vector3;

/// Share of the window's width the 3D views take (the left column).
pub const LEFT_COLUMN_SHARE: f32 = 0.58;
/// Share of the left column's height the deck close-up takes (the top row).
pub const DECK_ROW_SHARE: f32 = 0.62;
/// Length of the rope drawn in the deck close-up, from the top along the line (m).
pub const DECK_ROPE_M: f64 = 5.0;
/// Length of the rope drawn in the load view, from the load along the line (m).
pub const LOAD_ROPE_M: f64 = 3.0;

/// Entities of the deck close-up.
const DECK_CONTENTS: &[&str] = &[
    "world/ship/deck/**",
    "world/ship/a_frame/**",
    "world/ship/sheave/**",
    "world/ship/drum/**",
    "world/ship/lead/**",
    "world/sheave_contact/**",
    "world/rope/top/**",
];

/// The layout for a recording: with a ship (else no deck view), with the sheave
/// contact model (else no sheave plots), with AHC (else no efficiency plot).
pub fn blueprint(ship: bool, sheave_contact: bool, ahc: bool) -> Blueprint {
    let load = Spatial3DView::new("Load")
        .with_origin("world/load")
        .with_contents(["world/load/**", "world/rope/bottom/**"]);
    let line = Spatial3DView::new("Whole line").with_origin("world");
    let bottom = Horizontal::new([load.into(), line.into()]);
    let left: ContainerLike = match ship {
        true => Vertical::new([
            Spatial3DView::new("Deck")
                .with_origin("world/ship")
                .with_contents(DECK_CONTENTS.iter().copied())
                .into(),
            bottom.into(),
        ])
        .with_row_shares([DECK_ROW_SHARE, 1.0 - DECK_ROW_SHARE])
        .into(),
        false => bottom.into(),
    };
    let mut plots: Vec<ContainerLike> = vec![
        TimeSeriesView::new("Tension (kN)")
            .with_origin("plots/tension")
            .into(),
        TimeSeriesView::new("Load motion (m, m/s, m/s²)")
            .with_origin("plots/load")
            .into(),
    ];
    if sheave_contact {
        plots.push(
            TimeSeriesView::new("Sheave contact (kN, deg, m/s, mm)")
                .with_origin("plots/sheave")
                .into(),
        );
    }
    plots.push(
        TimeSeriesView::new("Ship and winch (m, deg, m/s)")
            .with_contents(["plots/ship/**", "plots/b/**", "plots/winch/**"])
            .into(),
    );
    if ahc {
        plots.push(
            TimeSeriesView::new("AHC efficiency 1 − σ(load)/σ(B)")
                .with_origin("plots/ahc")
                .into(),
        );
    }
    plots.push(TextLogView::new("Events").with_origin("events").into());
    Blueprint::new(
        Horizontal::new([left, Vertical::new(plots).into()])
            .with_column_shares([LEFT_COLUMN_SHARE, 1.0 - LEFT_COLUMN_SHARE]),
    )
    .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
    .with_time_panel(TimePanel::new().with_state(PanelState::Collapsed))
}

/// The rig's points a close-up needs (ship frame, m).
#[derive(Debug, Clone, Copy)]
pub struct Rig {
    /// A-frame pivot A.
    pub a: Vector3<f64>,
    /// A-frame tip B.
    pub b: Vector3<f64>,
    /// Sheave pitch radius.
    pub sheave_radius_m: f64,
    /// Drum axle.
    pub drum_position_m: [f64; 3],
    /// Drum barrel radius.
    pub drum_radius_m: f64,
    /// Hull length.
    pub length_m: f64,
    /// Hull beam.
    pub beam_m: f64,
}

/// The aft deck as drawn (ship frame): a slab whose top is at the A-frame pivot
/// or under the drum's flanges, whichever is lower, from 4 m forward of the drum
/// or the pivot, whichever is further forward, to the stern or the pivot,
/// whichever is further aft; centre and half sizes (m).
pub fn deck_slab(v: &Rig) -> ([f32; 3], [f32; 3]) {
    let d = v.drum_position_m;
    let top = v.a.z.min(d[2] - 1.6 * v.drum_radius_m);
    let x0 = v.a.x.min(d[0]) - 4.0;
    let x1 = (v.length_m / 2.0).max(v.a.x);
    (
        [((x0 + x1) / 2.0) as f32, 0.0, (top - 0.05) as f32],
        [((x1 - x0) / 2.0) as f32, (v.beam_m / 2.0) as f32, 0.05],
    )
}

/// The lead from the drum's top over the sheave's top to the aft rim at B, where
/// the line leaves it (ship frame, m): a straight piece, then a quarter of the
/// pitch circle.
pub fn lead(v: &Rig) -> Vec<[f32; 3]> {
    let d = v.drum_position_m;
    let (cx, cz, r) = (v.b.x - v.sheave_radius_m, v.b.z, v.sheave_radius_m);
    let mut pts = vec![[d[0] as f32, d[1] as f32, (d[2] + v.drum_radius_m) as f32]];
    for k in 0..=8 {
        let a = std::f64::consts::FRAC_PI_2 * (1.0 - k as f64 / 8.0);
        pts.push([(cx + r * a.cos()) as f32, 0.0, (cz + r * a.sin()) as f32]);
    }
    pts
}

/// The first `len_m` of a polyline along its length (the whole line if shorter).
pub fn head(points: &[[f64; 3]], len_m: f64) -> Vec<[f64; 3]> {
    let mut out = vec![];
    let mut left = len_m;
    for w in points.windows(2) {
        if out.is_empty() {
            out.push(w[0]);
        }
        let d = [w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if l >= left {
            let f = if l > 0.0 { left / l } else { 0.0 };
            out.push([w[0][0] + f * d[0], w[0][1] + f * d[1], w[0][2] + f * d[2]]);
            return out;
        }
        out.push(w[1]);
        left -= l;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::head;

    /// The head of a polyline has the length asked for, ends on the line, and is
    /// the whole line when that is shorter (lengths exact to rounding, 1e-12 m).
    #[test]
    fn head_cuts_a_polyline_at_a_length() {
        let line = [[0.0, 0.0, 0.0], [0.0, 0.0, -10.0], [3.0, 0.0, -14.0]];
        let h = head(&line, 12.5);
        assert_eq!(h.len(), 3);
        let last = h[2];
        assert!((last[0] - 1.5).abs() < 1e-12 && (last[2] + 12.0).abs() < 1e-12);
        assert_eq!(head(&line, 100.0), line.to_vec());
        assert_eq!(head(&line, 4.0), vec![[0.0, 0.0, 0.0], [0.0, 0.0, -4.0]]);
    }
}
