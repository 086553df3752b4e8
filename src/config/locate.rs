//! Find where a dotted key sits in a block-style YAML text, for error messages.

/// 1-based (line, column) of the key `path` (e.g. `numerics.spacing`) in `text`, if it is written
/// there in block style. Returns the parent's position when the key itself is absent.
pub fn locate_key(text: &str, path: &str) -> Option<(u64, u64)> {
    let want: Vec<&str> = path.split('.').collect();
    let mut stack: Vec<(usize, String)> = Vec::new();
    let mut best: Option<(usize, (u64, u64))> = None;
    for (ln, raw) in text.lines().enumerate() {
        let line = raw.split(" #").next().unwrap_or("");
        let trimmed = line.trim_start();
        if trimmed.is_empty() || trimmed.starts_with('#') || trimmed.starts_with("- ") {
            continue;
        }
        let indent = line.len() - trimmed.len();
        let Some((key, _)) = trimmed.split_once(':') else {
            continue;
        };
        let key = key.trim().trim_matches('"').trim_matches('\'');
        if key.is_empty() || key.contains(' ') {
            continue;
        }
        while stack.last().is_some_and(|(i, _)| *i >= indent) {
            stack.pop();
        }
        stack.push((indent, key.to_string()));
        let depth = stack.len();
        if depth <= want.len() && stack.iter().zip(&want).all(|((_, k), w)| k == w) {
            let pos = (ln as u64 + 1, indent as u64 + 1);
            if depth == want.len() {
                return Some(pos);
            }
            if best.is_none_or(|(d, _)| depth > d) {
                best = Some((depth, pos));
            }
        }
    }
    best.map(|(_, p)| p)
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
}
