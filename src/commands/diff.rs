//! `phd diff A B`: the semantic diff of two task scripts, for reviewing a
//! hand edit (phd_compiler::diff): subtasks added, removed, renamed, moved
//! or changed, values with units normalised, and the diagnostics the edit
//! introduces (a stiffness its evidence no longer allows, E0306). Exit
//! status 0 when the scripts mean the same, 1 when they differ, 2 when one
//! cannot be read or parsed.

use super::check::RobotArgs;
use anyhow::{Context, Result};
use phd::pipeline::check::LoadedRobot;
use phd_compiler::diagnostics::render_all;
use phd_compiler::diff::{diff_against, render_text, DiffError, Side};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The script before the edit.
    a: PathBuf,
    /// The script after the edit.
    b: PathBuf,
    /// Print the diff as JSON (for tools) instead of text.
    #[arg(long)]
    json: bool,
    /// Also compare the diagnostics against a robot model and target.
    #[command(flatten)]
    robot: RobotArgs,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let (status, report) = compare(&args.a, &args.b, args.json, &args.robot)?;
    print!("{report}");
    Ok(ExitCode::from(status))
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
}

/// The exit status and what to print on standard output; syntax errors go
/// to standard error as reports with file and line.
fn compare(a: &Path, b: &Path, json: bool, robot: &RobotArgs) -> Result<(u8, String)> {
    let (source_a, source_b) = (read(a)?, read(b)?);
    let (name_a, name_b) = (a.display().to_string(), b.display().to_string());
    // The same model and profiles as `phd check`.
    let loaded = LoadedRobot::load(&robot.spec(None))?;
    let against = loaded.against();
    let d = match diff_against(&source_a, &source_b, &against) {
        Ok(d) => d,
        Err(DiffError::Syntax { side, diagnostics }) => {
            let (name, source) = match side {
                Side::A => (&name_a, &source_a),
                Side::B => (&name_b, &source_b),
            };
            let color = std::io::stderr().is_terminal();
            eprint!("{}", render_all(&diagnostics, name, source, color));
            eprintln!("{name}: does not parse; nothing to compare");
            return Ok((2, String::new()));
        }
    };
    let status = if d.is_empty() { 0 } else { 1 };
    let report = if json {
        let value = serde_json::json!({
            "a": name_a,
            "b": name_b,
            "semantic_change": !d.is_empty(),
            "diff": d,
        });
        serde_json::to_string_pretty(&value)? + "\n"
    } else {
        render_text(&d, &name_a, &name_b)
    };
    Ok((status, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TASK: &str = "task t {\n  guarded a {\n    move along [0, 0, -1]\n    speed 20 mm/s\n    until force > 2 N\n  }\n}\n";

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
        let (status, text) = compare(&a, &b, false, &RobotArgs::default()).expect("compare");
        assert_eq!(status, 0, "{text}");
        assert!(text.ends_with("no semantic change\n"), "{text}");

        let faster = TASK.replace("speed 20 mm/s", "speed 0.03 m/s");
        let (_dir, a, b) = files(TASK, &faster);
        let (status, text) = compare(&a, &b, false, &RobotArgs::default()).expect("compare");
        assert_eq!(status, 1);
        assert!(
            text.contains("speed: 20 mm/s -> 0.03 m/s (= 30 mm/s)"),
            "{text}"
        );
    }

    #[test]
    fn json_carries_the_changes() {
        let (_dir, a, b) = files(TASK, &TASK.replace("> 2 N", "> 3 N"));
        let (status, text) = compare(&a, &b, true, &RobotArgs::default()).expect("compare");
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
        let (status, text) = compare(&a, &b, false, &robot).expect("compare");
        assert_eq!(status, 1);
        assert!(text.contains("! new [E0401]"), "{text}");
        let (_, text) = compare(&a, &b, false, &RobotArgs::default()).expect("compare");
        assert!(!text.contains("E0401"), "{text}");
    }

    #[test]
    fn unparsable_or_missing_files_are_errors() {
        let (_dir, a, b) = files(TASK, "task t { guarded a { speed 20 mm/s until } }");
        let (status, text) =
            compare(&a, &b, false, &RobotArgs::default()).expect("a syntax error is a report");
        assert_eq!((status, text.as_str()), (2, ""));
        let missing = a.with_file_name("missing.phd");
        let err = compare(&a, &missing, false, &RobotArgs::default()).expect_err("missing file");
        assert!(format!("{err:#}").contains("missing.phd"), "{err:#}");
    }
}
