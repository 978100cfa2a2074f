<!-- Seated worker at the desk (mocap frame so breaks can take her away), right hand reaching out. -->
<mujoco model="worker">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="worker">
      <geom type="capsule" group="1" contype="1" conaffinity="1" rgba="0.7 0.35 0.3 1"/>
    </default>
  </default>
  <worldbody>
    <!-- Frame origin on the floor under the chair; -x faces the desk and the corridor. -->
    <geom name="torso" class="worker" size="0.16" fromto="0.05 0 0.62 0.08 0 1.05"/>
    <geom name="head" class="worker" type="sphere" size="0.11" pos="0.06 0 1.3"
      rgba="0.85 0.7 0.6 1"/>
    <geom name="thigh_left" class="worker" size="0.075" fromto="0 0.1 0.55 -0.4 0.1 0.55"
      rgba="0.2 0.2 0.3 1"/>
    <geom name="thigh_right" class="worker" size="0.075" fromto="0 -0.1 0.55 -0.4 -0.1 0.55"
      rgba="0.2 0.2 0.3 1"/>
    <geom name="shin_left" class="worker" size="0.06" fromto="-0.4 0.1 0.5 -0.4 0.1 0.06"
      rgba="0.2 0.2 0.3 1"/>
    <geom name="shin_right" class="worker" size="0.06" fromto="-0.4 -0.1 0.5 -0.4 -0.1 0.06"
      rgba="0.2 0.2 0.3 1"/>
    <geom name="arm_left" class="worker" size="0.045" fromto="0.06 0.22 1.12 -0.3 0.2 0.8"/>
    <geom name="upper_arm_right" class="worker" size="0.045"
      fromto="0.06 -0.22 1.12 -0.2 -0.2 0.92"/>
    <geom name="forearm_right" class="worker" size="0.04" fromto="-0.2 -0.2 0.92 -0.6 -0.15 0.9"/>
    <!-- Open palm, face up: completed work rests on it for the handover. -->
    <geom name="palm_right" class="worker" type="box" size="0.06 0.045 0.012"
      pos="-0.66 -0.15 0.888" rgba="0.85 0.7 0.6 1" conaffinity="3"/>
    <site name="hand_site" pos="-0.66 -0.15 0.9" size="0.02" group="5"/>
  </worldbody>
</mujoco>
