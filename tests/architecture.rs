//! The dependency rules of ARCHITECTURE.md, read from `cargo metadata`:
//! each stage crate's normal (non-dev) dependencies, followed transitively,
//! must not reach what the stage may not know of. The runtime in
//! particular deploys next to a robot without the simulator, the analysis
//! or the evaluation.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::{Command, Stdio};

use serde_json::Value;

/// Package name → names of its normal dependencies, from what cargo wrote
/// down: Cargo.lock for every package's dependencies (`--locked` keeps it
/// current), and the workspace members' manifests to leave out their dev
/// and build edges (a test may use the simulator, the deployed crate may
/// not). The lock lists every platform's dependencies, so the graph is a
/// superset of any one host's: a rule that holds here holds everywhere.
/// Nothing runs: `cargo metadata` probes rustc, which this machine's
/// environment can break (see [`the_graph_is_the_real_one`]).
fn normal_dependency_graph() -> BTreeMap<String, BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lock = read_toml(&root.join("Cargo.lock"));
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for p in lock["package"].as_array().expect("packages") {
        let deps = graph
            .entry(p["name"].as_str().expect("name").into())
            .or_default();
        for d in p
            .get("dependencies")
            .and_then(|d| d.as_array())
            .into_iter()
            .flatten()
        {
            // "name" or "name version" when versions differ.
            let d = d.as_str().expect("dependency");
            deps.insert(d.split(' ').next().expect("name").to_string());
        }
    }
    let workspace = read_toml(&root.join("Cargo.toml"));
    for member in workspace["workspace"]["members"]
        .as_array()
        .expect("members")
    {
        let manifest = read_toml(
            &root
                .join(member.as_str().expect("member"))
                .join("Cargo.toml"),
        );
        let name = manifest["package"]["name"].as_str().expect("package name");
        graph.insert(name.to_string(), normal_dependencies(&manifest));
    }
    graph
}

fn read_toml(path: &Path) -> toml::Table {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.parse()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `[dependencies]` and `[target.'cfg(…)'.dependencies]`, by package name
/// (a renamed dependency's `package`).
fn normal_dependencies(manifest: &toml::Table) -> BTreeSet<String> {
    let targets = manifest.get("target").and_then(|t| t.as_table());
    let tables = manifest.get("dependencies").into_iter().chain(
        targets
            .into_iter()
            .flat_map(|t| t.values().filter_map(|t| t.get("dependencies"))),
    );
    tables
        .filter_map(|t| t.as_table())
        .flat_map(|t| t.iter())
        .map(|(key, spec)| {
            spec.get("package")
                .and_then(|p| p.as_str())
                .unwrap_or(key)
                .to_string()
        })
        .collect()
}

/// The same graph as `cargo metadata` resolves it for this host, or why
/// cargo could not: its rustc probe reads /dev/null as the program's
/// source, and a /dev/null some process replaced by a regular file (a CI
/// machine had one holding build-script errors) makes the probe fail.
fn cargo_metadata_graph() -> Result<BTreeMap<String, BTreeSet<String>>, String> {
    // Only the host's packages: a fresh machine has not downloaded the
    // Windows-only crates, and --offline must not need them.
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--offline"])
        .args(["--filter-platform", &host_triple()?])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cargo metadata: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo metadata: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let meta: Value = serde_json::from_slice(&out.stdout).expect("cargo metadata is JSON");
    let name_of: BTreeMap<&str, &str> = meta["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|p| {
            (
                p["id"].as_str().expect("id"),
                p["name"].as_str().expect("name"),
            )
        })
        .collect();
    let mut graph = BTreeMap::new();
    for node in meta["resolve"]["nodes"].as_array().expect("resolve nodes") {
        let from = name_of[node["id"].as_str().expect("node id")].to_string();
        let deps: BTreeSet<String> = node["deps"]
            .as_array()
            .expect("deps")
            .iter()
            .filter(|d| {
                d["dep_kinds"]
                    .as_array()
                    .expect("dep_kinds")
                    .iter()
                    .any(|k| k["kind"].is_null())
            })
            .map(|d| name_of[d["pkg"].as_str().expect("pkg")].to_string())
            .collect();
        graph.insert(from, deps);
    }
    Ok(graph)
}

/// The triple rustc builds for by default, from `rustc -vV`.
fn host_triple() -> Result<String, String> {
    let out = Command::new("rustc")
        .arg("-vV")
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("rustc -vV: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.lines()
        .find_map(|l| l.strip_prefix("host: "))
        .map(str::to_string)
        .ok_or_else(|| format!("rustc -vV names no host: {text}"))
}

/// Everything `root` depends on, directly or not.
fn reach(graph: &BTreeMap<String, BTreeSet<String>>, root: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![root.to_string()];
    while let Some(p) = todo.pop() {
        for d in graph.get(&p).into_iter().flatten() {
            if seen.insert(d.clone()) {
                todo.push(d.clone());
            }
        }
    }
    seen
}

/// (crate, what it must never reach, why).
const RULES: &[(&str, &[&str], &str)] = &[
    (
        "phd-runtime",
        &[
            "phd-sim",
            "phd-analysis",
            "phd-eval",
            "phd-targets",
            "phd-demo",
            "i_overlay",
            "toml",
        ],
        "the runtime deploys next to a robot on its own",
    ),
    (
        "phd-compiler",
        &[
            "phd-sim",
            "phd-analysis",
            "phd-eval",
            "phd-targets",
            "phd-runtime",
            "phd-demo",
        ],
        "the compiler knows nothing of analysis, targets, LCM or the simulator",
    ),
    (
        "phd-demo",
        &[
            "phd-compiler",
            "phd-kinematics",
            "phd-sim",
            "phd-analysis",
            "phd-eval",
            "phd-targets",
            "phd-runtime",
        ],
        "the demonstration format depends on nothing of ours",
    ),
    (
        "phd-kinematics",
        &[
            "phd-compiler",
            "phd-demo",
            "phd-sim",
            "phd-analysis",
            "phd-eval",
            "phd-targets",
            "phd-runtime",
        ],
        "kinematics depends on nothing of ours",
    ),
    (
        "phd-sim",
        &[
            "phd-compiler",
            "phd-kinematics",
            "phd-analysis",
            "phd-eval",
            "phd-targets",
            "phd-runtime",
        ],
        "the simulator depends only on the demonstration format",
    ),
    (
        "phd-analysis",
        &["phd-sim", "phd-eval", "phd-targets", "phd-runtime"],
        "the analysis builds the AST from demonstrations, whatever recorded them",
    ),
    (
        "phd-targets",
        &["phd-sim", "phd-analysis", "phd-eval", "phd-runtime"],
        "a backend consumes only the checked plan",
    ),
    (
        "phd-record",
        &[
            "phd-sim",
            "phd-analysis",
            "phd-eval",
            "phd-targets",
            "i_overlay",
            "toml",
        ],
        "the recorder deploys beside the teaching arm with the runtime",
    ),
];

#[test]
fn stage_crates_depend_only_one_way() {
    let graph = normal_dependency_graph();
    let mut broken = Vec::new();
    for (krate, forbidden, why) in RULES {
        assert!(
            graph.contains_key(*krate),
            "{krate} is not in the workspace"
        );
        let reached = reach(&graph, krate);
        for f in *forbidden {
            if reached.contains(*f) {
                broken.push(format!("{krate} depends on {f}: {why}"));
            }
        }
    }
    assert!(broken.is_empty(), "{}", broken.join("\n"));
}

#[test]
fn the_graph_is_the_real_one() {
    // The rules above are only worth something if the graph is read right:
    // the command depends on every stage, the evaluation on the simulator
    // through the runtime's types.
    let graph = normal_dependency_graph();
    let phd = reach(&graph, "phd");
    for stage in [
        "phd-compiler",
        "phd-analysis",
        "phd-eval",
        "phd-runtime",
        "phd-sim",
        "phd-record",
    ] {
        assert!(phd.contains(stage), "phd does not reach {stage}: {phd:?}");
    }
    let eval = reach(&graph, "phd-eval");
    assert!(eval.contains("phd-sim") && eval.contains("phd-runtime"));
    // Dev-only edges are left out: the runtime's tests use tempfile.
    assert!(!reach(&graph, "phd-runtime").contains("tempfile"));
}

#[test]
fn the_lock_graph_contains_what_cargo_resolves_for_this_host() {
    use std::os::unix::fs::FileTypeExt;
    let lock = normal_dependency_graph();
    let resolved = match cargo_metadata_graph() {
        Ok(g) => g,
        Err(why) => {
            let null_ok =
                std::fs::metadata("/dev/null").is_ok_and(|m| m.file_type().is_char_device());
            assert!(!null_ok, "{why}");
            eprintln!("skipped: /dev/null is not a character device on this machine, so cargo's rustc probe fails ({why})");
            return;
        }
    };
    for (krate, deps) in &resolved {
        let ours = reach(&lock, krate);
        let missing: Vec<_> = reach(&resolved, krate).difference(&ours).cloned().collect();
        assert!(
            missing.is_empty(),
            "{krate}: cargo reaches {missing:?}, the lock graph does not ({deps:?})"
        );
    }
    // The workspace crates' own edges are the same (no platform-specific
    // dependencies among them).
    for krate in [
        "phd",
        "phd-runtime",
        "phd-compiler",
        "phd-analysis",
        "phd-eval",
        "phd-record",
    ] {
        let ws = |g: &BTreeMap<String, BTreeSet<String>>| -> BTreeSet<String> {
            reach(g, krate)
                .into_iter()
                .filter(|p| p.starts_with("phd"))
                .collect()
        };
        assert_eq!(ws(&lock), ws(&resolved), "{krate}");
    }
}
