<!--
  Dinner plate, 26 cm across, 3.2 cm tall, 0.40 kg (an ordinary porcelain dinner plate is
  26-27 cm and 0.4-0.6 kg, approx.). A foot ring (r 0.065 m, 12 mm), the flat well (r 0.10 m,
  5 mm thick, top at 17 mm) and a rim of 24 boxes rising from r 0.098 m (z 15 mm) to the edge at
  r 0.13 m (z 29 mm), 5 mm thick. Under the rim's outer part the plate stands clear of the table
  by about 2.2-2.6 cm: two fingertips (20 mm thick) slide under it while the third presses on
  top, the two-finger precision pinch the household suite maps a person's rim grasp to
  (lfd_bench/suites/household/robot.py, rim_grasp_pose). A little taller than most plates
  (2.5 cm): the clearance is what a robot fingertip needs. Most of the mass in the well and foot.
  Ceramic: friction 0.8; condim 4 (torsional friction 0.005 m). Origin at the centre of the
  bottom face, z up.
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
      <geom class="ceramic" name="foot" type="cylinder" size="0.065 0.006" pos="0 0 0.006" mass="0.1"/>
      <geom class="ceramic" name="well" type="cylinder" size="0.1 0.0025" pos="0 0 0.0145" mass="0.15"/>
      <geom class="ceramic" name="rim0" size="0.0175 0.0171 0.0025" pos="0.11400 0.00000 0.0220" quat="0.978815 0.000000 -0.204747 0.000000" mass="0.00625"/>
      <geom class="ceramic" name="rim1" size="0.0175 0.0171 0.0025" pos="0.11012 0.02951 0.0220" quat="0.970441 0.026725 -0.202995 0.127761" mass="0.00625"/>
      <geom class="ceramic" name="rim2" size="0.0175 0.0171 0.0025" pos="0.09873 0.05700 0.0220" quat="0.945463 0.052992 -0.197770 0.253336" mass="0.00625"/>
      <geom class="ceramic" name="rim3" size="0.0175 0.0171 0.0025" pos="0.08061 0.08061 0.0220" quat="0.904307 0.078353 -0.189162 0.374576" mass="0.00625"/>
      <geom class="ceramic" name="rim4" size="0.0175 0.0171 0.0025" pos="0.05700 0.09873 0.0220" quat="0.847679 0.102373 -0.177316 0.489407" mass="0.00625"/>
      <geom class="ceramic" name="rim5" size="0.0175 0.0171 0.0025" pos="0.02951 0.11012 0.0220" quat="0.776546 0.124642 -0.162437 0.595865" mass="0.00625"/>
      <geom class="ceramic" name="rim6" size="0.0175 0.0171 0.0025" pos="0.00000 0.11400 0.0220" quat="0.692127 0.144778 -0.144778 0.692127" mass="0.00625"/>
      <geom class="ceramic" name="rim7" size="0.0175 0.0171 0.0025" pos="-0.02951 0.11012 0.0220" quat="0.595865 0.162437 -0.124642 0.776546" mass="0.00625"/>
      <geom class="ceramic" name="rim8" size="0.0175 0.0171 0.0025" pos="-0.05700 0.09873 0.0220" quat="0.489407 0.177316 -0.102373 0.847679" mass="0.00625"/>
      <geom class="ceramic" name="rim9" size="0.0175 0.0171 0.0025" pos="-0.08061 0.08061 0.0220" quat="0.374576 0.189162 -0.078353 0.904307" mass="0.00625"/>
      <geom class="ceramic" name="rim10" size="0.0175 0.0171 0.0025" pos="-0.09873 0.05700 0.0220" quat="0.253336 0.197770 -0.052992 0.945463" mass="0.00625"/>
      <geom class="ceramic" name="rim11" size="0.0175 0.0171 0.0025" pos="-0.11012 0.02951 0.0220" quat="0.127761 0.202995 -0.026725 0.970441" mass="0.00625"/>
      <geom class="ceramic" name="rim12" size="0.0175 0.0171 0.0025" pos="-0.11400 0.00000 0.0220" quat="0.000000 0.204747 -0.000000 0.978815" mass="0.00625"/>
      <geom class="ceramic" name="rim13" size="0.0175 0.0171 0.0025" pos="-0.11012 -0.02951 0.0220" quat="-0.127761 0.202995 0.026725 0.970441" mass="0.00625"/>
      <geom class="ceramic" name="rim14" size="0.0175 0.0171 0.0025" pos="-0.09873 -0.05700 0.0220" quat="-0.253336 0.197770 0.052992 0.945463" mass="0.00625"/>
      <geom class="ceramic" name="rim15" size="0.0175 0.0171 0.0025" pos="-0.08061 -0.08061 0.0220" quat="-0.374576 0.189162 0.078353 0.904307" mass="0.00625"/>
      <geom class="ceramic" name="rim16" size="0.0175 0.0171 0.0025" pos="-0.05700 -0.09873 0.0220" quat="-0.489407 0.177316 0.102373 0.847679" mass="0.00625"/>
      <geom class="ceramic" name="rim17" size="0.0175 0.0171 0.0025" pos="-0.02951 -0.11012 0.0220" quat="-0.595865 0.162437 0.124642 0.776546" mass="0.00625"/>
      <geom class="ceramic" name="rim18" size="0.0175 0.0171 0.0025" pos="-0.00000 -0.11400 0.0220" quat="-0.692127 0.144778 0.144778 0.692127" mass="0.00625"/>
      <geom class="ceramic" name="rim19" size="0.0175 0.0171 0.0025" pos="0.02951 -0.11012 0.0220" quat="-0.776546 0.124642 0.162437 0.595865" mass="0.00625"/>
      <geom class="ceramic" name="rim20" size="0.0175 0.0171 0.0025" pos="0.05700 -0.09873 0.0220" quat="-0.847679 0.102373 0.177316 0.489407" mass="0.00625"/>
      <geom class="ceramic" name="rim21" size="0.0175 0.0171 0.0025" pos="0.08061 -0.08061 0.0220" quat="-0.904307 0.078353 0.189162 0.374576" mass="0.00625"/>
      <geom class="ceramic" name="rim22" size="0.0175 0.0171 0.0025" pos="0.09873 -0.05700 0.0220" quat="-0.945463 0.052992 0.197770 0.253336" mass="0.00625"/>
      <geom class="ceramic" name="rim23" size="0.0175 0.0171 0.0025" pos="0.11012 -0.02951 0.0220" quat="-0.970441 0.026725 0.202995 0.127761" mass="0.00625"/>
      <site name="top" pos="0 0 0.017"/>
    </body>
  </worldbody>
</mujoco>
