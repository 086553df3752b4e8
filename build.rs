//! Records the commit the crate is built from, for `wcmps --version` and the outputs
//! (`wcmps::build::BUILD`): `WCMPS_COMMIT` (12 hex digits of `git rev-parse HEAD`, or `unknown`)
//! and `WCMPS_TREE` (`clean`, `dirty`, or `unknown` without git or a `.git`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// `git ARGS` in the crate's folder, its trimmed stdout when it succeeds.
fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        // `git status` would otherwise refresh the index, which is one of the triggers.
        .env("GIT_OPTIONAL_LOCKS", "0")
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Rerun when HEAD moves (a commit, a checkout), the index changes (an add) or a source changes
/// (the tree's cleanness). In a worktree `.git` is a file, so the paths come from git itself.
fn rerun_triggers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for p in ["src", "build.rs", "Cargo.toml", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={p}");
    }
    let path_of = |what: &str| git(&["rev-parse", "--git-path", what]).map(|p| root.join(p));
    let mut files: Vec<PathBuf> = ["HEAD", "index", "packed-refs"]
        .iter()
        .filter_map(|w| path_of(w))
        .collect();
    if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
        files.extend(path_of(&r));
    }
    for f in files.iter().filter(|f| f.exists()) {
        println!("cargo:rerun-if-changed={}", f.display());
    }
}

fn main() {
    rerun_triggers();
    let commit = git(&["rev-parse", "--short=12", "HEAD"]).filter(|c| !c.is_empty());
    let tree = match (&commit, git(&["status", "--porcelain"])) {
        (Some(_), Some(s)) if s.is_empty() => "clean",
        (Some(_), Some(_)) => "dirty",
        _ => "unknown",
    };
    let commit = commit.unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=WCMPS_COMMIT={commit}");
    println!("cargo:rustc-env=WCMPS_TREE={tree}");
}
