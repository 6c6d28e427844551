<!--
  Coffee cup with a handle: 8 cm across (outer radius 0.04 m), 7.5 cm tall, 0.22 kg (an ordinary
  porcelain coffee cup, 0.2 l, approx.). Ring of 16 wall boxes, 4 mm thick, on a 6 mm bottom disc;
  a D-shaped handle of three boxes on the +x side (2.2 cm out, 4.5 cm tall). The bottom holds half
  the mass, so it stands and does not tip. Held from above by a circular power grasp (the fingers
  wrap the wall below the rim, 120 deg apart). Friction 0.8, condim 4. Origin at the centre of the
  bottom face, z up.
-->
<mujoco model="hh_cup">
  <compiler angle="radian"/>
  <default>
    <default class="ceramic">
      <geom type="box" rgba="0.95 0.93 0.88 1" contype="3" conaffinity="3" condim="4"
            friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="ceramic" name="bottom" type="cylinder" size="0.04 0.003" pos="0 0 0.003" mass="0.1"/>
      <geom class="ceramic" name="wall0" size="0.0020 0.0080 0.0345" pos="0.03800 0.00000 0.0405" quat="1.000000 0 0 0.000000" mass="0.00625"/>
      <geom class="ceramic" name="wall1" size="0.0020 0.0080 0.0345" pos="0.03511 0.01454 0.0405" quat="0.980785 0 0 0.195090" mass="0.00625"/>
      <geom class="ceramic" name="wall2" size="0.0020 0.0080 0.0345" pos="0.02687 0.02687 0.0405" quat="0.923880 0 0 0.382683" mass="0.00625"/>
      <geom class="ceramic" name="wall3" size="0.0020 0.0080 0.0345" pos="0.01454 0.03511 0.0405" quat="0.831470 0 0 0.555570" mass="0.00625"/>
      <geom class="ceramic" name="wall4" size="0.0020 0.0080 0.0345" pos="0.00000 0.03800 0.0405" quat="0.707107 0 0 0.707107" mass="0.00625"/>
      <geom class="ceramic" name="wall5" size="0.0020 0.0080 0.0345" pos="-0.01454 0.03511 0.0405" quat="0.555570 0 0 0.831470" mass="0.00625"/>
      <geom class="ceramic" name="wall6" size="0.0020 0.0080 0.0345" pos="-0.02687 0.02687 0.0405" quat="0.382683 0 0 0.923880" mass="0.00625"/>
      <geom class="ceramic" name="wall7" size="0.0020 0.0080 0.0345" pos="-0.03511 0.01454 0.0405" quat="0.195090 0 0 0.980785" mass="0.00625"/>
      <geom class="ceramic" name="wall8" size="0.0020 0.0080 0.0345" pos="-0.03800 0.00000 0.0405" quat="0.000000 0 0 1.000000" mass="0.00625"/>
      <geom class="ceramic" name="wall9" size="0.0020 0.0080 0.0345" pos="-0.03511 -0.01454 0.0405" quat="-0.195090 0 0 0.980785" mass="0.00625"/>
      <geom class="ceramic" name="wall10" size="0.0020 0.0080 0.0345" pos="-0.02687 -0.02687 0.0405" quat="-0.382683 0 0 0.923880" mass="0.00625"/>
      <geom class="ceramic" name="wall11" size="0.0020 0.0080 0.0345" pos="-0.01454 -0.03511 0.0405" quat="-0.555570 0 0 0.831470" mass="0.00625"/>
      <geom class="ceramic" name="wall12" size="0.0020 0.0080 0.0345" pos="-0.00000 -0.03800 0.0405" quat="-0.707107 0 0 0.707107" mass="0.00625"/>
      <geom class="ceramic" name="wall13" size="0.0020 0.0080 0.0345" pos="0.01454 -0.03511 0.0405" quat="-0.831470 0 0 0.555570" mass="0.00625"/>
      <geom class="ceramic" name="wall14" size="0.0020 0.0080 0.0345" pos="0.02687 -0.02687 0.0405" quat="-0.923880 0 0 0.382683" mass="0.00625"/>
      <geom class="ceramic" name="wall15" size="0.0020 0.0080 0.0345" pos="0.03511 -0.01454 0.0405" quat="-0.980785 0 0 0.195090" mass="0.00625"/>
      <geom class="ceramic" name="handle_top" size="0.012 0.005 0.003" pos="0.05 0 0.06" mass="0.007"/>
      <geom class="ceramic" name="handle_out" size="0.003 0.005 0.0225" pos="0.059 0 0.04" mass="0.007"/>
      <geom class="ceramic" name="handle_low" size="0.012 0.005 0.003" pos="0.05 0 0.02" mass="0.006"/>
      <site name="inside" type="cylinder" size="0.036 0.034" pos="0 0 0.04" group="4" rgba="0 0 1 0.2"/>
    </body>
  </worldbody>
</mujoco>
