<!--
  UR5 (CB3) arm built from MuJoCo primitives.

  Kinematics: the URDF joint origins of ros-industrial universal_robot (ur5_robot.urdf), which match
  the DH parameters d1 0.089159, a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823.
  Masses from the same description; inertias are those of the Menagerie UR5e (same link masses).
  Actuators follow the Menagerie UR5e: affine position servos, kp 2000 / kv 400 (joints 1-3,
  150 N m) and kp 500 / kv 100 (joints 4-6, 28 N m), armature 0.1.
  gravcomp="1" stands in for the UR controller's gravity compensation: the real arm holds its pose
  with zero steady-state error and floats in free-drive, and so does this one.
  No <option> here: options belong to scene files (attach() conflicts otherwise).
-->
<mujoco model="ur5">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="ur5">
      <joint axis="0 1 0" range="-6.28319 6.28319" armature="0.1"/>
      <general gaintype="fixed" biastype="affine" ctrlrange="-6.2831 6.2831"/>
      <default class="size3">
        <general gainprm="2000" biasprm="0 -2000 -400" forcerange="-150 150"/>
        <default class="size3_limited">
          <!-- The elbow cannot pass +-pi: the arm collides with itself (universal_robot #265). -->
          <joint range="-3.1415 3.1415"/>
          <general ctrlrange="-3.1415 3.1415"/>
        </default>
      </default>
      <default class="size1">
        <general gainprm="500" biasprm="0 -500 -100" forcerange="-28 28"/>
      </default>
      <default class="visual">
        <geom type="capsule" contype="0" conaffinity="0" group="2" mass="0" rgba="0.7 0.7 0.72 1"/>
        <default class="joint_cap">
          <geom type="cylinder" rgba="0.2 0.45 0.75 1"/>
        </default>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" mass="0" contype="1" conaffinity="1"/>
      </default>
      <site size="0.005" group="4" rgba="1 0 0 1"/>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="ur5">
      <inertial mass="4.0" pos="0 0 0" diaginertia="0.00443333156 0.00443333156 0.0072"/>
      <geom class="visual" type="cylinder" size="0.075 0.04" pos="0 0 0.04" rgba="0.25 0.25 0.28 1"/>
      <body name="shoulder_link" pos="0 0 0.089159" gravcomp="1">
        <inertial mass="3.7" pos="0 0 0" diaginertia="0.0102675 0.0102675 0.00666"/>
        <joint name="shoulder_pan" class="size3" axis="0 0 1"/>
        <geom class="joint_cap" size="0.06 0.075" pos="0 0 0"/>
        <geom class="collision" size="0.06 0.06" pos="0 0 -0.04"/>
        <body name="upper_arm_link" pos="0 0.13585 0" quat="0.7071068 0 0.7071068 0" gravcomp="1">
          <inertial mass="8.393" pos="0 0 0.28" diaginertia="0.226891 0.226891 0.0151074"/>
          <joint name="shoulder_lift" class="size3"/>
          <geom class="joint_cap" size="0.06 0.065" quat="0.7071068 0.7071068 0 0"/>
          <geom class="visual" size="0.05 0.2" pos="0 0 0.2125"/>
          <geom class="collision" size="0.06 0.06" quat="0.7071068 0.7071068 0 0"/>
          <geom class="collision" size="0.05 0.17" pos="0 0 0.2125"/>
          <body name="forearm_link" pos="0 -0.1197 0.425" gravcomp="1">
            <inertial mass="2.275" pos="0 0 0.196125" diaginertia="0.0312168 0.0312168 0.004095"/>
            <joint name="elbow" class="size3_limited"/>
            <geom class="joint_cap" size="0.055 0.06" quat="0.7071068 0.7071068 0 0"/>
            <geom class="visual" size="0.04 0.19" pos="0 0 0.2"/>
            <geom class="collision" size="0.038 0.15" pos="0 0 0.2"/>
            <body name="wrist_1_link" pos="0 0 0.39225" quat="0.7071068 0 0.7071068 0" gravcomp="1">
              <inertial mass="1.219" pos="0 0.093 0" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <joint name="wrist_1" class="size1"/>
              <geom class="joint_cap" size="0.04 0.06" pos="0 0.1 0" quat="0.7071068 0.7071068 0 0"/>
              <geom class="collision" size="0.04 0.05" pos="0 0.1 0" quat="0.7071068 0.7071068 0 0"/>
              <body name="wrist_2_link" pos="0 0.093 0" gravcomp="1">
                <inertial mass="1.219" pos="0 0 0.09465" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="wrist_2" class="size1" axis="0 0 1"/>
                <geom class="joint_cap" size="0.04 0.05" pos="0 0 0.09465"/>
                <geom class="collision" size="0.04 0.04" pos="0 0 0.09465"/>
                <body name="wrist_3_link" pos="0 0 0.09465" gravcomp="1">
                  <inertial mass="0.1879" pos="0 0.06 0" diaginertia="0.0000989 0.0000989 0.0001321"/>
                  <joint name="wrist_3" class="size1"/>
                  <geom class="joint_cap" size="0.04 0.02" pos="0 0.065 0" quat="0.7071068 0.7071068 0 0"
                        rgba="0.25 0.25 0.28 1"/>
                  <!-- Tool flange, 0.0823 along the last link's y axis; site z is the tool axis. -->
                  <site name="attachment_site" pos="0 0.0823 0" quat="0.7071068 -0.7071068 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general class="size3" name="shoulder_pan" joint="shoulder_pan"/>
    <general class="size3" name="shoulder_lift" joint="shoulder_lift"/>
    <general class="size3_limited" name="elbow" joint="elbow"/>
    <general class="size1" name="wrist_1" joint="wrist_1"/>
    <general class="size1" name="wrist_2" joint="wrist_2"/>
    <general class="size1" name="wrist_3" joint="wrist_3"/>
  </actuator>
</mujoco>
