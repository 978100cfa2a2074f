<!-- The worker: an articulated figure on a mocap frame (her walking), whose own joints are
     driven by position servos (scripted by hri_sim.cell.humans.WorkerFigure and WorkerHands):
     she sits at the desk or stands (rise, hips, knees), bends at the waist, and moves her right
     arm (shoulder_in, shoulder, elbow, wrist, twist) to hold it out at the hand-over point, rest
     it on the desk, or reach into the robot's satchel. Her right hand pinches items between two
     finger pads (slide joints pad_a / pad_b, force-limited position servos): she holds an item by
     contact and friction only. Her bodies are weightless (gravcomp) so the servos only move them.
     Her geoms collide with the robot only (contype 0, conaffinity 2): not with the chair and desk
     she sits in; the pads collide with items and the desk only (contype 0, conaffinity 1). -->
<mujoco model="worker">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="worker">
      <geom type="capsule" group="1" contype="0" conaffinity="2" rgba="0.7 0.35 0.3 1"/>
      <joint type="hinge" axis="0 1 0" armature="0.05" damping="2"/>
      <position kp="400" dampratio="1"/>
    </default>
    <!-- Finger pads: soft rubbery boxes that pinch by friction (condim 4: torsional friction
         keeps a pinched item from swinging about the pinch axis). -->
    <default class="pad">
      <geom type="box" size="0.02 0.008 0.003" contype="0" conaffinity="1" condim="4"
        friction="1.5 0.05 0.001" solref="0.004 1" rgba="0.9 0.75 0.65 1" group="1"/>
    </default>
  </default>
  <worldbody>
    <!-- Frame origin on the floor under the chair; -x faces the desk and the corridor.
         The figure is drawn seated (joint refs: hips pi/2, knees -pi/2, rise 0); standing is
         hips 0, knees 0, rise 0.42 m. -->
    <body name="pelvis" pos="0.05 0 0.55" gravcomp="1">
      <joint name="rise" class="worker" type="slide" axis="0 0 1" range="0 0.42"/>
      <inertial pos="0 0 0.05" mass="12" diaginertia="0.3 0.3 0.3"/>
      <body name="thigh_left" pos="0 0.1 0" gravcomp="1">
        <joint name="hip_left" class="worker" range="-0.3 1.8" ref="1.5707963"/>
        <inertial pos="-0.2 0 0" mass="8" diaginertia="0.02 0.1 0.1"/>
        <geom name="thigh_left" class="worker" size="0.075" fromto="0 0 0 -0.45 0 0"
          rgba="0.2 0.2 0.3 1"/>
        <body name="shin_left" pos="-0.45 0 0" gravcomp="1">
          <joint name="knee_left" class="worker" range="-1.8 0.1" ref="-1.5707963"/>
          <inertial pos="0 0 -0.2" mass="4" diaginertia="0.05 0.05 0.01"/>
          <geom name="shin_left" class="worker" size="0.06" fromto="0 0 0 0 0 -0.44"
            rgba="0.2 0.2 0.3 1"/>
        </body>
      </body>
      <body name="thigh_right" pos="0 -0.1 0" gravcomp="1">
        <joint name="hip_right" class="worker" range="-0.3 1.8" ref="1.5707963"/>
        <inertial pos="-0.2 0 0" mass="8" diaginertia="0.02 0.1 0.1"/>
        <geom name="thigh_right" class="worker" size="0.075" fromto="0 0 0 -0.45 0 0"
          rgba="0.2 0.2 0.3 1"/>
        <body name="shin_right" pos="-0.45 0 0" gravcomp="1">
          <joint name="knee_right" class="worker" range="-1.8 0.1" ref="-1.5707963"/>
          <inertial pos="0 0 -0.2" mass="4" diaginertia="0.05 0.05 0.01"/>
          <geom name="shin_right" class="worker" size="0.06" fromto="0 0 0 0 0 -0.44"
            rgba="0.2 0.2 0.3 1"/>
        </body>
      </body>
      <!-- Upper body: bends forward at the waist (positive angles lean toward the desk). -->
      <body name="chest" gravcomp="1">
        <joint name="waist" class="worker" axis="0 -1 0" range="-0.2 1.4"/>
        <inertial pos="0 0 0.3" mass="18" diaginertia="0.7 0.7 0.7"/>
        <geom name="torso" class="worker" size="0.16" fromto="0 0 0.1 0.03 0 0.5"/>
        <geom name="head" class="worker" type="sphere" size="0.11" pos="0.01 0 0.75"
          rgba="0.85 0.7 0.6 1"/>
        <geom name="arm_left" class="worker" size="0.045" fromto="0.01 0.22 0.57 -0.35 0.2 0.25"/>
        <!-- Right arm; zero angles hold it out, palm up, at the hand-over point. -->
        <body name="upper_arm_right" pos="0.01 -0.22 0.57" gravcomp="1">
          <joint name="shoulder_in" class="worker" axis="0 0 1" range="-0.5 1.2"/>
          <joint name="shoulder" class="worker" range="-1.5 1.2"/>
          <inertial pos="-0.13 0 -0.1" mass="2" diaginertia="0.02 0.02 0.005"/>
          <geom name="upper_arm_right" class="worker" size="0.045" fromto="0 0 0 -0.26 0.02 -0.2"/>
          <body name="forearm_right" pos="-0.26 0.02 -0.2" gravcomp="1">
            <joint name="elbow" class="worker" range="-0.6 2.3"/>
            <inertial pos="-0.2 0 0" mass="1.5" diaginertia="0.01 0.01 0.003"/>
            <!-- Ends 3 cm short of the wrist (the hand's heel covers it): her forearm stays clear
                 of what stands beside an item she pinches. -->
            <geom name="forearm_right" class="worker" size="0.035" fromto="0 0 0 -0.37 0.046 -0.018"/>
            <body name="hand" pos="-0.46 0.05 -0.032" gravcomp="1">
              <!-- Wrist: flexion (pitch) at the heel of the palm, then a twist about the hand's
                   own length (her forearm's pronation), so the pinch can face any way. -->
              <joint name="wrist" class="worker" pos="0.06 0 0" range="-1.7 1.0"/>
              <joint name="twist" class="worker" axis="1 0 0" range="-1.9 1.9"/>
              <inertial pos="0 0 0" mass="0.4" diaginertia="0.001 0.001 0.001"/>
              <!-- The palm (face up in the drawn pose), 8 cm across: about the mean hand
                   breadth of women (ANSUR II, Gordon et al. 2014: 7.9 cm). -->
              <geom name="palm_right" class="worker" type="box" size="0.06 0.04 0.012"
                rgba="0.85 0.7 0.6 1"/>
              <site name="hand_site" pos="0 0 0.012" size="0.02" group="5"/>
              <!-- Pinch: two pads beyond the fingertips, facing each other across the palm's
                   normal (thumb above, fingers below); each slides toward the other. -->
              <site name="grip_site" pos="-0.1 0 0" size="0.015" group="5"/>
              <body name="pad_a" pos="-0.1 0 0.11" gravcomp="1">
                <joint name="pad_a" type="slide" axis="0 0 -1" range="0 0.11" armature="0.01"
                  damping="5"/>
                <inertial pos="0 0 0" mass="0.02" diaginertia="1e-5 1e-5 1e-5"/>
                <geom name="pad_a" class="pad"/>
              </body>
              <body name="pad_b" pos="-0.1 0 -0.11" gravcomp="1">
                <joint name="pad_b" type="slide" axis="0 0 1" range="0 0.11" armature="0.01"
                  damping="5"/>
                <inertial pos="0 0 0" mass="0.02" diaginertia="1e-5 1e-5 1e-5"/>
                <geom name="pad_b" class="pad"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="rise" class="worker" joint="rise" kp="4000" ctrlrange="0 0.42"/>
    <position name="hip_left" class="worker" joint="hip_left" ctrlrange="-0.3 1.8"/>
    <position name="hip_right" class="worker" joint="hip_right" ctrlrange="-0.3 1.8"/>
    <position name="knee_left" class="worker" joint="knee_left" ctrlrange="-1.8 0.1"/>
    <position name="knee_right" class="worker" joint="knee_right" ctrlrange="-1.8 0.1"/>
    <!-- Her arm's servos are stiff (her own feedback makes her hand land where she looks):
         at most a few millimetres of lag on a reach. -->
    <position name="waist" class="worker" joint="waist" kp="20000" ctrlrange="-0.2 1.4"/>
    <position name="shoulder_in" class="worker" joint="shoulder_in" kp="3000" ctrlrange="-0.5 1.2"/>
    <position name="shoulder" class="worker" joint="shoulder" kp="3000" ctrlrange="-1.5 1.2"/>
    <position name="elbow" class="worker" joint="elbow" kp="1500" ctrlrange="-0.6 2.3"/>
    <position name="wrist" class="worker" joint="wrist" kp="300" ctrlrange="-1.7 1.0"/>
    <position name="twist" class="worker" joint="twist" kp="300" ctrlrange="-1.9 1.9"/>
    <!-- Pinch: position servos whose force is capped (forcerange): closed on an item, each pad
         presses with at most PAD_FORCE = 15 N (a light pinch: adults' lateral pinch strength is
         70-110 N, V. Mathiowetz et al., Arch Phys Med Rehabil 66:69-74, 1985). -->
    <position name="pad_a" joint="pad_a" kp="600" dampratio="1" ctrlrange="0 0.11"
      forcerange="-15 15"/>
    <position name="pad_b" joint="pad_b" kp="600" dampratio="1" ctrlrange="0 0.11"
      forcerange="-15 15"/>
  </actuator>
</mujoco>
