<!-- rllab's MuJoCo Inverted Double Pendulum (rllab/envs/mujoco/inverted_double_pendulum_env.py,
     vendor/mujoco_models/inverted_double_pendulum.xml.mako), written for pois from the
     constants in shared/spec/environments.md: a cart (capsule radius 0.1, half-length 0.1)
     on a slider limited to x in [-10, 10], two poles (capsules radius 0.045, 0.6 m between
     hinges) hinged in series about +y, joint damping 0.05 everywhere, a motor on the slider
     with ctrl in [-1, 1] and gear 500, RK4 at dt 0.01 s (the task takes 2 steps per
     environment step). Density is MuJoCo's default 1000: cart 10.47 kg, each pole 4.20 kg.
     The site "tip" is the end of pole 2, whose height the reward and termination read.

     Translation from MuJoCo 1.31: nothing collides (contype 0, as in rllab), so the 1.31
     contact options have nothing to act on. The slider limit is a constraint in both
     versions; its force shows in qfrc_constraint, which the observation reads. -->
<mujoco model="inverted_double_pendulum">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option gravity="0 0 -9.81" integrator="RK4" timestep="0.01"/>
  <default>
    <joint damping="0.05"/>
    <geom contype="0" conaffinity="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -3" size="40 40 40" rgba="0.8 0.9 0.8 1"/>
    <geom name="rail" type="capsule" pos="0 0 0" quat="0.707 0 0.707 0" size="0.02 1" rgba="0.3 0.3 0.7 1"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" pos="0 0 0" limited="true" range="-10 10"/>
      <geom name="cart" type="capsule" pos="0 0 0" quat="0.707 0 0.707 0" size="0.1 0.1"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0"/>
        <geom name="cpole" type="capsule" fromto="0 0 0 0 0 0.6" size="0.045" rgba="0 0.7 0.7 1"/>
        <body name="pole2" pos="0 0 0.6">
          <joint name="hinge2" type="hinge" axis="0 1 0" pos="0 0 0"/>
          <geom name="cpole2" type="capsule" fromto="0 0 0 0 0 0.6" size="0.045" rgba="0 0.7 0.7 1"/>
          <site name="tip" pos="0 0 0.6" size="0.01"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="slide" joint="slider" ctrllimited="true" ctrlrange="-1 1" gear="500"/>
  </actuator>
</mujoco>
