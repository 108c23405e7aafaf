//! Checks grammar/phd.tmLanguage.json, the editor grammar of `.phd`.
//!
//! The independent truth is grammar/phd.ebnf (the normative grammar): its
//! `keyword` rule, its contextual words and its list of known units must be
//! exactly what the TextMate grammar highlights. Every regex must compile
//! with the Rust `regex` crate, which accepts a subset of what Oniguruma
//! (the engine of VS Code and TextMate) accepts, so a regex that passes here
//! also works in the editors. A small TextMate tokenizer then highlights the
//! example scripts, and each keyword, number, comment, unit and declared name
//! must get the scope a plain scan of the text says it should have.

use regex::Regex;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn grammar() -> Value {
    let path = root().join("grammar/phd.tmLanguage.json");
    serde_json::from_str(&read(&path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn ebnf() -> String {
    read(&root().join("grammar/phd.ebnf"))
}

/// The syntactic part of the EBNF (before the lexical rules), comments removed.
fn ebnf_syntax() -> String {
    let text = ebnf();
    let syntax = text.split("(* ---- Lexical rules").next().unwrap_or(&text);
    Regex::new(r"(?s)\(\*.*?\*\)")
        .expect("regex")
        .replace_all(syntax, "")
        .into_owned()
}

/// The words of the EBNF `keyword` rule.
fn ebnf_keywords() -> BTreeSet<String> {
    let text = ebnf();
    let rule = Regex::new(r"(?m)^keyword\s*=([^;]*);").expect("regex");
    let body = rule.captures(&text).expect("phd.ebnf has a `keyword` rule")[1].to_string();
    terminals(&body)
}

fn terminals(text: &str) -> BTreeSet<String> {
    let quoted = Regex::new(r#""([^"]+)""#).expect("regex");
    quoted
        .captures_iter(text)
        .map(|c| c[1].to_string())
        .collect()
}

/// The units listed in the EBNF `unit` rule's `known:` comment.
fn ebnf_units() -> BTreeSet<String> {
    let text = ebnf();
    let known = Regex::new(r"known:([^*]*)\*\)").expect("regex");
    let list = known
        .captures(&text)
        .expect("phd.ebnf lists the known units")[1]
        .to_string();
    list.split_whitespace().map(str::to_string).collect()
}

/// The alternatives of a regex of the form `\b(?:a|b|c)\b` or `(a|b|c)\b`.
fn alternatives(group: &str) -> BTreeSet<String> {
    group.split('|').map(str::to_string).collect()
}

fn repo<'a>(g: &'a Value, name: &str) -> &'a Value {
    &g["repository"][name]
}

#[test]
fn header_names_the_language_and_file_type() {
    let g = grammar();
    assert_eq!(g["scopeName"], "source.phd");
    assert_eq!(g["name"], "phd");
    assert_eq!(g["fileTypes"], serde_json::json!(["phd"]));
    assert!(g["patterns"].as_array().is_some_and(|p| !p.is_empty()));
}

/// Visits every rule object of the grammar (top-level, repository, nested).
fn visit<'a>(v: &'a Value, out: &mut Vec<&'a Value>) {
    match v {
        Value::Object(map) => {
            if map.contains_key("match")
                || map.contains_key("begin")
                || map.contains_key("include")
                || map.contains_key("patterns")
            {
                out.push(v);
            }
            for (key, child) in map {
                if key != "captures" && key != "beginCaptures" && key != "endCaptures" {
                    visit(child, out);
                }
            }
        }
        Value::Array(items) => items.iter().for_each(|i| visit(i, out)),
        _ => {}
    }
}

#[test]
fn every_rule_is_well_formed_and_every_regex_compiles() {
    let g = grammar();
    let repository = g["repository"].as_object().expect("a repository");
    let mut rules = Vec::new();
    visit(&g["patterns"], &mut rules);
    visit(&g["repository"], &mut rules);
    assert!(rules.len() > 15, "only {} rules found", rules.len());
    for rule in rules {
        if let Some(include) = rule["include"].as_str() {
            let target = include
                .strip_prefix('#')
                .expect("includes are local (#name)");
            assert!(
                repository.contains_key(target),
                "include of missing {include}"
            );
            continue;
        }
        let has_match = rule.get("match").is_some();
        let has_begin = rule.get("begin").is_some();
        assert_eq!(
            has_begin,
            rule.get("end").is_some(),
            "begin without end: {rule}"
        );
        assert!(!(has_match && has_begin), "both match and begin: {rule}");
        for key in ["match", "begin", "end"] {
            if let Some(re) = rule.get(key) {
                let re = re.as_str().expect("regexes are strings");
                Regex::new(re).unwrap_or_else(|e| panic!("{key} {re:?} does not compile: {e}"));
            }
        }
        let mut names: Vec<&str> = rule["name"].as_str().into_iter().collect();
        for key in ["captures", "beginCaptures", "endCaptures"] {
            if let Some(caps) = rule[key].as_object() {
                for (index, cap) in caps {
                    assert!(index.parse::<usize>().is_ok(), "capture key {index:?}");
                    names.push(cap["name"].as_str().expect("a capture has a name"));
                }
            }
        }
        for name in names {
            assert!(
                name.ends_with(".phd"),
                "scope {name:?} does not end in .phd"
            );
        }
    }
}

#[test]
fn keywords_are_exactly_the_ebnf_keyword_rule() {
    let g = grammar();
    let strip = Regex::new(r"^\\b\(\?:(.*)\)\\b$").expect("regex");
    let mut highlighted = BTreeSet::new();
    for pattern in repo(&g, "keywords")["patterns"]
        .as_array()
        .expect("keyword patterns")
    {
        let re = pattern["match"].as_str().expect("a match");
        let group = strip
            .captures(re)
            .unwrap_or_else(|| panic!("shape of {re:?}"));
        highlighted.extend(alternatives(&group[1]));
    }
    let keywords = ebnf_keywords();
    assert_eq!(
        keywords.len(),
        33,
        "the EBNF keyword rule changed: {keywords:?}"
    );
    assert_eq!(highlighted, keywords);
}

#[test]
fn contextual_words_are_the_ebnf_terminals_that_are_not_keywords() {
    let word = Regex::new(r"^[a-z_]+$").expect("regex");
    let keywords = ebnf_keywords();
    let contextual: BTreeSet<String> = terminals(&ebnf_syntax())
        .into_iter()
        .filter(|t| word.is_match(t) && !keywords.contains(t))
        .collect();
    assert_eq!(
        contextual,
        ["close", "open", "time"].map(String::from).into()
    );

    let g = grammar();
    let group = Regex::new(r"\(([a-z|]+)\)").expect("regex");
    let mut highlighted = BTreeSet::new();
    for pattern in repo(&g, "contextual")["patterns"]
        .as_array()
        .expect("patterns")
    {
        let re = pattern["match"].as_str().expect("a match");
        for caps in group.captures_iter(re) {
            highlighted.extend(alternatives(&caps[1]));
        }
    }
    highlighted.retain(|w| !keywords.contains(w));
    assert_eq!(highlighted, contextual);
}

#[test]
fn units_are_exactly_the_ebnf_known_units() {
    let g = grammar();
    let units = ebnf_units();
    assert_eq!(units.len(), 10, "the EBNF unit list changed: {units:?}");
    let last_group = Regex::new(r"\(([A-Za-z/|]+)\)\\b$").expect("regex");
    for rule in ["quantity", "vector_unit"] {
        let re = repo(&g, rule)["match"].as_str().expect("a match");
        let group = last_group
            .captures(re)
            .unwrap_or_else(|| panic!("{rule}: {re:?}"));
        assert_eq!(alternatives(&group[1]), units, "{rule}");
    }
}

// ---- A small TextMate tokenizer, enough for this grammar ----

enum Rule {
    Match {
        re: Regex,
        name: Option<String>,
        captures: BTreeMap<usize, String>,
    },
    Block {
        begin: Regex,
        end: Regex,
        name: Option<String>,
        begin_caps: BTreeMap<usize, String>,
        end_caps: BTreeMap<usize, String>,
        patterns: Vec<Rule>,
    },
}

fn captures_of(v: &Value) -> BTreeMap<usize, String> {
    let mut out = BTreeMap::new();
    if let Some(map) = v.as_object() {
        for (k, c) in map {
            out.insert(
                k.parse().expect("index"),
                c["name"].as_str().expect("name").to_string(),
            );
        }
    }
    out
}

/// Expands a list of patterns (following includes) into rules.
fn compile(patterns: &Value, g: &Value) -> Vec<Rule> {
    let mut out = Vec::new();
    for p in patterns.as_array().expect("patterns") {
        out.extend(compile_one(p, g));
    }
    out
}

fn compile_one(p: &Value, g: &Value) -> Vec<Rule> {
    if let Some(include) = p["include"].as_str() {
        return compile_one(repo(g, include.trim_start_matches('#')), g);
    }
    let name = p["name"].as_str().map(str::to_string);
    if let Some(re) = p["match"].as_str() {
        let re = Regex::new(re).expect("compiles");
        return vec![Rule::Match {
            re,
            name,
            captures: captures_of(&p["captures"]),
        }];
    }
    if let Some(begin) = p["begin"].as_str() {
        let patterns = if p["patterns"].is_array() {
            compile(&p["patterns"], g)
        } else {
            Vec::new()
        };
        return vec![Rule::Block {
            begin: Regex::new(begin).expect("compiles"),
            end: Regex::new(p["end"].as_str().expect("end")).expect("compiles"),
            name,
            begin_caps: captures_of(&p["beginCaptures"]),
            end_caps: captures_of(&p["endCaptures"]),
            patterns,
        }];
    }
    compile(&p["patterns"], g)
}

/// Scopes of every byte of `text`, as a `|`-joined string per byte.
fn highlight(text: &str) -> Vec<String> {
    let g = grammar();
    let top = compile(&g["patterns"], &g);
    let mut scopes = vec![String::new(); text.len()];
    // Stack of open blocks: (rule, scope name).
    let mut stack: Vec<&Rule> = Vec::new();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        let mut pos = 0;
        let paint = |scopes: &mut Vec<String>, from: usize, to: usize, name: &str| {
            for s in &mut scopes[line_start + from..line_start + to] {
                s.push('|');
                s.push_str(name);
            }
        };
        let stack_names = |stack: &[&Rule]| -> Vec<String> {
            stack
                .iter()
                .filter_map(|r| {
                    if let Rule::Block { name, .. } = r {
                        name.clone()
                    } else {
                        None
                    }
                })
                .collect()
        };
        while pos < line.len() {
            let rules: &[Rule] = match stack.last() {
                Some(Rule::Block { patterns, .. }) => patterns,
                _ => &top,
            };
            // The end of the open block has priority over its patterns on a tie.
            let mut best: Option<(usize, Option<&Rule>, regex::Captures)> = None;
            if let Some(Rule::Block { end, .. }) = stack.last() {
                if let Some(c) = end.captures_at(line, pos) {
                    best = Some((c.get(0).expect("group 0").start(), None, c));
                }
            }
            for rule in rules {
                let re = match rule {
                    Rule::Match { re, .. } => re,
                    Rule::Block { begin, .. } => begin,
                };
                if let Some(c) = re.captures_at(line, pos) {
                    let start = c.get(0).expect("group 0").start();
                    if best.as_ref().is_none_or(|(s, _, _)| start < *s) {
                        best = Some((start, Some(rule), c));
                    }
                }
            }
            let outer = stack_names(&stack);
            let Some((start, rule, caps)) = best else {
                for n in &outer {
                    paint(&mut scopes, pos, line.len(), n);
                }
                break;
            };
            let whole = caps.get(0).expect("group 0");
            for n in &outer {
                paint(&mut scopes, pos, whole.end(), n);
            }
            let (name, cap_names) = match rule {
                None => {
                    let Some(Rule::Block { end_caps, .. }) = stack.pop() else {
                        unreachable!()
                    };
                    (None, end_caps)
                }
                Some(
                    r @ Rule::Block {
                        name, begin_caps, ..
                    },
                ) => {
                    stack.push(r);
                    (name.as_ref(), begin_caps)
                }
                Some(Rule::Match { name, captures, .. }) => (name.as_ref(), captures),
            };
            if let Some(n) = name {
                paint(&mut scopes, start, whole.end(), n);
            }
            for (i, n) in cap_names {
                if let Some(m) = caps.get(*i) {
                    paint(&mut scopes, m.start(), m.end(), n);
                }
            }
            pos = if whole.end() > pos {
                whole.end()
            } else {
                pos + 1
            };
        }
        line_start += line.len();
    }
    scopes
}

/// A word or number found by a plain scan, with what the scan knows of it.
#[derive(Debug)]
struct Token {
    text: String,
    start: usize,
    in_comment: bool,
    in_evidence: bool,
    previous: String,
}

/// Splits text into words, numbers and single characters, tracking comments
/// and evidence blocks, independently of the TextMate grammar.
fn scan(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut out: Vec<Token> = Vec::new();
    let (mut i, mut block, mut line, mut evidence) = (0, false, false, false);
    let mut previous = String::new();
    while i < bytes.len() {
        let rest = &text[i..];
        if !block && !line && rest.starts_with("/*") {
            block = true;
            i += 2;
            continue;
        }
        if block && rest.starts_with("*/") {
            block = false;
            i += 2;
            continue;
        }
        if !block && !line && rest.starts_with("//") {
            line = true;
        }
        let c = rest.chars().next().expect("not at the end");
        if c == '\n' {
            line = false;
        }
        let len = if c.is_ascii_alphabetic() || c == '_' {
            rest.find(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '_'))
                .unwrap_or(rest.len())
        } else if c.is_ascii_digit() {
            rest.find(|ch: char| !(ch.is_ascii_digit() || ch == '.'))
                .unwrap_or(rest.len())
        } else {
            rest.chars().next().map_or(1, char::len_utf8)
        };
        let word = &text[i..i + len];
        let comment = block || line;
        if !comment {
            if word == "}" {
                evidence = false;
            }
            if word == "{" && previous == "evidence" {
                evidence = true;
            }
        }
        if !c.is_whitespace() {
            out.push(Token {
                text: word.to_string(),
                start: i,
                in_comment: comment,
                in_evidence: evidence,
                previous: previous.clone(),
            });
            if !comment {
                previous = word.to_string();
            }
        }
        i += len;
    }
    out
}

fn check_highlighting(label: &str, text: &str) -> usize {
    let scopes = highlight(text);
    let keywords = ebnf_keywords();
    let units = ebnf_units();
    let mut checked = 0;
    for t in scan(text) {
        let scope = &scopes[t.start];
        let first = t.text.chars().next().expect("non-empty");
        let expect: Option<&str> = if t.in_comment {
            Some("|comment.")
        } else if t.previous == "task" || t.previous == "guarded" {
            Some("|entity.name.")
        } else if t.in_evidence
            && (t.previous == "{" || t.previous == ",")
            && first.is_ascii_alphabetic()
        {
            Some("|variable.other.property.evidence.phd")
        } else if keywords.contains(&t.text) && !t.in_evidence {
            Some("|keyword.")
        } else if first.is_ascii_digit() {
            Some("|constant.numeric.phd")
        } else if units.contains(&t.text)
            && (t.previous.starts_with(|c: char| c.is_ascii_digit()) || t.previous == "]")
        {
            Some("|keyword.other.unit.phd")
        } else {
            None
        };
        if let Some(expect) = expect {
            assert!(
                scope.contains(expect),
                "{label}: `{}` at byte {} has scopes {scope:?}, expected {expect:?}",
                t.text,
                t.start
            );
            checked += 1;
        }
    }
    checked
}

#[test]
fn highlighting_of_every_example_script() {
    let dir = root().join("examples/tasks");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "phd"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 4,
        "expected at least four examples, found {files:?}"
    );
    for file in files {
        let checked = check_highlighting(&file.display().to_string(), &read(&file));
        assert!(
            checked > 100,
            "{}: only {checked} tokens checked",
            file.display()
        );
    }
}

#[test]
fn highlighting_of_contextual_words_units_and_multi_line_comments() {
    let text = "/* a block\n   over two lines */\ntask t {\n  grip open\n  guarded g {\n    \
                comply in surface(normal [0, 0, -1]) { stiffness y <= 1.2 N/mm }\n    \
                move along normal speed 2.5e1 mm/s\n    until time >= 3 s or velocity > 0.1 m/s\n    \
                evidence {\n      buffer 10 mm,\n      theta_b 1 deg\n    }\n  }\n}\n";
    check_highlighting("snippet", text);
    let scopes = highlight(text);
    let at = |needle: &str| &scopes[text.find(needle).expect("needle in snippet")];
    assert!(at("over two").contains("|comment.block.phd"));
    assert!(at("open").contains("|keyword.other.contextual.phd"));
    assert!(at("time").contains("|keyword.other.contextual.phd"));
    assert!(at("surface").contains("|support.type.frame.phd"));
    // The whole of `N/mm`, not `N/m` followed by a stray `m`.
    let unit = text.find("N/mm").expect("unit");
    assert!((unit..unit + 4).all(|i| scopes[i].contains("|keyword.other.unit.phd")));
    let unit = text.find("mm/s").expect("unit");
    assert!((unit..unit + 4).all(|i| scopes[i].contains("|keyword.other.unit.phd")));
    // An evidence key that is a keyword elsewhere is a key here.
    assert!(at("buffer 10").contains("|variable.other.property.evidence.phd"));
    assert!(!at("buffer 10").contains("|keyword."));
    assert!(at("theta_b").contains("|meta.evidence.phd"));
}
