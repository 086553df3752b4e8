//! The resolved numerics as text: printed by `wcmps check` and at the start of a run.

use crate::mps::Simulation;
use crate::state::Kind;

/// Human-readable resolved numerics, printed by `wcmps check` and at the start of a run.
pub fn describe(sim: &Simulation) -> String {
    let p = &sim.params;
    let s = &sim.state;
    let l0 = p.l0;
    let count = |k: Kind| s.count(k);
    let gate = count(Kind::GateWall) + count(Kind::GateGhost);
    let active = sim.nb.active.iter().filter(|&&a| a).count() - count(Kind::Fluid);
    let mut out = String::new();
    let mut line = |t: String| {
        out.push_str(&t);
        out.push('\n');
    };
    line(format!("spacing l0            {l0} m"));
    if let Some(zc) = p.centreline_z {
        let [z0, z1] = p.bounds_z;
        line(format!(
            "dimensions            3: z across, [{z0}, {z1:.6}] m between the side walls, the \
             centreline at z = {zc:.6} m (its front: series.csv front_x_centreline)"
        ));
    }
    for a in &p.adjusted {
        line(format!("note                  {a}"));
    }
    line(format!(
        "radii re (pnd/grad/lap) {:.3} / {:.3} / {:.3} l0; skin {:.2} l0",
        p.re_pnd / l0,
        p.re_grad / l0,
        p.re_lap / l0,
        p.skin / l0
    ));
    line(format!(
        "n0 (pnd/grad/lap)     {:.5} / {:.5} / {:.5}",
        p.n0_pnd, p.n0_grad, p.n0_lap
    ));
    line(format!(
        "lambda                {:.5} l0^2",
        p.lambda / (l0 * l0)
    ));
    if p.semi_implicit() {
        let e = &p.ppe;
        line(format!(
            "pressure              semi-implicit (Poisson equation by conjugate gradients; no \
             sound speed, dt = min(C l0/|u|max, force, growth x {}))",
            e.dt_growth
        ));
        line(format!(
            "PPE                   relaxation {}, compressibility {:.2e} 1/Pa, tolerance {:.1e}; \
             surface: n* < {} n0 and fewer than {} of the lattice's neighbours",
            e.relaxation,
            e.compressibility,
            e.tolerance,
            e.surface_threshold,
            e.surface_count_ratio
        ));
    } else {
        line(format!(
            "c0                    {:.3} m/s ({})",
            p.c0,
            if p.c0_auto {
                "chosen from the scene: 10 x max(sqrt(g H_max), speed scale)"
            } else {
                "given"
            }
        ));
    }
    line(format!("nu                    {:.6e} m^2/s", p.nu));
    if !p.semi_implicit() {
        line(format!(
            "dt acoustic (at rest) {:.4e} s",
            p.dt_acoustic(0.0)
        ));
    }
    line(format!("dt viscous            {:.4e} s", p.dt_viscous));
    line(format!(
        "viscosity             {}",
        if p.nu == 0.0 {
            "none"
        } else if p.implicit && p.semi_implicit() {
            "implicit (conjugate gradients; no viscous dt limit; the semi-implicit pressure's \
             default, explicit is refused with it)"
        } else if p.implicit {
            "implicit (conjugate gradients; no viscous dt limit)"
        } else {
            "explicit"
        }
    ));
    line(format!(
        "pair loops            {}",
        if p.dims == 3 {
            "3D: scalar weights, two candidates per call (the packed SSE2 and AVX weights are 2D's)"
        } else {
            crate::mps::simd::describe(p.avx)
        }
    ));
    let g = (p.gravity[0].powi(2) + p.gravity[1].powi(2)).sqrt();
    if g > 0.0 {
        let c = if p.semi_implicit() {
            p.ppe.gravity_coef
        } else {
            p.force_coef
        };
        line(format!(
            "dt force (at rest)    {:.4e} s",
            c * (l0 / g).sqrt()
        ));
    }
    line(format!(
        "particles             {} fluid, {} wall, {} ghost, {} gate ({} boundary in reach of fluid)",
        count(Kind::Fluid),
        count(Kind::Wall),
        count(Kind::Ghost),
        gate,
        active
    ));
    line(format!(
        "fluid area            {:.6} m^2 per unit width",
        p.fluid_area
    ));
    out
}
