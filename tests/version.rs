//! A result can be traced to its code (issue 34): `wcmps --version` prints the version, the commit
//! and whether the tree was dirty, and the same string is in `campaign.json`, each case's
//! `case.h5` and its checkpoints.

use hdf5::types::VarLenUnicode;
use std::path::{Path, PathBuf};
use std::process::Command;
use wcmps::build::{BUILD, COMMIT, VERSION};
use wcmps::io::checkpoint::{self, Checkpoint};

const BIN: &str = env!("CARGO_BIN_EXE_wcmps");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `git rev-parse --short=12 HEAD` in the crate, when git and the repository are there.
fn head() -> Option<String> {
    let o = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(root())
        .output()
        .ok()?;
    o.status
        .success()
        .then(|| String::from_utf8_lossy(&o.stdout).trim().to_string())
}

#[test]
fn version_prints_the_version_and_the_commit() {
    let o = Command::new(BIN).arg("--version").output().unwrap();
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(out.trim_end(), format!("wcmps {BUILD}"));
    assert!(
        out.starts_with(&format!("wcmps {VERSION} (commit ")),
        "{out}"
    );
    assert!(
        out.contains(", clean)") || out.contains(", dirty)") || out.contains(", unknown)"),
        "{out}"
    );
    // Built from this checkout, so the commit is HEAD's (unless HEAD moved after the build, as
    // in a test run over a commit made meanwhile: then the build is stale, not wrong).
    if let Some(h) = head() {
        assert_eq!(COMMIT.len(), 12, "{out}");
        assert!(out.contains(&format!("(commit {COMMIT}, ")), "{out}");
        if h != COMMIT {
            eprintln!("note: built from {COMMIT}, HEAD is now {h}");
        }
    }
}

fn attr(file: &Path, name: &str) -> String {
    let f = hdf5::File::open(file).unwrap();
    let v: VarLenUnicode = f.attr(name).unwrap().read_scalar().unwrap();
    v.as_str().to_string()
}

#[test]
fn campaign_json_case_h5_and_checkpoints_carry_the_build() {
    let d = std::env::temp_dir().join(format!("wcmps-version-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("tiny.yaml");
    let text = format!(
        "name: tiny\nbase: {}\nset:\n  run.t_end: 0.05\n  output.interval: 0.05\n  \
         output.profile_times: [0.05]\nmatrix:\n  numerics.spacing: [0.04]\n",
        root().join("cases/thesis-dam-break.yaml").display()
    );
    std::fs::write(&file, text).unwrap();
    let out = d.join("runs");
    let o = Command::new(BIN)
        .args(["campaign", file.to_str().unwrap(), "--out"])
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("campaign.json")).unwrap()).unwrap();
    assert_eq!(json["wcmps_build"], BUILD, "campaign.json");
    assert_eq!(json["wcmps_version"], VERSION, "campaign.json");

    let name = json["cases"][0]["name"].as_str().unwrap().to_string();
    let case = out.join(&name);
    assert_eq!(attr(&case.join("case.h5"), "wcmps_build"), BUILD);
    assert_eq!(attr(&case.join("case.h5"), "wcmps_version"), VERSION);
    let list = checkpoint::list(&case);
    assert!(!list.is_empty(), "no checkpoint in {}", case.display());
    for (_, path) in list {
        assert_eq!(Checkpoint::read(&path).unwrap().wcmps_version, BUILD);
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A checkpoint from before the commit was recorded holds the bare version: it is of this
/// version, and resumes without --resume-other-version.
#[test]
fn a_bare_version_is_this_version() {
    assert!(checkpoint::same_version(VERSION));
    assert!(checkpoint::same_version(BUILD));
    assert!(!checkpoint::same_version("0.0.1-other"));
}

/// A run folder whose checkpoint was written before the commit was recorded (version field
/// `0.1.0` alone) resumes from it without --resume-other-version.
#[test]
fn a_checkpoint_with_the_bare_version_resumes() {
    let d = std::env::temp_dir().join(format!("wcmps-version-bare-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let run = || {
        Command::new(BIN)
            .arg("run")
            .arg(root().join("cases/water-dam-break.yaml"))
            .arg("--out")
            .arg(&d)
            .args(["-q", "--set", "run.t_end=0.02", "--set"])
            .arg("output.checkpoint_every=0.01")
            .output()
            .unwrap()
    };
    let o = run();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let list = checkpoint::list(&d);
    assert!(list.len() >= 2, "{list:?}");
    let mut old = Checkpoint::read(&list[1].1).unwrap();
    old.wcmps_version = VERSION.into();
    old.write(&d).unwrap();
    std::fs::remove_file(&list[0].1).unwrap();
    let o = run();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("resuming from"), "{err}");
    assert!(
        err.contains(&format!(
            "note: the checkpoint was written by wcmps {VERSION}, this is wcmps {BUILD}"
        )),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
