//! A smoothed depth h(x) and a continuous, sub-particle surge front x_f.
//!
//! Particles are in the bed frame (x along the bed from the back wall, y bed-normal), and each
//! fluid particle carries the area l0². The **smoothed depth** spreads that area along the bed
//! with the cubic B-spline B of support ±2 l0 (∫B = 1):
//! h(x) = Σ_i l0 · B((x − x_i)/l0). B is a partition of unity on a uniform lattice, so a uniform
//! layer of k rows gives h = k l0 exactly, with no zig-zag. Its integral, the **area ahead**
//! A(x) = ∫_x^∞ h = Σ_i l0² (1 − C((x − x_i)/l0)) (C the integral of B), is smooth too.
//!
//! **Front.** Walk from the bulk (the point of largest h on a grid of spacing l0) forward along
//! the fluid particles sorted by x while consecutive ones are at most 2 l0 apart (at any height):
//! the last one, x_last, ends the current; a lone particle further ahead is not part of it, and a
//! gap in the near-bed layer with fluid above it is no gap. Near the nose the analytical
//! solutions have h ∝ (x_f − x)^m: m = 1/3 for Huppert's nose (and the tip of Hunt's head), m → 0
//! for a step-like nose (inclined beds, thin currents). Then A = c (x_f − x)^p with p = m + 1,
//! so the front is fitted on the area ahead, which is far less noisy than h (each particle moves
//! it by at most l0²): the model c (x_f − x)₊^p, smoothed by the same B-spline, is fitted by least
//! squares to A at points l0 apart from x_last + 1.5 l0 back to x_last − 16 l0 (not closer
//! than 2 l0 to the back end of the current); c is linear, x_f and p ∈ [0.7, 1.6] are found by
//! nested golden-section searches (to 1e-6 l0 and 1e-4). Everything is relative to the particles, so translating the
//! state translates x_f (to ~1e-10 m), and it moves continuously with them.
//!
//! Measured errors (tests/front.rs `print_errors`: lattice columns whose counts follow the exact
//! area ahead, x_f = 1 m plus seven offsets over one spacing; in units of that spacing, at
//! l0 = 0.01 | 0.02 m). Huppert's h = H (1 − (x/x_f)²)^(1/3): H = 0.2 m −0.14 … −0.00 |
//! −0.12 … +0.06; H = 0.1 m −0.13 … +0.09 | −0.15 … +0.11; H = 0.05 m (2-5 rows near the nose)
//! −0.23 … +0.31 | −1.09 … +0.34. A step: H = 0.1 m −0.05 … +0.07 | −0.08 … +0.11; 0.03 m
//! −0.16 … +0.13 | −0.14 … +0.15; 0.02 m −0.18 … +0.25 | −0.45 … +0.41 (one row: the last column
//! holds 0 or 1 particle, so the sample itself only knows x_f to ±0.5 l0). A uniform 3-row layer
//! ending at a column edge: −0.02. Simpler estimators tried (Python prototype): the half-depth
//! crossing h(x) = ½ h(x − 2 l0) is exact for a step but −0.4 … −0.8 l0 for Huppert's nose;
//! A^(3/4) (that is h³) linear in x, p fixed at 4/3, is good for Huppert (−0.04 … +0.17) but
//! +1.2 … +2.0 l0 for a step; a free p over 8 spacings only, ±0.3 … 0.8 for Huppert.
//! On the shipped dam-break (0°, 5 s, sampled every 0.02 s) the new front's deviation from a
//! local quadratic in t is 0.003 l0 (rms 0.001) at l0 = 0.02 m and 0.006 l0 (rms 0.003) at
//! 0.01 m, against 0.035 and 0.18 l0 for the particle front.
//!
//! Cost: one sort of the fluid x (O(N log N)), windows by binary search, and about 770
//! evaluations of a 19-point model (the B-spline smoothing of a power is exact in closed form,
//! five powers per point, and points 1 l0 apart share them: 23 powers per evaluation instead of
//! 95). Measured on the shipped water case (800 particles, 61 series rows): 6.1 -> 2.0 ms per
//! series row, fronts within 6e-9 m of the unshared powers (points 0.5 l0 apart and tenfold
//! tighter searches cost 9x more, for the same errors within 0.05 l0).

use crate::state::{Kind, State};

/// Largest x-gap between consecutive fluid particles (any height) within one current, in l0.
const JOIN: f64 = 2.0;
/// Fit points: from x_last + FIT_AHEAD l0 back to x_last − (FIT_POINTS − 1 − FIT_AHEAD) l0,
/// 1 l0 apart (to 16.5 l0 behind it).
const FIT_AHEAD: f64 = 1.5;
const FIT_POINTS: usize = 19;
/// Range of the exponent p of the area ahead, A ∝ (x_f − x)^p.
const P_RANGE: (f64, f64) = (0.7, 1.6);

/// The cubic B-spline of support ±2 with unit integral (dimensionless).
pub fn bspline(q: f64) -> f64 {
    let q = q.abs();
    if q < 1.0 {
        2.0 / 3.0 - q * q + 0.5 * q * q * q
    } else if q < 2.0 {
        (2.0 - q).powi(3) / 6.0
    } else {
        0.0
    }
}

/// ∫_{-∞}^{q} B (dimensionless, 0 for q ≤ −2, 1 for q ≥ 2).
pub fn bspline_integral(q: f64) -> f64 {
    // ∫_0^t B for 0 ≤ t ≤ 2 (B is even, ∫_0^2 B = ½).
    fn half(t: f64) -> f64 {
        if t < 1.0 {
            2.0 / 3.0 * t - t * t * t / 3.0 + t.powi(4) / 8.0
        } else {
            0.5 - (2.0 - t).powi(4) / 24.0
        }
    }
    if q <= -2.0 {
        0.0
    } else if q >= 2.0 {
        1.0
    } else if q >= 0.0 {
        0.5 + half(q)
    } else {
        0.5 - half(-q)
    }
}

/// The x of the fluid particles, sorted (m).
pub fn sorted_fluid_x(s: &State) -> Vec<f64> {
    let mut xs: Vec<f64> = (0..s.len())
        .filter(|&i| s.kind[i] == Kind::Fluid)
        .map(|i| s.x[i])
        .collect();
    xs.sort_by(f64::total_cmp);
    xs
}

/// Smoothed depth h(x), m, of particles at the sorted positions `xs` (m) with spacing `l0` (m).
pub fn depth_sorted(xs: &[f64], l0: f64, x: f64) -> f64 {
    let lo = xs.partition_point(|&xi| xi <= x - 2.0 * l0);
    let hi = xs.partition_point(|&xi| xi < x + 2.0 * l0);
    xs[lo..hi]
        .iter()
        .map(|&xi| l0 * bspline((x - xi) / l0))
        .sum()
}

/// Smoothed fluid area ahead of x, ∫_x^∞ h, m², of particles at the sorted positions `xs` (m).
pub fn area_ahead_sorted(xs: &[f64], l0: f64, x: f64) -> f64 {
    let lo = xs.partition_point(|&xi| xi <= x - 2.0 * l0);
    let hi = xs.partition_point(|&xi| xi < x + 2.0 * l0);
    let partial: f64 = xs[lo..hi]
        .iter()
        .map(|&xi| 1.0 - bspline_integral((x - xi) / l0))
        .sum();
    l0 * l0 * (partial + (xs.len() - hi) as f64)
}

/// Smoothed bed-normal depth h(x) of the fluid of `s`, m, at x (m along the bed), for particles
/// of spacing `l0` (m).
pub fn smoothed_depth(s: &State, l0: f64, x: f64) -> f64 {
    depth_sorted(&sorted_fluid_x(s), l0, x)
}

/// The smoothed depth at the centres of bins of width `bin` from x = 0 to `x_max` (m): returns
/// (bin centres, depths), m. The same bins as `depth_profile`, which counts whole particles.
pub fn smoothed_profile(s: &State, l0: f64, bin: f64, x_max: f64) -> (Vec<f64>, Vec<f64>) {
    let xs = sorted_fluid_x(s);
    let nb = (x_max / bin).ceil().max(1.0) as usize;
    let xc: Vec<f64> = (0..nb).map(|k| (k as f64 + 0.5) * bin).collect();
    let h = xc.iter().map(|&x| depth_sorted(&xs, l0, x)).collect();
    (xc, h)
}

/// The surge front of `s`, m from the back wall along the bed, for particles of spacing `l0`
/// (m): continuous and below one spacing (module doc). NaN when there is no fluid.
pub fn front(s: &State, l0: f64) -> f64 {
    front_sorted(&sorted_fluid_x(s), l0)
}

/// 3D: the `front` of the fluid within one spacing of the centreline plane (the symmetry plane
/// with `scene.symmetry`, else midway between the side walls); NaN in 2D.
pub fn front_centreline(s: &State, p: &crate::mps::Params) -> f64 {
    match centreline_fluid_x(s, p) {
        Some(xs) => front_sorted(&xs, p.l0),
        None => f64::NAN,
    }
}

/// 3D: the sorted x (m) of the fluid within one spacing of the centreline plane; None in 2D.
pub fn centreline_fluid_x(s: &State, p: &crate::mps::Params) -> Option<Vec<f64>> {
    let zc = p.centreline_z?;
    let mut xs: Vec<f64> = (0..s.len())
        .filter(|&i| s.kind[i] == Kind::Fluid && (s.z[i] - zc).abs() < p.l0)
        .map(|i| s.x[i])
        .collect();
    xs.sort_by(f64::total_cmp);
    Some(xs)
}

/// 3D: how many of the lattice's layers across (z = z_min + (k + ½) l0) lie within one spacing
/// of the centreline plane (1 or 2); 0 in 2D.
pub fn centreline_layers(p: &crate::mps::Params) -> usize {
    let Some(zc) = p.centreline_z else {
        return 0;
    };
    let [z0, z1] = p.bounds_z;
    let layers = ((z1 - z0) / p.l0).round() as usize;
    (0..layers)
        .filter(|&k| (z0 + (k as f64 + 0.5) * p.l0 - zc).abs() < p.l0)
        .count()
}

/// `front` of particles at the sorted positions `xs` (m).
pub fn front_sorted(xs: &[f64], l0: f64) -> f64 {
    match current(xs, l0) {
        None => f64::NAN,
        Some(c) => fit_nose(c, l0).unwrap_or(c[c.len() - 1] + 0.5 * l0),
    }
}

/// The particles of the current that holds the bulk: the sorted slice around the point of
/// largest depth in which consecutive particles are at most `JOIN` l0 apart.
fn current(xs: &[f64], l0: f64) -> Option<&[f64]> {
    let (&first, &last) = (xs.first()?, xs.last()?);
    let n = ((last - first) / l0).floor() as usize + 1;
    let (mut x_bulk, mut h_bulk) = (first, f64::NEG_INFINITY);
    for k in 0..n {
        let x = first + k as f64 * l0;
        let h = depth_sorted(xs, l0, x);
        if h > h_bulk {
            (x_bulk, h_bulk) = (x, h);
        }
    }
    let k = xs.partition_point(|&xi| xi < x_bulk).min(xs.len() - 1);
    let gap = JOIN * l0;
    let mut hi = k;
    while hi + 1 < xs.len() && xs[hi + 1] - xs[hi] <= gap {
        hi += 1;
    }
    let mut lo = k;
    while lo > 0 && xs[lo] - xs[lo - 1] <= gap {
        lo -= 1;
    }
    Some(&xs[lo..=hi])
}

/// Least-squares fit of the smoothed model c (x_f − x)₊^p to the area ahead of the current `c`
/// near its last particle; returns x_f (m), or None when the current is too short to fit.
fn fit_nose(c: &[f64], l0: f64) -> Option<f64> {
    let x_last = c[c.len() - 1];
    let x_min = c[0] + 2.0 * l0;
    // Points FIT_AHEAD − m l0 from the last particle, m = 0, 1, ...: the kept ones (not behind
    // x_min) are the first few.
    let area: Vec<f64> = (0..FIT_POINTS)
        .map(|m| x_last + (FIT_AHEAD - m as f64) * l0)
        .take_while(|&x| x >= x_min)
        .map(|x| area_ahead_sorted(c, l0, x) / (l0 * l0))
        .collect();
    if area.iter().filter(|&&a| a > 0.5).count() < 4 {
        return None;
    }
    let fit = Fit { area };
    let p = golden(|p| fit.best_front(p).1, P_RANGE.0, P_RANGE.1, 1e-4);
    Some(x_last + l0 * fit.best_front(p).0)
}

/// Fit data: the area ahead A/l0² at the points FIT_AHEAD − m (in l0 from the last particle).
struct Fit {
    area: Vec<f64>,
}

impl Fit {
    /// The smoothed model ∫ B(s) (x_f − x − s)₊^p ds at the points, exactly: B is the fourth
    /// difference of truncated cubics, (1/6) Σ_k (−1)^k C(4,k) (s + 2 − k)₊³, and
    /// ∫ (s − c)₊³ (a − s)₊^p ds = 6 (a − c)₊^(p+4) / ((p+1)(p+2)(p+3)(p+4)). At point m the
    /// k-th power is of x_f − (FIT_AHEAD − m) − (k − 2) = x_f − FIT_AHEAD − 2 + (m − k + 4): the
    /// points are 1 l0 apart like the B-spline's knots, so the points share their powers, and
    /// n + 4 of them serve n points (five per point otherwise).
    fn model(&self, xf: f64, p: f64) -> [f64; FIT_POINTS] {
        const W: [f64; 5] = [1.0, -4.0, 6.0, -4.0, 1.0];
        let (n, q) = (self.area.len(), p + 4.0);
        let mut pw = [0.0; FIT_POINTS + 4];
        for (t, v) in pw[..n + 4].iter_mut().enumerate() {
            let d = xf - FIT_AHEAD - 2.0 + t as f64;
            // libm: the same bits on every machine (series.csv is hashed in tests/golden.rs).
            *v = if d > 0.0 { libm::pow(d, q) } else { 0.0 };
        }
        let scale = 1.0 / ((p + 1.0) * (p + 2.0) * q * (p + 3.0));
        let mut g = [0.0; FIT_POINTS];
        for (m, g) in g[..n].iter_mut().enumerate() {
            let sum: f64 = W.iter().enumerate().map(|(k, w)| w * pw[m + 4 - k]).sum();
            *g = sum * scale;
        }
        g
    }
    /// Residual of the best c for given x_f and p.
    fn residual(&self, xf: f64, p: f64) -> f64 {
        let g = self.model(xf, p);
        let g = &g[..self.area.len()];
        let gg: f64 = g.iter().map(|v| v * v).sum();
        if gg <= 0.0 {
            return f64::INFINITY;
        }
        let c = self.area.iter().zip(g).map(|(a, v)| a * v).sum::<f64>() / gg;
        self.area
            .iter()
            .zip(g)
            .map(|(a, v)| (a - c * v).powi(2))
            .sum()
    }
    /// Best x_f (in l0 from the last particle) for exponent p, and its residual.
    fn best_front(&self, p: f64) -> (f64, f64) {
        let xf = golden(|xf| self.residual(xf, p), -1.0, 3.0, 1e-6);
        (xf, self.residual(xf, p))
    }
}

/// Minimum of `f` on [a, b] by golden-section search to the bracket width `tol`.
fn golden(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > tol {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}
