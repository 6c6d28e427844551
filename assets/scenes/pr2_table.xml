<!--
  PR2 work scene: the floor is the plane z = 0, the robot's base footprint at the origin facing +x,
  and an ordinary table in front of it (top surface 0.75 m high, as in the PR2 experiments, which
  used normal furniture). The 0.6 x 1.2 m top spans x 0.35..0.95 m: its near edge is 2.5 cm in
  front of the 0.65 m base (the legs stand 5 cm in from the corners, clear of the base). Pointing
  down 0.25 m above the top, a PR2 hand reaches about 5 cm past the table centre (0.65, 0). The
  scene-level simulation options live here (DESIGN.md §6: robot and object files carry none).
  The robot, its grippers and objects are attached with dm_control.mjcf.
-->
<mujoco model="pr2_table">
  <compiler angle="radian" autolimits="true"/>
  <!-- implicitfast + elliptic cones + impratio 10: held objects creep ~35 um/s instead of ~500. -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <size memory="20M"/>
  <statistic center="0.4 0 0.8" extent="1.5"/>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
    <quality shadowsize="2048"/>
    <global offwidth="1280" offheight="960" azimuth="150" elevation="-25"/>
  </visual>

  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.32 0.34 0.36" rgb2="0.28 0.3 0.32"
             width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
    <material name="table" rgba="0.62 0.5 0.38 1" specular="0.05"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.6 -0.8 2.6" dir="0 0.3 -1" diffuse="0.4 0.4 0.4" specular="0 0 0"
           castshadow="false"/>
    <!-- The floor catches dropped objects: it collides (bit 1). -->
    <geom name="floor" type="plane" size="4 4 0.05" material="floor" contype="1" conaffinity="1"/>
    <!-- contype/conaffinity 3: the table touches robots/objects (bit 1) and particles (bit 2). -->
    <body name="table">
      <geom name="table_top" type="box" size="0.3 0.6 0.02" pos="0.65 0 0.73" material="table"
            contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
      <!-- Legs 5 cm in from the corners, 0.71 m long (floor to the underside of the top). -->
      <geom name="leg_fl" type="box" size="0.025 0.025 0.355" pos="0.9 0.55 0.355" material="table"/>
      <geom name="leg_fr" type="box" size="0.025 0.025 0.355" pos="0.9 -0.55 0.355" material="table"/>
      <geom name="leg_bl" type="box" size="0.025 0.025 0.355" pos="0.4 0.55 0.355" material="table"/>
      <geom name="leg_br" type="box" size="0.025 0.025 0.355" pos="0.4 -0.55 0.355" material="table"/>
    </body>
    <!-- A viewing camera for videos: front-left, looking back at the robot over the table. -->
    <camera name="front" pos="2.1 0.9 1.6" xyaxes="-0.394 0.919 0 -0.35 -0.15 0.925" fovy="50"/>
  </worldbody>
</mujoco>
