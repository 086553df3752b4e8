//! The compressed rows of the pair weights w_ij, one block of rows per chunk of unknowns.

use super::unknown::Unknown;

/// The compressed off-diagonal rows of one chunk of unknowns: row `o` (unknown `c·CHUNK + o`) is
/// `ptr[o]..ptr[o + 1]`; columns are unknowns.
#[derive(Debug, Default, Clone)]
pub struct Rows {
    pub(super) ptr: Vec<u32>,
    pub(super) cols: Vec<u32>,
    /// The pairs' weights w_ij.
    pub(super) vals: Vec<f64>,
    /// Mirror pairs (row `o`, column, weight w*_ij), in row order: −k w* R x_j joins row o's
    /// product, R the reflection of [`Unknown::reflected`] (the implicit viscosity's free-slip
    /// planes in 3D; empty otherwise, and then free).
    pub(super) images: Vec<(u32, u32, f64)>,
}

impl Rows {
    /// Add the pair (slot `j`, weight `w`) to the row being built; `j` must be an unknown (the
    /// column is renumbered when the row is closed).
    #[inline(always)]
    pub fn push(&mut self, j: usize, w: f64) {
        self.cols.push(j as u32);
        self.vals.push(w);
    }

    /// Add the mirror pair (slot `j`, weight `w`) to the row being built (`j` an unknown).
    #[inline]
    pub fn image(&mut self, j: usize, w: f64) {
        let o = self.ptr.len() as u32 - 1;
        self.images.push((o, j as u32, w));
    }

    /// Room for up to `max` pairs of the row being built, branch-free: write pair k at index k
    /// (an entry may be overwritten by the next), then [`Rows::keep`] the first k.
    #[inline(always)]
    pub fn room(&mut self, max: usize) -> (&mut [u32], &mut [f64]) {
        let a = self.cols.len();
        self.cols.resize(a + max, 0);
        self.vals.resize(a + max, 0.0);
        (&mut self.cols[a..], &mut self.vals[a..])
    }

    /// Keep the first `k` pairs written into the last [`Rows::room`] of `max`.
    #[inline(always)]
    pub fn keep(&mut self, max: usize, k: usize) {
        let n = self.cols.len() - max + k;
        self.cols.truncate(n);
        self.vals.truncate(n);
    }

    /// Row `o`: its columns (unknowns) and weights.
    #[inline(always)]
    pub(super) fn row(&self, o: usize) -> (&[u32], &[f64]) {
        let (a, e) = (self.ptr[o] as usize, self.ptr[o + 1] as usize);
        (&self.cols[a..e], &self.vals[a..e])
    }

    /// Σ w_ij x_j over row `o`, in four partial sums: one sum's chain of dependent additions
    /// would bound the product (measured: the PPE's iterations 1.5× faster with four).
    #[inline(always)]
    pub(super) fn sum<T: Unknown>(&self, o: usize, x: &[T]) -> T {
        let (cols, vals) = self.row(o);
        let mut s = [T::default(); 4];
        for (j, w) in cols.chunks_exact(4).zip(vals.chunks_exact(4)) {
            for l in 0..4 {
                s[l].add_scaled(w[l], x[j[l] as usize]);
            }
        }
        let r = cols.len() - cols.len() % 4;
        for (l, (&j, &w)) in cols[r..].iter().zip(&vals[r..]).enumerate() {
            s[l].add_scaled(w, x[j as usize]);
        }
        let [mut s0, s1, mut s2, s3] = s;
        s0.add_scaled(1.0, s1);
        s2.add_scaled(1.0, s3);
        s0.add_scaled(1.0, s2);
        s0
    }
}
