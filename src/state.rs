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
    /// A fluid particle that left the domain over the top of a wall (an outflow, not a
    /// blow-up): counted in the series (`particles_out`), does no work.
    Outflow = 6,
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
        !matches!(self, Kind::Fluid | Kind::Removed | Kind::Outflow)
    }
    /// Out of the scene (a removed gate, or fluid that left the domain): no work, no neighbours.
    #[inline(always)]
    pub fn is_gone(self) -> bool {
        matches!(self, Kind::Removed | Kind::Outflow)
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
            6 => Kind::Outflow,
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
    /// C l0 / |u|max: the flow's own Courant limit (semi-implicit pressure).
    Flow,
    /// The growth cap: at most `numerics.ppe.dt_growth` times the last step (semi-implicit).
    Growth,
}

impl DtLimit {
    /// Number of limits (length of per-limit step counters).
    pub const COUNT: usize = 7;
    /// Name written to the series.
    pub fn name(self) -> &'static str {
        match self {
            DtLimit::Acoustic => "acoustic",
            DtLimit::Viscous => "viscous",
            DtLimit::Force => "force",
            DtLimit::Cap => "cap",
            DtLimit::Fixed => "fixed",
            DtLimit::Flow => "flow",
            DtLimit::Growth => "growth",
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
            DtLimit::Flow,
            DtLimit::Growth,
        ]
        .get(c as usize)
        .copied()
    }
}

/// One per-particle array of a `State`, borrowed: what a file writer encodes.
#[derive(Debug, Clone, Copy)]
pub enum Array<'a> {
    /// Real numbers.
    F64(&'a [f64]),
    /// Integers (ids).
    U32(&'a [u32]),
    /// Particle kinds.
    Kind(&'a [Kind]),
    /// Flags.
    Bool(&'a [bool]),
}

/// One per-particle array of a `State`, mutably borrowed (filled when a file is read).
#[derive(Debug)]
pub enum ArrayMut<'a> {
    /// Real numbers.
    F64(&'a mut Vec<f64>),
    /// Integers (ids).
    U32(&'a mut Vec<u32>),
    /// Particle kinds.
    Kind(&'a mut Vec<Kind>),
    /// Flags.
    Bool(&'a mut Vec<bool>),
}

impl Array<'_> {
    /// Value `i` as text (`Display` of reals and ids, codes of kinds, 0/1 of flags).
    pub fn text(&self, i: usize) -> String {
        match self {
            Array::F64(a) => a[i].to_string(),
            Array::U32(a) => a[i].to_string(),
            Array::Kind(a) => a[i].code().to_string(),
            Array::Bool(a) => (a[i] as u8).to_string(),
        }
    }
}

/// The element types of per-particle arrays.
pub trait Element: Copy {
    /// The value of a fresh slot (0, `Kind::Fluid`, false).
    const ZERO: Self;
    /// Borrow a slice as an `Array`.
    fn array(a: &[Self]) -> Array<'_>;
    /// Borrow a vector as an `ArrayMut`.
    fn array_mut(a: &mut Vec<Self>) -> ArrayMut<'_>;
}

macro_rules! element {
    ($ty:ty, $var:ident, $zero:expr) => {
        impl Element for $ty {
            const ZERO: Self = $zero;
            fn array(a: &[Self]) -> Array<'_> {
                Array::$var(a)
            }
            fn array_mut(a: &mut Vec<Self>) -> ArrayMut<'_> {
                ArrayMut::$var(a)
            }
        }
    };
}
element!(f64, F64, 0.0);
element!(u32, U32, 0);
element!(Kind, Kind, Kind::Fluid);
element!(bool, Bool, false);

/// The one list of per-particle arrays: `Variant => field: element type`, in the order the
/// checkpoint stores them. It declares `State`, `Field` and what walks every array
/// (`arrays`, `arrays_mut`, `permute`, `zeroed`), so adding an array is one line here.
macro_rules! particle_arrays {
    (
        $( $(#[doc = $doc:literal])* $var:ident => $name:ident : $ty:ty, )*
        ;
        $( $(#[doc = $doc3:literal])* $var3:ident => $name3:ident : $ty3:ty, )*
    ) => {
        /// The whole dynamic state. Arrays are indexed by particle slot; slots are re-ordered by
        /// cell when the neighbour list is rebuilt, `id` follows each particle.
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
            /// The step the limits allowed before it was shortened to land on an output time,
            /// s: what the growth cap of the semi-implicit scheme grows from.
            pub dt_free: f64,
            /// Largest fluid speed after the last step, m/s.
            pub v_max: f64,
            /// Largest fluid acceleration of the last step, m/s².
            pub a_max: f64,
            /// The gate still takes part.
            pub gate_active: bool,
            $( $(#[doc = $doc])* pub $name: Vec<$ty>, )*
            $( $(#[doc = $doc3])* pub $name3: Vec<$ty3>, )*
        }

        /// Names one per-particle array of `State`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Field {
            $( $(#[doc = $doc])* $var, )*
            $( $(#[doc = $doc3])* $var3, )*
        }

        impl Field {
            /// The field's name in `State` (and in files that use it).
            pub fn name(self) -> &'static str {
                match self {
                    $( Field::$var => stringify!($name), )*
                    $( Field::$var3 => stringify!($name3), )*
                }
            }
        }

        impl State {
            /// `len` particles of a 2D scene with every array `Element::ZERO` (the arrays of
            /// the third dimension empty), at t = 0, step 0.
            pub fn zeroed(len: usize) -> State {
                State::zeroed_in(len, false)
            }

            /// `len` particles with every array `Element::ZERO`, at t = 0, step 0; with
            /// `three`, the arrays of the third dimension have `len` entries too.
            pub fn zeroed_in(len: usize, three: bool) -> State {
                let len3 = if three { len } else { 0 };
                State {
                    t: 0.0,
                    step: 0,
                    dt: 0.0,
                    dt_limit: DtLimit::Acoustic,
                    dt_free: 0.0,
                    v_max: 0.0,
                    a_max: 0.0,
                    gate_active: false,
                    $( $name: vec![<$ty as Element>::ZERO; len], )*
                    $( $name3: vec![<$ty3 as Element>::ZERO; len3], )*
                }
            }

            /// One per-particle array.
            pub fn array(&self, f: Field) -> Array<'_> {
                match f {
                    $( Field::$var => Element::array(&self.$name), )*
                    $( Field::$var3 => Element::array(&self.$name3), )*
                }
            }

            /// Every per-particle array of the plane (x, y), in declaration order: those of
            /// every scene.
            pub fn arrays(&self) -> Vec<(Field, Array<'_>)> {
                vec![$( (Field::$var, Element::array(&self.$name)), )*]
            }

            /// The arrays of the third dimension, in declaration order (empty in 2D).
            pub fn arrays3(&self) -> Vec<(Field, Array<'_>)> {
                vec![$( (Field::$var3, Element::array(&self.$name3)), )*]
            }

            /// Every per-particle array of the plane, mutably, in declaration order.
            pub fn arrays_mut(&mut self) -> Vec<(Field, ArrayMut<'_>)> {
                vec![$( (Field::$var, Element::array_mut(&mut self.$name)), )*]
            }

            /// The arrays of the third dimension, mutably, in declaration order.
            pub fn arrays3_mut(&mut self) -> Vec<(Field, ArrayMut<'_>)> {
                vec![$( (Field::$var3, Element::array_mut(&mut self.$name3)), )*]
            }

            /// Re-order every per-particle array: new slot i holds old slot `perm[i]`.
            pub fn permute(&mut self, perm: &[u32]) {
                fn apply<T: Copy>(a: &mut Vec<T>, perm: &[u32]) {
                    if a.is_empty() {
                        return;
                    }
                    let b: Vec<T> = perm.iter().map(|&i| a[i as usize]).collect();
                    *a = b;
                }
                $( apply(&mut self.$name, perm); )*
                $( apply(&mut self.$name3, perm); )*
            }
        }
    };
}

particle_arrays! {
    /// Bed-frame position along the bed, m.
    X => x: f64,
    /// Bed-frame position normal to the bed, m.
    Y => y: f64,
    /// Velocity along the bed, m/s (walls: the wall's own velocity).
    U => u: f64,
    /// Velocity normal to the bed, m/s.
    V => v: f64,
    /// Pressure, Pa.
    P => p: f64,
    /// Particle number density (dimensionless; n/n0 is the density ratio).
    N => n: f64,
    /// Kind of each particle.
    Kind => kind: Kind,
    /// Stable particle number.
    Id => id: u32,
    /// Free-surface flag (n* < β n0).
    Surface => surface: bool,
    /// Boundary particles: unit normal of their wall, pointing into the fluid (x component).
    Nx => nx: f64,
    /// Boundary particles: unit normal of their wall (y component).
    Ny => ny: f64,
    /// Boundary particles: distance behind the wall's boundary line, m (wall row: l0/2).
    Depth => depth: f64,
    /// Ghosts: id of the wall-row particle their pressure is extrapolated from.
    Mirror => mirror: u32,
    /// Position along the bed at the last neighbour-list rebuild, m (the list is a cache
    /// rebuilt from these).
    XRef => x_ref: f64,
    /// Position normal to the bed at the last neighbour-list rebuild, m.
    YRef => y_ref: f64,
    /// Fluid, implicit viscosity: the velocity change along the bed of the particle's last
    /// viscous solve, m/s (the next solve starts from u plus this change; zero otherwise).
    ViscousDu => viscous_du: f64,
    /// Fluid, implicit viscosity: the same normal to the bed, m/s.
    ViscousDv => viscous_dv: f64,
    ;
    // The third dimension (`scene.dimensions: 3`): empty in 2D, so that a 2D scene neither
    // stores nor computes them.
    /// Position across the channel (between the side walls), m.
    Z => z: f64,
    /// Velocity across the channel, m/s.
    W => w: f64,
    /// Boundary particles: unit normal of their wall (z component).
    Nz => nz: f64,
    /// Position across the channel at the last neighbour-list rebuild, m.
    ZRef => z_ref: f64,
    /// Fluid, implicit viscosity: the velocity change across the channel of the last viscous
    /// solve, m/s.
    ViscousDw => viscous_dw: f64,
    /// Boundary particles of a symmetry plane (`scene.symmetry`): free-slip whatever the case's
    /// wall condition.
    Slip => slip: bool,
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
    /// A 3D scene: the arrays of the third dimension are filled.
    #[inline(always)]
    pub fn three_d(&self) -> bool {
        !self.z.is_empty()
    }
    /// Count particles of one kind.
    pub fn count(&self, k: Kind) -> usize {
        self.kind.iter().filter(|&&q| q == k).count()
    }
}

/// Builder used by scenes: push particles one at a time. Its arrays mean what the `State`
/// arrays of the same name mean.
#[derive(Debug, Default, Clone)]
pub struct ParticleSet {
    /// Position along the bed, m.
    pub x: Vec<f64>,
    /// Position normal to the bed, m.
    pub y: Vec<f64>,
    /// Velocity along the bed, m/s.
    pub u: Vec<f64>,
    /// Velocity normal to the bed, m/s.
    pub v: Vec<f64>,
    /// Kind of each particle.
    pub kind: Vec<Kind>,
    /// Wall normal, x component.
    pub nx: Vec<f64>,
    /// Wall normal, y component.
    pub ny: Vec<f64>,
    /// Distance behind the wall's boundary line, m.
    pub depth: Vec<f64>,
    /// Ghosts: id of their mirror wall-row particle.
    pub mirror: Vec<u32>,
    /// 3D only (empty in 2D): position across the channel, m.
    pub z: Vec<f64>,
    /// 3D only: velocity across the channel, m/s.
    pub w: Vec<f64>,
    /// 3D only: wall normal, z component.
    pub nz: Vec<f64>,
    /// 3D only: a particle of a symmetry plane (free-slip).
    pub slip: Vec<bool>,
}

impl ParticleSet {
    /// Keep the first `n` particles (drop those pushed after them).
    pub fn truncate(&mut self, n: usize) {
        self.x.truncate(n);
        self.y.truncate(n);
        self.u.truncate(n);
        self.v.truncate(n);
        self.kind.truncate(n);
        self.nx.truncate(n);
        self.ny.truncate(n);
        self.depth.truncate(n);
        self.mirror.truncate(n);
        if !self.z.is_empty() {
            self.z.truncate(n);
            self.w.truncate(n);
            self.nz.truncate(n);
            self.slip.truncate(n);
        }
    }

    /// Add a fluid particle at rest in 3D.
    pub fn fluid3(&mut self, x: f64, y: f64, z: f64) {
        let id = self.x.len() as u32;
        self.push3([x, y, z], [0.0; 3], Kind::Fluid, [0.0; 3], 0.0, id);
    }

    /// Add one particle of a 3D scene (position, velocity, wall normal as [x, y, z]); returns
    /// its id. A set is either 2D (`push` only) or 3D (`push3` only).
    pub fn push3(
        &mut self,
        r: [f64; 3],
        vel: [f64; 3],
        kind: Kind,
        normal: [f64; 3],
        depth: f64,
        mirror: u32,
    ) -> u32 {
        let id = self.push(
            r[0],
            r[1],
            (vel[0], vel[1]),
            kind,
            (normal[0], normal[1]),
            depth,
            mirror,
        );
        self.z.push(r[2]);
        self.w.push(vel[2]);
        self.nz.push(normal[2]);
        self.slip.push(false);
        id
    }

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
        let three = !self.z.is_empty();
        let mut s = State::zeroed_in(len, three);
        if three {
            s.z_ref = self.z.clone();
            s.z = self.z;
            s.w = self.w;
            s.nz = self.nz;
            s.slip = self.slip;
        }
        s.gate_active = self.kind.iter().any(|k| k.is_gate());
        s.x_ref = self.x.clone();
        s.y_ref = self.y.clone();
        s.x = self.x;
        s.y = self.y;
        s.u = self.u;
        s.v = self.v;
        s.p = p;
        s.n = vec![n0; len];
        s.kind = self.kind;
        s.id = (0..len as u32).collect();
        s.nx = self.nx;
        s.ny = self.ny;
        s.depth = self.depth;
        s.mirror = self.mirror;
        s
    }
}
