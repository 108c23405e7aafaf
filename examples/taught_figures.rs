//! The thesis's segmentation and termination figures on sets taught in
//! Drake (examples/teach_sweep.sh) beside phd-sim's sets of the same seeds:
//! per set, the boundaries within 50 ms of the contact changes of the human
//! model's state changes (and of its label changes) and their mean error, and the termination `phd analyze` chose for each
//! subtask.
//!
//!   cargo run --release --example taught_figures -- OUT_DIR
//!
//! OUT_DIR holds, per world and set, `WORLD-SET/drake/{rec,truth,analysis.json}`
//! and `WORLD-SET/sim/{demos,analysis.json}`; a set whose analysis failed
//! has no analysis.json and is reported as such.

use std::path::Path;

use phd::pipeline::taught::{
    boundaries, read_summary, share_within, share_within_labels, sim_boundaries, Boundaries,
};

fn line(
    engine: &str,
    set: &str,
    dir: &Path,
    found: anyhow::Result<(Vec<Boundaries>, Vec<String>)>,
) {
    match found {
        Err(e) => println!("{set} {engine}: not analysed: {e:#}"),
        Ok((all, endings)) => {
            let (within, total) = share_within(&all, 0.05);
            let errors: Vec<f64> = all.iter().filter_map(|b| b.errors_s()).flatten().collect();
            let mean_ms = 1e3 * errors.iter().sum::<f64>() / errors.len().max(1) as f64;
            let other = all.iter().filter(|b| b.errors_s().is_none()).count();
            let (by_label, _) = share_within_labels(&all, 0.05);
            println!(
                "{set} {engine}: {within}/{total} boundaries within 50 ms of the contact change ({by_label} of the label change), mean |e| {mean_ms:.1} ms, {other} demos with other subtasks; endings: {}",
                endings.join(" | ")
            );
            if std::env::var("TAUGHT_VERBOSE").is_ok() {
                for b in &all {
                    println!(
                        "  {}: contact {:.3?} label {:.3?} found {:.3?}",
                        b.name, b.truth_s, b.label_s, b.found_s
                    );
                }
            }
            let _ = dir;
        }
    }
}

fn endings(summary: &phd::pipeline::analyze::AnalysisSummary) -> Vec<String> {
    summary
        .subtasks
        .iter()
        .map(|s| format!("{} {}: {}", s.name, s.kind, s.termination))
        .collect()
}

fn main() -> anyhow::Result<()> {
    let out = std::env::args().nth(1).expect("OUT_DIR");
    let mut sets: Vec<_> = std::fs::read_dir(&out)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    sets.sort();
    for set in &sets {
        let name = set
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let drake = set.join("drake");
        line(
            "drake",
            &name,
            &drake,
            (|| {
                let summary = read_summary(&drake.join("analysis.json"))?;
                let b = boundaries(&drake.join("rec"), &summary, &drake.join("truth"))?;
                Ok((b, endings(&summary)))
            })(),
        );
        let sim = set.join("sim");
        line(
            "sim",
            &name,
            &sim,
            (|| {
                let summary = read_summary(&sim.join("analysis.json"))?;
                let b = sim_boundaries(&sim.join("demos"), &summary)?;
                Ok((b, endings(&summary)))
            })(),
        );
    }
    Ok(())
}
