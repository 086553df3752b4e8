//! Command-line overrides: `--set key.path=value`, parsed as a YAML scalar or flow value and
//! applied to the configuration's JSON tree.

use super::error::{strip_position, ConfigError};

/// The override of `sets` that sets `key` (itself or a section above it), if any; the last wins.
pub(super) fn set_for<'a>(sets: &'a [String], key: &str) -> Option<&'a str> {
    sets.iter().rev().map(String::as_str).find(|s| {
        let k = s.split('=').next().unwrap_or("").trim();
        !k.is_empty() && (k == key || key.starts_with(&format!("{k}.")))
    })
}

/// Apply one `key.path=value` override to a JSON tree of the configuration.
pub fn apply_set(tree: &mut serde_json::Value, set: &str) -> Result<(), ConfigError> {
    let err = |key: &str, message: String| ConfigError::new("--set", key, None, message);
    let Some((key, value)) = set.split_once('=') else {
        return Err(err(
            set,
            "expected KEY=VALUE, e.g. numerics.spacing=0.005".into(),
        ));
    };
    let key = key.trim();
    let parsed: serde_json::Value = serde_saphyr::from_str(value.trim()).map_err(|e| {
        let text = e.without_snippet().to_string();
        err(
            key,
            format!("cannot parse value `{value}`: {}", strip_position(&text)),
        )
        .with_source(e)
    })?;
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(err(key, "empty component in the key path".into()));
    }
    let mut node = tree;
    for (i, part) in parts.iter().enumerate() {
        let last = i + 1 == parts.len();
        if node.is_null() {
            *node = serde_json::Value::Object(Default::default());
        }
        let Some(map) = node.as_object_mut() else {
            return Err(err(
                key,
                format!("`{}` is a value, not a section", parts[..i].join(".")),
            ));
        };
        if last {
            map.insert(part.to_string(), parsed);
            return Ok(());
        }
        node = map
            .entry(part.to_string())
            .or_insert(serde_json::Value::Null);
    }
    Ok(())
}
