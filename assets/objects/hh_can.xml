<!--
  Food or drink can: 6.6 cm across, 11.5 cm tall, 0.36 kg (a 330 ml can: 66 x 115 mm, full,
  approx.). One closed cylinder. Held by a prismatic power grasp across its diameter. Painted
  tin on rubber: friction 0.7, condim 4. Origin at the centre of the bottom face, z up.
-->
<mujoco model="hh_can">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="can" type="cylinder" size="0.033 0.0575" pos="0 0 0.0575" mass="0.36"
            rgba="0.75 0.15 0.12 1" contype="3" conaffinity="3" condim="4"
            friction="0.7 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
