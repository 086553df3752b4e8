//! Reading a campaign file and expanding its matrix into named, validated cases.

use crate::config::{apply_set, config_hash, parse_case, CaseConfig, ConfigError, LoadedCase};
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde_json::Value;
use std::fmt;
use std::marker::PhantomData;
use std::path::Path;

/// A YAML mapping that keeps its key order (axes expand in the order they are written).
#[derive(Debug, Clone)]
pub(crate) struct Ordered<K, V>(pub Vec<(K, V)>);

impl<K, V> Default for Ordered<K, V> {
    fn default() -> Self {
        Ordered(Vec::new())
    }
}

impl<'de, K: Deserialize<'de>, V: Deserialize<'de>> Deserialize<'de> for Ordered<K, V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Vis<K, V>(PhantomData<(K, V)>);
        impl<'de, K: Deserialize<'de>, V: Deserialize<'de>> Visitor<'de> for Vis<K, V> {
            type Value = Ordered<K, V>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping")
            }
            fn visit_unit<E: serde::de::Error>(self) -> Result<Self::Value, E> {
                Ok(Ordered(Vec::new()))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<Self::Value, A::Error> {
                let mut v = Vec::new();
                while let Some(kv) = m.next_entry()? {
                    v.push(kv);
                }
                Ok(Ordered(v))
            }
        }
        d.deserialize_map(Vis(PhantomData))
    }
}

/// The campaign file as written.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignFile {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: Option<String>,
    base: Value,
    #[serde(default)]
    set: Ordered<String, Value>,
    #[serde(default)]
    matrix: Option<Ordered<String, Vec<Value>>>,
    /// A list of named, heterogeneous cases instead of a matrix.
    #[serde(default)]
    cases: Option<Ordered<String, CaseItem>>,
    #[serde(default)]
    with: Ordered<String, Ordered<Value, Ordered<String, Value>>>,
    #[serde(default)]
    exclude: Vec<Ordered<String, Value>>,
    #[serde(default)]
    labels: Ordered<String, String>,
}

/// One entry of a `cases:` list: its own base (default: the campaign's) and its overrides.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseItem {
    #[serde(default)]
    base: Option<Value>,
    #[serde(default)]
    set: Ordered<String, Value>,
}

/// A base case as read: its text, where it comes from, and its configuration as a JSON tree.
struct Base {
    text: String,
    /// The file its errors name.
    file: String,
    /// Its path, or `inline`.
    label: String,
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

/// One axis of the matrix.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Dotted key path, e.g. `scene.slope_deg`.
    pub key: String,
    /// Short label used in case names, e.g. `slope`.
    pub label: String,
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
}

/// An expanded campaign.
#[derive(Debug, Clone)]
pub struct Campaign {
    pub name: String,
    /// The campaign file, as given.
    pub file: String,
    pub description: Option<String>,
    /// The base case file, or `inline`.
    pub base: String,
    pub axes: Vec<Axis>,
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
    let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
        file: file.clone(),
        key: String::new(),
        line_col: None,
        message: format!("cannot read the campaign file: {e}"),
        source: None,
    })?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "campaign".into());
    parse_campaign(&text, &file, dir, &stem)
}

/// 1-based line and column of `key:` in the campaign text, searching from the line of the
/// top-level `section:` when there is one.
fn find_key(text: &str, section: &str, key: &str) -> Option<(u64, u64)> {
    let start = text
        .lines()
        .position(|l| l.starts_with(&format!("{section}:")))
        .unwrap_or(0);
    find_key_from(text, start as u64 + 1, key)
}

/// 1-based line and column of the entry `name:` of the top-level `cases:` list.
fn find_case(text: &str, name: &str) -> Option<(u64, u64)> {
    let start = text.lines().position(|l| l.starts_with("cases:"))?;
    let pat = format!("{name}:");
    text.lines().enumerate().skip(start + 1).find_map(|(i, l)| {
        let t = l.trim_start();
        t.starts_with(&pat)
            .then(|| (i as u64 + 1, (l.len() - t.len()) as u64 + 1))
    })
}

/// 1-based line and column of `key:` in the campaign text, searching from line `from` (1-based).
fn find_key_from(text: &str, from: u64, key: &str) -> Option<(u64, u64)> {
    let lines: Vec<&str> = text.lines().collect();
    let start = from.saturating_sub(1) as usize;
    let pat = format!("{key}:");
    for (i, l) in lines.iter().enumerate().skip(start) {
        let code = l.split(" #").next().unwrap_or("");
        let mut from = 0;
        while let Some(p) = code[from..].find(&pat) {
            let at = from + p;
            let before = code[..at].chars().last();
            if before.is_none_or(|c| c.is_whitespace() || c == '{' || c == ',') {
                return Some((i as u64 + 1, at as u64 + 1));
            }
            from = at + pat.len();
        }
    }
    None
}

/// `a/b/../c` → `a/c`, lexically (for the paths shown in messages and manifests).
fn normalise(p: &Path) -> std::path::PathBuf {
    use std::path::Component;
    let mut out = std::path::PathBuf::new();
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

/// Equality of two values, numbers compared as numbers (12 == 12.0).
fn value_eq(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        _ => a == b,
    }
}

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

fn sanitise(s: &str) -> String {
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

fn set_string(key: &str, v: &Value) -> String {
    format!(
        "{key}={}",
        serde_json::to_string(v).expect("value serialises")
    )
}

/// Parse and expand the text of a campaign file. `dir` is where a `base` path is relative to;
/// `stem` is the default campaign name.
pub fn parse_campaign(
    text: &str,
    file: &str,
    dir: &Path,
    stem: &str,
) -> Result<Campaign, ConfigError> {
    let err = |section: &str, key: &str, message: String| ConfigError {
        file: file.to_string(),
        key: key.to_string(),
        line_col: if key.is_empty() {
            None
        } else {
            find_key(text, section, key).or_else(|| find_key(text, section, section))
        },
        message,
        source: None,
    };
    let cf: CampaignFile = serde_saphyr::from_str(text).map_err(|e| ConfigError {
        file: file.to_string(),
        key: String::new(),
        line_col: e.location().map(|l| (l.line(), l.column())),
        message: e.without_snippet().to_string(),
        source: None,
    })?;

    let err_at = |line_col: Option<(u64, u64)>, key: &str, message: String| ConfigError {
        file: file.to_string(),
        key: key.to_string(),
        line_col,
        message,
        source: None,
    };

    // A base case: typed first, so that unknown keys carry their line and column. `at` is where
    // its `base:` is written (the campaign's, or a case's in a `cases:` list).
    let load_base = |v: &Value, at: Option<(u64, u64)>| -> Result<Base, ConfigError> {
        let (base_text, base_file, label, inline) = match v {
            Value::String(p) => {
                let path = normalise(&dir.join(p));
                let t = std::fs::read_to_string(&path).map_err(|e| {
                    err_at(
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
                format!("{file} (inline base)"),
                "inline".to_string(),
                true,
            ),
            _ => {
                return Err(err_at(
                    at,
                    "base",
                    "expected a case file path or an inline case mapping".into(),
                ))
            }
        };
        let mut b = Base {
            text: base_text,
            file: base_file,
            label,
            inline,
            at,
            tree: Value::Null,
        };
        let typed: CaseConfig = serde_saphyr::from_str(&b.text).map_err(|e| {
            b.wrap(
                ConfigError {
                    file: b.file.clone(),
                    key: String::new(),
                    line_col: e.location().map(|l| (l.line(), l.column())),
                    message: e.without_snippet().to_string(),
                    source: None,
                },
                file,
            )
        })?;
        b.tree = serde_json::to_value(&typed).expect("config serialises");
        Ok(b)
    };
    let base = load_base(&cf.base, find_key(text, "base", "base"))?;

    // A key names something in a case: apply it alone and read the configuration back.
    let check_key = |b: &Base, section: &str, key: &str, v: &Value| -> Result<(), ConfigError> {
        let mut t = b.tree.clone();
        apply_set(&mut t, &set_string(key, v))
            .map_err(|e| err(section, key, format!("{section}: {}", e.message)))?;
        serde_json::from_value::<CaseConfig>(t)
            .map(|_| ())
            .map_err(|e| {
                err(
                    section,
                    key,
                    format!("{section}: key `{key}` does not fit a case: {e}"),
                )
            })
    };

    let name = cf.name.clone().unwrap_or_else(|| stem.to_string());
    // One case: the base with `sets` applied in order and validated, named, hashed, its resolved
    // text headed by where it comes from. `locate` finds an override's key in the campaign text.
    let resolve = |case_name: &str,
                   b: &Base,
                   assignment: Vec<(String, Value)>,
                   sets: Vec<String>,
                   locate: &dyn Fn(&str) -> Option<(u64, u64)>|
     -> Result<CampaignCase, ConfigError> {
        let mut config = parse_case(&b.text, &b.file, &sets).map_err(|e| {
            if e.file == "--set" {
                ConfigError {
                    file: file.to_string(),
                    line_col: locate(&e.key),
                    key: e.key,
                    message: format!("case `{case_name}`: {}", e.message),
                    source: None,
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
            "# Case `{case_name}` of campaign `{name}` ({file}), resolved by wcmps {}; config hash {hash}.\n\
             # Base: {}; overrides: {}\n{yaml}",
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
        })
    };

    let mut cases: Vec<CampaignCase> = Vec::new();
    let mut axes: Vec<Axis> = Vec::new();
    if let Some(items) = &cf.cases {
        // A list of named cases, each the campaign's (or its own) base with the campaign's `set:`
        // and then its own `set:` applied.
        if cf.matrix.is_some() {
            return Err(err(
                "cases",
                "cases",
                "give either a `matrix:` or a `cases:` list, not both".into(),
            ));
        }
        for (section, used) in [
            ("with", !cf.with.0.is_empty()),
            ("exclude", !cf.exclude.is_empty()),
            ("labels", !cf.labels.0.is_empty()),
        ] {
            if used {
                return Err(err(
                    section,
                    section,
                    format!(
                        "`{section}:` goes with a `matrix:`; in a `cases:` list give each case its own `set:`"
                    ),
                ));
            }
        }
        if items.0.is_empty() {
            return Err(err(
                "cases",
                "cases",
                "the `cases:` list is empty; give at least one case".into(),
            ));
        }
        for (key, v) in &cf.set.0 {
            check_key(&base, "set", key, v)?;
        }
        for (case_name, item) in &items.0 {
            let at = find_case(text, case_name);
            if case_name.is_empty() || sanitise(case_name) != *case_name {
                return Err(err_at(
                    at,
                    case_name,
                    "cases: a case name (also its folder) may hold only letters, digits, `.`, `+` and `-`"
                        .into(),
                ));
            }
            if cases.iter().any(|c| c.name == *case_name) {
                return Err(err_at(
                    at,
                    case_name,
                    "cases: this name is given twice".into(),
                ));
            }
            let own;
            let b = match &item.base {
                Some(v) => {
                    own = load_base(v, at.and_then(|(l, _)| find_key_from(text, l, "base")))?;
                    for (key, v) in &cf.set.0 {
                        check_key(&own, "set", key, v)?;
                    }
                    &own
                }
                None => &base,
            };
            for (key, v) in &item.set.0 {
                check_key(b, "cases", key, v).map_err(|mut e| {
                    e.line_col = at.and_then(|(l, _)| find_key_from(text, l, key));
                    e.message = format!("case `{case_name}`: {}", e.message);
                    e
                })?;
            }
            let mut sets: Vec<String> = cf.set.0.iter().map(|(k, v)| set_string(k, v)).collect();
            sets.extend(item.set.0.iter().map(|(k, v)| set_string(k, v)));
            let locate = |key: &str| {
                if item.set.0.iter().any(|(k, _)| k == key) {
                    at.and_then(|(l, _)| find_key_from(text, l, key))
                } else {
                    find_key(text, "set", key)
                }
            };
            cases.push(resolve(case_name, b, Vec::new(), sets, &locate)?);
        }
    } else {
        let empty = Ordered::default();
        let matrix = cf.matrix.as_ref().unwrap_or(&empty);
        if matrix.0.is_empty() {
            return Err(err(
                "matrix",
                "matrix",
                "the matrix has no axes; give at least one, e.g. `scene.slope_deg: [0, 6, 12]` \
                     (or a `cases:` list of named cases)"
                    .into(),
            ));
        }
        for (key, values) in &matrix.0 {
            if axes.iter().any(|a| &a.key == key) {
                return Err(err(
                    "matrix",
                    key,
                    "matrix: this axis is given twice".into(),
                ));
            }
            if values.is_empty() {
                return Err(err(
                    "matrix",
                    key,
                    "matrix: this axis has no values; give at least one".into(),
                ));
            }
            for (i, v) in values.iter().enumerate() {
                if !(v.is_number() || v.is_string() || v.is_boolean()) {
                    return Err(err(
                        "matrix",
                        key,
                        format!("matrix: value {v} is not a number, a string or a boolean"),
                    ));
                }
                if values[..i].iter().any(|w| value_eq(v, w)) {
                    return Err(err(
                        "matrix",
                        key,
                        format!("matrix: value {v} is listed twice"),
                    ));
                }
                check_key(&base, "matrix", key, v)?;
            }
            axes.push(Axis {
                key: key.clone(),
                label: label_for_key(key),
                values: values.clone(),
            });
        }
        for (key, label) in &cf.labels.0 {
            let Some(i) = axes.iter().position(|a| &a.key == key) else {
                return Err(err("labels", key, "labels: names no matrix axis".into()));
            };
            let l = sanitise(label.trim());
            if l.is_empty() {
                return Err(err("labels", key, "labels: the label is empty".into()));
            }
            axes[i].label = l;
        }
        for (i, a) in axes.iter().enumerate() {
            if let Some(b) = axes[..i].iter().find(|b| b.label == a.label) {
                return Err(err(
                "matrix",
                &a.key,
                format!(
                    "axes `{}` and `{}` have the same label `{}` in case names; give one another under `labels:`",
                    b.key, a.key, a.label
                ),
            ));
            }
        }

        let axis_index = |key: &str| axes.iter().position(|a| a.key == key);
        for (key, v) in &cf.set.0 {
            if axis_index(key).is_some() {
                return Err(err(
                    "set",
                    key,
                    "set: this key is also a matrix axis; give it in one place".into(),
                ));
            }
            check_key(&base, "set", key, v)?;
        }

        // with: axis -> value -> settings
        let mut with: Vec<Vec<Vec<(String, Value)>>> = axes
            .iter()
            .map(|a| vec![Vec::new(); a.values.len()])
            .collect();
        for (key, by_value) in &cf.with.0 {
            let Some(ai) = axis_index(key) else {
                return Err(err("with", key, "with: names no matrix axis".into()));
            };
            for (v, settings) in &by_value.0 {
                let Some(vi) = axes[ai].values.iter().position(|w| value_eq(v, w)) else {
                    return Err(err(
                        "with",
                        key,
                        format!("with: value {v} is not a value of the matrix axis `{key}`"),
                    ));
                };
                for (k2, v2) in &settings.0 {
                    if axis_index(k2).is_some() {
                        return Err(err(
                            "with",
                            k2,
                            format!(
                            "with: `{k2}` is a matrix axis; it cannot also go with `{key}` = {v}"
                        ),
                        ));
                    }
                    check_key(&base, "with", k2, v2)?;
                    with[ai][vi].push((k2.clone(), v2.clone()));
                }
            }
        }

        // exclude: partial assignments
        let mut excludes: Vec<Vec<(usize, usize)>> = Vec::new();
        for (n, ex) in cf.exclude.iter().enumerate() {
            if ex.0.is_empty() {
                return Err(err(
                    "exclude",
                    "exclude",
                    format!("exclude entry {} is empty", n + 1),
                ));
            }
            let mut pairs = Vec::new();
            for (key, v) in &ex.0 {
                let Some(ai) = axis_index(key) else {
                    return Err(err(
                        "exclude",
                        key,
                        format!("exclude entry {}: `{key}` names no matrix axis", n + 1),
                    ));
                };
                let Some(vi) = axes[ai].values.iter().position(|w| value_eq(v, w)) else {
                    return Err(err(
                        "exclude",
                        key,
                        format!(
                            "exclude entry {}: value {v} is not a value of the matrix axis `{key}`",
                            n + 1
                        ),
                    ));
                };
                pairs.push((ai, vi));
            }
            excludes.push(pairs);
        }

        let total: usize = axes.iter().map(|a| a.values.len()).product();
        for flat in 0..total {
            // First axis outermost.
            let mut idx = vec![0usize; axes.len()];
            let mut r = flat;
            for (ai, a) in axes.iter().enumerate().rev() {
                idx[ai] = r % a.values.len();
                r /= a.values.len();
            }
            if excludes
                .iter()
                .any(|ex| ex.iter().all(|&(ai, vi)| idx[ai] == vi))
            {
                continue;
            }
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
            let locate = |key: &str| {
                let section = if axis_index(key).is_some() {
                    "matrix"
                } else if cf.set.0.iter().any(|(k, _)| k == key) {
                    "set"
                } else {
                    "with"
                };
                find_key(text, section, key)
            };
            cases.push(resolve(&case_name, &base, assignment, sets, &locate)?);
        }
    }
    if cases.is_empty() {
        return Err(err(
            "exclude",
            "exclude",
            "the excludes leave no cases".into(),
        ));
    }
    for (i, c) in cases.iter().enumerate() {
        if cases[..i].iter().any(|d| d.name == c.name) {
            return Err(err(
                "matrix",
                "matrix",
                format!(
                    "two cases have the same name `{}`; make the axis values or labels distinct",
                    c.name
                ),
            ));
        }
    }
    let reconstructed_geometry = cases
        .iter()
        .any(|c| c.case.config.scene.reconstructed_geometry);
    Ok(Campaign {
        name,
        file: file.to_string(),
        description: cf.description,
        base: base.label.clone(),
        axes,
        cases,
        reconstructed_geometry,
    })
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

    #[test]
    fn find_key_in_flow_and_block() {
        let t = "set:\n  a.b: 1\nmatrix:\n  scene.slope_deg: [0]\nwith:\n  x: { a.b: 2 }\n";
        assert_eq!(find_key(t, "matrix", "scene.slope_deg"), Some((4, 3)));
        assert_eq!(find_key(t, "with", "a.b"), Some((6, 8)));
        assert_eq!(find_key(t, "set", "a.b"), Some((2, 3)));
    }
}
