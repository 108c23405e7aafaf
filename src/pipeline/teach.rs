//! The simulated teacher on a Drake arm (`phd demonstrate --engine drake`):
//! phd-sim's human model, unchanged, guides a gravity-compensated iiwa at
//! zero stiffness in Drake (runtime/peers/drake_teacher.py) instead of
//! phd-sim's quasi-static sphere. Per human sample the hand (a spring and
//! damper from its reference to the tool point) goes to the peer as a
//! `phd.hand_t`, and what the hand feels comes back as a
//! `phd.teacher_status_t`: the tool point and each piece's force on it, so
//! the contact forces, the friction and the arm's dynamics are Drake's.
//! Lock-step: the peer moves only on a hand message, so a set is the same
//! on every run. Meanwhile the peer streams IIWA_STATUS and the gripper's
//! status, which `phd record --lcm` turns into demonstrations.

use anyhow::{bail, Context, Result};
use nalgebra::Matrix3;
use phd_demo::{Misalignment, Placement};
use phd_runtime::bus::Bus;
use phd_runtime::messages::{channels, Hand, Message, TeacherStatus};
use phd_sim::contact::{Contact, Contacts, Scene, StepResult};
use phd_sim::{HandPhysics, Vec3, World};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::scene::{scene_at, ArmModel};

/// The hand's damping, N s/mm: with the nominal 1 N/mm and the few kg the
/// iiwa's tool point moves like, a damping ratio near 0.7 (a human arm's
/// viscosity at the hand is of this order, and the spring alone would ring
/// on the arm's inertia).
pub const HAND_DAMPING_N_S_PER_MM: f64 = 0.08;
/// How long the peer may take to answer a step, and to build a scene.
const STEP_TIMEOUT: Duration = Duration::from_secs(20);
const BEGIN_TIMEOUT: Duration = Duration::from_secs(120);
/// Where the human puts the part down to begin, within ± this of the
/// task's start per axis, mm: no two demonstrations begin at the same
/// point (phd-sim's start is exact, its sensor noise tells them apart;
/// the arm's encoders hardly do).
pub const START_SPREAD_MM: f64 = 2.0;
/// A lost message is sent again after this long (lock-step over udpm).
const RESEND: Duration = Duration::from_millis(500);

/// The 1 ms step at which human sample `k` of a `rate_hz` demonstration
/// ends, counted from the demonstration's beginning: sample k is the state
/// after it (phd-sim's sample k is the state at k / rate).
pub fn sample_end_ms(k: usize, rate_hz: f64) -> i64 {
    ((k + 1) as f64 * 1000.0 / rate_hz).round() as i64
}

/// When each taught demonstration began on the arm's clock: what ties the
/// human's ground truth to a recording (`phd record` writes each
/// demonstration's `start_utime`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TeachLog {
    pub arm: String,
    pub world: String,
    pub seed: u64,
    pub demos: Vec<TaughtDemo>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaughtDemo {
    pub name: String,
    /// The arm's clock when the demonstration's scene was built, µs;
    /// human sample k is at `begin_utime + 1000 * sample_end_ms(k, rate)`.
    pub begin_utime: i64,
    pub sample_rate_hz: f64,
    /// The scene file the peer was given.
    pub scene: PathBuf,
}

impl TaughtDemo {
    /// Human sample `k` on the arm's clock, µs.
    pub fn sample_utime(&self, k: usize) -> i64 {
        self.begin_utime + 1000 * sample_end_ms(k, self.sample_rate_hz)
    }
}

/// The Drake arm behind phd-sim's hand.
pub struct DrakeHand<'a> {
    bus: Bus,
    robot: ArmModel<'a>,
    placement: Placement,
    scene_dir: PathBuf,
    /// The set's seed (the start offsets' stream).
    pub seed: u64,
    sequence: i64,
    demonstration: i32,
    scene_file: String,
    sample: usize,
    rate_hz: f64,
    was_closed: bool,
    let_go: bool,
    /// The first failure (the peer silent, say); later steps do nothing.
    pub failure: Option<String>,
    pub taught: Vec<TaughtDemo>,
}

impl<'a> DrakeHand<'a> {
    /// A hand on the peer reachable at `url`; scenes are written to
    /// `scene_dir`, in the base frame of `robot` placed by `placement`.
    pub fn new(
        url: &str,
        robot: ArmModel<'a>,
        placement: Placement,
        scene_dir: &Path,
    ) -> Result<DrakeHand<'a>> {
        let mut bus = Bus::new(url)?;
        bus.subscribe(channels::TEACHER_STATUS)?;
        std::fs::create_dir_all(scene_dir)
            .with_context(|| format!("cannot create {}", scene_dir.display()))?;
        Ok(DrakeHand {
            bus,
            robot,
            placement,
            scene_dir: scene_dir.to_path_buf(),
            seed: 0,
            sequence: 0,
            demonstration: -1,
            scene_file: String::new(),
            sample: 0,
            rate_hz: 0.0,
            was_closed: false,
            let_go: false,
            failure: None,
            taught: Vec::new(),
        })
    }

    /// Sends `hand` until its answer comes (or `timeout` passes).
    fn exchange(&mut self, mut hand: Hand, timeout: Duration) -> Result<TeacherStatus> {
        self.sequence += 1;
        hand.sequence = self.sequence;
        let started = Instant::now();
        loop {
            self.bus.publish(channels::HAND, &hand)?;
            let sent = Instant::now();
            while sent.elapsed() < RESEND {
                let Some(event) = self.bus.recv_timeout(RESEND)? else {
                    break;
                };
                let status = TeacherStatus::decode(&event.data)?;
                if status.sequence == hand.sequence {
                    return Ok(status);
                }
            }
            if started.elapsed() > timeout {
                bail!(
                    "the Drake teacher did not answer hand message {} within {timeout:?}",
                    hand.sequence
                );
            }
        }
    }

    /// Ends the peer's session.
    pub fn finish(&mut self) -> Result<()> {
        let hand = Hand {
            sequence: self.sequence + 1,
            steps: -1,
            demonstration: self.demonstration,
            ..Hand::default()
        };
        Ok(self.bus.publish(channels::HAND, &hand)?)
    }

    fn hand(&self, steps: i32, from: Vec3, to: Vec3, k: f64, grip: bool) -> Hand {
        let p = &self.placement;
        Hand {
            sequence: 0,
            demonstration: self.demonstration,
            scene: self.scene_file.clone(),
            steps,
            from_mm: p.to_base(from.into()),
            to_mm: p.to_base(to.into()),
            stiffness_n_per_mm: k,
            damping_n_s_per_mm: HAND_DAMPING_N_S_PER_MM,
            grip_closed: grip,
            holding: !self.let_go,
        }
    }

    fn try_begin(&mut self, world: &World, misalignment: &Misalignment, seed: u64) -> Result<Vec3> {
        self.demonstration += 1;
        // A stream of its own: the human's draws stay phd-sim's.
        let mut chance =
            phd_sim::human::Chance::new(seed ^ 0x7EAC_4E25, self.demonstration as usize);
        let offset = Vec3::from_fn(|_, _| chance.symmetric(START_SPREAD_MM));
        let start = Vec3::from(world.spec.task.start) + offset;
        let mut shifted = world.clone();
        shifted.spec.task.start = start.into();
        let file = scene_at(&shifted, misalignment, &self.placement, &self.robot)?;
        let path = self
            .scene_dir
            .join(format!("demo_{:02}.scene.json", self.demonstration));
        super::files::write_atomically(&path, &serde_json::to_string(&file)?)
            .with_context(|| format!("cannot write {}", path.display()))?;
        self.scene_file = path.display().to_string();
        let hand = self.hand(0, start, start, 0.0, false);
        let status = self.exchange(hand, BEGIN_TIMEOUT)?;
        let at = Vec3::from(self.placement.to_world(status.tool_mm));
        if (at - start).norm() > 1.0 {
            bail!("the Drake arm's tool starts at {at:?} mm, not at the task's start {start:?}");
        }
        self.sample = 0;
        self.rate_hz = world.spec.sample_rate_hz;
        self.was_closed = false;
        self.let_go = false;
        self.taught.push(TaughtDemo {
            name: format!("demo_{:02}", self.demonstration),
            begin_utime: status.utime,
            sample_rate_hz: self.rate_hz,
            scene: path,
        });
        Ok(at)
    }

    fn try_step(
        &mut self,
        scene: &Scene,
        from: Vec3,
        to: Vec3,
        stiffness: &Matrix3<f64>,
        grip: bool,
    ) -> Result<StepResult> {
        self.let_go |= self.was_closed && !grip;
        self.was_closed |= grip;
        let k = self.sample;
        let steps = sample_end_ms(k, self.rate_hz)
            - if k == 0 {
                0
            } else {
                sample_end_ms(k - 1, self.rate_hz)
            };
        self.sample += 1;
        let hand = self.hand(steps as i32, from, to, stiffness[(0, 0)], grip);
        let status = self.exchange(hand, STEP_TIMEOUT)?;
        if status.piece_force_n.len() != scene.pieces.len() {
            bail!(
                "the Drake teacher reports {} pieces, the world has {}",
                status.piece_force_n.len(),
                scene.pieces.len()
            );
        }
        Ok(self.felt(scene, &status))
    }

    /// What the hand feels: the tool point and, per piece that pushes on
    /// it, the contact normal (from the piece's closest point: phd-sim's
    /// geometry of the same convex piece) and the normal force.
    fn felt(&self, scene: &Scene, status: &TeacherStatus) -> StepResult {
        let p = &self.placement;
        let x = Vec3::from(p.to_world(status.tool_mm));
        let mut total = Vec3::zeros();
        let mut normal_part = Vec3::zeros();
        let mut contacts: Vec<Contact> = Vec::new();
        for (piece, f) in status.piece_force_n.iter().enumerate() {
            let f = Vec3::from(p.rotate_to_world(*f));
            total += f;
            let normal = scene.pieces[piece].closest(&x).normal;
            let normal_force_n = f.dot(&normal);
            if normal_force_n > 0.0 {
                normal_part += normal * normal_force_n;
                contacts.push(Contact {
                    piece,
                    normal,
                    normal_force_n,
                });
            }
        }
        contacts.sort_by(|a, b| b.normal_force_n.total_cmp(&a.normal_force_n));
        StepResult {
            position_mm: x,
            environment_force_n: total,
            friction_force_n: total - normal_part,
            contacts: contacts.into_iter().collect::<Contacts>(),
        }
    }
}

impl HandPhysics for DrakeHand<'_> {
    fn begin(
        &mut self,
        world: &World,
        misalignment: &Misalignment,
    ) -> Result<Option<Vec3>, String> {
        if let Some(f) = &self.failure {
            return Err(f.clone());
        }
        self.try_begin(world, misalignment, self.seed)
            .map(Some)
            .map_err(|e| {
                let why = format!("{e:#}");
                self.failure = Some(why.clone());
                why
            })
    }

    fn step(
        &mut self,
        scene: &Scene,
        x: Vec3,
        from: Vec3,
        to: Vec3,
        stiffness: &Matrix3<f64>,
        grip: bool,
    ) -> StepResult {
        let stuck = StepResult {
            position_mm: x,
            environment_force_n: Vec3::zeros(),
            friction_force_n: Vec3::zeros(),
            contacts: Contacts::default(),
        };
        if self.failure.is_some() {
            return stuck;
        }
        match self.try_step(scene, from, to, stiffness, grip) {
            Ok(r) => r,
            Err(e) => {
                self.failure = Some(format!("{e:#}"));
                stuck
            }
        }
    }
}

/// The teacher peer as a process on `url` (its stdout, the summary, piped).
pub fn spawn_peer(url: &str) -> Result<Child> {
    let python = super::drake_peer::require_python(super::drake_peer::INSTALL_HINT)?;
    Command::new(python)
        .arg(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("runtime/peers/drake_teacher.py"))
        .args(["--lcm", url])
        .env("LCM_DEFAULT_URL", url)
        .stdout(Stdio::piped())
        .spawn()
        .context("starting runtime/peers/drake_teacher.py")
}

/// What to teach, and on which peer.
#[derive(Debug, Clone)]
pub struct TeachRequest<'a> {
    pub world: &'a World,
    /// The world's TOML, copied as `world.toml`.
    pub text: &'a str,
    pub count: usize,
    pub seed: u64,
    pub out: &'a Path,
    pub url: &'a str,
    pub urdf: &'a Path,
    /// Over the world's placement for the URDF's robot.
    pub placement: phd_demo::PlacementOverride,
    /// Start the peer (else one is already listening on `url`).
    pub spawn: bool,
}

/// What a taught set wrote.
#[derive(Debug)]
pub struct Taught {
    pub written: super::demonstrate::Written,
    pub log: TeachLog,
    /// The peer's summary line, when this process started it.
    pub peer_summary: Option<String>,
}

/// Teaches `count` demonstrations on the Drake arm and writes, into `out`,
/// what the human knows of them: its own sensor's view (CSV) and the
/// ground truth (`.truth.json`), as `phd demonstrate` does, the world, the
/// scenes, and `teach.json` ([`TeachLog`]: when each began on the arm's
/// clock). The arm's own stream is for `phd record`.
pub fn teach(request: &TeachRequest) -> Result<Taught> {
    let model = super::coded::read_robot_model(request.urdf)?;
    let world = request.world;
    let placement = request
        .placement
        .over(world.spec.placement_for(Some(model.name())));
    let robot = ArmModel {
        urdf: request.urdf,
        model: &model,
        base: None,
        tip: None,
    };
    let mut peer = request.spawn.then(|| spawn_peer(request.url)).transpose()?;
    let mut hand = DrakeHand::new(request.url, robot, placement, &request.out.join("scenes"))?;
    hand.seed = request.seed;
    let sims: Vec<phd_sim::Simulated> = (0..request.count)
        .map(|i| phd_sim::simulate_with(world, request.seed, i, &mut hand))
        .collect();
    hand.finish()?;
    let peer_summary = match peer.take() {
        Some(child) => Some(peer_output(child)?),
        None => None,
    };
    if let Some(f) = &hand.failure {
        return Err(super::drake_peer::failed(format!(
            "teaching on the Drake arm failed: {f}"
        )));
    }
    let written = super::demonstrate::write_simulated(&sims, request.text, request.out)?;
    let log = TeachLog {
        arm: "drake-iiwa".into(),
        world: world.spec.name.clone(),
        seed: request.seed,
        demos: hand.taught,
    };
    let path = request.out.join("teach.json");
    super::files::write_atomically(&path, &serde_json::to_string_pretty(&log)?)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(Taught {
        written,
        log,
        peer_summary,
    })
}

fn peer_output(child: Child) -> Result<String> {
    let out = child.wait_with_output().context("the Drake teacher")?;
    let text = String::from_utf8_lossy(&out.stdout).trim().to_string();
    if !out.status.success() {
        return Err(super::drake_peer::failed(format!(
            "the Drake teacher failed ({}): {text}",
            out.status
        )));
    }
    Ok(text)
}
