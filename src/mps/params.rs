//! The resolved numerics of a case: every constant the solver uses, in SI units. `Params` is a
//! plain struct: `crate::resolve::params` derives it from a case and its scene, and a test can
//! build one by hand.

use super::schemes::{Boundary, PressureGradient, PressureScheme, WallCondition};
use serde::{Deserialize, Serialize};

/// Standard gravity, m/s².
pub const G: f64 = 9.81;

/// The default sound speed c0, m/s: the cheapest that keeps the density error under 1 %,
/// Δρ/ρ ≈ max(g H, u²)/c0², for a scene of fluid depth `h_max` (m) and speed scale `u_ref` (m/s).
pub fn default_c0(h_max: f64, u_ref: f64) -> f64 {
    let v = (G * h_max).sqrt().max(u_ref);
    (10.0 * v).max(1e-3)
}

/// The density diffusion's δ a case with `numerics.boundary: extrapolated` gets when it names
/// none (dimensionless). The δ-SPH value 0.1 (Antuono et al., DualSPHysics's DDT) was measured too
/// weak here: the still water tank (l0 = 0.01 m) grew a surface mode and blew up at 1.69 s; with
/// 0.5 it stays within 3e-6 m/s over 10 s.
pub const DENSITY_DIFFUSION: f64 = 0.5;

/// Resolved parameters (SI units; radii in metres).
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Dimensions of the scene, 2 or 3 (the d of the operators' d/n0 and 2d/(λ n0)).
    pub dims: usize,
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
    /// Radius of the number density, m.
    pub re_pnd: f64,
    /// Radius of the pressure gradient, m.
    pub re_grad: f64,
    /// Radius of the viscous Laplacian, m.
    pub re_lap: f64,
    /// Neighbour-list reach (largest radius + skin), m.
    pub reach: f64,
    /// Verlet skin, m.
    pub skin: f64,
    /// Lattice particle number density n0 of the number-density radius (dimensionless).
    pub n0_pnd: f64,
    /// Lattice n0 of the gradient radius (dimensionless).
    pub n0_grad: f64,
    /// Lattice n0 of the Laplacian radius (dimensionless).
    pub n0_lap: f64,
    /// Laplacian model constant λ of the Laplacian radius, m².
    pub lambda: f64,
    /// Free-surface threshold β (dimensionless): n* < β n0 is on the surface.
    pub beta: f64,
    /// Tait exponent γ (dimensionless).
    pub gamma: f64,
    /// Clip negative pressures to zero.
    pub clip: bool,
    /// How the pressure is found: equation of state or Poisson equation.
    pub pressure: PressureScheme,
    /// The pressure Poisson equation's parameters (used by the semi-implicit scheme only).
    pub ppe: Ppe,
    /// Pressure-gradient form.
    pub pressure_gradient: PressureGradient,
    /// Velocity condition on walls.
    pub wall: WallCondition,
    /// Wall and free-surface treatment (and how the fluid's density is found).
    pub boundary: Boundary,
    /// `Boundary::Extrapolated`: the density diffusion's coefficient δ (dimensionless).
    pub density_diffusion: f64,
    /// Laplacian model constant λ of the gradient radius, m² (the density diffusion's
    /// Laplacian sums the gradient's pairs).
    pub lambda_grad: f64,
    /// Morris β_max for the no-slip ghost velocity extrapolation (dimensionless).
    pub wall_extrapolation_max: f64,
    /// Implicit viscosity (conjugate gradients) instead of explicit.
    pub implicit: bool,
    /// Implicit viscosity: conjugate-gradient tolerance on the residual relative to the
    /// right-hand side (dimensionless).
    pub implicit_tolerance: f64,
    /// Implicit viscosity: most conjugate-gradient iterations per step.
    pub implicit_max_iterations: u32,
    /// Side-wall friction of a canal of finite width (None: none, and no cost): a drag −ν κ(h) u
    /// with κ from the local depth (see [`side_wall`](super::side_wall)).
    pub side_wall: Option<SideWall>,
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
    /// Courant number C of the acoustic limit Δt ≤ C l0/(c0 + |u|max) (dimensionless).
    pub cfl: f64,
    /// Viscous limit C l0²/ν, s (infinite when ν = 0 or the viscosity is implicit).
    pub dt_viscous: f64,
    /// Coefficient C of the force limit Δt ≤ C √(l0/|a|max) (dimensionless).
    pub force_coef: f64,
    /// Largest time step, s (infinite when not capped).
    pub dt_max: f64,
    /// A fixed time step that overrides every limit, s (for tests and studies).
    pub dt_fixed: Option<f64>,
    /// Collision model (None when off): (trigger distance m, restitution, dimensionless).
    pub collision: Option<(f64, f64)>,
    /// Smallest distance between particles, m (0: off; `mps::separation`).
    pub min_distance: f64,
    /// Container interior [x_min, x_max, y_min, y_max], m.
    pub bounds: [f64; 4],
    /// 3D: the interior between the side walls [z_min, z_max], m (2D: unbounded).
    pub bounds_z: [f64; 2],
    /// 3D: the centreline plane z, m (the symmetry plane with `scene.symmetry`); None in 2D.
    pub centreline_z: Option<f64>,
    /// 3D: the free-slip planes z = const (m) whose particles the viscous term replaces by the
    /// fluid's mirror image (`mps::viscous::mirror`): the symmetry plane, free-slip side walls.
    pub mirror_z: Vec<f64>,
    /// Height of the end walls' tops above the bed, m (infinite without end walls): a fluid
    /// particle leaving [x_min, x_max] above it went over a wall and leaves the simulation.
    pub wall_top: f64,
    /// Initial fluid area per unit width, m².
    pub fluid_area: f64,
    /// Scene lengths moved onto the particle lattice, as printed at the start of a run.
    pub adjusted: Vec<String>,
    /// Let the pair loops use AVX where the CPU has it (`mps::simd`; the same bits either way:
    /// off only to check that, or to time the difference). Cases resolve it from the
    /// environment: `WCMPS_SIMD=sse2` turns it off.
    pub avx: bool,
}

impl Params {
    /// Gate displacement along the bed normal at time t, m (lifted at `gate_speed`, then held).
    pub fn gate_displacement(&self, t: f64) -> f64 {
        (self.gate_speed * t).min(self.gate_lift)
    }

    /// Acoustic limit C l0 / (c0 + v), s.
    pub fn dt_acoustic(&self, v_max: f64) -> f64 {
        self.cfl * self.l0 / (self.c0 + v_max)
    }

    /// Whether the pressure comes from a Poisson equation (no sound speed, no acoustic limit).
    pub fn semi_implicit(&self) -> bool {
        self.pressure == PressureScheme::SemiImplicit
    }

    /// The smallest time-step limit at rest, s: acoustic and viscous for the weakly-compressible
    /// scheme, the force limit under the body forces for the semi-implicit one (where the flow
    /// limit at rest is infinite).
    pub fn dt_at_rest(&self) -> f64 {
        if self.semi_implicit() {
            let g = [
                self.gravity[0] + self.body_force[0],
                self.gravity[1] + self.body_force[1],
            ];
            let a = (g[0] * g[0] + g[1] * g[1]).sqrt();
            let f = if a > 0.0 {
                self.ppe.gravity_coef * (self.l0 / a).sqrt()
            } else {
                f64::INFINITY
            };
            f.min(self.dt_viscous).min(self.dt_max)
        } else {
            self.dt_acoustic(0.0).min(self.dt_viscous)
        }
    }

    /// r^γ, the Tait law's power (multiplied out for the usual γ = 7).
    #[inline(always)]
    pub fn tait_pow(&self, r: f64) -> f64 {
        if self.gamma == 7.0 {
            let r2 = r * r;
            r2 * r2 * r2 * r
        } else {
            libm::pow(r, self.gamma)
        }
    }

    /// Tait equation of state, Pa, for the density ratio `r` = n/n0.
    #[inline(always)]
    pub fn eos(&self, r: f64) -> f64 {
        let b = self.rho * self.c0 * self.c0 / self.gamma;
        let p = b * (self.tait_pow(r) - 1.0);
        if self.clip {
            p.max(0.0)
        } else {
            p
        }
    }
}

/// The side-wall model of a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideWall {
    /// Canal width W, m.
    pub width: f64,
    /// Open-channel depth per unit of fluid area per unit length (dimensionless): 1 under a free
    /// surface; 1/2 between two plates (a closed duct of height H is two open channels of depth
    /// H/2, mirror images about the mid-plane).
    pub depth_factor: f64,
}

/// Parameters of the pressure Poisson equation (`numerics.ppe` in a case file).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Ppe {
    /// Relaxation γ of the density-invariance source (dimensionless). Range (0, 1].
    pub relaxation: f64,
    /// Weight δ of the velocity-divergence source −δ Δt ⟨∇·u*⟩ added to the density source
    /// (a mixed source after Tanaka & Masunaga 2010; 0: density invariance alone). With
    /// δ = 1 − γ the pair is about γ (n^k − n0)/n0 − Δt ∇·u*: the divergence removed in full, the
    /// accumulated density error relaxed (dimensionless). Range [0, 1].
    pub divergence: f64,
    /// Quasi-compressibility α, 1/Pa (Ikeda et al. 2001). Range [0, 1e-5].
    pub compressibility: f64,
    /// Conjugate-gradient tolerance on the residual relative to the right-hand side
    /// (dimensionless). Range (0, 1e-2]. Default 1e-4: measured on the thesis case (l0 = 0.01 m,
    /// 0°, 20 s), 1e-4 against 1e-6 moved the fronts by at most 0.03 % and cut the PPE
    /// iterations per step from 76 to 46.
    pub tolerance: f64,
    /// Most conjugate-gradient iterations per step. Range [1, 100000].
    pub max_iterations: u32,
    /// Number-density test of the free surface: n* < this · n0 (dimensionless). Range (0, 1).
    pub surface_threshold: f64,
    /// Neighbour-count test of the free surface: fewer than this fraction of the lattice's
    /// neighbours within re (dimensionless; 1 leaves the density test alone). Range (0, 1].
    pub surface_count_ratio: f64,
    /// Largest growth of the time step from one step to the next (factor). Range [1, 2].
    pub dt_growth: f64,
    /// Coefficient C of the body-force limit Δt ≤ C √(l0/|g + f|) (dimensionless; it replaces
    /// `numerics.force_coef`, and the measured acceleration is not used: the pressure of a
    /// density source scales as 1/Δt², so a limit on it would feed back). Each step the
    /// predicted positions fall by |g| Δt² and the pressure removes that compression only in
    /// part, so the largest density error grows with C² = |g| Δt²/l0: in the syrup case at
    /// l0 = 0.01 m, 0.05 gave 8.7 % and 0.1 gave 11 %, with fronts within 0.1 % of each other
    /// to 5 s. Range (0, 1].
    pub gravity_coef: f64,
    /// Side of the square cells that group the unknowns into the aggregates of the conjugate
    /// gradient's coarse level (a two-level preconditioner, `mps::coarse`), in l0; 0: Jacobi
    /// alone. Range 0 or [2, 64]. Default 4: measured on the thesis case (semi-implicit, one
    /// thread), PPE iterations per step 40.6 -> 13 at l0 = 0.01 m (0-5 s), 86 -> 15.6 at
    /// 0.005 m and 194 -> 17.4 at 0.0025 m (0-0.3 s: the PPE's time 18.0 -> 4.35 s); cells of
    /// 3, 6 or 8 l0 did no better.
    pub coarse: f64,
    /// Memory θ of the pressure (dimensionless). The prediction applies θ of the last pressure's
    /// gradient besides the body forces, u* = u + Δt (g + f) − θ Δt ∇p^k/ρ, so a fluid held up by
    /// its pressure falls by only (1 − θ) |g| Δt² a step; the PPE solves for the rest,
    /// q = p^{k+1} − θ p^k (walls: the Neumann condition of (1 − θ) ρ (g + f); warm start
    /// (1 − θ) p^k), and p^{k+1} = q + θ p^k. The density error left by a step falls by 1 − θ,
    /// which lets `gravity_coef` grow. θ = 1 (the incremental pressure) was measured and
    /// rejected: p, integrated from step to step with nothing to pin it, rang (the still syrup
    /// tank's interior 7 % off hydrostatic); with θ < 1 the memory fades. Measured on the thesis
    /// study with `gravity_coef` 0.2 (`campaigns/thesis-semi-implicit.yaml`): θ = 0.75 takes half
    /// the steps, the ten cases 1.5× faster (151.0 -> 101.7 s back to back), fronts within −0.12 … +0.34 % of θ = 0's, the
    /// still tank's interior within 1.30 % (0 : 1.09 %). Measured stable at l0 = 0.01-0.02 m
    /// only: at 0.005 and 0.0025 m (the convergence study's finest, 0-24°, both gates) all eight
    /// cases stopped with a particle through the bed at 0.36-2.2 s, where θ = 0 with the same
    /// `gravity_coef` 0.2 ran (0°, 0.005 m, to 2.5 s) and θ = 0.75 with 0.15 did too, but θ = 0.5
    /// with 0.15 stopped: the step's stability margin there is thin. Range [0, 0.9]; 0
    /// (default): the original MPS.
    #[serde(skip_serializing_if = "is_zero")]
    pub memory: f64,
}

impl Default for Ppe {
    fn default() -> Self {
        Ppe {
            relaxation: 0.2,
            divergence: 0.0,
            compressibility: 1e-9,
            tolerance: 1e-4,
            max_iterations: 5000,
            surface_threshold: 0.97,
            surface_count_ratio: 0.85,
            dt_growth: 1.2,
            gravity_coef: 0.1,
            coarse: 4.0,
            memory: 0.0,
        }
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl Ppe {
    /// Whether these are the defaults (the case file's serialised form leaves them out).
    pub fn is_default(&self) -> bool {
        *self == Ppe::default()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::mps::kernel::lattice_n0_lambda;
    use crate::mps::Simulation;
    use crate::state::{DtLimit, ParticleSet};

    /// Water-like parameters built by hand (no case file, no scene): l0 = 0.01 m, radii 3.1 l0.
    pub(crate) fn hand_built(gravity: [f64; 2]) -> Params {
        let l0 = 0.01;
        let re = 3.1 * l0;
        let (n0, lambda) = lattice_n0_lambda(re, l0);
        Params {
            dims: 2,
            l0,
            rho: 1000.0,
            nu: 1e-6,
            c0: 20.0,
            c0_auto: false,
            re_pnd: re,
            re_grad: re,
            re_lap: re,
            reach: re + 0.4 * l0,
            skin: 0.4 * l0,
            n0_pnd: n0,
            n0_grad: n0,
            n0_lap: n0,
            lambda,
            beta: 0.92,
            gamma: 7.0,
            clip: true,
            pressure: PressureScheme::WeaklyCompressible,
            ppe: Ppe::default(),
            pressure_gradient: PressureGradient::Symmetric,
            wall: WallCondition::NoSlip,
            boundary: Boundary::Thesis,
            density_diffusion: DENSITY_DIFFUSION,
            lambda_grad: lambda,
            wall_extrapolation_max: 4.0,
            implicit: false,
            implicit_tolerance: 1e-6,
            implicit_max_iterations: 500,
            side_wall: None,
            gravity,
            body_force: [0.0, 0.0],
            period_x: None,
            gate_speed: 0.0,
            gate_lift: 0.0,
            cfl: 0.2,
            dt_viscous: 0.125 * l0 * l0 / 1e-6,
            force_coef: 0.25,
            dt_max: f64::INFINITY,
            dt_fixed: None,
            collision: None,
            min_distance: 0.0,
            bounds: [-1.0, 1.0, -1.0, 1.0],
            bounds_z: [f64::NEG_INFINITY, f64::INFINITY],
            centreline_z: None,
            mirror_z: Vec::new(),
            wall_top: f64::INFINITY,
            fluid_area: 0.0,
            adjusted: Vec::new(),
            avx: true,
        }
    }

    /// A 12 × 12 patch of fluid on the lattice, no walls, at rest.
    fn patch(p: Params) -> Simulation {
        let mut set = ParticleSet::default();
        for i in 0..12 {
            for j in 0..12 {
                set.fluid((i as f64 + 0.5) * p.l0, (j as f64 + 0.5) * p.l0);
            }
        }
        let n = set.x.len();
        let state = set.into_state(vec![0.0; n], p.n0_pnd);
        Simulation::new(p, state)
    }

    #[test]
    fn the_eos_is_zero_at_the_reference_density_and_clips_below() {
        let p = hand_built([0.0, 0.0]);
        assert_eq!(p.eos(1.0), 0.0);
        assert_eq!(p.eos(0.9), 0.0);
        let b = p.rho * p.c0 * p.c0 / p.gamma;
        assert!((p.eos(1.01) - b * (1.01f64.powi(7) - 1.0)).abs() < 1e-9 * b);
    }

    #[test]
    fn a_patch_at_rest_stays_at_rest_under_the_acoustic_limit() {
        let mut sim = patch(hand_built([0.0, 0.0]));
        sim.step(1.0).unwrap();
        let s = &sim.state;
        assert_eq!(s.dt_limit, DtLimit::Acoustic);
        assert_eq!(s.dt, sim.params.dt_acoustic(0.0));
        let v = s.u.iter().chain(&s.v).fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(v < 1e-9, "largest speed {v} m/s");
    }

    #[test]
    fn a_patch_without_walls_falls_freely() {
        let g = 9.81;
        let mut sim = patch(hand_built([0.0, -g]));
        for _ in 0..3 {
            sim.step(1.0).unwrap();
        }
        let s = &sim.state;
        for i in 0..s.len() {
            assert!(s.u[i].abs() < 1e-9, "u = {}", s.u[i]);
            assert!((s.v[i] + g * s.t).abs() < 1e-9 * g * s.t, "v = {}", s.v[i]);
        }
    }
}
