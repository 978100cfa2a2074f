<!--
  HSR-like mobile manipulator built from primitives with the kinematic and inertial numbers of
  Toyota's hsrb4s URDF (hsr-project/hsrb_description, BSD-3-Clause-Clear). See README.md for the
  derivation and every deviation from the URDF. Robot only (menagerie style); scene.xml adds a world.
-->
<mujoco model="hsrb">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="hsrb">
      <joint damping="1" armature="0.05"/>
      <geom contype="2" conaffinity="1" friction="1 0.02 0.001" solref="0.005 1"/>
      <intvelocity inheritrange="1"/>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" density="0"/>
      </default>
      <default class="collision">
        <geom group="3" density="0"/>
      </default>
      <default class="base_slide">
        <joint type="slide" damping="0" armature="0" limited="false"/>
      </default>
      <default class="base_yaw">
        <joint type="hinge" axis="0 0 1" damping="0" armature="0" limited="false"/>
      </default>
      <default class="lift">
        <joint type="slide" axis="0 0 1" damping="1" armature="1"/>
      </default>
      <default class="arm">
        <joint type="hinge" damping="1" armature="0.1"/>
      </default>
      <default class="wrist">
        <joint type="hinge" damping="0.5" armature="0.02"/>
      </default>
      <default class="head">
        <joint type="hinge" damping="1" armature="0.02"/>
      </default>
      <default class="finger">
        <!-- The hand motor's speed-torque line (back-EMF and gear train as joint damping, the
             same on both mirrored fingers): at the grip's full 1 N m the fingers cannot turn
             faster than 1 / (2 x 0.55) = 0.91 rad/s, under the URDF hand_motor_joint
             velocity limit of 1.0 rad/s, however the set-point leads (README "Limits"). -->
        <joint type="hinge" damping="0.55" armature="0.002"/>
        <geom group="3" type="box" size="0.009 0.006 0.05" pos="0 0 0.05" density="0"
          friction="1.5 0.02 0.001" rgba="0.15 0.15 0.15 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base_footprint" childclass="hsrb">
      <!-- Omnidirectional base: planar x / y / yaw joints (world-frame slides, then yaw). -->
      <joint name="base_x_joint" class="base_slide" axis="1 0 0"/>
      <joint name="base_y_joint" class="base_slide" axis="0 1 0"/>
      <joint name="base_yaw_joint" class="base_yaw"/>
      <!-- base_link (real 11.02 kg) + base_roll_link (10.24 kg) + wheels and casters (1.2 kg)
           + 3.8 kg so the whole robot weighs Toyota's published 37 kg. -->
      <inertial pos="-0.023 0 0.12" mass="26.26" diaginertia="0.45 0.43 0.30"/>
      <geom name="base_collision" class="collision" type="cylinder" size="0.215 0.12"
        pos="0 0 0.135"/>
      <geom name="base_shell" class="visual" type="cylinder" size="0.215 0.12" pos="0 0 0.135"
        rgba="0.92 0.92 0.92 1"/>
      <geom name="base_bumper" class="visual" type="cylinder" size="0.218 0.02" pos="0 0 0.05"
        rgba="0.25 0.25 0.25 1"/>
      <geom name="base_r_drive_wheel" class="visual" type="cylinder" size="0.04 0.015"
        pos="-0.11 -0.133 0.04" zaxis="0 1 0" rgba="0.2 0.2 0.2 1"/>
      <geom name="base_l_drive_wheel" class="visual" type="cylinder" size="0.04 0.015"
        pos="-0.11 0.133 0.04" zaxis="0 1 0" rgba="0.2 0.2 0.2 1"/>
      <geom name="base_laser" class="visual" type="cylinder" size="0.025 0.02"
        pos="0.1675 0 0.1844" rgba="0.1 0.1 0.1 1"/>
      <!-- Satchel for deliverables, hung on the rear of the base behind the torso column. -->
      <body name="tray_link" pos="-0.215 0 0.3">
        <geom name="tray_bottom" class="collision" type="box" size="0.05 0.12 0.005"/>
        <geom name="tray_wall_back" class="collision" type="box" size="0.005 0.12 0.04"
          pos="-0.045 0 0.04"/>
        <!-- Front and side walls: deliverables stand in the satchel by contact alone. -->
        <geom name="tray_wall_front" class="collision" type="box" size="0.005 0.12 0.04"
          pos="0.045 0 0.04"/>
        <geom name="tray_wall_left" class="collision" type="box" size="0.05 0.005 0.04"
          pos="0 0.115 0.04"/>
        <geom name="tray_wall_right" class="collision" type="box" size="0.05 0.005 0.04"
          pos="0 -0.115 0.04"/>
        <geom name="tray_visual" class="visual" type="box" size="0.05 0.12 0.005"
          rgba="0.3 0.3 0.35 1"/>
        <geom name="tray_wall_back_visual" class="visual" type="box" size="0.005 0.12 0.04"
          pos="-0.045 0 0.04" rgba="0.3 0.3 0.35 1"/>
        <geom name="tray_wall_front_visual" class="visual" type="box" size="0.005 0.12 0.04"
          pos="0.045 0 0.04" rgba="0.3 0.3 0.35 1"/>
        <geom name="tray_wall_left_visual" class="visual" type="box" size="0.05 0.005 0.04"
          pos="0 0.115 0.04" rgba="0.3 0.3 0.35 1"/>
        <geom name="tray_wall_right_visual" class="visual" type="box" size="0.05 0.005 0.04"
          pos="0 -0.115 0.04" rgba="0.3 0.3 0.35 1"/>
        <site name="tray_site" pos="0 0 0.005" size="0.01" group="5"/>
      </body>
      <site name="base_range_sensor" pos="0.1675 0 0.1844" size="0.01" group="5"/>
      <site name="base_range_sensor_front" pos="0.1675 0 0.1844" zaxis="1 0 0" size="0.005"
        group="5"/>

      <!-- Torso: follows arm_lift_joint at half its travel (equality below, URDF mimic 0.5). -->
      <body name="torso_lift_link" pos="0 0 0.752">
        <joint name="torso_lift_joint" class="lift" range="0 0.345"/>
        <inertial pos="-0.051142 0.003454 -0.2905" mass="3.420779"
          diaginertia="0.1045 0.105 0.01284"/>
        <geom name="torso_collision" class="collision" type="box" size="0.07 0.09 0.25"
          pos="-0.09 0 -0.27"/>
        <geom name="torso_visual" class="visual" type="box" size="0.07 0.09 0.25"
          pos="-0.09 0 -0.27" rgba="0.92 0.92 0.92 1"/>
        <body name="head_pan_link">
          <joint name="head_pan_joint" class="head" axis="0 0 1" range="-3.84 1.75"/>
          <inertial pos="0.001724 -0.001969 -0.028886" mass="0.571903"
            diaginertia="0.00097 0.00065 0.00077"/>
          <geom name="head_pan_visual" class="visual" type="cylinder" size="0.05 0.03"
            pos="0 0 -0.03" rgba="0.25 0.25 0.25 1"/>
          <body name="head_tilt_link" pos="0.02 0 0">
            <joint name="head_tilt_joint" class="head" axis="0 -1 0" range="-1.57 0.52"/>
            <inertial pos="-0.055376 -0.002436 0.117733" mass="2.123802"
              diaginertia="0.01941 0.01498 0.01167"/>
            <geom name="head_collision" class="collision" type="box" size="0.08 0.12 0.075"
              pos="-0.07 0 0.095"/>
            <geom name="head_visual" class="visual" type="box" size="0.08 0.12 0.075"
              pos="-0.07 0 0.095" rgba="0.92 0.92 0.92 1"/>
            <geom name="head_rgbd_visual" class="visual" type="box" size="0.02 0.09 0.02"
              pos="-0.105 0.022 0.215" rgba="0.1 0.1 0.1 1"/>
            <!-- head_rgbd_sensor_link: looks along +x of head_tilt_link, image up = +z. -->
            <camera name="head_rgbd" pos="-0.079796 0.022 0.215172" xyaxes="0 -1 0 0 0 1"
              fovy="60"/>
          </body>
        </body>
      </body>

      <body name="arm_lift_link" pos="0 0 0.34">
        <!-- The lift is a geared screw axis: its motor's rotor inertia, reflected through the
             screw, as armature, and the screw's viscous drag as damping. With the servo's
             velocity gain (kv below) a push on the torso or shoulder within the motor's 300 N
             changes the lift's speed by push / 15300 N s/m, so at the command layer's 0.19 m/s
             it stays under the URDF's 0.2 m/s (README "Limits"). -->
        <joint name="arm_lift_joint" class="lift" range="0 0.69" armature="40" damping="300"/>
        <inertial pos="0.051549 0.042438 -0.064145" mass="1.275819"
          diaginertia="0.004633 0.008065 0.007672"/>
        <geom name="shoulder_collision" class="collision" type="box" size="0.08 0.07 0.05"
          pos="0.07 0.04 -0.03"/>
        <geom name="shoulder_visual" class="visual" type="box" size="0.08 0.07 0.05"
          pos="0.07 0.04 -0.03" rgba="0.85 0.1 0.1 1"/>
        <body name="arm_flex_link" pos="0.141 0.078 0">
          <joint name="arm_flex_joint" class="arm" axis="0 -1 0" range="-2.62 0"/>
          <inertial pos="0.000632 0.006404 0.118529" mass="1.339295"
            diaginertia="0.007528 0.007102 0.001552"/>
          <geom name="upper_arm_collision" class="collision" type="capsule" size="0.045"
            fromto="0 0 0 0 0 0.3"/>
          <geom name="upper_arm_visual" class="visual" type="capsule" size="0.045"
            fromto="0 0 0 0 0 0.3" rgba="0.92 0.92 0.92 1"/>
          <body name="arm_roll_link" pos="0.005 0 0.345">
            <joint name="arm_roll_joint" class="arm" axis="0 0 1" range="-2.09 3.84"/>
            <inertial pos="-0.006927 0.002039 -0.064837" mass="0.247936"
              diaginertia="0.004267 0.00078 0.00412"/>
            <geom name="arm_roll_visual" class="visual" type="cylinder" size="0.04 0.03"
              pos="0 0 -0.03" rgba="0.25 0.25 0.25 1"/>
            <body name="wrist_flex_link">
              <joint name="wrist_flex_joint" class="wrist" axis="0 -1 0" range="-1.92 1.22"/>
              <inertial pos="0.000131 -0.003929 0.00217" mass="0.681225"
                diaginertia="0.0001 0.0001 0.0001"/>
              <geom name="wrist_flex_visual" class="visual" type="cylinder" size="0.035 0.04"
                zaxis="0 1 0" rgba="0.25 0.25 0.25 1"/>
              <body name="wrist_ft_sensor_mount_link">
                <joint name="wrist_roll_joint" class="wrist" axis="0 0 1" range="-1.92 3.67"/>
                <inertial pos="0 0 0.03" mass="0.01" diaginertia="1e-5 1e-5 1e-5"/>
                <geom name="wrist_mount_visual" class="visual" type="cylinder" size="0.025 0.035"
                  pos="0 0 0.035" rgba="0.3 0.3 0.3 1"/>
                <!-- Everything below the F/T sensor: wrist_roll_link, the palm and fingers. -->
                <body name="wrist_roll_link">
                  <site name="wrist_ft_sensor" pos="0 0 0.0735" size="0.012" group="5"/>
                  <inertial pos="-0.001416 -0.001547 0.081689" mass="0.761692"
                    diaginertia="0.0008 0.00077 0.00045"/>
                  <geom name="wrist_roll_visual" class="visual" type="cylinder" size="0.04 0.03"
                    pos="0 0 0.1035" rgba="0.85 0.1 0.1 1"/>
                  <body name="hand_palm_link" pos="0.012 0 0.1405" quat="0 0 0 1">
                    <inertial pos="0 0 0.01" mass="0.15" diaginertia="1e-4 1e-4 1e-4"/>
                    <geom name="palm_collision" class="collision" type="box"
                      size="0.03 0.045 0.012" pos="0 0 0.012"/>
                    <geom name="palm_visual" class="visual" type="box" size="0.03 0.045 0.012"
                      pos="0 0 0.012" rgba="0.2 0.2 0.2 1"/>
                    <site name="grasp_site" pos="0 0 0.085" size="0.01" group="5"/>
                    <body name="hand_l_finger_link" pos="0 0.03 0.024">
                      <joint name="hand_motor_joint" class="finger" axis="-1 0 0"
                        range="-0.798 1.24"/>
                      <inertial pos="0 0 0.05" mass="0.07" diaginertia="6e-5 6e-5 1e-5"/>
                      <geom name="hand_l_finger" class="finger"/>
                    </body>
                    <body name="hand_r_finger_link" pos="0 -0.03 0.024">
                      <joint name="hand_r_proximal_joint" class="finger" axis="1 0 0"
                        range="-0.798 1.24"/>
                      <inertial pos="0 0 0.05" mass="0.07" diaginertia="6e-5 6e-5 1e-5"/>
                      <geom name="hand_r_finger" class="finger"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <!-- URDF mimic: torso_lift_joint = 0.5 * arm_lift_joint; right finger mirrors the motor. -->
    <joint name="torso_follows_lift" joint1="torso_lift_joint" joint2="arm_lift_joint"
      polycoef="0 0.5 0 0 0" solref="0.005 1"/>
    <joint name="fingers_mirror" joint1="hand_r_proximal_joint" joint2="hand_motor_joint"
      polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- Base: the commanded velocity is the activation of an integrator actuator whose control
         is the acceleration, so the model itself bounds both (ctrlrange = acceleration limit of
         Toyota's tmc_velocity_acceleration_limiter, actrange = the HSR's top speed). The servo
         force is bounded by the two drive wheels' effort (URDF 11.067 N m / 0.040 m radius each).
         See README.md "Limits". -->
    <general name="base_vx" joint="base_x_joint" dyntype="integrator" gaintype="fixed"
      biastype="affine" gainprm="2000" biasprm="0 0 -2000" ctrlrange="-1 1" actlimited="true"
      actrange="-0.22 0.22" forcerange="-553.35 553.35"/>
    <general name="base_vy" joint="base_y_joint" dyntype="integrator" gaintype="fixed"
      biastype="affine" gainprm="2000" biasprm="0 0 -2000" ctrlrange="-1 1" actlimited="true"
      actrange="-0.22 0.22" forcerange="-553.35 553.35"/>
    <general name="base_wz" joint="base_yaw_joint" dyntype="integrator" gaintype="fixed"
      biastype="affine" gainprm="100" biasprm="0 0 -100" ctrlrange="-1 1" actlimited="true"
      actrange="-1 1" forcerange="-73.6 73.6"/>
    <!-- Arm, head, hand: integrated-velocity servos. The control is the velocity of the position
         set-point (ctrlrange = the URDF joint velocity limit), the activation is the set-point
         (actrange = the joint range), the force is clamped to the URDF effort limit. -->
    <intvelocity name="arm_lift" joint="arm_lift_joint" kp="285000" kv="15000" ctrlrange="-0.2 0.2"
      forcerange="-300 300" class="hsrb"/>
    <intvelocity name="arm_flex" joint="arm_flex_joint" kp="1000" kv="60" ctrlrange="-1.2 1.2"
      forcerange="-100 100" class="hsrb"/>
    <intvelocity name="arm_roll" joint="arm_roll_joint" kp="300" kv="15" ctrlrange="-2 2"
      forcerange="-100 100" class="hsrb"/>
    <intvelocity name="wrist_flex" joint="wrist_flex_joint" kp="300" kv="10"
      ctrlrange="-1.5 1.5" forcerange="-100 100" class="hsrb"/>
    <intvelocity name="wrist_roll" joint="wrist_roll_joint" kp="100" kv="4" ctrlrange="-1.5 1.5"
      forcerange="-100 100" class="hsrb"/>
    <intvelocity name="head_pan" joint="head_pan_joint" kp="50" kv="3" ctrlrange="-1 1"
      forcerange="-100 100" class="hsrb"/>
    <intvelocity name="head_tilt" joint="head_tilt_joint" kp="100" kv="8" ctrlrange="-1 1"
      forcerange="-100 100" class="hsrb"/>
    <!-- Grip torque: hsrb_interface's Gripper.grasp effort range is -1 .. 0 N m. -->
    <intvelocity name="grip" joint="hand_motor_joint" kp="20" kv="0.4" ctrlrange="-1 1"
      forcerange="-1 1" class="hsrb"/>
  </actuator>

  <sensor>
    <force name="wrist_ft_sensor_force" site="wrist_ft_sensor"/>
    <torque name="wrist_ft_sensor_torque" site="wrist_ft_sensor"/>
    <rangefinder name="base_range_sensor_front_range" site="base_range_sensor_front"/>
    <jointpos name="arm_lift_joint_pos" joint="arm_lift_joint"/>
    <jointpos name="hand_motor_joint_pos" joint="hand_motor_joint"/>
  </sensor>

  <keyframe>
    <!-- HSR "go" pose: arm folded beside the torso, hand pointing down, gripper half open. -->
    <key name="home"
      qpos="0 0 0  0  0 0  0 0 -1.5708 -1.5708 0  0.5 0.5"
      act="0 0 0  0 0 -1.5708 -1.5708 0  0 0  0.5"/>
  </keyframe>
</mujoco>
