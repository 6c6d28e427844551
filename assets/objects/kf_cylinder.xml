<!-- The keyframe suite's cylindrical block (Cui et al. 2024, §5.2, Fig. 18, Table 6): a wooden
     block 4 cm across and 4 cm tall, 35 g. Origin at its centre, so it rests at z = -0.481 like
     the cube. -->
<mujoco model="kf_cylinder">
  <compiler angle="radian"/>
  <!-- A printed label on the top face: the template the feature localiser
       (lfd_bench/perception/features.py) recognises the block by; its picture is
       textures/kf_cylinder.png, made by lfd_bench/perception/textures.py. Texture mapping as for the
       ArUco labels (lfd_bench/sim/markers.py) but mirrored: a cylinder's cap shows the picture
       stretched over the cap's bounding square with the image's up at -y (measured; the corners
       fall outside the disc and are not printed). -->
  <asset>
    <texture name="label" type="2d" file="textures/kf_cylinder.png"/>
    <material name="label" texture="label" texuniform="false" texrepeat="1 1" specular="0"
              shininess="0" reflectance="0" rgba="1 1 1 1"/>
  </asset>
  <worldbody>
    <body name="body">
      <geom name="shell" type="cylinder" size="0.02 0.02" mass="0.035" rgba="0.95 0.8 0.2 1"
            friction="0.9 0.005 0.0001" contype="3" conaffinity="3"/>
      <!-- A disc 3.9 cm across, 0.5 mm inside the top face's rim; 0.4 mm thick, visual only. -->
      <geom name="label" type="cylinder" size="0.0195 0.0002" pos="0 0 0.02" material="label"
            contype="0" conaffinity="0" group="2" mass="0"/>
      <site name="marker" pos="0 0 0.02" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
