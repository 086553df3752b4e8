//! The compute threads treat subnormal floating-point numbers as zero (x86-64: the MXCSR
//! flush-to-zero and denormals-are-zero bits).
//!
//! Measured reason: with the default mode the same step ran at two speeds, 2× apart, depending on
//! what had run before on the thread (water dam-break at l0 = 0.00326 m: 620-670 against 320-400
//! ns per particle-step; the syrup case at l0 = 0.01 m: 659 against 403). The slow runs raise the
//! denormal-operand flag in every force pass although no state value is subnormal: packed
//! instructions carry a lane left over from other code (an integer bit pattern reads as a
//! subnormal) and each such operand costs a micro-code assist. Results are bit for bit the same in
//! both modes on the water, syrup and implicit-viscosity cases (no computed value is subnormal);
//! physically, a velocity or pressure below 2.2e-308 is zero.

/// Set flush-to-zero and denormals-are-zero on the calling thread (a no-op off x86-64).
pub fn no_subnormals() {
    #[cfg(target_arch = "x86_64")]
    #[allow(deprecated)]
    // SAFETY: reads and writes this thread's SSE control register; only the FTZ (bit 15) and DAZ
    // (bit 6) bits change, which no Rust code relies on.
    unsafe {
        use std::arch::x86_64::{_mm_getcsr, _mm_setcsr};
        _mm_setcsr(_mm_getcsr() | 0x8040);
    }
}

/// A rayon pool of `threads` threads (0: one per core) whose threads run `no_subnormals` first.
pub fn pool(threads: usize) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .start_handler(|_| no_subnormals())
        .build()
}
