<!--
  PR2-style parallel gripper from MuJoCo primitives.

  Frame: the mounting face (the PR2 palm frame, at the wrist roll joint) is the origin; z is the
  tool axis, pointing out of the palm; the jaws close along x. This is the frame convention of
  gripper_2f85.xml, so the same attachment_site convention (z out of the flange) serves both.

  Kept from the real gripper (PR2/pr2_common pr2_description, gripper_v0/gripper.urdf.xacro):
    * finger joints 0.07691 m from the palm (r_gripper_l_finger_joint origin x);
    * tool frame 0.18 m from the palm (r_gripper_tool_joint), here the `pinch` site, centred on
      the fingertip pads;
    * gap 0-0.09 m (virtual r_gripper_joint limits), i.e. 0.045 m of travel per jaw;
    * masses: palm 0.58007 kg, each finger 0.17126 + fingertip 0.04419 kg.
  Simplified: the real fingers are two rotating links whose tips a linkage keeps parallel; here
  each jaw is a slide joint (the pads stay parallel, which is what a fingertip grasp uses, and a
  linkage model is a known source of grasp instability in MuJoCo: menagerie #235, #156). The two
  slides are coupled by a joint equality and driven through a fixed tendon by one actuator, like
  the PR2's single gripper motor: ctrl 0 = open (gap 0.09), 1 = closed (gap 0).

  Grip force. The PR2 gripper controller is a P servo on the gap, p = 1000 N/m
  (PR2/pr2_robot pr2_controller_configuration/pr2_gripper_controllers.yaml), commanded with a
  `max_effort` in N (pr2_controllers_msgs/Pr2GripperCommand); the PR2 tutorials close "gently"
  with max_effort 50 N. In tendon coordinates (L = mean jaw travel, gap = 0.09 - 2 L, each jaw
  gets half the tendon force) p = 1000 N/m on the gap is kp = 4000 N/m on L, and a 50 N squeeze
  per jaw is a 100 N tendon force: forcerange +-100. With mu = 1 the pads then carry
  2 * 1 * 50 = 100 N, 20x the weight of a 0.5 kg object (and ~16x under a 0.8 g shake).
  gravcomp on every body: the arm is counterbalanced and its controller carries the hand.
  Pads: two boxes per jaw (more contact points), friction 1.0 (rubber fingertip pads), priority 1
  so the pad's friction and solref win over the object's (Menagerie 2F-85 README), condim 4 with
  torsional friction 0.02 m so a cylinder does not pivot between the pads.
  No <option> here: options belong to scene files (attach() conflicts otherwise).
-->
<mujoco model="pr2_gripper">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="pr2_gripper">
      <!--
        Jaw travel from fully open, 0..0.045 m. damping 50 N s/m caps a freely closing jaw at
        50 N / 50 = 1 m/s. Do not raise it to imitate the PR2's 0.2 m/s gap-speed limit
        (r_gripper_joint velocity): that needs ~400, and with implicitfast a damping that large on
        the jaw (h * damping / jaw mass > ~2) makes the pad contacts chatter - the constraint
        solver computes contact forces before the damping is integrated - and a held 0.3 kg box
        then slid 1.3 mm/s instead of 0.01. Rate-limit the command in the controller instead.
      -->
      <joint type="slide" range="0 0.045" armature="0.005" damping="50"/>
      <geom contype="1" conaffinity="1" group="3" mass="0"/>
      <default class="g_visual">
        <geom contype="0" conaffinity="0" group="2" mass="0" rgba="0.6 0.12 0.1 1"/>
        <default class="g_visual_finger">
          <geom rgba="0.55 0.55 0.57 1"/>
        </default>
      </default>
      <default class="g_collision">
        <geom group="3"/>
      </default>
      <default class="pad">
        <geom type="box" size="0.004 0.011 0.009" friction="1.0 0.02 0.001" priority="1" condim="4"
              solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.2 0.6 0.25 1" group="3"/>
      </default>
      <site size="0.005" group="4" rgba="0 1 0 1"/>
    </default>
  </default>

  <worldbody>
    <body name="palm" childclass="pr2_gripper" gravcomp="1">
      <!-- Palm inertial from the URDF (COM 0.06623 m out along the tool axis). -->
      <inertial mass="0.58007" pos="0.00053 -0.00119 0.06623" diaginertia="0.00068 0.00087 0.00035"/>
      <geom class="g_visual" type="box" size="0.03 0.028 0.04" pos="0 0 0.045"/>
      <geom class="g_collision" type="box" size="0.03 0.028 0.04" pos="0 0 0.045"/>
      <!-- PR2 gripper_tool_frame: 0.18 m from the palm, between the fingertip pads. -->
      <site name="pinch" pos="0 0 0.18"/>
      <!-- Wrist force/torque sensor frame: the mounting face (the sensors are added by the robot
           spec; the stock PR2 has none here, see lfd_bench.sim.robots.PR2). -->
      <site name="ft" pos="0 0 0"/>
      <!--
        Each jaw body sits at the finger-joint height (0.07691) with its origin on the plane of
        its pad's inner face at full opening (x = +-0.045). The finger link is set back 7 mm from
        the pad face so that only the pads touch a grasped object.
      -->
      <body name="left_finger" pos="0.045 0 0.07691" gravcomp="1">
        <inertial mass="0.21545" pos="0.01 0 0.06" diaginertia="0.0002 0.0002 0.00005"/>
        <joint name="left_finger" axis="-1 0 0"/>
        <geom class="g_visual_finger" type="box" size="0.006 0.01 0.043" pos="0.013 0 0.043"/>
        <geom class="g_collision" type="box" size="0.006 0.01 0.043" pos="0.013 0 0.043"/>
        <!-- Pads centred on the tool frame: 0.18 - 0.07691 = 0.10309, +-0.009. -->
        <geom class="g_visual_finger" type="box" size="0.004 0.011 0.018" pos="0.004 0 0.10309"
              rgba="0.2 0.6 0.25 1"/>
        <geom class="pad" pos="0.004 0 0.09409"/>
        <geom class="pad" pos="0.004 0 0.11209"/>
      </body>
      <body name="right_finger" pos="-0.045 0 0.07691" gravcomp="1">
        <inertial mass="0.21545" pos="-0.01 0 0.06" diaginertia="0.0002 0.0002 0.00005"/>
        <joint name="right_finger" axis="1 0 0"/>
        <geom class="g_visual_finger" type="box" size="0.006 0.01 0.043" pos="-0.013 0 0.043"/>
        <geom class="g_collision" type="box" size="0.006 0.01 0.043" pos="-0.013 0 0.043"/>
        <geom class="g_visual_finger" type="box" size="0.004 0.011 0.018" pos="-0.004 0 0.10309"
              rgba="0.2 0.6 0.25 1"/>
        <geom class="pad" pos="-0.004 0 0.09409"/>
        <geom class="pad" pos="-0.004 0 0.11209"/>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="palm" body2="left_finger"/>
    <exclude body1="palm" body2="right_finger"/>
    <exclude body1="left_finger" body2="right_finger"/>
  </contact>

  <tendon>
    <fixed name="split">
      <joint joint="left_finger" coef="0.5"/>
      <joint joint="right_finger" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="left_finger" joint2="right_finger" polycoef="0 1 0 0 0" solimp="0.95 0.99 0.001"
           solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- Tendon length 0..0.045 m; ctrl 0..1 maps onto it: gain = kp * 0.045, kp = 4000 N/m. -->
    <general name="fingers" class="pr2_gripper" tendon="split" ctrlrange="0 1" forcerange="-100 100"
             gaintype="fixed" gainprm="180" biastype="affine" biasprm="0 -4000 -40"/>
  </actuator>
</mujoco>
