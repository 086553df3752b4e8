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

use crate::mps::cg::{Cg, CHUNK};
use crate::mps::neighbours::Neighbours;
use crate::mps::operators::{for_each_no_slip, for_each_within};
use crate::mps::schemes::WallCondition;
use crate::mps::Params;
use crate::state::{Kind, State};
use crate::with_simd;
use rayon::prelude::*;

/// Scratch of the solver, reused every step (no allocation once sized).
#[derive(Debug, Default, Clone)]
pub struct ImplicitScratch {
    /// Diagonal blocks (xx, xy, yy), right-hand side and solution per slot.
    cg: Cg<[f64; 2]>,
}

/// What one solve did (the conjugate gradient's outcome).
pub use crate::mps::cg::Outcome as SolveStats;

impl ImplicitScratch {
    /// Weights, diagonal blocks and right-hand side at r^k; the warm start x = u^k + the last
    /// solve's change.
    #[allow(clippy::too_many_arguments)]
    fn assemble(
        &mut self,
        s: &State,
        nb: &Neighbours,
        p: &Params,
        k: f64,
        drag: &[f64],
        dt: f64,
        accel: [f64; 2],
    ) {
        let (re, per, bmax, tiny) = (p.re_lap, p.period_x, p.wall_extrapolation_max, 1e-3 * p.l0);
        self.cg.assemble(k, |i, rw| with_simd!(p.avx, isa => {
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
            let (mut dxx, mut dxy, mut dyy) = (1.0 + k * sf + dd, 0.0, 1.0 + k * sf + dd);
            let mut rhs = [s.u[i] + dt * accel[0], s.v[i] + dt * accel[1]];
            match p.wall {
                WallCondition::NoSlip => {
                    #[rustfmt::skip]
                    for_each_no_slip(isa, s, bd, i, re, per, bmax, tiny, #[inline(always)] |j, b, w| {
                        if w <= 0.0 {
                            return;
                        }
                        dxx += k * b * w;
                        dyy += k * b * w;
                        rhs[0] += k * b * w * s.u[j];
                        rhs[1] += k * b * w * s.v[j];
                    });
                }
                WallCondition::FreeSlip => {
                    for_each_within(isa, s, bd, i, re, per, |j, _, _, _, w| {
                        if w <= 0.0 {
                            return;
                        }
                        let (nx, ny) = (s.nx[j], s.ny[j]);
                        dxx += k * w * nx * nx;
                        dxy += k * w * nx * ny;
                        dyy += k * w * ny * ny;
                        let un = s.u[j] * nx + s.v[j] * ny;
                        rhs[0] += k * w * un * nx;
                        rhs[1] += k * w * un * ny;
                    });
                }
            }
            let warm = [s.u[i] + s.viscous_du[i], s.v[i] + s.viscous_dv[i]];
            ([dxx, dxy, dyy], rhs, warm)
        }));
    }

    /// Solve for u* (written into `out_u`, `out_v`; non-fluid slots get their own velocity),
    /// with the side-wall drag coefficient of each particle `drag` (1/s; empty: none). The
    /// caller keeps the change (`keep_change`) once u* is accepted.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        s: &State,
        nb: &Neighbours,
        p: &Params,
        dt: f64,
        accel: [f64; 2],
        drag: &[f64],
        out_u: &mut [f64],
        out_v: &mut [f64],
    ) -> SolveStats {
        self.cg.number(s.len(), |i| s.kind[i] == Kind::Fluid);
        let coef = 2.0 * 2.0 * p.nu / (p.lambda * p.n0_lap);
        let k = dt * coef;
        self.assemble(s, nb, p, k, drag, dt, accel);
        let stats = self
            .cg
            .solve(p.implicit_tolerance, p.implicit_max_iterations);
        let cg = &self.cg;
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
/// computes for its correction).
pub fn keep_change(s: &mut State, new_u: &[f64], new_v: &[f64]) {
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
