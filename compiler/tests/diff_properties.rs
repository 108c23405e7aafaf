//! Properties of `phd diff` over every example script: no diff against
//! itself or its reprint; every hand edit that the lowered plan sees (or
//! that breaks the check) shows in the diff; comments are no change;
//! structural edits (swap, removal, rename) are named as such.

use phd_compiler::diff::{diff, Status};
use phd_compiler::plan::{lower, Plan, Source, Step};
use std::path::{Path, PathBuf};

fn case_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/diff")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn scripts() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for dir in [root.join("../examples/tasks"), case_dir()] {
        for entry in std::fs::read_dir(&dir).expect("script folder") {
            let path = entry.expect("entry").path();
            if path.extension().is_some_and(|e| e == "phd") {
                out.push((path.display().to_string(), read(&path)));
            }
        }
    }
    out.sort();
    assert!(out.len() >= 4 + 2 * 6);
    out
}

#[test]
fn a_script_and_its_reprint_have_no_diff() {
    for (name, a) in scripts() {
        let d = diff(&a, &a).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        assert!(d.is_empty(), "{name} against itself: {d:#?}");
        let printed = phd_compiler::printer::print(&phd_compiler::parse(&a).file);
        assert_ne!(
            printed,
            a.replace("\r\n", "\n") + "x",
            "printing is not the identity"
        );
        for (x, y) in [(&a, &printed), (&printed, &a)] {
            let d = diff(x, y).unwrap_or_else(|e| panic!("{name}: {e:?}"));
            assert!(d.is_empty(), "{name} against print(parse(it)): {d:#?}");
        }
    }
}

/// The plan with source positions removed: what the robot would do.
fn robot_view(mut plan: Plan) -> String {
    for step in &mut plan.steps {
        match step {
            Step::Subtask(s) => {
                s.source = Source {
                    line: 0,
                    start: 0,
                    end: 0,
                }
            }
            Step::Grip { source, .. } => {
                *source = Source {
                    line: 0,
                    start: 0,
                    end: 0,
                }
            }
        }
    }
    format!("{plan:?}")
}

/// Splits text into numbers and the rest, for a comparison that forgives
/// float rounding (0.07 m/s is 70.00000000000001 mm/s).
fn tokens(text: &str) -> Vec<Result<f64, String>> {
    let mut out: Vec<Result<f64, String>> = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        let number_len = rest
            .char_indices()
            .take_while(|&(i, c)| {
                c.is_ascii_digit()
                    || c == '.'
                    || (i == 0 && c == '-')
                    || ((c == 'e' || c == '-') && i > 0)
            })
            .last()
            .map_or(0, |(i, c)| i + c.len_utf8());
        match rest[..number_len].parse::<f64>() {
            Ok(v) if number_len > 0 => {
                out.push(Ok(v));
                rest = &rest[number_len..];
            }
            _ => {
                let c = rest.chars().next().map_or(1, char::len_utf8);
                match out.last_mut() {
                    Some(Err(s)) => s.push_str(&rest[..c]),
                    _ => out.push(Err(rest[..c].to_string())),
                }
                rest = &rest[c..];
            }
        }
    }
    out
}

fn same_plan(a: &str, b: &str) -> bool {
    let (ta, tb) = (tokens(a), tokens(b));
    ta.len() == tb.len()
        && ta.iter().zip(&tb).all(|(x, y)| match (x, y) {
            (Ok(x), Ok(y)) => (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1.0),
            (Err(x), Err(y)) => x == y,
            _ => false,
        })
}

/// Byte ranges of number literals outside comments and names.
fn numbers(source: &str) -> Vec<std::ops::Range<usize>> {
    let bytes = source.as_bytes();
    let (mut out, mut i) = (Vec::new(), 0);
    while i < bytes.len() {
        if source[i..].starts_with("//") {
            i += source[i..].find('\n').unwrap_or(source.len() - i);
        } else if source[i..].starts_with("/*") {
            i += source[i..].find("*/").map_or(source.len() - i, |k| k + 2);
        } else if bytes[i].is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'))
        {
            let start = if i > 0 && bytes[i - 1] == b'-' {
                i - 1
            } else {
                i
            };
            while i < bytes.len()
                && (bytes[i].is_ascii_digit() || bytes[i] == b'.' || bytes[i] == b'e')
            {
                i += 1;
            }
            out.push(start..i);
        } else {
            i += 1;
        }
    }
    out
}

/// Hand edits of a script: every number changed, every unit swapped for
/// another of its dimension, every comparison flipped, every line deleted,
/// every two neighbouring lines swapped.
fn edits(source: &str) -> Vec<String> {
    let mut out = Vec::new();
    for r in numbers(source) {
        let v: f64 = source[r.clone()].parse().unwrap_or(0.0);
        out.push(format!(
            "{}{}{}",
            &source[..r.start],
            v * 1.5 + 1.0,
            &source[r.end..]
        ));
    }
    for (from, to) in [
        (" mm", " m"),
        (" N/mm", " N/m"),
        (" mm/s", " m/s"),
        (" deg", " rad"),
        (" > ", " >= "),
        (" <= ", " < "),
        (" >= ", " > "),
    ] {
        for (at, _) in source.match_indices(from) {
            let end = at + from.len();
            // Whole words only: ` mm` must not be the start of ` mm/s`.
            if source[end..].starts_with(|c: char| c.is_alphanumeric() || c == '/') {
                continue;
            }
            out.push(format!("{}{to}{}", &source[..at], &source[end..]));
        }
    }
    let lines: Vec<&str> = source.lines().collect();
    for k in 0..lines.len() {
        let mut l = lines.clone();
        l.remove(k);
        out.push(l.join("\n"));
        if k + 1 < lines.len() {
            let mut l = lines.clone();
            l.swap(k, k + 1);
            out.push(l.join("\n"));
        }
    }
    out
}

/// The diff misses nothing the lowered plan sees: whenever an edit changes
/// the plan, or makes the script fail its checks, the diff is not empty.
#[test]
fn every_edit_the_plan_sees_is_in_the_diff() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/tasks");
    let (mut plan_changed, mut broke, mut parsed) = (0, 0, 0);
    for name in ["corner", "lid_on_box", "obstacles2d", "obstacles3d"] {
        let a = read(&root.join(format!("{name}.phd")));
        let plan_a = lower(&phd_compiler::parse(&a).file, &a).map(robot_view);
        let plan_a = plan_a.unwrap_or_else(|e| panic!("{name} does not lower: {e}"));
        for b in edits(&a) {
            let parsed_b = phd_compiler::parse(&b);
            if !parsed_b.diagnostics.is_empty() {
                continue;
            }
            parsed += 1;
            let d = diff(&a, &b).unwrap_or_else(|e| panic!("{name}: {e:?}\n{b}"));
            match lower(&parsed_b.file, &b) {
                Ok(plan_b) => {
                    if !same_plan(&plan_a, &robot_view(plan_b)) {
                        plan_changed += 1;
                        assert!(
                            !d.is_empty(),
                            "{name}: the plan changed, the diff is empty:\n{b}"
                        );
                    }
                }
                Err(_) => {
                    broke += 1;
                    assert!(
                        !d.new_diagnostics.is_empty()
                            || d.subtasks.iter().any(|s| !s.new_diagnostics.is_empty()),
                        "{name}: the edit breaks the check, the diff shows no new diagnostic:\n{b}"
                    );
                }
            }
        }
    }
    eprintln!("{parsed} edits parsed: {plan_changed} changed the plan, {broke} broke the check");
    assert!(
        plan_changed >= 300 && broke >= 20,
        "too few edits exercised: {plan_changed} / {broke}"
    );
}

/// Comments anywhere between statements, and at the end of any line, are
/// no change.
#[test]
fn comments_alone_are_no_change() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/tasks");
    for name in ["corner", "lid_on_box", "obstacles2d", "obstacles3d"] {
        let a = read(&root.join(format!("{name}.phd")));
        let lines: Vec<&str> = a.lines().collect();
        for k in 0..lines.len() {
            let mut above = lines.clone();
            above.insert(k, "// a reviewer's note");
            let mut after = lines.clone();
            let with = format!("{} /* checked */", lines[k]);
            after[k] = &with;
            for b in [above.join("\n"), after.join("\n")] {
                if !phd_compiler::parse(&b).diagnostics.is_empty() {
                    continue;
                }
                let d = diff(&a, &b).unwrap_or_else(|e| panic!("{name}: {e:?}"));
                assert!(d.is_empty(), "{name}, comment at line {}: {d:#?}", k + 1);
            }
        }
    }
}

/// Subtasks swapped, deleted or renamed in the tree: the diff names the
/// structural edit and nothing else about the subtask.
#[test]
fn structural_edits_are_named() {
    use phd_compiler::syntax::ast::TaskItem;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/tasks");
    for name in ["corner", "lid_on_box", "obstacles2d", "obstacles3d"] {
        let a = read(&root.join(format!("{name}.phd")));
        let file = phd_compiler::parse(&a).file;
        let Some(task) = &file.task else {
            panic!("{name}: no task")
        };
        let guarded: Vec<usize> = (0..task.body.items.len())
            .filter(|&k| matches!(task.body.items[k].kind, TaskItem::Guarded(_)))
            .collect();
        let edited = |edit: &dyn Fn(&mut Vec<phd_compiler::syntax::ast::Item<TaskItem>>)| {
            let mut f = file.clone();
            if let Some(t) = &mut f.task {
                edit(&mut t.body.items);
            }
            let b = phd_compiler::printer::print(&f);
            diff(&a, &b).unwrap_or_else(|e| panic!("{name}: {e:?}"))
        };
        for (x, &i) in guarded.iter().enumerate() {
            for &j in &guarded[x + 1..] {
                let d = edited(&|items| items.swap(i, j));
                assert!(
                    d.subtasks.iter().any(|s| s.moved.is_some()),
                    "{name}: swap {i} {j}: {d:#?}"
                );
                assert!(
                    d.subtasks.iter().all(|s| s.status == Status::Matched
                        && s.changes.is_empty()
                        && s.renamed_from.is_none()),
                    "{name}: swap {i} {j}: {d:#?}"
                );
            }
            let d = edited(&|items| {
                items.remove(i);
            });
            assert_eq!(d.subtasks.len(), 1, "{name}: remove {i}: {d:#?}");
            assert_eq!(d.subtasks[0].status, Status::Removed);
            let d = edited(&|items| {
                if let TaskItem::Guarded(g) = &mut items[i].kind {
                    g.name.name = format!("{}_renamed", g.name.name);
                }
            });
            assert_eq!(d.subtasks.len(), 1, "{name}: rename {i}: {d:#?}");
            let s = &d.subtasks[0];
            assert!(
                s.renamed_from.is_some() && s.changes.is_empty() && s.moved.is_none(),
                "{name}: rename {i}: {d:#?}"
            );
        }
    }
}

/// Two neighbouring subtasks of corner.phd swapped and both renamed: no
/// name and no position pairs them, their content does.
#[test]
fn renamed_and_swapped_subtasks_pair_by_content() {
    use phd_compiler::syntax::ast::TaskItem;
    let a = read(&case_dir().join("unit_only.a.phd"));
    let file = phd_compiler::parse(&a).file;
    let items = &file.task.as_ref().expect("task").body.items;
    let guarded: Vec<usize> = (0..items.len())
        .filter(|&k| matches!(items[k].kind, TaskItem::Guarded(_)))
        .collect();
    for w in guarded.windows(2) {
        let mut f = file.clone();
        let items = &mut f.task.as_mut().expect("task").body.items;
        items.swap(w[0], w[1]);
        for &k in w {
            if let TaskItem::Guarded(g) = &mut items[k].kind {
                g.name.name = format!("{}_2", g.name.name);
            }
        }
        let d = diff(&a, &phd_compiler::printer::print(&f)).expect("diff");
        assert_eq!(d.subtasks.len(), 2, "{d:#?}");
        for s in &d.subtasks {
            assert_eq!(s.status, Status::Matched, "{d:#?}");
            assert_eq!(
                s.renamed_from.as_ref().map(|n| format!("{n}_2")).as_deref(),
                Some(s.name.as_str())
            );
            assert!(s.changes.is_empty(), "{d:#?}");
        }
        assert!(d.subtasks.iter().any(|s| s.moved.is_some()));
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
    /// Random replacements of a span of an example by random script-like
    /// text never make the diff panic, whether the result parses or not.
    #[test]
    fn random_edits_never_panic(
        which in 0usize..4,
        at in 0.0f64..1.0,
        len in 0usize..12,
        text in "[a-z0-9_ ,.\\[\\]{}<>=/-]{0,12}",
    ) {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/tasks");
        let name = ["corner", "lid_on_box", "obstacles2d", "obstacles3d"][which];
        let a = read(&root.join(format!("{name}.phd")));
        let mut start = ((a.len() as f64) * at) as usize;
        while !a.is_char_boundary(start) {
            start -= 1;
        }
        let mut end = (start + len).min(a.len());
        while !a.is_char_boundary(end) {
            end += 1;
        }
        let b = format!("{}{text}{}", &a[..start], &a[end..]);
        let _ = diff(&a, &b);
        let _ = diff(&b, &a);
    }
}
