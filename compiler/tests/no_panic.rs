//! The parser never panics: over arbitrary bytes and over mutations of real
//! scripts, parse, check and print run to completion, and whatever parses
//! cleanly prints to a fixed point. 256 cases per property by default;
//! `PROPTEST_CASES=100000 cargo test --release -p phd-compiler --test no_panic`
//! is the long run.

use proptest::prelude::*;

const SEEDS: &[&str] = &[
    include_str!("../../examples/tasks/corner.phd"),
    include_str!("../../examples/tasks/lid_on_box.phd"),
    include_str!("../../examples/tasks/obstacles2d.phd"),
    include_str!("../../examples/tasks/obstacles3d.phd"),
];

fn exercise(text: &str) {
    let parsed = phd_compiler::parse(text);
    let _ = phd_compiler::check::check(&parsed.file);
    let _ = phd_compiler::diagnostics::render_all(&parsed.diagnostics, "fuzz.phd", text, false);
    if parsed.diagnostics.is_empty() {
        let once = phd_compiler::printer::print(&parsed.file);
        let again = phd_compiler::parse(&once);
        assert!(
            again.diagnostics.is_empty(),
            "printed text does not parse:\n{once}"
        );
        assert_eq!(
            phd_compiler::printer::print(&again.file),
            once,
            "printing is not a fixed point"
        );
    }
}

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, String),
    Duplicate(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let token = prop_oneof![
        Just("{".to_string()),
        Just("}".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        Just("/*".to_string()),
        Just("//".to_string()),
        Just("\n".to_string()),
        Just(" or ".to_string()),
        Just(" mm".to_string()),
        Just("-".to_string()),
        Just("1e400".to_string()),
        "[ -~]{1,4}",
        any::<String>(),
    ];
    prop_oneof![
        (any::<usize>(), 0usize..40).prop_map(|(at, n)| Edit::Delete(at, n)),
        (any::<usize>(), token).prop_map(|(at, s)| Edit::Insert(at, s)),
        (any::<usize>(), 0usize..60).prop_map(|(at, n)| Edit::Duplicate(at, n)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for e in edits {
        let len = chars.len().max(1);
        match e {
            Edit::Delete(at, n) => {
                let at = at % len;
                let end = (at + n).min(chars.len());
                chars.drain(at.min(chars.len())..end);
            }
            Edit::Insert(at, s) => {
                let at = (at % len).min(chars.len());
                chars.splice(at..at, s.chars());
            }
            Edit::Duplicate(at, n) => {
                let at = (at % len).min(chars.len());
                let end = (at + n).min(chars.len());
                let copy: Vec<char> = chars[at..end].to_vec();
                chars.splice(end..end, copy);
            }
        }
    }
    chars.into_iter().collect()
}

proptest! {
    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        exercise(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn arbitrary_text(text in "[ -~\n]{0,300}") {
        exercise(&text);
    }

    #[test]
    fn mutated_examples(seed in 0..SEEDS.len(), edits in proptest::collection::vec(edit(), 1..6)) {
        exercise(&apply(SEEDS[seed], &edits));
    }
}

#[test]
fn seeds_parse_cleanly() {
    for s in SEEDS {
        let parsed = phd_compiler::parse(s);
        assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    }
}
