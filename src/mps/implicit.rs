//! Implicit viscosity: the prediction solves (I − Δt ν L) u* = u^k + Δt (g + f) for both velocity
//! components, L the MPS Laplacian with the wall conditions (Morris no-slip, or free-slip), by a
//! matrix-free conjugate gradient with a block-Jacobi preconditioner, warm-started from u^k.
//!
//! The operator is symmetric positive definite: fluid–fluid pairs enter through the symmetric
//! weights w_ij (a weighted graph Laplacian), walls only add to each particle's 2×2 diagonal block
//! (β w for no-slip, w n nᵀ for free-slip) and to the right-hand side (the wall velocity). Dot
//! products are summed in fixed chunks, so the result does not depend on the thread count.

use super::neighbours::Neighbours;
use super::operators::{for_each_within, morris_beta};
use super::params::Params;
use crate::config::WallCondition;
use crate::state::{Kind, State};
use rayon::prelude::*;

const CHUNK: usize = 2048;

/// Scratch of the solver, reused every step.
#[derive(Debug, Default, Clone)]
pub struct ImplicitScratch {
    /// Fluid–fluid weights of the step, aligned with the neighbour list.
    w: Vec<f64>,
    /// Diagonal blocks (xx, xy, yy) and right-hand side per slot.
    d: Vec<[f64; 3]>,
    b: Vec<[f64; 2]>,
    r: Vec<[f64; 2]>,
    z: Vec<[f64; 2]>,
    q: Vec<[f64; 2]>,
    aq: Vec<[f64; 2]>,
    x: Vec<[f64; 2]>,
}

/// What one solve did.
#[derive(Debug, Clone, Copy, Default)]
pub struct SolveStats {
    pub iterations: u32,
    /// Final residual relative to the right-hand side.
    pub relative_residual: f64,
}

fn dot(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let partial: Vec<f64> = a
        .par_chunks(CHUNK)
        .zip(b.par_chunks(CHUNK))
        .map(|(x, y)| {
            x.iter()
                .zip(y)
                .map(|(p, q)| p[0] * q[0] + p[1] * q[1])
                .sum::<f64>()
        })
        .collect();
    partial.iter().sum()
}

#[inline(always)]
fn solve2(d: &[f64; 3], r: [f64; 2]) -> [f64; 2] {
    let det = d[0] * d[2] - d[1] * d[1];
    [
        (d[2] * r[0] - d[1] * r[1]) / det,
        (d[0] * r[1] - d[1] * r[0]) / det,
    ]
}

impl ImplicitScratch {
    fn resize(&mut self, n: usize, pairs: usize) {
        self.w.resize(pairs, 0.0);
        for v in [
            &mut self.b,
            &mut self.r,
            &mut self.z,
            &mut self.q,
            &mut self.aq,
            &mut self.x,
        ] {
            v.resize(n, [0.0; 2]);
        }
        self.d.resize(n, [0.0; 3]);
    }

    /// y = A x over fluid slots (others left zero).
    fn apply(&self, s: &State, nb: &Neighbours, k: f64, x: &[[f64; 2]], y: &mut [[f64; 2]]) {
        let w = &self.w;
        let d = &self.d;
        y.par_iter_mut()
            .enumerate()
            .with_min_len(512)
            .for_each(|(i, yi)| {
                if s.kind[i] != Kind::Fluid {
                    *yi = [0.0; 2];
                    return;
                }
                let (a, m) = (nb.start[i] as usize, nb.fluid_end[i] as usize);
                let (mut sx, mut sy) = (0.0, 0.0);
                for (e, &j) in nb.list[a..m].iter().enumerate() {
                    let wj = w[a + e];
                    sx += wj * x[j as usize][0];
                    sy += wj * x[j as usize][1];
                }
                let di = &d[i];
                *yi = [
                    di[0] * x[i][0] + di[1] * x[i][1] - k * sx,
                    di[1] * x[i][0] + di[2] * x[i][1] - k * sy,
                ];
            });
    }

    /// Solve for u* (written into `out_u`, `out_v`; non-fluid slots get their own velocity).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        s: &State,
        nb: &Neighbours,
        p: &Params,
        dt: f64,
        accel: [f64; 2],
        out_u: &mut [f64],
        out_v: &mut [f64],
    ) -> SolveStats {
        let n = s.len();
        self.resize(n, nb.list.len());
        let coef = 2.0 * 2.0 * p.nu / (p.lambda * p.n0_lap);
        let k = dt * coef;
        let drag = dt * p.side_wall_drag;
        let (re, per, bmax, tiny) = (p.re_lap, p.period_x, p.wall_extrapolation_max, 1e-3 * p.l0);
        // Weights, diagonal blocks and right-hand side at r^k.
        {
            let mut wsl: Vec<&mut [f64]> = Vec::with_capacity(n);
            let mut rest = self.w.as_mut_slice();
            for i in 0..n {
                let len = (nb.fluid_end[i] - nb.start[i]) as usize;
                let (a, b) = rest.split_at_mut(len);
                wsl.push(a);
                let skip = (nb.start[i + 1] - nb.fluid_end[i]) as usize;
                rest = &mut b[skip..];
            }
            wsl.into_par_iter()
                .zip(self.d.par_iter_mut().zip(self.b.par_iter_mut()))
                .enumerate()
                .with_min_len(512)
                .for_each(|(i, (wi, (di, bi)))| {
                    if s.kind[i] != Kind::Fluid {
                        *di = [1.0, 0.0, 1.0];
                        *bi = [0.0; 2];
                        return;
                    }
                    let (fl, bd) = nb.split(i);
                    let mut sf = 0.0;
                    let mut e = 0;
                    for_each_within(s, fl, i, re, per, |_, _, _, _, w| {
                        wi[e] = w;
                        sf += w;
                        e += 1;
                    });
                    let (mut dxx, mut dxy, mut dyy) =
                        (1.0 + k * sf + drag, 0.0, 1.0 + k * sf + drag);
                    let mut rhs = [s.u[i] + dt * accel[0], s.v[i] + dt * accel[1]];
                    for_each_within(s, bd, i, re, per, |j, dx, dy, _, w| {
                        let (nx, ny) = (s.nx[j], s.ny[j]);
                        match p.wall {
                            WallCondition::NoSlip => {
                                let b = morris_beta(s, j, dx, dy, bmax, tiny);
                                dxx += k * b * w;
                                dyy += k * b * w;
                                rhs[0] += k * b * w * s.u[j];
                                rhs[1] += k * b * w * s.v[j];
                            }
                            WallCondition::FreeSlip => {
                                dxx += k * w * nx * nx;
                                dxy += k * w * nx * ny;
                                dyy += k * w * ny * ny;
                                let un = s.u[j] * nx + s.v[j] * ny;
                                rhs[0] += k * w * un * nx;
                                rhs[1] += k * w * un * ny;
                            }
                        }
                    });
                    *di = [dxx, dxy, dyy];
                    *bi = rhs;
                });
        }
        // Warm start from u^k.
        let mut x = std::mem::take(&mut self.x);
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = if s.kind[i] == Kind::Fluid {
                [s.u[i], s.v[i]]
            } else {
                [0.0; 2]
            };
        }
        let mut aq = std::mem::take(&mut self.aq);
        self.apply(s, nb, k, &x, &mut aq);
        for ((r, b), a) in self.r.iter_mut().zip(&self.b).zip(&aq) {
            *r = [b[0] - a[0], b[1] - a[1]];
        }
        let bnorm = dot(&self.b, &self.b).sqrt().max(1e-300);
        let tol = p.implicit_tolerance * bnorm;
        for ((z, d), r) in self.z.iter_mut().zip(&self.d).zip(&self.r) {
            *z = solve2(d, *r);
        }
        self.q.copy_from_slice(&self.z);
        let mut rz = dot(&self.r, &self.z);
        let mut stats = SolveStats::default();
        let mut rnorm = dot(&self.r, &self.r).sqrt();
        while rnorm > tol && stats.iterations < p.implicit_max_iterations {
            self.apply(s, nb, k, &self.q, &mut aq);
            let alpha = rz / dot(&self.q, &aq);
            for i in 0..n {
                x[i][0] += alpha * self.q[i][0];
                x[i][1] += alpha * self.q[i][1];
                self.r[i][0] -= alpha * aq[i][0];
                self.r[i][1] -= alpha * aq[i][1];
                self.z[i] = solve2(&self.d[i], self.r[i]);
            }
            let rz_new = dot(&self.r, &self.z);
            let beta = rz_new / rz;
            rz = rz_new;
            for i in 0..n {
                self.q[i][0] = self.z[i][0] + beta * self.q[i][0];
                self.q[i][1] = self.z[i][1] + beta * self.q[i][1];
            }
            rnorm = dot(&self.r, &self.r).sqrt();
            stats.iterations += 1;
        }
        self.aq = aq;
        stats.relative_residual = rnorm / bnorm;
        for i in 0..n {
            if s.kind[i] == Kind::Fluid {
                out_u[i] = x[i][0];
                out_v[i] = x[i][1];
            } else {
                out_u[i] = s.u[i];
                out_v[i] = s.v[i];
            }
        }
        self.x = x;
        stats
    }
}
