//! Implicit viscosity: the prediction solves (I − Δt ν L) u* = u^k + Δt (g + f) for both velocity
//! components, L the MPS Laplacian with the wall conditions (Morris no-slip, or free-slip), by a
//! conjugate gradient with a block-Jacobi preconditioner, warm-started from u^k plus the
//! particle's change in its last solve (`State::viscous_du`, `viscous_dv`): in a slow viscous
//! flow the change is nearly the same from step to step, and the thesis case (l0 = 0.01 m,
//! semi-implicit, 0–5 s, tolerance 1e-6) took 22.9 iterations per step instead of 33.2 from u^k
//! alone.
//!
//! The operator is symmetric positive definite: fluid–fluid pairs enter through the symmetric
//! weights w_ij (a weighted graph Laplacian), walls only add to each particle's 2×2 diagonal block
//! (β w for no-slip, w n nᵀ for free-slip) and to the right-hand side (the wall velocity).
//!
//! The unknowns are the fluid particles. The fluid–fluid weights of the step are gathered once
//! into compressed rows (only pairs within re, so the iterations skip the neighbour list's skin).
//! Unknowns are cut into fixed chunks of `CHUNK`; each chunk owns its rows, and every pass of an
//! iteration (the product with its dot product; the update of x, r, z with r·z and r·r) runs
//! chunk by chunk in parallel and sums the chunks' partial dot products in chunk order, so the
//! result does not depend on the thread count.

use crate::mps::cg::{Cg, Unknown, CHUNK};
use crate::mps::neighbours::Neighbours;
use crate::mps::operators::{for_each_no_slip, for_each_within};
use crate::mps::schemes::WallCondition;
use crate::mps::viscous::mirror::for_each_image;
use crate::mps::Params;
use crate::state::{Kind, State};
use crate::with_simd;
use rayon::prelude::*;

/// Scratch of the solver, reused every step (no allocation once sized).
#[derive(Debug, Default, Clone)]
pub struct ImplicitScratch {
    /// Diagonal blocks (xx, xy, yy), right-hand side and solution per slot.
    cg: Cg<[f64; 2]>,
    /// The same in 3D, with 3×3 blocks.
    cg3: Cg<[f64; 3]>,
}

/// What one solve did (the conjugate gradient's outcome).
pub use crate::mps::cg::Outcome as SolveStats;

/// A particle's velocity as the solve's unknown: (u, v) in 2D, (u, v, w) in 3D.
trait Velocity: Unknown {
    /// The velocity of slot i.
    fn of(s: &State, i: usize) -> Self;
    /// The wall normal of slot i.
    fn normal(s: &State, i: usize) -> Self;
    /// The change of slot i's last solve (the warm start's part).
    fn change(s: &State, i: usize) -> Self;
    /// The acceleration (in the plane: there is none across).
    fn accel(a: [f64; 2]) -> Self;
    /// `a` times the identity block.
    fn iso(a: f64) -> Self::Diag;
    /// d += k n nᵀ.
    fn add_outer(d: &mut Self::Diag, k: f64, n: Self);
    /// d += k on the diagonal.
    fn add_iso(d: &mut Self::Diag, k: f64);
    /// Slot i is a particle of a free-slip plane (`mps::viscous::mirror`).
    fn slip(s: &State, i: usize) -> bool;
    /// The unit vector across the side walls (3D only: 2D has no mirror planes).
    fn across() -> Self;
    /// A mirror image's wall normal (3D only).
    fn image_normal(n: [f64; 3]) -> Self;
}

impl Velocity for [f64; 2] {
    fn of(s: &State, i: usize) -> Self {
        [s.u[i], s.v[i]]
    }
    fn normal(s: &State, i: usize) -> Self {
        [s.nx[i], s.ny[i]]
    }
    fn change(s: &State, i: usize) -> Self {
        [s.viscous_du[i], s.viscous_dv[i]]
    }
    fn accel(a: [f64; 2]) -> Self {
        a
    }
    fn iso(a: f64) -> [f64; 3] {
        [a, 0.0, a]
    }
    fn add_outer(d: &mut [f64; 3], k: f64, n: Self) {
        d[0] += k * n[0] * n[0];
        d[1] += k * n[0] * n[1];
        d[2] += k * n[1] * n[1];
    }
    fn add_iso(d: &mut [f64; 3], k: f64) {
        d[0] += k;
        d[2] += k;
    }
    fn slip(_: &State, _: usize) -> bool {
        false
    }
    fn across() -> Self {
        unreachable!("a 2D scene has no mirror planes")
    }
    fn image_normal(_: [f64; 3]) -> Self {
        unreachable!("a 2D scene has no mirror planes")
    }
}

impl Velocity for [f64; 3] {
    fn of(s: &State, i: usize) -> Self {
        [s.u[i], s.v[i], s.w[i]]
    }
    fn normal(s: &State, i: usize) -> Self {
        [s.nx[i], s.ny[i], s.nz[i]]
    }
    fn change(s: &State, i: usize) -> Self {
        [s.viscous_du[i], s.viscous_dv[i], s.viscous_dw[i]]
    }
    fn accel(a: [f64; 2]) -> Self {
        [a[0], a[1], 0.0]
    }
    fn iso(a: f64) -> [f64; 6] {
        [a, 0.0, 0.0, a, 0.0, a]
    }
    fn add_outer(d: &mut [f64; 6], k: f64, n: Self) {
        let kn = n.map(|c| k * c);
        d[0] += kn[0] * n[0];
        d[1] += kn[0] * n[1];
        d[2] += kn[0] * n[2];
        d[3] += kn[1] * n[1];
        d[4] += kn[1] * n[2];
        d[5] += kn[2] * n[2];
    }
    fn add_iso(d: &mut [f64; 6], k: f64) {
        d[0] += k;
        d[3] += k;
        d[5] += k;
    }
    fn slip(s: &State, i: usize) -> bool {
        s.slip[i]
    }
    fn across() -> Self {
        [0.0, 0.0, 1.0]
    }
    fn image_normal(n: [f64; 3]) -> Self {
        n
    }
}

/// Weights, diagonal blocks and right-hand side at r^k into `cg`; the warm start x = u^k + the
/// last solve's change.
#[allow(clippy::too_many_arguments)]
fn assemble<V: Velocity>(
    cg: &mut Cg<V>,
    s: &State,
    nb: &Neighbours,
    p: &Params,
    k: f64,
    drag: &[f64],
    dt: f64,
    accel: [f64; 2],
) {
    let (re, per, bmax, tiny) = (p.re_lap, p.period_x, p.wall_extrapolation_max, 1e-3 * p.l0);
    let acc = V::accel(accel);
    cg.assemble(k, |i, rw| with_simd!(p.avx, isa => {
        let (fl, bd) = nb.split(i);
        let (mut sf, mut kept) = (0.0, 0);
        let (cols, ws) = rw.room(fl.len());
        // Branch-free: every candidate is written, the cursor moves past those within re
        // (w = 0 adds nothing to the sum).
        for_each_within(isa, s, fl, i, re, per, |j, _, _, _, w| {
            cols[kept] = j as u32;
            ws[kept] = w;
            kept += (w > 0.0) as usize;
            sf += w;
        });
        rw.keep(fl.len(), kept);
        let dd = dt * drag.get(i).copied().unwrap_or(0.0);
        let mut diag = V::iso(1.0 + k * sf + dd);
        let mut rhs = V::of(s, i);
        rhs.add_scaled(dt, acc);
        // Free-slip: the normal part only, k w n nᵀ (u_i − u_j).
        let free = |j: usize, w: f64, diag: &mut V::Diag, rhs: &mut V| {
            let n = V::normal(s, j);
            V::add_outer(diag, k * w, n);
            let un = V::of(s, j).dot(n);
            rhs.add_scaled(k * w * un, n);
        };
        match p.wall {
            WallCondition::NoSlip => {
                #[rustfmt::skip]
                for_each_no_slip(isa, s, bd, i, re, per, bmax, tiny, #[inline(always)] |j, b, w| {
                    if w <= 0.0 {
                        return;
                    }
                    if V::slip(s, j) {
                        // A free-slip plane's particle: its place is the fluid's image's.
                        return;
                    }
                    let kbw = k * b * w;
                    V::add_iso(&mut diag, kbw);
                    rhs.add_scaled(kbw, V::of(s, j));
                });
            }
            WallCondition::FreeSlip => {
                for_each_within(isa, s, bd, i, re, per, |j, _, _, _, w| {
                    if w > 0.0 && !V::slip(s, j) {
                        free(j, w, &mut diag, &mut rhs);
                    }
                });
            }
        }
        // The free-slip planes' images (3D): k w (R u_j − u_i).
        for_each_image(p, s, nb, i, |im| {
            let kw = k * im.w;
            match (im.fluid, p.wall) {
                // Its own image: k w (I − R) = 2 k w e_z e_zᵀ.
                (true, _) if im.j == i => V::add_outer(&mut diag, 2.0 * kw, V::across()),
                (true, _) => {
                    V::add_iso(&mut diag, kw);
                    rw.image(im.j, im.w);
                }
                (false, WallCondition::NoSlip) => {
                    V::add_iso(&mut diag, im.beta * kw);
                    rhs.add_scaled(im.beta * kw, V::of(s, im.j).reflected());
                }
                (false, WallCondition::FreeSlip) => {
                    let n = V::image_normal(im.n);
                    V::add_outer(&mut diag, kw, n);
                    rhs.add_scaled(kw * V::of(s, im.j).reflected().dot(n), n);
                }
            }
        });
        let mut warm = V::of(s, i);
        warm.add_scaled(1.0, V::change(s, i));
        (diag, rhs, warm)
    }));
}

/// The fluid numbered as unknowns, the system assembled and solved (`assemble`'s arguments).
#[allow(clippy::too_many_arguments)]
fn number_and_solve<V: Velocity>(
    cg: &mut Cg<V>,
    s: &State,
    nb: &Neighbours,
    p: &Params,
    k: f64,
    drag: &[f64],
    dt: f64,
    accel: [f64; 2],
) -> SolveStats {
    cg.number(s.len(), |i| s.kind[i] == Kind::Fluid);
    assemble(cg, s, nb, p, k, drag, dt, accel);
    cg.solve(p.implicit_tolerance, p.implicit_max_iterations)
}

impl ImplicitScratch {
    /// Solve for u* (written into `out_u`, `out_v` and, in 3D, `out_w`; non-fluid slots get
    /// their own velocity), with the side-wall drag coefficient of each particle `drag` (1/s;
    /// empty: none). The caller keeps the change (`keep_change`) once u* is accepted.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        s: &State,
        nb: &Neighbours,
        p: &Params,
        dt: f64,
        accel: [f64; 2],
        drag: &[f64],
        out: (&mut [f64], &mut [f64], &mut [f64]),
    ) -> SolveStats {
        let coef = 2.0 * p.dims as f64 * p.nu / (p.lambda * p.n0_lap);
        let k = dt * coef;
        let (out_u, out_v, out_w) = out;
        if s.three_d() {
            let cg = &mut self.cg3;
            let stats = number_and_solve(cg, s, nb, p, k, drag, dt, accel);
            let cg = &*cg;
            out_u
                .par_iter_mut()
                .zip(out_v.par_iter_mut())
                .zip(out_w.par_iter_mut())
                .enumerate()
                .with_min_len(CHUNK)
                .for_each(|(i, ((u, v), w))| {
                    [*u, *v, *w] = cg.solution(i).unwrap_or([s.u[i], s.v[i], s.w[i]]);
                });
            return stats;
        }
        let cg = &mut self.cg;
        let stats = number_and_solve(cg, s, nb, p, k, drag, dt, accel);
        let cg = &*cg;
        out_u
            .par_iter_mut()
            .zip(out_v.par_iter_mut())
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, (u, v))| {
                [*u, *v] = cg.solution(i).unwrap_or([s.u[i], s.v[i]]);
            });
        stats
    }
}

/// Keep each fluid particle's change of velocity from u to the solution (`new_u`, `new_v`) as
/// the next solve's warm start (the prediction's; the semi-implicit step keeps the change it
/// computes for its correction); in 3D `new_w` too.
pub fn keep_change(s: &mut State, new_u: &[f64], new_v: &[f64], new_w: &[f64]) {
    if s.three_d() {
        let (w, kind) = (&s.w, &s.kind);
        s.viscous_dw
            .par_iter_mut()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, dw)| {
                if kind[i] == Kind::Fluid {
                    *dw = new_w[i] - w[i];
                }
            });
    }
    let (u, v, kind) = (&s.u, &s.v, &s.kind);
    s.viscous_du
        .par_iter_mut()
        .zip(s.viscous_dv.par_iter_mut())
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(i, (du, dv))| {
            if kind[i] == Kind::Fluid {
                (*du, *dv) = (new_u[i] - u[i], new_v[i] - v[i]);
            }
        });
}
