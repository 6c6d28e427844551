<!--
  PR2-style mobile manipulator (Willow Garage PR2) built from MuJoCo primitives: base, torso lift,
  pan/tilt head with an RGB-D camera, and two 7-DoF arms with an `attachment_site` at each wrist
  (`left_attachment_site`, `right_attachment_site`) where pr2_gripper.xml is attached by the
  scene composer (dm_control.mjcf). No grippers, keyframes or <option> in this file: keyframes
  are built per scene after composition, options live in scene files.

  Kinematics, joint limits, efforts, URDF damping and link inertials: the PR2 URDF
  (PR2/pr2_common pr2_description, robots/pr2.urdf.xacro; torso_v0, head_v0, shoulder_v0,
  upper_arm_v0, forearm_v0). Body frames are the URDF link frames (x forward, z up at zero), so
  joint values mean what they mean on the real robot. Links joined by fixed URDF joints
  (upper_arm_roll + upper_arm, forearm_roll + forearm) are merged into one body each.
  Position gains kp: the PR2's own controllers (PR2/pr2_robot pr2_controller_configuration:
  pr2_arm_controllers.yaml, pr2_head_controller.yaml, pr2_torso_controller.yaml). The PR2's arm
  d gains (18/10/6/4/6/4/4 N m s/rad) leave these servos at a damping ratio of ~0.2 here; kv is
  raised so that each arm servo is about critically damped (2 sqrt(kp M_ii), M_ii the joint's
  inertia incl. armature in the home pose, less the URDF damping, which is kept as joint
  damping). Head and torso keep the PR2's d gains.
  Armature (arm): reflected rotor inertia, estimated as reduction^2 x ~1e-5 kg m^2 with the URDF
  transmission reductions (shoulder 63/62, upper-arm roll 33, elbow 36, forearm roll 91, wrist
  60); not measured, rounded. Head and torso: nominal values (0.01 kg m^2, 1 kg), as their
  motion is slow and their inertia large.
  gravcomp="1" on every body above the base: the PR2's arms are passively counterbalanced by
  springs (so gravity never loads the 30 N m / 10 N m motors: actuatorgravcomp stays false), the
  torso rides a non-backdrivable ball screw (URDF reduction 47641 rad/m), and the head servo
  holds the camera still.
-->
<mujoco model="pr2">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="pr2">
      <joint armature="0.04"/>
      <position inheritrange="1"/>
      <!-- Torso: URDF effort 10000 N and damping 20000; PR2 torso controller p 1e7, d 1e6. -->
      <default class="torso_lift">
        <joint type="slide" axis="0 0 1" damping="20000" armature="1"/>
        <position kp="1e7" kv="1e6" forcerange="-10000 10000"/>
      </default>
      <!-- Head: URDF efforts 2.645 / 18 N m, damping 0.5 / 10; PR2 head controller p 25 / 49.6,
           d 2 / 1.6. -->
      <default class="head_pan">
        <joint damping="0.5" armature="0.01"/>
        <position kp="25" kv="2" forcerange="-2.645 2.645"/>
      </default>
      <default class="head_tilt">
        <joint damping="10" armature="0.01"/>
        <position kp="49.6" kv="1.6" forcerange="-18 18"/>
      </default>
      <!-- Arm: URDF effort 30 N m (shoulder, upper arm, elbow, forearm roll) and 10 N m (wrist). -->
      <default class="shoulder_pan">
        <joint damping="10"/>
        <position kp="2400" kv="150" forcerange="-30 30"/>
      </default>
      <default class="shoulder_lift">
        <joint damping="10"/>
        <position kp="1200" kv="75" forcerange="-30 30"/>
      </default>
      <default class="upper_arm_roll">
        <joint damping="0.1" armature="0.01"/>
        <position kp="1000" kv="35" forcerange="-30 30"/>
      </default>
      <default class="elbow_flex">
        <joint damping="1" armature="0.013"/>
        <position kp="700" kv="27" forcerange="-30 30"/>
      </default>
      <!-- Forearm and wrist roll are continuous joints on the PR2. Here they stop at +-2 turns,
           and their servos' range is the same, so the planner (which keeps inside joint ranges)
           never plans a set-point the servo would clamp: a pour that rolls the wrist past one
           turn from zero is planned and followed. -->
      <default class="forearm_roll">
        <joint damping="0.1" armature="0.08" range="-12.5664 12.5664"/>
        <position kp="300" kv="10" forcerange="-30 30"/>
      </default>
      <default class="wrist_flex">
        <joint damping="0.1" armature="0.036"/>
        <position kp="300" kv="8" forcerange="-10 10"/>
      </default>
      <default class="wrist_roll">
        <joint damping="0.1" armature="0.036" range="-12.5664 12.5664"/>
        <position kp="300" kv="7" forcerange="-10 10"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" mass="0" rgba="0.82 0.82 0.84 1"/>
        <default class="joint_cap">
          <geom rgba="0.35 0.36 0.4 1"/>
        </default>
        <default class="sensor_visual">
          <geom rgba="0.08 0.08 0.08 1"/>
        </default>
      </default>
      <default class="collision">
        <geom group="3" mass="0" contype="1" conaffinity="1"/>
      </default>
      <site size="0.005" group="4" rgba="1 0 0 1"/>
    </default>
  </default>

  <worldbody>
    <!--
      base_link, 0.051 m above the floor (URDF base_footprint_joint). Fixed to the world for now.
      A mobile base goes here: give base_link planar joints (slide x, slide y, hinge z about its
      origin) with position actuators kp 1e6 / kv 5e4 (x, y) and 5e4 / 1e3 (yaw), as the TidyBot
      base in mink's examples (style notes 2.9); the upper body needs no change.
    -->
    <body name="base_link" pos="0 0 0.051" childclass="pr2">
      <inertial mass="116" pos="-0.061 0 0.1465" diaginertia="5.652 5.669 3.683"/>
      <!-- 0.65 x 0.65 m footprint, 0.23 m tall body above the casters. -->
      <geom class="visual" type="box" size="0.325 0.325 0.115" pos="0 0 0.14" rgba="0.9 0.9 0.9 1"/>
      <geom class="collision" type="box" size="0.325 0.325 0.115" pos="0 0 0.14"/>
      <!-- Casters at (+-0.2246, +-0.2246); wheel radius 0.074792. -->
      <geom class="joint_cap" type="cylinder" size="0.0748 0.04" pos="0.2246 0.2246 0.0282"
            quat="0.7071068 0.7071068 0 0"/>
      <geom class="joint_cap" type="cylinder" size="0.0748 0.04" pos="0.2246 -0.2246 0.0282"
            quat="0.7071068 0.7071068 0 0"/>
      <geom class="joint_cap" type="cylinder" size="0.0748 0.04" pos="-0.2246 0.2246 0.0282"
            quat="0.7071068 0.7071068 0 0"/>
      <geom class="joint_cap" type="cylinder" size="0.0748 0.04" pos="-0.2246 -0.2246 0.0282"
            quat="0.7071068 0.7071068 0 0"/>
      <!-- Fixed spine the torso slides on; narrower (y) than the shoulders' inner faces. -->
      <geom class="visual" type="box" size="0.1 0.09 0.3" pos="-0.15 0 0.55"/>
      <geom class="collision" type="box" size="0.1 0.09 0.3" pos="-0.15 0 0.55"/>
      <!-- Base laser (URDF base_laser_joint), for looks. -->
      <geom class="sensor_visual" type="box" size="0.03 0.03 0.035" pos="0.275 0 0.252"/>

      <!-- Torso lift: prismatic 0..0.33 m at (-0.05, 0, 0.739675) on the base. -->
      <body name="torso_lift_link" pos="-0.05 0 0.739675" gravcomp="1">
        <inertial mass="36.248046" pos="-0.1 0 -0.0885"
                  fullinertia="2.7717 2.5100 0.52643 0.0042845 -0.16042 0.029664"/>
        <joint name="torso_lift" class="torso_lift" range="0 0.33"/>
        <geom class="visual" type="box" size="0.14 0.1 0.28" pos="-0.1 0 0.05"/>
        <geom class="collision" type="box" size="0.14 0.1 0.28" pos="-0.1 0 0.05"/>

        <!-- Head pan at (-0.01707, 0, 0.38145) of the torso lift link, tilt 0.068 m in front. -->
        <body name="head_pan_link" pos="-0.01707 0 0.38145" gravcomp="1">
          <inertial mass="6.339" pos="0.010907 0.031693 0.090507"
                    fullinertia="0.032498 0.046546 0.057653 0.00063604 0.0025852 -0.0024534"/>
          <joint name="head_pan" class="head_pan" axis="0 0 1" range="-3.007 3.007"/>
          <geom class="joint_cap" type="cylinder" size="0.05 0.03" pos="0 0 -0.02"/>
          <body name="head_tilt_link" pos="0.068 0 0" gravcomp="1">
            <inertial mass="4.479" pos="0.001716 -0.019556 0.055002"
                      fullinertia="0.024223 0.054723 0.067306 0.00062064 -0.000096910 0.002797"/>
            <!-- Positive tilt looks down. -->
            <joint name="head_tilt" class="head_tilt" axis="0 1 0" range="-0.471238 1.39626"/>
            <geom class="visual" type="box" size="0.07 0.14 0.06" pos="0.02 0 0.04"/>
            <geom class="collision" type="box" size="0.07 0.14 0.06" pos="0.02 0 0.04"/>
            <geom class="sensor_visual" type="box" size="0.01 0.12 0.02" pos="0.095 0 0.06"/>
            <!--
              Kinect-class RGB-D sensor on the head-top mount. The URDF chain head_plate_frame ->
              head_mount -> head_mount_kinect puts it ~0.034 m forward and ~0.2 m above the tilt
              axis; it is centred on the head here. fovy 43: the Kinect's 57 x 43 deg field of
              view (640 x 480). MuJoCo cameras look along their -z: xyaxes makes that the head's +x.
            -->
            <geom class="sensor_visual" type="box" size="0.03 0.14 0.02" pos="0.03 0 0.19"/>
            <geom class="visual" type="box" size="0.02 0.02 0.035" pos="0.01 0 0.135"/>
            <camera name="head_rgbd" pos="0.065 0 0.19" xyaxes="0 -1 0 0 0 1" fovy="43"
                    resolution="640 480"/>
          </body>
        </body>

        <!-- Shoulders at (0, +-0.188, 0) of the torso lift link; shoulder lift 0.1 m out. -->
        <!-- Left arm (PR2 reflect = +1). -->
        <body name="l_shoulder_pan_link" pos="0 0.188 0" gravcomp="1">
          <inertial mass="25.799322" pos="-0.001201 0.024513 -0.098231"
                    fullinertia="0.86618 0.87422 0.27354 -0.060865 -0.12118 -0.058866"/>
          <joint name="l_shoulder_pan" class="shoulder_pan" axis="0 0 1" range="-0.7146 2.2854"/>
          <!-- Shoulder housing: it hangs below the pan axis (the link's COM is 0.098 m down). -->
          <geom class="visual" type="cylinder" size="0.09 0.14" pos="0 0 -0.06"/>
          <geom class="collision" type="cylinder" size="0.09 0.14" pos="0 0 -0.06"/>
          <geom class="visual" type="box" size="0.05 0.06 0.06" pos="0.06 0 0"/>
          <body name="l_shoulder_lift_link" pos="0.1 0 0" gravcomp="1">
            <inertial mass="2.74988" pos="0.02195 -0.02664 -0.03127"
                      fullinertia="0.021056 0.021272 0.019758 0.004967 -0.001948 0.0011043"/>
            <joint name="l_shoulder_lift" class="shoulder_lift" axis="0 1 0" range="-0.5236 1.3963"/>
            <geom class="joint_cap" type="cylinder" size="0.065 0.065" quat="0.7071068 0.7071068 0 0"/>
            <!-- Upper-arm roll and the upper arm share a frame (fixed URDF joint): one body. -->
            <body name="l_upper_arm_link" gravcomp="1">
              <inertial mass="6.01769" pos="0.21405 0.01658 -0.00057"
                        fullinertia="0.015306 0.074737 0.076016 -0.0033932 0.00060765 -0.00019954"/>
              <joint name="l_upper_arm_roll" class="upper_arm_roll" axis="1 0 0" range="-0.80 3.90"/>
              <geom class="visual" type="capsule" size="0.055" fromto="0.06 0 0 0.34 0 0"/>
              <geom class="collision" type="capsule" size="0.055" fromto="0.12 0 0 0.32 0 0"/>
              <!-- Elbow flex 0.4 m from the upper-arm roll axis (PR2 upper arm length). -->
              <body name="l_elbow_flex_link" pos="0.4 0 0" gravcomp="1">
                <inertial mass="1.90327" pos="0.01014 0.00032 -0.01211"
                          fullinertia="0.0034654 0.0044161 0.0035916 0.00004067 0.00043172 -0.00003969"/>
                <joint name="l_elbow_flex" class="elbow_flex" axis="0 1 0" range="-2.3213 0"/>
                <geom class="joint_cap" type="cylinder" size="0.05 0.055" quat="0.7071068 0.7071068 0 0"/>
                <!-- Forearm roll and the forearm share a frame: one body. -->
                <body name="l_forearm_link" gravcomp="1">
                  <inertial mass="2.57968" pos="0.18791 -0.00017 -0.00912"
                            fullinertia="0.0036486 0.015077 0.016593 0.00005216 0.00071535 -0.00001311"/>
                  <joint name="l_forearm_roll" class="forearm_roll" axis="1 0 0"/>
                  <geom class="visual" type="capsule" size="0.045" fromto="0.04 0 0 0.27 0 0"/>
                  <!-- Ends 0.1 m short of the wrist so the hand never meets it at full wrist flex. -->
                  <geom class="collision" type="capsule" size="0.045" fromto="0.06 0 0 0.22 0 0"/>
                  <!-- Wrist flex 0.321 m from the forearm roll axis (PR2 forearm length). -->
                  <body name="l_wrist_flex_link" pos="0.321 0 0" gravcomp="1">
                    <inertial mass="0.61402" pos="-0.00157 0 -0.00075"
                              fullinertia="0.00065166 0.00019824 0.0006445 0 0.000003 0"/>
                    <joint name="l_wrist_flex" class="wrist_flex" axis="0 1 0" range="-2.18 0"/>
                    <geom class="joint_cap" type="cylinder" size="0.035 0.04" quat="0.7071068 0.7071068 0 0"/>
                    <body name="l_wrist_roll_link" gravcomp="1">
                      <!-- The URDF's 0.1 kg here is a placeholder ("wrist roll masses are on
                           gripper_palm"); the attached gripper carries the hand's mass. -->
                      <inertial mass="0.01" pos="0 0 0" diaginertia="1e-5 1e-5 1e-5"/>
                      <joint name="l_wrist_roll" class="wrist_roll" axis="1 0 0"/>
                      <geom class="joint_cap" type="cylinder" size="0.035 0.012" pos="0.012 0 0"
                            quat="0.7071068 0 0.7071068 0"/>
                      <!-- Gripper mount: z along the palm's x (the tool axis), x along the palm's y
                           (the PR2 fingers sit at +-y of the palm, so the jaws close along it). -->
                      <site name="left_attachment_site" xyaxes="0 1 0 0 0 1"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
        <!-- Right arm (PR2 reflect = -1). -->
        <body name="r_shoulder_pan_link" pos="0 -0.188 0" gravcomp="1">
          <inertial mass="25.799322" pos="-0.001201 0.024513 -0.098231"
                    fullinertia="0.86618 0.87422 0.27354 -0.060865 -0.12118 -0.058866"/>
          <joint name="r_shoulder_pan" class="shoulder_pan" axis="0 0 1" range="-2.2854 0.7146"/>
          <!-- Shoulder housing: it hangs below the pan axis (the link's COM is 0.098 m down). -->
          <geom class="visual" type="cylinder" size="0.09 0.14" pos="0 0 -0.06"/>
          <geom class="collision" type="cylinder" size="0.09 0.14" pos="0 0 -0.06"/>
          <geom class="visual" type="box" size="0.05 0.06 0.06" pos="0.06 0 0"/>
          <body name="r_shoulder_lift_link" pos="0.1 0 0" gravcomp="1">
            <inertial mass="2.74988" pos="0.02195 -0.02664 -0.03127"
                      fullinertia="0.021056 0.021272 0.019758 0.004967 -0.001948 0.0011043"/>
            <joint name="r_shoulder_lift" class="shoulder_lift" axis="0 1 0" range="-0.5236 1.3963"/>
            <geom class="joint_cap" type="cylinder" size="0.065 0.065" quat="0.7071068 0.7071068 0 0"/>
            <!-- Upper-arm roll and the upper arm share a frame (fixed URDF joint): one body. -->
            <body name="r_upper_arm_link" gravcomp="1">
              <inertial mass="6.01769" pos="0.21398 -0.01621 -0.0002"
                        fullinertia="0.015377 0.074737 0.076088 0.0037571 -0.00070853 -0.00017936"/>
              <joint name="r_upper_arm_roll" class="upper_arm_roll" axis="1 0 0" range="-3.90 0.80"/>
              <geom class="visual" type="capsule" size="0.055" fromto="0.06 0 0 0.34 0 0"/>
              <geom class="collision" type="capsule" size="0.055" fromto="0.12 0 0 0.32 0 0"/>
              <!-- Elbow flex 0.4 m from the upper-arm roll axis (PR2 upper arm length). -->
              <body name="r_elbow_flex_link" pos="0.4 0 0" gravcomp="1">
                <inertial mass="1.90327" pos="0.01014 0.00032 -0.01211"
                          fullinertia="0.0034654 0.0044161 0.0035916 0.00004067 0.00043172 -0.00003969"/>
                <joint name="r_elbow_flex" class="elbow_flex" axis="0 1 0" range="-2.3213 0"/>
                <geom class="joint_cap" type="cylinder" size="0.05 0.055" quat="0.7071068 0.7071068 0 0"/>
                <!-- Forearm roll and the forearm share a frame: one body. -->
                <body name="r_forearm_link" gravcomp="1">
                  <inertial mass="2.57968" pos="0.18791 -0.00017 -0.00912"
                            fullinertia="0.0036486 0.015077 0.016593 0.00005216 0.00071535 -0.00001311"/>
                  <joint name="r_forearm_roll" class="forearm_roll" axis="1 0 0"/>
                  <geom class="visual" type="capsule" size="0.045" fromto="0.04 0 0 0.27 0 0"/>
                  <!-- Ends 0.1 m short of the wrist so the hand never meets it at full wrist flex. -->
                  <geom class="collision" type="capsule" size="0.045" fromto="0.06 0 0 0.22 0 0"/>
                  <!-- Wrist flex 0.321 m from the forearm roll axis (PR2 forearm length). -->
                  <body name="r_wrist_flex_link" pos="0.321 0 0" gravcomp="1">
                    <inertial mass="0.61402" pos="-0.00157 0 -0.00075"
                              fullinertia="0.00065166 0.00019824 0.0006445 0 0.000003 0"/>
                    <joint name="r_wrist_flex" class="wrist_flex" axis="0 1 0" range="-2.18 0"/>
                    <geom class="joint_cap" type="cylinder" size="0.035 0.04" quat="0.7071068 0.7071068 0 0"/>
                    <body name="r_wrist_roll_link" gravcomp="1">
                      <!-- The URDF's 0.1 kg here is a placeholder ("wrist roll masses are on
                           gripper_palm"); the attached gripper carries the hand's mass. -->
                      <inertial mass="0.01" pos="0 0 0" diaginertia="1e-5 1e-5 1e-5"/>
                      <joint name="r_wrist_roll" class="wrist_roll" axis="1 0 0"/>
                      <geom class="joint_cap" type="cylinder" size="0.035 0.012" pos="0.012 0 0"
                            quat="0.7071068 0 0.7071068 0"/>
                      <!-- Gripper mount: z along the palm's x (the tool axis), x along the palm's y
                           (the PR2 fingers sit at +-y of the palm, so the jaws close along it). -->
                      <site name="right_attachment_site" xyaxes="0 1 0 0 0 1"/>
                    </body>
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
    <!-- Neighbours across a zero-length link (shoulder lift, elbow flex), and the head on the
         torso it sits on. -->
    <exclude body1="l_shoulder_pan_link" body2="l_upper_arm_link"/>
    <exclude body1="l_upper_arm_link" body2="l_forearm_link"/>
    <exclude body1="r_shoulder_pan_link" body2="r_upper_arm_link"/>
    <exclude body1="r_upper_arm_link" body2="r_forearm_link"/>
    <exclude body1="torso_lift_link" body2="head_tilt_link"/>
    <!-- The base is welded to the world, so MuJoCo's parent-child filter does not apply to it. -->
    <exclude body1="base_link" body2="torso_lift_link"/>
  </contact>

  <actuator>
    <position class="torso_lift" name="torso_lift" joint="torso_lift"/>
    <position class="head_pan" name="head_pan" joint="head_pan"/>
    <position class="head_tilt" name="head_tilt" joint="head_tilt"/>
    <position class="shoulder_pan" name="l_shoulder_pan" joint="l_shoulder_pan"/>
    <position class="shoulder_lift" name="l_shoulder_lift" joint="l_shoulder_lift"/>
    <position class="upper_arm_roll" name="l_upper_arm_roll" joint="l_upper_arm_roll"/>
    <position class="elbow_flex" name="l_elbow_flex" joint="l_elbow_flex"/>
    <position class="forearm_roll" name="l_forearm_roll" joint="l_forearm_roll"/>
    <position class="wrist_flex" name="l_wrist_flex" joint="l_wrist_flex"/>
    <position class="wrist_roll" name="l_wrist_roll" joint="l_wrist_roll"/>
    <position class="shoulder_pan" name="r_shoulder_pan" joint="r_shoulder_pan"/>
    <position class="shoulder_lift" name="r_shoulder_lift" joint="r_shoulder_lift"/>
    <position class="upper_arm_roll" name="r_upper_arm_roll" joint="r_upper_arm_roll"/>
    <position class="elbow_flex" name="r_elbow_flex" joint="r_elbow_flex"/>
    <position class="forearm_roll" name="r_forearm_roll" joint="r_forearm_roll"/>
    <position class="wrist_flex" name="r_wrist_flex" joint="r_wrist_flex"/>
    <position class="wrist_roll" name="r_wrist_roll" joint="r_wrist_roll"/>
  </actuator>
</mujoco>
