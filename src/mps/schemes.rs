//! The solver's scheme choices. They are part of the method, so they live here; the case file
//! (`config`) names them through their serde forms (`snake_case`).

use serde::{Deserialize, Serialize};

/// Pressure-gradient form.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PressureGradient {
    /// (p_j − p̂_i) with p̂_i the neighbourhood minimum: every pair force repulsive
    /// (Koshizuka et al. 1998).
    Repulsive,
    /// (p_j − p_i), the thesis's eq. 3.22, literally.
    Thesis,
    /// (p_i + p_j): equal and opposite pair forces, conserves momentum (polymps variant 1).
    /// The default: measured better than `repulsive` on the hydrostatic tank (bed pressure +2 %
    /// against +7 %, bounded kinetic energy), the water dam-break and the viscous spreading
    /// exponent (0.18 against 0.15 on the horizontal bed; see the issue notes).
    Symmetric,
}

/// How the pressure is found each step.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum PressureScheme {
    /// Weakly compressible: the Tait equation of state from the number density, explicit; the
    /// time step is bounded by the acoustic limit C l0/(c0 + |u|max) (the thesis's scheme;
    /// default).
    #[default]
    WeaklyCompressible,
    /// Semi-implicit (the original MPS, Koshizuka & Oka 1996; physics.md §1.9): a pressure
    /// Poisson equation solved by conjugate gradients each step, with implicit viscosity; the
    /// time step follows the flow, C l0/|u|max, with no sound speed.
    SemiImplicit,
    /// The cheaper of the two for the scene, by the expected time steps and the measured cost
    /// of a step ([`Scales::choose`]). Case loading resolves it, so the solver never sees it.
    Auto,
}

impl PressureScheme {
    /// The viscous scheme a case gets when it names none: implicit with the semi-implicit
    /// pressure (an explicit viscous limit would again set Δt), explicit otherwise.
    pub fn default_viscosity(self) -> ViscousScheme {
        match self {
            PressureScheme::WeaklyCompressible | PressureScheme::Auto => ViscousScheme::Explicit,
            PressureScheme::SemiImplicit => ViscousScheme::Implicit,
        }
    }

    /// The pressure-gradient form a case gets when it names none: `symmetric` with both
    /// schemes. With the semi-implicit pressure `repulsive` (the original MPS's form) kept the
    /// syrup's largest local density error lower (7 % against 11 %) but its spurious repulsion
    /// slowed the thin late current: 4.7 % behind the weakly-compressible front at 10 s
    /// (0°, l0 = 0.02 m) against 0.6 % with `symmetric`, and 4.9 % against 0.7 % at 20 s at
    /// l0 = 0.01 m; `symmetric` also holds the still tank closer (water −0.25 %, syrup
    /// −0.00 % at the bed against −1.47 % and −0.73 %).
    pub fn default_gradient(self) -> PressureGradient {
        PressureGradient::Symmetric
    }

    /// The smallest distance between particles a case gets when it names none, in l0 (0: off).
    /// The semi-implicit pressure does not resist two particles coming close where the solve
    /// gives p <= 0 (at a thin front the under-dense wall rows and fluid carry negative sources,
    /// clipped to zero); when pressure returns, the close pair's repulsion (w/r² of a pair at
    /// 0.2 l0 is 100 times a wall row's at 1.2 l0) drove one of them through the bed: at
    /// l0 = 0.0025 m, 24 deg, instant gate, the run stopped at 2.72 s. Moving pairs apart to
    /// 0.5 l0 (about 7 of 21 000 particles a step there) let it finish: front at 3 s 1.2205 m,
    /// against 1.2211 m at l0 = 0.005 m. 0.8 l0 (near the collision model's trigger) was
    /// measured too: it regularises the spacing more and spreads the syrup faster, 1.31 % ahead
    /// of WC-MPS at 20 s on the flat bed (0.45 % with 0.5) and up to 1.48 % on 24 deg (1.07 %),
    /// though the late exponent came closer to 1/5 (0.198 against 0.189). A weakly-compressible
    /// pressure resists compression locally (the equation of state): off.
    pub fn default_min_distance(self) -> f64 {
        match self {
            PressureScheme::SemiImplicit => 0.5,
            PressureScheme::WeaklyCompressible | PressureScheme::Auto => 0.0,
        }
    }

    /// The Verlet skin a case gets when it names none, in l0. Every pass keeps only the pairs
    /// within its radius, so the skin changes the results only through the order of the sums
    /// (the ten-case study's fronts at 20 s moved by at most 1.2e-7 relative); it sets the
    /// cost: a weakly-compressible
    /// step moves a particle a small fraction of l0, so 0.4 keeps the lists short; a
    /// semi-implicit step moves the fastest particle up to C l0 = 0.2 l0, so with 0.4 the lists
    /// were rebuilt more than once per step. Measured on the thesis case (one thread): 0.7
    /// against 0.4, l0 = 0.005 m, 0-1 s: 618 -> 134 rebuilds, 7.24 -> 5.00 s; l0 = 0.01 m,
    /// 0-5 s: 247 -> 148 rebuilds, 3.69 -> 3.63 s (1.0 did no better); the ten-case study
    /// 89.7 -> 88.6 s.
    pub fn default_skin(self) -> f64 {
        match self {
            PressureScheme::SemiImplicit => 0.7,
            PressureScheme::WeaklyCompressible | PressureScheme::Auto => 0.4,
        }
    }

    /// Whether this is the default (weakly compressible), for the configuration's serialised
    /// form: a default that is not written keeps the hashes of existing cases.
    pub fn is_default(&self) -> bool {
        *self == PressureScheme::WeaklyCompressible
    }
}

/// How walls and the free surface get their pressure, and how the fluid's density is found.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum Boundary {
    /// The thesis's treatment: the fluid's number density by summation at the predicted
    /// positions, p = 0 where n* < β n0, wall rows' pressure from their own number density and
    /// ghosts extrapolated from their wall row (physics.md §1.5). The default.
    #[default]
    Thesis,
    /// A rest state that holds (physics.md §1.10): the fluid's number density evolved by the
    /// continuity equation from a hydrostatic start, with a diffusive term whose hydrostatic part
    /// is subtracted; every wall and ghost particle's pressure extrapolated from the fluid it
    /// sees (Adami, Hu & Adams 2012) with the body force; a pressure gradient exact for a linear
    /// field (the corrective matrix), falling back to the plain form where it is
    /// ill-conditioned. No p = 0 flag: the pressure follows the equation of state.
    Extrapolated,
}

impl Boundary {
    /// Whether this is the default (`thesis`), for the configuration's serialised form: a
    /// default that is not written keeps the hashes of existing cases.
    pub fn is_default(&self) -> bool {
        *self == Boundary::Thesis
    }
}

/// Cost of an implicit-viscosity particle-step against an explicit one (the conjugate-gradient
/// iterations): measured on the thesis case with WC-MPS (2026-12-20, two cases side by side, one
/// thread each), 1.27-1.29x at l0 = 0.02 m, 1.30-1.41x at 0.0143 m and 1.06-1.37x at 0.01 m (the
/// ten-case study to 20 s: 0.82-0.84 ms against 0.62-0.77 ms per step), with about one iteration
/// per step: the warm start from the last solve's change leaves little to solve at the acoustic
/// Δt. (It was 2.8 when the solve took 5 to 8.5 iterations per step from u^k.)
pub const IMPLICIT_STEP_COST: f64 = 1.3;

/// Cost of a particle-step under `numerics.boundary: extrapolated` against the thesis's
/// treatment, same scheme: measured one after the other on one thread (2026-12-24), 316-319
/// against 185 µs per step on the thesis case at l0 = 0.01 m (0–0.3 s), 224 against 141-142 µs on
/// the water column: 1.6-1.7x (its least-squares and continuity passes are plain loops; the
/// thesis's are packed two at a time).
pub const EXTRAPOLATED_STEP_COST: f64 = 1.7;

/// Cost of a 3D particle-step against a 2D one, same scheme: measured one after the other on one
/// thread (2026-12-24), the syrup dam-break at l0 = 0.02 m under the semi-implicit pressure to
/// 2 s, 1.121 against 0.187 M particle-steps/s (half the 0.30 m flume), and the water tank under
/// the weakly-compressible one, 5.94 against 0.97 M: 6.0x (about 120 neighbours within 3.1 l0
/// against 28, and the 3D pair loops compute their weights in scalar code, not packed).
pub const THREE_D_STEP_COST: f64 = 6.0;

/// Cost of a semi-implicit particle-step (the pressure Poisson equation's and the viscosity's
/// conjugate gradients, about 13 and 18 iterations per step) against an explicit one: the syrup
/// case at l0 = 0.01 m (`cases/thesis-dam-break.yaml`, one thread) ran at 5.32e5
/// particle-steps/s semi-implicit (0–5 s) against 2.57e6 with WC-MPS and explicit viscosity
/// (0–0.5 s), 4.8 times below (15 before the solver work of issue 15, 5.6 before the PPE's
/// coarse level).
pub const SEMI_IMPLICIT_STEP_COST: f64 = 4.8;

/// The scales that `numerics.pressure: auto` weighs (SI units): what sets each scheme's time
/// step before the run, with the flow's speed scale standing in for |u|max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    /// Particle spacing l0, m.
    pub l0: f64,
    /// Kinematic viscosity ν, m²/s.
    pub nu: f64,
    /// The weakly-compressible scheme's sound speed c0, m/s.
    pub c0: f64,
    /// The flow's speed scale, m/s: the largest speed expected.
    pub u: f64,
    /// |gravity + body force|, m/s².
    pub g: f64,
    /// Courant number C of both schemes' speed limits.
    pub cfl: f64,
    /// Coefficient of the explicit viscous limit C l0²/ν.
    pub viscous_coef: f64,
    /// Coefficient of the weakly-compressible force limit C √(l0/|a|).
    pub force_coef: f64,
    /// Coefficient of the semi-implicit body-force limit C √(l0/|g|).
    pub gravity_coef: f64,
    /// The time-step cap, s (infinite when none).
    pub dt_max: f64,
}

/// One scheme's expected time step and the cost of its particle-step (explicit = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// Expected time step, s.
    pub dt: f64,
    /// Relative cost of one particle-step.
    pub step_cost: f64,
}

impl Cost {
    /// Relative work per simulated second.
    pub fn per_second(&self) -> f64 {
        self.step_cost / self.dt
    }
}

impl Scales {
    fn force(&self, coef: f64) -> f64 {
        if self.g > 0.0 {
            coef * (self.l0 / self.g).sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// The weakly-compressible scheme with the viscous scheme `viscosity`: the acoustic limit
    /// C l0/(c0 + u), the force limit under g, the cap, and the viscous limit when explicit.
    pub fn weakly_compressible(&self, viscosity: ViscousScheme) -> Cost {
        let acoustic = self.cfl * self.l0 / (self.c0 + self.u);
        let dt = acoustic.min(self.force(self.force_coef)).min(self.dt_max);
        let dt_viscous = if self.nu > 0.0 {
            self.viscous_coef * self.l0 * self.l0 / self.nu
        } else {
            f64::INFINITY
        };
        let at_rest = self.cfl * self.l0 / self.c0;
        if viscosity.is_implicit(self.nu, dt_viscous, at_rest) {
            Cost {
                dt,
                step_cost: IMPLICIT_STEP_COST,
            }
        } else {
            Cost {
                dt: dt.min(dt_viscous),
                step_cost: 1.0,
            }
        }
    }

    /// The semi-implicit scheme: the flow limit C l0/u, the body-force limit and the cap.
    pub fn semi_implicit(&self) -> Cost {
        let flow = if self.u > 0.0 {
            self.cfl * self.l0 / self.u
        } else {
            f64::INFINITY
        };
        Cost {
            dt: flow.min(self.force(self.gravity_coef)).min(self.dt_max),
            step_cost: SEMI_IMPLICIT_STEP_COST,
        }
    }

    /// The cheaper scheme, given the viscous scheme the case names (`None`: each scheme's
    /// default). A case that names explicit viscosity keeps the weakly-compressible pressure
    /// (the semi-implicit one refuses it). Returns the choice and both costs.
    pub fn choose(&self, viscosity: Option<ViscousScheme>) -> (PressureScheme, Cost, Cost) {
        let wc = self.weakly_compressible(viscosity.unwrap_or(ViscousScheme::Explicit));
        let si = self.semi_implicit();
        let explicit = viscosity == Some(ViscousScheme::Explicit) && self.nu > 0.0;
        let scheme = if !explicit && si.per_second() < wc.per_second() {
            PressureScheme::SemiImplicit
        } else {
            PressureScheme::WeaklyCompressible
        };
        (scheme, wc, si)
    }
}

/// How the viscous term of the prediction is integrated.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ViscousScheme {
    /// Explicit: Δt ≤ viscous_coef · l0²/ν (the thesis's scheme; default).
    Explicit,
    /// Implicit: (I − Δt ν L) u* = u + Δt g solved by conjugate gradients; no viscous Δt limit.
    Implicit,
    /// Implicit where it pays: when the explicit viscous limit is more than
    /// [`AUTO_IMPLICIT_RATIO`] times below the acoustic limit at rest, else explicit.
    Auto,
}

/// `numerics.viscosity: auto` takes implicit viscosity when the explicit viscous limit is this many
/// times below the acoustic limit at rest (dimensionless). Measured break-even on the thesis case
/// with WC-MPS, 0° instant and 24° lifting gate to 10 s (2026-12-20, two cases side by side, one
/// thread each; implicit against explicit wall time): ratio 1.4 (l0 = 0.02 m) 0.95x and 0.80x,
/// ratio 1.96 (l0 = 0.0143 m) 1.32x and 1.01x, ratio 2.8 (l0 = 0.01 m) 1.60x and 2.21x (the
/// ten-case study to 20 s: 1.7x, 1314 s against 772 s). It was 3.5 when the implicit step cost
/// 2.8 explicit ones (0.88-0.98x at l0 = 0.01 m then).
pub const AUTO_IMPLICIT_RATIO: f64 = 2.0;

impl ViscousScheme {
    /// Whether the prediction solves the viscous term implicitly, given the kinematic viscosity
    /// `nu` (m²/s), the explicit viscous limit `dt_viscous` (s) and the acoustic limit at rest
    /// `dt_acoustic` (s). An inviscid fluid never does.
    pub fn is_implicit(self, nu: f64, dt_viscous: f64, dt_acoustic: f64) -> bool {
        nu > 0.0
            && match self {
                ViscousScheme::Explicit => false,
                ViscousScheme::Implicit => true,
                ViscousScheme::Auto => AUTO_IMPLICIT_RATIO * dt_viscous < dt_acoustic,
            }
    }
}

/// Velocity condition on walls.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WallCondition {
    /// No-slip: ghost velocities extrapolated so that u = u_wall on the boundary line (default).
    NoSlip,
    /// Free-slip: walls exert no tangential shear.
    FreeSlip,
}
