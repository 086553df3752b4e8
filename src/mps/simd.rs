//! The instruction set of the pair loops: the weights w(r) of [`Sse2`] two candidates per
//! instruction (every x86-64), of [`Avx`] four, where the CPU has AVX. Each lane is the same IEEE
//! operation in both (multiply, add, max, square root, subtract), and the candidates reach the
//! passes two at a time in the same order, so both give the same bits (a test checks it); AVX
//! only shortens the loop (measured: README, Speed).
//!
//! A pass picks one with [`with_simd!`](crate::with_simd), which compiles its body once for each
//! and runs the AVX copy inside a function compiled for AVX ([`on_avx`]), so that the 256-bit
//! instructions are inlined into it.

/// What a pair loop needs of an instruction set.
pub trait Simd: Copy + Send + Sync {
    /// Whether [`Simd::weights4`] is one packed computation (else the loop takes two at a time).
    const FOUR: bool;

    /// r² (floored at 1e-300) and w(r) = max(1 − r/re, 0)³ of four candidates at (dx, dy), with
    /// `inv` = 1/re.
    fn weights4(self, dx: [f64; 4], dy: [f64; 4], inv: f64) -> ([f64; 4], [f64; 4]);
}

/// Two lanes per instruction (SSE2, the x86-64 baseline; scalar code elsewhere).
#[derive(Debug, Clone, Copy, Default)]
pub struct Sse2;

impl Simd for Sse2 {
    const FOUR: bool = false;

    #[inline(always)]
    fn weights4(self, dx: [f64; 4], dy: [f64; 4], inv: f64) -> ([f64; 4], [f64; 4]) {
        let (a, wa) = weights2([dx[0], dx[1]], [dy[0], dy[1]], inv);
        let (b, wb) = weights2([dx[2], dx[3]], [dy[2], dy[3]], inv);
        ([a[0], a[1], b[0], b[1]], [wa[0], wa[1], wb[0], wb[1]])
    }
}

/// Four lanes per instruction (AVX). Only [`avx`] makes one, after checking the CPU.
#[derive(Debug, Clone, Copy)]
pub struct Avx(());

/// Whether the environment lets the pair loops use AVX: not when `WCMPS_SIMD=sse2`.
pub fn avx_allowed() -> bool {
    std::env::var("WCMPS_SIMD").map_or(true, |v| v != "sse2")
}

/// Which pair loops run when `wanted` allows AVX, for the run's and the bench's headers.
pub fn describe(wanted: bool) -> &'static str {
    if avx(wanted).is_some() {
        "AVX, 4 weights per instruction (WCMPS_SIMD=sse2: SSE2, 2; the same bits)"
    } else {
        "SSE2, 2 weights per instruction (the same bits as AVX)"
    }
}

/// [`Avx`] when this CPU has it and `wanted`.
#[inline(always)]
pub fn avx(wanted: bool) -> Option<Avx> {
    #[cfg(target_arch = "x86_64")]
    if wanted && std::arch::is_x86_feature_detected!("avx") {
        return Some(Avx(()));
    }
    let _ = wanted;
    None
}

impl Simd for Avx {
    const FOUR: bool = true;

    #[inline(always)]
    fn weights4(self, dx: [f64; 4], dy: [f64; 4], inv: f64) -> ([f64; 4], [f64; 4]) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Avx` exists only where the CPU has AVX (`avx`).
        unsafe {
            weights4_avx(dx, dy, inv)
        }
        #[cfg(not(target_arch = "x86_64"))]
        Sse2.weights4(dx, dy, inv)
    }
}

/// `f()` compiled for AVX (what `f` inlines is compiled with it).
///
/// # Safety
/// The CPU must have AVX ([`avx`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
pub unsafe fn on_avx<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// `f()` (no AVX off x86-64).
///
/// # Safety
/// None needed; unsafe only to match the x86-64 signature.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
pub unsafe fn on_avx<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// `$body` with `$isa` the widest instruction set of [`crate::mps::simd`] this CPU has (and
/// `$wanted` allows): [`Avx`] inside [`on_avx`], else [`Sse2`]. The body is compiled for both.
#[macro_export]
macro_rules! with_simd {
    ($wanted:expr, $isa:ident => $body:expr) => {{
        if let Some($isa) = $crate::mps::simd::avx($wanted) {
            // SAFETY: `avx` checked the CPU. The body is inlined into `on_avx` before the rest,
            // so that the AVX instructions it reaches are inlined there too.
            unsafe {
                $crate::mps::simd::on_avx(
                    #[inline(always)]
                    || $body,
                )
            }
        } else {
            let $isa = $crate::mps::simd::Sse2;
            $body
        }
    }};
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn weights4_avx(dx: [f64; 4], dy: [f64; 4], inv: f64) -> ([f64; 4], [f64; 4]) {
    use std::arch::x86_64::*;
    // The operations of `weights2`, four lanes at a time.
    let (dx, dy) = (_mm256_loadu_pd(dx.as_ptr()), _mm256_loadu_pd(dy.as_ptr()));
    let r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    let r2 = _mm256_max_pd(r2, _mm256_set1_pd(1e-300));
    let q = _mm256_mul_pd(_mm256_sqrt_pd(r2), _mm256_set1_pd(inv));
    let q = _mm256_max_pd(_mm256_sub_pd(_mm256_set1_pd(1.0), q), _mm256_setzero_pd());
    let w = _mm256_mul_pd(_mm256_mul_pd(q, q), q);
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    _mm256_storeu_pd(a.as_mut_ptr(), r2);
    _mm256_storeu_pd(b.as_mut_ptr(), w);
    (a, b)
}

/// a / b lane by lane (packed on x86-64; the same bits as two scalar divisions).
#[inline(always)]
pub fn div2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline; loads and stores of two f64s.
        unsafe {
            let q = _mm_div_pd(_mm_loadu_pd(a.as_ptr()), _mm_loadu_pd(b.as_ptr()));
            let mut out = [0.0; 2];
            _mm_storeu_pd(out.as_mut_ptr(), q);
            out
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        [a[0] / b[0], a[1] / b[1]]
    }
}

/// r² and the weight w(r) = (1 − r/re)³ (zero at and beyond re; `inv` = 1/re) of two candidates
/// at (dx, dy). Branch-free: candidates beyond re get w = 0 and contribute nothing; coincident
/// particles (r = 0) are kept off a later division by the floor on r². On x86-64 the two go
/// through SSE2's packed instructions, one square root for both; each lane is the same IEEE
/// operation as the scalar code of other targets, so both give the same bits.
#[inline(always)]
pub(crate) fn weights2(dx: [f64; 2], dy: [f64; 2], inv: f64) -> ([f64; 2], [f64; 2]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        // SAFETY: SSE2 is part of the x86-64 baseline; the loads and stores are of arrays of
        // two f64s.
        unsafe {
            let (dx, dy) = (_mm_loadu_pd(dx.as_ptr()), _mm_loadu_pd(dy.as_ptr()));
            // max(a, b) gives b where a is NaN, as f64::max does.
            let r2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
            let r2 = _mm_max_pd(r2, _mm_set1_pd(1e-300));
            let q = _mm_mul_pd(_mm_sqrt_pd(r2), _mm_set1_pd(inv));
            let q = _mm_max_pd(_mm_sub_pd(_mm_set1_pd(1.0), q), _mm_setzero_pd());
            let w = _mm_mul_pd(_mm_mul_pd(q, q), q);
            let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
            _mm_storeu_pd(a.as_mut_ptr(), r2);
            _mm_storeu_pd(b.as_mut_ptr(), w);
            (a, b)
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let one = |dx: f64, dy: f64| {
            let r2 = (dx * dx + dy * dy).max(1e-300);
            let q = (1.0 - r2.sqrt() * inv).max(0.0);
            (r2, q * q * q)
        };
        let ((a0, w0), (a1, w1)) = (one(dx[0], dy[0]), one(dx[1], dy[1]));
        ([a0, a1], [w0, w1])
    }
}

/// [`weights2`] of two candidates at (dx, dy, dz) in 3D: the same operations with dz² added to
/// r² (2D never calls it, so its bits are untouched).
#[inline(always)]
pub(crate) fn weights2z(
    dx: [f64; 2],
    dy: [f64; 2],
    dz: [f64; 2],
    inv: f64,
) -> ([f64; 2], [f64; 2]) {
    let one = |dx: f64, dy: f64, dz: f64| {
        let r2 = (dx * dx + dy * dy + dz * dz).max(1e-300);
        let q = (1.0 - r2.sqrt() * inv).max(0.0);
        (r2, q * q * q)
    };
    let ((a0, w0), (a1, w1)) = (one(dx[0], dy[0], dz[0]), one(dx[1], dy[1], dz[1]));
    ([a0, a1], [w0, w1])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// AVX's four lanes are SSE2's two, bit for bit, inside, at and beyond re, at r = 0 and for
    /// NaN.
    #[test]
    fn four_lanes_give_the_bits_of_two() {
        let Some(isa) = avx(true) else {
            eprintln!("this CPU has no AVX: nothing to compare");
            return;
        };
        let inv = 1.0 / 0.031;
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 0.08 - 0.04
        };
        let mut cases: Vec<([f64; 4], [f64; 4])> = (0..10_000)
            .map(|_| {
                let mut d = || [next(), next(), next(), next()];
                (d(), d())
            })
            .collect();
        cases.push(([0.0, 0.031, -0.031, f64::NAN], [0.0, 0.0, 1e-170, 0.01]));
        for (dx, dy) in cases {
            // SAFETY: `avx` checked the CPU.
            let four = unsafe { on_avx(|| isa.weights4(dx, dy, inv)) };
            let two = Sse2.weights4(dx, dy, inv);
            let bits = |a: [f64; 4]| a.map(f64::to_bits);
            assert_eq!(bits(four.0), bits(two.0), "r² at {dx:?} {dy:?}");
            assert_eq!(bits(four.1), bits(two.1), "w at {dx:?} {dy:?}");
        }
    }
}
