//! What the series and profiles report about a state.

use crate::mps::Params;
use crate::state::{Kind, State};

/// One row of the series.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostics {
    /// Surge front along the bed from the back wall, m: the nose of the smoothed depth, continuous
    /// and below one spacing ([`crate::analysis::front`]; NaN for periodic channels).
    pub front_x: f64,
    /// The particle front, m: the furthest near-bed fluid particle joined to the main body, plus
    /// l0/2 ([`front_x`]; moves in steps of l0; NaN for periodic channels).
    pub front_x_particle: f64,
    /// Largest fluid speed, m/s.
    pub max_speed: f64,
    /// Kinetic energy per unit width, J/m.
    pub kinetic_energy: f64,
    /// Fluid area per unit width from the particles' number densities, m².
    pub fluid_volume: f64,
    /// Fluid particles on the free surface.
    pub n_surface: usize,
    /// Largest fluid pressure, Pa.
    pub max_pressure: f64,
    /// Compression of the fluid's interior (non-surface) particles, ρ/ρ0 − 1 = n/n0 − 1 where
    /// positive (the part the equation of state turns into pressure; the deficit of particles
    /// near the free surface is not a compression): the mean over them, and the largest.
    pub density_error_mean: f64,
    pub density_error_max: f64,
}

/// The surge front: the furthest fluid particle within three spacings of the bed that is joined
/// to the main body by near-bed particles no more than one radius apart (so a lone splashed
/// particle does not move it), plus half a spacing (the particle's own extent). Metres from the
/// back wall; NaN when there is no fluid near the bed.
pub fn front_x(s: &State, l0: f64, gap: f64) -> f64 {
    let mut xs: Vec<f64> = (0..s.len())
        .filter(|&i| s.kind[i] == Kind::Fluid && s.y[i] < 3.0 * l0)
        .map(|i| s.x[i])
        .collect();
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_by(f64::total_cmp);
    let mut front = xs[0];
    for &x in &xs[1..] {
        if x - front > gap {
            break;
        }
        front = x;
    }
    front + 0.5 * l0
}

/// Bed-normal depth h(x) from the fluid area in bins of width `bin` from x = 0 to `x_max`:
/// returns (bin centres, depths), m.
pub fn depth_profile(s: &State, l0: f64, bin: f64, x_max: f64) -> (Vec<f64>, Vec<f64>) {
    let nb = (x_max / bin).ceil().max(1.0) as usize;
    let mut h = vec![0.0; nb];
    for i in 0..s.len() {
        if s.kind[i] != Kind::Fluid {
            continue;
        }
        let b = (s.x[i] / bin).floor();
        if b >= 0.0 && (b as usize) < nb {
            h[b as usize] += l0 * l0 / bin;
        }
    }
    let xc = (0..nb).map(|k| (k as f64 + 0.5) * bin).collect();
    (xc, h)
}

impl Diagnostics {
    /// Measure a state.
    pub fn of(s: &State, p: &Params) -> Diagnostics {
        // Per unit width: a particle's area in 2D, its volume over the width in 3D.
        let a = if s.three_d() {
            p.l0 * p.l0 * p.l0 / (p.bounds_z[1] - p.bounds_z[0])
        } else {
            p.l0 * p.l0
        };
        let (mut ke, mut vol, mut ns, mut vmax, mut pmax) = (0.0, 0.0, 0, 0.0f64, 0.0f64);
        let (mut dsum, mut dmax, mut interior) = (0.0, 0.0f64, 0usize);
        for i in 0..s.len() {
            if s.kind[i] != Kind::Fluid {
                continue;
            }
            let mut v2 = s.u[i] * s.u[i] + s.v[i] * s.v[i];
            if s.three_d() {
                v2 += s.w[i] * s.w[i];
            }
            ke += 0.5 * p.rho * a * v2;
            vmax = vmax.max(v2.sqrt());
            pmax = pmax.max(s.p[i]);
            if s.surface[i] {
                ns += 1;
                vol += a;
            } else {
                vol += a * p.n0_pnd / s.n[i];
                let e = (s.n[i] / p.n0_pnd - 1.0).max(0.0);
                dsum += e;
                dmax = dmax.max(e);
                interior += 1;
            }
        }
        let periodic = p.period_x.is_some();
        Diagnostics {
            front_x: if periodic {
                f64::NAN
            } else {
                super::front::front(s, p.l0)
            },
            front_x_particle: if periodic {
                f64::NAN
            } else {
                front_x(s, p.l0, p.re_pnd)
            },
            max_speed: vmax,
            kinetic_energy: ke,
            fluid_volume: vol,
            n_surface: ns,
            max_pressure: pmax,
            density_error_mean: if interior > 0 {
                dsum / interior as f64
            } else {
                0.0
            },
            density_error_max: dmax,
        }
    }
}
