//! The keys of the scene (`scene.*`): which one, its geometry and the gate.

use super::{closed, key, num, open, Key, Type};
use crate::config::schema::{default_gate_speed, default_gate_thickness, default_lift_height};

/// The scene's keys, in the file's order.
pub(super) static SCENE: &[Key] = &[
    key(
        "scene.kind",
        Type::Choice(&["dam_break", "water_column", "hydrostatic_tank", "channel"]),
        "",
        || "required".into(),
        None,
        "which scene to build; the keys below that a kind does not use must be left out",
    ),
    key(
        "scene.dimensions",
        Type::Integer,
        "",
        || "2".into(),
        closed(2.0, 3.0),
        "2, or 3: z across the channel between side walls `scene.canal_width` apart",
    )
    .also("3D: thesis walls, no pressure memory"),
    key(
        "scene.symmetry",
        Type::Bool,
        "",
        || "false".into(),
        None,
        "3D dam_break, channel: only the half width z in [0, W/2], with a free-slip symmetry plane at the centreline",
    ),
    key(
        "scene.side_walls",
        Type::Choice(&["no_slip", "free_slip"]),
        "",
        || "`numerics.wall`".into(),
        None,
        "3D: the side walls' velocity condition (free_slip: walls that hold no shear)",
    ),
    key(
        "scene.slope_deg",
        Type::Number,
        "degrees",
        || "0".into(),
        closed(0.0, 60.0),
        "dam_break: bed inclination α; gravity is 9.81 (sin α, −cos α) in the bed frame",
    ),
    key(
        "scene.gate.method",
        Type::Choice(&["instant", "lift"]),
        "",
        || "`instant` (no `scene.gate`)".into(),
        None,
        "dam_break: the gate removed at t = 0, or lifted along the bed normal",
    ),
    key(
        "scene.gate.speed",
        Type::Number,
        "m/s",
        || num(default_gate_speed()),
        open(0.0, 100.0),
        "lifting speed along the bed normal",
    ),
    key(
        "scene.gate.lift_height",
        Type::Number,
        "m",
        || num(default_lift_height()),
        open(0.0, 10.0),
        "how far the gate is lifted, then held",
    ),
    key(
        "scene.gate.thickness",
        Type::Number,
        "m",
        || num(default_gate_thickness()),
        open(0.0, 1.0),
        "thickness of the gate plate along the bed (round(thickness/l0) columns)",
    )
    .also("the gate ends before the end wall"),
    key(
        "scene.canal_length",
        Type::Number,
        "m",
        || "required (dam_break)".into(),
        open(0.0, 100.0),
        "bed length from the back wall to the end wall",
    ),
    key(
        "scene.wall_height",
        Type::Number,
        "m",
        || "required (dam_break, water_column, hydrostatic_tank)".into(),
        open(0.0, 100.0),
        "wall height normal to the bed",
    ),
    key(
        "scene.reservoir_length",
        Type::Number,
        "m",
        || "required (dam_break)".into(),
        open(0.0, 100.0),
        "reservoir length along the bed (the gate's position)",
    )
    .also("below `scene.canal_length`; at least 2 l0"),
    key(
        "scene.fill_depth",
        Type::Number,
        "m",
        || "required (dam_break, hydrostatic_tank)".into(),
        open(0.0, 100.0),
        "bed-normal fill depth H (at the gate for a dam-break)",
    )
    .also("at most `scene.wall_height`; at least 2 l0"),
    key(
        "scene.column_width",
        Type::Number,
        "m",
        || "required (water_column)".into(),
        open(0.0, 100.0),
        "water column width a",
    )
    .also("at most `scene.tank_width`; at least 2 l0"),
    key(
        "scene.column_height",
        Type::Number,
        "m",
        || "required (water_column)".into(),
        open(0.0, 100.0),
        "water column height",
    )
    .also("at most `scene.wall_height`; at least 2 l0"),
    key(
        "scene.tank_width",
        Type::Number,
        "m",
        || "required (water_column, hydrostatic_tank)".into(),
        open(0.0, 100.0),
        "tank width",
    )
    .also("hydrostatic_tank: at least 2 l0"),
    key(
        "scene.flow",
        Type::Choice(&["poiseuille", "couette"]),
        "",
        || "required (channel)".into(),
        None,
        "channel: driven by a body force, or by the top plate",
    ),
    key(
        "scene.channel_height",
        Type::Number,
        "m",
        || "required (channel)".into(),
        open(0.0, 100.0),
        "distance between the channel's plates",
    )
    .also("at least 4 l0"),
    key(
        "scene.body_force",
        Type::Number,
        "m/s^2",
        || "required (poiseuille)".into(),
        open(0.0, 1e4),
        "body force per unit mass along x",
    ),
    key(
        "scene.wall_speed",
        Type::Number,
        "m/s",
        || "required (couette)".into(),
        open(0.0, 1e3),
        "top plate speed along x",
    ),
    key(
        "scene.canal_width",
        Type::Number,
        "m",
        || "off".into(),
        open(0.0, 100.0),
        "2D: side-wall friction of a canal of width W, a drag −ν κ(h/W) u (not hydrostatic_tank); 3D: the width between the side walls",
    )
    .also("3D: at least 3 l0; default the tank width, the column width, 0.30 (dam_break: the flume), the channel height"),
    key(
        "scene.reconstructed_geometry",
        Type::Bool,
        "",
        || "false".into(),
        None,
        "the geometry is a reconstruction, not the published tables",
    ),
    key(
        "scene.note",
        Type::Text,
        "",
        || "none".into(),
        None,
        "where the geometry comes from",
    ),
    key(
        "scene.measured_fronts",
        Type::Text,
        "",
        || "none".into(),
        None,
        "CSV of measured fronts (t in s, x_f in m) that the report overlays",
    ),
];
