<!--
  Water bottle: an open-mouthed 1.5 l plastic bottle, 6.6 cm across, 26 cm tall, 150 g empty. The wall is a ring
  of 10 boxes (few pieces: particles are costly, DESIGN.md §6), 5 mm thick (thinner walls let fast
  particles tunnel, mujoco #441). Origin at the centre of the bottom face. Wall pieces from the
  ring formula: segment half-width = r tan(pi/n) + 1 mm overlap. Tall enough that the UR5 holds
  it at 15 cm with its tool level and its wrist clear of the table.
-->
<mujoco model="bottle">
  <compiler angle="radian"/>
  <default>
    <default class="wall">
      <geom type="box" rgba="0.55 0.75 0.95 0.55" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="wall" name="bottom" type="cylinder" size="0.033 0.004" pos="0 0 0.004" mass="0.04"/>
      <geom class="wall" name="wall0" size="0.0025 0.0101 0.1260" pos="0.03050 0.00000 0.1340" quat="1.000000 0 0 0.000000" mass="0.011"/>
      <geom class="wall" name="wall1" size="0.0025 0.0101 0.1260" pos="0.02468 0.01793 0.1340" quat="0.951057 0 0 0.309017" mass="0.011"/>
      <geom class="wall" name="wall2" size="0.0025 0.0101 0.1260" pos="0.00943 0.02901 0.1340" quat="0.809017 0 0 0.587785" mass="0.011"/>
      <geom class="wall" name="wall3" size="0.0025 0.0101 0.1260" pos="-0.00943 0.02901 0.1340" quat="0.587785 0 0 0.809017" mass="0.011"/>
      <geom class="wall" name="wall4" size="0.0025 0.0101 0.1260" pos="-0.02468 0.01793 0.1340" quat="0.309017 0 0 0.951057" mass="0.011"/>
      <geom class="wall" name="wall5" size="0.0025 0.0101 0.1260" pos="-0.03050 0.00000 0.1340" quat="0.000000 0 0 1.000000" mass="0.011"/>
      <geom class="wall" name="wall6" size="0.0025 0.0101 0.1260" pos="-0.02468 -0.01793 0.1340" quat="-0.309017 0 0 0.951057" mass="0.011"/>
      <geom class="wall" name="wall7" size="0.0025 0.0101 0.1260" pos="-0.00943 -0.02901 0.1340" quat="-0.587785 0 0 0.809017" mass="0.011"/>
      <geom class="wall" name="wall8" size="0.0025 0.0101 0.1260" pos="0.00943 -0.02901 0.1340" quat="-0.809017 0 0 0.587785" mass="0.011"/>
      <geom class="wall" name="wall9" size="0.0025 0.0101 0.1260" pos="0.02468 -0.01793 0.1340" quat="-0.951057 0 0 0.309017" mass="0.011"/>
      <site name="marker" pos="0 -0.062 0.2605" size="0.002" group="4"/>
      <geom name="flap" type="box" size="0.022 0.022 0.0015" pos="0 -0.055 0.259" mass="0.002"
            rgba="0.9 0.9 0.9 1" contype="0" conaffinity="0"/>
      <site name="mouth" pos="0 0 0.26" size="0.004" group="4"/>
      <site name="inside" type="cylinder" size="0.028 0.126" pos="0 0 0.134" group="4" rgba="0 0 1 0.2"/>
    </body>
  </worldbody>
</mujoco>
