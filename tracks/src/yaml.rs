//! Finding where a field sits in a YAML text, so that errors found after parsing (a negative
//! friction, too few points) can still name a line and column.
//!
//! serde_yaml reports positions only for syntax and type errors; values that parse but fail
//! validation are located here by walking the text along the field's path. The walk understands
//! block mappings and block sequences (`key:` and `- item`), which is what our files use.

/// One step of a field path: a mapping key or a sequence index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathStep<'a> {
    /// A mapping key.
    Key(&'a str),
    /// A sequence index (0-based).
    Index(usize),
}

/// Parses a dotted path like `barrier.height` or `centreline[3]` into steps.
pub fn parse_path(path: &str) -> Vec<PathStep<'_>> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            steps.push(PathStep::Key(key));
        }
        while let Some(stripped) = rest.strip_prefix('[') {
            let end = stripped.find(']').unwrap_or(stripped.len());
            if let Ok(i) = stripped[..end].parse() {
                steps.push(PathStep::Index(i));
            }
            rest = stripped.get(end + 1..).unwrap_or("");
        }
    }
    steps
}

/// The 1-based (line, column) of the field at `path` in `text`, or of the deepest part of the
/// path that was found; (1, 1) when nothing matches.
pub fn locate(text: &str, path: &str) -> (usize, usize) {
    let lines: Vec<&str> = text.lines().collect();
    let mut found = (1, 1);
    // Search window: lines [from, to) at an indentation deeper than `parent_indent`.
    let mut from = 0usize;
    let mut to = lines.len();
    let mut parent_indent: isize = -1;
    for step in parse_path(path) {
        let mut hit = None;
        match step {
            PathStep::Key(key) => {
                for (i, line) in lines.iter().enumerate().take(to).skip(from) {
                    let trimmed = line.trim_start();
                    let indent = (line.len() - trimmed.len()) as isize;
                    let body = trimmed.trim_start_matches("- ");
                    let indent = indent + (trimmed.len() - body.len()) as isize;
                    if indent > parent_indent
                        && (body.starts_with(&format!("{key}:"))
                            || body.starts_with(&format!("\"{key}\":")))
                    {
                        hit = Some((i, indent as usize));
                        break;
                    }
                    // Inline mapping `{ key: v }` on one line.
                    if let Some(col) = line.find(&format!("{key}:")) {
                        if line[..col].contains('{') {
                            return (i + 1, col + 1);
                        }
                    }
                }
            }
            PathStep::Index(n) => {
                let mut count = 0;
                let mut item_indent = None;
                for (i, line) in lines.iter().enumerate().take(to).skip(from) {
                    let trimmed = line.trim_start();
                    let indent = line.len() - trimmed.len();
                    if trimmed.starts_with("- ") || trimmed == "-" {
                        if item_indent.is_none() {
                            item_indent = Some(indent);
                        }
                        if Some(indent) == item_indent {
                            if count == n {
                                hit = Some((i, indent));
                                break;
                            }
                            count += 1;
                        }
                    }
                }
                if hit.is_none() && from > 0 {
                    // Flow sequence on the key's own line: point at the key.
                    return found;
                }
            }
        }
        match hit {
            Some((line, indent)) => {
                found = (line + 1, indent + 1);
                // The value's block: following lines indented deeper than this one.
                let mut end = line + 1;
                while end < to {
                    let l = lines[end];
                    let t = l.trim_start();
                    if !t.is_empty() && !t.starts_with('#') && (l.len() - t.len()) <= indent {
                        break;
                    }
                    end += 1;
                }
                from = line;
                to = end;
                parent_indent = indent as isize;
                // A list item's own line also holds its first key.
                if matches!(step, PathStep::Index(_)) {
                    parent_indent -= 1;
                } else {
                    from = line + 1;
                }
            }
            None => break,
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name: a\nbarrier:\n  height: 0.5\n  offset: 0.2\npatches:\n  - name: mud\n    friction: -1\n  - name: gravel\n    friction: 0.7\ncentreline:\n  - [0, 0]\n  - [1, 0]\n";

    #[test]
    fn finds_nested_keys_and_items() {
        assert_eq!(locate(TEXT, "barrier.offset"), (4, 3));
        assert_eq!(locate(TEXT, "patches[1].friction"), (9, 5));
        assert_eq!(locate(TEXT, "patches[0].friction"), (7, 5));
        assert_eq!(locate(TEXT, "centreline[1]"), (12, 3));
        assert_eq!(locate(TEXT, "name"), (1, 1));
    }

    #[test]
    fn missing_fields_fall_back_to_the_deepest_match() {
        assert_eq!(locate(TEXT, "barrier.nothing"), (2, 1));
        assert_eq!(locate(TEXT, "nothing"), (1, 1));
    }
}
