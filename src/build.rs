//! What this wcmps was built from, so that a result can be traced to its code: the package
//! version, the commit and whether the tree had changes (`build.rs` asks git; `unknown` without
//! it). [`BUILD`] is what `wcmps --version` prints and what `case.h5` (attribute `wcmps_build`),
//! `campaign.json` (field `wcmps_build`) and checkpoints (their version field) record.

/// The package version (`Cargo.toml`), which decides whether a checkpoint resumes as is.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The commit built from: 12 hex digits, or `unknown`.
pub const COMMIT: &str = env!("WCMPS_COMMIT");

/// `clean` or `dirty` (changes not committed), or `unknown`.
pub const TREE: &str = env!("WCMPS_TREE");

/// `VERSION (commit COMMIT, TREE)`, e.g. `0.1.0 (commit 25cb443abcde, clean)`.
pub const BUILD: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("WCMPS_COMMIT"),
    ", ",
    env!("WCMPS_TREE"),
    ")"
);

/// The package version of a build string (its first word); a bare version is its own.
pub fn version_of(build: &str) -> &str {
    build.split_whitespace().next().unwrap_or("")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_build_string_starts_with_the_version_and_names_the_commit() {
        assert_eq!(version_of(BUILD), VERSION);
        assert_eq!(version_of("0.1.0"), "0.1.0");
        assert!(BUILD.contains(&format!("commit {COMMIT}, {TREE})")));
        assert!(COMMIT == "unknown" || COMMIT.len() == 12, "{COMMIT}");
        assert!(["clean", "dirty", "unknown"].contains(&TREE), "{TREE}");
    }
}
