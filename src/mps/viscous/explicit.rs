//! Explicit viscous prediction: u* = u + Δt (ν∇²u + g + f − drag u), the Laplacian at u^k, with
//! the wall conditions through the wall and ghost rows (Morris no-slip, or free-slip). Stable
//! under the viscous limit Δt ≤ C l0²/ν.

use crate::mps::neighbours::Neighbours;
use crate::mps::operators::{for_each_no_slip, laplacian_sum};
use crate::mps::pairs::CHUNK;
use crate::mps::schemes::WallCondition;
use crate::mps::simd::Simd;
use crate::mps::viscous::mirror::for_each_image;
use crate::mps::Params;
use crate::state::{Kind, State};
use crate::with_simd;
use rayon::prelude::*;

/// u* of every particle into `ou`, `ov`, m/s (non-fluid particles keep their velocity), for a
/// step `dt` (s) under the acceleration `g` (gravity plus body force, m/s²) and the side-wall
/// drag coefficient of each particle `drag` (1/s; empty: none). In 3D, w* into `ow` (empty in
/// 2D; there is no body force across the channel).
#[allow(clippy::too_many_arguments)]
pub fn prediction(
    p: &Params,
    s: &State,
    nb: &Neighbours,
    dt: f64,
    g: [f64; 2],
    drag: &[f64],
    out: (&mut [f64], &mut [f64]),
    ow: &mut [f64],
) {
    let coef = 2.0 * p.dims as f64 * p.nu / (p.lambda * p.n0_lap);
    if s.three_d() {
        return prediction3(p, s, nb, dt, g, coef, out, ow);
    }
    let viscous = p.nu > 0.0;
    // One dispatch to the pair loops' instruction set per chunk of slots, not per particle.
    out.0
        .par_chunks_mut(CHUNK)
        .zip(out.1.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, (ou, ov))| {
            with_simd!(p.avx, isa => {
                for (o, (ou, ov)) in ou.iter_mut().zip(ov).enumerate() {
                    let i = c * CHUNK + o;
                    let (ui, vi) = (s.u[i], s.v[i]);
                    if s.kind[i] != Kind::Fluid {
                        (*ou, *ov) = (ui, vi);
                        continue;
                    }
                    let (ax, ay) = if viscous {
                        let [lx, ly, _] = laplacian::<false>(isa, p, s, nb, i);
                        (coef * lx, coef * ly)
                    } else {
                        (0.0, 0.0)
                    };
                    let d = drag.get(i).copied().unwrap_or(0.0);
                    *ou = ui + dt * (ax + g[0] - d * ui);
                    *ov = vi + dt * (ay + g[1] - d * vi);
                }
            })
        });
}

/// Σ_j (u_j − u_i) w of fluid particle i (radius re_lap), with its wall condition on the
/// boundary neighbours: no-slip, Morris et al. (1997) ghost velocities u_j − u_i = β (u_wall −
/// u_i) with β = min(β_max, 1 + d_j/d_i); free-slip, only the normal part.
#[inline(always)]
fn laplacian<const D3: bool>(
    isa: impl Simd,
    p: &Params,
    s: &State,
    nb: &Neighbours,
    i: usize,
) -> [f64; 3] {
    let (re, per) = (p.re_lap, p.period_x);
    // Every field sliced here to the particle count, so that the bounds check on a neighbour's
    // position covers its other fields too; in 2D the z fields are empty and never read.
    let n = s.x.len();
    let three = D3;
    let m = if three { n } else { 0 };
    let (u, v, w) = (&s.u[..n], &s.v[..n], &s.w[..m]);
    let (nx, ny, nz) = (&s.nx[..n], &s.ny[..n], &s.nz[..m]);
    let (ui, vi) = (u[i], v[i]);
    let wi = if three { w[i] } else { 0.0 };
    let dw = |j: usize| if three { w[j] - wi } else { 0.0 };
    let slip = &s.slip[..m];
    // Free-slip: only the normal part of u_j − u_i (3D: [x, y, z]; the 2D form below).
    let free3 = |j: usize| {
        let (ru, rv, rw) = (u[j] - ui, v[j] - vi, dw(j));
        let rn = ru * nx[j] + rv * ny[j] + rw * nz[j];
        [rn * nx[j], rn * ny[j], rn * nz[j]]
    };
    let (fl, bd) = nb.split(i);
    let l = laplacian_sum(isa, s, fl, i, re, per, |j| [u[j] - ui, v[j] - vi, dw(j)]);
    let b = match p.wall {
        WallCondition::NoSlip => {
            let (bmax, tiny) = (p.wall_extrapolation_max, 1e-3 * p.l0);
            let (mut bx, mut by, mut bz) = (0.0, 0.0, 0.0);
            #[rustfmt::skip]
            for_each_no_slip(isa, s, bd, i, re, per, bmax, tiny, #[inline(always)] |j, b, wt| {
                if three && slip[j] {
                    // A free-slip plane's particle: its place is the fluid's image's.
                    return;
                }
                bx += b * (u[j] - ui) * wt;
                by += b * (v[j] - vi) * wt;
                if three {
                    bz += b * dw(j) * wt;
                }
            });
            [bx, by, bz]
        }
        WallCondition::FreeSlip => laplacian_sum(isa, s, bd, i, re, per, |j| {
            let (ru, rv) = (u[j] - ui, v[j] - vi);
            if three {
                if slip[j] {
                    return [0.0; 3];
                }
                free3(j)
            } else {
                let (nx, ny) = (nx[j], ny[j]);
                let rn = ru * nx + rv * ny;
                [rn * nx, rn * ny, 0.0]
            }
        }),
    };
    let mut l = [l[0] + b[0], l[1] + b[1], l[2] + b[2]];
    if three {
        // The free-slip planes' images: (R u_j − u_i) w, R u = (u, v, −w).
        for_each_image(p, s, nb, i, |im| {
            let j = im.j;
            let r = [u[j] - ui, v[j] - vi, -w[j] - wi];
            let d = match (im.fluid, p.wall) {
                (true, _) => r,
                (false, WallCondition::NoSlip) => r.map(|c| im.beta * c),
                (false, WallCondition::FreeSlip) => {
                    let rn = r[0] * im.n[0] + r[1] * im.n[1] + r[2] * im.n[2];
                    im.n.map(|c| rn * c)
                }
            };
            for (l, d) in l.iter_mut().zip(d) {
                *l += d * im.w;
            }
        });
    }
    l
}

/// [`prediction`] of a 3D scene: u*, v*, w* (the side-wall drag is off in 3D: the side walls
/// are walls).
#[allow(clippy::too_many_arguments)]
fn prediction3(
    p: &Params,
    s: &State,
    nb: &Neighbours,
    dt: f64,
    g: [f64; 2],
    coef: f64,
    out: (&mut [f64], &mut [f64]),
    ow: &mut [f64],
) {
    let viscous = p.nu > 0.0;
    out.0
        .par_chunks_mut(CHUNK)
        .zip(out.1.par_chunks_mut(CHUNK))
        .zip(ow.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(c, ((ou, ov), ow))| {
            with_simd!(p.avx, isa => {
                for (o, ((ou, ov), ow)) in ou.iter_mut().zip(ov).zip(ow).enumerate() {
                    let i = c * CHUNK + o;
                    let (ui, vi, wi) = (s.u[i], s.v[i], s.w[i]);
                    if s.kind[i] != Kind::Fluid {
                        (*ou, *ov, *ow) = (ui, vi, wi);
                        continue;
                    }
                    let a = if viscous {
                        laplacian::<true>(isa, p, s, nb, i).map(|l| coef * l)
                    } else {
                        [0.0; 3]
                    };
                    *ou = ui + dt * (a[0] + g[0]);
                    *ov = vi + dt * (a[1] + g[1]);
                    *ow = wi + dt * a[2];
                }
            })
        });
}
