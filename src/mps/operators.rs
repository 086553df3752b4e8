//! The MPS operators (physics.md §1.2) as sums over one particle's neighbour list. The solver's
//! passes call these, and the tests check them on lattices against exact answers.

use super::neighbours::wrap_dx;
use crate::state::State;

/// Call `f(j, dx, dy, r², w)` for every listed neighbour j of particle `i` (dx, dy = r_j − r_i,
/// minimum image along a periodic x), with w the weight for radius `re`: zero for neighbours at
/// or beyond `re`, so `f` must only accumulate terms proportional to w. Removed particles are
/// never listed.
#[inline(always)]
pub fn for_each_within(
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    f: impl FnMut(usize, f64, f64, f64, f64),
) {
    // One candidate at a time, through a visitor whose method is always inlined (a closure
    // would be a call per two candidates where the pass is large).
    struct Lanes<F>(F);
    impl<F: FnMut(usize, f64, f64, f64, f64)> Visit for Lanes<F> {
        #[inline(always)]
        fn visit(&mut self, c: Two) {
            (self.0)(c.j[0], c.dx[0], c.dy[0], c.r2[0], c.w[0]);
            if c.k == 2 {
                (self.0)(c.j[1], c.dx[1], c.dy[1], c.r2[1], c.w[1]);
            }
        }
    }
    visit_within(s, nbrs, i, re, per, Lanes(f));
}

/// What [`visit_within`] hands each two candidates to.
trait Visit {
    fn visit(&mut self, c: Two);
}

impl<F: FnMut(Two)> Visit for F {
    #[inline(always)]
    fn visit(&mut self, c: Two) {
        self(c)
    }
}

/// Two candidates of [`for_each_within2`], in list order: lanes `0..k` (k = 1 or 2) are real.
#[derive(Debug, Clone, Copy)]
pub struct Two {
    /// Slots.
    pub j: [usize; 2],
    /// r_j − r_i, m.
    pub dx: [f64; 2],
    /// m.
    pub dy: [f64; 2],
    /// r² (floored at 1e-300), m².
    pub r2: [f64; 2],
    /// Weight w(r).
    pub w: [f64; 2],
    /// Real lanes.
    pub k: usize,
}

/// `for_each_within` two candidates at a time (the last alone when their number is odd), so that
/// a pass can keep packing what it does with them (`div2`).
#[inline(always)]
pub fn for_each_within2(
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    f: impl FnMut(Two),
) {
    visit_within(s, nbrs, i, re, per, f);
}

/// The candidates of `i` two at a time into `v`.
#[inline(always)]
fn visit_within(s: &State, nbrs: &[u32], i: usize, re: f64, per: Option<f64>, v: impl Visit) {
    // One loop per kind of x, so that the plain one tests nothing per pair.
    match per {
        None => within(s, nbrs, i, re, |dx| dx, v),
        Some(p) => within(s, nbrs, i, re, |dx| wrap_dx(dx, Some(p)), v),
    }
}

/// `visit_within` with the minimum image `wrap`.
#[inline(always)]
fn within(
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    wrap: impl Fn(f64) -> f64,
    mut v: impl Visit,
) {
    let n = s.x.len();
    let (xs, ys) = (&s.x[..n], &s.y[..n]);
    let (xi, yi) = (xs[i], ys[i]);
    let inv = 1.0 / re;
    let d = |j: usize| (wrap(xs[j] - xi), ys[j] - yi);
    let mut two = nbrs.chunks_exact(2);
    for c in &mut two {
        let j = [c[0] as usize, c[1] as usize];
        let ((dx0, dy0), (dx1, dy1)) = (d(j[0]), d(j[1]));
        let (dx, dy) = ([dx0, dx1], [dy0, dy1]);
        let (r2, w) = weights2(dx, dy, inv);
        v.visit(Two {
            j,
            dx,
            dy,
            r2,
            w,
            k: 2,
        });
    }
    if let [j] = *two.remainder() {
        let j = j as usize;
        let (dx, dy) = d(j);
        let (dx, dy) = ([dx, 0.0], [dy, 0.0]);
        let (r2, w) = weights2(dx, dy, inv);
        v.visit(Two {
            j: [j, j],
            dx,
            dy,
            r2,
            w,
            k: 1,
        });
    }
}

/// a / b lane by lane (packed on x86-64; the same bits as two scalar divisions).
#[inline(always)]
pub fn div2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline; loads and stores of two f64s.
        unsafe {
            let q = _mm_div_pd(_mm_loadu_pd(a.as_ptr()), _mm_loadu_pd(b.as_ptr()));
            let mut out = [0.0; 2];
            _mm_storeu_pd(out.as_mut_ptr(), q);
            out
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        [a[0] / b[0], a[1] / b[1]]
    }
}

/// r² and the weight w(r) = (1 − r/re)³ (zero at and beyond re; `inv` = 1/re) of two candidates
/// at (dx, dy). Branch-free: candidates beyond re get w = 0 and contribute nothing; coincident
/// particles (r = 0) are kept off a later division by the floor on r². On x86-64 the two go
/// through SSE2's packed instructions, one square root for both; each lane is the same IEEE
/// operation as the scalar code of other targets, so both give the same bits.
#[inline(always)]
pub(crate) fn weights2(dx: [f64; 2], dy: [f64; 2], inv: f64) -> ([f64; 2], [f64; 2]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline; the loads and stores are of arrays of
        // two f64s.
        unsafe {
            let (dx, dy) = (_mm_loadu_pd(dx.as_ptr()), _mm_loadu_pd(dy.as_ptr()));
            // max(a, b) gives b where a is NaN, as f64::max does.
            let r2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
            let r2 = _mm_max_pd(r2, _mm_set1_pd(1e-300));
            let q = _mm_mul_pd(_mm_sqrt_pd(r2), _mm_set1_pd(inv));
            let q = _mm_max_pd(_mm_sub_pd(_mm_set1_pd(1.0), q), _mm_setzero_pd());
            let w = _mm_mul_pd(_mm_mul_pd(q, q), q);
            let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
            _mm_storeu_pd(a.as_mut_ptr(), r2);
            _mm_storeu_pd(b.as_mut_ptr(), w);
            (a, b)
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let one = |dx: f64, dy: f64| {
            let r2 = (dx * dx + dy * dy).max(1e-300);
            let q = (1.0 - r2.sqrt() * inv).max(0.0);
            (r2, q * q * q)
        };
        let ((a0, w0), (a1, w1)) = (one(dx[0], dy[0]), one(dx[1], dy[1]));
        ([a0, a1], [w0, w1])
    }
}

/// `f(j, dx, dy, r²)` for every candidate j of particle i in `nbrs`, in list order, with the
/// minimum image along x when `per` is set: the plain distance loop, for the passes that test r²
/// against a radius themselves and need no weight (no square root per candidate).
#[inline(always)]
pub fn for_each_candidate(
    s: &State,
    nbrs: &[u32],
    i: usize,
    per: Option<f64>,
    mut f: impl FnMut(usize, f64, f64, f64),
) {
    let (xi, yi) = (s.x[i], s.y[i]);
    for &j in nbrs {
        let j = j as usize;
        let dx = wrap_dx(s.x[j] - xi, per);
        let dy = s.y[j] - yi;
        f(j, dx, dy, dx * dx + dy * dy);
    }
}

/// Particle number density n_i = Σ_j w(r_ij).
#[inline(always)]
pub fn number_density(s: &State, nbrs: &[u32], i: usize, re: f64, per: Option<f64>) -> f64 {
    let mut n = 0.0;
    for_each_within(s, nbrs, i, re, per, |_, _, _, _, w| n += w);
    n
}

/// Σ_j (φ_j − φ_ref) r_ij w / r²; the MPS gradient is (d/n0) times this.
#[inline(always)]
pub fn gradient_sum(
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    phi: impl Fn(usize) -> f64,
    phi_ref: f64,
) -> (f64, f64) {
    let (mut gx, mut gy) = (0.0, 0.0);
    for_each_within(s, nbrs, i, re, per, |j, dx, dy, r2, w| {
        // Δφ (w/r²), in the order the gathered pairs use (solver::correct), bit for bit.
        let f = (phi(j) - phi_ref) * (w / r2);
        gx += f * dx;
        gy += f * dy;
    });
    (gx, gy)
}

/// Σ_j Δ_ij w for a vector field, where `delta(j, dx, dy)` gives the difference u_j − u_i
/// (walls substitute their boundary condition there); the MPS Laplacian is 2d/(λ n0) times this.
#[inline(always)]
pub fn laplacian_sum(
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    delta: impl Fn(usize, f64, f64) -> (f64, f64),
) -> (f64, f64) {
    let (mut lx, mut ly) = (0.0, 0.0);
    for_each_within(s, nbrs, i, re, per, |j, dx, dy, _, w| {
        let (a, b) = delta(j, dx, dy);
        lx += a * w;
        ly += b * w;
    });
    (lx, ly)
}

/// Morris et al. (1997) no-slip factors of fluid particle i for the two boundary candidates of
/// `c` (dx, dy = r_j − r_i; lanes `0..c.k` are real): the ghost velocity is extrapolated through
/// the wall line so that u_j − u_i = β (u_wall − u_i), β = min(β_max, 1 + d_j/d_i), with d_j the
/// depth of j behind the line and d_i the distance of i in front of it (floored at `tiny`). The
/// two divisions are one packed instruction (the same bits as two scalar ones).
#[inline(always)]
fn morris_beta2(s: &State, c: &Two, bmax: f64, tiny: f64) -> [f64; 2] {
    let n = s.x.len();
    let (nx, ny, depth) = (&s.nx[..n], &s.ny[..n], &s.depth[..n]);
    let di = |l: usize| {
        let j = c.j[l];
        ((-c.dx[l] * nx[j] - c.dy[l] * ny[j]) - depth[j]).max(tiny)
    };
    let q = div2([depth[c.j[0]], depth[c.j[1]]], [di(0), di(1)]);
    [(1.0 + q[0]).min(bmax), (1.0 + q[1]).min(bmax)]
}

/// `f(j, β, w)` for every boundary candidate j of fluid particle i in `bd`, in list order: its
/// weight w for radius `re` (zero at and beyond it) and its Morris no-slip factor β
/// ([`morris_beta2`]), two candidates at a time.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn for_each_no_slip(
    s: &State,
    bd: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    bmax: f64,
    tiny: f64,
    mut f: impl FnMut(usize, f64, f64),
) {
    for_each_within2(
        s,
        bd,
        i,
        re,
        per,
        #[inline(always)]
        |c| {
            let beta = morris_beta2(s, &c, bmax, tiny);
            for ((&j, b), w) in c.j.iter().zip(beta).zip(c.w).take(c.k) {
                f(j, b, w);
            }
        },
    );
}

/// The smallest pressure `pr` among i and its neighbours within `re` (the repulsive form's p̂_i).
#[inline(always)]
pub fn min_pressure(
    s: &State,
    pr: &[f64],
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
) -> f64 {
    let mut m = pr[i];
    for_each_within(s, nbrs, i, re, per, |j, _, _, _, w| {
        if w > 0.0 {
            m = m.min(pr[j]);
        }
    });
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mps::kernel::lattice_n0_lambda;
    use crate::mps::neighbours::Neighbours;
    use crate::state::ParticleSet;

    /// A 21 × 21 fluid lattice, spacing l0, with its neighbour lists.
    fn lattice(l0: f64, reach: f64) -> (State, Neighbours) {
        let mut set = ParticleSet::default();
        for i in 0..21 {
            for j in 0..21 {
                set.fluid(i as f64 * l0 + 0.3, j as f64 * l0 - 0.7);
            }
        }
        let n = set.x.len();
        let mut s = set.into_state(vec![0.0; n], 1.0);
        let mut nb = Neighbours::default();
        nb.rebuild(&mut s, reach, None);
        (s, nb)
    }

    fn centre(s: &State, l0: f64) -> usize {
        (0..s.len())
            .min_by(|&a, &b| {
                let da = (s.x[a] - 0.3 - 10.0 * l0).abs() + (s.y[a] + 0.7 - 10.0 * l0).abs();
                let db = (s.x[b] - 0.3 - 10.0 * l0).abs() + (s.y[b] + 0.7 - 10.0 * l0).abs();
                da.total_cmp(&db)
            })
            .unwrap()
    }

    /// ∇²(x² + y²) = 4 through the solver's own viscous pass (`explicit::prediction`) with the
    /// coefficient 2d ν/(λ n0) that `resolve::params` gives a shipped case
    /// (cases/thesis-dam-break.yaml, l0 = 0.01 m, numerics.re_lap overridden): u* − u = Δt ν ∇²u
    /// for u = x² + y² at the lattice's centre.
    #[test]
    fn laplacian_of_r_squared_is_four() {
        use crate::mps::viscous::explicit::prediction;
        let case = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/thesis-dam-break.yaml");
        for re_l in [2.1, 3.1, 4.0] {
            let sets = [format!("numerics.re_lap={re_l}")];
            let c = crate::config::load_case(std::path::Path::new(case), &sets).unwrap();
            let p = crate::resolve::params(&c.config, &crate::scene::build(&c.config));
            let (mut s, nb) = lattice(p.l0, p.reach);
            for k in 0..s.len() {
                s.u[k] = s.x[k] * s.x[k] + s.y[k] * s.y[k];
                s.v[k] = 0.0;
            }
            let i = centre(&s, p.l0);
            let n = s.len();
            let (mut ou, mut ov) = (vec![0.0; n], vec![0.0; n]);
            let dt = 1.0 / p.nu;
            prediction(&p, &s, &nb, dt, [0.0; 2], &[], (&mut ou, &mut ov));
            let lap = (ou[i] - s.u[i]) / (dt * p.nu);
            assert!(
                (lap - 4.0).abs() < 1e-9 && ov[i].abs() < 1e-12,
                "re = {re_l} l0: Laplacian {lap}, exact 4"
            );
        }
    }

    #[test]
    fn gradient_of_a_linear_field_is_exact() {
        let l0 = 0.01;
        let re = 3.1 * l0;
        let (s, nb) = lattice(l0, re * 1.1);
        let (n0, _) = lattice_n0_lambda(re, l0);
        let (a, b) = (3.7, -1.3);
        let phi = |k: usize| a * s.x[k] + b * s.y[k] + 0.5;
        // Every particle further than re from the lattice edge is interior.
        let mut checked = 0;
        for i in 0..s.len() {
            let (cx, cy) = (s.x[i] - 0.3, s.y[i] + 0.7);
            if cx < 4.0 * l0 || cx > 16.0 * l0 || cy < 4.0 * l0 || cy > 16.0 * l0 {
                continue;
            }
            let (gx, gy) = gradient_sum(&s, nb.of(i), i, re, None, phi, phi(i));
            let (gx, gy) = (2.0 / n0 * gx, 2.0 / n0 * gy);
            assert!(
                (gx - a).abs() < 1e-9 && (gy - b).abs() < 1e-9,
                "({gx}, {gy})"
            );
            checked += 1;
        }
        assert!(checked > 100);
    }

    /// The packed weights and divisions give the scalar formulas' bits, lane by lane: inside,
    /// at and beyond re, at r = 0 (the floor on r²) and for a non-finite offset.
    #[test]
    fn packed_weights_are_the_scalar_bits() {
        let inv = 1.0 / 0.031;
        let scalar = |dx: f64, dy: f64| {
            let r2 = (dx * dx + dy * dy).max(1e-300);
            let q = (1.0 - r2.sqrt() * inv).max(0.0);
            (r2, q * q * q)
        };
        let cases = [
            (0.0137, -0.0071),
            (0.031, 0.0),
            (0.0, 0.0),
            (0.05, 0.02),
            (-1e-9, 3e-10),
            (f64::NAN, 0.01),
            (0.0219, 0.0219),
        ];
        for a in cases {
            for b in cases {
                let (r2, w) = weights2([a.0, b.0], [a.1, b.1], inv);
                for (l, c) in [a, b].into_iter().enumerate() {
                    let (r2s, ws) = scalar(c.0, c.1);
                    assert_eq!(r2[l].to_bits(), r2s.to_bits(), "{c:?}");
                    assert_eq!(w[l].to_bits(), ws.to_bits(), "{c:?}");
                }
                let q = div2([a.0, b.1], [b.0, a.1]);
                assert_eq!(q[0].to_bits(), (a.0 / b.0).to_bits());
                assert_eq!(q[1].to_bits(), (b.1 / a.1).to_bits());
            }
        }
    }

    #[test]
    fn number_density_of_an_interior_particle_is_n0() {
        let l0 = 0.02;
        let re = 3.1 * l0;
        let (s, nb) = lattice(l0, re + 0.4 * l0);
        let i = centre(&s, l0);
        let (n0, _) = lattice_n0_lambda(re, l0);
        assert!((number_density(&s, nb.of(i), i, re, None) - n0).abs() < 1e-12);
    }
}
