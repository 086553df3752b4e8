//! `wcmps campaign DIR --check [--json]`: the hard-case checks of every case of a campaign folder
//! (or of one case folder), from its `series.csv`, its `resolved.json` and its newest checkpoint.
//!
//! Each case says what it is expected to do (the manifest's `expect`, from the campaign file's
//! `expect:` and `max_outflow:`; a lone case folder: finish, no outflow). A case expected to
//! finish passes when it reached `t_end` with
//! - **finite**: every number of `series.csv` and of the final state's fluid particles finite;
//! - **inside**: no fluid particle of the final state outside the container (its interior widened
//!   by l0/2, the solver's own guard) and none lost: fluid particles plus those that left over a
//!   wall's top (`Kind::Outflow`, `particles_out`) equal the initial count on every row;
//! - **volume**: `fluid_volume + outflow_volume` within 2 % of the fluid volume at t = 0 on every
//!   row;
//! - **outflow**: the last row's `outflow_volume` at most `max_outflow` of the initial volume;
//! - **energy**: the kinetic energy on every row at most the potential energy the fluid left in
//!   the domain can release (`energy.rs`: E_p(0) − E_p of the lowest state it can take);
//! - **drift** (only for a case with `max_drift:`, in l0): no fluid particle of the final state
//!   further than that from where it started (a fluid that must stay at rest).
//!
//! A guard's stop (exit 3; the manifest's `blow-up: ...`) of a case expected to finish is a
//! failure; a case expected to be stopped by a guard (`expect: guard_stop`) passes only when one
//! stopped it with a diagnosis. The checks of a stopped case are still computed over its rows.

mod energy;
mod table;

pub use table::check_table;

use super::manifest::{CaseStatus, Manifest, MANIFEST_FILE};
use super::{CampaignError, Expectation, ExpectedEnd};
use crate::config::load_case;
use crate::io::checkpoint;
use crate::mps::neighbours::wrap_dx;
use crate::mps::Params;
use crate::run::build_simulation;
use crate::state::{Kind, State};
use energy::releasable;
use std::path::Path;

/// Largest relative change of the fluid volume allowed.
pub const VOLUME_TOLERANCE: f64 = 0.02;

/// How a case ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Reached t_end.
    Done,
    /// A blow-up guard stopped it with this diagnosis (exit 3).
    Stopped(String),
    /// Failed otherwise (I/O, panic), or not finished.
    Failed(String),
}

/// The checks of one case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseCheck {
    /// The case.
    pub name: String,
    /// How it ended.
    pub outcome: Outcome,
    /// What it was expected to do.
    pub expect: Expectation,
    /// Simulated end time asked for, s.
    pub t_end: f64,
    /// The last row's time, s.
    pub t_last: f64,
    /// Rows of `series.csv`.
    pub rows: usize,
    /// Every series value and final fluid state value finite.
    pub finite: bool,
    /// Fluid particles of the final state outside the container.
    pub outside: usize,
    /// Fluid particles lost during the run: the largest difference of fluid plus outflow
    /// particles to the initial count.
    pub lost: i64,
    /// Fluid particles that left over a wall's top by the last row.
    pub particles_out: i64,
    /// Their volume (l0² each), m² per unit width, at the last row.
    pub outflow_volume: f64,
    /// `outflow_volume` as a fraction of the fluid volume at t = 0.
    pub outflow_fraction: f64,
    /// Largest |(V + V_out)/V(0) − 1| over the rows.
    pub volume_dev: f64,
    /// Largest kinetic energy over the rows, J/m.
    pub ke_max: f64,
    /// The potential energy the initial fluid can release, E_p(0) − E_p,min, J/m.
    pub ke_bound: f64,
    /// Largest ratio over the rows of the kinetic energy to what the fluid then in the domain can
    /// release (`ke_max / ke_bound` when nothing left).
    pub ke_ratio: f64,
    /// Largest displacement of a fluid particle from its start to the final state, in l0 (NaN
    /// without a checkpoint).
    pub drift: f64,
    /// Passed: ended as expected, and a case expected to finish met every check.
    pub pass: bool,
    /// What failed, in words (empty when it passed).
    pub failures: Vec<String>,
}

impl CaseCheck {
    /// A case with nothing to check (not run yet).
    pub fn missing(name: &str, t_end: f64, why: String) -> CaseCheck {
        CaseCheck {
            name: name.to_string(),
            outcome: Outcome::Failed(why.clone()),
            expect: Expectation::default(),
            t_end,
            t_last: f64::NAN,
            rows: 0,
            finite: false,
            outside: 0,
            lost: 0,
            particles_out: 0,
            outflow_volume: f64::NAN,
            outflow_fraction: f64::NAN,
            volume_dev: f64::NAN,
            ke_max: f64::NAN,
            ke_bound: f64::NAN,
            ke_ratio: f64::NAN,
            drift: f64::NAN,
            pass: false,
            failures: vec![why],
        }
    }
    /// Every value finite.
    pub fn finite_ok(&self) -> bool {
        self.finite
    }
    /// No fluid particle outside or lost.
    pub fn inside_ok(&self) -> bool {
        self.outside == 0 && self.lost == 0
    }
    /// The fluid volume within `VOLUME_TOLERANCE`.
    pub fn volume_ok(&self) -> bool {
        self.volume_dev <= VOLUME_TOLERANCE
    }
    /// The kinetic energy never above what the fluid can release.
    pub fn energy_ok(&self) -> bool {
        self.ke_ratio <= 1.0
    }
    /// The outflow within what the case allows.
    pub fn outflow_ok(&self) -> bool {
        self.outflow_fraction <= self.expect.max_outflow
    }
    /// The fluid within its allowed drift (always, when the case allows any).
    pub fn drift_ok(&self) -> bool {
        self.expect.max_drift.is_none_or(|m| self.drift <= m)
    }
}

/// `series.csv` as columns of numbers (a column that is not numeric, `dt_limit`, is skipped).
fn read_series(path: &Path) -> Result<Vec<(String, Vec<f64>)>, CampaignError> {
    let text = std::fs::read_to_string(path).map_err(|e| CampaignError::read(path, e))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| CampaignError::SeriesEmpty {
            path: path.to_path_buf(),
        })?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let mut cols: Vec<(String, Vec<f64>)> = header.iter().map(|h| (h.clone(), vec![])).collect();
    for (n, l) in lines.enumerate() {
        let vals: Vec<&str> = l.split(',').collect();
        if vals.len() != header.len() {
            return Err(CampaignError::SeriesRow {
                path: path.to_path_buf(),
                row: n + 1,
                values: vals.len(),
                header: header.len(),
            });
        }
        for (c, v) in cols.iter_mut().zip(vals) {
            // Rust writes NaN and inf as `NaN` and `inf`; both parse.
            c.1.push(v.trim().parse().unwrap_or(f64::NAN));
        }
    }
    cols.retain(|(h, _)| h != "dt_limit");
    Ok(cols)
}

fn col<'a>(cols: &'a [(String, Vec<f64>)], name: &str) -> Result<&'a [f64], CampaignError> {
    cols.iter()
        .find(|(h, _)| h == name)
        .map(|(_, v)| v.as_slice())
        .ok_or_else(|| CampaignError::SeriesColumn(name.to_string()))
}

/// The running maximum of `v` from 0; a NaN sets it to NaN (a later number takes over again, as
/// `f64::max` does).
fn max_or_nan(v: impl Iterator<Item = f64>) -> f64 {
    v.fold(
        0.0,
        |m: f64, d| if d.is_nan() { f64::NAN } else { m.max(d) },
    )
}

/// The final state of a case folder (its newest valid checkpoint), when there is one.
struct FinalState {
    /// Fluid particles outside the container widened by l0/2.
    outside: usize,
    /// Every fluid position, velocity and pressure finite.
    finite: bool,
    /// Fluid particles, and those that left over a wall's top.
    fluid: i64,
    out: i64,
    /// Largest displacement of a fluid particle from `start`, in l0.
    drift: f64,
}

fn final_state(dir: &Path, p: &Params, start: &State) -> Option<FinalState> {
    let (_, ck) = checkpoint::latest_valid(dir)?;
    let b = p.bounds;
    let margin = 0.5 * p.l0;
    let s = &ck.state;
    let mut f = FinalState {
        outside: 0,
        finite: true,
        fluid: 0,
        out: 0,
        drift: 0.0,
    };
    let mut slot0 = vec![usize::MAX; start.len()];
    for (i, &id) in start.id.iter().enumerate() {
        if let Some(s) = slot0.get_mut(id as usize) {
            *s = i;
        }
    }
    for i in 0..s.len() {
        if s.kind[i] == Kind::Outflow {
            f.out += 1;
        }
        if s.kind[i] != Kind::Fluid {
            continue;
        }
        f.fluid += 1;
        let (x, y) = (s.x[i], s.y[i]);
        if ![x, y, s.u[i], s.v[i], s.p[i]].iter().all(|v| v.is_finite()) {
            f.finite = false;
        }
        let inside = (p.period_x.is_some() || (x >= b[0] - margin && x <= b[1] + margin))
            && y >= b[2] - margin
            && y <= b[3] + margin;
        if !inside {
            f.outside += 1;
        }
        if let Some(&k) = slot0.get(s.id[i] as usize).filter(|&&k| k != usize::MAX) {
            let dx = wrap_dx(x - start.x[k], p.period_x);
            let dy = y - start.y[k];
            f.drift = f.drift.max((dx * dx + dy * dy).sqrt() / p.l0);
        }
    }
    Some(f)
}

/// How the case ended, from the manifest's word on it and the last row's time.
fn outcome_of(status: Option<(CaseStatus, Option<&str>)>, t_last: f64, t_end: f64) -> Outcome {
    let reached = t_last >= t_end - 1e-9 * t_end.max(1.0);
    match status {
        Some((CaseStatus::Done, _)) if reached => Outcome::Done,
        Some((CaseStatus::Failed, Some(d))) if d.starts_with("blow-up") => {
            Outcome::Stopped(d.to_string())
        }
        Some((st, d)) => Outcome::Failed(match d {
            Some(d) => format!("{}: {d}", st.name()),
            None if st == CaseStatus::Done => format!("done, but series.csv ends at t = {t_last}"),
            None => st.name().to_string(),
        }),
        None if reached => Outcome::Done,
        None => Outcome::Failed(format!("series.csv ends at t = {t_last} < t_end = {t_end}")),
    }
}

impl CaseCheck {
    /// `failures` and `pass` from the figures, the outcome and the expectation.
    fn judge(&mut self) {
        if !self.finite_ok() {
            self.failures.push("non-finite values".into());
        }
        if !self.inside_ok() {
            self.failures.push(format!(
                "{} fluid particle(s) outside the walls, {} lost",
                self.outside, self.lost
            ));
        }
        if !self.volume_ok() {
            self.failures.push(format!(
                "fluid volume (with the outflow) off by {:.2} % (allowed {:.0} %)",
                100.0 * self.volume_dev,
                100.0 * VOLUME_TOLERANCE
            ));
        }
        if !self.outflow_ok() {
            self.failures.push(format!(
                "outflow {:.3e} m^2 ({} particle(s)), {:.3} % of the initial fluid volume (allowed {:.3} %)",
                self.outflow_volume,
                self.particles_out,
                100.0 * self.outflow_fraction,
                100.0 * self.expect.max_outflow
            ));
        }
        if !self.energy_ok() {
            self.failures.push(format!(
                "kinetic energy up to {:.1} % of what the fluid in the domain can release (max {:.4e} J/m; {:.4e} J/m at t = 0)",
                100.0 * self.ke_ratio,
                self.ke_max,
                self.ke_bound
            ));
        }
        if !self.drift_ok() {
            self.failures.push(format!(
                "a fluid particle moved {:.3} l0 from its start (allowed {:.3} l0)",
                self.drift,
                self.expect.max_drift.unwrap_or(f64::INFINITY)
            ));
        }
        let end = self.expect.end;
        match &self.outcome {
            Outcome::Failed(d) => self.failures.insert(0, d.clone()),
            Outcome::Stopped(d) if end == ExpectedEnd::Finish => self.failures.insert(
                0,
                format!("expected to finish, but a guard stopped it: {d}"),
            ),
            Outcome::Done if end == ExpectedEnd::GuardStop => self.failures.insert(
                0,
                format!(
                    "expected a guard to stop it (expect: {}), but it reached t_end",
                    end.name()
                ),
            ),
            _ => {}
        }
        self.pass = match self.outcome {
            Outcome::Done => self.failures.is_empty(),
            Outcome::Stopped(_) => end == ExpectedEnd::GuardStop,
            Outcome::Failed(_) => false,
        };
    }
}

/// Check one case folder. `status` is what the manifest says of it (None: a lone case folder,
/// judged by whether it reached t_end); `expect` what it is held to.
pub fn check_case(
    name: &str,
    dir: &Path,
    status: Option<(CaseStatus, Option<&str>)>,
    expect: Expectation,
) -> Result<CaseCheck, CampaignError> {
    // The case after overrides and defaults (`case.yaml` is the case as given).
    let resolved = dir.join("resolved.json");
    let file = if resolved.is_file() {
        resolved
    } else {
        dir.join("case.yaml")
    };
    let case = load_case(&file, &[])?;
    let t_end = case.config.run.t_end;
    let sim0 = build_simulation(&case);
    let p = &sim0.params;
    let rel = releasable(p, &sim0.state);
    let n_fluid0 = rel.n0 as i64;

    let cols = read_series(&dir.join("series.csv"))?;
    let t = col(&cols, "t")?;
    let rows = t.len();
    let mut finite = cols
        .iter()
        .filter(|(h, _)| !h.starts_with("front_x") || p.period_x.is_none())
        .all(|(_, v)| v.iter().all(|x| x.is_finite()));
    // A series from before outflow was counted has no outflow columns: none left.
    let zeros = vec![0.0; rows];
    let out_n = col(&cols, "particles_out").unwrap_or(&zeros);
    let out_v = col(&cols, "outflow_volume").unwrap_or(&zeros);
    let vol = col(&cols, "fluid_volume")?;
    let v0 = vol.first().copied().unwrap_or(f64::NAN);
    let volume_dev = max_or_nan(
        vol.iter()
            .zip(out_v)
            .map(|(v, o)| ((v + o) / v0 - 1.0).abs()),
    );
    let ke = col(&cols, "kinetic_energy")?;
    let ke_max = max_or_nan(ke.iter().copied());
    let ke_ratio = max_or_nan(ke.iter().zip(out_n).map(|(&k, &o)| {
        let left = (n_fluid0 - o.max(0.0) as i64).max(0) as usize;
        let b = rel.bound(left);
        if k == 0.0 {
            0.0
        } else {
            k / b
        }
    }));
    let nf = col(&cols, "fluid_particles")?;
    let mut lost = nf
        .iter()
        .zip(out_n)
        .map(|(&n, &o)| n_fluid0 - n as i64 - o as i64)
        .max_by_key(|d| d.abs())
        .unwrap_or(0);
    let (mut outside, mut drift) = (0, f64::NAN);
    match final_state(dir, p, &sim0.state) {
        Some(f) => {
            finite &= f.finite;
            outside = f.outside;
            drift = f.drift;
            if lost == 0 {
                lost = n_fluid0 - f.fluid - f.out;
            }
        }
        None => finite = finite && rows > 0,
    }

    let t_last = t.last().copied().unwrap_or(f64::NAN);
    let outflow_volume = out_v.last().copied().unwrap_or(0.0);
    let mut c = CaseCheck {
        name: name.to_string(),
        outcome: outcome_of(status, t_last, t_end),
        expect,
        t_end,
        t_last,
        rows,
        finite,
        outside,
        lost,
        particles_out: out_n.last().copied().unwrap_or(0.0) as i64,
        outflow_volume,
        outflow_fraction: outflow_volume / v0,
        volume_dev,
        ke_max,
        ke_bound: rel.bound(rel.n0),
        ke_ratio,
        drift,
        pass: false,
        failures: vec![],
    };
    c.judge();
    Ok(c)
}

/// Check every case of a campaign folder (by its manifest), or one case folder.
pub fn check_dir(dir: &Path) -> Result<Vec<CaseCheck>, CampaignError> {
    match Manifest::load(&dir.join(MANIFEST_FILE))? {
        Some(m) => m
            .cases
            .iter()
            .map(|e| {
                let d = dir.join(&e.dir);
                if !d.join("series.csv").is_file() {
                    return Ok(CaseCheck::missing(
                        &e.name,
                        e.t_end,
                        format!("{}: no series.csv yet", e.status.name()),
                    ));
                }
                check_case(
                    &e.name,
                    &d,
                    Some((e.status, e.diagnosis.as_deref())),
                    e.expect,
                )
                .map_err(|err| err.in_case(&e.name))
            })
            .collect(),
        None if dir.join("series.csv").is_file() => {
            let name = dir
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "case".into());
            Ok(vec![check_case(&name, dir, None, Expectation::default())?])
        }
        None => Err(CampaignError::NotAFolder {
            dir: dir.to_path_buf(),
        }),
    }
}
