//! The solve's residual at the iterate, and the bushings' active set there.

use nalgebra::Vector6;

use super::{GenAlphaLine, ang, lin};

impl GenAlphaLine {
    /// The residual M·v̇ + ω × Iω − F of every free body at the iterate, into
    /// `work` (row i for body i; a given body's row is zero), and the scalar
    /// unknowns' into `sres`.
    pub(super) fn residual(&mut self) {
        self.residual_from(false);
    }

    /// [`Self::residual`]; `arms_fresh`: `arms` holds the joints' arms at this
    /// iterate (the active set was updated on it), which the forces then take.
    pub(super) fn residual_from(&mut self, arms_fresh: bool) {
        let n = self.bodies.len();
        for i in 0..n {
            if !self.bodies[i].free {
                self.work[i] = Vector6::zeros();
                continue;
            }
            let s = self.s1[i];
            let iw = self.inertia(i, &s.q);
            self.iw[i] = iw;
            let vd = self.vd1[i];
            let m = self.bodies[i].mass_kg;
            let l = lin(&vd) * m;
            let a = iw * ang(&vd) + s.w.cross(&(iw * s.w));
            self.work[i] = Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z) - self.own_force(i, &s);
        }
        for k in 0..n - 1 {
            let (sa, sb) = (&self.s1[k], &self.s1[k + 1]);
            let arms = if arms_fresh {
                self.arms[k]
            } else {
                self.laws[k].arms(sa, sb)
            };
            let (fa, fb) = self.laws[k].forces_at(&arms, sa, sb, self.taut[k]);
            if self.bodies[k].free {
                self.work[k] -= fa;
            }
            if self.bodies[k + 1].free {
                self.work[k + 1] -= fb;
            }
            // The drum takes the first joint's pull on body 0, through its lever.
            if k == 0
                && let Some(d) = &self.drum
            {
                let lever = d.lever(&self.g_now);
                self.sres[d.border] = d.residual(lever.dot(&fa));
            }
        }
        for k in 0..self.wheels.len() {
            let mut now = std::mem::take(&mut self.wheels[k].now);
            let w = &self.wheels[k];
            let mount = self.g_now[w.mount_slot];
            let (c, a) = w.frame(&mount);
            let mut torque = 0.0;
            for (touch, &(i, half)) in now.iter_mut().zip(&w.candidates) {
                let (f, t, any) = w.force_in(&self.s1[i], half, &mount, &c, &a, w.dof.v1);
                *touch = any;
                if self.bodies[i].free {
                    self.work[i] -= f;
                }
                torque += t;
            }
            if let Some(j) = w.border {
                self.sres[j] = w.residual(torque);
            }
            self.wheels[k].now = now;
        }
    }

    /// Sets the active set from the iterate, keeping each joint's arms there
    /// (`arms`); whether it changed.
    pub(super) fn update_active_set(&mut self) -> bool {
        let mut changed = false;
        for k in 0..self.laws.len() {
            let arms = self.laws[k].arms(&self.s1[k], &self.s1[k + 1]);
            self.arms[k] = arms;
            // A joint laid exactly at its rest length counts as taut.
            let taut = arms.stretch() > -1e-12;
            changed |= taut != self.taut[k];
            self.taut[k] = taut;
        }
        changed
    }
}
