//! The configuration error, and the reading of YAML and type errors of the parser into one.

use super::locate::key_at;
use super::validate;
use std::sync::Arc;

/// The underlying error of a [`ConfigError`] (I/O, YAML or JSON), shared so the error stays
/// `Clone`.
pub type ErrorSource = Arc<dyn std::error::Error + Send + Sync + 'static>;

/// A configuration error a person can act on.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{file}{}: {message}", place(.line_col, .key))]
pub struct ConfigError {
    /// The file the value came from (or `--set` for a command-line override).
    pub file: String,
    /// Dotted key path, e.g. `numerics.spacing`; empty when the error is about the whole file.
    pub key: String,
    /// 1-based line and column of the key in the file, when known.
    pub line_col: Option<(u64, u64)>,
    /// What is wrong, including the allowed range where there is one.
    pub message: String,
    /// The error of the reader or parser behind this one, when there is one (its text is
    /// already part of `message`).
    #[source]
    pub source: Option<ErrorSource>,
}

/// `:line:col` and `: key `k``, each when known.
fn place(line_col: &Option<(u64, u64)>, key: &str) -> String {
    let mut s = String::new();
    if let Some((l, c)) = line_col {
        s.push_str(&format!(":{l}:{c}"));
    }
    if !key.is_empty() {
        s.push_str(&format!(": key `{key}`"));
    }
    s
}

impl ConfigError {
    /// An error of `file` at `key` (empty: the whole file) with no underlying error.
    pub fn new(file: &str, key: &str, line_col: Option<(u64, u64)>, message: String) -> Self {
        ConfigError {
            file: file.to_string(),
            key: key.to_string(),
            line_col,
            message,
            source: None,
        }
    }

    /// The same error, keeping `source` as its cause.
    pub fn with_source(mut self, source: impl std::error::Error + Send + Sync + 'static) -> Self {
        self.source = Some(Arc::new(source));
        self
    }
}

/// Equal when they say the same (the underlying errors are not compared).
impl PartialEq for ConfigError {
    fn eq(&self, o: &Self) -> bool {
        (&self.file, &self.key, self.line_col, &self.message)
            == (&o.file, &o.key, o.line_col, &o.message)
    }
}

/// Drop the parser's trailing ` at line N, column M` (the position is given in front).
pub(super) fn strip_position(msg: &str) -> &str {
    match msg.rfind(" at line ") {
        Some(i) if msg[i..].contains(", column ") => &msg[..i],
        _ => msg,
    }
}

/// The text between `prefix` and the next backtick, e.g. the field of "missing field `run`".
fn quoted_after<'a>(msg: &'a str, prefix: &str) -> Option<&'a str> {
    let rest = &msg[msg.find(prefix)? + prefix.len()..];
    rest.split('`').next()
}

/// A YAML or type error of the text of a case (or campaign) file, with the key it concerns (from
/// the parser's line) and the key's allowed range when it has one.
pub fn yaml_error(text: &str, file: &str, e: serde_saphyr::Error) -> ConfigError {
    let line_col = e.location().map(|l| (l.line(), l.column()));
    let raw = e.without_snippet().to_string();
    let mut msg = strip_position(&raw).to_string();
    let mut key = line_col.map_or(String::new(), |(l, _)| key_at(text, l));
    if let Some(field) = quoted_after(&msg, "missing field `") {
        // Reported at the mapping that lacks the field (at its first key).
        let parent = key.rsplit_once('.').map_or("", |(p, _)| p);
        key = if parent.is_empty() {
            field.to_string()
        } else {
            format!("{parent}.{field}")
        };
        msg = format!("`{field}` is required here but missing");
    } else if let Some(rest) = msg.strip_prefix("duplicate mapping key: ") {
        let k = rest.split(',').next().unwrap_or(rest).trim().to_string();
        msg = format!("`{k}` is given twice; give each key once");
    } else if msg.starts_with("invalid floating point") {
        msg = "expected a number".into();
    } else if ["invalid u64", "invalid i64", "invalid u32", "invalid usize"].contains(&msg.as_str())
    {
        msg = "expected a whole number".into();
    } else if msg.starts_with("expected mapping start") {
        msg = "expected a section of `key: value` lines here, not a single value".into();
    } else if msg.starts_with("expected string scalar") {
        msg = "expected a single value here, not a list or a section".into();
    }
    // The allowed range, where the message is about the value.
    let about_value =
        msg.starts_with("expected") || msg.starts_with("invalid") || msg.contains("missing");
    if text.lines().all(|l| {
        let t = l.trim();
        t.is_empty() || t.starts_with('#') || t == "---"
    }) {
        key.clear();
        msg = "the file holds no case; it needs at least the sections fluid, scene and run".into();
    }
    if let Some(r) = validate::allowed(&key).filter(|_| about_value) {
        msg = format!("{msg}; allowed {r}");
    }
    ConfigError::new(file, &key, line_col, msg).with_source(e)
}
