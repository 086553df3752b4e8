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
    // One loop per kind of x, so that the plain one tests nothing per pair.
    match per {
        None => within(s, nbrs, i, re, |dx| dx, f),
        Some(p) => within(s, nbrs, i, re, |dx| wrap_dx(dx, Some(p)), f),
    }
}

/// `for_each_within` with the minimum image `wrap`.
#[inline(always)]
fn within(
    s: &State,
    nbrs: &[u32],
    i: usize,
    re: f64,
    wrap: impl Fn(f64) -> f64,
    mut f: impl FnMut(usize, f64, f64, f64, f64),
) {
    let (xs, ys) = (&s.x[..], &s.y[..s.x.len()]);
    let (xi, yi) = (xs[i], ys[i]);
    let inv = 1.0 / re;
    // Branch-free: candidates beyond re get w = 0 and contribute nothing. Coincident particles
    // (r = 0) are kept off the division by the floor on r².
    let pair = |j: usize| {
        let dx = wrap(xs[j] - xi);
        let dy = ys[j] - yi;
        (dx, dy, (dx * dx + dy * dy).max(1e-300))
    };
    let weight = |r2: f64| {
        let q = (1.0 - r2.sqrt() * inv).max(0.0);
        q * q * q
    };
    // Two candidates at a time, so that their square roots share one packed instruction (the
    // same bits as two scalar ones); `f` still sees them one after the other, in list order.
    let mut two = nbrs.chunks_exact(2);
    for c in &mut two {
        let (j0, j1) = (c[0] as usize, c[1] as usize);
        let ((dx0, dy0, a), (dx1, dy1, b)) = (pair(j0), pair(j1));
        let (w0, w1) = (weight(a), weight(b));
        f(j0, dx0, dy0, a, w0);
        f(j1, dx1, dy1, b, w1);
    }
    for &j in two.remainder() {
        let j = j as usize;
        let (dx, dy, r2) = pair(j);
        f(j, dx, dy, r2, weight(r2));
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

/// Morris et al. (1997) no-slip factor for fluid particle i and boundary particle j (dx, dy =
/// r_j − r_i): the ghost velocity is extrapolated through the wall line so that
/// u_j − u_i = β (u_wall − u_i), β = min(β_max, 1 + d_j/d_i), with d_j the depth of j behind the
/// line and d_i the distance of i in front of it (floored at `tiny`).
#[inline(always)]
pub fn morris_beta(s: &State, j: usize, dx: f64, dy: f64, bmax: f64, tiny: f64) -> f64 {
    let di = (-dx * s.nx[j] - dy * s.ny[j]) - s.depth[j];
    (1.0 + s.depth[j] / di.max(tiny)).min(bmax)
}

/// The smallest pressure among i and its neighbours within `re` (the repulsive form's p̂_i).
#[inline(always)]
pub fn min_pressure(s: &State, nbrs: &[u32], i: usize, re: f64, per: Option<f64>) -> f64 {
    let mut m = s.p[i];
    for_each_within(s, nbrs, i, re, per, |j, _, _, _, w| {
        if w > 0.0 {
            m = m.min(s.p[j]);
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
