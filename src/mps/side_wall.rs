//! Side-wall friction of a canal of width W in the 2D (x, y) model: a drag −κ ν u per unit mass
//! whose coefficient κ (1/m²) depends on the local depth h, chosen so that steady uniform flow
//! carries the exact flux of an open rectangular channel of depth h and width W (the lower half
//! of a 2h × W duct, physics.md §5 item 8), for any h/W.
//!
//! With a drag −κ ν u the uniform-flow profile solves ν u'' − κ ν u + g sin α = 0, u(0) = 0,
//! u'(h) = 0; its flux relative to the same depth without side walls (g sin α h³/(3ν)) is
//! F(s) = 3 (s − tanh s)/s³ with s = √κ h. The duct's is φ(h/W) (the classical series). So
//! κ = s²/h² with F(s) = φ(h/W): F falls monotonically from 1 to 0, solved by safeguarded Newton.
//! Limits: κ W² → 12 for h ≫ W (Poiseuille across the width), κ ≈ 3.15/(h W) for h ≪ W.
//!
//! The depth at a particle is the fluid area per unit length along x: every fluid particle
//! spreads its area l0² over the two nearest bins (bins of about l0 along x, cloud-in-cell),
//! κ is solved once per wet bin and read back at each particle with the same weights. One serial
//! pass over the particles: deterministic, whatever the thread count. A case without a canal
//! width does none of this.

pub use crate::mps::params::SideWall;
use crate::mps::Params;
use crate::state::{Kind, State};
use std::f64::consts::PI;

/// Σ over odd n of 1/n⁵ = (31/32) ζ(5).
const LAMBDA5: f64 = 1.004_523_762_795_14;

/// Σ over odd n of tanh(n x)/n⁵ for x ≥ π/2 (1 − tanh(n x) = 2/(e^{2nx} + 1) falls as e^{−πn}).
fn odd_tanh_sum(x: f64) -> f64 {
    let mut tail = 0.0;
    let mut n = 1.0_f64;
    loop {
        let term = 2.0 / ((libm::exp(2.0 * n * x) + 1.0) * n.powi(5));
        tail += term;
        if term < 1e-18 {
            break;
        }
        n += 2.0;
    }
    LAMBDA5 - tail
}

/// Steady uniform flux of an open rectangular channel of depth h and width W relative to the
/// same depth without side walls, φ(r) with r = h/W > 0, and 1 − φ (each without cancellation
/// where it is small). The series converges fast in both branches (2h ≤ W and 2h > W).
pub fn duct_flux_ratio(r: f64) -> (f64, f64) {
    if r <= 0.5 {
        let d = 384.0 / PI.powi(5) * r * odd_tanh_sum(PI / (4.0 * r));
        (1.0 - d, d)
    } else {
        let phi = (1.0 - 96.0 / (PI.powi(5) * r) * odd_tanh_sum(PI * r)) / (4.0 * r * r);
        (phi, 1.0 - phi)
    }
}

/// F(s) = 3 (s − tanh s)/s³, 1 − F and F', by series below s = 0.1.
fn model_ratio(s: f64) -> (f64, f64, f64) {
    if s < 0.1 {
        let s2 = s * s;
        let e = s2 * (0.4 - s2 * (17.0 / 105.0 - s2 * (62.0 / 945.0 - s2 * 1382.0 / 51975.0)));
        let de = s * (0.8 - s2 * (68.0 / 105.0 - s2 * (372.0 / 945.0 - s2 * 11056.0 / 51975.0)));
        (1.0 - e, e, -de)
    } else {
        let t = libm::tanh(s);
        let f = 3.0 * (s - t) / (s * s * s);
        let df = 3.0 * (s * t * t - 3.0 * (s - t)) / (s * s * s * s);
        (f, 1.0 - f, df)
    }
}

/// The dimensionless drag k = κ W² that makes the 2D model's uniform flux exact at r = h/W.
pub fn drag_number(r: f64) -> f64 {
    let (phi, d) = duct_flux_ratio(r);
    // Solve F(s) = φ (through 1 − F = 1 − φ where φ is near 1). F(s) < 3/s², so s < √(3/φ).
    let near_one = d < 0.3;
    let (mut lo, mut hi) = (0.0, (3.0 / phi).sqrt());
    let mut s = if near_one {
        (2.5 * d).sqrt()
    } else {
        (3.0 / phi).sqrt() * 0.9
    };
    for _ in 0..100 {
        let (f, e, df) = model_ratio(s);
        // g(s) increasing in s in both forms.
        let g = if near_one { e - d } else { phi - f };
        if g > 0.0 {
            hi = s;
        } else {
            lo = s;
        }
        let mut next = s + g / df; // g' = −F' in both forms
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        let done = (next - s).abs() <= 1e-14 * s;
        s = next;
        if done {
            break;
        }
    }
    s * s / (r * r)
}

/// κ (1/m²) at open-channel depth `h` (m) in a canal of width `w` (m).
pub fn kappa(h: f64, w: f64) -> f64 {
    drag_number(h / w) / (w * w)
}

/// Per-step scratch: the bins' fluid area and κ, and the drag ν κ of every particle (1/s).
#[derive(Debug, Default, Clone)]
pub struct SideWallDrag {
    area: Vec<f64>,
    kap: Vec<f64>,
    drag: Vec<f64>,
}

/// Bin index pair and the second bin's weight of position `x`.
#[inline]
fn cic(x: f64, x0: f64, b: f64, n: usize, periodic: bool) -> (usize, usize, f64) {
    let xi = (x - x0) / b - 0.5;
    let f = xi.floor();
    let w = xi - f;
    let i = f as i64;
    let n = n as i64;
    let (a, c) = if periodic {
        (i.rem_euclid(n), (i + 1).rem_euclid(n))
    } else {
        (i.clamp(0, n - 1), (i + 1).clamp(0, n - 1))
    };
    (a as usize, c as usize, w)
}

impl SideWallDrag {
    /// The drag coefficient ν κ(h(x_i)) of every particle, 1/s (0 for non-fluid ones); empty
    /// when the case has no side walls.
    pub fn update(&mut self, p: &Params, s: &State) -> &[f64] {
        let Some(sw) = p.side_wall else {
            return &[];
        };
        let (x0, len, periodic) = match p.period_x {
            Some(per) => (0.0, per, true),
            None => (p.bounds[0], p.bounds[1] - p.bounds[0], false),
        };
        let n = ((len / p.l0).round() as usize).max(1);
        let b = len / n as f64;
        self.area.clear();
        self.area.resize(n, 0.0);
        let a0 = p.l0 * p.l0;
        for (x, k) in s.x.iter().zip(&s.kind) {
            if *k == Kind::Fluid {
                let (i, j, w) = cic(*x, x0, b, n, periodic);
                self.area[i] += (1.0 - w) * a0;
                self.area[j] += w * a0;
            }
        }
        self.kap.clear();
        self.kap.extend(self.area.iter().map(|&a| {
            let h = sw.depth_factor * a / b;
            if h > 0.0 {
                kappa(h, sw.width)
            } else {
                0.0
            }
        }));
        self.drag.clear();
        self.drag.extend(s.x.iter().zip(&s.kind).map(|(x, k)| {
            if *k != Kind::Fluid {
                return 0.0;
            }
            let (i, j, w) = cic(*x, x0, b, n, periodic);
            p.nu * ((1.0 - w) * self.kap[i] + w * self.kap[j])
        }));
        &self.drag
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The duct's flux ratio by brute force: the shallow-branch series summed term by term.
    fn phi_brute(r: f64) -> f64 {
        let mut s = 0.0;
        let mut n = 1.0_f64;
        while n < 20001.0 {
            s += (n * PI / (4.0 * r)).tanh() / n.powi(5);
            n += 2.0;
        }
        1.0 - 384.0 / PI.powi(5) * r * s
    }

    #[test]
    fn flux_ratio_matches_the_series_and_its_limits() {
        for r in [0.01, 0.1, 0.3, 0.5, 0.7, 1.0, 2.0, 5.0] {
            let (phi, d) = duct_flux_ratio(r);
            let exact = phi_brute(r);
            assert!((phi - exact).abs() < 1e-9, "r = {r}: {phi} vs {exact}");
            assert!((phi + d - 1.0).abs() < 1e-15);
        }
        // Both branches meet at r = 1/2.
        let (a, _) = duct_flux_ratio(0.5);
        let (b, _) = duct_flux_ratio(0.5 + 1e-12);
        assert!((a - b).abs() < 1e-10, "{a} vs {b}");
        // Thin: 1 − φ ≈ (384/π⁵) λ(5) r = 1.2605 r; deep: φ → 1/(4 r²).
        let (_, d) = duct_flux_ratio(1e-4);
        assert!((d / 1e-4 - 1.2605).abs() < 1e-3, "{}", d / 1e-4);
        let (phi, _) = duct_flux_ratio(100.0);
        assert!((phi * 4.0 * 1e4 - 1.0).abs() < 0.01, "{}", phi * 4e4);
    }

    #[test]
    fn drag_number_gives_the_duct_flux() {
        // physics.md §5 item 8's table: k at h/W = 0.05 … 5, and 12 for h ≫ W.
        for (r, k_tab) in [
            (0.05, 67.3),
            (0.1, 36.1),
            (0.2, 21.1),
            (0.5, 13.9),
            (1.0, 12.57),
            (2.0, 12.21),
            (5.0, 12.07),
        ] {
            let k = drag_number(r);
            assert!(
                (k - k_tab).abs() < 0.006 * k_tab,
                "r = {r}: k = {k}, table {k_tab}"
            );
            // The 2D model's flux with this k is the duct's (exact to the solver's precision).
            let s = k.sqrt() * r;
            let f = 3.0 * (s - s.tanh()) / s.powi(3);
            assert!((f / phi_brute(r) - 1.0).abs() < 1e-9, "r = {r}");
        }
        assert!((drag_number(1e3) - 12.0).abs() < 0.01);
        // Thin: k r → (5/2) 1.2605 = 3.151.
        assert!((drag_number(1e-5) * 1e-5 - 3.151).abs() < 2e-3);
        assert!((kappa(0.03, 0.3) - drag_number(0.1) / 0.09).abs() < 1e-9);
    }
}
