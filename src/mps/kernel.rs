//! The third-order polynomial ("spiky") weight of Shakibaeinia & Jin (2010), and the discrete
//! n0 and λ of the initial square lattice (physics.md §1.1).

/// w(r) = (1 − r/re)³ for r < re, 0 beyond. Finite at r = 0, steep near it.
#[inline(always)]
pub fn weight(r: f64, re: f64) -> f64 {
    if r < re {
        let s = 1.0 - r / re;
        s * s * s
    } else {
        0.0
    }
}

/// n0 and λ of an interior particle of an infinite square lattice of spacing `l0`, for radius
/// `re` (same length unit). Self excluded; λ = Σ r² w / Σ w, in length².
pub fn lattice_n0_lambda(re: f64, l0: f64) -> (f64, f64) {
    lattice_n0_lambda_in(re, l0, 2)
}

/// `lattice_n0_lambda` on the square (`dims` = 2) or cubic (3) lattice. The 2D sums are those of
/// the plane, in the same order (so 2D cases keep their bits).
pub fn lattice_n0_lambda_in(re: f64, l0: f64, dims: usize) -> (f64, f64) {
    let k = (re / l0).ceil() as i64 + 1;
    let ks = if dims == 3 { -k..=k } else { 0..=0 };
    let (mut n0, mut r2w) = (0.0, 0.0);
    for h in ks {
        for i in -k..=k {
            for j in -k..=k {
                if i == 0 && j == 0 && h == 0 {
                    continue;
                }
                let (dx, dy, dz) = (i as f64 * l0, j as f64 * l0, h as f64 * l0);
                let r2 = if dims == 3 {
                    dx * dx + dy * dy + dz * dz
                } else {
                    dx * dx + dy * dy
                };
                let w = weight(r2.sqrt(), re);
                n0 += w;
                r2w += r2 * w;
            }
        }
    }
    (n0, r2w / n0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// physics.md §1.1 table, spiky kernel, discrete λ in units of l0².
    #[test]
    fn n0_and_lambda_match_the_table() {
        for (re, n0, lam) in [
            (2.1, 0.71462, 1.19675),
            (3.1, 2.24141, 1.84408),
            (4.0, 4.19830, 2.73446),
        ] {
            let (a, b) = lattice_n0_lambda(re * 0.01, 0.01);
            assert!((a - n0).abs() < 5e-5, "re={re}: n0={a} expected {n0}");
            assert!(
                (b / 1e-4 - lam).abs() < 5e-5,
                "re={re}: λ={} expected {lam}",
                b / 1e-4
            );
        }
    }

    /// The cubic lattice: λ tends to the integral 3 re²/14 as re/l0 grows (physics.md §1.1), and
    /// a 3D particle at re = 3.1 l0 has about 120 neighbours (§1.11).
    #[test]
    fn cubic_lattice_n0_and_lambda() {
        let l0 = 1.0;
        let (_, lam) = lattice_n0_lambda_in(12.0, l0, 3);
        let integral = 3.0 * 144.0 / 14.0;
        assert!(
            (lam / integral - 1.0).abs() < 0.01,
            "λ {lam} against {integral}"
        );
        let k = 4i64;
        let mut count = 0;
        for h in -k..=k {
            for i in -k..=k {
                for j in -k..=k {
                    let r2 = (h * h + i * i + j * j) as f64;
                    count += (r2 > 0.0 && r2.sqrt() < 3.1) as usize;
                }
            }
        }
        assert!((110..=130).contains(&count), "{count} neighbours");
        // Brute force n0 at re = 3.1 l0.
        let (n0, _) = lattice_n0_lambda_in(3.1, l0, 3);
        let mut b = 0.0;
        for h in -k..=k {
            for i in -k..=k {
                for j in -k..=k {
                    let r2 = (h * h + i * i + j * j) as f64;
                    if r2 > 0.0 {
                        b += weight(r2.sqrt(), 3.1);
                    }
                }
            }
        }
        assert!((n0 - b).abs() < 1e-12, "{n0} against {b}");
        assert_eq!(lattice_n0_lambda_in(3.1, l0, 2), lattice_n0_lambda(3.1, l0));
    }

    #[test]
    fn weight_is_spiky_and_compact() {
        assert_eq!(weight(0.0, 1.0), 1.0);
        assert_eq!(weight(1.0, 1.0), 0.0);
        assert_eq!(weight(2.0, 1.0), 0.0);
        assert!((weight(0.5, 1.0) - 0.125).abs() < 1e-15);
    }
}
