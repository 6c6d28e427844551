<!--
  Nesting plastic cup (a stacking party cup): tapered, 6 cm across at the bottom and 8.4 cm at the
  top (outer apothem 0.03 -> 0.042 m, taper dr/dz = 0.12, wall tilt atan 0.12 = 6.84 deg), 10 cm
  tall, 40 g: thin bottom disc 2 mm (8.5 g), 12 tilted wall boxes 3 mm thick (30 g) and three
  stacking ribs (3 x 0.5 g).
  Each wall is split into 4 stacked boxes 2.5 cm tall whose half-width is the polygon's at the
  box's lower end (r tan(pi/12)): a box's width is fixed but the cone widens, so one box per wall
  would either bulge out at the bottom (and catch in the cup below) or leave gaps at the top;
  with 2.5 cm pieces the outer surface never bulges and the 0.3 mm of taper per piece stays
  inside the 3 mm wall (no holes).
  Nesting. Two copies stack with the upper one's bottom on the lower one's three
  stacking ribs (8 mm wide, on walls 0, 4, 8, from the bottom disc up to 0.035 m, r 0.024 to
  0.0302 m: tall, so that a copy dropped fast cannot tunnel past them),
  as real stacking cups do. Without ribs the outer faces of the upper copy would rest on the inner
  faces of the lower one at (wall / cos tilt) / taper = 0.003 / cos(6.84 deg) / 0.12 = 0.0252 m;
  but that is a wedge (tan 6.84 deg = 0.12, far below friction 0.8): a copy dropped from 5 mm
  jammed 3 mm deeper and crept back up for seconds, one dropped from 2 cm 5 mm deeper. On the ribs
  the walls keep a 1.2 mm radial gap (10 mm of height), so the stack height is set by a
  horizontal contact: nest offset 0.0350 m, measured in physics (pr2_table options, upper
  copy dropped from 5 mm, 2, 4 and 6 cm: 0.03495 m each time, settled and still; checked by
  tests/test_oip_objects.py). Yaw does not matter (the ribs carry the weight; at 15 deg, vertex
  against face, the walls still clear by 0.1 mm): 0.03495-0.03496 m at 5, 15 and 30 deg.
  Lifted straight up, the upper copy comes free.
  Site `nest` marks where a nested copy's origin lies (on the ribs' top faces).
  Side grasp with the jaws along y (walls 3 and 9 face +-y). Origin at the centre of the bottom face.
-->
<mujoco model="nest_cup">
  <compiler angle="radian"/>
  <default>
    <default class="wall">
      <geom type="box" rgba="0.85 0.2 0.25 0.9" contype="3" conaffinity="3" friction="0.8 0.005 0.0001"/>
    </default>
  </default>
  <worldbody>
    <body name="body">
      <geom class="wall" name="bottom" type="cylinder" size="0.0285 0.001" pos="0 0 0.001" mass="0.0085"/>
      <geom class="wall" name="wall0_0" size="0.0015 0.00804 0.01259" pos="0.030011 0.000000 0.012679" quat="0.998218 0.000000 0.059679 0.000000" mass="0.000625"/>
      <geom class="wall" name="wall1_0" size="0.0015 0.00804 0.01259" pos="0.025990 0.015005 0.012679" quat="0.964204 -0.015446 0.057645 0.258358" mass="0.000625"/>
      <geom class="wall" name="wall2_0" size="0.0015 0.00804 0.01259" pos="0.015005 0.025990 0.012679" quat="0.864482 -0.029839 0.051684 0.499109" mass="0.000625"/>
      <geom class="wall" name="wall3_0" size="0.0015 0.00804 0.01259" pos="0.000000 0.030011 0.012679" quat="0.705846 -0.042199 0.042199 0.705846" mass="0.000625"/>
      <geom class="wall" name="wall4_0" size="0.0015 0.00804 0.01259" pos="-0.015005 0.025990 0.012679" quat="0.499109 -0.051684 0.029839 0.864482" mass="0.000625"/>
      <geom class="wall" name="wall5_0" size="0.0015 0.00804 0.01259" pos="-0.025990 0.015005 0.012679" quat="0.258358 -0.057645 0.015446 0.964204" mass="0.000625"/>
      <geom class="wall" name="wall6_0" size="0.0015 0.00804 0.01259" pos="-0.030011 0.000000 0.012679" quat="0.000000 -0.059679 0.000000 0.998218" mass="0.000625"/>
      <geom class="wall" name="wall7_0" size="0.0015 0.00804 0.01259" pos="-0.025990 -0.015005 0.012679" quat="-0.258358 -0.057645 -0.015446 0.964204" mass="0.000625"/>
      <geom class="wall" name="wall8_0" size="0.0015 0.00804 0.01259" pos="-0.015005 -0.025990 0.012679" quat="-0.499109 -0.051684 -0.029839 0.864482" mass="0.000625"/>
      <geom class="wall" name="wall9_0" size="0.0015 0.00804 0.01259" pos="-0.000000 -0.030011 0.012679" quat="-0.705846 -0.042199 -0.042199 0.705846" mass="0.000625"/>
      <geom class="wall" name="wall10_0" size="0.0015 0.00804 0.01259" pos="0.015005 -0.025990 0.012679" quat="-0.864482 -0.029839 -0.051684 0.499109" mass="0.000625"/>
      <geom class="wall" name="wall11_0" size="0.0015 0.00804 0.01259" pos="0.025990 -0.015005 0.012679" quat="-0.964204 -0.015446 -0.057645 0.258358" mass="0.000625"/>
      <geom class="wall" name="wall0_1" size="0.0015 0.00884 0.01259" pos="0.033011 0.000000 0.037679" quat="0.998218 0.000000 0.059679 0.000000" mass="0.000625"/>
      <geom class="wall" name="wall1_1" size="0.0015 0.00884 0.01259" pos="0.028588 0.016505 0.037679" quat="0.964204 -0.015446 0.057645 0.258358" mass="0.000625"/>
      <geom class="wall" name="wall2_1" size="0.0015 0.00884 0.01259" pos="0.016505 0.028588 0.037679" quat="0.864482 -0.029839 0.051684 0.499109" mass="0.000625"/>
      <geom class="wall" name="wall3_1" size="0.0015 0.00884 0.01259" pos="0.000000 0.033011 0.037679" quat="0.705846 -0.042199 0.042199 0.705846" mass="0.000625"/>
      <geom class="wall" name="wall4_1" size="0.0015 0.00884 0.01259" pos="-0.016505 0.028588 0.037679" quat="0.499109 -0.051684 0.029839 0.864482" mass="0.000625"/>
      <geom class="wall" name="wall5_1" size="0.0015 0.00884 0.01259" pos="-0.028588 0.016505 0.037679" quat="0.258358 -0.057645 0.015446 0.964204" mass="0.000625"/>
      <geom class="wall" name="wall6_1" size="0.0015 0.00884 0.01259" pos="-0.033011 0.000000 0.037679" quat="0.000000 -0.059679 0.000000 0.998218" mass="0.000625"/>
      <geom class="wall" name="wall7_1" size="0.0015 0.00884 0.01259" pos="-0.028588 -0.016505 0.037679" quat="-0.258358 -0.057645 -0.015446 0.964204" mass="0.000625"/>
      <geom class="wall" name="wall8_1" size="0.0015 0.00884 0.01259" pos="-0.016505 -0.028588 0.037679" quat="-0.499109 -0.051684 -0.029839 0.864482" mass="0.000625"/>
      <geom class="wall" name="wall9_1" size="0.0015 0.00884 0.01259" pos="-0.000000 -0.033011 0.037679" quat="-0.705846 -0.042199 -0.042199 0.705846" mass="0.000625"/>
      <geom class="wall" name="wall10_1" size="0.0015 0.00884 0.01259" pos="0.016505 -0.028588 0.037679" quat="-0.864482 -0.029839 -0.051684 0.499109" mass="0.000625"/>
      <geom class="wall" name="wall11_1" size="0.0015 0.00884 0.01259" pos="0.028588 -0.016505 0.037679" quat="-0.964204 -0.015446 -0.057645 0.258358" mass="0.000625"/>
      <geom class="wall" name="wall0_2" size="0.0015 0.00965 0.01259" pos="0.036011 0.000000 0.062679" quat="0.998218 0.000000 0.059679 0.000000" mass="0.000625"/>
      <geom class="wall" name="wall1_2" size="0.0015 0.00965 0.01259" pos="0.031186 0.018005 0.062679" quat="0.964204 -0.015446 0.057645 0.258358" mass="0.000625"/>
      <geom class="wall" name="wall2_2" size="0.0015 0.00965 0.01259" pos="0.018005 0.031186 0.062679" quat="0.864482 -0.029839 0.051684 0.499109" mass="0.000625"/>
      <geom class="wall" name="wall3_2" size="0.0015 0.00965 0.01259" pos="0.000000 0.036011 0.062679" quat="0.705846 -0.042199 0.042199 0.705846" mass="0.000625"/>
      <geom class="wall" name="wall4_2" size="0.0015 0.00965 0.01259" pos="-0.018005 0.031186 0.062679" quat="0.499109 -0.051684 0.029839 0.864482" mass="0.000625"/>
      <geom class="wall" name="wall5_2" size="0.0015 0.00965 0.01259" pos="-0.031186 0.018005 0.062679" quat="0.258358 -0.057645 0.015446 0.964204" mass="0.000625"/>
      <geom class="wall" name="wall6_2" size="0.0015 0.00965 0.01259" pos="-0.036011 0.000000 0.062679" quat="0.000000 -0.059679 0.000000 0.998218" mass="0.000625"/>
      <geom class="wall" name="wall7_2" size="0.0015 0.00965 0.01259" pos="-0.031186 -0.018005 0.062679" quat="-0.258358 -0.057645 -0.015446 0.964204" mass="0.000625"/>
      <geom class="wall" name="wall8_2" size="0.0015 0.00965 0.01259" pos="-0.018005 -0.031186 0.062679" quat="-0.499109 -0.051684 -0.029839 0.864482" mass="0.000625"/>
      <geom class="wall" name="wall9_2" size="0.0015 0.00965 0.01259" pos="-0.000000 -0.036011 0.062679" quat="-0.705846 -0.042199 -0.042199 0.705846" mass="0.000625"/>
      <geom class="wall" name="wall10_2" size="0.0015 0.00965 0.01259" pos="0.018005 -0.031186 0.062679" quat="-0.864482 -0.029839 -0.051684 0.499109" mass="0.000625"/>
      <geom class="wall" name="wall11_2" size="0.0015 0.00965 0.01259" pos="0.031186 -0.018005 0.062679" quat="-0.964204 -0.015446 -0.057645 0.258358" mass="0.000625"/>
      <geom class="wall" name="wall0_3" size="0.0015 0.01045 0.01259" pos="0.039011 0.000000 0.087679" quat="0.998218 0.000000 0.059679 0.000000" mass="0.000625"/>
      <geom class="wall" name="wall1_3" size="0.0015 0.01045 0.01259" pos="0.033784 0.019505 0.087679" quat="0.964204 -0.015446 0.057645 0.258358" mass="0.000625"/>
      <geom class="wall" name="wall2_3" size="0.0015 0.01045 0.01259" pos="0.019505 0.033784 0.087679" quat="0.864482 -0.029839 0.051684 0.499109" mass="0.000625"/>
      <geom class="wall" name="wall3_3" size="0.0015 0.01045 0.01259" pos="0.000000 0.039011 0.087679" quat="0.705846 -0.042199 0.042199 0.705846" mass="0.000625"/>
      <geom class="wall" name="wall4_3" size="0.0015 0.01045 0.01259" pos="-0.019505 0.033784 0.087679" quat="0.499109 -0.051684 0.029839 0.864482" mass="0.000625"/>
      <geom class="wall" name="wall5_3" size="0.0015 0.01045 0.01259" pos="-0.033784 0.019505 0.087679" quat="0.258358 -0.057645 0.015446 0.964204" mass="0.000625"/>
      <geom class="wall" name="wall6_3" size="0.0015 0.01045 0.01259" pos="-0.039011 0.000000 0.087679" quat="0.000000 -0.059679 0.000000 0.998218" mass="0.000625"/>
      <geom class="wall" name="wall7_3" size="0.0015 0.01045 0.01259" pos="-0.033784 -0.019505 0.087679" quat="-0.258358 -0.057645 -0.015446 0.964204" mass="0.000625"/>
      <geom class="wall" name="wall8_3" size="0.0015 0.01045 0.01259" pos="-0.019505 -0.033784 0.087679" quat="-0.499109 -0.051684 -0.029839 0.864482" mass="0.000625"/>
      <geom class="wall" name="wall9_3" size="0.0015 0.01045 0.01259" pos="-0.000000 -0.039011 0.087679" quat="-0.705846 -0.042199 -0.042199 0.705846" mass="0.000625"/>
      <geom class="wall" name="wall10_3" size="0.0015 0.01045 0.01259" pos="0.019505 -0.033784 0.087679" quat="-0.864482 -0.029839 -0.051684 0.499109" mass="0.000625"/>
      <geom class="wall" name="wall11_3" size="0.0015 0.01045 0.01259" pos="0.033784 -0.019505 0.087679" quat="-0.964204 -0.015446 -0.057645 0.258358" mass="0.000625"/>
      <geom class="wall" name="rib0" size="0.0031 0.004 0.0165" pos="0.02710 0.00000 0.0185" quat="1.000000 0.000000 0.000000 0.000000" mass="0.0005"/>
      <geom class="wall" name="rib4" size="0.0031 0.004 0.0165" pos="-0.01355 0.02347 0.0185" quat="0.500000 0.000000 0.000000 0.866025" mass="0.0005"/>
      <geom class="wall" name="rib8" size="0.0031 0.004 0.0165" pos="-0.01355 -0.02347 0.0185" quat="-0.500000 0.000000 0.000000 0.866025" mass="0.0005"/>
      <site name="inside" type="cylinder" size="0.03 0.049" pos="0 0 0.051" group="4" rgba="0 0 1 0.2"/>
      <site name="nest" pos="0 0 0.0350" size="0.002" group="4"/>
    </body>
  </worldbody>
</mujoco>
