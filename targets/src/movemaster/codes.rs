//! The Movemaster backend's diagnostic codes, M0001…: what the RV-M1 (or
//! its profile) cannot do with a checked plan. Codes are stable: never
//! renumber or reuse one. Each has a bad-input test in
//! `targets/tests/diagnostics.rs` named after its id.

/// A stable Movemaster diagnostic code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MCode {
    WrongRobot,
    ToolOffset,
    StiffnessOutsideBounds,
    NoContactInput,
    ContactThreshold,
    UnverifiedCommand,
    UnsupportedTermination,
    TooManyPositions,
    TooManyLines,
    PositionOutOfRange,
    Unreachable,
}

/// What a code is, why it matters and an example that triggers it.
#[derive(Debug)]
pub struct MCodeInfo {
    pub code: MCode,
    pub id: &'static str,
    pub title: &'static str,
    pub why: &'static str,
    pub example: &'static str,
}

const fn info(
    code: MCode,
    id: &'static str,
    title: &'static str,
    why: &'static str,
    example: &'static str,
) -> MCodeInfo {
    MCodeInfo {
        code,
        id,
        title,
        why,
        example,
    }
}

/// Every code, in order.
pub const MCODES: &[MCodeInfo] = &[
    info(MCode::WrongRobot, "M0001", "script is for another robot",
        "The profile describes one robot; a script checked for another may need what this one lacks.",
        "robot ur5   (with --target movemaster, profile rv_m1)"),
    info(MCode::ToolOffset, "M0002", "tool offset the controller cannot hold",
        "`TL` takes a whole tool length in mm along the tool axis; an offset across the axis or a fraction would move the tool point somewhere else.",
        "tool gripper at [5, 0, 110.5] mm"),
    info(MCode::StiffnessOutsideBounds, "M0003", "passive wrist stiffness outside the comply bounds",
        "A position-controlled robot cannot change its stiffness: the passive wrist must already satisfy the bounds the thesis derives (eq. 3.26, 3.29, 3.33), or the task can jam or lose contact.",
        "stiffness y <= 0.22 N/mm   (the RV-M1 wrist is 1.5 N/mm)"),
    info(MCode::NoContactInput, "M0004", "no contact input along the force direction",
        "The controller senses no force; a force predicate or a nominal force needs a contact switch wired to an input bit, mapped in the profile, along that direction.",
        "until force along [0, 1, 0] > 2 N   (no input along +y)"),
    info(MCode::ContactThreshold, "M0005", "contact input trips at the wrong force",
        "A switch that trips above the script's threshold fires too late; one that trips at or below the demonstrated steady-state maximum fires during the previous contact state (thesis §5.2).",
        "until force along [-1, 0, 0] > 2 N   (the switch trips at 2.4 N)"),
    info(MCode::UnverifiedCommand, "M0006", "needs a command the profile does not enable",
        "`TB`, `GT`, `ED` and `TI` were not seen in any real client (MOVEMASTER.md); a profile must list them under `commands.unverified` before generated files use them.",
        "until force … > 2 N   (with `unverified = []`)"),
    info(MCode::UnsupportedTermination, "M0007", "termination the robot cannot test",
        "Without force or velocity sensing only distance, target regions, contact inputs and (with `TI`) time can end a subtask; a velocity predicate lowers only as the loss of the pressed contact.",
        "until velocity along [0, 0, 1] > 5 mm/s   (no compliance along it)"),
    info(MCode::TooManyPositions, "M0008", "too many positions",
        "The controller stores a fixed number of positions (629 on the RV-M1).",
        "a path of 700 points"),
    info(MCode::TooManyLines, "M0009", "program too long",
        "The controller stores a fixed number of program lines; guarded moves take two lines per step.",
        "until distance >= 5000 mm in 1 mm steps"),
    info(MCode::PositionOutOfRange, "M0010", "position outside the controller's coordinate range",
        "`PD` arguments beyond the controller's ranges are a position error (ER 2).",
        "move to [900, 0, 100] mm"),
    info(MCode::Unreachable, "M0011", "position unreachable with the tool pointing down",
        "The controller rejects a pose its arm cannot reach (ER 2); the robot model's inverse kinematics finds out first.",
        "move to [0, 0, 900] mm"),
];

impl MCode {
    pub fn info(self) -> &'static MCodeInfo {
        // Every variant has a row (tested in tests/diagnostics.rs).
        MCODES.iter().find(|i| i.code == self).unwrap_or(&MCODES[0])
    }

    pub fn id(self) -> &'static str {
        self.info().id
    }
}
