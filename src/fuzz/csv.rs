//! Demonstration sets mutated as files (cells to NaN, infinity, extremes
//! or garbage; rows and columns dropped, duplicated, swapped; times
//! shuffled, scaled or offset; metadata, ground-truth sidecars and the
//! world file edited or removed; demonstrations removed, duplicated, mixed
//! from another task or made static) through `phd analyze`, starting from
//! the sets of examples/demos.
//!
//! A case fails when the analysis panics, or when it succeeds with a
//! script that fails its own checks: one that does not parse cleanly, is
//! not canonical (`phd fmt --check`), holds a non-finite number, has no
//! subtask, or does not pass `phd check` (against the shipped RV-M1 and
//! the LCM target when the set places the world, robot-free otherwise).

use super::{extreme, Family, Input, Reached, Rng};
use crate::pipeline::analyze::{analyze, AnalyzeOptions};
use crate::pipeline::check::{text_problems, LoadedRobot, RobotSpec};
use phd_demo::{Demonstration, Sample};
use std::path::{Path, PathBuf};

/// The sets cases are drawn from, and where a case's folder is written.
#[derive(Debug)]
pub struct DemoSets {
    sets: Vec<Input>,
    dir: PathBuf,
}

impl DemoSets {
    /// Mutations of the sets `sets` (each a folder's files by name); each
    /// case's folder is written below `dir`.
    pub fn new(sets: Vec<Input>, dir: &Path) -> DemoSets {
        DemoSets {
            sets,
            dir: dir.to_path_buf(),
        }
    }

    /// Reads every folder below `root` (examples/demos) as a set.
    pub fn read_sets(root: &Path) -> std::io::Result<Vec<Input>> {
        let mut sets = Vec::new();
        let mut dirs: Vec<PathBuf> = std::fs::read_dir(root)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_dir())
            .collect();
        dirs.sort();
        for dir in dirs {
            let mut files: Vec<(String, String)> = Vec::new();
            for entry in std::fs::read_dir(&dir)? {
                let path = entry?.path();
                let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
                if let Some(name) = name.filter(|_| path.is_file()) {
                    files.push((name, std::fs::read_to_string(&path)?));
                }
            }
            files.sort();
            sets.push(files);
        }
        Ok(sets)
    }
}

impl Family for DemoSets {
    fn name(&self) -> &'static str {
        "csv"
    }

    fn input(&self, rng: &mut Rng) -> Input {
        let from = rng.below(self.sets.len());
        let mut set = self.sets[from].clone();
        // A few demonstrations keep most cases fast; a whole set now and then.
        if !rng.one_in(4) {
            keep_demos(&mut set, 3 + rng.below(3), rng);
        }
        for _ in 0..[1, 1, 1, 2, 3][rng.below(5)] {
            mutate_once(&mut set, &self.sets[rng.below(self.sets.len())], rng);
        }
        set
    }

    fn exercise(&self, input: &Input) -> Result<Reached, String> {
        let dir = self.dir.join("set");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).map_err(|e| format!("harness: {e}"))?;
        for (name, text) in input {
            std::fs::write(dir.join(name), text).map_err(|e| format!("harness: {e}"))?;
        }
        let mut opts = AnalyzeOptions::new(dir.clone());
        opts.name = Some("fuzz".into());
        match analyze(&opts, false) {
            Ok(analyzed) => {
                let placed = input.iter().any(|(n, _)| n == "world.toml");
                script_is_sound(&analyzed.script, placed)?;
                if analyzed.analysis.subtasks.is_empty() {
                    return Err("analyze writes a script without a subtask".into());
                }
                Ok(vec!["analysed"])
            }
            Err(e) if e.to_string().trim().is_empty() => Err("analyze fails without a word".into()),
            Err(_) => Ok(vec!["refused"]),
        }
    }
}

/// What `phd fmt --check` and `phd check` say of the script, read back as
/// a user would: against the shipped RV-M1 with the LCM target when the
/// world is placed (the script is in its base frame), robot-free otherwise.
fn script_is_sound(script: &str, placed: bool) -> Result<(), String> {
    let words = script.split(|c: char| !(c.is_ascii_alphanumeric() || c == '.'));
    if words
        .map(str::to_ascii_lowercase)
        .any(|w| matches!(w.as_str(), "nan" | "inf" | "infinity"))
    {
        return Err("analyze writes a non-finite number".into());
    }
    let loaded = if placed {
        LoadedRobot::shipped_rv_m1()
    } else {
        LoadedRobot::load(&RobotSpec::default()).map_err(|e| format!("harness: {e}"))?
    };
    let problems = text_problems("task.phd", script, &loaded);
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "analyze exits 0 with a script that fails its own checks: {}",
            problems.join("; ")
        ))
    }
}

fn is_csv(name: &str) -> bool {
    name.ends_with(".csv")
}

fn stem(name: &str) -> &str {
    name.trim_end_matches(".csv")
}

/// Keeps `n` demonstrations (with their sidecars) of `set`, at random.
fn keep_demos(set: &mut Input, n: usize, rng: &mut Rng) {
    let mut stems: Vec<String> = set
        .iter()
        .filter(|(name, _)| is_csv(name))
        .map(|(name, _)| stem(name).to_string())
        .collect();
    while stems.len() > n {
        stems.remove(rng.below(stems.len()));
    }
    set.retain(|(name, _)| {
        !name.starts_with("demo_") || stems.iter().any(|s| name.starts_with(&format!("{s}.")))
    });
}

/// The index in `set` of a random file whose name ends in `suffix`.
fn file_of(set: &Input, suffix: &str, rng: &mut Rng) -> Option<usize> {
    let found: Vec<usize> = (0..set.len())
        .filter(|&i| set[i].0.ends_with(suffix))
        .collect();
    found.get(rng.below(found.len())).copied()
}

/// One random edit of a set; `other` is a set to mix demonstrations from.
fn mutate_once(set: &mut Input, other: &Input, rng: &mut Rng) {
    let op = rng.below(16);
    if op >= 13 {
        return set_edit(set, other, op, rng);
    }
    let Some(i) = file_of(set, ".csv", rng) else {
        return;
    };
    let mut table = Table::parse(&set[i].1);
    match op {
        0..=2 => table.cell(rng),
        3 => table.column(rng),
        4 | 5 => table.rows(rng),
        6 => table.columns(rng),
        7 | 8 => table.times(rng),
        9 => table.metadata(rng),
        10 => table.grip(rng),
        11 => table.stand_still(),
        _ => {
            let text = table.print();
            let text = match rng.below(3) {
                0 => text.replace('\n', "\r\n"),
                1 => format!("\u{feff}{text}"),
                _ => format!("{text}1,2,3\n"),
            };
            set[i].1 = text;
            return;
        }
    }
    set[i].1 = table.print();
}

/// Edits of the set as a whole: sidecars, the world file, which files.
fn set_edit(set: &mut Input, other: &Input, op: usize, rng: &mut Rng) {
    match op {
        13 => {
            if let Some(i) = file_of(set, ".truth.json", rng) {
                set[i].1 = mutated_text(&set[i].1, rng);
            }
        }
        14 => {
            if let Some(i) = file_of(set, "world.toml", rng) {
                set[i].1 = mutated_text(&set[i].1, rng);
            }
        }
        _ => files_edit(set, other, rng),
    }
}

/// A demonstration removed, duplicated under another name, or taken from
/// another set; all made static; only one or two kept.
fn files_edit(set: &mut Input, other: &Input, rng: &mut Rng) {
    let Some(i) = file_of(set, ".csv", rng) else {
        return;
    };
    let name = stem(&set[i].0).to_string();
    match rng.below(5) {
        0 => set.retain(|(n, _)| !n.starts_with(&format!("{name}."))),
        1 => {
            let copy = set[i].1.clone();
            set.push((format!("{name}_copy.csv"), copy));
        }
        2 => {
            if let Some(j) = file_of(other, ".csv", rng) {
                set.push(("demo_zz.csv".into(), other[j].1.clone()));
            }
        }
        3 => {
            for (n, text) in set.iter_mut().filter(|(n, _)| is_csv(n)) {
                let mut t = Table::parse(text);
                t.stand_still();
                *text = t.print();
                let _ = n;
            }
        }
        _ => keep_demos(set, 1 + rng.below(2), rng),
    }
}

/// A sidecar or world file with a number set to an extreme or non-finite
/// (TOML's `nan`, `inf`; JSON's out-of-range `1e999`), a line removed or
/// the text cut short.
fn mutated_text(text: &str, rng: &mut Rng) -> String {
    match rng.below(6) {
        0 => String::new(),
        1 => {
            let mut cut = rng.below(text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
        2 => {
            let lines: Vec<&str> = text.lines().collect();
            let drop = rng.below(lines.len().max(1));
            let kept: Vec<&str> = lines
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != drop)
                .map(|(_, l)| *l)
                .collect();
            kept.join("\n") + "\n"
        }
        _ => {
            let numbers: Vec<(usize, usize)> = number_spans(text);
            let Some(&span) = numbers.get(rng.below(numbers.len())) else {
                return text.to_string();
            };
            let with = rng.pick(&[
                "nan", "inf", "-inf", "1e999", "1e308", "-1e308", "-1", "0", "1e20",
            ]);
            format!("{}{with}{}", &text[..span.0], &text[span.1..])
        }
    }
}

/// Byte ranges of the numbers of a text.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
        if starts {
            let a = if i > 0 && bytes[i - 1] == b'-' {
                i - 1
            } else {
                i
            };
            while i < bytes.len()
                && (bytes[i].is_ascii_digit()
                    || matches!(bytes[i], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                i += 1;
            }
            out.push((a, i));
        } else {
            i += 1;
        }
    }
    out
}

/// A demonstration CSV as lines: the comments and metadata before the
/// header, the header's cells, the rows' cells.
#[derive(Debug, Clone)]
struct Table {
    preamble: Vec<String>,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

const METADATA_KEYS: &[&str] = &[
    "sample_rate_hz",
    "tool_mass_kg",
    "gravity_m_per_s2",
    "sphere_radius_mm",
    "world",
];

impl Table {
    fn parse(text: &str) -> Table {
        let mut t = Table {
            preamble: Vec::new(),
            header: Vec::new(),
            rows: Vec::new(),
        };
        for line in text.lines() {
            if t.header.is_empty() && (line.starts_with('#') || line.trim().is_empty()) {
                t.preamble.push(line.to_string());
            } else if t.header.is_empty() {
                t.header = line.split(',').map(str::to_string).collect();
            } else {
                t.rows.push(line.split(',').map(str::to_string).collect());
            }
        }
        t
    }

    fn print(&self) -> String {
        let mut out = String::new();
        for l in &self.preamble {
            out.push_str(l);
            out.push('\n');
        }
        if !self.header.is_empty() {
            out.push_str(&self.header.join(","));
            out.push('\n');
        }
        for r in &self.rows {
            out.push_str(&r.join(","));
            out.push('\n');
        }
        out
    }

    fn width(&self) -> usize {
        self.header.len().max(1)
    }

    fn column_of(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// One cell set to an extreme, a non-finite number or garbage.
    fn cell(&mut self, rng: &mut Rng) {
        let (w, n) = (self.width(), self.rows.len());
        if n == 0 {
            return;
        }
        let row = &mut self.rows[rng.below(n)];
        let c = rng.below(w);
        if c < row.len() {
            row[c] = if rng.one_in(4) {
                rng.pick(&["", "x", "1 2", "0x1", "1e", "--1"]).to_string()
            } else {
                extreme(rng).to_string()
            };
        }
    }

    /// A whole column set to one extreme value, scaled by a million, or
    /// held at its first value.
    fn column(&mut self, rng: &mut Rng) {
        let c = rng.below(self.width());
        let value = extreme(rng).to_string();
        let how = rng.below(3);
        let first = self
            .rows
            .first()
            .and_then(|r| r.get(c))
            .cloned()
            .unwrap_or_default();
        for r in self.rows.iter_mut().filter(|r| c < r.len()) {
            r[c] = match how {
                0 => value.clone(),
                1 => r[c]
                    .parse::<f64>()
                    .map_or_else(|_| r[c].clone(), |v| (v * 1e6).to_string()),
                _ => first.clone(),
            };
        }
    }

    /// A row dropped or duplicated, a block of rows dropped, or the file
    /// cut to its first few rows.
    fn rows(&mut self, rng: &mut Rng) {
        let n = self.rows.len();
        if n == 0 {
            return;
        }
        let i = rng.below(n);
        match rng.below(4) {
            0 => {
                self.rows.remove(i);
            }
            1 => {
                let r = self.rows[i].clone();
                self.rows.insert(i, r);
            }
            2 => {
                let end = (i + 1 + rng.below(n / 2 + 1)).min(n);
                self.rows.drain(i..end);
            }
            _ => self.rows.truncate(*rng.pick(&[&0usize, &1, &2, &5, &20])),
        }
    }

    /// A column dropped, duplicated, renamed to another's name, an extra
    /// column added, or the columns reordered.
    fn columns(&mut self, rng: &mut Rng) {
        let w = self.width();
        let c = rng.below(w);
        let d = rng.below(w);
        let each = |t: &mut Table, f: &dyn Fn(&mut Vec<String>)| {
            f(&mut t.header);
            for r in &mut t.rows {
                f(r);
            }
        };
        match rng.below(5) {
            0 => each(self, &|r| {
                if c < r.len() {
                    r.remove(c);
                }
            }),
            1 => each(self, &|r| {
                if let Some(v) = r.get(c).cloned() {
                    r.push(v);
                }
            }),
            2 => {
                if c < self.header.len() && d < self.header.len() {
                    self.header.swap(c, d);
                }
            }
            3 => {
                self.header.push("extra".into());
                for r in &mut self.rows {
                    r.push("1e308".into());
                }
            }
            _ => each(self, &|r| {
                if c < r.len() {
                    let v = r.remove(c);
                    r.push(v);
                }
            }),
        }
    }

    /// Two rows' times swapped, or every time scaled (a recording at
    /// 37 kHz, 37 MHz or 0.37 Hz) or offset far from zero.
    fn times(&mut self, rng: &mut Rng) {
        let Some(t) = self.column_of("t") else {
            return;
        };
        let n = self.rows.len();
        if n < 2 {
            return;
        }
        let op = rng.below(3);
        if op == 0 {
            let (i, j) = (rng.below(n), rng.below(n));
            let (a, b) = (self.rows[i].get(t).cloned(), self.rows[j].get(t).cloned());
            if let (Some(a), Some(b)) = (a, b) {
                self.rows[i][t] = b;
                self.rows[j][t] = a;
            }
            return;
        }
        let scale = *rng.pick(&[&1e-3, &1e-6, &0.01, &100.0, &1.0]);
        let offset = if op == 2 {
            *rng.pick(&[&1e9, &-1e9, &1e300, &1e15])
        } else {
            0.0
        };
        for r in self.rows.iter_mut().filter(|r| t < r.len()) {
            if let Ok(v) = r[t].parse::<f64>() {
                r[t] = (v * scale + offset).to_string();
            }
        }
    }

    /// A metadata value set to an extreme, a key given twice, or every
    /// metadata line removed.
    fn metadata(&mut self, rng: &mut Rng) {
        match rng.below(4) {
            0 => self.preamble.retain(|l| !l.contains(':')),
            1 => {
                if let Some(l) = self.preamble.iter().find(|l| l.contains(':')).cloned() {
                    self.preamble.push(l);
                }
            }
            _ => {
                let key = rng.pick(METADATA_KEYS);
                let value = match key {
                    "gravity_m_per_s2" => format!("0,0,{}", extreme(rng)),
                    "world" => "lid_on_box".to_string(),
                    _ => extreme(rng).to_string(),
                };
                self.preamble
                    .retain(|l| !l.starts_with(&format!("# {key}:")));
                self.preamble.push(format!("# {key}: {value}"));
            }
        }
    }

    /// The gripper held open, held closed, or flipped.
    fn grip(&mut self, rng: &mut Rng) {
        let Some(g) = self.column_of("grip") else {
            return;
        };
        let how = rng.below(3);
        for r in self.rows.iter_mut().filter(|r| g < r.len()) {
            r[g] = match (how, r[g].as_str()) {
                (0, _) => "0".into(),
                (1, _) => "1".into(),
                (_, "0") => "1".into(),
                _ => "0".into(),
            };
        }
    }

    /// Every position held at the first row's (a demonstrator who never
    /// moved).
    fn stand_still(&mut self) {
        let Some(first) = self.rows.first().cloned() else {
            return;
        };
        for name in ["x", "y", "z"] {
            if let Some(c) = self.column_of(name) {
                for r in self.rows.iter_mut().filter(|r| c < r.len()) {
                    r[c] = first.get(c).cloned().unwrap_or_default();
                }
            }
        }
    }
}

/// `demo` sampled at `rate_hz` (a fast recording of the same motion and
/// noise, for tests and measurements): positions and forces interpolated linearly
/// between its samples, the gripper as the sample at or before.
pub fn resampled(demo: &Demonstration, rate_hz: f64) -> Demonstration {
    let s = &demo.samples;
    if s.len() < 2 {
        return demo.clone();
    }
    let (t0, t1) = (s[0].t_s, s[s.len() - 1].t_s);
    let n = ((t1 - t0) * rate_hz).floor() as usize + 1;
    let mut k = 0;
    let samples = (0..n)
        .map(|j| {
            let t = t0 + j as f64 / rate_hz;
            while k + 2 < s.len() && s[k + 1].t_s <= t {
                k += 1;
            }
            let (a, b) = (&s[k], &s[k + 1]);
            let w = ((t - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0);
            let lerp = |p: f64, q: f64| p + w * (q - p);
            Sample {
                t_s: t,
                position_mm: [0, 1, 2].map(|i| lerp(a.position_mm[i], b.position_mm[i])),
                force_n: [0, 1, 2].map(|i| lerp(a.force_n[i], b.force_n[i])),
                grip_closed: if w < 1.0 {
                    a.grip_closed
                } else {
                    b.grip_closed
                },
            }
        })
        .collect();
    Demonstration {
        name: demo.name.clone(),
        samples,
    }
}
