<!--
  Dinner plate: flat cylinder 22 cm across (radius 0.11 m), 1.5 cm thick, 400 g (a stoneware
  plate). Origin at the centre of the bottom face.
-->
<mujoco model="plate">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="shell" type="cylinder" size="0.11 0.0075" pos="0 0 0.0075" mass="0.4"
            rgba="0.95 0.95 0.92 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
