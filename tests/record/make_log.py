#!/usr/bin/env python3
"""Writes the committed teaching log of tests/cli_record.rs with Drake and
LCM's own Python writer: a simulated teaching session on the peer's arm
model (runtime/peers/models), two demonstrations, each the gripper closing
(SCHUNK_WSG_STATUS), a guided motion with a contact force on the tool, and
the gripper opening, with rest before and after.

    target/drake-venv/bin/python tests/record/make_log.py --arm iiwa \
        --out tests/record/iiwa.lcmlog --truth tests/record/iiwa.truth.json

Drake computes what `phd record` must recover, independently of phd's own
kinematics: the tool point's pose (CalcRelativeTransform) and the external
joint torques of the wrench the tool exerts, tau_ext = Jv^T (-F) in Drake's
convention for the iiwa (the arm feels -F), negated for the Panda
(libfranka's estimate); a constant bias force is added at every sample,
as a miscalibrated estimate would. `lcm.EventLog` (lcm 1.5.3, from
target/lcm-peer-venv) writes the file, with receive times 1 ms after each
message's utime. Deterministic: the same inputs give the same bytes.
"""

import argparse
import glob
import json
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
for site in glob.glob(str(ROOT / "target/lcm-peer-venv/lib/python3*/site-packages")):
    sys.path.append(site)

import lcm  # noqa: E402
import numpy as np  # noqa: E402
from drake import lcmt_iiwa_status, lcmt_panda_status, lcmt_schunk_wsg_status  # noqa: E402
from pydrake.multibody.parsing import Parser  # noqa: E402
from pydrake.multibody.plant import MultibodyPlant  # noqa: E402
from pydrake.multibody.tree import JacobianWrtVariable  # noqa: E402

ARMS = {
    "iiwa": {"model": "kuka_iiwa_primitive.urdf", "base": "lbr_iiwa_link_0",
             "rate_hz": 200, "sign": -1.0,
             "q0": [0.0, 0.6, 0.0, -1.2, 0.0, 1.0, 0.0]},
    "panda": {"model": "franka_panda_primitive.urdf", "base": "panda_link0",
              "rate_hz": 1000, "sign": 1.0,
              "q0": [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]},
}
T0_US = 1_765_612_800_000_000
BIAS_N = np.array([0.3, -0.2, 0.5])
REST_S, MOVE_S = 0.25, 0.5
OPEN_MM, HELD_MM, GRIP_N = 100.0, 30.0, 40.0


def plant_of(arm):
    plant = MultibodyPlant(0.0)
    text = (ROOT / "runtime/peers/models" / ARMS[arm]["model"]).read_text()
    instance = Parser(plant).AddModelsFromString(text, "urdf")[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(ARMS[arm]["base"], instance))
    plant.Finalize()
    return plant, plant.GetFrameByName("tool", instance)


def timeline(demos):
    """(t_s, demo index or None, progress u in [0, 1]) per status, and the
    gripper's closed spans."""
    per = REST_S + MOVE_S
    end = REST_S + demos * per
    return end, [(REST_S + i * per, REST_S + i * per + MOVE_S) for i in range(demos)]


def tool_force(u):
    """The tool's force on the workpiece over a demonstration (u in [0, 1]):
    none, then a press rising and falling with a lateral friction part."""
    if not 0.3 <= u <= 0.8:
        return np.zeros(3)
    f = 6.0 * math.sin(math.pi * (u - 0.3) / 0.5) ** 2
    return np.array([0.3 * f, 0.0, -f])


def joints(q0, u, demo):
    a = np.array([0.15, -0.1, 0.2, 0.15, -0.1, 0.2, 0.1]) * (1 if demo % 2 == 0 else -1)
    return np.array(q0) + a * (1 - math.cos(2 * math.pi * u)) / 2


def status_message(arm, utime, q, v, tau):
    if arm == "iiwa":
        m = lcmt_iiwa_status()
        m.utime, m.num_joints = utime, len(q)
        m.joint_position_measured = list(q)
        m.joint_velocity_estimated = list(v)
        m.joint_position_commanded = list(q)
        m.joint_position_ipo = [0.0] * len(q)
        m.joint_torque_measured = [0.0] * len(q)
        m.joint_torque_commanded = [0.0] * len(q)
        m.joint_torque_external = list(tau)
    else:
        m = lcmt_panda_status()
        m.utime, m.num_joints = utime, len(q)
        m.joint_position, m.joint_position_desired = list(q), list(q)
        m.joint_velocity, m.joint_velocity_desired = list(v), list(v)
        m.joint_acceleration_desired = [0.0] * len(q)
        m.joint_torque = [0.0] * len(q)
        m.joint_torque_desired = [0.0] * len(q)
        m.joint_torque_external = list(tau)
        m.control_command_success_rate, m.robot_mode = 1.0, 2
        m.robot_utime, m.control_mode = utime, 4
    return ("IIWA_STATUS" if arm == "iiwa" else "PANDA_STATUS"), m.encode()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--arm", choices=ARMS, default="iiwa")
    ap.add_argument("--demos", type=int, default=2)
    ap.add_argument("--out", required=True)
    ap.add_argument("--truth", required=True)
    args = ap.parse_args()
    arm = ARMS[args.arm]
    plant, tool = plant_of(args.arm)
    context = plant.CreateDefaultContext()
    end_s, spans = timeline(args.demos)
    period_us = 1_000_000 // arm["rate_hz"]
    log = lcm.EventLog(args.out, "w", overwrite=True)
    truth = []
    n = int(round(end_s * 1e6 / period_us)) + 1
    for k in range(n):
        t = k * period_us * 1e-6
        demo = next((i for i, (a, b) in enumerate(spans) if a <= t < b), None)
        u = 0.0 if demo is None else (t - spans[demo][0]) / MOVE_S
        q = joints(arm["q0"], u, demo or 0)
        dq = (joints(arm["q0"], min(u + 1e-6, 1.0), demo or 0) - q) / (1e-6 * MOVE_S)
        v = dq if demo is not None else np.zeros(7)
        plant.SetPositions(context, q)
        pose = plant.CalcRelativeTransform(context, plant.world_frame(), tool)
        jv = plant.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kQDot, tool, [0, 0, 0],
            plant.world_frame(), plant.world_frame())
        force = tool_force(u) + BIAS_N if demo is not None else BIAS_N.copy()
        # tool_wrench_sign · (Jᵀ)⁺ τ = F  ⇔  τ = sign · Jvᵀ F (the rotational
        # rows carry no torque: the force acts at the tool point).
        tau = arm["sign"] * jv.T @ force
        utime = T0_US + k * period_us
        if k % 4 == 0:
            wsg = lcmt_schunk_wsg_status()
            wsg.utime = utime
            held = demo is not None
            wsg.actual_position_mm = HELD_MM if held else OPEN_MM
            wsg.actual_force = GRIP_N if held else 0.0
            log.write_event(utime + 500, "SCHUNK_WSG_STATUS", wsg.encode())
        channel, data = status_message(args.arm, utime, q, v, tau)
        log.write_event(utime + 1000, channel, data)
        truth.append({"utime": utime, "position_mm": list(pose.translation() * 1e3),
                      "force_n": list(force), "demo": demo})
    log.close()
    pathlib.Path(args.truth).write_text(json.dumps(
        {"arm": args.arm, "bias_n": list(BIAS_N), "samples": truth}, indent=None) + "\n")


if __name__ == "__main__":
    main()
