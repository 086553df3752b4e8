//! Find where a dotted key sits in a block-style YAML text, for error messages, and the other way
//! round: which key a (line, column) reported by the parser belongs to.

/// One `key:` entry of a block mapping, as read from one line.
struct Entry<'a> {
    indent: usize,
    key: &'a str,
    /// 0-based column of the value on the same line, if there is one.
    value_col: Option<usize>,
}

/// The part of a line before a comment (` #`), and the entry it holds, if any.
fn entry(raw: &str) -> Option<Entry<'_>> {
    let line = raw.split(" #").next().unwrap_or("");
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
}
