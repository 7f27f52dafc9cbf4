// One lane's simulation: its own mjData on the component's shared, read-only mjModel.
#pragma once

#include <mujoco/mujoco.h>

#include <algorithm>

#include "model_file.hpp"

namespace pois::mujoco_plugin {

class Lane {
 public:
  explicit Lane(const mjModel& m) : m_(&m), d_(mj_makeData(&m)) {}

  const mjModel& model() const { return *m_; }
  mjData& data() { return *d_; }
  const mjData& data() const { return *d_; }

  // Back to the model's reference configuration (qpos0, zero velocity and controls); the
  // caller then perturbs qpos/qvel and calls settle().
  void restart() { mj_resetData(m_, d_.get()); }
  // Recomputes everything derived from the state (positions, forces) without stepping.
  void settle() { mj_forward(m_, d_.get()); }

  // ctrl_i from a policy action a_i in [-1, 1]: the actuator's ctrlrange mapped linearly,
  // after clipping a_i. For a symmetric range [-L, L] this is clip(L a, -L, L) exactly.
  void set_controls(const double* action) {
    for (int i = 0; i < m_->nu; ++i) {
      const double lo = m_->actuator_ctrlrange[2 * i], hi = m_->actuator_ctrlrange[2 * i + 1];
      d_->ctrl[i] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * std::clamp(action[i], -1.0, 1.0);
    }
  }

  // `steps` MuJoCo steps. False when MuJoCo found the state unstable (NaN or huge
  // positions, velocities or accelerations) and reset it: the episode must end.
  bool advance(int steps) {
    const int before = instability_count();
    steps_per_advance_ = steps;
    for (int s = 0; s < steps; ++s) mj_step(m_, d_.get());
    return instability_count() == before;
  }
  // Simulated seconds of the last advance() (0 before the first).
  double seconds_per_step() const { return m_->opt.timestep * steps_per_advance_; }

 private:
  int instability_count() const {
    return d_->warning[mjWARN_BADQPOS].number + d_->warning[mjWARN_BADQVEL].number +
           d_->warning[mjWARN_BADQACC].number;
  }
  const mjModel* m_;
  DataPtr d_;
  int steps_per_advance_ = 0;
};

// True when any action is NaN: the task ends the episode without stepping.
inline bool any_nan(const double* action, int n) {
  for (int i = 0; i < n; ++i)
    if (action[i] != action[i]) return true;
  return false;
}

}  // namespace pois::mujoco_plugin
