<!--
  Grocery box (a 500 g pasta or tea box class): 6 cm deep, 14 cm wide, 14 cm tall, 0.5 kg
  (approx.). 20 cm tall, it stood too high for ALBERT's arm to take it from above out of the tray
  (its pre-grasp wrist 0.83 m from the shoulder; the arm stretches to 0.79 m). One box; its 6 cm depth is along x, so a prismatic power grasp closing along x holds
  it across its narrow faces. Cardboard on rubber: friction 0.6, condim 4. Origin at the centre of
  the bottom face, z up.
-->
<mujoco model="hh_box">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="box" type="box" size="0.03 0.07 0.07" pos="0 0 0.07" mass="0.5"
            rgba="0.9 0.75 0.2 1" contype="3" conaffinity="3" condim="4"
            friction="0.6 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
