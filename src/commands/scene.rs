//! `phd scene`: a world's scene for the Drake peer (runtime/peers/), JSON.

use anyhow::Result;
use phd::pipeline::files::{check_output, write_output, Overwrite};
use phd::pipeline::scene::{export, SceneRequest};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A built-in world (obstacles2d, obstacles3d, corner, lid_on_box) or a
    /// world file (TOML).
    #[arg(long)]
    world: String,
    /// Seed of the workpiece misalignment (as `phd sim-robot --seed`).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The arm's URDF (runtime/peers/models/*_primitive.urdf for the peer).
    #[arg(long)]
    robot: PathBuf,
    /// Base link of the chain; default: the URDF's root.
    #[arg(long)]
    base: Option<String>,
    /// Tool link of the chain; default: the chain's only leaf.
    #[arg(long)]
    tip: Option<String>,
    #[command(flatten)]
    placement: super::placement::PlacementArgs,
    /// Where to write the scene (JSON).
    #[arg(long)]
    out: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    force: bool,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    // The URDF and a world file are inputs: never written over.
    let policy = Overwrite::new(args.force)
        .reading(&args.robot)
        .reading(Path::new(&args.world));
    check_output(&args.out, &policy)?;
    let file = export(&SceneRequest {
        world: &args.world,
        seed: args.seed,
        placement: args.placement.parse()?,
        urdf: &args.robot,
        base: args.base.as_deref(),
        tip: args.tip.as_deref(),
    })?;
    write_output(
        &args.out,
        &(serde_json::to_string_pretty(&file)? + "\n"),
        &policy,
    )?;
    let m = &file.scene.misalignment;
    eprintln!(
        "scene `{}` seed {} for {} (world at {:?} mm, yaw {} deg): {} pieces, misalignment {:?} mm, {:?} deg -> {}",
        file.scene.world,
        args.seed,
        file.robot.urdf.display(),
        file.scene.placement.origin_mm,
        file.scene.placement.yaw_deg,
        file.scene.pieces.len(),
        m.translation_mm,
        m.rotation_deg,
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
