#!/usr/bin/env python3
"""Generates the Drake peer's arm models from the project's kinematic URDFs.

targets/robots/{kuka_iiwa,franka_panda}_pybullet.urdf reference meshes that
are not shipped, and Drake's own models (package://drake_models) download at
run time, which fails offline. So this writes self-contained URDFs:

- every mesh collision and visual becomes a capsule along the link, from the
  link frame to its child joint (a sphere where the two coincide), with a
  radius per link roughly that of the real arm;
- inertias (but a massless link's, zeroed), joint origins, axes and limits are kept unchanged, so the
  kinematics are those `phd check` already uses;
- a `<transmission>` per revolute joint, so Drake creates the actuators a
  torque-controlled arm needs (effort limit from the joint's `<limit>`);
- a `tool` link welded to the flange: a sphere (collision `tool_sphere`,
  10 mm radius; the peer sets the world's radius) on a visual-only stick, so
  only the sphere touches the workpiece, as in phd-sim;
- the Panda loses its hand and fingers (the sphere takes the hand's place on
  the flange, `panda_link8`), leaving the 7 joints lcmt_panda_status carries.

Run from anywhere: `python3 runtime/peers/models/make_models.py`; it writes
kuka_iiwa_primitive.urdf and franka_panda_primitive.urdf beside itself (or
into the directory given as its argument). Only
the standard library is used.
"""

import math
import pathlib
import sys
import xml.etree.ElementTree as ET

HERE = pathlib.Path(__file__).resolve().parent
ROBOTS = HERE.parents[2] / "targets" / "robots"

TOOL_RADIUS_M = 0.010
TOOL_MASS_KG = 0.1

ARMS = {
    "kuka_iiwa": {
        "source": "kuka_iiwa_pybullet.urdf",
        "out": "kuka_iiwa_primitive.urdf",
        "licence": "bullet3_kuka_iiwa_license.txt",
        # Link radii (m), about the iiwa's housing.
        "radius_m": {"lbr_iiwa_link_0": 0.07, "lbr_iiwa_link_1": 0.065,
                     "lbr_iiwa_link_2": 0.065, "lbr_iiwa_link_3": 0.06,
                     "lbr_iiwa_link_4": 0.06, "lbr_iiwa_link_5": 0.055,
                     "lbr_iiwa_link_6": 0.055, "lbr_iiwa_link_7": 0.04},
        "flange": "lbr_iiwa_link_7",
        # link_7's frame is at joint 7; its flange face is 45 mm further.
        "tool_offset_m": 0.045 + 0.100,
        "drop_links": [],
    },
    "franka_panda": {
        "source": "franka_panda_pybullet.urdf",
        "out": "franka_panda_primitive.urdf",
        "licence": "bullet3_franka_panda_LICENSE.txt",
        "radius_m": {"panda_link0": 0.07, "panda_link1": 0.06,
                     "panda_link2": 0.06, "panda_link3": 0.055,
                     "panda_link4": 0.055, "panda_link5": 0.05,
                     "panda_link6": 0.045, "panda_link7": 0.045},
        "flange": "panda_link8",
        "tool_offset_m": 0.100,
        "drop_links": ["panda_hand", "panda_leftfinger", "panda_rightfinger",
                       "panda_grasptarget"],
    },
}


def vec(text):
    return [float(x) for x in text.split()]


def fmt(values):
    return " ".join(f"{v:.9g}" for v in values)


def rpy_from_z_to(d):
    """Roll-pitch-yaw (URDF, fixed axes) of a frame whose z axis is `d`."""
    n = math.sqrt(sum(x * x for x in d))
    x, y, z = (c / n for c in d)
    pitch = math.atan2(math.sqrt(x * x + y * y), z)
    yaw = math.atan2(y, x)
    return [0.0, pitch, yaw]


def capsule(parent, name, start, end, radius):
    """A capsule (or a sphere, if the ends coincide) as collision and visual."""
    d = [e - s for s, e in zip(start, end)]
    length = math.sqrt(sum(x * x for x in d))
    mid = [(s + e) / 2 for s, e in zip(start, end)]
    for tag in ("collision", "visual"):
        el = ET.SubElement(parent, tag, {"name": f"{name}_{tag}"})
        if length < 1e-6:
            ET.SubElement(el, "origin", {"xyz": fmt(start), "rpy": "0 0 0"})
            geom = ET.SubElement(el, "geometry")
            ET.SubElement(geom, "sphere", {"radius": fmt([radius])})
        else:
            ET.SubElement(el, "origin", {"xyz": fmt(mid), "rpy": fmt(rpy_from_z_to(d))})
            geom = ET.SubElement(el, "geometry")
            ET.SubElement(geom, "capsule", {"radius": fmt([radius]), "length": fmt([length])})


def add_tool(robot, flange, offset_m):
    """The sphere tool on a visual-only stick, welded along the flange's z."""
    link = ET.SubElement(robot, "link", {"name": "tool"})
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})
    ET.SubElement(inertial, "mass", {"value": fmt([TOOL_MASS_KG])})
    i = 0.4 * TOOL_MASS_KG * TOOL_RADIUS_M**2  # solid sphere
    ET.SubElement(inertial, "inertia", {"ixx": fmt([i]), "ixy": "0", "ixz": "0",
                                        "iyy": fmt([i]), "iyz": "0", "izz": fmt([i])})
    col = ET.SubElement(link, "collision", {"name": "tool_sphere"})
    ET.SubElement(col, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})
    ET.SubElement(ET.SubElement(col, "geometry"), "sphere", {"radius": fmt([TOOL_RADIUS_M])})
    vis = ET.SubElement(link, "visual", {"name": "tool_sphere_visual"})
    ET.SubElement(vis, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})
    ET.SubElement(ET.SubElement(vis, "geometry"), "sphere", {"radius": fmt([TOOL_RADIUS_M])})
    stick = ET.SubElement(link, "visual", {"name": "tool_stick_visual"})
    ET.SubElement(stick, "origin", {"xyz": fmt([0, 0, -offset_m / 2]), "rpy": "0 0 0"})
    ET.SubElement(ET.SubElement(stick, "geometry"), "cylinder",
                  {"radius": "0.008", "length": fmt([offset_m])})
    joint = ET.SubElement(robot, "joint", {"name": "tool_weld", "type": "fixed"})
    ET.SubElement(joint, "origin", {"xyz": fmt([0, 0, offset_m]), "rpy": "0 0 0"})
    ET.SubElement(joint, "parent", {"link": flange})
    ET.SubElement(joint, "child", {"link": "tool"})


def massless(link):
    """A massless link (a base, a flange frame) gets a zero inertia too:
    the source's nonzero inertia at zero mass is not physical (Drake warns)."""
    inertial = link.find("inertial")
    if inertial is not None and float(inertial.find("mass").get("value")) == 0.0:
        for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
            inertial.find("inertia").set(k, "0")


def add_transmission(robot, joint):
    name = joint.get("name")
    tr = ET.SubElement(robot, "transmission", {"name": f"{name}_transmission"})
    ET.SubElement(tr, "type").text = "transmission_interface/SimpleTransmission"
    j = ET.SubElement(tr, "joint", {"name": name})
    ET.SubElement(j, "hardwareInterface").text = "hardware_interface/EffortJointInterface"
    act = ET.SubElement(tr, "actuator", {"name": f"{name}_motor"})
    ET.SubElement(act, "mechanicalReduction").text = "1"


def header_comments(text):
    """The source's leading comments (its licence notice travels with it)."""
    out = []
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("<robot"):
            break
        if s.startswith("<!--"):
            out.append(line)
    return "\n".join(out)


def make(arm, out_dir):
    cfg = ARMS[arm]
    source = (ROBOTS / cfg["source"]).read_text()
    robot = ET.fromstring(source)
    drop = set(cfg["drop_links"])
    for el in list(robot):
        if el.tag == "link" and el.get("name") in drop:
            robot.remove(el)
        elif el.tag == "joint" and el.find("child").get("link") in drop:
            robot.remove(el)
        elif el.tag in ("material", "transmission"):
            robot.remove(el)
    child_joint_origin = {}
    for joint in robot.findall("joint"):
        origin = joint.find("origin")
        xyz = vec(origin.get("xyz", "0 0 0")) if origin is not None else [0.0] * 3
        child_joint_origin.setdefault(joint.find("parent").get("link"), xyz)
    for link in robot.findall("link"):
        massless(link)
        for el in link.findall("collision") + link.findall("visual"):
            link.remove(el)
        name = link.get("name")
        if name in cfg["radius_m"]:
            end = child_joint_origin.get(name, [0.0, 0.0, 0.0])
            capsule(link, name, [0.0, 0.0, 0.0], end, cfg["radius_m"][name])
    for joint in robot.findall("joint"):
        joint.attrib.pop("safety_controller", None)
        for sc in joint.findall("safety_controller"):
            joint.remove(sc)
        if joint.get("type") == "revolute":
            add_transmission(robot, joint)
    add_tool(robot, cfg["flange"], cfg["tool_offset_m"])
    ET.indent(robot, "  ")
    notice = (
        "<!-- Generated by runtime/peers/models/make_models.py from "
        f"targets/robots/{cfg['source']}: DO NOT EDIT. -->\n"
        "<!-- Modified by phd: mesh collisions and visuals replaced by capsules, "
        "transmissions added, a sphere tool welded to the flange"
        + (", hand and fingers removed" if drop else "")
        + f"; inertias and joints unchanged. Licence: {cfg['licence']} beside this file. -->\n"
    )
    text = ('<?xml version="1.0"?>\n' + notice + header_comments(source) + "\n"
            + ET.tostring(robot, encoding="unicode") + "\n")
    (out_dir / cfg["out"]).write_text(text)
    (out_dir / cfg["licence"]).write_text((ROBOTS / "licenses" / cfg["licence"]).read_text())


if __name__ == "__main__":
    # An optional directory to write to (the test that the committed files
    # are current writes elsewhere and compares).
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else HERE
    for arm in ARMS:
        make(arm, out)
