//! `numerics.pressure: auto`: the cheaper pressure scheme for the case, chosen when the case is
//! loaded (so the resolved case, its hash and the solver name the scheme that runs).
//!
//! The choice weighs each scheme's expected time step against its measured cost per
//! particle-step ([`Scales::choose`]). The flow's speed scale u stands in for |u|max:
//! * dam-break: min(2√(g H), g H²/(3ν)), the inertial (Ritter) and the viscous (lubrication)
//!   speeds of a release of depth H, or the gate's lifting speed if larger;
//! * water column: 2√(g H);
//! * tank at rest: 0 (the semi-implicit step is then set by its body-force limit).
//!
//! Two kinds of case keep the weakly-compressible scheme whatever the cost:
//! * the periodic channel: the semi-implicit pressure is validated on free-surface scenes under
//!   gravity only;
//! * an inertial flow, where the viscous speed g H²/(3ν) exceeds the inertial 2√(g H) (water):
//!   the semi-implicit free surface of a low-viscosity fluid is not still (measured: the still
//!   water tank's surface rows slosh, 1.78 l0 off their start over 10 s at speeds up to
//!   0.18 m/s; `tests/validation_hydrostatic.rs`), so `auto` keeps it to viscous
//!   flows, where it is validated (the syrup's fronts within 1.5 % of WC-MPS to 20 s).

use super::schema::{CaseConfig, GateMethod, PressureScheme, SceneKind};
use crate::mps::params::{default_c0, G};
use crate::mps::schemes::Scales;

/// Resolve `auto` in `c` (no change otherwise); the note says what was chosen and why.
pub fn resolve(c: &mut CaseConfig) {
    if c.numerics.pressure != PressureScheme::Auto {
        return;
    }
    let (scheme, note) = choose(c);
    c.numerics.pressure = scheme;
    c.numerics.pressure_auto = Some(note);
}

/// The cheaper scheme for `c` and a line saying why.
pub fn choose(c: &CaseConfig) -> (PressureScheme, String) {
    let s = &c.scene;
    let nu = c.fluid.nu();
    // Depth H and the release's inertial (Ritter) and viscous (lubrication) speed scales.
    let depth = match s.kind {
        SceneKind::WaterColumn => s.column_height,
        _ => s.fill_depth,
    }
    .unwrap_or(0.0);
    let inertial = 2.0 * (G * depth).sqrt();
    let viscous = if nu > 0.0 {
        G * depth * depth / (3.0 * nu)
    } else {
        f64::INFINITY
    };
    if viscous > inertial {
        return (
            PressureScheme::WeaklyCompressible,
            "auto: weakly_compressible (an inertial flow, g H^2/(3 nu) > 2 sqrt(g H): the \
             semi-implicit free surface of a low-viscosity fluid is not still at rest)"
                .into(),
        );
    }
    // (the scene's own speed scale for c0, the flow's speed scale); viscous <= inertial here.
    let (u_ref, u) = match s.kind {
        SceneKind::Channel => {
            return (
                PressureScheme::WeaklyCompressible,
                "auto: weakly_compressible (the semi-implicit pressure is validated on \
                 free-surface scenes under gravity, not on the periodic channel)"
                    .into(),
            )
        }
        SceneKind::DamBreak => {
            let gate = match &s.gate {
                Some(g) if g.method == GateMethod::Lift => g.speed,
                _ => 0.0,
            };
            (0.0, viscous.max(gate))
        }
        SceneKind::WaterColumn => (inertial, inertial),
        SceneKind::HydrostaticTank => (0.0, 0.0),
    };
    let n = &c.numerics;
    let scales = Scales {
        l0: n.spacing,
        nu,
        c0: n.c0.unwrap_or_else(|| default_c0(depth, u_ref)),
        u,
        g: G,
        cfl: n.cfl,
        viscous_coef: n.viscous_coef,
        force_coef: n.force_coef,
        gravity_coef: n.ppe.gravity_coef,
        dt_max: n.dt_max.unwrap_or(f64::INFINITY),
    };
    let (scheme, wc, si) = scales.choose(n.viscosity);
    let name = match scheme {
        PressureScheme::SemiImplicit => "semi_implicit",
        _ => "weakly_compressible",
    };
    let why = if n.viscosity == Some(crate::mps::ViscousScheme::Explicit) && nu > 0.0 {
        " (explicit viscosity named: the semi-implicit pressure refuses it)".to_string()
    } else {
        String::new()
    };
    let note = format!(
        "auto: {name}{why}; expected dt {:.3e} s weakly compressible x {} per step against \
         {:.3e} s semi-implicit x {} (speed scale {u:.3} m/s): the semi-implicit work per \
         simulated second is {:.2}x the weakly-compressible one",
        wc.dt,
        wc.step_cost,
        si.dt,
        si.step_cost,
        si.per_second() / wc.per_second()
    );
    (scheme, note)
}
