//! The resolved numerics of a case: every constant the solver uses, derived once from the
//! configuration and the scene, in SI units.

use super::kernel::lattice_n0_lambda;
use crate::config::{CaseConfig, PressureGradient, ViscousScheme, WallCondition};
use crate::scene::{Scene, G};

/// Resolved parameters (SI units; radii in metres).
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Particle spacing l0, m.
    pub l0: f64,
    /// Reference density ρ0, kg/m³.
    pub rho: f64,
    /// Kinematic viscosity ν, m²/s.
    pub nu: f64,
    /// Numerical sound speed c0, m/s.
    pub c0: f64,
    /// Whether c0 was chosen from the scene (true) or given.
    pub c0_auto: bool,
    /// Radii of the number density, gradient and Laplacian, m.
    pub re_pnd: f64,
    pub re_grad: f64,
    pub re_lap: f64,
    /// Neighbour-list reach (largest radius + skin), m.
    pub reach: f64,
    /// Verlet skin, m.
    pub skin: f64,
    /// Lattice n0 for each radius, and λ of the Laplacian radius (m²).
    pub n0_pnd: f64,
    pub n0_grad: f64,
    pub n0_lap: f64,
    pub lambda: f64,
    /// Free-surface threshold β.
    pub beta: f64,
    /// Tait exponent γ.
    pub gamma: f64,
    /// Clip negative pressure.
    pub clip: bool,
    pub pressure_gradient: PressureGradient,
    pub wall: WallCondition,
    /// Morris β_max for the no-slip ghost velocity extrapolation.
    pub wall_extrapolation_max: f64,
    /// Implicit viscosity (conjugate gradients) instead of explicit.
    pub implicit: bool,
    pub implicit_tolerance: f64,
    pub implicit_max_iterations: u32,
    /// Side-wall friction coefficient 12 ν / W², 1/s (0 when no canal width is given).
    pub side_wall_drag: f64,
    /// Gravity in the bed frame, m/s².
    pub gravity: [f64; 2],
    /// Extra body force per unit mass, m/s².
    pub body_force: [f64; 2],
    /// Period along x, m.
    pub period_x: Option<f64>,
    /// Gate speed along the bed normal, m/s.
    pub gate_speed: f64,
    /// Gate lift height, m: the gate stops once lifted this far.
    pub gate_lift: f64,
    /// Courant number and the constant parts of the time-step limits.
    pub cfl: f64,
    /// Viscous limit C l0²/ν, s (infinite when ν = 0).
    pub dt_viscous: f64,
    pub force_coef: f64,
    pub dt_max: f64,
    /// A fixed time step that overrides every limit, s (for tests and studies).
    pub dt_fixed: Option<f64>,
    /// Collision model (None when off): (trigger distance m, restitution).
    pub collision: Option<(f64, f64)>,
    /// Container interior [x_min, x_max, y_min, y_max], m.
    pub bounds: [f64; 4],
    /// Initial fluid area per unit width, m².
    pub fluid_area: f64,
    /// Scene lengths moved onto the particle lattice, as printed at the start of a run.
    pub adjusted: Vec<String>,
}

/// `numerics.viscosity: auto` takes implicit viscosity when the explicit viscous limit is this many
/// times below the acoustic limit at rest. Measured break-even in the convergence campaign (one
/// thread per case, 2-core machine): ratio 2.8 (l0 = 0.01 m) gave 0.88-0.98x, ratio 3.9
/// (l0 = 0.00714 m) 1.07-1.23x, ratio 5.6 (l0 = 0.005 m) 1.58-1.70x.
pub const AUTO_IMPLICIT_RATIO: f64 = 3.5;

impl Params {
    /// Resolve from a validated case and its built scene.
    pub fn new(c: &CaseConfig, scene: &Scene) -> Params {
        let n = &c.numerics;
        let l0 = n.spacing;
        let (n0_pnd, _) = lattice_n0_lambda(n.re_pnd * l0, l0);
        let (n0_grad, _) = lattice_n0_lambda(n.re_grad * l0, l0);
        let (n0_lap, lambda) = lattice_n0_lambda(n.re_lap * l0, l0);
        let nu = c.fluid.nu();
        let c0_auto = n.c0.is_none();
        let c0 = n.c0.unwrap_or_else(|| {
            // The cheapest c0 that keeps the density error under 1 %: Δρ/ρ ≈ max(g H, u²)/c0².
            let v = (G * scene.h_max).sqrt().max(scene.u_ref);
            (10.0 * v).max(1e-3)
        });
        let re_max = n.re_pnd.max(n.re_grad).max(n.re_lap) * l0;
        let dt_viscous = if nu > 0.0 {
            n.viscous_coef * l0 * l0 / nu
        } else {
            f64::INFINITY
        };
        let implicit = nu > 0.0
            && match n.viscosity {
                ViscousScheme::Explicit => false,
                ViscousScheme::Implicit => true,
                ViscousScheme::Auto => AUTO_IMPLICIT_RATIO * dt_viscous < n.cfl * l0 / c0,
            };
        Params {
            l0,
            rho: c.fluid.density,
            nu,
            c0,
            c0_auto,
            re_pnd: n.re_pnd * l0,
            re_grad: n.re_grad * l0,
            re_lap: n.re_lap * l0,
            reach: re_max + n.skin * l0,
            skin: n.skin * l0,
            n0_pnd,
            n0_grad,
            n0_lap,
            lambda,
            beta: n.beta,
            gamma: n.gamma,
            clip: n.clip_negative_pressure,
            pressure_gradient: n.pressure_gradient,
            wall: n.wall,
            wall_extrapolation_max: n.wall_extrapolation_max,
            implicit,
            implicit_tolerance: n.implicit_tolerance,
            implicit_max_iterations: n.implicit_max_iterations,
            side_wall_drag: c.scene.canal_width.map_or(0.0, |w| 12.0 * nu / (w * w)),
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
            bounds: scene.bounds,
            fluid_area: scene.fluid_area,
            adjusted: scene.adjusted.clone(),
        }
    }

    /// Gate displacement along the bed normal at time t, m (lifted at `gate_speed`, then held).
    pub fn gate_displacement(&self, t: f64) -> f64 {
        (self.gate_speed * t).min(self.gate_lift)
    }

    /// Acoustic limit C l0 / (c0 + v), s.
    pub fn dt_acoustic(&self, v_max: f64) -> f64 {
        self.cfl * self.l0 / (self.c0 + v_max)
    }

    /// Tait equation of state, Pa, for the density ratio `r` = n/n0.
    #[inline(always)]
    pub fn eos(&self, r: f64) -> f64 {
        let b = self.rho * self.c0 * self.c0 / self.gamma;
        let pow = if self.gamma == 7.0 {
            let r2 = r * r;
            r2 * r2 * r2 * r
        } else {
            r.powf(self.gamma)
        };
        let p = b * (pow - 1.0);
        if self.clip {
            p.max(0.0)
        } else {
            p
        }
    }
}
