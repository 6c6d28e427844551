<!--
  Open bowl: 14 cm across (outer radius 0.07 m), 5.5 cm tall, 150 g. Straight ring of 16 wall
  boxes, 4 mm thick (outer faces on the 0.07 m polygon, half-width 0.07 tan(pi/16) = 13.9 mm,
  wider than the 11 mm pad half-width so a pad lies flat on one wall), on a 6 mm bottom disc.
  Masses: bottom 0.102 kg, walls 16 x 0.003 = 0.048 kg. Rim grasp: the PR2 gripper comes from
  above with its jaws straddling one wall (closing radially, e.g. along x on wall 0 at
  x = 0.068 m) and pinches the 4 mm wall; the pads (36 mm long along the tool axis) fit above
  the bottom when the pinch is 2 cm below the rim. Origin at the centre of the bottom face.
-->
<mujoco model="bowl">
  <compiler angle="radian"/>
  <default>
    <default class="wall">
      <geom type="box" rgba="0.35 0.55 0.8 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="wall" name="bottom" type="cylinder" size="0.07 0.003" pos="0 0 0.003" mass="0.102"/>
      <geom class="wall" name="wall0" size="0.0020 0.0139 0.0245" pos="0.06800 0.00000 0.0305" quat="1.000000 0.000000 0.000000 0.000000" mass="0.00300"/>
      <geom class="wall" name="wall1" size="0.0020 0.0139 0.0245" pos="0.06282 0.02602 0.0305" quat="0.980785 0.000000 0.000000 0.195090" mass="0.00300"/>
      <geom class="wall" name="wall2" size="0.0020 0.0139 0.0245" pos="0.04808 0.04808 0.0305" quat="0.923880 0.000000 0.000000 0.382683" mass="0.00300"/>
      <geom class="wall" name="wall3" size="0.0020 0.0139 0.0245" pos="0.02602 0.06282 0.0305" quat="0.831470 0.000000 0.000000 0.555570" mass="0.00300"/>
      <geom class="wall" name="wall4" size="0.0020 0.0139 0.0245" pos="0.00000 0.06800 0.0305" quat="0.707107 0.000000 0.000000 0.707107" mass="0.00300"/>
      <geom class="wall" name="wall5" size="0.0020 0.0139 0.0245" pos="-0.02602 0.06282 0.0305" quat="0.555570 0.000000 0.000000 0.831470" mass="0.00300"/>
      <geom class="wall" name="wall6" size="0.0020 0.0139 0.0245" pos="-0.04808 0.04808 0.0305" quat="0.382683 0.000000 0.000000 0.923880" mass="0.00300"/>
      <geom class="wall" name="wall7" size="0.0020 0.0139 0.0245" pos="-0.06282 0.02602 0.0305" quat="0.195090 0.000000 0.000000 0.980785" mass="0.00300"/>
      <geom class="wall" name="wall8" size="0.0020 0.0139 0.0245" pos="-0.06800 0.00000 0.0305" quat="0.000000 0.000000 0.000000 1.000000" mass="0.00300"/>
      <geom class="wall" name="wall9" size="0.0020 0.0139 0.0245" pos="-0.06282 -0.02602 0.0305" quat="-0.195090 0.000000 0.000000 0.980785" mass="0.00300"/>
      <geom class="wall" name="wall10" size="0.0020 0.0139 0.0245" pos="-0.04808 -0.04808 0.0305" quat="-0.382683 0.000000 0.000000 0.923880" mass="0.00300"/>
      <geom class="wall" name="wall11" size="0.0020 0.0139 0.0245" pos="-0.02602 -0.06282 0.0305" quat="-0.555570 0.000000 0.000000 0.831470" mass="0.00300"/>
      <geom class="wall" name="wall12" size="0.0020 0.0139 0.0245" pos="-0.00000 -0.06800 0.0305" quat="-0.707107 0.000000 0.000000 0.707107" mass="0.00300"/>
      <geom class="wall" name="wall13" size="0.0020 0.0139 0.0245" pos="0.02602 -0.06282 0.0305" quat="-0.831470 0.000000 0.000000 0.555570" mass="0.00300"/>
      <geom class="wall" name="wall14" size="0.0020 0.0139 0.0245" pos="0.04808 -0.04808 0.0305" quat="-0.923880 0.000000 0.000000 0.382683" mass="0.00300"/>
      <geom class="wall" name="wall15" size="0.0020 0.0139 0.0245" pos="0.06282 -0.02602 0.0305" quat="-0.980785 0.000000 0.000000 0.195090" mass="0.00300"/>
      <site name="inside" type="cylinder" size="0.066 0.0245" pos="0 0 0.0305" group="4" rgba="0 0 1 0.2"/>
    </body>
  </worldbody>
</mujoco>
