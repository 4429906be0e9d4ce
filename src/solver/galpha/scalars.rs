//! The solve's scalar unknowns beside the bodies (the sheave's spin, the
//! drum's angle), and the line search that keeps Newton from cycling on the
//! regularised friction.

use rapier3d_f64::prelude::*;

use super::DrumTerm;
use super::wheel::{SpinDof, WheelTerm};
use super::{GenAlphaLine, ang, lin};

/// Halvings of a Newton correction that raised the residual, at most.
const MAX_BACKTRACKS: usize = 8;
/// Armijo's sufficient decrease: a step of α times the Newton correction is
/// taken when the merit ‖r‖² fell to (1 − 2·c·α) of its value, the Newton
/// direction's slope being −2‖r‖² (Nocedal & Wright, Numerical Optimization,
/// Alg. 3.1, c = 10⁻⁴ as there).
const ARMIJO: f64 = 1e-4;

/// The scalar degrees of freedom: the wheels' spins, then the drum's (a
/// function of the two fields, so that a caller may hold another field).
pub(super) fn scalar_dofs<'a>(
    wheels: &'a mut [WheelTerm],
    drum: &'a mut Option<DrumTerm>,
) -> impl Iterator<Item = &'a mut SpinDof> {
    wheels
        .iter_mut()
        .map(|w| &mut w.dof)
        .chain(drum.iter_mut().map(|d| &mut d.dof))
}

/// Their values, in that order.
pub(super) fn scalar_values<'a>(
    wheels: &'a [WheelTerm],
    drum: &'a Option<DrumTerm>,
) -> impl Iterator<Item = SpinDof> + 'a {
    wheels
        .iter()
        .map(|w| w.dof)
        .chain(drum.iter().map(|d| d.dof))
}

impl GenAlphaLine {
    /// Every scalar degree of freedom: the wheels' spins, then the drum's.
    pub(super) fn scalar_dofs(&mut self) -> impl Iterator<Item = &mut SpinDof> {
        scalar_dofs(&mut self.wheels, &mut self.drum)
    }

    /// Applies `alpha` times the Newton corrections `ds` (in border order) to
    /// the scalar unknowns; the largest, as a rim's or an anchor's travel
    /// rate (m/s²).
    pub(super) fn correct_scalars(&mut self, ds: &[f64], alpha: f64) -> f64 {
        let (sc, h) = (self.scheme, self.h);
        let mut size: f64 = 0.0;
        for w in &mut self.wheels {
            if let Some(j) = w.border {
                size = size.max(w.correct(&sc, h, ds[j] * alpha));
            }
        }
        if let Some(d) = &mut self.drum {
            size = size.max(d.correct(&sc, h, ds[d.border] * alpha));
        }
        self.place_drum();
        size
    }

    /// Body 0's state at the iterate, from the drum's angle and the mount's.
    pub(super) fn place_drum(&mut self) {
        if let Some(d) = &self.drum {
            self.s1[0] = d.state(&self.g_now, d.dof.x1, d.dof.v1);
        }
    }

    /// The drum's spin relative to its mount at the start, from the world.
    pub(super) fn init_drum(&mut self, world: &PhysicsWorld) {
        if let Some(d) = &mut self.drum {
            d.dof = d.start_dof(world, &self.g_end[d.mount_slot]);
            self.s0[0] = d.state(&self.g_end, 0.0, d.dof.v0);
        }
    }

    /// After the start's residual: each scalar's acceleration from it.
    pub(super) fn start_scalars(&mut self) {
        for w in &mut self.wheels {
            if let (Some(j), true) = (w.border, w.free) {
                w.dof.start(-self.sres[j] / w.inertia());
            }
        }
        if let Some(d) = &mut self.drum {
            d.start(self.sres[d.border]);
        }
    }

    /// The residual's size as accelerations (m/s², a rotation's times the
    /// body's lever; the spins' times the rim or the anchor), squared and
    /// summed.
    pub(super) fn merit(&self) -> f64 {
        let bodies: f64 = self
            .free()
            .iter()
            .map(|&i| {
                let (r, b) = (self.work[i], &self.bodies[i]);
                let lever = b.lever_m.max(1e-3);
                (lin(&r).norm_squared() + ang(&r).norm_squared() / (lever * lever))
                    / (b.mass_kg * b.mass_kg)
            })
            .sum();
        let wheels: f64 = self
            .wheels
            .iter()
            .filter_map(|w| w.border.map(|j| self.sres[j] / w.inertia() * w.rim_m()))
            .map(|r| r * r)
            .sum();
        let drum = self.drum.as_ref().map_or(0.0, |d| {
            let r = self.sres[d.border] / d.inertia_kg_m2() * d.rim_m;
            r * r
        });
        bodies + wheels + drum
    }

    /// After a full Newton correction (in `work`, and `ds` for the scalars)
    /// from an iterate whose merit was `phi`: while the merit rose, the
    /// correction is halved (backtracking, as for Newton on a sigmoid such as
    /// the regularised friction, which otherwise cycles). Leaves the residual
    /// at the iterate taken.
    pub(super) fn line_search(&mut self, phi: f64, ds: &[f64]) {
        self.dir.copy_from_slice(&self.work);
        self.residual();
        let mut alpha = 1.0;
        for _ in 0..MAX_BACKTRACKS {
            if self.merit() <= phi * (1.0 - 2.0 * ARMIJO * alpha) {
                return;
            }
            alpha *= 0.5;
            for &i in self.free().iter() {
                self.vd1[i] -= self.dir[i] * alpha;
                self.advance(i);
            }
            self.correct_scalars(ds, -alpha);
            self.residual();
        }
    }
}
