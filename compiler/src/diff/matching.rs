//! Which subtask of the first script is which of the second: by name, then,
//! for the rest, by content (a rename keeps equal or close content), the
//! nearest position first. Matched subtasks out of their relative order
//! moved.

use super::lowered::Plans;
use super::subtask::{compare, Slots};
use super::task::Sub;
use super::{align, Moved, Status, SubtaskDiff};
use std::collections::{BTreeSet, HashMap};

/// The matching, both ways: indices into the two lists of subtasks.
#[derive(Debug)]
pub(super) struct Pairing {
    pub a_to_b: Vec<Option<usize>>,
    pub b_to_a: Vec<Option<usize>>,
}

/// How far apart two subtasks' contents are: the clauses that differ, and
/// the clauses either has. Close means at most half of them differ.
fn distance(a: &Sub<'_>, b: &Sub<'_>) -> (usize, usize) {
    let (sa, sb) = (Slots::of(a.guarded), Slots::of(b.guarded));
    let parts: BTreeSet<_> = compare(&sa, &sb).iter().map(|c| c.part).collect();
    (parts.len(), sa.present(&sb))
}

pub(super) fn pair(a: &[Sub<'_>], b: &[Sub<'_>]) -> Pairing {
    let mut p = Pairing {
        a_to_b: vec![None; a.len()],
        b_to_a: vec![None; b.len()],
    };
    let mut by_name: HashMap<&str, Vec<usize>> = HashMap::new();
    for (j, s) in b.iter().enumerate().rev() {
        by_name.entry(s.name()).or_default().push(j);
    }
    for (i, s) in a.iter().enumerate() {
        if let Some(j) = by_name.get_mut(s.name()).and_then(|js| js.pop()) {
            p.a_to_b[i] = Some(j);
            p.b_to_a[j] = Some(i);
        }
    }
    let unmatched = |p: &Pairing| {
        let ua: Vec<usize> = (0..a.len()).filter(|&i| p.a_to_b[i].is_none()).collect();
        let ub: Vec<usize> = (0..b.len()).filter(|&j| p.b_to_a[j].is_none()).collect();
        (ua, ub)
    };
    // By position first: the k-th unnamed-matched subtask of each script,
    // when close. A rename in place pairs here, in linear time.
    let (ua, ub) = unmatched(&p);
    for (&i, &j) in ua.iter().zip(&ub) {
        let (differ, present) = distance(&a[i], &b[j]);
        if 2 * differ <= present {
            p.a_to_b[i] = Some(j);
            p.b_to_a[j] = Some(i);
        }
    }
    // Then every remaining pair, closest content and position first; past
    // MAX_PAIRS comparisons the rest stay added and removed.
    const MAX_PAIRS: usize = 40_000;
    let (ua, ub) = unmatched(&p);
    let mut candidates = Vec::new();
    if ua.len() * ub.len() <= MAX_PAIRS {
        for &i in &ua {
            for &j in &ub {
                let (differ, present) = distance(&a[i], &b[j]);
                if 2 * differ <= present {
                    candidates.push((differ, i.abs_diff(j), i, j));
                }
            }
        }
    }
    candidates.sort_unstable();
    for (_, _, i, j) in candidates {
        if p.a_to_b[i].is_none() && p.b_to_a[j].is_none() {
            p.a_to_b[i] = Some(j);
            p.b_to_a[j] = Some(i);
        }
    }
    p
}

/// The subtasks with a difference, in the second script's order; a removed
/// subtask follows the one that came before it in the first script.
pub(super) fn subtask_diffs(
    a: &[Sub<'_>],
    b: &[Sub<'_>],
    p: &Pairing,
    plans: &Plans,
) -> Vec<SubtaskDiff> {
    let matched: Vec<(usize, usize)> = p
        .a_to_b
        .iter()
        .enumerate()
        .filter_map(|(i, j)| j.map(|j| (i, j)))
        .collect();
    let order: Vec<usize> = matched.iter().map(|m| m.1).collect();
    let in_place: BTreeSet<usize> = align::longest_increasing(&order)
        .into_iter()
        .map(|k| matched[k].1)
        .collect();
    let mut keyed: Vec<(usize, SubtaskDiff)> = Vec::new();
    for (j, sb) in b.iter().enumerate() {
        let slots_b = Slots::of(sb.guarded);
        let diff = match p.b_to_a[j] {
            None => SubtaskDiff {
                name: sb.name().to_string(),
                status: Status::Added,
                renamed_from: None,
                moved: None,
                changes: compare(&Slots::default(), &slots_b),
                new_diagnostics: Vec::new(),
                resolved_diagnostics: Vec::new(),
            },
            Some(i) => {
                let sa = &a[i];
                let changes = plans.drop_notation(i, j, compare(&Slots::of(sa.guarded), &slots_b));
                SubtaskDiff {
                    name: sb.name().to_string(),
                    status: Status::Matched,
                    renamed_from: (sa.name() != sb.name()).then(|| sa.name().to_string()),
                    moved: (!in_place.contains(&j)).then_some(Moved {
                        from: i + 1,
                        to: j + 1,
                    }),
                    changes,
                    new_diagnostics: Vec::new(),
                    resolved_diagnostics: Vec::new(),
                }
            }
        };
        keyed.push((2 * (j + 1), diff));
    }
    for (i, sa) in a.iter().enumerate().filter(|(i, _)| p.a_to_b[*i].is_none()) {
        // After the second-script place of the nearest earlier matched subtask.
        let after = (0..i).rev().find_map(|k| p.a_to_b[k]).map_or(0, |j| j + 1);
        keyed.push((
            2 * after + 1,
            SubtaskDiff {
                name: sa.name().to_string(),
                status: Status::Removed,
                renamed_from: None,
                moved: None,
                changes: Vec::new(),
                new_diagnostics: Vec::new(),
                resolved_diagnostics: Vec::new(),
            },
        ));
    }
    keyed.sort_by_key(|k| k.0);
    keyed.into_iter().map(|k| k.1).collect()
}

/// A subtask entry says something: it is not an unchanged, unmoved match.
pub(super) fn worth_listing(d: &SubtaskDiff) -> bool {
    d.status != Status::Matched
        || d.renamed_from.is_some()
        || d.moved.is_some()
        || !d.changes.is_empty()
        || !d.new_diagnostics.is_empty()
        || !d.resolved_diagnostics.is_empty()
}
