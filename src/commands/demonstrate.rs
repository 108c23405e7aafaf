//! `phd demonstrate --world W --count N --seed S --out DIR`: simulated
//! demonstrations of a world (a TOML file or a built-in world's name), one
//! CSV per demonstration plus a `.truth.json` sidecar with the ground truth,
//! and a copy of the world as `world.toml`. With `--engine drake` the same
//! human teaches a Drake iiwa (phd::pipeline::teach) while the arm's stream
//! goes out on `--lcm` for `phd record`.

use anyhow::Result;
use phd::pipeline::coded::bad_argument;
use phd::pipeline::demonstrate::{write_demonstrations, Written};
use phd::pipeline::teach::{teach, TeachRequest};
use phd::pipeline::world::{resolve, with_variability};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A world TOML file, or a built-in world: obstacles2d,
    /// obstacles2d_varied, obstacles3d, corner, lid_on_box.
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
    /// Write into a folder that is not empty (its demonstrations may mix
    /// with these).
    #[arg(long)]
    force: bool,
    /// How widely the demonstrators' free routes vary: scales every free
    /// path's via-point spread and wiggle (the world's `variability`,
    /// default 1; written into the copied world.toml).
    #[arg(long)]
    variability: Option<f64>,
    /// `sim`: phd-sim's quasi-static contact; `drake`: the human guides a
    /// gravity-compensated Drake iiwa at zero stiffness
    /// (runtime/peers/drake_teacher.py), whose IIWA_STATUS and
    /// SCHUNK_WSG_STATUS `phd record --lcm` records.
    #[arg(long, default_value = "sim", value_parser = ["sim", "drake"])]
    engine: String,
    /// With --engine drake: the LCM URL of the peer and the recorder
    /// (udpm: the peer is another process); default: LCM_DEFAULT_URL.
    #[arg(long)]
    lcm: Option<String>,
    /// With --engine drake: the arm's model; default: the peer's iiwa
    /// (runtime/peers/models/kuka_iiwa_primitive.urdf).
    #[arg(long)]
    robot: Option<PathBuf>,
    #[command(flatten)]
    placement: super::placement::PlacementArgs,
    /// With --engine drake: a peer already listens on --lcm (else this
    /// command starts one).
    #[arg(long)]
    peer_running: bool,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let (mut world, mut text) = resolve(&args.world)?;
    if let Some(v) = args.variability {
        (world, text) = with_variability(&text, v)?;
    }
    if args.count == 0 {
        return Err(bad_argument("--count", "must be at least 1"));
    }
    phd::pipeline::files::check_output_folder(&args.out, args.force)?;
    let written = match args.engine.as_str() {
        "drake" => taught(args, &world, &text)?,
        _ => write_demonstrations(&world, &text, args.count, args.seed, &args.out)?,
    };
    let (mean, min) = (written.mean_mm(), written.shortest_mm());
    println!(
        "wrote {} demonstrations of `{}` (seed {}) to {}: path length mean {mean:.0} mm, shortest {min:.0} mm",
        args.count,
        world.spec.name,
        args.seed,
        args.out.display()
    );
    for (name, why) in &written.failures {
        eprintln!("warning: {name}: {why}");
    }
    if !written.failures.is_empty() {
        eprintln!(
            "{} demonstration(s) did not reach the goal",
            written.failures.len()
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

fn taught(args: &Args, world: &phd_sim::World, text: &str) -> Result<Written> {
    let url = match &args.lcm {
        Some(u) => u.clone(),
        None => std::env::var("LCM_DEFAULT_URL")
            .map_err(|_| bad_argument("--engine drake", "needs --lcm or LCM_DEFAULT_URL"))?,
    };
    if url.starts_with("memq") {
        return Err(bad_argument(
            "--engine drake",
            format!("the peer is another process, which {url} cannot reach; use udpm (inside a network namespace)"),
        ));
    }
    let urdf = args
        .robot
        .clone()
        .unwrap_or_else(|| phd::pipeline::drake_peer::PeerArm::Iiwa.model());
    let request = TeachRequest {
        world,
        text,
        count: args.count,
        seed: args.seed,
        out: &args.out,
        url: &url,
        urdf: &urdf,
        placement: args.placement.parse()?,
        spawn: !args.peer_running,
    };
    let taught = teach(&request)?;
    if let Some(summary) = &taught.peer_summary {
        eprintln!("drake teacher: {summary}");
    }
    Ok(taught.written)
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Args {
        fn for_test() -> Args {
            Args {
                world: String::new(),
                count: 1,
                seed: 1,
                out: PathBuf::new(),
                force: false,
                engine: "sim".into(),
                lcm: None,
                robot: None,
                placement: Default::default(),
                peer_running: false,
                variability: None,
            }
        }
    }

    #[test]
    fn files_hold_exactly_what_the_simulator_produced_and_plot_reads_them() {
        let dir = tempfile::tempdir().expect("temp dir");
        let out = dir.path().join("demos");
        let args = Args {
            world: "lid_on_box".into(),
            count: 2,
            seed: 7,
            out: out.clone(),
            force: false,
            ..Args::for_test()
        };
        assert_eq!(run(&args).expect("runs"), ExitCode::SUCCESS);
        let world = phd_sim::worlds::builtin("lid_on_box").expect("world");
        for i in 0..2 {
            let sim = phd_sim::simulate(&world, 7, i);
            let path = out.join(format!("demo_{i:02}.csv"));
            let text = std::fs::read_to_string(&path).expect("csv written");
            let file = phd_demo::read_csv(&text, &path.display().to_string()).expect("parses");
            assert_eq!(file.demonstration, sim.demonstration);
            assert_eq!(file.metadata.tool_mass_kg, Some(0.35));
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
            force: false,
            ..Args::for_test()
        };
        let err = run(&args).expect_err("unknown world");
        assert!(err.to_string().contains("obstacles2d"), "{err}");
    }
}
