<!--
  Dinner plate, 26 cm across, 2.4 cm tall, 0.40 kg (an ordinary porcelain dinner plate is
  26-27 cm and 0.4-0.6 kg, approx.). A foot ring (r 0.07 m, 8 mm), the flat well (r 0.10 m,
  5 mm thick, top at 13 mm) and a rim of 24 boxes rising from r 0.098 m (z 11 mm) to the edge at
  r 0.13 m (z 24 mm), 5 mm thick: a rim a fingertip can press against from the well side while
  two fingertips hold the outer edge (the two-finger precision grasp the household suite maps a
  person's rim pinch to). Most of the mass in the well and foot, as in a real plate.
  Ceramic on wood/rubber: friction 0.8; condim 4 (torsional friction 0.005 m) so a pinched plate
  does not swivel about the fingertips. Origin at the centre of the bottom face, z up.
-->
<mujoco model="hh_plate">
  <compiler angle="radian"/>
  <default>
    <default class="ceramic">
      <geom type="box" rgba="0.95 0.95 0.92 1" contype="3" conaffinity="3" condim="4"
            friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="ceramic" name="foot" type="cylinder" size="0.07 0.004" pos="0 0 0.004" mass="0.1"/>
      <geom class="ceramic" name="well" type="cylinder" size="0.1 0.0025" pos="0 0 0.0105" mass="0.15"/>
      <geom class="ceramic" name="rim0" size="0.0173 0.0171 0.0025" pos="0.11400 0.00000 0.0175" quat="0.981444 0.000000 -0.191746 0.000000" mass="0.00625"/>
      <geom class="ceramic" name="rim1" size="0.0173 0.0171 0.0025" pos="0.11012 0.02951 0.0175" quat="0.973048 0.025028 -0.190106 0.128104" mass="0.00625"/>
      <geom class="ceramic" name="rim2" size="0.0173 0.0171 0.0025" pos="0.09873 0.05700 0.0175" quat="0.948003 0.049628 -0.185213 0.254017" mass="0.00625"/>
      <geom class="ceramic" name="rim3" size="0.0173 0.0171 0.0025" pos="0.08061 0.08061 0.0175" quat="0.906736 0.073378 -0.177151 0.375583" mass="0.00625"/>
      <geom class="ceramic" name="rim4" size="0.0173 0.0171 0.0025" pos="0.05700 0.09873 0.0175" quat="0.849956 0.095873 -0.166057 0.490722" mass="0.00625"/>
      <geom class="ceramic" name="rim5" size="0.0173 0.0171 0.0025" pos="0.02951 0.11012 0.0175" quat="0.778632 0.116728 -0.152123 0.597466" mass="0.00625"/>
      <geom class="ceramic" name="rim6" size="0.0173 0.0171 0.0025" pos="0.00000 0.11400 0.0175" quat="0.693986 0.135585 -0.135585 0.693986" mass="0.00625"/>
      <geom class="ceramic" name="rim7" size="0.0173 0.0171 0.0025" pos="-0.02951 0.11012 0.0175" quat="0.597466 0.152123 -0.116728 0.778632" mass="0.00625"/>
      <geom class="ceramic" name="rim8" size="0.0173 0.0171 0.0025" pos="-0.05700 0.09873 0.0175" quat="0.490722 0.166057 -0.095873 0.849956" mass="0.00625"/>
      <geom class="ceramic" name="rim9" size="0.0173 0.0171 0.0025" pos="-0.08061 0.08061 0.0175" quat="0.375583 0.177151 -0.073378 0.906736" mass="0.00625"/>
      <geom class="ceramic" name="rim10" size="0.0173 0.0171 0.0025" pos="-0.09873 0.05700 0.0175" quat="0.254017 0.185213 -0.049628 0.948003" mass="0.00625"/>
      <geom class="ceramic" name="rim11" size="0.0173 0.0171 0.0025" pos="-0.11012 0.02951 0.0175" quat="0.128104 0.190106 -0.025028 0.973048" mass="0.00625"/>
      <geom class="ceramic" name="rim12" size="0.0173 0.0171 0.0025" pos="-0.11400 0.00000 0.0175" quat="0.000000 0.191746 -0.000000 0.981444" mass="0.00625"/>
      <geom class="ceramic" name="rim13" size="0.0173 0.0171 0.0025" pos="-0.11012 -0.02951 0.0175" quat="-0.128104 0.190106 0.025028 0.973048" mass="0.00625"/>
      <geom class="ceramic" name="rim14" size="0.0173 0.0171 0.0025" pos="-0.09873 -0.05700 0.0175" quat="-0.254017 0.185213 0.049628 0.948003" mass="0.00625"/>
      <geom class="ceramic" name="rim15" size="0.0173 0.0171 0.0025" pos="-0.08061 -0.08061 0.0175" quat="-0.375583 0.177151 0.073378 0.906736" mass="0.00625"/>
      <geom class="ceramic" name="rim16" size="0.0173 0.0171 0.0025" pos="-0.05700 -0.09873 0.0175" quat="-0.490722 0.166057 0.095873 0.849956" mass="0.00625"/>
      <geom class="ceramic" name="rim17" size="0.0173 0.0171 0.0025" pos="-0.02951 -0.11012 0.0175" quat="-0.597466 0.152123 0.116728 0.778632" mass="0.00625"/>
      <geom class="ceramic" name="rim18" size="0.0173 0.0171 0.0025" pos="-0.00000 -0.11400 0.0175" quat="-0.693986 0.135585 0.135585 0.693986" mass="0.00625"/>
      <geom class="ceramic" name="rim19" size="0.0173 0.0171 0.0025" pos="0.02951 -0.11012 0.0175" quat="-0.778632 0.116728 0.152123 0.597466" mass="0.00625"/>
      <geom class="ceramic" name="rim20" size="0.0173 0.0171 0.0025" pos="0.05700 -0.09873 0.0175" quat="-0.849956 0.095873 0.166057 0.490722" mass="0.00625"/>
      <geom class="ceramic" name="rim21" size="0.0173 0.0171 0.0025" pos="0.08061 -0.08061 0.0175" quat="-0.906736 0.073378 0.177151 0.375583" mass="0.00625"/>
      <geom class="ceramic" name="rim22" size="0.0173 0.0171 0.0025" pos="0.09873 -0.05700 0.0175" quat="-0.948003 0.049628 0.185213 0.254017" mass="0.00625"/>
      <geom class="ceramic" name="rim23" size="0.0173 0.0171 0.0025" pos="0.11012 -0.02951 0.0175" quat="-0.973048 0.025028 0.190106 0.128104" mass="0.00625"/>
      <site name="top" pos="0 0 0.013"/>
    </body>
  </worldbody>
</mujoco>
