//! `phd diff` over pairs of scripts: tests/cases/diff/<name>.a.phd (before a
//! hand edit) and <name>.b.phd (after), each made from an example task by
//! one kind of edit. The snapshot holds the line diff of the two files and
//! the semantic diff, side by side; each pair also states what a reviewer
//! must be told, independently of the snapshot.

use phd_compiler::diff::{diff, render_text, Diff, Part, Status};
use std::path::{Path, PathBuf};

fn case_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/diff")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn pair_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(case_dir())
        .expect("cases/diff")
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_suffix(".a.phd").map(str::to_string)
        })
        .collect();
    names.sort();
    names
}

/// A plain line diff (longest common subsequence), numbered by line of the
/// second file, for the snapshot: what `diff a b` would show a reviewer.
fn line_diff(a: &str, b: &str) -> String {
    let (a, b): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    let mut lcs = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for i in (0..a.len()).rev() {
        for j in (0..b.len()).rev() {
            lcs[i][j] = if a[i] == b[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let (mut i, mut j, mut out) = (0, 0, String::new());
    while i < a.len() || j < b.len() {
        if i < a.len() && j < b.len() && a[i] == b[j] {
            i += 1;
            j += 1;
        } else if j == b.len() || (i < a.len() && lcs[i + 1][j] >= lcs[i][j + 1]) {
            out.push_str(&format!("{:>4} - {}\n", i + 1, a[i]));
            i += 1;
        } else {
            out.push_str(&format!("{:>4} + {}\n", j + 1, b[j]));
            j += 1;
        }
    }
    out
}

fn run(name: &str) -> (String, String, Diff) {
    let dir = case_dir();
    let a = read(&dir.join(format!("{name}.a.phd")));
    let b = read(&dir.join(format!("{name}.b.phd")));
    let d = diff(&a, &b).unwrap_or_else(|e| panic!("{name}: {e:?}"));
    (a, b, d)
}

#[test]
fn pairs_match_their_snapshots() {
    let names = pair_names();
    assert!(names.len() >= 6, "only {} pairs", names.len());
    for name in names {
        let (a, b, d) = run(&name);
        let text = render_text(&d, &format!("{name}.a.phd"), &format!("{name}.b.phd"));
        insta::with_settings!({ snapshot_path => "cases/diff/snapshots", prepend_module_to_snapshot => false, description => name.clone() }, {
            insta::assert_snapshot!(name.clone(), format!("----- line diff -----\n{}\n----- phd diff -----\n{text}", line_diff(&a, &b)));
        });
    }
}

fn subtask<'a>(d: &'a Diff, name: &str) -> &'a phd_compiler::diff::SubtaskDiff {
    d.subtasks
        .iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no entry for `{name}` in {d:#?}"))
}

/// What each pair was made to show, checked on the data, not the text.
#[test]
fn pairs_report_what_they_were_made_for() {
    for name in ["comment_only", "unit_only", "notation_only"] {
        let (_, _, d) = run(name);
        assert!(d.is_empty(), "{name}: {d:#?}");
    }

    let (_, _, d) = run("stiffness_breaks_evidence");
    assert_eq!(d.subtasks.len(), 1);
    let s = subtask(&d, "across_floor");
    assert_eq!(s.changes.len(), 1);
    assert_eq!(s.changes[0].part, Part::Comply);
    assert_eq!(s.changes[0].before.as_deref(), Some("y <= 1.2 N/mm"));
    assert_eq!(s.changes[0].after.as_deref(), Some("y <= 3 N/mm"));
    let codes: Vec<&str> = s.new_diagnostics.iter().map(|f| f.code).collect();
    assert_eq!(codes, ["E0306"]);

    let (_, _, d) = run("evidence_edit_breaks_bound");
    let s = subtask(&d, "across_floor");
    assert_eq!(s.changes[0].what, "evidence f_max");
    let codes: Vec<&str> = s.new_diagnostics.iter().map(|f| f.code).collect();
    assert_eq!(codes, ["E0306"]);
    // eq. 3.29: k_y <= f_max / (2 phi d) = 6 N / (2 * 1.5 deg * 189 mm) = 0.606 N/mm.
    assert!(s.new_diagnostics[0].message.contains("0.606 N/mm"));

    let (_, _, d) = run("evidence_fixed");
    let s = subtask(&d, "across_floor");
    assert!(s.new_diagnostics.is_empty());
    assert_eq!(s.resolved_diagnostics.len(), 1);
    assert_eq!(s.resolved_diagnostics[0].code, "E0306");

    let (_, _, d) = run("until_threshold");
    let s = subtask(&d, "to_side");
    assert_eq!(s.changes.len(), 1);
    assert_eq!(s.changes[0].part, Part::Until);
    assert_eq!(s.new_diagnostics.len(), 1);
    assert_eq!(s.new_diagnostics[0].code, "E0307");
    let s = subtask(&d, "retreat");
    assert_eq!(s.changes.len(), 1);
    assert_eq!(s.changes[0].before, None);
    assert_eq!(s.changes[0].after.as_deref(), Some("time >= 5 s"));

    let (_, _, d) = run("subtask_renamed");
    let s = subtask(&d, "along_end_wall");
    assert_eq!(s.status, Status::Matched);
    assert_eq!(s.renamed_from.as_deref(), Some("along_wall"));
    assert_eq!(s.moved, None);
    assert_eq!(s.changes.len(), 1);
    assert_eq!(s.changes[0].part, Part::Speed);
    assert_eq!(s.changes[0].after.as_deref(), Some("0.03 m/s (= 30 mm/s)"));

    let (_, _, d) = run("subtask_moved");
    assert_eq!(d.subtasks.len(), 1, "{d:#?}");
    let s = &d.subtasks[0];
    assert!(s.moved.is_some() && s.changes.is_empty() && s.renamed_from.is_none());

    let (_, _, d) = run("subtask_added");
    let s = subtask(&d, "retreat");
    assert_eq!(s.status, Status::Added);
    assert_eq!(
        d.task.len(),
        0,
        "grip open still ends the task: {:#?}",
        d.task
    );

    let (_, _, d) = run("subtask_removed");
    assert_eq!(d.subtasks.len(), 1);
    assert_eq!(subtask(&d, "onto_top").status, Status::Removed);

    let (_, _, d) = run("subtask_replaced");
    let status: Vec<(&str, Status)> = d
        .subtasks
        .iter()
        .map(|s| (s.name.as_str(), s.status))
        .collect();
    assert_eq!(
        status,
        [("retreat", Status::Removed), ("lift_clear", Status::Added)]
    );

    let (_, _, d) = run("task_envelope");
    assert!(d.subtasks.is_empty(), "{d:#?}");
    let whats: Vec<&str> = d.task.iter().map(|c| c.what.as_str()).collect();
    assert_eq!(
        whats,
        [
            "robot",
            "tool offset",
            "supervise force",
            "supervise speed",
            "grip"
        ]
    );

    let (_, _, d) = run("recovery_edit");
    let s = subtask(&d, "press");
    let recovery: Vec<(Option<&str>, Option<&str>)> = s
        .changes
        .iter()
        .filter(|c| c.part == Part::Recovery)
        .map(|c| (c.before.as_deref(), c.after.as_deref()))
        .collect();
    assert_eq!(
        recovery,
        [
            (
                Some("retract 8 mm along -normal at 20 mm/s"),
                Some("retract 12 mm along -normal at 0.02 m/s")
            ),
            (None, Some("grip open")),
        ]
    );
    let task: Vec<&str> = d.task.iter().map(|c| c.what.as_str()).collect();
    assert_eq!(task, ["on failure"], "{d:#?}");
    assert_eq!(
        d.task[0].before.as_deref(),
        Some("retract 20 mm along [0, 0, 1] at 30 mm/s")
    );
    let (_, _, d) = run("path_point_moved");
    let s = subtask(&d, "over_obstacle");
    let whats: Vec<&str> = s.changes.iter().map(|c| c.what.as_str()).collect();
    assert_eq!(whats, ["path point 3", "path point 4", "path buffer"]);
}
