//! The weakly-compressible pressure step (physics.md §1.6): number density at the predicted
//! positions, free-surface flag and Tait pressure, then the explicit pressure-gradient velocity
//! correction u' = −Δt/ρ0 ∇p.

use crate::mps::neighbours::{wrap_dx, Neighbours};
use crate::mps::operators::{for_each_within, gradient_sum, min_pressure, number_density};
use crate::mps::pairs::{InRange, CHUNK};
use crate::mps::schemes::PressureGradient;
use crate::mps::solver::{fluid_pass, BlowUp, MIN_LEN};
use crate::mps::Params;
use crate::state::{Kind, State};
use rayon::prelude::*;

/// A fluid number density above this many n0 means particles overlap: the run is stopped
/// (dimensionless).
pub const DENSITY_RATIO_MAX: f64 = 1.5;

/// Number density at the predicted positions into `n` (−1 for particles that compute none), then
/// the free-surface flag, the Tait pressure and the ghosts' pressure into the state; ghosts take
/// their mirror's pressure extrapolated hydrostatically. With `pairs`, the density pass also keeps
/// each fluid particle's pairs within re for the gradient pass (re_grad = re_pnd).
pub fn density_and_pressure(
    p: &Params,
    st: &mut State,
    nb: &Neighbours,
    n: &mut [f64],
    pairs: Option<&mut InRange>,
) -> Result<(), BlowUp> {
    let per = p.period_x;
    let re = p.re_pnd;
    let s = &*st;
    // Number density into scratch (the state is read-only while neighbours are summed).
    if let Some(in_range) = pairs {
        in_range.resize(s.len());
        n.par_chunks_mut(CHUNK)
            .zip(in_range.chunks.par_iter_mut())
            .enumerate()
            .for_each(|(c, (ns, rows))| {
                rows.clear();
                for (o, n) in ns.iter_mut().enumerate() {
                    let i = c * CHUNK + o;
                    let k = s.kind[i];
                    *n = if k == Kind::Fluid {
                        let mut sum = 0.0;
                        for_each_within(s, nb.of(i), i, re, per, |j, _, _, r2, w| {
                            sum += w;
                            if w > 0.0 {
                                rows.push(j, w, r2);
                            }
                        });
                        sum
                    } else if k.is_wall_row() && nb.active[i] {
                        number_density(s, nb.of(i), i, re, per)
                    } else {
                        -1.0
                    };
                    rows.end_row();
                }
            });
    } else {
        n.par_iter_mut()
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, n)| {
                let k = s.kind[i];
                *n = if k == Kind::Fluid || (k.is_wall_row() && nb.active[i]) {
                    number_density(s, nb.of(i), i, re, per)
                } else {
                    -1.0
                };
            });
    }
    let (ratio_max, worst) = n
        .par_iter()
        .zip(s.kind.par_iter())
        .enumerate()
        .with_min_len(4096)
        .filter(|(_, (_, k))| **k == Kind::Fluid)
        .map(|(i, (n, _))| (*n / p.n0_pnd, i))
        .reduce(|| (0.0, usize::MAX), |a, b| if b.0 > a.0 { b } else { a });
    if ratio_max > DENSITY_RATIO_MAX {
        return Err(BlowUp::at(
            s,
            format!(
                "the number density of fluid particle {} at ({:.4}, {:.4}) m is {ratio_max:.3} n0 \
                 (more than {DENSITY_RATIO_MAX} n0: particles are overlapping); try a smaller \
                 numerics.cfl or numerics.dt_max, or a larger numerics.c0",
                s.id[worst], s.x[worst], s.y[worst]
            ),
        ));
    }
    let cu = &*n;
    st.n.par_iter_mut()
        .zip(st.p.par_iter_mut())
        .zip(st.surface.par_iter_mut())
        .zip(st.kind.par_iter())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, (((n, pr), surf), k))| {
            if cu[i] < 0.0 {
                return;
            }
            *n = cu[i];
            let ratio = cu[i] / p.n0_pnd;
            if *k == Kind::Fluid {
                *surf = ratio < p.beta;
                *pr = if *surf { 0.0 } else { p.eos(ratio) };
            } else {
                *surf = false;
                *pr = p.eos(ratio).max(0.0);
            }
        });
    // Ghosts: the mirror wall row's pressure, extrapolated hydrostatically (mirrors are wall
    // rows, never ghosts, so the order of this loop does not matter).
    for &g in &nb.active_ghosts {
        let i = g as usize;
        let m = nb.slot_of_id[st.mirror[i] as usize] as usize;
        let pm = st.p[m];
        let dx = wrap_dx(st.x[i] - st.x[m], per);
        let dy = st.y[i] - st.y[m];
        let ph = pm + p.rho * (p.gravity[0] * dx + p.gravity[1] * dy);
        st.p[i] = if pm > 0.0 { ph.max(0.0) } else { 0.0 };
    }
    Ok(())
}

/// The pressure-gradient velocity correction u' = −Δt/ρ0 ∇p at r*, m/s, into `du`, `dv` (zero
/// for non-fluid particles). With `pairs` (gathered by the density pass) the gradient sums those
/// pairs, else the neighbour list; the results are the same bit for bit. Returns the pair
/// evaluations done.
pub fn velocity_correction(
    p: &Params,
    s: &State,
    nb: &Neighbours,
    pairs: Option<&InRange>,
    dt: f64,
    du: &mut [f64],
    dv: &mut [f64],
) -> u64 {
    let per = p.period_x;
    let re = p.re_grad;
    let coef = -2.0 / (p.n0_grad * p.rho);
    fluid_pass(s, du, dv, |i| {
        let (gx, gy) = if let Some(pairs) = pairs {
            let (cols, w_r2) = pairs.row(i);
            let pref = match p.pressure_gradient {
                PressureGradient::Repulsive => {
                    cols.iter().fold(s.p[i], |m, &j| m.min(s.p[j as usize]))
                }
                PressureGradient::Thesis => s.p[i],
                PressureGradient::Symmetric => -s.p[i],
            };
            let (xi, yi) = (s.x[i], s.y[i]);
            let (mut gx, mut gy) = (0.0, 0.0);
            for (&j, &f) in cols.iter().zip(w_r2) {
                let j = j as usize;
                let dx = wrap_dx(s.x[j] - xi, per);
                let dy = s.y[j] - yi;
                let f = (s.p[j] - pref) * f;
                gx += f * dx;
                gy += f * dy;
            }
            (gx, gy)
        } else {
            let nbrs = nb.of(i);
            let pref = match p.pressure_gradient {
                PressureGradient::Repulsive => min_pressure(s, nbrs, i, re, per),
                PressureGradient::Thesis => s.p[i],
                // (p_j + p_i) = (p_j − (−p_i)).
                PressureGradient::Symmetric => -s.p[i],
            };
            gradient_sum(s, nbrs, i, re, per, |j| s.p[j], pref)
        };
        (dt * coef * gx, dt * coef * gy)
    });
    match pairs {
        Some(pairs) => pairs.pairs(),
        None => nb.fluid_pairs,
    }
}
