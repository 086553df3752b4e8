//! The energy bound of the hard-case checks: the kinetic energy of the fluid in the domain can be
//! at most the potential energy the fluid can release, E_p(0) − E_p,min(n), where E_p,min(n) is
//! the potential energy of the lowest state `n` fluid particles can take in the container.
//!
//! Why this bound and not E_p(0) − E_p(t) row by row: `series.csv` has no potential energy (the
//! checker would need every state), and the lowest state bounds E_p(t) from below for every state
//! at once, so E_k(t) ≤ E_p(0) − E_p(t) − D(t) ≤ E_p(0) − E_p,min for any dissipation D ≥ 0. It
//! is exact (nothing is a multiple or a margin): the lowest state is the `n` lowest sites of the
//! initial lattice (spacing l0, the initial fluid's offset from the walls) extended over the whole
//! container, the gate ignored (it only ever holds fluid higher). Fluid that left over a wall's top
//! took its energy with it and sat above every site, so a row with `particles_out` = k is bounded
//! with n = N − k. The elastic energy of a start that is already compressed is added to E_p(0):
//! Σ m e(n_i/n0), with the Tait law's e(r) = (B/ρ0)[(r^(γ−1) − 1)/(γ − 1) + 1/r − 1] (0 for a
//! lattice at n0, the thesis's start; the hydrostatic density of `numerics.boundary:
//! extrapolated`'s start stores it, and a tank at rest, already in its lowest state, can release
//! nothing else). Not included: the work of a lifting gate's no-slip face on the fluid (no term of
//! the run records it; the checker's figures say how far below the bound each case stays).

use crate::mps::Params;
use crate::state::{Kind, State};

/// The releasable energy of the initial fluid: `bound(n)` for `n` fluid particles left.
pub(super) struct Releasable {
    /// E_p(0) of the initial fluid above the reference, J/m.
    ep0: f64,
    /// Prefix sums of the lowest sites' potential energies above the reference: `lowest[n]` is
    /// E_p,min(n), J/m (empty when the potential has no lower bound: a periodic slope).
    lowest: Vec<f64>,
    /// Fluid particles at t = 0.
    pub n0: usize,
}

impl Releasable {
    /// E_p(0) − E_p,min(n), J/m (infinite when the potential is unbounded below).
    pub fn bound(&self, n: usize) -> f64 {
        match self.lowest.get(n.min(self.n0)) {
            Some(l) => self.ep0 - l,
            None => f64::INFINITY,
        }
    }
}

/// Offset of the lattice from the wall at `lo`: the first fluid coordinate `first`, stepped back by
/// l0 while it stays at least l0/2 from the wall.
fn offset(first: f64, lo: f64, l0: f64) -> f64 {
    let g = first - lo;
    let back = ((g - 0.5 * l0) / l0 + 1e-9).floor().max(0.0);
    g - back * l0
}

/// The Tait law's elastic energy per unit mass at the density ratio `r`, J/kg:
/// ∫_ρ0^ρ p/ρ'² dρ' = (B/ρ0)[(r^(γ−1) − 1)/(γ − 1) + 1/r − 1], B = ρ0 c0²/γ (0 at r = 1).
fn elastic(p: &Params, r: f64) -> f64 {
    if r == 1.0 {
        return 0.0;
    }
    let b_rho = p.c0 * p.c0 / p.gamma;
    let g1 = p.gamma - 1.0;
    let first = if g1 == 0.0 {
        r.ln()
    } else {
        (libm::pow(r, g1) - 1.0) / g1
    };
    b_rho * (first + 1.0 / r - 1.0)
}

/// The energy the fluid of `s0` can release (the bound of the module's text).
pub(super) fn releasable(p: &Params, s0: &State) -> Releasable {
    let fluid: Vec<usize> = (0..s0.len())
        .filter(|&i| s0.kind[i] == Kind::Fluid)
        .collect();
    let n0 = fluid.len();
    // Potential energy per unit mass is −g·r.
    let pot = |x: f64, y: f64| -(p.gravity[0] * x + p.gravity[1] * y);
    let m = p.rho * p.l0 * p.l0;
    if n0 == 0 || (p.period_x.is_some() && p.gravity[0] != 0.0) {
        return Releasable {
            ep0: 0.0,
            lowest: if n0 == 0 { vec![0.0] } else { vec![] },
            n0,
        };
    }
    let b = p.bounds;
    let l0 = p.l0;
    let xmin = fluid.iter().map(|&i| s0.x[i]).fold(f64::INFINITY, f64::min);
    let ymin = fluid.iter().map(|&i| s0.y[i]).fold(f64::INFINITY, f64::min);
    let (ox, oy) = (offset(xmin, b[0], l0), offset(ymin, b[2], l0));
    let x_hi = match p.period_x {
        Some(per) => b[0] + per - 0.5 * l0,
        None => b[1] - ox + 1e-9 * l0,
    };
    let nx = (((x_hi - b[0] - ox) / l0).floor() as usize + 1).max(1);
    let ny = ((((b[3] - oy + 1e-9 * l0) - b[2] - oy) / l0).floor() as usize + 1).max(1);
    let mut sites: Vec<f64> = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for k in 0..nx {
            sites.push(pot(b[0] + ox + k as f64 * l0, b[2] + oy + j as f64 * l0));
        }
    }
    sites.sort_by(f64::total_cmp);
    let e0: Vec<f64> = fluid.iter().map(|&i| pot(s0.x[i], s0.y[i])).collect();
    let reference = e0.iter().copied().fold(sites[0], f64::min);
    let ep0 = e0.iter().map(|e| m * (e - reference)).sum::<f64>()
        + fluid
            .iter()
            .map(|&i| m * elastic(p, s0.n[i] / p.n0_pnd))
            .sum::<f64>();
    let mut lowest = Vec::with_capacity(n0 + 1);
    let mut acc = 0.0;
    lowest.push(0.0);
    // A container with fewer sites than particles (it cannot be built so) keeps its top filled.
    for k in 0..n0 {
        acc += m * (sites[k.min(sites.len() - 1)] - reference);
        lowest.push(acc);
    }
    Releasable { ep0, lowest, n0 }
}

#[cfg(test)]
mod tests {
    use super::offset;

    /// The elastic energy is the integral of p/ρ²: against a midpoint sum, and 0 at n0.
    #[test]
    fn elastic_energy_integrates_the_tait_law() {
        let p = crate::mps::params::tests::hand_built([0.0, -9.81]);
        assert_eq!(super::elastic(&p, 1.0), 0.0);
        let r = 1.004;
        let b = p.rho * p.c0 * p.c0 / p.gamma;
        let k = 10_000;
        let sum: f64 = (0..k)
            .map(|j| {
                let rho = p.rho * (1.0 + (r - 1.0) * (j as f64 + 0.5) / k as f64);
                b * (libm::pow(rho / p.rho, p.gamma) - 1.0) / (rho * rho) * p.rho * (r - 1.0)
                    / k as f64
            })
            .sum();
        let e = super::elastic(&p, r);
        assert!((e / sum - 1.0).abs() < 1e-6, "{e} against {sum}");
    }

    #[test]
    fn lattice_offset_from_the_wall() {
        let l0 = 0.01;
        assert!((offset(0.005, 0.0, l0) - 0.005).abs() < 1e-15);
        assert!((offset(0.01, 0.0, l0) - 0.01).abs() < 1e-15);
        assert!((offset(0.035, 0.0, l0) - 0.005).abs() < 1e-12);
        assert!((offset(0.05, 0.0, l0) - 0.01).abs() < 1e-12);
    }
}
