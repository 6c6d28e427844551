<!--
  Drinking glass (tumbler): 7 cm across (outer radius 0.035 m), 12 cm tall, 0.22 kg (an ordinary
  0.25 l tumbler, approx.). Ring of 16 wall boxes, 3 mm thick, on an 8 mm bottom disc holding most
  of the mass. Held by a prismatic power grasp across its diameter (F1 and F2 against F3).
  Glass on rubber: friction 0.7, condim 4. Origin at the centre of the bottom face, z up.
-->
<mujoco model="hh_glass">
  <compiler angle="radian"/>
  <default>
    <default class="glass">
      <geom type="box" rgba="0.8 0.9 0.95 0.5" contype="3" conaffinity="3" condim="4"
            friction="0.7 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="glass" name="bottom" type="cylinder" size="0.035 0.004" pos="0 0 0.004" mass="0.14"/>
      <geom class="glass" name="wall0" size="0.0015 0.0070 0.0560" pos="0.03350 0.00000 0.0640" quat="1.000000 0 0 0.000000" mass="0.00500"/>
      <geom class="glass" name="wall1" size="0.0015 0.0070 0.0560" pos="0.03095 0.01282 0.0640" quat="0.980785 0 0 0.195090" mass="0.00500"/>
      <geom class="glass" name="wall2" size="0.0015 0.0070 0.0560" pos="0.02369 0.02369 0.0640" quat="0.923880 0 0 0.382683" mass="0.00500"/>
      <geom class="glass" name="wall3" size="0.0015 0.0070 0.0560" pos="0.01282 0.03095 0.0640" quat="0.831470 0 0 0.555570" mass="0.00500"/>
      <geom class="glass" name="wall4" size="0.0015 0.0070 0.0560" pos="0.00000 0.03350 0.0640" quat="0.707107 0 0 0.707107" mass="0.00500"/>
      <geom class="glass" name="wall5" size="0.0015 0.0070 0.0560" pos="-0.01282 0.03095 0.0640" quat="0.555570 0 0 0.831470" mass="0.00500"/>
      <geom class="glass" name="wall6" size="0.0015 0.0070 0.0560" pos="-0.02369 0.02369 0.0640" quat="0.382683 0 0 0.923880" mass="0.00500"/>
      <geom class="glass" name="wall7" size="0.0015 0.0070 0.0560" pos="-0.03095 0.01282 0.0640" quat="0.195090 0 0 0.980785" mass="0.00500"/>
      <geom class="glass" name="wall8" size="0.0015 0.0070 0.0560" pos="-0.03350 0.00000 0.0640" quat="0.000000 0 0 1.000000" mass="0.00500"/>
      <geom class="glass" name="wall9" size="0.0015 0.0070 0.0560" pos="-0.03095 -0.01282 0.0640" quat="-0.195090 0 0 0.980785" mass="0.00500"/>
      <geom class="glass" name="wall10" size="0.0015 0.0070 0.0560" pos="-0.02369 -0.02369 0.0640" quat="-0.382683 0 0 0.923880" mass="0.00500"/>
      <geom class="glass" name="wall11" size="0.0015 0.0070 0.0560" pos="-0.01282 -0.03095 0.0640" quat="-0.555570 0 0 0.831470" mass="0.00500"/>
      <geom class="glass" name="wall12" size="0.0015 0.0070 0.0560" pos="-0.00000 -0.03350 0.0640" quat="-0.707107 0 0 0.707107" mass="0.00500"/>
      <geom class="glass" name="wall13" size="0.0015 0.0070 0.0560" pos="0.01282 -0.03095 0.0640" quat="-0.831470 0 0 0.555570" mass="0.00500"/>
      <geom class="glass" name="wall14" size="0.0015 0.0070 0.0560" pos="0.02369 -0.02369 0.0640" quat="-0.923880 0 0 0.382683" mass="0.00500"/>
      <geom class="glass" name="wall15" size="0.0015 0.0070 0.0560" pos="0.03095 -0.01282 0.0640" quat="-0.980785 0 0 0.195090" mass="0.00500"/>
      <site name="inside" type="cylinder" size="0.032 0.056" pos="0 0 0.064" group="4" rgba="0 0 1 0.2"/>
    </body>
  </worldbody>
</mujoco>
