//! The optional particle collision model (Koshizuka): fluid pairs closer than the trigger
//! distance that approach each other exchange the approaching part of their relative normal
//! velocity.

use super::neighbours::{wrap_dx, Neighbours};
use super::solver::fluid_pass;
use crate::state::{Kind, State};

/// Apply the collisions of one step `dt` (s) to the fluid velocities and positions, for pairs
/// closer than `dist` (m) with restitution `e` (dimensionless); `du`, `dv` are scratch, one entry
/// per particle.
pub fn collide(
    st: &mut State,
    nb: &Neighbours,
    period_x: Option<f64>,
    (dist, e): (f64, f64),
    dt: f64,
    du: &mut [f64],
    dv: &mut [f64],
) {
    let s = &*st;
    let per = period_x;
    let d2 = dist * dist;
    fluid_pass(s, du, dv, |i| {
        let (mut du, mut dv) = (0.0, 0.0);
        for &j in nb.of(i) {
            let j = j as usize;
            let dx = wrap_dx(s.x[j] - s.x[i], per);
            let dy = s.y[j] - s.y[i];
            let r2 = dx * dx + dy * dy;
            if r2 >= d2 || r2 == 0.0 {
                continue;
            }
            let r = r2.sqrt();
            let (ex, ey) = (dx / r, dy / r);
            let vn = (s.u[i] - s.u[j]) * ex + (s.v[i] - s.v[j]) * ey;
            if vn > 0.0 {
                // Fluid pairs share the exchange; walls take none of it.
                let share = if s.kind[j] == Kind::Fluid { 0.5 } else { 1.0 };
                let imp = share * (1.0 + e) * vn;
                du -= imp * ex;
                dv -= imp * ey;
            }
        }
        (du, dv)
    });

    for i in 0..st.len() {
        if st.kind[i] == Kind::Fluid {
            st.u[i] += du[i];
            st.v[i] += dv[i];
            st.x[i] += dt * du[i];
            st.y[i] += dt * dv[i];
        }
    }
}
