//! A serial kinematic chain from a base link to a tip link: its movable
//! joints (fixed joints folded into the origins), forward kinematics and the
//! geometric Jacobian at the tool point.
//!
//! Units: the URDF is in metres and radians; a `Chain` is in millimetres and
//! radians. A joint value is radians for a revolute or continuous joint and
//! millimetres for a prismatic joint.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3, Vector6};

/// How a movable joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotates about its axis within limits (value in rad).
    Revolute,
    /// Rotates about its axis without limits (value in rad).
    Continuous,
    /// Slides along its axis (value in mm).
    Prismatic,
}

impl JointKind {
    /// The unit of this joint's value, for messages.
    pub fn unit(self) -> &'static str {
        match self {
            JointKind::Revolute | JointKind::Continuous => "rad",
            JointKind::Prismatic => "mm",
        }
    }

    /// True for revolute and continuous joints.
    pub fn is_rotary(self) -> bool {
        !matches!(self, JointKind::Prismatic)
    }
}

/// One movable joint of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// The URDF joint name.
    pub name: String,
    pub kind: JointKind,
    /// Pose of the joint frame in the previous movable joint's child frame
    /// (or in the base frame for the first joint), with every fixed joint in
    /// between folded in; translation in mm.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower limit (rad or mm); `-inf` for a continuous joint.
    pub lower: f64,
    /// Upper limit (rad or mm); `+inf` for a continuous joint.
    pub upper: f64,
    /// Velocity limit (rad/s or mm/s); `None` when the URDF gives none (or 0).
    pub velocity_limit: Option<f64>,
    /// Effort limit (N·m for a rotary joint, N for a prismatic one), as the
    /// URDF's `<limit effort>`; `None` when it gives none (or 0).
    pub effort_limit: Option<f64>,
    /// 1-based line of the `<joint>` tag in the URDF text.
    pub line: Option<usize>,
}

impl ChainJoint {
    /// The motion of this joint at value `q`, in its own frame.
    fn motion(&self, q: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&self.axis, q),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(self.axis.into_inner() * q),
                UnitQuaternion::identity(),
            ),
        }
    }

    /// The width of the joint range (inf for a continuous joint).
    pub fn range(&self) -> f64 {
        self.upper - self.lower
    }
}

/// A kinematic chain from `base_link` to `tip_link`, with a tool point.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The `<robot name>` of the URDF.
    pub robot_name: String,
    /// The link whose frame poses are expressed in.
    pub base_link: String,
    /// The link the tool is attached to.
    pub tip_link: String,
    pub(crate) joints: Vec<ChainJoint>,
    /// Fixed transform from the last movable joint's child frame to the tip
    /// link frame (fixed joints after the last movable one), mm.
    pub(crate) tip_offset: Isometry3<f64>,
    /// Tool point in the tip link frame, mm.
    pub(crate) tool_offset_mm: Vector3<f64>,
    /// [`Chain::reach_mm`], once computed (for this tool offset).
    pub(crate) reach_cache: crate::reach::ReachCache,
}

impl Chain {
    /// The movable joints, base to tip.
    pub fn joints(&self) -> &[ChainJoint] {
        &self.joints
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Joint names, base to tip.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Velocity limits (rad/s or mm/s), `None` where the URDF gives none.
    pub fn velocity_limits(&self) -> Vec<Option<f64>> {
        self.joints.iter().map(|j| j.velocity_limit).collect()
    }

    /// Effort limits (N·m or N), `None` where the URDF gives none.
    pub fn effort_limits(&self) -> Vec<Option<f64>> {
        self.joints.iter().map(|j| j.effort_limit).collect()
    }

    /// The tool point in the tip frame, mm.
    pub fn tool_offset_mm(&self) -> Vector3<f64> {
        self.tool_offset_mm
    }

    /// Sets the tool point (a translation in the tip link frame, mm), as the
    /// task script's `tool ... at [x, y, z] mm` gives it.
    pub fn set_tool_offset_mm(&mut self, offset_mm: Vector3<f64>) {
        self.tool_offset_mm = offset_mm;
        self.reach_cache = Default::default();
    }

    /// Builder form of [`Chain::set_tool_offset_mm`].
    pub fn with_tool_offset_mm(mut self, offset_mm: Vector3<f64>) -> Self {
        self.set_tool_offset_mm(offset_mm);
        self
    }

    /// A configuration in the middle of every joint range (0 for unlimited
    /// joints): the solver's default seed.
    pub fn home(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| {
                if j.lower.is_finite() && j.upper.is_finite() {
                    // Halves first: the sum of two limits near f64::MAX overflows.
                    0.5 * j.lower + 0.5 * j.upper
                } else {
                    0.0_f64.clamp(j.lower, j.upper)
                }
            })
            .collect()
    }

    /// Pose of the tool frame (tip frame moved to the tool point) in the base
    /// frame, translation in mm. `q` has one value per movable joint.
    ///
    /// # Panics
    /// If `q.len() != self.dof()`: a programming error, not bad input.
    pub fn tool_pose_mm(&self, q: &[f64]) -> Isometry3<f64> {
        assert_eq!(q.len(), self.dof(), "one value per movable joint");
        let mut pose = Isometry3::identity();
        for (joint, &value) in self.joints.iter().zip(q) {
            pose = pose * joint.origin * joint.motion(value);
        }
        pose * self.tip_offset * Translation3::from(self.tool_offset_mm)
    }

    /// Tool point position in the base frame, mm.
    pub fn tool_position_mm(&self, q: &[f64]) -> Point3<f64> {
        Point3::from(self.tool_pose_mm(q).translation.vector)
    }

    /// The tool pose and the geometric Jacobian at the tool point: one column
    /// per joint, rows 0..3 the linear velocity (mm/s per unit joint speed),
    /// rows 3..6 the angular velocity (rad/s per unit joint speed), both in
    /// the base frame.
    pub fn jacobian(&self, q: &[f64]) -> (Isometry3<f64>, Vec<Vector6<f64>>) {
        assert_eq!(q.len(), self.dof(), "one value per movable joint");
        let mut pose = Isometry3::identity();
        let mut frames = Vec::with_capacity(self.dof());
        for (joint, &value) in self.joints.iter().zip(q) {
            pose *= joint.origin;
            let axis = pose.rotation * joint.axis.into_inner();
            frames.push((pose.translation.vector, axis));
            pose *= joint.motion(value);
        }
        let tool = pose * self.tip_offset * Translation3::from(self.tool_offset_mm);
        let p_tool = tool.translation.vector;
        let columns = self
            .joints
            .iter()
            .zip(frames)
            .map(|(joint, (origin, axis))| match joint.kind {
                // A rotation about an axis through `origin` moves the tool
                // point with v = ω × r.
                JointKind::Revolute | JointKind::Continuous => {
                    let v = axis.cross(&(p_tool - origin));
                    Vector6::new(v.x, v.y, v.z, axis.x, axis.y, axis.z)
                }
                JointKind::Prismatic => Vector6::new(axis.x, axis.y, axis.z, 0.0, 0.0, 0.0),
            })
            .collect();
        (tool, columns)
    }
}
