<!--
  ALBERT-like service robot (Ehrenmann, Zöllner, Rogalla and Dillmann 2002, §6, Fig. 11 right)
  from MuJoCo primitives: "a stereo camera head and a 7 DOF light-weight arm which was shipped by
  Amtec, Berlin. The arm weighs about 35kg and can lift objects of up to 10kg with fully extended
  modules. [...] The upper body part is mounted on a mobile platform ODETE [...] equipped with
  supersonic sensors and a planar SICK laserscanner for self-localization and obstacle
  recognition. With its differential drive, the platform enables the robot to move freely".
  The Barrett hand and its F/T sensor are barrett_hand.xml, attached at `attachment_site`.

  Frame: x forward, y left, z up, origin on the floor under the platform's centre (the axle
  midpoint of the differential drive). The planar base joints (base_x, base_y, base_yaw) are added
  by the scene composer on the attachment frame (lfd_bench.sim.robots.MobileBaseSpec).

  Platform (ODETE; its dimensions are not published: approx.): a round platform r = 0.30 m
  (0.6 m across), 0.03..0.39 m above the floor, 80 kg; two drive wheels (r 0.08 m) on the axle
  y = +-0.24 m and two casters (r 0.03 m) front and back: visual only, the base rides its planar
  joints (a wheel-floor contact would fight the base servos; style notes 2.9, the TidyBot base).
  The platform's collision cylinder starts 0.03 m above the floor, so it never touches it.

  Laser: a planar SICK scanner (LMS200-class, approx.: 180 deg field, 8 m range for dark
  surfaces) at the platform's front, 0.30 m above the floor: 61 MuJoCo rangefinders, one every
  3 deg from -90 (right) to +90 (left), sites `laser_00` .. `laser_60` on the platform body (a
  rangefinder ignores its own body, so the beams leave the platform unobstructed).

  Arm: 7-DoF light-weight arm with the LWR 4+'s kinematics (CentroEPiaggio/kuka-lwr,
  lwr_description/model/kuka_lwr.urdf.xacro): joints along the arm axis alternate z, -y, z, y, z,
  -y, z; joint 1 at 0.11 m above the arm base, the shoulder (joint 2) at 0.3105 m, elbow (joint 4) 0.40 m
  after it, wrist (joint 6) 0.39 m after the elbow, flange 0.078 m after the wrist. Limits
  +-170/+-120/+-170/+-120/+-170/+-120/+-170 deg and torques 176/176/100/100/100/38/38 N m (LWR).
  Mass 35 kg (the paper's Amtec arm), split 4 (base module) / 6 / 6 / 5 / 5 / 4 / 3.5 / 1.5 kg.
  The arm stands on a pedestal at the platform's front (x = 0.10 m), its base 0.50 m above the
  floor: the shoulder is at 0.81 m, and the hand reaches down onto a 0.9 m counter, a 0.75 m
  table or a 0.95 m shelf 0.5-0.7 m from the platform's centre (0.2-0.4 m past its rim;
  tests/test_household_models.py).
  Servos: position servos per joint (Amtec PowerCube modules run their own position loop). kp
  3000/3000/2000/2000/1000/500/500 N m/rad: a 1 kg object held 0.8 m out (7.8 N m on the shoulder)
  sags 7.8 / 3000 = 2.6 mrad, 2 mm at the hand; kv about critical at the home inertia (incl.
  armature 0.1 kg m^2, Menagerie's iiwa value). gravcomp="1" with actuatorgravcomp: the drives add
  a gravity feed-forward, counted against their torque limits.

  Head: pan-tilt unit on the torso column, 1.40 m above the floor, with two cameras 0.12 m apart
  (a stereo baseline of this class, approx.), `stereo_left` and `stereo_right`, looking along the
  head's x. The pan/tilt joints are held by their servos (the robot spec's `fixed`).
  No hand, keyframes or <option> here (scene files hold options).
-->
<mujoco model="albert">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="albert">
      <joint armature="0.1" damping="1" actuatorgravcomp="true"/>
      <position inheritrange="1"/>
      <default class="a_big">
        <joint range="-2.9671 2.9671"/>
        <position kp="3000" kv="250" forcerange="-176 176"/>
        <default class="a_big_bend">
          <joint range="-2.0944 2.0944"/>
        </default>
      </default>
      <default class="a_mid">
        <joint range="-2.9671 2.9671"/>
        <position kp="2000" kv="120" forcerange="-100 100"/>
        <default class="a_mid_bend">
          <joint range="-2.0944 2.0944"/>
        </default>
      </default>
      <default class="a_roll5">
        <joint range="-2.9671 2.9671"/>
        <position kp="1000" kv="40" forcerange="-100 100"/>
      </default>
      <default class="a_wrist">
        <joint range="-2.0944 2.0944"/>
        <position kp="500" kv="20" forcerange="-38 38"/>
        <default class="a_wrist_roll">
          <joint range="-2.9671 2.9671"/>
        </default>
      </default>
      <default class="head">
        <joint damping="2" armature="0.01" actuatorgravcomp="false"/>
        <position kp="100" kv="5" forcerange="-10 10"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" mass="0" rgba="0.85 0.85 0.87 1"/>
        <default class="dark">
          <geom rgba="0.2 0.2 0.22 1"/>
        </default>
        <default class="module">
          <geom rgba="0.3 0.45 0.7 1"/>
        </default>
      </default>
      <default class="collision">
        <geom group="3" mass="0" contype="1" conaffinity="1"/>
      </default>
      <default class="laser">
        <site type="sphere" size="0.005" group="5" rgba="1 0 0 1"/>
      </default>
      <site size="0.005" group="4" rgba="1 0 0 1"/>
    </default>
  </default>

  <worldbody>
    <body name="base_link" childclass="albert">
      <inertial mass="80" pos="0 0 0.2" diaginertia="3.2 3.2 3.6"/>
      <geom class="visual" type="cylinder" size="0.3 0.18" pos="0 0 0.21"/>
      <geom class="collision" type="cylinder" size="0.3 0.18" pos="0 0 0.21"/>
      <!-- Drive wheels on the axle (y = +-0.24) and casters front and back: visual only. -->
      <geom class="dark" type="cylinder" size="0.08 0.02" pos="0 0.24 0.08" zaxis="0 1 0"/>
      <geom class="dark" type="cylinder" size="0.08 0.02" pos="0 -0.24 0.08" zaxis="0 1 0"/>
      <geom class="dark" type="sphere" size="0.03" pos="0.22 0 0.03"/>
      <geom class="dark" type="sphere" size="0.03" pos="-0.22 0 0.03"/>
      <!-- SICK scanner housing at the front rim, 0.3 m up. -->
      <geom class="dark" type="box" size="0.04 0.05 0.04" pos="0.27 0 0.3"/>
      <site name="laser_00" class="laser" pos="0.3 0 0.3" zaxis="0.000000 -1.000000 0"/>
      <site name="laser_01" class="laser" pos="0.3 0 0.3" zaxis="0.052336 -0.998630 0"/>
      <site name="laser_02" class="laser" pos="0.3 0 0.3" zaxis="0.104528 -0.994522 0"/>
      <site name="laser_03" class="laser" pos="0.3 0 0.3" zaxis="0.156434 -0.987688 0"/>
      <site name="laser_04" class="laser" pos="0.3 0 0.3" zaxis="0.207912 -0.978148 0"/>
      <site name="laser_05" class="laser" pos="0.3 0 0.3" zaxis="0.258819 -0.965926 0"/>
      <site name="laser_06" class="laser" pos="0.3 0 0.3" zaxis="0.309017 -0.951057 0"/>
      <site name="laser_07" class="laser" pos="0.3 0 0.3" zaxis="0.358368 -0.933580 0"/>
      <site name="laser_08" class="laser" pos="0.3 0 0.3" zaxis="0.406737 -0.913545 0"/>
      <site name="laser_09" class="laser" pos="0.3 0 0.3" zaxis="0.453990 -0.891007 0"/>
      <site name="laser_10" class="laser" pos="0.3 0 0.3" zaxis="0.500000 -0.866025 0"/>
      <site name="laser_11" class="laser" pos="0.3 0 0.3" zaxis="0.544639 -0.838671 0"/>
      <site name="laser_12" class="laser" pos="0.3 0 0.3" zaxis="0.587785 -0.809017 0"/>
      <site name="laser_13" class="laser" pos="0.3 0 0.3" zaxis="0.629320 -0.777146 0"/>
      <site name="laser_14" class="laser" pos="0.3 0 0.3" zaxis="0.669131 -0.743145 0"/>
      <site name="laser_15" class="laser" pos="0.3 0 0.3" zaxis="0.707107 -0.707107 0"/>
      <site name="laser_16" class="laser" pos="0.3 0 0.3" zaxis="0.743145 -0.669131 0"/>
      <site name="laser_17" class="laser" pos="0.3 0 0.3" zaxis="0.777146 -0.629320 0"/>
      <site name="laser_18" class="laser" pos="0.3 0 0.3" zaxis="0.809017 -0.587785 0"/>
      <site name="laser_19" class="laser" pos="0.3 0 0.3" zaxis="0.838671 -0.544639 0"/>
      <site name="laser_20" class="laser" pos="0.3 0 0.3" zaxis="0.866025 -0.500000 0"/>
      <site name="laser_21" class="laser" pos="0.3 0 0.3" zaxis="0.891007 -0.453990 0"/>
      <site name="laser_22" class="laser" pos="0.3 0 0.3" zaxis="0.913545 -0.406737 0"/>
      <site name="laser_23" class="laser" pos="0.3 0 0.3" zaxis="0.933580 -0.358368 0"/>
      <site name="laser_24" class="laser" pos="0.3 0 0.3" zaxis="0.951057 -0.309017 0"/>
      <site name="laser_25" class="laser" pos="0.3 0 0.3" zaxis="0.965926 -0.258819 0"/>
      <site name="laser_26" class="laser" pos="0.3 0 0.3" zaxis="0.978148 -0.207912 0"/>
      <site name="laser_27" class="laser" pos="0.3 0 0.3" zaxis="0.987688 -0.156434 0"/>
      <site name="laser_28" class="laser" pos="0.3 0 0.3" zaxis="0.994522 -0.104528 0"/>
      <site name="laser_29" class="laser" pos="0.3 0 0.3" zaxis="0.998630 -0.052336 0"/>
      <site name="laser_30" class="laser" pos="0.3 0 0.3" zaxis="1.000000 0.000000 0"/>
      <site name="laser_31" class="laser" pos="0.3 0 0.3" zaxis="0.998630 0.052336 0"/>
      <site name="laser_32" class="laser" pos="0.3 0 0.3" zaxis="0.994522 0.104528 0"/>
      <site name="laser_33" class="laser" pos="0.3 0 0.3" zaxis="0.987688 0.156434 0"/>
      <site name="laser_34" class="laser" pos="0.3 0 0.3" zaxis="0.978148 0.207912 0"/>
      <site name="laser_35" class="laser" pos="0.3 0 0.3" zaxis="0.965926 0.258819 0"/>
      <site name="laser_36" class="laser" pos="0.3 0 0.3" zaxis="0.951057 0.309017 0"/>
      <site name="laser_37" class="laser" pos="0.3 0 0.3" zaxis="0.933580 0.358368 0"/>
      <site name="laser_38" class="laser" pos="0.3 0 0.3" zaxis="0.913545 0.406737 0"/>
      <site name="laser_39" class="laser" pos="0.3 0 0.3" zaxis="0.891007 0.453990 0"/>
      <site name="laser_40" class="laser" pos="0.3 0 0.3" zaxis="0.866025 0.500000 0"/>
      <site name="laser_41" class="laser" pos="0.3 0 0.3" zaxis="0.838671 0.544639 0"/>
      <site name="laser_42" class="laser" pos="0.3 0 0.3" zaxis="0.809017 0.587785 0"/>
      <site name="laser_43" class="laser" pos="0.3 0 0.3" zaxis="0.777146 0.629320 0"/>
      <site name="laser_44" class="laser" pos="0.3 0 0.3" zaxis="0.743145 0.669131 0"/>
      <site name="laser_45" class="laser" pos="0.3 0 0.3" zaxis="0.707107 0.707107 0"/>
      <site name="laser_46" class="laser" pos="0.3 0 0.3" zaxis="0.669131 0.743145 0"/>
      <site name="laser_47" class="laser" pos="0.3 0 0.3" zaxis="0.629320 0.777146 0"/>
      <site name="laser_48" class="laser" pos="0.3 0 0.3" zaxis="0.587785 0.809017 0"/>
      <site name="laser_49" class="laser" pos="0.3 0 0.3" zaxis="0.544639 0.838671 0"/>
      <site name="laser_50" class="laser" pos="0.3 0 0.3" zaxis="0.500000 0.866025 0"/>
      <site name="laser_51" class="laser" pos="0.3 0 0.3" zaxis="0.453990 0.891007 0"/>
      <site name="laser_52" class="laser" pos="0.3 0 0.3" zaxis="0.406737 0.913545 0"/>
      <site name="laser_53" class="laser" pos="0.3 0 0.3" zaxis="0.358368 0.933580 0"/>
      <site name="laser_54" class="laser" pos="0.3 0 0.3" zaxis="0.309017 0.951057 0"/>
      <site name="laser_55" class="laser" pos="0.3 0 0.3" zaxis="0.258819 0.965926 0"/>
      <site name="laser_56" class="laser" pos="0.3 0 0.3" zaxis="0.207912 0.978148 0"/>
      <site name="laser_57" class="laser" pos="0.3 0 0.3" zaxis="0.156434 0.987688 0"/>
      <site name="laser_58" class="laser" pos="0.3 0 0.3" zaxis="0.104528 0.994522 0"/>
      <site name="laser_59" class="laser" pos="0.3 0 0.3" zaxis="0.052336 0.998630 0"/>
      <site name="laser_60" class="laser" pos="0.3 0 0.3" zaxis="0.000000 1.000000 0"/>
      <!-- Torso column behind the arm, carrying the head. -->
      <geom class="visual" type="box" size="0.09 0.14 0.47" pos="-0.12 0 0.86"/>
      <geom class="collision" type="box" size="0.09 0.14 0.47" pos="-0.12 0 0.86"/>
      <!-- Arm pedestal (0.39 .. 0.50) and the arm's base module (0.50 .. 0.61). -->
      <geom class="visual" type="cylinder" size="0.08 0.055" pos="0.10 0 0.445"/>
      <geom class="collision" type="cylinder" size="0.08 0.055" pos="0.10 0 0.445"/>
      <geom class="module" type="cylinder" size="0.065 0.055" pos="0.10 0 0.555"/>
      <geom class="collision" type="cylinder" size="0.065 0.055" pos="0.10 0 0.555"/>

      <!-- Head: pan at the column's top (1.33), tilt 0.07 above; positive tilt looks down. -->
      <body name="head_pan_link" pos="-0.10 0 1.35">
        <inertial mass="1.0" pos="0 0 0.02" diaginertia="0.003 0.003 0.003"/>
        <joint name="head_pan" class="head" axis="0 0 1" range="-2.5 2.5"/>
        <geom class="dark" type="cylinder" size="0.04 0.02" pos="0 0 0.02"/>
        <body name="head_tilt_link" pos="0 0 0.07">
          <inertial mass="1.5" pos="0.02 0 0" diaginertia="0.005 0.004 0.005"/>
          <joint name="head_tilt" class="head" axis="0 1 0" range="-0.8 1.2"/>
          <geom class="dark" type="box" size="0.04 0.1 0.03" pos="0.02 0 0"/>
          <geom class="collision" type="box" size="0.04 0.1 0.03" pos="0.02 0 0"/>
          <geom class="dark" type="cylinder" size="0.015 0.01" pos="0.065 0.06 0" zaxis="1 0 0"/>
          <geom class="dark" type="cylinder" size="0.015 0.01" pos="0.065 -0.06 0" zaxis="1 0 0"/>
          <!-- Cameras look along their -z: xyaxes puts image right at -y, image up at +z. -->
          <camera name="stereo_left" pos="0.075 0.06 0" xyaxes="0 -1 0 0 0 1" fovy="45"/>
          <camera name="stereo_right" pos="0.075 -0.06 0" xyaxes="0 -1 0 0 0 1" fovy="45"/>
        </body>
      </body>

      <!-- The arm: link bodies at the joint axes (LWR 4+ offsets). -->
      <body name="link1" pos="0.10 0 0.61" gravcomp="1">
        <inertial mass="6" pos="0 0 0.1" diaginertia="0.05 0.05 0.015"/>
        <joint name="a1" class="a_big" axis="0 0 1"/>
        <geom class="module" type="capsule" size="0.06" fromto="0 0 0.02 0 0 0.2005"/>
        <geom class="collision" type="capsule" size="0.06" fromto="0 0 0.02 0 0 0.2005"/>
        <body name="link2" pos="0 0 0.2005" gravcomp="1">
          <inertial mass="6" pos="0 0 0.1" diaginertia="0.05 0.05 0.015"/>
          <joint name="a2" class="a_big_bend" axis="0 -1 0"/>
          <geom class="module" type="capsule" size="0.06" fromto="0 0 0 0 0 0.2"/>
          <geom class="collision" type="capsule" size="0.06" fromto="0 0 0 0 0 0.2"/>
          <body name="link3" pos="0 0 0.2" gravcomp="1">
            <inertial mass="5" pos="0 0 0.1" diaginertia="0.04 0.04 0.01"/>
            <joint name="a3" class="a_mid" axis="0 0 1"/>
            <geom class="module" type="capsule" size="0.055" fromto="0 0 0 0 0 0.2"/>
            <geom class="collision" type="capsule" size="0.055" fromto="0 0 0 0 0 0.2"/>
            <body name="link4" pos="0 0 0.2" gravcomp="1">
              <inertial mass="5" pos="0 0 0.1" diaginertia="0.04 0.04 0.01"/>
              <joint name="a4" class="a_mid_bend" axis="0 1 0"/>
              <geom class="module" type="capsule" size="0.055" fromto="0 0 0 0 0 0.2"/>
              <geom class="collision" type="capsule" size="0.055" fromto="0 0 0 0 0 0.2"/>
              <body name="link5" pos="0 0 0.2" gravcomp="1">
                <inertial mass="4" pos="0 0 0.09" diaginertia="0.03 0.03 0.008"/>
                <joint name="a5" class="a_roll5" axis="0 0 1"/>
                <geom class="module" type="capsule" size="0.05" fromto="0 0 0 0 0 0.19"/>
                <geom class="collision" type="capsule" size="0.05" fromto="0 0 0 0 0 0.15"/>
                <body name="link6" pos="0 0 0.19" gravcomp="1">
                  <inertial mass="3.5" pos="0 0 0" diaginertia="0.01 0.01 0.008"/>
                  <joint name="a6" class="a_wrist" axis="0 -1 0"/>
                  <geom class="module" type="sphere" size="0.05"/>
                  <geom class="collision" type="sphere" size="0.05"/>
                  <body name="link7" pos="0 0 0" gravcomp="1">
                    <inertial mass="1.5" pos="0 0 0.05" diaginertia="0.003 0.003 0.002"/>
                    <joint name="a7" class="a_wrist_roll" axis="0 0 1"/>
                    <geom class="dark" type="cylinder" size="0.04 0.014" pos="0 0 0.064"/>
                    <geom class="collision" type="cylinder" size="0.04 0.014" pos="0 0 0.064"/>
                    <!-- Flange, 0.078 m past the wrist: the hand mounts here, z out. -->
                    <site name="attachment_site" pos="0 0 0.078"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="base_link" body2="link1"/>
    <exclude body1="base_link" body2="link2"/>
    <exclude body1="link1" body2="link3"/>
    <exclude body1="link3" body2="link5"/>
    <exclude body1="link4" body2="link6"/>
    <exclude body1="link5" body2="link7"/>
  </contact>

  <actuator>
    <position name="a1" class="a_big" joint="a1"/>
    <position name="a2" class="a_big_bend" joint="a2"/>
    <position name="a3" class="a_mid" joint="a3"/>
    <position name="a4" class="a_mid_bend" joint="a4"/>
    <position name="a5" class="a_roll5" joint="a5"/>
    <position name="a6" class="a_wrist" joint="a6"/>
    <position name="a7" class="a_wrist_roll" joint="a7"/>
    <position name="head_pan" class="head" joint="head_pan"/>
    <position name="head_tilt" class="head" joint="head_tilt"/>
  </actuator>
</mujoco>
