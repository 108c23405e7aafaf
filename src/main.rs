//! The `phd` command: robot programming by human demonstration.
//!
//! Each subcommand lives in `src/commands/<name>.rs` with an `Args` struct
//! and a `run` function that parses, calls one function of the `phd`
//! library (`src/pipeline/`) and prints.

mod commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "phd",
    version,
    about = "Robot programming by human demonstration"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Rewrite scripts in the canonical layout (or check that they are).
    Fmt(commands::fmt::Args),
    /// A language server for .phd scripts over stdio (diagnostics as you
    /// type, formatting, hover with evidence, symbols, definitions, fixes).
    Lsp(commands::lsp::Args),
    /// The whole pipeline on a simulated task: demonstrations, analysis,
    /// check, Movemaster file, LCM run; artefacts in one folder.
    Demo(commands::demo::Args),
    /// Analyse demonstrations into a task script (thesis ch. 2-5).
    Analyze(commands::analyze::Args),
    /// Check scripts: names, units, directions, stiffness ranges, evidence;
    /// with --robot, reachability and speeds; with --target, what it can sense.
    Check(commands::check::Args),
    /// Semantic diff of two scripts for review: subtasks, values with units
    /// normalised, diagnostics the edit introduces; exit 1 when they differ.
    Diff(commands::diff::Args),
    /// Build a checked script for a target: a Movemaster command file.
    Build(commands::build::Args),
    /// Upload a Movemaster command file over a serial line and run it.
    Send(commands::send::Args),
    /// Explain a diagnostic code (E0302), or list them all.
    Explain(commands::explain::Args),
    /// Simulate demonstrations of a world: CSV files plus ground truth.
    Demonstrate(commands::demonstrate::Args),
    /// Draw demonstrations over their world, and force against time (SVG).
    Plot(commands::plot::Args),
    /// Record demonstrations taught on an arm (Drake iiwa or Panda driver
    /// over LCM), from an event log or live: CSV files for `phd analyze`.
    Record(commands::record::Args),
    /// Run a checked script against a robot over LCM (compliance commands,
    /// robot state, task status); Ctrl-C stops safely.
    Run(commands::run::Args),
    /// A world's scene for the Drake peer: the misaligned workpiece in the
    /// robot base frame and the arm's start configuration (JSON).
    Scene(commands::scene::Args),
    /// A simulated compliant robot on LCM, against a misaligned world.
    SimRobot(commands::sim_robot::Args),
    /// A self-contained HTML report of an artefact folder: demonstrations,
    /// region and path, force profiles, success against misalignment.
    Report(commands::report::Args),
    /// Monte Carlo evaluation of a script on misaligned workpieces, beside
    /// a replay of the best demonstration.
    Sim(commands::sim::Args),
    /// Join the reports of `phd sim --shard K/N` runs into one.
    SimMerge(commands::sim::MergeArgs),
    /// The whole job on N fresh demonstration sets: how many analyse and
    /// check, pooled success against the replay baseline, the worst set.
    Eval(commands::eval::Args),
    /// Join the reports of `phd eval --shard K/N` runs into one.
    EvalMerge(commands::eval::MergeArgs),
}

/// `phd … | head` closes standard output early; `print!` then panics with
/// a broken pipe. Rust ignores SIGPIPE, and resetting it needs `unsafe`:
/// end quietly instead, as a program killed by SIGPIPE would (status 141).
fn quiet_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or_default();
        if message.contains("Broken pipe") || message.contains("os error 32") {
            std::process::exit(141);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_on_broken_pipe();
    let cli = Cli::parse();
    let result: anyhow::Result<ExitCode> = match cli.command {
        Command::Fmt(args) => commands::fmt::run(&args),
        Command::Lsp(args) => commands::lsp::run(&args),
        Command::Demo(args) => commands::demo::run(&args),
        Command::Analyze(args) => commands::analyze::run(&args),
        Command::Check(args) => commands::check::run(&args),
        Command::Diff(args) => commands::diff::run(&args),
        Command::Build(args) => commands::build::run(&args),
        Command::Send(args) => commands::send::run(&args),
        Command::Explain(args) => commands::explain::run(&args),
        Command::Demonstrate(args) => commands::demonstrate::run(&args),
        Command::Plot(args) => commands::plot::run(&args),
        Command::Record(args) => commands::record::run(&args),
        Command::Run(args) => commands::run::run(&args),
        Command::Scene(args) => commands::scene::run(&args),
        Command::SimRobot(args) => commands::sim_robot::run(&args),
        Command::Report(args) => commands::report::run(&args),
        Command::Sim(args) => commands::sim::run(&args),
        Command::SimMerge(args) => commands::sim::merge(&args),
        Command::Eval(args) => commands::eval::run(&args),
        Command::EvalMerge(args) => commands::eval::merge(&args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            let pipe = err.chain().any(|e| {
                e.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            });
            if pipe {
                return ExitCode::from(141);
            }
            // A coded error says what and where itself; the contexts
            // around it would only put the code in the middle.
            match phd::pipeline::coded::coded_text(&err) {
                Some(text) => eprintln!("{text}"),
                None => eprintln!("error: {err:#}"),
            }
            ExitCode::from(2)
        }
    }
}
