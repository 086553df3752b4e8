//! Cell-list neighbour search with a Verlet skin. Particles are sorted by cell at every rebuild;
//! each computing particle (fluid, and wall rows with fluid in reach) gets the list of every
//! particle within `reach` = largest radius + skin. Boundary particles with no fluid in reach are
//! marked inactive and do no work.

use crate::state::{Kind, State};
use rayon::prelude::*;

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
}

struct Grid {
    x0: f64,
    y0: f64,
    hx: f64,
    hy: f64,
    ncx: usize,
    ncy: usize,
    periodic: bool,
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

/// Call `f(j)` for every particle j within `reach` (r² < `r2`) of slot i, i excluded, in a fixed
/// order (cells row by row, slots within a cell), until `f` returns false.
#[inline(always)]
fn visit(
    gr: &Grid,
    cs: &[u32],
    st: &State,
    period: Option<f64>,
    r2: f64,
    i: usize,
    mut f: impl FnMut(usize) -> bool,
) {
    let (cx, cy) = gr.cell_xy(st.x[i], st.y[i]);
    let (cols, nc) = gr.columns(cx);
    let (y_lo, y_hi) = (cy.saturating_sub(1), (cy + 1).min(gr.ncy - 1));
    for yy in y_lo..=y_hi {
        for &xx in &cols[..nc] {
            let c = yy * gr.ncx + xx;
            for j in cs[c] as usize..cs[c + 1] as usize {
                if j == i {
                    continue;
                }
                let dx = wrap_dx(st.x[j] - st.x[i], period);
                let dy = st.y[j] - st.y[i];
                if dx * dx + dy * dy < r2 && !f(j) {
                    return;
                }
            }
        }
    }
}

impl Neighbours {
    /// Stable counting sort of the particles of `s` by cell of `grid` (particles out of the scene
    /// last); sets `cell_start`. Returns whether any moved, and the permutation (new slot i holds
    /// old slot `perm[i]`).
    fn sort_by_cell(&mut self, s: &mut State, grid: &Grid) -> (bool, Vec<u32>) {
        let ncell = grid.ncx * grid.ncy;
        let key: Vec<u32> = (0..s.len())
            .map(|i| {
                if s.kind[i].is_gone() {
                    ncell as u32
                } else {
                    let (cx, cy) = grid.cell_xy(s.x[i], s.y[i]);
                    (cy * grid.ncx + cx) as u32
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
        self.slot_of_id.resize(s.len(), 0);
        for (slot, &id) in s.id.iter().enumerate() {
            self.slot_of_id[id as usize] = slot as u32;
        }

        let r2 = reach * reach;
        let cs = &self.cell_start;
        let gr = &grid;
        let st = &*s;
        // Boundary particles are active when any fluid particle is within reach.
        let mut active: Vec<bool> = (0..st.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|i| match st.kind[i] {
                Kind::Fluid => true,
                Kind::Removed | Kind::Outflow => false,
                _ => {
                    let mut hit = false;
                    visit(gr, cs, st, period, r2, i, |j| {
                        hit = st.kind[j] == Kind::Fluid;
                        !hit
                    });
                    hit
                }
            })
            .collect();
        // A ghost's pressure comes from its mirror, which must then be computed too.
        for i in 0..st.len() {
            if active[i] && st.kind[i].is_ghost() {
                active[self.slot_of_id[st.mirror[i] as usize] as usize] = true;
            }
        }
        let computes =
            |i: usize| active[i] && (st.kind[i] == Kind::Fluid || st.kind[i].is_wall_row());
        self.counts.clear();
        self.counts
            .par_extend((0..st.len()).into_par_iter().with_min_len(256).map(|i| {
                let mut c = 0u32;
                if computes(i) {
                    visit(gr, cs, st, period, r2, i, |_| {
                        c += 1;
                        true
                    });
                }
                c
            }));
        self.start.clear();
        self.start.push(0);
        let mut acc = 0u32;
        for &c in &self.counts {
            acc += c;
            self.start.push(acc);
        }
        self.list.clear();
        self.list.resize(acc as usize, 0);
        let mut slices: Vec<&mut [u32]> = Vec::with_capacity(st.len());
        let mut rest = self.list.as_mut_slice();
        for &c in &self.counts {
            let (a, b) = rest.split_at_mut(c as usize);
            slices.push(a);
            rest = b;
        }
        slices
            .into_par_iter()
            .with_min_len(256)
            .enumerate()
            .for_each(|(i, out)| {
                if out.is_empty() {
                    return;
                }
                // Fluid neighbours first, so the viscous pass runs branch-free over them: fluid
                // ones fill the list from the front, boundary ones from the back, and the back
                // is turned round (both parts in visiting order, no allocation).
                let (mut front, mut back) = (0, out.len());
                visit(gr, cs, st, period, r2, i, |j| {
                    if st.kind[j] == Kind::Fluid {
                        out[front] = j as u32;
                        front += 1;
                    } else {
                        back -= 1;
                        out[back] = j as u32;
                    }
                    true
                });
                out[back..].reverse();
            });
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
        self.computing = (0..st.len() as u32)
            .filter(|&i| computes(i as usize))
            .collect();
        std::mem::swap(&mut self.active, &mut active);
        self.rebuilds += 1;
        moved.then_some(perm)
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
