//! The gate of a dam-break: a slab of wall particles `thickness` thick (a fixed length in
//! metres, not a number of spacings), standing on the bed at `x0`. Each particle belongs to the
//! nearest of its three faces (upstream, downstream, lower edge): the face layer is the wall row
//! with that face's outward normal, and the particles inside are ghosts that mirror the face
//! particle in front of them. The lower edge's row takes the downward normal, so fluid passing
//! under the lifted gate sees the edge, not the upstream face.

use crate::state::{Kind, ParticleSet};

/// Which face a particle of the slab belongs to.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Face {
    Upstream,
    Downstream,
    Edge,
}

impl Face {
    fn normal(self) -> (f64, f64) {
        match self {
            Face::Upstream => (-1.0, 0.0),
            Face::Downstream => (1.0, 0.0),
            Face::Edge => (0.0, -1.0),
        }
    }
}

/// Columns of a gate `thickness` m thick on a lattice of spacing `l0` (at least one).
pub fn columns(thickness: f64, l0: f64) -> usize {
    (thickness / l0).round().max(1.0) as usize
}

/// Adds the gate slab: `columns(thickness, l0)` columns from `x0` along the bed, `m` rows from
/// the bed line up, every particle moving at `vel`. Returns the ids of its particles.
pub fn add_gate(
    set: &mut ParticleSet,
    x0: f64,
    thickness: f64,
    m: usize,
    l0: f64,
    vel: (f64, f64),
) -> std::ops::Range<u32> {
    let mx = columns(thickness, l0);
    let first = set.x.len() as u32;
    // The face of cell (i, j) and its depth (in cells) behind that face.
    let face_of = |i: usize, j: usize| -> (Face, usize) {
        let (up, down) = (i, mx - 1 - i);
        if j <= up.min(down) {
            (Face::Edge, j)
        } else if up <= down {
            (Face::Upstream, up)
        } else {
            (Face::Downstream, down)
        }
    };
    let id_of = |i: usize, j: usize| first + (i * m + j) as u32;
    for i in 0..mx {
        for j in 0..m {
            let (x, y) = (x0 + (i as f64 + 0.5) * l0, (j as f64 + 0.5) * l0);
            let (face, k) = face_of(i, j);
            // The face particle this one mirrors: same row (side faces) or column (edge).
            let mirror = match face {
                Face::Upstream => id_of(0, j),
                Face::Downstream => id_of(mx - 1, j),
                Face::Edge => id_of(i, 0),
            };
            let kind = if k == 0 {
                Kind::GateWall
            } else {
                Kind::GateGhost
            };
            let d = (k as f64 + 0.5) * l0;
            set.push(x, y, vel, kind, face.normal(), d, mirror);
        }
    }
    first..set.x.len() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_and_mirrors_of_a_four_column_gate() {
        let mut set = ParticleSet::default();
        let ids = add_gate(&mut set, 1.0, 0.04, 10, 0.01, (0.0, 0.0));
        assert_eq!(ids.len(), 40);
        for id in ids {
            let i = id as usize;
            let m = set.mirror[i] as usize;
            // A mirror is a wall-row particle of the same face (same normal), mirroring itself.
            assert_eq!(set.kind[m], Kind::GateWall);
            assert_eq!(set.mirror[m] as usize, m);
            assert_eq!((set.nx[m], set.ny[m]), (set.nx[i], set.ny[i]));
            // Ghost depth = its distance to the mirror plus half a spacing.
            let dist = (set.x[i] - set.x[m]).hypot(set.y[i] - set.y[m]);
            assert!((set.depth[i] - dist - 0.005).abs() < 1e-12);
        }
    }
}
