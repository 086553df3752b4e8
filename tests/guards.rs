//! Blow-up guards: a run forced to a far too large time step stops within a step or two with a
//! diagnosis (which particle, where, when, what to try), exit code 3, and keeps its last good
//! checkpoint.

use std::process::Command;

#[test]
fn too_large_fixed_time_step_stops_with_a_diagnosis() {
    let dir = std::env::temp_dir().join(format!("wcmps-guard-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/water-dam-break.yaml");
    // A healthy stretch with checkpoints, then a step 50 times the acoustic limit.
    let ok = Command::new(env!("CARGO_BIN_EXE_wcmps"))
        .args(["run", case, "--out"])
        .arg(&dir)
        .args([
            "-q",
            "--set",
            "run.t_end=0.02",
            "--set",
            "output.checkpoint_every=0.01",
        ])
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let checkpoints = |d: &std::path::Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains("checkpoint") || n.ends_with(".ckpt"))
            .collect();
        v.sort();
        v
    };
    let before = checkpoints(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_wcmps"))
        .args(["run", case, "--out"])
        .arg(dir.join("blowup"))
        .args([
            "-q",
            "--set",
            "run.t_end=0.2",
            "--set",
            "numerics.dt_fixed=2e-3",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    println!("{err}");
    assert_eq!(
        out.status.code(),
        Some(3),
        "expected the blow-up exit code 3: {err}"
    );
    assert!(err.contains("blow-up at t ="), "{err}");
    assert!(err.contains("particle"), "names the particle: {err}");
    assert!(err.contains("try a smaller"), "says what to try: {err}");
    // Stopped within a few steps of going wrong (the step number is in the message).
    let step: u64 = err
        .split("(step ")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .and_then(|s| s.parse().ok())
        .expect("step number in the message");
    assert!(step < 50, "stopped only at step {step}");
    // The earlier run's checkpoints are untouched.
    assert_eq!(before, checkpoints(&dir));
    let _ = std::fs::remove_dir_all(&dir);
}
