<!--
  Upright stirring tool that stands on its own (a spatula/spoon in a weighted stand, simplified):
  a base disc 5 cm across (radius 0.025 m), 2 cm tall, 100 g, with a vertical rod 2.2 cm across
  (radius 0.011 m), 20 cm tall, 30 g, on top (top at 0.22 m). 130 g in all with the centre of mass
  3.5 cm up, so it stands (it tips only past ~35 deg). Radially symmetric about z. Grasped from the
  side on the rod near its top (pinch 0.19 m up). Origin at the centre of the bottom face.
-->
<mujoco model="stir_tool">
  <compiler angle="radian"/>
  <worldbody>
    <body name="body">
      <geom name="base" type="cylinder" size="0.025 0.01" pos="0 0 0.01" mass="0.1"
            rgba="0.3 0.3 0.32 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
      <geom name="rod" type="cylinder" size="0.011 0.1" pos="0 0 0.12" mass="0.03"
            rgba="0.75 0.6 0.4 1" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
      <site name="tip" pos="0 0 0.22" size="0.003" group="4"/>
    </body>
  </worldbody>
</mujoco>
