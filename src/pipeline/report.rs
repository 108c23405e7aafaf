//! Reading an artefact folder as `phd demo` writes it, for `phd report`:
//! `DIR/demos/` (demonstration CSVs, `.truth.json` sidecars, `world.toml`),
//! `DIR/task.phd` (the analysed script, robot base frame) and, if present,
//! `DIR/analysis.json` ([`AnalysisSummary`]) and `DIR/sim.json` (a
//! [`SimReport`]); then the page, written. `crate::report` draws.

use anyhow::{bail, Context, Result};
use phd_compiler::plan::{lower, LowerError};
use phd_eval::SimReport;
use std::path::Path;

use super::analyze::AnalysisSummary;
use super::coded::Coded;
use super::files::write_atomically;
use super::folder::DemoFolder;
use crate::report::{render, Artefacts};
use phd_compiler::diagnostics::Code;

/// 1-based line of a byte offset.
fn line_of(source: &str, offset: u32) -> usize {
    let end = (offset as usize).min(source.len());
    source.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

fn read_plan(path: &Path) -> Result<phd_compiler::plan::Plan> {
    let shown = path.display();
    let source = std::fs::read_to_string(path).map_err(|e| {
        Coded::at(
            Code::FileUnreadable,
            path,
            format!("{e}: the report needs the analysed script (run `phd demo` or `phd analyze`)"),
        )
    })?;
    let parsed = phd_compiler::parse(&source);
    // The script's first problem, with its own code, file and line.
    let first_problem = |d: &[phd_compiler::Diagnostic]| {
        d.first().map(|d| {
            Coded::new(
                d.code,
                format!("{shown}:{}", line_of(&source, d.primary_span().start)),
                format!("{} (run `phd check {shown}`)", d.message),
            )
        })
    };
    if let Some(problem) = first_problem(&parsed.diagnostics) {
        return Err(problem.into());
    }
    match lower(&parsed.file, &source) {
        Ok(plan) => Ok(plan),
        Err(LowerError::NotChecked(d)) => Err(first_problem(&d)
            .map_or_else(|| anyhow::anyhow!("{shown}: does not check"), Into::into)),
        Err(LowerError::NoTask) => bail!("{shown}: the file holds no task"),
    }
}

/// Reads the folder.
pub fn artefacts(dir: &Path) -> Result<Artefacts> {
    let demos_dir = dir.join("demos");
    if !demos_dir.is_dir() {
        return Err(Coded::at(
            Code::FileUnreadable,
            &demos_dir,
            "no such directory: the report needs the demonstrations",
        )
        .into());
    }
    let plan = read_plan(&dir.join("task.phd"))?;
    let folder = DemoFolder::read(&demos_dir)?;
    let sim_path = dir.join("sim.json");
    let sim = if sim_path.is_file() {
        let shown = sim_path.display().to_string();
        let text = std::fs::read_to_string(&sim_path)
            .map_err(|e| crate::pipeline::coded::unreadable(sim_path.as_ref(), &e))?;
        let report = SimReport::from_json(&text, &shown)?;
        Some((shown, report))
    } else {
        None
    };
    let analysis_path = dir.join("analysis.json");
    let analysis = if analysis_path.is_file() {
        let shown = analysis_path.display().to_string();
        let text = std::fs::read_to_string(&analysis_path)
            .map_err(|e| crate::pipeline::coded::unreadable(analysis_path.as_ref(), &e))?;
        Some(AnalysisSummary::from_json(&text, &shown)?)
    } else {
        None
    };
    Ok(Artefacts {
        dir: dir.display().to_string(),
        analysis,
        demos: folder.demos,
        world: folder.world,
        task_file: dir.join("task.phd").display().to_string(),
        plan,
        sim,
    })
}

/// Writes the report of the folder `dir` to `out`; returns a one-line
/// summary (for `phd demo`, which can end with it).
pub fn write_report(dir: &Path, out: &Path, svg_dir: Option<&Path>) -> Result<String> {
    let artefacts = artefacts(dir)?;
    let (html, plots) = render(&artefacts);
    write_atomically(out, &html)?;
    if let Some(svg_dir) = svg_dir {
        std::fs::create_dir_all(svg_dir)
            .with_context(|| format!("cannot create {}", svg_dir.display()))?;
        for (name, svg) in &plots.0 {
            // Plot names come from demonstration file stems: keep them to
            // one path component.
            let file: String = name
                .chars()
                .map(|c| {
                    if c.is_alphanumeric() || "-_.".contains(c) {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            write_atomically(&svg_dir.join(format!("{file}.svg")), svg)?;
        }
    }
    Ok(format!(
        "{}: {} demonstrations, {} subtasks{}",
        out.display(),
        artefacts.demos.len(),
        artefacts.subtasks().len(),
        if artefacts.sim.is_some() {
            ", success curve from sim.json"
        } else {
            ""
        }
    ))
}

/// Writes the page of a `phd eval --json` report (`json`) to `out`: the
/// distribution of success over the sets; returns a one-line summary.
pub fn write_sets_report(json: &Path, out: &Path) -> Result<String> {
    let shown = json.display().to_string();
    let text = std::fs::read_to_string(&json)
        .map_err(|e| crate::pipeline::coded::unreadable(json.as_ref(), &e))?;
    let report: phd_eval::sets::SetsReport = serde_json::from_str(&text)
        .with_context(|| format!("{shown}: not a `phd eval --json` report"))?;
    write_atomically(out, &crate::report::sets::page(&report, &shown))?;
    Ok(format!(
        "{}: {} sets of {}, success over sets from {shown}",
        out.display(),
        report.sets.len(),
        report.run.world
    ))
}
