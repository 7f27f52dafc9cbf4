// The mujoco plugin's registrations: rllab's MuJoCo tasks of the POIS paper, gym's
// locomotion tasks, and any MJCF model.
#include "pois/plugin.hpp"

#include "inverted_double_pendulum.hpp"
#include "locomotion.hpp"
#include "mjcf_model.hpp"
#include "mujoco_environment.hpp"
#include "swimmer.hpp"

using pois::mujoco_plugin::MujocoEnvironment;

POIS_ENVIRONMENT(swimmer, MujocoEnvironment<pois::mujoco_plugin::Swimmer>, "rllab's Swimmer (MuJoCo)")
POIS_ENVIRONMENT(inverted_double_pendulum, MujocoEnvironment<pois::mujoco_plugin::InvertedDoublePendulum>,
                 "rllab's Inverted Double Pendulum, the paper's MuJoCo model")
POIS_ENVIRONMENT(hopper, MujocoEnvironment<pois::mujoco_plugin::Hopper>, "gym's Hopper-v4 (MuJoCo)")
POIS_ENVIRONMENT(half_cheetah, MujocoEnvironment<pois::mujoco_plugin::HalfCheetah>,
                 "gym's HalfCheetah-v4 (MuJoCo)")
POIS_ENVIRONMENT(walker2d, MujocoEnvironment<pois::mujoco_plugin::Walker2d>, "gym's Walker2d-v4 (MuJoCo)")
POIS_ENVIRONMENT(ant, MujocoEnvironment<pois::mujoco_plugin::Ant>, "gym's Ant-v4 (MuJoCo)")
POIS_ENVIRONMENT(model, MujocoEnvironment<pois::mujoco_plugin::MjcfModel>,
                 "any MJCF file: qpos/qvel observed, forward velocity rewarded")
