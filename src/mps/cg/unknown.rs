//! What the conjugate gradient needs of an unknown: a scalar (the pressure, Jacobi) or a
//! 2-vector (the velocity, 2×2 block-Jacobi), with its diagonal block.

/// One unknown of the system and its diagonal block.
pub trait Unknown: Copy + Default + Send + Sync {
    /// The diagonal block the preconditioner inverts.
    type Diag: Copy + Default + Send + Sync;
    /// a − b.
    fn sub(self, b: Self) -> Self;
    /// self += a x.
    fn add_scaled(&mut self, a: f64, x: Self);
    /// self −= a x.
    fn sub_scaled(&mut self, a: f64, x: Self);
    /// z + β q.
    fn plus_scaled(z: Self, beta: f64, q: Self) -> Self;
    /// a·b.
    fn dot(self, b: Self) -> f64;
    /// The inverse of a diagonal block (the preconditioner, formed once per assembly).
    fn invert(d: &Self::Diag) -> Self::Diag;
    /// A (symmetric) block times x: D x, or M⁻¹ r with an inverted block.
    fn mul(d: &Self::Diag, x: Self) -> Self;
    /// Components, each a lane of the coarse level.
    const LANES: usize;
    /// Component `l`.
    fn lane(self, l: usize) -> f64;
    /// Component `l` += v.
    fn add_lane(&mut self, l: usize, v: f64);
    /// The diagonal entry of a block for component `l`.
    fn diag_lane(d: &Self::Diag, l: usize) -> f64;
    /// The mirror image across a plane of constant z (3D: the last component negated; the
    /// others have no such plane and keep their value).
    #[inline(always)]
    fn reflected(self) -> Self {
        self
    }
}

impl Unknown for f64 {
    type Diag = f64;
    #[inline(always)]
    fn sub(self, b: f64) -> f64 {
        self - b
    }
    #[inline(always)]
    fn add_scaled(&mut self, a: f64, x: f64) {
        *self += a * x;
    }
    #[inline(always)]
    fn sub_scaled(&mut self, a: f64, x: f64) {
        *self -= a * x;
    }
    #[inline(always)]
    fn plus_scaled(z: f64, beta: f64, q: f64) -> f64 {
        z + beta * q
    }
    #[inline(always)]
    fn dot(self, b: f64) -> f64 {
        self * b
    }
    #[inline(always)]
    fn invert(d: &f64) -> f64 {
        1.0 / d
    }
    #[inline(always)]
    fn mul(d: &f64, x: f64) -> f64 {
        d * x
    }
    const LANES: usize = 1;
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn add_lane(&mut self, _: usize, v: f64) {
        *self += v;
    }
    #[inline(always)]
    fn diag_lane(d: &f64, _: usize) -> f64 {
        *d
    }
}

impl Unknown for [f64; 2] {
    /// (xx, xy, yy) of a symmetric 2×2 block.
    type Diag = [f64; 3];
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        [self[0] - b[0], self[1] - b[1]]
    }
    #[inline(always)]
    fn add_scaled(&mut self, a: f64, x: Self) {
        self[0] += a * x[0];
        self[1] += a * x[1];
    }
    #[inline(always)]
    fn sub_scaled(&mut self, a: f64, x: Self) {
        self[0] -= a * x[0];
        self[1] -= a * x[1];
    }
    #[inline(always)]
    fn plus_scaled(z: Self, beta: f64, q: Self) -> Self {
        [z[0] + beta * q[0], z[1] + beta * q[1]]
    }
    #[inline(always)]
    fn dot(self, b: Self) -> f64 {
        self[0] * b[0] + self[1] * b[1]
    }
    #[inline(always)]
    fn invert(d: &[f64; 3]) -> [f64; 3] {
        let det = d[0] * d[2] - d[1] * d[1];
        [d[2] / det, -d[1] / det, d[0] / det]
    }
    #[inline(always)]
    fn mul(m: &[f64; 3], r: Self) -> Self {
        [m[0] * r[0] + m[1] * r[1], m[1] * r[0] + m[2] * r[1]]
    }
    const LANES: usize = 2;
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self[l]
    }
    #[inline(always)]
    fn add_lane(&mut self, l: usize, v: f64) {
        self[l] += v;
    }
    #[inline(always)]
    fn diag_lane(d: &[f64; 3], l: usize) -> f64 {
        d[2 * l]
    }
}

impl Unknown for [f64; 3] {
    /// (xx, xy, xz, yy, yz, zz) of a symmetric 3×3 block.
    type Diag = [f64; 6];
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        [self[0] - b[0], self[1] - b[1], self[2] - b[2]]
    }
    #[inline(always)]
    fn add_scaled(&mut self, a: f64, x: Self) {
        for l in 0..3 {
            self[l] += a * x[l];
        }
    }
    #[inline(always)]
    fn sub_scaled(&mut self, a: f64, x: Self) {
        for l in 0..3 {
            self[l] -= a * x[l];
        }
    }
    #[inline(always)]
    fn plus_scaled(z: Self, beta: f64, q: Self) -> Self {
        [z[0] + beta * q[0], z[1] + beta * q[1], z[2] + beta * q[2]]
    }
    #[inline(always)]
    fn dot(self, b: Self) -> f64 {
        self[0] * b[0] + self[1] * b[1] + self[2] * b[2]
    }
    #[inline(always)]
    fn invert(d: &[f64; 6]) -> [f64; 6] {
        let [a, b, c, e, f, g] = *d;
        // The cofactors of [[a b c] [b e f] [c f g]] over its determinant.
        let (c00, c01, c02) = (e * g - f * f, c * f - b * g, b * f - c * e);
        let det = a * c00 + b * c01 + c * c02;
        let (c11, c12, c22) = (a * g - c * c, b * c - a * f, a * e - b * b);
        [c00, c01, c02, c11, c12, c22].map(|v| v / det)
    }
    #[inline(always)]
    fn mul(m: &[f64; 6], r: Self) -> Self {
        [
            m[0] * r[0] + m[1] * r[1] + m[2] * r[2],
            m[1] * r[0] + m[3] * r[1] + m[4] * r[2],
            m[2] * r[0] + m[4] * r[1] + m[5] * r[2],
        ]
    }
    const LANES: usize = 3;
    #[inline(always)]
    fn lane(self, l: usize) -> f64 {
        self[l]
    }
    #[inline(always)]
    fn add_lane(&mut self, l: usize, v: f64) {
        self[l] += v;
    }
    #[inline(always)]
    fn diag_lane(d: &[f64; 6], l: usize) -> f64 {
        d[[0, 3, 5][l]]
    }
    #[inline(always)]
    fn reflected(self) -> Self {
        [self[0], self[1], -self[2]]
    }
}
