<!--
  Drinking glass: 9 cm inner diameter, 11 cm tall, 300 g (thick bottom keeps it standing while water
  lands in it). Ring of 12 wall boxes, 5 mm thick. Origin at the centre of the bottom face.
-->
<mujoco model="glass">
  <compiler angle="radian"/>
  <default>
    <default class="wall">
      <geom type="box" rgba="0.8 0.9 0.95 0.45" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="wall" name="bottom" type="cylinder" size="0.05 0.005" pos="0 0 0.005" mass="0.2"/>
      <geom class="wall" name="wall0" size="0.0025 0.0131 0.0500" pos="0.04750 0.00000 0.0600" quat="1.000000 0 0 0.000000" mass="0.0083"/>
      <geom class="wall" name="wall1" size="0.0025 0.0131 0.0500" pos="0.04114 0.02375 0.0600" quat="0.965926 0 0 0.258819" mass="0.0083"/>
      <geom class="wall" name="wall2" size="0.0025 0.0131 0.0500" pos="0.02375 0.04114 0.0600" quat="0.866025 0 0 0.500000" mass="0.0083"/>
      <geom class="wall" name="wall3" size="0.0025 0.0131 0.0500" pos="0.00000 0.04750 0.0600" quat="0.707107 0 0 0.707107" mass="0.0083"/>
      <geom class="wall" name="wall4" size="0.0025 0.0131 0.0500" pos="-0.02375 0.04114 0.0600" quat="0.500000 0 0 0.866025" mass="0.0083"/>
      <geom class="wall" name="wall5" size="0.0025 0.0131 0.0500" pos="-0.04114 0.02375 0.0600" quat="0.258819 0 0 0.965926" mass="0.0083"/>
      <geom class="wall" name="wall6" size="0.0025 0.0131 0.0500" pos="-0.04750 0.00000 0.0600" quat="0.000000 0 0 1.000000" mass="0.0083"/>
      <geom class="wall" name="wall7" size="0.0025 0.0131 0.0500" pos="-0.04114 -0.02375 0.0600" quat="-0.258819 0 0 0.965926" mass="0.0083"/>
      <geom class="wall" name="wall8" size="0.0025 0.0131 0.0500" pos="-0.02375 -0.04114 0.0600" quat="-0.500000 0 0 0.866025" mass="0.0083"/>
      <geom class="wall" name="wall9" size="0.0025 0.0131 0.0500" pos="-0.00000 -0.04750 0.0600" quat="-0.707107 0 0 0.707107" mass="0.0083"/>
      <geom class="wall" name="wall10" size="0.0025 0.0131 0.0500" pos="0.02375 -0.04114 0.0600" quat="-0.866025 0 0 0.500000" mass="0.0083"/>
      <geom class="wall" name="wall11" size="0.0025 0.0131 0.0500" pos="0.04114 -0.02375 0.0600" quat="-0.965926 0 0 0.258819" mass="0.0083"/>
      <site name="marker" pos="0 -0.08 0.1115" size="0.002" group="4"/>
      <geom name="flap" type="box" size="0.022 0.022 0.0015" pos="0 -0.073 0.11" mass="0.002"
            rgba="0.9 0.9 0.9 1" contype="0" conaffinity="0"/>
      <site name="inside" type="cylinder" size="0.045 0.06" pos="0 0 0.07" group="4" rgba="0 0 1 0.2"/>
    </body>
  </worldbody>
</mujoco>
