//! Case files: one YAML file describes one case (fluid, scene, numerics, run length, output).
//!
//! Every field documents its unit. Unknown keys are refused. Values can be overridden from the
//! command line with `--set key.path=value`; the override is parsed as a YAML scalar or flow value.
//! Validation errors name the file, the key, its line and column and the allowed range.

mod locate;
mod validate;

use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

pub use locate::{
    find_entry_after, find_key_from, find_key_in, key_at, locate_key, locate_value, section_line,
};
pub use validate::{allowed, estimated_particles, MAX_PARTICLES};

/// A configuration error a person can act on.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    /// The file the value came from (or `--set` for a command-line override).
    pub file: String,
    /// Dotted key path, e.g. `numerics.spacing`; empty when the error is about the whole file.
    pub key: String,
    /// 1-based line and column of the key in the file, when known.
    pub line_col: Option<(u64, u64)>,
    /// What is wrong, including the allowed range where there is one.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((l, c)) = self.line_col {
            write!(f, ":{l}:{c}")?;
        }
        if !self.key.is_empty() {
            write!(f, ": key `{}`", self.key)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ConfigError {}

/// The fluid. Newtonian, incompressible in reality; the solver makes it weakly compressible.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Density ρ0, kg/m³ (glucose syrup 1420, water 1000).
    pub density: f64,
    /// Dynamic viscosity μ, Pa·s (glucose syrup 350, water 1.0e-3). Zero is refused: use a
    /// small value for an almost inviscid fluid.
    pub viscosity: f64,
}

impl Fluid {
    /// Kinematic viscosity ν = μ/ρ, m²/s.
    pub fn nu(&self) -> f64 {
        self.viscosity / self.density
    }
}

/// Which scene to build.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SceneKind {
    /// The thesis's canal on a slope: reservoir against the back wall, gate at `reservoir_length`.
    DamBreak,
    /// Koshizuka & Oka / Martin & Moyce water column against the left wall of a tank.
    WaterColumn,
    /// Fluid at rest in a closed-bottom tank.
    HydrostaticTank,
    /// Periodic channel between two no-slip plates (Poiseuille or Couette).
    Channel,
}

/// How the gate of a dam-break is opened.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GateMethod {
    /// Removed at t = 0 (the thesis's method 1).
    Instant,
    /// A wall that moves along the bed normal at `speed` from t = 0 (method 2).
    Lift,
}

/// The gate of a dam-break.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Gate {
    /// `instant` or `lift`.
    pub method: GateMethod,
    /// Lifting speed along the bed normal, m/s (experiment: 0.30 m in 0.8 s = 0.375 m/s).
    #[serde(default = "default_gate_speed")]
    pub speed: f64,
    /// How far the gate is lifted, m, after which it stays put (experiment: 0.30 m; its jacks
    /// stop there). Range (0, 10].
    #[serde(default = "default_lift_height")]
    pub lift_height: f64,
}

fn default_lift_height() -> f64 {
    0.30
}

fn default_gate_speed() -> f64 {
    0.375
}

/// Flow type of a periodic channel.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ChannelFlow {
    /// Driven by a body force along x between fixed plates.
    Poiseuille,
    /// Driven by the top plate moving at `wall_speed`.
    Couette,
}

/// The scene. Fields that a kind does not use must be left out; all lengths in metres, in the
/// bed-aligned frame (x along the bed from the back wall, y normal to it).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    /// `dam_break`, `water_column`, `hydrostatic_tank` or `channel`.
    pub kind: SceneKind,
    /// dam_break: bed inclination α, degrees, in [0, 60]. Gravity becomes 9.81·(sin α, −cos α).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slope_deg: Option<f64>,
    /// dam_break: the gate. Default `instant`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gate: Option<Gate>,
    /// dam_break: bed length from the back wall to the end wall, m (thesis: 3.0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub canal_length: Option<f64>,
    /// dam_break, water_column, hydrostatic_tank: wall height normal to the bed, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_height: Option<f64>,
    /// dam_break: reservoir length along the bed (gate position), m. Reconstructed: 0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reservoir_length: Option<f64>,
    /// dam_break: bed-normal fill depth H at the gate, m; hydrostatic_tank: fill depth, m.
    /// The free surface is horizontal in the world frame, so h(x) = H − (L − x) tan α.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fill_depth: Option<f64>,
    /// water_column: column width a, m (Koshizuka & Oka: 0.146).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column_width: Option<f64>,
    /// water_column: column height, m (2a = 0.292).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column_height: Option<f64>,
    /// water_column, hydrostatic_tank: tank width, m (water column: 4a = 0.584).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tank_width: Option<f64>,
    /// channel: `poiseuille` or `couette`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow: Option<ChannelFlow>,
    /// channel: distance between the plates, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub channel_height: Option<f64>,
    /// channel: body force per unit mass along x, m/s² (Poiseuille).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_force: Option<f64>,
    /// channel: top plate speed along x, m/s (Couette).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_speed: Option<f64>,
    /// dam_break, water_column, channel: canal width W, m. When given, the friction of the side walls is
    /// modelled as a depth-averaged drag −12 ν u / W² per unit mass (plane Poiseuille across the
    /// width). Off unless given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub canal_width: Option<f64>,
    /// True when the geometry is a reconstruction (study.md), not the published tables.
    #[serde(default)]
    pub reconstructed_geometry: bool,
    /// Free text describing where the geometry comes from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Optional CSV of measured fronts (columns t [s], x_f [m]) that post-processing overlays.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured_fronts: Option<String>,
}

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

/// How the viscous term of the prediction is integrated.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ViscousScheme {
    /// Explicit: Δt ≤ viscous_coef · l0²/ν (the thesis's scheme; default).
    Explicit,
    /// Implicit: (I − Δt ν L) u* = u + Δt g solved by conjugate gradients; no viscous Δt limit.
    Implicit,
    /// Implicit where it pays: when the explicit viscous limit is more than
    /// `params::AUTO_IMPLICIT_RATIO` times below the acoustic limit at rest, else explicit.
    Auto,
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

/// Numerical parameters. Radii are in units of the particle spacing.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Initial particle spacing l0, m. Range (0, 1].
    pub spacing: f64,
    /// Radius for the particle number density, in l0. Range [1.5, 6]. Default 3.1: with the
    /// spiky kernel 2.1 gives only 12 neighbours (physics.md §1.1).
    pub re_pnd: f64,
    /// Radius for the pressure gradient, in l0. Range [1.5, 6].
    pub re_grad: f64,
    /// Radius for the viscous Laplacian, in l0. Range [1.5, 6].
    pub re_lap: f64,
    /// Verlet skin added to the largest radius, in l0; the neighbour list is rebuilt when a particle
    /// has moved half of it. Range [0, 2].
    pub skin: f64,
    /// Numerical sound speed c0, m/s. Default: chosen from the scene as the cheapest value that
    /// keeps the density error under 1 %, 10·max(√(g H_max), u_ref), with u_ref the scene's
    /// speed scale (2√(g H) for the water column, the peak speed of a channel); the Mach number
    /// then stays under 0.1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c0: Option<f64>,
    /// Courant number of the acoustic limit Δt ≤ C l0/(c0 + |u|max). Range (0, 1].
    pub cfl: f64,
    /// Coefficient of the viscous limit Δt ≤ C l0²/ν. Range (0, 0.5].
    pub viscous_coef: f64,
    /// Coefficient of the force limit Δt ≤ C √(l0/|a|max). Range (0, 1].
    pub force_coef: f64,
    /// Largest time step, s (optional cap).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_max: Option<f64>,
    /// A fixed time step, s, that overrides every limit (no stability guarantee: for tests and
    /// studies; the blow-up guards still stop a run that goes wrong).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_fixed: Option<f64>,
    /// Free-surface threshold β: a particle with n* < β n0 is on the surface. Range (0, 1).
    pub beta: f64,
    /// `symmetric` (default), `repulsive` or `thesis`.
    pub pressure_gradient: PressureGradient,
    /// `no_slip` (default) or `free_slip`.
    pub wall: WallCondition,
    /// `explicit` (default), `implicit` or `auto` viscosity.
    pub viscosity: ViscousScheme,
    /// Implicit viscosity: conjugate-gradient tolerance on the residual relative to the
    /// right-hand side. Range (0, 1e-2].
    pub implicit_tolerance: f64,
    /// Implicit viscosity: most conjugate-gradient iterations per step. Range [1, 10000].
    pub implicit_max_iterations: u32,
    /// Largest ghost-velocity extrapolation factor for no-slip walls (Morris et al. 1997 β_max).
    /// Range [1, 20].
    pub wall_extrapolation_max: f64,
    /// Polytropic exponent γ of the Tait equation. Range [1, 7].
    pub gamma: f64,
    /// Clip negative pressures to zero.
    pub clip_negative_pressure: bool,
    /// Particle collision model (Koshizuka): pairs closer than `collision_distance`·l0 exchange
    /// the approaching part of their relative velocity with restitution `collision_restitution`.
    /// Off unless asked for.
    pub collision: bool,
    /// Collision trigger distance, in l0. Range (0, 1).
    pub collision_distance: f64,
    /// Collision restitution coefficient. Range [0, 1].
    pub collision_restitution: f64,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            spacing: 0.01,
            re_pnd: 3.1,
            re_grad: 3.1,
            re_lap: 3.1,
            skin: 0.4,
            c0: None,
            cfl: 0.2,
            viscous_coef: 0.125,
            force_coef: 0.25,
            dt_max: None,
            dt_fixed: None,
            beta: 0.92,
            pressure_gradient: PressureGradient::Symmetric,
            wall: WallCondition::NoSlip,
            viscosity: ViscousScheme::Explicit,
            implicit_tolerance: 1e-6,
            implicit_max_iterations: 500,
            wall_extrapolation_max: 4.0,
            gamma: 7.0,
            clip_negative_pressure: true,
            collision: false,
            collision_distance: 0.85,
            collision_restitution: 0.2,
        }
    }
}

/// Run length and threads.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// Simulated end time, s. Range (0, 1e5].
    pub t_end: f64,
    /// Rayon threads for this case (default: all cores, or `RAYON_NUM_THREADS`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
}

/// What to write.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Interval between rows of `series.csv`, s. Range (0, t_end].
    pub interval: f64,
    /// Times at which depth profiles h(x) are written to `profiles/`, s.
    pub profile_times: Vec<f64>,
    /// Bin width of the depth profiles along the bed, in l0. Range [1, 20].
    pub profile_bin: f64,
    /// Simulated time between checkpoints (`checkpoints/`), s. Range (0, 1e5]. Checkpoints are
    /// taken at the first step that reaches each multiple, so they never change the time steps.
    /// When neither this nor `checkpoint_every_wall_min` is set, a checkpoint is written every
    /// 30 wall-clock minutes. A checkpoint is always written at the end and on SIGTERM/SIGINT.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every: Option<f64>,
    /// Wall-clock time between checkpoints, minutes. Range (0, 1e4].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every_wall_min: Option<f64>,
    /// Simulated time between VTK snapshots (`snapshots/step_NNNNNNNN.vtu` and `snapshots.pvd`),
    /// s. Range (0, 1e5]. Off when absent. The steps land on these times.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snapshot_every: Option<f64>,
    /// Include wall, ghost and gate particles in the snapshots (default true).
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub snapshot_walls: bool,
}

fn yes() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            interval: 0.05,
            profile_times: Vec::new(),
            profile_bin: 2.0,
            checkpoint_every: None,
            checkpoint_every_wall_min: None,
            snapshot_every: None,
            snapshot_walls: true,
        }
    }
}

/// One case.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CaseConfig {
    /// Short name of the case (defaults to the file stem).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub fluid: Fluid,
    pub scene: SceneConfig,
    #[serde(default)]
    pub numerics: Numerics,
    pub run: RunConfig,
    #[serde(default)]
    pub output: OutputConfig,
}

/// A case file loaded from disk with its overrides applied and validated.
#[derive(Debug, Clone)]
pub struct LoadedCase {
    pub config: CaseConfig,
    /// The file's text, as read.
    pub text: String,
    /// The path it came from.
    pub path: String,
}

/// Drop the parser's trailing ` at line N, column M` (the position is given in front).
fn strip_position(msg: &str) -> &str {
    match msg.rfind(" at line ") {
        Some(i) if msg[i..].contains(", column ") => &msg[..i],
        _ => msg,
    }
}

/// The text between `prefix` and the next backtick, e.g. the field of "missing field `run`".
fn quoted_after<'a>(msg: &'a str, prefix: &str) -> Option<&'a str> {
    let rest = &msg[msg.find(prefix)? + prefix.len()..];
    rest.split('`').next()
}

/// A YAML or type error of the text of a case (or campaign) file, with the key it concerns (from
/// the parser's line) and the key's allowed range when it has one.
pub fn yaml_error(text: &str, file: &str, e: &serde_saphyr::Error) -> ConfigError {
    let line_col = e.location().map(|l| (l.line(), l.column()));
    let raw = e.without_snippet().to_string();
    let mut msg = strip_position(&raw).to_string();
    let mut key = line_col.map_or(String::new(), |(l, _)| key_at(text, l));
    if let Some(field) = quoted_after(&msg, "missing field `") {
        // Reported at the mapping that lacks the field (at its first key).
        let parent = key.rsplit_once('.').map_or("", |(p, _)| p);
        key = if parent.is_empty() {
            field.to_string()
        } else {
            format!("{parent}.{field}")
        };
        msg = format!("`{field}` is required here but missing");
    } else if let Some(rest) = msg.strip_prefix("duplicate mapping key: ") {
        let k = rest.split(',').next().unwrap_or(rest).trim().to_string();
        msg = format!("`{k}` is given twice; give each key once");
    } else if msg.starts_with("invalid floating point") {
        msg = "expected a number".into();
    } else if ["invalid u64", "invalid i64", "invalid u32", "invalid usize"].contains(&msg.as_str())
    {
        msg = "expected a whole number".into();
    } else if msg.starts_with("expected mapping start") {
        msg = "expected a section of `key: value` lines here, not a single value".into();
    } else if msg.starts_with("expected string scalar") {
        msg = "expected a single value here, not a list or a section".into();
    }
    // The allowed range, where the message is about the value.
    let about_value =
        msg.starts_with("expected") || msg.starts_with("invalid") || msg.contains("missing");
    if text.lines().all(|l| {
        let t = l.trim();
        t.is_empty() || t.starts_with('#') || t == "---"
    }) {
        key.clear();
        msg = "the file holds no case; it needs at least the sections fluid, scene and run".into();
    }
    if let Some(r) = validate::allowed(&key).filter(|_| about_value) {
        msg = format!("{msg}; allowed {r}");
    }
    ConfigError {
        file: file.to_string(),
        key,
        line_col,
        message: msg,
    }
}

/// The override of `sets` that sets `key` (itself or a section above it), if any; the last wins.
fn set_for<'a>(sets: &'a [String], key: &str) -> Option<&'a str> {
    sets.iter().rev().map(String::as_str).find(|s| {
        let k = s.split('=').next().unwrap_or("").trim();
        !k.is_empty() && (k == key || key.starts_with(&format!("{k}.")))
    })
}

/// Parse the text of a case file, apply `--set` overrides, and validate.
pub fn parse_case(text: &str, file: &str, sets: &[String]) -> Result<CaseConfig, ConfigError> {
    // Parse typed first so that unknown keys and wrong types carry their line and column.
    let typed: CaseConfig = serde_saphyr::from_str(text).map_err(|e| yaml_error(text, file, &e))?;
    let in_file = |(key, message): (String, String)| ConfigError {
        file: file.into(),
        line_col: locate_value(text, &key),
        key,
        message,
    };
    let mut config = typed;
    if !sets.is_empty() {
        // The overrides go through the JSON tree; a value that does not survive it (a NaN or
        // an infinity in the file) is reported against the file.
        let tree = serde_json::to_value(&config).ok();
        let mut tree = match tree {
            Some(t) if serde_json::from_value::<CaseConfig>(t.clone()).is_ok() => t,
            _ => {
                validate::validate(&config).map_err(in_file)?;
                return Err(ConfigError {
                    file: file.into(),
                    key: String::new(),
                    line_col: None,
                    message: "a value of the file cannot be combined with --set".into(),
                });
            }
        };
        // One override at a time: the first that does not fit a case is the one reported.
        for s in sets {
            apply_set(&mut tree, s).map_err(|mut e| {
                e.message = format!("in `--set {s}`: {}", e.message);
                e
            })?;
            let key = s.split('=').next().unwrap_or("").trim();
            config = serde_json::from_value::<CaseConfig>(tree.clone()).map_err(|e| {
                let mut message = format!("in `--set {s}`: {e}");
                if let Some(r) = validate::allowed(key) {
                    message.push_str(&format!("; allowed {r}"));
                }
                ConfigError {
                    file: "--set".into(),
                    key: key.to_string(),
                    line_col: None,
                    message,
                }
            })?;
        }
    }
    validate::validate(&config).map_err(|(key, message)| match set_for(sets, &key) {
        Some(_) => ConfigError {
            file: "--set".into(),
            line_col: None,
            message,
            key,
        },
        None => in_file((key, message)),
    })?;
    Ok(config)
}

/// Read and parse a case file.
pub fn load_case(path: &Path, sets: &[String]) -> Result<LoadedCase, ConfigError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
        file: file.clone(),
        key: String::new(),
        line_col: None,
        message: format!("cannot read the case file: {e}"),
    })?;
    let mut config = parse_case(&text, &file, sets)?;
    if config.name.is_none() {
        config.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    Ok(LoadedCase {
        config,
        text,
        path: file,
    })
}

/// Apply one `key.path=value` override to a JSON tree of the configuration.
pub fn apply_set(tree: &mut serde_json::Value, set: &str) -> Result<(), ConfigError> {
    let err = |key: &str, message: String| ConfigError {
        file: "--set".into(),
        key: key.to_string(),
        line_col: None,
        message,
    };
    let Some((key, value)) = set.split_once('=') else {
        return Err(err(
            set,
            "expected KEY=VALUE, e.g. numerics.spacing=0.005".into(),
        ));
    };
    let key = key.trim();
    let parsed: serde_json::Value = serde_saphyr::from_str(value.trim()).map_err(|e| {
        let e = e.without_snippet().to_string();
        err(
            key,
            format!("cannot parse value `{value}`: {}", strip_position(&e)),
        )
    })?;
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(err(key, "empty component in the key path".into()));
    }
    let mut node = tree;
    for (i, part) in parts.iter().enumerate() {
        let last = i + 1 == parts.len();
        if node.is_null() {
            *node = serde_json::Value::Object(Default::default());
        }
        let Some(map) = node.as_object_mut() else {
            return Err(err(
                key,
                format!("`{}` is a value, not a section", parts[..i].join(".")),
            ));
        };
        if last {
            map.insert(part.to_string(), parsed);
            return Ok(());
        }
        node = map
            .entry(part.to_string())
            .or_insert(serde_json::Value::Null);
    }
    Ok(())
}

/// A stable 64-bit FNV-1a hash of the resolved configuration (canonical JSON).
pub fn config_hash(config: &CaseConfig) -> String {
    let json = serde_json::to_string(config).expect("config serialises");
    format!("{:016x}", fnv1a(json.as_bytes()))
}

/// FNV-1a, 64 bit.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}
