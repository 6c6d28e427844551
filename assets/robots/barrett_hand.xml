<!--
  Barrett BH8-series three-finger hand on a 6-axis force/torque sensor, from MuJoCo primitives:
  the hand of the household suite's ALBERT-like robot (Ehrenmann, Zöllner, Rogalla and Dillmann
  2002, §6: "A 6 DOF force/torque sensor supplied by the DLR, Munich interconnects the arm with
  the three finger Barrett hand").

  Frame. The origin is the arm's flange (the mounting face, site `ft`); z is the tool axis, out of
  the palm. At spread 0 fingers F1 (x = -0.025) and F2 (x = +0.025) stand side by side at
  y = -0.05 and close towards +y, F3 stands opposite at y = +0.05 and closes towards -y: the
  closing plane of a two-finger precision or prismatic power grasp is y-z. This is the frame of
  pr2_gripper.xml and gripper_2f85.xml (z out of the flange), so the same attachment_site
  convention serves every hand.

  Kinematics: RobotnikAutomation/barrett_hand_common, barrett_hand_description/urdf/
  bh282.urdf.xacro (BH8-282):
    * knuckle plane 0.0252 m above the hand's base (here the base is the top face of the F/T
      sensor, 0.025 m above the flange);
    * F1/F2 spread axes at x = -+0.025 m about z, range 0..pi, F2 mimics F1 with multiplier 1
      (one spread motor): an equality here; F3's knuckle is fixed at the palm centre;
    * proximal joints 0.05 m radially out and 0.0339 m above the knuckle, range 0..2.44 rad;
      proximal link 0.0699 m;
    * distal joints range 0..0.84 rad, mimicking the proximal with multiplier 0.84 / 2.44 = 0.344
      (the TorqueSwitch ratios 125:1 motor-to-proximal and 93.75:1 motor-to-distal agree,
      support.barrett.com/wiki/Hand/280/KinematicsJointRangesConversionFactors): an equality
      here. Distal link about 0.05 m to the tip (the BH8 manual's DH A3, approx.).
  Simplified: the fingers are straight capsules (the real distal link has a fixed bend), and the
  TorqueSwitch clutch (the distal keeps closing when the proximal link is blocked) is not
  modelled: the distal stays at 0.344 x the proximal, so a finger blocked on its proximal link
  stops as a whole.
  The palm: a cylinder r = 0.045 m, 0.066 m long, as the primitive collision cylinder of the
  third-party bhand URDF (r 0.045, length 0.066 at z 0.033 of the base).

  Masses (approx.): BH8-282 about 1.2 kg (Barrett data sheet), 0.75 kg of it the palm and motors,
  each finger 0.15 kg; the DLR 6-DoF F/T sensor (approx.) 0.2 kg, a disk r 0.045 m, 0.025 m thick.
  gravcomp="1" on every body: the arm's servos carry the hand.

  Actuation: four position servos, as the BH8's four motors (one spread, one per finger):
  `spread` (ctrl = spread angle, rad), `f1`, `f2`, `f3` (ctrl = proximal angle, rad). Closing with
  force: a posture commands the proximal set-point past the object (a full close), the servo
  saturates at its forcerange, and that torque is the grip: 2.5 N m on the proximal joint gives
  about 25 N at a contact 0.1 m out on the finger, of the order of the BH8's load limit of 2 kg
  per finger (support.barrett.com/wiki/Hand/262/SafetyFeaturesPrecautions). kp 25 N m/rad reaches
  the saturation 0.1 rad before the set-point; joint damping 0.8 N m s/rad caps a free finger at
  about (2.5 - 1) / 0.8 = 2 rad/s, so a full close takes about 1 s (BH8: about 1 s open to
  close, approx.); a free finger stops within 1 / 25 = 0.04 rad of its set-point.
  The BH8's finger and spread drives are worm gears, not backdrivable: a stalled finger holds
  where it stopped. Modelled as dry joint friction (frictionloss 1 N m on the proximal joints,
  1 N m on each spread joint): F1 and F2 together push against F3 with twice one finger's torque, and
  without it they would push F3 open and roll the object out of the hand (measured: a can
  slid out at the lift); with it F3 holds up to 2.5 + 1 = 3.5 N m. The spread servo is stiff
  (kp 100 N m/rad, +-5 N m: 60 deg of spread in about 0.7 s, stopping within 0.02 rad).

  Sensors (named sites; the robot spec adds the MuJoCo sensors): `ft` (force/torque between the
  flange and the hand, in the flange frame), `f1_tip`, `f2_tip`, `f3_tip` and `palm_touch`
  (volumes of MuJoCo touch sensors: the normal force of contacts inside them, as the later
  BH8-282's fingertip and palm tactile arrays sum it).
  Named sites for grasp mapping: `pinch` (the TCP: where the fingertips of a two-finger precision
  grasp meet, 0.19 m out on the tool axis) and `palm` (the centre of the palm face, where a power
  grasp's object rests).
  Finger links: capsules r = 0.010 m (20 mm thick links, approx.): at spread 0 the open fingers
  leave 0.10 - 0.02 = 0.08 m between F3 and F1/F2, the widest prismatic grasp.
  Finger links: friction 1.0 (rubber-coated links, as the PR2 pads), priority 1 so the hand's
  friction and solref win over the object's, condim 6: torsional friction 0.02 m so a held
  cylinder does not pivot (as pr2_gripper.xml's pads) and rolling friction 0.005 m, the moment a
  soft pad's ~1 cm contact patch resists tipping with (our choice; a plate pinched at its rim
  swung 1.3-1.5 cm at its centre in the shake test with condim 4, 0.8 cm with 6).
  No <option> here: options belong to scene files.
-->
<mujoco model="barrett_hand">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="barrett">
      <joint armature="0.005" damping="0.8"/>
      <position inheritrange="1"/>
      <geom contype="1" conaffinity="1" group="3" mass="0"/>
      <default class="spread">
        <joint type="hinge" range="0 3.1416" armature="0.02" damping="1" frictionloss="1"/>
        <position kp="100" kv="2" forcerange="-5 5"/>
      </default>
      <default class="proximal">
        <joint type="hinge" axis="-1 0 0" range="0 2.44" frictionloss="1"/>
        <position kp="25" kv="0.2" forcerange="-2.5 2.5"/>
      </default>
      <default class="distal">
        <joint type="hinge" axis="-1 0 0" range="0 0.84" armature="0.002" damping="0.3"/>
      </default>
      <default class="bh_visual">
        <geom contype="0" conaffinity="0" group="2" mass="0" rgba="0.2 0.2 0.22 1"/>
        <default class="bh_visual_light">
          <geom rgba="0.75 0.75 0.78 1"/>
        </default>
      </default>
      <default class="bh_collision">
        <geom group="3"/>
      </default>
      <default class="finger">
        <geom type="capsule" friction="1.0 0.02 0.005" priority="1" condim="6" solref="0.004 1"
              solimp="0.95 0.99 0.001" group="3"/>
      </default>
      <site size="0.005" group="4" rgba="0 1 0 1"/>
    </default>
  </default>

  <worldbody>
    <body name="hand" childclass="barrett" gravcomp="1">
      <!-- Sensor disk (0 .. 0.025) and palm cylinder (0.025 .. 0.091). -->
      <inertial mass="0.95" pos="0 0 0.05" diaginertia="0.0012 0.0012 0.0009"/>
      <site name="ft" pos="0 0 0"/>
      <geom class="bh_visual_light" type="cylinder" size="0.045 0.0125" pos="0 0 0.0125"/>
      <geom class="bh_visual" type="cylinder" size="0.045 0.033" pos="0 0 0.058"/>
      <geom class="bh_collision" type="cylinder" size="0.045 0.0455" pos="0 0 0.0455"/>
      <site name="palm" pos="0 0 0.091"/>
      <site name="palm_touch" type="cylinder" size="0.046 0.006" pos="0 0 0.091"/>
      <site name="pinch" pos="0 0 0.19"/>
      <!-- Centre of a circular grasp at 60 deg spread: equidistant (0.0686 m) from the three
           proximal joints, (0, 0.05) and (-+0.0683, -0.025), so 1.86 cm towards F1/F2; an
           object up to 0.0686 - 0.010 = 0.058 m in radius fits between the open fingers. -->
      <site name="circle" pos="0 -0.0186 0.15"/>

      <!-- F1: knuckle at x = -0.025 on the knuckle plane (0.025 + 0.0252); spreads towards -x. -->
      <body name="f1_knuckle" pos="-0.025 0 0.0502" gravcomp="1">
        <inertial mass="0.03" pos="0 -0.02 0.015" diaginertia="1e-5 1e-5 1e-5"/>
        <joint name="f1_spread" class="spread" axis="0 0 -1"/>
        <geom class="bh_visual" type="box" size="0.012 0.025 0.012" pos="0 -0.025 0.03"/>
        <body name="f1_prox" pos="0 -0.05 0.0339" gravcomp="1">
          <inertial mass="0.07" pos="0 0 0.035" diaginertia="3e-5 3e-5 5e-6"/>
          <joint name="f1_prox" class="proximal"/>
          <geom class="finger" size="0.010" fromto="0 0 0 0 0 0.0699" rgba="0.75 0.75 0.78 1"/>
          <body name="f1_dist" pos="0 0 0.0699" gravcomp="1">
            <inertial mass="0.05" pos="0 0 0.022" diaginertia="1.2e-5 1.2e-5 3e-6"/>
            <joint name="f1_dist" class="distal"/>
            <geom class="finger" size="0.010" fromto="0 0 0 0 0 0.040" rgba="0.75 0.75 0.78 1"/>
            <site name="f1_tip" type="box" size="0.014 0.014 0.014" pos="0 0 0.036"/>
          </body>
        </body>
      </body>

      <!-- F2: the mirror image at x = +0.025; spreads towards +x. -->
      <body name="f2_knuckle" pos="0.025 0 0.0502" gravcomp="1">
        <inertial mass="0.03" pos="0 -0.02 0.015" diaginertia="1e-5 1e-5 1e-5"/>
        <joint name="f2_spread" class="spread" axis="0 0 1"/>
        <geom class="bh_visual" type="box" size="0.012 0.025 0.012" pos="0 -0.025 0.03"/>
        <body name="f2_prox" pos="0 -0.05 0.0339" gravcomp="1">
          <inertial mass="0.07" pos="0 0 0.035" diaginertia="3e-5 3e-5 5e-6"/>
          <joint name="f2_prox" class="proximal"/>
          <geom class="finger" size="0.010" fromto="0 0 0 0 0 0.0699" rgba="0.75 0.75 0.78 1"/>
          <body name="f2_dist" pos="0 0 0.0699" gravcomp="1">
            <inertial mass="0.05" pos="0 0 0.022" diaginertia="1.2e-5 1.2e-5 3e-6"/>
            <joint name="f2_dist" class="distal"/>
            <geom class="finger" size="0.010" fromto="0 0 0 0 0 0.040" rgba="0.75 0.75 0.78 1"/>
            <site name="f2_tip" type="box" size="0.014 0.014 0.014" pos="0 0 0.036"/>
          </body>
        </body>
      </body>

      <!-- F3: fixed knuckle at the palm centre, turned half a turn: it stands at y = +0.05 and
           closes towards -y, opposite F1 and F2. -->
      <body name="f3_knuckle" pos="0 0 0.0502" quat="0 0 0 1" gravcomp="1">
        <inertial mass="0.03" pos="0 -0.02 0.015" diaginertia="1e-5 1e-5 1e-5"/>
        <body name="f3_prox" pos="0 -0.05 0.0339" gravcomp="1">
          <inertial mass="0.07" pos="0 0 0.035" diaginertia="3e-5 3e-5 5e-6"/>
          <joint name="f3_prox" class="proximal"/>
          <geom class="finger" size="0.010" fromto="0 0 0 0 0 0.0699" rgba="0.75 0.75 0.78 1"/>
          <body name="f3_dist" pos="0 0 0.0699" gravcomp="1">
            <inertial mass="0.05" pos="0 0 0.022" diaginertia="1.2e-5 1.2e-5 3e-6"/>
            <joint name="f3_dist" class="distal"/>
            <geom class="finger" size="0.010" fromto="0 0 0 0 0 0.040" rgba="0.75 0.75 0.78 1"/>
            <site name="f3_tip" type="box" size="0.014 0.014 0.014" pos="0 0 0.036"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="hand" body2="f1_prox"/>
    <exclude body1="hand" body2="f2_prox"/>
    <exclude body1="hand" body2="f3_prox"/>
    <exclude body1="f1_knuckle" body2="f2_knuckle"/>
  </contact>

  <equality>
    <!-- One spread motor drives both F1 and F2 (URDF mimic, multiplier 1). -->
    <joint joint1="f2_spread" joint2="f1_spread" polycoef="0 1 0 0 0" solref="0.005 1"
           solimp="0.95 0.99 0.001"/>
    <!-- Distal = 0.344 x proximal (URDF mimic 0.84 / 2.44). -->
    <joint joint1="f1_dist" joint2="f1_prox" polycoef="0 0.344 0 0 0" solref="0.005 1"
           solimp="0.95 0.99 0.001"/>
    <joint joint1="f2_dist" joint2="f2_prox" polycoef="0 0.344 0 0 0" solref="0.005 1"
           solimp="0.95 0.99 0.001"/>
    <joint joint1="f3_dist" joint2="f3_prox" polycoef="0 0.344 0 0 0" solref="0.005 1"
           solimp="0.95 0.99 0.001"/>
  </equality>

  <actuator>
    <position name="spread" class="spread" joint="f1_spread"/>
    <position name="f1" class="proximal" joint="f1_prox"/>
    <position name="f2" class="proximal" joint="f2_prox"/>
    <position name="f3" class="proximal" joint="f3_prox"/>
  </actuator>
</mujoco>
