//! The WC-MPS time step (physics.md §1.6): explicit viscous prediction, number density at the
//! predicted positions, Tait pressure, pressure-gradient correction. Every loop is a gather (each
//! particle sums its own neighbours in a fixed order), so results do not depend on threads.

use super::implicit::{ImplicitScratch, SolveStats};
use super::neighbours::{wrap_dx, Neighbours};
use super::operators::{
    for_each_within, gradient_sum, laplacian_sum, min_pressure, morris_beta, number_density,
};
use super::pairs::{InRange, CHUNK};
use super::params::Params;
use crate::config::{PressureGradient, WallCondition};
use crate::state::{DtLimit, Kind, State};
use rayon::prelude::*;
use std::fmt;

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct BlowUp {
    pub t: f64,
    pub step: u64,
    pub message: String,
}

impl fmt::Display for BlowUp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "blow-up at t = {:.6} s (step {}): {}",
            self.t, self.step, self.message
        )
    }
}

impl std::error::Error for BlowUp {}

/// Counters for the benchmark and the series.
#[derive(Debug, Clone, Default)]
pub struct Counters {
    /// Pair evaluations (neighbour-list entries visited) in the force passes.
    pub pair_visits: u64,
    /// Particle updates of fluid particles.
    pub fluid_steps: u64,
    /// Conjugate-gradient iterations of the implicit viscosity, in all, and the last solve.
    pub cg_iterations: u64,
    pub last_cg: SolveStats,
}

/// Wall-clock seconds spent in each phase of the step, filled only when `Simulation::profile`
/// is on (off, it costs one branch per phase).
#[derive(Debug, Clone, Default)]
pub struct Timings {
    pub neighbours: f64,
    pub viscous_prediction: f64,
    pub density_pressure: f64,
    pub pressure_correction: f64,
    pub other: f64,
}

impl Timings {
    /// (phase, seconds) in step order.
    pub fn phases(&self) -> [(&'static str, f64); 5] {
        [
            ("neighbour search", self.neighbours),
            ("viscous prediction", self.viscous_prediction),
            ("density + pressure", self.density_pressure),
            ("pressure correction", self.pressure_correction),
            ("other (dt, gate, guards)", self.other),
        ]
    }
}

const MIN_LEN: usize = 512;

/// A fluid number density above this many n0 means particles overlap: the run is stopped.
pub const DENSITY_RATIO_MAX: f64 = 1.5;

/// A time step below this fraction of the smallest limit at rest means it has collapsed.
pub const DT_COLLAPSE_FRACTION: f64 = 1e-4;

/// A simulation: parameters, state and the neighbour cache.
pub struct Simulation {
    pub params: Params,
    pub state: State,
    pub nb: Neighbours,
    pub counters: Counters,
    /// Time each phase (see `Timings`).
    pub profile: bool,
    pub timings: Timings,
    implicit: ImplicitScratch,
    /// The pairs within re at the predicted positions (re_grad = re_pnd), for the gradient pass.
    in_range: InRange,
    /// Gather `in_range` in the density pass (off: the gradient sums the neighbour list; the
    /// results are the same bit for bit, which a test checks).
    pub gather_pairs: bool,
    // Scratch buffers, reused every step.
    bu: Vec<f64>,
    bv: Vec<f64>,
    cu: Vec<f64>,
    cv: Vec<f64>,
}

impl Simulation {
    /// Start from a state (fresh or restored from a checkpoint). The neighbour cache is rebuilt
    /// from the state's reference positions, exactly as it was when they were recorded.
    pub fn new(params: Params, mut state: State) -> Simulation {
        let mut nb = Neighbours::default();
        let (x, y, ids) = (state.x.clone(), state.y.clone(), state.id.clone());
        state.x.copy_from_slice(&state.x_ref);
        state.y.copy_from_slice(&state.y_ref);
        nb.rebuild(&mut state, params.reach, params.period_x);
        // Put the current positions back, following each particle through the sort (for a state
        // saved by this code the sort is the identity).
        let mut old_slot = vec![0usize; ids.len()];
        for (slot, &id) in ids.iter().enumerate() {
            old_slot[id as usize] = slot;
        }
        for i in 0..state.len() {
            let o = old_slot[state.id[i] as usize];
            state.x[i] = x[o];
            state.y[i] = y[o];
        }
        let n = state.len();
        let mut sim = Simulation {
            params,
            state,
            nb,
            counters: Counters::default(),
            profile: false,
            timings: Timings::default(),
            implicit: ImplicitScratch::default(),
            in_range: InRange::default(),
            gather_pairs: true,
            bu: vec![0.0; n],
            bv: vec![0.0; n],
            cu: vec![0.0; n],
            cv: vec![0.0; n],
        };
        if sim.state.step == 0 {
            sim.state.v_max = 0.0;
            sim.state.a_max = 0.0;
        }
        sim
    }

    fn rebuild(&mut self) {
        if let Some(perm) =
            self.nb
                .rebuild(&mut self.state, self.params.reach, self.params.period_x)
        {
            // The scratch buffers hold u^k across the step: keep them with their particles.
            for b in [&mut self.bu, &mut self.bv] {
                let old = b.clone();
                for (dst, &src) in b.iter_mut().zip(&perm) {
                    *dst = old[src as usize];
                }
            }
        }
    }

    /// Largest displacement² of a moving particle since the last rebuild.
    fn max_disp2(&self) -> f64 {
        let s = &self.state;
        let per = self.params.period_x;
        (0..s.len())
            .into_par_iter()
            .with_min_len(4096)
            .filter(|&i| s.kind[i] == Kind::Fluid || s.kind[i].is_gate())
            .map(|i| {
                let dx = wrap_dx(s.x[i] - s.x_ref[i], per);
                let dy = s.y[i] - s.y_ref[i];
                dx * dx + dy * dy
            })
            .reduce(|| 0.0, f64::max)
    }

    fn ensure_neighbours(&mut self) {
        let half = 0.5 * self.params.skin;
        if self.max_disp2() > half * half {
            self.rebuild();
        }
    }

    /// Take the gate out once its lower edge is clear of the fluid.
    fn update_gate(&mut self) {
        let s = &mut self.state;
        if !s.gate_active {
            return;
        }
        let mut edge = f64::INFINITY;
        let mut top = f64::NEG_INFINITY;
        for i in 0..s.len() {
            if s.kind[i].is_gate() {
                edge = edge.min(s.y[i]);
            } else if s.kind[i] == Kind::Fluid {
                top = top.max(s.y[i]);
            }
        }
        if edge - 0.5 * self.params.l0 > top + self.params.reach {
            for k in s.kind.iter_mut() {
                if k.is_gate() {
                    *k = Kind::Removed;
                }
            }
            s.gate_active = false;
            self.rebuild();
        }
    }

    /// Choose the next time step, not stepping past `t_stop`.
    pub fn choose_dt(&self, t_stop: f64) -> (f64, DtLimit) {
        let p = &self.params;
        let s = &self.state;
        let a0 = if s.step == 0 {
            let g = [
                p.gravity[0] + p.body_force[0],
                p.gravity[1] + p.body_force[1],
            ];
            (g[0] * g[0] + g[1] * g[1]).sqrt()
        } else {
            s.a_max
        };
        let mut dt = p.dt_acoustic(s.v_max);
        let mut lim = DtLimit::Acoustic;
        if p.dt_viscous < dt {
            dt = p.dt_viscous;
            lim = DtLimit::Viscous;
        }
        if a0 > 0.0 {
            let f = p.force_coef * (p.l0 / a0).sqrt();
            if f < dt {
                dt = f;
                lim = DtLimit::Force;
            }
        }
        if p.dt_max < dt {
            dt = p.dt_max;
            lim = DtLimit::Cap;
        }
        if let Some(f) = p.dt_fixed {
            dt = f;
            lim = DtLimit::Fixed;
        }
        // Land exactly on output times; the limit reported stays the physical one.
        let left = t_stop - s.t;
        if left < dt * (1.0 + 1e-9) {
            dt = left;
        }
        (dt, lim)
    }

    /// Advance one step, ending no later than `t_stop`.
    pub fn step(&mut self, t_stop: f64) -> Result<(), BlowUp> {
        let mut clock = self.profile.then(std::time::Instant::now);
        // Adds the time since the last lap to one phase.
        let mut lap = |slot: &mut f64| {
            if let Some(c) = clock.as_mut() {
                let now = std::time::Instant::now();
                *slot += (now - *c).as_secs_f64();
                *c = now;
            }
        };
        self.ensure_neighbours();
        lap(&mut self.timings.neighbours);
        let (dt, lim) = self.choose_dt(t_stop);
        let floor = DT_COLLAPSE_FRACTION * self.params.dt_acoustic(0.0).min(self.params.dt_viscous);
        let landing = t_stop - self.state.t <= dt * (1.0 + 1e-9);
        if !(dt > 0.0 && dt.is_finite()) || (dt < floor && !landing) {
            let a = self.state.a_max;
            return Err(self.blow_up(format!(
                "the time step collapsed to {dt:.3e} s (floor {floor:.3e} s; limit {}, largest \
                 acceleration {a:.3e} m/s^2); the flow is blowing up: try a smaller numerics.cfl \
                 or numerics.dt_max, or a smaller numerics.spacing",
                lim.name()
            )));
        }
        lap(&mut self.timings.other);
        self.predict(dt);
        lap(&mut self.timings.viscous_prediction);
        self.ensure_neighbours();
        lap(&mut self.timings.neighbours);
        if self.params.collision.is_some() {
            self.collide(dt);
        }
        self.density_and_pressure()?;
        lap(&mut self.timings.density_pressure);
        self.correct(dt)?;
        lap(&mut self.timings.pressure_correction);
        let s = &mut self.state;
        s.t += dt;
        s.step += 1;
        s.dt = dt;
        s.dt_limit = lim;
        self.counters.fluid_steps += self.nb.fluid_count;
        self.update_gate();
        lap(&mut self.timings.other);
        Ok(())
    }

    fn blow_up(&self, message: String) -> BlowUp {
        BlowUp {
            t: self.state.t,
            step: self.state.step,
            message,
        }
    }

    /// Prediction: u* = u + Δt (ν∇²u + g + f), explicit or implicit in the viscous term;
    /// r* = r + Δt u*. Gate rows move with the gate.
    fn predict(&mut self, dt: f64) {
        let p = &self.params;
        let s = &self.state;
        let nb = &self.nb;
        let g = [
            p.gravity[0] + p.body_force[0],
            p.gravity[1] + p.body_force[1],
        ];
        let viscous = p.nu > 0.0;
        let drag = p.side_wall_drag;
        if p.implicit && viscous {
            let stats = self
                .implicit
                .solve(s, nb, p, dt, g, &mut self.bu, &mut self.bv);
            self.counters.cg_iterations += stats.iterations as u64;
            self.counters.last_cg = stats;
        } else {
            self.explicit_prediction(dt, g, drag);
        }
        let p = &self.params;
        let per = p.period_x;
        let t = self.state.t;
        // u <- u*, keep u^k in the scratch buffers.
        let s = &mut self.state;
        std::mem::swap(&mut s.u, &mut self.bu);
        std::mem::swap(&mut s.v, &mut self.bv);
        let gate_dy = p.gate_displacement(t + dt) - p.gate_displacement(t);
        // Once held, the gate's rows are at rest (the viscous term reads their velocity).
        let gate_v = if gate_dy > 0.0 { p.gate_speed } else { 0.0 };
        let st = &mut *s;
        st.x.par_iter_mut()
            .zip(st.y.par_iter_mut())
            .zip(st.u.par_iter().zip(st.v.par_iter_mut()))
            .zip(st.kind.par_iter())
            .with_min_len(MIN_LEN)
            .for_each(|(((x, y), (u, v)), k)| match k {
                Kind::Fluid => {
                    *x += dt * u;
                    *y += dt * *v;
                    if let Some(pp) = per {
                        *x = x.rem_euclid(pp);
                    }
                }
                Kind::GateWall | Kind::GateGhost => {
                    *y += gate_dy;
                    *v = gate_v;
                }
                _ => {}
            });
        self.counters.pair_visits += if viscous { self.nb.fluid_pairs } else { 0 };
    }

    /// Explicit viscous prediction u* = u + Δt (ν∇²u + g + f − drag u) into the scratch buffers.
    fn explicit_prediction(&mut self, dt: f64, g: [f64; 2], drag: f64) {
        let p = &self.params;
        let s = &self.state;
        let nb = &self.nb;
        let coef = 2.0 * 2.0 * p.nu / (p.lambda * p.n0_lap);
        let re = p.re_lap;
        let viscous = p.nu > 0.0;
        let per = p.period_x;
        let bmax = p.wall_extrapolation_max;
        let tiny = 1e-3 * p.l0;
        self.bu
            .par_iter_mut()
            .zip(self.bv.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (ou, ov))| {
                let (ui, vi) = (s.u[i], s.v[i]);
                if s.kind[i] != Kind::Fluid {
                    *ou = ui;
                    *ov = vi;
                    return;
                }
                let (mut ax, mut ay) = (0.0, 0.0);
                if viscous {
                    // No-slip: Morris et al. (1997) ghost velocities, u_j − u_i = β (u_wall − u_i)
                    // with β = min(β_max, 1 + d_j/d_i); free-slip: only the normal part.
                    let (fl, bd) = nb.split(i);
                    let (lx, ly) =
                        laplacian_sum(s, fl, i, re, per, |j, _, _| (s.u[j] - ui, s.v[j] - vi));
                    let (bx, by) = laplacian_sum(s, bd, i, re, per, |j, dx, dy| {
                        let (ru, rv) = (s.u[j] - ui, s.v[j] - vi);
                        let (nx, ny) = (s.nx[j], s.ny[j]);
                        match p.wall {
                            WallCondition::NoSlip => {
                                let b = morris_beta(s, j, dx, dy, bmax, tiny);
                                (b * ru, b * rv)
                            }
                            WallCondition::FreeSlip => {
                                let rn = ru * nx + rv * ny;
                                (rn * nx, rn * ny)
                            }
                        }
                    });
                    let (lx, ly) = (lx + bx, ly + by);
                    ax = coef * lx;
                    ay = coef * ly;
                }
                *ou = ui + dt * (ax + g[0] - drag * ui);
                *ov = vi + dt * (ay + g[1] - drag * vi);
            });
    }

    /// Optional collision model: fluid pairs closer than the trigger distance that approach
    /// each other exchange the approaching part of their relative normal velocity.
    fn collide(&mut self, dt: f64) {
        let (dist, e) = self.params.collision.unwrap();
        let s = &self.state;
        let nb = &self.nb;
        let per = self.params.period_x;
        let d2 = dist * dist;
        self.cu
            .par_iter_mut()
            .zip(self.cv.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (du, dv))| {
                *du = 0.0;
                *dv = 0.0;
                if s.kind[i] != Kind::Fluid {
                    return;
                }
                for &j in nb.of(i) {
                    let j = j as usize;
                    let dx = wrap_dx(s.x[j] - s.x[i], per);
                    let dy = s.y[j] - s.y[i];
                    let r2 = dx * dx + dy * dy;
                    if r2 >= d2 || r2 == 0.0 {
                        continue;
                    }
                    let r = r2.sqrt();
                    let (ex, ey) = (dx / r, dy / r);
                    let vn = (s.u[i] - s.u[j]) * ex + (s.v[i] - s.v[j]) * ey;
                    if vn > 0.0 {
                        // Fluid pairs share the exchange; walls take none of it.
                        let share = if s.kind[j] == Kind::Fluid { 0.5 } else { 1.0 };
                        let imp = share * (1.0 + e) * vn;
                        *du -= imp * ex;
                        *dv -= imp * ey;
                    }
                }
            });
        let st = &mut self.state;
        for i in 0..st.len() {
            if st.kind[i] == Kind::Fluid {
                st.u[i] += self.cu[i];
                st.v[i] += self.cv[i];
                st.x[i] += dt * self.cu[i];
                st.y[i] += dt * self.cv[i];
            }
        }
    }

    /// Number density at the predicted positions, free-surface flag, Tait pressure; ghosts take
    /// their mirror's pressure extrapolated hydrostatically.
    fn density_and_pressure(&mut self) -> Result<(), BlowUp> {
        let p = &self.params;
        let nb = &self.nb;
        let per = p.period_x;
        let re = p.re_pnd;
        let s = &self.state;
        // Number density into scratch (the state is read-only while neighbours are summed).
        if self.gathers() {
            // Also keep each fluid particle's pairs within re for the gradient pass.
            self.in_range.resize(s.len());
            self.cu
                .par_chunks_mut(CHUNK)
                .zip(self.in_range.chunks.par_iter_mut())
                .enumerate()
                .for_each(|(c, (ns, rows))| {
                    rows.clear();
                    for (o, n) in ns.iter_mut().enumerate() {
                        let i = c * CHUNK + o;
                        let k = s.kind[i];
                        *n = if k == Kind::Fluid {
                            let mut sum = 0.0;
                            for_each_within(s, nb.of(i), i, re, per, |j, _, _, r2, w| {
                                sum += w;
                                if w > 0.0 {
                                    rows.push(j, w, r2);
                                }
                            });
                            sum
                        } else if k.is_wall_row() && nb.active[i] {
                            number_density(s, nb.of(i), i, re, per)
                        } else {
                            -1.0
                        };
                        rows.end_row();
                    }
                });
        } else {
            self.cu
                .par_iter_mut()
                .enumerate()
                .with_min_len(MIN_LEN)
                .for_each(|(i, n)| {
                    let k = s.kind[i];
                    *n = if k == Kind::Fluid || (k.is_wall_row() && nb.active[i]) {
                        number_density(s, nb.of(i), i, re, per)
                    } else {
                        -1.0
                    };
                });
        }
        let (ratio_max, worst) = self
            .cu
            .par_iter()
            .zip(s.kind.par_iter())
            .enumerate()
            .with_min_len(4096)
            .filter(|(_, (_, k))| **k == Kind::Fluid)
            .map(|(i, (n, _))| (*n / p.n0_pnd, i))
            .reduce(|| (0.0, usize::MAX), |a, b| if b.0 > a.0 { b } else { a });
        if ratio_max > DENSITY_RATIO_MAX {
            return Err(self.blow_up(format!(
                "the number density of fluid particle {} at ({:.4}, {:.4}) m is {ratio_max:.3} n0 \
                 (more than {DENSITY_RATIO_MAX} n0: particles are overlapping); try a smaller \
                 numerics.cfl or numerics.dt_max, or a larger numerics.c0",
                s.id[worst], s.x[worst], s.y[worst]
            )));
        }
        let st = &mut self.state;
        let cu = &self.cu;
        st.n.par_iter_mut()
            .zip(st.p.par_iter_mut())
            .zip(st.surface.par_iter_mut())
            .zip(st.kind.par_iter())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (((n, pr), surf), k))| {
                if cu[i] < 0.0 {
                    return;
                }
                *n = cu[i];
                let ratio = cu[i] / p.n0_pnd;
                if *k == Kind::Fluid {
                    *surf = ratio < p.beta;
                    *pr = if *surf { 0.0 } else { p.eos(ratio) };
                } else {
                    *surf = false;
                    *pr = p.eos(ratio).max(0.0);
                }
            });
        // Ghosts: the mirror wall row's pressure, extrapolated hydrostatically (mirrors are wall
        // rows, never ghosts, so the order of this loop does not matter).
        for &g in &nb.active_ghosts {
            let i = g as usize;
            let m = nb.slot_of_id[st.mirror[i] as usize] as usize;
            let pm = st.p[m];
            let dx = wrap_dx(st.x[i] - st.x[m], per);
            let dy = st.y[i] - st.y[m];
            let ph = pm + p.rho * (p.gravity[0] * dx + p.gravity[1] * dy);
            st.p[i] = if pm > 0.0 { ph.max(0.0) } else { 0.0 };
        }
        self.counters.pair_visits += self.nb.computing_pairs;
        Ok(())
    }

    /// Whether the density pass gathers the pairs for the gradient (same radius).
    fn gathers(&self) -> bool {
        self.gather_pairs && self.params.re_grad == self.params.re_pnd
    }

    /// Correction: u' = −Δt/ρ0 ∇p at r*; u = u* + u', r = r* + Δt u'.
    fn correct(&mut self, dt: f64) -> Result<(), BlowUp> {
        let gathered = self.gathers();
        let p = &self.params;
        let s = &self.state;
        let nb = &self.nb;
        let pairs = &self.in_range;
        let per = p.period_x;
        let re = p.re_grad;
        let coef = -2.0 / (p.n0_grad * p.rho);
        self.cu
            .par_iter_mut()
            .zip(self.cv.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (du, dv))| {
                *du = 0.0;
                *dv = 0.0;
                if s.kind[i] != Kind::Fluid {
                    return;
                }
                let (gx, gy) = if gathered {
                    let (cols, w_r2) = pairs.row(i);
                    let pref = match p.pressure_gradient {
                        PressureGradient::Repulsive => {
                            cols.iter().fold(s.p[i], |m, &j| m.min(s.p[j as usize]))
                        }
                        PressureGradient::Thesis => s.p[i],
                        PressureGradient::Symmetric => -s.p[i],
                    };
                    let (xi, yi) = (s.x[i], s.y[i]);
                    let (mut gx, mut gy) = (0.0, 0.0);
                    for (&j, &f) in cols.iter().zip(w_r2) {
                        let j = j as usize;
                        let dx = wrap_dx(s.x[j] - xi, per);
                        let dy = s.y[j] - yi;
                        let f = (s.p[j] - pref) * f;
                        gx += f * dx;
                        gy += f * dy;
                    }
                    (gx, gy)
                } else {
                    let nbrs = nb.of(i);
                    let pref = match p.pressure_gradient {
                        PressureGradient::Repulsive => min_pressure(s, nbrs, i, re, per),
                        PressureGradient::Thesis => s.p[i],
                        // (p_j + p_i) = (p_j − (−p_i)).
                        PressureGradient::Symmetric => -s.p[i],
                    };
                    gradient_sum(s, nbrs, i, re, per, |j| s.p[j], pref)
                };
                *du = dt * coef * gx;
                *dv = dt * coef * gy;
            });
        self.counters.pair_visits += if gathered {
            self.in_range.pairs()
        } else {
            self.nb.fluid_pairs
        };
        let per = self.params.period_x;
        let st = &mut self.state;
        let (bu, bv, cu, cv) = (&self.bu, &self.bv, &self.cu, &self.cv);
        let b = self.params.bounds;
        let margin = 0.5 * self.params.l0;
        let (vmax2, amax2, bad) =
            st.x.par_iter_mut()
                .zip(st.y.par_iter_mut())
                .zip(st.u.par_iter_mut().zip(st.v.par_iter_mut()))
                .zip(st.kind.par_iter())
                .enumerate()
                .with_min_len(MIN_LEN)
                .map(|(i, (((x, y), (u, v)), k))| {
                    if *k != Kind::Fluid {
                        return (0.0, 0.0, usize::MAX);
                    }
                    *u += cu[i];
                    *v += cv[i];
                    *x += dt * cu[i];
                    *y += dt * cv[i];
                    if let Some(pp) = per {
                        *x = x.rem_euclid(pp);
                    }
                    let (au, av) = ((*u - bu[i]) / dt, (*v - bv[i]) / dt);
                    let s2 = *u * *u + *v * *v;
                    // Guard: non-finite values, or a particle outside the container (through a wall).
                    let inside = *x >= b[0] - margin
                        && *x <= b[1] + margin
                        && *y >= b[2] - margin
                        && *y <= b[3] + margin;
                    let bad = if s2.is_finite() && inside {
                        usize::MAX
                    } else {
                        i
                    };
                    (s2, au * au + av * av, bad)
                })
                .reduce(
                    || (0.0, 0.0, usize::MAX),
                    |a, b| (a.0.max(b.0), a.1.max(b.1), a.2.min(b.2)),
                );
        st.v_max = vmax2.sqrt();
        st.a_max = amax2.sqrt();
        if bad != usize::MAX {
            let (x, y, u, v) = (st.x[bad], st.y[bad], st.u[bad], st.v[bad]);
            let what = if !(x.is_finite() && y.is_finite() && u.is_finite() && v.is_finite()) {
                "has a non-finite position or velocity".to_string()
            } else {
                format!(
                    "left the container [{:.3}, {:.3}] x [{:.3}, {:.3}] m (through a wall)",
                    b[0], b[1], b[2], b[3]
                )
            };
            let msg = format!(
                "fluid particle {} at ({x:.4}, {y:.4}) m moving at ({u:.3e}, {v:.3e}) m/s {what} \
                 during a step of {dt:.3e} s; try a smaller numerics.cfl, a smaller \
                 numerics.dt_max (and no numerics.dt_fixed), or a smaller numerics.spacing",
                st.id[bad]
            );
            return Err(self.blow_up(msg));
        }
        Ok(())
    }
}
