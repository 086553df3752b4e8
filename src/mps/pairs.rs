//! The pairs within the gradient radius at the step's predicted positions, gathered by the
//! number-density pass and reused by the pressure-gradient pass. Between the two passes nothing
//! moves, so when re_grad = re_pnd (the default) the gradient skips the neighbour list's skin and
//! the pairs beyond re, and needs no square root or division: each entry keeps w(r)/r².
//!
//! Rows are stored per fixed chunk of slots, each chunk's buffers reused from step to step, so the
//! passes stay parallel gathers with no allocation once the buffers have grown.

use super::neighbours::wrap_dx;
use crate::state::State;

/// Slots per chunk.
pub const CHUNK: usize = 256;

/// The rows of one chunk of slots: row `o` (slot `c·CHUNK + o`) is `ptr[o]..ptr[o + 1]`. The
/// buffers only grow: entries past `len` are room for the next rows.
#[derive(Debug, Default, Clone)]
pub struct Chunk {
    ptr: Vec<u32>,
    cols: Vec<u32>,
    /// w(r_ij)/r_ij², 1/m².
    w_r2: Vec<f64>,
    /// Entries in the rows closed so far.
    len: usize,
}

impl Chunk {
    /// Empty the chunk before its rows are built in slot order.
    pub fn clear(&mut self) {
        self.ptr.clear();
        self.len = 0;
        self.ptr.push(0);
    }

    /// Room for a row of at most `max` entries, from the row's start: fill the first k of each
    /// buffer (neighbour, w/r²), then `end_row(k)`. Written branch-free, an entry may be
    /// overwritten by the next.
    #[inline(always)]
    pub fn open_row(&mut self, max: usize) -> (&mut [u32], &mut [f64]) {
        let (a, b) = (self.len, self.len + max);
        if self.cols.len() < b {
            self.cols.resize(b, 0);
            self.w_r2.resize(b, 0.0);
        }
        (&mut self.cols[a..b], &mut self.w_r2[a..b])
    }

    /// Close the row being built with its first `k` entries (or an empty row, if none was
    /// opened).
    #[inline(always)]
    pub fn end_row(&mut self, k: usize) {
        self.len += k;
        self.ptr.push(self.len as u32);
    }

    /// Entries in the chunk's rows.
    pub fn pair_count(&self) -> usize {
        self.len
    }
}

/// The gathered rows of every slot (fluid slots have theirs; others are empty).
#[derive(Debug, Default, Clone)]
pub struct InRange {
    /// One chunk of `CHUNK` slots each, in slot order.
    pub chunks: Vec<Chunk>,
}

impl InRange {
    /// Make room for `n` slots.
    pub fn resize(&mut self, n: usize) {
        self.chunks.resize_with(n.div_ceil(CHUNK), Chunk::default);
    }

    /// Neighbour slots of `i` within re and their w/r².
    #[inline(always)]
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let c = &self.chunks[i / CHUNK];
        let o = i % CHUNK;
        let (a, b) = (c.ptr[o] as usize, c.ptr[o + 1] as usize);
        (&c.cols[a..b], &c.w_r2[a..b])
    }

    /// `f(j, [dx, dy, dz], w/r²)` for each pair of `i` of a 3D state (r_j − r_i at the state's
    /// positions, minimum image along x when `per` is set), in row order.
    #[inline(always)]
    pub fn for_each3(
        &self,
        s: &State,
        i: usize,
        per: Option<f64>,
        mut f: impl FnMut(usize, [f64; 3], f64),
    ) {
        let n = s.len();
        let (x, y, z) = (&s.x[..n], &s.y[..n], &s.z[..n]);
        let (xi, yi, zi) = (x[i], y[i], z[i]);
        let (cols, w_r2) = self.row(i);
        for (&j, &w) in cols.iter().zip(w_r2) {
            let j = j as usize;
            f(j, [wrap_dx(x[j] - xi, per), y[j] - yi, z[j] - zi], w);
        }
    }

    /// `f(j, dx, dy, w/r²)` for each pair of `i` in the plane (dx, dy = r_j − r_i at the
    /// state's positions, minimum image along x when `per` is set), in row order.
    #[inline(always)]
    pub fn for_each(
        &self,
        s: &State,
        i: usize,
        per: Option<f64>,
        mut f: impl FnMut(usize, f64, f64, f64),
    ) {
        let n = s.len();
        let (x, y) = (&s.x[..n], &s.y[..n]);
        let (xi, yi) = (x[i], y[i]);
        let (cols, w_r2) = self.row(i);
        for (&j, &w) in cols.iter().zip(w_r2) {
            let j = j as usize;
            f(j, wrap_dx(x[j] - xi, per), y[j] - yi, w);
        }
    }

    /// Entries in all rows.
    pub fn pairs(&self) -> u64 {
        self.chunks.iter().map(|c| c.pair_count() as u64).sum()
    }
}
