<!--
  Keyframe-suite work scene (Cui et al. 2024, §5.2): the humanoid dual-arm robot at a desk.

  The world frame IS the paper's dual-arm base frame (§5, Tables 2-7): origin between the
  shoulders, x to the robot's left, -y forward, z up; the robot (robot.py: base_yaw -90 deg,
  its floor origin 1.25 m below the shoulders) faces world -y. A tabulated point (mm) is a world
  point (m) as it stands. The floor is the plane z = -1.25.
  Table: top surface at z = -0.501, so the paper's 4 cm blocks rest with their centres at
  z = -0.481 (Table 6); a 1.2 x 0.6 m top spanning y -0.2..-0.8 (its near edge 0.2 m in front of
  the shoulders, clear of the chest and chassis), x -0.6..0.6. The objects of Table 6 lie 0.43 m
  in front, 0.1-0.18 m to the right of the centre line.
  Scene-level simulation options live here (robot and object files carry none).
-->
<mujoco model="keyframe_table">
  <compiler angle="radian" autolimits="true"/>
  <!-- implicitfast + elliptic cones + impratio 10, as the other scenes. -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <size memory="20M"/>
  <statistic center="0 -0.3 -0.4" extent="1.5"/>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
    <quality shadowsize="2048"/>
    <!-- 1920 x 1080: the head Kinect2's colour image (lfd_bench/perception/features.py). -->
    <global offwidth="1920" offheight="1080" azimuth="120" elevation="-25"/>
  </visual>

  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.32 0.34 0.36" rgb2="0.28 0.3 0.32"
             width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
    <material name="table" rgba="0.93 0.93 0.9 1" specular="0.05"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.4 -0.9 1.4" dir="-0.2 0.3 -1" diffuse="0.45 0.45 0.45"
           specular="0 0 0" castshadow="false"/>
    <geom name="floor" type="plane" pos="0 0 -1.25" size="4 4 0.05" material="floor" contype="1"
          conaffinity="1"/>
    <!-- contype/conaffinity 3: the table touches robots/objects (bit 1) and particles (bit 2). -->
    <body name="table">
      <geom name="table_top" type="box" size="0.6 0.3 0.02" pos="0 -0.5 -0.521" material="table"
            contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
      <!-- Legs 5 cm in from the corners, floor to the underside of the top (0.709 m). -->
      <geom name="leg_fl" type="box" size="0.025 0.025 0.3545" pos="0.55 -0.75 -0.8955" material="table"/>
      <geom name="leg_fr" type="box" size="0.025 0.025 0.3545" pos="-0.55 -0.75 -0.8955" material="table"/>
      <geom name="leg_bl" type="box" size="0.025 0.025 0.3545" pos="0.55 -0.25 -0.8955" material="table"/>
      <geom name="leg_br" type="box" size="0.025 0.025 0.3545" pos="-0.55 -0.25 -0.8955" material="table"/>
    </body>
    <!-- A viewing camera for videos: in front, to the robot's right, looking back at it. -->
    <camera name="front" pos="-1.1 -1.9 0.3" xyaxes="0.866 -0.5 0 0.16 0.28 0.946" fovy="50"/>
  </worldbody>
</mujoco>
