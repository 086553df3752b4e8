//! Particles as a struct of arrays, owned by one `Simulation`. Everything the next step depends
//! on lives here, so that a checkpoint of a `State` resumes a run bit for bit.

/// What a particle is.
#[repr(u8)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    /// Moves with the flow.
    Fluid = 0,
    /// Fixed wall row on the boundary: pressure from its own number density.
    Wall = 1,
    /// Fixed ghost (dummy) row behind a wall: pressure extrapolated from its mirror wall particle.
    Ghost = 2,
    /// Wall row of the moving gate.
    GateWall = 3,
    /// Ghost row of the moving gate.
    GateGhost = 4,
    /// Taken out of the scene (a gate lifted clear of the fluid); does no work.
    Removed = 5,
}

impl Kind {
    /// Wall rows compute their number density and pressure.
    #[inline(always)]
    pub fn is_wall_row(self) -> bool {
        matches!(self, Kind::Wall | Kind::GateWall)
    }
    /// Ghost rows take their pressure from their mirror.
    #[inline(always)]
    pub fn is_ghost(self) -> bool {
        matches!(self, Kind::Ghost | Kind::GateGhost)
    }
    /// Part of the gate.
    #[inline(always)]
    pub fn is_gate(self) -> bool {
        matches!(self, Kind::GateWall | Kind::GateGhost)
    }
    /// Any boundary particle still in the scene.
    #[inline(always)]
    pub fn is_boundary(self) -> bool {
        !matches!(self, Kind::Fluid | Kind::Removed)
    }
    /// The stable number written to files.
    pub fn code(self) -> u8 {
        self as u8
    }
    /// Inverse of `code`.
    pub fn from_code(c: u8) -> Option<Kind> {
        Some(match c {
            0 => Kind::Fluid,
            1 => Kind::Wall,
            2 => Kind::Ghost,
            3 => Kind::GateWall,
            4 => Kind::GateGhost,
            5 => Kind::Removed,
            _ => return None,
        })
    }
}

/// Which time-step limit set the last step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DtLimit {
    /// C l0 / (c0 + |u|max).
    Acoustic,
    /// C l0² / ν.
    Viscous,
    /// C √(l0 / |a|max).
    Force,
    /// The user's `numerics.dt_max`.
    Cap,
    /// The user's `numerics.dt_fixed` (no limit applied).
    Fixed,
}

impl DtLimit {
    /// Number of limits (length of per-limit step counters).
    pub const COUNT: usize = 5;
    /// Name written to the series.
    pub fn name(self) -> &'static str {
        match self {
            DtLimit::Acoustic => "acoustic",
            DtLimit::Viscous => "viscous",
            DtLimit::Force => "force",
            DtLimit::Cap => "cap",
            DtLimit::Fixed => "fixed",
        }
    }
    /// Stable code for binary files.
    pub fn code(self) -> u8 {
        self as u8
    }
    /// Inverse of `code`.
    pub fn from_code(c: u8) -> Option<DtLimit> {
        [
            DtLimit::Acoustic,
            DtLimit::Viscous,
            DtLimit::Force,
            DtLimit::Cap,
            DtLimit::Fixed,
        ]
        .get(c as usize)
        .copied()
    }
}

/// The whole dynamic state. Arrays are indexed by particle slot; slots are re-ordered by cell when
/// the neighbour list is rebuilt, `id` follows each particle.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Simulated time, s.
    pub t: f64,
    /// Steps taken.
    pub step: u64,
    /// Last time step, s.
    pub dt: f64,
    /// Which limit set `dt`.
    pub dt_limit: DtLimit,
    /// Largest fluid speed after the last step, m/s.
    pub v_max: f64,
    /// Largest fluid acceleration of the last step, m/s².
    pub a_max: f64,
    /// The gate still takes part.
    pub gate_active: bool,
    /// Bed-frame position, m.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Velocity, m/s (walls: the wall's own velocity).
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    /// Pressure, Pa.
    pub p: Vec<f64>,
    /// Particle number density (dimensionless; n/n0 is the density ratio).
    pub n: Vec<f64>,
    /// Kind of each particle.
    pub kind: Vec<Kind>,
    /// Stable particle number.
    pub id: Vec<u32>,
    /// Free-surface flag (n* < β n0).
    pub surface: Vec<bool>,
    /// Boundary particles: unit normal of their wall, pointing into the fluid.
    pub nx: Vec<f64>,
    pub ny: Vec<f64>,
    /// Boundary particles: distance behind the wall's boundary line, m (wall row: l0/2).
    pub depth: Vec<f64>,
    /// Ghosts: id of the wall-row particle their pressure is extrapolated from.
    pub mirror: Vec<u32>,
    /// Positions at the last neighbour-list rebuild (the list is a cache rebuilt from these).
    pub x_ref: Vec<f64>,
    pub y_ref: Vec<f64>,
}

impl State {
    /// Number of particles (all kinds).
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Count particles of one kind.
    pub fn count(&self, k: Kind) -> usize {
        self.kind.iter().filter(|&&q| q == k).count()
    }

    /// Re-order every per-particle array: new slot i holds old slot `perm[i]`.
    pub fn permute(&mut self, perm: &[u32]) {
        fn apply<T: Copy>(a: &mut Vec<T>, perm: &[u32]) {
            let b: Vec<T> = perm.iter().map(|&i| a[i as usize]).collect();
            *a = b;
        }
        apply(&mut self.x, perm);
        apply(&mut self.y, perm);
        apply(&mut self.u, perm);
        apply(&mut self.v, perm);
        apply(&mut self.p, perm);
        apply(&mut self.n, perm);
        apply(&mut self.kind, perm);
        apply(&mut self.id, perm);
        apply(&mut self.surface, perm);
        apply(&mut self.nx, perm);
        apply(&mut self.ny, perm);
        apply(&mut self.depth, perm);
        apply(&mut self.mirror, perm);
        apply(&mut self.x_ref, perm);
        apply(&mut self.y_ref, perm);
    }
}

/// Builder used by scenes: push particles one at a time.
#[derive(Debug, Default)]
pub struct ParticleSet {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub kind: Vec<Kind>,
    pub nx: Vec<f64>,
    pub ny: Vec<f64>,
    pub depth: Vec<f64>,
    pub mirror: Vec<u32>,
}

impl ParticleSet {
    /// Add a fluid particle at rest.
    pub fn fluid(&mut self, x: f64, y: f64) {
        let id = self.x.len() as u32;
        self.push(x, y, (0.0, 0.0), Kind::Fluid, (0.0, 0.0), 0.0, id);
    }

    /// Add one particle; returns its id.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        x: f64,
        y: f64,
        vel: (f64, f64),
        kind: Kind,
        normal: (f64, f64),
        depth: f64,
        mirror: u32,
    ) -> u32 {
        let id = self.x.len() as u32;
        self.x.push(x);
        self.y.push(y);
        self.u.push(vel.0);
        self.v.push(vel.1);
        self.kind.push(kind);
        self.nx.push(normal.0);
        self.ny.push(normal.1);
        self.depth.push(depth);
        self.mirror.push(mirror);
        id
    }

    /// Turn the set into a state at t = 0 with pressure `p` per particle.
    pub fn into_state(self, p: Vec<f64>, n0: f64) -> State {
        let len = self.x.len();
        State {
            t: 0.0,
            step: 0,
            dt: 0.0,
            dt_limit: DtLimit::Acoustic,
            v_max: 0.0,
            a_max: 0.0,
            gate_active: self.kind.iter().any(|k| k.is_gate()),
            x_ref: self.x.clone(),
            y_ref: self.y.clone(),
            x: self.x,
            y: self.y,
            u: self.u,
            v: self.v,
            p,
            n: vec![n0; len],
            kind: self.kind,
            id: (0..len as u32).collect(),
            surface: vec![false; len],
            nx: self.nx,
            ny: self.ny,
            depth: self.depth,
            mirror: self.mirror,
        }
    }
}
