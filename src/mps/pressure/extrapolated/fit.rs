//! The least-squares fit of the `extrapolated` treatment's gradient: the moments of a particle's
//! wet pairs, the corrective matrix (2×2, or 3×3 in 3D) with its conditioning test, and the slope
//! of the weighted plane through the neighbours' pressures.

use super::{CENTRED_MIN, MOMENT_MIN, SELF_REPULSION};
use crate::mps::cg::Unknown;
use crate::mps::Params;

/// The inverse of a moment matrix (xx, xy, xz, yy, yz, zz of Σ r⊗r w/r²; in 2D xx, xy, yy
/// only), or None where the normalised matrix (d/n0) M is ill-conditioned (its smallest
/// eigenvalue under `min`).
#[inline(always)]
fn invert<const D3: bool>(m: [f64; 6], n0: f64, min: f64) -> Option<[f64; 6]> {
    if D3 {
        let plain = 3.0 / n0;
        let a = m.map(|v| v * plain);
        if smallest_eigenvalue(a) < min {
            return None;
        }
        // (M̂)⁻¹ (d/n0) = M⁻¹.
        return Some(<[f64; 3] as Unknown>::invert(&a).map(|v| v * plain));
    }
    let plain = 2.0 / n0;
    let (a, b, c) = (m[0] * plain, m[1] * plain, m[3] * plain);
    let half_tr = 0.5 * (a + c);
    let disc = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    if half_tr - disc < min {
        return None;
    }
    let det = a * c - b * b;
    // (M̂)⁻¹ (d/n0) = M⁻¹.
    Some([
        plain * c / det,
        -plain * b / det,
        0.0,
        plain * a / det,
        0.0,
        0.0,
    ])
}

/// The smallest eigenvalue of a symmetric 3×3 matrix (xx, xy, xz, yy, yz, zz), by the
/// trigonometric solution of its characteristic cubic (Smith 1961).
fn smallest_eigenvalue(a: [f64; 6]) -> f64 {
    let [xx, xy, xz, yy, yz, zz] = a;
    let off = xy * xy + xz * xz + yz * yz;
    let q = (xx + yy + zz) / 3.0;
    let (dx, dy, dz) = (xx - q, yy - q, zz - q);
    let p2 = dx * dx + dy * dy + dz * dz + 2.0 * off;
    if p2 <= 1e-30 * q * q {
        return q;
    }
    let pp = (p2 / 6.0).sqrt();
    // det((A − q I)/pp) / 2, clamped into [−1, 1].
    let (bx, by, bz, bxy, bxz, byz) = (dx / pp, dy / pp, dz / pp, xy / pp, xz / pp, yz / pp);
    let det =
        bx * (by * bz - byz * byz) - bxy * (bxy * bz - byz * bxz) + bxz * (bxy * byz - by * bxz);
    let r = (0.5 * det).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    q + 2.0 * pp * (phi + 2.0 * std::f64::consts::PI / 3.0).cos()
}

/// The corrective matrix C = M⁻¹ of a moment sum, or the plain form's (d/n0) I where M is
/// ill-conditioned ([`invert`]).
#[inline(always)]
pub(super) fn corrective<const D3: bool>(m: [f64; 6], n0: f64) -> [f64; 6] {
    let d = if D3 { 3.0 } else { 2.0 };
    let plain = d / n0;
    let z = if D3 { plain } else { 0.0 };
    invert::<D3>(m, n0, MOMENT_MIN).unwrap_or([plain, 0.0, 0.0, plain, 0.0, z])
}

/// C v for a symmetric C (xx, xy, xz, yy, yz, zz).
#[inline(always)]
fn times(c: [f64; 6], v: [f64; 3]) -> [f64; 3] {
    <[f64; 3] as Unknown>::mul(&c, v)
}

/// The moments of a particle's wet pairs (f = w/r²): Σf, Σf r, Σf r⊗r (xx, xy, xz, yy, yz, zz),
/// Σf p, Σf p r; the z terms stay zero in 2D.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Moments {
    pub(super) s0: f64,
    pub(super) sr: [f64; 3],
    pub(super) m: [f64; 6],
    sp: f64,
    spr: [f64; 3],
}

impl Moments {
    /// One point at d = (dx, dy, dz) from the particle with weight f and pressure `pr`.
    #[inline(always)]
    pub(super) fn add<const D3: bool>(&mut self, f: f64, d: [f64; 3], pr: f64) {
        let [dx, dy, dz] = d;
        self.s0 += f;
        self.sr[0] += f * dx;
        self.sr[1] += f * dy;
        self.m[0] += f * dx * dx;
        self.m[1] += f * dx * dy;
        self.m[3] += f * dy * dy;
        let fp = f * pr;
        self.sp += fp;
        self.spr[0] += fp * dx;
        self.spr[1] += fp * dy;
        if D3 {
            self.sr[2] += f * dz;
            self.m[2] += f * dx * dz;
            self.m[4] += f * dy * dz;
            self.m[5] += f * dz * dz;
            self.spr[2] += fp * dz;
        }
    }
}

/// ⟨∇p⟩_i from the moments of its wet pairs (f = w/r²): the slope of the weighted least-squares
/// plane through the neighbours' pressures, b = [M − s sᵀ/S0]⁻¹ Σ f (p_j − p̄) r, with
/// S0 = Σ f, s = Σ f r, M = Σ f r⊗r and p̄ = Σ f p_j / S0. It is exact for a linear field and
/// does not depend on p_i: a surface particle's own compression pushes its neighbours, never
/// itself towards them (the one-sided (p_j − p_i) form does, which grows a surface mode
/// exponentially: the still water tank blew up in 200 steps); only where p_i stands above the
/// plane does it push the particle off its neighbours ([`SELF_REPULSION`]). On a full
/// neighbourhood s = 0 and it is the corrected (p_j − p_i) form. Where the centred matrix is
/// ill-conditioned, the plain (d/n0) Σ (p_j − p_i) r f.
#[inline(always)]
pub(super) fn gradient<const D3: bool>(p: &Params, mo: &Moments, pi: f64) -> [f64; 3] {
    let Moments { s0, sr, m, sp, spr } = *mo;
    if s0 <= 0.0 {
        return [0.0; 3];
    }
    let plain = if D3 { 3.0 } else { 2.0 } / p.n0_grad;
    let mut mc = [
        m[0] - sr[0] * sr[0] / s0,
        m[1] - sr[0] * sr[1] / s0,
        0.0,
        m[3] - sr[1] * sr[1] / s0,
        0.0,
        0.0,
    ];
    if D3 {
        mc[2] = m[2] - sr[0] * sr[2] / s0;
        mc[4] = m[4] - sr[1] * sr[2] / s0;
        mc[5] = m[5] - sr[2] * sr[2] / s0;
    }
    let n = if D3 { 3 } else { 2 };
    match invert::<D3>(mc, p.n0_grad, CENTRED_MIN) {
        Some(c) => {
            let mut r = [0.0; 3];
            for k in 0..n {
                r[k] = spr[k] - sr[k] * sp / s0;
            }
            let b = if D3 {
                times(c, r)
            } else {
                let (rx, ry) = (r[0], r[1]);
                [c[0] * rx + c[1] * ry, c[1] * rx + c[3] * ry, 0.0]
            };
            // p_i above the plane's value at r_i: the particle is compressed against its
            // neighbours; the symmetric form's self-term on that excess pushes it off them.
            let fit = if D3 {
                sp - b[0] * sr[0] - b[1] * sr[1] - b[2] * sr[2]
            } else {
                sp - b[0] * sr[0] - b[1] * sr[1]
            };
            let excess = (pi - fit / s0).max(0.0);
            let k = SELF_REPULSION * plain * excess;
            [b[0] + k * sr[0], b[1] + k * sr[1], b[2] + k * sr[2]]
        }
        None => [0, 1, 2].map(|k| plain * (spr[k] - pi * sr[k])),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The corrective matrix inverts the moment matrix, and falls back to the plain form where
    /// it is ill-conditioned.
    #[test]
    fn corrective_matrix_inverts_or_falls_back() {
        let n0 = 10.0;
        // A full lattice: (n0/2) I, whose inverse is the plain form.
        let c = corrective::<false>([5.0, 0.0, 0.0, 5.0, 0.0, 0.0], n0);
        assert_eq!(c, [0.2, 0.0, 0.0, 0.2, 0.0, 0.0]);
        // A half neighbourhood with a shear term: C M = I.
        let m = [2.5, 0.7, 3.0];
        let c = corrective::<false>([m[0], m[1], 0.0, m[2], 0.0, 0.0], n0);
        let c = [c[0], c[1], c[3]];
        let id = [
            c[0] * m[0] + c[1] * m[1],
            c[0] * m[1] + c[1] * m[2],
            c[1] * m[1] + c[2] * m[2],
        ];
        for (x, e) in id.iter().zip([1.0, 0.0, 1.0]) {
            assert!((x - e).abs() < 1e-12, "{id:?}");
        }
        // A line of particles (no moment across it): the plain form.
        let line = corrective::<false>([5.0, 0.0, 0.0, 0.1, 0.0, 0.0], n0);
        assert_eq!(line, [0.2, 0.0, 0.0, 0.2, 0.0, 0.0]);
    }

    /// In 3D: the cubic lattice's (n0/3) I gives the plain form; a sheared matrix inverts (C M =
    /// I); a plane of particles (no moment across it) falls back.
    #[test]
    fn corrective_matrix_in_3d() {
        let n0 = 30.0;
        assert_eq!(
            corrective::<true>([10.0, 0.0, 0.0, 10.0, 0.0, 10.0], n0),
            [0.1, 0.0, 0.0, 0.1, 0.0, 0.1]
        );
        let m = [6.0, 1.0, 0.5, 7.0, -0.8, 5.0];
        let c = corrective::<true>(m, n0);
        for k in 0..3 {
            let e = [0, 1, 2].map(|l| if l == k { 1.0 } else { 0.0 });
            let col = times(m, times(c, e));
            for l in 0..3 {
                assert!((col[l] - e[l]).abs() < 1e-12, "{col:?}");
            }
        }
        let plane = corrective::<true>([10.0, 0.0, 0.0, 10.0, 0.0, 0.05], n0);
        assert_eq!(plane, [0.1, 0.0, 0.0, 0.1, 0.0, 0.1]);
    }

    /// The smallest eigenvalue of diagonal and rotated matrices.
    #[test]
    fn smallest_eigenvalue_of_symmetric_3x3() {
        assert!((smallest_eigenvalue([3.0, 0.0, 0.0, 1.0, 0.0, 2.0]) - 1.0).abs() < 1e-12);
        assert!((smallest_eigenvalue([2.0; 6].map(|_| 0.0).map(|v| v + 0.0)) - 0.0).abs() < 1e-12);
        // [[2 1 0] [1 2 0] [0 0 5]]: eigenvalues 1, 3, 5.
        assert!((smallest_eigenvalue([2.0, 1.0, 0.0, 2.0, 0.0, 5.0]) - 1.0).abs() < 1e-12);
        // [[4 1 1] [1 4 1] [1 1 4]]: 3, 3, 6.
        assert!((smallest_eigenvalue([4.0, 1.0, 1.0, 4.0, 1.0, 4.0]) - 3.0).abs() < 1e-12);
    }
}
