// rllab's InvertedDoublePendulumEnv on models/inverted_double_pendulum.xml (the MuJoCo
// model the paper used; box2d/double-inverted-pendulum rebuilds it). Observation (11):
// x, sin q1, sin q2, cos q1, cos q2, qvel clipped to +-10, qfrc_constraint clipped to
// +-10. Reward 10 - (0.01 x_tip^2 + (y_tip - 2)^2) - (1e-3 q1dot^2 + 5e-3 q2dot^2); ends
// when y_tip <= 1. Reset: upright, q1 ~ U(-20 deg, 20 deg), at rest.
#pragma once

#include <memory>

#include "lane.hpp"
#include "pois/environment.hpp"

namespace pois::mujoco_plugin {

class InvertedDoublePendulum {
 public:
  static ParamSchema schema();
  static std::shared_ptr<mjModel> load_model(const Params& params);
  InvertedDoublePendulum(const Params& params, const mjModel& model);

  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }
  void reset(Rng& rng, double* observation);
  Transition step(const double* action, double* observation);

  // Test and tool hook: starts in (x, q1, q2) at rest and writes the observation.
  void set_state(double x, double q1, double q2, double* observation);
  Lane& lane() { return lane_; }
  // World position (x, z) of the pole tip after settle().
  double tip_x() const;
  double tip_y() const;

 private:
  void observe(double* observation) const;
  Lane lane_;
  int frame_skip_, tip_;
  double alive_bonus_, start_range_;
  Box observation_space_, action_space_;
};

}  // namespace pois::mujoco_plugin
