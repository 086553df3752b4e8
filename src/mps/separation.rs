//! The smallest distance between particles (`numerics.min_distance`): at the end of a step, a
//! fluid particle closer than d to another particle is moved apart, by half the shortfall from a
//! fluid neighbour (which moves the other half in its own pass) and by all of it from a wall,
//! δr_i = −Σ_j s_ij (d − r_ij) r_ij/|r_ij|, s_ij = ½ (fluid j) or 1. Velocities are left alone.
//!
//! It keeps a pair from collapsing where the pressure does not resist it (the semi-implicit
//! pressure is ≤ 0 at a thin front), so that the pressure that comes back cannot blow the pair
//! apart through a wall. In a flow that keeps its spacing no pair comes that close and nothing
//! moves. Like the collision model it walks the pruned lists of [`Close`], so it costs a pass
//! over a few candidates per particle; every particle's move is a gather over its own
//! candidates, applied after all are computed: thread-independent.

use super::collision::Close;
use super::neighbours::Neighbours;
use super::parallel::MIN_LEN;
use crate::state::{Kind, State};
use rayon::prelude::*;

/// Move fluid particles closer than `dist` (m) to another particle apart; `skin` is the
/// neighbour lists' Verlet skin (m), `close` the pruned lists kept for this pass, `dx`, `dy`
/// scratch (one entry per particle). The lists must be valid for the current positions.
/// Returns the fluid particles moved.
#[allow(clippy::too_many_arguments)]
pub fn separate(
    st: &mut State,
    nb: &Neighbours,
    close: &mut Close,
    period_x: Option<f64>,
    dist: f64,
    skin: f64,
    (dx, dy, dz): (&mut [f64], &mut [f64], &mut [f64]),
) -> usize {
    let per = period_x;
    let s = &*st;
    close.sum(
        s,
        nb,
        per,
        (dist, skin),
        (dx, dy, &mut *dz),
        |_, j, e, r| {
            let share = if s.kind[j] == Kind::Fluid { 0.5 } else { 1.0 };
            let m = share * (dist - r) / r;
            [-m * e[0], -m * e[1], -m * e[2]]
        },
    );
    // 3D: z first (a particle moved only across counts as moved).
    let dz = &*dz;
    let across = st.three_d();
    if across {
        st.z.par_iter_mut()
            .zip(st.kind.par_iter())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (z, k))| {
                if *k == Kind::Fluid {
                    *z += dz[i];
                }
            });
    }
    let (dx, dy) = (&*dx, &*dy);
    st.x.par_iter_mut()
        .zip(st.y.par_iter_mut())
        .zip(st.kind.par_iter())
        .enumerate()
        .with_min_len(MIN_LEN)
        .map(|(i, ((x, y), k))| {
            let moved_z = across && dz[i] != 0.0;
            let moved = *k == Kind::Fluid && (dx[i] != 0.0 || dy[i] != 0.0 || moved_z);
            if moved {
                *x += dx[i];
                *y += dy[i];
                if let Some(p) = per {
                    *x = x.rem_euclid(p);
                }
            }
            moved as usize
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::ParticleSet;

    /// Two fluid particles 0.3 apart and a fluid particle 0.2 from a wall particle, d = 0.5:
    /// the pair ends exactly 0.5 apart about its unchanged midpoint, the particle by the wall
    /// 0.5 from it (the wall does not move), a particle further than d from all is left alone.
    #[test]
    fn close_pairs_end_at_the_smallest_distance() {
        let mut set = ParticleSet::default();
        set.fluid(0.0, 0.0);
        set.fluid(0.3, 0.0);
        set.fluid(5.0, 0.2);
        set.push(5.0, 0.0, (0.0, 0.0), Kind::Wall, (0.0, 1.0), 0.0, 3);
        set.fluid(9.0, 9.0);
        let n = set.x.len();
        let mut s = set.into_state(vec![0.0; n], 1.0);
        let mut nb = Neighbours::default();
        nb.rebuild(&mut s, 1.0, None);
        let (mut dx, mut dy) = (vec![0.0; n], vec![0.0; n]);
        let moved = separate(
            &mut s,
            &nb,
            &mut Close::default(),
            None,
            0.5,
            0.2,
            (&mut dx, &mut dy, &mut []),
        );
        assert_eq!(moved, 3);
        let at = |id: u32| {
            let i = (0..n).find(|&i| s.id[i] == id).unwrap();
            (s.x[i], s.y[i])
        };
        let ((x0, y0), (x1, y1)) = (at(0), at(1));
        assert!((x1 - x0 - 0.5).abs() < 1e-12 && (x0 + x1 - 0.3).abs() < 1e-12);
        assert!(y0.abs() < 1e-15 && y1.abs() < 1e-15);
        let ((x2, y2), (x3, y3)) = (at(2), at(3));
        assert!((x3, y3) == (5.0, 0.0) && (x2 - 5.0).abs() < 1e-15 && (y2 - 0.5).abs() < 1e-12);
        assert_eq!(at(4), (9.0, 9.0));
    }
}
