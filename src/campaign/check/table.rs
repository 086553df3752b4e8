//! The table of `wcmps campaign DIR --check`, one line per case.

use super::{CaseCheck, Outcome, VOLUME_TOLERANCE};
use crate::campaign::ExpectedEnd;
use std::fmt::Write as _;

/// The verdict column of a case.
fn verdict(c: &CaseCheck) -> String {
    match (&c.outcome, c.pass) {
        (Outcome::Stopped(_), true) => "pass (stopped by a guard, as expected)".to_string(),
        (_, true) => "pass".to_string(),
        (_, false) => format!("FAIL: {}", c.failures.join("; ")),
    }
}

/// The table of checks, one line per case (and the diagnosis of a stopped one), then the totals.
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
        "{:<w$}  {:<10}  {:<8}  {:>8}  {:>8}  {:>6}  {:>14}  {:>9}  {:>24}  {:>21}  {:>20}  verdict",
        "case",
        "expect",
        "outcome",
        "t_end s",
        "t_last s",
        "finite",
        "outside / lost",
        "|dV/V0| %",
        "outflow m^2 (%, allowed)",
        "KE max / releasable",
        "drift l0 (allowed)",
    );
    let yes = |b: bool| if b { "yes" } else { "NO" };
    for c in checks {
        let outcome = match &c.outcome {
            Outcome::Done => "done",
            Outcome::Stopped(_) => "stopped",
            Outcome::Failed(_) => "failed",
        };
        let _ = writeln!(
            s,
            "{:<w$}  {:<10}  {:<8}  {:>8.3}  {:>8.3}  {:>6}  {:>14}  {:>9.3}  {:>24}  {:>21}  {:>20}  {}",
            c.name,
            c.expect.end.name(),
            outcome,
            c.t_end,
            c.t_last,
            yes(c.finite),
            format!("{} / {}", c.outside, c.lost),
            100.0 * c.volume_dev,
            format!(
                "{:.2e} ({:.2}, {:.2})",
                c.outflow_volume,
                100.0 * c.outflow_fraction,
                100.0 * c.expect.max_outflow
            ),
            format!("{:.3e} ({:.1} %)", c.ke_max, 100.0 * c.ke_ratio),
            match c.expect.max_drift {
                Some(m) => format!("{:.4} ({m})", c.drift),
                None => format!("{:.4} (-)", c.drift),
            },
            verdict(c)
        );
        if let Outcome::Stopped(d) = &c.outcome {
            let _ = writeln!(s, "{:<w$}  diagnosis: {d}", "");
        }
    }
    let failed = checks.iter().filter(|c| !c.pass).count();
    let stopped = checks
        .iter()
        .filter(|c| c.pass && c.expect.end == ExpectedEnd::GuardStop)
        .count();
    let _ = writeln!(
        s,
        "{} case(s): {} passed ({} of them stopped by a guard, as expected), {} failed; volume \
         allowed {:.0} %, kinetic energy at most the potential energy the fluid can release \
         (E_p(0) - E_p of its lowest state)",
        checks.len(),
        checks.len() - failed,
        stopped,
        failed,
        100.0 * VOLUME_TOLERANCE
    );
    s
}
