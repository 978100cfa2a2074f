<!-- Human workstation desk at station N, with the worker's chair behind it. -->
<mujoco model="desk">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="desk">
      <geom type="box" contype="1" conaffinity="3" friction="1 0.02 0.001" rgba="0.45 0.35 0.25 1"/>
    </default>
  </default>
  <worldbody>
    <!-- Frame origin on the floor at the desk's centre; +x points away from the corridor. -->
    <geom name="top" class="desk" size="0.3 0.6 0.015" pos="0 0 0.705"/>
    <geom name="leg_left" class="desk" size="0.28 0.02 0.345" pos="0 0.56 0.345"/>
    <geom name="leg_right" class="desk" size="0.28 0.02 0.345" pos="0 -0.56 0.345"/>
    <geom name="chair_seat" class="desk" size="0.2 0.2 0.03" pos="0.55 0 0.45"
      rgba="0.2 0.25 0.35 1"/>
    <geom name="chair_back" class="desk" size="0.03 0.2 0.25" pos="0.75 0 0.72"
      rgba="0.2 0.25 0.35 1"/>
    <geom name="chair_post" class="desk" size="0.03 0.03 0.21" pos="0.55 0 0.21"
      rgba="0.2 0.2 0.2 1"/>
    <site name="inbox_site" pos="-0.1 0.35 0.72" size="0.02" group="5"/>
  </worldbody>
</mujoco>
