<!-- Completed work: a small parts box carried in the gripper (free body, attached by Python). -->
<mujoco model="work_item">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <!-- Frame origin at the box's centre. 0.5 kg, well under the HSR's 1.2 kg payload. -->
    <geom name="box" type="box" size="0.06 0.02 0.07" mass="0.5" contype="1" conaffinity="3"
      friction="1.2 0.02 0.001" solref="0.005 1" rgba="0.95 0.6 0.1 1"/>
  </worldbody>
</mujoco>
