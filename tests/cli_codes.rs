//! One case per pipeline code (A00xx analysis, W00xx world file, F00xx
//! files, U0001 arguments, P00xx peers, D0017 sidecar): each builds the bad input from the shipped
//! demonstrations, runs the command a user would, and must get exit 2 and
//! `error[CODE]` first, naming the file (and line) or the demonstration;
//! the message is snapshotted (the temporary folder shown as `$TMP`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn s(p: &Path) -> String {
    p.to_str().expect("utf-8 path").to_string()
}

/// A copy of a shipped demonstration folder (`examples/demos/NAME`).
fn copy_demos(tmp: &Path, name: &str) -> PathBuf {
    let to = tmp.join(name);
    std::fs::create_dir_all(&to).expect("mkdir");
    for e in std::fs::read_dir(root().join("examples/demos").join(name)).expect("demos") {
        let p = e.expect("entry").path();
        std::fs::copy(&p, to.join(p.file_name().expect("name"))).expect("copy");
    }
    to
}

/// Rewrites a file of the folder through `f`.
fn edit(path: &Path, f: impl Fn(&str) -> String) {
    let text = std::fs::read_to_string(path).expect("read");
    std::fs::write(path, f(&text)).expect("write");
}

/// Each sample row of a CSV through `f` (cells), metadata and header kept.
fn edit_rows(path: &Path, f: impl Fn(&mut Vec<String>)) {
    edit(path, |text| {
        let mut out = String::new();
        let mut header_seen = false;
        for line in text.lines() {
            if line.starts_with('#') || !header_seen {
                header_seen |= !line.starts_with('#');
                out += line;
            } else {
                let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
                f(&mut cells);
                out += &cells.join(",");
            }
            out.push('\n');
        }
        out
    });
}

/// Each sample row of every CSV of `dir` through `f`, sidecars removed
/// (their labels and truth would no longer fit).
fn edit_all_rows(dir: &Path, names: &[&str], f: impl Fn(&mut Vec<String>) + Copy) {
    for e in std::fs::read_dir(dir).expect("dir") {
        let p = e.expect("entry").path();
        let name = p
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_string();
        if name.ends_with(".truth.json") {
            std::fs::remove_file(&p).expect("rm");
        } else if name.ends_with(".csv")
            && (names.is_empty() || names.iter().any(|n| name.starts_with(n)))
        {
            edit_rows(&p, f);
        }
    }
}

fn analyze(dir: &Path, extra: &[&str]) -> Vec<String> {
    let out = dir.parent().expect("parent").join("task.phd");
    let mut args = vec!["analyze".into(), s(dir), "-o".into(), s(&out)];
    args.extend(extra.iter().map(|a| a.to_string()));
    args
}

fn sim_replay(dir: &Path, world: &str) -> Vec<String> {
    let script = root().join(format!("examples/tasks/{world}.phd"));
    [
        "sim",
        &s(&script),
        "--world",
        world,
        "--demos",
        &s(dir),
        "--baseline",
        "replay",
        "--trials",
        "1",
    ]
    .iter()
    .map(|a| a.to_string())
    .collect()
}

fn world_file(tmp: &Path, f: impl Fn(&str) -> String) -> Vec<String> {
    let d = copy_demos(tmp, "obstacles2d");
    edit(&d.join("world.toml"), f);
    analyze(&d, &[])
}

type Setup = fn(&Path) -> Vec<String>;

/// Every case: the code, a name, how to make it.
const CASES: &[(&str, &str, Setup)] = &[
    ("A0001", "one_demonstration", |t| {
        let d = copy_demos(t, "obstacles2d");
        for i in 1..10 {
            let _ = std::fs::remove_file(d.join(format!("demo_{i:02}.csv")));
        }
        analyze(&d, &[])
    }),
    ("A0002", "mixed_worlds", |t| {
        let d = copy_demos(t, "obstacles2d");
        for i in [3, 7, 8] {
            edit(&d.join(format!("demo_{i:02}.csv")), |x| {
                x.replace("# world: obstacles2d", "# world: lid_on_box")
            });
        }
        analyze(&d, &[])
    }),
    ("A0003", "thirty_times_slower", |t| {
        let d = copy_demos(t, "obstacles2d");
        edit_rows(&d.join("demo_02.csv"), |c| {
            let t: f64 = c[0].parse().expect("t");
            c[0] = format!("{}", t * 30.0);
        });
        analyze(&d, &[])
    }),
    ("A0004", "every_demonstration_static", |t| {
        let d = copy_demos(t, "obstacles2d");
        for i in 0..10 {
            edit_rows(&d.join(format!("demo_{i:02}.csv")), |c| {
                c[1] = "100".into();
                c[2] = "0".into();
                c[3] = "50".into();
            });
        }
        analyze(&d, &[])
    }),
    ("A0005", "free_and_contact_demonstrations", |t| {
        // Five free-motion and five contact demonstrations, their world
        // lines removed: they do not segment alike.
        let d = t.join("mixed");
        std::fs::create_dir(&d).expect("mkdir");
        for (world, prefix) in [("obstacles2d", "a"), ("corner", "b")] {
            for i in 0..5 {
                let from = root().join(format!("examples/demos/{world}/demo_{i:02}.csv"));
                let text = std::fs::read_to_string(from).expect("read");
                let kept: String = text
                    .lines()
                    .filter(|l| !l.starts_with("# world:"))
                    .map(|l| format!("{l}\n"))
                    .collect();
                std::fs::write(d.join(format!("{prefix}_{i}.csv")), kept).expect("write");
            }
        }
        analyze(&d, &[])
    }),
    ("A0006", "contact_demonstrated_ten_times_faster", |t| {
        // The corner set with every time divided by 10: averaged back to
        // the analysis rate, its contact states are too coarse to read.
        let d = copy_demos(t, "corner");
        edit_all_rows(&d, &[], |c| {
            let t: f64 = c[0].parse().expect("t");
            c[0] = format!("{}", t * 0.1);
        });
        analyze(&d, &[])
    }),
    ("A0007", "obstacle_passed_on_both_sides", |t| {
        // Half the demonstrations mirrored in y: they pass the obstacles
        // on the other side (assumption 5).
        let d = copy_demos(t, "obstacles2d");
        std::fs::remove_file(d.join("world.toml")).expect("rm");
        edit_all_rows(
            &d,
            &["demo_05", "demo_06", "demo_07", "demo_08", "demo_09"],
            |c| {
                let y: f64 = c[2].parse().expect("y");
                c[2] = format!("{}", -y);
            },
        );
        analyze(&d, &[])
    }),
    ("A0011", "another_tool_mass", |t| {
        let d = copy_demos(t, "obstacles2d");
        edit(&d.join("demo_04.csv"), |x| {
            x.replace("# tool_mass_kg: 0.35", "# tool_mass_kg: 0.5")
        });
        for e in std::fs::read_dir(&d).expect("dir") {
            let p = e.expect("entry").path();
            if p.to_string_lossy().ends_with(".truth.json") {
                std::fs::remove_file(p).expect("rm");
            }
        }
        analyze(&d, &[])
    }),
    ("A0009", "placement_at_1e308_mm", |t| {
        let d = copy_demos(t, "obstacles2d");
        analyze(&d, &["--world-origin-mm", "1e308,0,0"])
    }),
    ("A0010", "out_of_reach", |t| {
        let d = copy_demos(t, "obstacles2d");
        analyze(&d, &["--world-origin-mm", "3000,0,0"])
    }),
    ("D0017", "replay_without_sidecars", |t| {
        let d = copy_demos(t, "obstacles2d");
        for i in 0..10 {
            std::fs::remove_file(d.join(format!("demo_{i:02}.truth.json"))).expect("rm");
        }
        sim_replay(&d, "obstacles2d")
    }),
    ("A0012", "no_demonstration_reaches_its_goal", |t| {
        // The ground truth moved 50 mm: no demonstration ends at the goal
        // of the workpiece it says it was recorded on.
        let d = copy_demos(t, "corner");
        for i in 0..10 {
            edit(&d.join(format!("demo_{i:02}.truth.json")), |x| {
                let mut v: serde_json::Value = serde_json::from_str(x).expect("json");
                v["misalignment"]["translation_mm"] = serde_json::json!([50.0, 0.0, 0.0]);
                v.to_string()
            });
        }
        sim_replay(&d, "corner")
    }),
    ("W0001", "malformed_world_toml", |t| {
        world_file(t, |x| x.replace("friction = 0.45", "friction = = 0.45"))
    }),
    ("W0002", "nan_placement", |t| {
        world_file(t, |x| {
            x.replace(
                "origin_mm = [300.0, -220.0, 70.0]",
                "origin_mm = [nan, -220.0, 70.0]",
            )
        })
    }),
    ("W0002", "infinite_tool_mass", |t| {
        world_file(t, |x| {
            x.replace("tool_mass_kg = 0.35", "tool_mass_kg = inf")
        })
    }),
    ("W0003", "unknown_world", |_| {
        [
            "demonstrate",
            "--world",
            "cornr",
            "--count",
            "1",
            "--out",
            "never",
        ]
        .iter()
        .map(|a| a.to_string())
        .collect()
    }),
    ("F0001", "output_exists", |t| {
        let d = copy_demos(t, "obstacles2d");
        std::fs::write(t.join("task.phd"), "// hand-edited\n").expect("write");
        analyze(&d, &[])
    }),
    ("F0002", "output_is_an_input", |t| {
        let d = copy_demos(t, "obstacles2d");
        let mut a = analyze(&d, &["--force"]);
        a[3] = s(&d.join("demo_00.csv"));
        a
    }),
    ("F0003", "output_is_a_link", |t| {
        let d = copy_demos(t, "obstacles2d");
        std::fs::write(t.join("elsewhere.phd"), "").expect("write");
        std::os::unix::fs::symlink(t.join("elsewhere.phd"), t.join("task.phd")).expect("link");
        analyze(&d, &["--force"])
    }),
    ("F0004", "folder_not_empty", |t| {
        let d = copy_demos(t, "obstacles2d");
        [
            "demonstrate",
            "--world",
            "corner",
            "--count",
            "1",
            "--out",
            &s(&d),
        ]
        .iter()
        .map(|a| a.to_string())
        .collect()
    }),
    ("F0005", "output_is_a_folder", |t| {
        let d = copy_demos(t, "obstacles2d");
        let mut a = analyze(&d, &["--force"]);
        a[3] = s(&d);
        a
    }),
    ("F0006", "no_such_folder", |t| {
        analyze(&t.join("missing"), &[])
    }),
    ("F0007", "no_such_output_folder", |t| {
        let d = copy_demos(t, "obstacles2d");
        let mut a = analyze(&d, &[]);
        a[3] = s(&t.join("no/such/dir/task.phd"));
        a
    }),
    ("U0001", "no_demonstrations_asked_for", |t| {
        ["demonstrate", "--world", "corner", "--count", "0", "--out"]
            .iter()
            .map(|a| a.to_string())
            .chain([s(&t.join("demos"))])
            .collect()
    }),
];

#[test]
fn every_case_gives_its_code_first() {
    for (code, name, setup) in CASES {
        let tmp = tempfile::tempdir().expect("tempdir");
        let args = setup(tmp.path());
        let out = Command::new(env!("CARGO_BIN_EXE_phd"))
            .args(&args)
            .current_dir(tmp.path())
            .env("LCM_DEFAULT_URL", "memq://")
            .output()
            .expect("phd runs");
        let err = String::from_utf8_lossy(&out.stderr).replace(&s(tmp.path()), "$TMP");
        assert_eq!(out.status.code(), Some(2), "{code} {name}: {err}");
        assert!(
            err.starts_with(&format!("error[{code}]: ")),
            "{code} {name}: {err}"
        );
        assert!(!tmp.path().join("task.phd").is_file() || *code == "F0001" || *code == "F0003");
        insta::assert_snapshot!(format!("{code}_{name}"), err);
        let explained = Command::new(env!("CARGO_BIN_EXE_phd"))
            .args(["explain", code])
            .output()
            .expect("phd runs");
        let text = String::from_utf8_lossy(&explained.stdout);
        assert!(
            text.starts_with(&format!("{code}: ")),
            "phd explain {code}: {text}"
        );
    }
}

/// The peer codes, with the Python the Drake peer runs replaced
/// (`PHD_DRAKE_PYTHON`): one that does not exist, one that exits at once.
const PEER_CASES: &[(&str, &str, &str)] = &[
    ("P0001", "drake_not_installed", "/no/such/python"),
    ("P0002", "drake_exits", "/bin/false"),
];

#[test]
fn peer_cases_give_their_code_first() {
    let script = s(&root().join("tests/arm/press_iiwa.phd"));
    for (code, name, python) in PEER_CASES {
        let tmp = tempfile::tempdir().expect("tempdir");
        let args = ["sim", &script, "--world", "lid_on_box", "--engine", "drake"];
        let out = Command::new(env!("CARGO_BIN_EXE_phd"))
            .args(args)
            .args(["--trials", "1"])
            .current_dir(tmp.path())
            .env("LCM_DEFAULT_URL", "memq://")
            .env("PHD_DRAKE_PYTHON", python)
            .output()
            .expect("phd runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{code} {name}: {err}");
        assert!(
            err.starts_with(&format!("error[{code}]: ")),
            "{code} {name}: {err}"
        );
        insta::assert_snapshot!(format!("{code}_{name}"), err);
    }
}

/// Codes no command-line case reaches: A0008 (no edit of a shipped set was
/// found that leaves a subtask with neither a separating signal nor motion;
/// its mapping is pinned in analysis/src/task/error.rs).
const NO_CASE_YET: &[&str] = &["A0008"];

/// The table's pipeline codes (and D0017) each have a case above.
#[test]
fn every_pipeline_code_has_a_case() {
    for info in phd_compiler::diagnostics::CODES {
        if (info.code.is_pipeline() || info.id == "D0017") && !NO_CASE_YET.contains(&info.id) {
            assert!(
                CASES.iter().any(|(c, _, _)| *c == info.id)
                    || PEER_CASES.iter().any(|(c, _, _)| *c == info.id),
                "no case for {} ({})",
                info.id,
                info.title
            );
        }
    }
}
