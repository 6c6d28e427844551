<!--
  Tennis ball: sphere of radius 0.033 m (6.6 cm across, ITF 6.54-6.86 cm), 58 g (ITF 56-59.4 g).
  Origin at the CENTRE OF THE SPHERE (not the bottom: a ball has no bottom face); resting on the
  table its origin is 0.033 m above the top. Grasped from above with the pinch at the centre.
-->
<mujoco model="tennis_ball">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="shell" type="sphere" size="0.033" mass="0.058" rgba="0.8 0.9 0.2 1"
            contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
