// rllab's SwimmerEnv on models/swimmer.xml: 13-D observation (qpos, qvel, the torso's
// subtree centre of mass), two hinge torques ctrl = clip(50 a, -50, 50), reward the
// forward velocity of the centre of mass minus 0.005 sum (ctrl / 50)^2, no termination.
#pragma once

#include <memory>

#include "lane.hpp"
#include "pois/environment.hpp"
#include "svg_render.hpp"

namespace pois::mujoco_plugin {

class Swimmer {
 public:
  static ParamSchema schema();
  static std::shared_ptr<mjModel> load_model(const Params& params);
  Swimmer(const Params& params, const mjModel& model);

  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }
  void reset(Rng& rng, double* observation);
  Transition step(const double* action, double* observation);

  Lane& lane() { return lane_; }
  // The reward's forward velocity after settle(): the torso subtree's COM x-velocity.
  double forward_velocity();

 private:
  void observe(double* observation) const;
  Lane lane_;
  int frame_skip_, torso_;
  double ctrl_cost_, qpos_noise_, qvel_noise_;
  Box observation_space_, action_space_;
};

// The swimmer moves in the horizontal plane: it is drawn from above.
template <>
inline constexpr SvgView::Plane render_plane<Swimmer> = SvgView::top;

}  // namespace pois::mujoco_plugin
