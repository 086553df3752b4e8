//! Case files: one YAML file describes one case (fluid, scene, numerics, run length, output).
//!
//! Every field documents its unit ([`schema`]). Unknown keys are refused. Values can be
//! overridden from the command line with `--set key.path=value` ([`overrides`]); the override is
//! parsed as a YAML scalar or flow value. Validation errors name the file, the key, its line and
//! column and the allowed range ([`ConfigError`]).

#![warn(missing_docs)]

mod auto;
mod error;
mod hash;
pub mod keys;
mod locate;
pub mod overrides;
pub mod schema;
mod validate;

use std::path::Path;

pub use error::{yaml_error, ConfigError, ErrorSource};
pub use hash::{config_hash, fnv1a};
pub use locate::{
    find_entry_after, find_key_from, find_key_in, key_at, locate_key, locate_value, section_line,
};
pub use overrides::apply_set;
use overrides::set_for;
pub use schema::{
    Boundary, CaseConfig, ChannelFlow, Fluid, Gate, GateMethod, Numerics, OutputConfig, Ppe,
    PressureGradient, PressureScheme, RunConfig, SceneConfig, SceneKind, ViscousScheme,
    WallCondition,
};
pub use validate::{allowed, estimated_particles, Invalid, MAX_PARTICLES};

/// A case file loaded from disk with its overrides applied and validated.
#[derive(Debug, Clone)]
pub struct LoadedCase {
    /// The validated case, overrides applied.
    pub config: CaseConfig,
    /// The file's text, as read.
    pub text: String,
    /// The path it came from.
    pub path: String,
}

/// Parse the text of a case file, apply `--set` overrides, and validate.
pub fn parse_case(text: &str, file: &str, sets: &[String]) -> Result<CaseConfig, ConfigError> {
    // Parse typed first so that unknown keys and wrong types carry their line and column.
    let typed: CaseConfig = serde_saphyr::from_str(text).map_err(|e| yaml_error(text, file, e))?;
    let in_file =
        |e: Invalid| ConfigError::new(file, &e.key, locate_value(text, &e.key), e.message);
    let mut config = typed;
    if !sets.is_empty() {
        // The overrides go through the JSON tree; a value that does not survive it (a NaN or
        // an infinity in the file) is reported against the file.
        let tree = serde_json::to_value(&config).ok();
        let mut tree = match tree {
            Some(t) if serde_json::from_value::<CaseConfig>(t.clone()).is_ok() => t,
            _ => {
                validate::validate(&config).map_err(in_file)?;
                return Err(ConfigError::new(
                    file,
                    "",
                    None,
                    "a value of the file cannot be combined with --set".into(),
                ));
            }
        };
        // One override at a time: the first that does not fit a case is the one reported.
        for s in sets {
            apply_set(&mut tree, s).map_err(|mut e| {
                e.message = format!("in `--set {s}`: {}", e.message);
                e
            })?;
            let key = s.split('=').next().unwrap_or("").trim();
            config = serde_json::from_value::<CaseConfig>(tree.clone()).map_err(|e| {
                let mut message = format!("in `--set {s}`: {e}");
                if let Some(r) = validate::allowed(key) {
                    message.push_str(&format!("; allowed {r}"));
                }
                ConfigError::new("--set", key, None, message).with_source(e)
            })?;
        }
    }
    validate::validate(&config).map_err(|e| match set_for(sets, &e.key) {
        Some(_) => ConfigError::new("--set", &e.key, None, e.message),
        None => in_file(e),
    })?;
    // The resolved case names its viscous scheme (the serialised form, and so the hash, of a
    // weakly-compressible case is the one it had before the scheme could follow the pressure).
    auto::resolve(&mut config);
    config.numerics.viscosity = Some(config.numerics.viscosity());
    config.numerics.pressure_gradient = Some(config.numerics.pressure_gradient());
    config.numerics.skin = Some(config.numerics.skin());
    // The scheme's default is named when it is on (a weakly-compressible case keeps the form and
    // hash it had before); a value the case names, 0 included, is kept.
    let d = config.numerics.pressure.default_min_distance();
    config.numerics.min_distance = config
        .numerics
        .min_distance
        .or(Some(d).filter(|&d| d > 0.0));
    Ok(config)
}

/// Read and parse a case file.
pub fn load_case(path: &Path, sets: &[String]) -> Result<LoadedCase, ConfigError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        ConfigError::new(&file, "", None, format!("cannot read the case file: {e}")).with_source(e)
    })?;
    let mut config = parse_case(&text, &file, sets)?;
    if config.name.is_none() {
        config.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    Ok(LoadedCase {
        config,
        text,
        path: file,
    })
}
