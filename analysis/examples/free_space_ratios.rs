//! Report: how much shorter the free-motion path is than the
//! demonstrations (thesis §2.3 / App. III: path / shortest demonstration
//! 0.886, path / mean demonstration 0.821, mean / shortest ≈ 1.08), over
//! fresh sets of a planar world: per set and the mean over sets.
//!
//!     cargo run --release -p phd-analysis --example free_space_ratios \
//!         [-- WORLD FIRST_SEED SETS DEMOS]
//!
//! Defaults: obstacles2d_varied, seeds 70000–70019, 10 demonstrations per
//! set (the thesis's). Tune on seeds 1000–1999 only.

use phd_analysis::free_space::{plan_free_motion, FreeMotionConfig};

fn arg<T: std::str::FromStr>(k: usize, default: T) -> T {
    std::env::args()
        .nth(k)
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let world_name: String = arg(1, "obstacles2d_varied".to_string());
    let (first, sets, demos): (u64, u64, usize) = (arg(2, 70000), arg(3, 20), arg(4, 10));
    let world = phd_sim::worlds::builtin(&world_name)
        .or_else(|_| {
            let text = std::fs::read_to_string(&world_name).map_err(|e| e.to_string())?;
            phd_sim::World::from_toml_str(&text, &world_name).map_err(|e| e.to_string())
        })
        .expect("a built-in world or a world file");
    println!(
        "world {world_name}, seeds {first}–{}, {demos} demonstrations per set, buffer 2.5 mm",
        first + sets - 1
    );
    println!("seed    shortest   mean   path  path/shortest path/mean mean/shortest");
    let mut sums = [0.0; 3];
    let mut analysed = 0;
    for seed in first..first + sets {
        let sims: Vec<_> = (0..demos)
            .map(|i| phd_sim::demonstrator::simulate(&world, seed, i))
            .collect();
        for s in sims.iter().filter(|s| !s.reached_goal) {
            println!(
                "{seed}  {} missed the goal by {:.1} mm ({}; clearance {:.1} mm)",
                s.demonstration.name,
                s.goal_error_mm,
                s.failure.as_deref().unwrap_or("ended there"),
                s.min_clearance_mm
            );
        }
        let set: Vec<_> = sims.into_iter().map(|s| s.demonstration).collect();
        match plan_free_motion(&set, &FreeMotionConfig::default()) {
            Ok(plan) => {
                let e = plan.evidence;
                let r = [
                    e.path_length_mm / e.shortest_demo_mm,
                    e.path_length_mm / e.mean_demo_mm,
                    e.mean_demo_mm / e.shortest_demo_mm,
                ];
                println!(
                    "{seed}  {:7.1} {:7.1} {:6.1}     {:.3}       {:.3}      {:.3}",
                    e.shortest_demo_mm, e.mean_demo_mm, e.path_length_mm, r[0], r[1], r[2]
                );
                for k in 0..3 {
                    sums[k] += r[k];
                }
                analysed += 1;
            }
            Err(e) => println!("{seed}  does not analyse: {e}"),
        }
    }
    let n = analysed.max(1) as f64;
    println!(
        "mean over {analysed}/{sets} sets: path/shortest {:.3} (thesis 0.886), path/mean {:.3} (thesis 0.821), mean/shortest {:.3} (thesis ≈ 1.08)",
        sums[0] / n,
        sums[1] / n,
        sums[2] / n
    );
}
