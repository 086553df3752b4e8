//! The weakly-compressible pressure step (physics.md §1.6): number density at the predicted
//! positions, free-surface flag and Tait pressure, then the explicit pressure-gradient velocity
//! correction u' = −Δt/ρ0 ∇p.

use super::{extrapolate_to_ghosts, number_density};
use crate::mps::blow_up::BlowUp;
use crate::mps::neighbours::Neighbours;
use crate::mps::operators::{gradient_sum, min_pressure};
use crate::mps::pairs::InRange;
use crate::mps::parallel::{fluid_pass3, MIN_LEN};
use crate::mps::schemes::PressureGradient;
use crate::mps::simd::Sse2;
use crate::mps::Params;
use crate::state::{Kind, State};
use rayon::prelude::*;

/// Number density at the predicted positions into `n` (−1 for particles that compute none), then
/// the free-surface flag, the Tait pressure and the ghosts' pressure into the state. With `pairs`,
/// the density pass also keeps each fluid particle's pairs within re for the gradient pass
/// (re_grad = re_pnd).
pub fn density_and_pressure(
    p: &Params,
    st: &mut State,
    nb: &Neighbours,
    n: &mut [f64],
    pairs: Option<&mut InRange>,
) -> Result<(), BlowUp> {
    number_density(p, st, nb, n, pairs)?;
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
    extrapolate_to_ghosts(p, st, nb);
    Ok(())
}

/// Σ_j (p_j − p̂_i) r_ij w / r² of fluid particle i as [x, y, z] (z: 0 unless `D3`), over the
/// gathered `pairs` or else the neighbour list, with p̂_i of the case's gradient form.
#[inline(always)]
fn gradient_at<const D3: bool>(
    p: &Params,
    s: &State,
    pr: &[f64],
    nb: &Neighbours,
    pairs: Option<&InRange>,
    i: usize,
) -> [f64; 3] {
    let (per, re) = (p.period_x, p.re_grad);
    if let Some(pairs) = pairs {
        let cols = pairs.row(i).0;
        let pref = match p.pressure_gradient {
            PressureGradient::Repulsive => cols.iter().fold(pr[i], |m, &j| m.min(pr[j as usize])),
            PressureGradient::Thesis => pr[i],
            PressureGradient::Symmetric => -pr[i],
        };
        let (mut gx, mut gy, mut gz) = (0.0, 0.0, 0.0);
        if D3 {
            pairs.for_each3(s, i, per, |j, d, f| {
                let f = (pr[j] - pref) * f;
                gx += f * d[0];
                gy += f * d[1];
                gz += f * d[2];
            });
        } else {
            pairs.for_each(s, i, per, |j, dx, dy, f| {
                let f = (pr[j] - pref) * f;
                gx += f * dx;
                gy += f * dy;
            });
        }
        [gx, gy, gz]
    } else {
        let nbrs = nb.of(i);
        let pref = match p.pressure_gradient {
            PressureGradient::Repulsive => min_pressure(Sse2, s, pr, nbrs, i, re, per),
            PressureGradient::Thesis => pr[i],
            // (p_j + p_i) = (p_j − (−p_i)).
            PressureGradient::Symmetric => -pr[i],
        };
        gradient_sum(Sse2, s, nbrs, i, re, per, |j| pr[j], pref)
    }
}

/// The pressure-gradient velocity correction u' = −Δt/ρ0 ∇p at the state's positions, m/s, into
/// `du`, `dv`, `dw` (`dw` empty in 2D; zero for non-fluid particles), for the pressure `pr` per slot (the state's, or the
/// semi-implicit memory's share of it). With `pairs` (gathered by the density pass) the gradient
/// sums those pairs, else the neighbour list; the results are the same bit for bit. Returns the
/// pair evaluations done.
#[allow(clippy::too_many_arguments)]
pub fn velocity_correction(
    p: &Params,
    s: &State,
    pr: &[f64],
    nb: &Neighbours,
    pairs: Option<&InRange>,
    dt: f64,
    (du, dv, dw): (&mut [f64], &mut [f64], &mut [f64]),
) -> u64 {
    let coef = -(p.dims as f64) / (p.n0_grad * p.rho);
    let pr = &pr[..s.len()];
    // One copy of the pass per dimension: the 2D one adds no z.
    if s.three_d() {
        fluid_pass3(
            s,
            du,
            dv,
            dw,
            #[inline(always)]
            |i| gradient_at::<true>(p, s, pr, nb, pairs, i).map(|g| dt * coef * g),
        );
    } else {
        fluid_pass3(
            s,
            du,
            dv,
            dw,
            #[inline(always)]
            |i| gradient_at::<false>(p, s, pr, nb, pairs, i).map(|g| dt * coef * g),
        );
    }
    match pairs {
        Some(pairs) => pairs.pairs(),
        None => nb.fluid_pairs,
    }
}
