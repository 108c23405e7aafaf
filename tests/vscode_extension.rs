//! editors/vscode, the VS Code extension: its manifest names the language,
//! grammar, configuration and client that exist; its grammar is the
//! repository's (grammar/phd.tmLanguage.json) and highlights exactly the
//! parser's keyword list (phd_compiler::syntax::KEYWORDS), so the two cannot
//! drift; its problem matcher reads what `phd check --format short` prints.

use regex::Regex;
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&read(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn extension() -> PathBuf {
    root().join("editors/vscode")
}

fn manifest() -> Value {
    json(&extension().join("package.json"))
}

#[test]
fn the_manifest_names_files_that_exist() {
    let m = manifest();
    let c = &m["contributes"];
    assert_eq!(c["languages"][0]["id"], "phd");
    assert_eq!(c["languages"][0]["extensions"][0], ".phd");
    assert_eq!(c["grammars"][0]["scopeName"], "source.phd");
    for path in [
        &c["languages"][0]["configuration"],
        &c["grammars"][0]["path"],
        &m["main"],
    ] {
        let p = extension().join(path.as_str().expect("a path"));
        assert!(p.exists(), "{} is missing", p.display());
    }
    json(&extension().join("language-configuration.json"));
    assert!(m["activationEvents"]
        .as_array()
        .expect("events")
        .contains(&"onLanguage:phd".into()));
    // The client starts the server this repository builds.
    let client = read(&extension().join("extension.js"));
    assert!(client.contains(r#"args: ["lsp"]"#), "{client}");
}

#[test]
fn the_grammar_is_the_repository_grammar() {
    assert_eq!(
        read(&extension().join("syntaxes/phd.tmLanguage.json")),
        read(&root().join("grammar/phd.tmLanguage.json")),
        "copy grammar/phd.tmLanguage.json to editors/vscode/syntaxes/"
    );
}

#[test]
fn the_grammar_highlights_exactly_the_parsers_keywords() {
    let g = json(&extension().join("syntaxes/phd.tmLanguage.json"));
    let shape = Regex::new(r"^\\b\(\?:(.*)\)\\b$").expect("regex");
    let mut highlighted = BTreeSet::new();
    let patterns = g["repository"]["keywords"]["patterns"]
        .as_array()
        .expect("keyword patterns");
    for p in patterns {
        let re = p["match"].as_str().expect("a match");
        let words = shape
            .captures(re)
            .unwrap_or_else(|| panic!("shape of {re:?}"));
        highlighted.extend(words[1].split('|').map(str::to_string));
    }
    let lexer: BTreeSet<String> = phd_compiler::syntax::KEYWORDS
        .iter()
        .map(|k| k.to_string())
        .collect();
    assert_eq!(highlighted, lexer);
}

#[test]
fn the_problem_matcher_reads_phd_check_short_output() {
    let m = manifest();
    let matcher = &m["contributes"]["problemMatchers"][0];
    assert_eq!(matcher["name"], "phd");
    let pattern = &matcher["pattern"];
    let re = Regex::new(pattern["regexp"].as_str().expect("regexp")).expect("compiles");
    let group = |k: &str| pattern[k].as_u64().expect("group") as usize;
    let case = "compiler/tests/cases/check/E0309-until.phd";
    let out = Command::new(env!("CARGO_BIN_EXE_phd"))
        .args(["check", "--format", "short", case])
        .current_dir(root())
        .output()
        .expect("phd check");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = stdout.lines().filter(|l| !l.is_empty()).collect();
    assert!(!lines.is_empty(), "no output: {out:?}");
    for line in lines {
        let c = re
            .captures(line)
            .unwrap_or_else(|| panic!("the matcher misses {line:?}"));
        assert_eq!(&c[group("file")], case);
        assert_eq!(&c[group("severity")], "error");
        assert_eq!(&c[group("code")], "E0309");
        let at: usize = c[group("line")].parse().expect("line");
        let text = read(&root().join(case));
        assert!(at >= 1 && at <= text.lines().count(), "{line}");
        assert!(!c[group("message")].is_empty());
    }
}

#[test]
fn the_client_parses_where_node_is_installed() {
    let Ok(out) = Command::new("node")
        .arg("--check")
        .arg(extension().join("extension.js"))
        .output()
    else {
        eprintln!("skipped: node is not installed");
        return;
    };
    assert!(out.status.success(), "{out:?}");
}
