//! Builds the particles of a scene from its configuration: fluid on a square lattice of spacing
//! l0 (cell-centred, so the fluid occupies exactly its nominal area), walls as one wall row on
//! the boundary side plus as many ghost rows as the largest radius needs.

use crate::config::{CaseConfig, ChannelFlow, GateMethod, SceneKind};
use crate::state::{Kind, ParticleSet};

pub mod gate;
pub mod start;

pub use crate::mps::params::G;

/// A built scene: particles and the physical set-up the solver needs.
#[derive(Debug)]
pub struct Scene {
    pub particles: ParticleSet,
    /// Initial pressure of every particle (hydrostatic), Pa.
    pub pressure: Vec<f64>,
    /// Gravity in the bed frame, m/s².
    pub gravity: [f64; 2],
    /// Extra body force per unit mass, m/s² (channel flows).
    pub body_force: [f64; 2],
    /// Period along x, m, for periodic channels.
    pub period_x: Option<f64>,
    /// Highest initial fluid level above the bed, m (sets the default c0).
    pub h_max: f64,
    /// A speed scale the flow may reach, m/s (sets the default c0).
    pub u_ref: f64,
    /// Gate lifting speed, m/s (0 when there is no moving gate).
    pub gate_speed: f64,
    /// How far the gate is lifted before it stops, m.
    pub gate_lift: f64,
    /// Interior of the container, m: [x_min, x_max, y_min, y_max]; fluid outside it has leaked.
    pub bounds: [f64; 4],
    /// 3D: the interior between the side walls, [z_min, z_max], m (2D: unbounded).
    pub bounds_z: [f64; 2],
    /// Height of the end walls' tops above the bed, m (infinite without end walls): fluid that
    /// leaves [x_min, x_max] above it went over a wall (an outflow, not a leak).
    pub wall_top: f64,
    /// Initial fluid area per unit width, m² (3D: the volume over the width between the side
    /// walls).
    pub fluid_area: f64,
    /// A point of the free surface at rest, m (hydrostatic pressure ρ g·(r − r_s)).
    pub surface_point: (f64, f64),
    /// A wall that holds the fluid at rest while the start settles and is taken out at t = 0
    /// (the instant gate, the water column's dam): the ids of its particles, the last ones.
    pub holding: Option<std::ops::Range<u32>>,
    /// Lengths moved onto the particle lattice (a wall must sit half a spacing from the last
    /// fluid column), one line each for the run to print.
    pub adjusted: Vec<String>,
}

/// Adds one straight wall: `m` columns along `tangent` from `start` (a point on the boundary
/// line), `rows` rows behind the line opposite to `normal`. Row 0 is the wall row.
#[allow(clippy::too_many_arguments)]
fn add_wall(
    set: &mut ParticleSet,
    start: (f64, f64),
    tangent: (f64, f64),
    normal: (f64, f64),
    m: usize,
    rows: usize,
    l0: f64,
    vel: (f64, f64),
) {
    let (kw, kg) = (Kind::Wall, Kind::Ghost);
    for i in 0..m {
        let s = (i as f64 + 0.5) * l0;
        let base = (start.0 + s * tangent.0, start.1 + s * tangent.1);
        let mut mirror = 0;
        for k in 0..rows {
            let d = (k as f64 + 0.5) * l0;
            let (x, y) = (base.0 - d * normal.0, base.1 - d * normal.1);
            let kind = if k == 0 { kw } else { kg };
            let id = set.push(x, y, vel, kind, normal, d, mirror);
            if k == 0 {
                mirror = id;
                set.mirror[id as usize] = id;
            }
        }
    }
}

fn cells(len: f64, l0: f64) -> usize {
    (len / l0).round().max(1.0) as usize
}

/// `len` moved to the nearest whole number of spacings (where the fluid lattice puts it); a
/// change of more than 1e-6 l0 is noted in `adjusted` with the key it came from.
fn snap(len: f64, l0: f64, key: &str, adjusted: &mut Vec<String>) -> f64 {
    let n = cells(len, l0);
    let snapped = n as f64 * l0;
    if (snapped - len).abs() > 1e-6 * l0 {
        adjusted.push(format!(
            "{key} {len} m is not a whole number of spacings (l0 = {l0} m): walls and fluid use {snapped:.6} m ({n} x l0)"
        ));
    }
    snapped
}

/// A rectangular open-top box: bed from x = 0 to `width`, vertical walls at both ends. Returns
/// the height of the walls' tops above the bed, m.
fn add_box(set: &mut ParticleSet, width: f64, wall_h: f64, rows: usize, l0: f64) -> f64 {
    let below = rows as f64 * l0;
    let m_side = rows + cells(wall_h, l0);
    let bed = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), cells(width, l0));
    let back = ((0.0, -below), (0.0, 1.0), (1.0, 0.0), m_side);
    let end = ((width, -below), (0.0, 1.0), (-1.0, 0.0), m_side);
    for (start, tangent, normal, m) in [bed, back, end] {
        add_wall(set, start, tangent, normal, m, rows, l0, (0.0, 0.0));
    }
    cells(wall_h, l0) as f64 * l0
}

/// Fluid on the lattice inside [0, width] × [0, h(x)).
fn add_fluid(set: &mut ParticleSet, width: f64, l0: f64, h: impl Fn(f64) -> f64) {
    for i in 0..cells(width, l0) {
        let x = (i as f64 + 0.5) * l0;
        let top = h(x);
        let mut j = 0;
        loop {
            let y = (j as f64 + 0.5) * l0;
            if y >= top {
                break;
            }
            set.fluid(x, y);
            j += 1;
        }
    }
}

/// The dam-break's reservoir: the configured fluid area `q` (m²) as round(q/l0²) particles on
/// the lattice of a reservoir `width` m long (the snapped one): the lattice points lowest
/// relative to the surface `top(x)` (m) first, so that a partly filled top row is spread evenly
/// along it (level ties broken by the columns' van der Corput order). Whole rows alone would make
/// the fluid area jump with l0 (+2.7 % at l0 = 0.02 m, −0.9 % at 0.00714 m for the thesis case),
/// which the fronts follow. Particles are pushed column by column, bottom up. (The hydrostatic
/// pressures and the depth scale keep the configured surface: the fill departs from it by less
/// than l0/2.)
fn add_reservoir(set: &mut ParticleSet, width: f64, l0: f64, q: f64, top: impl Fn(f64) -> f64) {
    let n = cells(width, l0);
    let count = (q / (l0 * l0)).round() as usize;
    // Each column's candidates up to two spacings above the nominal surface, keyed by their
    // height over it (to 1e-9 l0, so that a level row ties) and then by the column's place in
    // the van der Corput sequence.
    let vdc = |mut i: usize| {
        let (mut v, mut b) = (0.0, 0.5);
        while i > 0 {
            v += b * (i & 1) as f64;
            i >>= 1;
            b *= 0.5;
        }
        v
    };
    let mut keys: Vec<(i64, f64, usize)> = Vec::new();
    for i in 0..n {
        let x = (i as f64 + 0.5) * l0;
        let t = top(x);
        let mut j = 0;
        while (j as f64 + 0.5) * l0 < t + 2.0 * l0 {
            let over = ((j as f64 + 0.5) * l0 - t) / l0;
            keys.push(((over * 1e9).round() as i64, vdc(i), i));
            j += 1;
        }
    }
    keys.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut per_column = vec![0usize; n];
    for &(_, _, i) in keys.iter().take(count) {
        per_column[i] += 1;
    }
    for (i, &m) in per_column.iter().enumerate() {
        for j in 0..m {
            set.fluid((i as f64 + 0.5) * l0, (j as f64 + 0.5) * l0);
        }
    }
}

/// The fluid area of a reservoir `length` m long filled to `depth` m at its gate end, on a bed of
/// slope tan α = `tan` (horizontal surface: the depth falls by tan α per metre towards the back
/// wall, and the back of the reservoir is dry where it would go negative), m².
fn reservoir_area(length: f64, depth: f64, tan: f64) -> f64 {
    if tan <= 0.0 || depth >= length * tan {
        length * depth - 0.5 * length * length * tan.max(0.0)
    } else {
        0.5 * depth * depth / tan
    }
}

/// Number of rows (wall + ghosts) a radius of `re_max` spacings needs.
pub fn wall_rows(re_max: f64) -> usize {
    re_max.floor() as usize + 1
}

/// Hydrostatic pressure ρ g·(r − r_s) of every particle, Pa, clipped at 0, from the free-surface
/// point r_s (m) and gravity g (m/s²).
fn hydrostatic(set: &ParticleSet, rho: f64, gravity: [f64; 2], surface: (f64, f64)) -> Vec<f64> {
    set.x
        .iter()
        .zip(&set.y)
        .map(|(&x, &y)| {
            let p = rho * (gravity[0] * (x - surface.0) + gravity[1] * (y - surface.1));
            p.max(0.0)
        })
        .collect()
}

/// What one scene kind lays out: its particles and the set-up the solver needs, before the
/// shared hydrostatic pressure and fluid area.
struct Layout {
    set: ParticleSet,
    gravity: [f64; 2],
    body_force: [f64; 2],
    period_x: Option<f64>,
    gate_speed: f64,
    gate_lift: f64,
    u_ref: f64,
    surface_point: (f64, f64),
    bounds: [f64; 4],
    wall_top: f64,
    h_max: f64,
    holding: Option<std::ops::Range<u32>>,
}

impl Layout {
    /// `set` under the vertical gravity, with no gate, body force, period or walls' top.
    fn of(set: ParticleSet, bounds: [f64; 4], h_max: f64, surface_point: (f64, f64)) -> Layout {
        Layout {
            set,
            gravity: [0.0, -G],
            body_force: [0.0, 0.0],
            period_x: None,
            gate_speed: 0.0,
            gate_lift: 0.0,
            u_ref: 0.0,
            surface_point,
            bounds,
            wall_top: f64::INFINITY,
            h_max,
            holding: None,
        }
    }
}

/// The thesis's canal on a slope: the reservoir against the back wall behind its gate.
fn dam_break(c: &CaseConfig, rows: usize, adjusted: &mut Vec<String>) -> Layout {
    let s = &c.scene;
    let l0 = c.numerics.spacing;
    let mut set = ParticleSet::default();
    let mut gate_speed = 0.0;
    let mut gate_lift = 0.0;
    let mut holding = None;
    let alpha = s.slope_deg.unwrap_or(0.0).to_radians();
    // libm: the same bits on every machine (the platform libm may pick code by CPU).
    let gravity = [G * libm::sin(alpha), -G * libm::cos(alpha)];
    let canal = snap(s.canal_length.unwrap(), l0, "scene.canal_length", adjusted);
    let wall_h = s.wall_height.unwrap();
    // The reservoir is a whole number of spacings; the lattice is shifted along the bed so that
    // its gate stays at the configured L and the back wall takes the rounding (within l0/2 of
    // x = 0): the front starts where the flume's does at every spacing.
    let length = s.reservoir_length.unwrap();
    let columns = cells(length, l0);
    let res = columns as f64 * l0;
    let shift = if (length - res).abs() > 1e-6 * l0 {
        length - res
    } else {
        0.0
    };
    let depth = s.fill_depth.unwrap();
    let wall_top = add_box(&mut set, canal, wall_h, rows, l0);
    let m = cells(wall_h, l0);
    let lift = s.gate.as_ref().filter(|g| g.method == GateMethod::Lift);
    if let Some(g) = lift {
        gate_speed = g.speed;
        gate_lift = g.lift_height;
        gate::add_gate(&mut set, res, g.thickness, m, l0, (0.0, g.speed));
    }
    let tan = libm::tan(alpha);
    let q = reservoir_area(length, depth, tan);
    add_reservoir(&mut set, res, l0, q, |x| depth - (res - x) * tan);
    if lift.is_none() {
        holding = Some(gate::add_gate(
            &mut set,
            res,
            rows as f64 * l0,
            m,
            l0,
            (0.0, 0.0),
        ));
    }
    if shift != 0.0 {
        set.x.iter_mut().for_each(|x| *x += shift);
        adjusted.push(format!(
            "scene.reservoir_length {length} m is not a whole number of spacings \
             (l0 = {l0} m): the reservoir is {columns} x l0 = {res:.6} m with its gate \
             at {length} m, so the back wall sits at x = {shift:.6} m"
        ));
    }
    let bounds = [shift, canal + shift, 0.0, wall_h.max(depth) * 4.0];
    Layout {
        gravity,
        gate_speed,
        gate_lift,
        wall_top,
        holding,
        ..Layout::of(set, bounds, depth, (res + shift, depth))
    }
}

/// Koshizuka & Oka's water column against the left wall of a tank, held by a dam until t = 0.
fn water_column(c: &CaseConfig, rows: usize, adjusted: &mut Vec<String>) -> Layout {
    let s = &c.scene;
    let l0 = c.numerics.spacing;
    let mut set = ParticleSet::default();
    let w = snap(s.tank_width.unwrap(), l0, "scene.tank_width", adjusted);
    let wall_h = s.wall_height.unwrap();
    let a = snap(s.column_width.unwrap(), l0, "scene.column_width", adjusted);
    let hc = s.column_height.unwrap();
    let wall_top = add_box(&mut set, w, wall_h, rows, l0);
    add_fluid(&mut set, a, l0, |_| hc);
    let m = cells(wall_h, l0);
    let holding = Some(gate::add_gate(
        &mut set,
        a,
        rows as f64 * l0,
        m,
        l0,
        (0.0, 0.0),
    ));
    Layout {
        u_ref: 2.0 * (G * hc).sqrt(),
        wall_top,
        holding,
        ..Layout::of(set, [0.0, w, 0.0, wall_h * 4.0], hc, (0.0, hc))
    }
}

/// Fluid at rest in a closed-bottom tank.
fn hydrostatic_tank(c: &CaseConfig, rows: usize, adjusted: &mut Vec<String>) -> Layout {
    let s = &c.scene;
    let l0 = c.numerics.spacing;
    let mut set = ParticleSet::default();
    let w = snap(s.tank_width.unwrap(), l0, "scene.tank_width", adjusted);
    let wall_h = s.wall_height.unwrap();
    let depth = s.fill_depth.unwrap();
    let wall_top = add_box(&mut set, w, wall_h, rows, l0);
    add_fluid(&mut set, w, l0, |_| depth);
    Layout {
        wall_top,
        ..Layout::of(set, [0.0, w, 0.0, wall_h * 4.0], depth, (0.0, depth))
    }
}

/// A periodic channel between two plates, driven by a body force (Poiseuille) or by the top
/// plate (Couette).
fn channel(c: &CaseConfig, rows: usize, adjusted: &mut Vec<String>) -> Layout {
    let s = &c.scene;
    let n = &c.numerics;
    let l0 = n.spacing;
    let mut set = ParticleSet::default();
    let hc = snap(
        s.channel_height.unwrap(),
        l0,
        "scene.channel_height",
        adjusted,
    );
    let nu = c.fluid.nu();
    let reach = n.re_pnd.max(n.re_grad).max(n.re_lap) + n.skin();
    let ncols = ((3.0 * reach).ceil() as usize + 1).max(12);
    let period = ncols as f64 * l0;
    let top_speed = match s.flow {
        Some(ChannelFlow::Couette) => s.wall_speed.unwrap_or(0.0),
        _ => 0.0,
    };
    let (body_force, u_ref) = if s.flow == Some(ChannelFlow::Poiseuille) {
        let f = s.body_force.unwrap_or(0.0);
        ([f, 0.0], f * hc * hc / (8.0 * nu))
    } else {
        ([0.0, 0.0], top_speed)
    };
    // The bottom plate at rest, the top one moving at the Couette speed.
    let bottom = ((0.0, 0.0), (0.0, 1.0), (0.0, 0.0));
    let top = ((0.0, hc), (0.0, -1.0), (top_speed, 0.0));
    for (start, normal, vel) in [bottom, top] {
        add_wall(&mut set, start, (1.0, 0.0), normal, ncols, rows, l0, vel);
    }
    add_fluid(&mut set, period, l0, |_| hc);
    let bounds = [f64::NEG_INFINITY, f64::INFINITY, 0.0, hc];
    Layout {
        gravity: [0.0, 0.0],
        body_force,
        period_x: Some(period),
        u_ref,
        ..Layout::of(set, bounds, 0.0, (0.0, 0.0))
    }
}

/// Whether a 3D case's side walls are free-slip planes: `scene.side_walls: free_slip`, or no
/// `scene.side_walls` and a free-slip `numerics.wall`.
pub fn free_side_walls(c: &CaseConfig) -> bool {
    use crate::mps::WallCondition::FreeSlip;
    c.scene.side_walls.unwrap_or(c.numerics.wall) == FreeSlip
}

/// The 2D layout `k` extruded across a width `b` (m) between two side walls, for a 3D scene:
/// every particle of the plane repeated at z = (m + 1/2) l0, m = 0 … round(b/l0) − 1 (its mirror
/// the copy of its mirror in the same layer), then `rows` rows of side wall behind z = 0 and
/// z = b covering the plane's whole boundary rectangle (edges and corners included; normal ±z),
/// and the holding wall, extruded, last again. With `symmetry` the wall at z = b is the
/// centreline's free-slip symmetry plane; with `free_sides` both side walls are free-slip.
/// Returns the set and the holding wall's ids.
fn extrude(
    k: &Layout,
    b: f64,
    rows: usize,
    l0: f64,
    (symmetry, free_sides): (bool, bool),
) -> (ParticleSet, Option<std::ops::Range<u32>>) {
    let two = &k.set;
    let n2 = two.x.len();
    let layers = cells(b, l0);
    let (h0, h1) = match &k.holding {
        Some(r) => (r.start as usize, r.end as usize),
        None => (n2, n2),
    };
    let mut set = ParticleSet::default();
    // Ids of the extruded copies: the main part layer by layer, then (after the side walls) the
    // holding wall layer by layer.
    let side = 2 * rows;
    let (xs, ys) = (
        lattice_span(two, |i| two.x[i], l0),
        lattice_span(two, |i| two.y[i], l0),
    );
    let side_count = side * xs.len() * ys.len();
    let id3 = |i: usize, m: usize| -> u32 {
        if i < h0 {
            (m * h0 + i) as u32
        } else {
            (layers * h0 + side_count + m * (h1 - h0) + (i - h0)) as u32
        }
    };
    let copy = |set: &mut ParticleSet, lo: usize, hi: usize| {
        for m in 0..layers {
            let z = (m as f64 + 0.5) * l0;
            for i in lo..hi {
                set.push3(
                    [two.x[i], two.y[i], z],
                    [two.u[i], two.v[i], 0.0],
                    two.kind[i],
                    [two.nx[i], two.ny[i], 0.0],
                    two.depth[i],
                    id3(two.mirror[i] as usize, m),
                );
            }
        }
    };
    copy(&mut set, 0, h0);
    for (z0, dir, slip) in [(0.0, 1.0, free_sides), (b, -1.0, symmetry || free_sides)] {
        for &x in &xs {
            for &y in &ys {
                let mut mirror = 0;
                for r in 0..rows {
                    let d = (r as f64 + 0.5) * l0;
                    let kind = if r == 0 { Kind::Wall } else { Kind::Ghost };
                    let id = set.push3(
                        [x, y, z0 - dir * d],
                        [0.0; 3],
                        kind,
                        [0.0, 0.0, dir],
                        d,
                        mirror,
                    );
                    set.slip[id as usize] = slip;
                    if r == 0 {
                        mirror = id;
                        set.mirror[id as usize] = id;
                    }
                }
            }
        }
    }
    let start = set.x.len() as u32;
    copy(&mut set, h0, h1);
    let holding = k.holding.as_ref().map(|_| start..set.x.len() as u32);
    (set, holding)
}

/// The lattice values from the smallest to the largest of `v` over the boundary particles of
/// `set`, spaced `l0` (the boundary of a 2D layout sits on one lattice).
fn lattice_span(set: &ParticleSet, v: impl Fn(usize) -> f64, l0: f64) -> Vec<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in (0..set.x.len()).filter(|&i| set.kind[i].is_boundary()) {
        lo = lo.min(v(i));
        hi = hi.max(v(i));
    }
    if lo > hi {
        return Vec::new();
    }
    let n = ((hi - lo) / l0).round() as usize;
    (0..=n).map(|k| lo + k as f64 * l0).collect()
}

/// The flume of the experiments (Cochard 2007): 0.30 m between its side walls, m.
pub const FLUME_WIDTH: f64 = 0.30;

/// The width between the side walls of a 3D scene, m: `scene.canal_width`, or the scene's
/// default: the tank's width for the still tank, the column's width for the water column, the
/// experiments' flume for the dam-break, a square duct for the channel.
pub fn width_3d(c: &CaseConfig) -> f64 {
    let s = &c.scene;
    s.canal_width.unwrap_or(match s.kind {
        SceneKind::WaterColumn => s.column_width.unwrap_or(0.0),
        SceneKind::HydrostaticTank => s.tank_width.unwrap_or(0.0),
        SceneKind::DamBreak => FLUME_WIDTH,
        SceneKind::Channel => s.channel_height.unwrap_or(0.0),
    })
}

/// Build the scene of a validated case.
pub fn build(c: &CaseConfig) -> Scene {
    let n = &c.numerics;
    let l0 = n.spacing;
    let rows = wall_rows(n.re_pnd.max(n.re_grad).max(n.re_lap));
    let mut adjusted = Vec::new();
    let kind = match c.scene.kind {
        SceneKind::DamBreak => dam_break,
        SceneKind::WaterColumn => water_column,
        SceneKind::HydrostaticTank => hydrostatic_tank,
        SceneKind::Channel => channel,
    };
    let mut k = kind(c, rows, &mut adjusted);
    let (fluid_area, bounds_z) = if c.scene.three_d() {
        // With a symmetry plane the half width is built (a whole number of spacings).
        let symmetry = c.scene.symmetry == Some(true);
        let w = width_3d(c) * if symmetry { 0.5 } else { 1.0 };
        let key = if symmetry {
            "scene.canal_width (half, scene.symmetry)"
        } else {
            "scene.canal_width"
        };
        let b = snap(w, l0, key, &mut adjusted);
        let free_sides = free_side_walls(c);
        let (set, holding) = extrude(&k, b, rows, l0, (symmetry, free_sides));
        (k.set, k.holding) = (set, holding);
        let n_fluid = k.set.kind.iter().filter(|&&k| k == Kind::Fluid).count();
        (n_fluid as f64 * l0 * l0 * l0 / b, [0.0, b])
    } else {
        let n_fluid = k.set.kind.iter().filter(|&&k| k == Kind::Fluid).count();
        (n_fluid as f64 * l0 * l0, [f64::NEG_INFINITY, f64::INFINITY])
    };
    let pressure = hydrostatic(&k.set, c.fluid.density, k.gravity, k.surface_point);
    Scene {
        particles: k.set,
        pressure,
        gravity: k.gravity,
        body_force: k.body_force,
        period_x: k.period_x,
        h_max: k.h_max,
        u_ref: k.u_ref,
        gate_speed: k.gate_speed,
        gate_lift: k.gate_lift,
        bounds: k.bounds,
        bounds_z,
        wall_top: k.wall_top,
        fluid_area,
        surface_point: k.surface_point,
        holding: k.holding,
        adjusted,
    }
}
