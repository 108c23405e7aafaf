//! `phd demonstrate --world W --count N --seed S --out DIR`: simulated
//! demonstrations of a world (a TOML file or a built-in world's name), one
//! CSV per demonstration plus a `.truth.json` sidecar with the ground truth,
//! and a copy of the world as `world.toml`.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A world TOML file, or a built-in world: obstacles2d, obstacles3d,
    /// corner, lid_on_box.
    #[arg(long)]
    world: String,
    /// Number of demonstrations.
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// Seed: the same seed gives the same demonstrations.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let (world, text) = phd_sim::worlds::resolve(&args.world, |p| {
        let path = Path::new(p);
        path.is_file()
            .then(|| std::fs::read_to_string(path).map_err(|e| e.to_string()))
    })
    .map_err(anyhow::Error::msg)?;
    if args.count == 0 {
        bail!("--count must be at least 1");
    }
    let written = write_demonstrations(&world, &text, args.count, args.seed, &args.out)?;
    let lengths = written.lengths_mm;
    let failed = written.failed;
    let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
    let min = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    println!(
        "wrote {} demonstrations of `{}` (seed {}) to {}: path length mean {mean:.0} mm, shortest {min:.0} mm",
        args.count,
        world.spec.name,
        args.seed,
        args.out.display()
    );
    if failed > 0 {
        eprintln!("{failed} demonstration(s) did not reach the goal");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// What [`write_demonstrations`] wrote.
#[derive(Debug, Clone)]
pub struct Written {
    /// Noise-free path length of every demonstration, mm.
    pub lengths_mm: Vec<f64>,
    /// Demonstrations that did not reach the goal (each warned about).
    pub failed: usize,
}

/// Simulates `count` demonstrations of `world` (its TOML `text` is copied as
/// `world.toml`) into `out`: one CSV and one ground-truth sidecar each.
pub fn write_demonstrations(
    world: &phd_sim::World,
    text: &str,
    count: usize,
    seed: u64,
    out: &Path,
) -> Result<Written> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    write(&out.join("world.toml"), text)?;
    let mut failed = 0;
    let mut lengths = Vec::new();
    for index in 0..count {
        let sim = phd_sim::simulate(world, seed, index);
        let name = &sim.demonstration.name;
        let csv = phd_demo::write_csv(&sim.demonstration, &phd_sim::csv_metadata(&sim.truth));
        write(&out.join(format!("{name}.csv")), &csv)?;
        write(
            &out.join(format!("{name}.truth.json")),
            &sim.truth.to_json(),
        )?;
        lengths.push(crate::report::polyline_mm(&sim.truth.true_position_mm));
        if !sim.reached_goal {
            failed += 1;
            let why = sim
                .failure
                .clone()
                .unwrap_or_else(|| format!("ended {:.1} mm from the goal", sim.goal_error_mm));
            eprintln!("warning: {name}: {why}");
        }
    }
    Ok(Written {
        lengths_mm: lengths,
        failed,
    })
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_hold_exactly_what_the_simulator_produced_and_plot_reads_them() {
        let dir = tempfile::tempdir().expect("temp dir");
        let out = dir.path().join("demos");
        let args = Args {
            world: "lid_on_box".into(),
            count: 2,
            seed: 7,
            out: out.clone(),
        };
        assert_eq!(run(&args).expect("runs"), ExitCode::SUCCESS);
        let world = phd_sim::worlds::builtin("lid_on_box").expect("world");
        for i in 0..2 {
            let sim = phd_sim::simulate(&world, 7, i);
            let path = out.join(format!("demo_{i:02}.csv"));
            let text = std::fs::read_to_string(&path).expect("csv written");
            let file = phd_demo::read_csv(&text, &path.display().to_string()).expect("parses");
            assert_eq!(file.demonstration, sim.demonstration);
            assert_eq!(
                file.metadata.get("tool_mass_kg").map(String::as_str),
                Some("0.35")
            );
            let json = std::fs::read_to_string(out.join(format!("demo_{i:02}.truth.json")))
                .expect("sidecar");
            let truth = phd_demo::GroundTruth::from_json(&json, "sidecar").expect("sidecar parses");
            assert_eq!(truth, sim.truth);
        }
        let svg = dir.path().join("demos.svg");
        let plot_args = crate::commands::plot::Args::for_test(out, svg.clone());
        assert_eq!(
            crate::commands::plot::run(&plot_args).expect("plots"),
            ExitCode::SUCCESS
        );
        let text = std::fs::read_to_string(svg).expect("svg written");
        assert!(text.starts_with("<svg") && text.contains("lid_on_box"));
    }

    #[test]
    fn unknown_world_is_an_error_naming_the_built_in_ones() {
        let args = Args {
            world: "no_such_world".into(),
            count: 1,
            seed: 1,
            out: std::env::temp_dir().join("phd-never-written"),
        };
        let err = run(&args).expect_err("unknown world");
        assert!(err.to_string().contains("obstacles2d"), "{err}");
    }
}
