// The lane-batched environment of a MuJoCo task: one mjModel per component instance,
// loaded once and shared read-only by every lane; one task object (and mjData) per lane.
//
// A task type T provides
//   static ParamSchema schema();
//   static std::shared_ptr<mjModel> load_model(const Params&);  // may adjust it, once
//   T(const Params&, const mjModel&);
//   observation_space(), action_space(), reset(Rng&, double*), step(const double*, double*)
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "model_file.hpp"
#include "pois/environment.hpp"
#include "svg_render.hpp"

namespace pois::mujoco_plugin {

template <class T>
class MujocoEnvironment final : public Environment {
 public:
  MujocoEnvironment(const Params& params, const Context& context) : model_(T::load_model(params)) {
    const std::size_t n = context.lanes ? context.lanes : 1;
    tasks_.reserve(n);
    for (std::size_t k = 0; k < n; ++k) tasks_.emplace_back(params, *model_);
    observation_space_ = tasks_.front().observation_space();
    action_space_ = tasks_.front().action_space();
  }
  static ParamSchema schema() { return T::schema(); }

  const Box& observation_space() const override { return observation_space_; }
  const Box& action_space() const override { return action_space_; }
  std::size_t lanes() const override { return tasks_.size(); }
  void reset(std::size_t lane, Rng& rng, double* observation) override {
    tasks_[lane].reset(rng, observation);
  }
  void step(const double* actions, const std::uint8_t* active, Rng*, double* observations, double* rewards,
            std::uint8_t* terminals) override {
    const std::size_t na = action_space_.dim(), no = observation_space_.dim();
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      if (!active[k]) continue;
      const Transition tr = tasks_[k].step(actions + k * na, observations + k * no);
      rewards[k] = tr.reward;
      terminals[k] = tr.terminal ? 1 : 0;
    }
  }

  // The render hook: the lane's geoms projected as the docs' pictures are (svg_render.hpp).
  bool draw(std::size_t lane, Scene& scene) override {
    Lane& l = tasks_[lane].lane();
    mj_kinematics(&l.model(), &l.data());  // positions of the current state (mj_step leaves the previous)
    draw_model(l.model(), l.data(), render_plane<T>, scene);
    scene.time_step = l.seconds_per_step();
    return true;
  }
  // For tests and tools.
  T& task(std::size_t lane) { return tasks_[lane]; }
  const mjModel& model() const { return *model_; }

 private:
  ModelPtr model_;  // outlives the tasks, which hold mjData on it
  std::vector<T> tasks_;
  Box observation_space_, action_space_;
};

}  // namespace pois::mujoco_plugin
