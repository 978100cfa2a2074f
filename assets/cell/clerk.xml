<!--
  The Inventory's clerk: a stock shelf behind the counter and the clerk's hand on a gantry
  (its own actuated joints: x, y, z slides, a yaw hinge and two pads on slides) that takes
  items off the counter to the stock shelf and loads one into the robot's satchel while the
  robot backs its satchel up to the counter. The pads grip by contact and friction only.

  Frame: attached at the counter's centre on the floor, axes as the world's (scene.py): -x
  points away from the corridor (the stock shelf lies there), +x toward the corridor (the
  robot docks its satchel in front of the counter's edge at about x = +0.34). The pads close
  along the hand's x axis, on an item's narrow ends, and grip it near its top.
-->
<mujoco model="clerk">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="clerk">
      <joint damping="20" armature="0.2"/>
      <geom contype="0" conaffinity="0" group="2" density="0" rgba="0.35 0.45 0.75 1"/>
      <position kp="2000" kv="150" forcerange="-80 80"/>
      <default class="pad">
        <joint type="slide" axis="1 0 0" damping="2" armature="0.01"/>
        <!-- Rubber pads (sliding friction as the robot's fingers, with torsional friction:
             condim 4, so an item gripped by its ends does not swing about the grip axis);
             they touch items and the robot. -->
        <geom type="box" size="0.004 0.015 0.035" contype="1" conaffinity="3" group="0" condim="4"
          density="2000" friction="1.5 0.05 0.001" solref="0.005 1" rgba="0.15 0.15 0.2 1"/>
        <!-- The squeeze is force-limited: 12 N per pad holds a 0.5 kg box with margin 7x. -->
        <position kp="400" kv="8" forcerange="-12 12"/>
      </default>
    </default>
  </default>
  <worldbody>
    <!-- Stock shelf behind the counter (top at 0.72 m, the counter's height). -->
    <geom name="stock_shelf" type="box" size="0.17 0.25 0.36" pos="-0.55 0 0.36"
      contype="1" conaffinity="3" friction="1 0.02 0.001" rgba="0.45 0.35 0.25 1"/>
    <geom name="stock_top" type="box" size="0.18 0.26 0.01" pos="-0.55 0 0.71"
      contype="1" conaffinity="3" friction="1 0.02 0.001" rgba="0.75 0.75 0.7 1"/>
    <site name="stock_site" pos="-0.55 0 0.72" size="0.02" group="5"/>
    <!-- The gantry's frame (visual only): two posts behind the shelf and a beam. -->
    <geom name="post_l" class="clerk" type="cylinder" size="0.02 0.7" pos="-0.8 0.6 0.7"/>
    <geom name="post_r" class="clerk" type="cylinder" size="0.02 0.7" pos="-0.8 -0.6 0.7"/>
    <geom name="beam" class="clerk" type="box" size="0.02 0.62 0.02" pos="-0.8 0 1.4"/>
    <body name="carriage_x" childclass="clerk" pos="0 0 1.4" gravcomp="1">
      <inertial pos="0 0 0" mass="2" diaginertia="0.02 0.02 0.02"/>
      <joint name="x" type="slide" axis="1 0 0" range="-0.75 0.45"/>
      <geom name="rail_x" type="box" size="0.03 0.02 0.02"/>
      <body name="carriage_y" gravcomp="1">
        <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
        <joint name="y" type="slide" axis="0 1 0" range="-0.5 0.5"/>
        <geom name="rail_y" type="box" size="0.03 0.03 0.03"/>
        <!-- hand origin: the grip point between the pads' centres, 1.4 m + z below the beam -->
        <body name="hand" gravcomp="1">
          <inertial pos="0 0 0.05" mass="1" diaginertia="0.005 0.005 0.005"/>
          <joint name="z" type="slide" axis="0 0 1" range="-1.1 -0.25"/>
          <joint name="yaw" type="hinge" axis="0 0 1" range="-0.3 3.45" damping="1"
            armature="0.02"/>
          <geom name="wrist" type="cylinder" size="0.012 0.6" pos="0 0 0.69"/>
          <geom name="palm" type="box" size="0.135 0.02 0.008" pos="0 0 0.085"/>
          <site name="grip_site" pos="0 0 0" size="0.01" group="5"/>
          <body name="pad_a" pos="-0.125 0 0" gravcomp="1">
            <joint name="pad_a" class="pad" range="0 0.12"/>
            <geom name="pad_a" class="pad"/>
            <geom name="pad_a_stem" type="box" size="0.003 0.01 0.025" pos="0 0 0.055"/>
          </body>
          <body name="pad_b" pos="0.125 0 0" gravcomp="1">
            <joint name="pad_b" class="pad" range="-0.12 0"/>
            <geom name="pad_b" class="pad"/>
            <geom name="pad_b_stem" type="box" size="0.003 0.01 0.025" pos="0 0 0.055"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="x" class="clerk" joint="x" ctrlrange="-0.75 0.45"/>
    <position name="y" class="clerk" joint="y" ctrlrange="-0.5 0.5"/>
    <position name="z" class="clerk" joint="z" ctrlrange="-1.1 -0.25"/>
    <position name="yaw" class="clerk" joint="yaw" kp="60" kv="6" forcerange="-20 20"
      ctrlrange="-0.3 3.45"/>
    <position name="pad_a" class="pad" joint="pad_a" ctrlrange="0 0.14" forcerange="-24 24"/>
  </actuator>
  <equality>
    <!-- The pads are linked (a rack and pinion): they close symmetrically, so the item is
         centred between them. One servo drives both; the squeeze is 12 N per pad. -->
    <joint name="pads_linked" joint1="pad_b" joint2="pad_a" polycoef="0 -1 0 0 0"/>
  </equality>
</mujoco>
