//! A parsed URDF link tree and the choice of one kinematic chain in it.
//!
//! A URDF may hold several chains (two arms, gripper fingers, several robots
//! on one table). Without a tip, the chain is chosen only when every leaf
//! below the base is reached through the same movable joints; otherwise the
//! caller must name a tip (and base), and the error lists the candidates.

use std::collections::HashMap;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::JointType;

use crate::chain::{Chain, ChainJoint, JointKind};
use crate::error::{edit_distance, ChainCandidate, LinkRole, ModelError};
use crate::source_lines::{check_bounds, locate_parse_error, SourceIndex};

/// URDF lengths are metres; the API speaks millimetres.
const MM_PER_M: f64 = 1000.0;

#[derive(Debug, Clone)]
struct JointRecord {
    name: String,
    kind: JointType,
    parent: usize,
    child: usize,
    /// Joint origin in the parent link frame, mm.
    origin: Isometry3<f64>,
    axis: Vector3<f64>,
    lower: f64,
    upper: f64,
    velocity: f64,
    effort: f64,
    line: Option<usize>,
}

/// The link tree of one URDF.
#[derive(Debug, Clone)]
pub struct RobotModel {
    name: String,
    links: Vec<String>,
    link_index: HashMap<String, usize>,
    joints: Vec<JointRecord>,
    /// For each link, the joint of which it is the child.
    parent_joint: Vec<Option<usize>>,
    /// For each link, the joints of which it is the parent.
    child_joints: Vec<Vec<usize>>,
    /// Links that are no joint's child, in document order.
    roots: Vec<usize>,
}

impl RobotModel {
    /// Reads a URDF and selects the chain from `base` to `tip` (see
    /// [`RobotModel::chain`]). The tool offset starts at zero.
    pub fn from_urdf_str(
        text: &str,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<Chain, ModelError> {
        RobotModel::parse(text)?.chain(base, tip)
    }

    /// Reads the link tree of a URDF. Joints off the chain later chosen are
    /// not validated, so a bad finger joint does not block the arm.
    pub fn parse(text: &str) -> Result<RobotModel, ModelError> {
        check_bounds(text)?;
        let lines = SourceIndex::new(text);
        let robot = urdf_rs::read_from_string(text).map_err(|e| {
            let message = e.to_string();
            ModelError::Parse {
                line: locate_parse_error(text, &message),
                message,
            }
        })?;
        if robot.links.is_empty() {
            return Err(ModelError::NoLinks);
        }
        let links: Vec<String> = robot.links.iter().map(|l| l.name.clone()).collect();
        let link_index: HashMap<String, usize> = links
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        let mut joints = Vec::with_capacity(robot.joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for joint in &robot.joints {
            let line = lines.line_of("joint", &joint.name);
            let find = |link: &str| {
                link_index
                    .get(link)
                    .copied()
                    .ok_or_else(|| ModelError::UndeclaredLink {
                        joint: joint.name.clone(),
                        link: link.to_string(),
                        line,
                    })
            };
            let parent = find(&joint.parent.link)?;
            let child = find(&joint.child.link)?;
            let index = joints.len();
            if let Some(other) = parent_joint[child] {
                let other: &JointRecord = &joints[other];
                return Err(ModelError::SeveralParents {
                    link: links[child].clone(),
                    joints: vec![other.name.clone(), joint.name.clone()],
                    line: lines.line_of("link", &links[child]),
                });
            }
            parent_joint[child] = Some(index);
            child_joints[parent].push(index);
            let [x, y, z] = joint.origin.xyz.0;
            let [roll, pitch, yaw] = joint.origin.rpy.0;
            joints.push(JointRecord {
                name: joint.name.clone(),
                kind: joint.joint_type.clone(),
                parent,
                child,
                // URDF rpy is fixed-axis roll, then pitch, then yaw
                // (R = Rz·Ry·Rx), which is nalgebra's from_euler_angles.
                origin: Isometry3::from_parts(
                    Translation3::new(x * MM_PER_M, y * MM_PER_M, z * MM_PER_M),
                    UnitQuaternion::from_euler_angles(roll, pitch, yaw),
                ),
                axis: Vector3::from(joint.axis.xyz.0),
                lower: joint.limit.lower,
                upper: joint.limit.upper,
                velocity: joint.limit.velocity,
                effort: joint.limit.effort,
                line,
            });
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let model = RobotModel {
            name: robot.name,
            links,
            link_index,
            joints,
            parent_joint,
            child_joints,
            roots,
        };
        model.check_acyclic()?;
        Ok(model)
    }

    /// The `<robot name>`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Every link name, in document order.
    pub fn link_names(&self) -> &[String] {
        &self.links
    }

    /// Every link leads up to a root. One walk per link, stopping at a
    /// link already known to lead to a root: linear in the links (a walk
    /// from every link to the root was quadratic, minutes for a
    /// 20 000-link chain).
    fn check_acyclic(&self) -> Result<(), ModelError> {
        const UNSEEN: u8 = 0;
        const ON_WALK: u8 = 1;
        const ROOTED: u8 = 2;
        let mut state = vec![UNSEEN; self.links.len()];
        let mut walk = Vec::new();
        for start in 0..self.links.len() {
            let mut link = start;
            while state[link] == UNSEEN {
                state[link] = ON_WALK;
                walk.push(link);
                match self.parent_joint[link] {
                    Some(j) => link = self.joints[j].parent,
                    None => break,
                }
            }
            if state[link] == ON_WALK && self.parent_joint[link].is_some() {
                return Err(ModelError::Cycle {
                    link: self.links[start].clone(),
                });
            }
            for l in walk.drain(..) {
                state[l] = ROOTED;
            }
        }
        Ok(())
    }

    fn resolve(&self, name: &str, role: LinkRole) -> Result<usize, ModelError> {
        self.link_index.get(name).copied().ok_or_else(|| {
            let suggestion = self
                .links
                .iter()
                .map(|l| (edit_distance(name, l), l))
                .filter(|(d, _)| *d <= 2.max(name.len() / 3))
                .min_by_key(|(d, _)| *d)
                .map(|(_, l)| l.clone());
            ModelError::UnknownLink {
                name: name.to_string(),
                role,
                suggestion,
            }
        })
    }

    fn is_movable(kind: &JointType) -> bool {
        !matches!(kind, JointType::Fixed)
    }

    /// Every chain below `base` (below every root without one), one per
    /// distinct sequence of movable joints, in document order.
    pub fn candidates(&self, base: Option<&str>) -> Result<Vec<ChainCandidate>, ModelError> {
        let starts = match base {
            Some(b) => vec![self.resolve(b, LinkRole::Base)?],
            None => self.roots.clone(),
        };
        let mut groups: Vec<(Vec<usize>, ChainCandidate)> = Vec::new();
        for start in starts {
            // Depth-first walk carrying the movable joints passed so far.
            let mut stack: Vec<(usize, Vec<usize>)> = vec![(start, Vec::new())];
            while let Some((link, movable)) = stack.pop() {
                let children = &self.child_joints[link];
                if children.is_empty() {
                    let (Some(&first), Some(&last)) = (movable.first(), movable.last()) else {
                        continue;
                    };
                    let leaf = &self.links[link];
                    if let Some((_, c)) = groups.iter_mut().find(|(m, _)| *m == movable) {
                        c.leaf_links.push(leaf.clone());
                        continue;
                    }
                    let tip_link = self.links[self.joints[last].child].clone();
                    let candidate = ChainCandidate {
                        base_link: match base {
                            Some(b) => b.to_string(),
                            None => self.links[self.joints[first].parent].clone(),
                        },
                        leaf_links: vec![leaf.clone()],
                        tip_link,
                        joints: movable
                            .iter()
                            .map(|&j| self.joints[j].name.clone())
                            .collect(),
                    };
                    groups.push((movable, candidate));
                    continue;
                }
                // Reverse so that the first child in the document is walked first.
                for &j in children.iter().rev() {
                    let mut next = movable.clone();
                    if Self::is_movable(&self.joints[j].kind) {
                        next.push(j);
                    }
                    stack.push((self.joints[j].child, next));
                }
            }
        }
        // One leaf: it is the tool frame (a flange, a grasp point), so it is
        // the default tip. Several: they are alternatives (camera, fingers),
        // and the last moving link is the neutral default.
        Ok(groups
            .into_iter()
            .map(|(_, mut c)| {
                if let [only] = c.leaf_links.as_slice() {
                    c.tip_link = only.clone();
                }
                c
            })
            .collect())
    }

    /// The chain from `base` to `tip`. Without a base, the base is the root of
    /// the tip's tree; without a tip, the one chain below the base (an error
    /// listing the candidates when there are several).
    pub fn chain(&self, base: Option<&str>, tip: Option<&str>) -> Result<Chain, ModelError> {
        let base_index = base.map(|b| self.resolve(b, LinkRole::Base)).transpose()?;
        let tip_index = match tip {
            Some(t) => self.resolve(t, LinkRole::Tip)?,
            None => {
                let mut candidates = self.candidates(base)?;
                if candidates.len() > 1 {
                    return Err(ModelError::AmbiguousChain {
                        base: base.map(str::to_string),
                        candidates,
                    });
                }
                let Some(only) = candidates.pop() else {
                    let base_name = match base {
                        Some(b) => b.to_string(),
                        None => self.links[self.roots.first().copied().unwrap_or(0)].clone(),
                    };
                    return Err(ModelError::NoMovableJoint {
                        base: base_name,
                        tip: None,
                    });
                };
                self.link_index[&only.tip_link]
            }
        };
        // Walk up from the tip to the base (or to the root).
        let mut path = Vec::new();
        let mut link = tip_index;
        while Some(link) != base_index {
            match self.parent_joint[link] {
                Some(j) => {
                    path.push(j);
                    link = self.joints[j].parent;
                }
                None if base_index.is_none() => break,
                None => {
                    return Err(ModelError::NotConnected {
                        base: base.unwrap_or_default().to_string(),
                        tip: self.links[tip_index].clone(),
                    })
                }
            }
        }
        path.reverse();
        self.build(&path, &self.links[link], &self.links[tip_index])
    }

    fn build(&self, path: &[usize], base: &str, tip: &str) -> Result<Chain, ModelError> {
        let movable = path
            .iter()
            .filter(|&&j| self.joints[j].kind != JointType::Fixed)
            .count();
        if movable > crate::MAX_CHAIN_JOINTS {
            return Err(ModelError::TooManyJoints {
                joints: movable,
                tip: tip.to_string(),
            });
        }
        let mut joints = Vec::new();
        let mut fixed = Isometry3::identity();
        for &j in path {
            let record = &self.joints[j];
            if !finite(&record.origin) {
                return Err(ModelError::InvalidOrigin {
                    joint: record.name.clone(),
                    line: record.line,
                });
            }
            let kind = match record.kind {
                JointType::Fixed => {
                    fixed *= record.origin;
                    continue;
                }
                JointType::Revolute => JointKind::Revolute,
                JointType::Continuous => JointKind::Continuous,
                JointType::Prismatic => JointKind::Prismatic,
                ref other => {
                    return Err(ModelError::UnsupportedJoint {
                        joint: record.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                        line: record.line,
                    })
                }
            };
            joints.push(self.movable_joint(record, kind, fixed * record.origin)?);
            fixed = Isometry3::identity();
        }
        if joints.is_empty() {
            return Err(ModelError::NoMovableJoint {
                base: base.to_string(),
                tip: Some(tip.to_string()),
            });
        }
        Ok(Chain {
            robot_name: self.name.clone(),
            base_link: base.to_string(),
            tip_link: tip.to_string(),
            joints,
            tip_offset: fixed,
            tool_offset_mm: Vector3::zeros(),
            reach_cache: Default::default(),
        })
    }

    fn movable_joint(
        &self,
        record: &JointRecord,
        kind: JointKind,
        origin: Isometry3<f64>,
    ) -> Result<ChainJoint, ModelError> {
        let finite_axis = record.axis.iter().all(|v| v.is_finite());
        let axis = Unit::try_new(record.axis, 1e-12).filter(|_| finite_axis);
        let axis = axis.ok_or_else(|| ModelError::ZeroAxis {
            joint: record.name.clone(),
            line: record.line,
        })?;
        let scale = if kind == JointKind::Prismatic {
            MM_PER_M
        } else {
            1.0
        };
        let (lower, upper) = match kind {
            JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
            _ => (record.lower * scale, record.upper * scale),
        };
        // Infinite limits on a bounded joint (a revolute at 1e308 rad, a
        // prismatic 1e308 m long) give an infinite home and reach.
        let bounded = kind != JointKind::Continuous;
        let infinite = bounded && !(lower.is_finite() && upper.is_finite());
        if infinite || lower.is_nan() || upper.is_nan() || lower > upper {
            return Err(ModelError::InvalidLimit {
                joint: record.name.clone(),
                lower: record.lower,
                upper: record.upper,
                line: record.line,
            });
        }
        // A NaN or negative limit would switch the speed check off: an
        // error, not "no limit" (0, as URDF writes "none", stays none).
        if record.velocity.is_nan() || record.velocity < 0.0 {
            return Err(ModelError::InvalidVelocity {
                joint: record.name.clone(),
                velocity: record.velocity,
                line: record.line,
            });
        }
        let velocity_limit = (record.velocity.is_finite() && record.velocity > 0.0)
            .then_some(record.velocity * scale);
        // Effort is N·m or N in the URDF and here (no length in the unit).
        let effort_limit =
            (record.effort.is_finite() && record.effort > 0.0).then_some(record.effort);
        Ok(ChainJoint {
            name: record.name.clone(),
            kind,
            origin,
            axis,
            lower,
            upper,
            velocity_limit,
            effort_limit,
            line: record.line,
        })
    }
}

/// Every entry of the transform is a finite number.
fn finite(pose: &Isometry3<f64>) -> bool {
    pose.to_homogeneous().iter().all(|v| v.is_finite())
}
