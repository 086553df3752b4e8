//! The MPS operators (physics.md §1.2) as sums over one particle's neighbour list. The solver's
//! passes call these, and the tests check them on lattices against exact answers.

use super::neighbours::wrap_dx;
use super::simd::{div2, weights2, weights2z, Simd};
use crate::state::State;

/// Call `f(j, dx, dy, r², w)` for every listed neighbour j of particle `i` (dx, dy = r_j − r_i,
/// minimum image along a periodic x), with w the weight for radius `re`: zero for neighbours at
/// or beyond `re`, so `f` must only accumulate terms proportional to w. Removed particles are
/// never listed. `isa`: the instruction set of the weights ([`Simd`]; the same bits for all).
#[inline(always)]
pub fn for_each_within(
    isa: impl Simd,
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    mut f: impl FnMut(usize, f64, f64, f64, f64),
) {
    #[rustfmt::skip]
    for_each_within3(isa, s, nbrs, i, re, per, #[inline(always)] |j, d, r2, w, _| {
        f(j, d[0], d[1], r2, w)
    });
}

/// [`for_each_within`] with the offset as [dx, dy, dz] (dz = 0 in 2D, where `three` is false):
/// `f(j, d, r², w, three)`. `three` is a constant of each copy of the loop, so a pass that adds
/// a z term only `if three` does no work for it in 2D. One candidate at a time, through a
/// closure that is always inlined.
#[inline(always)]
pub fn for_each_within3(
    isa: impl Simd,
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    mut f: impl FnMut(usize, [f64; 3], f64, f64, bool),
) {
    #[rustfmt::skip]
    for_each_within2(isa, s, nbrs, i, re, per, #[inline(always)] |c| {
        f(c.j[0], [c.dx[0], c.dy[0], c.dz[0]], c.r2[0], c.w[0], c.three);
        if c.k == 2 {
            f(c.j[1], [c.dx[1], c.dy[1], c.dz[1]], c.r2[1], c.w[1], c.three);
        }
    });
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
    /// m (0 in 2D).
    pub dz: [f64; 2],
    /// A 3D scene (a constant of each copy of the loop).
    pub three: bool,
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
    isa: impl Simd,
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    f: impl FnMut(Two),
) {
    // One loop per kind of x, so that the plain one tests nothing per pair, and one per
    // dimension, so that 2D reads and adds no z.
    match (per, s.three_d()) {
        (None, false) => within::<_, false>(isa, s, nbrs, i, re, |dx| dx, f),
        (Some(p), false) => within::<_, false>(isa, s, nbrs, i, re, |dx| wrap_dx(dx, Some(p)), f),
        (None, true) => within::<_, true>(isa, s, nbrs, i, re, |dx| dx, f),
        (Some(p), true) => within::<_, true>(isa, s, nbrs, i, re, |dx| wrap_dx(dx, Some(p)), f),
    }
}

/// `for_each_within2` with the minimum image `wrap`, in 2D or (`D3`) in 3D. The 2D copy reads
/// no z and takes the weights four at a time where the instruction set can.
#[inline(always)]
fn within<S: Simd, const D3: bool>(
    isa: S,
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    wrap: impl Fn(f64) -> f64,
    mut v: impl FnMut(Two),
) {
    let n = s.x.len();
    let (xs, ys) = (&s.x[..n], &s.y[..n]);
    let zs = if D3 { &s.z[..n] } else { &[][..] };
    let (xi, yi) = (xs[i], ys[i]);
    let zi = if D3 { zs[i] } else { 0.0 };
    let inv = 1.0 / re;
    let d = |j: usize| (wrap(xs[j] - xi), ys[j] - yi);
    let dz = |j: usize| if D3 { zs[j] - zi } else { 0.0 };
    let weights = |dx, dy, dz| {
        if D3 {
            weights2z(dx, dy, dz, inv)
        } else {
            weights2(dx, dy, inv)
        }
    };
    let mut rest = nbrs;
    if S::FOUR && !D3 {
        // Four weights at a time, handed on as two pairs: the same pairs in the same order as
        // the loop below makes.
        let mut four = nbrs.chunks_exact(4);
        for c in &mut four {
            let j = [c[0] as usize, c[1] as usize, c[2] as usize, c[3] as usize];
            let [(dx0, dy0), (dx1, dy1), (dx2, dy2), (dx3, dy3)] = j.map(d);
            let (r2, w) = isa.weights4([dx0, dx1, dx2, dx3], [dy0, dy1, dy2, dy3], inv);
            for (h, (dx, dy)) in [([dx0, dx1], [dy0, dy1]), ([dx2, dx3], [dy2, dy3])]
                .into_iter()
                .enumerate()
            {
                let (a, b) = (2 * h, 2 * h + 1);
                v(Two {
                    j: [j[a], j[b]],
                    dx,
                    dy,
                    dz: [0.0; 2],
                    three: false,
                    r2: [r2[a], r2[b]],
                    w: [w[a], w[b]],
                    k: 2,
                });
            }
        }
        rest = four.remainder();
    }
    let mut two = rest.chunks_exact(2);
    for c in &mut two {
        let j = [c[0] as usize, c[1] as usize];
        let ((dx0, dy0), (dx1, dy1)) = (d(j[0]), d(j[1]));
        let (dx, dy, dz) = ([dx0, dx1], [dy0, dy1], [dz(j[0]), dz(j[1])]);
        let (r2, w) = weights(dx, dy, dz);
        v(Two {
            j,
            dx,
            dy,
            dz,
            three: D3,
            r2,
            w,
            k: 2,
        });
    }
    if let [j] = *two.remainder() {
        let j = j as usize;
        let (dx, dy) = d(j);
        let (dx, dy, dz) = ([dx, 0.0], [dy, 0.0], [dz(j), 0.0]);
        let (r2, w) = weights(dx, dy, dz);
        v(Two {
            j: [j, j],
            dx,
            dy,
            dz,
            three: D3,
            r2,
            w,
            k: 1,
        });
    }
}

/// `f(j, [dx, dy, dz], r²)` (dz = 0 in 2D) for every candidate j of particle i in `nbrs`, in list order, with the
/// minimum image along x when `per` is set: the plain distance loop, for the passes that test r²
/// against a radius themselves and need no weight (no square root per candidate).
#[inline(always)]
pub fn for_each_candidate(
    s: &State,
    nbrs: &[u32],
    i: usize,
    per: Option<f64>,
    mut f: impl FnMut(usize, [f64; 3], f64),
) {
    let (xi, yi) = (s.x[i], s.y[i]);
    if s.three_d() {
        let zi = s.z[i];
        for &j in nbrs {
            let j = j as usize;
            let dx = wrap_dx(s.x[j] - xi, per);
            let (dy, dz) = (s.y[j] - yi, s.z[j] - zi);
            f(j, [dx, dy, dz], dx * dx + dy * dy + dz * dz);
        }
        return;
    }
    for &j in nbrs {
        let j = j as usize;
        let dx = wrap_dx(s.x[j] - xi, per);
        let dy = s.y[j] - yi;
        f(j, [dx, dy, 0.0], dx * dx + dy * dy);
    }
}

/// Particle number density n_i = Σ_j w(r_ij).
#[inline(always)]
pub fn number_density(
    isa: impl Simd,
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
) -> f64 {
    let mut n = 0.0;
    for_each_within(isa, s, nbrs, i, re, per, |_, _, _, _, w| n += w);
    n
}

/// Σ_j (φ_j − φ_ref) r_ij w / r² as [x, y, z] (z: 0 in 2D); the MPS gradient is (d/n0) times
/// this.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn gradient_sum(
    isa: impl Simd,
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    phi: impl Fn(usize) -> f64,
    phi_ref: f64,
) -> [f64; 3] {
    let (mut gx, mut gy, mut gz) = (0.0, 0.0, 0.0);
    for_each_within3(isa, s, nbrs, i, re, per, |j, d, r2, w, three| {
        // Δφ (w/r²), in the order the gathered pairs use (solver::correct), bit for bit.
        let f = (phi(j) - phi_ref) * (w / r2);
        gx += f * d[0];
        gy += f * d[1];
        if three {
            gz += f * d[2];
        }
    });
    [gx, gy, gz]
}

/// Σ_j Δ_ij w for a vector field, where `delta(j)` gives the difference u_j − u_i as [x, y, z]
/// (walls substitute their boundary condition there; z: 0 in 2D); the MPS Laplacian is
/// 2d/(λ n0) times this.
#[inline(always)]
pub fn laplacian_sum(
    isa: impl Simd,
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
    delta: impl Fn(usize) -> [f64; 3],
) -> [f64; 3] {
    let (mut lx, mut ly, mut lz) = (0.0, 0.0, 0.0);
    for_each_within3(isa, s, nbrs, i, re, per, |j, _, _, w, three| {
        let d = delta(j);
        lx += d[0] * w;
        ly += d[1] * w;
        if three {
            lz += d[2] * w;
        }
    });
    [lx, ly, lz]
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
    let nz = if c.three { &s.nz[..n] } else { &[][..] };
    // The distance of i in front of the wall line of candidate lane l.
    #[inline(always)]
    fn di(c: &Two, nx: &[f64], ny: &[f64], nz: &[f64], depth: &[f64], l: usize, tiny: f64) -> f64 {
        let j = c.j[l];
        let along = if c.three {
            -c.dx[l] * nx[j] - c.dy[l] * ny[j] - c.dz[l] * nz[j]
        } else {
            -c.dx[l] * nx[j] - c.dy[l] * ny[j]
        };
        (along - depth[j]).max(tiny)
    }
    let di = |l: usize| di(c, nx, ny, nz, depth, l, tiny);
    let q = div2([depth[c.j[0]], depth[c.j[1]]], [di(0), di(1)]);
    [(1.0 + q[0]).min(bmax), (1.0 + q[1]).min(bmax)]
}

/// `f(j, β, w)` for every boundary candidate j of fluid particle i in `bd`, in list order: its
/// weight w for radius `re` (zero at and beyond it) and its Morris no-slip factor β
/// ([`morris_beta2`]), two candidates at a time.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn for_each_no_slip(
    isa: impl Simd,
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
        isa,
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
    isa: impl Simd,
    s: &State,
    pr: &[f64],
    nbrs: &[u32],
    i: usize,
    re: f64,
    per: Option<f64>,
) -> f64 {
    let mut m = pr[i];
    for_each_within(isa, s, nbrs, i, re, per, |j, _, _, _, w| {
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
    use crate::mps::simd::Sse2;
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
            prediction(&p, &s, &nb, dt, [0.0; 2], &[], (&mut ou, &mut ov), &mut []);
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
            let [gx, gy, _] = gradient_sum(Sse2, &s, nb.of(i), i, re, None, phi, phi(i));
            let (gx, gy) = (2.0 / n0 * gx, 2.0 / n0 * gy);
            assert!(
                (gx - a).abs() < 1e-9 && (gy - b).abs() < 1e-9,
                "({gx}, {gy})"
            );
            checked += 1;
        }
        assert!(checked > 100);
    }

    /// A 13³ cubic fluid lattice, spacing l0, with its neighbour lists (a 3D state).
    fn cube(l0: f64, reach: f64) -> (State, Neighbours) {
        let mut set = ParticleSet::default();
        for h in 0..13 {
            for i in 0..13 {
                for j in 0..13 {
                    set.fluid3(
                        i as f64 * l0 + 0.3,
                        j as f64 * l0 - 0.7,
                        h as f64 * l0 + 0.1,
                    );
                }
            }
        }
        let n = set.x.len();
        let mut s = set.into_state(vec![0.0; n], 1.0);
        let mut nb = Neighbours::default();
        nb.rebuild(&mut s, reach, None);
        (s, nb)
    }

    /// 3D (physics.md §1.11): on the cubic lattice, at every particle further than re from its
    /// edge, n = n0 of the cubic lattice, the gradient (3/n0) Σ … of a linear field is exact and
    /// the Laplacian 2·3/(λ n0) Σ … of x² + y² + z² is 6, through the solver's own sums.
    #[test]
    fn operators_are_exact_on_the_cubic_lattice() {
        use crate::mps::kernel::lattice_n0_lambda_in;
        let l0 = 0.01;
        let re = 3.1 * l0;
        let (s, nb) = cube(l0, re + 0.4 * l0);
        assert!(s.three_d());
        let (n0, lambda) = lattice_n0_lambda_in(re, l0, 3);
        let (a, b, c) = (3.7, -1.3, 0.6);
        let phi = |k: usize| a * s.x[k] + b * s.y[k] + c * s.z[k] + 0.5;
        let r2 = |k: usize| s.x[k] * s.x[k] + s.y[k] * s.y[k] + s.z[k] * s.z[k];
        let mut checked = 0;
        for i in 0..s.len() {
            let q = [s.x[i] - 0.3, s.y[i] + 0.7, s.z[i] - 0.1].map(|v| v / l0);
            if q.iter().any(|&v| !(3.5..=8.5).contains(&v)) {
                continue;
            }
            let nb_i = nb.of(i);
            let n = number_density(Sse2, &s, nb_i, i, re, None);
            assert!((n - n0).abs() < 1e-12, "n = {n}, n0 = {n0}");
            let g = gradient_sum(Sse2, &s, nb_i, i, re, None, phi, phi(i)).map(|g| 3.0 / n0 * g);
            assert!(
                (g[0] - a).abs() < 1e-9 && (g[1] - b).abs() < 1e-9 && (g[2] - c).abs() < 1e-9,
                "{g:?}"
            );
            let l = laplacian_sum(Sse2, &s, nb_i, i, re, None, |j| [r2(j) - r2(i), 0.0, 0.0]);
            let lap = 6.0 / (lambda * n0) * l[0];
            assert!((lap - 6.0).abs() < 1e-9, "Laplacian {lap}, exact 6");
            checked += 1;
        }
        assert!(checked > 100, "{checked}");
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
        assert!((number_density(Sse2, &s, nb.of(i), i, re, None) - n0).abs() < 1e-12);
    }
}
