<!--
  Box held steady from above by one gripper: 6 x 6 x 10 cm (x, y, z), 250 g. 6 cm fits between
  the 9 cm open jaws; the pinch goes 2 cm below the top face. Sized differently from box_pushed
  (7 x 5 x 7 cm) on purpose: size matching tells the two boxes apart. Origin at the centre of the
  bottom face.
-->
<mujoco model="box_steady">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="shell" type="box" size="0.03 0.03 0.05" pos="0 0 0.05" mass="0.25"
            rgba="0.85 0.55 0.2 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
