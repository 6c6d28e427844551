<!--
  Mug without a handle: 7 cm across (outer radius 0.035 m), 9 cm tall, 150 g. Ring of 12 wall boxes,
  4 mm thick (outer faces on the 0.035 m polygon, half-width 0.035 tan(pi/12) = 9.4 mm), standing
  on a 6 mm bottom disc. Masses: bottom 0.09 kg, walls 12 x 0.005 = 0.06 kg: most of the mass is
  low, as in a ceramic mug's heavy foot, so it stands and does not tip when something lands in
  it. Wall 0 faces +x, walls 3 and 9 face +-y: a side grasp with the jaws closing along y meets
  two flat faces. Origin at the centre of the bottom face.
-->
<mujoco model="cup">
  <compiler angle="radian"/>
  <default>
    <default class="wall">
      <geom type="box" rgba="0.92 0.9 0.85 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="wall" name="bottom" type="cylinder" size="0.035 0.003" pos="0 0 0.003" mass="0.09"/>
      <geom class="wall" name="wall0" size="0.0020 0.0094 0.0420" pos="0.03300 0.00000 0.0480" quat="1.000000 0.000000 0.000000 0.000000" mass="0.00500"/>
      <geom class="wall" name="wall1" size="0.0020 0.0094 0.0420" pos="0.02858 0.01650 0.0480" quat="0.965926 0.000000 0.000000 0.258819" mass="0.00500"/>
      <geom class="wall" name="wall2" size="0.0020 0.0094 0.0420" pos="0.01650 0.02858 0.0480" quat="0.866025 0.000000 0.000000 0.500000" mass="0.00500"/>
      <geom class="wall" name="wall3" size="0.0020 0.0094 0.0420" pos="0.00000 0.03300 0.0480" quat="0.707107 0.000000 0.000000 0.707107" mass="0.00500"/>
      <geom class="wall" name="wall4" size="0.0020 0.0094 0.0420" pos="-0.01650 0.02858 0.0480" quat="0.500000 0.000000 0.000000 0.866025" mass="0.00500"/>
      <geom class="wall" name="wall5" size="0.0020 0.0094 0.0420" pos="-0.02858 0.01650 0.0480" quat="0.258819 0.000000 0.000000 0.965926" mass="0.00500"/>
      <geom class="wall" name="wall6" size="0.0020 0.0094 0.0420" pos="-0.03300 0.00000 0.0480" quat="0.000000 0.000000 0.000000 1.000000" mass="0.00500"/>
      <geom class="wall" name="wall7" size="0.0020 0.0094 0.0420" pos="-0.02858 -0.01650 0.0480" quat="-0.258819 0.000000 0.000000 0.965926" mass="0.00500"/>
      <geom class="wall" name="wall8" size="0.0020 0.0094 0.0420" pos="-0.01650 -0.02858 0.0480" quat="-0.500000 0.000000 0.000000 0.866025" mass="0.00500"/>
      <geom class="wall" name="wall9" size="0.0020 0.0094 0.0420" pos="-0.00000 -0.03300 0.0480" quat="-0.707107 0.000000 0.000000 0.707107" mass="0.00500"/>
      <geom class="wall" name="wall10" size="0.0020 0.0094 0.0420" pos="0.01650 -0.02858 0.0480" quat="-0.866025 0.000000 0.000000 0.500000" mass="0.00500"/>
      <geom class="wall" name="wall11" size="0.0020 0.0094 0.0420" pos="0.02858 -0.01650 0.0480" quat="-0.965926 0.000000 0.000000 0.258819" mass="0.00500"/>
      <site name="inside" type="cylinder" size="0.031 0.042" pos="0 0 0.048" group="4" rgba="0 0 1 0.2"/>
    </body>
  </worldbody>
</mujoco>
