//! `phd build`: a checked script to a target's program. With `--target
//! movemaster`, a line-numbered Movemaster command file for the profile's
//! robot (RV-M1 by default), or the diagnostics of what it cannot do: the
//! same checks as `phd check` with the same options (phd_targets::build).

use super::check::{refuse, RobotArgs};
use super::output::{emit, Format};
use anyhow::Result;
use phd::pipeline::check::{build_movemaster, Built, RobotSpec, Target};
use phd::pipeline::coded::bad_argument;
use phd::pipeline::files::{check_output, write_output, Overwrite};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The script to build.
    pub file: PathBuf,
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The target profile (TOML); default: the RV-M1 profile shipped with phd.
    #[arg(long)]
    pub profile: Option<PathBuf>,
    /// Where to write the program; default: the script with `.mvm`. Its
    /// source map goes beside it, with `.map` appended.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Replace an existing program (never the script itself).
    #[arg(long)]
    pub force: bool,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    if args.robot.target != Some(Target::Movemaster) {
        return Err(bad_argument(
            "--target",
            "`phd build` needs `--target movemaster` (the only backend that writes a program)",
        ));
    }
    if args.robot.robot.is_none() {
        return Err(bad_argument(
            "--robot",
            "`phd build` needs `--robot URDF` to check that every position is reachable",
        ));
    }
    let name = args.file.display().to_string();
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| args.file.with_extension("mvm"));
    let policy = Overwrite::new(args.force).reading(&args.file);
    check_output(&out, &policy)?;
    // Beside the program: each `PD` and test line and its script line.
    let map_out = (out.as_os_str() != "-").then(|| {
        let mut name = out.clone().into_os_string();
        name.push(".map");
        PathBuf::from(name)
    });
    if let Some(m) = &map_out {
        check_output(m, &policy)?;
    }
    let spec = RobotSpec {
        profile: args.profile.clone(),
        ..args.robot.spec(None)
    };
    match build_movemaster(&args.file, &spec)? {
        Built::File {
            file,
            map,
            commands,
            checked,
        } => {
            emit(args.format, &checked.diagnostics, &name, &checked.source)?;
            write_output(&out, &file, &policy)?;
            if let Some(m) = &map_out {
                write_output(m, &map, &policy)?;
            }
            if args.format.chatty() {
                eprintln!("{name}: wrote {} ({commands} commands)", out.display());
            }
            Ok(ExitCode::SUCCESS)
        }
        Built::Refused(checked) => refuse(&checked, "built", args.format),
    }
}
