// The linear-quadratic Gaussian regulator task, n-dimensional, with diagonal matrices:
//
//   A = diag(a), B = diag(b), Q = diag(q), R = diag(r); each of the list parameters a, b,
//   q, r holds either one value (broadcast: a I) or one value per dimension.
//   s' = A s + B a + w, w ~ N(0, noise_std^2 I)
//   r = -(s^T Q s + a^T R a), on the pre-step state s and the action as received
//   actions are NOT clipped or scaled (action space unbounded), so the closed forms of
//   lqg_closed_form.hpp hold exactly; no state clipping; never terminal
//   observation: the state s (n)
//   initial state: i.i.d. components, uniform in [-init_range, init_range]
//   (E[s0 s0^T] = init_range^2 / 3 I) or N(0, init_range^2) (E[s0 s0^T] = init_range^2 I)
// model() gives the matching LqgModel for the closed forms.
#pragma once

#include <vector>

#include <pois/environment.hpp>

#include "lqg_closed_form.hpp"

namespace pois::analytic_plugin {

class Lqg {
 public:
  static ParamSchema schema();
  explicit Lqg(const Params& params);

  const Box& observation_space() const { return observation_space_; }
  const Box& action_space() const { return action_space_; }

  void reset(Rng& rng, double* observation);
  Transition step(const double* action, Rng& rng, double* observation);

  std::size_t dimension() const { return state_.size(); }
  // The task as matrices, for lqg_optimal_gain() and lqg_expected_return().
  LqgModel model() const;
  const std::vector<double>& state() const { return state_; }
  // Sets the state (size dimension()).
  void set_state(const std::vector<double>& s, double* observation = nullptr);
  // The render hook (pois/render.hpp): the state's first two coordinates as a point (the
  // second 0 in one dimension), the target at the origin, the initial-state box.
  void draw(Scene& scene) const;

 private:
  std::vector<double> a_, b_, q_, r_, state_;
  double noise_std_, init_range_;
  bool gaussian_init_;
  Box observation_space_, action_space_;
};

}  // namespace pois::analytic_plugin
