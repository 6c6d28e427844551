<!-- Green building block, 4 cm cube, 50 g (a wooden toy block). Origin at its centre. -->
<mujoco model="block">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="shell" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.2 0.7 0.25 1"
            friction="0.9 0.005 0.0001" contype="3" conaffinity="3"/>
      <!-- The printed marker lies on the top face; its z axis is the face normal. -->
      <site name="marker" pos="0 0 0.02" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
