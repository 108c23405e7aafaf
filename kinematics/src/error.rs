//! Errors of loading a robot model: typed, with the data a caller needs to
//! render a coded diagnostic (the compiler maps each variant to an E04xx
//! code). Nothing here formats for a terminal beyond a one-line `Display`.

use std::fmt;

/// Which caller-supplied link name an error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkRole {
    /// The `--base` link.
    Base,
    /// The `--tip` link.
    Tip,
}

impl fmt::Display for LinkRole {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LinkRole::Base => "base",
            LinkRole::Tip => "tip",
        })
    }
}

/// One kinematic chain a URDF offers, listed when the choice is ambiguous.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChainCandidate {
    /// The link the chain's first movable joint hangs from (where the arm is
    /// mounted). Passing it as the base expresses poses in that frame.
    pub base_link: String,
    /// The default tip: the chain's only leaf link if it has one (a flange or
    /// grasp frame fixed to the last moving link), else the child link of the
    /// last movable joint.
    pub tip_link: String,
    /// Every leaf link reached through exactly these joints (tool frames,
    /// grippers, cameras): each is also a valid tip for this chain.
    pub leaf_links: Vec<String>,
    /// Names of the movable joints, base to tip.
    pub joints: Vec<String>,
}

/// Why a URDF could not give the kinematic chain asked for.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// The text is larger than [`crate::MAX_URDF_BYTES`].
    TooLarge { bytes: usize },
    /// Elements nest deeper than [`crate::MAX_URDF_DEPTH`] (the XML reader
    /// recurses per level: deeper input would overflow its stack).
    TooDeep { line: usize },
    /// The chain has more than [`crate::MAX_CHAIN_JOINTS`] movable joints.
    TooManyJoints { joints: usize, tip: String },
    /// A joint's velocity limit is NaN or negative.
    InvalidVelocity {
        joint: String,
        velocity: f64,
        line: Option<usize>,
    },
    /// urdf-rs could not read the text (not XML, not a `<robot>`, a bad number).
    Parse {
        message: String,
        /// Best-effort line of the cause (a mismatched tag, a bad number,
        /// a joint missing an element).
        line: Option<usize>,
    },
    /// The URDF declares no link at all.
    NoLinks,
    /// A joint names a parent or child link that is not declared.
    UndeclaredLink {
        joint: String,
        link: String,
        line: Option<usize>,
    },
    /// A link is the child of two joints, so the links do not form a tree.
    SeveralParents {
        link: String,
        joints: Vec<String>,
        line: Option<usize>,
    },
    /// The joints contain a cycle through this link.
    Cycle { link: String },
    /// A `--base` or `--tip` name that is not a link of the URDF.
    UnknownLink {
        name: String,
        role: LinkRole,
        /// The closest link name, for a "did you mean" help line.
        suggestion: Option<String>,
    },
    /// The tip is not below the base in the link tree.
    NotConnected { base: String, tip: String },
    /// More than one chain fits; the caller must name base and/or tip.
    AmbiguousChain {
        /// The base the caller gave, if any.
        base: Option<String>,
        candidates: Vec<ChainCandidate>,
    },
    /// No movable joint lies between base and tip (or below the base).
    NoMovableJoint { base: String, tip: Option<String> },
    /// A floating, planar or spherical joint lies on the chain.
    UnsupportedJoint {
        joint: String,
        kind: String,
        line: Option<usize>,
    },
    /// A joint's lower limit is above its upper limit, or one is not a
    /// finite number (a continuous joint has none).
    InvalidLimit {
        joint: String,
        lower: f64,
        upper: f64,
        line: Option<usize>,
    },
    /// A movable joint's axis is the zero vector or not finite.
    ZeroAxis { joint: String, line: Option<usize> },
    /// A joint on the chain has an `<origin>` that is not finite.
    InvalidOrigin { joint: String, line: Option<usize> },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let at = |line: &Option<usize>| match line {
            Some(l) => format!(" (line {l})"),
            None => String::new(),
        };
        match self {
            ModelError::Parse { message, line } => {
                write!(f, "cannot read the URDF{}: {message}", at(line))
            }
            ModelError::NoLinks => write!(f, "the URDF declares no link"),
            ModelError::TooLarge { bytes } => write!(
                f,
                "the URDF is {bytes} bytes, more than the {} a robot model may have",
                crate::MAX_URDF_BYTES
            ),
            ModelError::TooDeep { line } => write!(
                f,
                "line {line}: elements nest deeper than {} levels",
                crate::MAX_URDF_DEPTH
            ),
            ModelError::TooManyJoints { joints, tip } => write!(
                f,
                "the chain to `{tip}` has {joints} movable joints, more than the {} a robot model may have",
                crate::MAX_CHAIN_JOINTS
            ),
            ModelError::InvalidVelocity {
                joint,
                velocity,
                line,
            } => write!(
                f,
                "joint `{joint}`{} has velocity limit {velocity}: it must be a number, 0 (none) or above",
                at(line)
            ),
            ModelError::UndeclaredLink { joint, link, line } => write!(
                f,
                "joint `{joint}`{} names link `{link}`, which is not declared",
                at(line)
            ),
            ModelError::SeveralParents {
                link,
                joints,
                line,
            } => write!(
                f,
                "link `{link}`{} is the child of several joints ({}); a URDF must be a tree",
                at(line),
                joints.join(", ")
            ),
            ModelError::Cycle { link } => write!(f, "the joints form a cycle through `{link}`"),
            ModelError::UnknownLink {
                name,
                role,
                suggestion,
            } => {
                write!(f, "{role} link `{name}` is not in the URDF")?;
                if let Some(s) = suggestion {
                    write!(f, " (did you mean `{s}`?)")?;
                }
                Ok(())
            }
            ModelError::NotConnected { base, tip } => {
                write!(f, "tip link `{tip}` is not below base link `{base}`")
            }
            ModelError::AmbiguousChain { base, candidates } => {
                write!(f, "the URDF has {} kinematic chains", candidates.len())?;
                if let Some(b) = base {
                    write!(f, " below `{b}`")?;
                }
                write!(f, "; name one with a tip (and base):")?;
                for c in candidates {
                    write!(
                        f,
                        " tip `{}` (base `{}`, {} joints);",
                        c.tip_link,
                        c.base_link,
                        c.joints.len()
                    )?;
                }
                Ok(())
            }
            ModelError::NoMovableJoint { base, tip } => match tip {
                Some(t) => write!(f, "no movable joint between `{base}` and `{t}`"),
                None => write!(f, "no movable joint below `{base}`"),
            },
            ModelError::UnsupportedJoint { joint, kind, line } => write!(
                f,
                "joint `{joint}`{} is {kind}; only revolute, continuous, prismatic and fixed joints can be on a chain",
                at(line)
            ),
            ModelError::InvalidLimit {
                joint,
                lower,
                upper,
                line,
            } => write!(
                f,
                "joint `{joint}`{} has limits lower {lower}, upper {upper}: they must be finite numbers, lower <= upper",
                at(line)
            ),
            ModelError::ZeroAxis { joint, line } => {
                write!(f, "joint `{joint}`{} has a zero or non-finite axis", at(line))
            }
            ModelError::InvalidOrigin { joint, line } => write!(
                f,
                "joint `{joint}`{} has an origin that is not finite (xyz and rpy must be numbers)",
                at(line)
            ),
        }
    }
}

impl std::error::Error for ModelError {}

/// Levenshtein distance, for "did you mean" suggestions on link names.
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diag + usize::from(ca != cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}
