// The mujoco plugin's registrations: rllab's MuJoCo tasks of the POIS paper, gym's
// locomotion tasks, and any MJCF model.
#include "pois/plugin.hpp"

#include "inverted_double_pendulum.hpp"
#include "locomotion.hpp"
#include "mjcf_model.hpp"
#include "mujoco_environment.hpp"
#include "swimmer.hpp"

using pois::mujoco::MujocoEnvironment;

POIS_ENVIRONMENT(swimmer, MujocoEnvironment<pois::mujoco::Swimmer>, "rllab's Swimmer (MuJoCo)")
POIS_ENVIRONMENT(inverted_double_pendulum, MujocoEnvironment<pois::mujoco::InvertedDoublePendulum>,
                 "rllab's Inverted Double Pendulum, the paper's MuJoCo model")
POIS_ENVIRONMENT(hopper, MujocoEnvironment<pois::mujoco::Hopper>, "gym's Hopper-v4 (MuJoCo)")
POIS_ENVIRONMENT(half_cheetah, MujocoEnvironment<pois::mujoco::HalfCheetah>, "gym's HalfCheetah-v4 (MuJoCo)")
POIS_ENVIRONMENT(walker2d, MujocoEnvironment<pois::mujoco::Walker2d>, "gym's Walker2d-v4 (MuJoCo)")
POIS_ENVIRONMENT(ant, MujocoEnvironment<pois::mujoco::Ant>, "gym's Ant-v4 (MuJoCo)")
POIS_ENVIRONMENT(model, MujocoEnvironment<pois::mujoco::MjcfModel>,
                 "any MJCF file: qpos/qvel observed, forward velocity rewarded")
