<!-- Inventory counter at station 0: a solid cabinet whose top receives the completed work. -->
<mujoco model="counter">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="counter">
      <geom type="box" contype="1" conaffinity="3" friction="1 0.02 0.001" rgba="0.55 0.42 0.3 1"/>
    </default>
  </default>
  <worldbody>
    <!-- Frame origin on the floor at the cabinet's centre; +x points away from the corridor. -->
    <geom name="cabinet" class="counter" size="0.25 0.5 0.35" pos="0 0 0.35"/>
    <geom name="top" class="counter" size="0.27 0.52 0.01" pos="0 0 0.71"
      rgba="0.8 0.8 0.78 1"/>
    <site name="drop_site" pos="-0.07 0 0.72" size="0.02" group="5"/>
  </worldbody>
</mujoco>
