//! "Did you mean ...?": the candidates closest to a misspelt name by edit distance.

/// The candidates nearest to `name` by edit distance (ignoring case), at most three, all at
/// the smallest distance found and within a small limit; ties keep the candidates' order.
pub(crate) fn closest<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Vec<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    let lower = name.to_lowercase();
    let scored: Vec<(usize, &str)> = candidates
        .into_iter()
        .filter(|c| *c != name)
        .map(|c| (edit_distance(&lower, &c.to_lowercase()), c))
        .filter(|(d, _)| *d <= limit)
        .collect();
    let Some(best) = scored.iter().map(|(d, _)| *d).min() else {
        return Vec::new();
    };
    let mut out: Vec<&str> = Vec::new();
    for (d, c) in scored {
        if d == best && !out.contains(&c) && out.len() < 3 {
            out.push(c);
        }
    }
    out
}

/// ` (did you mean `a` or `b`?)` for the closest candidates, or nothing.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let found = closest(name, candidates);
    match found.as_slice() {
        [] => String::new(),
        [one] => format!(" (did you mean `{one}`?)"),
        many => {
            let quoted: Vec<String> = many.iter().map(|c| format!("`{c}`")).collect();
            format!(" (did you mean {}?)", quoted.join(" or "))
        }
    }
}

/// Edit distance over characters: insertions, deletions, substitutions and swaps of two
/// neighbours each count 1 (optimal string alignment).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // d[i][j]: distance between the first i chars of a and the first j chars of b.
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_matches_hand_counts() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("theta", "thta"), 1);
        assert_eq!(edit_distance("same", "same"), 0);
        assert_eq!(edit_distance("bsae", "base"), 1);
    }

    #[test]
    fn closest_prefers_smaller_distance_and_skips_far_names() {
        assert_eq!(closest("thta", ["beta", "theta", "phi"]), vec!["theta"]);
        assert_eq!(closest("mm", ["m", "l", "tau"]), vec!["m"]);
        assert_eq!(closest("X", ["x", "y", "z"]), vec!["x"]);
        assert_eq!(closest("q55_dot", ["q1_dot", "q5_dot"]), vec!["q5_dot"]);
        assert!(closest("gravity", ["m", "l"]).is_empty());
    }

    #[test]
    fn did_you_mean_lists_several() {
        assert_eq!(
            did_you_mean("l", ["l1", "l2"]),
            " (did you mean `l1` or `l2`?)"
        );
        assert_eq!(did_you_mean("zzz", ["a"]), "");
    }
}
