//! Hand edits of the generated corner script (examples/tasks/corner.phd),
//! as a person reviewing or tuning it would make them: each either checks
//! clean or reports the code that names the mistake, against the RV-M1
//! model the script is written for. The expected codes are those of
//! grammar/LANGUAGE.md's rules, not of what the checker happened to say.

use phd_compiler::check::{check_all, Against};
use phd_compiler::diagnostics::Severity;
use std::path::Path;

fn corner() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/tasks/corner.phd");
    std::fs::read_to_string(path).expect("corner.phd")
}

/// One edit: replace `from` (which must occur) by `to`; `None` expects a
/// clean check (warnings allowed), `Some(code)` an error or warning with it.
struct Edit {
    what: &'static str,
    from: &'static str,
    to: &'static str,
    expect: Option<&'static str>,
}

const fn edit(
    what: &'static str,
    from: &'static str,
    to: &'static str,
    expect: Option<&'static str>,
) -> Edit {
    Edit {
        what,
        from,
        to,
        expect,
    }
}

const SUPERVISE: &str =
    "  supervise {\n    force < 16 N // the largest total force in any demonstration\n    speed < 150 mm/s\n  }\n";

const APPROACH_END: &str =
    "[230, -156, 82]] mm buffer 2.5 mm\n    speed 40 mm/s\n    until force along [0, -0.6, -0.8] > 2.4 N";

const EDITS: &[Edit] = &[
    edit("slower approach", "speed 40 mm/s", "speed 30 mm/s", None),
    edit("speed in m/s", "speed 40 mm/s", "speed 0.04 m/s", None),
    edit("a comment added", "  guarded approach {", "  // checked by hand\n  guarded approach {", None),
    edit("stiffer x on the floor, still within eq. 3.26", "x >= 0.8 N/mm", "x >= 1 N/mm", None),
    edit("threshold lowered, still above steady_max", "> 2.4 N // type 1", "> 2 N // type 1", None),
    edit("nominal force over the limit", "force 8.9 N along normal", "force 30 N along normal", Some("E0309")),
    edit("until threshold over the limit", "> 8.1 N // type 1", "> 30 N // type 1", Some("E0309")),
    edit("speed over the limit", "speed 40 mm/s", "speed 300 mm/s", Some("E0310")),
    edit("supervise deleted", SUPERVISE, "", Some("E0308")),
    edit("until deleted from a move along", "    until distance >= 41 mm\n", "", Some("E0311")),
    edit("speed deleted", "    speed 40 mm/s\n", "", Some("E0311")),
    edit("a target region at the path's end", APPROACH_END, "[230, -156, 82]] mm buffer 2.5 mm\n    speed 40 mm/s\n    until within 2 mm of [230, -156, 82] mm or force along [0, -0.6, -0.8] > 2.4 N", None),
    edit("last path point moved 30 mm, the target not", APPROACH_END, "[260, -156, 82]] mm buffer 2.5 mm\n    speed 40 mm/s\n    until within 2 mm of [230, -156, 82] mm or force along [0, -0.6, -0.8] > 2.4 N", Some("E0312")),
    edit("threshold above transition_min", "> 8.1 N // type 1", "> 9.5 N // type 1", Some("E0313")),
    edit("threshold below steady_max", "> 8.1 N // type 1", "> 6 N // type 1", Some("E0307")),
    edit("evidence deleted", "    evidence {\n      demos 10,\n      misalignment 6 deg,\n      theta_b 20 deg,\n      d 45 mm,\n      f_max 12 N,\n      mu 0.66,\n      detectability 0.2,\n      steady_max 6.2 N,\n      transition_min 8.1 N,\n    }\n", "", Some("E0314")),
    edit("softer x than eq. 3.26 allows", "x >= 0.8 N/mm", "x >= 0.4 N/mm", Some("E0306")),
    edit("stiffer across than eq. 3.33 allows", "across <= 0.64 N/mm", "across <= 2 N/mm", Some("E0306")),
    edit("misalignment edited so a bound breaks", "misalignment 1.5 deg", "misalignment 3 deg", Some("E0306")),
    edit("typo in a keyword", "guarded approach", "guardd approach", Some("E0001")),
    edit("typo in a frame", "comply in surface(normal [0, 0, -1])", "comply in surfce(normal [0, 0, -1])", Some("E0101")),
    edit("unknown unit", "speed 40 mm/s", "speed 40 mm/min", Some("E0202")),
    edit("wrong unit", "speed 40 mm/s", "speed 40 mm", Some("E0203")),
    edit("direction not a unit vector", "[0, 1, 0] > 6.2 N", "[0, 2, 0] > 6.2 N", Some("E0301")),
    edit("point out of reach", "[250, -60, 200]", "[900, -60, 200]", Some("E0401")),
    edit("point in the base", "[250, -60, 200]", "[0, 0, 0]", Some("E0406")),
    edit("point below the mounting plane", "[250, -60, 200]", "[250, -60, -400]", Some("E0406")),
    edit("subtask name duplicated", "guarded to_stop", "guarded along_wall", Some("E0102")),
    edit("a workspace around every point", "    speed < 150 mm/s\n", "    speed < 150 mm/s\n    workspace [100, -300, 0] to [400, 300, 300] mm\n", None),
    edit("a workspace the approach leaves", "    speed < 150 mm/s\n", "    speed < 150 mm/s\n    workspace [100, -300, 100] to [400, 300, 300] mm\n", Some("E0321")),
    edit("a workspace written inside out", "    speed < 150 mm/s\n", "    speed < 150 mm/s\n    workspace [400, -300, 0] to [100, 300, 300] mm\n", Some("E0320")),
];

#[test]
fn each_hand_edit_passes_or_reports_its_code() {
    let source = corner();
    let urdf = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../targets/robots/rv_m1.urdf"),
    )
    .expect("urdf");
    let against = Against {
        urdf: Some((&urdf, "rv_m1.urdf", None, None)),
        target: None,
    };
    let mut failures = Vec::new();
    for e in EDITS {
        assert!(
            source.contains(e.from),
            "{}: `{}` not in corner.phd",
            e.what,
            e.from
        );
        let edited = source.replacen(e.from, e.to, 1);
        let diagnostics = check_all(&edited, &against);
        let codes: Vec<&str> = diagnostics.iter().map(|d| d.code.id()).collect();
        let errors: Vec<&str> = diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .map(|d| d.code.id())
            .collect();
        let ok = match e.expect {
            None => errors.is_empty(),
            Some(code) => codes.contains(&code),
        };
        if !ok {
            failures.push(format!(
                "{}: expected {:?}, got {codes:?}",
                e.what, e.expect
            ));
        }
    }
    assert!(EDITS.len() >= 25);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A `}` forgotten in the middle of the file is reported at the `{` it
/// leaves open, not at the end of the file, and once.
#[test]
fn a_forgotten_brace_is_reported_at_its_block() {
    let source = corner();
    let close = "      force 7.4 N along normal // eq. 3.32 with theta_b = 38 deg\n    }\n";
    assert!(source.contains(close));
    let edited = source.replacen(
        close,
        "      force 7.4 N along normal // eq. 3.32 with theta_b = 38 deg\n",
        1,
    );
    let diagnostics = check_all(&edited, &Against::default());
    assert_eq!(diagnostics.len(), 1, "{diagnostics:#?}");
    let at = diagnostics[0].primary_span().start as usize;
    let line = edited[..at].lines().count();
    let opening = edited[..edited
        .find("comply in edge(direction [0.03")
        .expect("along_wall")]
        .lines()
        .count();
    assert_eq!(line, opening, "{}", diagnostics[0].message);
}
