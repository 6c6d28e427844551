<!-- One water particle: a 5 mm sphere of 1 g. contype/conaffinity 2: it touches containers, the table
     and other particles, never the robot (keeps contacts few; DESIGN.md §6). Frictionless (condim 1, priority 2 so
     every contact of a particle is frictionless): water does not grip, and 1-row contacts are
     what keeps a bottle of particles fast enough to simulate. -->
<mujoco model="water_drop">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="drop" type="sphere" size="0.005" mass="0.001" rgba="0.2 0.45 0.95 1" contype="2"
            conaffinity="2" condim="1" priority="2" solref="0.004 1"/>
    </body>
  </worldbody>
</mujoco>
