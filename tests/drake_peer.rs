//! The Drake peer (runtime/peers/drake_iiwa.py) against this project's
//! kinematics, over LCM between two processes.
//!
//! - The scene `phd scene` exports round-trips: its pieces are phd-sim's own
//!   geometry in the base frame, and the start configuration puts the tool
//!   at the task's start.
//! - A static press, iiwa and Panda: a controller process (this binary, run
//!   again) pushes the sphere tool down on the lid_on_box box with
//!   τ = J_vᵀ f; at rest, the wrench estimated from `joint_torque_external`
//!   through phd-kinematics' Jacobian, f = −(Jᵀ)⁺ τ_ext (the Panda's sign
//!   negated), agrees with Drake's ContactResults within 5 % or 0.3 N.
//! - Lock-step runs are deterministic: the same statuses, bit for bit, twice.
//!
//! Transport: udpm inside a network namespace the test creates and deletes
//! (memq:// does not cross processes; Drake's status must reach a Rust
//! process). Needs root, like runtime/tests/udpm_netns.rs. Skipped, saying
//! so, when the Drake venv (runtime/peers/setup_drake.sh) is absent.

#[path = "../runtime/tests/peer_support/netns.rs"]
mod netns;

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use phd::pipeline::drake_peer;
use phd::pipeline::scene::{export, SceneFile, SceneRequest};
use phd_kinematics::{Chain, IkOptions, IkOutcome, IkTarget, RobotModel};
use phd_runtime::arm::lcmt::{IiwaCommand, IiwaStatus, PandaCommand, PandaStatus};
use phd_runtime::bus::Bus;
use phd_runtime::messages::Message;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const URL: &str = "udpm://239.255.76.69:7669?ttl=0";
const CHILD_ENV: &str = "PHD_DRAKE_CONTROLLER_CHILD";
/// The push of the press, N, down (what the robot exerts on the box).
const PUSH_N: f64 = 8.0;
/// Joint damping of the press controller, N·m·s/rad. The command acts one
/// 1 ms step after the status it answers, so D·dt/I must stay well below 2
/// (the iiwa's last joint carries 0.001 kg·m²).
const DAMPING: [f64; 7] = [3.0, 3.0, 3.0, 3.0, 1.0, 0.5, 0.2];
const PRESS_STEPS: u64 = 1500;
const DETERMINISM_STEPS: u64 = 300;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The venv's python, or None (the tests then skip, saying why).
fn drake_python() -> Option<PathBuf> {
    let python = drake_peer::python();
    if python.is_none() {
        eprintln!("SKIPPED: {}", drake_peer::INSTALL_HINT);
    }
    python
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Arm {
    Iiwa,
    Panda,
}

impl Arm {
    fn name(self) -> &'static str {
        match self {
            Arm::Iiwa => "iiwa",
            Arm::Panda => "panda",
        }
    }
    fn peer(self) -> drake_peer::PeerArm {
        match self {
            Arm::Iiwa => drake_peer::PeerArm::Iiwa,
            Arm::Panda => drake_peer::PeerArm::Panda,
        }
    }
    fn urdf(self) -> PathBuf {
        self.peer().model()
    }
    fn parse(name: &str) -> Arm {
        if name == "panda" {
            Arm::Panda
        } else {
            Arm::Iiwa
        }
    }
    fn chain(self) -> Chain {
        let text = std::fs::read_to_string(self.urdf()).expect("generated model");
        RobotModel::from_urdf_str(&text, None, Some("tool")).expect("chain to the tool")
    }
    fn channels(self) -> (&'static str, &'static str) {
        match self {
            Arm::Iiwa => ("IIWA_STATUS", "IIWA_COMMAND"),
            Arm::Panda => ("PANDA_STATUS", "PANDA_COMMAND"),
        }
    }
    /// The sign that makes (Jᵀ)⁺ τ_ext the environment's force on the tool.
    fn external_sign(self) -> f64 {
        match self {
            Arm::Iiwa => 1.0,
            Arm::Panda => -1.0,
        }
    }
}

/// What the test's controller uses of a status (decoded by the runtime's
/// codecs, phd_runtime::arm::lcmt, which tests/drake_types.rs checks
/// against the wheel's Python types).
struct Status {
    utime: i64,
    q: Vec<f64>,
    v: Vec<f64>,
    tau_ext: Vec<f64>,
}

fn decode_status(arm: Arm, bytes: &[u8]) -> Option<Status> {
    Some(match arm {
        Arm::Iiwa => {
            let s = IiwaStatus::decode(bytes).ok()?;
            Status {
                utime: s.utime,
                q: s.joint_position_measured,
                v: s.joint_velocity_estimated,
                tau_ext: s.joint_torque_external,
            }
        }
        Arm::Panda => {
            let s = PandaStatus::decode(bytes).ok()?;
            Status {
                utime: s.utime,
                q: s.joint_position,
                v: s.joint_velocity,
                tau_ext: s.joint_torque_external,
            }
        }
    })
}

/// A torque command: torque-only for the iiwa, `CONTROL_MODE_TORQUE` for
/// the Panda.
fn encode_command(arm: Arm, utime: i64, tau: &[f64]) -> Vec<u8> {
    match arm {
        Arm::Iiwa => IiwaCommand::torque_only(utime, tau.to_vec()).encode(),
        Arm::Panda => PandaCommand::torque(utime, tau.to_vec()).encode(),
    }
}

/// The 6×n Jacobian at the tool point in SI units (linear rows in m).
fn jacobian_si(chain: &Chain, q: &[f64]) -> DMatrix<f64> {
    let (_, columns) = chain.jacobian(q);
    DMatrix::from_fn(6, q.len(), |r, c| {
        let scale = if r < 3 { 1e-3 } else { 1.0 };
        columns[c][r] * scale
    })
}

/// The press controller: τ = J_vᵀ f_push − D q̇ (gravity is the robot's).
fn press_torque(chain: &Chain, s: &Status) -> Vec<f64> {
    let j = jacobian_si(chain, &s.q);
    let push = DVector::from_vec(vec![0.0, 0.0, -PUSH_N, 0.0, 0.0, 0.0]);
    let tau = j.transpose() * push;
    tau.iter()
        .zip(&s.v)
        .zip(DAMPING)
        .map(|((t, v), d)| t - d * v)
        .collect()
}

/// The controller process: answers each new status with a command until
/// the status of step `steps`, and writes every status's bytes to `out`.
#[test]
fn drake_controller_child_process() -> Result<(), Box<dyn std::error::Error>> {
    let Ok(spec) = std::env::var(CHILD_ENV) else {
        return Ok(());
    };
    let mut parts = spec.split(';');
    let (arm, steps, out) = (
        Arm::parse(parts.next().unwrap_or("iiwa")),
        parts.next().unwrap_or("0").parse::<i64>()?,
        PathBuf::from(parts.next().unwrap_or("statuses.bin")),
    );
    let chain = arm.chain();
    let url = std::env::var("LCM_DEFAULT_URL")?;
    let mut bus = Bus::new(&url)?;
    let (status_channel, command_channel) = arm.channels();
    let _sub = bus.subscribe(status_channel)?;
    let mut recorded = Vec::new();
    let mut last = -1;
    let deadline = Instant::now() + Duration::from_secs(150);
    while Instant::now() < deadline {
        let Some(event) = bus.recv_timeout(Duration::from_millis(200))? else {
            continue;
        };
        let Some(status) = decode_status(arm, &event.data) else {
            return Err("a status that does not decode".into());
        };
        if status.utime <= last {
            continue; // the peer repeating itself until we listen
        }
        last = status.utime;
        recorded.extend((event.data.len() as u32).to_be_bytes());
        recorded.extend(&event.data);
        if status.utime >= steps * 1000 - 500 {
            std::fs::write(&out, &recorded)?;
            return Ok(());
        }
        let tau = press_torque(&chain, &status);
        bus.publish_bytes(command_channel, &encode_command(arm, status.utime, &tau))?;
    }
    Err("controller: the peer stopped before the last step".into())
}

/// Joint values with the tool `clearance_mm` above the centre of the top of
/// the scene's box, pointing down.
fn above_the_box(chain: &Chain, scene: &SceneFile, clearance_mm: f64) -> (Vec<f64>, Point3<f64>) {
    let piece = scene
        .scene
        .pieces
        .iter()
        .find(|p| p.name == "box")
        .expect("a box");
    let n = piece.vertices_mm.len() as f64;
    let mean = |k: usize| piece.vertices_mm.iter().map(|v| v[k]).sum::<f64>() / n;
    let top = piece
        .vertices_mm
        .iter()
        .map(|v| v[2])
        .fold(f64::MIN, f64::max);
    let target = Point3::new(
        mean(0),
        mean(1),
        top + scene.scene.sphere_radius_mm + clearance_mm,
    );
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let pose = Isometry3::from_parts(Translation3::from(target.coords), down);
    match chain.inverse_kinematics(&IkTarget::pose_mm(&pose), &IkOptions::default()) {
        IkOutcome::Reachable(s) => (s.joints, target),
        IkOutcome::Unreachable(why) => panic!("{target:?} not reachable: {why}"),
    }
}

/// lid_on_box placed for a 7-axis arm: the box 430-550 mm in front of the
/// base (the world's own placement is the RV-M1's, too close for the tool
/// to point down over it). The press tests were measured here, before the
/// world listed its `[placements]` for the arms.
const ARM_PLACEMENT: phd_demo::PlacementOverride = phd_demo::PlacementOverride {
    origin_mm: Some([550.0, 0.0, 0.0]),
    yaw_deg: Some(180.0),
};

fn lid_on_box_scene(arm: Arm, seed: u64) -> SceneFile {
    let urdf = arm.urdf();
    export(&SceneRequest {
        world: "lid_on_box",
        seed,
        placement: ARM_PLACEMENT,
        urdf: &urdf,
        base: None,
        tip: Some("tool"),
    })
    .expect("lid_on_box exports")
}

struct PeerRun {
    statuses: Vec<u8>,
    contact_log: Vec<serde_json::Value>,
    peer_report: drake_peer::PeerSummary,
}

/// The peer and the controller, two processes in one namespace.
fn run_press(python: &Path, arm: Arm, steps: u64) -> PeerRun {
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = lid_on_box_scene(arm, 3);
    let (q0, _) = above_the_box(&arm.chain(), &scene, 3.0);
    let scene_path = dir.path().join("scene.json");
    std::fs::write(&scene_path, serde_json::to_string(&scene).expect("json")).expect("write");
    let statuses = dir.path().join("statuses.bin");
    let log = dir.path().join("contact.jsonl");
    static RUNS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let tag = format!(
        "drake{}{}",
        arm.name(),
        RUNS.fetch_add(1, std::sync::atomic::Ordering::SeqCst)
    );
    let ns = netns::Netns::create(&tag, URL).expect("network namespace (needs root)");
    let exe = std::env::current_exe().expect("test binary");
    let controller = ns
        .command(170, &exe)
        .args(["--exact", "drake_controller_child_process", "--nocapture"])
        .env(
            CHILD_ENV,
            format!("{};{steps};{}", arm.name(), statuses.display()),
        )
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("controller");
    let peer = drake_peer::command(
        python,
        &drake_peer::PeerRun {
            scene: &scene_path,
            arm: arm.peer(),
            lock_step: true,
            max_steps: Some(steps),
            q0_rad: Some(&q0),
            contact_log: Some(&log),
        },
    );
    let peer = ns
        .command(170, Path::new(peer.get_program()))
        .args(peer.get_args())
        .output()
        .expect("peer");
    let mut controller = controller;
    if !peer.status.success() {
        let _ = controller.kill();
    }
    let controller = controller.wait_with_output().expect("controller output");
    assert!(
        peer.status.success(),
        "peer failed ({}): {}",
        peer.status,
        String::from_utf8_lossy(&peer.stderr)
    );
    assert!(
        controller.status.success(),
        "controller failed ({}): {}{}",
        controller.status,
        String::from_utf8_lossy(&controller.stdout),
        String::from_utf8_lossy(&controller.stderr)
    );
    let contact_log = std::fs::read_to_string(&log)
        .expect("contact log")
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect();
    PeerRun {
        statuses: std::fs::read(&statuses).expect("statuses"),
        contact_log,
        peer_report: serde_json::from_slice(&peer.stdout).expect("peer summary"),
    }
}

/// The statuses a run recorded, decoded.
fn split_statuses(arm: Arm, bytes: &[u8]) -> Vec<Status> {
    let mut out = Vec::new();
    let mut at = 0;
    while at + 4 <= bytes.len() {
        let n = u32::from_be_bytes(bytes[at..at + 4].try_into().expect("4 bytes")) as usize;
        out.push(decode_status(arm, &bytes[at + 4..at + 4 + n]).expect("a status"));
        at += 4 + n;
    }
    out
}

fn vec3(v: &serde_json::Value) -> Vector3<f64> {
    let a = v.as_array().expect("an array");
    Vector3::new(
        a[0].as_f64().expect("number"),
        a[1].as_f64().expect("number"),
        a[2].as_f64().expect("number"),
    )
}

fn press_agrees_with_contact_results(arm: Arm) {
    if std::env::var(CHILD_ENV).is_ok() {
        return;
    }
    let Some(python) = drake_python() else { return };
    let run = run_press(&python, arm, PRESS_STEPS);
    let statuses = split_statuses(arm, &run.statuses);
    let last = statuses.last().expect("statuses");
    assert_eq!(last.utime, PRESS_STEPS as i64 * 1000);
    assert!(
        last.v.iter().all(|v| v.abs() < 1e-3),
        "not at rest: q̇ = {:?}",
        last.v
    );
    // f = −(Jᵀ)⁺ τ_ext: the robot's force on the box (eq. of the statics
    // τ_ext = Jᵀ w_env), the Panda's τ_ext negated first.
    let j = jacobian_si(&arm.chain(), &last.q);
    let tau = DVector::from_vec(last.tau_ext.clone()) * arm.external_sign();
    let jt_pinv = (&j * j.transpose()).try_inverse().expect("J full rank") * &j;
    let w_env = jt_pinv * tau;
    let estimated = -Vector3::new(w_env[0], w_env[1], w_env[2]);
    let line = run.contact_log.last().expect("log");
    assert_eq!(line["time_s"].as_f64(), Some(PRESS_STEPS as f64 / 1000.0));
    let drake = -vec3(&line["tool_force_n"]); // the tool's force on the box
    let error = (estimated - drake).norm();
    eprintln!(
        "{}: estimated {estimated:?} N, Drake's contact {drake:?} N, error {error:.4} N ({:.3} %); peer {:?}",
        arm.name(),
        100.0 * error / drake.norm(),
        run.peer_report
    );
    assert!(
        (drake.z + PUSH_N).abs() < 0.5,
        "the press should hold about {PUSH_N} N: {drake:?}"
    );
    assert!(
        error <= 0.3_f64.max(0.05 * drake.norm()),
        "estimate {estimated:?} vs ContactResults {drake:?}"
    );
}

#[test]
fn iiwa_press_wrench_from_external_torque_agrees_with_contact_results() {
    press_agrees_with_contact_results(Arm::Iiwa);
}

#[test]
fn panda_press_wrench_from_external_torque_agrees_with_contact_results() {
    press_agrees_with_contact_results(Arm::Panda);
}

#[test]
fn lock_step_runs_are_bit_identical() {
    if std::env::var(CHILD_ENV).is_ok() {
        return;
    }
    let Some(python) = drake_python() else { return };
    for arm in [Arm::Iiwa, Arm::Panda] {
        let a = run_press(&python, arm, DETERMINISM_STEPS);
        let b = run_press(&python, arm, DETERMINISM_STEPS);
        assert_eq!(
            split_statuses(arm, &a.statuses).len(),
            DETERMINISM_STEPS as usize + 1
        );
        assert!(
            a.statuses == b.statuses,
            "{arm:?}: statuses differ between two runs"
        );
        assert_eq!(a.contact_log, b.contact_log, "{arm:?}");
        let touched = a
            .contact_log
            .iter()
            .any(|l| vec3(&l["tool_force_n"]).norm() > 1.0);
        assert!(touched, "{arm:?}: the run should reach the box");
    }
}

/// Distances from phd-sim's own pieces and from the exported ones agree at
/// points around the work cell: the export is the same geometry, moved into
/// the base frame by the placement.
#[test]
fn exported_scene_round_trips_against_phd_sim_geometry() {
    use phd_eval::cell::Cell;
    use phd_sim::Vec3;
    use rand::{Rng, SeedableRng};
    if std::env::var(CHILD_ENV).is_ok() {
        return;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for (name, _) in phd_sim::worlds::BUILTIN {
        let world = phd_sim::worlds::builtin(name).expect("built-in world");
        let cell = Cell::of(world.clone());
        for seed in 0..4 {
            let m = cell.misalignment(seed);
            let sim_robot = phd_eval::sim_robot::SimRobot::new(
                &world,
                phd_eval::sim_robot::SimRobotConfig {
                    seed,
                    ..Default::default()
                },
            );
            assert_eq!(
                m,
                sim_robot.misalignment(),
                "{name} seed {seed}: not phd sim's draw"
            );
            let placement = world.spec.placement;
            let exported = phd_sim::export::scene(&world, &m, &placement);
            let text = serde_json::to_string(&exported).expect("json");
            let back: phd_sim::export::SceneExport = serde_json::from_str(&text).expect("parse");
            assert_eq!(back, exported);
            let truth = world.placed_pieces(&world.workpiece_pose(&m));
            assert_eq!(back.pieces.len(), truth.len());
            for (piece, own) in back.pieces.iter().zip(&truth) {
                let shape = piece.polyhedron().expect("a solid");
                for face in &piece.faces {
                    assert!(
                        face.len() >= 3,
                        "{name}/{}: a face of {} vertices",
                        piece.name,
                        face.len()
                    );
                }
                for _ in 0..100 {
                    let q_base: [f64; 3] = std::array::from_fn(|k| {
                        placement.origin_mm[k] + rng.random_range(-300.0..300.0)
                    });
                    let q_world = Vec3::from(placement.to_world(q_base));
                    let d_export = shape.closest(&Vec3::from(q_base)).distance;
                    let d_own = own.closest(&q_world).distance;
                    assert!(
                        (d_export - d_own).abs() < 1e-6,
                        "{name}/{} seed {seed}: {d_export} vs {d_own} mm at {q_base:?}",
                        piece.name
                    );
                }
            }
        }
    }
}

/// The start configuration `phd scene` writes puts the tool at the task's
/// start, pointing down, for both generated arms.
#[test]
fn scene_start_configuration_reaches_the_task_start() {
    if std::env::var(CHILD_ENV).is_ok() {
        return;
    }
    for arm in [Arm::Iiwa, Arm::Panda] {
        let scene = lid_on_box_scene(arm, 1);
        let q = &scene.robot.start_joint_positions_rad;
        let pose = arm.chain().tool_pose_mm(q);
        let start = Vector3::from(scene.scene.start_mm);
        assert!(
            (pose.translation.vector - start).norm() < 0.01,
            "{arm:?}: {pose:?}"
        );
        let z = pose.rotation * Vector3::z();
        assert!((z + Vector3::z()).norm() < 1e-3, "{arm:?}: tool z {z:?}");
        assert_eq!(scene.robot.tip_link, "tool");
    }
}

/// The hulls Drake builds from the exported pieces (`--dump-hulls`) are
/// phd-sim's pieces: every Drake vertex on phd-sim's boundary and every
/// phd-sim face vertex on the boundary of Drake's hull.
#[test]
fn drake_builds_the_exported_pieces() {
    use phd_sim::{ConvexPolyhedron, Vec3};
    if std::env::var(CHILD_ENV).is_ok() {
        return;
    }
    let Some(python) = drake_python() else { return };
    let dir = tempfile::tempdir().expect("tempdir");
    for (world, _) in phd_sim::worlds::BUILTIN {
        let w = phd_sim::worlds::builtin(world).expect("built-in world");
        let m = phd_eval::cell::Cell::of(w.clone()).misalignment(5);
        let placement = phd_demo::Placement {
            origin_mm: [450.0, -50.0, 0.0],
            yaw_deg: 30.0,
        };
        let exported = phd_sim::export::scene(&w, &m, &placement);
        let path = dir.path().join(format!("{world}.json"));
        std::fs::write(&path, serde_json::to_string(&exported).expect("json")).expect("write");
        let out = Command::new("timeout")
            .arg("120")
            .arg(&python)
            .arg(root().join("runtime/peers/drake_iiwa.py"))
            .args(["--scene", &path.display().to_string(), "--dump-hulls"])
            .env("LCM_DEFAULT_URL", "memq://")
            .output()
            .expect("peer");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let hulls: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        let hulls = hulls["pieces"].as_array().expect("pieces");
        assert_eq!(hulls.len(), exported.pieces.len(), "{world}");
        for (piece, hull) in exported.pieces.iter().zip(hulls) {
            assert!(hull["name"].as_str().unwrap_or("").ends_with(&piece.name));
            let drake: Vec<Vec3> = hull["vertices_mm"]
                .as_array()
                .expect("vertices")
                .iter()
                .map(vec3)
                .collect();
            let drake_hull = ConvexPolyhedron::hull(&drake).expect("Drake's hull is a solid");
            let own = piece.polyhedron().expect("a solid");
            for v in &drake {
                let d = own.closest(v).distance.abs();
                assert!(
                    d < 1e-6,
                    "{world}/{}: Drake vertex {v:?} {d} mm off",
                    piece.name
                );
            }
            for face in &own.faces {
                for v in &face.vertices {
                    let d = drake_hull.closest(v).distance.abs();
                    assert!(
                        d < 1e-6,
                        "{world}/{}: vertex {v:?} {d} mm off Drake's hull",
                        piece.name
                    );
                }
            }
        }
    }
}
