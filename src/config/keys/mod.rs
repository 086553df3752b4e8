//! Every case key, described once: its type, unit, default, allowed range and meaning. The
//! validator takes its ranges from here ([`interval_of`]), `wcmps keys` prints [`table`], and the
//! defaults are read from the schema's own (`Numerics::default()`, `Ppe::default()`, …), so the
//! three cannot drift apart. A new key is one entry of its section's list (`keys/numerics.rs`, `keys/scene.rs`,
//! `keys/run.rs`; see [`SECTIONS`]) and its schema field.

use super::schema::{Numerics, PressureScheme};
use std::fmt::Write;

/// What a key's value is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Type {
    /// A real number.
    Number,
    /// A whole number.
    Integer,
    /// `true` or `false`.
    Bool,
    /// Free text (or a path).
    Text,
    /// A list of numbers.
    Numbers,
    /// One of these words.
    Choice(&'static [&'static str]),
}

impl Type {
    fn name(self) -> &'static str {
        match self {
            Type::Number => "number",
            Type::Integer => "integer",
            Type::Bool => "bool",
            Type::Text => "text",
            Type::Numbers => "list of numbers",
            Type::Choice(_) => "choice",
        }
    }
}

/// An allowed interval: `lo` to `hi`, `hi` included, `lo` included unless `lo_open`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end (included).
    pub hi: f64,
    /// Whether `lo` itself is refused.
    pub lo_open: bool,
}

impl Interval {
    /// Whether `v` lies in it (a NaN or an infinity never does).
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.lo_open {
                v > self.lo
            } else {
                v >= self.lo
            })
            && v <= self.hi
    }

    /// `(lo, hi] unit` or `[lo, hi] unit`, as the error messages and the table write it.
    pub fn show(&self, unit: &str) -> String {
        let l = if self.lo_open { "(" } else { "[" };
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        format!("{l}{}, {}]{unit}", self.lo, self.hi)
    }
}

/// One key of the case file.
#[derive(Debug, Clone, Copy)]
pub struct Key {
    /// The dotted path, e.g. `numerics.spacing`.
    pub key: &'static str,
    /// What its value is.
    pub ty: Type,
    /// Its unit (empty: dimensionless or none).
    pub unit: &'static str,
    /// Its default, as the table writes it (taken from the schema's defaults where there is one).
    pub default: fn() -> String,
    /// The interval the validator enforces, when there is a fixed one.
    pub range: Option<Interval>,
    /// What else the validator requires of it (a bound by another key), for the table.
    pub also: &'static str,
    /// What it does, in one line.
    pub meaning: &'static str,
}

const fn key(
    key: &'static str,
    ty: Type,
    unit: &'static str,
    default: fn() -> String,
    range: Option<Interval>,
    meaning: &'static str,
) -> Key {
    Key {
        key,
        ty,
        unit,
        default,
        range,
        also: "",
        meaning,
    }
}

impl Key {
    const fn also(mut self, also: &'static str) -> Key {
        self.also = also;
        self
    }
}

/// `(lo, hi]`.
const fn open(lo: f64, hi: f64) -> Option<Interval> {
    Some(Interval {
        lo,
        hi,
        lo_open: true,
    })
}

/// `[lo, hi]`.
const fn closed(lo: f64, hi: f64) -> Option<Interval> {
    Some(Interval {
        lo,
        hi,
        lo_open: false,
    })
}

/// A number as the table writes a default: `1e-5`, `0.2`, `4`.
fn num(v: f64) -> String {
    if v != 0.0 && v.abs() < 1e-3 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A default of `numerics` (serde's name of an enum value, or a number).
fn numerics() -> Numerics {
    Numerics::default()
}

/// A word of a scheme enum as the case file writes it.
fn word<T: serde::Serialize>(v: T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => format!("`{s}`"),
        _ => String::new(),
    }
}

/// A default that follows `numerics.pressure`: `a (weakly_compressible), b (semi_implicit)`.
fn by_scheme(f: fn(PressureScheme) -> String) -> String {
    let (w, s) = (
        PressureScheme::WeaklyCompressible,
        PressureScheme::SemiImplicit,
    );
    format!("{} ({}), {} ({})", f(w), word(w), f(s), word(s))
}

mod numerics;
mod run;
mod scene;

/// Every key of the case file, in the file's order, section by section.
pub static SECTIONS: &[&[Key]] = &[run::FLUID, scene::SCENE, numerics::NUMERICS, run::RUN];

/// Every key of the case file, in the file's order.
pub fn all() -> impl Iterator<Item = &'static Key> {
    SECTIONS.iter().flat_map(|s| s.iter())
}

/// The description of `key`, if it is one.
pub fn lookup(key: &str) -> Option<&'static Key> {
    all().find(|k| k.key == key)
}

/// The fixed interval of `key` and its unit, when it has one.
pub fn interval_of(key: &str) -> Option<(Interval, &'static str)> {
    lookup(key).and_then(|k| k.range.map(|r| (r, k.unit)))
}

/// A markdown table cell: `|` escaped.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// Every key as a markdown table (what `wcmps keys` prints and `docs/cases.md` holds).
pub fn table() -> String {
    let mut o = String::from("| key | type | unit | default | allowed | meaning |\n");
    o.push_str("|---|---|---|---|---|---|\n");
    for k in all() {
        let unit = if k.unit.is_empty() { "–" } else { k.unit };
        let mut allowed = match (k.ty, k.range) {
            (Type::Choice(words), _) => words
                .iter()
                .map(|w| format!("`{w}`"))
                .collect::<Vec<_>>()
                .join(", "),
            (Type::Numbers, Some(r)) => format!("each in {}", r.show("")),
            (_, Some(r)) => r.show(""),
            (_, None) => "–".into(),
        };
        if !k.also.is_empty() {
            allowed = format!("{allowed}; {}", k.also);
        }
        let _ = writeln!(
            o,
            "| `{}` | {} | {} | {} | {} | {} |",
            k.key,
            k.ty.name(),
            cell(unit),
            cell(&(k.default)()),
            cell(&allowed),
            cell(k.meaning)
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::parse_case;

    const WATER: &str = include_str!("../../../cases/water-dam-break.yaml");

    #[test]
    fn keys_are_unique_and_every_fixed_range_is_well_formed() {
        let keys: Vec<&Key> = all().collect();
        for (i, k) in keys.iter().enumerate() {
            assert!(keys[..i].iter().all(|o| o.key != k.key), "{} twice", k.key);
            if let Some(r) = k.range {
                assert!(r.lo < r.hi, "{}", k.key);
            }
            assert!(!(k.default)().is_empty(), "{} has no default text", k.key);
        }
    }

    /// Every choice the table offers is one the schema takes (a key that is not the schema's
    /// would be refused as unknown).
    #[test]
    fn every_choice_of_the_table_parses() {
        for k in all().filter(|k| !k.key.starts_with("scene.")) {
            if let Type::Choice(words) = k.ty {
                for w in words {
                    let set = format!("{}={w}", k.key);
                    parse_case(WATER, "water.yaml", std::slice::from_ref(&set))
                        .unwrap_or_else(|e| panic!("{set}: {e}"));
                }
            }
        }
    }

    /// Every key the resolved cases write is in the table.
    #[test]
    fn every_key_of_a_resolved_case_is_described() {
        fn leaves(prefix: &str, v: &serde_json::Value, out: &mut Vec<String>) {
            match v {
                serde_json::Value::Object(m) => {
                    for (k, v) in m {
                        let p = if prefix.is_empty() {
                            k.clone()
                        } else {
                            format!("{prefix}.{k}")
                        };
                        leaves(&p, v, out);
                    }
                }
                _ => out.push(prefix.to_string()),
            }
        }
        for text in [
            WATER,
            include_str!("../../../cases/thesis-dam-break.yaml"),
            include_str!("../../../cases/hydrostatic.yaml"),
            include_str!("../../../cases/poiseuille.yaml"),
        ] {
            let sets = ["numerics.ppe.memory=0.5".to_string()];
            let c = parse_case(text, "case.yaml", &sets).unwrap();
            let mut out = Vec::new();
            leaves("", &serde_json::to_value(&c).unwrap(), &mut out);
            for k in out {
                assert!(lookup(&k).is_some(), "{k} is not in config::keys");
            }
        }
    }
}
