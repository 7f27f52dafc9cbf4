// Adam (Kingma and Ba 2015) ascending an objective, with its moments kept across calls
// (PPO's optimiser lives for the whole run, as in OpenAI baselines) and checkpointable.
#pragma once

#include <Eigen/Core>
#include "pois/component.hpp"  // POIS_API

namespace pois {

struct AdamSettings {
  double learning_rate = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-5;
};

class POIS_API Adam {
 public:
  Adam(const AdamSettings& settings, Eigen::Index dimension);
  // x += lr * mhat / (sqrt(vhat) + eps) for gradient g of the objective.
  void ascend(Eigen::VectorXd& x, const Eigen::VectorXd& g);
  // [t; m; v].
  Eigen::VectorXd state() const;
  // Throws std::invalid_argument when `state` is not 1 + 2 dimension values.
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state);
  Eigen::Index state_size() const { return 1 + 2 * m_.size(); }

 private:
  AdamSettings settings_;
  Eigen::VectorXd m_, v_;
  double t_ = 0;
};

}  // namespace pois
