//! `wcmps campaign DIR --check [--json]`: the hard-case checks of every case of a campaign folder
//! (or of one case folder), from its `series.csv`, its `resolved.json` and its newest checkpoint.
//!
//! A case passes when it reached `t_end` with
//! - **finite**: every number of `series.csv` and of the final state's fluid particles finite;
//! - **inside**: no fluid particle of the final state outside the container (its interior widened
//!   by l0/2, the solver's own guard) and none lost (`fluid_particles` constant);
//! - **volume**: `fluid_volume` within 2 % of its value at t = 0 on every row;
//! - **energy**: the kinetic energy on every row at most the potential energy the fluid can
//!   release (each particle of the initial state dropped to the lowest point of the container),
//!
//! or when a guard stopped it with a diagnosis (exit 3; the manifest's `blow-up: ...`). The checks
//! of a stopped case are still computed over the rows it wrote.

use super::manifest::{CaseStatus, Manifest, MANIFEST_FILE};
use super::CampaignError;
use crate::config::load_case;
use crate::io::checkpoint;
use crate::mps::Params;
use crate::run::build_simulation;
use crate::state::{Kind, State};
use std::fmt::Write as _;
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
    /// Fluid particles lost during the run (largest difference to the initial count).
    pub lost: i64,
    /// Largest |V/V(0) − 1| over the rows.
    pub volume_dev: f64,
    /// Largest kinetic energy over the rows, J/m.
    pub ke_max: f64,
    /// The potential energy the fluid can release (dropped to the container's lowest point), J/m.
    pub ke_bound: f64,
    /// Passed: done with every check met, or stopped by a guard with a diagnosis.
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
            t_end,
            t_last: f64::NAN,
            rows: 0,
            finite: false,
            outside: 0,
            lost: 0,
            volume_dev: f64::NAN,
            ke_max: f64::NAN,
            ke_bound: f64::NAN,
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
        self.ke_max <= self.ke_bound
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

/// The kinetic energy the fluid of `s0` can release, J/m (each particle dropped to the lowest
/// point of the container), and its number of fluid particles.
fn releasable_energy(p: &Params, s0: &State) -> (f64, i64) {
    let a = p.l0 * p.l0;
    // Potential energy per unit mass is −g·r; its least value in the container is at a corner.
    let b = p.bounds;
    let pot = |x: f64, y: f64| {
        let mut e = 0.0;
        if p.gravity[0] != 0.0 {
            e -= p.gravity[0] * x;
        }
        if p.gravity[1] != 0.0 {
            e -= p.gravity[1] * y;
        }
        e
    };
    let lowest = [(b[0], b[2]), (b[1], b[2]), (b[0], b[3]), (b[1], b[3])]
        .iter()
        .map(|&(x, y)| pot(x, y))
        .filter(|e| e.is_finite())
        .fold(f64::INFINITY, f64::min);
    let mut ke_bound = 0.0;
    let mut n_fluid0 = 0i64;
    for i in 0..s0.len() {
        if s0.kind[i] == Kind::Fluid {
            n_fluid0 += 1;
            if lowest.is_finite() {
                ke_bound += p.rho * a * (pot(s0.x[i], s0.y[i]) - lowest).max(0.0);
            }
        }
    }
    (ke_bound, n_fluid0)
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
    /// Fluid particles.
    fluid: i64,
}

fn final_state(dir: &Path, p: &Params) -> Option<FinalState> {
    let (_, ck) = checkpoint::latest_valid(dir)?;
    let b = p.bounds;
    let margin = 0.5 * p.l0;
    let s = &ck.state;
    let mut f = FinalState {
        outside: 0,
        finite: true,
        fluid: 0,
    };
    for i in 0..s.len() {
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
    /// `failures` and `pass` from the figures and the outcome.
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
                "fluid volume off by {:.2} % (allowed {:.0} %)",
                100.0 * self.volume_dev,
                100.0 * VOLUME_TOLERANCE
            ));
        }
        if !self.energy_ok() {
            self.failures.push(format!(
                "kinetic energy {:.4e} J/m above the {:.4e} J/m the fluid can release",
                self.ke_max, self.ke_bound
            ));
        }
        if let Outcome::Failed(d) = &self.outcome {
            self.failures.insert(0, d.clone());
        }
        self.pass = match self.outcome {
            Outcome::Done => self.failures.is_empty(),
            Outcome::Stopped(_) => true,
            Outcome::Failed(_) => false,
        };
    }
}

/// Check one case folder. `status` is what the manifest says of it (None: a lone case folder,
/// judged by whether it reached t_end).
pub fn check_case(
    name: &str,
    dir: &Path,
    status: Option<(CaseStatus, Option<&str>)>,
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
    let (ke_bound, n_fluid0) = releasable_energy(p, &sim0.state);

    let cols = read_series(&dir.join("series.csv"))?;
    let t = col(&cols, "t")?;
    let rows = t.len();
    let mut finite = cols
        .iter()
        .filter(|(h, _)| h != "front_x" || p.period_x.is_none())
        .all(|(_, v)| v.iter().all(|x| x.is_finite()));
    let vol = col(&cols, "fluid_volume")?;
    let v0 = vol.first().copied().unwrap_or(f64::NAN);
    let volume_dev = max_or_nan(vol.iter().map(|v| (v / v0 - 1.0).abs()));
    let ke_max = max_or_nan(col(&cols, "kinetic_energy")?.iter().copied());
    let nf = col(&cols, "fluid_particles")?;
    let mut lost = nf
        .iter()
        .map(|&n| n_fluid0 - n as i64)
        .max_by_key(|d| d.abs())
        .unwrap_or(0);
    let mut outside = 0;
    match final_state(dir, p) {
        Some(f) => {
            finite &= f.finite;
            outside = f.outside;
            if lost == 0 {
                lost = n_fluid0 - f.fluid;
            }
        }
        None => finite = finite && rows > 0,
    }

    let t_last = t.last().copied().unwrap_or(f64::NAN);
    let mut c = CaseCheck {
        name: name.to_string(),
        outcome: outcome_of(status, t_last, t_end),
        t_end,
        t_last,
        rows,
        finite,
        outside,
        lost,
        volume_dev,
        ke_max,
        ke_bound,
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
                check_case(&e.name, &d, Some((e.status, e.diagnosis.as_deref())))
                    .map_err(|err| err.in_case(&e.name))
            })
            .collect(),
        None if dir.join("series.csv").is_file() => {
            let name = dir
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "case".into());
            Ok(vec![check_case(&name, dir, None)?])
        }
        None => Err(CampaignError::NotAFolder {
            dir: dir.to_path_buf(),
        }),
    }
}

/// The table of checks, one line per case.
pub fn check_table(checks: &[CaseCheck]) -> String {
    let w = checks
        .iter()
        .map(|c| c.name.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<w$}  {:<8}  {:>8}  {:>8}  {:>6}  {:>14}  {:>9}  {:>21}  verdict",
        "case",
        "outcome",
        "t_end s",
        "t_last s",
        "finite",
        "outside / lost",
        "|dV/V0| %",
        "KE max / releasable",
    );
    let yes = |b: bool| if b { "yes" } else { "NO" };
    for c in checks {
        let outcome = match &c.outcome {
            Outcome::Done => "done",
            Outcome::Stopped(_) => "stopped",
            Outcome::Failed(_) => "failed",
        };
        let verdict = match (&c.outcome, c.pass) {
            (Outcome::Stopped(_), _) => "pass (stopped with a diagnosis)".to_string(),
            (_, true) => "pass".to_string(),
            (_, false) => format!("FAIL: {}", c.failures.join("; ")),
        };
        let _ = writeln!(
            s,
            "{:<w$}  {:<8}  {:>8.3}  {:>8.3}  {:>6}  {:>14}  {:>9.3}  {:>21}  {}",
            c.name,
            outcome,
            c.t_end,
            c.t_last,
            yes(c.finite),
            format!("{} / {}", c.outside, c.lost),
            100.0 * c.volume_dev,
            format!("{:.3e} ({:.1} %)", c.ke_max, 100.0 * c.ke_max / c.ke_bound),
            verdict
        );
        if let Outcome::Stopped(d) = &c.outcome {
            let _ = writeln!(s, "{:<w$}  diagnosis: {d}", "");
        }
    }
    let failed = checks.iter().filter(|c| !c.pass).count();
    let stopped = checks
        .iter()
        .filter(|c| matches!(c.outcome, Outcome::Stopped(_)))
        .count();
    let _ = writeln!(
        s,
        "{} case(s): {} passed ({} of them stopped by a guard), {} failed; volume allowed {:.0} %",
        checks.len(),
        checks.len() - failed,
        stopped,
        failed,
        100.0 * VOLUME_TOLERANCE
    );
    s
}
