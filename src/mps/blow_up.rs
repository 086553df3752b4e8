//! Why a run stopped: the error every pass of the step returns when the flow blows up.

use crate::state::State;
use std::fmt;

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct BlowUp {
    /// Simulated time at the start of the failed step, s.
    pub t: f64,
    /// Steps done before the failed one.
    pub step: u64,
    /// What went wrong and what to try.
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

impl BlowUp {
    /// A blow-up of the step that starts from `s`.
    pub fn at(s: &State, message: String) -> BlowUp {
        BlowUp {
            t: s.t,
            step: s.step,
            message,
        }
    }
}
