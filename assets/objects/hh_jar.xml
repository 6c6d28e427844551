<!--
  Jar with a screw lid (a 450 g jam or honey jar class): 8.5 cm across the lid (radius 0.0425 m),
  body radius 0.04 m, 11 cm tall, 0.55 kg full (approx.). Glass body and a metal lid, two
  cylinders. Held from above by a circular power grasp (the fingers wrap the body below the lid,
  120 deg apart). Friction 0.7, condim 4. Origin at the centre of the bottom face, z up.
-->
<mujoco model="hh_jar">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="jar" type="cylinder" size="0.04 0.0475" pos="0 0 0.0475" mass="0.5"
            rgba="0.85 0.55 0.2 0.9" contype="3" conaffinity="3" condim="4"
            friction="0.7 0.005 0.0001"/>
      <geom name="lid" type="cylinder" size="0.0425 0.0075" pos="0 0 0.1025" mass="0.05"
            rgba="0.7 0.7 0.72 1" contype="3" conaffinity="3" condim="4"
            friction="0.7 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
