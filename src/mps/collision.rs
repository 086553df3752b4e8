//! The optional particle collision model (Koshizuka): fluid pairs closer than the trigger
//! distance that approach each other exchange the approaching part of their relative normal
//! velocity.
//!
//! The trigger distance is a fraction of l0, much shorter than the neighbour lists' reach, so the
//! pass walks a pruned list, [`Close`]: each fluid particle's listed candidates that were within
//! the trigger distance plus the Verlet skin at the last rebuild. Every particle has moved less
//! than half the skin since (the rebuild rule), so no pair within the trigger distance is left
//! out, and the pruned list keeps the full list's order: the same pairs in the same order, the
//! same bits as walking the full list.

use super::neighbours::{wrap_dx, Neighbours};
use super::operators::for_each_candidate;
use super::parallel::{fluid_pass, MIN_LEN};
use crate::state::{Kind, State};
use rayon::prelude::*;

/// Slots per chunk of the pruned list (built chunk by chunk in parallel).
const CHUNK: usize = 1024;

/// Each fluid particle's candidates within the trigger distance plus the skin at the reference
/// positions of the neighbour lists' last rebuild (CSR per chunk of slots).
#[derive(Debug, Clone, Default)]
pub struct Close {
    /// The rebuild these lists follow (`None`: not built yet).
    rebuild: Option<u64>,
    /// Per chunk: row offsets (CHUNK + 1) and the candidates.
    chunks: Vec<(Vec<u32>, Vec<u32>)>,
}

impl Close {
    /// Rebuild the lists if the neighbour lists were rebuilt since; `reach` = trigger distance
    /// plus skin, m.
    fn update(&mut self, s: &State, nb: &Neighbours, per: Option<f64>, reach: f64) {
        if self.rebuild == Some(nb.rebuilds) {
            return;
        }
        self.rebuild = Some(nb.rebuilds);
        let r2max = reach * reach;
        self.chunks
            .resize_with(s.len().div_ceil(CHUNK), Default::default);
        self.chunks
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, (ptr, list))| {
                ptr.clear();
                list.clear();
                ptr.push(0);
                for i in c * CHUNK..((c + 1) * CHUNK).min(s.len()) {
                    if s.kind[i] == Kind::Fluid {
                        let (xi, yi) = (s.x_ref[i], s.y_ref[i]);
                        list.extend(nb.of(i).iter().copied().filter(|&j| {
                            let j = j as usize;
                            let dx = wrap_dx(s.x_ref[j] - xi, per);
                            let dy = s.y_ref[j] - yi;
                            dx * dx + dy * dy < r2max
                        }));
                    }
                    ptr.push(list.len() as u32);
                }
            });
    }

    /// For every fluid particle i, Σ f(j, dx, dy, r) over its candidates j closer than `dist`
    /// (m; dx, dy = r_j − r_i, r > 0), into `ox`, `oy` (zero for the others), after updating the
    /// lists for the trigger distance `dist` and the Verlet `skin` (m).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn sum(
        &mut self,
        s: &State,
        nb: &Neighbours,
        per: Option<f64>,
        (dist, skin): (f64, f64),
        ox: &mut [f64],
        oy: &mut [f64],
        f: impl Fn(usize, usize, f64, f64, f64) -> (f64, f64) + Sync + Send,
    ) {
        self.update(s, nb, per, dist + skin);
        let close = &*self;
        let d2 = dist * dist;
        fluid_pass(s, ox, oy, |i| {
            let (mut ax, mut ay) = (0.0, 0.0);
            for_each_candidate(s, close.of(i), i, per, |j, dx, dy, r2| {
                if r2 < d2 && r2 > 0.0 {
                    let (fx, fy) = f(i, j, dx, dy, r2.sqrt());
                    ax += fx;
                    ay += fy;
                }
            });
            (ax, ay)
        });
    }

    /// The pruned candidates of slot `i`.
    #[inline(always)]
    fn of(&self, i: usize) -> &[u32] {
        let (ptr, list) = &self.chunks[i / CHUNK];
        let o = i % CHUNK;
        &list[ptr[o] as usize..ptr[o + 1] as usize]
    }
}

/// Apply the collisions of one step `dt` (s) to the fluid velocities and positions, for pairs
/// closer than `dist` (m) with restitution `e` (dimensionless); `skin` is the neighbour lists'
/// Verlet skin (m), `close` the pruned lists it keeps, `du`, `dv` scratch, one entry per particle.
#[allow(clippy::too_many_arguments)]
pub fn collide(
    st: &mut State,
    nb: &Neighbours,
    close: &mut Close,
    period_x: Option<f64>,
    (dist, e): (f64, f64),
    skin: f64,
    dt: f64,
    du: &mut [f64],
    dv: &mut [f64],
) {
    let s = &*st;
    close.sum(s, nb, period_x, (dist, skin), du, dv, |i, j, dx, dy, r| {
        let (ex, ey) = (dx / r, dy / r);
        let vn = (s.u[i] - s.u[j]) * ex + (s.v[i] - s.v[j]) * ey;
        if vn > 0.0 {
            // Fluid pairs share the exchange; walls take none of it.
            let share = if s.kind[j] == Kind::Fluid { 0.5 } else { 1.0 };
            let imp = share * (1.0 + e) * vn;
            (-imp * ex, -imp * ey)
        } else {
            (0.0, 0.0)
        }
    });

    let (du, dv) = (&*du, &*dv);
    st.u.par_iter_mut()
        .zip(st.v.par_iter_mut())
        .zip(st.x.par_iter_mut().zip(st.y.par_iter_mut()))
        .zip(st.kind.par_iter())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, (((u, v), (x, y)), k))| {
            if *k == Kind::Fluid {
                *u += du[i];
                *v += dv[i];
                *x += dt * du[i];
                *y += dt * dv[i];
            }
        });
}
