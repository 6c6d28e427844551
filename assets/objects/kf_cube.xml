<!-- The keyframe suite's cubic block (Cui et al. 2024, §5.2, Fig. 18, Table 6): a 4 cm wooden
     toy cube, 45 g (pine, ~700 kg/m^3). Origin at its centre: resting on the table (top at
     z = -0.501 in the paper's base frame) it is at z = -0.481, Table 6's height. -->
<mujoco model="kf_cube">
  <compiler angle="radian"/>
  <!-- A printed label on the top face: the template the feature localiser
       (lfd_bench/perception/features.py) recognises the block by; its picture is
       textures/kf_cube.png, made by lfd_bench/perception/textures.py. Texture mapping as for the
       ArUco labels (lfd_bench/sim/markers.py): stretched once over the +z face, image up = +y. -->
  <asset>
    <texture name="label" type="2d" file="textures/kf_cube.png"/>
    <material name="label" texture="label" texuniform="false" texrepeat="1 1" specular="0"
              shininess="0" reflectance="0" rgba="1 1 1 1"/>
  </asset>
  <worldbody>
    <body name="body">
      <geom name="shell" type="box" size="0.02 0.02 0.02" mass="0.045" rgba="0.85 0.3 0.2 1"
            friction="0.9 0.005 0.0001" contype="3" conaffinity="3"/>
      <!-- 3.9 cm square, 0.5 mm inside the top face's edges (clear of the side faces); 0.4 mm thick, visual only. -->
      <geom name="label" type="box" size="0.0195 0.0195 0.0002" pos="0 0 0.02" material="label"
            contype="0" conaffinity="0" group="2" mass="0"/>
      <site name="marker" pos="0 0 0.02" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
