//! Analytical solutions (physics.md §3 to §5), the one implementation the tests and the report use.
//! Lengths m, times s, ν kinematic viscosity m²/s, q fluid area per unit width m², α radians.

use std::f64::consts::PI;

/// Huppert (1982a) similarity constant η_f of a fixed-volume current on a horizontal bed.
pub const HUPPERT_ETA_F: f64 = 1.41124;

/// Huppert (1982a), horizontal bed: x_f = η_f (g q³ t / (3ν))^(1/5).
pub fn huppert_horizontal(q: f64, nu: f64, t: f64, g: f64) -> f64 {
    HUPPERT_ETA_F * (g * q.powi(3) * t / (3.0 * nu)).powf(0.2)
}

/// Huppert (1982b), inclined bed, long-time kinematic wave: x_f = (9 q² g sin α t / (4ν))^(1/3).
pub fn huppert_inclined(q: f64, nu: f64, t: f64, alpha: f64, g: f64) -> f64 {
    (9.0 * q * q * g * alpha.sin() * t / (4.0 * nu)).cbrt()
}

/// Debiane (2000), horizontal bed: x_f = L · 1.862 (t̂ + 0.069 − 3.61e-4 Re²)^(1/5), with
/// t̂ = ρ g H³ t/(12 μ L²), Re = ρ √g H^(5/2)/(μ L). Valid for t̂ > 0.037 + 3.61e-4 Re²
/// (returns NaN before).
pub fn debiane_horizontal(t: f64, h: f64, l: f64, mu: f64, rho: f64, g: f64) -> f64 {
    let th = rho * g * h.powi(3) * t / (12.0 * mu * l * l);
    let re = rho * g.sqrt() * h.powf(2.5) / (mu * l);
    let c = 3.61e-4 * re * re;
    if th <= 0.037 + c {
        return f64::NAN;
    }
    l * 1.862 * (th + 0.069 - c).powf(0.2)
}

/// Debiane (2000) / Hunt (1994), inclined bed: kinematic shock plus the head correction,
/// x̂_f = x̂_Fk + ĥ_Fk (ln 4 − 1)/(2 L̂), t̂ = ρ g H³ cos α t/(12 μ L²), L̂ = L tan α / H.
pub fn debiane_inclined(t: f64, h: f64, l: f64, mu: f64, rho: f64, alpha: f64, g: f64) -> f64 {
    let th = rho * g * h.powi(3) * alpha.cos() * t / (12.0 * mu * l * l);
    let lh = l * alpha.tan() / h;
    let xk = (27.0 / 4.0 * lh * (2.0 - lh).powi(2) * th).cbrt();
    let hk = ((2.0 - lh) / (16.0 * lh * th)).cbrt();
    l * (xk + hk / (2.0 * lh) * (4f64.ln() - 1.0))
}

/// Ritter (1892) in Martin & Moyce variables: Z = 1 + 2T (an upper bound).
pub fn ritter_z(t_dimless: f64) -> f64 {
    1.0 + 2.0 * t_dimless
}

/// Transient plane Poiseuille between plates y = 0 and y = h, body force f, from rest
/// (Morris et al. 1997): u(y, t).
pub fn poiseuille(y: f64, t: f64, f: f64, nu: f64, h: f64) -> f64 {
    let mut u = f / (2.0 * nu) * y * (h - y);
    for n in 0..200 {
        let k = (2 * n + 1) as f64;
        let term = 4.0 * f * h * h / (nu * PI.powi(3) * k.powi(3))
            * (PI * y * k / h).sin()
            * (-k * k * PI * PI * nu * t / (h * h)).exp();
        u -= term;
        if term.abs() < 1e-16 * u.abs().max(1e-300) {
            break;
        }
    }
    u
}

/// Steady plane Poiseuille with a linear drag −k u per unit mass (the side-wall friction of a
/// canal, k = 12 ν / W²): u(y) = (f/k) [1 − cosh(m (y − h/2)) / cosh(m h/2)], m = √(k/ν).
pub fn poiseuille_with_drag(y: f64, f: f64, nu: f64, h: f64, k: f64) -> f64 {
    let m = (k / nu).sqrt();
    f / k * (1.0 - (m * (y - 0.5 * h)).cosh() / (0.5 * m * h).cosh())
}

/// Transient Couette, top plate at y = h moving at `v0` from rest: u(y, t).
pub fn couette(y: f64, t: f64, v0: f64, nu: f64, h: f64) -> f64 {
    let mut u = v0 * y / h;
    for n in 1..400 {
        let nf = n as f64;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        u += 2.0 * v0 / (nf * PI)
            * sign
            * (nf * PI * y / h).sin()
            * (-nu * nf * nf * PI * PI * t / (h * h)).exp();
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn debiane_is_huppert_with_a_virtual_origin() {
        // 1.862 = 1.41124 · 4^(1/5) (physics.md §3.3).
        assert!((HUPPERT_ETA_F * 4f64.powf(0.2) - 1.862).abs() < 5e-4);
        let (h, l, mu, rho, g) = (0.2, 0.5, 350.0, 1420.0, 9.81);
        let nu = mu / rho;
        let t = 1000.0;
        let a = debiane_horizontal(t, h, l, mu, rho, g);
        let b = huppert_horizontal(l * h, nu, t, g);
        assert!((a / b - 1.0).abs() < 2e-3, "{a} vs {b}");
    }

    #[test]
    fn kinematic_shock_is_huppert_inclined() {
        let (h, l, mu, rho, g, al) = (0.311, 0.5, 350.0, 1420.0, 9.81, 24f64.to_radians());
        let q = l * (h - 0.5 * l * al.tan());
        let t = 1e6;
        let th = rho * g * h.powi(3) * al.cos() * t / (12.0 * mu * l * l);
        let lh = l * al.tan() / h;
        let xk = l * (27.0 / 4.0 * lh * (2.0 - lh).powi(2) * th).cbrt();
        let hu = huppert_inclined(q, mu / rho, t, al, g);
        assert!((xk / hu - 1.0).abs() < 1e-9, "{xk} vs {hu}");
        assert!(debiane_inclined(t, h, l, mu, rho, al, g) > xk);
    }

    #[test]
    fn series_solutions_start_at_rest_and_reach_steady() {
        let (f, nu, h) = (1e-4, 1e-6, 1e-3);
        assert!(poiseuille(0.5 * h, 0.0, f, nu, h).abs() < 1e-3 * f * h * h / (8.0 * nu));
        let steady = poiseuille(0.5 * h, 100.0, f, nu, h);
        assert!((steady / (f * h * h / (8.0 * nu)) - 1.0).abs() < 1e-9);
        assert!(couette(0.5 * h, 0.0, 1.0, nu, h).abs() < 2e-3);
        assert!((couette(0.5 * h, 100.0, 1.0, nu, h) - 0.5).abs() < 1e-9);
    }
}
