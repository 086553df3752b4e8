//! Stage 1 of expansion: the campaign file as written, read from its YAML text with its key order
//! kept (axes expand in the order they are written).

use crate::config::ConfigError;
use serde::de::{Deserialize, Deserializer, MapAccess, Visitor};
use serde_json::Value;
use std::fmt;
use std::marker::PhantomData;

/// A YAML mapping that keeps its key order.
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

/// Settings that go with one value of an axis: axis key -> value -> `key: value` settings.
pub(crate) type With = Ordered<String, Ordered<Value, Ordered<String, Value>>>;

/// The campaign file as written.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CampaignFile {
    #[serde(default)]
    pub name: Option<String>,
    #[serde(default)]
    pub description: Option<String>,
    pub base: Value,
    #[serde(default)]
    pub set: Ordered<String, Value>,
    #[serde(default)]
    pub matrix: Option<Ordered<String, Vec<Value>>>,
    /// A list of named, heterogeneous cases instead of a matrix.
    #[serde(default)]
    pub cases: Option<Ordered<String, CaseItem>>,
    #[serde(default)]
    pub with: With,
    #[serde(default)]
    pub exclude: Vec<Ordered<String, Value>>,
    #[serde(default)]
    pub labels: Ordered<String, String>,
}

/// One entry of a `cases:` list: its own base (default: the campaign's), its overrides, and what
/// the checker expects of it (`expect:`, `max_outflow:`, `max_drift:`; see `expect.rs`).
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CaseItem {
    #[serde(default)]
    pub base: Option<Value>,
    #[serde(default)]
    pub set: Ordered<String, Value>,
    #[serde(default)]
    pub expect: Option<Value>,
    #[serde(default)]
    pub max_outflow: Option<Value>,
    #[serde(default)]
    pub max_drift: Option<Value>,
}

/// A YAML text parsed as `T`, a parse error naming `file` and the parser's line and column.
pub(crate) fn from_yaml<T: serde::de::DeserializeOwned>(
    text: &str,
    file: &str,
) -> Result<T, ConfigError> {
    serde_saphyr::from_str(text).map_err(|e| ConfigError {
        file: file.to_string(),
        key: String::new(),
        line_col: e.location().map(|l| (l.line(), l.column())),
        message: e.without_snippet().to_string(),
        source: None,
    })
}
