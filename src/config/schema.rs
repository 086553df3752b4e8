//! The case file's schema: one serde struct per section, every field with its unit. Unknown keys
//! are refused. The solver's scheme choices are `mps`'s own enums, named here through serde.

use serde::{Deserialize, Serialize};

pub use crate::mps::pressure::semi_implicit::Ppe;
pub use crate::mps::schemes::{
    Boundary, PressureGradient, PressureScheme, ViscousScheme, WallCondition,
};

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
    /// Thickness of the gate plate along the bed, m (experiment: a carbon plate 0.04 m thick).
    /// A fixed length, whatever the spacing: the slab has round(thickness/l0) columns (at least
    /// one). Range (0, 1], and the gate must end before the end wall.
    #[serde(default = "default_gate_thickness")]
    pub thickness: f64,
}

pub(super) fn default_gate_thickness() -> f64 {
    0.04
}

pub(super) fn default_lift_height() -> f64 {
    0.30
}

pub(super) fn default_gate_speed() -> f64 {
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
    /// 2 (default) or 3: in 3D, z runs across the channel between side walls
    /// `scene.canal_width` apart.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimensions: Option<u32>,
    /// 3D dam_break and channel: simulate the half width z ∈ [0, W/2] with a free-slip
    /// symmetry plane at the centreline z = W/2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub symmetry: Option<bool>,
    /// 3D: the side walls' velocity condition, `no_slip` (default: `numerics.wall`) or
    /// `free_slip` (the 2D experiment between walls that hold no shear).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side_walls: Option<crate::mps::WallCondition>,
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
    /// modelled as a drag −ν κ(h/W) u per unit mass, κ from the local depth h so that steady uniform
    /// flow carries the exact flux of an open rectangular channel (half of a 2h × W duct) at any
    /// h/W (`mps::side_wall`). Off unless given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub canal_width: Option<f64>,
    /// True when the geometry is a reconstruction (study.md), not the published tables.
    /// (`dimensions` is read through `SceneConfig::three_d`.)
    #[serde(default)]
    pub reconstructed_geometry: bool,
    /// Free text describing where the geometry comes from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Optional CSV of measured fronts (columns t in s, x_f in m) that post-processing overlays.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured_fronts: Option<String>,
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
    /// has moved half of it. Range [0, 2]. Default: the pressure scheme's
    /// ([`PressureScheme::default_skin`]); it sets the cost, and the results only through the
    /// order of the sums (the last bits).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skin: Option<f64>,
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
    /// `symmetric` (default with either pressure scheme; see
    /// [`PressureScheme::default_gradient`]), `repulsive` or `thesis`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure_gradient: Option<PressureGradient>,
    /// `no_slip` (default) or `free_slip`.
    pub wall: WallCondition,
    /// Wall and free-surface treatment: `thesis` (default: summation density, p = 0 on the
    /// surface, walls from their own density) or `extrapolated` (continuity density from a
    /// hydrostatic start, walls extrapolated from the fluid, corrected gradient; see
    /// [`Boundary`]).
    #[serde(skip_serializing_if = "Boundary::is_default")]
    pub boundary: Boundary,
    /// `extrapolated` only: the coefficient δ of the density diffusion (its hydrostatic part
    /// subtracted), D_i = δ l0 c0 ∇²(n − n_hydrostatic). Range [0, 1]. Default 0.5.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub density_diffusion: Option<f64>,
    /// `weakly_compressible` (default: the Tait equation of state, the thesis's scheme),
    /// `semi_implicit` (a pressure Poisson equation; no sound speed: Δt follows the flow) or
    /// `auto` (the cheaper for the scene, resolved when the case is loaded: `config::auto`).
    #[serde(skip_serializing_if = "PressureScheme::is_default")]
    pub pressure: PressureScheme,
    /// What `pressure: auto` chose and why (set when the case is loaded; not part of the
    /// case file or its hash, which name the chosen scheme).
    #[serde(skip)]
    pub pressure_auto: Option<String>,
    /// The semi-implicit pressure's parameters (see [`Ppe`]; every one has a default).
    #[serde(skip_serializing_if = "Ppe::is_default")]
    pub ppe: Ppe,
    /// `explicit`, `implicit` or `auto` viscosity. Default: follows `pressure` (explicit with
    /// `weakly_compressible`, implicit with `semi_implicit`, which refuses `explicit`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viscosity: Option<ViscousScheme>,
    /// Implicit viscosity: conjugate-gradient tolerance on the residual relative to the
    /// right-hand side. Range (0, 1e-2]. Default 1e-5: measured on the thesis case (l0 = 0.01 m,
    /// semi-implicit, 20 s), 1e-5 against 1e-6 moved the 20 s fronts by 0.001 % (0°) and
    /// 0.04 % (24°) and cut the iterations per step from 26.8 to 21.4 and 23.2 to 18.1 (1e-4:
    /// 0.02 % and 0.07 %, 16.0 and 13.1).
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
    /// Smallest distance between particles, in l0: at the end of each step a fluid particle
    /// closer than this to another particle is moved apart to it (`mps::separation`). Range
    /// [0, 0.9]; 0: off. Default: the pressure scheme's ([`PressureScheme::default_min_distance`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_distance: Option<f64>,
}

impl Numerics {
    /// The pressure-gradient form: the one named, or the pressure scheme's default.
    pub fn pressure_gradient(&self) -> PressureGradient {
        self.pressure_gradient
            .unwrap_or_else(|| self.pressure.default_gradient())
    }

    /// The smallest distance between particles, in l0 (0: off): the one named, or the pressure
    /// scheme's default.
    pub fn min_distance(&self) -> f64 {
        self.min_distance
            .unwrap_or_else(|| self.pressure.default_min_distance())
    }

    /// The Verlet skin, in l0: the one named, or the pressure scheme's default.
    pub fn skin(&self) -> f64 {
        self.skin.unwrap_or_else(|| self.pressure.default_skin())
    }

    /// The viscous scheme: the one named, or the pressure scheme's default.
    pub fn viscosity(&self) -> ViscousScheme {
        self.viscosity
            .unwrap_or_else(|| self.pressure.default_viscosity())
    }
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            spacing: 0.01,
            re_pnd: 3.1,
            re_grad: 3.1,
            re_lap: 3.1,
            skin: None,
            c0: None,
            cfl: 0.2,
            viscous_coef: 0.125,
            force_coef: 0.25,
            dt_max: None,
            dt_fixed: None,
            beta: 0.92,
            pressure_gradient: None,
            wall: WallCondition::NoSlip,
            boundary: Boundary::Thesis,
            density_diffusion: None,
            pressure: PressureScheme::WeaklyCompressible,
            pressure_auto: None,
            ppe: Ppe::default(),
            viscosity: None,
            implicit_tolerance: 1e-5,
            implicit_max_iterations: 500,
            wall_extrapolation_max: 4.0,
            gamma: 7.0,
            clip_negative_pressure: true,
            collision: false,
            collision_distance: 0.85,
            collision_restitution: 0.2,
            min_distance: None,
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
    /// The fluid.
    pub fluid: Fluid,
    /// The scene to build.
    pub scene: SceneConfig,
    /// Numerical parameters (every one has a default).
    #[serde(default)]
    pub numerics: Numerics,
    /// Run length and threads.
    pub run: RunConfig,
    /// What to write (every field has a default).
    #[serde(default)]
    pub output: OutputConfig,
}

impl SceneConfig {
    /// A 3D scene (`scene.dimensions: 3`).
    pub fn three_d(&self) -> bool {
        self.dimensions == Some(3)
    }
}
