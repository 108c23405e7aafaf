//! Simulated demonstrations of a world into a folder: one CSV per
//! demonstration plus a `.truth.json` sidecar with the ground truth, and a
//! copy of the world as `world.toml`.

use anyhow::{Context, Result};
use std::path::Path;

/// What [`write_demonstrations`] wrote.
#[derive(Debug, Clone)]
pub struct Written {
    /// Noise-free path length of every demonstration, mm.
    pub lengths_mm: Vec<f64>,
    /// Demonstrations that did not reach the goal, and why.
    pub failures: Vec<(String, String)>,
}

impl Written {
    pub fn mean_mm(&self) -> f64 {
        self.lengths_mm.iter().sum::<f64>() / self.lengths_mm.len().max(1) as f64
    }

    pub fn shortest_mm(&self) -> f64 {
        self.lengths_mm
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }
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
    let sims: Vec<phd_sim::Simulated> = (0..count)
        .map(|index| phd_sim::simulate(world, seed, index))
        .collect();
    write_simulated(&sims, text, out)
}

/// Writes simulated demonstrations (on any engine) into `out`.
pub fn write_simulated(sims: &[phd_sim::Simulated], text: &str, out: &Path) -> Result<Written> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    write(&out.join("world.toml"), text)?;
    let mut written = Written {
        lengths_mm: Vec::new(),
        failures: Vec::new(),
    };
    for sim in sims {
        let name = &sim.demonstration.name;
        let csv = phd_demo::write_csv(&sim.demonstration, &phd_sim::csv_metadata(&sim.truth));
        write(&out.join(format!("{name}.csv")), &csv)?;
        write(
            &out.join(format!("{name}.truth.json")),
            &sim.truth.to_json(),
        )?;
        written
            .lengths_mm
            .push(crate::report::polyline_mm(&sim.truth.true_position_mm));
        if !sim.reached_goal {
            let why = sim
                .failure
                .clone()
                .unwrap_or_else(|| format!("ended {:.1} mm from the goal", sim.goal_error_mm));
            written.failures.push((name.clone(), why));
        }
    }
    Ok(written)
}

fn write(path: &Path, text: &str) -> Result<()> {
    super::files::write_atomically(path, text)
        .with_context(|| format!("cannot write {}", path.display()))
}
