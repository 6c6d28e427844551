<!--
  Grocery box (a 500 g pasta or tea box class): 6 cm deep, 14 cm wide, 20 cm tall, 0.5 kg
  (approx.). One box; its 6 cm depth is along x, so a prismatic power grasp closing along x holds
  it across its narrow faces. Cardboard on rubber: friction 0.6, condim 4. Origin at the centre of
  the bottom face, z up.
-->
<mujoco model="hh_box">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="box" type="box" size="0.03 0.07 0.1" pos="0 0 0.1" mass="0.5"
            rgba="0.9 0.75 0.2 1" contype="3" conaffinity="3" condim="4"
            friction="0.6 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
