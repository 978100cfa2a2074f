<!-- Arena of the work cell: floor, lights, sky and rendering settings (no meshes, no files). -->
<mujoco model="arena">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <global offwidth="640" offheight="480" azimuth="120" elevation="-25"/>
    <quality shadowsize="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.8" rgb2="0.1 0.1 0.15"
      width="64" height="64"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.72 0.72 0.7" rgb2="0.62 0.62 0.6"
      width="64" height="64"/>
    <material name="floor" texture="floor" texrepeat="8 8" reflectance="0"/>
  </asset>
  <worldbody>
    <light name="key" pos="0 -2 4" dir="0.2 0.4 -1" directional="true" castshadow="false"
      diffuse="0.6 0.6 0.6"/>
    <light name="fill" pos="2 2 4" dir="-0.2 -0.3 -1" directional="true" castshadow="false"
      diffuse="0.3 0.3 0.3"/>
    <geom name="floor" type="plane" size="12 12 0.1" material="floor"/>
  </worldbody>
</mujoco>
