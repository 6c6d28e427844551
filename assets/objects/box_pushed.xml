<!--
  Box pushed by the other gripper: 7 x 5 x 7 cm (x, y, z), 150 g. Deliberately not the size of
  box_steady (6 x 6 x 10 cm): size matching tells the two boxes apart. Origin at the centre of
  the bottom face.
-->
<mujoco model="box_pushed">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="shell" type="box" size="0.035 0.025 0.035" pos="0 0 0.035" mass="0.15"
            rgba="0.3 0.5 0.85 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
