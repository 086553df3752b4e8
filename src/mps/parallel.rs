//! The per-particle loops' parallel grain, shared by the step and its passes.

use crate::state::{Kind, State};
use rayon::prelude::*;

/// Fewest particles a rayon task takes in the per-particle loops.
pub(crate) const MIN_LEN: usize = 512;

/// `(du[i], dv[i]) = f(i)` for the fluid particles and zero for the others, in parallel.
pub(crate) fn fluid_pass(
    s: &State,
    du: &mut [f64],
    dv: &mut [f64],
    f: impl Fn(usize) -> (f64, f64) + Sync + Send,
) {
    du.par_iter_mut()
        .zip(dv.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, (du, dv))| {
            (*du, *dv) = if s.kind[i] == Kind::Fluid {
                f(i)
            } else {
                (0.0, 0.0)
            };
        });
}

/// `[du[i], dv[i], dw[i]] = f(i)` for the fluid particles and zero for the others, in
/// parallel; in 2D `dw` is empty and the third component is dropped.
#[inline(always)]
pub(crate) fn fluid_pass3(
    s: &State,
    du: &mut [f64],
    dv: &mut [f64],
    dw: &mut [f64],
    f: impl Fn(usize) -> [f64; 3] + Sync + Send,
) {
    if dw.is_empty() {
        #[rustfmt::skip]
        return fluid_pass(s, du, dv, #[inline(always)] |i| {
            let [a, b, _] = f(i);
            (a, b)
        });
    }
    du.par_iter_mut()
        .zip(dv.par_iter_mut())
        .zip(dw.par_iter_mut())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, ((du, dv), dw))| {
            [*du, *dv, *dw] = if s.kind[i] == Kind::Fluid {
                f(i)
            } else {
                [0.0; 3]
            };
        });
}
