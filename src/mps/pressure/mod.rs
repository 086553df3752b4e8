//! The pressure step: pressure from the predicted positions, then the velocity correction that
//! applies its gradient. One file per scheme: [`weakly_compressible`] (Tait equation of state,
//! explicit correction) is the only one today; a second scheme (e.g. semi-implicit, solving a
//! pressure Poisson equation) sits beside it and `Simulation::step` picks it. Every scheme ends
//! with [`apply_correction`], shared.

pub mod weakly_compressible;

use super::solver::{BlowUp, MIN_LEN};
use super::Params;
use crate::state::{Kind, State};
use rayon::prelude::*;

/// u = u* + u', r = r* + Δt u' for fluid particles, with u' = (`du`, `dv`) m/s, and the step's
/// largest speed and acceleration (against u^k = `uk`) into the state. Stops the run when a
/// particle has a non-finite position or velocity or has left the container.
pub fn apply_correction(
    p: &Params,
    st: &mut State,
    dt: f64,
    uk: [&[f64]; 2],
    du: [&[f64]; 2],
) -> Result<(), BlowUp> {
    let per = p.period_x;
    let ([bu, bv], [cu, cv]) = (uk, du);
    let b = p.bounds;
    let margin = 0.5 * p.l0;
    let (vmax2, amax2, bad) =
        st.x.par_iter_mut()
            .zip(st.y.par_iter_mut())
            .zip(st.u.par_iter_mut().zip(st.v.par_iter_mut()))
            .zip(st.kind.par_iter())
            .enumerate()
            .with_min_len(MIN_LEN)
            .map(|(i, (((x, y), (u, v)), k))| {
                if *k != Kind::Fluid {
                    return (0.0, 0.0, usize::MAX);
                }
                *u += cu[i];
                *v += cv[i];
                *x += dt * cu[i];
                *y += dt * cv[i];
                if let Some(pp) = per {
                    *x = x.rem_euclid(pp);
                }
                let (au, av) = ((*u - bu[i]) / dt, (*v - bv[i]) / dt);
                let s2 = *u * *u + *v * *v;
                // Guard: non-finite values, or a particle outside the container (through a wall).
                let inside = *x >= b[0] - margin
                    && *x <= b[1] + margin
                    && *y >= b[2] - margin
                    && *y <= b[3] + margin;
                let bad = if s2.is_finite() && inside {
                    usize::MAX
                } else {
                    i
                };
                (s2, au * au + av * av, bad)
            })
            .reduce(
                || (0.0, 0.0, usize::MAX),
                |a, b| (a.0.max(b.0), a.1.max(b.1), a.2.min(b.2)),
            );
    st.v_max = vmax2.sqrt();
    st.a_max = amax2.sqrt();
    if bad != usize::MAX {
        let (x, y, u, v) = (st.x[bad], st.y[bad], st.u[bad], st.v[bad]);
        let what = if !(x.is_finite() && y.is_finite() && u.is_finite() && v.is_finite()) {
            "has a non-finite position or velocity".to_string()
        } else {
            format!(
                "left the container [{:.3}, {:.3}] x [{:.3}, {:.3}] m (through a wall)",
                b[0], b[1], b[2], b[3]
            )
        };
        let msg = format!(
            "fluid particle {} at ({x:.4}, {y:.4}) m moving at ({u:.3e}, {v:.3e}) m/s {what} \
             during a step of {dt:.3e} s; try a smaller numerics.cfl, a smaller \
             numerics.dt_max (and no numerics.dt_fixed), or a smaller numerics.spacing",
            st.id[bad]
        );
        return Err(BlowUp::at(st, msg));
    }
    Ok(())
}
