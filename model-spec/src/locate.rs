//! Where a field path (`parameters[3].unit`) stands in a JSON text: the line and column of its
//! value, for messages about a value that validation (which sees only the parsed spec) found
//! wrong.

use crate::excerpt::line_column;

/// The 1-based line and column of the value at `path` in the JSON `text`, or `None` when the
/// text has no such value (or is not JSON this small scanner follows).
pub(crate) fn locate(text: &str, path: &str) -> Option<(usize, usize)> {
    let chars: Vec<char> = text.chars().collect();
    let mut at = skip_space(&chars, 0);
    for step in steps(path)? {
        at = match step {
            Step::Key(key) => member(&chars, at, &key)?,
            Step::Index(i) => element(&chars, at, i)?,
        };
    }
    Some(line_column(text, at))
}

enum Step {
    Key(String),
    Index(usize),
}

/// `a.b[2].c` as keys and indices.
fn steps(path: &str) -> Option<Vec<Step>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, rest) = part.split_once('[').unwrap_or((part, ""));
        if !key.is_empty() {
            out.push(Step::Key(key.to_string()));
        }
        for index in rest.split('[').filter(|s| !s.is_empty()) {
            out.push(Step::Index(index.strip_suffix(']')?.parse().ok()?));
        }
    }
    Some(out)
}

fn skip_space(c: &[char], mut at: usize) -> usize {
    while c.get(at).is_some_and(|c| c.is_whitespace()) {
        at += 1;
    }
    at
}

/// The position after the JSON value starting at `at`.
fn skip_value(c: &[char], at: usize) -> Option<usize> {
    match c.get(at)? {
        '"' => skip_string(c, at),
        open @ ('{' | '[') => {
            let close = if *open == '{' { '}' } else { ']' };
            let mut i = skip_space(c, at + 1);
            if c.get(i) == Some(&close) {
                return Some(i + 1);
            }
            loop {
                if *open == '{' {
                    i = skip_space(c, skip_string(c, i)?);
                    if c.get(i) != Some(&':') {
                        return None;
                    }
                    i = skip_space(c, i + 1);
                }
                i = skip_space(c, skip_value(c, i)?);
                match c.get(i)? {
                    ',' => i = skip_space(c, i + 1),
                    x if *x == close => return Some(i + 1),
                    _ => return None,
                }
            }
        }
        _ => {
            let mut i = at;
            while c
                .get(i)
                .is_some_and(|c| !matches!(c, ',' | '}' | ']') && !c.is_whitespace())
            {
                i += 1;
            }
            (i > at).then_some(i)
        }
    }
}

/// The position after the string starting at `at`.
fn skip_string(c: &[char], at: usize) -> Option<usize> {
    if c.get(at) != Some(&'"') {
        return None;
    }
    let mut i = at + 1;
    loop {
        match c.get(i)? {
            '\\' => i += 2,
            '"' => return Some(i + 1),
            _ => i += 1,
        }
    }
}

/// The start of the value of `key` in the object at `at`.
fn member(c: &[char], at: usize, key: &str) -> Option<usize> {
    if c.get(at) != Some(&'{') {
        return None;
    }
    let mut i = skip_space(c, at + 1);
    while c.get(i) == Some(&'"') {
        let end = skip_string(c, i)?;
        let name: String = c[i + 1..end - 1].iter().collect();
        i = skip_space(c, end);
        if c.get(i) != Some(&':') {
            return None;
        }
        let value = skip_space(c, i + 1);
        if name == key {
            return Some(value);
        }
        i = skip_space(c, skip_value(c, value)?);
        if c.get(i) != Some(&',') {
            return None;
        }
        i = skip_space(c, i + 1);
    }
    None
}

/// The start of element `index` of the array at `at`.
fn element(c: &[char], at: usize, index: usize) -> Option<usize> {
    if c.get(at) != Some(&'[') {
        return None;
    }
    let mut i = skip_space(c, at + 1);
    for _ in 0..index {
        i = skip_space(c, skip_value(c, i)?);
        if c.get(i) != Some(&',') {
            return None;
        }
        i = skip_space(c, i + 1);
    }
    (c.get(i) != Some(&']')).then_some(i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_values_by_keys_and_indices() {
        let text = "{\n  \"a\": [1, {\"x\": \"q\\\"\"}, {\"u\": [true, \"m\"]}],\n  \"b\": 2\n}";
        assert_eq!(locate(text, "b"), Some((3, 8)));
        assert_eq!(locate(text, "a[0]"), Some((2, 9)));
        assert_eq!(locate(text, "a[2].u[1]"), Some((2, 39)));
        assert_eq!(locate(text, "a[1].x"), Some((2, 18)));
    }

    #[test]
    fn a_path_the_text_does_not_have_is_none() {
        let text = r#"{"a": [1, 2], "b": {"c": 3}}"#;
        for path in ["z", "a[2]", "b.d", "a.c", "b[0]", "a[x]"] {
            assert_eq!(locate(text, path), None, "{path}");
        }
        assert_eq!(locate("{\"a\" 1}", "a"), None);
    }
}
