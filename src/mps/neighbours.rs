//! Cell-list neighbour search with a Verlet skin. Particles are sorted by cell at every rebuild;
//! each computing particle (fluid, and wall rows with fluid in reach) gets the list of every
//! particle within `reach` = largest radius + skin. Boundary particles with no fluid in reach are
//! marked inactive and do no work.

use crate::state::{Kind, State};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// Minimum-image displacement along a periodic x (no-op when `period` is None).
#[inline(always)]
pub fn wrap_dx(dx: f64, period: Option<f64>) -> f64 {
    match period {
        Some(p) => {
            if dx > 0.5 * p {
                dx - p
            } else if dx < -0.5 * p {
                dx + p
            } else {
                dx
            }
        }
        None => dx,
    }
}

/// The neighbour cache. Rebuilt from `State::{x_ref, y_ref}` only, so it can be reproduced
/// exactly after a restart.
#[derive(Debug, Default, Clone)]
pub struct Neighbours {
    /// CSR offsets, one range per particle slot (empty for particles that compute nothing).
    pub start: Vec<u32>,
    /// Neighbour slots.
    pub list: Vec<u32>,
    /// Boundary particle within reach of fluid (fluid: always true).
    pub active: Vec<bool>,
    /// Slot of each particle id.
    pub slot_of_id: Vec<u32>,
    /// Slots of the particles that compute a neighbour sum (fluid and active wall rows).
    pub computing: Vec<u32>,
    /// Per slot, the end of its fluid neighbours: each list holds fluid neighbours first, then
    /// boundary ones (each part in cell order).
    pub fluid_end: Vec<u32>,
    /// Pairs listed for fluid particles.
    pub fluid_pairs: u64,
    /// Pairs listed for every computing particle (fluid and active wall rows).
    pub computing_pairs: u64,
    /// Fluid particles at the last rebuild.
    pub fluid_count: u64,
    /// Active ghosts (their pressure is extrapolated every step).
    pub active_ghosts: Vec<u32>,
    /// Rebuilds so far.
    pub rebuilds: u64,
    // Scratch reused across rebuilds.
    cell_start: Vec<u32>,
    counts: Vec<u32>,
    /// Where each slot's candidates start in its chunk's `found`.
    offsets: Vec<u32>,
    /// Per chunk of `LIST_CHUNK` slots: the candidates within reach of each of its computing
    /// slots, in visiting order, one after the other (the rebuild's single distance pass).
    found: Vec<Vec<u32>>,
}

/// Slots per task of the rebuild's distance pass.
const LIST_CHUNK: usize = 256;

struct Grid {
    x0: f64,
    y0: f64,
    hx: f64,
    hy: f64,
    ncx: usize,
    ncy: usize,
    periodic: bool,
    /// 3D: the cells across z (2D: one layer, z never read).
    z0: f64,
    ncz: usize,
}

impl Grid {
    fn new(s: &State, reach: f64, period: Option<f64>) -> Grid {
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for i in 0..s.len() {
            if s.kind[i].is_gone() {
                continue;
            }
            xmin = xmin.min(s.x[i]);
            xmax = xmax.max(s.x[i]);
            ymin = ymin.min(s.y[i]);
            ymax = ymax.max(s.y[i]);
        }
        if xmin > xmax {
            (xmin, xmax, ymin, ymax) = (0.0, 0.0, 0.0, 0.0);
        }
        let (mut z0, mut ncz) = (0.0, 1);
        if s.three_d() {
            let (mut zmin, mut zmax) = (f64::MAX, f64::MIN);
            for i in (0..s.len()).filter(|&i| !s.kind[i].is_gone()) {
                zmin = zmin.min(s.z[i]);
                zmax = zmax.max(s.z[i]);
            }
            if zmin <= zmax {
                z0 = zmin;
                ncz = (((zmax - zmin) / reach).floor() as usize + 1).max(1);
            }
        }
        let ncy = (((ymax - ymin) / reach).floor() as usize + 1).max(1);
        match period {
            Some(p) => {
                let ncx = ((p / reach).floor() as usize).max(1);
                Grid {
                    x0: 0.0,
                    y0: ymin,
                    hx: p / ncx as f64,
                    hy: reach,
                    ncx,
                    ncy,
                    periodic: true,
                    z0,
                    ncz,
                }
            }
            None => {
                let ncx = (((xmax - xmin) / reach).floor() as usize + 1).max(1);
                Grid {
                    x0: xmin,
                    y0: ymin,
                    hx: reach,
                    hy: reach,
                    ncx,
                    ncy,
                    periodic: false,
                    z0,
                    ncz,
                }
            }
        }
    }

    #[inline]
    fn cell_xy(&self, x: f64, y: f64) -> (usize, usize) {
        let cx = ((x - self.x0) / self.hx).floor().max(0.0) as usize;
        let cy = ((y - self.y0) / self.hy).floor().max(0.0) as usize;
        (cx.min(self.ncx - 1), cy.min(self.ncy - 1))
    }

    /// The layer across z of slot i (0 in 2D; 3D cells are cubes of side `hy`).
    #[inline]
    fn layer(&self, s: &State, i: usize) -> usize {
        if self.ncz == 1 {
            return 0;
        }
        let cz = ((s.z[i] - self.z0) / self.hy).floor().max(0.0) as usize;
        cz.min(self.ncz - 1)
    }

    /// The cell of slot i: (layer · ncy + row) · ncx + column.
    #[inline]
    fn cell(&self, s: &State, i: usize) -> usize {
        let (cx, cy) = self.cell_xy(s.x[i], s.y[i]);
        (self.layer(s, i) * self.ncy + cy) * self.ncx + cx
    }

    /// The distinct neighbouring cell columns of column `cx` (wrapping when periodic).
    fn columns(&self, cx: usize) -> ([usize; 3], usize) {
        let mut out = [0usize; 3];
        let mut k = 0;
        for d in [-1i64, 0, 1] {
            let c = cx as i64 + d;
            let c = if self.periodic {
                c.rem_euclid(self.ncx as i64)
            } else if c < 0 || c >= self.ncx as i64 {
                continue;
            } else {
                c
            } as usize;
            if !out[..k].contains(&c) {
                out[k] = c;
                k += 1;
            }
        }
        (out, k)
    }
}

/// Append to `out` every particle j within `reach` (r² < `r2`) of slot i, i excluded, in a fixed
/// order (cells row by row, slots within a cell), and return how many. The cells' slot ranges
/// are visited in that order, those that follow on from each other in slot order (the columns of
/// one row, off a periodic seam) as one run. Branch-free: each candidate is written and the cursor
/// moves past those within reach (about a third of them), so no branch is mispredicted.
#[inline(always)]
fn gather(
    gr: &Grid,
    cs: &[u32],
    st: &State,
    period: Option<f64>,
    r2: f64,
    i: usize,
    out: &mut Vec<u32>,
) -> usize {
    let n = st.x.len();
    let (xs, ys) = (&st.x[..n], &st.y[..n]);
    let (xi, yi) = (xs[i], ys[i]);
    let (cx, cy) = gr.cell_xy(xi, yi);
    let cz = gr.layer(st, i);
    let (cols, nc) = gr.columns(cx);
    let (y_lo, y_hi) = (cy.saturating_sub(1), (cy + 1).min(gr.ncy - 1));
    let (z_lo, z_hi) = (cz.saturating_sub(1), (cz + 1).min(gr.ncz - 1));
    // The slot ranges of the cells in visiting order, adjacent ones merged.
    let mut runs = [(0usize, 0usize); 27];
    let (mut nr, mut total) = (0, 0);
    for zz in z_lo..=z_hi {
        for yy in y_lo..=y_hi {
            for &xx in &cols[..nc] {
                let c = (zz * gr.ncy + yy) * gr.ncx + xx;
                let (a, b) = (cs[c] as usize, cs[c + 1] as usize);
                total += b - a;
                if nr > 0 && runs[nr - 1].1 == a {
                    runs[nr - 1].1 = b;
                } else {
                    runs[nr] = (a, b);
                    nr += 1;
                }
            }
        }
    }
    let k0 = out.len();
    out.resize(k0 + total, 0);
    let room = &mut out[k0..];
    let mut m = 0;
    if st.three_d() {
        let zs = &st.z[..n];
        let zi = zs[i];
        for &(a, b) in &runs[..nr] {
            for j in a..b {
                let dx = wrap_dx(xs[j] - xi, period);
                let (dy, dz) = (ys[j] - yi, zs[j] - zi);
                room[m] = j as u32;
                m += ((dx * dx + dy * dy + dz * dz < r2) & (j != i)) as usize;
            }
        }
        out.truncate(k0 + m);
        return m;
    }
    for &(a, b) in &runs[..nr] {
        for (j, (&xj, &yj)) in xs[a..b].iter().zip(&ys[a..b]).enumerate() {
            let j = a + j;
            let dx = wrap_dx(xj - xi, period);
            let dy = yj - yi;
            room[m] = j as u32;
            m += ((dx * dx + dy * dy < r2) & (j != i)) as usize;
        }
    }
    out.truncate(k0 + m);
    m
}

/// What the rebuild's distance pass reads: the grid, its cells' slot ranges, the particles and
/// the reach.
struct Search<'a> {
    grid: &'a Grid,
    cell_start: &'a [u32],
    st: &'a State,
    period: Option<f64>,
    r2: f64,
}

impl Search<'_> {
    /// One distance pass over the slots with `slots(i)`, each chunk of `LIST_CHUNK` slots
    /// gathering into its own buffer of `found` (`offsets[i]` where slot i's candidates start,
    /// `counts[i]` how many); with `mark`, every boundary particle a list holds is marked.
    fn pass(
        &self,
        slots: &(dyn Fn(usize) -> bool + Sync),
        counts: &mut [u32],
        offsets: &mut [u32],
        found: &mut [Vec<u32>],
        mark: Option<&[AtomicBool]>,
    ) {
        let (gr, cs, st, period, r2) = (self.grid, self.cell_start, self.st, self.period, self.r2);
        counts
            .par_chunks_mut(LIST_CHUNK)
            .zip(offsets.par_chunks_mut(LIST_CHUNK))
            .zip(found.par_iter_mut())
            .enumerate()
            .for_each(|(c, ((counts, offsets), found))| {
                for (o, (count, off)) in counts.iter_mut().zip(offsets.iter_mut()).enumerate() {
                    let i = c * LIST_CHUNK + o;
                    if !slots(i) {
                        continue;
                    }
                    *off = found.len() as u32;
                    *count = gather(gr, cs, st, period, r2, i, found) as u32;
                    if let Some(hit) = mark {
                        for &j in &found[*off as usize..] {
                            if st.kind[j as usize] != Kind::Fluid {
                                hit[j as usize].store(true, Ordering::Relaxed);
                            }
                        }
                    }
                }
            });
    }
}

impl Neighbours {
    /// Stable counting sort of the particles of `s` by cell of `grid` (particles out of the scene
    /// last); sets `cell_start`. Returns whether any moved, and the permutation (new slot i holds
    /// old slot `perm[i]`).
    fn sort_by_cell(&mut self, s: &mut State, grid: &Grid) -> (bool, Vec<u32>) {
        let ncell = grid.ncx * grid.ncy * grid.ncz;
        let key: Vec<u32> = (0..s.len())
            .map(|i| {
                if s.kind[i].is_gone() {
                    ncell as u32
                } else {
                    grid.cell(s, i) as u32
                }
            })
            .collect();
        self.cell_start.clear();
        self.cell_start.resize(ncell + 2, 0);
        for &k in &key {
            self.cell_start[k as usize + 1] += 1;
        }
        for c in 0..=ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        let mut fill = self.cell_start.clone();
        let mut perm = vec![0u32; s.len()];
        for (i, &k) in key.iter().enumerate() {
            perm[fill[k as usize] as usize] = i as u32;
            fill[k as usize] += 1;
        }
        let moved = perm.iter().enumerate().any(|(i, &p)| p as usize != i);
        if moved {
            s.permute(&perm);
        }
        (moved, perm)
    }

    /// Sort the particles of `s` by cell, set the reference positions, and rebuild the lists.
    /// Returns the permutation applied (new slot i holds old slot `perm[i]`), if any.
    pub fn rebuild(&mut self, s: &mut State, reach: f64, period: Option<f64>) -> Option<Vec<u32>> {
        let grid = Grid::new(s, reach, period);
        let (moved, perm) = self.sort_by_cell(s, &grid);
        s.x_ref.copy_from_slice(&s.x);
        s.y_ref.copy_from_slice(&s.y);
        s.z_ref.copy_from_slice(&s.z);
        self.slot_of_id.resize(s.len(), 0);
        for (slot, &id) in s.id.iter().enumerate() {
            self.slot_of_id[id as usize] = slot as u32;
        }
        let st = &*s;
        let active = self.search(st, &grid, reach, period);
        self.copy_lists(st);
        self.summarise(st, active);
        self.rebuilds += 1;
        moved.then_some(perm)
    }

    /// The distance passes: the candidates within reach of each computing slot, into its chunk's
    /// `found` buffer (`counts`, `offsets`). Fluid slots go first: a boundary particle is active
    /// when it is within reach of a fluid particle, i.e. (the distance test being symmetric, bit
    /// for bit) when some fluid list holds it. Returns the active set.
    fn search(&mut self, st: &State, grid: &Grid, reach: f64, period: Option<f64>) -> Vec<bool> {
        let search = Search {
            grid,
            cell_start: &self.cell_start,
            st,
            period,
            r2: reach * reach,
        };
        let n = st.len();
        let nchunks = n.div_ceil(LIST_CHUNK);
        self.found.resize_with(nchunks, Vec::new);
        self.counts.clear();
        self.counts.resize(n, 0);
        self.offsets.clear();
        self.offsets.resize(n, 0);
        let hit: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
        for f in self.found.iter_mut() {
            f.clear();
        }
        let fluid = |i: usize| st.kind[i] == Kind::Fluid;
        search.pass(
            &fluid,
            &mut self.counts,
            &mut self.offsets,
            &mut self.found,
            Some(&hit),
        );
        let mut active: Vec<bool> = (hit.into_iter().enumerate())
            .map(|(i, h)| h.into_inner() || fluid(i))
            .collect();
        // A ghost's pressure comes from its mirror, which must then be computed too.
        for i in 0..n {
            if active[i] && st.kind[i].is_ghost() {
                active[self.slot_of_id[st.mirror[i] as usize] as usize] = true;
            }
        }
        let walls = |i: usize| active[i] && st.kind[i].is_wall_row();
        search.pass(
            &walls,
            &mut self.counts,
            &mut self.offsets,
            &mut self.found,
            None,
        );
        active
    }

    /// The lists copied out of the chunks' `found` buffers into `start`/`list`, each with its
    /// fluid neighbours first.
    fn copy_lists(&mut self, st: &State) {
        let n = st.len();
        self.start.clear();
        self.start.push(0);
        let mut acc = 0u32;
        for &c in &self.counts {
            acc += c;
            self.start.push(acc);
        }
        self.list.clear();
        self.list.resize(acc as usize, 0);
        let mut parts: Vec<&mut [u32]> = Vec::with_capacity(self.found.len());
        let mut rest = self.list.as_mut_slice();
        for f in &self.found {
            let (a, b) = rest.split_at_mut(f.len());
            parts.push(a);
            rest = b;
        }
        let (counts, offsets) = (&self.counts, &self.offsets);
        parts
            .into_par_iter()
            .zip(self.found.par_iter())
            .enumerate()
            .for_each(|(c, (part, found))| {
                let slots = c * LIST_CHUNK..((c + 1) * LIST_CHUNK).min(n);
                let mut at = 0;
                for i in slots {
                    let (k, off) = (counts[i] as usize, offsets[i] as usize);
                    // Fluid neighbours first, so the viscous pass runs branch-free over them:
                    // fluid ones fill the list from the front, boundary ones from the back, and
                    // the back is turned round (both parts in visiting order).
                    let out = &mut part[at..at + k];
                    let (mut front, mut back) = (0, k);
                    for &j in &found[off..off + k] {
                        if st.kind[j as usize] == Kind::Fluid {
                            out[front] = j;
                            front += 1;
                        } else {
                            back -= 1;
                            out[back] = j;
                        }
                    }
                    out[back..].reverse();
                    at += k;
                }
            });
    }

    /// What the passes read of the lists: where each one's fluid part ends, the pair and
    /// particle counts, the active ghosts, the computing slots and the active set.
    fn summarise(&mut self, st: &State, mut active: Vec<bool>) {
        self.fluid_end.clear();
        self.fluid_end.extend((0..st.len()).map(|i| {
            let a = self.start[i] as usize;
            let b = self.start[i + 1] as usize;
            let nf = self.list[a..b]
                .iter()
                .take_while(|&&j| st.kind[j as usize] == Kind::Fluid)
                .count();
            (a + nf) as u32
        }));
        self.fluid_pairs = (0..st.len())
            .filter(|&i| st.kind[i] == Kind::Fluid)
            .map(|i| (self.start[i + 1] - self.start[i]) as u64)
            .sum();
        self.computing_pairs = self.list.len() as u64;
        self.fluid_count = st.kind.iter().filter(|&&k| k == Kind::Fluid).count() as u64;
        self.active_ghosts = (0..st.len() as u32)
            .filter(|&i| st.kind[i as usize].is_ghost() && active[i as usize])
            .collect();
        let fluid = |i: usize| st.kind[i] == Kind::Fluid;
        let computes = |i: usize| active[i] && (fluid(i) || st.kind[i].is_wall_row());
        self.computing = (0..st.len() as u32)
            .filter(|&i| computes(i as usize))
            .collect();
        std::mem::swap(&mut self.active, &mut active);
    }

    /// Neighbour slots of slot `i`.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.list[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// Fluid neighbours of slot `i`, then its boundary neighbours.
    #[inline(always)]
    pub fn split(&self, i: usize) -> (&[u32], &[u32]) {
        let (a, m, b) = (
            self.start[i] as usize,
            self.fluid_end[i] as usize,
            self.start[i + 1] as usize,
        );
        (&self.list[a..m], &self.list[m..b])
    }

    /// Total stored pairs.
    pub fn pairs(&self) -> usize {
        self.list.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleSet;

    /// A scattered fluid block over a bed of wall rows (each with a ghost below), with walls far
    /// from the fluid too, open or periodic along x.
    fn scene(period: Option<f64>) -> State {
        let mut set = ParticleSet::default();
        let h = 0.01;
        // A deterministic scatter of fluid particles (no two in the same place).
        for k in 0..900u32 {
            let a = (k.wrapping_mul(2654435761) % 10007) as f64 / 10007.0;
            let b = (k.wrapping_mul(40503) % 9973) as f64 / 9973.0;
            set.fluid(0.02 + 0.46 * a, 0.005 + 0.25 * b);
        }
        for c in 0..100 {
            let x = c as f64 * h;
            let w = set.push(x, -0.5 * h, (0.0, 0.0), Kind::Wall, (0.0, 1.0), 0.0, 0);
            set.push(x, -1.5 * h, (0.0, 0.0), Kind::Ghost, (0.0, 1.0), h, w);
            // A wall far above the fluid: never within reach of it.
            set.push(x, 0.6, (0.0, 0.0), Kind::Wall, (0.0, -1.0), 0.0, 0);
        }
        let n = set.x.len();
        let mut s = set.into_state(vec![0.0; n], 1.0);
        if let Some(p) = period {
            for x in s.x.iter_mut() {
                *x = x.rem_euclid(p);
            }
        }
        s
    }

    /// Every computing particle lists exactly the particles within reach (fluid ones first), a
    /// boundary particle is active exactly when a fluid particle is within reach of it (or it
    /// mirrors an active ghost), and far walls compute nothing: all against brute force.
    #[test]
    fn lists_and_active_set_match_brute_force() {
        let reach = 0.035;
        for period in [None, Some(1.0)] {
            let mut s = scene(period);
            let mut nb = Neighbours::default();
            nb.rebuild(&mut s, reach, period);
            let n = s.len();
            let near = |i: usize, j: usize| {
                let dx = wrap_dx(s.x[j] - s.x[i], period);
                let dy = s.y[j] - s.y[i];
                i != j && dx * dx + dy * dy < reach * reach
            };
            let mut active: Vec<bool> = (0..n)
                .map(|i| {
                    s.kind[i] == Kind::Fluid
                        || (0..n).any(|j| s.kind[j] == Kind::Fluid && near(i, j))
                })
                .collect();
            for i in 0..n {
                if active[i] && s.kind[i].is_ghost() {
                    active[nb.slot_of_id[s.mirror[i] as usize] as usize] = true;
                }
            }
            assert_eq!(nb.active, active, "period {period:?}");
            assert!(
                active.iter().any(|a| !a),
                "some walls are far from the fluid"
            );
            for (i, &a) in active.iter().enumerate() {
                let computes = a && (s.kind[i] == Kind::Fluid || s.kind[i].is_wall_row());
                let mut want: Vec<u32> = if computes {
                    (0..n).filter(|&j| near(i, j)).map(|j| j as u32).collect()
                } else {
                    vec![]
                };
                let mut got = nb.of(i).to_vec();
                let (fl, bd) = nb.split(i);
                assert!(fl.iter().all(|&j| s.kind[j as usize] == Kind::Fluid));
                assert!(bd.iter().all(|&j| s.kind[j as usize] != Kind::Fluid));
                want.sort_unstable();
                got.sort_unstable();
                assert_eq!(got, want, "slot {i}, period {period:?}");
            }
        }
    }
}
