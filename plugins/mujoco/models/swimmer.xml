<!-- rllab's Swimmer (rllab/envs/mujoco/swimmer_env.py, vendor/mujoco_models/swimmer.xml),
     written for pois from the constants in shared/spec/environments.md: three 1 m capsules
     (radius 0.1, density 1000) in a viscous medium (density 4000, viscosity 0.1), a planar
     root (two slides and a hinge about z), two hinge motors limited to +-100 deg with ctrl
     in [-50, 50] (gear 1: ctrl is the torque in N m), Euler at dt 0.001 s; the task takes 50
     MuJoCo steps per environment step (the swimmer component's frame_skip).

     Translation from MuJoCo 1.31: rllab's option collision="predefined" with no
     <contact><pair> made no contacts at all, not even with the floor 0.1 m below the body
     axis; MuJoCo 2.2 has no such option, so contacts are disabled with <flag contact=...>.
     The floor is kept only for drawing. -->
<mujoco model="swimmer">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option density="4000" viscosity="0.1" integrator="Euler" timestep="0.001">
    <flag contact="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" condim="1" rgba="0.8 0.6 0.4 1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.1" size="40 40 0.1" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0">
      <geom name="front" type="capsule" fromto="1.5 0 0 0.5 0 0" size="0.1" density="1000"/>
      <joint name="slider1" type="slide" axis="1 0 0" pos="0 0 0"/>
      <joint name="slider2" type="slide" axis="0 1 0" pos="0 0 0"/>
      <joint name="rot" type="hinge" axis="0 0 1" pos="0 0 0"/>
      <body name="mid" pos="0.5 0 0">
        <geom name="mid" type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
        <joint name="rot2" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" range="-100 100"/>
        <body name="back" pos="-1 0 0">
          <geom name="back" type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
          <joint name="rot3" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" range="-100 100"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="rot2" joint="rot2" ctrllimited="true" ctrlrange="-50 50" gear="1"/>
    <motor name="rot3" joint="rot3" ctrllimited="true" ctrlrange="-50 50" gear="1"/>
  </actuator>
</mujoco>
