<!--
  Household room of the household suite (Ehrenmann, Zöllner, Rogalla and Dillmann 2002, §6: the
  table-laying experiment in a household setting; §1 names unpacking goods as a similar task).
  Furniture of ordinary sizes (DIN 18022 / EN 1116 kitchen counter 0.90 m high and 0.60 m deep;
  dining table 0.75 m high, EN 1730-class; approx.). lfd_bench/suites/household/room.py holds the
  same numbers as data for the base planner and the laser map, and tests check they agree.

  World frame: the floor is z = 0, the origin at the room's centre, x east, y north. The room's
  inner wall faces are x = +-2.5 m and y = +-2.0 m (5 x 4 m); walls 0.1 m thick, 2.4 m high.
    * counter: along the north wall, x -0.2 .. 1.8, y 1.4 .. 2.0, top 0.90 m; the crockery starts
      on it, and a shallow open tray (0.40 x 0.30 m inside, 4 cm walls) at its east end holds
      the groceries.
    * table (the body `table`): 1.2 x 0.8 m, top 0.75 m, nominally centred at (-0.7, -0.9) with
      its long sides east-west; the task files move it per trial (the scene's fixtures). Two
      chairs stand at its short ends (children of the table, they move with it).
    * cupboard: against the east wall, x 2.05 .. 2.45, y -1.2 .. -0.4: a closed base (0 .. 0.83)
      whose top is the open shelf (board 0.83 .. 0.85), side panels and a back panel up to 1.9 m;
      the groceries go onto the shelf.
  Everything static collides with robots and objects (bit 1) and particles (bit 2).
  The scene-level simulation options live here (robot and object files carry none).
-->
<mujoco model="household_room">
  <compiler angle="radian" autolimits="true"/>
  <!-- implicitfast + elliptic cones + impratio 10: held objects creep little (style notes 2.10). -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <size memory="40M"/>
  <statistic center="0 0 0.8" extent="3.5"/>

  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
    <quality shadowsize="2048"/>
    <global offwidth="1280" offheight="960" azimuth="135" elevation="-35"/>
  </visual>

  <default>
    <default class="furniture">
      <geom type="box" contype="3" conaffinity="3" friction="0.8 0.005 0.0001" material="wood"/>
      <default class="wall">
        <geom material="wall"/>
      </default>
      <default class="counter">
        <geom material="counter"/>
      </default>
    </default>
  </default>

  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.55 0.5 0.45" rgb2="0.5 0.45 0.4"
             width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="10 8"/>
    <material name="wall" rgba="0.88 0.87 0.83 1" specular="0"/>
    <material name="wood" rgba="0.62 0.5 0.38 1" specular="0.05"/>
    <material name="counter" rgba="0.75 0.75 0.78 1" specular="0.1"/>
  </asset>

  <worldbody>
    <light name="ceiling" pos="0 0 2.35" dir="0 0 -1" diffuse="0.5 0.5 0.5" specular="0 0 0"
           castshadow="false"/>
    <geom name="floor" type="plane" size="2.5 2.0 0.05" material="floor" contype="3"
          conaffinity="3"/>

    <body name="walls">
      <geom name="wall_n" class="wall" size="2.6 0.05 1.2" pos="0 2.05 1.2"/>
      <geom name="wall_s" class="wall" size="2.6 0.05 1.2" pos="0 -2.05 1.2"/>
      <geom name="wall_e" class="wall" size="0.05 2.0 1.2" pos="2.55 0 1.2"/>
      <geom name="wall_w" class="wall" size="0.05 2.0 1.2" pos="-2.55 0 1.2"/>
    </body>

    <body name="counter">
      <!-- Cabinet block 0 .. 0.86 under a 4 cm worktop, flush at the front (y = 1.4). -->
      <geom name="counter_base" class="counter" size="1.0 0.3 0.43" pos="0.8 1.7 0.43"/>
      <geom name="counter_top" class="counter" size="1.0 0.3 0.02" pos="0.8 1.7 0.88"/>
      <!-- Grocery tray on the worktop: floor 5 mm, walls 4 cm high, 6 mm thick, inside
           0.40 x 0.30 m centred at (1.45, 1.57). -->
      <body name="tray" pos="1.45 1.57 0.90">
        <geom name="tray_floor" class="furniture" size="0.206 0.156 0.0025" pos="0 0 0.0025"
              rgba="0.72 0.58 0.4 1"/>
        <geom name="tray_n" class="furniture" size="0.206 0.003 0.02" pos="0 0.153 0.02"
              rgba="0.72 0.58 0.4 1"/>
        <geom name="tray_s" class="furniture" size="0.206 0.003 0.02" pos="0 -0.153 0.02"
              rgba="0.72 0.58 0.4 1"/>
        <geom name="tray_e" class="furniture" size="0.003 0.156 0.02" pos="0.203 0 0.02"
              rgba="0.72 0.58 0.4 1"/>
        <geom name="tray_w" class="furniture" size="0.003 0.156 0.02" pos="-0.203 0 0.02"
              rgba="0.72 0.58 0.4 1"/>
      </body>
    </body>

    <body name="table" pos="-0.7 -0.9 0">
      <geom name="table_top" class="furniture" size="0.6 0.4 0.02" pos="0 0 0.73"/>
      <!-- Legs 5 cm in from the corners, floor to the underside of the top. -->
      <geom name="leg_ne" class="furniture" size="0.025 0.025 0.355" pos="0.525 0.325 0.355"/>
      <geom name="leg_nw" class="furniture" size="0.025 0.025 0.355" pos="-0.525 0.325 0.355"/>
      <geom name="leg_se" class="furniture" size="0.025 0.025 0.355" pos="0.525 -0.325 0.355"/>
      <geom name="leg_sw" class="furniture" size="0.025 0.025 0.355" pos="-0.525 -0.325 0.355"/>
      <!-- Chairs at the short ends, 0.45 x 0.45 m, seat 0.45 m, back 0.9 m, 0.1 m off the top. -->
      <body name="chair_e" pos="0.925 0 0">
        <geom name="chair_e_seat" class="furniture" size="0.225 0.225 0.02" pos="0 0 0.45"/>
        <geom name="chair_e_base" class="furniture" size="0.2 0.2 0.215" pos="0 0 0.215"/>
        <geom name="chair_e_back" class="furniture" size="0.02 0.225 0.225" pos="0.205 0 0.695"/>
      </body>
      <body name="chair_w" pos="-0.925 0 0">
        <geom name="chair_w_seat" class="furniture" size="0.225 0.225 0.02" pos="0 0 0.45"/>
        <geom name="chair_w_base" class="furniture" size="0.2 0.2 0.215" pos="0 0 0.215"/>
        <geom name="chair_w_back" class="furniture" size="0.02 0.225 0.225" pos="-0.205 0 0.695"/>
      </body>
    </body>

    <body name="cupboard" pos="2.25 -0.8 0">
      <geom name="cupboard_base" class="furniture" size="0.2 0.4 0.415" pos="0 0 0.415"/>
      <geom name="shelf" class="furniture" size="0.2 0.4 0.01" pos="0 0 0.84"/>
      <geom name="cupboard_side_n" class="furniture" size="0.2 0.01 0.525" pos="0 0.39 1.375"/>
      <geom name="cupboard_side_s" class="furniture" size="0.2 0.01 0.525" pos="0 -0.39 1.375"/>
      <geom name="cupboard_back" class="furniture" size="0.01 0.38 0.525" pos="0.19 0 1.375"/>
    </body>

    <!-- Viewing camera: the north-west corner, looking across the room. -->
    <camera name="front" pos="-2.3 1.8 2.2" xyaxes="-0.693 -0.721 0 0.302 -0.290 0.908" fovy="60"/>
  </worldbody>
</mujoco>
