<!--
  Saucer, 15 cm across, 1.9 cm tall, 0.15 kg (an ordinary porcelain saucer is 14-16 cm and
  0.12-0.2 kg, approx.). A foot ring (r 0.04 m, 6 mm), the flat well (r 0.05 m, 4 mm, top at
  10 mm, where the cup stands: the site `nest`) and a rim of 16 boxes rising from r 0.05 m
  (z 9 mm) to the edge at r 0.075 m (z 19 mm), 4 mm thick: three fingertips pinch it, one from the
  well side and two at the outer edge (the tripod the household suite maps a person's saucer
  grasp to). Friction 0.8, condim 4. Origin at the centre of the bottom face, z up.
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
      <geom class="ceramic" name="foot" type="cylinder" size="0.04 0.003" pos="0 0 0.003" mass="0.04"/>
      <geom class="ceramic" name="well" type="cylinder" size="0.05 0.002" pos="0 0 0.008" mass="0.05"/>
      <geom class="ceramic" name="rim0" size="0.0135 0.0149 0.0020" pos="0.06250 0.00000 0.0140" quat="0.981956 0.000000 -0.189108 0.000000" mass="0.00375"/>
      <geom class="ceramic" name="rim1" size="0.0135 0.0149 0.0020" pos="0.05774 0.02392 0.0140" quat="0.963088 0.036893 -0.185474 0.191570" mass="0.00375"/>
      <geom class="ceramic" name="rim2" size="0.0135 0.0149 0.0020" pos="0.04419 0.04419 0.0140" quat="0.907209 0.072368 -0.174713 0.375778" mass="0.00375"/>
      <geom class="ceramic" name="rim3" size="0.0135 0.0149 0.0020" pos="0.02392 0.05774 0.0140" quat="0.816467 0.105063 -0.157237 0.545546" mass="0.00375"/>
      <geom class="ceramic" name="rim4" size="0.0135 0.0149 0.0020" pos="0.00000 0.06250 0.0140" quat="0.694348 0.133719 -0.133719 0.694348" mass="0.00375"/>
      <geom class="ceramic" name="rim5" size="0.0135 0.0149 0.0020" pos="-0.02392 0.05774 0.0140" quat="0.545546 0.157237 -0.105063 0.816467" mass="0.00375"/>
      <geom class="ceramic" name="rim6" size="0.0135 0.0149 0.0020" pos="-0.04419 0.04419 0.0140" quat="0.375778 0.174713 -0.072368 0.907209" mass="0.00375"/>
      <geom class="ceramic" name="rim7" size="0.0135 0.0149 0.0020" pos="-0.05774 0.02392 0.0140" quat="0.191570 0.185474 -0.036893 0.963088" mass="0.00375"/>
      <geom class="ceramic" name="rim8" size="0.0135 0.0149 0.0020" pos="-0.06250 0.00000 0.0140" quat="0.000000 0.189108 -0.000000 0.981956" mass="0.00375"/>
      <geom class="ceramic" name="rim9" size="0.0135 0.0149 0.0020" pos="-0.05774 -0.02392 0.0140" quat="-0.191570 0.185474 0.036893 0.963088" mass="0.00375"/>
      <geom class="ceramic" name="rim10" size="0.0135 0.0149 0.0020" pos="-0.04419 -0.04419 0.0140" quat="-0.375778 0.174713 0.072368 0.907209" mass="0.00375"/>
      <geom class="ceramic" name="rim11" size="0.0135 0.0149 0.0020" pos="-0.02392 -0.05774 0.0140" quat="-0.545546 0.157237 0.105063 0.816467" mass="0.00375"/>
      <geom class="ceramic" name="rim12" size="0.0135 0.0149 0.0020" pos="-0.00000 -0.06250 0.0140" quat="-0.694348 0.133719 0.133719 0.694348" mass="0.00375"/>
      <geom class="ceramic" name="rim13" size="0.0135 0.0149 0.0020" pos="0.02392 -0.05774 0.0140" quat="-0.816467 0.105063 0.157237 0.545546" mass="0.00375"/>
      <geom class="ceramic" name="rim14" size="0.0135 0.0149 0.0020" pos="0.04419 -0.04419 0.0140" quat="-0.907209 0.072368 0.174713 0.375778" mass="0.00375"/>
      <geom class="ceramic" name="rim15" size="0.0135 0.0149 0.0020" pos="0.05774 -0.02392 0.0140" quat="-0.963088 0.036893 0.185474 0.191570" mass="0.00375"/>
      <site name="nest" pos="0 0 0.010"/>
      <site name="top" pos="0 0 0.010"/>
    </body>
  </worldbody>
</mujoco>
