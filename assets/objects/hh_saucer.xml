<!--
  Saucer, 15 cm across, 2.7 cm tall, 0.15 kg (an ordinary porcelain saucer is 14-16 cm,
  2-2.5 cm tall and 0.12-0.2 kg, approx.). A foot ring (r 0.04 m, 8 mm), the flat well (r 0.05 m,
  4 mm, top at 12 mm, where the cup stands: the site `nest`) and a rim of 16 boxes rising from
  r 0.05 m (z 12 mm) to the edge at r 0.075 m (z 25 mm), 4 mm thick: two fingertips slide under
  the rim's outer part (about 2 cm clear of the table) and the third presses on top, a
  three-point pinch (the tripod the household suite maps a person's saucer grasp to). Friction
  0.8, condim 4. Origin at the centre of the bottom face, z up.
-->
<mujoco model="hh_saucer">
  <compiler angle="radian"/>
  <default>
    <default class="ceramic">
      <geom type="box" rgba="0.95 0.95 0.92 1" contype="3" conaffinity="3" condim="4"
            friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="ceramic" name="foot" type="cylinder" size="0.04 0.004" pos="0 0 0.004" mass="0.04"/>
      <geom class="ceramic" name="well" type="cylinder" size="0.05 0.002" pos="0 0 0.010" mass="0.05"/>
      <geom class="ceramic" name="rim0" size="0.0141 0.0149 0.0020" pos="0.06250 0.00000 0.0185" quat="0.971395 0.000000 -0.237469 0.000000" mass="0.00375"/>
      <geom class="ceramic" name="rim1" size="0.0141 0.0149 0.0020" pos="0.05774 0.02392 0.0185" quat="0.952730 0.046328 -0.232906 0.189510" mass="0.00375"/>
      <geom class="ceramic" name="rim2" size="0.0141 0.0149 0.0020" pos="0.04419 0.04419 0.0185" quat="0.897452 0.090876 -0.219393 0.371737" mass="0.00375"/>
      <geom class="ceramic" name="rim3" size="0.0141 0.0149 0.0020" pos="0.02392 0.05774 0.0185" quat="0.807685 0.131931 -0.197448 0.539678" mass="0.00375"/>
      <geom class="ceramic" name="rim4" size="0.0141 0.0149 0.0020" pos="0.00000 0.06250 0.0185" quat="0.686880 0.167916 -0.167916 0.686880" mass="0.00375"/>
      <geom class="ceramic" name="rim5" size="0.0141 0.0149 0.0020" pos="-0.02392 0.05774 0.0185" quat="0.539678 0.197448 -0.131931 0.807685" mass="0.00375"/>
      <geom class="ceramic" name="rim6" size="0.0141 0.0149 0.0020" pos="-0.04419 0.04419 0.0185" quat="0.371737 0.219393 -0.090876 0.897452" mass="0.00375"/>
      <geom class="ceramic" name="rim7" size="0.0141 0.0149 0.0020" pos="-0.05774 0.02392 0.0185" quat="0.189510 0.232906 -0.046328 0.952730" mass="0.00375"/>
      <geom class="ceramic" name="rim8" size="0.0141 0.0149 0.0020" pos="-0.06250 0.00000 0.0185" quat="0.000000 0.237469 -0.000000 0.971395" mass="0.00375"/>
      <geom class="ceramic" name="rim9" size="0.0141 0.0149 0.0020" pos="-0.05774 -0.02392 0.0185" quat="-0.189510 0.232906 0.046328 0.952730" mass="0.00375"/>
      <geom class="ceramic" name="rim10" size="0.0141 0.0149 0.0020" pos="-0.04419 -0.04419 0.0185" quat="-0.371737 0.219393 0.090876 0.897452" mass="0.00375"/>
      <geom class="ceramic" name="rim11" size="0.0141 0.0149 0.0020" pos="-0.02392 -0.05774 0.0185" quat="-0.539678 0.197448 0.131931 0.807685" mass="0.00375"/>
      <geom class="ceramic" name="rim12" size="0.0141 0.0149 0.0020" pos="-0.00000 -0.06250 0.0185" quat="-0.686880 0.167916 0.167916 0.686880" mass="0.00375"/>
      <geom class="ceramic" name="rim13" size="0.0141 0.0149 0.0020" pos="0.02392 -0.05774 0.0185" quat="-0.807685 0.131931 0.197448 0.539678" mass="0.00375"/>
      <geom class="ceramic" name="rim14" size="0.0141 0.0149 0.0020" pos="0.04419 -0.04419 0.0185" quat="-0.897452 0.090876 0.219393 0.371737" mass="0.00375"/>
      <geom class="ceramic" name="rim15" size="0.0141 0.0149 0.0020" pos="0.05774 -0.02392 0.0185" quat="-0.952730 0.046328 0.232906 0.189510" mass="0.00375"/>
      <site name="nest" pos="0 0 0.012"/>
      <site name="top" pos="0 0 0.012"/>
    </body>
  </worldbody>
</mujoco>
