//! `phd scene`: a world's scene for the Drake peer (runtime/peers/), JSON.

use anyhow::{anyhow, Result};
use phd::pipeline::scene::{export, SceneRequest};
use phd_sim::world::PlacementSpec;
use std::path::PathBuf;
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
    /// Where the world's origin lies in the robot base frame, mm; default:
    /// the world's `[placement]`.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    world_origin_mm: Option<Vec<f64>>,
    /// The world's rotation about the base z axis, degrees; default: the
    /// world's `[placement]`.
    #[arg(long, allow_negative_numbers = true)]
    world_yaw_deg: Option<f64>,
    /// Where to write the scene (JSON).
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let placement = match (&args.world_origin_mm, args.world_yaw_deg) {
        (None, None) => None,
        (origin, yaw) => Some(PlacementSpec {
            origin_mm: match origin {
                Some(v) => <[f64; 3]>::try_from(v.as_slice())
                    .map_err(|_| anyhow!("--world-origin-mm needs 3 coordinates, not {v:?}"))?,
                None => [0.0; 3],
            },
            yaw_deg: yaw.unwrap_or(0.0),
        }),
    };
    let file = export(&SceneRequest {
        world: &args.world,
        seed: args.seed,
        placement,
        urdf: &args.robot,
        base: args.base.as_deref(),
        tip: args.tip.as_deref(),
    })?;
    std::fs::write(&args.out, serde_json::to_string_pretty(&file)? + "\n")
        .map_err(|e| anyhow!("writing {}: {e}", args.out.display()))?;
    let m = &file.scene.misalignment;
    eprintln!(
        "scene `{}` seed {}: {} pieces, misalignment {:?} mm, {:?} deg -> {}",
        file.scene.world,
        args.seed,
        file.scene.pieces.len(),
        m.translation_mm,
        m.rotation_deg,
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
