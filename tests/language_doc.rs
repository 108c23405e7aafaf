//! grammar/LANGUAGE.md documents every diagnostic code of the table, and
//! nothing the table does not have.

use phd_compiler::diagnostics::CODES;

#[test]
fn every_code_is_documented_once() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/grammar/LANGUAGE.md"))
        .expect("LANGUAGE.md");
    let rows: Vec<&str> = doc.lines().filter(|l| l.starts_with("| E0")).collect();
    for info in CODES {
        let n = rows
            .iter()
            .filter(|r| r.starts_with(&format!("| {} |", info.id)))
            .count();
        assert_eq!(
            n, 1,
            "{} ({}) should have one row in the LANGUAGE.md code table",
            info.id, info.title
        );
    }
    for r in &rows {
        let id = r
            .trim_start_matches("| ")
            .split(' ')
            .next()
            .unwrap_or_default();
        assert!(
            CODES.iter().any(|c| c.id == id),
            "LANGUAGE.md documents {id}, which the code table lacks"
        );
    }
}
