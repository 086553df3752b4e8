//! The `extrapolated` boundary treatment's pressure step, weakly compressible (physics.md §1.10;
//! [`Boundary::Extrapolated`](crate::mps::schemes::Boundary)):
//!
//! 1. the fluid's pressure is the Tait law of its number density n^k, which the continuity
//!    equation evolves (no p = 0 flag: the surface rows keep the density they started with, so a
//!    hydrostatic start is an equilibrium); where the summation density at the predicted
//!    positions exceeds [`SUMMATION_FLOOR`] n0 it replaces a lower continuity density;
//! 2. every wall and ghost particle within re of fluid takes the fluid's pressure extrapolated
//!    to it with gravity, p_w = Σ_f w (p_f + ρ0 g·(r_w − r_f)) / Σ_f w, clamped at zero, and zero
//!    where no fluid is in reach (Adami, Hu & Adams 2012, eq. 27; the walls here are fixed or
//!    move at constant speed, so their acceleration is zero);
//! 3. the correction u' = −Δt/ρ0 ⟨∇p⟩ with a gradient exact for a linear field: the slope of
//!    the weighted least-squares plane through the neighbours' pressures ([`gradient`]; on a full
//!    neighbourhood the corrected form C_i Σ_j (p_j − p_i) r_ij w/r², C_i = [Σ_j r_ij ⊗ r_ij
//!    w/r²]⁻¹, Khayyer & Gotoh's corrective matrix), or the plain (d/n0) form where the
//!    normalised moment matrix's smaller eigenvalue is under [`MOMENT_MIN`] (thin fronts, lone
//!    particles). A particle on the free surface (summation n* < [`SURFACE_POINT`] n0) takes one more
//!    point into its fit, the surface's p = 0 half a spacing out, opposite its neighbours'
//!    centre, with the weight of its missing neighbours, (1 − n*/n0) Σ w/r²: without it a
//!    vertical free face has no pressure jump and a water column does not collapse;
//! 4. n^{k+1} = n^k + Δt (−n^k ⟨∇·u^{k+1}⟩ + D), the divergence with the same matrix (walls
//!    with their own velocity), and D = δ l0 c0 ⟨∇²(n − n_H)⟩ over fluid pairs, the hydrostatic
//!    difference n_H subtracted (Fourtakas et al. 2019's idea in the MPS Laplacian).
//!
//! Status (issue 32, experimental): the still water tank and the syrup reservoir (whole rows) stay
//! at rest to 10 s, the water column follows Martin & Moyce (6.1 % RMS) and the syrup fronts
//! Huppert on 0° and 24°; a reservoir on a sloping bed creeps (its level surface is a staircase on
//! the lattice, and the surface point sits half a spacing out), and a step costs 1.6-1.7 times a
//! thesis step (docs/method.md).
//!
//! At rest on a hydrostatic start the prediction's g Δt is cancelled exactly by the corrected
//! gradient of the linear pressure field, the corrected velocity is zero, and so is the density's
//! change: the state is a fixed point of the step (up to rounding).

mod fit;
use fit::{corrective, gradient, Moments};

use super::number_density;
use crate::mps::blow_up::BlowUp;
use crate::mps::kernel::weight;
use crate::mps::neighbours::{wrap_dx, Neighbours};
use crate::mps::operators::for_each_within3;
use crate::mps::pairs::InRange;
use crate::mps::parallel::MIN_LEN;
use crate::mps::simd::Sse2;
use crate::mps::Params;
use crate::state::{Kind, State};
use rayon::prelude::*;

/// The smallest eigenvalue of the normalised moment matrix (d/n0) Σ r⊗r w/r² (1 on a full
/// lattice, about 0.5 on a flat free surface) below which the gradient and the divergence fall
/// back to their plain (d/n0) forms (dimensionless).
pub const MOMENT_MIN: f64 = 0.2;

/// Where the summation number density at the predicted positions exceeds this many n0, it
/// replaces a lower continuity density (dimensionless): the continuity equation alone let the
/// water column's thin front pile up at the bed until particles overlapped (stopped at 0.26 s).
/// Measured on the checks (l0 = 0.0073 m water, 0.02 m syrup): 1.0 slowed the 0° syrup current
/// (late exponent 0.153 against Huppert's 0.2), 1.03 put it 6.6 % RMS ahead; 1.1 passes all
/// (Martin & Moyce 8.5 % RMS; 0°: 0.192, 5.6 %; 24°: 0.327, 1.6 %). A lattice at rest sums
/// exactly n0, so the rest state never meets it.
pub const SUMMATION_FLOOR: f64 = 1.1;

/// A fluid particle whose summation number density at the predicted positions is below this many
/// n0 takes the free surface's p = 0 into its gradient (dimensionless; a level surface's top row
/// has about 0.6). Measured on the water column against Martin & Moyce: 0.92 (the thesis's β)
/// 8.5 % RMS, 0.8 6.1 %, 0.7 9.4 %, 0.6 54 % (the column hardly moves: its vertical face loses
/// the condition).
pub const SURFACE_POINT: f64 = 0.8;

/// The smallest eigenvalue of the normalised centred moment matrix (d/n0)[M − s sᵀ/S0] below
/// which the gradient falls back to its plain form: the neighbours lie nearly on a line, so no
/// plane fits them (dimensionless; a lone particle on a flat surface has about 0.1).
pub const CENTRED_MIN: f64 = 0.02;

/// The factor of the self-repulsion term of [`gradient`]: where p_i exceeds the fitted plane's
/// value at r_i by e > 0, the gradient gains SELF_REPULSION (d/n0) e Σ f r, which pushes the
/// particle off its neighbours (2 is the symmetric form (p_i + p_j)'s own term). Zero at rest (the
/// plane passes through p_i). Measured: without it (0) the water column's front is 11.5 % RMS off
/// Martin & Moyce, against 6.1 % with it.
pub const SELF_REPULSION: f64 = 2.0;

/// Reused buffers of the treatment.
#[derive(Debug, Default)]
pub struct Scratch {
    /// Each fluid particle's corrective matrix (xx, xy, xz, yy, yz, zz; 2D: the z entries zero)
    /// at the step's predicted positions, m⁻² scaled: ⟨∇φ⟩ = C Σ Δφ r w/r².
    c: Vec<[f64; 6]>,
    /// Σ_f w of each boundary particle.
    acc_w: Vec<f64>,
    /// Σ_f w (p_f + ρ0 g·(r_w − r_f)) of each boundary particle, Pa.
    acc_p: Vec<f64>,
    /// The next number density.
    n_next: Vec<f64>,
    /// u^{k+1} of every slot, m/s (2D: w zero).
    u_next: Vec<[f64; 3]>,
    /// Fluid, and boundary particles whose extrapolated pressure is not negative: the gradient
    /// sums these only. A wall above the fluid's surface level (negative extrapolated pressure)
    /// is dry: it neither pushes nor pulls, and stays out of the corrective matrix, whose linear
    /// fit it would spoil with its clamped zero.
    wet: Vec<bool>,
    /// The summation number density over n0 at the predicted positions.
    ratio: Vec<f64>,
}

/// `f(j, [dx, dy, dz], w/r²)` for each pair of fluid particle `i` within the gradient radius at
/// the state's positions (dz = 0 in 2D): the gathered pairs when there are, else the neighbour
/// list.
#[inline(always)]
fn each_pair<const D3: bool>(
    p: &Params,
    s: &State,
    nb: &Neighbours,
    pairs: Option<&InRange>,
    i: usize,
    mut f: impl FnMut(usize, [f64; 3], f64),
) {
    match pairs {
        Some(pr) if D3 => pr.for_each3(s, i, p.period_x, f),
        Some(pr) => pr.for_each(
            s,
            i,
            p.period_x,
            #[inline(always)]
            |j, dx, dy, w| f(j, [dx, dy, 0.0], w),
        ),
        None => for_each_within3(
            Sse2,
            s,
            nb.of(i),
            i,
            p.re_grad,
            p.period_x,
            #[inline(always)]
            |j, d, r2, w, _| f(j, d, w / r2),
        ),
    }
}

/// The fluid's pressure from its number density, the summation density into `n` (a guard and the
/// surface flag only: n* < β n0, written for the outputs) with the pairs gathered for the
/// gradient, and every boundary particle's pressure extrapolated from the fluid.
pub fn pressure(
    p: &Params,
    st: &mut State,
    nb: &Neighbours,
    n: &mut [f64],
    pairs: Option<&mut InRange>,
    sc: &mut Scratch,
) -> Result<(), BlowUp> {
    number_density(p, st, nb, n, pairs)?;
    let n0 = p.n0_pnd;
    let sum = &*n;
    sc.ratio.clear();
    sc.ratio.par_extend(sum.par_iter().map(|x| x / n0));
    st.p.par_iter_mut()
        .zip(st.surface.par_iter_mut())
        .zip(st.n.par_iter_mut())
        .zip(st.kind.par_iter())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, (((pr, surf), n), k))| {
            if *k == Kind::Fluid {
                // Never much less dense than the positions say ([`SUMMATION_FLOOR`]).
                if sum[i] > SUMMATION_FLOOR * n0 {
                    *n = n.max(sum[i]);
                }
                *pr = p.eos(*n / n0);
                *surf = sum[i] < p.beta * n0;
            } else {
                *surf = false;
            }
        });
    walls(p, st, nb, sc);
    Ok(())
}

/// Every boundary particle's pressure from the fluid within the gradient radius (module doc,
/// item 2). The sums are scattered from the fluid's lists in slot order (ghosts keep no lists of
/// their own), so the result does not depend on threads.
fn walls(p: &Params, st: &mut State, nb: &Neighbours, sc: &mut Scratch) {
    let len = st.len();
    sc.acc_w.clear();
    sc.acc_w.resize(len, 0.0);
    sc.acc_p.clear();
    sc.acc_p.resize(len, 0.0);
    let (re, per, g) = (p.re_grad, p.period_x, p.gravity);
    let re2 = re * re;
    let three = st.three_d();
    for i in 0..len {
        if st.kind[i] != Kind::Fluid {
            continue;
        }
        let (xi, yi, pi) = (st.x[i], st.y[i], st.p[i]);
        for &j in nb.split(i).1 {
            let j = j as usize;
            let dx = wrap_dx(st.x[j] - xi, per);
            let dy = st.y[j] - yi;
            let dz = if three { st.z[j] - st.z[i] } else { 0.0 };
            let r2 = dx * dx + dy * dy + dz * dz;
            if r2 < re2 {
                let w = weight(r2.sqrt(), re);
                sc.acc_w[j] += w;
                sc.acc_p[j] += w * (pi + p.rho * (g[0] * dx + g[1] * dy));
            }
        }
    }
    let (aw, ap) = (&sc.acc_w, &sc.acc_p);
    sc.wet.resize(len, false);
    st.p.par_iter_mut()
        .zip(sc.wet.par_iter_mut())
        .zip(st.kind.par_iter())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(j, ((pr, wet), k))| {
            *wet = *k == Kind::Fluid;
            if k.is_boundary() {
                let e = if aw[j] > 0.0 { ap[j] / aw[j] } else { -1.0 };
                *wet = e >= 0.0;
                *pr = e.max(0.0);
            }
        });
}

/// The correction u' = −Δt/ρ0 ⟨∇p⟩ ([`gradient`]) into `du`, `dv` and, in 3D, `dw` (zero for
/// non-fluid particles), keeping each fluid particle's C for [`continuity`]. Returns the pair
/// evaluations done.
#[allow(clippy::too_many_arguments)]
pub fn velocity_correction(
    p: &Params,
    s: &State,
    nb: &Neighbours,
    pairs: Option<&InRange>,
    dt: f64,
    du: &mut [f64],
    dv: &mut [f64],
    dw: &mut [f64],
    sc: &mut Scratch,
) -> u64 {
    if s.three_d() {
        correction::<true>(p, s, nb, pairs, dt, (du, dv, dw), sc);
    } else {
        correction::<false>(p, s, nb, pairs, dt, (du, dv, dw), sc);
    }
    match pairs {
        Some(pairs) => pairs.pairs(),
        None => nb.fluid_pairs,
    }
}

/// [`velocity_correction`] in 2D or 3D (`dw` is empty in 2D).
fn correction<const D3: bool>(
    p: &Params,
    s: &State,
    nb: &Neighbours,
    pairs: Option<&InRange>,
    dt: f64,
    (du, dv, dw): (&mut [f64], &mut [f64], &mut [f64]),
    sc: &mut Scratch,
) {
    let len = s.len();
    sc.c.resize(len, [0.0; 6]);
    let pr = &s.p[..len];
    let wet = &sc.wet[..len];
    let ratio = &sc.ratio[..len];
    let coef = -dt / p.rho;
    let each = |i: usize, c: &mut [f64; 6]| -> [f64; 3] {
        if s.kind[i] != Kind::Fluid {
            return [0.0; 3];
        }
        let mut mo = Moments::default();
        #[rustfmt::skip]
        each_pair::<D3>(p, s, nb, pairs, i, #[inline(always)] |j, d, f| {
            mo.add::<D3>(if wet[j] { f } else { 0.0 }, d, pr[j]);
        });
        *c = corrective::<D3>(mo.m, p.n0_grad);
        let (s0, sr) = (mo.s0, mo.sr);
        if ratio[i] < SURFACE_POINT && s0 > 0.0 {
            // The free surface's p = 0, half a spacing out, opposite the neighbours.
            let len = if D3 {
                (sr[0] * sr[0] + sr[1] * sr[1] + sr[2] * sr[2]).sqrt()
            } else {
                (sr[0] * sr[0] + sr[1] * sr[1]).sqrt()
            };
            if len > 0.0 {
                let (d, fv) = (0.5 * p.l0, s0 * (1.0 - ratio[i]).max(0.0));
                mo.add::<D3>(fv, sr.map(|c| -c / len * d), 0.0);
            }
        }
        gradient::<D3>(p, &mo, pr[i]).map(|g| coef * g)
    };
    if D3 {
        du.par_iter_mut()
            .zip(dv.par_iter_mut())
            .zip(dw.par_iter_mut())
            .zip(sc.c.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (((du, dv), dw), c))| [*du, *dv, *dw] = each(i, c));
    } else {
        du.par_iter_mut()
            .zip(dv.par_iter_mut())
            .zip(sc.c.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, ((du, dv), c))| [*du, *dv, _] = each(i, c));
    }
}

/// n^{k+1} = n^k + Δt (−n^k ⟨∇·u^{k+1}⟩ + D) for the fluid (module doc, item 4), with
/// u^{k+1} = u* + (`du`, `dv`, `dw`) at the predicted positions (walls: their own velocity;
/// `dw` empty in 2D).
#[allow(clippy::too_many_arguments)]
pub fn continuity(
    p: &Params,
    s: &mut State,
    nb: &Neighbours,
    pairs: Option<&InRange>,
    dt: f64,
    du: &[f64],
    dv: &[f64],
    dw: &[f64],
    sc: &mut Scratch,
) {
    let len = s.len();
    sc.n_next.resize(len, 0.0);
    // u^{k+1} of every slot (walls: their own velocity, du = 0).
    let three = s.three_d();
    sc.u_next.clear();
    sc.u_next.par_extend((0..len).into_par_iter().map(|j| {
        let w = if three { s.w[j] + dw[j] } else { 0.0 };
        [s.u[j] + du[j], s.v[j] + dv[j], w]
    }));
    if three {
        next_density::<true>(p, s, nb, pairs, dt, sc);
    } else {
        next_density::<false>(p, s, nb, pairs, dt, sc);
    }
    std::mem::swap(&mut s.n, &mut sc.n_next);
}

/// [`continuity`]'s n^{k+1} into `sc.n_next`, in 2D or 3D.
fn next_density<const D3: bool>(
    p: &Params,
    st: &State,
    nb: &Neighbours,
    pairs: Option<&InRange>,
    dt: f64,
    sc: &mut Scratch,
) {
    let len = st.len();
    let (n, c, un) = (&st.n[..len], &sc.c[..len], &sc.u_next[..len]);
    let kind = &st.kind[..len];
    let n0 = p.n0_pnd;
    let g = p.gravity;
    let dims = if D3 { 3.0 } else { 2.0 };
    let kappa = p.density_diffusion * p.l0 * p.c0 * 2.0 * dims / (p.lambda_grad * p.n0_grad);
    // a = ρ0 g·Δr / (B + p_i) = γ g·Δr / (c0² (n_i/n0)^γ).
    let a_coef = p.gamma / (p.c0 * p.c0);
    let (h1, h2) = (1.0 / p.gamma, 0.5 / p.gamma * (1.0 / p.gamma - 1.0));
    sc.n_next
        .par_iter_mut()
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, next)| {
            if kind[i] != Kind::Fluid {
                *next = n[i];
                return;
            }
            let (ui, ni, ci) = (un[i], n[i], c[i]);
            let a_i = a_coef / p.tait_pow(ni / n0);
            // Δn_H = n_i a (h1 + h2 a), a = a_i g·r = q a_i: q (k1 + k2 q).
            let (k1, k2) = (ni * a_i * h1, ni * a_i * a_i * h2);
            // T = Σ f (u_j − u_i) ⊗ r (row-major), contracted with C at the end.
            let (mut t, mut lap) = ([0.0; 9], 0.0);
            #[rustfmt::skip]
            each_pair::<D3>(p, st, nb, pairs, i, #[inline(always)] |j, d, f| {
                let [dx, dy, dz] = d;
                let (fu, fv) = (f * (un[j][0] - ui[0]), f * (un[j][1] - ui[1]));
                t[0] += fu * dx;
                t[1] += fu * dy;
                t[3] += fv * dx;
                t[4] += fv * dy;
                let mut r2 = dx * dx + dy * dy;
                if D3 {
                    let fw = f * (un[j][2] - ui[2]);
                    t[2] += fu * dz;
                    t[5] += fv * dz;
                    t[6] += fw * dx;
                    t[7] += fw * dy;
                    t[8] += fw * dz;
                    r2 += dz * dz;
                }
                // Fluid pairs only, branch-free (fluid and wall neighbours alternate in a row).
                let fluid = (kind[j] == Kind::Fluid) as u8 as f64;
                let q = g[0] * dx + g[1] * dy;
                lap += fluid * (n[j] - ni - q * (k1 + k2 * q)) * f * r2;
            });
            let div = if D3 {
                ci[0] * t[0]
                    + ci[3] * t[4]
                    + ci[5] * t[8]
                    + ci[1] * (t[1] + t[3])
                    + ci[2] * (t[2] + t[6])
                    + ci[4] * (t[5] + t[7])
            } else {
                ci[0] * t[0] + ci[1] * (t[1] + t[3]) + ci[3] * t[4]
            };
            *next = ni + dt * (kappa * lap - ni * div);
        });
}
