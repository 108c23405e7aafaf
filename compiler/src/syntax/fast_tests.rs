//! The hand-written parser against chumsky's, the independent reference:
//! on every script of the repository, on the benchmark's generated shape and
//! on thousands of token-level mutations of them, a file the fast parser
//! takes must be one chumsky parses without a syntax error, to the same
//! tree with the same spans (compared through `Debug`, since spans compare
//! equal by design) and the same diagnostics.

use super::{lexer, parse_with};
use std::path::{Path, PathBuf};

fn scripts(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name();
        if p.is_dir() && name != "target" && name != ".git" {
            scripts(&p, out);
        } else if p.extension().is_some_and(|x| x == "phd") {
            out.push(p);
        }
    }
}

fn repository_scripts() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut paths = Vec::new();
    scripts(&root, &mut paths);
    paths.sort();
    assert!(paths.len() >= 50, "found only {} scripts", paths.len());
    paths
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .collect()
}

/// The benchmark's shape (benches/parse_print.rs), with every statement kind.
fn generated(n: usize) -> String {
    let mut s = String::from(
        "// generated\ntask generated { /* open */\n  robot robot\n  tool gripper at [0, 0, 105] mm\n\
         supervise {\n force < 16 N\n speed <= 150 mm/s\n workspace [-1, -2, 0] to [3, 4, 5] mm }\n",
    );
    for i in 0..n {
        s.push_str(&format!(
            "guarded s{i} {{ // contact state {i}\n comply in surface(normal [0.01, -0.03, -1], \
             origin [1, 2, 3]) {{ stiffness x >= 0.8 N/mm, along = 1.2 N/mm\n force 6 N along normal \
             force 2 N into [0, 0, -1] }}\n comply in tool {{ }}\n path [[{i}.5, 0, 300], [182.5, 40, 214],] \
             mm in world buffer 2.5 mm\n path [] buffer 0\n move to [1, 2, 3] mm in part move along x\n \
             move along [1, 0, 0]\n speed 20 mm/s\n limit distance 120 mm\n until force along [1, 0, 0] > 3.1 N or distance >= 41 mm \
             or time < 2 s or within 1 mm of [1, 2, 3] mm or velocity <= 3 mm/s\n \
             evidence {{ demos 10, misalignment 1.5 deg, start [1, 2] mm, }}\n on failure {{ retract 10 mm \
             along -normal at 20 mm/s retract to start at 5 mm/s retract to [1, 2, 3] mm at 1 mm/s \
             grip open wait 2 s stop }}\n }}\n grip close\n on failure {{ stop }}\n"
        ));
    }
    s.push_str("} // end\n");
    s
}

/// Fast and reference agree on `source`; returns whether the fast one took it.
fn agree(source: &str) -> bool {
    let fast = parse_with(source, true);
    let reference = parse_with(source, false);
    let took = super::fast::parse_clean(source).is_some();
    assert_eq!(
        format!("{:?}", fast.file),
        format!("{:?}", reference.file),
        "trees differ on:\n{source}"
    );
    assert_eq!(
        format!("{:?}", fast.diagnostics),
        format!("{:?}", reference.diagnostics),
        "diagnostics differ on:\n{source}"
    );
    // A file chumsky parses without a word of complaint is one the fast
    // parser takes: it falls back on errors only.
    assert!(
        took || !reference.diagnostics.is_empty(),
        "clean but not taken:\n{source}"
    );
    took
}

/// `source` with the tokens in `range` of its token list replaced by `with`.
fn splice(source: &str, spans: &[std::ops::Range<usize>], k: usize, how: usize) -> String {
    let r = spans[k].clone();
    match how {
        // delete token k
        0 => format!("{}{}", &source[..r.start], &source[r.end..]),
        // repeat it
        1 => format!("{} {}", &source[..r.end], &source[r.start..]),
        // swap it with the next
        _ => {
            let n = spans[k + 1].clone();
            format!(
                "{}{} {}{}",
                &source[..r.start],
                &source[n.clone()],
                &source[r.clone()],
                &source[n.end..]
            )
        }
    }
}

#[test]
fn fast_parser_agrees_on_every_repository_script() {
    let sources = repository_scripts();
    let took = sources.iter().filter(|s| agree(s)).count();
    // Most scripts are clean; the bad cases fall back.
    assert!(took * 2 > sources.len(), "took {took} of {}", sources.len());
    let g = generated(3);
    assert!(agree(&g), "{:?}", parse_with(&g, false).diagnostics);
}

#[test]
fn fast_parser_agrees_on_mutated_scripts() {
    let mut sources = repository_scripts();
    sources.retain(|s| parse_with(s, false).diagnostics.is_empty());
    sources.sort_by_key(|s| std::cmp::Reverse(s.len()));
    sources.truncate(6);
    sources.push(generated(1));
    let (mut cases, mut took) = (0, 0);
    for source in &sources {
        let spans: Vec<_> = lexer::lex(source)
            .tokens
            .iter()
            .map(|(_, s)| s.start..s.end)
            .collect();
        for k in 0..spans.len() - 1 {
            for how in 0..3 {
                cases += 1;
                took += usize::from(agree(&splice(source, &spans, k, how)));
            }
        }
    }
    // Some mutations stay valid (a repeated unit, a swapped list), and are
    // taken; most are syntax errors that fall back.
    assert!(cases > 3000 && took > 50, "{took} of {cases} taken");
}
