<!-- The HSR alone on a floor (menagerie-style scene for the compile-and-step test). -->
<mujoco model="hsrb scene">
  <include file="robot.xml"/>
  <option timestep="0.002" integrator="implicitfast" iterations="20" ls_iterations="8"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="0"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.7 0.7 0.7" rgb2="0.6 0.6 0.6"
      width="64" height="64"/>
    <material name="grid" texture="grid" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grid"/>
  </worldbody>
</mujoco>
