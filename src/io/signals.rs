//! SIGTERM and SIGINT: a flag the run loop polls after each step; it then writes a checkpoint and
//! stops with `RunError::Interrupted` (exit code 75, `EX_TEMPFAIL`, so a scheduler can requeue).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// Install the handlers (once per process) and return the flag they set.
pub fn install() -> Arc<AtomicBool> {
    FLAG.get_or_init(|| {
        let f = Arc::new(AtomicBool::new(false));
        for sig in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT] {
            // A second signal while the checkpoint is being written ends the process at once.
            let _ = signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(&f));
            if let Err(e) = signal_hook::flag::register(sig, Arc::clone(&f)) {
                eprintln!("warning: cannot handle signal {sig}: {e}");
            }
        }
        f
    })
    .clone()
}

/// True once SIGTERM or SIGINT has arrived.
pub fn requested(flag: &AtomicBool) -> bool {
    flag.load(Ordering::Relaxed)
}
