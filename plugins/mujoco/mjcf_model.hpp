// `model`: any MJCF file as a task. Observation qpos (optionally without the root's x and
// y) and qvel; action in [-1, 1] mapped onto each actuator's ctrlrange; reward the
// forward (x) velocity of a named body minus ctrl_cost |a|^2 plus alive_bonus; optional
// termination when a named body's height leaves a range.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "lane.hpp"
#include "pois/environment.hpp"

namespace pois::mujoco_plugin {

class MjcfModel {
 public:
  static ParamSchema schema();
  static std::shared_ptr<mjModel> load_model(const Params& params);
  MjcfModel(const Params& params, const mjModel& model);

  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }
  void reset(Rng& rng, double* observation);
  Transition step(const double* action, double* observation);

  Lane& lane() { return lane_; }

 private:
  void observe(double* observation) const;
  Lane lane_;
  int frame_skip_, forward_body_, height_body_;
  double ctrl_cost_, alive_bonus_, noise_;
  std::array<double, 2> height_range_{};
  std::vector<int> observed_positions_;  // qpos indices in the observation
  double x_before_ = 0.0;
  Box observation_space_, action_space_;
};

}  // namespace pois::mujoco_plugin
