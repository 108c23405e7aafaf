//! `phd diff A B`: the semantic diff of two task scripts, for reviewing a
//! hand edit (phd_compiler::diff): subtasks added, removed, renamed, moved
//! or changed, values with units normalised, and the diagnostics the edit
//! introduces (a stiffness its evidence no longer allows, E0306). Exit
//! status 0 when the scripts mean the same, 1 when they differ, 2 when one
//! cannot be read or parsed. Given git's seven external-diff arguments it
//! shows the repository path and exits 0 (git takes any other status as
//! the driver dying); `--format markdown` writes a pull-request comment.

use super::check::RobotArgs;
use super::output::{display_name, out, read_source};
use anyhow::Result;
use phd::pipeline::check::LoadedRobot;
use phd::pipeline::coded::bad_argument;
use phd_compiler::diagnostics::{render_all, render_short};
use phd_compiler::diff::{diff_against, render_markdown, render_text, DiffError, Side};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What `phd diff` prints.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum DiffFormat {
    /// One line per change, for a reviewer.
    #[default]
    Human,
    /// The new diagnostics of the second script, `file:line:col: severity[CODE]: message`.
    Short,
    /// The diff as JSON, for tools.
    Json,
    /// A pull-request comment.
    Markdown,
}

#[derive(clap::Args)]
pub struct Args {
    /// The script before the edit and the script after it; or the seven
    /// arguments git gives an external diff driver (path old-file old-hex
    /// old-mode new-file new-hex new-mode), see the README.
    #[arg(num_args = 2..=7, required = true)]
    files: Vec<PathBuf>,
    /// Print the diff as JSON (the same as `--format json`).
    #[arg(long)]
    json: bool,
    #[arg(long, value_enum, default_value_t)]
    format: DiffFormat,
    /// Also compare the diagnostics against a robot model and target.
    #[command(flatten)]
    robot: RobotArgs,
}

/// The two scripts to compare, the names to show, and whether git runs
/// this as its external diff driver (then the exit status is 0: git
/// takes any other as the driver dying).
struct Sides {
    a: PathBuf,
    b: PathBuf,
    name_a: String,
    name_b: String,
    git: bool,
}

fn sides(files: &[PathBuf]) -> Result<Sides> {
    match files {
        [a, b] => Ok(Sides {
            a: a.clone(),
            b: b.clone(),
            name_a: display_name(a),
            name_b: display_name(b),
            git: false,
        }),
        [path, old, _, _, new, _, _] => {
            let shown = path.display().to_string();
            Ok(Sides {
                a: old.clone(),
                b: new.clone(),
                name_a: format!("a/{shown}"),
                name_b: format!("b/{shown}"),
                git: true,
            })
        }
        _ => Err(bad_argument(
            "FILES",
            "give two scripts, or the seven arguments of a git external diff driver",
        )),
    }
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let s = sides(&args.files)?;
    let format = if args.json {
        DiffFormat::Json
    } else {
        args.format
    };
    let (status, report) = compare(&s, format, &args.robot)?;
    out(&report)?;
    Ok(ExitCode::from(if s.git { 0 } else { status }))
}

/// A side git marks as missing (an added or deleted file) is empty.
fn read_side(path: &Path) -> Result<String> {
    if path.as_os_str() == "/dev/null" {
        return Ok(String::new());
    }
    read_source(path)
}

/// The exit status and what to print on standard output; syntax errors go
/// to standard error as reports with file and line.
fn compare(s: &Sides, format: DiffFormat, robot: &RobotArgs) -> Result<(u8, String)> {
    let (source_a, source_b) = (read_side(&s.a)?, read_side(&s.b)?);
    let (name_a, name_b) = (&s.name_a, &s.name_b);
    if source_a.is_empty() || source_b.is_empty() {
        let what = if source_a.is_empty() {
            "new file"
        } else {
            "deleted file"
        };
        return Ok((1, format!("--- {name_a}\n+++ {name_b}\n{what}\n")));
    }
    // The same model and profiles as `phd check`.
    let loaded = LoadedRobot::load(&robot.spec(None))?;
    let against = loaded.against();
    let d = match diff_against(&source_a, &source_b, &against) {
        Ok(d) => d,
        Err(DiffError::Syntax { side, diagnostics }) => {
            let (name, source) = match side {
                Side::A => (name_a, &source_a),
                Side::B => (name_b, &source_b),
            };
            let color = std::io::stderr().is_terminal();
            eprint!("{}", render_all(&diagnostics, name, source, color));
            eprintln!("{name}: does not parse; nothing to compare");
            return Ok((2, String::new()));
        }
    };
    let status = if d.is_empty() { 0 } else { 1 };
    let report = match format {
        DiffFormat::Json => {
            let value = serde_json::json!({
                "a": name_a,
                "b": name_b,
                "semantic_change": !d.is_empty(),
                "diff": d,
            });
            serde_json::to_string_pretty(&value)? + "\n"
        }
        DiffFormat::Human => render_text(&d, name_a, name_b),
        DiffFormat::Markdown => render_markdown(&d, name_a, name_b),
        DiffFormat::Short => {
            // The second script's diagnostics that the first did not have.
            let after = phd_compiler::check::check_all(&source_b, &against);
            let before = phd_compiler::check::check_all(&source_a, &against);
            let new: Vec<_> = after
                .into_iter()
                .filter(|d| {
                    !before
                        .iter()
                        .any(|b| b.code == d.code && b.message == d.message)
                })
                .collect();
            render_short(&new, name_b, &source_b)
        }
    };
    Ok((status, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TASK: &str = "task t {\n  guarded a {\n    move along [0, 0, -1]\n    speed 20 mm/s\n    until force > 2 N\n  }\n}\n";

    fn two(a: &Path, b: &Path) -> Sides {
        sides(&[a.to_path_buf(), b.to_path_buf()]).expect("two sides")
    }

    fn fmt(json: bool) -> DiffFormat {
        if json {
            DiffFormat::Json
        } else {
            DiffFormat::Human
        }
    }

    fn files(a: &str, b: &str) -> (tempfile::TempDir, PathBuf, PathBuf) {
        let dir = tempfile::tempdir().expect("temp dir");
        let (pa, pb) = (dir.path().join("a.phd"), dir.path().join("b.phd"));
        std::fs::write(&pa, a).expect("write a");
        std::fs::write(&pb, b).expect("write b");
        (dir, pa, pb)
    }

    #[test]
    fn exit_status_says_whether_the_meaning_changed() {
        let commented = TASK.replace("speed 20 mm/s", "speed 0.02 m/s // as before");
        let (_dir, a, b) = files(TASK, &commented);
        let (status, text) =
            compare(&two(&a, &b), fmt(false), &RobotArgs::default()).expect("compare");
        assert_eq!(status, 0, "{text}");
        assert!(text.ends_with("no semantic change\n"), "{text}");

        let faster = TASK.replace("speed 20 mm/s", "speed 0.03 m/s");
        let (_dir, a, b) = files(TASK, &faster);
        let (status, text) =
            compare(&two(&a, &b), fmt(false), &RobotArgs::default()).expect("compare");
        assert_eq!(status, 1);
        assert!(
            text.contains("speed: 20 mm/s -> 0.03 m/s (= 30 mm/s)"),
            "{text}"
        );
    }

    #[test]
    fn json_carries_the_changes() {
        let (_dir, a, b) = files(TASK, &TASK.replace("> 2 N", "> 3 N"));
        let (status, text) =
            compare(&two(&a, &b), fmt(true), &RobotArgs::default()).expect("compare");
        assert_eq!(status, 1);
        let v: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
        assert_eq!(v["semantic_change"], true);
        let change = &v["diff"]["subtasks"][0]["changes"][0];
        assert_eq!(change["part"], "until");
        assert_eq!(change["before"], "force > 2 N");
        assert_eq!(change["after"], "force > 3 N");
    }

    /// A path point moved out of the RV-M1's reach is a new E0401 with
    /// `--robot`, and no diagnostic without it.
    #[test]
    fn robot_checks_with_robot() {
        let near = "task t {\n  robot rv_m1\n  tool g at [0, 0, 105] mm\n\n  guarded a {\n    path [[300, 0, 250], [350, 0, 250]] mm buffer 2 mm\n    speed 20 mm/s\n  }\n}\n";
        let far = near.replace("[350, 0, 250]", "[900, 0, 250]");
        let (_dir, a, b) = files(near, &far);
        let robot = RobotArgs {
            robot: Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("targets/robots/rv_m1.urdf")),
            ..RobotArgs::default()
        };
        let (status, text) = compare(&two(&a, &b), fmt(false), &robot).expect("compare");
        assert_eq!(status, 1);
        assert!(text.contains("! new [E0401]"), "{text}");
        let (_, text) = compare(&two(&a, &b), fmt(false), &RobotArgs::default()).expect("compare");
        assert!(!text.contains("E0401"), "{text}");
    }

    #[test]
    fn unparsable_or_missing_files_are_errors() {
        let (_dir, a, b) = files(TASK, "task t { guarded a { speed 20 mm/s until } }");
        let (status, text) = compare(&two(&a, &b), fmt(false), &RobotArgs::default())
            .expect("a syntax error is a report");
        assert_eq!((status, text.as_str()), (2, ""));
        let missing = a.with_file_name("missing.phd");
        let err = compare(&two(&a, &missing), fmt(false), &RobotArgs::default())
            .expect_err("missing file");
        assert!(format!("{err:#}").contains("missing.phd"), "{err:#}");
    }
}
