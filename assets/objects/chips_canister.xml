<!--
  Chips canister (a Pringles can): solid cylinder 7.4 cm across (radius 0.037 m), 23 cm tall,
  200 g (a part-full can). One cylinder geom: only its outside ever meets the pads, so no wall
  ring is needed. 7.4 cm fits the PR2 gripper's 9 cm opening with 8 mm to spare each side, so it
  is grasped from the side (tool axis horizontal). Origin at the centre of the bottom face.
-->
<mujoco model="chips_canister">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="shell" type="cylinder" size="0.037 0.115" pos="0 0 0.115" mass="0.2"
            rgba="0.85 0.15 0.12 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
      <geom name="lid" type="cylinder" size="0.0375 0.001" pos="0 0 0.2295" mass="0"
            rgba="0.95 0.85 0.2 1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
