//! grammar/LANGUAGE.md documents every diagnostic code of the table, and
//! nothing the table does not have, and names every retired id.

use phd_compiler::diagnostics::{CODES, RETIRED};

#[test]
fn every_code_is_documented_once() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/grammar/LANGUAGE.md"))
        .expect("LANGUAGE.md");
    let rows: Vec<&str> = doc
        .lines()
        .filter(|l| {
            // A row whose first cell is an id: a capital and four digits.
            let cell = l.strip_prefix("| ").and_then(|r| r.split(' ').next());
            cell.is_some_and(|c| {
                c.len() == 5
                    && c.starts_with(|ch: char| ch.is_ascii_uppercase())
                    && c[1..].chars().all(|ch| ch.is_ascii_digit())
            })
        })
        .collect();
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

#[test]
fn every_retired_id_is_listed_with_its_replacement() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/grammar/LANGUAGE.md"))
        .expect("LANGUAGE.md");
    let para = doc
        .split("\n\n")
        .find(|p| p.starts_with("Retired ids"))
        .expect("a paragraph of retired ids");
    let para = para.replace('\n', " ");
    for r in RETIRED {
        let at = para
            .find(r.id)
            .unwrap_or_else(|| panic!("{} not listed", r.id));
        // The replacement follows the id, in its clause (up to a `;`).
        let rest = &para[at..];
        let clause = &rest[..rest.find(';').unwrap_or(rest.len())];
        assert!(
            clause.contains(r.now.id()),
            "{} should say it is {} now",
            r.id,
            r.now.id()
        );
    }
}
