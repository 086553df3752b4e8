//! `DIR/campaign.json`: what each case of a campaign is, and how far it got.

use super::CampaignError;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// The manifest's file name inside the campaign folder.
pub const MANIFEST_FILE: &str = "campaign.json";

/// Where a case stands.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum CaseStatus {
    Pending,
    Running,
    Done,
    Failed,
}

impl CaseStatus {
    pub fn name(self) -> &'static str {
        match self {
            CaseStatus::Pending => "pending",
            CaseStatus::Running => "running",
            CaseStatus::Done => "done",
            CaseStatus::Failed => "failed",
        }
    }
}

/// One case of the manifest.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CaseEntry {
    pub name: String,
    pub config_hash: String,
    pub status: CaseStatus,
    /// Why a failed case failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diagnosis: Option<String>,
    /// The case folder, relative to the campaign folder.
    pub dir: String,
    /// The axis values of the case.
    #[serde(default)]
    pub assignment: serde_json::Map<String, serde_json::Value>,
    pub fluid_particles: usize,
    pub boundary_particles: usize,
    /// Simulated end time, s.
    pub t_end: f64,
    /// fluid × t_end / dt at rest (the dry-run estimate).
    pub estimated_particle_steps: f64,
    /// Rayon threads the case ran with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
    /// How many times the case was started.
    #[serde(default)]
    pub attempts: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<u64>,
    /// Wall time of the run that finished the case, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_s: Option<f64>,
    /// Fluid particle updates per wall-clock second.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particle_steps_per_s: Option<f64>,
    /// Front position at t_end, m along the bed from the back wall.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_front_x: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub started_unix: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub finished_unix: Option<u64>,
}

/// The machine a campaign ran on.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Machine {
    pub cores: usize,
    pub os: String,
    pub arch: String,
}

impl Machine {
    pub fn this() -> Machine {
        Machine {
            cores: super::machine_cores(),
            os: std::env::consts::OS.into(),
            arch: std::env::consts::ARCH.into(),
        }
    }
}

/// The whole manifest.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    pub campaign: String,
    pub campaign_file: String,
    pub wcmps_version: String,
    pub machine: Machine,
    /// Cases run at once and rayon threads per case, of the latest invocation.
    pub jobs: usize,
    pub threads_per_case: usize,
    pub updated_unix: u64,
    pub cases: Vec<CaseEntry>,
    /// The Slurm submission (`--backend slurm`), when there is one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slurm: Option<super::SlurmJobs>,
}

/// Seconds since the Unix epoch.
pub fn now_unix() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0)
}

impl Manifest {
    pub fn new(campaign: &str, campaign_file: &str) -> Manifest {
        Manifest {
            campaign: campaign.into(),
            campaign_file: campaign_file.into(),
            wcmps_version: env!("CARGO_PKG_VERSION").into(),
            machine: Machine::this(),
            jobs: 0,
            threads_per_case: 0,
            updated_unix: now_unix(),
            cases: Vec::new(),
            slurm: None,
        }
    }

    /// The manifest of campaign `name` (from `file`) in folder `dir`: read it when there is one,
    /// refusing a folder that holds another campaign, else start a new one. Returns its path too.
    pub fn open_for(
        dir: &Path,
        name: &str,
        file: &str,
    ) -> Result<(std::path::PathBuf, Manifest), CampaignError> {
        let path = dir.join(MANIFEST_FILE);
        let m = Manifest::load(&path)?.unwrap_or_else(|| Manifest::new(name, file));
        if m.campaign != name {
            return Err(CampaignError::OtherCampaign {
                dir: dir.to_path_buf(),
                found: m.campaign,
                wanted: name.to_string(),
            });
        }
        Ok((path, m))
    }

    /// Read a manifest; `Ok(None)` when there is none.
    pub fn load(path: &Path) -> Result<Option<Manifest>, CampaignError> {
        match std::fs::read_to_string(path) {
            Ok(t) => serde_json::from_str(&t)
                .map(Some)
                .map_err(|source| CampaignError::Manifest {
                    path: path.to_path_buf(),
                    source,
                }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(CampaignError::read(path, e)),
        }
    }

    /// Write atomically: a temporary file in the same folder, synced, then renamed over.
    pub fn save(&mut self, path: &Path) -> std::io::Result<()> {
        self.updated_unix = now_unix();
        let text = serde_json::to_string_pretty(self).expect("manifest serialises");
        let tmp = path.with_file_name(format!(
            ".{}.{}.tmp",
            path.file_name()
                .and_then(|s| s.to_str())
                .unwrap_or(MANIFEST_FILE),
            std::process::id()
        ));
        {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(text.as_bytes())?;
            f.write_all(b"\n")?;
            f.sync_all()?;
        }
        std::fs::rename(&tmp, path)
    }

    pub fn get(&self, name: &str) -> Option<&CaseEntry> {
        self.cases.iter().find(|c| c.name == name)
    }

    pub fn get_mut(&mut self, name: &str) -> Option<&mut CaseEntry> {
        self.cases.iter_mut().find(|c| c.name == name)
    }

    /// Insert or replace the entry of `e.name`.
    pub fn upsert(&mut self, e: CaseEntry) {
        match self.get_mut(&e.name) {
            Some(old) => *old = e,
            None => self.cases.push(e),
        }
    }
}
