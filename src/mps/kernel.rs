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
    let k = (re / l0).ceil() as i64 + 1;
    let (mut n0, mut r2w) = (0.0, 0.0);
    for i in -k..=k {
        for j in -k..=k {
            if i == 0 && j == 0 {
                continue;
            }
            let (dx, dy) = (i as f64 * l0, j as f64 * l0);
            let r2 = dx * dx + dy * dy;
            let w = weight(r2.sqrt(), re);
            n0 += w;
            r2w += r2 * w;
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

    #[test]
    fn weight_is_spiky_and_compact() {
        assert_eq!(weight(0.0, 1.0), 1.0);
        assert_eq!(weight(1.0, 1.0), 0.0);
        assert_eq!(weight(2.0, 1.0), 0.0);
        assert!((weight(0.5, 1.0) - 0.125).abs() < 1e-15);
    }
}
