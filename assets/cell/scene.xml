<mujoco model="hri_cell">
  <compiler autolimits="true" angle="radian"/>
  <option timestep="0.002" integrator="implicitfast" cone="pyramidal" iterations="20" ls_iterations="8" noslip_iterations="2">
    <flag sleep="enable"/>
  </option>
  <visual>
    <global azimuth="120" elevation="-25" offwidth="640" offheight="480"/>
    <quality shadowsize="0"/>
    <headlight ambient="0.34999999999999998 0.34999999999999998 0.34999999999999998" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
  </visual>
  <default>
    <default class="/"/>
    <default class="counter/">
      <default class="counter/counter">
        <geom type="box" contype="1" conaffinity="3" friction="1 0.02 0.001" rgba="0.55000000000000004 0.41999999999999998 0.29999999999999999 1"/>
      </default>
    </default>
    <default class="clerk/">
      <default class="clerk/clerk">
        <joint armature="0.20000000000000001" damping="20"/>
        <geom contype="0" conaffinity="0" group="2" density="0" rgba="0.34999999999999998 0.45000000000000001 0.75 1"/>
        <position forcerange="-80 80" kp="2000" kv="150"/>
        <default class="clerk/pad">
          <joint type="slide" axis="1 0 0" armature="0.01" damping="2"/>
          <geom type="box" contype="1" conaffinity="3" condim="4" group="0" size="0.0040000000000000001 0.014999999999999999 0.035000000000000003" friction="1.5 0.050000000000000003 0.001" density="2000" solref="0.0050000000000000001 1" rgba="0.14999999999999999 0.14999999999999999 0.20000000000000001 1"/>
          <position forcerange="-12 12" kp="400" kv="8"/>
        </default>
      </default>
    </default>
    <default class="desk/">
      <default class="desk/desk">
        <geom type="box" contype="1" conaffinity="3" friction="1 0.02 0.001" rgba="0.45000000000000001 0.34999999999999998 0.25 1"/>
      </default>
    </default>
    <default class="hsrb/">
      <default class="hsrb/hsrb">
        <joint armature="0.050000000000000003" damping="1"/>
        <geom contype="2" conaffinity="1" friction="1 0.02 0.001" solref="0.0050000000000000001 1"/>
        <intvelocity inheritrange="1"/>
        <default class="hsrb/visual">
          <geom contype="0" conaffinity="0" group="2" density="0"/>
        </default>
        <default class="hsrb/collision">
          <geom group="3" density="0"/>
        </default>
        <default class="hsrb/base_slide">
          <joint type="slide" limited="false" armature="0" damping="0"/>
        </default>
        <default class="hsrb/base_yaw">
          <joint type="hinge" axis="0 0 1" limited="false" armature="0" damping="0"/>
        </default>
        <default class="hsrb/lift">
          <joint type="slide" axis="0 0 1" armature="1" damping="1"/>
        </default>
        <default class="hsrb/arm">
          <joint type="hinge" armature="0.10000000000000001" damping="1"/>
        </default>
        <default class="hsrb/wrist">
          <joint type="hinge" armature="0.02" damping="0.5"/>
        </default>
        <default class="hsrb/head">
          <joint type="hinge" armature="0.02" damping="1"/>
        </default>
        <default class="hsrb/finger">
          <joint type="hinge" armature="0.002" damping="0.55000000000000004"/>
          <geom type="box" group="3" size="0.0089999999999999993 0.0060000000000000001 0.050000000000000003" friction="1.5 0.02 0.001" density="0" pos="0 0 0.050000000000000003" rgba="0.14999999999999999 0.14999999999999999 0.14999999999999999 1"/>
        </default>
      </default>
    </default>
    <default class="person_1/">
      <default class="person_1/person">
        <geom type="capsule" contype="1" conaffinity="1" group="1" rgba="0.25 0.45000000000000001 0.75 1"/>
      </default>
    </default>
    <default class="person_2/">
      <default class="person_2/person">
        <geom type="capsule" contype="1" conaffinity="1" group="1" rgba="0.25 0.45000000000000001 0.75 1"/>
      </default>
    </default>
    <default class="worker/">
      <default class="worker/worker">
        <joint type="hinge" axis="0 1 0" armature="0.050000000000000003" damping="2"/>
        <geom type="capsule" contype="0" conaffinity="2" group="1" rgba="0.69999999999999996 0.34999999999999998 0.29999999999999999 1"/>
        <position kp="400" dampratio="1"/>
      </default>
      <default class="worker/pad">
        <geom type="box" contype="0" conaffinity="1" condim="4" group="1" size="0.02 0.0080000000000000002 0.0030000000000000001" friction="1.5 0.050000000000000003 0.001" solref="0.0040000000000000001 1" rgba="0.90000000000000002 0.75 0.65000000000000002 1"/>
      </default>
    </default>
    <default class="work_0/"/>
    <default class="work_1/"/>
    <default class="deliverable_0/"/>
    <default class="deliverable_1/"/>
    <default class="deliverable_2/"/>
  </default>
  <asset>
    <texture name="skybox" class="/" type="skybox" builtin="gradient" rgb1="0.55000000000000004 0.65000000000000002 0.80000000000000004" rgb2="0.10000000000000001 0.10000000000000001 0.14999999999999999" width="64" height="64"/>
    <texture name="floor" class="/" type="2d" builtin="checker" rgb1="0.71999999999999997 0.71999999999999997 0.69999999999999996" rgb2="0.62 0.62 0.59999999999999998" width="64" height="64"/>
    <material name="floor" class="/" texture="floor" texrepeat="8 8" reflectance="0"/>
  </asset>
  <worldbody>
    <light name="key" class="/" directional="true" castshadow="false" pos="0 -2 4" dir="0.20000000000000001 0.40000000000000002 -1" diffuse="0.59999999999999998 0.59999999999999998 0.59999999999999998"/>
    <light name="fill" class="/" directional="true" castshadow="false" pos="2 2 4" dir="-0.20000000000000001 -0.29999999999999999 -1" diffuse="0.29999999999999999 0.29999999999999999 0.29999999999999999"/>
    <geom name="floor" class="/" type="plane" size="12 12 0.10000000000000001" material="floor"/>
    <body pos="-0.69999999999999996 0 0" euler="0 0 3.1415926535897931" name="counter/">
      <geom name="counter/cabinet" class="counter/counter" size="0.25 0.5 0.34999999999999998" pos="0 0 0.34999999999999998"/>
      <geom name="counter/top" class="counter/counter" size="0.27000000000000002 0.52000000000000002 0.01" pos="0 0 0.70999999999999996" rgba="0.80000000000000004 0.80000000000000004 0.78000000000000003 1"/>
      <site name="counter/drop_site" class="counter/" group="5" pos="-0.070000000000000007 0 0.71999999999999997" size="0.02"/>
    </body>
    <body pos="-0.69999999999999996 0 0" name="clerk/">
      <geom name="clerk/stock_shelf" class="clerk/" type="box" contype="1" conaffinity="3" size="0.17000000000000001 0.25 0.35999999999999999" friction="1 0.02 0.001" pos="-0.55000000000000004 0 0.35999999999999999" rgba="0.45000000000000001 0.34999999999999998 0.25 1"/>
      <geom name="clerk/stock_top" class="clerk/" type="box" contype="1" conaffinity="3" size="0.17999999999999999 0.26000000000000001 0.01" friction="1 0.02 0.001" pos="-0.55000000000000004 0 0.70999999999999996" rgba="0.75 0.75 0.69999999999999996 1"/>
      <site name="clerk/stock_site" class="clerk/" group="5" pos="-0.55000000000000004 0 0.71999999999999997" size="0.02"/>
      <geom name="clerk/post_l" class="clerk/clerk" type="cylinder" size="0.02 0.69999999999999996" pos="-0.80000000000000004 0.59999999999999998 0.69999999999999996"/>
      <geom name="clerk/post_r" class="clerk/clerk" type="cylinder" size="0.02 0.69999999999999996" pos="-0.80000000000000004 -0.59999999999999998 0.69999999999999996"/>
      <geom name="clerk/beam" class="clerk/clerk" type="box" size="0.02 0.62 0.02" pos="-0.80000000000000004 0 1.3999999999999999"/>
      <body name="clerk/carriage_x" childclass="clerk/clerk" pos="0 0 1.3999999999999999" gravcomp="1">
        <inertial pos="0 0 0" mass="2" diaginertia="0.02 0.02 0.02"/>
        <joint name="clerk/x" type="slide" axis="1 0 0" range="-0.75 0.45000000000000001"/>
        <geom name="clerk/rail_x" type="box" size="0.029999999999999999 0.02 0.02"/>
        <body name="clerk/carriage_y" gravcomp="1">
          <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
          <joint name="clerk/y" type="slide" axis="0 1 0" range="-0.5 0.5"/>
          <geom name="clerk/rail_y" type="box" size="0.029999999999999999 0.029999999999999999 0.029999999999999999"/>
          <body name="clerk/hand" gravcomp="1">
            <inertial pos="0 0 0.050000000000000003" mass="1" diaginertia="0.0050000000000000001 0.0050000000000000001 0.0050000000000000001"/>
            <joint name="clerk/z" type="slide" axis="0 0 1" range="-1.1000000000000001 -0.25"/>
            <joint name="clerk/yaw" type="hinge" axis="0 0 1" range="-0.29999999999999999 3.4500000000000002" armature="0.02" damping="1"/>
            <geom name="clerk/wrist" type="cylinder" size="0.012 0.59999999999999998" pos="0 0 0.68999999999999995"/>
            <geom name="clerk/palm" type="box" size="0.13500000000000001 0.02 0.0080000000000000002" pos="0 0 0.085000000000000006"/>
            <site name="clerk/grip_site" group="5" pos="0 0 0" size="0.01"/>
            <body name="clerk/pad_a" pos="-0.125 0 0" gravcomp="1">
              <joint name="clerk/pad_a" class="clerk/pad" range="0 0.12"/>
              <geom name="clerk/pad_a" class="clerk/pad"/>
              <geom name="clerk/pad_a_stem" type="box" size="0.0030000000000000001 0.01 0.025000000000000001" pos="0 0 0.055"/>
            </body>
            <body name="clerk/pad_b" pos="0.125 0 0" gravcomp="1">
              <joint name="clerk/pad_b" class="clerk/pad" range="-0.12 0"/>
              <geom name="clerk/pad_b" class="clerk/pad"/>
              <geom name="clerk/pad_b_stem" type="box" size="0.0030000000000000001 0.01 0.025000000000000001" pos="0 0 0.055"/>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body pos="4.3499999999999996 0 0" name="desk/">
      <geom name="desk/top" class="desk/desk" size="0.29999999999999999 0.59999999999999998 0.014999999999999999" pos="0 0 0.70499999999999996"/>
      <geom name="desk/leg_left" class="desk/desk" size="0.28000000000000003 0.02 0.34499999999999997" pos="0 0.56000000000000005 0.34499999999999997"/>
      <geom name="desk/leg_right" class="desk/desk" size="0.28000000000000003 0.02 0.34499999999999997" pos="0 -0.56000000000000005 0.34499999999999997"/>
      <geom name="desk/chair_seat" class="desk/desk" size="0.20000000000000001 0.20000000000000001 0.029999999999999999" pos="0.55000000000000004 0 0.45000000000000001" rgba="0.20000000000000001 0.25 0.34999999999999998 1"/>
      <geom name="desk/chair_back" class="desk/desk" size="0.029999999999999999 0.20000000000000001 0.25" pos="0.75 0 0.71999999999999997" rgba="0.20000000000000001 0.25 0.34999999999999998 1"/>
      <geom name="desk/chair_post" class="desk/desk" size="0.029999999999999999 0.029999999999999999 0.20999999999999999" pos="0.55000000000000004 0 0.20999999999999999" rgba="0.20000000000000001 0.20000000000000001 0.20000000000000001 1"/>
      <site name="desk/inbox_site" class="desk/" group="5" pos="-0.10000000000000001 0.34999999999999998 0.71999999999999997" size="0.02"/>
    </body>
    <body name="hsrb/">
      <body name="hsrb/base_footprint" childclass="hsrb/hsrb">
        <joint name="hsrb/base_x_joint" class="hsrb/base_slide" axis="1 0 0"/>
        <joint name="hsrb/base_y_joint" class="hsrb/base_slide" axis="0 1 0"/>
        <joint name="hsrb/base_yaw_joint" class="hsrb/base_yaw"/>
        <inertial pos="-0.023 0 0.12" mass="26.260000000000002" diaginertia="0.45000000000000001 0.42999999999999999 0.29999999999999999"/>
        <geom name="hsrb/base_collision" class="hsrb/collision" type="cylinder" size="0.215 0.12" pos="0 0 0.13500000000000001"/>
        <geom name="hsrb/base_shell" class="hsrb/visual" type="cylinder" size="0.215 0.12" pos="0 0 0.13500000000000001" rgba="0.92000000000000004 0.92000000000000004 0.92000000000000004 1"/>
        <geom name="hsrb/base_bumper" class="hsrb/visual" type="cylinder" size="0.218 0.02" pos="0 0 0.050000000000000003" rgba="0.25 0.25 0.25 1"/>
        <geom name="hsrb/base_r_drive_wheel" class="hsrb/visual" type="cylinder" size="0.040000000000000001 0.014999999999999999" pos="-0.11 -0.13300000000000001 0.040000000000000001" zaxis="0 1 0" rgba="0.20000000000000001 0.20000000000000001 0.20000000000000001 1"/>
        <geom name="hsrb/base_l_drive_wheel" class="hsrb/visual" type="cylinder" size="0.040000000000000001 0.014999999999999999" pos="-0.11 0.13300000000000001 0.040000000000000001" zaxis="0 1 0" rgba="0.20000000000000001 0.20000000000000001 0.20000000000000001 1"/>
        <geom name="hsrb/base_laser" class="hsrb/visual" type="cylinder" size="0.025000000000000001 0.02" pos="0.16750000000000001 0 0.18440000000000001" rgba="0.10000000000000001 0.10000000000000001 0.10000000000000001 1"/>
        <body name="hsrb/tray_link" pos="-0.215 0 0.29999999999999999">
          <geom name="hsrb/tray_bottom" class="hsrb/collision" type="box" size="0.050000000000000003 0.12 0.0050000000000000001"/>
          <geom name="hsrb/tray_wall_back" class="hsrb/collision" type="box" size="0.0050000000000000001 0.12 0.040000000000000001" pos="-0.044999999999999998 0 0.040000000000000001"/>
          <geom name="hsrb/tray_wall_front" class="hsrb/collision" type="box" size="0.0050000000000000001 0.12 0.040000000000000001" pos="0.044999999999999998 0 0.040000000000000001"/>
          <geom name="hsrb/tray_wall_left" class="hsrb/collision" type="box" size="0.050000000000000003 0.0050000000000000001 0.040000000000000001" pos="0 0.115 0.040000000000000001"/>
          <geom name="hsrb/tray_wall_right" class="hsrb/collision" type="box" size="0.050000000000000003 0.0050000000000000001 0.040000000000000001" pos="0 -0.115 0.040000000000000001"/>
          <geom name="hsrb/tray_visual" class="hsrb/visual" type="box" size="0.050000000000000003 0.12 0.0050000000000000001" rgba="0.29999999999999999 0.29999999999999999 0.34999999999999998 1"/>
          <geom name="hsrb/tray_wall_back_visual" class="hsrb/visual" type="box" size="0.0050000000000000001 0.12 0.040000000000000001" pos="-0.044999999999999998 0 0.040000000000000001" rgba="0.29999999999999999 0.29999999999999999 0.34999999999999998 1"/>
          <geom name="hsrb/tray_wall_front_visual" class="hsrb/visual" type="box" size="0.0050000000000000001 0.12 0.040000000000000001" pos="0.044999999999999998 0 0.040000000000000001" rgba="0.29999999999999999 0.29999999999999999 0.34999999999999998 1"/>
          <geom name="hsrb/tray_wall_left_visual" class="hsrb/visual" type="box" size="0.050000000000000003 0.0050000000000000001 0.040000000000000001" pos="0 0.115 0.040000000000000001" rgba="0.29999999999999999 0.29999999999999999 0.34999999999999998 1"/>
          <geom name="hsrb/tray_wall_right_visual" class="hsrb/visual" type="box" size="0.050000000000000003 0.0050000000000000001 0.040000000000000001" pos="0 -0.115 0.040000000000000001" rgba="0.29999999999999999 0.29999999999999999 0.34999999999999998 1"/>
          <site name="hsrb/tray_site" group="5" pos="0 0 0.0050000000000000001" size="0.01"/>
        </body>
        <site name="hsrb/base_range_sensor" group="5" pos="0.16750000000000001 0 0.18440000000000001" size="0.01"/>
        <site name="hsrb/base_range_sensor_front" group="5" pos="0.16750000000000001 0 0.18440000000000001" zaxis="1 0 0" size="0.0050000000000000001"/>
        <body name="hsrb/torso_lift_link" pos="0 0 0.752">
          <joint name="hsrb/torso_lift_joint" class="hsrb/lift" range="0 0.34499999999999997"/>
          <inertial pos="-0.051142 0.003454 -0.29049999999999998" mass="3.420779" diaginertia="0.1045 0.105 0.012840000000000001"/>
          <geom name="hsrb/torso_collision" class="hsrb/collision" type="box" size="0.070000000000000007 0.089999999999999997 0.25" pos="-0.089999999999999997 0 -0.27000000000000002"/>
          <geom name="hsrb/torso_visual" class="hsrb/visual" type="box" size="0.070000000000000007 0.089999999999999997 0.25" pos="-0.089999999999999997 0 -0.27000000000000002" rgba="0.92000000000000004 0.92000000000000004 0.92000000000000004 1"/>
          <body name="hsrb/head_pan_link">
            <joint name="hsrb/head_pan_joint" class="hsrb/head" axis="0 0 1" range="-3.8399999999999999 1.75"/>
            <inertial pos="0.0017240000000000001 -0.0019689999999999998 -0.028885999999999998" mass="0.57190300000000005" diaginertia="0.00097000000000000005 0.00064999999999999997 0.00076999999999999996"/>
            <geom name="hsrb/head_pan_visual" class="hsrb/visual" type="cylinder" size="0.050000000000000003 0.029999999999999999" pos="0 0 -0.029999999999999999" rgba="0.25 0.25 0.25 1"/>
            <body name="hsrb/head_tilt_link" pos="0.02 0 0">
              <joint name="hsrb/head_tilt_joint" class="hsrb/head" axis="0 -1 0" range="-1.5700000000000001 0.52000000000000002"/>
              <inertial pos="-0.055376000000000002 -0.0024359999999999998 0.117733" mass="2.123802" diaginertia="0.01941 0.01498 0.01167"/>
              <geom name="hsrb/head_collision" class="hsrb/collision" type="box" size="0.080000000000000002 0.12 0.074999999999999997" pos="-0.070000000000000007 0 0.095000000000000001"/>
              <geom name="hsrb/head_visual" class="hsrb/visual" type="box" size="0.080000000000000002 0.12 0.074999999999999997" pos="-0.070000000000000007 0 0.095000000000000001" rgba="0.92000000000000004 0.92000000000000004 0.92000000000000004 1"/>
              <geom name="hsrb/head_rgbd_visual" class="hsrb/visual" type="box" size="0.02 0.089999999999999997 0.02" pos="-0.105 0.021999999999999999 0.215" rgba="0.10000000000000001 0.10000000000000001 0.10000000000000001 1"/>
              <camera name="hsrb/head_rgbd" fovy="60" pos="-0.079796000000000006 0.021999999999999999 0.215172" xyaxes="0 -1 0 0 0 1"/>
            </body>
          </body>
        </body>
        <body name="hsrb/arm_lift_link" pos="0 0 0.34000000000000002">
          <joint name="hsrb/arm_lift_joint" class="hsrb/lift" range="0 0.68999999999999995" armature="40" damping="300"/>
          <inertial pos="0.051548999999999998 0.042437999999999997 -0.064144999999999994" mass="1.275819" diaginertia="0.004633 0.0080649999999999993 0.007672"/>
          <geom name="hsrb/shoulder_collision" class="hsrb/collision" type="box" size="0.080000000000000002 0.070000000000000007 0.050000000000000003" pos="0.070000000000000007 0.040000000000000001 -0.029999999999999999"/>
          <geom name="hsrb/shoulder_visual" class="hsrb/visual" type="box" size="0.080000000000000002 0.070000000000000007 0.050000000000000003" pos="0.070000000000000007 0.040000000000000001 -0.029999999999999999" rgba="0.84999999999999998 0.10000000000000001 0.10000000000000001 1"/>
          <body name="hsrb/arm_flex_link" pos="0.14099999999999999 0.078 0">
            <joint name="hsrb/arm_flex_joint" class="hsrb/arm" axis="0 -1 0" range="-2.6200000000000001 0"/>
            <inertial pos="0.00063199999999999997 0.006404 0.118529" mass="1.3392949999999999" diaginertia="0.007528 0.0071019999999999998 0.001552"/>
            <geom name="hsrb/upper_arm_collision" class="hsrb/collision" type="capsule" size="0.044999999999999998" fromto="0 0 0 0 0 0.29999999999999999"/>
            <geom name="hsrb/upper_arm_visual" class="hsrb/visual" type="capsule" size="0.044999999999999998" fromto="0 0 0 0 0 0.29999999999999999" rgba="0.92000000000000004 0.92000000000000004 0.92000000000000004 1"/>
            <body name="hsrb/arm_roll_link" pos="0.0050000000000000001 0 0.34499999999999997">
              <joint name="hsrb/arm_roll_joint" class="hsrb/arm" axis="0 0 1" range="-2.0899999999999999 3.8399999999999999"/>
              <inertial pos="-0.006927 0.002039 -0.064837000000000006" mass="0.24793599999999999" diaginertia="0.004267 0.00077999999999999999 0.0041200000000000004"/>
              <geom name="hsrb/arm_roll_visual" class="hsrb/visual" type="cylinder" size="0.040000000000000001 0.029999999999999999" pos="0 0 -0.029999999999999999" rgba="0.25 0.25 0.25 1"/>
              <body name="hsrb/wrist_flex_link">
                <joint name="hsrb/wrist_flex_joint" class="hsrb/wrist" axis="0 -1 0" range="-1.9199999999999999 1.22"/>
                <inertial pos="0.00013100000000000001 -0.0039290000000000002 0.0021700000000000001" mass="0.68122499999999997" diaginertia="0.0001 0.0001 0.0001"/>
                <geom name="hsrb/wrist_flex_visual" class="hsrb/visual" type="cylinder" size="0.035000000000000003 0.040000000000000001" zaxis="0 1 0" rgba="0.25 0.25 0.25 1"/>
                <body name="hsrb/wrist_ft_sensor_mount_link">
                  <joint name="hsrb/wrist_roll_joint" class="hsrb/wrist" axis="0 0 1" range="-1.9199999999999999 3.6699999999999999"/>
                  <inertial pos="0 0 0.029999999999999999" mass="0.01" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                  <geom name="hsrb/wrist_mount_visual" class="hsrb/visual" type="cylinder" size="0.025000000000000001 0.035000000000000003" pos="0 0 0.035000000000000003" rgba="0.29999999999999999 0.29999999999999999 0.29999999999999999 1"/>
                  <body name="hsrb/wrist_roll_link">
                    <site name="hsrb/wrist_ft_sensor" group="5" pos="0 0 0.073499999999999996" size="0.012"/>
                    <inertial pos="-0.0014159999999999999 -0.001547 0.081688999999999998" mass="0.76169200000000004" diaginertia="0.00080000000000000004 0.00076999999999999996 0.00044999999999999999"/>
                    <geom name="hsrb/wrist_roll_visual" class="hsrb/visual" type="cylinder" size="0.040000000000000001 0.029999999999999999" pos="0 0 0.10349999999999999" rgba="0.84999999999999998 0.10000000000000001 0.10000000000000001 1"/>
                    <body name="hsrb/hand_palm_link" pos="0.012 0 0.14050000000000001" quat="0 0 0 1">
                      <inertial pos="0 0 0.01" mass="0.14999999999999999" diaginertia="0.0001 0.0001 0.0001"/>
                      <geom name="hsrb/palm_collision" class="hsrb/collision" type="box" size="0.029999999999999999 0.044999999999999998 0.012" pos="0 0 0.012"/>
                      <geom name="hsrb/palm_visual" class="hsrb/visual" type="box" size="0.029999999999999999 0.044999999999999998 0.012" pos="0 0 0.012" rgba="0.20000000000000001 0.20000000000000001 0.20000000000000001 1"/>
                      <site name="hsrb/grasp_site" group="5" pos="0 0 0.085000000000000006" size="0.01"/>
                      <body name="hsrb/hand_l_finger_link" pos="0 0.029999999999999999 0.024">
                        <joint name="hsrb/hand_motor_joint" class="hsrb/finger" axis="-1 0 0" range="-0.79800000000000004 1.24"/>
                        <inertial pos="0 0 0.050000000000000003" mass="0.070000000000000007" diaginertia="6.0000000000000002e-05 6.0000000000000002e-05 1.0000000000000001e-05"/>
                        <geom name="hsrb/hand_l_finger" class="hsrb/finger"/>
                      </body>
                      <body name="hsrb/hand_r_finger_link" pos="0 -0.029999999999999999 0.024">
                        <joint name="hsrb/hand_r_proximal_joint" class="hsrb/finger" axis="1 0 0" range="-0.79800000000000004 1.24"/>
                        <inertial pos="0 0 0.050000000000000003" mass="0.070000000000000007" diaginertia="6.0000000000000002e-05 6.0000000000000002e-05 1.0000000000000001e-05"/>
                        <geom name="hsrb/hand_r_finger" class="hsrb/finger"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body mocap="true" pos="1.2 3 0" name="person_1/">
      <geom name="person_1/leg_left" class="person_1/person" size="0.070000000000000007" fromto="0 0.10000000000000001 0.070000000000000007 0 0.10000000000000001 0.84999999999999998" rgba="0.20000000000000001 0.20000000000000001 0.29999999999999999 1"/>
      <geom name="person_1/leg_right" class="person_1/person" size="0.070000000000000007" fromto="0 -0.10000000000000001 0.070000000000000007 0 -0.10000000000000001 0.84999999999999998" rgba="0.20000000000000001 0.20000000000000001 0.29999999999999999 1"/>
      <geom name="person_1/torso" class="person_1/person" size="0.17000000000000001" fromto="0 0 0.94999999999999996 0 0 1.3500000000000001"/>
      <geom name="person_1/arm_left" class="person_1/person" size="0.050000000000000003" fromto="0 0.22 1.4199999999999999 0.029999999999999999 0.26000000000000001 0.90000000000000002"/>
      <geom name="person_1/arm_right" class="person_1/person" size="0.050000000000000003" fromto="0 -0.22 1.4199999999999999 0.029999999999999999 -0.26000000000000001 0.90000000000000002"/>
      <geom name="person_1/head" class="person_1/person" type="sphere" size="0.11" pos="0 0 1.6399999999999999" rgba="0.84999999999999998 0.69999999999999996 0.59999999999999998 1"/>
    </body>
    <body mocap="true" pos="2.3999999999999999 -3 0" name="person_2/">
      <geom name="person_2/leg_left" class="person_2/person" size="0.070000000000000007" fromto="0 0.10000000000000001 0.070000000000000007 0 0.10000000000000001 0.84999999999999998" rgba="0.20000000000000001 0.20000000000000001 0.29999999999999999 1"/>
      <geom name="person_2/leg_right" class="person_2/person" size="0.070000000000000007" fromto="0 -0.10000000000000001 0.070000000000000007 0 -0.10000000000000001 0.84999999999999998" rgba="0.20000000000000001 0.20000000000000001 0.29999999999999999 1"/>
      <geom name="person_2/torso" class="person_2/person" size="0.17000000000000001" fromto="0 0 0.94999999999999996 0 0 1.3500000000000001"/>
      <geom name="person_2/arm_left" class="person_2/person" size="0.050000000000000003" fromto="0 0.22 1.4199999999999999 0.029999999999999999 0.26000000000000001 0.90000000000000002"/>
      <geom name="person_2/arm_right" class="person_2/person" size="0.050000000000000003" fromto="0 -0.22 1.4199999999999999 0.029999999999999999 -0.26000000000000001 0.90000000000000002"/>
      <geom name="person_2/head" class="person_2/person" type="sphere" size="0.11" pos="0 0 1.6399999999999999" rgba="0.84999999999999998 0.69999999999999996 0.59999999999999998 1"/>
    </body>
    <body mocap="true" pos="4.8999999999999995 0 0" name="worker/">
      <body name="worker/pelvis" pos="0.050000000000000003 0 0.55000000000000004" gravcomp="1">
        <joint name="worker/rise" class="worker/worker" type="slide" axis="0 0 1" range="0 0.41999999999999998"/>
        <inertial pos="0 0 0.050000000000000003" mass="12" diaginertia="0.29999999999999999 0.29999999999999999 0.29999999999999999"/>
        <body name="worker/thigh_left" pos="0 0.10000000000000001 0" gravcomp="1">
          <joint name="worker/hip_left" class="worker/worker" range="-0.29999999999999999 1.8" ref="1.5707963"/>
          <inertial pos="-0.20000000000000001 0 0" mass="8" diaginertia="0.02 0.10000000000000001 0.10000000000000001"/>
          <geom name="worker/thigh_left" class="worker/worker" size="0.074999999999999997" fromto="0 0 0 -0.45000000000000001 0 0" rgba="0.20000000000000001 0.20000000000000001 0.29999999999999999 1"/>
          <body name="worker/shin_left" pos="-0.45000000000000001 0 0" gravcomp="1">
            <joint name="worker/knee_left" class="worker/worker" range="-1.8 0.10000000000000001" ref="-1.5707963"/>
            <inertial pos="0 0 -0.20000000000000001" mass="4" diaginertia="0.050000000000000003 0.050000000000000003 0.01"/>
            <geom name="worker/shin_left" class="worker/worker" size="0.059999999999999998" fromto="0 0 0 0 0 -0.44" rgba="0.20000000000000001 0.20000000000000001 0.29999999999999999 1"/>
          </body>
        </body>
        <body name="worker/thigh_right" pos="0 -0.10000000000000001 0" gravcomp="1">
          <joint name="worker/hip_right" class="worker/worker" range="-0.29999999999999999 1.8" ref="1.5707963"/>
          <inertial pos="-0.20000000000000001 0 0" mass="8" diaginertia="0.02 0.10000000000000001 0.10000000000000001"/>
          <geom name="worker/thigh_right" class="worker/worker" size="0.074999999999999997" fromto="0 0 0 -0.45000000000000001 0 0" rgba="0.20000000000000001 0.20000000000000001 0.29999999999999999 1"/>
          <body name="worker/shin_right" pos="-0.45000000000000001 0 0" gravcomp="1">
            <joint name="worker/knee_right" class="worker/worker" range="-1.8 0.10000000000000001" ref="-1.5707963"/>
            <inertial pos="0 0 -0.20000000000000001" mass="4" diaginertia="0.050000000000000003 0.050000000000000003 0.01"/>
            <geom name="worker/shin_right" class="worker/worker" size="0.059999999999999998" fromto="0 0 0 0 0 -0.44" rgba="0.20000000000000001 0.20000000000000001 0.29999999999999999 1"/>
          </body>
        </body>
        <body name="worker/chest" gravcomp="1">
          <joint name="worker/waist" class="worker/worker" axis="0 -1 0" range="-0.20000000000000001 1.3999999999999999"/>
          <inertial pos="0 0 0.29999999999999999" mass="18" diaginertia="0.69999999999999996 0.69999999999999996 0.69999999999999996"/>
          <geom name="worker/torso" class="worker/worker" size="0.16" fromto="0 0 0.10000000000000001 0.029999999999999999 0 0.5"/>
          <geom name="worker/head" class="worker/worker" type="sphere" size="0.11" pos="0.01 0 0.75" rgba="0.84999999999999998 0.69999999999999996 0.59999999999999998 1"/>
          <geom name="worker/arm_left" class="worker/worker" size="0.044999999999999998" fromto="0.01 0.22 0.56999999999999995 -0.34999999999999998 0.20000000000000001 0.25"/>
          <body name="worker/upper_arm_right" pos="0.01 -0.22 0.56999999999999995" gravcomp="1">
            <joint name="worker/shoulder_in" class="worker/worker" axis="0 0 1" range="-0.5 1.2"/>
            <joint name="worker/shoulder" class="worker/worker" range="-1.5 1.2"/>
            <inertial pos="-0.13 0 -0.10000000000000001" mass="2" diaginertia="0.02 0.02 0.0050000000000000001"/>
            <geom name="worker/upper_arm_right" class="worker/worker" size="0.044999999999999998" fromto="0 0 0 -0.26000000000000001 0.02 -0.20000000000000001"/>
            <body name="worker/forearm_right" pos="-0.26000000000000001 0.02 -0.20000000000000001" gravcomp="1">
              <joint name="worker/elbow" class="worker/worker" range="-0.59999999999999998 2.2999999999999998"/>
              <inertial pos="-0.20000000000000001 0 0" mass="1.5" diaginertia="0.01 0.01 0.0030000000000000001"/>
              <geom name="worker/forearm_right" class="worker/worker" size="0.035000000000000003" fromto="0 0 0 -0.37 0.045999999999999999 -0.017999999999999999"/>
              <body name="worker/hand" pos="-0.46000000000000002 0.050000000000000003 -0.032000000000000001" gravcomp="1">
                <joint name="worker/wrist" class="worker/worker" pos="0.059999999999999998 0 0" range="-1.7 1"/>
                <joint name="worker/twist" class="worker/worker" axis="1 0 0" range="-1.8999999999999999 1.8999999999999999"/>
                <inertial pos="0 0 0" mass="0.40000000000000002" diaginertia="0.001 0.001 0.001"/>
                <geom name="worker/palm_right" class="worker/worker" type="box" size="0.059999999999999998 0.040000000000000001 0.012" rgba="0.84999999999999998 0.69999999999999996 0.59999999999999998 1"/>
                <site name="worker/hand_site" class="worker/" group="5" pos="0 0 0.012" size="0.02"/>
                <site name="worker/grip_site" class="worker/" group="5" pos="-0.10000000000000001 0 0" size="0.014999999999999999"/>
                <body name="worker/pad_a" pos="-0.10000000000000001 0 0.11" gravcomp="1">
                  <joint name="worker/pad_a" class="worker/" type="slide" axis="0 0 -1" range="0 0.11" armature="0.01" damping="5"/>
                  <inertial pos="0 0 0" mass="0.02" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                  <geom name="worker/pad_a" class="worker/pad"/>
                </body>
                <body name="worker/pad_b" pos="-0.10000000000000001 0 -0.11" gravcomp="1">
                  <joint name="worker/pad_b" class="worker/" type="slide" axis="0 0 1" range="0 0.11" armature="0.01" damping="5"/>
                  <inertial pos="0 0 0" mass="0.02" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                  <geom name="worker/pad_b" class="worker/pad"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body pos="0 3 0.10000000000000001" name="work_0/">
      <freejoint name="work_0/free/"/>
      <geom name="work_0/box" class="work_0/" type="box" contype="1" conaffinity="3" size="0.059999999999999998 0.02 0.070000000000000007" friction="1.2 0.02 0.001" mass="0.5" solref="0.0050000000000000001 1" rgba="0.94999999999999996 0.59999999999999998 0.10000000000000001 1"/>
    </body>
    <body pos="0 3.2999999999999998 0.10000000000000001" name="work_1/">
      <freejoint name="work_1/free/"/>
      <geom name="work_1/box" class="work_1/" type="box" contype="1" conaffinity="3" size="0.059999999999999998 0.02 0.070000000000000007" friction="1.2 0.02 0.001" mass="0.5" solref="0.0050000000000000001 1" rgba="0.94999999999999996 0.59999999999999998 0.10000000000000001 1"/>
    </body>
    <body pos="0 3.6000000000000001 0.10000000000000001" name="deliverable_0/">
      <freejoint name="deliverable_0/free/"/>
      <geom name="deliverable_0/folder" class="deliverable_0/" type="box" contype="1" conaffinity="3" size="0.012 0.089999999999999997 0.070000000000000007" friction="1 0.02 0.001" mass="0.29999999999999999" solref="0.0050000000000000001 1" rgba="0.20000000000000001 0.59999999999999998 0.29999999999999999 1"/>
    </body>
    <body pos="0 3.8999999999999999 0.10000000000000001" name="deliverable_1/">
      <freejoint name="deliverable_1/free/"/>
      <geom name="deliverable_1/folder" class="deliverable_1/" type="box" contype="1" conaffinity="3" size="0.012 0.089999999999999997 0.070000000000000007" friction="1 0.02 0.001" mass="0.29999999999999999" solref="0.0050000000000000001 1" rgba="0.20000000000000001 0.59999999999999998 0.29999999999999999 1"/>
    </body>
    <body pos="0 4.2000000000000002 0.10000000000000001" name="deliverable_2/">
      <freejoint name="deliverable_2/free/"/>
      <geom name="deliverable_2/folder" class="deliverable_2/" type="box" contype="1" conaffinity="3" size="0.012 0.089999999999999997 0.070000000000000007" friction="1 0.02 0.001" mass="0.29999999999999999" solref="0.0050000000000000001 1" rgba="0.20000000000000001 0.59999999999999998 0.29999999999999999 1"/>
    </body>
  </worldbody>
  <equality>
    <joint name="clerk/pads_linked" class="clerk/" joint1="clerk/pad_b" joint2="clerk/pad_a" polycoef="0 -1 0 0 0"/>
    <joint name="hsrb/torso_follows_lift" class="hsrb/" solref="0.0050000000000000001 1" joint1="hsrb/torso_lift_joint" joint2="hsrb/arm_lift_joint" polycoef="0 0.5 0 0 0"/>
    <joint name="hsrb/fingers_mirror" class="hsrb/" solref="0.0050000000000000001 1" joint1="hsrb/hand_r_proximal_joint" joint2="hsrb/hand_motor_joint" polycoef="0 1 0 0 0"/>
  </equality>
  <actuator>
    <position name="clerk/x" class="clerk/clerk" ctrlrange="-0.75 0.45000000000000001" joint="clerk/x"/>
    <position name="clerk/y" class="clerk/clerk" ctrlrange="-0.5 0.5" joint="clerk/y"/>
    <position name="clerk/z" class="clerk/clerk" ctrlrange="-1.1000000000000001 -0.25" joint="clerk/z"/>
    <position name="clerk/yaw" class="clerk/clerk" ctrlrange="-0.29999999999999999 3.4500000000000002" forcerange="-20 20" joint="clerk/yaw" kp="60" kv="6"/>
    <position name="clerk/pad_a" class="clerk/pad" ctrlrange="0 0.14000000000000001" forcerange="-24 24" joint="clerk/pad_a"/>
    <general name="hsrb/base_vx" class="hsrb/" ctrlrange="-1 1" actlimited="true" forcerange="-553.35000000000002 553.35000000000002" actrange="-0.22 0.22" joint="hsrb/base_x_joint" dyntype="integrator" gaintype="fixed" biastype="affine" gainprm="2000" biasprm="0 0 -2000"/>
    <general name="hsrb/base_vy" class="hsrb/" ctrlrange="-1 1" actlimited="true" forcerange="-553.35000000000002 553.35000000000002" actrange="-0.22 0.22" joint="hsrb/base_y_joint" dyntype="integrator" gaintype="fixed" biastype="affine" gainprm="2000" biasprm="0 0 -2000"/>
    <general name="hsrb/base_wz" class="hsrb/" ctrlrange="-1 1" actlimited="true" forcerange="-73.599999999999994 73.599999999999994" actrange="-1 1" joint="hsrb/base_yaw_joint" dyntype="integrator" gaintype="fixed" biastype="affine" gainprm="100" biasprm="0 0 -100"/>
    <intvelocity name="hsrb/arm_lift" class="hsrb/hsrb" ctrlrange="-0.20000000000000001 0.20000000000000001" forcerange="-300 300" joint="hsrb/arm_lift_joint" kp="285000" kv="15000"/>
    <intvelocity name="hsrb/arm_flex" class="hsrb/hsrb" ctrlrange="-1.2 1.2" forcerange="-100 100" joint="hsrb/arm_flex_joint" kp="1000" kv="60"/>
    <intvelocity name="hsrb/arm_roll" class="hsrb/hsrb" ctrlrange="-2 2" forcerange="-100 100" joint="hsrb/arm_roll_joint" kp="300" kv="15"/>
    <intvelocity name="hsrb/wrist_flex" class="hsrb/hsrb" ctrlrange="-1.5 1.5" forcerange="-100 100" joint="hsrb/wrist_flex_joint" kp="300" kv="10"/>
    <intvelocity name="hsrb/wrist_roll" class="hsrb/hsrb" ctrlrange="-1.5 1.5" forcerange="-100 100" joint="hsrb/wrist_roll_joint" kp="100" kv="4"/>
    <intvelocity name="hsrb/head_pan" class="hsrb/hsrb" ctrlrange="-1 1" forcerange="-100 100" joint="hsrb/head_pan_joint" kp="50" kv="3"/>
    <intvelocity name="hsrb/head_tilt" class="hsrb/hsrb" ctrlrange="-1 1" forcerange="-100 100" joint="hsrb/head_tilt_joint" kp="100" kv="8"/>
    <intvelocity name="hsrb/grip" class="hsrb/hsrb" ctrlrange="-1 1" forcerange="-1 1" joint="hsrb/hand_motor_joint" kp="20" kv="0.40000000000000002"/>
    <position name="worker/rise" class="worker/worker" ctrlrange="0 0.41999999999999998" joint="worker/rise" kp="4000"/>
    <position name="worker/hip_left" class="worker/worker" ctrlrange="-0.29999999999999999 1.8" joint="worker/hip_left"/>
    <position name="worker/hip_right" class="worker/worker" ctrlrange="-0.29999999999999999 1.8" joint="worker/hip_right"/>
    <position name="worker/knee_left" class="worker/worker" ctrlrange="-1.8 0.10000000000000001" joint="worker/knee_left"/>
    <position name="worker/knee_right" class="worker/worker" ctrlrange="-1.8 0.10000000000000001" joint="worker/knee_right"/>
    <position name="worker/waist" class="worker/worker" ctrlrange="-0.20000000000000001 1.3999999999999999" joint="worker/waist" kp="20000"/>
    <position name="worker/shoulder_in" class="worker/worker" ctrlrange="-0.5 1.2" joint="worker/shoulder_in" kp="3000"/>
    <position name="worker/shoulder" class="worker/worker" ctrlrange="-1.5 1.2" joint="worker/shoulder" kp="3000"/>
    <position name="worker/elbow" class="worker/worker" ctrlrange="-0.59999999999999998 2.2999999999999998" joint="worker/elbow" kp="1500"/>
    <position name="worker/wrist" class="worker/worker" ctrlrange="-1.7 1" joint="worker/wrist" kp="300"/>
    <position name="worker/twist" class="worker/worker" ctrlrange="-1.8999999999999999 1.8999999999999999" joint="worker/twist" kp="300"/>
    <position name="worker/pad_a" class="worker/" ctrlrange="0 0.11" forcerange="-15 15" joint="worker/pad_a" kp="600" dampratio="1"/>
    <position name="worker/pad_b" class="worker/" ctrlrange="0 0.11" forcerange="-15 15" joint="worker/pad_b" kp="600" dampratio="1"/>
  </actuator>
  <sensor>
    <force name="hsrb/wrist_ft_sensor_force" site="hsrb/wrist_ft_sensor"/>
    <torque name="hsrb/wrist_ft_sensor_torque" site="hsrb/wrist_ft_sensor"/>
    <rangefinder name="hsrb/base_range_sensor_front_range" site="hsrb/base_range_sensor_front"/>
    <jointpos name="hsrb/arm_lift_joint_pos" joint="hsrb/arm_lift_joint"/>
    <jointpos name="hsrb/hand_motor_joint_pos" joint="hsrb/hand_motor_joint"/>
  </sensor>
  <keyframe>
    <key name="home" time="0" qpos="0 0 0 0 0 0 0 0 0 0 0 0 0 0 -1.5708 -1.5708 0 0.5 0.5 0 1.5707963 -1.5707963 1.5707963 -1.5707963 0 0 0 0 0 0 0 0 4.25 -0.34999999999999998 0.79000000000000004 0.70710678118654757 0 0 0.70710678118654757 4.1499999999999995 -0.34999999999999998 0.79000000000000004 0.70710678118654757 0 0 0.70710678118654757 -0.23499999999999999 0 0.376 1 0 0 0 -0.19500000000000001 0 0.376 1 0 0 0 -1.1200000000000001 0 0.79000000000000004 1 0 0 0" mpos="1.2 3 0 2.3999999999999999 -3 0 4.8999999999999995 0 0" mquat="0.70710678118654757 0 0 0.70710678118654746 0.70710678118654757 0 0 0.70710678118654746 1 0 0 0" ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1.5707963267948966 1.5707963267948966 -1.5707963267948966 -1.5707963267948966 0 0 0 0 0 0 0.070000000000000007 0.070000000000000007"/>
  </keyframe>
</mujoco>
