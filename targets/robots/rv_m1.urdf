<?xml version="1.0"?>
<!--
  Mitsubishi Movemaster EX RV-M1: 5 axes (waist, shoulder, elbow, wrist pitch,
  wrist roll) plus a hand. Kinematics only (no meshes, no inertias).

  Written for phd from what is known of the robot; nothing here was read from
  the RV-M1 manual, which could not be read. Sources and confidence, as in
  MOVEMASTER.md (phd team notes, section 3 "Specs" and section 6):
    H = read in real code or data, M = inferred, U = unverified (recalled from
    the manual, not checked against it).
  - Link lengths: upper arm 250 mm, forearm 160 mm, shoulder about 300 mm above
    the base, wrist pitch axis to tool flange about 72 mm ............ U
  - Joint ranges: waist 300 deg, shoulder 130 deg, elbow 110 deg,
    wrist pitch +-90 deg, wrist roll +-180 deg ........................ U
  - How the shoulder and elbow ranges sit around zero (shoulder -30..+100 deg,
    elbow -110..0 deg): taken from the Movemaster family, namely the RV-M2
    limits in mhar-vell/movemaster_control:src/Functions/MovemasterIK_Pos.m
    (shoulder -30..100, elbow -120..0, zero = upper arm horizontal, elbow 0 =
    forearm in line); the RV-M1 total ranges (130, 110) then fix the ends .. M
  - Joint speeds: waist 120, shoulder 72, elbow 109, wrist pitch 100,
    wrist roll 163 deg/s ................................................. U
  - No shoulder offset from the waist axis, no lateral offsets, wrist roll
    axis through the wrist pitch axis: assumed (the RV-M2 model,
    movemaster_rv_m2.urdf beside this file, has a 120 mm shoulder offset; no
    figure for the RV-M1 was found) ...................................... U
  Overall confidence: the structure (a vertical waist, three parallel
  horizontal pitch axes, a roll axis along the tool) is that of the RV-M2
  model and of every Movemaster description (M); every number is U. Check
  them against the manual (tobdany/MoveMaster_EX_RV_M1, RV-M1_InstructionManual.pdf)
  before trusting reachability near the edge of the workspace.

  Conventions (chosen here, not Mitsubishi's): base frame z up, x forward at
  waist 0. All joints zero: upper arm, forearm and tool point straight
  forward along +x, shoulder axis 300 mm above the base; a positive shoulder,
  elbow or pitch angle raises the arm (axis -y). Tool flange frame: z along
  the tool (approach), x pointing down at zero roll. With all joints zero the
  flange centre is at (250 + 160 + 72, 0, 300) mm = (482, 0, 300) mm.
  Angles are in radians, lengths in metres, speeds in rad/s.
-->
<robot name="rv_m1">
  <link name="base_link"/>
  <link name="waist_link"/>
  <link name="upper_arm_link"/>
  <link name="forearm_link"/>
  <link name="wrist_pitch_link"/>
  <link name="wrist_roll_link"/>
  <link name="flange"/>

  <!-- Waist: 300 deg total (U) = -150..+150 deg; 120 deg/s (U). -->
  <joint name="waist" type="revolute">
    <parent link="base_link"/>
    <child link="waist_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6179939" upper="2.6179939" effort="0" velocity="2.0943951"/>
  </joint>

  <!-- Shoulder: 300 mm above the base (U), no offset from the waist axis (U);
       -30..+100 deg from horizontal (130 deg total U, split M); 72 deg/s (U). -->
  <joint name="shoulder" type="revolute">
    <parent link="waist_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.300" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.5235988" upper="1.7453293" effort="0" velocity="1.2566371"/>
  </joint>

  <!-- Elbow: upper arm 250 mm (U); -110..0 deg from in line (110 deg total U,
       split M); 109 deg/s (U). -->
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0.250 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.9198622" upper="0" effort="0" velocity="1.9024089"/>
  </joint>

  <!-- Wrist pitch: forearm 160 mm (U); +-90 deg (U); 100 deg/s (U). -->
  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0.160 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5707963" upper="1.5707963" effort="0" velocity="1.7453293"/>
  </joint>

  <!-- Wrist roll: about the tool axis, through the pitch axis (U); +-180 deg (U);
       163 deg/s (U). -->
  <joint name="wrist_roll" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1415927" upper="3.1415927" effort="0" velocity="2.8448866"/>
  </joint>

  <!-- Tool flange: 72 mm from the wrist pitch axis (U). rpy turns the frame so
       that z points along the tool (a rotation of +90 deg about y). -->
  <joint name="flange_joint" type="fixed">
    <parent link="wrist_roll_link"/>
    <child link="flange"/>
    <origin xyz="0.072 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
