<!--
  Skillet (frying pan): 22 cm across (outer radius 0.11 m), bottom disc 8 mm thick, a low wall
  ring of 16 boxes 4 cm tall and 4 mm thick standing on it (rim at 0.048 m), and a 12 x 2.5 x 1.5
  cm handle along +x whose top is level with the rim (it reaches x = 0.228 m; its inner end
  overlaps the wall by 2 mm). 900 g: bottom 0.68 kg, walls 16 x 0.01 = 0.16 kg, handle 0.06 kg -
  mostly in the bottom (a cast pan), so stirring inside does not push it around and the handle
  does not tip it (the centre of mass is 11 mm towards the handle, well inside the 0.11 m
  footprint). Origin at the centre of the bottom face.
-->
<mujoco model="skillet">
  <compiler angle="radian"/>
  <default>
    <default class="wall">
      <geom type="box" rgba="0.25 0.25 0.27 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="wall" name="bottom" type="cylinder" size="0.11 0.004" pos="0 0 0.004" mass="0.68"/>
      <geom class="wall" name="wall0" size="0.0020 0.0219 0.0200" pos="0.10800 0.00000 0.0280" quat="1.000000 0.000000 0.000000 0.000000" mass="0.01000"/>
      <geom class="wall" name="wall1" size="0.0020 0.0219 0.0200" pos="0.09978 0.04133 0.0280" quat="0.980785 0.000000 0.000000 0.195090" mass="0.01000"/>
      <geom class="wall" name="wall2" size="0.0020 0.0219 0.0200" pos="0.07637 0.07637 0.0280" quat="0.923880 0.000000 0.000000 0.382683" mass="0.01000"/>
      <geom class="wall" name="wall3" size="0.0020 0.0219 0.0200" pos="0.04133 0.09978 0.0280" quat="0.831470 0.000000 0.000000 0.555570" mass="0.01000"/>
      <geom class="wall" name="wall4" size="0.0020 0.0219 0.0200" pos="0.00000 0.10800 0.0280" quat="0.707107 0.000000 0.000000 0.707107" mass="0.01000"/>
      <geom class="wall" name="wall5" size="0.0020 0.0219 0.0200" pos="-0.04133 0.09978 0.0280" quat="0.555570 0.000000 0.000000 0.831470" mass="0.01000"/>
      <geom class="wall" name="wall6" size="0.0020 0.0219 0.0200" pos="-0.07637 0.07637 0.0280" quat="0.382683 0.000000 0.000000 0.923880" mass="0.01000"/>
      <geom class="wall" name="wall7" size="0.0020 0.0219 0.0200" pos="-0.09978 0.04133 0.0280" quat="0.195090 0.000000 0.000000 0.980785" mass="0.01000"/>
      <geom class="wall" name="wall8" size="0.0020 0.0219 0.0200" pos="-0.10800 0.00000 0.0280" quat="0.000000 0.000000 0.000000 1.000000" mass="0.01000"/>
      <geom class="wall" name="wall9" size="0.0020 0.0219 0.0200" pos="-0.09978 -0.04133 0.0280" quat="-0.195090 0.000000 0.000000 0.980785" mass="0.01000"/>
      <geom class="wall" name="wall10" size="0.0020 0.0219 0.0200" pos="-0.07637 -0.07637 0.0280" quat="-0.382683 0.000000 0.000000 0.923880" mass="0.01000"/>
      <geom class="wall" name="wall11" size="0.0020 0.0219 0.0200" pos="-0.04133 -0.09978 0.0280" quat="-0.555570 0.000000 0.000000 0.831470" mass="0.01000"/>
      <geom class="wall" name="wall12" size="0.0020 0.0219 0.0200" pos="-0.00000 -0.10800 0.0280" quat="-0.707107 0.000000 0.000000 0.707107" mass="0.01000"/>
      <geom class="wall" name="wall13" size="0.0020 0.0219 0.0200" pos="0.04133 -0.09978 0.0280" quat="-0.831470 0.000000 0.000000 0.555570" mass="0.01000"/>
      <geom class="wall" name="wall14" size="0.0020 0.0219 0.0200" pos="0.07637 -0.07637 0.0280" quat="-0.923880 0.000000 0.000000 0.382683" mass="0.01000"/>
      <geom class="wall" name="wall15" size="0.0020 0.0219 0.0200" pos="0.09978 -0.04133 0.0280" quat="-0.980785 0.000000 0.000000 0.195090" mass="0.01000"/>
      <geom class="wall" name="handle" size="0.06 0.0125 0.0075" pos="0.168 0 0.0405" mass="0.06"
            rgba="0.15 0.1 0.08 1"/>
      <site name="inside" type="cylinder" size="0.106 0.020" pos="0 0 0.028" group="4" rgba="0 0 1 0.2"/>
    </body>
  </worldbody>
</mujoco>
