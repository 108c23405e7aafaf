//! "Did you mean": the known word closest to a misspelt one.

/// Edit distance (insertions, deletions, substitutions, and swaps of two
/// neighbours: `untl`, `guardd`, `surfce`, `gaurded` are one edit away).
fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for j in 0..=b.len() {
        d[0][j] = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

/// The candidate nearest `word`, when it is near enough to be a typo: at
/// most one edit for short words, a third of the length for longer ones.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .filter(|c| *c != word)
        .map(|c| (distance(&word.to_lowercase(), &c.to_lowercase()), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_of_the_issue_find_their_word() {
        let words = ["guarded", "until", "surface", "speed", "supervise", "edge"];
        assert_eq!(closest("guardd", words), Some("guarded"));
        assert_eq!(closest("untl", words), Some("until"));
        assert_eq!(closest("surfce", words), Some("surface"));
        assert_eq!(closest("gaurded", words), Some("guarded"));
        assert_eq!(closest("xyz", words), None);
        assert_eq!(closest("mm", ["m", "mm/s", "N"]), Some("m"));
    }
}
