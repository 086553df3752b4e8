//! Find where a key sits in a YAML text, for error messages, and the other way round: which key
//! a (line, column) reported by the parser belongs to. Case files nest keys (`numerics:` /
//! `spacing:`, found by `locate_key`); campaign files write dotted keys literally
//! (`scene.slope_deg: [0, 6]`, also in flow mappings, found by `find_key_from`).

/// One `key:` entry of a block mapping, as read from one line.
struct Entry<'a> {
    indent: usize,
    key: &'a str,
    /// 0-based column of the value on the same line, if there is one.
    value_col: Option<usize>,
}

/// The part of a line before a comment (` #`).
fn code(raw: &str) -> &str {
    raw.split(" #").next().unwrap_or("")
}

/// The entry a line holds, if any (comments dropped).
fn entry(raw: &str) -> Option<Entry<'_>> {
    let line = code(raw);
    let trimmed = line.trim_start();
    if trimmed.is_empty() || trimmed.starts_with('#') || trimmed.starts_with('-') {
        return None;
    }
    let indent = line.len() - trimmed.len();
    let (key, rest) = trimmed.split_once(':')?;
    let key = key.trim().trim_matches('"').trim_matches('\'');
    if key.is_empty() || key.contains(' ') || key.contains(['{', '[', ',']) {
        return None;
    }
    let after = trimmed.len() - rest.len();
    let value_col =
        (!rest.trim().is_empty()).then(|| indent + after + (rest.len() - rest.trim_start().len()));
    Some(Entry {
        indent,
        key,
        value_col,
    })
}

/// Indentation of a line that holds something (not blank, not a comment).
fn content_indent(raw: &str) -> Option<usize> {
    let trimmed = raw.trim_start();
    (!trimmed.is_empty() && !trimmed.starts_with('#')).then(|| raw.len() - trimmed.len())
}

fn walk(text: &str, path: &str, value: bool) -> Option<(u64, u64)> {
    let want: Vec<&str> = path.split('.').collect();
    let mut stack: Vec<(usize, String)> = Vec::new();
    let mut best: Option<(usize, (u64, u64))> = None;
    for (ln, raw) in text.lines().enumerate() {
        let Some(e) = entry(raw) else {
            continue;
        };
        while stack.last().is_some_and(|(i, _)| *i >= e.indent) {
            stack.pop();
        }
        stack.push((e.indent, e.key.to_string()));
        let depth = stack.len();
        if depth <= want.len() && stack.iter().zip(&want).all(|((_, k), w)| k == w) {
            let pos = (ln as u64 + 1, e.indent as u64 + 1);
            if depth == want.len() {
                return Some(match (value, e.value_col) {
                    (true, Some(c)) => (ln as u64 + 1, c as u64 + 1),
                    _ => pos,
                });
            }
            if best.is_none_or(|(d, _)| depth > d) {
                best = Some((depth, pos));
            }
        }
    }
    best.map(|(_, p)| p)
}

/// 1-based (line, column) of the key `path` (e.g. `numerics.spacing`) in `text`, if it is written
/// there in block style. Returns the parent's position when the key itself is absent.
pub fn locate_key(text: &str, path: &str) -> Option<(u64, u64)> {
    walk(text, path, false)
}

/// 1-based (line, column) of the value of `path` when it is written on the key's line, else of
/// the key (as `locate_key`, the parent's position when the key is absent).
pub fn locate_value(text: &str, path: &str) -> Option<(u64, u64)> {
    walk(text, path, true)
}

/// The dotted key path that the 1-based `line` of `text` belongs to: the key written on that line,
/// or the innermost key whose block (or flow value) the line is part of. Empty at the top level.
pub fn key_at(text: &str, line: u64) -> String {
    let mut stack: Vec<(usize, String)> = Vec::new();
    for (ln, raw) in text.lines().enumerate() {
        let here = ln as u64 + 1 == line;
        match entry(raw) {
            Some(e) => {
                while stack.last().is_some_and(|(i, _)| *i >= e.indent) {
                    stack.pop();
                }
                stack.push((e.indent, e.key.to_string()));
            }
            None => {
                if here {
                    if let Some(ind) = content_indent(raw) {
                        while stack.last().is_some_and(|(i, _)| *i >= ind) {
                            stack.pop();
                        }
                    }
                }
            }
        }
        if here {
            break;
        }
    }
    let parts: Vec<&str> = stack.iter().map(|(_, k)| k.as_str()).collect();
    parts.join(".")
}

/// 1-based line of the top-level entry `section:` (a line that starts with it).
pub fn section_line(text: &str, section: &str) -> Option<u64> {
    let pat = format!("{section}:");
    text.lines()
        .position(|l| l.starts_with(&pat))
        .map(|i| i as u64 + 1)
}

/// 1-based (line, column) of the key `key:` taken literally (a campaign's dotted keys), block or
/// flow style, at or after the 1-based line `from`: its first occurrence outside a comment that
/// starts the line or follows a blank, `{` or `,`.
pub fn find_key_from(text: &str, from: u64, key: &str) -> Option<(u64, u64)> {
    let start = from.saturating_sub(1) as usize;
    let pat = format!("{key}:");
    for (i, l) in text.lines().enumerate().skip(start) {
        let code = code(l);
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

/// `find_key_from` from the line of the top-level `section:` (from the top when there is none).
pub fn find_key_in(text: &str, section: &str, key: &str) -> Option<(u64, u64)> {
    find_key_from(text, section_line(text, section).unwrap_or(1), key)
}

/// 1-based (line, column) of the first block entry `key:` (a line holding only that key and its
/// value) after the 1-based line `after`.
pub fn find_entry_after(text: &str, after: u64, key: &str) -> Option<(u64, u64)> {
    text.lines()
        .enumerate()
        .skip(after as usize)
        .find_map(|(i, l)| {
            let e = entry(l)?;
            (e.key == key).then(|| (i as u64 + 1, e.indent as u64 + 1))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nested_keys() {
        let t = "fluid:\n  density: 1\nnumerics:\n  # c\n  spacing: 0.01\n";
        assert_eq!(locate_key(t, "numerics.spacing"), Some((5, 3)));
        assert_eq!(locate_key(t, "fluid.density"), Some((2, 3)));
        assert_eq!(locate_key(t, "numerics.cfl"), Some((3, 1)));
        assert_eq!(locate_key(t, "run.t_end"), None);
    }

    #[test]
    fn finds_values() {
        let t = "fluid:\n  density:   1  # kg/m^3\nnumerics:\n  spacing: 0.01\n";
        assert_eq!(locate_value(t, "fluid.density"), Some((2, 14)));
        assert_eq!(locate_value(t, "numerics.spacing"), Some((4, 12)));
        assert_eq!(locate_value(t, "numerics"), Some((3, 1)));
    }

    #[test]
    fn keys_at_lines() {
        let t = "name: x\nfluid:\n  density: 1\n\n  viscosity: 2\noutput:\n  times:\n    - 1\n    - 2\nrun:\n";
        assert_eq!(key_at(t, 1), "name");
        assert_eq!(key_at(t, 2), "fluid");
        assert_eq!(key_at(t, 3), "fluid.density");
        assert_eq!(key_at(t, 5), "fluid.viscosity");
        assert_eq!(key_at(t, 8), "output.times");
        assert_eq!(key_at(t, 10), "run");
        assert_eq!(key_at(t, 99), "run");
    }

    #[test]
    fn literal_keys_in_flow_and_block() {
        let t = "set:\n  a.b: 1\nmatrix:\n  scene.slope_deg: [0]\nwith:\n  x: { a.b: 2 }\ncases:\n  c1:\n    set: {}\n";
        assert_eq!(find_key_in(t, "matrix", "scene.slope_deg"), Some((4, 3)));
        assert_eq!(find_key_in(t, "with", "a.b"), Some((6, 8)));
        assert_eq!(find_key_in(t, "set", "a.b"), Some((2, 3)));
        assert_eq!(find_key_in(t, "nowhere", "a.b"), Some((2, 3)));
        assert_eq!(section_line(t, "cases"), Some(7));
        assert_eq!(find_entry_after(t, 7, "c1"), Some((8, 3)));
        assert_eq!(find_entry_after(t, 8, "c1"), None);
    }
}
