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
use super::parallel::{fluid_pass3, MIN_LEN};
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
                        let three = s.three_d();
                        let zi = if three { s.z_ref[i] } else { 0.0 };
                        list.extend(nb.of(i).iter().copied().filter(|&j| {
                            let j = j as usize;
                            let dx = wrap_dx(s.x_ref[j] - xi, per);
                            let dy = s.y_ref[j] - yi;
                            if three {
                                let dz = s.z_ref[j] - zi;
                                dx * dx + dy * dy + dz * dz < r2max
                            } else {
                                dx * dx + dy * dy < r2max
                            }
                        }));
                    }
                    ptr.push(list.len() as u32);
                }
            });
    }

    /// For every fluid particle i, Σ f(j, d, r) over its candidates j closer than `dist`
    /// (m; d = r_j − r_i as [x, y, z], r > 0), into `o` (x, y and, in 3D, z; zero for the
    /// others), after updating the lists for the trigger distance `dist` and the Verlet `skin`
    /// (m).
    pub(super) fn sum(
        &mut self,
        s: &State,
        nb: &Neighbours,
        per: Option<f64>,
        (dist, skin): (f64, f64),
        o: (&mut [f64], &mut [f64], &mut [f64]),
        f: impl Fn(usize, usize, [f64; 3], f64) -> [f64; 3] + Sync + Send,
    ) {
        self.update(s, nb, per, dist + skin);
        let close = &*self;
        let d2 = dist * dist;
        #[rustfmt::skip]
        fluid_pass3(s, o.0, o.1, o.2, #[inline(always)] |i| {
            let (mut ax, mut ay, mut az) = (0.0, 0.0, 0.0);
            for_each_candidate(s, close.of(i), i, per, #[inline(always)] |j, d, r2| {
                if r2 < d2 && r2 > 0.0 {
                    let [fx, fy, fz] = f(i, j, d, r2.sqrt());
                    ax += fx;
                    ay += fy;
                    az += fz;
                }
            });
            [ax, ay, az]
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
/// Verlet skin (m), `close` the pruned lists it keeps, `du`, `dv`, `dw` scratch, one entry per
/// particle (`dw` empty in 2D).
#[allow(clippy::too_many_arguments)]
pub fn collide(
    st: &mut State,
    nb: &Neighbours,
    close: &mut Close,
    period_x: Option<f64>,
    (dist, e): (f64, f64),
    skin: f64,
    dt: f64,
    (du, dv, dw): (&mut [f64], &mut [f64], &mut [f64]),
) {
    let s = &*st;
    let three = s.three_d();
    // The impulse of fluid particle i from candidate j at r_j − r_i = d (r = |d|) along the unit
    // vector e, of the approaching relative normal velocity vn: fluid pairs share the exchange,
    // walls take none of it.
    let impulse = |j: usize, vn: f64| {
        let share = if s.kind[j] == Kind::Fluid { 0.5 } else { 1.0 };
        share * (1.0 + e) * vn.max(0.0)
    };
    let o = (&mut *du, &mut *dv, &mut *dw);
    if three {
        close.sum(s, nb, period_x, (dist, skin), o, |i, j, d, r| {
            let ex = d.map(|c| c / r);
            let vn =
                (s.u[i] - s.u[j]) * ex[0] + (s.v[i] - s.v[j]) * ex[1] + (s.w[i] - s.w[j]) * ex[2];
            let imp = impulse(j, vn);
            ex.map(|c| -imp * c)
        });
    } else {
        close.sum(s, nb, period_x, (dist, skin), o, |i, j, d, r| {
            let (ex, ey) = (d[0] / r, d[1] / r);
            let vn = (s.u[i] - s.u[j]) * ex + (s.v[i] - s.v[j]) * ey;
            let imp = impulse(j, vn);
            [-imp * ex, -imp * ey, 0.0]
        });
    }
    if three {
        let dw = &*dw;
        st.w.par_iter_mut()
            .zip(st.z.par_iter_mut())
            .zip(st.kind.par_iter())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, ((w, z), k))| {
                if *k == Kind::Fluid {
                    *w += dw[i];
                    *z += dt * dw[i];
                }
            });
    }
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
