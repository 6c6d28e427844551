<!--
  Work cell: a table whose top surface is the plane z = 0, a fixed calibrated camera looking down at
  it, and the scene-level simulation options (DESIGN.md §6: robot and object files carry none).
  Robots and objects are attached by lfd_bench.sim.scene.
-->
<mujoco model="table_cell">
  <compiler angle="radian" autolimits="true"/>
  <!-- implicitfast + elliptic cones + impratio 10: held objects creep ~35 um/s instead of ~500. -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <size memory="20M"/>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
    <quality shadowsize="2048"/>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.32 0.34 0.36" rgb2="0.28 0.3 0.32"
             width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
    <material name="table" rgba="0.62 0.5 0.38 1" specular="0.05"/>
  </asset>

  <worldbody>
    <!-- Headlight + key light sum below 1, so white marker cells do not clip (ArUco needs edges). -->
    <light name="key" pos="0.4 -0.6 2.2" dir="0 0.25 -1" diffuse="0.3 0.3 0.3" specular="0 0 0"
           castshadow="false"/>
    <geom name="floor" type="plane" size="3 3 0.05" pos="0 0 -0.75" material="floor" contype="0"
          conaffinity="0"/>
    <!-- contype/conaffinity 3: the table touches robots/objects (bit 1) and particles (bit 2). -->
    <body name="table">
      <geom name="table_top" type="box" size="0.6 0.75 0.02" pos="0.35 0 -0.02" material="table"
            contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
      <geom name="table_leg" type="box" size="0.05 0.05 0.355" pos="0.35 0 -0.395" material="table"
            contype="0" conaffinity="0"/>
    </body>
    <!-- Calibrated camera, to the robot's side so the arm at home does not hide the workspace. -->
    <camera name="overhead" pos="0.5 -0.45 0.95" xyaxes="1 0 0 0 0.904 0.428" fovy="50"/>
    <camera name="front" pos="1.6 0 0.9" xyaxes="0 1 0 -0.5 0 0.866" fovy="50"/>
  </worldbody>
</mujoco>
