//! The start from rest (physics.md §1.5). In WC-MPS the pressure is a function of the positions,
//! so a hydrostatic start needs the lattice itself at the Tait density of each depth: assigning
//! hydrostatic pressures to particles on an undeformed lattice does nothing (the first density
//! pass returns p ≈ 0 and every column sags and rings).
//!
//! The start is built in up to two stages. The run still uses [`Start::Lattice`] (see the
//! issue 14 branch report: the compressed start fixes the interior but, with uncompressed walls,
//! makes the water tank ring more); [`Start::Compressed`] and [`Start::Settled`] are opt-in:
//! 1. **Compression.** Each fluid column is compressed along the bed normal only (the x columns
//!    are kept) so that a particle's local bed-normal spacing s·l0 gives the Tait ratio of its
//!    hydrostatic pressure, n/n0 = (1 + p_h/B)^(1/γ), B = ρ c0²/γ. The relation n(s) is the
//!    solver's own lattice sum (spacing l0 along x, s·l0 along y), inverted numerically; it is
//!    close to n/n0 = 1/s (a one-direction compression, not (l0/l)² as for a uniform one).
//!    The particle count (the mass, ρ0 l0² each) is unchanged, so each particle's area becomes
//!    s·l0² = l0² ρ0/ρ and the free surface sits about g H²/(2 c0²) lower (0.5 % of H with the
//!    default c0); `fluid_area` stays the mass over ρ0, N l0².
//! 2. **Settling.** The walls are not compressed (a compressed bed would keep a spurious pressure
//!    after the fluid has gone), so the fluid next to them, and the wall rows whose pressure comes
//!    from their own number density, are not in equilibrium after step 1. The solver itself then
//!    runs with the gate closed (the lifting gate held, the instant gate and the water column's
//!    dam as a holding wall) and the fluid velocities damped at the rate 2 ω1, ω1 = π c0/(2 H)
//!    the column's slowest acoustic mode, for `SETTLE_PERIODS`/ω1 of simulated time. The settled
//!    positions and pressures are the state at t = 0; the holding wall is then taken out.

use super::{build, Scene};
use crate::config::CaseConfig;
use crate::mps::kernel::weight;
use crate::mps::{BlowUp, Boundary, Params, Simulation};
use crate::state::{Kind, ParticleSet, State};

/// How the fluid starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// The undeformed lattice with hydrostatic pressures assigned (the start before issue 14;
    /// still the default of `run::build_simulation`).
    Lattice,
    /// The lattice compressed to the Tait density of each depth, not settled.
    Compressed,
    /// Compressed, then settled with the gate closed.
    Settled,
}

/// Settling time in units of 1/ω1 (the amplitude left is about (1 + ω1 t) e^(−ω1 t)).
pub const SETTLE_PERIODS: f64 = 16.0;

/// n/n0 of a lattice spaced l0 along x and s·l0 along y, for a radius of `re` spacings.
fn lattice_ratio(s: f64, re: f64, n0: f64) -> f64 {
    let kx = re.ceil() as i64 + 1;
    let ky = (re / s).ceil() as i64 + 1;
    let mut n = 0.0;
    for i in -kx..=kx {
        for j in -ky..=ky {
            if i != 0 || j != 0 {
                let (dx, dy) = (i as f64, j as f64 * s);
                n += weight((dx * dx + dy * dy).sqrt(), re);
            }
        }
    }
    n / n0
}

/// The bed-normal spacing factor s whose lattice has n/n0 = `ratio` (≥ 1), by bisection.
pub fn spacing_factor(ratio: f64, re: f64, n0: f64) -> f64 {
    let (mut lo, mut hi) = (0.5, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if lattice_ratio(mid, re, n0) > ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Hydrostatic pressure at (x, y), Pa (0 above the surface).
fn p_hydro(p: &Params, surface: (f64, f64), x: f64, y: f64) -> f64 {
    let g = p.gravity;
    (p.rho * (g[0] * (x - surface.0) + g[1] * (y - surface.1))).max(0.0)
}

/// Compress the fluid columns of `set` along y to the Tait density of each depth (stage 1).
/// Particles are taken in the order the scene pushed them: column by column, bottom up.
pub fn compress(set: &mut ParticleSet, p: &Params, surface: (f64, f64)) {
    let (l0, re) = (p.l0, p.re_pnd / p.l0);
    let b = p.rho * p.c0 * p.c0 / p.gamma;
    let p_top = (0..set.x.len())
        .filter(|&i| set.kind[i] == Kind::Fluid)
        .map(|i| p_hydro(p, surface, set.x[i], 0.0))
        .fold(0.0, f64::max);
    if p_top <= 0.0 {
        return;
    }
    // s(p) tabulated on [0, p_top], linear in between.
    const K: usize = 256;
    let table: Vec<f64> = (0..=K)
        .map(|k| {
            let ph = p_top * k as f64 / K as f64;
            spacing_factor(libm::pow(1.0 + ph / b, 1.0 / p.gamma), re, p.n0_pnd)
        })
        .collect();
    let s_of = |ph: f64| {
        let f = (ph / p_top).clamp(0.0, 1.0) * K as f64;
        let k = (f.floor() as usize).min(K - 1);
        table[k] + (f - k as f64) * (table[k + 1] - table[k])
    };
    // y(η) = ∫0^η s(p_h(x, η')) dη', midpoint rule on l0/8 (s varies by ~1 % over the depth).
    const SUB: usize = 8;
    let (mut col_x, mut eta0, mut y0) = (f64::NAN, 0.0, 0.0);
    for i in 0..set.x.len() {
        if set.kind[i] != Kind::Fluid {
            continue;
        }
        let (x, eta) = (set.x[i], set.y[i]);
        if x != col_x || eta < eta0 {
            (col_x, eta0, y0) = (x, 0.0, 0.0);
        }
        let steps = (((eta - eta0) / l0) * SUB as f64).ceil().max(1.0) as usize;
        let h = (eta - eta0) / steps as f64;
        for k in 0..steps {
            let e = eta0 + (k as f64 + 0.5) * h;
            y0 += h * s_of(p_hydro(p, surface, x, e));
        }
        eta0 = eta;
        set.y[i] = y0;
    }
}

/// Settle `state` with the gate closed (stage 2); `h` is the column's height, m. Returns the
/// settled state, or the reason it could not settle.
fn settle(params: &Params, state: State, h: f64) -> Result<State, BlowUp> {
    let mut p = params.clone();
    p.gate_speed = 0.0;
    let omega = std::f64::consts::PI * p.c0 / (2.0 * h);
    let t_end = SETTLE_PERIODS / omega;
    let mut sim = Simulation::new(p, state);
    while sim.state.t < t_end - 1e-12 {
        sim.step(t_end)?;
        let s = &mut sim.state;
        let f = (-2.0 * omega * s.dt).exp();
        for i in 0..s.len() {
            if s.kind[i] == Kind::Fluid {
                s.u[i] *= f;
                s.v[i] *= f;
            }
        }
    }
    Ok(sim.state)
}

/// The simulation of a validated case at t = 0, started as `how` says.
pub fn simulation(c: &CaseConfig, how: Start) -> Simulation {
    let scene = build(c);
    let mut params = crate::resolve::params(c, &scene);
    let h = scene.h_max;
    let Scene {
        particles: mut set,
        mut pressure,
        surface_point,
        holding,
        ..
    } = scene;
    // The extrapolated treatment starts from the lattice at rest with the density of its
    // pressure (`hydrostatic_density`): neither compressed nor settled.
    let extrapolated = params.boundary == Boundary::Extrapolated;
    let how = if extrapolated { Start::Lattice } else { how };
    let settles = how == Start::Settled && h > 0.0 && params.gravity != [0.0, 0.0];
    if how != Start::Lattice {
        compress(&mut set, &params, surface_point);
    }
    if settles {
        let state = set.clone().into_state(pressure.clone(), params.n0_pnd);
        match settle(&params, state, h) {
            Ok(st) => {
                for i in 0..st.len() {
                    let id = st.id[i] as usize;
                    (set.x[id], set.y[id], pressure[id]) = (st.x[i], st.y[i], st.p[i]);
                }
            }
            Err(e) => params.adjusted.push(format!(
                "the start did not settle ({e}); it starts compressed but unsettled"
            )),
        }
    }
    if let Some(r) = holding {
        set.truncate(r.start as usize);
        pressure.truncate(r.start as usize);
    }
    let mut state = set.into_state(pressure, params.n0_pnd);
    if extrapolated {
        hydrostatic_density(&params, &mut state);
    }
    Simulation::new(params, state)
}

/// The fluid's number density from its pressure by the inverse of the Tait law,
/// n/n0 = (1 + p/B)^(1/γ), B = ρ0 c0²/γ (DualSPHysics's `rhopgradient`): with the continuity
/// density of `Boundary::Extrapolated` the undeformed lattice then starts at the hydrostatic
/// pressure of each depth (the lattice need not be compressed).
pub fn hydrostatic_density(p: &Params, st: &mut State) {
    let b = p.rho * p.c0 * p.c0 / p.gamma;
    for i in 0..st.len() {
        if st.kind[i] == Kind::Fluid {
            st.n[i] = p.n0_pnd * libm::pow(1.0 + st.p[i] / b, 1.0 / p.gamma);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mps::kernel::lattice_n0_lambda;

    /// The inverse is exact on the solver's own lattice sum. (Measured, not asserted: a
    /// one-direction compression is stiffer than the continuum's n/n0 = 1/s, with
    /// 1 − s ≈ 0.77 (1 − 1/r) at r = 1.001 … 1.01 for re = 3.1 l0.)
    #[test]
    fn spacing_factor_inverts_the_lattice_sum() {
        let re = 3.1;
        let (n0, _) = lattice_n0_lambda(re, 1.0);
        assert!((spacing_factor(1.0, re, n0) - 1.0).abs() < 1e-12);
        for r in [1.001, 1.01, 1.03] {
            let s = spacing_factor(r, re, n0);
            assert!((lattice_ratio(s, re, n0) - r).abs() < 1e-12);
            assert!(
                s < 1.0 && s > 1.0 / r - 0.5 * (1.0 - 1.0 / r),
                "r = {r}: s = {s}"
            );
        }
    }
}
