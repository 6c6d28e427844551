<!-- Open box the block is dropped into: 18 x 18 cm inside, 6 cm walls of 8 mm, 0.8 kg. Origin at the
     centre of its bottom face, so it rests at z = 0. -->
<mujoco model="open_box">
  <compiler angle="radian"/>
  <default>
    <default class="wall">
      <geom type="box" rgba="0.55 0.42 0.3 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="wall" name="bottom" size="0.098 0.098 0.004" pos="0 0 0.004" mass="0.3"/>
      <geom class="wall" name="wall_px" size="0.004 0.098 0.03" pos="0.094 0 0.038" mass="0.125"/>
      <geom class="wall" name="wall_nx" size="0.004 0.098 0.03" pos="-0.094 0 0.038" mass="0.125"/>
      <geom class="wall" name="wall_py" size="0.09 0.004 0.03" pos="0 0.094 0.038" mass="0.125"/>
      <geom class="wall" name="wall_ny" size="0.09 0.004 0.03" pos="0 -0.094 0.038" mass="0.125"/>
      <!-- Marker on a flap outside the +x wall (a printed label), in the camera's view. -->
      <site name="marker" pos="0.125 0 0.005" size="0.002" group="4"/>
      <geom name="flap" type="box" size="0.025 0.025 0.002" pos="0.125 0 0.002" mass="0.01"
            rgba="0.9 0.9 0.9 1" contype="2" conaffinity="2"/>
      <!-- Inside volume: the success predicate checks containment against this site box. -->
      <site name="inside" type="box" size="0.09 0.09 0.03" pos="0 0 0.038" group="4" rgba="0 1 0 0.2"/>
    </body>
  </worldbody>
</mujoco>
