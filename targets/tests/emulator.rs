//! The emulator's loader: each hand-made malformed file in
//! tests/cases/emulator breaks one rule, named with its file line in the
//! file's `; expect:` comment; every generated command file is accepted.

mod common;

use phd_targets::movemaster::emulator::{load, Rule};

fn rule(name: &str) -> Rule {
    match name {
        "UnknownCommand" => Rule::UnknownCommand,
        "BadArguments" => Rule::BadArguments,
        "OutOfRange" => Rule::OutOfRange,
        "LineNumber" => Rule::LineNumber,
        "TooManyLines" => Rule::TooManyLines,
        "TooManyPositions" => Rule::TooManyPositions,
        "ImmediateOnly" => Rule::ImmediateOnly,
        "UndefinedPosition" => Rule::UndefinedPosition,
        "UndefinedLine" => Rule::UndefinedLine,
        "Unreachable" => Rule::Unreachable,
        "UnmatchedLoop" => Rule::UnmatchedLoop,
        other => panic!("unknown rule {other}"),
    }
}

#[test]
fn every_malformed_file_is_rejected_at_its_line() {
    let dir = common::root().join("targets/tests/cases/emulator");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("cases")
        .flatten()
        .map(|e| e.path())
        .collect();
    files.sort();
    let mut rules_seen = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).expect("case");
        let name = path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let expect = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("; expect: "))
            .expect("expect line");
        let (line, r) = expect.split_once(' ').expect("`line Rule`");
        let line: usize = line.parse().expect("line");
        let mut profile = common::profile();
        if let Some(n) = text
            .lines()
            .find_map(|l| l.strip_prefix("; profile-program-lines: "))
        {
            profile.memory.program_lines = n.parse().expect("lines");
        }
        let arm = common::arm(110.0);
        let rejections = load(&text, &profile, Some(&arm)).expect_err(&name);
        assert!(
            rejections.iter().all(|x| x.line == line)
                && rejections.iter().any(|x| x.rule == rule(r)),
            "{name}: expected {r} at line {line}, got {rejections:#?}"
        );
        rules_seen.push(rule(r));
    }
    // One file per rule.
    for r in [
        Rule::UnknownCommand,
        Rule::BadArguments,
        Rule::OutOfRange,
        Rule::LineNumber,
        Rule::TooManyLines,
        Rule::TooManyPositions,
        Rule::ImmediateOnly,
        Rule::UndefinedPosition,
        Rule::UndefinedLine,
        Rule::Unreachable,
        Rule::UnmatchedLoop,
    ] {
        assert!(rules_seen.contains(&r), "no case for {r:?}");
    }
}

#[test]
fn every_generated_file_is_accepted() {
    for name in ["lid_on_box", "obstacles2d", "obstacles3d"] {
        let file = common::build_example(name).expect("builds");
        let tool = if name == "lid_on_box" { 110.0 } else { 105.0 };
        let loaded =
            load(&file, &common::profile(), Some(&common::arm(tool))).unwrap_or_else(|r| {
                panic!(
                    "{name}: {}",
                    r.iter()
                        .map(|x| x.to_string())
                        .collect::<Vec<_>>()
                        .join("\n")
                )
            });
        let commands = file.lines().filter(|l| !l.starts_with(';')).count();
        assert_eq!(
            loaded.immediate.len() + loaded.program.len(),
            commands,
            "{name}"
        );
    }
}

#[test]
fn a_valid_hand_written_file_is_accepted() {
    let text = "NW\nTL 110\nPD 1, 300.0, 0.0, 100.0, -90.0, 0.0\n1 SP 3\n2 MS 1, 5, O\n3 DW 0.0, 0.0, -1.0\n4 TB +1, 6\n5 GT 3\n6 ED\n";
    let loaded = load(text, &common::profile(), Some(&common::arm(110.0))).expect("valid");
    assert_eq!(loaded.program.len(), 6);
}

#[test]
fn loops_and_counters_parse_print_and_range_check() {
    let text = "NW\nTL 110\nPD 1, 300.0, 0.0, 100.0, -90.0, 0.0\n1 MO 1, O\n2 RC 40\n3 DW 0.0, 0.0, -1.0\n4 TB +1, 11\n5 NX\n6 SC 1, 40\n7 DW 0.0, 0.0, 1.0\n8 DC 1\n9 CP 1\n10 NE 0, 7\n11 ED\n";
    let loaded = load(text, &common::profile(), Some(&common::arm(110.0))).expect("valid");
    // Printing what was parsed gives the text back.
    for (n, (_, c)) in &loaded.program {
        let line = format!("{n} {c}");
        assert!(text.lines().any(|l| l == line), "{line}");
    }
    for bad in [
        "1 RC 0\n2 NX\n",
        "1 RC 32768\n2 NX\n",
        "1 SC 100, 1\n",
        "1 SC 1, 40000\n",
    ] {
        let r = load(bad, &common::profile(), None).expect_err(bad);
        assert!(r.iter().all(|x| x.rule == Rule::OutOfRange), "{bad}: {r:?}");
    }
}
