//! The WC-MPS time step (physics.md §1.6): explicit viscous prediction, number density at the
//! predicted positions, Tait pressure, pressure-gradient correction. Every loop is a gather (each
//! particle sums its own neighbours in a fixed order), so results do not depend on threads.

pub use super::blow_up::BlowUp;
mod time_step;

use super::collision::{collide, Close};
pub use super::counters::{Counters, Timings};
use super::neighbours::{wrap_dx, Neighbours};
use super::pairs::InRange;
use super::parallel::MIN_LEN;
use super::params::Params;
use super::pressure::semi_implicit::{self, PpeScratch};
pub use super::pressure::DENSITY_RATIO_MAX;
use super::pressure::{self, extrapolated, weakly_compressible};
use super::schemes::Boundary;
use super::separation::separate;
use super::side_wall::SideWallDrag;
use super::viscous::explicit;
use super::viscous::implicit::{self, ImplicitScratch, SolveStats};
use crate::state::{Kind, State};
use rayon::prelude::*;

/// The diagnosis of an implicit viscosity solve that stopped short of its tolerance.
fn cg_not_converged(p: &Params, stats: SolveStats, dt: f64) -> String {
    format!(
        "the implicit viscosity's conjugate gradient stopped at its cap of {} iterations with a \
         relative residual of {:.3e}, above numerics.implicit_tolerance = {:.1e} (dt = {dt:.3e} s); \
         try a larger numerics.implicit_max_iterations, a smaller time step (numerics.dt_max or \
         numerics.cfl), a looser numerics.implicit_tolerance, or numerics.viscosity=explicit",
        p.implicit_max_iterations, stats.relative_residual, p.implicit_tolerance
    )
}

/// A time step below this fraction of the smallest limit at rest means it has collapsed.
pub const DT_COLLAPSE_FRACTION: f64 = 1e-4;

/// A simulation: parameters, state and the neighbour cache.
pub struct Simulation {
    /// The resolved parameters (constant during a run).
    pub params: Params,
    /// The particles and the clock.
    pub state: State,
    /// The neighbour cache.
    pub nb: Neighbours,
    /// Work counters, cumulative since the start of this process.
    pub counters: Counters,
    /// Time each phase (see `Timings`).
    pub profile: bool,
    /// Wall-clock seconds per phase, summed over the steps (when `profile` is on).
    pub timings: Timings,
    implicit: ImplicitScratch,
    ppe: PpeScratch,
    /// The `extrapolated` boundary treatment's buffers.
    ext: extrapolated::Scratch,
    /// Side-wall drag of each particle, per step (nothing without a canal width).
    side_wall: SideWallDrag,
    /// The pairs within re at the predicted positions (re_grad = re_pnd), for the gradient pass.
    in_range: InRange,
    /// The collision model's pruned candidate lists.
    close: Close,
    /// The pruned lists of the smallest-distance pass.
    apart: Close,
    /// Gather `in_range` in the density pass (off: the gradient sums the neighbour list; the
    /// results are the same bit for bit, which a test checks).
    pub gather_pairs: bool,
    // Scratch buffers, reused every step.
    bu: Vec<f64>,
    bv: Vec<f64>,
    cu: Vec<f64>,
    cv: Vec<f64>,
    // Their z components (3D; empty in 2D).
    bw: Vec<f64>,
    cw: Vec<f64>,
}

impl Simulation {
    /// Start from a state (fresh or restored from a checkpoint). The neighbour cache is rebuilt
    /// from the state's reference positions, exactly as it was when they were recorded.
    pub fn new(params: Params, mut state: State) -> Simulation {
        let mut nb = Neighbours::default();
        let (x, y, ids) = (state.x.clone(), state.y.clone(), state.id.clone());
        let z = state.z.clone();
        state.x.copy_from_slice(&state.x_ref);
        state.y.copy_from_slice(&state.y_ref);
        state.z.copy_from_slice(&state.z_ref);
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
            if !z.is_empty() {
                state.z[i] = z[o];
            }
        }
        let n = state.len();
        let n3 = if state.three_d() { n } else { 0 };
        let mut sim = Simulation {
            params,
            state,
            nb,
            counters: Counters::default(),
            profile: false,
            timings: Timings::default(),
            implicit: ImplicitScratch::default(),
            ppe: PpeScratch::default(),
            ext: extrapolated::Scratch::default(),
            side_wall: SideWallDrag::default(),
            in_range: InRange::default(),
            close: Close::default(),
            apart: Close::default(),
            gather_pairs: true,
            bu: vec![0.0; n],
            bv: vec![0.0; n],
            cu: vec![0.0; n],
            cv: vec![0.0; n],
            bw: vec![0.0; n3],
            cw: vec![0.0; n3],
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
            for b in [&mut self.bu, &mut self.bv, &mut self.bw] {
                if b.is_empty() {
                    continue;
                }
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
                if s.three_d() {
                    let dz = s.z[i] - s.z_ref[i];
                    dx * dx + dy * dy + dz * dz
                } else {
                    dx * dx + dy * dy
                }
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
        // Land exactly on output times; the limit reported stays the physical one.
        let (dt_free, lim) = self.limited_dt();
        let dt = self.landing(dt_free, t_stop);
        let floor = DT_COLLAPSE_FRACTION * self.params.dt_at_rest();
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
        self.predict(dt)?;
        lap(&mut self.timings.viscous_prediction);
        self.ensure_neighbours();
        lap(&mut self.timings.neighbours);
        if let Some(c) = self.params.collision {
            let per = self.params.period_x;
            collide(
                &mut self.state,
                &self.nb,
                &mut self.close,
                per,
                c,
                self.params.skin,
                dt,
                (&mut self.cu, &mut self.cv, &mut self.cw),
            );
        }
        lap(&mut self.timings.density_pressure);
        self.density_and_pressure(dt)?;
        if self.params.semi_implicit() {
            lap(&mut self.timings.pressure_solve);
        } else {
            lap(&mut self.timings.density_pressure);
        }
        self.correct(dt)?;
        lap(&mut self.timings.pressure_correction);
        if self.params.semi_implicit() && self.params.implicit && self.params.nu > 0.0 {
            self.viscous_after(dt)?;
            lap(&mut self.timings.viscous_prediction);
        }
        if self.params.min_distance > 0.0 {
            self.ensure_neighbours();
            let p = &self.params;
            self.counters.separated += separate(
                &mut self.state,
                &self.nb,
                &mut self.apart,
                p.period_x,
                p.min_distance,
                p.skin,
                (&mut self.cu, &mut self.cv, &mut self.cw),
            ) as u64;
            lap(&mut self.timings.pressure_correction);
        }
        let s = &mut self.state;
        s.t += dt;
        s.step += 1;
        s.dt = dt;
        s.dt_free = dt_free;
        s.dt_limit = lim;
        self.counters.fluid_steps += self.nb.fluid_count;
        self.update_gate();
        lap(&mut self.timings.other);
        Ok(())
    }

    fn blow_up(&self, message: String) -> BlowUp {
        BlowUp::at(&self.state, message)
    }

    /// Prediction: u* = u + Δt (ν∇²u + g + f), explicit or implicit in the viscous term;
    /// r* = r + Δt u*. Gate rows move with the gate. An implicit solve that stops at its
    /// iteration cap short of the tolerance stops the run (nothing is moved).
    fn predict(&mut self, dt: f64) -> Result<(), BlowUp> {
        let p = &self.params;
        let s = &self.state;
        let nb = &self.nb;
        let g = [
            p.gravity[0] + p.body_force[0],
            p.gravity[1] + p.body_force[1],
        ];
        let viscous = p.nu > 0.0;
        let drag = self.side_wall.update(p, s);
        if p.semi_implicit() {
            // Gravity and body forces, and θ of the last pressure's gradient with a pressure
            // memory (`Ppe::memory`): the viscous solve follows the pressure step
            // (`viscous_after`).
            let th = p.ppe.memory;
            let three = s.three_d();
            if th > 0.0 {
                self.counters.pair_visits += weakly_compressible::velocity_correction(
                    p,
                    s,
                    &s.p,
                    nb,
                    None,
                    th * dt,
                    (&mut self.cu, &mut self.cv, &mut self.cw),
                );
            }
            // Across the channel (3D) only the memory's share of the last pressure's gradient
            // acts before the pressure step: w* = w, plus its correction with a memory.
            self.bw.copy_from_slice(&s.w);
            if three && th > 0.0 {
                let (kind, cw) = (&s.kind, &self.cw);
                for (i, bw) in self.bw.iter_mut().enumerate() {
                    if kind[i] == Kind::Fluid {
                        *bw += cw[i];
                    }
                }
            }
            let (u, v) = (&s.u, &s.v);
            let (cu, cv) = (&self.cu, &self.cv);
            self.bu
                .par_iter_mut()
                .zip(self.bv.par_iter_mut())
                .enumerate()
                .with_min_len(MIN_LEN)
                .for_each(|(i, (bu, bv))| {
                    (*bu, *bv) = if s.kind[i] == Kind::Fluid && th > 0.0 {
                        (u[i] + dt * g[0] + cu[i], v[i] + dt * g[1] + cv[i])
                    } else if s.kind[i] == Kind::Fluid {
                        (u[i] + dt * g[0], v[i] + dt * g[1])
                    } else {
                        (u[i], v[i])
                    };
                });
        } else if p.implicit && viscous {
            let out = (&mut self.bu[..], &mut self.bv[..], &mut self.bw[..]);
            let stats = self.implicit.solve(s, nb, p, dt, g, drag, out);
            self.counters.cg_iterations += stats.iterations as u64;
            self.counters.last_cg = stats;
            if !stats.converged {
                return Err(self.blow_up(cg_not_converged(p, stats, dt)));
            }
            implicit::keep_change(&mut self.state, &self.bu, &self.bv, &self.bw);
        } else {
            let out = (&mut self.bu[..], &mut self.bv[..]);
            explicit::prediction(p, s, nb, dt, g, drag, out, &mut self.bw);
        }
        let p = &self.params;
        let per = p.period_x;
        let t = self.state.t;
        // u <- u*, keep u^k in the scratch buffers.
        let s = &mut self.state;
        std::mem::swap(&mut s.u, &mut self.bu);
        std::mem::swap(&mut s.v, &mut self.bv);
        std::mem::swap(&mut s.w, &mut self.bw);
        if s.three_d() {
            s.z.par_iter_mut()
                .zip(s.w.par_iter())
                .zip(s.kind.par_iter())
                .with_min_len(MIN_LEN)
                .for_each(|((z, w), k)| {
                    if *k == Kind::Fluid {
                        *z += dt * w;
                    }
                });
        }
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
        let sweeps = viscous && !p.semi_implicit();
        self.counters.pair_visits += if sweeps { self.nb.fluid_pairs } else { 0 };
        Ok(())
    }

    /// The semi-implicit scheme's viscous step, after the pressure correction: u^{k+1} solves
    /// (I − Δt ν L) u^{k+1} = u' (the corrected velocity) and the positions follow the change.
    /// Viscosity acts on the pressure-balanced velocity, so a fluid at rest stays at rest under
    /// its hydrostatic pressure; before the pressure step it would take g Δt and, near no-slip
    /// walls, hand the pressure less than the weight (the splitting error of a viscous
    /// prediction: the syrup tank's bed pressure came out 18 % low).
    fn viscous_after(&mut self, dt: f64) -> Result<(), BlowUp> {
        self.ensure_neighbours();
        let p = &self.params;
        let s = &self.state;
        let drag = self.side_wall.update(p, s);
        let out = (&mut self.cu[..], &mut self.cv[..], &mut self.cw[..]);
        let stats = self
            .implicit
            .solve(s, &self.nb, p, dt, [0.0, 0.0], drag, out);
        self.counters.cg_iterations += stats.iterations as u64;
        self.counters.last_cg = stats;
        self.counters.pair_visits += self.nb.fluid_pairs;
        if !stats.converged {
            return Err(self.blow_up(cg_not_converged(p, stats, dt)));
        }
        // The viscous change of velocity goes through the same correction as the pressure's
        // (positions follow it, the guards and the outflow over a wall apply to it too), and is
        // the next solve's warm start (zero where the solve left the velocity alone).
        let (u, v) = (&self.state.u, &self.state.v);
        self.cu
            .par_iter_mut()
            .zip(self.cv.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (cu, cv))| {
                *cu -= u[i];
                *cv -= v[i];
            });
        if self.state.three_d() {
            let w = &self.state.w;
            self.cw
                .par_iter_mut()
                .enumerate()
                .with_min_len(MIN_LEN)
                .for_each(|(i, cw)| *cw -= w[i]);
            self.state.viscous_dw.copy_from_slice(&self.cw);
        }
        self.state.viscous_du.copy_from_slice(&self.cu);
        self.state.viscous_dv.copy_from_slice(&self.cv);
        let (uk, du) = (
            [&self.bu[..], &self.bv[..], &self.bw[..]],
            [&self.cu[..], &self.cv[..], &self.cw[..]],
        );
        if pressure::apply_correction(&self.params, &mut self.state, dt, uk, du)? > 0 {
            self.rebuild();
        }
        Ok(())
    }

    /// Whether the density pass gathers the pairs for the gradient (same radius).
    fn gathers(&self) -> bool {
        self.gather_pairs && self.params.re_grad == self.params.re_pnd
    }

    /// Number density and pressure at the predicted positions, by the case's pressure scheme.
    fn density_and_pressure(&mut self, dt: f64) -> Result<(), BlowUp> {
        let pairs = self.gathers().then_some(&mut self.in_range);
        let (p, nb) = (&self.params, &self.nb);
        let st = &mut self.state;
        if p.semi_implicit() {
            let stats = semi_implicit::density_and_pressure(
                p,
                st,
                nb,
                &mut self.cu,
                pairs,
                &mut self.ppe,
                dt,
            )?;
            self.counters.ppe_iterations += stats.iterations as u64;
            self.counters.last_ppe = stats;
        } else if p.boundary == Boundary::Extrapolated {
            extrapolated::pressure(p, st, nb, &mut self.cu, pairs, &mut self.ext)?;
        } else {
            weakly_compressible::density_and_pressure(p, st, nb, &mut self.cu, pairs)?;
        }
        self.counters.pair_visits += self.nb.computing_pairs;
        Ok(())
    }

    /// Correction: u' = −Δt/ρ0 ∇p at r*; u = u* + u', r = r* + Δt u'.
    /// Velocity correction; fluid that went over a wall leaves (and the lists are rebuilt).
    fn correct(&mut self, dt: f64) -> Result<(), BlowUp> {
        let pairs = self.gathers().then_some(&self.in_range);
        let (p, s, nb) = (&self.params, &self.state, &self.nb);
        let (cu, cv, cw) = (&mut self.cu, &mut self.cv, &mut self.cw);
        self.counters.pair_visits += if p.boundary == Boundary::Extrapolated {
            // The gradient, then the density from the corrected velocity: the same pairs twice.
            let ext = &mut self.ext;
            let visits = extrapolated::velocity_correction(p, s, nb, pairs, dt, cu, cv, cw, ext);
            extrapolated::continuity(p, &mut self.state, nb, pairs, dt, cu, cv, cw, ext);
            2 * visits
        } else {
            let pr = self.ppe.correction_pressure(p, s);
            weakly_compressible::velocity_correction(p, s, pr, nb, pairs, dt, (cu, cv, cw))
        };
        let (uk, du) = (
            [&self.bu[..], &self.bv[..], &self.bw[..]],
            [&self.cu[..], &self.cv[..], &self.cw[..]],
        );
        let out = pressure::apply_correction(&self.params, &mut self.state, dt, uk, du)?;
        if out > 0 {
            self.rebuild();
        }
        Ok(())
    }
}
