//! Range checks on a parsed case. Each failure names the key and the allowed range.

use super::{CaseConfig, ChannelFlow, SceneKind};

type Check = Result<(), (String, String)>;

fn range(key: &str, v: f64, lo: f64, hi: f64, lo_open: bool) -> Check {
    let ok = v.is_finite() && (if lo_open { v > lo } else { v >= lo }) && v <= hi;
    if ok {
        Ok(())
    } else {
        let l = if lo_open { "(" } else { "[" };
        Err((
            key.to_string(),
            format!("value {v} is out of range; allowed {l}{lo}, {hi}]"),
        ))
    }
}

fn need(key: &str, v: Option<f64>, lo: f64, hi: f64) -> Result<f64, (String, String)> {
    match v {
        Some(x) => range(key, x, lo, hi, true).map(|_| x),
        None => Err((
            key.to_string(),
            format!("required for this scene kind; allowed (0, {hi}]"),
        )),
    }
}

fn unused(key: &str, present: bool, kind: SceneKind) -> Check {
    if present {
        Err((
            key.to_string(),
            format!("not used by scene kind `{kind:?}`; remove it"),
        ))
    } else {
        Ok(())
    }
}

/// Validate every range and the scene's consistency.
pub fn validate(c: &CaseConfig) -> Check {
    range("fluid.density", c.fluid.density, 0.0, 1e5, true)?;
    range("fluid.viscosity", c.fluid.viscosity, 0.0, 1e7, true)?;
    let n = &c.numerics;
    range("numerics.spacing", n.spacing, 0.0, 1.0, true)?;
    range("numerics.re_pnd", n.re_pnd, 1.5, 6.0, false)?;
    range("numerics.re_grad", n.re_grad, 1.5, 6.0, false)?;
    range("numerics.re_lap", n.re_lap, 1.5, 6.0, false)?;
    range("numerics.skin", n.skin, 0.0, 2.0, false)?;
    if let Some(c0) = n.c0 {
        range("numerics.c0", c0, 0.0, 1e4, true)?;
    }
    range("numerics.cfl", n.cfl, 0.0, 1.0, true)?;
    range("numerics.viscous_coef", n.viscous_coef, 0.0, 0.5, true)?;
    range("numerics.force_coef", n.force_coef, 0.0, 1.0, true)?;
    if let Some(d) = n.dt_max {
        range("numerics.dt_max", d, 0.0, 10.0, true)?;
    }
    range("numerics.beta", n.beta, 0.0, 0.9999, true)?;
    range(
        "numerics.wall_extrapolation_max",
        n.wall_extrapolation_max,
        1.0,
        20.0,
        false,
    )?;
    range("numerics.gamma", n.gamma, 1.0, 7.0, false)?;
    range(
        "numerics.collision_distance",
        n.collision_distance,
        0.0,
        0.9999,
        true,
    )?;
    range(
        "numerics.collision_restitution",
        n.collision_restitution,
        0.0,
        1.0,
        false,
    )?;
    range("run.t_end", c.run.t_end, 0.0, 1e5, true)?;
    if let Some(t) = c.run.threads {
        range("run.threads", t as f64, 1.0, 1024.0, false)?;
    }
    let o = &c.output;
    range("output.interval", o.interval, 0.0, 1e5, true)?;
    range("output.profile_bin", o.profile_bin, 1.0, 20.0, false)?;
    for t in &o.profile_times {
        // Times beyond run.t_end are allowed (a run shortened with --set) and never reached.
        range("output.profile_times", *t, 0.0, 1e5, false)?;
    }
    if let Some(e) = o.checkpoint_every {
        range("output.checkpoint_every", e, 0.0, 1e5, true)?;
    }
    if let Some(m) = o.checkpoint_every_wall_min {
        range("output.checkpoint_every_wall_min", m, 0.0, 1e4, true)?;
    }
    if let Some(e) = o.snapshot_every {
        range("output.snapshot_every", e, 0.0, 1e5, true)?;
    }
    validate_scene(c)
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
        ],
        SceneKind::WaterColumn => &[
            "scene.tank_width",
            "scene.wall_height",
            "scene.column_width",
            "scene.column_height",
        ],
        SceneKind::HydrostaticTank => {
            &["scene.tank_width", "scene.wall_height", "scene.fill_depth"]
        }
        SceneKind::Channel => &[
            "scene.flow",
            "scene.channel_height",
            "scene.body_force",
            "scene.wall_speed",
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
    ];
    for (key, p) in present {
        unused(key, p && !used_keys(s.kind).contains(&key), s.kind)?;
    }
    let l0 = c.numerics.spacing;
    let k = s.kind;
    let min_len = |key: &str, v: f64, cells: f64| -> Check {
        if v < cells * l0 {
            Err((
                key.to_string(),
                format!(
                    "{v} m is less than {cells} particle spacings (numerics.spacing = {l0} m); \
                     allowed [{}, ...]",
                    cells * l0
                ),
            ))
        } else {
            Ok(())
        }
    };
    match k {
        SceneKind::DamBreak => {
            let slope = s.slope_deg.unwrap_or(0.0);
            if !(slope.is_finite() && (0.0..=60.0).contains(&slope)) {
                return Err((
                    "scene.slope_deg".into(),
                    format!("value {slope} is out of range; allowed [0, 60] degrees"),
                ));
            }
            let canal = need("scene.canal_length", s.canal_length, 0.0, 100.0)?;
            let wall = need("scene.wall_height", s.wall_height, 0.0, 100.0)?;
            let res = need("scene.reservoir_length", s.reservoir_length, 0.0, canal)?;
            let h = need("scene.fill_depth", s.fill_depth, 0.0, wall)?;
            min_len("scene.reservoir_length", res, 2.0)?;
            min_len("scene.fill_depth", h, 2.0)?;
            if res >= canal {
                return Err((
                    "scene.reservoir_length".into(),
                    format!("must be shorter than scene.canal_length = {canal} m"),
                ));
            }
            if let Some(g) = &s.gate {
                range("scene.gate.speed", g.speed, 0.0, 100.0, true)?;
            }
            if h + 0.0 > wall {
                return Err((
                    "scene.fill_depth".into(),
                    format!("deeper than the walls ({wall} m)"),
                ));
            }
        }
        SceneKind::WaterColumn => {
            let tank = need("scene.tank_width", s.tank_width, 0.0, 100.0)?;
            let wall = need("scene.wall_height", s.wall_height, 0.0, 100.0)?;
            let a = need("scene.column_width", s.column_width, 0.0, tank)?;
            need("scene.column_height", s.column_height, 0.0, wall)?;
            min_len("scene.column_width", a, 2.0)?;
        }
        SceneKind::HydrostaticTank => {
            let tank = need("scene.tank_width", s.tank_width, 0.0, 100.0)?;
            let wall = need("scene.wall_height", s.wall_height, 0.0, 100.0)?;
            let h = need("scene.fill_depth", s.fill_depth, 0.0, wall)?;
            min_len("scene.tank_width", tank, 2.0)?;
            min_len("scene.fill_depth", h, 2.0)?;
        }
        SceneKind::Channel => {
            let hgt = need("scene.channel_height", s.channel_height, 0.0, 100.0)?;
            min_len("scene.channel_height", hgt, 4.0)?;
            match s.flow {
                Some(ChannelFlow::Poiseuille) => {
                    need("scene.body_force", s.body_force, 0.0, 1e4)?;
                }
                Some(ChannelFlow::Couette) => {
                    need("scene.wall_speed", s.wall_speed, 0.0, 1e3)?;
                }
                None => {
                    return Err((
                        "scene.flow".into(),
                        "required for a channel; allowed `poiseuille` or `couette`".into(),
                    ))
                }
            }
        }
    }
    Ok(())
}
