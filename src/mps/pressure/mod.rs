//! The pressure step: pressure from the predicted positions, then the velocity correction that
//! applies its gradient. One file per scheme, picked by `Simulation::step` from
//! [`PressureScheme`](super::schemes::PressureScheme): [`weakly_compressible`] (Tait equation of
//! state) and [`semi_implicit`] (a pressure Poisson equation). Both start from the shared
//! [`number_density`] pass, extrapolate to the ghosts with [`extrapolate_to_ghosts`], apply the
//! gradient with `weakly_compressible::velocity_correction` and end with [`apply_correction`].

pub mod extrapolated;
pub mod semi_implicit;
pub mod weakly_compressible;

use super::blow_up::BlowUp;
use super::neighbours::{wrap_dx, Neighbours};
use super::operators::{for_each_within2, number_density as density_sum};
use super::pairs::{Chunk, InRange, CHUNK};
use super::parallel::MIN_LEN;
use super::simd::{div2, Simd};
use super::Params;
use crate::state::{Kind, State};
use crate::with_simd;
use rayon::prelude::*;

/// A fluid number density above this many n0 means particles overlap: the run is stopped
/// (dimensionless).
pub const DENSITY_RATIO_MAX: f64 = 1.5;

/// Number density at the predicted positions into `n` for fluid particles and active wall rows
/// (−1 for particles that compute none). With `pairs`, each fluid particle's pairs within re are
/// kept for the gradient pass (re_grad = re_pnd). Stops the run when a fluid particle's density
/// exceeds [`DENSITY_RATIO_MAX`] n0.
pub fn number_density(
    p: &Params,
    st: &State,
    nb: &Neighbours,
    n: &mut [f64],
    pairs: Option<&mut InRange>,
) -> Result<(), BlowUp> {
    let per = p.period_x;
    let re = p.re_pnd;
    let s = st;
    if let Some(in_range) = pairs {
        in_range.resize(s.len());
        n.par_chunks_mut(CHUNK)
            .zip(in_range.chunks.par_iter_mut())
            .enumerate()
            .for_each(|(c, (ns, rows))| {
                with_simd!(p.avx, isa => kept_rows(isa, p, s, nb, c * CHUNK, ns, rows));
            });
    } else {
        // One dispatch to the pair loops' instruction set per chunk of slots.
        n.par_chunks_mut(CHUNK).enumerate().for_each(|(c, ns)| {
            with_simd!(p.avx, isa => {
                for (o, n) in ns.iter_mut().enumerate() {
                    let i = c * CHUNK + o;
                    let k = s.kind[i];
                    *n = if k == Kind::Fluid || (k.is_wall_row() && nb.active[i]) {
                        density_sum(isa, s, nb.of(i), i, re, per)
                    } else {
                        -1.0
                    };
                }
            })
        });
    }
    let (ratio_max, worst) = n
        .par_iter()
        .zip(s.kind.par_iter())
        .enumerate()
        .with_min_len(4096)
        .filter(|(_, (_, k))| **k == Kind::Fluid)
        .map(|(i, (n, _))| (*n / p.n0_pnd, i))
        .reduce(|| (0.0, usize::MAX), |a, b| if b.0 > a.0 { b } else { a });
    if ratio_max > DENSITY_RATIO_MAX {
        return Err(BlowUp::at(
            s,
            format!(
                "the number density of fluid particle {} at ({:.4}, {:.4}) m is {ratio_max:.3} n0 \
                 (more than {DENSITY_RATIO_MAX} n0: particles are overlapping); try a smaller \
                 numerics.cfl or numerics.dt_max, or a larger numerics.c0",
                s.id[worst], s.x[worst], s.y[worst]
            ),
        ));
    }
    Ok(())
}

/// The number density of the slots `lo..lo + ns.len()` into `ns`, and each fluid slot's pairs
/// within re into `rows` (see [`number_density`]).
#[inline(always)]
fn kept_rows(
    isa: impl Simd,
    p: &Params,
    s: &State,
    nb: &Neighbours,
    lo: usize,
    ns: &mut [f64],
    rows: &mut Chunk,
) {
    let (per, re) = (p.period_x, p.re_pnd);
    rows.clear();
    for (o, n) in ns.iter_mut().enumerate() {
        let i = lo + o;
        let k = s.kind[i];
        let mut used = 0;
        *n = if k == Kind::Fluid {
            let nbrs = nb.of(i);
            let (cols, ws) = rows.open_row(nbrs.len());
            let mut sum = 0.0;
            // Every candidate is written (w/r²), the cursor moves past those within re.
            for_each_within2(isa, s, nbrs, i, re, per, |c| {
                let w_r2 = div2(c.w, c.r2);
                let lanes = c.j.iter().zip(c.w).zip(w_r2).take(c.k);
                for ((&j, w), w_r2) in lanes {
                    sum += w;
                    cols[used] = j as u32;
                    ws[used] = w_r2;
                    used += (w > 0.0) as usize;
                }
            });
            sum
        } else if k.is_wall_row() && nb.active[i] {
            density_sum(isa, s, nb.of(i), i, re, per)
        } else {
            -1.0
        };
        rows.end_row(used);
    }
}

/// Ghosts take their mirror wall row's pressure, extrapolated hydrostatically (mirrors are wall
/// rows, never ghosts, so the order of this loop does not matter).
pub fn extrapolate_to_ghosts(p: &Params, st: &mut State, nb: &Neighbours) {
    let per = p.period_x;
    for &g in &nb.active_ghosts {
        let i = g as usize;
        let m = nb.slot_of_id[st.mirror[i] as usize] as usize;
        let pm = st.p[m];
        let dx = wrap_dx(st.x[i] - st.x[m], per);
        let dy = st.y[i] - st.y[m];
        let ph = pm + p.rho * (p.gravity[0] * dx + p.gravity[1] * dy);
        st.p[i] = if pm > 0.0 { ph.max(0.0) } else { 0.0 };
    }
}

/// What the correction's sweep over the particles reads (see [`apply_correction`]).
#[derive(Clone, Copy)]
struct Sweep<'a, F: Fn(f64, f64) -> bool + Sync> {
    per: Option<f64>,
    dt: f64,
    uk: [&'a [f64]; 2],
    du: [&'a [f64]; 2],
    /// 3D: each particle's acceleration across and whether it is between the side walls.
    across: &'a [(f64, bool)],
    bounds: [f64; 4],
    margin: f64,
    over: &'a F,
}

impl<F: Fn(f64, f64) -> bool + Sync> Sweep<'_, F> {
    /// u, r of the plane corrected; the largest speed² and acceleration², the first slot that
    /// is bad (non-finite, or out of the container), and how many went over a wall. `D3`: the
    /// speed and acceleration count w, and being out between the side walls is bad.
    fn run<const D3: bool>(&self, st: &mut State) -> (f64, f64, usize, usize) {
        let Sweep {
            per,
            dt,
            uk: [bu, bv],
            du: [cu, cv],
            across,
            bounds: b,
            margin,
            over,
        } = *self;
        let ws = &st.w;
        st.x.par_iter_mut()
            .zip(st.y.par_iter_mut())
            .zip(st.u.par_iter_mut().zip(st.v.par_iter_mut()))
            .zip(st.kind.par_iter())
            .enumerate()
            .with_min_len(MIN_LEN)
            .map(|(i, (((x, y), (u, v)), k))| {
                if *k != Kind::Fluid {
                    return (0.0, 0.0, usize::MAX, 0);
                }
                *u += cu[i];
                *v += cv[i];
                *x += dt * cu[i];
                *y += dt * cv[i];
                if let Some(pp) = per {
                    *x = x.rem_euclid(pp);
                }
                let (au, av) = ((*u - bu[i]) / dt, (*v - bv[i]) / dt);
                let (mut s2, mut a2) = (*u * *u + *v * *v, au * au + av * av);
                let mut between = true;
                if D3 {
                    let (aw, ok) = across[i];
                    s2 += ws[i] * ws[i];
                    a2 += aw * aw;
                    between = ok;
                }
                // Guard: non-finite values, or a particle outside the container (through a wall).
                let inside = *x >= b[0] - margin
                    && *x <= b[1] + margin
                    && *y >= b[2] - margin
                    && *y <= b[3] + margin
                    && between;
                if s2.is_finite() && !inside && over(*x, *y) {
                    return (0.0, 0.0, usize::MAX, 1);
                }
                let bad = if s2.is_finite() && inside {
                    usize::MAX
                } else {
                    i
                };
                (s2, a2, bad, 0)
            })
            .reduce(
                || (0.0, 0.0, usize::MAX, 0),
                |a, b| (a.0.max(b.0), a.1.max(b.1), a.2.min(b.2), a.3 + b.3),
            )
    }
}

/// u = u* + u', r = r* + Δt u' for fluid particles, with u' = (`du`, `dv`, `dw`) m/s (`dw` and
/// the z component of `uk` empty in 2D), and the step's
/// largest speed and acceleration (against u^k = `uk`) into the state. A fluid particle that left
/// [x_min, x_max] above the walls' top (`Params::wall_top`) went over a wall: it becomes
/// `Kind::Outflow` and the count of such particles is returned (the caller rebuilds the
/// neighbour lists). Stops the run when a particle has a non-finite position or velocity or has
/// left the container otherwise (through a wall or the bed).
pub fn apply_correction(
    p: &Params,
    st: &mut State,
    dt: f64,
    uk: [&[f64]; 3],
    du: [&[f64]; 3],
) -> Result<usize, BlowUp> {
    let per = p.period_x;
    let ([bu, bv, bw], [cu, cv, cw]) = (uk, du);
    let three = st.three_d() && !cw.is_empty();
    let bz = p.bounds_z;
    let margin_z = 0.5 * p.l0;
    // 3D: w and z first (what the 2D loop below reads of them: the speed, and whether the
    // particle is between the side walls).
    let (ws, zs) = (&mut st.w, &mut st.z);
    let kinds = &st.kind;
    let across: Vec<(f64, bool)> = if three {
        ws.par_iter_mut()
            .zip(zs.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .map(|(i, (w, z))| {
                if kinds[i] != Kind::Fluid {
                    return (0.0, true);
                }
                *w += cw[i];
                *z += dt * cw[i];
                let aw = (*w - bw[i]) / dt;
                let between = *z >= bz[0] - margin_z && *z <= bz[1] + margin_z;
                (aw, between && w.is_finite())
            })
            .collect()
    } else {
        Vec::new()
    };
    let b = p.bounds;
    let margin = 0.5 * p.l0;
    let top = p.wall_top;
    // Over a wall: outside [x_min, x_max] but above the walls' top and below the container's.
    let over =
        |x: f64, y: f64| (x < b[0] - margin || x > b[1] + margin) && y > top && y <= b[3] + margin;
    let sweep = Sweep {
        per,
        dt,
        uk: [bu, bv],
        du: [cu, cv],
        across: &across,
        bounds: b,
        margin,
        over: &over,
    };
    let (vmax2, amax2, bad, out) = if three {
        sweep.run::<true>(st)
    } else {
        sweep.run::<false>(st)
    };
    st.v_max = vmax2.sqrt();
    st.a_max = amax2.sqrt();
    if bad != usize::MAX {
        let (x, y, u, v) = (st.x[bad], st.y[bad], st.u[bad], st.v[bad]);
        let what = if !(x.is_finite() && y.is_finite() && u.is_finite() && v.is_finite()) {
            "has a non-finite position or velocity".to_string()
        } else {
            let how = if y < b[2] - margin {
                "through the bed".to_string()
            } else if y > b[3] + margin {
                "above the container's top".to_string()
            } else {
                format!("through a wall, below its top at {top:.3} m")
            };
            format!(
                "left the container [{:.3}, {:.3}] x [{:.3}, {:.3}] m ({how})",
                b[0], b[1], b[2], b[3]
            )
        };
        // The semi-implicit step is mostly held by its body-force limit, not by numerics.cfl.
        let limit = match (p.semi_implicit(), p.ppe.memory > 0.0) {
            (true, true) => {
                "a smaller numerics.ppe.gravity_coef or numerics.ppe.memory (the memory is \
                 measured stable at l0 = 0.01-0.02 m only), a smaller numerics.cfl"
            }
            (true, false) => "a smaller numerics.ppe.gravity_coef, a smaller numerics.cfl",
            _ => "a smaller numerics.cfl",
        };
        let msg = format!(
            "fluid particle {} at ({x:.4}, {y:.4}) m moving at ({u:.3e}, {v:.3e}) m/s {what} \
             during a step of {dt:.3e} s; try {limit}, a smaller numerics.dt_max (and no \
             numerics.dt_fixed), or a smaller numerics.spacing",
            st.id[bad]
        );
        return Err(BlowUp::at(st, msg));
    }
    if out > 0 {
        for i in 0..st.len() {
            if st.kind[i] == Kind::Fluid && over(st.x[i], st.y[i]) {
                st.kind[i] = Kind::Outflow;
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mps::params::tests::hand_built;
    use crate::state::ParticleSet;

    /// One fluid particle at (x, y) in the container [0, 1] × [0, 4] with walls 0.5 m high,
    /// corrected by (du, 0) over 1 s.
    fn moved(x: f64, y: f64, du: f64) -> (Result<usize, BlowUp>, Kind) {
        let mut p = hand_built([0.0, -9.81]);
        p.bounds = [0.0, 1.0, 0.0, 4.0];
        p.wall_top = 0.5;
        let mut set = ParticleSet::default();
        set.fluid(x, y);
        let mut st = set.into_state(vec![0.0], p.n0_pnd);
        let r = apply_correction(
            &p,
            &mut st,
            1.0,
            [&[0.0], &[0.0], &[]],
            [&[du], &[0.0], &[]],
        );
        (r, st.kind[0])
    }

    #[test]
    fn over_the_wall_top_is_an_outflow_below_it_a_penetration() {
        // Past the end wall (x = 1 + 0.2 m) above its top: out, counted, the run goes on.
        let (r, k) = moved(0.9, 0.6, 0.3);
        assert_eq!(r.unwrap(), 1);
        assert_eq!(k, Kind::Outflow);
        // The same below the top: through the wall, a blow-up that says so.
        let (r, k) = moved(0.9, 0.4, 0.3);
        let e = r.unwrap_err().to_string();
        assert!(
            e.contains("through a wall, below its top at 0.500 m"),
            "{e}"
        );
        assert_eq!(k, Kind::Fluid);
        // Past the back wall (x < 0) above the top: out too.
        assert_eq!(moved(0.1, 0.6, -0.3).0.unwrap(), 1);
        // Inside: nothing happens.
        let (r, k) = moved(0.5, 0.6, 0.3);
        assert_eq!((r.unwrap(), k), (0, Kind::Fluid));
    }
}
