<!-- Deliverable (new work): a folder standing in the satchel in the robot's tray (free body, attached by Python). -->
<mujoco model="deliverable">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <geom name="folder" type="box" size="0.012 0.09 0.07" mass="0.3" contype="1" conaffinity="3"
      friction="1 0.02 0.001" solref="0.005 1" rgba="0.2 0.6 0.3 1"/>
  </worldbody>
</mujoco>
