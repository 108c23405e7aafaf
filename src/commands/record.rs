//! `phd record`: demonstrations taught on an arm — from an LCM event log
//! (`--log`, offline and byte-deterministic) or live from the bus
//! (`--lcm`, with a progress line) — written as the CSV files `phd
//! analyze` reads. The pose is the URDF chain's forward kinematics, the
//! wrench the arm's external joint torques through (Jᵀ)⁺, the gripper's
//! state its `SCHUNK_WSG_STATUS`; each gripper closing begins a
//! demonstration and its opening ends it.

use anyhow::Result;
use phd::pipeline::record;
use phd_record::live::{record_live, LiveLimits, Progress};
use phd_record::{Recording, Source, SplitConfig, StreamReader};
use phd_runtime::arm::ArmKind;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

#[derive(clap::Args)]
pub struct Args {
    /// An event log written by `lcm-logger` (or `phd run --record`).
    #[arg(long, conflicts_with = "lcm", required_unless_present = "lcm")]
    log: Option<PathBuf>,
    /// Record live from this LCM provider URL (`udpm://…`, `memq://`).
    #[arg(long)]
    lcm: Option<String>,
    /// The arm's Drake driver: `drake-iiwa` (IIWA_STATUS) or `drake-panda`
    /// (PANDA_STATUS).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(ArmKind::NAMES))]
    arm: String,
    /// The robot model (URDF) whose chain gives the tool pose and Jacobian.
    #[arg(long)]
    robot: PathBuf,
    /// The chain's base link; default: the URDF's root.
    #[arg(long)]
    base: Option<String>,
    /// The chain's tool link; default: the chain's only leaf.
    #[arg(long)]
    tip: Option<String>,
    /// The world taught in (a built-in name or a TOML file): samples are
    /// written in its frame, placed for the URDF's robot
    /// (`[placements.ROBOT]`, else `[placement]`), and it is copied as
    /// `world.toml` beside them; default: the base frame.
    #[arg(long)]
    world: Option<String>,
    #[command(flatten)]
    placement: super::placement::PlacementArgs,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Write into a folder that is not empty.
    #[arg(long)]
    force: bool,
    /// Take the force from this channel (a force/torque sensor's
    /// `phd.wrench_t` or `phd.demo_sample_t`, base frame, N; its newest
    /// message before each status) instead of the joint-torque estimate.
    #[arg(long)]
    wrench_channel: Option<String>,
    /// Each message on this channel (of any type) starts a demonstration,
    /// the next stops it, instead of the gripper's closing and opening.
    #[arg(long)]
    marker_channel: Option<String>,
    /// The gripper is closed while its fingers press with this force, N.
    #[arg(long, default_value_t = 5.0, value_parser = super::positive_number)]
    grip_force_n: f64,
    /// Rest kept before each closing and after each opening, s; the bias
    /// is the mean force over the rest before.
    #[arg(long, default_value_t = 0.25, value_parser = super::positive_number)]
    rest_s: f64,
    /// Keep the bias in the forces (it is still measured and written).
    #[arg(long)]
    keep_bias: bool,
    /// The force sensor's range, N: a larger force is an error.
    #[arg(long, default_value_t = 150.0, value_parser = super::positive_number)]
    force_range_n: f64,
    /// |f| above the bias that counts as contact, N.
    #[arg(long, default_value_t = 2.0, value_parser = super::positive_number)]
    contact_n: f64,
    /// The largest bias change over a demonstration, N.
    #[arg(long, default_value_t = 1.0, value_parser = super::positive_number)]
    max_bias_drift_n: f64,
    /// With --lcm: stop after this many demonstrations (else on Ctrl-C or
    /// when the arm falls silent).
    #[arg(long, requires = "lcm")]
    demos: Option<usize>,
    /// With --lcm: the arm silent this long ends the recording, s.
    #[arg(long, default_value_t = 2.0, value_parser = super::positive_number)]
    silence_s: f64,
}

impl Args {
    fn split_config(&self, robot_name: &str) -> Result<SplitConfig> {
        let placement =
            record::placement(self.world.as_deref(), robot_name, &self.placement.parse()?)?;
        Ok(SplitConfig {
            rest_window_s: self.rest_s,
            remove_bias: !self.keep_bias,
            force_range_n: self.force_range_n,
            contact_n: self.contact_n,
            max_bias_drift_n: self.max_bias_drift_n,
            placement,
            ..SplitConfig::default()
        })
    }
}

pub fn run(args: &Args) -> Result<ExitCode> {
    phd::pipeline::files::check_output_folder(&args.out, args.force)?;
    let reader = record::reader(
        &args.arm,
        &args.robot,
        args.base.as_deref(),
        args.tip.as_deref(),
        args.grip_force_n,
        record::Channels {
            wrench: args.wrench_channel.as_deref(),
            marker: args.marker_channel.as_deref(),
        },
    )?;
    let config = args.split_config(&reader.chain().robot_name)?;
    let result = match (&args.log, &args.lcm) {
        (Some(log), _) => record::from_log(log, reader, &config).map(|r| (r, log_source(log))),
        (None, Some(url)) => live(url, reader, &config, args).map(|r| (r, format!("lcm {url}"))),
        (None, None) => unreachable!("clap requires --log or --lcm"),
    };
    let ((recording, reader), what) = match result {
        Ok(r) => r,
        Err(e) => match e.downcast_ref::<phd_record::RecordError>() {
            Some(r) => {
                eprintln!("{r}");
                return Ok(ExitCode::from(1));
            }
            None => return Err(e),
        },
    };
    let source = Source {
        what,
        robot_file: record::file_name(&args.robot),
    };
    record::write(&args.out, &recording, &reader, &config, &source)?;
    if let Some(world) = &args.world {
        record::write_world(&args.out, world)?;
    }
    summary(&recording, args);
    Ok(ExitCode::SUCCESS)
}

fn log_source(log: &std::path::Path) -> String {
    format!("log {}", record::file_name(log))
}

fn live(
    url: &str,
    reader: StreamReader,
    config: &SplitConfig,
    args: &Args,
) -> Result<(Recording, StreamReader)> {
    let stop = phd_runtime::node::stop_on_ctrl_c()?;
    let mut bus = phd_runtime::bus::Bus::new(url)?;
    phd_record::live::subscribe(&mut bus, &reader)?;
    let limits = LiveLimits {
        demonstrations: args.demos,
        silence: Duration::from_secs_f64(args.silence_s),
        startup: Duration::from_secs(30),
    };
    let out = record_live(&mut bus, reader, config, &limits, &stop, progress_line)?;
    eprintln!();
    Ok(out)
}

/// `samples 1234  force 3.2 N  grip closed  demonstrations 2`, in place.
fn progress_line(p: &Progress) {
    if p.samples % 20 != 1 {
        return;
    }
    let f = p.sample.force_n;
    let force = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    let grip = if p.sample.grip_closed {
        "closed"
    } else {
        "open"
    };
    eprint!(
        "\rsamples {:>7}  force {force:6.2} N  grip {grip:6}  demonstrations {}",
        p.samples, p.demonstrations
    );
    let _ = std::io::stderr().flush();
}

fn summary(recording: &Recording, args: &Args) {
    println!(
        "recorded {} demonstrations at {} Hz to {}",
        recording.demos.len(),
        recording.sample_rate_hz,
        args.out.display()
    );
    for d in &recording.demos {
        let b = d.bias_n;
        println!(
            "  {}: {} samples, bias [{:.3}, {:.3}, {:.3}] N{}{}",
            d.demonstration.name,
            d.demonstration.samples.len(),
            b[0],
            b[1],
            b[2],
            if args.keep_bias {
                " (kept)"
            } else {
                " (removed)"
            },
            if d.in_contact { ", contact" } else { "" }
        );
    }
}
