<!-- Obstacle person: a capsule figure moved kinematically (mocap frame set in Python). -->
<mujoco model="person">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="person">
      <geom type="capsule" group="1" contype="1" conaffinity="1" rgba="0.25 0.45 0.75 1"/>
    </default>
  </default>
  <worldbody>
    <!-- Frame origin on the floor between the feet; +x is the facing direction. -->
    <geom name="leg_left" class="person" size="0.07" fromto="0 0.1 0.07 0 0.1 0.85"
      rgba="0.2 0.2 0.3 1"/>
    <geom name="leg_right" class="person" size="0.07" fromto="0 -0.1 0.07 0 -0.1 0.85"
      rgba="0.2 0.2 0.3 1"/>
    <geom name="torso" class="person" size="0.17" fromto="0 0 0.95 0 0 1.35"/>
    <geom name="arm_left" class="person" size="0.05" fromto="0 0.22 1.42 0.03 0.26 0.9"/>
    <geom name="arm_right" class="person" size="0.05" fromto="0 -0.22 1.42 0.03 -0.26 0.9"/>
    <geom name="head" class="person" type="sphere" size="0.11" pos="0 0 1.64"
      rgba="0.85 0.7 0.6 1"/>
  </worldbody>
</mujoco>
