<!-- gym's Hopper (gym/envs/mujoco/hopper_v4.py, assets/hopper.xml), written for pois from
     that published definition. gym's file uses coordinate="global"; here every body frame
     sits at its joint and positions are local, which places the same geoms and joints:
     torso capsule z 1.45..1.05 (radius 0.05), thigh 1.05..0.6 (0.05), leg 0.6..0.1 (0.04),
     foot x -0.13..0.26 at z 0.1 (0.06); density 1000. Hinges about -y with ranges
     thigh/leg [-150, 0] deg, foot [-45, 45] deg, armature 1 and damping 1; motors gear 200,
     ctrl [-1, 1]. RK4 at dt 0.002 s; the task takes 4 steps per environment step. -->
<mujoco model="hopper">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.002"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom conaffinity="1" condim="1" contype="1" margin="0.001" solimp="0.8 0.8 0.01" solref="0.02 1"
          rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" conaffinity="1" condim="3" pos="0 0 0" size="20 20 0.125" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.25">
      <joint name="rootx" type="slide" axis="1 0 0" pos="0 0 0" armature="0" damping="0" limited="false" stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" pos="0 0 0" ref="1.25" armature="0" damping="0" limited="false"
             stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" pos="0 0 0" armature="0" damping="0" limited="false" stiffness="0"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 0.2 0 0 -0.2" size="0.05" friction="0.9"/>
      <body name="thigh" pos="0 0 -0.2">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 0 0 0 -0.45" size="0.05" friction="0.9"/>
        <body name="leg" pos="0 0 -0.45">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-150 0"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0 0 0 -0.5" size="0.04" friction="0.9"/>
          <body name="foot" pos="0 0 -0.5">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="0 0 0" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="-0.13 0 0 0.26 0 0" size="0.06" friction="2.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="thigh_joint" joint="thigh_joint" ctrlrange="-1 1" gear="200"/>
    <motor name="leg_joint" joint="leg_joint" ctrlrange="-1 1" gear="200"/>
    <motor name="foot_joint" joint="foot_joint" ctrlrange="-1 1" gear="200"/>
  </actuator>
</mujoco>
