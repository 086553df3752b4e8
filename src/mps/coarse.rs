//! The coarse level of a two-level preconditioner for [`Cg`](super::cg::Cg): the unknowns are
//! grouped into aggregates (square cells of the particles' positions), Z is the piecewise-constant
//! prolongation (1 where unknown i is in aggregate I) and the coarse matrix E = Zᵀ A Z sums the
//! system's entries over pairs of aggregates. The preconditioner adds Z E⁻¹ Zᵀ r to the Jacobi
//! step, which removes the smooth error that Jacobi damps only in about L/l0 iterations (L the
//! size of the flow).
//!
//! E is symmetric positive definite (A is, and Z has full column rank). Aggregates are numbered
//! column by column (y fastest), so that E is banded with a half-bandwidth of about one column of
//! aggregates, and is factored once per assembly by a band Cholesky (n b² operations for n
//! aggregates of half-bandwidth b). Every sum runs in unknown order on one thread, so the result
//! does not depend on the thread count.

/// Largest band (aggregates × (half-bandwidth + 1)) stored, and largest factorisation (its
/// n (b + 1)² operations, about 0.05 s) done; beyond either (a flow much wider than deep, or a
/// periodic channel whose first and last columns couple) the coarse level is left off for that
/// solve and the preconditioner is Jacobi's. The thesis case at l0 = 0.0025 m factors
/// n = 1300 aggregates of half-bandwidth about 40: 2e6 operations.
pub const MAX_BAND: usize = 1 << 22;

/// See [`MAX_BAND`].
pub const MAX_FACTOR: usize = 100_000_000;

/// Largest grid of cells (the bounding box of the unknowns' cells) numbered into aggregates; a
/// larger one (scattered fluid) leaves the coarse level off.
pub const MAX_CELLS: usize = 1 << 22;

/// The factored coarse matrix of one lane (component) of the unknowns.
#[derive(Debug, Default, Clone)]
struct Band {
    /// Row I holds L[I][I − bw ..= I], in `(bw + 1)`-wide rows.
    l: Vec<f64>,
}

/// The aggregates and the factored coarse matrix, per lane.
#[derive(Debug, Default, Clone)]
pub struct Coarse {
    /// Aggregate of each unknown.
    agg: Vec<u32>,
    /// Aggregates.
    n: usize,
    /// Half-bandwidth of E.
    bw: usize,
    lanes: Vec<Band>,
    /// Whether the coarse level applies to the current system.
    active: bool,
    /// Scratch: the restricted residual, then the coarse correction.
    rc: Vec<f64>,
    /// Scratch: the lanes' common off-diagonal band, each unknown's cell and each cell's
    /// aggregate.
    base: Vec<f64>,
    cells: Vec<(i32, i32)>,
    id: Vec<u32>,
}

impl Coarse {
    /// Whether the last [`Coarse::factor`] succeeded (the correction applies).
    pub fn active(&self) -> bool {
        self.active
    }

    /// Aggregates.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Leave the coarse level off until the next [`Coarse::aggregate`].
    pub fn clear(&mut self) {
        self.active = false;
        self.agg.clear();
        self.n = 0;
    }

    /// Group the `m` unknowns by their cell `cell(i) = (cx, cy)`: aggregates are numbered by
    /// cx, then cy.
    pub fn aggregate(&mut self, m: usize, cell: impl Fn(usize) -> (i32, i32)) {
        self.clear();
        self.cells.clear();
        self.cells.extend((0..m).map(cell));
        let cells = &self.cells;
        if cells.is_empty() {
            return;
        }
        let (mut x0, mut x1, mut y0, mut y1) = (i32::MAX, i32::MIN, i32::MAX, i32::MIN);
        for &(cx, cy) in cells {
            (x0, x1, y0, y1) = (x0.min(cx), x1.max(cx), y0.min(cy), y1.max(cy));
        }
        let ny = (y1 as i64 - y0 as i64 + 1) as usize;
        let cells_total = (x1 as i64 - x0 as i64 + 1) as usize * ny;
        if cells_total > MAX_CELLS {
            return;
        }
        let key = |(cx, cy): (i32, i32)| (cx - x0) as usize * ny + (cy - y0) as usize;
        let id = &mut self.id;
        id.clear();
        id.resize(cells_total, u32::MAX);
        for &c in cells {
            id[key(c)] = 0;
        }
        for v in id.iter_mut().filter(|v| **v == 0) {
            *v = self.n as u32;
            self.n += 1;
        }
        self.agg.extend(cells.iter().map(|&c| id[key(c)]));
    }

    /// Form E = Zᵀ A Z for each of `lanes` components and factor it. The system is
    /// A = D − k W: `diag(i, l)` is D's entry of unknown i for lane l, `row(i)` row i's
    /// off-diagonal pairs (unknowns j, weights w_ij), the same for every lane. Leaves the coarse
    /// level off when the band is too wide or too costly to factor ([`MAX_BAND`],
    /// [`MAX_FACTOR`]) or a pivot is not positive.
    pub fn factor<'a>(
        &mut self,
        lanes: usize,
        k: f64,
        diag: impl Fn(usize, usize) -> f64,
        row: impl Fn(usize) -> (&'a [u32], &'a [f64]),
    ) {
        self.active = false;
        let (n, agg) = (self.n, &self.agg);
        if n == 0 {
            return;
        }
        let mut bw = 0;
        for (i, &a) in agg.iter().enumerate() {
            for &j in row(i).0 {
                bw = bw.max((a as usize).abs_diff(agg[j as usize] as usize));
            }
        }
        let width = bw + 1;
        if n * width > MAX_BAND || n * width * width > MAX_FACTOR {
            return;
        }
        self.bw = bw;
        // The off-diagonal part −k Zᵀ W Z (the lower band), shared by the lanes.
        let base = &mut self.base;
        base.clear();
        base.resize(n * width, 0.0);
        for (i, &a) in agg.iter().enumerate() {
            let a = a as usize;
            let (cols, ws) = row(i);
            for (&j, &w) in cols.iter().zip(ws) {
                let b = agg[j as usize] as usize;
                if b <= a {
                    base[a * width + bw - (a - b)] -= k * w;
                }
            }
        }
        self.lanes.resize_with(lanes, Band::default);
        for (l, band) in self.lanes.iter_mut().enumerate() {
            let e = &mut band.l;
            e.clear();
            e.extend_from_slice(base);
            for (i, &a) in agg.iter().enumerate() {
                e[a as usize * width + bw] += diag(i, l);
            }
            if !cholesky(e, n, bw) {
                return;
            }
        }
        self.rc.resize(n, 0.0);
        self.active = true;
    }

    /// z += Z E⁻¹ Zᵀ r for lane `l`, with `r(i)` and `z(i, v)` reading and adding to unknown i.
    pub fn correct(&mut self, l: usize, r: impl Fn(usize) -> f64, mut z: impl FnMut(usize, f64)) {
        let rc = &mut self.rc;
        rc.iter_mut().for_each(|v| *v = 0.0);
        for (i, &a) in self.agg.iter().enumerate() {
            rc[a as usize] += r(i);
        }
        solve(&self.lanes[l].l, self.n, self.bw, rc);
        for (i, &a) in self.agg.iter().enumerate() {
            z(i, rc[a as usize]);
        }
    }
}

/// In-place band Cholesky E = L Lᵀ of an n × n matrix stored as rows of its lower band (half-
/// bandwidth `bw`); false if a pivot is not positive.
fn cholesky(e: &mut [f64], n: usize, bw: usize) -> bool {
    let w = bw + 1;
    for i in 0..n {
        for j in i.saturating_sub(bw)..=i {
            // s = E_ij − Σ_k L_ik L_jk over the columns both rows hold.
            let k0 = i.saturating_sub(bw).max(j.saturating_sub(bw));
            let mut s = e[i * w + bw - (i - j)];
            for k in k0..j {
                s -= e[i * w + bw - (i - k)] * e[j * w + bw - (j - k)];
            }
            if i == j {
                if s <= 0.0 || !s.is_finite() {
                    return false;
                }
                e[i * w + bw] = s.sqrt();
            } else {
                e[i * w + bw - (i - j)] = s / e[j * w + bw];
            }
        }
    }
    true
}

/// x = (L Lᵀ)⁻¹ b in place, L from [`cholesky`].
fn solve(l: &[f64], n: usize, bw: usize, x: &mut [f64]) {
    let w = bw + 1;
    for i in 0..n {
        let mut s = x[i];
        for k in i.saturating_sub(bw)..i {
            s -= l[i * w + bw - (i - k)] * x[k];
        }
        x[i] = s / l[i * w + bw];
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n.min(i + bw + 1) {
            s -= l[k * w + bw - (k - i)] * x[k];
        }
        x[i] = s / l[i * w + bw];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The band Cholesky solves a tridiagonal system exactly.
    #[test]
    fn band_cholesky_solves_a_tridiagonal_system() {
        // E = tridiag(−1, 2.5, −1), n = 6: E x = b for x = (1..=6).
        let (n, bw) = (6, 1);
        let mut e = vec![0.0; n * 2];
        for i in 0..n {
            e[i * 2 + 1] = 2.5;
            if i > 0 {
                e[i * 2] = -1.0;
            }
        }
        let x: Vec<f64> = (1..=n).map(|v| v as f64).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| 2.5 * x[i] - if i > 0 { x[i - 1] } else { 0.0 } - x.get(i + 1).unwrap_or(&0.0))
            .collect();
        assert!(cholesky(&mut e, n, bw));
        solve(&e, n, bw, &mut b);
        for i in 0..n {
            assert!(
                (b[i] - x[i]).abs() < 1e-12,
                "{i}: {} against {}",
                b[i],
                x[i]
            );
        }
    }

    /// A ring of 500 aggregates (a periodic channel's first and last columns coupled): the band
    /// is the whole matrix, 500 × 500² operations to factor, above `MAX_FACTOR`, so the coarse
    /// level stays off; the open chain of the same aggregates (half-bandwidth 1) is factored.
    #[test]
    fn a_band_too_costly_leaves_the_coarse_level_off() {
        let n = 500;
        let cols: Vec<Vec<u32>> = (0..n)
            .map(|i| vec![((i + n - 1) % n) as u32, ((i + 1) % n) as u32])
            .collect();
        let ones = [1.0; 2];
        let mut c = Coarse::default();
        c.aggregate(n, |i| (i as i32, 0));
        c.factor(1, 1.0, |_, _| 3.0, |i| (&cols[i][..], &ones[..]));
        assert!(!c.active());
        let open: Vec<Vec<u32>> = (0..n)
            .map(|i| {
                cols[i]
                    .iter()
                    .copied()
                    .filter(|&j| j.abs_diff(i as u32) == 1)
                    .collect()
            })
            .collect();
        c.aggregate(n, |i| (i as i32, 0));
        c.factor(
            1,
            1.0,
            |_, _| 3.0,
            |i| (&open[i][..], &ones[..open[i].len()]),
        );
        assert!(c.active());
    }

    /// E = Zᵀ A Z: two aggregates of two unknowns on a chain A = tridiag(−1, 3, −1) (4 unknowns)
    /// give E = [[4, −1], [−1, 4]]; the correction of r = (1, 1, 0, 0) is Z E⁻¹ Zᵀ r.
    #[test]
    fn coarse_matrix_sums_the_entries_over_aggregates() {
        let mut c = Coarse::default();
        c.aggregate(4, |i| ((i / 2) as i32, 0));
        assert_eq!(c.len(), 2);
        // A = 3 I − W, W the chain's pairs with weight 1.
        let cols: [&[u32]; 4] = [&[1], &[0, 2], &[1, 3], &[2]];
        let ones = [1.0; 2];
        c.factor(1, 1.0, |_, _| 3.0, |i| (cols[i], &ones[..cols[i].len()]));
        assert!(c.active());
        // E = [[3+3−2, −1], [−1, 4]] = [[4, −1], [−1, 4]]; E⁻¹ (2, 0) = (8, 2)/15.
        let r = [1.0, 1.0, 0.0, 0.0];
        let mut z = [0.0; 4];
        c.correct(0, |i| r[i], |i, v| z[i] += v);
        for (i, want) in [8.0 / 15.0, 8.0 / 15.0, 2.0 / 15.0, 2.0 / 15.0]
            .iter()
            .enumerate()
        {
            assert!((z[i] - want).abs() < 1e-14, "{i}: {} against {want}", z[i]);
        }
    }
}
