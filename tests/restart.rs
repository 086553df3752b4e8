//! Restart: a run killed (SIGKILL) after its first checkpoint and resumed ends exactly where the
//! uninterrupted run does (the lifting gate moving at the kill included); a corrupt checkpoint is
//! skipped for the previous one; a folder of a different case is refused, and a checkpoint of
//! another wcmps version unless --resume-other-version is given; SIGTERM checkpoints and exits
//! with 75.

mod common;
use common::MEMORY;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};
use wcmps::io::checkpoint::{self, Checkpoint};

const CASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/water-dam-break.yaml");
const SETS: [&str; 5] = [
    "numerics.spacing=0.0146",
    "run.t_end=0.3",
    "output.checkpoint_every=0.02",
    "output.snapshot_every=0.1",
    "output.interval=0.005",
];

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wcmps-restart-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The syrup case with implicit viscosity (the CG warm start and its iteration count must
/// survive a restart too).
const SYRUP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/thesis-dam-break.yaml");
const SYRUP_SETS: [&str; 6] = [
    "numerics.spacing=0.02",
    "numerics.viscosity=implicit",
    "run.t_end=1.0",
    "output.checkpoint_every=0.05",
    "output.snapshot_every=0.5",
    "output.interval=0.01",
];

fn cmd_of(case: &str, sets: &[&str], out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_wcmps"));
    c.arg("run").arg(case).arg("--out").arg(out).arg("-q");
    for s in sets.iter().chain(extra) {
        c.arg("--set").arg(s);
    }
    c
}

fn cmd(out: &Path, extra: &[&str]) -> Command {
    cmd_of(CASE, &SETS, out, extra)
}

fn run(out: &Path, extra: &[&str]) -> Output {
    cmd(out, extra).output().expect("runs")
}

/// The series rows without the wall-clock column.
fn rows(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let wall = header.iter().position(|&c| c == "wall_s").unwrap();
    lines
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(i, _)| *i != wall)
                .map(|(_, c)| c)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect()
}

fn newest(dir: &Path) -> Checkpoint {
    checkpoint::latest_valid(dir).expect("a valid checkpoint").1
}

/// Everything of a checkpoint but the wall-clock seconds, as bytes (bit-for-bit comparison).
fn bits(mut c: Checkpoint) -> Vec<u8> {
    c.wall_s = 0.0;
    c.encode()
}

fn h5_series(dir: &Path, col: &str) -> Vec<f64> {
    let f = hdf5::File::open(dir.join("case.h5")).unwrap();
    f.dataset(&format!("series/{col}"))
        .unwrap()
        .read_raw::<f64>()
        .unwrap()
}

fn wait_for_checkpoint(dir: &Path, child: &mut std::process::Child) {
    let t0 = Instant::now();
    while checkpoint::list(dir).is_empty() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before its first checkpoint"
        );
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no checkpoint after 60 s"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Run `case` uninterrupted, and again killed (SIGKILL) after its first checkpoint and resumed:
/// the final checkpoints, the series and case.h5 agree bit for bit. Returns both folders and the
/// checkpoint the killed run resumed from.
fn kill_and_resume(tag: &str, case: &str, sets: &[&str]) -> (PathBuf, PathBuf, Checkpoint) {
    let a = tmp(&format!("{tag}-uninterrupted"));
    let o = cmd_of(case, sets, &a, &[]).output().expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let b = tmp(&format!("{tag}-killed"));
    let mut child = cmd_of(case, sets, &b, &[])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for_checkpoint(&b, &mut child);
    std::thread::sleep(Duration::from_millis(60));
    child.kill().unwrap(); // SIGKILL
    let st = child.wait().unwrap();
    assert!(
        st.code().is_none(),
        "the run was not killed (it ended first: {st})"
    );
    let at_kill = newest(&b);
    let t_end = at_kill.state.t;
    let o = cmd_of(case, sets, &b, &[]).output().expect("runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("resuming from"), "{err}");

    let (ca, cb) = (newest(&a), newest(&b));
    assert!(t_end < ca.state.t, "killed after the end");
    assert_eq!(ca.state.step, cb.state.step);
    assert_eq!(ca.cg_iterations, cb.cg_iterations);
    assert!(bits(ca) == bits(cb), "final states differ");
    assert_eq!(rows(&a), rows(&b));
    // case.h5 was cut back to the checkpoint too: same rows, bit for bit.
    for col in ["t", "kinetic_energy", "front_x"] {
        let (ha, hb) = (h5_series(&a, col), h5_series(&b, col));
        assert_eq!(ha.len(), rows(&a).len(), "{col}");
        assert!(
            ha.iter().zip(&hb).all(|(x, y)| x.to_bits() == y.to_bits()) && ha.len() == hb.len(),
            "{col}"
        );
    }
    (a, b, at_kill)
}

#[test]
fn killed_and_resumed_run_is_bit_for_bit_identical() {
    let (a, b, _) = kill_and_resume("water", CASE, &SETS);
    let pvd = std::fs::read_to_string(b.join("snapshots.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 4, "{pvd}");
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn killed_and_resumed_run_with_outflow_is_bit_for_bit_identical() {
    // Checkpoints from t = 0.5 s, after water began to go over the end wall (about 0.4 s): the
    // particles already out must stay out, counted, after the restart.
    // To 4 s: to 1 s the whole run takes about 0.13 s on a fast CPU and could end before the kill.
    let mut sets = common::OVERTOP.to_vec();
    sets.extend(["output.checkpoint_every=0.5", "run.t_end=4.0"]);
    let (a, b, _) = kill_and_resume("outflow", SYRUP, &sets);
    let out = newest(&b)
        .state
        .kind
        .iter()
        .filter(|&&k| k == wcmps::state::Kind::Outflow)
        .count();
    assert!(out > 0, "no particle went over the wall");
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// The `extrapolated` boundary treatment: the continuity density is part of the state, so a
/// resumed run carries on from it bit for bit.
#[test]
fn killed_and_resumed_extrapolated_run_is_bit_for_bit_identical() {
    let mut sets = SETS.to_vec();
    sets.push("numerics.boundary=extrapolated");
    let (a, b, _) = kill_and_resume("extrapolated", CASE, &sets);
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// A 3D run (the water column across 4 spacings), and again under `extrapolated` (its continuity
/// density): the checkpoint carries z, w, nz and z_ref.
#[test]
fn killed_and_resumed_3d_run_is_bit_for_bit_identical() {
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/water-dam-break-3d.yaml");
    for (tag, extra) in [
        ("3d", None),
        ("3d-extrapolated", Some("numerics.boundary=extrapolated")),
    ] {
        let sets: Vec<&str> = SETS.iter().copied().chain(extra).collect();
        let (a, b, _) = kill_and_resume(tag, case, &sets);
        assert!(newest(&b).state.three_d(), "{tag}: not a 3D checkpoint");
        let _ = std::fs::remove_dir_all(&a);
        let _ = std::fs::remove_dir_all(&b);
    }
}

#[test]
fn killed_and_resumed_implicit_run_is_bit_for_bit_identical() {
    let (a, b, _) = kill_and_resume("implicit", SYRUP, &SYRUP_SETS);
    assert!(newest(&b).cg_iterations > 0, "no CG iterations recorded");
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// The semi-implicit pressure: the PPE's warm start (the last pressure), the growth cap's
/// reference step (`dt_free`) and the iteration counts survive a restart; with a pressure memory
/// too (its p^k is the state's pressure after each step).
#[test]
fn killed_and_resumed_semi_implicit_run_is_bit_for_bit_identical() {
    let sets = [
        "numerics.spacing=0.02",
        "numerics.pressure=semi_implicit",
        "run.t_end=1.5",
        "output.checkpoint_every=0.05",
        "output.snapshot_every=0.5",
        "output.interval=0.01",
    ];
    let mut memory = sets.to_vec();
    memory.extend_from_slice(&MEMORY[1..]);
    for (name, sets) in [("semi-implicit", &sets[..]), ("memory", &memory[..])] {
        let (a, b, _) = kill_and_resume(name, SYRUP, sets);
        let last = newest(&b);
        assert!(last.ppe_iterations > 0, "no PPE iterations recorded");
        assert_eq!(last.ppe_iterations, newest(&a).ppe_iterations);
        let _ = std::fs::remove_dir_all(&a);
        let _ = std::fs::remove_dir_all(&b);
    }
}

/// The syrup case with the lifting gate (0.375 m/s, lifted in 0.8 s), killed while the gate is
/// still moving: the checkpoint it resumes from holds a gate in motion, and the end agrees bit
/// for bit.
#[test]
fn killed_while_the_gate_lifts_and_resumed_is_bit_for_bit_identical() {
    let sets = [
        "numerics.spacing=0.02",
        "scene.gate.method=lift",
        "run.t_end=1.0",
        "output.checkpoint_every=0.05",
        "output.snapshot_every=0.5",
        "output.interval=0.01",
    ];
    let (a, b, at_kill) = kill_and_resume("gate", SYRUP, &sets);
    let s = &at_kill.state;
    let gate: Vec<f64> = (0..s.len())
        .filter(|&i| s.kind[i].is_gate())
        .map(|i| s.v[i])
        .collect();
    println!(
        "killed run resumed from t = {} s: gate active {}, {} gate particles, v = {:?}",
        s.t,
        s.gate_active,
        gate.len(),
        gate.first()
    );
    assert!(
        s.gate_active && !gate.is_empty(),
        "the gate is gone at the kill"
    );
    assert!(s.t < 0.8, "the gate had finished lifting (t = {} s)", s.t);
    assert!(
        gate.iter().all(|&v| v > 0.0),
        "the gate was not moving at the kill"
    );
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// A checkpoint written by another wcmps version is refused (exit 2, the message names the flag);
/// with --resume-other-version the run resumes from it, says so, and ends where the run does.
#[test]
fn checkpoint_of_another_version_needs_the_flag() {
    let d = tmp("version");
    let o = run(&d, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let reference = newest(&d);
    let list = checkpoint::list(&d);
    // The older checkpoint rewritten as if by another version; the newest removed.
    let mut old = Checkpoint::read(&list[1].1).unwrap();
    assert_eq!(old.wcmps_version, checkpoint::WCMPS_VERSION);
    old.wcmps_version = "0.0.1-other".into();
    assert_eq!(old.write(&d).unwrap(), list[1].1);
    std::fs::remove_file(&list[0].1).unwrap();

    let o = run(&d, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    println!("{err}");
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("written by wcmps 0.0.1-other") && err.contains("--resume-other-version"),
        "{err}"
    );
    assert_eq!(
        Checkpoint::read(&list[1].1).unwrap(),
        old,
        "the refusal touched it"
    );

    let o = cmd(&d, &[]).arg("--resume-other-version").output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    println!("{err}");
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("resuming from")
            && err.contains(
                "--resume-other-version: the checkpoint was written by wcmps 0.0.1-other"
            ),
        "{err}"
    );
    assert!(
        bits(newest(&d)) == bits(reference),
        "the resumed end differs"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn corrupt_checkpoint_is_skipped_and_other_cases_refused() {
    let d = tmp("corrupt");
    let o = run(&d, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let list = checkpoint::list(&d);
    assert_eq!(list.len(), 2, "the two newest are kept");
    let reference = newest(&d);
    let before = rows(&d);

    // Flip one byte in the middle of the newest checkpoint.
    let mut bytes = std::fs::read(&list[0].1).unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 0x40;
    std::fs::write(&list[0].1, &bytes).unwrap();
    let o = run(&d, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("skipping checkpoint") && err.contains("checksum"),
        "{err}"
    );
    assert!(
        err.contains(&format!("resuming from {}", list[1].1.display())),
        "{err}"
    );
    assert!(
        bits(newest(&d)) == bits(reference),
        "resumed from the previous checkpoint, the end differs"
    );
    assert_eq!(rows(&d), before);

    // A different case in the same folder is refused, with exit code 2.
    let o = run(&d, &["numerics.cfl=0.15"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("different case"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn sigterm_writes_a_checkpoint_and_exits_75() {
    let d = tmp("sigterm");
    let mut child = cmd(&d, &[]).stderr(Stdio::piped()).spawn().unwrap();
    wait_for_checkpoint(&d, &mut child);
    let pid = child.id().to_string();
    let k = Command::new("kill").args(["-TERM", &pid]).status().unwrap();
    assert!(k.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(75), "{err}");
    assert!(err.contains("stopped by a signal"), "{err}");
    let c = newest(&d);
    assert!(c.state.t < 0.3);
    let o = run(&d, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!((newest(&d).state.t - 0.3).abs() < 1e-9);
    let _ = std::fs::remove_dir_all(&d);
}
