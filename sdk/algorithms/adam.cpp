#include "pois/algorithms/adam.hpp"

#include <cmath>
#include <stdexcept>

namespace pois {

Adam::Adam(const AdamSettings& settings, Eigen::Index dimension)
    : settings_(settings), m_(Eigen::VectorXd::Zero(dimension)), v_(Eigen::VectorXd::Zero(dimension)) {}

void Adam::ascend(Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  t_ += 1;
  m_ = settings_.beta1 * m_ + (1.0 - settings_.beta1) * g;
  v_ = settings_.beta2 * v_ + (1.0 - settings_.beta2) * g.cwiseAbs2();
  const double c1 = 1.0 - std::pow(settings_.beta1, t_), c2 = 1.0 - std::pow(settings_.beta2, t_);
  x.array() += settings_.learning_rate * (m_.array() / c1) / ((v_.array() / c2).sqrt() + settings_.epsilon);
}

Eigen::VectorXd Adam::state() const {
  Eigen::VectorXd s(state_size());
  s(0) = t_;
  s.segment(1, m_.size()) = m_;
  s.tail(v_.size()) = v_;
  return s;
}

void Adam::restore(const Eigen::Ref<const Eigen::VectorXd>& state) {
  if (state.size() != state_size())
    throw std::invalid_argument("Adam state has " + std::to_string(state.size()) + " values, expected " +
                                std::to_string(state_size()));
  t_ = state(0);
  m_ = state.segment(1, m_.size());
  v_ = state.tail(v_.size());
}

}  // namespace pois
