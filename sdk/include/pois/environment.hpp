// Environments (tasks). A plugin author writes a plain single-instance task class and
// registers it; TaskEnvironment turns it into the lane-batched interface the sampler
// calls, so the plugin boundary is crossed once per lane step, not once per episode step.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "pois/component.hpp"
#include "pois/params.hpp"
#include "pois/render.hpp"
#include "pois/rng.hpp"
#include "pois/space.hpp"

namespace pois {

struct Transition {
  double reward = 0.0;
  bool terminal = false;
};

// The interface the host sees. Buffers are column-major: lane k's action starts at
// actions + k * action_dim, its observation at observations + k * observation_dim.
class POIS_INTERFACE Environment : public Component {
 public:
  virtual const Box& observation_space() const = 0;
  // Policies act in this box; the environment clips and scales what it receives.
  virtual const Box& action_space() const = 0;
  virtual std::size_t lanes() const = 0;
  // Starts a new episode in `lane`, drawing its initial state from `rng`.
  virtual void reset(std::size_t lane, Rng& rng, double* observation) = 0;
  // Steps every lane k with active[k] != 0; rngs[k] is lane k's episode generator.
  // Must not allocate.
  virtual void step(const double* actions, const std::uint8_t* active, Rng* rngs, double* observations,
                    double* rewards, std::uint8_t* terminals) = 0;
  // Optional (pois/render.hpp): describes lane `lane`'s current state into an empty
  // `scene` and returns true, or returns false when the task cannot draw itself.
  virtual bool draw(std::size_t /*lane*/, Scene& /*scene*/) { return false; }
};

// What an Environment throws from step() when one lane's copy failed: the host then names
// that lane's episode in its message. TaskEnvironment throws it for every Task.
class POIS_INTERFACE LaneError : public std::runtime_error {
 public:
  LaneError(std::size_t lane, const std::string& message) : std::runtime_error(message), lane_(lane) {}
  std::size_t lane() const { return lane_; }

 private:
  std::size_t lane_;
};

// A single-instance task as plugin authors write it.
template <class T>
concept Task = requires(T t, const T ct, Rng& rng, const double* a, double* o) {
  { T::schema() } -> std::same_as<ParamSchema>;
  { ct.observation_space() } -> std::convertible_to<Box>;
  { ct.action_space() } -> std::convertible_to<Box>;
  t.reset(rng, o);
  { t.step(a, rng, o) } -> std::same_as<Transition>;
}
&&std::constructible_from<T, const Params&>;

template <Task T>
class TaskEnvironment final : public Environment {
 public:
  TaskEnvironment(const Params& params, const Context& context) {
    const std::size_t n = context.lanes ? context.lanes : 1;
    tasks_.reserve(n);
    for (std::size_t k = 0; k < n; ++k) tasks_.emplace_back(params);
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
  void step(const double* actions, const std::uint8_t* active, Rng* rngs, double* observations,
            double* rewards, std::uint8_t* terminals) override {
    const std::size_t na = action_space_.dim(), no = observation_space_.dim();
    std::size_t k = 0;
    try {  // one try block around the loop: nothing on the path that does not throw
      for (; k < tasks_.size(); ++k) {
        if (!active[k]) continue;
        const Transition tr = tasks_[k].step(actions + k * na, rngs[k], observations + k * no);
        rewards[k] = tr.reward;
        terminals[k] = tr.terminal ? 1 : 0;
      }
    } catch (const std::exception& e) {
      throw LaneError(k, e.what());
    } catch (...) {
      throw LaneError(k, "unknown exception");
    }
  }
  // The task's optional `draw(Scene&)` member (pois/render.hpp).
  bool draw(std::size_t lane, Scene& scene) override {
    if constexpr (requires(T & t, Scene & s) { t.draw(s); }) {
      tasks_[lane].draw(scene);
      return true;
    } else {
      return false;
    }
  }
  // For tests and tools that need the task itself (e.g. closed-form returns).
  T& task(std::size_t lane) { return tasks_[lane]; }

 private:
  std::vector<T> tasks_;
  Box observation_space_, action_space_;
};

}  // namespace pois
