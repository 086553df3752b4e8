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
    /// Not started, or stopped and resumable.
    Pending,
    /// Running now.
    Running,
    /// Reached `t_end`.
    Done,
    /// Stopped by an error (see the diagnosis).
    Failed,
}

impl CaseStatus {
    /// The status as the manifest and the tables write it.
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
    /// The case's name.
    pub name: String,
    /// `config::config_hash` of its resolved configuration.
    pub config_hash: String,
    /// Where it stands.
    pub status: CaseStatus,
    /// Why a failed case failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diagnosis: Option<String>,
    /// The case folder, relative to the campaign folder.
    pub dir: String,
    /// The axis values of the case.
    #[serde(default)]
    pub assignment: serde_json::Map<String, serde_json::Value>,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Wall and ghost particles.
    pub boundary_particles: usize,
    /// Simulated end time, s.
    pub t_end: f64,
    /// What `--check` expects of it (default: finish, no outflow), from the campaign file of the
    /// latest invocation.
    #[serde(default)]
    pub expect: super::Expectation,
    /// fluid × t_end / dt at rest (the dry-run estimate).
    pub estimated_particle_steps: f64,
    /// Rayon threads the case ran with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
    /// How many times the case was started.
    #[serde(default)]
    pub attempts: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// Steps of the run that finished the case.
    pub steps: Option<u64>,
    /// Wall time of the run that finished the case, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_s: Option<f64>,
    /// Fluid particle updates per wall-clock second.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particle_steps_per_s: Option<f64>,
    /// Mean time step of that run, s (t_end / steps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_dt: Option<f64>,
    /// Implicit-viscosity conjugate-gradient iterations per step (0 with explicit viscosity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cg_iterations_per_step: Option<f64>,
    /// Pressure-Poisson conjugate-gradient iterations per step (0 with the weakly-compressible
    /// pressure).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ppe_iterations_per_step: Option<f64>,
    /// Front position at t_end, m along the bed from the back wall.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_front_x: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// When it was last started, s since the Unix epoch.
    pub started_unix: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// When it last ended, s since the Unix epoch.
    pub finished_unix: Option<u64>,
}

/// The machine a campaign ran on.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Machine {
    /// Its cores.
    pub cores: usize,
    /// Its operating system (`std::env::consts::OS`).
    pub os: String,
    /// Its architecture (`std::env::consts::ARCH`).
    pub arch: String,
}

impl Machine {
    /// This machine.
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
    /// The campaign's name.
    pub campaign: String,
    /// The campaign file, as given.
    pub campaign_file: String,
    /// The wcmps version that last wrote it.
    pub wcmps_version: String,
    /// The build of the wcmps that last wrote it (`crate::build::BUILD`: version, commit, clean
    /// or dirty); empty in a manifest from before it was recorded.
    #[serde(default)]
    pub wcmps_build: String,
    /// The machine of the latest invocation.
    pub machine: Machine,
    /// Cases run at once, in the latest invocation.
    pub jobs: usize,
    /// Rayon threads per case, in the latest invocation.
    pub threads_per_case: usize,
    /// When it was last written, s since the Unix epoch.
    pub updated_unix: u64,
    /// Its cases.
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
    /// An empty manifest of campaign `campaign` (from `campaign_file`), on this machine.
    pub fn new(campaign: &str, campaign_file: &str) -> Manifest {
        Manifest {
            campaign: campaign.into(),
            campaign_file: campaign_file.into(),
            wcmps_version: env!("CARGO_PKG_VERSION").into(),
            wcmps_build: crate::build::BUILD.into(),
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

    /// The entry of case `name`.
    pub fn get(&self, name: &str) -> Option<&CaseEntry> {
        self.cases.iter().find(|c| c.name == name)
    }

    /// The entry of case `name`, to change it.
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
