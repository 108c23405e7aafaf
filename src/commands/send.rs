//! `phd send`: uploads a Movemaster command file over the serial line as
//! the real clients do (the profile's settings, `ER` after every line, `RS`
//! and a report of the failing line on error), then starts it with `RN`.
//! `--dry-run` prints what would be sent.

use anyhow::{bail, Context, Result};
use phd::pipeline::check::profile_of;
use phd_targets::movemaster::{serial, upload};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

#[derive(clap::Args)]
pub struct Args {
    /// The command file (`phd build --target movemaster`).
    file: PathBuf,
    /// The serial device, e.g. /dev/ttyUSB0.
    #[arg(long, required_unless_present = "dry_run")]
    port: Option<String>,
    /// The target profile (TOML); default: the RV-M1 profile shipped with phd.
    #[arg(long)]
    profile: Option<PathBuf>,
    /// Print what would be sent, and send nothing.
    #[arg(long)]
    dry_run: bool,
    /// Upload only; do not start the program.
    #[arg(long)]
    no_run: bool,
    /// How long to wait for each reply, ms.
    #[arg(long, default_value_t = 5000)]
    timeout_ms: u64,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let file = std::fs::read_to_string(&args.file)
        .with_context(|| format!("reading {}", args.file.display()))?;
    let profile = profile_of(args.profile.as_deref())?;
    let name = args.file.display();
    if args.dry_run {
        let s = &profile.serial;
        println!(
            "; would send to {} at {} baud, {} data bits, {:?} parity, {} stop bits, {:?} flow control",
            args.port.as_deref().unwrap_or("(no port)"),
            s.baud,
            s.data_bits,
            s.parity,
            s.stop_bits,
            s.flow_control
        );
        for line in upload::dry_run(&file, !args.no_run) {
            println!("{line}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let Some(port) = &args.port else {
        bail!("`--port DEVICE` is needed unless `--dry-run`");
    };
    let mut link = serial::open(port, &profile, Duration::from_millis(args.timeout_ms))
        .map_err(anyhow::Error::msg)?;
    match upload::upload(&file, &mut link, !args.no_run) {
        Ok(n) => {
            let ran = if args.no_run { "" } else { " and started it" };
            eprintln!("{name}: sent {n} commands to {port}{ran}");
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            eprintln!("{name}: {e}");
            Ok(ExitCode::from(1))
        }
    }
}
