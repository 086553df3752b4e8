//! Stage 3 of expansion, a `matrix:`: its axes (with their labels), the settings that go `with`
//! an axis value, the `exclude`d assignments, and every remaining assignment as a case, first
//! axis outermost.

use super::base::{Base, Source};
use super::file::{CampaignFile, Ordered, With};
use super::names::{format_value, label_for_key, sanitise, set_string, value_eq};
use super::{Axis, CampaignCase};
use crate::config::{find_key_in, ConfigError};
use serde_json::Value;

/// One assignment: the value index of each axis.
type Pick = Vec<usize>;

/// The `with:` settings of each value of each axis: `[axis][value]` -> `(key, value)` list.
type WithSettings = Vec<Vec<Vec<(String, Value)>>>;

/// The axes of the matrix, each value checked against the base.
fn read_axes(
    src: &Source,
    matrix: &Ordered<String, Vec<Value>>,
    base: &Base,
) -> Result<Vec<Axis>, ConfigError> {
    if matrix.0.is_empty() {
        return Err(src.err(
            "matrix",
            "matrix",
            "the matrix has no axes; give at least one, e.g. `scene.slope_deg: [0, 6, 12]` \
                 (or a `cases:` list of named cases)"
                .into(),
        ));
    }
    let mut axes: Vec<Axis> = Vec::new();
    for (key, values) in &matrix.0 {
        let refuse = |m: String| Err(src.err("matrix", key, m));
        if axes.iter().any(|a| &a.key == key) {
            return refuse("matrix: this axis is given twice".into());
        }
        if values.is_empty() {
            return refuse("matrix: this axis has no values; give at least one".into());
        }
        for (i, v) in values.iter().enumerate() {
            if !(v.is_number() || v.is_string() || v.is_boolean()) {
                return refuse(format!(
                    "matrix: value {v} is not a number, a string or a boolean"
                ));
            }
            if values[..i].iter().any(|w| value_eq(v, w)) {
                return refuse(format!("matrix: value {v} is listed twice"));
            }
            src.check_key(base, "matrix", key, v)?;
        }
        axes.push(Axis {
            key: key.clone(),
            label: label_for_key(key),
            values: values.clone(),
        });
    }
    Ok(axes)
}

/// The `labels:` given, then every label distinct.
fn apply_labels(
    src: &Source,
    labels: &Ordered<String, String>,
    axes: &mut [Axis],
) -> Result<(), ConfigError> {
    for (key, label) in &labels.0 {
        let Some(i) = axes.iter().position(|a| &a.key == key) else {
            return Err(src.err("labels", key, "labels: names no matrix axis".into()));
        };
        let l = sanitise(label.trim());
        if l.is_empty() {
            return Err(src.err("labels", key, "labels: the label is empty".into()));
        }
        axes[i].label = l;
    }
    for (i, a) in axes.iter().enumerate() {
        if let Some(b) = axes[..i].iter().find(|b| b.label == a.label) {
            return Err(src.err(
                "matrix",
                &a.key,
                format!(
                    "axes `{}` and `{}` have the same label `{}` in case names; give one another under `labels:`",
                    b.key, a.key, a.label
                ),
            ));
        }
    }
    Ok(())
}

/// The index of the axis `key` (None: no such axis) and of its value `v` (None: not one of it).
fn axis_value(axes: &[Axis], key: &str, v: &Value) -> Option<(usize, Option<usize>)> {
    let ai = axes.iter().position(|a| a.key == key)?;
    Some((ai, axes[ai].values.iter().position(|w| value_eq(v, w))))
}

/// `with:`: the settings of each value of each axis (`[axis][value]`).
fn read_with(
    src: &Source,
    with: &With,
    axes: &[Axis],
    base: &Base,
) -> Result<WithSettings, ConfigError> {
    let mut out: WithSettings = axes
        .iter()
        .map(|a| vec![Vec::new(); a.values.len()])
        .collect();
    let is_axis = |k: &str| axes.iter().any(|a| a.key == k);
    for (key, by_value) in &with.0 {
        if !is_axis(key) {
            return Err(src.err("with", key, "with: names no matrix axis".into()));
        }
        for (v, settings) in &by_value.0 {
            let Some((ai, Some(vi))) = axis_value(axes, key, v) else {
                return Err(src.err(
                    "with",
                    key,
                    format!("with: value {v} is not a value of the matrix axis `{key}`"),
                ));
            };
            for (k2, v2) in &settings.0 {
                if is_axis(k2) {
                    return Err(src.err(
                        "with",
                        k2,
                        format!(
                            "with: `{k2}` is a matrix axis; it cannot also go with `{key}` = {v}"
                        ),
                    ));
                }
                src.check_key(base, "with", k2, v2)?;
                out[ai][vi].push((k2.clone(), v2.clone()));
            }
        }
    }
    Ok(out)
}

/// `exclude:`: each entry as (axis, value) index pairs.
fn read_excludes(
    src: &Source,
    exclude: &[Ordered<String, Value>],
    axes: &[Axis],
) -> Result<Vec<Vec<(usize, usize)>>, ConfigError> {
    let mut out = Vec::new();
    for (n, ex) in exclude.iter().enumerate() {
        if ex.0.is_empty() {
            return Err(src.err(
                "exclude",
                "exclude",
                format!("exclude entry {} is empty", n + 1),
            ));
        }
        let mut pairs = Vec::new();
        for (key, v) in &ex.0 {
            let message = match axis_value(axes, key, v) {
                Some((ai, Some(vi))) => {
                    pairs.push((ai, vi));
                    continue;
                }
                None => format!("exclude entry {}: `{key}` names no matrix axis", n + 1),
                Some(_) => format!(
                    "exclude entry {}: value {v} is not a value of the matrix axis `{key}`",
                    n + 1
                ),
            };
            return Err(src.err("exclude", key, message));
        }
        out.push(pairs);
    }
    Ok(out)
}

/// Every assignment of the axes, first axis outermost, less those an exclude matches.
fn picks(axes: &[Axis], excludes: &[Vec<(usize, usize)>]) -> Vec<Pick> {
    let total: usize = axes.iter().map(|a| a.values.len()).product();
    (0..total)
        .map(|flat| {
            let mut idx = vec![0usize; axes.len()];
            let mut r = flat;
            for (ai, a) in axes.iter().enumerate().rev() {
                idx[ai] = r % a.values.len();
                r /= a.values.len();
            }
            idx
        })
        .filter(|idx| {
            !excludes
                .iter()
                .any(|ex| ex.iter().all(|&(ai, vi)| idx[ai] == vi))
        })
        .collect()
}

/// The axes and the cases of a matrix.
pub(crate) fn expand_matrix(
    src: &Source,
    cf: &CampaignFile,
    base: &Base,
) -> Result<(Vec<Axis>, Vec<CampaignCase>), ConfigError> {
    let empty = Ordered::default();
    let mut axes = read_axes(src, cf.matrix.as_ref().unwrap_or(&empty), base)?;
    apply_labels(src, &cf.labels, &mut axes)?;
    let is_axis = |k: &str| axes.iter().any(|a| a.key == k);
    for (key, v) in &cf.set.0 {
        if is_axis(key) {
            return Err(src.err(
                "set",
                key,
                "set: this key is also a matrix axis; give it in one place".into(),
            ));
        }
        src.check_key(base, "set", key, v)?;
    }
    let with = read_with(src, &cf.with, &axes, base)?;
    let excludes = read_excludes(src, &cf.exclude, &axes)?;
    let locate = |key: &str| {
        let section = if is_axis(key) {
            "matrix"
        } else if cf.set.0.iter().any(|(k, _)| k == key) {
            "set"
        } else {
            "with"
        };
        find_key_in(src.text, section, key)
    };
    let mut cases = Vec::new();
    for idx in picks(&axes, &excludes) {
        let case_name = axes
            .iter()
            .zip(&idx)
            .map(|(a, &vi)| format!("{}-{}", a.label, format_value(&a.values[vi])))
            .collect::<Vec<_>>()
            .join("_");
        let assignment: Vec<(String, Value)> = axes
            .iter()
            .zip(&idx)
            .map(|(a, &vi)| (a.key.clone(), a.values[vi].clone()))
            .collect();
        let mut sets: Vec<String> = cf.set.0.iter().map(|(k, v)| set_string(k, v)).collect();
        sets.extend(assignment.iter().map(|(k, v)| set_string(k, v)));
        for (ai, &vi) in idx.iter().enumerate() {
            sets.extend(with[ai][vi].iter().map(|(k, v)| set_string(k, v)));
        }
        cases.push(src.resolve(&case_name, base, assignment, sets, &locate)?);
    }
    Ok((axes, cases))
}
