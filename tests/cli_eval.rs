//! `phd eval` from the command line: fresh demonstration sets, analysed,
//! checked and evaluated; run in two shards and merged it gives the same
//! bytes as one run; the pooled figures are the sums of the sets'; a set
//! counted twice is refused.

use std::path::Path;
use std::process::Command;

fn phd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_phd"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c.env("LCM_DEFAULT_URL", "memq://");
    c
}

fn eval(json: &Path, shard: Option<&str>) {
    let mut c = phd();
    c.args([
        "eval",
        "--world",
        "obstacles2d",
        "--sets",
        "3",
        "--count",
        "4",
        "--trials",
        "2",
        "--seed",
        "71",
        "--rate-hz",
        "250",
        "--json",
    ])
    .arg(json);
    if let Some(s) = shard {
        c.args(["--shard", s]);
    }
    let out = c.output().expect("phd runs");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn two_shards_merged_are_the_one_run_and_pool_their_sets() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (all, a, b, merged) = (
        tmp.path().join("all.json"),
        tmp.path().join("a.json"),
        tmp.path().join("b.json"),
        tmp.path().join("merged.json"),
    );
    eval(&all, None);
    eval(&a, Some("1/2"));
    eval(&b, Some("2/2"));
    let out = phd()
        .arg("eval-merge")
        .arg(&b)
        .arg(&a)
        .arg("--json")
        .arg(&merged)
        .output()
        .expect("phd runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        read(&merged),
        read(&all),
        "merged shards differ from one run"
    );

    // Shard 1/2 holds sets 0 and 2, shard 2/2 set 1.
    let value: serde_json::Value = serde_json::from_str(&read(&a)).expect("json");
    let indices: Vec<u64> = value["sets"]
        .as_array()
        .expect("sets")
        .iter()
        .filter_map(|s| s["index"].as_u64())
        .collect();
    assert_eq!(indices, [0, 2]);

    // The pooled task figure is the sum over the evaluated sets.
    let value: serde_json::Value = serde_json::from_str(&read(&all)).expect("json");
    let sets = value["sets"].as_array().expect("sets");
    assert_eq!(sets.len(), 3);
    let (mut ok, mut n) = (0, 0);
    for s in sets {
        assert_eq!(
            s["seed"].as_u64(),
            Some(71 + s["index"].as_u64().expect("index"))
        );
        if s["outcome"]["status"] == "evaluated" {
            ok += s["outcome"]["task"]["successes"]
                .as_u64()
                .expect("successes");
            n += s["outcome"]["task"]["trials"].as_u64().expect("trials");
        }
    }
    assert_eq!(value["totals"]["task"]["successes"].as_u64(), Some(ok));
    assert_eq!(value["totals"]["task"]["trials"].as_u64(), Some(n));
    assert_eq!(
        n,
        2 * value["totals"]["evaluated"].as_u64().expect("evaluated")
    );

    // The same shard twice would count its sets twice.
    let out = phd()
        .arg("eval-merge")
        .arg(&a)
        .arg(&a)
        .output()
        .expect("phd runs");
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("counted twice"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `--trials 0` only analyses and checks: every set of the world the CI
/// suite already analyses counts as checked, none runs a trial.
#[test]
fn without_trials_eval_counts_the_sets_that_analyse_and_check() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let json = tmp.path().join("checked.json");
    let out = phd()
        .args([
            "eval",
            "--world",
            "obstacles2d",
            "--sets",
            "2",
            "--count",
            "5",
            "--trials",
            "0",
            "--seed",
            "1100",
            "--json",
        ])
        .arg(&json)
        .output()
        .expect("phd runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("analysed and checked: 2/2"), "{stdout}");
    let value: serde_json::Value = serde_json::from_str(&read(&json)).expect("json");
    for s in value["sets"].as_array().expect("sets") {
        assert_eq!(s["outcome"]["status"], "checked", "{s}");
    }
    assert_eq!(value["totals"]["evaluated"].as_u64(), Some(2));
    assert!(value["totals"]["task"].is_null());
}
