//! Stage 3 of expansion, a `cases:` list: named cases, each the campaign's (or its own) base with
//! the campaign's `set:` and then its own `set:` applied, and what the checker expects of it.

use super::base::{Base, Source};
use super::expect::parse_expectation;
use super::file::{CampaignFile, CaseItem, Ordered};
use super::names::{sanitise, set_string};
use super::CampaignCase;
use crate::config::{find_entry_after, find_key_from, find_key_in, section_line, ConfigError};

/// `matrix:`, `with:`, `exclude:` and `labels:` go with a matrix, not with a `cases:` list.
fn refuse_matrix_sections(src: &Source, cf: &CampaignFile) -> Result<(), ConfigError> {
    if cf.matrix.is_some() {
        return Err(src.err(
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
            return Err(src.err(
                section,
                section,
                format!(
                    "`{section}:` goes with a `matrix:`; in a `cases:` list give each case its own `set:`"
                ),
            ));
        }
    }
    Ok(())
}

/// The cases of a `cases:` list, in order.
pub(crate) fn expand_cases(
    src: &Source,
    cf: &CampaignFile,
    items: &Ordered<String, CaseItem>,
    base: &Base,
) -> Result<Vec<CampaignCase>, ConfigError> {
    refuse_matrix_sections(src, cf)?;
    if items.0.is_empty() {
        return Err(src.err(
            "cases",
            "cases",
            "the `cases:` list is empty; give at least one case".into(),
        ));
    }
    src.check_sets(base, &cf.set.0)?;
    let cases_line = section_line(src.text, "cases");
    let mut cases: Vec<CampaignCase> = Vec::new();
    for (case_name, item) in &items.0 {
        let at = cases_line.and_then(|l| find_entry_after(src.text, l, case_name));
        if case_name.is_empty() || sanitise(case_name) != *case_name {
            return Err(src.err_at(
                at,
                case_name,
                "cases: a case name (also its folder) may hold only letters, digits, `.`, `+` and `-`"
                    .into(),
            ));
        }
        if cases.iter().any(|c| c.name == *case_name) {
            return Err(src.err_at(at, case_name, "cases: this name is given twice".into()));
        }
        // Where a key of this case's entry is written.
        let in_entry = |key: &str| at.and_then(|(l, _)| find_key_from(src.text, l, key));
        let own;
        let b = match &item.base {
            Some(v) => {
                own = src.load_base(v, in_entry("base"))?;
                src.check_sets(&own, &cf.set.0)?;
                &own
            }
            None => base,
        };
        for (key, v) in &item.set.0 {
            src.check_key(b, "cases", key, v).map_err(|mut e| {
                e.line_col = in_entry(key);
                e.message = format!("case `{case_name}`: {}", e.message);
                e
            })?;
        }
        let mut sets: Vec<String> = cf.set.0.iter().map(|(k, v)| set_string(k, v)).collect();
        sets.extend(item.set.0.iter().map(|(k, v)| set_string(k, v)));
        let locate = |key: &str| {
            if item.set.0.iter().any(|(k, _)| k == key) {
                in_entry(key)
            } else {
                find_key_in(src.text, "set", key)
            }
        };
        let mut case = src.resolve(case_name, b, Vec::new(), sets, &locate)?;
        case.expect = parse_expectation(
            src.file,
            case_name,
            item.expect.as_ref(),
            item.max_outflow.as_ref(),
            item.max_drift.as_ref(),
            &in_entry,
        )?;
        cases.push(case);
    }
    Ok(cases)
}
