//! What a case of a campaign is expected to do, for `wcmps campaign DIR --check`: the per-case
//! keys `expect:` and `max_outflow:` of a `cases:` list (campaigns/hard.yaml), kept in the
//! manifest. Not part of the case's configuration (they do not change its config hash: changing
//! an expectation does not run the case again).

use crate::config::ConfigError;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// How a case is expected to end.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExpectedEnd {
    /// Reach t_end with every check met (the default): a guard's stop is a failure.
    #[default]
    Finish,
    /// Be stopped by a blow-up guard with a diagnosis (exit 3): finishing is a failure.
    GuardStop,
}

impl ExpectedEnd {
    /// The value as written in a campaign file.
    pub fn name(self) -> &'static str {
        match self {
            ExpectedEnd::Finish => "finish",
            ExpectedEnd::GuardStop => "guard_stop",
        }
    }
}

/// What the checker holds a case to.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Expectation {
    /// How it must end (`expect:`; default `finish`).
    #[serde(default)]
    pub end: ExpectedEnd,
    /// Largest outflow allowed (fluid that left over a wall's top), as a fraction of the initial
    /// fluid volume (`max_outflow:`, 0 to 1; default 0: none).
    #[serde(default)]
    pub max_outflow: f64,
    /// Largest displacement of any fluid particle from its start to the final state, in l0
    /// (`max_drift:`; default none: a flow moves). For a fluid that must stay at rest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_drift: Option<f64>,
}

/// An error of a case's `key:` at `at`.
fn err(file: &str, at: Option<(u64, u64)>, case: &str, key: &str, msg: String) -> ConfigError {
    ConfigError::new(file, key, at, format!("case `{case}`: {key}: {msg}"))
}

/// The expectation of case `case` from its `expect:`, `max_outflow:` and `max_drift:` values as
/// written;
/// `locate` finds a key of its entry in `file`.
pub(crate) fn parse_expectation(
    file: &str,
    case: &str,
    expect: Option<&Value>,
    max_outflow: Option<&Value>,
    max_drift: Option<&Value>,
    locate: &dyn Fn(&str) -> Option<(u64, u64)>,
) -> Result<Expectation, ConfigError> {
    let mut e = Expectation::default();
    if let Some(v) = expect {
        e.end = match v.as_str() {
            Some("finish") => ExpectedEnd::Finish,
            Some("guard_stop") => ExpectedEnd::GuardStop,
            _ => {
                return Err(err(
                    file,
                    locate("expect"),
                    case,
                    "expect",
                    format!("expected `finish` or `guard_stop`, got {v}"),
                ))
            }
        };
    }
    if let Some(v) = max_outflow {
        e.max_outflow = match v.as_f64() {
            Some(f) if (0.0..=1.0).contains(&f) => f,
            _ => {
                return Err(err(
                    file,
                    locate("max_outflow"),
                    case,
                    "max_outflow",
                    format!("expected a fraction of the initial fluid volume in [0, 1], got {v}"),
                ))
            }
        };
    }
    if let Some(v) = max_drift {
        e.max_drift = match v.as_f64() {
            Some(f) if f.is_finite() && f >= 0.0 => Some(f),
            _ => {
                return Err(err(
                    file,
                    locate("max_drift"),
                    case,
                    "max_drift",
                    format!("expected a displacement in l0, at least 0, got {v}"),
                ))
            }
        };
    }
    Ok(e)
}
