//! Stages 2 and 4 of expansion: where keys are written in the campaign text (for errors), the
//! base cases, a key checked against a base, and one case resolved from its base and overrides.

use super::file::from_yaml;
use super::names::{normalise, set_string};
use super::CampaignCase;
use crate::config::{
    apply_set, config_hash, find_key_in, parse_case, CaseConfig, ConfigError, LoadedCase,
};
use serde_json::Value;
use std::path::Path;

/// The campaign text being expanded: what its errors name and where they point.
pub(crate) struct Source<'a> {
    /// The campaign file's text.
    pub text: &'a str,
    /// The campaign file, as its errors name it.
    pub file: &'a str,
    /// Where a `base` path is relative to.
    pub dir: &'a Path,
    /// The campaign's name.
    pub name: String,
}

/// A base case as read: its text, where it comes from, and its configuration as a JSON tree.
pub(crate) struct Base {
    text: String,
    /// The file its errors name.
    file: String,
    /// Its path, or `inline`.
    pub label: String,
    inline: bool,
    /// Where its `base:` is written in the campaign file.
    at: Option<(u64, u64)>,
    tree: Value,
}

impl Base {
    /// An error in an inline base is an error of the campaign file, at its `base:`.
    fn wrap(&self, mut e: ConfigError, campaign_file: &str) -> ConfigError {
        if self.inline {
            e.file = campaign_file.to_string();
            e.line_col = self.at;
            // Positions in the message are in the serialised inline text: drop them.
            if let Some(i) = e.message.rfind(" at line ") {
                e.message.truncate(i);
            }
            if !e.key.is_empty() {
                e.key = format!("base.{}", e.key);
            }
        }
        e
    }
}

impl Source<'_> {
    /// An error at `key:` as written in the top-level `section:` (at the section when the key is
    /// not found; no position for an empty key).
    pub fn err(&self, section: &str, key: &str, message: String) -> ConfigError {
        let line_col = if key.is_empty() {
            None
        } else {
            find_key_in(self.text, section, key)
                .or_else(|| find_key_in(self.text, section, section))
        };
        self.err_at(line_col, key, message)
    }

    /// An error at a known position.
    pub fn err_at(&self, line_col: Option<(u64, u64)>, key: &str, message: String) -> ConfigError {
        ConfigError::new(self.file, key, line_col, message)
    }

    /// A base case, a path (relative to the campaign file) or an inline mapping: typed first, so
    /// that unknown keys carry their line and column. `at` is where its `base:` is written (the
    /// campaign's, or a case's in a `cases:` list).
    pub fn load_base(&self, v: &Value, at: Option<(u64, u64)>) -> Result<Base, ConfigError> {
        let (text, file, label, inline) = match v {
            Value::String(p) => {
                let path = normalise(&self.dir.join(p));
                let t = std::fs::read_to_string(&path).map_err(|e| {
                    self.err_at(
                        at,
                        "base",
                        format!("cannot read the base case {}: {e}", path.display()),
                    )
                })?;
                let shown = path.display().to_string();
                (t, shown.clone(), shown, false)
            }
            Value::Object(_) => (
                serde_json::to_string_pretty(v).expect("value serialises"),
                format!("{} (inline base)", self.file),
                "inline".to_string(),
                true,
            ),
            _ => {
                return Err(self.err_at(
                    at,
                    "base",
                    "expected a case file path or an inline case mapping".into(),
                ))
            }
        };
        let mut b = Base {
            text,
            file,
            label,
            inline,
            at,
            tree: Value::Null,
        };
        let typed: CaseConfig = from_yaml(&b.text, &b.file).map_err(|e| b.wrap(e, self.file))?;
        b.tree = serde_json::to_value(&typed).expect("config serialises");
        Ok(b)
    }

    /// A key of `section:` names something in a case: apply it alone to `b` and read the
    /// configuration back.
    pub fn check_key(
        &self,
        b: &Base,
        section: &str,
        key: &str,
        v: &Value,
    ) -> Result<(), ConfigError> {
        let mut t = b.tree.clone();
        apply_set(&mut t, &set_string(key, v))
            .map_err(|e| self.err(section, key, format!("{section}: {}", e.message)))?;
        serde_json::from_value::<CaseConfig>(t)
            .map(|_| ())
            .map_err(|e| {
                self.err(
                    section,
                    key,
                    format!("{section}: key `{key}` does not fit a case: {e}"),
                )
            })
    }

    /// Every `set:` key of the campaign checked against `b`.
    pub fn check_sets(&self, b: &Base, set: &[(String, Value)]) -> Result<(), ConfigError> {
        set.iter()
            .try_for_each(|(key, v)| self.check_key(b, "set", key, v))
    }

    /// One case: the base with `sets` applied in order and validated, named, hashed, its resolved
    /// text headed by where it comes from. `locate` finds an override's key in the campaign text.
    pub fn resolve(
        &self,
        case_name: &str,
        b: &Base,
        assignment: Vec<(String, Value)>,
        sets: Vec<String>,
        locate: &dyn Fn(&str) -> Option<(u64, u64)>,
    ) -> Result<CampaignCase, ConfigError> {
        let file = self.file;
        let mut config = parse_case(&b.text, &b.file, &sets).map_err(|e| {
            if e.file == "--set" {
                ConfigError {
                    file: file.to_string(),
                    line_col: locate(&e.key),
                    key: e.key,
                    message: format!("case `{case_name}`: {}", e.message),
                    source: e.source,
                }
            } else {
                let mut e = b.wrap(e, file);
                e.message = format!("case `{case_name}`: {}", e.message);
                e
            }
        })?;
        config.name = Some(case_name.to_string());
        let hash = config_hash(&config);
        let yaml = serde_saphyr::to_string(&config).expect("config serialises");
        let case_text = format!(
            "# Case `{case_name}` of campaign `{}` ({file}), resolved by wcmps {}; config hash {hash}.\n\
             # Base: {}; overrides: {}\n{yaml}",
            self.name,
            env!("CARGO_PKG_VERSION"),
            b.label,
            sets.join(" ")
        );
        Ok(CampaignCase {
            name: case_name.to_string(),
            assignment,
            sets,
            case: LoadedCase {
                config,
                text: case_text,
                path: format!("{file}#{case_name}"),
            },
            hash,
            expect: Default::default(),
        })
    }
}
