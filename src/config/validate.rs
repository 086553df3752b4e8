//! Range checks on a parsed case. Each failure names the key and the allowed range.

use super::keys::{self, Interval};
use super::{CaseConfig, ChannelFlow, PressureScheme, SceneKind, ViscousScheme};

/// A value that fails validation: the dotted key and what is wrong with it (with the allowed range
/// where there is one). `parse_case` turns it into a [`ConfigError`](super::ConfigError) that names
/// the file and the line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("key `{key}`: {message}")]
pub struct Invalid {
    /// Dotted key path, e.g. `numerics.spacing`.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl Invalid {
    fn new(key: impl Into<String>, message: impl Into<String>) -> Invalid {
        Invalid {
            key: key.into(),
            message: message.into(),
        }
    }
}

type Check = Result<(), Invalid>;

/// The most particles (fluid and walls) a case may have: beyond this the memory runs out.
pub const MAX_PARTICLES: f64 = 2.0e7;

/// The fixed interval of `key` (from [`keys`]), which the validator must know.
fn interval(key: &str) -> (Interval, &'static str) {
    keys::interval_of(key).expect("a key of config::keys with a fixed range")
}

/// The allowed range of a key with a fixed range, e.g. `(0, 1] m` for `numerics.spacing`.
pub fn allowed(key: &str) -> Option<String> {
    keys::interval_of(key).map(|(r, unit)| r.show(unit))
}

/// A key with a fixed range (from [`keys`]).
fn fixed(key: &str, v: f64) -> Check {
    let (r, unit) = interval(key);
    if r.contains(v) {
        Ok(())
    } else {
        Err(Invalid::new(
            key.to_string(),
            format!("value {v} is out of range; allowed {}", r.show(unit)),
        ))
    }
}

/// A key that this scene kind requires, in its fixed range.
fn need(key: &str, v: Option<f64>) -> Result<f64, Invalid> {
    match v {
        Some(x) => fixed(key, x).map(|_| x),
        None => Err(Invalid::new(
            key.to_string(),
            format!("required for this scene kind; allowed {}", allowed_of(key)),
        )),
    }
}

fn allowed_of(key: &str) -> String {
    let (r, unit) = interval(key);
    r.show(unit)
}

/// A required length bounded by another one (`what` = `bound` m), e.g. the fill by the walls.
fn need_within(
    key: &str,
    v: Option<f64>,
    bound: f64,
    bound_key: &str,
    what: &str,
) -> Result<f64, Invalid> {
    let x = need(key, v)?;
    if x > bound {
        return Err(Invalid::new(
            key.to_string(),
            format!("{x} m is {what} ({bound_key} = {bound} m); allowed (0, {bound}] m"),
        ));
    }
    Ok(x)
}

/// `scene.fill_depth`, required and no deeper than the walls.
fn fill_within_walls(v: Option<f64>, wall: f64) -> Result<f64, Invalid> {
    need_within(
        "scene.fill_depth",
        v,
        wall,
        "scene.wall_height",
        "deeper than the walls",
    )
}

fn unused(key: &str, present: bool, kind: SceneKind) -> Check {
    if present {
        Err(Invalid::new(
            key.to_string(),
            format!("not used by scene kind `{kind:?}`; remove it"),
        ))
    } else {
        Ok(())
    }
}

/// The boundary treatment and its sub-keys: `density_diffusion` belongs to `extrapolated`, and
/// `extrapolated` to the weakly-compressible pressure.
fn boundary(n: &super::Numerics) -> Check {
    use super::Boundary;
    if let Some(d) = n.density_diffusion {
        fixed("numerics.density_diffusion", d)?;
        if n.boundary != Boundary::Extrapolated {
            return Err(Invalid::new(
                "numerics.density_diffusion",
                "applies to numerics.boundary = extrapolated only (the thesis's summation \
                 density has no diffusive term); remove it or set numerics.boundary: extrapolated",
            ));
        }
    }
    if n.boundary == Boundary::Extrapolated && n.pressure == PressureScheme::SemiImplicit {
        return Err(Invalid::new(
            "numerics.boundary",
            "`extrapolated` is not built for numerics.pressure = semi_implicit yet (its Poisson \
             equation keeps the thesis's walls and surface); use numerics.boundary: thesis, or \
             numerics.pressure: weakly_compressible",
        ));
    }
    Ok(())
}

/// The checks of a 3D case (its dimensions, symmetry plane, side walls and width) and of the 2D
/// keys that ask for 3D ones. A 2D case without 3D keys is not touched.
fn three_d(c: &CaseConfig) -> Check {
    let s = &c.scene;
    if let Some(d) = s.dimensions {
        fixed("scene.dimensions", d as f64)?;
    }
    let symmetric = s.symmetry == Some(true);
    if symmetric && !s.three_d() {
        return Err(Invalid::new(
            "scene.symmetry",
            "a symmetry plane is a 3D scene's centreline; allowed with scene.dimensions: 3",
        ));
    }
    if symmetric && !matches!(s.kind, SceneKind::DamBreak | SceneKind::Channel) {
        return Err(Invalid::new(
            "scene.symmetry",
            format!(
                "scene kind `{:?}` has no symmetry plane (it is built across its whole width); \
                 allowed with dam_break and channel",
                s.kind
            ),
        ));
    }
    if s.side_walls.is_some() && !s.three_d() {
        return Err(Invalid::new(
            "scene.side_walls",
            "side walls are a 3D scene's; allowed with scene.dimensions: 3 (in 2D, \
             scene.canal_width models them as a drag)",
        ));
    }
    if !s.three_d() {
        return Ok(());
    }
    let n = &c.numerics;
    if s.side_walls == Some(crate::mps::WallCondition::NoSlip)
        && n.wall == crate::mps::WallCondition::FreeSlip
    {
        return Err(Invalid::new(
            "scene.side_walls",
            "`no_slip` side walls in a case whose numerics.wall is free_slip: the side walls can \
             only be freer than the bed; allowed free_slip, or numerics.wall: no_slip",
        ));
    }
    let (w, l0) = (crate::scene::width_3d(c), n.spacing);
    let w = if symmetric { 0.5 * w } else { w };
    if w < 3.0 * l0 {
        return Err(Invalid::new(
            "scene.canal_width",
            format!(
                "{w} m between the side walls (the half width with scene.symmetry) is less than \
                 3 particle spacings (numerics.spacing = {l0} m); allowed at least {} m",
                3.0 * l0
            ),
        ));
    }
    Ok(())
}

/// Validate every range and the scene's consistency.
pub fn validate(c: &CaseConfig) -> Check {
    fixed("fluid.density", c.fluid.density)?;
    fixed("fluid.viscosity", c.fluid.viscosity)?;
    let n = &c.numerics;
    fixed("numerics.spacing", n.spacing)?;
    fixed("numerics.re_pnd", n.re_pnd)?;
    fixed("numerics.re_grad", n.re_grad)?;
    fixed("numerics.re_lap", n.re_lap)?;
    fixed("numerics.skin", n.skin())?;
    fixed("numerics.min_distance", n.min_distance())?;
    if let Some(c0) = n.c0 {
        fixed("numerics.c0", c0)?;
    }
    fixed("numerics.cfl", n.cfl)?;
    fixed("numerics.viscous_coef", n.viscous_coef)?;
    fixed("numerics.force_coef", n.force_coef)?;
    if let Some(d) = n.dt_max {
        fixed("numerics.dt_max", d)?;
    }
    if let Some(d) = n.dt_fixed {
        fixed("numerics.dt_fixed", d)?;
    }
    fixed("numerics.beta", n.beta)?;
    fixed("numerics.wall_extrapolation_max", n.wall_extrapolation_max)?;
    fixed("numerics.gamma", n.gamma)?;
    fixed("numerics.collision_distance", n.collision_distance)?;
    fixed("numerics.collision_restitution", n.collision_restitution)?;
    fixed("numerics.implicit_tolerance", n.implicit_tolerance)?;
    fixed(
        "numerics.implicit_max_iterations",
        n.implicit_max_iterations as f64,
    )?;
    let e = &n.ppe;
    fixed("numerics.ppe.relaxation", e.relaxation)?;
    fixed("numerics.ppe.divergence", e.divergence)?;
    fixed("numerics.ppe.compressibility", e.compressibility)?;
    fixed("numerics.ppe.tolerance", e.tolerance)?;
    fixed("numerics.ppe.max_iterations", e.max_iterations as f64)?;
    fixed("numerics.ppe.surface_threshold", e.surface_threshold)?;
    fixed("numerics.ppe.surface_count_ratio", e.surface_count_ratio)?;
    fixed("numerics.ppe.dt_growth", e.dt_growth)?;
    fixed("numerics.ppe.gravity_coef", e.gravity_coef)?;
    fixed("numerics.ppe.coarse", e.coarse)?;
    fixed("numerics.ppe.memory", e.memory)?;
    if e.coarse > 0.0 && e.coarse < 2.0 {
        return Err(Invalid::new(
            "numerics.ppe.coarse",
            format!(
                "{} l0 is below the smallest aggregate; allowed 0 (no coarse level) or [2, 64] l0",
                e.coarse
            ),
        ));
    }
    if n.pressure == PressureScheme::SemiImplicit
        && n.viscosity == Some(ViscousScheme::Explicit)
        && c.fluid.viscosity > 0.0
    {
        return Err(Invalid::new(
            "numerics.viscosity",
            "`explicit` cannot go with numerics.pressure = semi_implicit: its viscous limit \
             C l0^2/nu would again set the time step; use `implicit` (the default with \
             semi_implicit) or `auto`, or numerics.pressure = weakly_compressible"
                .to_string(),
        ));
    }
    boundary(n)?;
    three_d(c)?;
    if let Some(w) = c.scene.canal_width {
        fixed("scene.canal_width", w)?;
    }
    fixed("run.t_end", c.run.t_end)?;
    if let Some(t) = c.run.threads {
        fixed("run.threads", t as f64)?;
    }
    let o = &c.output;
    fixed("output.interval", o.interval)?;
    fixed("output.profile_bin", o.profile_bin)?;
    for t in &o.profile_times {
        // Times beyond run.t_end are allowed (a run shortened with --set) and never reached.
        fixed("output.profile_times", *t)?;
    }
    if let Some(e) = o.checkpoint_every {
        fixed("output.checkpoint_every", e)?;
    }
    if let Some(m) = o.checkpoint_every_wall_min {
        fixed("output.checkpoint_every_wall_min", m)?;
    }
    if let Some(e) = o.snapshot_every {
        fixed("output.snapshot_every", e)?;
    }
    validate_scene(c)?;
    let count = estimated_particles(c);
    if count > MAX_PARTICLES {
        return Err(Invalid::new(
            "numerics.spacing",
            format!(
                "{} m needs about {count:.2e} particles for this scene; allowed at most \
                 {MAX_PARTICLES:.0e}: use a larger spacing or a smaller scene",
                n.spacing
            ),
        ));
    }
    Ok(())
}

/// About how many particles (fluid, walls, ghosts, gate) the scene of a validated case has.
pub fn estimated_particles(c: &CaseConfig) -> f64 {
    let s = &c.scene;
    let n = &c.numerics;
    let l0 = n.spacing;
    let rows = n.re_pnd.max(n.re_grad).max(n.re_lap).floor() + 1.0;
    let g = |v: Option<f64>| v.unwrap_or(0.0);
    let (fluid, perimeter) = match s.kind {
        SceneKind::DamBreak => (
            g(s.reservoir_length) * g(s.fill_depth),
            g(s.canal_length) + 3.0 * g(s.wall_height),
        ),
        SceneKind::WaterColumn => (
            g(s.column_width) * g(s.column_height),
            g(s.tank_width) + 2.0 * g(s.wall_height),
        ),
        SceneKind::HydrostaticTank => (
            g(s.tank_width) * g(s.fill_depth),
            g(s.tank_width) + 2.0 * g(s.wall_height),
        ),
        SceneKind::Channel => {
            let reach = n.re_pnd.max(n.re_grad).max(n.re_lap) + n.skin();
            let period = ((3.0 * reach).ceil() + 1.0).max(12.0) * l0;
            (period * g(s.channel_height), 2.0 * period)
        }
    };
    fluid / (l0 * l0) + 2.0 * rows * (perimeter / l0 + 2.0 * rows)
}

/// The optional scene keys each kind reads; any other that is set is refused.
fn used_keys(kind: SceneKind) -> &'static [&'static str] {
    match kind {
        SceneKind::DamBreak => &[
            "scene.slope_deg",
            "scene.gate",
            "scene.canal_length",
            "scene.wall_height",
            "scene.reservoir_length",
            "scene.fill_depth",
            "scene.canal_width",
        ],
        SceneKind::WaterColumn => &[
            "scene.tank_width",
            "scene.wall_height",
            "scene.column_width",
            "scene.column_height",
            "scene.canal_width",
        ],
        SceneKind::HydrostaticTank => {
            &["scene.tank_width", "scene.wall_height", "scene.fill_depth"]
        }
        SceneKind::Channel => &[
            "scene.flow",
            "scene.channel_height",
            "scene.body_force",
            "scene.wall_speed",
            "scene.canal_width",
        ],
    }
}

fn validate_scene(c: &CaseConfig) -> Check {
    let s = &c.scene;
    let present = [
        ("scene.slope_deg", s.slope_deg.is_some()),
        ("scene.gate", s.gate.is_some()),
        ("scene.canal_length", s.canal_length.is_some()),
        ("scene.wall_height", s.wall_height.is_some()),
        ("scene.reservoir_length", s.reservoir_length.is_some()),
        ("scene.fill_depth", s.fill_depth.is_some()),
        ("scene.column_width", s.column_width.is_some()),
        ("scene.column_height", s.column_height.is_some()),
        ("scene.tank_width", s.tank_width.is_some()),
        ("scene.flow", s.flow.is_some()),
        ("scene.channel_height", s.channel_height.is_some()),
        ("scene.body_force", s.body_force.is_some()),
        ("scene.wall_speed", s.wall_speed.is_some()),
        ("scene.canal_width", s.canal_width.is_some()),
    ];
    for (key, p) in present {
        // In 3D the tank's width across is the distance between its side walls.
        let tank_width_3d = s.three_d() && key == "scene.canal_width";
        unused(
            key,
            p && !used_keys(s.kind).contains(&key) && !tank_width_3d,
            s.kind,
        )?;
    }
    let l0 = c.numerics.spacing;
    let k = s.kind;
    // Too few particles across a length: when the spacing is larger than the length itself, the
    // spacing is the mistake; otherwise the length is.
    let min_len = |key: &str, v: f64, cells: f64| -> Check {
        if v >= cells * l0 {
            return Ok(());
        }
        let need = format!(
            "at least {cells} particle spacings must fit across {key}: allowed numerics.spacing \
             (0, {}] m for {key} = {v} m, or {key} at least {} m for numerics.spacing = {l0} m",
            v / cells,
            cells * l0
        );
        if l0 >= v {
            Err(Invalid::new(
                "numerics.spacing".to_string(),
                format!("{l0} m is larger than {key} = {v} m; {need}"),
            ))
        } else {
            Err(Invalid::new(
                key.to_string(),
                format!("{v} m is less than {cells} particle spacings; {need}"),
            ))
        }
    };
    match k {
        SceneKind::DamBreak => {
            // Below 90 degrees the bed is a slope at all; the solver is validated up to 60.
            fixed("scene.slope_deg", s.slope_deg.unwrap_or(0.0))?;
            let canal = need("scene.canal_length", s.canal_length)?;
            let wall = need("scene.wall_height", s.wall_height)?;
            let res = need("scene.reservoir_length", s.reservoir_length)?;
            if res >= canal {
                return Err(Invalid::new(
                    "scene.reservoir_length",
                    format!(
                        "{res} m is not shorter than the canal (scene.canal_length = {canal} m); \
                         allowed (0, {canal}) m"
                    ),
                ));
            }
            let h = fill_within_walls(s.fill_depth, wall)?;
            min_len("scene.reservoir_length", res, 2.0)?;
            min_len("scene.fill_depth", h, 2.0)?;
            if let Some(g) = &s.gate {
                fixed("scene.gate.speed", g.speed)?;
                fixed("scene.gate.lift_height", g.lift_height)?;
                fixed("scene.gate.thickness", g.thickness)?;
                if res + g.thickness >= canal {
                    return Err(Invalid::new(
                        "scene.gate.thickness",
                        format!(
                            "{} m: the gate would reach the end wall (reservoir {res} m + gate \
                             in a canal of {canal} m); allowed (0, {}) m",
                            g.thickness,
                            canal - res
                        ),
                    ));
                }
            }
        }
        SceneKind::WaterColumn => {
            let tank = need("scene.tank_width", s.tank_width)?;
            let wall = need("scene.wall_height", s.wall_height)?;
            let a = need_within(
                "scene.column_width",
                s.column_width,
                tank,
                "scene.tank_width",
                "wider than the tank",
            )?;
            let hc = need_within(
                "scene.column_height",
                s.column_height,
                wall,
                "scene.wall_height",
                "higher than the walls",
            )?;
            min_len("scene.column_width", a, 2.0)?;
            min_len("scene.column_height", hc, 2.0)?;
        }
        SceneKind::HydrostaticTank => {
            let tank = need("scene.tank_width", s.tank_width)?;
            let wall = need("scene.wall_height", s.wall_height)?;
            let h = fill_within_walls(s.fill_depth, wall)?;
            min_len("scene.tank_width", tank, 2.0)?;
            min_len("scene.fill_depth", h, 2.0)?;
        }
        SceneKind::Channel => {
            let hgt = need("scene.channel_height", s.channel_height)?;
            min_len("scene.channel_height", hgt, 4.0)?;
            match s.flow {
                Some(ChannelFlow::Poiseuille) => {
                    need("scene.body_force", s.body_force)?;
                }
                Some(ChannelFlow::Couette) => {
                    need("scene.wall_speed", s.wall_speed)?;
                }
                None => {
                    return Err(Invalid::new(
                        "scene.flow",
                        "required for a channel; allowed `poiseuille` or `couette`",
                    ))
                }
            }
        }
    }
    Ok(())
}
