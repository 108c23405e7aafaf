#!/usr/bin/env python3
"""The Drake peer: a KUKA iiwa (or a Franka Panda) simulated by Drake behind
the arm's own LCM interface, in a scene exported by `phd scene`.

    drake_iiwa.py --scene scene.json [--arm iiwa|panda] [--lock-step | --pipe]
                  [--contact-log log.jsonl] [--max-steps N]

The plant is a MultibodyPlant (time_step 0.001 s, hydroelastic_with_fallback)
with the generated arm model (runtime/peers/models/, the sphere tool welded
to the flange, its radius the scene's) welded at the world origin, which is
the robot base frame the scene is written in, and the workpiece's convex
pieces welded to the world.

The iiwa is wired as Drake's BuildIiwaControl wires its simulated driver
(manipulation/kuka_iiwa/build_iiwa_control.cc), in torque-only mode:
SimIiwaDriver adds gravity compensation (the robot side compensates, as
KUKA's FRI does) to the commanded torque and saturates at the effort limits;
IIWA_STATUS carries joint_torque_external = the plant's generalized contact
forces on the arm, low-pass filtered (tau 0.01 s), and, like Drake's,
joint_torque_commanded/measured negated. IIWA_COMMAND carries torques only.

The Panda has no simulated driver in Drake, so it is built the same way
from Drake's Panda building blocks (PandaCommandReceiver in torque mode,
PandaStatusSender) with gravity compensation added on the robot side (libfranka
expects torques without gravity) and joint_torque_external of the opposite
sign to the iiwa's (drake-franka-driver forwards libfranka's estimate, whose
sign is the reverse of the generalized contact force). PANDA_STATUS /
PANDA_COMMAND; in real time a command whose utime is more than 0.1 s from
the wall clock is dropped, as drake-franka-driver rejects it (lock-step
runs on simulated time and does not check).

Lock-step (tests): status at t = 0, then for each command received exactly
one 1 ms step and one status; deterministic. Real time (demos): one step and
one status per wall-clock millisecond, the latest command applied. The run
ends after --max-steps, or --idle-s without a command. --pipe: lock-step
over this process's stdin/stdout instead of LCM (frames: u32 BE channel
length, channel, u32 BE data length, data, each an LCM message of the arm's
own types; the end of stdin ends the run and the summary is the last frame,
channel PEER_SUMMARY), for a controller that starts the peer itself
(`phd sim --engine drake`): no network, nobody else's messages.

Commands reach the arm's command receiver through the diagram's input port
(CommandPort: Drake's C++ serializer decodes the bytes, as its
LcmSubscriberSystem would), not through a subscriber: the subscriber's
unrestricted update each step invalidated the whole diagram's caches and
cost a third of a free-motion step.

--contact-log writes one JSON line per step: time, joint positions, the
sphere centre, the force and moment (about the centre) the environment
exerts on the tool from Drake's ContactResults, and the constraint force
(that force less its component along the motion, eq. 3.5-3.6), base frame.
The summary on stdout (JSON) has the final sphere centre, its distance from
the scene's goal, and the peak contact and constraint forces: what a trial
is judged by.
"""

import os

# One BLAS thread: numpy's pool only spins on a loaded machine (the peer's
# vectors are 3- and 7-long).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import gc
import json
import math
import pathlib
import re
import struct
import sys
import tempfile
import time

import numpy as np
from pydrake.common.value import AbstractValue  # noqa: F401  (keeps Value bindings loaded)
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddContactMaterial,
    AddRigidHydroelasticProperties,
    CollisionFilterDeclaration,
    Convex,
    GeometrySet,
    ProximityProperties,
    Role,
    RoleAssign,
)
from pydrake.lcm import DrakeLcm
from pydrake.manipulation import (
    IiwaCommandReceiver,
    IiwaControlMode,
    IiwaDriver,
    IiwaStatusSender,
    PandaCommandReceiver,
    PandaControlMode,
    PandaStatusSender,
    SimIiwaDriver,
)
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder, TriggerType
from pydrake.systems.lcm import LcmPublisherSystem, LcmSubscriberSystem, _Serializer_
from pydrake.systems.primitives import (
    Adder,
    Demultiplexer,
    FirstOrderLowPassFilter,
    Gain,
    Saturation,
)

from drake import lcmt_iiwa_command, lcmt_iiwa_status, lcmt_panda_command, lcmt_panda_status

MODELS = pathlib.Path(__file__).resolve().parent / "models"
TIME_STEP_S = 0.001
EXT_TORQUE_FILTER_S = 0.01  # IiwaDriver's default ext_joint_filter_tau
# A stiff rubber-like skin on the sphere against rigid pieces.
SPHERE_MODULUS_PA = 5e6
DISSIPATION_S_PER_M = 5.0

ARMS = {
    "iiwa": {"model": "kuka_iiwa_primitive.urdf", "base": "lbr_iiwa_link_0",
             "status": ("IIWA_STATUS", lcmt_iiwa_status),
             "command": ("IIWA_COMMAND", lcmt_iiwa_command)},
    "panda": {"model": "franka_panda_primitive.urdf", "base": "panda_link0",
              "status": ("PANDA_STATUS", lcmt_panda_status),
              "command": ("PANDA_COMMAND", lcmt_panda_command)},
}


def model_text(arm, sphere_radius_m):
    """The arm's URDF with the tool sphere at the scene's radius."""
    text = (MODELS / ARMS[arm]["model"]).read_text()
    pattern = r'(<collision name="tool_sphere">.*?<sphere radius=")[^"]*(")'
    text, n = re.subn(pattern, rf"\g<1>{sphere_radius_m:.9g}\g<2>", text, flags=re.S)
    if n != 1:
        sys.exit(f"drake peer: {ARMS[arm]['model']} has no tool_sphere collision")
    return text


def add_arm(plant, arm, text):
    instance = Parser(plant).AddModelsFromString(text, "urdf")[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(ARMS[arm]["base"], instance))
    return instance


def write_obj(path, piece):
    lines = [f"v {x / 1000:.12g} {y / 1000:.12g} {z / 1000:.12g}" for x, y, z in piece["vertices_mm"]]
    lines += ["f " + " ".join(str(i + 1) for i in face) for face in piece["faces"]]
    path.write_text("\n".join(lines) + "\n")


def add_pieces(plant, scene, tmp):
    friction = CoulombFriction(scene["friction"], scene["friction"])
    for k, piece in enumerate(scene["pieces"]):
        obj = pathlib.Path(tmp) / f"piece_{k}.obj"
        write_obj(obj, piece)
        shape = Convex(str(obj))
        props = ProximityProperties()
        AddRigidHydroelasticProperties(props)
        AddContactMaterial(dissipation=DISSIPATION_S_PER_M, friction=friction, properties=props)
        name = f"piece_{k}_{piece['name']}"
        plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), shape, name, props)
        plant.RegisterVisualGeometry(plant.world_body(), RigidTransform(), shape, name,
                                     np.array([0.6, 0.5, 0.4, 1.0]))


def tool_contact_properties(plant, scene_graph, instance, scene):
    """The sphere: compliant hydroelastic with the world's friction; no
    collisions within the arm (its capsules overlap at the joints)."""
    tool = plant.GetBodyByName("tool", instance)
    props = ProximityProperties()
    radius_m = scene["sphere_radius_mm"] / 1000
    # Resolution hint = the radius: r/4 was 3x slower for forces within 4 %.
    AddCompliantHydroelasticProperties(radius_m, SPHERE_MODULUS_PA, props)
    AddContactMaterial(dissipation=DISSIPATION_S_PER_M,
                       friction=CoulombFriction(scene["friction"], scene["friction"]),
                       properties=props)
    for gid in plant.GetCollisionGeometriesForBody(tool):
        scene_graph.AssignRole(plant.get_source_id(), gid, props, RoleAssign.kReplace)
    bodies = [plant.get_body(i) for i in plant.GetBodyIndices(instance)]
    arm_geometries = plant.CollectRegisteredGeometries(bodies)
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeWithin(arm_geometries))
    return tool


def controller_plant(arm, text):
    plant = MultibodyPlant(0.0)
    add_arm(plant, arm, text)
    plant.Finalize()
    return plant


COMMAND_PORT = "command_message"


def command_input(builder, channel, lcm_type, lcm_in, receiver):
    """The command receiver's message input: from an LCM subscriber on
    `lcm_in`, or, with `lcm_in` None, the diagram's input port
    COMMAND_PORT, which the caller sets per command (`CommandPort`): no
    subscriber's update event per step, whose invalidation of the whole
    state made a step cost twice as much."""
    if lcm_in is None:
        builder.ExportInput(receiver.get_message_input_port(), COMMAND_PORT)
        return None
    sub = builder.AddSystem(LcmSubscriberSystem.Make(channel, lcm_type, lcm_in, use_cpp_serializer=True))
    builder.Connect(sub.get_output_port(), receiver.get_message_input_port())
    return sub


class CommandPort:
    """The diagram's COMMAND_PORT fixed to a message that each command's
    bytes overwrite (decoded by Drake's C++ serializer, as the subscriber
    decodes them)."""

    def __init__(self, diagram, context, lcm_type):
        self.serializer = _Serializer_[lcm_type]()
        port = diagram.GetInputPort(COMMAND_PORT)
        self.fixed = port.FixValue(context, self.serializer.CreateDefaultValue())

    def set(self, data):
        self.serializer.Deserialize(data, self.fixed.GetMutableData())


def wire_iiwa(builder, plant, instance, ctrl, lcm_in, lcm):
    """Drake's BuildIiwaControl, torque-only, with forced publishing."""
    driver = builder.AddSystem(SimIiwaDriver(
        IiwaDriver(control_mode="torque_only", ext_joint_filter_tau=EXT_TORQUE_FILTER_S), ctrl))
    builder.Connect(plant.get_state_output_port(instance), driver.GetInputPort("state"))
    builder.Connect(plant.get_generalized_contact_forces_output_port(instance),
                    driver.GetInputPort("generalized_contact_forces"))
    builder.Connect(driver.GetOutputPort("actuation"), plant.get_actuation_input_port(instance))
    receiver = builder.AddSystem(IiwaCommandReceiver(7, IiwaControlMode.kTorqueOnly))
    sub = command_input(builder, "IIWA_COMMAND", lcmt_iiwa_command, lcm_in, receiver)
    demux = builder.AddSystem(Demultiplexer(14, 7))
    builder.Connect(plant.get_state_output_port(instance), demux.get_input_port())
    builder.Connect(demux.get_output_port(0), receiver.get_position_measured_input_port())
    builder.Connect(receiver.get_commanded_torque_output_port(), driver.GetInputPort("torque"))
    sender = builder.AddSystem(IiwaStatusSender(7))
    builder.Connect(driver.GetOutputPort("position_commanded"),
                    sender.get_position_commanded_input_port())
    builder.Connect(driver.GetOutputPort("position_measured"),
                    sender.get_position_measured_input_port())
    builder.Connect(driver.GetOutputPort("velocity_estimated"),
                    sender.get_velocity_estimated_input_port())
    for out, port in (("torque_commanded", sender.get_torque_commanded_input_port()),
                      ("torque_measured", sender.get_torque_measured_input_port())):
        negate = builder.AddSystem(Gain(-1.0, 7))  # negated, as Drake's own wiring
        builder.Connect(driver.GetOutputPort(out), negate.get_input_port())
        builder.Connect(negate.get_output_port(), port)
    builder.Connect(driver.GetOutputPort("torque_external"), sender.get_torque_external_input_port())
    pub = builder.AddSystem(LcmPublisherSystem.Make(
        "IIWA_STATUS", lcmt_iiwa_status, lcm, publish_period=0.0, use_cpp_serializer=True,
        publish_triggers={TriggerType.kForced}))
    builder.Connect(sender.get_output_port(), pub.get_input_port())
    return sub, pub


def wire_panda(builder, plant, instance, ctrl, lcm_in, lcm):
    """Drake's Panda command/status blocks with robot-side gravity
    compensation and saturation at the URDF's effort limits."""
    receiver = builder.AddSystem(PandaCommandReceiver(7, PandaControlMode.kTorque))
    sub = command_input(builder, "PANDA_COMMAND", lcmt_panda_command, lcm_in, receiver)
    demux = builder.AddSystem(Demultiplexer(14, 7))
    builder.Connect(plant.get_state_output_port(instance), demux.get_input_port())
    builder.Connect(demux.get_output_port(0), receiver.get_position_measured_input_port())
    gravity = builder.AddSystem(InverseDynamics(
        ctrl, InverseDynamics.InverseDynamicsMode.kGravityCompensation))
    builder.Connect(plant.get_state_output_port(instance), gravity.GetInputPort("estimated_state"))
    adder = builder.AddSystem(Adder(2, 7))
    builder.Connect(gravity.GetOutputPort("generalized_force"), adder.get_input_port(0))
    builder.Connect(receiver.get_commanded_torque_output_port(), adder.get_input_port(1))
    limits = np.array([ctrl.get_joint_actuator(i).effort_limit()
                       for i in ctrl.GetJointActuatorIndices()])
    saturation = builder.AddSystem(Saturation(-limits, limits))
    builder.Connect(adder.get_output_port(), saturation.get_input_port())
    builder.Connect(saturation.get_output_port(), plant.get_actuation_input_port(instance))
    filt = builder.AddSystem(FirstOrderLowPassFilter(EXT_TORQUE_FILTER_S, 7))
    builder.Connect(plant.get_generalized_contact_forces_output_port(instance), filt.get_input_port())
    negate = builder.AddSystem(Gain(-1.0, 7))  # libfranka's sign, opposite to the iiwa's
    builder.Connect(filt.get_output_port(), negate.get_input_port())
    sender = builder.AddSystem(PandaStatusSender(7))
    builder.Connect(demux.get_output_port(0), sender.get_position_commanded_input_port())
    builder.Connect(demux.get_output_port(0), sender.get_position_measured_input_port())
    builder.Connect(demux.get_output_port(1), sender.get_velocity_measured_input_port())
    builder.Connect(receiver.get_commanded_torque_output_port(),
                    sender.get_torque_commanded_input_port())
    builder.Connect(saturation.get_output_port(), sender.get_torque_measured_input_port())
    builder.Connect(negate.get_output_port(), sender.get_torque_external_input_port())
    pub = builder.AddSystem(LcmPublisherSystem.Make(
        "PANDA_STATUS", lcmt_panda_status, lcm, publish_period=0.0, use_cpp_serializer=True,
        publish_triggers={TriggerType.kForced}))
    builder.Connect(sender.get_output_port(), pub.get_input_port())
    return sub, pub


def build(scene, arm, lcm_in, lcm, tmp):
    """The diagram; commands reach it through `lcm_in` (None: through the
    diagram's input port COMMAND_PORT), statuses leave through `lcm`."""
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(time_step=TIME_STEP_S, contact_model="hydroelastic_with_fallback")
    plant, scene_graph = AddMultibodyPlant(config, builder)
    text = model_text(arm, scene["sphere_radius_mm"] / 1000)
    instance = add_arm(plant, arm, text)
    plant.mutable_gravity_field().set_gravity_vector(np.array(scene["gravity_m_per_s2"]))
    add_pieces(plant, scene, tmp)
    tool = tool_contact_properties(plant, scene_graph, instance, scene)
    plant.Finalize()
    ctrl = controller_plant(arm, text)
    ctrl.mutable_gravity_field().set_gravity_vector(np.array(scene["gravity_m_per_s2"]))
    wire = wire_iiwa if arm == "iiwa" else wire_panda
    sub, pub = wire(builder, plant, instance, ctrl, lcm_in, lcm)
    diagram = builder.Build()
    # The driver keeps a pointer to the controller plant: keep it alive too.
    diagram._phd_controller_plant = ctrl
    return diagram, plant, instance, tool, sub, pub


def _cross(a, b):
    """a × b of two 3-vectors (numpy's cross costs ~20 µs per call)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def tool_wrench(plant, plant_context, tool, tool_geometries=None):
    """Force and moment (about the sphere centre) the environment exerts on
    the tool, world = base frame, from Drake's ContactResults.
    `tool_geometries`: the tool's collision geometry ids (a set), to spare
    looking them up on every call."""
    results = plant.get_contact_results_output_port().Eval(plant_context)
    force, moment = np.zeros(3), np.zeros(3)
    n_point, n_hydro = results.num_point_pair_contacts(), results.num_hydroelastic_contacts()
    if n_point == 0 and n_hydro == 0:
        return force, moment
    centre = plant.EvalBodyPoseInWorld(plant_context, tool).translation()
    tool_index = tool.index()
    for i in range(n_point):
        info = results.point_pair_contact_info(i)
        for body, sign in ((info.bodyB_index(), 1.0), (info.bodyA_index(), -1.0)):
            if body == tool_index:
                f = sign * info.contact_force()  # on body B, at the contact point
                force += f
                moment += _cross(info.contact_point() - centre, f)
    if n_hydro and tool_geometries is None:
        tool_geometries = set(plant.GetCollisionGeometriesForBody(tool))
    for i in range(n_hydro):
        info = results.hydroelastic_contact_info(i)
        surface = info.contact_surface()
        spatial = info.F_Ac_W()  # on the body of id_M, at the centroid
        for gid, sign in ((surface.id_M(), 1.0), (surface.id_N(), -1.0)):
            if gid in tool_geometries:
                f = sign * spatial.translational()
                force += f
                moment += sign * spatial.rotational() + _cross(surface.centroid() - centre, f)
    return force, moment


def dump_hulls(diagram, plant):
    """The convex hulls Drake built of the pieces, base frame, mm (for the
    scene round-trip test)."""
    context = diagram.CreateDefaultContext()
    inspector = plant.get_geometry_query_input_port().Eval(
        plant.GetMyContextFromRoot(context)).inspector()
    pieces = []
    for gid in plant.GetCollisionGeometriesForBody(plant.world_body()):
        hull = inspector.GetConvexHull(gid)
        X = inspector.GetPoseInFrame(gid)
        pieces.append({"name": inspector.GetName(gid), "vertices_mm": [
            (1000 * (X @ hull.vertex(i))).tolist() for i in range(hull.num_vertices())]})
    print(json.dumps({"pieces": pieces}))


class Peaks:
    """Peak contact and constraint force on the tool from Drake's contact
    results, as phd-eval's ForcePeaks takes them from the simulated robot
    (eq. 3.5-3.6: the constraint force is the force less its component
    along the tool's motion, when it moves faster than 1 mm/s)."""

    MOVING_MM_S = 1.0

    def __init__(self):
        self.force_n = self.constraint_force_n = 0.0
        self.last_mm = None

    def observe(self, force_n, v_mm_s, centre_mm):
        speed = float(np.linalg.norm(v_mm_s))
        f_c = force_n
        if speed > self.MOVING_MM_S:
            v_hat = v_mm_s / speed
            f_c = force_n - v_hat * float(force_n @ v_hat)
        f_c = float(np.linalg.norm(f_c))
        self.force_n = max(self.force_n, float(np.linalg.norm(force_n)))
        self.constraint_force_n = max(self.constraint_force_n, f_c)
        self.last_mm = centre_mm
        return f_c


class Commands:
    """The arm's commands from the network, handed to `deliver` (the
    peer's command port), counted. With `check_wall_clock` a Panda command
    whose utime is more than 0.1 s from the wall clock is dropped, as
    drake-franka-driver rejects it."""

    def __init__(self, arm, lcm, deliver, check_wall_clock):
        self.channel = ARMS[arm]["command"][0]
        self.lcm, self.deliver = lcm, deliver
        self.check = check_wall_clock and arm == "panda"
        self.accepted = self.rejected = 0
        lcm.Subscribe(self.channel, self._on_command)

    def _on_command(self, data):
        if self.check:
            utime = lcmt_panda_command.decode(data).utime
            if abs(utime - time.time() * 1e6) > 0.1e6:
                self.rejected += 1
                return
        self.accepted += 1
        self.deliver(data)

    def handle(self, timeout_ms):
        self.lcm.HandleSubscriptions(timeout_ms)


def initial_positions(scene, args):
    if args.q0:
        return np.array([float(v) for v in args.q0.split(",")])
    q = scene.get("robot", {}).get("start_joint_positions_rad")
    if q is None:
        sys.exit("drake peer: the scene has no robot start configuration; give --q0")
    return np.array(q)


class Peer:
    """The diagram of `scene` in a simulator, stepped 1 ms at a time: each
    step's status goes out through `lcm`, its contact wrench into the
    peaks (and the contact log)."""

    def __init__(self, scene, arm, lcm, q0, contact_log=None):
        self.scene, self.arm = scene, arm
        with tempfile.TemporaryDirectory() as tmp:
            built = build(scene, arm, None, lcm, tmp)
        self.diagram, self.plant, self.instance, self.tool, self.sub, self.pub = built
        self.simulator = Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        self.plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        self.plant.SetPositions(self.plant_context, self.instance, q0)
        self.commands = CommandPort(self.diagram, self.context, ARMS[arm]["command"][1])
        self.simulator.Initialize()
        self.pub_context = self.pub.GetMyContextFromRoot(self.context)
        self.tool_geometries = set(self.plant.GetCollisionGeometriesForBody(self.tool))
        self.log = open(contact_log, "w") if contact_log else None
        self.peaks = Peaks()
        self.steps = 0
        self.cpu_started_s = time.process_time()

    def start(self):
        """The status at t = 0 (once the commands are listened to: a fast
        controller answers it at once)."""
        self.publish_and_log()

    def publish_status(self):
        self.pub.ForcedPublish(self.pub_context)

    def publish_and_log(self):
        self.publish_status()
        plant, pc = self.plant, self.plant_context
        f, m = tool_wrench(plant, pc, self.tool, self.tool_geometries)
        centre_mm = 1000 * plant.EvalBodyPoseInWorld(pc, self.tool).translation()
        v_mm_s = 1000 * plant.EvalBodySpatialVelocityInWorld(pc, self.tool).translational()
        f_c = self.peaks.observe(f, v_mm_s, centre_mm)
        if self.log:
            self.log.write(json.dumps({
                "time_s": round(self.context.get_time(), 9),
                "q_rad": plant.GetPositions(pc, self.instance).tolist(),
                "tool_mm": centre_mm.tolist(),
                "tool_force_n": f.tolist(), "tool_moment_n_m": m.tolist(),
                "constraint_force_n": f_c}) + "\n")

    def command(self, data):
        """The arm's next command (its LCM bytes)."""
        self.commands.set(data)

    def step(self):
        """One 1 ms step under the last command, then its status."""
        self.steps += 1
        self.simulator.AdvanceTo(self.steps * TIME_STEP_S)  # not a running sum: utime stays exact
        self.publish_and_log()

    def summary(self, elapsed_s, accepted, rejected):
        if self.log:
            self.log.close()
        last = self.peaks.last_mm
        goal_error_mm = float(np.linalg.norm(last - np.array(self.scene["goal_mm"])))
        return {"steps": self.steps, "wall_s": round(elapsed_s, 3),
                "commands": accepted, "rejected_stale": rejected,
                "final_tool_mm": last.tolist(), "goal_error_mm": goal_error_mm,
                "peak_contact_force_n": self.peaks.force_n,
                "peak_constraint_force_n": self.peaks.constraint_force_n,
                "steps_per_s": round(self.steps / elapsed_s, 1) if elapsed_s > 0 else None,
                "cpu_s": round(time.process_time() - self.cpu_started_s, 3)}


def run_lcm(peer, args, lcm):
    """Over LCM: lock-step (one step per command) or real time."""
    commands = Commands(args.arm, lcm, peer.command, check_wall_clock=not args.lock_step)
    peer.start()
    received = 0
    started = time.monotonic()
    wall_next = time.monotonic()
    last_command = time.monotonic()
    while args.max_steps is None or peer.steps < args.max_steps:
        if args.lock_step:
            waited_since = time.monotonic()
            while commands.accepted == received:
                commands.handle(10)
                if time.monotonic() - last_command > args.idle_s:
                    break
                if time.monotonic() - waited_since > 0.1:
                    # A controller that started after our status: say it again.
                    peer.publish_status()
                    waited_since = time.monotonic()
            if commands.accepted == received:
                break
            received = commands.accepted
            last_command = time.monotonic()
        else:
            wall_next += TIME_STEP_S
            while True:
                commands.handle(0)
                if time.monotonic() >= wall_next:
                    break
                time.sleep(min(2e-4, max(0.0, wall_next - time.monotonic())))
            if commands.accepted != received:
                received = commands.accepted
                last_command = time.monotonic()
            elif time.monotonic() - last_command > args.idle_s:
                break
        peer.step()
    return peer.summary(time.monotonic() - started, commands.accepted, commands.rejected)


SUMMARY_CHANNEL = "PEER_SUMMARY"


def read_frame(stream):
    """One frame of the pipe: u32 BE channel length, channel, u32 BE data
    length, data; None at the end of the stream."""
    head = stream.read(4)
    if len(head) < 4:
        return None
    channel = stream.read(struct.unpack(">I", head)[0]).decode()
    size = struct.unpack(">I", stream.read(4))[0]
    return channel, stream.read(size)


def write_frame(stream, channel, data):
    name = channel.encode()
    stream.write(struct.pack(">I", len(name)) + name + struct.pack(">I", len(data)) + data)
    stream.flush()


def run_pipe(peer, args, outbox):
    """Lock-step over this process's standard input and output (a
    controller that started the peer): each status leaves as a frame on
    stdout as the peer publishes it; each command frame on stdin steps
    once; the end of stdin ends the run, and the summary is the last
    frame (channel PEER_SUMMARY, JSON)."""
    command_channel = ARMS[args.arm]["command"][0]
    accepted = 0
    started = time.monotonic()
    while args.max_steps is None or peer.steps < args.max_steps:
        frame = read_frame(sys.stdin.buffer)
        if frame is None:
            break
        if frame[0] != command_channel:
            continue
        accepted += 1
        peer.command(frame[1])
        peer.step()
        outbox.HandleSubscriptions(0)
    summary = peer.summary(time.monotonic() - started, accepted, 0)
    write_frame(sys.stdout.buffer, SUMMARY_CHANNEL, json.dumps(summary).encode())


def run(args):
    scene = json.loads(pathlib.Path(args.scene).read_text())
    if scene.get("format") != "phd-scene 1":
        sys.exit(f"drake peer: {args.scene} is not a phd-scene 1 file")
    if args.dump_hulls:
        with tempfile.TemporaryDirectory() as tmp:
            diagram, plant, *_ = build(scene, args.arm, DrakeLcm("memq://"), DrakeLcm("memq://"), tmp)
        dump_hulls(diagram, plant)
        return
    if args.pipe:
        lcm = DrakeLcm("memq://")
        status_channel = ARMS[args.arm]["status"][0]
        lcm.Subscribe(status_channel, lambda data: write_frame(sys.stdout.buffer, status_channel, data))
    else:
        lcm = DrakeLcm(args.lcm) if args.lcm else DrakeLcm()
    peer = Peer(scene, args.arm, lcm, initial_positions(scene, args), args.contact_log)
    # Each step makes only acyclic garbage: the cyclic collector's passes
    # over the diagram's many objects are pure cost.
    gc.freeze()
    gc.disable()
    if args.pipe:
        peer.start()
        lcm.HandleSubscriptions(0)
        run_pipe(peer, args, lcm)
    else:
        print(json.dumps(run_lcm(peer, args, lcm)))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scene", required=True, help="scene.json from `phd scene`")
    p.add_argument("--arm", choices=sorted(ARMS), default="iiwa")
    p.add_argument("--lcm", help="LCM URL (default: LCM_DEFAULT_URL)")
    p.add_argument("--lock-step", action="store_true", help="one step per command")
    p.add_argument("--pipe", action="store_true",
                   help="lock-step over stdin/stdout frames instead of LCM (the summary is the last frame)")
    p.add_argument("--max-steps", type=int)
    p.add_argument("--idle-s", type=float, default=5.0, help="stop after this long without a command")
    p.add_argument("--q0", help="start joint positions, rad, comma-separated")
    p.add_argument("--contact-log", help="JSON lines: the tool's contact wrench per step")
    p.add_argument("--dump-hulls", action="store_true",
                   help="print the pieces' hulls as Drake built them (JSON) and exit")
    run(p.parse_args())


if __name__ == "__main__":
    main()
