//! The one table of diagnostic codes, the compiler's and the targets'.
//! Codes are stable: never renumber or reuse one. Grouped by stage: E00xx
//! syntax, E01xx names, E02xx units, E03xx values and geometry, E04xx the
//! robot model, E05xx what a target can sense, M00xx what the Movemaster
//! backend (the RV-M1 controller and its profile) cannot do, D00xx a
//! demonstration file that cannot be read, A00xx a set of demonstrations
//! that cannot be analysed, W00xx a world file, F00xx a file a command
//! reads or writes. The compiler only knows the ids; the targets crate
//! reports the M00xx codes, phd-demo the D00xx ones, the pipeline the A, W
//! and F ones. Ids that
//! were merged into another code are [`RETIRED`]: they stay reserved.

/// A stable diagnostic code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Code {
    UnexpectedToken,
    UnterminatedComment,
    InvalidCharacter,
    InvalidNumber,
    UnknownIdentifier,
    DuplicateSubtask,
    DuplicateClause,
    MissingArgument,
    MissingUnit,
    UnknownUnit,
    WrongUnit,
    NotUnitVector,
    EmptyStiffnessRange,
    WrongDimension,
    OutOfRange,
    PathTooShort,
    StiffnessAgainstEvidence,
    ThresholdBelowSteadyState,
    MissingSupervise,
    ForceOverLimit,
    SpeedOverLimit,
    MotionCannotEnd,
    TargetOffMotion,
    ThresholdAboveTransition,
    UnbackedStiffness,
    EmptyWorkspace,
    OutsideWorkspace,
    RecoverySpeedOverLimit,
    RecoveryAfterStop,
    LimitBeforeEnd,
    Unreachable,
    DroppedOrientation,
    JointSpeed,
    RobotModel,
    RobotMismatch,
    InsideRobot,
    TargetCannotSense,
    ToolOffset,
    StiffnessOutsideBounds,
    ContactThreshold,
    UnverifiedCommand,
    TooManyPositions,
    TooManyLines,
    PositionOutOfRange,
    DemoMissingColumn,
    DemoNonNumericCell,
    DemoNotFinite,
    DemoTimeNotIncreasing,
    DemoTruncatedLine,
    DemoExtraCells,
    DemoUnreadable,
    DemoDuplicateColumn,
    DemoBadMetadata,
    RecordStreamGap,
    RecordJointCount,
    RecordOverRange,
    RecordNoContact,
    RecordBiasDrift,
    RecordBadLog,
    RecordNothing,
    DemoNoTruth,
    AnalysisTooFew,
    AnalysisMixedWorlds,
    AnalysisRate,
    AnalysisStatic,
    AnalysisDisagree,
    AnalysisContact,
    AnalysisFreeSpace,
    AnalysisTermination,
    AnalysisNumber,
    AnalysisOwnCheck,
    AnalysisMetadata,
    NoReplay,
    WorldSyntax,
    WorldValue,
    WorldUnknown,
    FileExists,
    FileIsInput,
    FileIsLink,
    FolderNotEmpty,
    FileIsFolder,
    FileUnreadable,
    FileUnwritable,
    BadArgument,
    PeerMissing,
    PeerFailed,
}

/// What a code is, why it matters and an example that triggers it.
#[derive(Debug)]
pub struct CodeInfo {
    pub code: Code,
    pub id: &'static str,
    pub title: &'static str,
    pub why: &'static str,
    pub example: &'static str,
}

const fn info(
    code: Code,
    id: &'static str,
    title: &'static str,
    why: &'static str,
    example: &'static str,
) -> CodeInfo {
    CodeInfo {
        code,
        id,
        title,
        why,
        example,
    }
}

/// Every code, in order.
pub const CODES: &[CodeInfo] = &[
    info(Code::UnexpectedToken, "E0001", "syntax error: unexpected token",
        "The script does not follow grammar/phd.ebnf at this point.",
        "guarded approach { speed 60 mm/s until }"),
    info(Code::UnterminatedComment, "E0002", "unterminated block comment",
        "A `/*` without its `*/` would swallow the rest of the file.",
        "/* approach from above"),
    info(Code::InvalidCharacter, "E0003", "invalid character",
        "Only words, numbers, brackets, commas, `/`, comparisons and comments form tokens.",
        "speed 60 mm/s;"),
    info(Code::InvalidNumber, "E0004", "invalid number",
        "A number must be a finite 64-bit float.",
        "buffer 1e999 mm"),
    info(Code::UnknownIdentifier, "E0101", "unknown identifier",
        "Frames, axes, named directions and evidence keys come from fixed lists; a typo would silently change meaning.",
        "comply in surfce(normal [0, 0, -1]) { }"),
    info(Code::DuplicateSubtask, "E0102", "duplicate subtask name",
        "Subtask names identify contact states in diffs, reports and task status.",
        "guarded slide { } guarded slide { }"),
    info(Code::DuplicateClause, "E0103", "duplicate clause",
        "A subtask has one motion, one compliance, one termination; two would be ambiguous.",
        "guarded a { speed 10 mm/s speed 20 mm/s }"),
    info(Code::MissingArgument, "E0104", "missing frame argument",
        "A surface frame is defined by its normal, an edge frame by its direction; without it the frame is unknown.",
        "comply in surface { }"),
    info(Code::MissingUnit, "E0201", "missing unit",
        "Every quantity carries its unit; a bare number is a guess waiting to crash a robot.",
        "buffer 2.5"),
    info(Code::UnknownUnit, "E0202", "unknown unit",
        "Known units: mm, m, N, N/mm, N/m, deg, rad, s, mm/s, m/s.",
        "buffer 2.5 inch"),
    info(Code::WrongUnit, "E0203", "wrong unit",
        "The unit's dimension does not fit the place (a speed in mm, a force in N/mm).",
        "speed 60 mm"),
    info(Code::NotUnitVector, "E0301", "direction is not a unit vector",
        "Directions are normalised; a long or short vector scales thresholds and forces.",
        "until force along [0, 0, -2] > 3 N"),
    info(Code::EmptyStiffnessRange, "E0302", "empty stiffness range",
        "No stiffness satisfies both bounds, so no controller can meet them (thesis §3.5).",
        "stiffness x >= 2 N/mm, x <= 1 N/mm"),
    info(Code::WrongDimension, "E0303", "wrong vector dimension",
        "Directions and positions are 3D; points on a surface may be 2D; all points of a path agree.",
        "tool gripper at [0, 105] mm"),
    info(Code::OutOfRange, "E0304", "value out of range",
        "Speeds and radii must be positive; buffers and stiffnesses not negative.",
        "speed -5 mm/s"),
    info(Code::PathTooShort, "E0305", "path with fewer than two points",
        "A path runs from a start to a target; one point is a `move to`.",
        "path [[0, 0, 300]] mm buffer 2 mm"),
    info(Code::StiffnessAgainstEvidence, "E0306", "stiffness breaks a bound its evidence implies",
        "The evidence (misalignment, buffer, d, f_max, mu) fixes thesis bounds eq. 3.26/3.29/3.33; a hand edit outside them gives up the guarantee of success despite misalignment.",
        "stiffness y <= 3 N/mm with evidence { misalignment 1.5 deg, d 189 mm, f_max 12 N }"),
    info(Code::ThresholdBelowSteadyState, "E0307", "threshold not above the steady-state maximum",
        "A type 1 termination must not fire during the subtask itself (thesis §5.2): its threshold lies above the largest value measured before the transition.",
        "until force along z > 0.5 N with evidence { steady_max 0.6 N }"),
    info(Code::MissingSupervise, "E0308", "task without a `supervise` envelope",
        "The supervise limits are what stops a task that goes wrong (a missed contact, a jam); without them nothing bounds the force or the speed, and the force and speed checks have nothing to check against.",
        "task t { guarded a { … } }   (no `supervise { force < 16 N speed < 150 mm/s }`)"),
    info(Code::ForceOverLimit, "E0309", "force at or above the supervise force limit",
        "The supervisor stops the task when the force reaches its limit: a nominal `comply` force or an `until` force threshold at or above it trips the safety stop before the subtask can end (the over-force stop, not the transition, ends it).",
        "force 30 N along normal   under supervise { force < 24 N }"),
    info(Code::SpeedOverLimit, "E0310", "speed at or above the supervise speed limit",
        "The supervisor stops the task when the tool's speed reaches its limit: a subtask commanded at or above it stops the task as it starts moving.",
        "speed 300 mm/s   under supervise { speed < 190 mm/s }"),
    info(Code::MotionCannotEnd, "E0311", "a subtask that cannot end",
        "A motion without a `speed` never moves; `move along` and a `path` (which goes on past its last point) end only when an `until` holds; a subtask with neither motion nor `until` holds forever. Every backend refuses them.",
        "guarded slide { move along [1, 0, 0] speed 10 mm/s }   (no until)"),
    info(Code::TargetOffMotion, "E0312", "`until within` target the motion does not reach",
        "A target region ends the subtask when the tool is inside it; a path or `move to` that never comes within the radius of the centre (the path goes on along its last segment) runs past it, into whatever lies beyond.",
        "path [.., [230, -156, 82]] mm … until within 2 mm of [230, -126, 82] mm"),
    info(Code::ThresholdAboveTransition, "E0313", "threshold above the smallest transition maximum",
        "A type 1 threshold is the smallest transition maximum min C_tr,max (thesis §5.2, eq. 5.1): the demonstration whose transition peaked lowest never exceeded it, so a higher threshold may never fire. Thresholds lie in (steady_max, transition_min].",
        "until force along z > 3 N with evidence { transition_min 2.4 N }"),
    info(Code::UnbackedStiffness, "E0314", "stiffness bounds without the evidence that backs them (warning)",
        "The bounds of eq. 3.26/3.29/3.33 are re-derived from the subtask's evidence (misalignment, buffer or theta_b, d, f_max, mu); without it a hand-edited stiffness is not checked at all. `phd diff` reports a removed evidence value as a finding of its own.",
        "comply in edge(..) { stiffness across <= 5 N/mm … }   with no `evidence { .. }`"),
    info(Code::EmptyWorkspace, "E0320", "empty `workspace` box",
        "The `supervise` workspace is the box, in the robot's base frame, that every motion stays inside; the runtime stops a commanded pose that leaves it. Its first corner must lie below its second on every axis, or no pose is inside.",
        "supervise { workspace [300, -200, 0] to [100, 200, 300] mm }   (x from 300 to 100)"),
    info(Code::OutsideWorkspace, "E0321", "point outside the `supervise` workspace",
        "Every point the script places in the world (path points, `move to` targets, `until within` centres) must lie inside the `supervise` workspace: the runtime would stop the task on the way there.",
        "supervise { workspace [0, -200, 0] to [400, 200, 300] mm }  …  path [.., [450, 0, 100]] mm"),
    info(Code::RecoverySpeedOverLimit, "E0315", "recovery speed at or above the supervise speed limit",
        "A recovery runs under the same supervision as the task: a retract at or above the speed limit trips the safety stop as it starts, and the arm stays where the failure left it, still pressing.",
        "on failure { retract 10 mm along -normal at 200 mm/s }   under supervise { speed < 120 mm/s }"),
    info(Code::RecoveryAfterStop, "E0316", "recovery action after `stop` (warning)",
        "`stop` ends the recovery: the actions written after it never run, which is not what whoever wrote them meant.",
        "on failure { stop  grip open }"),
    info(Code::LimitBeforeEnd, "E0317", "`limit distance` reached before the subtask can end",
        "Reaching a subtask's `limit distance` fails it (into its `on failure`); an `until distance` at or beyond the limit, or a relative path point farther from the start than it, can then never be reached, so the subtask could only fail.",
        "until distance >= 80 mm  limit distance 60 mm"),
    info(Code::Unreachable, "E0401", "unreachable point",
        "Every point of a path and of a straight move must be reachable within the joint limits of the robot model; on a target that holds the tool in one orientation (the Movemaster: pointing down), in that orientation, or the controller rejects the pose (ER 2).",
        "path [[0, 0, 300], [900, 0, 300]] mm buffer 2 mm on an arm of 500 mm reach"),
    info(Code::DroppedOrientation, "E0402", "orientation the arm cannot hold (warning)",
        "An arm with fewer than six joints cannot reach an arbitrary tool orientation; one rotation follows from the position.",
        "comply in surface(normal [0, -0.6, -0.8]) on the 5-axis RV-M1"),
    info(Code::JointSpeed, "E0403", "joint speed over its limit",
        "At the subtask's speed some joint would have to move faster than its URDF velocity limit.",
        "speed 2000 mm/s"),
    info(Code::RobotModel, "E0404", "robot model problem",
        "The URDF could not give one kinematic chain: a parse error, an unknown link, or several chains to choose from (name --base and --tip).",
        "phd check task.phd --robot two_arms.urdf"),
    info(Code::RobotMismatch, "E0405", "script written for another robot",
        "The script's `robot` names a different robot than the URDF or the target profile; its numbers were made for that one, and the profile describes what that one lacks.",
        "robot rv_m1 checked against panda.urdf"),
    info(Code::InsideRobot, "E0406", "point inside the robot's base or below its mounting plane",
        "Inverse kinematics finds joint angles for points the arm cannot occupy: inside its own base column (an error) or below the plane it is mounted on (z < 0 in the base frame; a warning, as a workpiece off a table edge or beside a pedestal is reachable there) (from the mounting plane up to the shoulder, within the shoulder's offset from the base axis, at least 60 mm). The URDFs' collision shapes are meshes the compiler does not read, so the base link's column stands for them.",
        "move to [0, 0, 0] mm"),
    info(Code::TargetCannotSense, "E0501", "the target cannot sense or test what a subtask needs",
        "The target profile says what the robot can sense. A predicate on a quantity it cannot sense never fires. On the Movemaster a force (a predicate or a nominal force) needs a contact input along it, a velocity lowers only as the loss of the pressed contact, and otherwise only distance, a target region the motion ends in and (holding still) time end a subtask.",
        "until velocity along x < 5 mm/s on the Movemaster"),
    info(Code::ToolOffset, "M0002", "tool offset the controller cannot hold",
        "`TL` takes a whole tool length of 0 to 300 mm along the tool axis; an offset across the axis, a fraction or a length outside that range would move the tool point somewhere else or be rejected.",
        "tool gripper at [5, 0, 110.5] mm"),
    info(Code::StiffnessOutsideBounds, "M0003", "passive wrist stiffness outside the comply bounds",
        "A position-controlled robot cannot change its stiffness: the passive wrist must already satisfy the bounds the thesis derives (eq. 3.26, 3.29, 3.33), or the task can jam or lose contact.",
        "stiffness y <= 0.22 N/mm   (the RV-M1 wrist is 1.5 N/mm)"),
    info(Code::ContactThreshold, "M0005", "contact input trips at the wrong force",
        "A switch that trips above the script's threshold fires too late; one that trips at or below the demonstrated steady-state maximum fires during the previous contact state (thesis §5.2).",
        "until force along [-1, 0, 0] > 2 N   (the switch trips at 2.4 N)"),
    info(Code::UnverifiedCommand, "M0006", "needs a command the profile does not enable",
        "`TB`, `GT`, `ED`, `TI`, and the loop commands of a compact guarded move (`RC`/`NX`, or `SC`/`DC`/`CP`/`NE`), were not seen in any real client (MOVEMASTER.md); a profile must list them under `commands.unverified` before generated files use them.",
        "until force … > 2 N   (with `unverified = []`)"),
    info(Code::TooManyPositions, "M0008", "too many positions",
        "The controller stores a fixed number of positions (the profile's `memory.positions`: 629 on the RV-M1); every point of a move or path takes one.",
        "a path of 700 points"),
    info(Code::TooManyLines, "M0009", "program too long",
        "The controller stores a fixed number of program lines (the profile's `memory.program_lines`). An unrolled guarded move takes a line per step and per test; a compact one (`guarded.lowering = \"repeat\"` or `\"counter\"`) a few lines per loop of up to `guarded.max_repeat` steps.",
        "until distance >= 5000 mm in 1 mm steps"),
    info(Code::PositionOutOfRange, "M0010", "position outside the controller's coordinate range",
        "`PD` arguments beyond the controller's ranges are a position error (ER 2); a profile may narrow them below what the arm reaches.",
        "move to [300, 0, 100] mm   (with `x_mm = [-700, 250]` in the profile)"),
    info(Code::DemoMissingColumn, "D0001", "demonstration file: missing column or header",
        "A demonstration CSV must name the columns t,x,y,z,fx,fy,fz,grip in its header (any order); without one a sample cannot be read.",
        "t,x,y,z,fx,fy,grip"),
    info(Code::DemoNonNumericCell, "D0002", "demonstration file: a cell is not a number",
        "Every sample cell is a number (grip 0 or 1); a guess would put the tool somewhere it never was.",
        "0.01,12,abc,3,0,0,0,1"),
    info(Code::DemoNotFinite, "D0003", "demonstration file: NaN or infinite value",
        "Segmentation and the force estimates need finite samples.",
        "0.01,12,NaN,3,0,0,0,1"),
    info(Code::DemoTimeNotIncreasing, "D0004", "demonstration file: time does not increase",
        "Velocities are differences over time; a repeated or earlier time divides by zero or reverses the motion.",
        "0.02,… then 0.01,…"),
    info(Code::DemoTruncatedLine, "D0005", "demonstration file: truncated line",
        "A line with fewer cells than the header is a recording cut short, not a sample.",
        "0.01,12,3"),
    info(Code::DemoExtraCells, "D0006", "demonstration file: more cells than the header",
        "An extra cell means the columns are not the ones the header names.",
        "0.01,1,2,3,0,0,0,1,7"),
    info(Code::DemoUnreadable, "D0007", "demonstration file cannot be read",
        "The file could not be read as UTF-8 text, or a sidecar is not the JSON the simulator writes.",
        "a binary file named demo_00.csv"),
    info(Code::DemoDuplicateColumn, "D0008", "demonstration file: a column is named twice",
        "Which of two `x` columns is the position would be a guess.",
        "t,x,y,z,fx,fy,fz,grip,x"),
    info(Code::DemoBadMetadata, "D0009", "demonstration file: bad metadata line",
        "The `# key: value` lines before the header say how to read the forces (`tool_mass_kg`, `gravity_m_per_s2`) and where they were recorded; a value of the wrong kind, or a key given twice, is an error rather than a default that would leave the tool's weight in the contact forces.",
        "# tool_mass_kg: 0.3 kg"),
    info(Code::RecordStreamGap, "D0010", "recording: a gap in the arm's stream",
        "Inside a demonstration the arm's status came later than a few nominal periods: the samples in between are lost, and velocities and contact transitions across the gap would be guesses.",
        "IIWA_STATUS at 200 Hz silent for 60 ms while the gripper is closed"),
    info(Code::RecordJointCount, "D0011", "recording: a status with another joint count",
        "The status has a joint count other than the robot model's chain: the forward kinematics of another arm (or a chain chosen wrong with --base/--tip) would put the tool somewhere it never was.",
        "a 6-joint IIWA_STATUS recorded with the 7-joint iiwa URDF"),
    info(Code::RecordOverRange, "D0012", "recording: a wrench above the sensor's range",
        "A force beyond the range of the sensor (or of the torque estimate) is saturated or a collision, not a measurement the contact analysis may fit.",
        "|f| = 180 N with --force-range-n 150"),
    info(Code::RecordNoContact, "D0013", "recording: a demonstration without contact where the others have one",
        "The demonstrations of one task share their contact states (assumption 6); one that never touches was taught wrong or recorded without its forces.",
        "demo_02 at most 0.4 N while demo_00 and demo_01 press 6 N"),
    info(Code::RecordBiasDrift, "D0014", "recording: the force bias drifts",
        "The bias measured at rest before the demonstration is removed from every sample; if the rest after differs by more than --max-bias-drift-n (`phd record`), or than the smallest margin of a force threshold the analysis learns from the set (min(threshold − steady_max, transition_min − threshold), `phd analyze`), the removal leaves an error of that size in the contact forces: the threshold could fire in the steady state or never.",
        "bias 0.5 N before the grip, 2.1 N after it opens"),
    info(Code::RecordBadLog, "D0015", "recording: the event log or a message cannot be read",
        "A torn or unsynchronised event, a message that does not decode as its channel's type, or an arm clock that does not advance: a recording with holes is not read past them.",
        "a log cut off in the middle of an event"),
    info(Code::RecordNothing, "D0016", "recording: nothing to record",
        "No status of the arm, a gripper that never closes, or no sample at rest to measure the bias: no demonstration can be written.",
        "a log of PANDA_STATUS recorded with --arm drake-iiwa"),
    info(Code::DemoNoTruth, "D0017", "demonstration without its ground-truth sidecar",
        "The replay baseline and the demonstrated misalignment range read each demonstration's `NAME.truth.json` (what `phd demonstrate` writes beside it): without it the replay would be judged against the nominal workpiece, and a baseline that fails for that reason reads as a baseline that fails.",
        "demos/demo_03.csv without demos/demo_03.truth.json, with `phd sim --baseline replay`"),
    info(Code::AnalysisTooFew, "A0001", "analysis: too few demonstrations",
        "The obstacle-free region lies between demonstrations (thesis §2.2, assumption 5) and the contact analysis compares them (assumption 6): one demonstration bounds nothing, and a folder without any gives nothing to analyse.",
        "a folder holding only demo_00.csv"),
    info(Code::AnalysisMixedWorlds, "A0002", "analysis: demonstrations of different tasks in one folder",
        "Every demonstration of a folder is of one task (assumption 6); the `# world:` metadata names where each was recorded, and demonstrations of two worlds would be averaged into a task that exists in neither.",
        "7 files with `# world: corner` and 3 with `# world: lid_on_box`"),
    info(Code::AnalysisRate, "A0003", "analysis: a demonstration recorded at another rate",
        "The thresholds of segmentation and termination hold from 25 to 60 Hz (faster recordings are averaged down to it); a demonstration far slower than the others, or below 25 Hz, has velocities and transitions the analysis would misread.",
        "demo_02.csv at 1.3 Hz beside the others at 40 Hz"),
    info(Code::AnalysisStatic, "A0004", "analysis: a demonstration that does not move",
        "A demonstration shows the task's motion; one whose tool stays within a millimetre has no path, no contact transition and no speed to learn, and a script made from it would mean nothing.",
        "every row of demo_00.csv at the same position"),
    info(Code::AnalysisDisagree, "A0005", "analysis: the demonstrations do not segment alike",
        "The demonstrations of one task pass the same sequence of contact states (assumption 6); where fewer than --min-demos agree, which sequence is the task's would be a guess.",
        "demo_00 slides along the floor where demo_01 lifts off"),
    info(Code::AnalysisContact, "A0006", "analysis: a contact state cannot be analysed",
        "The contact analysis (thesis ch. 3) fits the configuration, the stiffness bounds and the evidence from the samples of one state in every demonstration; too few samples, a state that mixes free motion and contact, or evidence that gives no stiffness leave no `comply` block to write.",
        "a contact state of 2 samples in demo_01"),
    info(Code::AnalysisFreeSpace, "A0007", "analysis: no free-motion path",
        "The free-motion path lies inside the region the demonstrations enclose, a buffer away from its boundary (thesis §2.2); demonstrations on different sides of an unvisited area, a region in pieces or one narrower than the buffer leave no path the analysis can vouch for.",
        "two demonstrations passing an obstacle on opposite sides"),
    info(Code::AnalysisTermination, "A0008", "analysis: no termination condition",
        "Each subtask ends on a condition learned from the demonstrations (thesis ch. 5); where no signal separates the subtask from the next and the tool does not move, the subtask could not end.",
        "a threshold and a steady-state maximum that meet at the printed resolution"),
    info(Code::AnalysisNumber, "A0009", "analysis: a number the script cannot hold",
        "Every number a script holds is finite and every direction has a length; a NaN or infinite value from the demonstrations or the world (a placement at infinity, an infinite tool mass) would print a script that means nothing.",
        "a world placed at origin_mm = [inf, 0, 0]"),
    info(Code::AnalysisOwnCheck, "A0010", "analysis: the script fails its own check",
        "An analysis never writes a script `phd check` refuses against the robot it is for: a point out of reach, a speed or force over the envelope. The message lists each diagnostic; the demonstrations or the placement are not what the robot can do.",
        "demonstrations 2 m from an arm of 0.5 m reach"),
    info(Code::AnalysisMetadata, "A0011", "analysis: demonstrations recorded with different tools",
        "The tool's weight is removed from every force (thesis §3.2); demonstrations whose metadata give another tool mass or gravity were recorded with another tool or sensor, and one correction would leave an error in the others' forces.",
        "demo_00 with `# tool_mass_kg: 0.35`, demo_01 with `# tool_mass_kg: 0.5`"),
    info(Code::NoReplay, "A0012", "no demonstration can be the replay baseline",
        "The replay baseline plays back the shortest demonstration that ended within the world's goal tolerance of the goal of the workpiece it was recorded on; when none did, there is no baseline to compare the script with, and reading that as a baseline that fails every trial would flatter the script.",
        "10 demonstrations whose ground truth places the workpiece 50 mm from where they ended"),
    info(Code::WorldSyntax, "W0001", "world file: not a world (TOML)",
        "A world file is TOML with the keys LANGUAGE.md and sim/README.md list; the TOML parser's line and column point at the value it rejected.",
        "sample_rate_hz = = 40"),
    info(Code::WorldValue, "W0002", "world file: a value out of range",
        "Rates, radii and stiffnesses are positive, masses and friction finite and not negative, placements finite: a NaN or infinite placement or tool mass would place the workpiece or weigh the tool nowhere, and everything made from it would be wrong without a word.",
        "[placement] origin_mm = [nan, 0, 0]"),
    info(Code::WorldUnknown, "W0003", "world: no such world file or built-in world",
        "A world is named by a built-in name (corner, lid_on_box, obstacles2d, obstacles3d) or a readable world file; a typo must not fall back to another world.",
        "--world cornr"),
    info(Code::FileExists, "F0001", "output exists",
        "Commands never replace an existing file (a hand-edited script, another run's results) without `--force`.",
        "phd analyze demos -o task.phd   (task.phd exists)"),
    info(Code::FileIsInput, "F0002", "output is an input of the command",
        "A command never writes over a file it reads (a demonstration, the world file, the script it builds), with or without `--force`: the output would destroy what it was made from.",
        "phd analyze demos -o demos/demo_00.csv --force"),
    info(Code::FileIsLink, "F0003", "output is a symbolic link",
        "Outputs are not written through symbolic links: a link may point anywhere (another user's file, an input), and replacing the link or its target are both surprises. Name the file itself.",
        "phd analyze demos -o link.phd   (link.phd -> ../important.phd)"),
    info(Code::FolderNotEmpty, "F0004", "output folder is not empty",
        "A folder of demonstrations or artefacts holds one run: writing into a used folder mixes two (7 corner and 3 lid_on_box demonstrations, a world.toml replaced), unless `--force`.",
        "phd demonstrate --world corner --out demos   (demos holds another set)"),
    info(Code::FileIsFolder, "F0005", "output is a folder",
        "An output file's name is a folder: nothing is written rather than a file inside it under a guessed name.",
        "phd analyze demos -o demos"),
    info(Code::FileUnreadable, "F0006", "a file or folder cannot be read",
        "An input that does not exist, is not readable or is not UTF-8 text; the message names it and the system's reason.",
        "phd analyze no_such_folder"),
    info(Code::FileUnwritable, "F0007", "a file cannot be written",
        "An output whose folder does not exist, is read-only or is full; the message names it and the system's reason. Nothing half-written is left behind (outputs are written atomically).",
        "phd analyze demos -o /no/such/dir/task.phd"),
    info(Code::BadArgument, "U0001", "a command-line argument is invalid",
        "An option's value that the command cannot use (a count of zero, a point without three coordinates, a rate that is not a positive number) or options that do not go together (`phd build` without `--target movemaster`); the message names the option. Nothing is done rather than a guess.",
        "phd demonstrate --world corner --count 0 --out demos"),
    info(Code::PeerMissing, "P0001", "a peer simulator is not installed",
        "`--engine drake`, `phd demo --arm` and the Drake teacher run Drake (PyPI drake 1.51.1) in a Python venv that runtime/peers/setup_drake.sh makes in the checkout phd was built from (scripts/bootstrap runs it); PHD_DRAKE_PYTHON names another Python that has it. Without it nothing is simulated rather than falling back to phd-sim.",
        "PHD_DRAKE_PYTHON=/no/such/python phd sim task.phd --world corner --engine drake"),
    info(Code::PeerFailed, "P0002", "a peer simulator failed",
        "The Drake peer exited with an error, closed its pipe, or ended without the summary a trial is judged by; its own error output follows the message. A trial it did not finish is not counted as a success or a failure.",
        "PHD_DRAKE_PYTHON=/bin/false phd sim task.phd --world corner --engine drake"),
];

/// An id that was merged into another code. It is never given a new
/// meaning; `phd explain` answers it with the code that replaced it.
#[derive(Debug)]
pub struct Retired {
    pub id: &'static str,
    pub now: Code,
    pub title: &'static str,
}

/// The retired ids: the Movemaster backend's codes whose meaning the
/// compiler's codes already had.
pub const RETIRED: &[Retired] = &[
    Retired {
        id: "M0001",
        now: Code::RobotMismatch,
        title: "script is for another robot (than the profile's)",
    },
    Retired {
        id: "M0004",
        now: Code::TargetCannotSense,
        title: "no contact input along the force direction",
    },
    Retired {
        id: "M0007",
        now: Code::TargetCannotSense,
        title: "termination the robot cannot test",
    },
    Retired {
        id: "M0011",
        now: Code::Unreachable,
        title: "position unreachable with the tool pointing down",
    },
];

impl Code {
    pub fn info(self) -> &'static CodeInfo {
        // The table is in enum order; the test `table_is_in_enum_order` keeps it so.
        &CODES[self as usize]
    }

    /// The stable identifier, `E0101`.
    pub fn id(self) -> &'static str {
        self.info().id
    }

    /// The code with this id (not a retired one).
    pub fn from_id(id: &str) -> Option<Code> {
        CODES
            .iter()
            .find(|c| c.id.eq_ignore_ascii_case(id))
            .map(|c| c.code)
    }

    /// Reported by a target's backend (M00xx), not by the compiler.
    pub fn is_backend(self) -> bool {
        self.id().starts_with('M')
    }

    /// Reported by phd-demo reading a demonstration file (D00xx), not by
    /// the compiler.
    pub fn is_demo_file(self) -> bool {
        self.id().starts_with('D')
    }

    /// Reported by the pipeline about a set of demonstrations (A00xx), a
    /// world file (W00xx) or a file it reads or writes (F00xx), not by the
    /// compiler.
    pub fn is_pipeline(self) -> bool {
        self.id().starts_with(['A', 'W', 'F', 'U', 'P'])
    }
}

/// The retired id `id`, if it is one.
pub fn retired(id: &str) -> Option<&'static Retired> {
    RETIRED.iter().find(|r| r.id.eq_ignore_ascii_case(id))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_in_enum_order() {
        for (i, c) in CODES.iter().enumerate() {
            assert_eq!(c.code as usize, i, "{} out of order", c.id);
        }
    }

    #[test]
    fn ids_are_unique_and_well_formed() {
        let mut ids: Vec<_> = CODES
            .iter()
            .map(|c| c.id)
            .chain(RETIRED.iter().map(|r| r.id))
            .collect();
        ids.sort();
        ids.dedup();
        assert_eq!(
            ids.len(),
            CODES.len() + RETIRED.len(),
            "an id is live and retired, or twice"
        );
        assert!(ids.iter().all(|id| id.len() == 5
            && id.starts_with(['E', 'M', 'D', 'A', 'W', 'F', 'U', 'P'])
            && id[1..].bytes().all(|b| b.is_ascii_digit())));
    }

    #[test]
    fn retired_ids_point_at_live_codes() {
        for r in RETIRED {
            assert!(Code::from_id(r.id).is_none(), "{} is retired", r.id);
            assert_eq!(retired(r.id).map(|r| r.now), Some(r.now));
        }
    }
}
