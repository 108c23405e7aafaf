//! Command files for the example tasks the RV-M1 can do: snapshots, byte
//! for byte determinism, the header's hash and the per-subtask comments
//! checked against the script itself.

mod common;

use phd_targets::movemaster::fnv::fnv1a_64;

/// The examples the RV-M1 with its profile can do (corner is not: its
/// stiffness bounds exclude the wrist, see tests/diagnostics.rs).
const DOABLE: [&str; 3] = ["lid_on_box", "obstacles2d", "obstacles3d"];

#[test]
fn fnv1a_64_matches_the_published_vectors() {
    // Test vectors of the FNV reference (Fowler/Noll/Vo, isthe.com/chongo/tech/comp/fnv).
    assert_eq!(fnv1a_64(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a_64(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a_64(b"foobar"), 0x8594_4171_f739_67e8);
}

#[test]
fn example_command_files() {
    for name in DOABLE {
        let file = common::build_example(name).unwrap_or_else(|ds| {
            let text = common::read(&format!("examples/tasks/{name}.phd"));
            panic!("{}", common::rendered(name, &text, &ds))
        });
        insta::assert_snapshot!(format!("{name}.mvm"), file);
    }
}

#[test]
fn generation_is_deterministic_byte_for_byte() {
    for name in DOABLE {
        let a = common::build_example(name).expect("builds");
        let b = common::build_example(name).expect("builds");
        assert_eq!(a.as_bytes(), b.as_bytes(), "{name}");
    }
}

#[test]
fn header_names_the_script_and_its_hash() {
    for name in DOABLE {
        let text = common::read(&format!("examples/tasks/{name}.phd"));
        let file = common::build_example(name).expect("builds");
        let expected = format!(
            "; source: {name}.phd (fnv1a-64 {:016x})",
            fnv1a_64(text.as_bytes())
        );
        assert_eq!(file.lines().nth(1), Some(expected.as_str()));
        // A one-character edit changes the hash.
        let edited = text.replacen("speed", "speed ", 1);
        let other = common::build_text(&format!("{name}.phd"), &edited, &common::profile())
            .expect("builds");
        assert_ne!(other.lines().nth(1), file.lines().nth(1));
    }
}

#[test]
fn one_comment_per_subtask_points_at_its_line_in_the_script() {
    for name in DOABLE {
        let text = common::read(&format!("examples/tasks/{name}.phd"));
        let script: Vec<&str> = text.lines().collect();
        let file = common::build_example(name).expect("builds");
        let subtasks: Vec<&str> = script
            .iter()
            .filter_map(|l| l.trim().strip_prefix("guarded "))
            .filter_map(|l| l.split_whitespace().next())
            .collect();
        let comments: Vec<&str> = file
            .lines()
            .filter(|l| l.starts_with("; subtask "))
            .collect();
        assert_eq!(comments.len(), subtasks.len(), "{name}");
        for (c, sub) in comments.iter().zip(&subtasks) {
            // `; subtask NAME (FILE:LINE)`
            let (head, rest) = c.split_once(" (").expect("comment shape");
            assert_eq!(head, format!("; subtask {sub}"));
            let line: usize = rest
                .trim_end_matches(')')
                .rsplit(':')
                .next()
                .and_then(|n| n.parse().ok())
                .expect("line number");
            assert!(
                script[line - 1]
                    .trim()
                    .starts_with(&format!("guarded {sub} ")),
                "{name}: line {line} is `{}`",
                script[line - 1]
            );
        }
    }
}

#[test]
fn program_lines_are_numbered_from_one_without_gaps() {
    for name in DOABLE {
        let file = common::build_example(name).expect("builds");
        let numbers: Vec<u32> = file
            .lines()
            .skip_while(|l| *l != "; program")
            .filter(|l| !l.starts_with(';'))
            .map(|l| {
                l.split(' ')
                    .next()
                    .and_then(|n| n.parse().ok())
                    .expect("numbered")
            })
            .collect();
        let expected: Vec<u32> = (1..=numbers.len() as u32).collect();
        assert_eq!(numbers, expected, "{name}");
    }
}

#[test]
fn holding_still_lowers_to_a_timer_only_when_the_profile_enables_ti() {
    let text = "task hold_still {\n  robot rv_m1\n  tool gripper at [0, 0, 110] mm\n\n  supervise {\n    force < 20 N\n    speed < 100 mm/s\n  }\n\n  guarded settle {\n    until time >= 2.5 s\n  }\n}\n";
    let mut profile = common::profile();
    // Shipped profile: TI is unverified and not enabled.
    let ds = common::build_text("wait.phd", text, &profile).expect_err("needs TI");
    assert!(
        ds.iter()
            .filter(|d| d.severity == phd_compiler::diagnostics::Severity::Error)
            .all(|d| d.code == phd_compiler::Code::UnverifiedCommand),
        "{:?}",
        ds.iter().map(|d| d.code.id()).collect::<Vec<_>>()
    );
    profile.commands.unverified.push("TI".into());
    let file = common::build_text("wait.phd", text, &profile).expect("builds");
    // TI counts tenths of a second (MOVEMASTER.md §2): 2.5 s is TI 25.
    assert!(file.lines().any(|l| l.ends_with(" TI 25")), "{file}");
}

/// The source map beside each file: every `PD` and every `TB` of the file
/// is in it, and each points at the script line of what it stands for (a
/// point of the subtask's motion, its `until`, its comply block's force),
/// read back from the script's own text.
#[test]
fn source_map_links_every_position_and_test_to_its_script_line() {
    for form in ["unrolled", "repeat"] {
        for name in DOABLE {
            let text = common::read(&format!("examples/tasks/{name}.phd"));
            let script: Vec<&str> = text.lines().collect();
            let mut profile = common::profile();
            profile.guarded.lowering = match form {
                "unrolled" => phd_targets::profile::StepLowering::Unrolled,
                _ => phd_targets::profile::StepLowering::Repeat,
            };
            let built =
                common::built_text(&format!("{name}.phd"), &text, &profile).expect("builds");
            let map: Vec<Vec<&str>> = built
                .map
                .lines()
                .filter(|l| !l.starts_with(';'))
                .map(|l| l.split('\t').collect())
                .collect();
            let wanted: Vec<String> = built
                .file
                .lines()
                .filter_map(|l| {
                    if l.starts_with("PD ") {
                        l.split(',').next().map(str::to_string)
                    } else {
                        l.contains(" TB ").then(|| l.to_string())
                    }
                })
                .collect();
            if form == "repeat" {
                insta::assert_snapshot!(format!("{name}.mvm.map"), built.map);
            }
            let listed: Vec<&str> = map.iter().map(|e| e[0]).collect();
            for w in &wanted {
                assert!(
                    listed.contains(&w.as_str()),
                    "{name} {form}: `{w}` not in the map"
                );
            }
            for e in &map {
                let (file, line) = e[1].split_once(':').expect("FILE:LINE");
                assert_eq!(file, format!("{name}.phd"));
                let line: usize = line.parse().expect("line");
                let statement = script[line - 1].trim();
                assert!(
                    statement.starts_with(e[2].split(' ').next().unwrap_or("?")),
                    "{name}: {e:?} vs `{statement}`"
                );
                let expected: &[&str] = if e[0].starts_with("PD") {
                    &["path", "move to", "["]
                } else if e[0].contains(" TB ") {
                    &["until", "force", "or"]
                } else {
                    &["until", "guarded", "or", "force"]
                };
                assert!(
                    expected.iter().any(|k| statement.starts_with(k)),
                    "{name} {form}: {e:?} links to `{statement}`"
                );
            }
        }
    }
}
