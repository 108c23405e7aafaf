//! A folder of demonstrations, as `phd demonstrate` writes it: every
//! `*.csv` in name order, each with its `.truth.json` ground-truth sidecar
//! where there is one, and the world they were recorded in (`world.toml`)
//! where there is one.

use super::coded::{fail, unreadable};
use anyhow::Result;
use phd_analysis::contact::GravityLoad;
use phd_compiler::diagnostics::Code;
use phd_demo::{DemoFile, Demonstration, GroundTruth, Misalignment};
use std::path::{Path, PathBuf};

/// One demonstration of the folder, with its ground truth if it has one.
#[derive(Debug, Clone)]
pub struct Demo {
    pub file: DemoFile,
    pub truth: Option<GroundTruth>,
    /// The tool weight to remove from its forces: from the ground truth,
    /// else the CSV's metadata.
    pub gravity: GravityLoad,
}

impl Demo {
    /// A demonstration with the tool weight to remove from it; its rate is
    /// already the analysis's ([`DemoFolder::read`] brings it there).
    pub fn new(file: DemoFile, truth: Option<GroundTruth>) -> Result<Demo> {
        let gravity = match &truth {
            Some(t) => GravityLoad {
                tool_mass_kg: t.tool_mass_kg,
                gravity_m_per_s2: t.gravity_m_per_s2,
            },
            None => gravity_of(std::slice::from_ref(&file))?,
        };
        Ok(Demo {
            file,
            truth,
            gravity,
        })
    }

    pub fn name(&self) -> &str {
        &self.file.demonstration.name
    }

    /// The free-motion samples: `segment` (the analysis's range of the
    /// free-motion subtask) when known, else the first contact state when
    /// the truth labels it, else the whole demonstration.
    pub fn free_motion_part(&self, segment: Option<std::ops::Range<usize>>) -> Demonstration {
        let d = &self.file.demonstration;
        let range = segment.unwrap_or_else(|| {
            let end = self
                .truth
                .as_ref()
                .filter(|t| t.labels.len() == d.samples.len())
                .and_then(|t| t.labels.iter().position(|&l| l != t.labels[0]))
                .unwrap_or(d.samples.len());
            0..end
        });
        Demonstration {
            name: d.name.clone(),
            samples: d.samples[range].to_vec(),
        }
    }
}

/// The folder's contents.
#[derive(Debug, Clone)]
pub struct DemoFolder {
    pub dir: PathBuf,
    pub demos: Vec<Demo>,
    /// `world.toml`, read.
    pub world: Option<phd_sim::World>,
    /// Demonstrations recorded faster than the analysis needs, thinned as
    /// they were read (phd_demo::decimate), each said in a sentence.
    pub decimated: Vec<String>,
}

impl DemoFolder {
    /// Reads every CSV of `dir` (in name order), its sidecars and world;
    /// a demonstration faster than the analysis's rate range is averaged
    /// down to it (`phd_analysis::rate`) as soon as it is read, so only one
    /// is ever held at full rate.
    pub fn read(dir: &Path) -> Result<DemoFolder> {
        let mut decimated = Vec::new();
        let demos = csv_paths(dir)?
            .iter()
            .map(|p| {
                let mut file = read_one(p)?;
                let of = file.demonstration.samples.len();
                file.demonstration = phd_analysis::rate::to_analysis_rate(file.demonstration);
                let kept = file.demonstration.samples.len();
                if kept < of {
                    decimated.push(format!(
                        "{}: {of} samples averaged into {kept} (the analysis holds from 25 to 60 Hz)",
                        p.display()
                    ));
                }
                Ok(file)
            })
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .map(|file| {
                let truth =
                    read_truth(&dir.join(format!("{}.truth.json", file.demonstration.name)))?;
                Demo::new(file, truth)
            })
            .collect::<Result<Vec<_>>>()?;
        let world_path = dir.join("world.toml");
        let world = if world_path.is_file() {
            Some(super::world::read(&world_path)?)
        } else {
            None
        };
        Ok(DemoFolder {
            dir: dir.to_path_buf(),
            demos,
            world,
            decimated,
        })
    }

    pub fn files(&self) -> Vec<DemoFile> {
        self.demos.iter().map(|d| d.file.clone()).collect()
    }

    pub fn demonstrations(&self) -> Vec<Demonstration> {
        self.demos
            .iter()
            .map(|d| d.file.demonstration.clone())
            .collect()
    }

    /// Each demonstration with the misalignment its ground truth records.
    pub fn with_misalignments(&self) -> Vec<(Demonstration, Option<Misalignment>)> {
        self.demos
            .iter()
            .map(|d| {
                (
                    d.file.demonstration.clone(),
                    d.truth.as_ref().map(|t| t.misalignment),
                )
            })
            .collect()
    }

    /// The misalignments of every demonstration, when every one has ground
    /// truth.
    pub fn misalignments(&self) -> Option<Vec<Misalignment>> {
        self.demos
            .iter()
            .map(|d| d.truth.as_ref().map(|t| t.misalignment))
            .collect()
    }

    /// The tool's weight on the sensor, from the CSV metadata (the same in
    /// every file, or the analysis would mix recordings).
    pub fn gravity(&self) -> Result<GravityLoad> {
        gravity_of(&self.files())
    }
}

/// Reads every demonstration CSV of `dir`, in name order.
pub fn read_csvs(dir: &Path) -> Result<Vec<DemoFile>> {
    csv_paths(dir)?.iter().map(|p| read_one(p)).collect()
}

/// The demonstration CSVs of `dir`, in name order; at least one.
fn csv_paths(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| unreadable(dir, &e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return fail(
            Code::AnalysisTooFew,
            dir.display(),
            "no .csv demonstrations in the folder",
        );
    }
    Ok(paths)
}

fn read_one(p: &Path) -> Result<DemoFile> {
    let shown = p.display().to_string();
    let file = std::fs::File::open(p).map_err(|e| unreadable(p, &e))?;
    Ok(phd_demo::read_csv_from(file, &shown)?)
}

fn read_truth(path: &Path) -> Result<Option<GroundTruth>> {
    if !path.is_file() {
        return Ok(None);
    }
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| unreadable(path, &e))?;
    Ok(Some(GroundTruth::from_json(&text, &shown)?))
}

/// The tool's weight on the sensor, from the CSV metadata (the same in every
/// file, or the analysis would mix recordings).
pub fn gravity_of(files: &[DemoFile]) -> Result<GravityLoad> {
    let mut load: Option<GravityLoad> = None;
    for f in files {
        let this = GravityLoad {
            tool_mass_kg: f.metadata.tool_mass_or_zero_kg(),
            gravity_m_per_s2: f.metadata.gravity_or_standard_m_per_s2(),
        };
        match load {
            None => load = Some(this),
            Some(l) if l != this => {
                return fail(
                    Code::AnalysisMetadata,
                    &f.demonstration.name,
                    format!(
                        "tool mass {} kg, gravity {:?} m/s² where the demonstrations before it have {} kg, {:?} m/s²: recorded with another tool",
                        this.tool_mass_kg, this.gravity_m_per_s2, l.tool_mass_kg, l.gravity_m_per_s2
                    ),
                )
            }
            Some(_) => {}
        }
    }
    Ok(load.unwrap_or(GravityLoad::NONE))
}
