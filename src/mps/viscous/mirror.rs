//! The viscous term at a free-slip plane of a 3D scene (the symmetry plane, free-slip side walls;
//! `Params::mirror_z`): the plane's own particles are left out of the Laplacian and the fluid's
//! mirror image across the plane takes their place. A neighbour j at r_j is seen a second time
//! at r_j* = (x_j, y_j, 2 z_P − z_j) with the velocity R u_j = (u_j, v_j, −w_j); a fluid
//! particle sees its own image too, and a no-slip boundary particle's image keeps its Morris
//! factor with the reflected normal. This is the exact free-slip condition (∂u/∂z = ∂v/∂z = 0,
//! w = 0 at the plane) with every curvature of the flow: the plane's particles alone give only
//! the normal part of u_j − u_i, which left out the mirrored fluid's share of ∂²u/∂y² (a 3D
//! Poiseuille flow between free-slip side walls 10.5 % fast on the centre line).
//!
//! An image is within re of i only if j is, so i's own list is enough. A particle within re of
//! both planes sees one image across each; two reflections (a shift of twice the width W) are at
//! least W + l0 away from it, beyond re for the shipped radii (re_lap = 3.1 l0) at the narrowest
//! width allowed, 3 l0 (`config::validate`), so they are left out.

use crate::mps::kernel::weight;
use crate::mps::neighbours::{wrap_dx, Neighbours};
use crate::mps::Params;
use crate::state::State;

/// An image seen by a fluid particle.
#[derive(Debug, Clone, Copy)]
pub struct Image {
    /// The neighbour's slot (i itself for its own image).
    pub j: usize,
    /// Its weight at the image's distance (radius re_lap), > 0.
    pub w: f64,
    /// A boundary neighbour's Morris no-slip factor (1 for fluid: the image's velocity is the
    /// reflected velocity itself).
    pub beta: f64,
    /// Whether j is fluid (an unknown of the implicit solve).
    pub fluid: bool,
    /// A boundary neighbour's wall normal reflected, (nx, ny, −nz) (for a free-slip
    /// `numerics.wall`); zero for fluid.
    pub n: [f64; 3],
}

/// `f(image)` for every image within `re_lap` of fluid particle i, plane by plane, i's own image
/// first, then its list in order. Nothing for a particle farther than re from every plane (and
/// nothing in 2D, where there are no planes).
#[inline]
pub fn for_each_image(p: &Params, s: &State, nb: &Neighbours, i: usize, mut f: impl FnMut(Image)) {
    let (re, per) = (p.re_lap, p.period_x);
    let (bmax, tiny) = (p.wall_extrapolation_max, 1e-3 * p.l0);
    let fluid_end = nb.split(i).0.len();
    for &zp in &p.mirror_z {
        if (s.z[i] - zp).abs() >= re {
            continue;
        }
        let list = nb.of(i);
        let all = std::iter::once(usize::MAX).chain(list.iter().map(|&j| j as usize));
        for (m, j) in all.enumerate() {
            let (j, fluid) = if m == 0 {
                (i, true)
            } else {
                (j, m - 1 < fluid_end)
            };
            if !fluid && s.slip[j] {
                continue;
            }
            let dx = wrap_dx(s.x[j] - s.x[i], per);
            let dy = s.y[j] - s.y[i];
            let dz = 2.0 * zp - s.z[j] - s.z[i];
            let w = weight((dx * dx + dy * dy + dz * dz).sqrt(), re);
            if w <= 0.0 {
                continue;
            }
            let (beta, n) = if fluid {
                (1.0, [0.0; 3])
            } else {
                // The image's wall line: its normal reflected, (nx, ny, −nz).
                let along = -(dx * s.nx[j] + dy * s.ny[j] - dz * s.nz[j]);
                let di = (along - s.depth[j]).max(tiny);
                let n = [s.nx[j], s.ny[j], -s.nz[j]];
                ((1.0 + s.depth[j] / di).min(bmax), n)
            };
            f(Image {
                j,
                w,
                beta,
                fluid,
                n,
            });
        }
    }
}
