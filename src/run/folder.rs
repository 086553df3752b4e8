//! The result-folder policy: resume from the newest valid checkpoint of the same case, refuse a
//! folder that holds other results, or move them aside (`--fresh`).

use super::error::OutputError;
use crate::io::checkpoint::{self, Checkpoint};
use std::fs;
use std::path::{Path, PathBuf};

/// The checkpoint to resume from (`None`: start at t = 0 in a prepared folder); one written by
/// another wcmps version only with `other_version`.
pub(super) fn resume_or_prepare(
    dir: &Path,
    config_hash: &str,
    fresh: bool,
    other_version: bool,
) -> Result<Option<(PathBuf, Checkpoint)>, OutputError> {
    let resume = if fresh {
        None
    } else {
        checkpoint::find_resume(dir, config_hash, other_version)?
    };
    if resume.is_none() {
        prepare_dir(dir, fresh)?;
    }
    Ok(resume)
}

/// Move everything but earlier `previous-N/` folders into a new `previous-N/`.
fn move_aside(dir: &Path) -> Result<PathBuf, OutputError> {
    let mut k = 1;
    let aside = loop {
        let c = dir.join(format!("previous-{k}"));
        if !c.exists() {
            break c;
        }
        k += 1;
    };
    let err = |path: &Path| {
        let path = path.to_path_buf();
        move |source| OutputError::Aside { path, source }
    };
    fs::create_dir_all(&aside).map_err(err(&aside))?;
    for entry in fs::read_dir(dir).map_err(err(dir))? {
        let entry = entry.map_err(err(dir))?;
        let name = entry.file_name();
        if name.to_string_lossy().starts_with("previous-") {
            continue;
        }
        fs::rename(entry.path(), aside.join(&name)).map_err(|source| OutputError::Move {
            path: entry.path(),
            source,
        })?;
    }
    Ok(aside)
}

/// Make `dir` ready for a fresh run: refuse (or with `fresh` move aside) earlier results, create
/// it with `profiles/`, and check it is writable (leaving nothing behind when it is not).
fn prepare_dir(dir: &Path, fresh: bool) -> Result<(), OutputError> {
    // A case's results, or a campaign's folder.
    let held = ["series.csv", "campaign.json"]
        .into_iter()
        .find(|f| dir.join(f).exists());
    if let Some(held) = held {
        if !fresh {
            return Err(OutputError::HoldsResults {
                dir: dir.to_path_buf(),
                held,
            });
        }
        let aside = move_aside(dir)?;
        eprintln!("moved the previous results to {}", aside.display());
    }
    if dir.exists() && !dir.is_dir() {
        return Err(OutputError::NotAFolder {
            dir: dir.to_path_buf(),
        });
    }
    let existed = dir.exists();
    let had_profiles = dir.join("profiles").exists();
    fs::create_dir_all(dir.join("profiles")).map_err(|source| OutputError::Create {
        dir: dir.to_path_buf(),
        source,
    })?;
    let probe = dir.join(".write-test");
    fs::write(&probe, b"").map_err(|source| {
        // Leave nothing behind: remove what was just created.
        if !had_profiles {
            let _ = fs::remove_dir(dir.join("profiles"));
        }
        if !existed {
            let _ = fs::remove_dir(dir);
        }
        OutputError::NotWritable {
            dir: dir.to_path_buf(),
            source,
        }
    })?;
    let _ = fs::remove_file(probe);
    Ok(())
}
