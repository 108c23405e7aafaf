//! `phd send`: uploads a Movemaster command file over the serial line as
//! the real clients do (the profile's settings, `ER` after every line, `RS`
//! and a report of the failing line on error), then starts it with `RN`.
//! `--dry-run` loads the file into the controller emulator (every line the
//! controller would reject is an error) and prints what would be sent.
//! Both refuse a file whose header's source hash does not match the script
//! it names (beside the file), unless `--force`: the file was built from
//! another version of the script.

use super::output::out;
use anyhow::{Context, Result};
use phd::pipeline::check::profile_of;
use phd::pipeline::coded::bad_argument;
use phd_targets::movemaster::{emulator, fnv::fnv1a_64, serial, upload};
use std::path::{Path, PathBuf};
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
    /// Send a file whose source hash does not match its script.
    #[arg(long)]
    force: bool,
    /// How long to wait for each reply, ms.
    #[arg(long, default_value_t = 5000)]
    timeout_ms: u64,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let file = std::fs::read_to_string(&args.file)
        .with_context(|| format!("reading {}", args.file.display()))?;
    let profile = profile_of(args.profile.as_deref())?;
    let name = args.file.display();
    if let Err(why) = source_matches(&args.file, &file) {
        if !args.force {
            eprintln!("{name}: {why}; rebuild it with `phd build`, or send it anyway with --force");
            return Ok(ExitCode::from(1));
        }
        eprintln!("{name}: {why} (sent anyway: --force)");
    }
    if let Err(rejections) = emulator::load(&file, &profile, None) {
        for r in &rejections {
            eprintln!(
                "{name}:{}: the controller would reject it: {:?}: {}",
                r.line, r.rule, r.message
            );
        }
        eprintln!(
            "{name}: not sent: {} line(s) the controller rejects",
            rejections.len()
        );
        return Ok(ExitCode::from(1));
    }
    if args.dry_run {
        let s = &profile.serial;
        let mut text = format!(
            "; would send to {} at {} baud, {} data bits, {:?} parity, {} stop bits, {:?} flow control\n",
            args.port.as_deref().unwrap_or("(no port)"),
            s.baud,
            s.data_bits,
            s.parity,
            s.stop_bits,
            s.flow_control
        );
        for line in upload::dry_run(&file, !args.no_run) {
            text += &line;
            text.push('\n');
        }
        out(&text)?;
        return Ok(ExitCode::SUCCESS);
    }
    let Some(port) = &args.port else {
        return Err(bad_argument(
            "--port",
            "`--port DEVICE` is needed unless `--dry-run`",
        ));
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

/// Checks the header's `; source: NAME (fnv1a-64 HEX)` against the script
/// NAME beside the file: Ok when it matches or the file names none.
fn source_matches(path: &Path, file: &str) -> std::result::Result<(), String> {
    let Some(header) = file.lines().find_map(|l| l.strip_prefix("; source: ")) else {
        return Err("no `; source:` header: not a file `phd build` wrote".into());
    };
    let Some((script, hash)) = header
        .rsplit_once(" (fnv1a-64 ")
        .and_then(|(s, h)| Some((s, u64::from_str_radix(h.strip_suffix(')')?, 16).ok()?)))
    else {
        return Err(format!("a malformed source header `{header}`"));
    };
    let beside = path.parent().unwrap_or(Path::new(".")).join(script);
    let text = std::fs::read(&beside)
        .map_err(|e| format!("its script {} cannot be read ({e})", beside.display()))?;
    if fnv1a_64(&text) == hash {
        Ok(())
    } else {
        Err(format!(
            "built from another version of {} (fnv1a-64 {hash:016x}, the script now {:016x})",
            beside.display(),
            fnv1a_64(&text)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_source_header_must_match_the_script_beside_the_file() {
        let dir = tempfile::tempdir().expect("temp dir");
        let script = dir.path().join("t.phd");
        std::fs::write(&script, "task t {}\n").expect("write");
        let hash = fnv1a_64(b"task t {}\n");
        let file = format!("; phd\n; source: t.phd (fnv1a-64 {hash:016x})\n");
        let mvm = dir.path().join("t.mvm");
        assert_eq!(source_matches(&mvm, &file), Ok(()));
        std::fs::write(&script, "task t { }\n").expect("edit");
        assert!(source_matches(&mvm, &file).is_err_and(|e| e.contains("another version")));
        assert!(source_matches(&mvm, "XX 1,2\n").is_err());
    }
}
