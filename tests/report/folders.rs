//! Artefact folders for the report tests, built from the shipped
//! demonstrations and scripts (as `phd demo` lays them out), and running
//! `phd report` on them.

use phd_analysis::free_space::{guarded_subtask, plan_free_motion, FreeMotionConfig};
use phd_compiler::syntax::ast::{Block, File, Ident, Item, Task, TaskItem};
use phd_compiler::Span;
use std::path::{Path, PathBuf};
use std::process::Command;

pub const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");

pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("read_dir") {
        let e = e.expect("entry");
        std::fs::copy(e.path(), to.join(e.file_name())).expect("copy");
    }
}

pub fn demos(dir: &Path) -> Vec<phd_demo::DemoFile> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("read_dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).expect("csv");
            phd_demo::read_csv(&text, &p.display().to_string()).expect("demo")
        })
        .collect()
}

pub fn report(dir: &Path) -> (std::process::Output, PathBuf) {
    let out = dir.join("report.html");
    let run = Command::new(env!("CARGO_BIN_EXE_phd"))
        .arg("report")
        .arg(dir)
        .arg("--out")
        .arg(&out)
        .arg("--svg-dir")
        .arg(dir.join("svg"))
        .output()
        .expect("run phd");
    (run, out)
}

/// A folder of the shipped demonstrations of `world` whose task.phd holds
/// the free-motion path in the robot base frame (through the world's
/// placement, e.g. a half turn and a shift), as `phd demo` writes it.
/// Returns the plan, world frame.
pub fn free_motion_folder(
    dir: &Path,
    world: &str,
    buffer_mm: f64,
) -> phd_analysis::free_space::FreeMotionPlan {
    copy_dir(
        &Path::new(EXAMPLES).join(format!("demos/{world}")),
        &dir.join("demos"),
    );
    let world_text = std::fs::read_to_string(dir.join("demos/world.toml")).expect("world");
    let world = phd_sim::World::from_toml_str(&world_text, "world.toml").expect("world");
    let demos: Vec<_> = demos(&dir.join("demos"))
        .into_iter()
        .map(|d| d.demonstration)
        .collect();
    let config = FreeMotionConfig {
        buffer_mm,
        ..FreeMotionConfig::default()
    };
    let plan = plan_free_motion(&demos, &config).expect("plan");
    let mut in_base = plan.clone();
    in_base.path_mm = plan
        .path_mm
        .iter()
        .map(|&p| world.spec.placement.to_base(p))
        .collect();
    let d = Span::DETACHED;
    let file = File {
        leading: Vec::new(),
        task: Some(Task {
            name: Ident {
                name: "obstacles".into(),
                span: d,
            },
            body: Block::new(
                vec![Item::new(
                    TaskItem::Guarded(guarded_subtask(&in_base, "course").expect("finite numbers")),
                    d,
                )],
                d,
            ),
            span: d,
        }),
        trailing: Vec::new(),
        span: d,
    };
    std::fs::write(dir.join("task.phd"), phd_compiler::printer::print(&file)).expect("task");
    plan
}
