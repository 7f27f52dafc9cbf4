// gym's v4 locomotion tasks (gym/envs/mujoco/{hopper,walker2d,half_cheetah,ant}_v4.py) on
// our MJCF files: observation qpos without the root's x (and y for the ant) and qvel
// (clipped for hopper and walker2d); reward forward_reward_weight * x velocity +
// healthy_reward - ctrl_cost_weight |ctrl|^2; termination when unhealthy; reset noise.
// Every constant is a declared parameter with gym's default.
//
// Two deliberate differences from gym: the control cost reads the control MuJoCo applies
// (POIS clips the policy's action into the ctrlrange first; gym charges the unclipped
// action), and the ant's x velocity reads the root joint's qpos rather than the torso's
// xpos, which in gym lags one MuJoCo step behind.
#pragma once

#include <array>
#include <memory>

#include "lane.hpp"
#include "pois/environment.hpp"
#include "svg_render.hpp"

namespace pois::mujoco_plugin {

class Locomotion {
 public:
  enum class Kind { hopper, walker2d, half_cheetah, ant };

  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }
  void reset(Rng& rng, double* observation);
  Transition step(const double* action, double* observation);

  Lane& lane() { return lane_; }
  bool healthy() const;

 protected:
  static ParamSchema schema(Kind kind);
  static std::shared_ptr<mjModel> load_model(Kind kind, const Params& params);
  Locomotion(Kind kind, const Params& params, const mjModel& model);

 private:
  void observe(double* observation) const;
  Kind kind_;
  Lane lane_;
  int frame_skip_, skipped_positions_;
  double forward_weight_, ctrl_weight_, healthy_reward_, noise_, velocity_clip_;
  bool terminate_when_unhealthy_;
  std::array<double, 2> z_range_{}, angle_range_{}, state_range_{};
  Box observation_space_, action_space_;
};

#define POIS_MUJOCO_LOCOMOTION(NAME, KIND)                                                                  \
  class NAME : public Locomotion {                                                                          \
   public:                                                                                                  \
    static ParamSchema schema() { return Locomotion::schema(KIND); }                                        \
    static std::shared_ptr<mjModel> load_model(const Params& p) { return Locomotion::load_model(KIND, p); } \
    NAME(const Params& p, const mjModel& m) : Locomotion(KIND, p, m) {}                                     \
  };
POIS_MUJOCO_LOCOMOTION(Hopper, Kind::hopper)
POIS_MUJOCO_LOCOMOTION(Walker2d, Kind::walker2d)
POIS_MUJOCO_LOCOMOTION(HalfCheetah, Kind::half_cheetah)
POIS_MUJOCO_LOCOMOTION(Ant, Kind::ant)
#undef POIS_MUJOCO_LOCOMOTION

// The ant walks in the horizontal plane: it is drawn from above.
template <>
inline constexpr SvgView::Plane render_plane<Ant> = SvgView::top;

}  // namespace pois::mujoco_plugin
