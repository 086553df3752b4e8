//! Reading a campaign file and expanding it into named, validated cases, in stages: the YAML as
//! written (`file`), the base cases and where keys are written (`base`), a `matrix:` (`matrix`)
//! or a `cases:` list (`cases`), each case resolved (`base`), and the whole checked here.

use super::base::Source;
use super::cases::expand_cases;
use super::expect::Expectation;
use super::file::{from_yaml, CampaignFile};
use super::matrix::expand_matrix;
use crate::config::{find_key_in, ConfigError, LoadedCase};
use serde_json::Value;
use std::path::Path;

/// One axis of the matrix.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Dotted key path, e.g. `scene.slope_deg`.
    pub key: String,
    /// Short label used in case names, e.g. `slope`.
    pub label: String,
    /// Its values, in the order written (numbers, strings or booleans).
    pub values: Vec<Value>,
}

/// One expanded case.
#[derive(Debug, Clone)]
pub struct CampaignCase {
    /// Stable, readable name, e.g. `slope-12_gate-lift_dx-0.010`; also its folder name.
    pub name: String,
    /// The axis values of this case, in axis order.
    pub assignment: Vec<(String, Value)>,
    /// Every override applied to the base, in order (`key=value`, as `--set` takes them).
    pub sets: Vec<String>,
    /// The resolved, validated case (its `name` is the case name; `text` its resolved YAML).
    pub case: LoadedCase,
    /// `config::config_hash` of the resolved case.
    pub hash: String,
    /// What `--check` expects of it (a `cases:` list's `expect:` and `max_outflow:`; default:
    /// finish, no outflow).
    pub expect: Expectation,
}

/// An expanded campaign.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// Its name (the file's `name:`, else the file stem).
    pub name: String,
    /// The campaign file, as given.
    pub file: String,
    /// Its `description:`, if any.
    pub description: Option<String>,
    /// The base case file, or `inline`.
    pub base: String,
    /// The matrix axes (none for a `cases:` list).
    pub axes: Vec<Axis>,
    /// The cases, in expansion order.
    pub cases: Vec<CampaignCase>,
    /// True when any case flags `scene.reconstructed_geometry`.
    pub reconstructed_geometry: bool,
}

impl Campaign {
    /// Width of the case-name column in the tables (at least 4).
    pub fn name_width(&self) -> usize {
        self.cases
            .iter()
            .map(|k| k.name.len())
            .max()
            .unwrap_or(4)
            .max(4)
    }
}

/// Read and expand a campaign file.
pub fn load_campaign(path: &Path) -> Result<Campaign, ConfigError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        ConfigError::new(
            &file,
            "",
            None,
            format!("cannot read the campaign file: {e}"),
        )
        .with_source(e)
    })?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "campaign".into());
    parse_campaign(&text, &file, dir, &stem)
}

/// The cases left are some, with distinct names.
fn check_cases(src: &Source, cases: &[CampaignCase]) -> Result<(), ConfigError> {
    if cases.is_empty() {
        return Err(src.err("exclude", "exclude", "the excludes leave no cases".into()));
    }
    for (i, c) in cases.iter().enumerate() {
        if cases[..i].iter().any(|d| d.name == c.name) {
            return Err(src.err(
                "matrix",
                "matrix",
                format!(
                    "two cases have the same name `{}`; make the axis values or labels distinct",
                    c.name
                ),
            ));
        }
    }
    Ok(())
}

/// Parse and expand the text of a campaign file. `dir` is where a `base` path is relative to;
/// `stem` is the default campaign name.
pub fn parse_campaign(
    text: &str,
    file: &str,
    dir: &Path,
    stem: &str,
) -> Result<Campaign, ConfigError> {
    let cf: CampaignFile = from_yaml(text, file)?;
    let src = Source {
        text,
        file,
        dir,
        name: cf.name.clone().unwrap_or_else(|| stem.to_string()),
    };
    let base = src.load_base(&cf.base, find_key_in(text, "base", "base"))?;
    let (axes, cases) = match &cf.cases {
        Some(items) => (Vec::new(), expand_cases(&src, &cf, items, &base)?),
        None => expand_matrix(&src, &cf, &base)?,
    };
    check_cases(&src, &cases)?;
    let reconstructed_geometry = cases
        .iter()
        .any(|c| c.case.config.scene.reconstructed_geometry);
    Ok(Campaign {
        name: src.name,
        file: file.to_string(),
        description: cf.description,
        base: base.label,
        axes,
        cases,
        reconstructed_geometry,
    })
}
