//! `phd report`: one self-contained HTML page (inline SVG, no scripts, no
//! external resources) for a person to look at what the analysis did with an
//! artefact folder: the demonstrations over the world, the obstacle-free
//! region and the planned path with its buffer (thesis ch. 2), force
//! profiles against the script's termination thresholds (§5.2), the
//! success-versus-misalignment curve of the task against the replay
//! baseline, and a summary table.
//!
//! The pipeline reads the files (`pipeline/report.rs`); this module only
//! computes and draws from what it is handed.

mod forces;
mod html;
mod success;
mod views;

use crate::pipeline::analyze::AnalysisSummary;
use phd_analysis::free_space::{
    analyse_planar, plan_free_motion, FreeMotionConfig, FreeMotionPlan,
};
use phd_compiler::plan::{Motion, Plan, PointFrame, Step, Subtask};
use phd_demo::{Demonstration, Placement};
use phd_eval::SimReport;
use phd_sim::World;

pub use crate::pipeline::folder::Demo;

/// Everything `phd report` draws from.
#[derive(Debug, Clone)]
pub struct Artefacts {
    /// The folder, as the user named it.
    pub dir: String,
    pub demos: Vec<Demo>,
    pub world: Option<World>,
    /// `task.phd` as shown in messages, and its lowered plan.
    pub task_file: String,
    pub plan: Plan,
    /// `sim.json` as shown, and its contents.
    pub sim: Option<(String, SimReport)>,
    /// `analysis.json` (what `phd analyze --json` and `phd demo` write):
    /// the sample range of every subtask in every demonstration.
    pub analysis: Option<AnalysisSummary>,
}

impl Artefacts {
    /// The world's placement in the base frame of the script's robot
    /// (identity without a world).
    pub fn placement(&self) -> Placement {
        self.world
            .as_ref()
            .map(|w| w.spec.placement_for(self.plan.robot.as_deref()))
            .unwrap_or_default()
    }

    /// The samples of subtask `name` in demonstration `demo` as the
    /// analysis segmented them (`analysis.json`: `subtasks[].ranges[demo]`,
    /// demonstrations in the order of its `demonstrations`).
    pub fn segment(&self, name: &str, demo: usize) -> Option<std::ops::Range<usize>> {
        let a = self.analysis.as_ref()?;
        if a.demonstrations.get(demo)? != self.demos.get(demo)?.name() {
            return None;
        }
        let [start, end] = *a
            .subtasks
            .iter()
            .find(|s| s.name == name)?
            .ranges
            .get(demo)?;
        let len = self.demos[demo].file.demonstration.samples.len();
        (start < end && end <= len).then_some(start..end)
    }

    /// The name of the free-motion subtask: the first with a world-frame path.
    pub fn free_motion_subtask(&self) -> Option<&str> {
        self.subtasks().into_iter().find_map(|s| match &s.motion {
            Motion::Path {
                frame: PointFrame::World,
                ..
            } => Some(s.name.as_str()),
            _ => None,
        })
    }

    pub fn subtasks(&self) -> Vec<&Subtask> {
        self.plan
            .steps
            .iter()
            .filter_map(|s| match s {
                Step::Subtask(s) => Some(s),
                Step::Grip { .. } => None,
            })
            .collect()
    }
}

/// The free-motion analysis recomputed from the demonstrations' free-motion
/// parts: the plan, and in the plane the region polygon and its buffered
/// interior. `error` says why there is no plan.
#[derive(Debug, Clone, Default)]
pub struct FreeMotion {
    pub plan: Option<FreeMotionPlan>,
    pub region: Option<Vec<[f64; 2]>>,
    pub buffered: Option<Vec<[f64; 2]>>,
    pub error: Option<String>,
    /// Where the free-motion samples came from, for the reader.
    pub samples_from: &'static str,
}

/// Reruns the free-motion analysis with the buffer the script states (the
/// first world-frame `path`'s), else the thesis default.
pub fn free_motion(a: &Artefacts) -> FreeMotion {
    let name = a.free_motion_subtask();
    let segmented = (0..a.demos.len()).all(|i| name.and_then(|n| a.segment(n, i)).is_some());
    let labelled = a.demos.iter().all(|d| d.truth.is_some());
    let samples_from = match (segmented, labelled) {
        (true, _) => "the analysis's segmentation (analysis.json)",
        (false, true) => "the ground truth's first contact state",
        (false, false) => "the whole demonstrations",
    };
    let demos: Vec<Demonstration> = a
        .demos
        .iter()
        .enumerate()
        .map(|(i, d)| d.free_motion_part(name.and_then(|n| a.segment(n, i))))
        .collect();
    let mut config = FreeMotionConfig::default();
    if let Some(b) = a.subtasks().iter().find_map(|s| match &s.motion {
        Motion::Path { buffer_mm, .. } => Some(*buffer_mm),
        _ => None,
    }) {
        config.buffer_mm = b;
    }
    match plan_free_motion(&demos, &config) {
        Ok(plan) => {
            let (region, buffered) = if plan.planar {
                match analyse_planar(&demos, &config) {
                    Ok(p) => (Some(p.region.boundary), Some(p.buffered.polygon)),
                    Err(_) => (None, None),
                }
            } else {
                (None, None)
            };
            FreeMotion {
                plan: Some(plan),
                region,
                buffered,
                error: None,
                samples_from,
            }
        }
        Err(e) => FreeMotion {
            error: Some(format!("free-motion analysis of {}: {e}", a.dir)),
            samples_from,
            ..FreeMotion::default()
        },
    }
}

/// Length of a polyline, mm.
pub fn polyline_mm(points: &[[f64; 3]]) -> f64 {
    points
        .windows(2)
        .map(|w| {
            (0..3)
                .map(|i| (w[1][i] - w[0][i]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

pub use html::Plots;

/// The whole page, and its plots as standalone SVG.
pub fn render(a: &Artefacts) -> (String, Plots) {
    let fm = free_motion(a);
    html::page(a, &fm)
}
