//! A fuzz harness past the parser, in three families of inputs a user's
//! files meet: scripts ([`scripts`]: through check, build, the emulator,
//! diff and fmt), robot models ([`urdf`]: mutated URDFs through `check
//! --robot` and `build`) and demonstration sets ([`csv`]: mutated CSVs,
//! sidecars and worlds through `analyze`, whose script must then pass its
//! own checks).
//!
//! A case is its seed: [`Family::input`] draws the files from it and
//! [`Family::exercise`] runs the stages on them, so a failure is replayed
//! from the campaign seed and case number alone. [`run`] times each case,
//! turns a panic into a failure, and ends the process from a watchdog when
//! one case runs past the hang limit (no case can be interrupted in
//! place); the memory limit is the caller's (`ulimit -v`, see
//! [`address_space_limit_bytes`]). `cargo test --test fuzz_pipeline` runs
//! a few hundred cases; `examples/fuzz_pipeline.rs` the long run.

pub mod csv;
pub mod scripts;
pub mod urdf;

pub use scripts::Harness;

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A deterministic generator (splitmix64): a case is its seed.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The generator of case `case` of campaign `seed`.
    pub fn for_case(seed: u64, case: u64) -> Rng {
        Rng::new(seed ^ case.wrapping_mul(0xa076_1d64_78bd_642f))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// True once in `n`.
    pub fn one_in(&mut self, n: usize) -> bool {
        self.below(n) == 0
    }

    pub fn pick<'a, T: ?Sized>(&mut self, items: &[&'a T]) -> &'a T {
        items[self.below(items.len())]
    }
}

/// Numbers that reach the edges of every range check (and, in a URDF, a
/// CSV or TOML, the spellings of NaN and infinity their readers accept).
pub const EXTREMES: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "0.001",
    "1e-300",
    "1e20",
    "-1e20",
    "1e308",
    "-1e308",
    "1e400",
    "2048",
    "4294967296",
    "9999",
    "-9999",
    "0.5",
    "90",
    "180",
    "360",
];

/// Non-finite spellings: URDF's and CSV's readers (Rust's f64 parser) take
/// these; TOML takes `nan` and `inf`.
pub const NON_FINITE: &[&str] = &["NaN", "nan", "inf", "-inf", "+inf", "infinity", "1e999"];

/// A number at an edge: finite mostly, non-finite one time in three.
pub fn extreme(rng: &mut Rng) -> &'static str {
    if rng.one_in(3) {
        rng.pick(NON_FINITE)
    } else {
        rng.pick(EXTREMES)
    }
}

/// The files of one case, by name (a script, a URDF and its script, a
/// folder of demonstrations).
pub type Input = Vec<(String, String)>;

/// The stages a case reached, by name.
pub type Reached = Vec<&'static str>;

/// A kind of input and the stages it goes through.
pub trait Family: Sync {
    /// The family's name (`scripts`, `urdf`, `csv`).
    fn name(&self) -> &'static str;
    /// The files of one case, drawn from `rng`.
    fn input(&self, rng: &mut Rng) -> Input;
    /// Every stage on `input`, with the invariants between them: `Err`
    /// names what broke.
    fn exercise(&self, input: &Input) -> Result<Reached, String>;
}

/// A case that broke: its number, what broke, and its files.
#[derive(Debug, Clone)]
pub struct Failure {
    pub case: u64,
    pub what: String,
    pub input: Input,
}

/// What a run of one family did.
#[derive(Debug, Clone, Default)]
pub struct Report {
    pub family: &'static str,
    pub cases: u64,
    pub elapsed_s: f64,
    /// The longest case in wall time, and which it was.
    pub slowest_case_s: f64,
    pub slowest_case: u64,
    /// The most processor time a case took (10 ms resolution).
    pub slowest_cpu_s: f64,
    /// How many cases reached each stage.
    pub reached: BTreeMap<&'static str, u64>,
    pub failures: Vec<Failure>,
}

impl Report {
    pub fn cases_per_s(&self) -> f64 {
        self.cases as f64 / self.elapsed_s.max(1e-9)
    }

    pub fn reached(&self, stage: &str) -> u64 {
        self.reached.get(stage).copied().unwrap_or(0)
    }
}

/// Runs one case: its files, and what it reached or what broke (a panic
/// is a failure).
pub fn case(family: &dyn Family, seed: u64, case: u64) -> (Input, Result<Reached, String>) {
    let input = family.input(&mut Rng::for_case(seed, case));
    let result = exercise(family, &input);
    (input, result)
}

fn exercise(family: &dyn Family, input: &Input) -> Result<Reached, String> {
    catch_unwind(AssertUnwindSafe(|| family.exercise(input))).unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        Err(format!("panic: {msg}"))
    })
}

/// How a run is bounded and watched.
pub struct Limits<'a> {
    /// A case using more processor time than this (or six times as much
    /// wall time, for one that waits) is a hang: `on_hang` gets it, then
    /// the process exits with status 3. Processor time, so that a loaded
    /// machine does not turn a slow case into a hang.
    pub hang: Duration,
    pub on_hang: &'a (dyn Fn(u64, &Input) + Sync),
    /// Called every `progress_every` cases.
    pub progress_every: u64,
}

/// The case in progress, for the watchdog.
struct Current {
    case: AtomicU64,
    /// Milliseconds since the run began when the case started.
    started_ms: AtomicU64,
    /// The running thread's processor time then, ms.
    started_cpu_ms: AtomicU64,
    input: Mutex<Option<Arc<Input>>>,
    done: AtomicBool,
}

/// The processor time (user and system) of thread `tid` of this process,
/// ms; 0 where /proc cannot say.
fn thread_cpu_ms(tid: &str) -> u64 {
    let stat = std::fs::read_to_string(format!("/proc/self/task/{tid}/stat")).unwrap_or_default();
    // Fields after the command name (in parentheses): utime and stime are
    // the 12th and 13th, in clock ticks of 10 ms.
    let after = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let ticks: u64 = after
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|v| v.parse::<u64>().ok())
        .sum();
    ticks * 10
}

/// The calling thread's id (Linux; empty elsewhere).
fn this_thread_id() -> String {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").unwrap_or_default();
    stat.split_whitespace()
        .next()
        .unwrap_or_default()
        .to_string()
}

fn watchdog(current: &Current, tid: &str, begun: Instant, limits: &Limits<'_>) {
    let hang_ms = limits.hang.as_millis() as u64;
    while !current.done.load(Ordering::Acquire) {
        std::thread::sleep(Duration::from_millis(100));
        let wall_ms = (begun.elapsed().as_millis() as u64)
            .saturating_sub(current.started_ms.load(Ordering::Acquire));
        let cpu_ms =
            thread_cpu_ms(tid).saturating_sub(current.started_cpu_ms.load(Ordering::Acquire));
        if cpu_ms > hang_ms || wall_ms > 6 * hang_ms {
            let case = current.case.load(Ordering::Acquire);
            let input = current.input.lock().ok().and_then(|i| i.clone());
            if let Some(input) = input {
                (limits.on_hang)(case, &input);
            }
            std::process::exit(3);
        }
    }
}

/// Cases `first..first + cases` of campaign `seed`, timed and watched.
pub fn run(
    family: &dyn Family,
    seed: u64,
    cases: std::ops::Range<u64>,
    limits: &Limits<'_>,
    mut progress: impl FnMut(&Report),
) -> Report {
    let mut report = Report {
        family: family.name(),
        ..Report::default()
    };
    let begun = Instant::now();
    let tid = this_thread_id();
    let current = Current {
        case: AtomicU64::new(cases.start),
        started_ms: AtomicU64::new(u64::MAX / 2),
        started_cpu_ms: AtomicU64::new(u64::MAX / 2),
        input: Mutex::new(None),
        done: AtomicBool::new(false),
    };
    std::thread::scope(|s| {
        s.spawn(|| watchdog(&current, &tid, begun, limits));
        for case in cases.clone() {
            let t = Instant::now();
            current.case.store(case, Ordering::Release);
            current
                .started_cpu_ms
                .store(thread_cpu_ms(&tid), Ordering::Release);
            current
                .started_ms
                .store(begun.elapsed().as_millis() as u64, Ordering::Release);
            let input = Arc::new(family.input(&mut Rng::for_case(seed, case)));
            if let Ok(mut slot) = current.input.lock() {
                *slot = Some(input.clone());
            }
            let result = exercise(family, &input);
            let took = t.elapsed().as_secs_f64();
            if took > report.slowest_case_s {
                report.slowest_case_s = took;
                report.slowest_case = case;
            }
            let cpu_ms =
                thread_cpu_ms(&tid).saturating_sub(current.started_cpu_ms.load(Ordering::Acquire));
            report.slowest_cpu_s = report.slowest_cpu_s.max(cpu_ms as f64 / 1e3);
            match result {
                Ok(stages) => {
                    for stage in stages {
                        *report.reached.entry(stage).or_default() += 1;
                    }
                }
                Err(what) => report.failures.push(Failure {
                    case,
                    what,
                    input: Arc::unwrap_or_clone(input),
                }),
            }
            report.cases += 1;
            if report.cases % limits.progress_every.max(1) == 0 {
                report.elapsed_s = begun.elapsed().as_secs_f64();
                progress(&report);
            }
        }
        current.done.store(true, Ordering::Release);
    });
    report.elapsed_s = begun.elapsed().as_secs_f64();
    report
}

/// The process's peak resident memory, bytes (Linux; 0 elsewhere).
pub fn peak_memory_bytes() -> u64 {
    proc_status_kb("VmHWM:").map_or(0, |kb| kb * 1024)
}

fn proc_status_kb(key: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix(key))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
}

/// The process's address-space limit (`ulimit -v`), bytes; None when
/// unlimited (or not Linux).
pub fn address_space_limit_bytes() -> Option<u64> {
    let limits = std::fs::read_to_string("/proc/self/limits").unwrap_or_default();
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    line.split_whitespace().nth(3)?.parse().ok()
}

/// The scripts mutations start from: the examples, the arm scripts and
/// every checker case file below the repository `root`, in name order.
pub fn seed_scripts(root: &std::path::Path) -> std::io::Result<Vec<String>> {
    let mut files = Vec::new();
    for dir in ["examples/tasks", "tests/arm", "compiler/tests/cases/check"] {
        files.extend(files_in(&root.join(dir), "phd")?);
    }
    files.iter().map(std::fs::read_to_string).collect()
}

/// The files of `dir` ending in `.ext`, in name order.
pub fn files_in(dir: &std::path::Path, ext: &str) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == ext) {
            found.push(path);
        }
    }
    found.sort();
    Ok(found)
}
