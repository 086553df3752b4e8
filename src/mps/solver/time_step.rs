//! The step's length: the limits (acoustic or flow, viscous, force, growth, cap, fixed) and the
//! landing on an output time.

use super::Simulation;
use crate::state::DtLimit;

impl Simulation {
    /// Choose the next time step, not stepping past `t_stop`.
    pub fn choose_dt(&self, t_stop: f64) -> (f64, DtLimit) {
        let (dt, lim) = self.limited_dt();
        (self.landing(dt, t_stop), lim)
    }

    /// `dt`, shortened to land exactly on `t_stop` when it would reach or pass it. With the
    /// semi-implicit pressure the steps up to `t_stop` share what is left evenly (⌈left/dt⌉
    /// equal steps), so that no step is much shorter than the one before: the density source's
    /// share of the pressure scales as 1/Δt², and a sliver of a step changed the still syrup
    /// tank's bed pressure by 20 %.
    pub(super) fn landing(&self, dt: f64, t_stop: f64) -> f64 {
        let left = t_stop - self.state.t;
        if left < dt * (1.0 + 1e-9) {
            left
        } else if self.params.semi_implicit() && left.is_finite() {
            left / (left / dt - 1e-9).ceil()
        } else {
            dt
        }
    }

    /// The next time step the limits allow and which one set it.
    pub(super) fn limited_dt(&self) -> (f64, DtLimit) {
        let p = &self.params;
        let s = &self.state;
        // The semi-implicit pressure scales as 1/Δt² of the density error it removes, so a
        // limit on the measured acceleration would feed back (a smaller step, a larger pressure,
        // a larger acceleration): its force limit uses the body forces alone.
        let a0 = if s.step == 0 || p.semi_implicit() {
            let g = [
                p.gravity[0] + p.body_force[0],
                p.gravity[1] + p.body_force[1],
            ];
            (g[0] * g[0] + g[1] * g[1]).sqrt()
        } else {
            s.a_max
        };
        let (mut dt, mut lim) = if p.semi_implicit() {
            let flow = if s.v_max > 0.0 {
                p.cfl * p.l0 / s.v_max
            } else {
                f64::INFINITY
            };
            (flow, DtLimit::Flow)
        } else {
            (p.dt_acoustic(s.v_max), DtLimit::Acoustic)
        };
        if p.dt_viscous < dt {
            dt = p.dt_viscous;
            lim = DtLimit::Viscous;
        }
        if a0 > 0.0 {
            let c = if p.semi_implicit() {
                p.ppe.gravity_coef
            } else {
                p.force_coef
            };
            let f = c * (p.l0 / a0).sqrt();
            if f < dt {
                dt = f;
                lim = DtLimit::Force;
            }
        }
        if p.semi_implicit() && s.step > 0 {
            let g = p.ppe.dt_growth * s.dt_free;
            if g < dt {
                dt = g;
                lim = DtLimit::Growth;
            }
        }
        if p.dt_max < dt {
            dt = p.dt_max;
            lim = DtLimit::Cap;
        }
        if let Some(f) = p.dt_fixed {
            dt = f;
            lim = DtLimit::Fixed;
        }
        (dt, lim)
    }
}
