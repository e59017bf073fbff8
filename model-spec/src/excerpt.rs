//! Quoting long text in messages: at most about 80 characters around the place a message
//! points at, and the line and column of a character position.

/// How many characters of a formula a message quotes around the place it points at.
const EXCERPT_CHARS: usize = 80;

/// At most about 80 characters of `text` around the character position `at`, with `…` where
/// text was left out, for quoting a long formula in a message.
pub(crate) fn excerpt(text: &str, at: usize) -> String {
    let count = text.chars().count();
    if count <= EXCERPT_CHARS {
        return text.to_string();
    }
    let start = at
        .saturating_sub(EXCERPT_CHARS / 2)
        .min(count - EXCERPT_CHARS);
    let end = start + EXCERPT_CHARS;
    let middle: String = text.chars().skip(start).take(EXCERPT_CHARS).collect();
    format!(
        "{}{middle}{}",
        if start > 0 { "…" } else { "" },
        if end < count { "…" } else { "" }
    )
}

/// The 1-based line and column of the character position `at` in `text`.
pub(crate) fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before: Vec<char> = text.chars().take(at).collect();
    let line = before.iter().filter(|&&c| c == '\n').count() + 1;
    let column = before.iter().rev().take_while(|&&c| c != '\n').count() + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn excerpts_keep_short_text_and_mark_what_they_leave_out() {
        assert_eq!(excerpt("short", 3), "short");
        let long: String = ('a'..='z').cycle().take(200).collect();
        let middle = excerpt(&long, 100);
        assert!(middle.starts_with('…') && middle.ends_with('…'));
        assert_eq!(middle.chars().count(), EXCERPT_CHARS + 2);
        assert!(!excerpt(&long, 0).starts_with('…'));
        assert!(!excerpt(&long, 199).ends_with('…'));
    }

    #[test]
    fn line_and_column_count_characters_from_one() {
        assert_eq!(line_column("ab\ncθd", 5), (2, 3));
        assert_eq!(line_column("abc", 0), (1, 1));
    }
}
