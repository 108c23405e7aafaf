//! Every example script parses, passes the robot-free checks, and is in
//! canonical form: print(parse(text)) == text.

use std::path::Path;

fn examples() -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tasks");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("examples/tasks")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "phd"))
        .collect();
    files.sort();
    files
}

#[test]
fn there_are_the_four_examples_the_readme_lists() {
    let names: Vec<String> = examples()
        .iter()
        .filter_map(|p| p.file_stem()?.to_str().map(String::from))
        .collect();
    for want in ["obstacles2d", "obstacles3d", "corner", "lid_on_box"] {
        assert!(
            names.iter().any(|n| n == want),
            "examples/tasks/{want}.phd is missing"
        );
    }
    let readme = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tasks/README.md"),
    )
    .expect("examples/tasks/README.md");
    for n in &names {
        assert!(
            readme.contains(&format!("{n}.phd")),
            "examples/tasks/README.md says nothing of {n}.phd"
        );
    }
}

#[test]
fn examples_parse_check_and_are_formatted() {
    for path in examples() {
        let text = std::fs::read_to_string(&path).expect("readable");
        let parsed = phd_compiler::parse(&text);
        let name = path.display();
        assert!(
            parsed.diagnostics.is_empty(),
            "{name}: {:?}",
            parsed.diagnostics
        );
        let checked = phd_compiler::check::check(&parsed.file);
        assert!(
            checked.is_empty(),
            "{name}:\n{}",
            phd_compiler::diagnostics::render_all(&checked, &name.to_string(), &text, false)
        );
        let printed = phd_compiler::printer::print(&parsed.file);
        assert_eq!(
            printed, text,
            "{name} is not in canonical form: run `phd fmt {name}`"
        );
        assert_eq!(phd_compiler::parse(&printed).file, parsed.file);
    }
}
