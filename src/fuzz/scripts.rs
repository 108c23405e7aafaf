//! Scripts mutated token by token (numbers
//! to extremes, words to other keywords, units, names; lines deleted,
//! duplicated, swapped; subtasks repeated) go through everything a user's
//! file meets: the checks against the RV-M1 model and both targets, the
//! Movemaster build, `phd diff` against the original and `phd fmt`.
//!
//! A case fails when any stage panics, or when an invariant breaks: a
//! cleanly parsed script formats to a fixed point that checks the same;
//! `check --target movemaster` passes exactly when `build` builds; a built
//! file loads in the controller emulator. Each case is timed (the slowest
//! is reported, a hang shows there) and the process's peak memory is read
//! at the end.

use super::{Family, Input, Reached, Rng, EXTREMES};
use phd_compiler::check::Against;
use phd_compiler::diagnostics::{has_errors, Diagnostic};
use phd_targets::{Profile, Robot, Script, Target};

/// Words a script is made of besides the keywords (the parser's list,
/// picked by `word`), and a few it should not contain.
const WORDS: &[&str] = &[
    "open",
    "close",
    "time",
    "world",
    "surface",
    "edge",
    "normal",
    "direction",
    "across",
    "x",
    "y",
    "z",
    "mm",
    "m",
    "N",
    "N/mm",
    "N/m",
    "deg",
    "rad",
    "s",
    "mm/s",
    "m/s",
    "demos",
    "misalignment",
    "theta_b",
    "d",
    "f_max",
    "mu",
    "steady_max",
    "transition_min",
    "approach",
    "rv_m1",
    "ur5",
    "panda",
];

/// A keyword or another word, as a script is made of.
fn word(rng: &mut Rng) -> &'static str {
    if rng.below(2) == 0 {
        rng.pick(phd_compiler::syntax::KEYWORDS)
    } else {
        rng.pick(WORDS)
    }
}

const PUNCT: &[&str] = &[
    "{", "}", "[", "]", "(", ")", ",", "<", "<=", ">", ">=", "=", "/", "//", "/*", "\n",
];

/// A token of the seed text: its byte range and kind.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Number,
    Word,
    Other,
}

fn tokens(text: &str) -> Vec<(usize, usize, Kind)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        let kind = if c.is_ascii_digit()
            || (c == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            i += 1;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || matches!(bytes[i], b'.' | b'-' | b'+'))
            {
                i += 1;
            }
            Kind::Number
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            Kind::Word
        } else {
            i += 1;
            while i < bytes.len() && !text.is_char_boundary(i) {
                i += 1;
            }
            Kind::Other
        };
        if !c.is_ascii_whitespace() {
            out.push((start, i, kind));
        }
    }
    out
}

/// Scripts grow by duplication; past this they are cut back.
const MAX_TEXT_BYTES: usize = 64 << 10;

/// One random edit of `text`.
fn mutate_once(text: &str, rng: &mut Rng) -> String {
    let toks = tokens(text);
    if toks.is_empty() {
        return format!("{text}{}", word(rng));
    }
    let (a, b, kind) = toks[rng.below(toks.len())];
    let replace = |with: &str| format!("{}{with}{}", &text[..a], &text[b..]);
    match rng.below(10) {
        0..=2 if kind == Kind::Number => replace(rng.pick(EXTREMES)),
        0..=2 => replace(word(rng)),
        3 => replace(rng.pick(PUNCT)),
        4 => replace(""),
        5 => format!("{} {}{}", &text[..a], word(rng), &text[a..]),
        6 => lines(text, rng, |lines, i, _| {
            lines.remove(i);
        }),
        7 => lines(text, rng, |lines, i, _| {
            let l = lines[i].clone();
            lines.insert(i, l);
        }),
        8 => lines(text, rng, |lines, i, j| lines.swap(i, j)),
        _ => repeat_block(text, a, rng),
    }
}

fn lines(text: &str, rng: &mut Rng, f: impl FnOnce(&mut Vec<String>, usize, usize)) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        return text.to_string();
    }
    let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
    f(&mut lines, i, j);
    lines.join("\n") + "\n"
}

/// The `{ … }` block that holds byte `at`, repeated 1–8 times after itself.
fn repeat_block(text: &str, at: usize, rng: &mut Rng) -> String {
    let Some(open) = text[..at].rfind('{') else {
        return text.to_string();
    };
    let mut depth = 0;
    for (i, c) in text[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        if depth == 0 {
            let end = open + i + 1;
            let start = text[..open].rfind('\n').map_or(0, |n| n + 1);
            let block = &text[start..end];
            let copies = block.repeat(1 + rng.below(8));
            return format!("{}\n{copies}{}", &text[..end], &text[end..]);
        }
    }
    text.to_string()
}

/// 1–4 edits of `seed` (one in most cases, so that many reach the stages
/// past the checker), cut to [`MAX_TEXT_BYTES`].
pub fn mutate(seed: &str, rng: &mut Rng) -> String {
    let mut text = seed.to_string();
    let edits = [1, 1, 1, 1, 1, 2, 2, 3, 4][rng.below(9)];
    for _ in 0..edits {
        text = mutate_once(&text, rng);
    }
    if text.len() > MAX_TEXT_BYTES {
        let mut cut = MAX_TEXT_BYTES;
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        text.truncate(cut);
    }
    text
}

/// The model and targets every case is checked against.
#[derive(Debug)]
pub struct Harness {
    urdf: String,
    movemaster: Profile,
    seeds: Vec<String>,
    /// The seeds that build for the Movemaster.
    clean: Vec<String>,
}

fn codes(d: &[Diagnostic]) -> Vec<(String, bool)> {
    let mut c: Vec<(String, bool)> = d
        .iter()
        .map(|d| {
            (
                d.code.id().to_string(),
                d.severity == phd_compiler::diagnostics::Severity::Error,
            )
        })
        .collect();
    c.sort();
    c
}

impl Family for Harness {
    fn name(&self) -> &'static str {
        "scripts"
    }

    /// The original (for `diff`) and its mutation.
    fn input(&self, rng: &mut Rng) -> Input {
        // Half the cases start from a script that checks clean.
        let pool = if rng.below(2) == 0 && !self.clean.is_empty() {
            &self.clean
        } else {
            &self.seeds
        };
        let original = pool[rng.below(pool.len())].clone();
        let text = mutate(&original, rng);
        vec![("original.phd".into(), original), ("case.phd".into(), text)]
    }

    fn exercise(&self, input: &Input) -> Result<Reached, String> {
        self.stages(&input[0].1, &input[1].1)
    }
}

impl Harness {
    /// Mutations of `seeds`, against the RV-M1 model `urdf`.
    pub fn new(urdf: &str, seeds: Vec<String>) -> Harness {
        let mut h = Harness {
            urdf: urdf.to_string(),
            movemaster: Profile::rv_m1(),
            seeds,
            clean: Vec::new(),
        };
        h.clean = h
            .seeds
            .iter()
            .filter(|s| h.stages(s, s).is_ok_and(|r| r.contains(&"built")))
            .cloned()
            .collect();
        h
    }

    /// How many seeds build for the Movemaster as they are.
    pub fn clean_seeds(&self) -> usize {
        self.clean.len()
    }

    fn robot(&self) -> Robot<'_> {
        Robot {
            urdf: &self.urdf,
            origin: "rv_m1.urdf",
            base: None,
            tip: None,
        }
    }

    /// Every stage on `text`, with the invariants between them.
    pub fn stages(&self, original: &str, text: &str) -> Result<Reached, String> {
        let mut reached = Reached::new();
        let parsed = phd_compiler::parse(text);
        let against = Against {
            urdf: Some((&self.urdf, "rv_m1.urdf", None, None)),
            target: None,
        };
        let checked = phd_compiler::check::check_all(text, &against);
        let _ = phd_compiler::diagnostics::render_all(&checked, "fuzz.phd", text, false);
        if parsed.diagnostics.is_empty() {
            reached.push("parsed clean");
            self.formats(text, &parsed.file, &checked)?;
        }
        let script = Script {
            name: "fuzz.phd",
            source: text,
        };
        let lcm = phd_targets::check(script, Some(self.robot()), Some(&Target::lcm()));
        if !has_errors(&lcm) {
            reached.push("checked clean");
        }
        let target = Target::Movemaster(self.movemaster.clone());
        let mvm = phd_targets::check(script, Some(self.robot()), Some(&target));
        match phd_targets::build(script, self.robot(), &self.movemaster) {
            Ok(built) => {
                if has_errors(&mvm) {
                    return Err("built although check --target movemaster fails".into());
                }
                let loaded =
                    phd_targets::movemaster::emulator::load(&built.file, &self.movemaster, None);
                if let Err(r) = loaded {
                    return Err(format!("the emulator rejects the built file: {r:?}"));
                }
                reached.push("built");
            }
            Err(_) if !has_errors(&mvm) => {
                return Err("check --target movemaster passes but build fails".into())
            }
            Err(_) => {}
        }
        let _ = phd_compiler::diff::diff_against(original, text, &against);
        Ok(reached)
    }

    /// `phd fmt`: a fixed point that parses cleanly and checks the same.
    fn formats(
        &self,
        text: &str,
        file: &phd_compiler::syntax::ast::File,
        checked: &[Diagnostic],
    ) -> Result<(), String> {
        let once = phd_compiler::printer::print(file);
        let again = phd_compiler::parse(&once);
        if !again.diagnostics.is_empty() {
            return Err(format!(
                "formatted text does not parse: {:?}",
                again.diagnostics
            ));
        }
        if phd_compiler::printer::print(&again.file) != once {
            return Err("formatting is not a fixed point".into());
        }
        let against = Against {
            urdf: Some((&self.urdf, "rv_m1.urdf", None, None)),
            target: None,
        };
        let after = phd_compiler::check::check_all(&once, &against);
        if codes(&after) != codes(checked) {
            return Err(format!(
                "formatting changes the diagnostics: {:?} → {:?} (text {} bytes)",
                codes(checked),
                codes(&after),
                text.len()
            ));
        }
        Ok(())
    }
}
