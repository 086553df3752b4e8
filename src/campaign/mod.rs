//! Campaigns: one base case, a matrix of axes, expanded into named cases and run in parallel.
//!
//! A campaign file (`campaigns/*.yaml`) holds:
//! - `name` (optional; default the file stem) and `description` (optional);
//! - `base`: a case file path (relative to the campaign file) or an inline case mapping;
//! - `set` (optional): overrides applied to every case, `key.path: value`;
//! - `matrix`: axes, each `key.path: [values]`, in the order they appear;
//! - `with` (optional): settings that go with one value of an axis,
//!   `axis.key: { value: { other.key: value, ... } }`, e.g. a slope brings its fill depth;
//! - `exclude` (optional): partial assignments `{axis.key: value, ...}` whose cases are dropped;
//! - `labels` (optional): the short label of an axis in case names (default: derived from the key);
//! - or, instead of `matrix` (and without `with`, `exclude`, `labels`), `cases`: named cases, each
//!   `name: { base: (optional, its own), set: { key.path: value, ... } }`, the campaign's `set` then
//!   its own applied to its base; the name is its folder (campaigns/hard.yaml). A case of the
//!   list may also say what `--check` expects of it: `expect: finish` (default) or `guard_stop`,
//!   and `max_outflow:` (fraction of the initial fluid volume that may leave over a wall's top,
//!   0 to 1, default 0).
//!
//! Every value goes through the same path as `wcmps run --set` (`config::apply_set` on the
//! configuration's JSON tree, then `config::parse_case` validation), so errors read the same.
//! A case's name joins `label-value` per axis with `_`, e.g. `slope-12_gate-lift_dx-0.010`.

#![warn(missing_docs)]

mod base;
mod cases;
pub mod check;
mod error;
mod expand;
mod expect;
mod file;
mod manifest;
mod matrix;
mod names;
mod progress;
mod runner;
mod schedule;
pub mod slurm;
pub mod status;
mod submit;

pub use error::CampaignError;
pub use expand::{load_campaign, parse_campaign, Axis, Campaign, CampaignCase};
pub use expect::{Expectation, ExpectedEnd};
pub use manifest::{CaseEntry, CaseStatus, Machine, Manifest, MANIFEST_FILE};
pub use names::{format_value, label_for_key};
pub use runner::{run_campaign, summary_table, CampaignOptions, CampaignOutcome};
pub use schedule::{
    case_seconds, choose_split, estimate, makespan, Estimate, Split, ASSUMED_PARTICLE_STEPS_PER_S,
    IMPLICIT_STEP_COST, MIN_FLUID_PER_THREAD, SEMI_IMPLICIT_STEP_COST, THREAD_EFFICIENCY,
};
pub use submit::{write_slurm, SlurmJobs, SlurmOptions, SlurmReport};

use std::fmt::Write as _;
use std::path::Path;

/// Number of cores of this machine.
pub fn machine_cores() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Human-readable seconds: `42 s`, `12.5 min`, `3.2 h`.
pub fn fmt_duration(s: f64) -> String {
    if !s.is_finite() {
        "?".into()
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// The `--dry-run` listing: cases, particle counts, cost estimate, and the status in `out`'s
/// manifest when one is given and exists.
pub fn dry_run(
    c: &Campaign,
    out: Option<&Path>,
    jobs: Option<usize>,
    threads_per_case: Option<usize>,
) -> String {
    let cores = machine_cores();
    let est: Vec<Estimate> = c.cases.iter().map(|k| estimate(&k.case)).collect();
    let manifest = out.and_then(|o| Manifest::load(&o.join(MANIFEST_FILE)).ok().flatten());
    let fluid: Vec<usize> = est.iter().map(|e| e.fluid).collect();
    let split = choose_split(cores, &fluid, jobs, threads_per_case);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "campaign `{}` ({}): {} cases, base {}",
        c.name,
        c.file,
        c.cases.len(),
        c.base
    );
    if let Some(d) = &c.description {
        let _ = writeln!(s, "  {}", d.trim());
    }
    for a in &c.axes {
        let vals: Vec<String> = a.values.iter().map(format_value).collect();
        let _ = writeln!(
            s,
            "  axis {} (label `{}`): {}",
            a.key,
            a.label,
            vals.join(", ")
        );
    }
    if c.reconstructed_geometry {
        let _ = writeln!(
            s,
            "  RECONSTRUCTED GEOMETRY (study.md): scene values are a reconstruction, not the published tables"
        );
    }
    let w = c.name_width();
    let _ = writeln!(
        s,
        "{:<w$}  {:<16}  {:>7}  {:>8}  {:>20}  {:>9}  {:>14}  {:>9}{}",
        "case",
        "config hash",
        "fluid",
        "boundary",
        "dt at rest (limit)",
        "steps",
        "particle-steps",
        "est. wall",
        if manifest.is_some() { "  status" } else { "" }
    );
    let mut total = 0.0;
    let mut secs = Vec::new();
    for (k, e) in c.cases.iter().zip(&est) {
        total += e.particle_steps;
        let t = case_seconds(e.work, split.threads_per_case);
        secs.push(t);
        let status = manifest.as_ref().map(|m| match m.get(&k.name) {
            Some(en) if en.config_hash == k.hash => format!("  {}", en.status.name()),
            Some(_) => "  changed (hash differs)".to_string(),
            None => "  new".to_string(),
        });
        let _ = writeln!(
            s,
            "{:<w$}  {:<16}  {:>7}  {:>8}  {:>20}  {:>9.3e}  {:>14.3e}  {:>9}{}",
            k.name,
            k.hash,
            e.fluid,
            e.boundary,
            format!("{:.3e} s ({})", e.dt, e.dt_limit),
            e.steps,
            e.particle_steps,
            fmt_duration(t),
            status.unwrap_or_default()
        );
    }
    let wall = makespan(&secs, split.jobs);
    let _ = writeln!(
        s,
        "total {:.3e} particle-steps (fluid particles x t_end / dt at rest; dt shrinks when the \
         acoustic limit grows with the speed, so this is a lower bound)",
        total
    );
    let _ = writeln!(
        s,
        "split on {cores} cores: {} jobs x {} threads per case ({})",
        split.jobs, split.threads_per_case, split.why
    );
    let _ = writeln!(
        s,
        "estimated wall time {} (assumed throughput {:.1e} particle-steps/s per case on one thread with \
         explicit viscosity, {:.1}x the cost per step with implicit viscosity, {:.1}x with the \
         semi-implicit pressure, two cases side by side on this project's 2-core machine; each extra thread in a case \
         assumed to add {:.0} %; longest cases first)",
        fmt_duration(wall),
        ASSUMED_PARTICLE_STEPS_PER_S,
        IMPLICIT_STEP_COST,
        SEMI_IMPLICIT_STEP_COST,
        THREAD_EFFICIENCY * 100.0
    );
    s
}
