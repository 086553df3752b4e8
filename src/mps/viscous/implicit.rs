//! Implicit viscosity: the prediction solves (I − Δt ν L) u* = u^k + Δt (g + f) for both velocity
//! components, L the MPS Laplacian with the wall conditions (Morris no-slip, or free-slip), by a
//! conjugate gradient with a block-Jacobi preconditioner, warm-started from u^k.
//!
//! The operator is symmetric positive definite: fluid–fluid pairs enter through the symmetric
//! weights w_ij (a weighted graph Laplacian), walls only add to each particle's 2×2 diagonal block
//! (β w for no-slip, w n nᵀ for free-slip) and to the right-hand side (the wall velocity).
//!
//! The fluid–fluid weights of the step are gathered once into compressed rows (only pairs within
//! re, so the iterations skip the neighbour list's skin). Slots are cut into fixed chunks of
//! `CHUNK`; each chunk owns its rows, and every pass of an iteration (the product with its dot
//! product; the update of x, r, z with r·z and r·r) runs chunk by chunk in parallel and sums the
//! chunks' partial dot products in chunk order, so the result does not depend on the thread count.

use crate::mps::neighbours::Neighbours;
use crate::mps::operators::{for_each_within, morris_beta};
use crate::mps::schemes::WallCondition;
use crate::mps::Params;
use crate::state::{Kind, State};
use rayon::prelude::*;

const CHUNK: usize = 1024;
/// Fewest chunks a rayon task takes in the solver's passes: a system of a few thousand particles
/// runs each pass on one thread, where waking a second one would cost more than it saves (the
/// chunks' sums are added in chunk order either way, so the results do not change).
const MIN_CHUNKS: usize = 4;

/// The compressed fluid–fluid rows of one chunk of slots.
#[derive(Debug, Default, Clone)]
struct Rows {
    /// Row r's entries are `ptr[r]..ptr[r + 1]` (r local to the chunk).
    ptr: Vec<u32>,
    cols: Vec<u32>,
    vals: Vec<f64>,
}

/// Scratch of the solver, reused every step (no allocation once sized).
#[derive(Debug, Default, Clone)]
pub struct ImplicitScratch {
    rows: Vec<Rows>,
    /// Diagonal blocks (xx, xy, yy) and right-hand side per slot.
    d: Vec<[f64; 3]>,
    b: Vec<[f64; 2]>,
    r: Vec<[f64; 2]>,
    z: Vec<[f64; 2]>,
    q: Vec<[f64; 2]>,
    aq: Vec<[f64; 2]>,
    x: Vec<[f64; 2]>,
    /// Per-chunk partial dot products.
    part: Vec<[f64; 2]>,
}

/// What one solve did.
#[derive(Debug, Clone, Copy, Default)]
pub struct SolveStats {
    /// Conjugate-gradient iterations.
    pub iterations: u32,
    /// Final residual relative to the right-hand side.
    pub relative_residual: f64,
    /// Whether the residual reached the tolerance (false: the solve stopped at its iteration
    /// cap, or the residual is not a number).
    pub converged: bool,
}

#[inline(always)]
fn solve2(d: &[f64; 3], r: [f64; 2]) -> [f64; 2] {
    let det = d[0] * d[2] - d[1] * d[1];
    [
        (d[2] * r[0] - d[1] * r[1]) / det,
        (d[0] * r[1] - d[1] * r[0]) / det,
    ]
}

#[inline(always)]
fn dot2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The chunks' partial sums, added in chunk order.
fn total(part: &[[f64; 2]]) -> [f64; 2] {
    part.iter()
        .fold([0.0; 2], |a, p| [a[0] + p[0], a[1] + p[1]])
}

/// y = A x (fluid slots; others get zero); returns x·y. `k` = Δt ν 2d/(λ n0).
fn apply(
    rows: &[Rows],
    d: &[[f64; 3]],
    k: f64,
    x: &[[f64; 2]],
    y: &mut [[f64; 2]],
    part: &mut [[f64; 2]],
) -> f64 {
    y.par_chunks_mut(CHUNK)
        .zip(d.par_chunks(CHUNK))
        .zip(rows.par_iter().zip(part.par_iter_mut()))
        .enumerate()
        .with_min_len(MIN_CHUNKS)
        .for_each(|(c, ((ys, ds), (rw, pt)))| {
            let mut acc = 0.0;
            for (o, (yi, di)) in ys.iter_mut().zip(ds).enumerate() {
                let i = c * CHUNK + o;
                let (a, e) = (rw.ptr[o] as usize, rw.ptr[o + 1] as usize);
                let (mut sx, mut sy) = (0.0, 0.0);
                for (&j, &w) in rw.cols[a..e].iter().zip(&rw.vals[a..e]) {
                    let xj = x[j as usize];
                    sx += w * xj[0];
                    sy += w * xj[1];
                }
                let xi = x[i];
                *yi = [
                    di[0] * xi[0] + di[1] * xi[1] - k * sx,
                    di[1] * xi[0] + di[2] * xi[1] - k * sy,
                ];
                acc += dot2(xi, *yi);
            }
            *pt = [acc, 0.0];
        });
    total(part)[0]
}

impl ImplicitScratch {
    fn resize(&mut self, n: usize) {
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
        let chunks = n.div_ceil(CHUNK);
        self.rows.resize_with(chunks, Rows::default);
        self.part.resize(chunks, [0.0; 2]);
    }

    /// Weights, diagonal blocks and right-hand side at r^k; the warm start x = u^k.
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
        self.rows
            .par_iter_mut()
            .zip(self.d.par_chunks_mut(CHUNK))
            .zip(
                self.b
                    .par_chunks_mut(CHUNK)
                    .zip(self.x.par_chunks_mut(CHUNK)),
            )
            .enumerate()
            .with_min_len(MIN_CHUNKS)
            .for_each(|(c, ((rw, ds), (bs, xs)))| {
                rw.ptr.clear();
                rw.cols.clear();
                rw.vals.clear();
                rw.ptr.push(0);
                for (o, ((di, bi), xi)) in ds
                    .iter_mut()
                    .zip(bs.iter_mut())
                    .zip(xs.iter_mut())
                    .enumerate()
                {
                    let i = c * CHUNK + o;
                    if s.kind[i] != Kind::Fluid {
                        *di = [1.0, 0.0, 1.0];
                        *bi = [0.0; 2];
                        *xi = [0.0; 2];
                        rw.ptr.push(rw.cols.len() as u32);
                        continue;
                    }
                    let (fl, bd) = nb.split(i);
                    let mut sf = 0.0;
                    for_each_within(s, fl, i, re, per, |j, _, _, _, w| {
                        if w > 0.0 {
                            rw.cols.push(j as u32);
                            rw.vals.push(w);
                            sf += w;
                        }
                    });
                    rw.ptr.push(rw.cols.len() as u32);
                    let dd = dt * drag.get(i).copied().unwrap_or(0.0);
                    let (mut dxx, mut dxy, mut dyy) = (1.0 + k * sf + dd, 0.0, 1.0 + k * sf + dd);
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
                    *xi = [s.u[i], s.v[i]];
                }
            });
    }

    /// r = b − A x, z = M⁻¹ r, q = z; returns (r·z, r·r, b·b).
    fn start(&mut self, k: f64) -> (f64, f64, f64) {
        let mut aq = std::mem::take(&mut self.aq);
        apply(&self.rows, &self.d, k, &self.x, &mut aq, &mut self.part);
        self.r
            .par_chunks_mut(CHUNK)
            .zip(
                self.z
                    .par_chunks_mut(CHUNK)
                    .zip(self.q.par_chunks_mut(CHUNK)),
            )
            .zip(self.b.par_chunks(CHUNK).zip(aq.par_chunks(CHUNK)))
            .zip(self.d.par_chunks(CHUNK).zip(self.part.par_iter_mut()))
            .with_min_len(MIN_CHUNKS)
            .for_each(|(((rs, (zs, qs)), (bs, ays)), (ds, pt))| {
                let mut acc = [0.0; 2];
                for o in 0..rs.len() {
                    rs[o] = [bs[o][0] - ays[o][0], bs[o][1] - ays[o][1]];
                    zs[o] = solve2(&ds[o], rs[o]);
                    qs[o] = zs[o];
                    acc[0] += dot2(rs[o], zs[o]);
                    acc[1] += dot2(rs[o], rs[o]);
                }
                *pt = acc;
            });
        let [rz, rr] = total(&self.part);
        self.part
            .par_iter_mut()
            .zip(self.b.par_chunks(CHUNK))
            .with_min_len(MIN_CHUNKS)
            .for_each(|(pt, bs)| *pt = [bs.iter().map(|&v| dot2(v, v)).sum(), 0.0]);
        let bb = total(&self.part)[0];
        self.aq = aq;
        (rz, rr, bb)
    }

    /// x += α q, r −= α A q, z = M⁻¹ r; returns (r·z, r·r).
    fn update(&mut self, alpha: f64) -> (f64, f64) {
        self.x
            .par_chunks_mut(CHUNK)
            .zip(
                self.r
                    .par_chunks_mut(CHUNK)
                    .zip(self.z.par_chunks_mut(CHUNK)),
            )
            .zip(self.q.par_chunks(CHUNK).zip(self.aq.par_chunks(CHUNK)))
            .zip(self.d.par_chunks(CHUNK).zip(self.part.par_iter_mut()))
            .with_min_len(MIN_CHUNKS)
            .for_each(|(((xs, (rs, zs)), (qs, ays)), (ds, pt))| {
                let mut acc = [0.0; 2];
                for o in 0..xs.len() {
                    xs[o][0] += alpha * qs[o][0];
                    xs[o][1] += alpha * qs[o][1];
                    rs[o][0] -= alpha * ays[o][0];
                    rs[o][1] -= alpha * ays[o][1];
                    zs[o] = solve2(&ds[o], rs[o]);
                    acc[0] += dot2(rs[o], zs[o]);
                    acc[1] += dot2(rs[o], rs[o]);
                }
                *pt = acc;
            });
        let [rz, rr] = total(&self.part);
        (rz, rr)
    }

    /// Solve for u* (written into `out_u`, `out_v`; non-fluid slots get their own velocity),
    /// with the side-wall drag coefficient of each particle `drag` (1/s; empty: none).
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
        self.resize(s.len());
        let coef = 2.0 * 2.0 * p.nu / (p.lambda * p.n0_lap);
        let k = dt * coef;
        self.assemble(s, nb, p, k, drag, dt, accel);
        let (mut rz, rr, bb) = self.start(k);
        let tol = p.implicit_tolerance * bb.sqrt().max(1e-300);
        let mut rnorm = rr.sqrt();
        let mut stats = SolveStats::default();
        while rnorm > tol && stats.iterations < p.implicit_max_iterations {
            let qaq = apply(
                &self.rows,
                &self.d,
                k,
                &self.q,
                &mut self.aq,
                &mut self.part,
            );
            let (rz_new, rr) = self.update(rz / qaq);
            let beta = rz_new / rz;
            rz = rz_new;
            self.q
                .par_chunks_mut(CHUNK)
                .zip(self.z.par_chunks(CHUNK))
                .with_min_len(MIN_CHUNKS)
                .for_each(|(qs, zs)| {
                    for (q, z) in qs.iter_mut().zip(zs) {
                        q[0] = z[0] + beta * q[0];
                        q[1] = z[1] + beta * q[1];
                    }
                });
            rnorm = rr.sqrt();
            stats.iterations += 1;
        }
        stats.relative_residual = rnorm / bb.sqrt().max(1e-300);
        stats.converged = rnorm <= tol;
        out_u
            .par_iter_mut()
            .zip(out_v.par_iter_mut())
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, (u, v))| {
                (*u, *v) = if s.kind[i] == Kind::Fluid {
                    (self.x[i][0], self.x[i][1])
                } else {
                    (s.u[i], s.v[i])
                };
            });
        stats
    }
}
