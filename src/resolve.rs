//! Config → parameters: the one step that turns a validated case and its built scene into the
//! solver's [`Params`]. It sits outside `mps`, so the solver knows nothing of case files.

use crate::config::{CaseConfig, PressureScheme, SceneKind};
use crate::mps::kernel::lattice_n0_lambda_in;
use crate::mps::params::{default_c0, DENSITY_DIFFUSION};
use crate::mps::side_wall::SideWall;
use crate::mps::Params;
use crate::scene::Scene;

/// The scene's start notes, with a warning when the case takes the experimental `extrapolated`
/// boundary treatment.
fn experimental_note(c: &CaseConfig, notes: &[String]) -> Vec<String> {
    let mut out = notes.to_vec();
    if c.numerics.boundary == crate::config::Boundary::Extrapolated {
        out.push(
            "numerics.boundary = extrapolated is experimental: it holds a still tank on a \
             level bed and passes the dam-break checks, but a reservoir on a sloping bed creeps \
             and a step costs 1.6-1.7 times the thesis's (docs/method.md)"
                .to_string(),
        );
    }
    out
}

/// The free-slip planes of a 3D scene (m): the symmetry plane at the built half width's edge,
/// both side walls when they are free-slip ([`crate::scene::free_side_walls`]); none in 2D.
fn mirror_planes(c: &CaseConfig, dims: usize, [z0, z1]: [f64; 2]) -> Vec<f64> {
    if dims != 3 {
        return Vec::new();
    }
    let free_sides = crate::scene::free_side_walls(c);
    let symmetry = c.scene.symmetry == Some(true);
    match (free_sides, symmetry) {
        (true, _) => vec![z0, z1],
        (false, true) => vec![z1],
        (false, false) => Vec::new(),
    }
}

/// Resolve the solver's parameters from a validated case and its built scene (SI units).
pub fn params(c: &CaseConfig, scene: &Scene) -> Params {
    let n = &c.numerics;
    let l0 = n.spacing;
    let dims = if c.scene.three_d() { 3 } else { 2 };
    let (n0_pnd, _) = lattice_n0_lambda_in(n.re_pnd * l0, l0, dims);
    let (n0_grad, lambda_grad) = lattice_n0_lambda_in(n.re_grad * l0, l0, dims);
    let (n0_lap, lambda) = lattice_n0_lambda_in(n.re_lap * l0, l0, dims);
    let nu = c.fluid.nu();
    let c0_auto = n.c0.is_none();
    let c0 = n.c0.unwrap_or_else(|| default_c0(scene.h_max, scene.u_ref));
    let re_max = n.re_pnd.max(n.re_grad).max(n.re_lap) * l0;
    let dt_viscous = if nu > 0.0 {
        n.viscous_coef * l0 * l0 / nu
    } else {
        f64::INFINITY
    };
    // With the semi-implicit pressure there is no acoustic limit: `auto` takes implicit.
    let semi = n.pressure == PressureScheme::SemiImplicit;
    let dt_acoustic = if semi { f64::INFINITY } else { n.cfl * l0 / c0 };
    let implicit = n.viscosity().is_implicit(nu, dt_viscous, dt_acoustic);
    Params {
        dims,
        l0,
        rho: c.fluid.density,
        nu,
        c0,
        c0_auto,
        re_pnd: n.re_pnd * l0,
        re_grad: n.re_grad * l0,
        re_lap: n.re_lap * l0,
        reach: re_max + n.skin() * l0,
        skin: n.skin() * l0,
        n0_pnd,
        n0_grad,
        n0_lap,
        lambda,
        beta: n.beta,
        gamma: n.gamma,
        clip: n.clip_negative_pressure,
        pressure: n.pressure,
        ppe: n.ppe,
        pressure_gradient: n.pressure_gradient(),
        wall: n.wall,
        boundary: n.boundary,
        density_diffusion: n.density_diffusion.unwrap_or(DENSITY_DIFFUSION),
        lambda_grad,
        wall_extrapolation_max: n.wall_extrapolation_max,
        implicit,
        implicit_tolerance: n.implicit_tolerance,
        implicit_max_iterations: n.implicit_max_iterations,
        // In 3D the side walls are walls of particles, not a drag.
        side_wall: c
            .scene
            .canal_width
            .filter(|_| dims == 2)
            .map(|width| SideWall {
                width,
                // Between two plates the fluid area per unit length is twice the open-channel depth.
                depth_factor: if c.scene.kind == SceneKind::Channel {
                    0.5
                } else {
                    1.0
                },
            }),
        gravity: scene.gravity,
        body_force: scene.body_force,
        period_x: scene.period_x,
        gate_speed: scene.gate_speed,
        gate_lift: scene.gate_lift,
        cfl: n.cfl,
        dt_viscous: if implicit { f64::INFINITY } else { dt_viscous },
        force_coef: n.force_coef,
        dt_max: n.dt_max.unwrap_or(f64::INFINITY),
        dt_fixed: n.dt_fixed,
        collision: n
            .collision
            .then_some((n.collision_distance * l0, n.collision_restitution)),
        min_distance: n.min_distance() * l0,
        bounds: scene.bounds,
        bounds_z: scene.bounds_z,
        centreline_z: (dims == 3).then(|| {
            let [z0, z1] = scene.bounds_z;
            if c.scene.symmetry == Some(true) {
                z1
            } else {
                0.5 * (z0 + z1)
            }
        }),
        mirror_z: mirror_planes(c, dims, scene.bounds_z),
        wall_top: scene.wall_top,
        fluid_area: scene.fluid_area,
        adjusted: experimental_note(c, &scene.adjusted),
        avx: crate::mps::simd::avx_allowed(),
    }
}
