//! One bad script per Movemaster diagnostic code (tests/cases/diagnostics,
//! named after the code; a `// profile: key=value` line adjusts the RV-M1
//! profile): each is reported with exactly that code, and the rendered
//! report is snapshotted beside the script.

mod common;

use phd_targets::movemaster::{MCode, MCODES};

fn adjust(profile: &mut phd_targets::Profile, text: &str) {
    for tweak in text.lines().filter_map(|l| l.strip_prefix("// profile: ")) {
        match tweak.split_once('=') {
            Some(("positions", n)) => profile.memory.positions = n.parse().expect("n"),
            Some(("program_lines", n)) => profile.memory.program_lines = n.parse().expect("n"),
            Some(("unverified", "none")) => profile.commands.unverified.clear(),
            _ => panic!("unknown profile tweak `{tweak}`"),
        }
    }
}

#[test]
fn every_code_has_a_row_and_ids_are_unique() {
    let codes = [
        MCode::WrongRobot,
        MCode::ToolOffset,
        MCode::StiffnessOutsideBounds,
        MCode::NoContactInput,
        MCode::ContactThreshold,
        MCode::UnverifiedCommand,
        MCode::UnsupportedTermination,
        MCode::TooManyPositions,
        MCode::TooManyLines,
        MCode::PositionOutOfRange,
        MCode::Unreachable,
    ];
    assert_eq!(codes.len(), MCODES.len());
    for (i, c) in codes.iter().enumerate() {
        assert_eq!(c.info().code, *c);
        assert_eq!(c.id(), format!("M{:04}", i + 1));
    }
}

#[test]
fn each_bad_script_gets_its_code() {
    for info in MCODES {
        let rel = format!("targets/tests/cases/diagnostics/{}.phd", info.id);
        let text = common::read(&rel);
        let mut profile = common::profile();
        adjust(&mut profile, &text);
        let name = format!("{}.phd", info.id);
        let ds = common::build_text(&name, &text, &profile).expect_err(&name);
        assert!(
            ds.iter().all(|d| d.code == info.code),
            "{name}: {:?}",
            ds.iter().map(|d| d.code).collect::<Vec<_>>()
        );
        let rendered = common::rendered(&name, &text, &ds);
        assert!(rendered.contains(&format!("[{}]", info.id)));
        insta::assert_snapshot!(info.id, format!("{text}\n---\n{rendered}"));
    }
}
