//! The dependency rules of ARCHITECTURE.md, read from `cargo metadata`:
//! each stage crate's normal (non-dev) dependencies, followed transitively,
//! must not reach what the stage may not know of. The runtime in
//! particular deploys next to a robot without the simulator, the analysis
//! or the evaluation.

use std::collections::{BTreeMap, BTreeSet};
use std::process::{Command, Stdio};

use serde_json::Value;

/// Package name → names of its normal dependencies (build and dev edges
/// left out: a test may use the simulator, the deployed crate may not).
fn normal_dependency_graph() -> BTreeMap<String, BTreeSet<String>> {
    // Only the host's packages: a fresh machine has not downloaded the
    // Windows-only crates, and --offline must not need them.
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--offline"])
        .args(["--filter-platform", &host_triple()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        // cargo may run `rustc -` for target information, which reads
        // stdin: the test's own stdin (a terminal, a pipe) is not its input.
        .stdin(Stdio::null())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata: {}",
        String::from_utf8_lossy(&out.stderr)
    );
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
    graph
}

/// The triple rustc builds for by default, from `rustc -vV`.
fn host_triple() -> String {
    let out = Command::new("rustc")
        .arg("-vV")
        .stdin(Stdio::null())
        .output()
        .expect("rustc -vV runs");
    let text = String::from_utf8(out.stdout).expect("rustc -vV is UTF-8");
    text.lines()
        .find_map(|l| l.strip_prefix("host: "))
        .expect("rustc -vV names its host")
        .to_string()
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
