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
}

impl PressureScheme {
    /// The viscous scheme a case gets when it names none: implicit with the semi-implicit
    /// pressure (an explicit viscous limit would again set Δt), explicit otherwise.
    pub fn default_viscosity(self) -> ViscousScheme {
        match self {
            PressureScheme::WeaklyCompressible => ViscousScheme::Explicit,
            PressureScheme::SemiImplicit => ViscousScheme::Implicit,
        }
    }

    /// The pressure-gradient form a case gets when it names none.
    pub fn default_gradient(self) -> PressureGradient {
        match self {
            PressureScheme::WeaklyCompressible => PressureGradient::Symmetric,
            PressureScheme::SemiImplicit => PressureGradient::Repulsive,
        }
    }

    /// Whether this is the default (weakly compressible), for the configuration's serialised
    /// form: a default that is not written keeps the hashes of existing cases.
    pub fn is_default(&self) -> bool {
        *self == PressureScheme::WeaklyCompressible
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
/// times below the acoustic limit at rest (dimensionless). Measured break-even in the convergence
/// campaign (one thread per case, 2-core machine): ratio 2.8 (l0 = 0.01 m) gave 0.88-0.98x, ratio
/// 3.9 (l0 = 0.00714 m) 1.07-1.23x, ratio 5.6 (l0 = 0.005 m) 1.58-1.70x.
pub const AUTO_IMPLICIT_RATIO: f64 = 3.5;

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
