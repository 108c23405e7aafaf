//! Aligning two sequences (path points, grip events) by their longest
//! common subsequence, so that one inserted point reads as one addition and
//! not as every later point changed.

/// One step of an alignment: indices into the first and second sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Edit {
    Same(usize, usize),
    /// An element replaced by another at the same place.
    Changed(usize, usize),
    Removed(usize),
    Added(usize),
}

/// Aligns sequences of lengths `n` and `m`; `eq(i, j)` says whether the
/// i-th of the first equals the j-th of the second. Between two common
/// elements, removals and additions pair up as changes, in order.
pub(super) fn align(n: usize, m: usize, eq: impl Fn(usize, usize) -> bool) -> Vec<Edit> {
    // lcs[i][j]: length of the longest common subsequence of a[i..], b[j..].
    let mut lcs = vec![vec![0u32; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[i][j] = if eq(i, j) {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let mut edits = Vec::new();
    let (mut removed, mut added) = (Vec::new(), Vec::new());
    let flush = |edits: &mut Vec<Edit>, removed: &mut Vec<usize>, added: &mut Vec<usize>| {
        let paired = removed.len().min(added.len());
        for k in 0..paired {
            edits.push(Edit::Changed(removed[k], added[k]));
        }
        edits.extend(removed[paired..].iter().map(|&i| Edit::Removed(i)));
        edits.extend(added[paired..].iter().map(|&j| Edit::Added(j)));
        removed.clear();
        added.clear();
    };
    let (mut i, mut j) = (0, 0);
    while i < n || j < m {
        if i < n && j < m && eq(i, j) && lcs[i][j] == lcs[i + 1][j + 1] + 1 {
            flush(&mut edits, &mut removed, &mut added);
            edits.push(Edit::Same(i, j));
            i += 1;
            j += 1;
        } else if j == m || (i < n && lcs[i + 1][j] >= lcs[i][j + 1]) {
            removed.push(i);
            i += 1;
        } else {
            added.push(j);
            j += 1;
        }
    }
    flush(&mut edits, &mut removed, &mut added);
    edits
}

/// Indices of a longest strictly increasing subsequence of `values`: the
/// matched subtasks that kept their relative order (the rest moved).
pub(super) fn longest_increasing(values: &[usize]) -> Vec<usize> {
    // Patience sorting: tails[k] is the index ending the best run of length k+1.
    let mut tails: Vec<usize> = Vec::new();
    let mut previous = vec![usize::MAX; values.len()];
    for (i, &v) in values.iter().enumerate() {
        let k = tails.partition_point(|&t| values[t] < v);
        if k > 0 {
            previous[i] = tails[k - 1];
        }
        if k == tails.len() {
            tails.push(i);
        } else {
            tails[k] = i;
        }
    }
    let mut run = Vec::new();
    let mut at = tails.last().copied();
    while let Some(i) = at {
        run.push(i);
        at = (previous[i] != usize::MAX).then_some(previous[i]);
    }
    run.reverse();
    run
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edits(a: &str, b: &str) -> Vec<Edit> {
        let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
        align(a.len(), b.len(), |i, j| a[i] == b[j])
    }

    #[test]
    fn one_insertion_is_one_addition() {
        use Edit::*;
        assert_eq!(
            edits("abc", "abxc"),
            [Same(0, 0), Same(1, 1), Added(2), Same(2, 3)]
        );
        assert_eq!(edits("abc", "axc"), [Same(0, 0), Changed(1, 1), Same(2, 2)]);
        assert_eq!(edits("abc", "c"), [Removed(0), Removed(1), Same(2, 0)]);
        assert_eq!(edits("", "ab"), [Added(0), Added(1)]);
    }

    /// Against brute force: the longest increasing subsequence of every
    /// permutation of 0..6 has the length found by trying all subsets.
    #[test]
    fn longest_increasing_matches_brute_force() {
        fn permutations(n: usize) -> Vec<Vec<usize>> {
            if n == 0 {
                return vec![vec![]];
            }
            let mut out = Vec::new();
            for p in permutations(n - 1) {
                for k in 0..=p.len() {
                    let mut q = p.clone();
                    q.insert(k, n - 1);
                    out.push(q);
                }
            }
            out
        }
        for p in permutations(6) {
            let best = (0u32..1 << p.len())
                .filter(|mask| {
                    let picked: Vec<usize> = (0..p.len())
                        .filter(|k| mask & (1 << k) != 0)
                        .map(|k| p[k])
                        .collect();
                    picked.windows(2).all(|w| w[0] < w[1])
                })
                .map(|mask| mask.count_ones())
                .max()
                .unwrap_or(0);
            let run = longest_increasing(&p);
            assert_eq!(run.len() as u32, best, "{p:?}");
            assert!(run.windows(2).all(|w| w[0] < w[1] && p[w[0]] < p[w[1]]));
        }
    }
}
