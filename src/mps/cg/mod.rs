//! The preconditioned conjugate gradient shared by the implicit viscosity (2-vectors with 2×2
//! block-Jacobi) and the semi-implicit pressure (scalars with Jacobi). Both systems read
//!
//!   A x = D x − k W x,
//!
//! D the diagonal blocks, W the symmetric pair weights w_ij between unknowns (a scalar, the same
//! for both components of a 2-vector) and k the scheme's factor; in 3D W may also hold mirror
//! pairs w*_ij R (R the reflection across a free-slip plane, [`Rows::image`]). The caller numbers the unknowns
//! ([`Cg::number`]: only the slots that take part, in slot order, so walls, ghosts and surface
//! particles cost nothing in the iterations) and assembles each row's weights, diagonal block,
//! right-hand side and warm start ([`Cg::assemble`]). Vectors and rows are indexed by unknown,
//! not by slot.
//!
//! Unknowns are cut into fixed chunks of [`CHUNK`]; each pass runs chunk by chunk in parallel and
//! the chunks' partial dot products are added in chunk order, so the result does not depend on
//! the thread count.
//!
//! [`Cg::coarsen`] adds a coarse level to the preconditioner (aggregates of the unknowns,
//! `mps::coarse`): M⁻¹ = D⁻¹ + Z E⁻¹ Zᵀ. The pressure uses it (its iterations grew as 1/l0 with
//! Jacobi alone); the implicit viscosity does not. Measured with the semi-implicit scheme, its
//! iterations per step fell 26 -> 14 at l0 = 0.005 m (the solve about 4 % faster) and
//! 40.9 -> 15.1 at 0.0025 m (the viscous phase 17 % faster), but the ten-case study at 0.01 m
//! took 105.0 s against 94.2 s: it pays only where ν Δt/l0² is large (about 60 at 0.0025 m,
//! 8 at 0.01 m), and a rule on that number is not built.

mod rows;
mod unknown;

pub use rows::Rows;
pub use unknown::Unknown;

use super::coarse::Coarse;
use rayon::prelude::*;

/// Slots per chunk.
pub const CHUNK: usize = 1024;

/// Fewest chunks a rayon task takes in the solver's passes: a system of a few thousand particles
/// runs each pass on one thread, where waking a second one would cost more than it saves (the
/// chunks' sums are added in chunk order either way, so the results do not change).
pub const MIN_CHUNKS: usize = 4;

/// A slot that is not an unknown, in `Cg::index`.
const NONE: u32 = u32::MAX;

/// The chunks' partial sums, added in chunk order.
fn total(part: &[[f64; 2]]) -> [f64; 2] {
    part.iter()
        .fold([0.0; 2], |a, p| [a[0] + p[0], a[1] + p[1]])
}

/// y = A x = D x − k W x, chunk by chunk; returns x·y.
fn product<T: Unknown>(
    rows: &[Rows],
    k: f64,
    d: &[T::Diag],
    x: &[T],
    y: &mut [T],
    part: &mut [[f64; 2]],
) -> f64 {
    y.par_chunks_mut(CHUNK)
        .zip(rows.par_iter().zip(part.par_iter_mut()))
        .enumerate()
        .with_min_len(MIN_CHUNKS)
        .for_each(|(c, (ys, (rw, pt)))| {
            let mut acc = 0.0;
            if rw.images.is_empty() {
                for (o, yi) in ys.iter_mut().enumerate() {
                    let i = c * CHUNK + o;
                    *yi = T::mul(&d[i], x[i]);
                    yi.add_scaled(-k, rw.sum(o, x));
                    acc += x[i].dot(*yi);
                }
            } else {
                for (o, yi) in ys.iter_mut().enumerate() {
                    let i = c * CHUNK + o;
                    *yi = T::mul(&d[i], x[i]);
                    yi.add_scaled(-k, rw.sum(o, x));
                }
                for &(o, j, w) in &rw.images {
                    ys[o as usize].add_scaled(-k * w, x[j as usize].reflected());
                }
                for (o, yi) in ys.iter().enumerate() {
                    acc += x[c * CHUNK + o].dot(*yi);
                }
            }
            *pt = [acc, 0.0];
        });
    total(part)[0]
}

/// What one solve did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outcome {
    /// Iterations.
    pub iterations: u32,
    /// Final residual relative to the right-hand side.
    pub relative_residual: f64,
    /// Whether the residual reached the tolerance.
    pub converged: bool,
}

/// The vectors of a solve, reused from step to step. The caller numbers the unknowns and fills
/// `b`, `d` and the warm start `x` (one entry per unknown) through [`Cg::assemble`] before
/// [`Cg::solve`]; the solution is left in `x`, read by slot with [`Cg::solution`].
#[derive(Debug, Default, Clone)]
pub struct Cg<T: Unknown> {
    /// Slot of each unknown, in slot order.
    slots: Vec<u32>,
    /// Unknown of each slot ([`NONE`] for the others).
    index: Vec<u32>,
    /// The pair weights W, one set of rows per chunk, and their factor k.
    rows: Vec<Rows>,
    k: f64,
    /// Right-hand side.
    b: Vec<T>,
    /// Diagonal blocks.
    d: Vec<T::Diag>,
    /// Inverted diagonal blocks (the preconditioner).
    dinv: Vec<T::Diag>,
    /// Warm start, then the solution.
    x: Vec<T>,
    r: Vec<T>,
    z: Vec<T>,
    q: Vec<T>,
    aq: Vec<T>,
    part: Vec<[f64; 2]>,
    /// The coarse level, when [`Cg::coarsen`] set it up for the current system.
    coarse: Coarse,
}

impl<T: Unknown> Cg<T> {
    /// Number the unknowns among `n` slots (those for which `is_unknown` holds, in slot order)
    /// and make room for them.
    pub fn number(&mut self, n: usize, is_unknown: impl Fn(usize) -> bool) {
        self.slots.clear();
        self.index.clear();
        self.index.resize(n, NONE);
        for (i, c) in self.index.iter_mut().enumerate() {
            if is_unknown(i) {
                *c = self.slots.len() as u32;
                self.slots.push(i as u32);
            }
        }
        let m = self.slots.len();
        for v in [
            &mut self.b,
            &mut self.x,
            &mut self.r,
            &mut self.z,
            &mut self.q,
            &mut self.aq,
        ] {
            v.resize(m, T::default());
        }
        // Every unknown's block is set by `assemble`.
        self.d.resize(m, T::Diag::default());
        self.dinv.resize(m, T::Diag::default());
        self.part.resize(m.div_ceil(CHUNK), [0.0; 2]);
        self.rows.resize_with(m.div_ceil(CHUNK), Rows::default);
    }

    /// Unknowns.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The solution at slot `i` (`None`: not an unknown).
    #[inline(always)]
    pub fn solution(&self, i: usize) -> Option<T> {
        match self.index[i] {
            NONE => None,
            c => Some(self.x[c as usize]),
        }
    }

    /// The system A = D − k W: `row(i, rows)` pushes slot i's pair weights w_ij (slots of
    /// unknowns) and returns (D_i, b_i, the warm start x_i).
    pub fn assemble(
        &mut self,
        k: f64,
        row: impl Fn(usize, &mut Rows) -> (T::Diag, T, T) + Sync + Send,
    ) {
        self.k = k;
        self.coarse.clear();
        let (slots, index) = (&self.slots, &self.index);
        self.rows
            .par_iter_mut()
            .zip(
                self.d
                    .par_chunks_mut(CHUNK)
                    .zip(self.dinv.par_chunks_mut(CHUNK)),
            )
            .zip(
                self.b
                    .par_chunks_mut(CHUNK)
                    .zip(self.x.par_chunks_mut(CHUNK)),
            )
            .enumerate()
            .with_min_len(MIN_CHUNKS)
            .for_each(|(c, ((rw, (ds, dis)), (bs, xs)))| {
                rw.ptr.clear();
                rw.cols.clear();
                rw.vals.clear();
                rw.images.clear();
                rw.ptr.push(0);
                for (o, (((di, dii), bi), xi)) in ds
                    .iter_mut()
                    .zip(dis.iter_mut())
                    .zip(bs.iter_mut())
                    .zip(xs.iter_mut())
                    .enumerate()
                {
                    let (start, images) = (rw.cols.len(), rw.images.len());
                    (*di, *bi, *xi) = row(slots[c * CHUNK + o] as usize, rw);
                    *dii = T::invert(di);
                    for j in &mut rw.cols[start..] {
                        *j = index[*j as usize];
                        debug_assert!(*j != NONE, "a row's column is not an unknown");
                    }
                    for (_, j, _) in &mut rw.images[images..] {
                        *j = index[*j as usize];
                        debug_assert!(*j != NONE, "a mirror pair's column is not an unknown");
                    }
                    rw.ptr.push(rw.cols.len() as u32);
                }
            });
    }

    /// After [`Cg::assemble`], a coarse level over aggregates of the unknowns: `cell(slot)` is
    /// the aggregate's cell (cx, cy); a block unknown gets one coarse matrix per component (its
    /// diagonal entry, the shared weights). Left off (Jacobi alone) when the coarse matrix is too
    /// wide or too costly to factor or cannot be factored (`mps::coarse`). Returns the
    /// aggregates (0: off).
    pub fn coarsen(&mut self, cell: impl Fn(usize) -> (i32, i32)) -> usize {
        let slots = &self.slots;
        self.coarse
            .aggregate(slots.len(), |i| cell(slots[i] as usize));
        let (rows, d) = (&self.rows, &self.d);
        self.coarse.factor(
            T::LANES,
            self.k,
            |i, l| T::diag_lane(&d[i], l),
            |i| rows[i / CHUNK].row(i % CHUNK),
        );
        if self.coarse.active() {
            self.coarse.len()
        } else {
            0
        }
    }

    /// With the coarse level on: z += Z E⁻¹ Zᵀ r (the Jacobi step is already in z); returns the
    /// new r·z (summed in unknown order).
    fn coarse_correction(&mut self) -> Option<f64> {
        if !self.coarse.active() {
            return None;
        }
        let (r, z) = (&self.r, &mut self.z);
        for l in 0..T::LANES {
            self.coarse
                .correct(l, |i| r[i].lane(l), |i, v| z[i].add_lane(l, v));
        }
        Some(r.iter().zip(z.iter()).map(|(r, z)| r.dot(*z)).sum())
    }

    /// Solve A x = b from the warm start to ‖r‖ ≤ `tolerance` ‖b‖ or `max_iterations`. A zero
    /// right-hand side gives x = 0.
    pub fn solve(&mut self, tolerance: f64, max_iterations: u32) -> Outcome {
        product(
            &self.rows,
            self.k,
            &self.d,
            &self.x,
            &mut self.aq,
            &mut self.part,
        );
        let (mut rz, rr, bb) = self.start();
        if bb == 0.0 {
            self.x.iter_mut().for_each(|x| *x = T::default());
            return Outcome {
                iterations: 0,
                relative_residual: 0.0,
                converged: true,
            };
        }
        let tol = tolerance * bb.sqrt();
        let mut rnorm = rr.sqrt();
        let mut iterations = 0;
        while rnorm > tol && iterations < max_iterations {
            let qaq = product(
                &self.rows,
                self.k,
                &self.d,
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
                        *q = T::plus_scaled(*z, beta, *q);
                    }
                });
            rnorm = rr.sqrt();
            iterations += 1;
        }
        Outcome {
            iterations,
            relative_residual: rnorm / bb.sqrt(),
            converged: rnorm <= tol,
        }
    }

    /// r = b − A x (A x in `aq`), z = M⁻¹ r, q = z; returns (r·z, r·r, b·b).
    fn start(&mut self) -> (f64, f64, f64) {
        self.r
            .par_chunks_mut(CHUNK)
            .zip(
                self.z
                    .par_chunks_mut(CHUNK)
                    .zip(self.q.par_chunks_mut(CHUNK)),
            )
            .zip(self.b.par_chunks(CHUNK).zip(self.aq.par_chunks(CHUNK)))
            .zip(self.dinv.par_chunks(CHUNK).zip(self.part.par_iter_mut()))
            .with_min_len(MIN_CHUNKS)
            .for_each(|(((rs, (zs, qs)), (bs, ays)), (ds, pt))| {
                let mut acc = [0.0; 2];
                for o in 0..rs.len() {
                    rs[o] = bs[o].sub(ays[o]);
                    zs[o] = T::mul(&ds[o], rs[o]);
                    qs[o] = zs[o];
                    acc[0] += rs[o].dot(zs[o]);
                    acc[1] += rs[o].dot(rs[o]);
                }
                *pt = acc;
            });
        let [mut rz, rr] = total(&self.part);
        if let Some(v) = self.coarse_correction() {
            rz = v;
            self.q.copy_from_slice(&self.z);
        }
        self.part
            .par_iter_mut()
            .zip(self.b.par_chunks(CHUNK))
            .with_min_len(MIN_CHUNKS)
            .for_each(|(pt, bs)| *pt = [bs.iter().map(|&v| v.dot(v)).sum(), 0.0]);
        let bb = total(&self.part)[0];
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
            .zip(self.dinv.par_chunks(CHUNK).zip(self.part.par_iter_mut()))
            .with_min_len(MIN_CHUNKS)
            .for_each(|(((xs, (rs, zs)), (qs, ays)), (ds, pt))| {
                let mut acc = [0.0; 2];
                for o in 0..xs.len() {
                    xs[o].add_scaled(alpha, qs[o]);
                    rs[o].sub_scaled(alpha, ays[o]);
                    zs[o] = T::mul(&ds[o], rs[o]);
                    acc[0] += rs[o].dot(zs[o]);
                    acc[1] += rs[o].dot(rs[o]);
                }
                *pt = acc;
            });
        let [rz, rr] = total(&self.part);
        (self.coarse_correction().unwrap_or(rz), rr)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 5-point Laplacian of a 60 × 20 grid (Dirichlet outside), A = 4 I − W, against a
    /// known solution: Jacobi and two-level conjugate gradients both reach it, the two-level one
    /// in far fewer iterations (the grid is wider than the aggregates, so the smooth error that
    /// Jacobi damps slowly is what the coarse level removes).
    #[test]
    fn two_level_solves_the_grid_laplacian_in_fewer_iterations() {
        let (nx, ny) = (60usize, 20usize);
        let id = |x: usize, y: usize| x * ny + y;
        let exact: Vec<f64> = (0..nx * ny)
            .map(|i| ((i / ny) as f64 * 0.1).sin() + ((i % ny) as f64 * 0.3).cos())
            .collect();
        let neighbours = |i: usize| {
            let (x, y) = (i / ny, i % ny);
            let mut v = Vec::new();
            if x > 0 {
                v.push(id(x - 1, y));
            }
            if x + 1 < nx {
                v.push(id(x + 1, y));
            }
            if y > 0 {
                v.push(id(x, y - 1));
            }
            if y + 1 < ny {
                v.push(id(x, y + 1));
            }
            v
        };
        let solve = |two_level: bool| {
            let mut cg = Cg::<f64>::default();
            cg.number(nx * ny, |_| true);
            cg.assemble(1.0, |i, rw| {
                let nbs = neighbours(i);
                let b = 4.0 * exact[i] - nbs.iter().map(|&j| exact[j]).sum::<f64>();
                for j in nbs {
                    rw.push(j, 1.0);
                }
                (4.0, b, 0.0)
            });
            if two_level {
                assert!(cg.coarsen(|i| ((i / ny / 4) as i32, (i % ny / 4) as i32)) > 0);
            }
            let out = cg.solve(1e-10, 10_000);
            let err = (0..nx * ny)
                .map(|i| (cg.solution(i).unwrap() - exact[i]).abs())
                .fold(0.0, f64::max);
            (out, err)
        };
        let (jacobi, e1) = solve(false);
        let (two, e2) = solve(true);
        // The same system for a 2-vector unknown (blocks 4 I, the second component twice the
        // first): both lanes of the coarse level take the iterations of the scalar solve.
        let mut cg = Cg::<[f64; 2]>::default();
        cg.number(nx * ny, |_| true);
        cg.assemble(1.0, |i, rw| {
            let nbs = neighbours(i);
            let b = 4.0 * exact[i] - nbs.iter().map(|&j| exact[j]).sum::<f64>();
            for j in nbs {
                rw.push(j, 1.0);
            }
            ([4.0, 0.0, 4.0], [b, 2.0 * b], [0.0; 2])
        });
        assert!(cg.coarsen(|i| ((i / ny / 4) as i32, (i % ny / 4) as i32)) > 0);
        let block = cg.solve(1e-10, 10_000);
        let e3 = (0..nx * ny)
            .map(|i| {
                let [u, v] = cg.solution(i).unwrap();
                (u - exact[i]).abs().max((v - 2.0 * exact[i]).abs())
            })
            .fold(0.0, f64::max);
        assert!(block.converged && e3 < 2e-8, "block error {e3:e}");
        assert!(
            block.iterations.abs_diff(two.iterations) <= 1,
            "block {} iterations, scalar {}",
            block.iterations,
            two.iterations
        );
        eprintln!(
            "grid Laplacian: Jacobi {} iterations, two-level {}",
            jacobi.iterations, two.iterations
        );
        assert!(jacobi.converged && two.converged);
        assert!(e1 < 1e-8 && e2 < 1e-8, "errors {e1:e}, {e2:e}");
        assert!(
            2 * two.iterations < jacobi.iterations,
            "two-level {} iterations, Jacobi {}",
            two.iterations,
            jacobi.iterations
        );
    }
}
