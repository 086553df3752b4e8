//! The semi-implicit pressure of the original MPS (Koshizuka & Oka 1996; physics.md §1.9): at the
//! predicted positions r* a pressure Poisson equation (PPE) is solved for every fluid particle
//! and wall row that is not on the free surface,
//!
//!   (Δt²/ρ0) (2d/(λ n0)) Σ_j (p_i − p_j) w_ij + α p_i = γ (n*_i − n0)/n0,
//!
//! with p = 0 on the surface (Dirichlet). A ghost row enters the sum through the walls' Neumann
//! condition p_j = p_i + ρ0 (g + f)·r_ij (at a wall at rest or moving steadily the normal pressure
//! gradient balances the body force), which moves its term to the right-hand side and keeps the
//! matrix symmetric; without it (ghosts left out) the fluid must compress by about
//! 1.6 g Δt²/(γ l0) next to the walls to hold the column up. The ghosts' pressure for the gradient
//! is extrapolated from their wall row afterwards, as in WC-MPS. γ relaxes the density-invariance
//! source, α is the quasi-compressibility of Ikeda et al. (2001) that keeps the matrix strictly
//! diagonally dominant. The matrix is symmetric positive definite: a conjugate gradient solves
//! it, warm-started from the last step's pressure, preconditioned by Jacobi plus a coarse level
//! over square aggregates of `numerics.ppe.coarse` l0 (`mps::coarse`), which keeps the
//! iterations per step about the same at every spacing (13 to 17 from l0 = 0.01 to 0.0025 m on
//! the thesis case, against 41 to 194 with Jacobi alone).
//!
//! Slots are cut into fixed chunks; every pass of an iteration runs chunk by chunk in parallel and
//! adds the chunks' partial dot products in chunk order, so the pressure does not depend on the
//! thread count (the style of the implicit viscosity).
//!
//! Free surface: a particle is on it when its number density is below `surface_threshold` n0
//! **and** it counts fewer than `surface_count_ratio` of the lattice's neighbours within re. The
//! second test keeps an interior particle whose density dipped from being made a pressure hole.

use super::number_density;
use crate::mps::blow_up::BlowUp;
use crate::mps::cg::{Cg, Outcome};
use crate::mps::kernel::weight;
use crate::mps::neighbours::Neighbours;
use crate::mps::operators::{for_each_candidate, for_each_within, for_each_within3};
use crate::mps::pairs::InRange;
use crate::mps::parallel::MIN_LEN;
pub use crate::mps::params::Ppe;
use crate::mps::simd::Sse2;
use crate::mps::Params;
use crate::state::{Kind, State};
use rayon::prelude::*;

/// What one pressure solve did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PpeStats {
    /// Conjugate-gradient iterations.
    pub iterations: u32,
    /// Final residual relative to the right-hand side.
    pub relative_residual: f64,
    /// Whether the residual reached the tolerance.
    pub converged: bool,
    /// Unknowns of the system (fluid and wall rows off the surface).
    pub unknowns: u32,
    /// Fluid particles below the number-density threshold.
    pub low_density: u32,
    /// Fluid particles below the neighbour-count threshold.
    pub few_neighbours: u32,
    /// Fluid particles on the free surface (both tests).
    pub surface: u32,
}

/// Scratch of the pressure solve, reused every step.
#[derive(Debug, Default, Clone)]
pub struct PpeScratch {
    unknown: Vec<bool>,
    /// Neighbours within re, and whether one of them is fluid.
    count: Vec<u32>,
    near: Vec<bool>,
    /// Diagonal, right-hand side and pressure per slot.
    cg: Cg<f64>,
    /// With a pressure memory: p^k, then q = p^{k+1} − θ p^k, the pressure the correction
    /// applies (the prediction applied θ p^k's gradient).
    q: Vec<f64>,
}

impl PpeScratch {
    /// The pressure the correction applies, per slot: q with a pressure memory, else p^{k+1}.
    pub fn correction_pressure<'a>(&'a self, p: &Params, st: &'a State) -> &'a [f64] {
        if p.semi_implicit() && p.ppe.memory > 0.0 {
            &self.q
        } else {
            &st.p
        }
    }
}

/// Neighbours of an interior lattice particle within `re` (self excluded), for spacing `l0`,
/// on the square (`dims` = 2) or cubic (3) lattice.
pub fn lattice_count(re: f64, l0: f64, dims: usize) -> u32 {
    let k = (re / l0).ceil() as i64 + 1;
    let hs = if dims == 3 { -k..=k } else { 0..=0 };
    let mut c = 0;
    for h in hs {
        for i in -k..=k {
            for j in -k..=k {
                let r = ((i * i + j * j + h * h) as f64).sqrt() * l0;
                if (i, j, h) != (0, 0, 0) && weight(r, re) > 0.0 {
                    c += 1;
                }
            }
        }
    }
    c
}

impl PpeScratch {
    fn resize(&mut self, n: usize) {
        self.unknown.resize(n, false);
        self.count.resize(n, 0);
        self.near.resize(n, false);
    }

    /// Free-surface flags and number densities into the state, the unknowns marked; returns the
    /// fluid counts (low density, few neighbours, surface). A fluid particle's neighbours within
    /// re are its gathered pairs' count where the density pass kept them (`pairs`).
    fn classify(
        &mut self,
        p: &Params,
        st: &mut State,
        nb: &Neighbours,
        n: &[f64],
        pairs: Option<&InRange>,
    ) -> [u32; 3] {
        let (re, per) = (p.re_pnd, p.period_x);
        let count0 = lattice_count(re, p.l0, p.dims) as f64;
        let (nt, ct) = (p.ppe.surface_threshold, p.ppe.surface_count_ratio * count0);
        let (s, re2) = (&*st, re * re);
        self.count
            .par_iter_mut()
            .zip(self.near.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (c, near))| {
                (*c, *near) = (0, false);
                if let (Some(pairs), Kind::Fluid) = (pairs, s.kind[i]) {
                    // w > 0 is r < re (the count needs no `near`: that is for wall rows).
                    *c = pairs.row(i).0.len() as u32;
                } else if n[i] >= 0.0 {
                    // Within re is r² < re²: no weight (measured: the PPE phase 6.6 % cheaper
                    // than counting w > 0 with `for_each_within`, the same bits).
                    for_each_candidate(s, nb.of(i), i, per, |j, _, r2| {
                        let inside = r2 < re2;
                        *c += inside as u32;
                        *near |= inside && s.kind[j] == Kind::Fluid;
                    });
                }
            });
        let (count, near) = (&self.count, &self.near);
        let flags =
            st.n.par_iter_mut()
                .zip(st.surface.par_iter_mut())
                .zip(self.unknown.par_iter_mut())
                .zip(st.kind.par_iter())
                .enumerate()
                .with_min_len(MIN_LEN)
                .map(|(i, (((ni, surf), unk), k))| {
                    if n[i] < 0.0 {
                        *unk = false;
                        return [0; 3];
                    }
                    *ni = n[i];
                    if *k != Kind::Fluid && !near[i] {
                        // A wall row with no fluid within re enters its neighbours' sums through
                        // the walls' Neumann condition, like a ghost.
                        (*surf, *unk) = (false, false);
                        return [0; 3];
                    }
                    let low = n[i] < nt * p.n0_pnd;
                    let few = (count[i] as f64) < ct;
                    *surf = low && few;
                    *unk = !*surf;
                    if *k == Kind::Fluid {
                        [low as u32, few as u32, *surf as u32]
                    } else {
                        [0; 3]
                    }
                })
                .reduce(|| [0; 3], |a, b| [a[0] + b[0], a[1] + b[1], a[2] + b[2]]);
        flags
    }

    /// Rows, diagonal, right-hand side and warm start at r*. A fluid row reads its gathered
    /// pairs where the density pass kept them at the same radius (`pairs`, w = (w/r²) r²: no
    /// square root, no candidate beyond re).
    #[allow(clippy::too_many_arguments)]
    fn assemble(
        &mut self,
        p: &Params,
        s: &State,
        nb: &Neighbours,
        n: &[f64],
        pairs: Option<&InRange>,
        dt: f64,
        k: f64,
    ) {
        let (re, per, alpha, gamma) = (
            p.re_lap,
            p.period_x,
            p.ppe.compressibility,
            p.ppe.relaxation,
        );
        let pairs = pairs.filter(|_| p.re_lap == p.re_pnd);
        // −δ Δt ⟨∇·u*⟩ = −δ Δt (d/n0) Σ (u_j − u_i)·r_ij w/r², at the gradient's radius.
        let d = p.dims as f64;
        let (re_g, div) = (p.re_grad, -p.ppe.divergence * dt * d / p.n0_grad);
        let three = s.three_d();
        let th = p.ppe.memory;
        let acc = [
            (1.0 - th) * (p.gravity[0] + p.body_force[0]),
            (1.0 - th) * (p.gravity[1] + p.body_force[1]),
        ];
        let unknown = &self.unknown;
        self.cg.number(s.len(), |i| unknown[i]);
        self.cg.assemble(k, |i, rw| {
            let (mut sum, mut neumann) = (0.0, 0.0);
            let mut pair = |j: usize, dx: f64, dy: f64, w: f64| {
                if s.kind[j].is_ghost() || (!unknown[j] && !s.surface[j]) {
                    // p_j = p_i + ρ (g + f)·r_ij: the wall's Neumann condition.
                    neumann += w * (acc[0] * dx + acc[1] * dy);
                    return;
                }
                sum += w;
                if unknown[j] {
                    rw.push(j, w);
                }
            };
            match pairs {
                Some(pairs) if s.kind[i] == Kind::Fluid && three => {
                    pairs.for_each3(s, i, per, |j, r, f| {
                        pair(j, r[0], r[1], f * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]))
                    });
                }
                Some(pairs) if s.kind[i] == Kind::Fluid => {
                    pairs.for_each(s, i, per, |j, dx, dy, f| {
                        pair(j, dx, dy, f * (dx * dx + dy * dy))
                    });
                }
                _ => for_each_within(Sse2, s, nb.of(i), i, re, per, |j, dx, dy, _, w| {
                    if w > 0.0 {
                        pair(j, dx, dy, w);
                    }
                }),
            }
            let mut bi = gamma * (n[i] - p.n0_pnd) / p.n0_pnd + k * p.rho * neumann;
            if div != 0.0 && three {
                let (ui, vi, wi) = (s.u[i], s.v[i], s.w[i]);
                let mut sum = 0.0;
                for_each_within3(Sse2, s, nb.of(i), i, re_g, per, |j, r, r2, w, _| {
                    let du = (s.u[j] - ui) * r[0] + (s.v[j] - vi) * r[1] + (s.w[j] - wi) * r[2];
                    sum += du * (w / r2);
                });
                bi += div * sum;
            } else if div != 0.0 {
                let (ui, vi) = (s.u[i], s.v[i]);
                let mut sum = 0.0;
                for_each_within(Sse2, s, nb.of(i), i, re_g, per, |j, dx, dy, r2, w| {
                    sum += ((s.u[j] - ui) * dx + (s.v[j] - vi) * dy) * (w / r2);
                });
                bi += div * sum;
            }
            (k * sum + alpha, bi, (1.0 - th) * s.p[i].max(0.0))
        });
    }

    /// Conjugate gradients from the warm start, two-level when `numerics.ppe.coarse` is set
    /// (aggregates of that many l0 square at the positions `s`); the pressure is left in `cg.x`.
    fn solve(&mut self, p: &Params, s: &State) -> Outcome {
        if p.ppe.coarse > 0.0 {
            let h = 1.0 / (p.ppe.coarse * p.l0);
            self.cg
                .coarsen(|i| ((s.x[i] * h).floor() as i32, (s.y[i] * h).floor() as i32));
        }
        self.cg.solve(p.ppe.tolerance, p.ppe.max_iterations)
    }
}

/// Number density, free surface and the PPE's pressure at the predicted positions into the state
/// (`n` is scratch; with `pairs` the density pass keeps the gradient's pairs), then the ghosts'
/// pressure. A solve that stops at its iteration cap short of the tolerance stops the run.
pub fn density_and_pressure(
    p: &Params,
    st: &mut State,
    nb: &Neighbours,
    n: &mut [f64],
    pairs: Option<&mut InRange>,
    scratch: &mut PpeScratch,
    dt: f64,
) -> Result<PpeStats, BlowUp> {
    let mut pairs = pairs;
    number_density(p, st, nb, n, pairs.as_deref_mut())?;
    let pairs = pairs.as_deref();
    scratch.resize(st.len());
    let th = p.ppe.memory;
    if th > 0.0 {
        scratch.q.clear();
        scratch.q.extend_from_slice(&st.p);
    }
    let [low_density, few_neighbours, surface] = scratch.classify(p, st, nb, n, pairs);
    let k = dt * dt * 2.0 * p.dims as f64 / (p.rho * p.lambda * p.n0_lap);
    scratch.assemble(p, st, nb, n, pairs, dt, k);
    let Outcome {
        iterations,
        relative_residual,
        converged,
    } = scratch.solve(p, st);
    let stats = PpeStats {
        iterations,
        relative_residual,
        converged,
        unknowns: scratch.cg.len() as u32,
        low_density,
        few_neighbours,
        surface,
    };
    if !converged {
        return Err(BlowUp::at(
            st,
            format!(
                "the pressure Poisson equation's conjugate gradient stopped at its cap of {} \
                 iterations with a relative residual of {relative_residual:.3e}, above \
                 numerics.ppe.tolerance = {:.1e} (dt = {dt:.3e} s, {} unknowns); try a larger \
                 numerics.ppe.max_iterations, a larger numerics.ppe.compressibility, a smaller \
                 numerics.cfl or numerics.dt_max, or numerics.pressure=weakly_compressible",
                p.ppe.max_iterations, p.ppe.tolerance, stats.unknowns
            ),
        ));
    }
    let (cg, old) = (&scratch.cg, &scratch.q);
    st.p.par_iter_mut()
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, pr)| {
            if n[i] >= 0.0 {
                let v = match cg.solution(i) {
                    Some(q) if th > 0.0 => q + th * old[i],
                    Some(v) => v,
                    None => 0.0,
                };
                *pr = if p.clip { v.max(0.0) } else { v };
            }
        });
    super::extrapolate_to_ghosts(p, st, nb);
    if th > 0.0 {
        // q = p^{k+1} − θ p^k in place of p^k (ghosts included).
        scratch
            .q
            .par_iter_mut()
            .zip(st.p.par_iter())
            .with_min_len(MIN_LEN)
            .for_each(|(q, pr)| *q = pr - th * *q);
    }
    Ok(stats)
}
