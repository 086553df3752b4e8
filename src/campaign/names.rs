//! Case names: the label of an axis, a value as it appears in a name, and the small value and
//! path helpers expansion shares.

use serde_json::Value;
use std::path::{Component, Path, PathBuf};

/// The label of an axis in case names, derived from its key: the last component (its parent for
/// `method`, `kind` and `flow`), unit suffixes dropped, common ones shortened
/// (`numerics.spacing` → `dx`, `scene.slope_deg` → `slope`, `scene.gate.method` → `gate`).
pub fn label_for_key(key: &str) -> String {
    let parts: Vec<&str> = key.split('.').collect();
    let mut last = *parts.last().unwrap_or(&key);
    if matches!(last, "method" | "kind" | "flow") && parts.len() >= 2 {
        last = parts[parts.len() - 2];
    }
    let short = match last {
        "spacing" => "dx".to_string(),
        "t_end" => "tend".to_string(),
        "viscosity" => "mu".to_string(),
        "density" => "rho".to_string(),
        "fill_depth" => "H".to_string(),
        "reservoir_length" => "L".to_string(),
        other => {
            let mut o = other.to_string();
            for suf in ["_deg", "_m", "_s"] {
                if let Some(s) = o.strip_suffix(suf) {
                    o = s.to_string();
                }
            }
            o.replace('_', "-")
        }
    };
    sanitise(&short)
}

/// `s` with every character but ASCII letters, digits, `.`, `+` and `-` replaced by `-`.
pub(crate) fn sanitise(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '+' || c == '-' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// A value as it appears in case names: integers plainly (`12`), other numbers with at least
/// three decimals (`0.010`, `0.0025`), strings sanitised (`lift`).
pub fn format_value(v: &Value) -> String {
    match v {
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                return i.to_string();
            }
            let f = n.as_f64().unwrap_or(f64::NAN);
            if f.fract() == 0.0 && f.abs() < 1e15 {
                return format!("{f:.0}");
            }
            for d in 3..=12 {
                let s = format!("{f:.d$}");
                if s.parse::<f64>().ok() == Some(f) {
                    return s;
                }
            }
            format!("{f:e}")
        }
        Value::String(s) => sanitise(s),
        Value::Bool(b) => b.to_string(),
        other => sanitise(&other.to_string()),
    }
}

/// The override `key=value` as `--set` takes it.
pub(crate) fn set_string(key: &str, v: &Value) -> String {
    format!(
        "{key}={}",
        serde_json::to_string(v).expect("value serialises")
    )
}

/// Equality of two values, numbers compared as numbers (12 == 12.0).
pub(crate) fn value_eq(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        _ => a == b,
    }
}

/// `a/b/../c` → `a/c`, lexically (for the paths shown in messages and manifests).
pub(crate) fn normalise(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_and_values() {
        assert_eq!(label_for_key("scene.slope_deg"), "slope");
        assert_eq!(label_for_key("scene.gate.method"), "gate");
        assert_eq!(label_for_key("numerics.spacing"), "dx");
        assert_eq!(
            label_for_key("numerics.pressure_gradient"),
            "pressure-gradient"
        );
        assert_eq!(format_value(&serde_json::json!(12)), "12");
        assert_eq!(format_value(&serde_json::json!(12.0)), "12");
        assert_eq!(format_value(&serde_json::json!(0.01)), "0.010");
        assert_eq!(format_value(&serde_json::json!(0.0025)), "0.0025");
        assert_eq!(format_value(&serde_json::json!("lift")), "lift");
    }
}
